"""Build our BASIC ROM ($B000-$CFFF) from basic/src with Ophis (cached)."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.rombuild import Rom, assemble

SRC = Path(__file__).resolve().parent / "src"
ORIGIN = 0xB000
SIZE = 0x3000   # TEMPORARY 12 KiB while the parts shrink to 8 KiB (see src/README.md)


@lru_cache(maxsize=1)
def basic_rom() -> Rom:
    return assemble(SRC, "basic.oph", ORIGIN, SIZE, "basic")


if __name__ == "__main__":
    rom = basic_rom()
    used = len(rom.image.rstrip(b"\x00"))
    print(f"BASIC ROM: {len(rom.image)} bytes at ${ORIGIN:04X}, {used} up to the last non-zero byte")
