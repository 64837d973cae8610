"""74LS138 3-to-8 line demultiplexer (Table IV-2): outputs active low.

On the controller mother board PB0-PB2 drive the select inputs A, B, C and the
enables are treated as permanently active (the thesis does not say where G1,
G2A and G2B go). Outputs Y0-Y5 reach the six controllers; Y6 and Y7 are unused,
so selecting 6 or 7 addresses nothing (the program's "select 7" idle state).
"""
from __future__ import annotations

ALL_HIGH = 0xFF


def outputs(select: int, g1: int = 1, g2a: int = 0, g2b: int = 0) -> int:
    """Levels of Y0-Y7 as a bit mask (bit n = level of Yn; 1 = high).

    select is the 3-bit value C B A. Enabled (G1 high, G2A and G2B low), the
    selected output is low and the other seven high; disabled, all are high.
    """
    if not g1 or g2a or g2b:
        return ALL_HIGH
    return ALL_HIGH & ~(1 << (select & 7))
