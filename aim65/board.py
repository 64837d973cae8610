"""The AIM-65 board: its memory map as one table, and the wiring of every chip.

`MEMORY_MAP` is the single description of the address space: `build` maps the
bus from it, the debugger names addresses from it, and `docs/machine.md`'s map
is checked against it by a test. `build(machine, config)` creates every chip,
connects their pins as the board does, places the ROMs and attaches the
peripherals (as a MAME driver's machine configuration function does).

Pins (hardware reference sections 3-5, monitor reference Part B):
- user VIA (Z1): all its pins on the application connector, for peripherals;
- system VIA (Z32): PA0-PA7 and PB0-PB1 printer elements, PB2 TTY out, PB3 the
  KB/TTY switch (1 = KB), PB4/PB5 tape relays, PB6 TTY in (1 = idle), PB7 tape
  data; CA1 printer dot strobe, CA2 cassette direction, CB1 printer start,
  CB2 printer motor;
- RIOT (Z33): PA keyboard columns out, PB keyboard rows in;
- PIA (Z30): the five DL1416 display chips.
All interrupt outputs are wired together to the CPU's /IRQ.
"""
from __future__ import annotations

from dataclasses import dataclass

from aim65.config import MONITOR_SOCKETS, SOCKETS, MachineConfig, RomImage
from aim65.core.bus import Region
from aim65.firmware.entries import ENTRY_POINTS
from aim65.devices.cassette import CassetteDecks
from aim65.devices.display import Display
from aim65.devices.keyboard import Keyboard
from aim65.devices.pia6520 import PIA6520
from aim65.devices.printer_head import PrinterHead
from aim65.devices.riot6532 import RIOT6532
from aim65.devices.via6522 import VIA6522

SYSVIA_KB_SWITCH = 0x08        # PB3: 1 = keyboard, 0 = TTY
TAPE_READER = (ENTRY_POINTS["TAISET"], ENTRY_POINTS["OUTTTY"])   # the monitor's tape bit reader (B5)
SYSVIA_TTY_IDLE = 0x40         # PB6: the TTY line at rest


@dataclass(frozen=True)
class MapEntry:
    """One row of the memory map: start..end inclusive, what decodes there, the
    register mask of a mirrored chip (0 for memory)."""

    start: int
    end: int
    what: str
    description: str
    mirror: int = 0


MEMORY_MAP: tuple[MapEntry, ...] = (
    MapEntry(0x0000, 0x9FFF, "ram", "RAM from $0000 up to --ram KiB (1-40, default 4); open bus above"),
    MapEntry(0xA000, 0xA3FF, "user_via", "user 6522 VIA (Z1), 16 registers mirrored every 16 bytes", 0x0F),
    MapEntry(0xA400, 0xA47F, "riot_ram", "RIOT RAM: the monitor's variables (code runs here too)"),
    MapEntry(0xA480, 0xA49F, "riot", "RIOT registers: keyboard matrix, interval timer", 0x1F),
    MapEntry(0xA800, 0xABFF, "system_via", "system 6522 VIA (Z32): printer, TTY, cassette, KB/TTY switch",
             0x0F),
    MapEntry(0xAC00, 0xAFFF, "pia", "6520 PIA (Z30): the 20-character display, mirrored every 4 bytes", 0x03),
    MapEntry(0xB000, 0xBFFF, "Z26", "ROM socket Z26: BASIC ROM 1"),
    MapEntry(0xC000, 0xCFFF, "Z25", "ROM socket Z25: BASIC ROM 2"),
    MapEntry(0xD000, 0xDFFF, "Z24", "ROM socket Z24: the assembler"),
    MapEntry(0xE000, 0xEFFF, "Z23", "ROM socket Z23: monitor"),
    MapEntry(0xF000, 0xFFFF, "Z22", "ROM socket Z22: monitor"),
)
"""Everything not in the table is open bus: reads $FF, writes are lost."""


def entry_named(what: str) -> MapEntry:
    for entry in MEMORY_MAP:
        if entry.what == what:
            return entry
    raise KeyError(what)


def region_name(addr: int, ram_top: int) -> str:
    """What decodes at addr, for the debugger: a chip, a socket, RAM or open bus."""
    for entry in MEMORY_MAP:
        if entry.start <= addr <= entry.end:
            if entry.what == "ram" and addr >= ram_top:
                return "open bus"
            return entry.what
    return "open bus"


def build(machine, config: MachineConfig) -> None:
    """Create the chips of `config` on `machine`, wire them, map the bus, attach peripherals."""
    sched, irq, bus = machine.scheduler, machine.irq, machine.bus
    machine.user_via = VIA6522(sched, irq, name="user VIA")
    machine.system_via = VIA6522(sched, irq, name="system VIA")
    machine.riot = RIOT6532(sched, irq, name="RIOT")
    machine.pia = PIA6520(sched, irq, name="PIA")
    machine.keyboard = Keyboard(sched)
    machine.display = Display()
    devices = {"user_via": machine.user_via, "system_via": machine.system_via, "riot": machine.riot,
               "pia": machine.pia}

    ram_top = config.ram_kib * 1024
    for entry in MEMORY_MAP:
        if entry.what == "ram":
            bus.map(Region(0, ram_top - 1, "ram", "RAM"))
        elif entry.what == "riot_ram":
            bus.map(Region(entry.start, entry.end, "ram", "RIOT RAM"))
        elif entry.what in devices:
            bus.map(Region(entry.start, entry.end, "io", entry.what, devices[entry.what], entry.mirror))
    machine.roms = list(_roms(config))
    for rom in machine.roms:
        bus.map(Region(rom.address, rom.end, "rom", rom.name), rom.data)
        machine.labels.update(rom.labels)
    monitor_image = bytes(bus.ram[0xE000:0x10000])
    machine.printer = PrinterHead(machine.system_via, sched, monitor_image=monitor_image,
                                  powered=config.printer)
    # "the tape reader waits" = the CPU in the monitor's bit reader (TAISET..CKFREQ, $EDEA-$EEA7,
    # the same stretch in our ROM and the genuine one), not any other poll of port B (the TTY)
    def tape_reader_waits() -> bool:
        return TAPE_READER[0] <= machine.cpu.pc < TAPE_READER[1]
    machine.cassettes = CassetteDecks(machine.system_via, sched, reader_waiting=tape_reader_waits)
    for tape in config.tapes:
        if tape.button == "play":
            machine.cassettes.play_wav(tape.unit - 1, tape.path)
        else:
            machine.cassettes.record_wav(tape.unit - 1, tape.path, config.tape_rate, config.tape_bits)
    machine.teletype = None
    if config.tty and config.teletype_baud is not None:
        from aim65.devices.teletype import Teletype
        machine.teletype = Teletype(machine.system_via, sched, baud=config.teletype_baud, switch="TTY")

    set_switches(machine, kb=not config.tty)
    machine.keyboard.attach(machine.riot)
    machine.display.attach(machine.pia)
    for factory in config.peripherals:
        device = factory(machine)
        machine.peripherals[factory.name] = device


def set_switches(machine, kb: bool = True) -> None:
    """The system VIA's switch inputs: PB3 the KB/TTY switch, PB6 the idle TTY line (or, with a
    teletype attached, the line and the switch as the teletype drives them)."""
    teletype = getattr(machine, "teletype", None)
    if teletype is not None:
        teletype.drive_pins()
        return
    levels = (SYSVIA_KB_SWITCH if kb else 0) | SYSVIA_TTY_IDLE
    machine.system_via.set_input("B", SYSVIA_KB_SWITCH | SYSVIA_TTY_IDLE, levels)


def _roms(config: MachineConfig):
    """The config's ROMs, with our monitor added in Z23/Z22 unless told otherwise."""
    yield from config.roms
    if config.monitor == "none":
        return
    start = SOCKETS[MONITOR_SOCKETS[0]][0]
    if any(rom.address <= 0xFFFF and rom.end >= start for rom in config.roms):
        return
    from aim65.firmware.build import monitor_rom
    rom = monitor_rom()
    yield RomImage(start, bytes(rom.image), "monitor", dict(rom.labels))
