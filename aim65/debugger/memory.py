"""Memory as the debugger shows and changes it: dumps without side effects, fills,
and what decodes at an address (from the board's memory map)."""
from __future__ import annotations

from aim65 import board


def dump(peek, start: int, count: int) -> list[str]:
    """Rows of 16 bytes: address, hex bytes, the printable characters."""
    out = []
    for row in range(start, start + count, 16):
        data = [peek((row + i) & 0xFFFF) for i in range(min(16, start + count - row))]
        text = "".join(chr(b) if 32 <= b < 127 else "." for b in data)
        out.append(f"{row & 0xFFFF:04X}  {' '.join(f'{b:02X}' for b in data):<47}  {text}")
    return out


def fill(poke, start: int, count: int, pattern: list[int]) -> None:
    for i in range(count):
        poke((start + i) & 0xFFFF, pattern[i % len(pattern)])


def region_name(machine, addr: int) -> str:
    """What decodes at addr: a chip, a ROM socket, RAM or open bus (`aim65.board.MEMORY_MAP`)."""
    return board.region_name(addr & 0xFFFF, machine.ram_kib * 1024)


def chip_range(what: str) -> tuple[int, int, int]:
    """(start, end, register mask) of a chip in the memory map, e.g. "user_via"."""
    entry = board.entry_named(what)
    return entry.start, entry.end, entry.mirror
