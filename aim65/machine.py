"""The whole AIM-65: CPU, bus, chips, firmware, keyboard, display, printer and host port.

Wiring (docs/machine.md): user VIA at $A000 (mirrored to $A3FF), RIOT RAM and
I/O at $A400-$A49F with the keyboard on its ports, the host port at $A7F0, the
system VIA at $A800 (PB3 and PB6 pulled high: keyboard selected, TTY idle), the
display PIA at $AC00 (mirrored to $AFFF), BASIC at $B000 and the monitor at
$E000, both write-protected. Every chip's interrupt output goes to one IRQ line.

The run loop is py65's `MPU.step` inlined with locals: it executes instructions
until the scheduler's deadline (next event, cycle limit or a stop request), runs
the due events, and repeats. While the IRQ line is asserted, or breakpoints are
set, it goes one instruction at a time through `_step_one`, which `step()` uses
too, so single-stepping reaches the same state at the same cycle as `run()`.
"""
from __future__ import annotations

from py65.devices.mpu6502 import MPU

from aim65.bus import Bus
from aim65.cpu import CPU
from aim65.display import Display
from aim65.hostport import BASE as HOSTPORT_BASE
from aim65.hostport import HostPort
from aim65.irq import IrqLine
from aim65.keyboard import Keyboard
from aim65.printer import Printer
from aim65.scheduler import NEVER, Scheduler
from aim65.tape import TapeDeck
from aim65.pia6520 import PIA6520
from aim65.riot6532 import RIOT6532
from aim65.via6522 import VIA6522

BASIC_ORIGIN, BASIC_SIZE = 0xB000, 0x2000
MONITOR_ORIGIN, MONITOR_SIZE = 0xE000, 0x2000
BASIC_COLD = 0xB000
RESET_VECTOR = 0xFFFC
RIOT_END = 0xA4A0
SYSVIA_PULLUPS = 0x48                    # PB3 = keyboard, PB6 = TTY idle
FLAG_I, FLAG_D = 0x04, 0x08


def _own_basic():
    from basic.build import basic_rom
    return basic_rom()


def _own_monitor():
    from aim65.firmware.build import monitor_rom
    return monitor_rom()


def _image_and_labels(rom) -> tuple[bytes, dict[str, int]]:
    if isinstance(rom, (bytes, bytearray)):
        return bytes(rom), {}
    return bytes(rom.image), dict(rom.labels)


class Machine:
    """An AIM-65. `basic_rom`/`monitor_rom`: an aim65.rombuild.Rom or raw bytes; None = ours."""

    def __init__(self, ram_kib: int = 4, basic_rom=None, monitor_rom=None, printer_path=None,
                 tape_dir=".", hold_cycles: int | None = None) -> None:
        self.scheduler = Scheduler()
        self.irq = IrqLine(self.scheduler)
        self.bus = Bus(ram_kib)
        self.ram_kib = ram_kib
        self.cpu = CPU(self.bus)
        self.scheduler.cpu = self.cpu
        self.breakpoints: set[int] = set()
        self.stop_reason: str | None = None

        self.user_via = VIA6522(self.scheduler, self.irq, name="user VIA")
        self.system_via = VIA6522(self.scheduler, self.irq, name="system VIA")
        self.riot = RIOT6532(self.scheduler, self.irq, name="RIOT")
        self.pia = PIA6520(self.scheduler, self.irq, name="PIA")
        self.keyboard = Keyboard(self.scheduler) if hold_cycles is None \
            else Keyboard(self.scheduler, hold_cycles)
        self.display = Display()
        self.printer = Printer(printer_path)
        self.hostport = HostPort(self.printer, TapeDeck(tape_dir), self.keyboard)
        self._wire()

        self.labels: dict[str, int] = {}
        basic = _own_basic() if basic_rom is None else basic_rom
        monitor = _own_monitor() if monitor_rom is None else monitor_rom
        for origin, size, rom, what in ((BASIC_ORIGIN, BASIC_SIZE, basic, "BASIC"),
                                        (MONITOR_ORIGIN, MONITOR_SIZE, monitor, "monitor")):
            image, labels = _image_and_labels(rom)
            if len(image) != size:
                raise ValueError(f"{what} ROM must be {size} bytes, not {len(image)}")
            self.bus.map_rom(origin, image)
            self.labels.update(labels)
        self.basic_labels = _image_and_labels(basic)[1]
        self.monitor_labels = _image_and_labels(monitor)[1]
        self.reset()

    # -- construction -----------------------------------------------------

    def _wire(self) -> None:
        bus = self.bus
        bus.map_device(0xA0, 0xA4, self.user_via.read, self.user_via.write, self.user_via)
        riot, host = self.riot, self.hostport

        def riot_page_read(addr):
            return riot.read(addr) if addr < RIOT_END else addr >> 8

        def riot_page_write(addr, value):
            if addr < RIOT_END:
                riot.write(addr, value)

        def host_page_read(addr):
            return host.read(addr) if addr >= HOSTPORT_BASE else addr >> 8

        def host_page_write(addr, value):
            if addr >= HOSTPORT_BASE:
                host.write(addr, value)

        bus.map_device(0xA4, 0xA5, riot_page_read, riot_page_write, riot)
        bus.map_device(0xA7, 0xA8, host_page_read, host_page_write, host)
        bus.map_device(0xA8, 0xAC, self.system_via.read, self.system_via.write, self.system_via)
        bus.map_device(0xAC, 0xB0, self.pia.read, self.pia.write, self.pia)
        self.system_via.set_input("B", SYSVIA_PULLUPS, SYSVIA_PULLUPS)
        self.keyboard.attach(self.riot)
        self.display.attach(self.pia)

    # -- state ------------------------------------------------------------

    @property
    def cycles(self) -> int:
        return self.cpu.processorCycles

    @property
    def transcript(self) -> str:
        """The terminal stream so far, in the conformance format."""
        return self.hostport.transcript

    def clear_transcript(self) -> None:
        self.hostport.clear_transcript()

    def peek(self, addr: int) -> int:
        return self.bus.peek(addr)

    def poke(self, addr: int, value: int) -> None:
        self.bus.poke(addr, value)

    def reset(self) -> None:
        """The RESET line: chips to their reset state, the CPU through the reset vector."""
        for chip in (self.user_via, self.system_via, self.riot, self.pia):
            chip.reset()
        self.system_via.set_input("B", SYSVIA_PULLUPS, SYSVIA_PULLUPS)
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

    # -- running ----------------------------------------------------------

    def run(self, max_cycles: int | None = None) -> str:
        """Run until something stops the machine; max_cycles counts from now.

        Returns the reason: "keywait" (the keyboard's queue is empty at an idle
        poll), "limit" (max_cycles reached), "breakpoint" (PC in self.breakpoints),
        or whatever a device passed to scheduler.request_stop.
        """
        sched, cpu = self.scheduler, self.cpu
        cpu.set_plain_access(self.bus.low_pages_hooked())
        sched.stop_reason = None
        sched.limit = NEVER if max_cycles is None else cpu.processorCycles + max_cycles
        sched.refresh()
        irq_sources = self.irq._sources      # the line's live set: non-empty while asserted
        breakpoints = self.breakpoints
        readers, ram = self.bus.readers, self.bus.ram
        instruct, cycletime, extracycles = cpu.instruct, cpu.cycletime, cpu.extracycles
        step_one = self._step_one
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
            # the inlined step loop (py65 MPU.step with locals)
            cycles = cpu.processorCycles
            while cycles < sched.deadline:
                pc = cpu.pc
                rd = readers[pc >> 8]
                op = ram[pc] if rd is None else rd(pc)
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
        rd = self.bus.readers[pc >> 8]
        op = self.bus.ram[pc] if rd is None else rd(pc)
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
        self.hostport.tape.close()
        self.printer.close()
