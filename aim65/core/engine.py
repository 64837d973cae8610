"""The translating engine: runs translated traces where that is exact, steps py65 elsewhere.

The machine's run loop hands a batch (up to the scheduler's deadline) to
`TranslatingEngine.run_batch` when no IRQ is asserted, no breakpoint is set and
no debugger hooks pages 0/1. For each PC the engine looks up the trace that
starts there (`aim65/core/translator.py`, translated on first use) and runs it
only if its maximum cycle count ends at or before the deadline, so every
instruction in it starts where stepping would have run it too, and no event
falls inside it. Otherwise, and where no trace can start (a hooked address, a
page with a fetcher, BRK, undefined opcodes), it steps one instruction exactly
as the stepping loop does.

Translated code is compiled once per process (keyed by its source) and kept on
disk per set of ROM images and translator version in the ROM cache folder, as
an append-only file of marshalled code objects, so a new process starts
without compiling.
"""
from __future__ import annotations

import hashlib
import importlib.util
import marshal
import os
import struct
import types

from aim65.core import translator
from aim65.core.translator import INVALID, CodeMap

NEVER_FITS = float("inf")
UNTRANSLATED = (NEVER_FITS, None)      # the trace table's entry for "step here"
MAX_INVALIDATIONS = 8                  # RAM code rewritten more often than this is stepped

_compiled: dict[bytes, types.CodeType] = {}   # sha1 of source -> code, shared by every machine
_loaded_files: set[str] = set()


def _load_disk_cache(path: str) -> None:
    if path in _loaded_files:
        return
    _loaded_files.add(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return
    pos = 0
    while pos + 24 <= len(data):
        size, = struct.unpack_from("<I", data, pos)
        key = data[pos + 4:pos + 24]
        blob = data[pos + 24:pos + 24 + size]
        if len(blob) < size:
            break                      # a record cut short by a crash: ignore the rest
        try:
            _compiled.setdefault(key, marshal.loads(blob))
        except (ValueError, EOFError, TypeError):
            break
        pos += 24 + size


class TranslatingEngine:
    def __init__(self, machine, cache_file: str | None = None) -> None:
        self.machine = machine
        self.cpu = machine.cpu
        self.bus = machine.bus
        self.scheduler = machine.scheduler
        self.traces: dict = {}
        self.covering: dict[int, set] = {}      # instruction address -> starts of traces holding it
        self.invalidations: dict[int, int] = {}
        self.cache_file = cache_file
        self._unsaved: list[tuple[bytes, bytes]] = []
        self._tables = None
        self.cmap: CodeMap | None = None
        self.rom_pages = [self.bus.page_is_plain(pg) and any(r.kind == "rom" for r in self.bus._page_regions[pg])
                          for pg in range(256)]
        if cache_file:
            _load_disk_cache(cache_file)
        self.stats = {"traces": 0, "compiled": 0}

    # -- keeping translations valid -----------------------------------------

    def code_changed(self, code_pages, hooks) -> None:
        """The machine rebuilt its fetchers: drop what the change touches."""
        old = self.cmap
        self._new_map(code_pages, hooks)
        if old is None:
            return
        changed_pages = {pg for pg in range(256) if old.code_pages[pg] != code_pages[pg]}
        added = hooks - old.hooks
        removed = old.hooks - hooks
        if changed_pages:
            self.forget(lambda start, entry: entry is UNTRANSLATED and start >> 8 in changed_pages
                        or entry is not UNTRANSLATED and any(a >> 8 in changed_pages for a in entry[2]))
        for addr in added:
            for start in list(self.covering.get(addr, ())):
                self._drop(start)
            self.traces.pop(addr, None)
        for addr in removed:
            if self.traces.get(addr) is UNTRANSLATED:
                del self.traces[addr]

    def _new_map(self, code_pages, hooks) -> None:
        self.cmap = CodeMap(self.rom_pages, list(code_pages), frozenset(hooks),
                            self.bus.readers, self.bus.writers, _drop_write())
        self._tables = (list(self.bus.readers), list(self.bus.writers))

    def check_tables(self) -> None:
        """Called at the start of a run: a page's reader or writer changed (a debugger's
        watch) invalidates traces that read or write that page directly."""
        readers, writers = self.bus.readers, self.bus.writers
        if self._tables is not None and (self._tables[0] != readers or self._tables[1] != writers):
            self.invalidate_all()
            self._tables = (list(readers), list(writers))

    def invalidate_all(self) -> None:
        self.traces.clear()
        self.covering.clear()

    def rom_written(self, addr: int) -> None:
        """A loader patched ROM (bus.poke): the traces holding that byte go."""
        for a in range(max(0, addr - 2), addr + 1):
            for start in list(self.covering.get(a, ())):
                self._drop(start)

    def forget(self, predicate) -> None:
        for start, entry in list(self.traces.items()):
            if predicate(start, entry):
                self._drop(start)

    def _drop(self, start: int) -> None:
        entry = self.traces.pop(start, None)
        if entry is not None and entry is not UNTRANSLATED:
            for a in entry[2]:
                starts = self.covering.get(a)
                if starts is not None:
                    starts.discard(start)

    # -- translating ----------------------------------------------------------

    def translate(self, pc: int):
        result = translator.translate(self.bus.ram, pc, self.cmap)
        if result is None or self.invalidations.get(pc, 0) > MAX_INVALIDATIONS:
            self.traces[pc] = UNTRANSLATED
            return UNTRANSLATED
        source, name, maximum, trace = result
        key = hashlib.sha1(source.encode()).digest()
        code = _compiled.get(key)
        if code is None:
            namespace: dict = {}
            exec(compile(source, f"<6502 trace ${pc:04X}>", "exec"), namespace)
            code = namespace[name].__code__
            _compiled[key] = code
            self._unsaved.append((key, marshal.dumps(code)))
            self.stats["compiled"] += 1
        fn = types.FunctionType(code, {}, name,
                                (self.cpu, self.bus.ram, self.bus.readers, self.bus.writers, self.cmap.drop_write))
        addrs = tuple(ins.addr for ins in trace.instrs)
        entry = (maximum, fn, addrs)
        self.traces[pc] = entry
        for a in addrs:
            self.covering.setdefault(a, set()).add(pc)
        self.stats["traces"] += 1
        return entry

    def source_of(self, pc: int) -> str | None:
        """The Python source of the trace at pc as it would be translated now (for reading)."""
        result = translator.translate(self.bus.ram, pc, self.cmap)
        return None if result is None else result[0]

    def save(self) -> None:
        """Append the newly compiled traces to the disk cache."""
        if not self._unsaved or not self.cache_file:
            self._unsaved.clear()
            return
        data = b"".join(struct.pack("<I", len(blob)) + key + blob for key, blob in self._unsaved)
        self._unsaved.clear()
        try:
            fd = os.open(self.cache_file, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            try:
                os.write(fd, data)
            finally:
                os.close(fd)
        except OSError:
            pass

    # -- running ----------------------------------------------------------------

    def run_batch(self) -> None:
        """Run until the CPU's cycle count reaches the scheduler's deadline."""
        cpu, sched = self.cpu, self.scheduler
        traces = self.traces
        fetchers, ram = self.bus.fetchers, self.bus.ram
        instruct, cycletime, extracycles = cpu.instruct, cpu.cycletime, cpu.extracycles
        cycles = cpu.processorCycles
        while cycles < sched.deadline:
            pc = cpu.pc
            entry = traces.get(pc)
            if entry is None:
                entry = self.translate(pc)
            if cycles + entry[0] <= sched.deadline:
                result = entry[1]()
                if not result:
                    cycles = cpu.processorCycles
                    continue
                if result == INVALID:
                    self._drop(pc)
                    self.invalidations[pc] = self.invalidations.get(pc, 0) + 1
                    continue
                # STEP: py65 runs this one (decimal ADC/SBC)
            # one instruction, exactly as the machine's stepping loop
            fetch = fetchers[pc >> 8]
            if fetch is None:
                op = ram[pc]
            else:
                op = fetch(pc)
                if op < 0:
                    cycles = cpu.processorCycles
                    continue
            cpu.pc = (pc + 1) & 0xFFFF
            cpu.excycles = 0
            cpu.addcycles = extracycles[op]
            instruct[op](cpu)
            cpu.pc &= 0xFFFF
            cycles += cycletime[op] + cpu.excycles
            cpu.processorCycles = cycles


def _drop_write():
    from aim65.core import bus
    return bus._drop_write


def cache_file_for(roms) -> str | None:
    """The disk cache of translated code for a set of ROM images (None if there is no cache folder)."""
    from aim65.firmware.assemble import cache_dir
    h = hashlib.sha256()
    for rom in sorted(roms, key=lambda r: r.address):
        h.update(rom.address.to_bytes(2, "little"))
        h.update(bytes(rom.data))
    try:
        folder = cache_dir()
    except OSError:
        return None
    h.update(importlib.util.MAGIC_NUMBER)     # marshalled code is for one Python version
    return str(folder / f"traces-v{translator.VERSION}-{h.hexdigest()[:24]}.bin")
