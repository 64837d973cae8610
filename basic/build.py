"""Build our BASIC ROM ($B000-$CFFF) from basic/src with Ophis (cached).

    python -m basic.build      # assemble, and print the size against the 8 KiB budget
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from aim65.rombuild import Rom, assemble

SRC = Path(__file__).resolve().parent / "src"
ORIGIN = 0xB000
SIZE = 0x3000   # our ROM is still over 8 KiB: it runs on into $D000 (see src/README.md)
FINAL_SIZE = 0x2000


@lru_cache(maxsize=1)
def basic_rom() -> Rom:
    return assemble(SRC, "basic.oph", ORIGIN, SIZE, "basic")


LEAD_NOTE = """\
NOTE FROM THE LEAD (21:10, all BASIC parts): conformance passes and SPEED IS MET
(every benchmarks/basic_cycles.py ratio <= 1.0: keep it so). ONE GOAL REMAINS:
 SIZE: the ROM must fit 8 KiB ($B000-$CFFF); at 21:10 it is about 900 bytes over.
 Every part cuts what it can (`python -m basic.size`): cold code first (errors,
 dialogues, FOUT, conversions, DEF/FN, INPUT, arrays, constants), shared tails,
 table-driven code; the hot paths stay as fast. Keep every conformance case
 passing (`python -m basic.conformance --machine`) and every test green."""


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
