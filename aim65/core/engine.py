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

NEVER_FITS = float("nan")             # cycles + NaN <= deadline is false, even for a deadline of inf
UNTRANSLATED = (NEVER_FITS, None)      # the trace table's entry for "step here"
MAX_INVALIDATIONS = 8                  # RAM code rewritten more often than this is stepped

# (what the translation depended on, start) -> (maximum cycles, instruction addresses, code),
# shared by every machine of the process and kept on disk
_translated: dict[bytes, tuple] = {}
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
            _translated[key] = marshal.loads(blob)
        except (ValueError, EOFError, TypeError):
            break
        pos += 24 + size


class TranslatingEngine:
    def __init__(self, machine, cache_file: str | None = None, share: bool = True) -> None:
        """share: use the process's translations of the same ROM images (False for code
        that writes into ROM storage behind the engine's back, as tests do)."""
        self.machine = machine
        self.cpu = machine.cpu
        self.bus = machine.bus
        self.scheduler = machine.scheduler
        self.traces: dict = _TraceTable(self)
        self.covering: dict[int, set] = {}      # instruction address -> starts of traces holding it
        self.invalidations: dict[int, int] = {}
        self.cache_file = cache_file
        self._unsaved: list[tuple[bytes, bytes]] = []
        self._tables = None
        self._known = _translated if share else {}
        self.cmap: CodeMap | None = None
        self.rom_key = rom_key(getattr(machine, "roms", ())).encode()
        regions = self.bus._page_regions
        self.rom_pages = [self.bus.page_is_plain(pg) and any(r.kind == "rom" for r in regions[pg])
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
        drop = _drop_write()
        self.cmap = CodeMap(self.rom_pages, list(code_pages), frozenset(hooks),
                            self.bus.readers, self.bus.writers, drop)
        self._tables = (list(self.bus.readers), list(self.bus.writers))
        # what a translation depends on besides its own bytes and the hooks: the ROM
        # images, where code may run, and which pages are plain storage
        kinds = bytes((r is None) | (w is None) << 1 | (w is drop) << 2
                      for r, w in zip(self.bus.readers, self.bus.writers))
        self.signature = hashlib.sha1(self.rom_key + bytes(code_pages) + kinds).digest()

    def check_tables(self) -> None:
        """Called at the start of a run: a page's reader or writer changed (a debugger's
        watch) invalidates traces that read or write that page directly."""
        readers, writers = self.bus.readers, self.bus.writers
        if self._tables is not None and (self._tables[0] != readers or self._tables[1] != writers):
            self.invalidate_all()
            self._new_map(self.cmap.code_pages, self.cmap.hooks)

    def invalidate_all(self) -> None:
        self.traces.clear()
        self.covering.clear()
        if self._known is not _translated:
            self._known.clear()

    def rom_written(self, addr: int) -> None:
        """A loader patched ROM (bus.poke): the traces holding that byte go, and the
        ROM is no longer the image the shared translations were made from."""
        for a in range(max(0, addr - 2), addr + 1):
            for start in list(self.covering.get(a, ())):
                self._drop(start)
        self.rom_key = hashlib.sha1(self.rom_key + addr.to_bytes(2, "little") +
                                    bytes([self.bus.ram[addr]])).digest()
        self._new_map(self.cmap.code_pages, self.cmap.hooks)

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

    def translate(self, pc: int, fresh: bool = False):
        """The trace table's entry for pc: (maximum cycles, function, addresses)."""
        cmap = self.cmap
        if not cmap.runnable(pc) or self.invalidations.get(pc, 0) > MAX_INVALIDATIONS:
            self.traces[pc] = UNTRANSLATED
            return UNTRANSLATED
        key = hashlib.sha1(self.signature + pc.to_bytes(2, "little")).digest()
        known = None if fresh else self._known.get(key)
        if known is not None and any(a in cmap.hooks for a in known[1]):
            known = None                 # made before a hook was set inside it
        if known is None:
            result = translator.translate(self.bus.ram, pc, cmap)
            if result is None:
                self.traces[pc] = UNTRANSLATED
                return UNTRANSLATED
            source, name, maximum, trace = result
            namespace: dict = {}
            exec(compile(source, f"<6502 trace ${pc:04X}>", "exec"), namespace)
            known = (maximum, tuple(ins.addr for ins in trace.instrs), namespace[name].__code__)
            self._known[key] = known
            self._unsaved.append((key, marshal.dumps(known)))
            self.stats["compiled"] += 1
        maximum, addrs, code = known
        fn = types.FunctionType(code, {}, code.co_name,
                                (self.cpu, self.bus.ram, self.bus.readers, self.bus.writers, cmap.drop_write))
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
        while True:
            deadline = sched.deadline
            if cycles >= deadline:
                break
            pc = cpu.pc
            entry = traces[pc]                 # translated on first use (_TraceTable)
            if cycles + entry[0] <= deadline:
                result = entry[1]()
                if not result:
                    cycles = cpu.processorCycles
                    continue
                if result == INVALID:
                    self._drop(pc)
                    self.invalidations[pc] = self.invalidations.get(pc, 0) + 1
                    self.translate(pc, fresh=True)
                    continue
                # STEP: py65 runs the instruction the trace stopped at (decimal ADC/SBC)
                pc = cpu.pc
                cycles = cpu.processorCycles
                if cycles >= deadline:
                    break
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


class _TraceTable(dict):
    """start -> (maximum cycles, function, addresses); a missing start is translated."""

    def __init__(self, engine) -> None:
        super().__init__()
        self.engine = engine

    def __missing__(self, pc: int):
        return self.engine.translate(pc)


def _drop_write():
    from aim65.core import bus
    return bus._drop_write


def rom_key(roms) -> str:
    """A name for a set of ROM images, the translator's version and the Python version
    (marshalled code is for one Python version)."""
    h = hashlib.sha256()
    for rom in sorted(roms, key=lambda r: r.address):
        h.update(rom.address.to_bytes(2, "little"))
        h.update(bytes(rom.data))
    h.update(importlib.util.MAGIC_NUMBER)
    return f"v{translator.VERSION}-{h.hexdigest()[:24]}"


def cache_file_for(roms) -> str | None:
    """The disk cache of translated code for a set of ROM images (None if there is no cache folder)."""
    from aim65.firmware.assemble import cache_dir
    try:
        folder = cache_dir()
    except OSError:
        return None
    return str(folder / f"traces-{rom_key(roms)}.bin")
