"""Build our BASIC ROM ($B000-$CFFF) from basic/src with Ophis (cached).

    python -m basic.build      # assemble, and print the size against the genuine 8 KiB
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.firmware.assemble import Rom, assemble

SRC = Path(__file__).resolve().parent / "src"
ORIGIN = 0xB000
SIZE = 0x2000   # the genuine ROM's 8 KiB, $B000-$CFFF


@lru_cache(maxsize=1)
def basic_rom() -> Rom:
    return assemble(SRC, "basic.oph", ORIGIN, SIZE, "basic")


def with_our_basic(config=None):
    """A MachineConfig (default: the default one) with our BASIC in sockets Z26+Z25."""
    from aim65.config import MachineConfig
    rom = basic_rom()
    return (config or MachineConfig()).with_rom("Z26+Z25", rom.image, "our BASIC", rom.labels)


if __name__ == "__main__":
    from basic.size import measure
    basic_rom()
    used = measure()[1]
    print(f"BASIC ROM: {used} bytes of code and data in {SIZE} ({SIZE - used} free)")
