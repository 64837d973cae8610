"""What the Appendix A program computes and commands, modelled in Python.

`kinematics.py` holds the thesis's mathematics done right (Chapter III). This
module does the same computation the way the BASIC listings do it - their DATA
order, their defects and 3.14159 for pi - so an emulated run can be checked
against both: the listing model says what the program *should* have poked into
the registers, the reference says what the platform needed.

Arithmetic here is IEEE double; BASIC's 5-byte floats carry 32 mantissa bits, so
the two can disagree only where 32 x length lies within about 1e-6 of an integer.
`near_boundary` reports such legs.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

PI_PROGRAM = 3.14159

# Lines 1100-1150, in READ order: X1, Y1, Z1, X2, Y2, Z2 (the printed program
# treats the first triple as the moving point and the second as the fixed one).
DATA_ROWS = np.array([
    [9.5, -.75, 0, 1.78, -2.43, 0],
    [-4.1, -8.6, 0, 1.22, -2.76, 0],
    [-5.4, -7.85, 0, -3.0, -.328, 0],
    [-5.4, 7.85, 0, -3.0, .328, 0],
    [-4.1, 8.6, 0, 1.22, 2.76, 0],
    [9.5, .75, 0, 1.78, 2.43, 0],
])

LISTINGS = ("printed", "corrected")
LOW, HIGH = 496, 816              # line 340: 15.5 in and 25.5 in times 32
MESSAGE_DONE = "MOVEMENT COMPLETE"
MESSAGE_INFEASIBLE = "INFEASIBLE SOLUTION, TRY AGAIN"
MESSAGE_FC = "?FC ERROR IN  520"


def _check(listing: str) -> None:
    if listing not in LISTINGS:
        raise ValueError(f"unknown listing {listing!r} (choose printed or corrected)")


def listing_lengths(poses, listing: str = "printed") -> np.ndarray:
    """Leg lengths in inches as lines 40-330 compute them, for poses (..., 6).

    Returns an array (..., 6) for all six DATA rows (the printed program only
    reaches the first five).
    """
    _check(listing)
    p = np.asarray(poses, dtype=float)
    x0, y0, z0 = p[..., 0:1], p[..., 1:2], p[..., 2:3]
    r1, r2, r3 = (p[..., i:i + 1] / 180 * PI_PROGRAM for i in (3, 4, 5))
    s1, s2, s3 = np.sin(r1), np.sin(r2), np.sin(r3)
    c1, c2, c3 = np.cos(r1), np.cos(r2), np.cos(r3)
    t1, t2, t3, t4 = c1 * c3, s1 * c2 * s3, c1 * s3, s1 * c2 * c3
    t5, t6, t7, t8, t9 = s1 * s2, s1 * c3, c1 * c2 * s3, s1 * s3, c1 * c2 * c3
    ta, tb, tc, td = c1 * s2, s2 * s3, s2 * c3, c2
    rows = DATA_ROWS
    if listing == "printed":
        mx, my, mz, fx, fy, fz = (rows[:, i] for i in range(6))
        xoff = y0                      # line 270 adds Y0 (defect 1)
    else:
        fx, fy, fz, mx, my, mz = (rows[:, i] for i in range(6))   # line 265 reads the base point first
        xoff = x0
    x3 = mx * (t1 - t2) - my * (t3 + t4) + mz * t5 + xoff
    y3 = mx * (t6 + t7) - my * (t8 - t9) - mz * ta + y0
    z3 = mx * tb + my * tc + mz * td + z0
    s = x3 - fx
    o = y3 - (fz if listing == "printed" else fy)   # line 310 subtracts Z2 (defect 2)
    r = z3 - fz
    return np.sqrt(s * s + o * o + r * r)


def listing_counts(poses, listing: str = "printed") -> np.ndarray:
    """D(K) = INT(32 * length) of line 330, as integers."""
    return np.floor(32 * listing_lengths(poses, listing)).astype(int)


def near_boundary(poses, listing: str = "printed", tol: float = 1e-6) -> np.ndarray:
    """True where 32 x length is within tol of an integer (BASIC may floor the other way)."""
    x = 32 * listing_lengths(poses, listing)
    return np.abs(x - np.round(x)) < tol


@dataclass
class ListingRun:
    """The effect of one pose typed at line 20."""

    listing: str
    pose: tuple
    counts: list                      # D(K) for the legs the program reached
    loads: list = field(default_factory=list)   # (K, value) in the order the registers latch
    registers: list = field(default_factory=list)
    message: str = ""
    data_lines: int = 0               # PA low byte + PB6/PB7 left on the data lines


def run_listing(pose, listing: str = "printed", registers=None) -> ListingRun:
    """Follow lines 260-1000 for one pose: which registers latch what, and what is printed.

    `registers` is the content before the pose (power-up state or the last pose's).
    The data lines are modelled as the program leaves them: PA = last POKE 40961,
    PB6/PB7 from the last POKE 40960.
    """
    _check(listing)
    regs = list(registers) if registers is not None else [0] * 6
    counts = [int(c) for c in listing_counts(np.asarray(pose, float), listing)]
    run = ListingRun(listing, tuple(pose), [], registers=regs)
    last_leg = 4 if listing == "printed" else 5          # line 910: K < 5 (defect 3) or K < 6
    pa = 0
    for k in range(last_leg + 1):
        d = counts[k]
        run.counts.append(d)
        if d > HIGH or d < LOW:
            run.message = MESSAGE_INFEASIBLE                # earlier legs stay loaded (defect 6)
            return run
        n = d - LOW
        if listing == "printed":
            low_branch = (0 < n < 255) or not (256 < n < 320)   # 0, 255, 256, 320 fall through (defect 4)
        else:
            low_branch = n < 256
        if low_branch:
            if n > 255:
                run.message = MESSAGE_FC                    # POKE 40961,256 or 320
                return run
            pa, value = n, n
        else:
            pa, value = n - 256, n                           # PB6 carries 2^8
        regs[k] = value
        run.loads.append((k, value))
    if listing == "printed":
        regs[0] = pa                                         # line 930 re-selects controller 0 (defect 5)
        run.loads.append((0, pa))
    run.data_lines = pa
    run.message = MESSAGE_DONE
    return run
