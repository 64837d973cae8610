"""An AIM-65, built from a `MachineConfig`: it owns the CPU, the bus, the chips and
the peripherals the board wired, and runs them.

The run loop is py65's `MPU.step` inlined with locals: it executes instructions
until the scheduler's deadline (next event, cycle limit or a stop request), runs
the due events, and repeats. While the IRQ line is asserted, or breakpoints are
set, it goes one instruction at a time through `_step_one`, which `step()` uses
too, so single-stepping reaches the same state at the same cycle as `run()`.

Opcode fetches go through the bus's `fetchers` page table (None = the fast
path). The machine puts a function there for a page where something must happen
at a fetch:
- fetch hooks (`add_fetch_hook`): a callable run before the instruction at an
  address executes, e.g. the front ends watching the monitor's documented entry
  points. It returns True to keep the instruction from executing (the run stops
  there, or the hook moved PC);
- the RUN/STEP switch on STEP: the hardware pulls /NMI after every instruction
  fetched below $A000 (monitor reference B7), so the trace handler runs after
  each; a BRK fetched there is taken through the NMI vector;
- code running from a device's registers: that instruction runs on py65's generic
  paths, so its operand bytes come through the device too;
- open bus, when `stop_on_open_bus` is set: the run stops with "no memory at XXXX"
  (the scripted front end's end condition).
"""
from __future__ import annotations

from py65.devices.mpu6502 import MPU

from aim65 import board
from aim65.config import MachineConfig
from aim65.core.bus import Bus
from aim65.core.cpu import CPU
from aim65.core.engine import TranslatingEngine, cache_file_for
from aim65.core.irq import IrqLine
from aim65.core.scheduler import NEVER, Scheduler
from aim65.display_stream import DisplayStream
from aim65.keynotation import parse_monitor_keys, parse_raw_keys
from aim65.typist import ScriptTypist

RESET_VECTOR, NMI_VECTOR = 0xFFFC, 0xFFFA
STEP_LIMIT = 0xA000                      # the STEP circuit acts on fetches below $A000
OPCODE_BRK = 0x00
FLAG_I, FLAG_D = 0x04, 0x08
BASIC_COLD = 0xB000


class Machine:
    """An AIM-65. `Machine()` is the default build: 4 KiB of RAM, our monitor, empty BASIC sockets."""

    def __init__(self, config: MachineConfig | None = None) -> None:
        config = config or MachineConfig()
        config.validate()
        self.config = config
        self.ram_kib = config.ram_kib
        self.scheduler = Scheduler()
        self.irq = IrqLine(self.scheduler)
        self.bus = Bus()
        self.cpu = CPU(self.bus)
        self.scheduler.cpu = self.cpu
        self.breakpoints: set[int] = set()
        self.stop_reason: str | None = None
        self.labels: dict[str, int] = {}
        self.peripherals: dict[str, object] = {}
        self._hooks: dict[int, list] = {}
        self.translator = None
        self._step_switch = config.step
        self.stop_on_open_bus = False
        self._nmi_after: int | None = None
        board.build(self, config)
        # the translating engine (None: step py65 only); it hears of every fetcher change
        self.translator = (TranslatingEngine(self, cache_file_for(self.roms))
                           if config.engine == "translate" else None)
        if self.translator is not None:
            # its code has ROM operands as constants: a loader's patch of ROM must reach it
            self.bus.rom_patch_listeners.append(self.translator.rom_written)
        self.stream = DisplayStream(self)
        self.typist = ScriptTypist(self, [])
        self._rebuild_fetchers()
        self.reset()

    # -- state ------------------------------------------------------------

    @property
    def cycles(self) -> int:
        return self.cpu.processorCycles

    @property
    def transcript(self) -> str:
        """The display stream so far (`aim65/display_stream.py`), in the conformance format."""
        return self.stream.text

    def clear_transcript(self) -> None:
        self.stream.clear()

    # -- the person at the keyboard ----------------------------------------

    def type(self, text: str) -> None:
        """Type text as raw keys (newline = RETURN), exactly, at the firmware's key waits."""
        self.typist.add(parse_raw_keys(text))

    def type_keys(self, notation: str) -> None:
        """Type keys written in the monitor transcripts' notation (`{ESC}`, `{POLL 3}` ...)."""
        self.typist.add(parse_monitor_keys(notation))

    def switch_event(self, name: str) -> None:
        """A key script's event: {STEP} / {RUN} move the switch, {REWIND} rewinds the tapes."""
        if name in ("STEP", "RUN"):
            self.step_switch = name == "STEP"
        elif name == "REWIND":
            self.cassettes.rewind()

    def key_wait(self, waiting: bool) -> None:
        """The firmware entered (True) or left (False) its key wait: the user's time is not
        tape time (monitor reference B5)."""
        if waiting:
            self.cassettes.pause()
        else:
            self.cassettes.resume()

    def use_typist(self, typist) -> None:
        """Replace the typist (e.g. by a HumanTypist for a person at a terminal)."""
        if typist is not self.typist:
            self.typist.detach()
            self.typist = typist

    def peek(self, addr: int) -> int:
        return self.bus.peek(addr)

    def poke(self, addr: int, value: int) -> None:
        self.bus.poke(addr, value)

    def reset(self) -> None:
        """The RESET line: chips to their reset state, the CPU through the reset vector."""
        for chip in (self.user_via, self.system_via, self.riot, self.pia):
            chip.reset()
        board.set_switches(self, kb=not self.config.tty)
        cpu = self.cpu
        cpu.sp = 0xFF
        cpu.a = cpu.x = cpu.y = 0
        cpu.p = MPU.BREAK | MPU.UNUSED | FLAG_I
        cpu.pc = self.bus.peek(RESET_VECTOR) | self.bus.peek(RESET_VECTOR + 1) << 8
        cpu.processorCycles += 7

    def jump(self, addr: int) -> None:
        """Enter code at addr as a monitor key would (CLD, PC := addr)."""
        self.cpu.p &= ~FLAG_D
        self.cpu.pc = addr & 0xFFFF

    # -- fetch hooks and the STEP switch ----------------------------------

    def add_fetch_hook(self, addr: int, hook) -> None:
        """Call hook(pc) before the instruction at addr executes; a true result keeps
        it from executing (the hook stopped the run or moved PC)."""
        self._hooks.setdefault(addr & 0xFFFF, []).append(hook)
        self._rebuild_fetchers()

    def remove_fetch_hook(self, addr: int, hook) -> None:
        hooks = self._hooks.get(addr & 0xFFFF, [])
        if hook in hooks:
            hooks.remove(hook)
        if not hooks:
            self._hooks.pop(addr & 0xFFFF, None)
        self._rebuild_fetchers()

    @property
    def step_switch(self) -> bool:
        """The RUN/STEP switch: True = STEP."""
        return self._step_switch

    @step_switch.setter
    def step_switch(self, on: bool) -> None:
        self._step_switch = bool(on)
        self._rebuild_fetchers()

    def set_stop_on_open_bus(self, on: bool) -> None:
        self.stop_on_open_bus = on
        self._rebuild_fetchers()

    def _rebuild_fetchers(self) -> None:
        bus = self.bus
        code_pages = [False] * 256       # pages where translated code may run (hooks aside)
        for page in range(256):
            base = self._base_fetcher(page)
            code_pages[page] = base is None
            if self._step_switch and page < STEP_LIMIT >> 8:
                base = self._stepping(base)
                code_pages[page] = False
            hooks = {a: h for a, h in self._hooks.items() if a >> 8 == page}
            if hooks:
                base = self._hooked(hooks, base)
            bus.fetchers[page] = base
        if self.translator is not None:
            self.translator.code_changed(code_pages, set(self._hooks))

    def _base_fetcher(self, page: int):
        """None for RAM/ROM pages, else a fetcher for registers and open bus."""
        bus = self.bus
        if bus.page_is_plain(page):
            return None
        ram = bus.ram

        def fetch(pc):
            region = bus.region_at(pc)
            if region is None or region.kind == "open":
                if self.stop_on_open_bus:
                    self.scheduler.request_stop(f"no memory at {pc:04X}")
                    return -1
                return ram[pc]
            if region.kind == "io":
                self._exact_instruction(pc)
                return -1
            return ram[pc]
        return fetch

    def _hooked(self, hooks: dict, base):
        ram = self.bus.ram

        def fetch(pc):
            for hook in hooks.get(pc, ()):
                if hook(pc):
                    return -1
            return ram[pc] if base is None else base(pc)
        return fetch

    def _stepping(self, base):
        ram = self.bus.ram

        def fetch(pc):
            op = ram[pc] if base is None else base(pc)
            if op >= 0:
                self._nmi_after = op
                self.scheduler.schedule(self.cpu.processorCycles, self._step_nmi)
            return op
        return fetch

    def _step_nmi(self, cycle: int) -> None:
        """The STEP circuit's NMI after an instruction fetched below $A000."""
        op, self._nmi_after = self._nmi_after, None
        if op is None:
            return
        cpu = self.cpu
        if op == OPCODE_BRK:
            # the NMOS 6502 takes the NMI vector for a BRK hit by NMI: the BRK's push stays
            cpu.pc = self.bus.peek(NMI_VECTOR) | self.bus.peek(NMI_VECTOR + 1) << 8
        else:
            cpu.nmi()

    def _exact_instruction(self, pc: int) -> None:
        """Run one instruction fetched from a device's registers on py65's generic paths."""
        cpu = self.cpu
        cpu.set_plain_access(True)
        try:
            op = self.bus[pc]
            cpu.pc = (pc + 1) & 0xFFFF
            cpu.excycles = 0
            cpu.addcycles = cpu.extracycles[op]
            MPU.instruct[op](cpu)
            cpu.pc &= 0xFFFF
            cpu.processorCycles += cpu.cycletime[op] + cpu.excycles
        finally:
            cpu.set_plain_access(self.bus.low_pages_hooked())

    # -- running ----------------------------------------------------------

    def run(self, max_cycles: int | None = None) -> str:
        """Run until something stops the machine; max_cycles counts from now.

        Returns the reason: "keywait" (a front end's typist found no key to type),
        "limit" (max_cycles reached), "breakpoint" (PC in self.breakpoints),
        or whatever a device or hook passed to scheduler.request_stop.
        """
        sched, cpu = self.scheduler, self.cpu
        cpu.set_plain_access(self.bus.low_pages_hooked())
        sched.stop_reason = None
        sched.limit = NEVER if max_cycles is None else cpu.processorCycles + max_cycles
        sched.refresh()
        irq_sources = self.irq._sources      # the line's live set: non-empty while asserted
        breakpoints = self.breakpoints
        fetchers, ram = self.bus.fetchers, self.bus.ram
        instruct, cycletime, extracycles = cpu.instruct, cpu.cycletime, cpu.extracycles
        step_one = self._step_one
        translator = self.translator
        if translator is not None:
            translator.check_tables()
            if cpu._plain:           # a debugger hooks pages 0/1: py65's generic paths only
                translator = None
        while True:
            if sched.stop_reason:
                break
            if cpu.processorCycles >= sched.limit:
                sched.stop_reason = "limit"
                break
            if irq_sources or breakpoints:
                step_one()
                if cpu.pc in breakpoints and not sched.stop_reason:
                    sched.request_stop("breakpoint")
                continue
            if translator is not None:
                translator.run_batch()
                sched.run_due()
                continue
            # the inlined step loop (py65 MPU.step with locals)
            cycles = cpu.processorCycles
            while cycles < sched.deadline:
                pc = cpu.pc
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
            sched.run_due()
        self.stop_reason = sched.stop_reason
        sched.limit = NEVER
        if self.translator is not None:
            self.translator.save()
        return self.stop_reason

    def step(self) -> str | None:
        """Execute one instruction (taking a pending IRQ first), then the due events.

        Returns a stop reason a device raised during it (e.g. "keywait"), or None.
        """
        sched = self.scheduler
        self.cpu.set_plain_access(self.bus.low_pages_hooked())
        sched.stop_reason = None
        sched.limit = NEVER
        sched.refresh()
        self._step_one()
        self.stop_reason = sched.stop_reason
        return self.stop_reason

    def _step_one(self) -> None:
        cpu, sched = self.cpu, self.scheduler
        if self.irq._sources and not cpu.p & FLAG_I:
            cpu.irq()
        pc = cpu.pc
        fetch = self.bus.fetchers[pc >> 8]
        if fetch is None:
            op = self.bus.ram[pc]
        else:
            op = fetch(pc)
            if op < 0:
                if cpu.processorCycles >= sched.deadline:
                    sched.run_due()
                return
        cpu.pc = (pc + 1) & 0xFFFF
        cpu.excycles = 0
        cpu.addcycles = cpu.extracycles[op]
        cpu.instruct[op](cpu)
        cpu.pc &= 0xFFFF
        cpu.processorCycles += cpu.cycletime[op] + cpu.excycles
        if cpu.processorCycles >= sched.deadline:
            sched.run_due()

    # -- booting ----------------------------------------------------------

    def boot_monitor(self, max_cycles: int = 20_000_000) -> str:
        """Run the monitor's reset until it waits for a key at its prompt."""
        return self.run(max_cycles)

    def start_basic(self) -> None:
        """Enter BASIC's cold start as monitor key 5 does, with a fresh transcript."""
        self.clear_transcript()
        self.jump(BASIC_COLD)

    def close(self) -> None:
        """Finish what is open: a cassette recording still to be written, the peripherals."""
        self.cassettes.close()
        for device in self.peripherals.values():
            close = getattr(device, "close", None)
            if close is not None:
                close()
