"""Build our AIM 65 monitor ROM ($E000-$FFFF) from aim65/firmware/monitor/*.oph with Ophis (cached).

    python -m aim65.firmware.build      # assemble, and print the ROM's size
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.firmware.assemble import Rom, assemble

SRC = Path(__file__).resolve().parent / "monitor"
ORIGIN = 0xE000
SIZE = 0x2000


@lru_cache(maxsize=1)
def monitor_rom() -> Rom:
    """The assembled monitor ROM and its label map."""
    return assemble(SRC, "monitor.oph", ORIGIN, SIZE, "monitor")


if __name__ == "__main__":
    rom = monitor_rom()
    print(f"monitor ROM: {len(rom.image)} bytes at ${ORIGIN:04X}")
