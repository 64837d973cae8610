"""Build our BASIC ROM ($B000-$CFFF) from basic/src with Ophis (cached).

    python -m basic.build      # assemble, and print the size against the 8 KiB budget
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.rombuild import Rom, assemble

SRC = Path(__file__).resolve().parent / "src"
ORIGIN = 0xB000
SIZE = 0x3000   # TEMPORARY 12 KiB while the parts shrink to 8 KiB (see src/README.md)
FINAL_SIZE = 0x2000


@lru_cache(maxsize=1)
def basic_rom() -> Rom:
    return assemble(SRC, "basic.oph", ORIGIN, SIZE, "basic")


LEAD_NOTE = """\
NOTE FROM THE LEAD (all BASIC parts): conformance passes; two goals remain.
 1. SIZE: the ROM must fit 8 KiB ($B000-$CFFF). Run `python -m basic.size` and get
    your part within its budget in basic/src/README.md ("Size budget").
 2. SPEED: `python benchmarks/basic_cycles.py` must show every ratio <= 1.0
    (at 20:20: BM1 1.16, BM3 1.46, BM4 1.39, BM5 1.36, BM6 1.28, BM7 1.12, BM8 1.37).
    The float core (FMULT/FDIVT/FADDT, normalise, MOVFM/MOVMF), the statement
    loop/CHRGET/NEXT and PTRGET/FIN of constants are the hot paths.
 Keep every conformance case passing (`python -m basic.conformance --machine`)."""


def lead_note() -> str:
    """The note, plus the open items other engineers have filed for the parts' owners."""
    text = LEAD_NOTE
    for name, what in (("KNOWN_BUGS.md", "open BASIC bugs found by QA (fix those in your part)"),
                       ("PERFORMANCE.md", "where the benchmark cycles go (profile of BM1-BM8)")):
        path = SRC / name
        if path.exists():
            text += f"\n {what}: basic/src/{name}"
    return text


if __name__ == "__main__":
    rom = basic_rom()
    used = len(rom.image.rstrip(b"\x00"))
    state = "fits" if used <= FINAL_SIZE else f"OVER the 8 KiB ROM by {used - FINAL_SIZE} bytes"
    print(f"BASIC ROM: {used} bytes used of {FINAL_SIZE} ({state})")
    print(lead_note())
