"""74LS85 4-bit magnitude comparator and the chain of four that compares the
16-bit register (A, desired length) with the 16-bit counter (B, actual length).

Outputs are (A>B, A=B, A<B) as levels 0/1. When the four bits are equal a stage
passes on its cascade inputs, following the data sheet's function table
(including its odd cases for several cascade inputs high at once). The least
significant stage of the chain has its cascade inputs wired to "equal".
"""
from __future__ import annotations

EQUAL_IN = (0, 1, 0)     # cascade inputs (I A>B, I A=B, I A<B) of the lowest stage


def compare4(a: int, b: int, cascade=EQUAL_IN) -> tuple[int, int, int]:
    a &= 0xF
    b &= 0xF
    if a > b:
        return (1, 0, 0)
    if a < b:
        return (0, 0, 1)
    gt_in, eq_in, lt_in = cascade
    if eq_in:
        return (0, 1, 0)
    if gt_in and lt_in:
        return (0, 0, 0)
    if not gt_in and not lt_in:
        return (1, 0, 1)
    return (1, 0, 0) if gt_in else (0, 0, 1)


def compare16(a: int, b: int) -> tuple[int, int, int]:
    """Four stages, least significant nibble first, each feeding the next."""
    result = EQUAL_IN
    for shift in (0, 4, 8, 12):
        result = compare4(a >> shift, b >> shift, result)
    return result
