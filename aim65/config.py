"""What an AIM-65 is built from: RAM, the ROM in each socket, switches, attached devices.

A `MachineConfig` is plain data; `aim65.board.build` turns it into a running
machine (as a MAME driver's configuration does). Everything a command-line
option can change is here, so options become a config in one place
(`cli/options.py`) and no device model parses arguments.

ROMs are placed by socket name or by address:

| Socket | Range | On a real AIM-65 |
|---|---|---|
| Z26 | $B000-$BFFF | BASIC ROM 1 (R3225) |
| Z25 | $C000-$CFFF | BASIC ROM 2 (R3226) |
| Z24 | $D000-$DFFF | assembler (R3224), or a user EPROM |
| Z23 | $E000-$EFFF | monitor (R3223) |
| Z22 | $F000-$FFFF | monitor (R3222) |

and any whole number of pages in the expansion space $1000-$9FFF (the RM65 ROM
module sockets are at $4000-$7FFF) above the RAM.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

SOCKETS: dict[str, tuple[int, int]] = {
    "Z26": (0xB000, 0x1000),
    "Z25": (0xC000, 0x1000),
    "Z24": (0xD000, 0x1000),
    "Z23": (0xE000, 0x1000),
    "Z22": (0xF000, 0x1000),
}
BASIC_SOCKETS = ("Z26", "Z25")          # one 8 KiB BASIC image fills both
MONITOR_SOCKETS = ("Z23", "Z22")        # one 8 KiB monitor image fills both
EXPANSION = (0x1000, 0x9FFF)
MAX_RAM_KIB = 40
ENGINES = ("translate", "step")


TAPE_BUTTONS = ("play", "record")
BAUD_RANGE = (110, 9600)


class ConfigError(ValueError):
    """A configuration that cannot be built: the message is one line for the user."""


@dataclass(frozen=True)
class RomImage:
    """An image at an address; labels (name -> address) come with our own ROMs."""

    address: int
    data: bytes
    name: str = ""
    labels: dict = field(default_factory=dict, compare=False)

    @property
    def end(self) -> int:
        return self.address + len(self.data) - 1


@dataclass(frozen=True)
class TapeFile:
    """A WAV file in a cassette unit (1 or 2) with the recorder's PLAY or RECORD button down."""

    unit: int
    path: str
    button: str


@dataclass(frozen=True)
class MachineConfig:
    """An AIM-65's build: see the module docstring for sockets.

    roms: the images on the bus, in any order (checked by `validate`).
    monitor: "ours" places our monitor in Z23/Z22 unless a ROM already covers
      $E000-$FFFF; "none" leaves those sockets to `roms`.
    step: the RUN/STEP switch on STEP. tty: the KB/TTY switch on TTY.
    printer: the printer connected and switched on.
    peripherals: factories called with the built machine, each returning a
      device attached to it (the robot on the user VIA); each needs a `name`.
    engine: "translate" runs unchanging 6502 code as translated Python
      (`aim65/core/engine.py`), cycle for cycle the same machine as "step",
      which steps py65 one instruction at a time.
    tapes: WAV files in the cassette units (TapeFile); a unit without one is
      the ideal deck (`aim65/devices/cassette.py`). tape_rate, tape_bits: how
      recordings are written.
    teletype_baud: with tty, a teletype at this rate is attached to the TTY
      lines (`aim65/devices/teletype.py`, machine.teletype); None: no teletype.
    """

    ram_kib: int = 4
    roms: tuple[RomImage, ...] = ()
    monitor: str = "ours"
    step: bool = False
    tty: bool = False
    printer: bool = True
    peripherals: tuple = ()
    engine: str = "translate"
    tapes: tuple[TapeFile, ...] = ()
    tape_rate: int = 44_100
    tape_bits: int = 16
    teletype_baud: float | None = None

    def with_rom(self, where: str | int, data: bytes, name: str = "", labels=None) -> "MachineConfig":
        """This config with an image in a socket ("Z24"), a pair of sockets ("Z26+Z25" for
        an 8 KiB image) or at an address in the expansion space."""
        address = socket_address(where)
        rom = RomImage(address, bytes(data), name or str(where), dict(labels or {}))
        return replace(self, roms=self.roms + (rom,))

    def validate(self) -> None:
        """Raise ConfigError (one line) if the RAM size, a ROM's size or place, or an overlap is wrong."""
        if self.engine not in ENGINES:
            raise ConfigError(f"unknown engine {self.engine!r}: use {' or '.join(ENGINES)}")
        for tape in self.tapes:
            if tape.unit not in (1, 2) or tape.button not in TAPE_BUTTONS:
                raise ConfigError(f"a tape is in unit 1 or 2 with play or record, not {tape}")
        if len({tape.unit for tape in self.tapes}) != len(self.tapes):
            raise ConfigError("one WAV file per cassette unit")
        if self.tape_bits not in (8, 16) or not 8000 <= self.tape_rate <= 192_000:
            raise ConfigError(f"recordings are 8 or 16 bits at 8000..192000 Hz, not "
                              f"{self.tape_bits} bits at {self.tape_rate} Hz")
        if self.teletype_baud is not None and not BAUD_RANGE[0] <= self.teletype_baud <= BAUD_RANGE[1]:
            raise ConfigError(f"the teletype runs at {BAUD_RANGE[0]}..{BAUD_RANGE[1]} baud, "
                              f"not {self.teletype_baud:g}")
        if not 1 <= self.ram_kib <= MAX_RAM_KIB:
            raise ConfigError(f"RAM must be 1..{MAX_RAM_KIB} KiB, not {self.ram_kib}")
        ram_top = self.ram_kib * 1024
        placed: list[RomImage] = []
        for rom in self.roms:
            check_rom_place(rom, ram_top)
            for other in placed:
                if rom.address <= other.end and other.address <= rom.end:
                    raise ConfigError(f"{rom.name} (${rom.address:04X}-${rom.end:04X}) overlaps "
                                      f"{other.name} (${other.address:04X}-${other.end:04X})")
            placed.append(rom)


def socket_address(where: str | int) -> int:
    """The start address of a socket name, a pair of sockets, or an address ($4000, 0x4000, 16384)."""
    if isinstance(where, int):
        return where
    text = where.strip().upper()
    first = text.split("+")[0]
    if first in SOCKETS:
        return SOCKETS[first][0]
    try:
        if text.startswith("$"):
            return int(text[1:], 16)
        return int(text, 0)
    except ValueError:
        names = ", ".join(SOCKETS)
        raise ConfigError(f"unknown ROM socket {where!r}: use {names} or an address such as $4000") from None


def check_rom_place(rom: RomImage, ram_top: int) -> None:
    """A ROM must be whole pages, inside one socket range or in the expansion space above the RAM."""
    size = len(rom.data)
    if size == 0 or size & 0xFF:
        raise ConfigError(f"{rom.name}: {size} bytes is not a whole number of 256-byte pages")
    if rom.address & 0xFF:
        raise ConfigError(f"{rom.name}: ${rom.address:04X} is not at the start of a page")
    if rom.end > 0xFFFF:
        raise ConfigError(f"{rom.name}: {size} bytes at ${rom.address:04X} run past $FFFF")
    if rom.address >= 0xB000:
        start = 0xB000 + ((rom.address - 0xB000) // 0x1000) * 0x1000
        if rom.address != start or size % 0x1000:
            raise ConfigError(f"{rom.name}: the sockets at $B000-$FFFF take 4 KiB images "
                              f"(or 8 KiB for two), not {size} bytes at ${rom.address:04X}")
        return
    lo, hi = EXPANSION
    if rom.address < max(lo, ram_top) or rom.end > hi:
        raise ConfigError(f"{rom.name}: ${rom.address:04X}-${rom.end:04X} is not in the expansion "
                          f"space above the RAM (${max(lo, ram_top):04X}-${hi:04X})")
