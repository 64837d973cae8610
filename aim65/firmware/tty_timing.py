"""The AIM's TTY timing as the monitor's routines make it (monitor reference B6).

The bit time is the T2 count in CNTH30/CNTL30 that BAUD measures at reset from the
first start bit; every TTY routine adds its own loop to it. The figures below are
measured on our ROM (tests/test_tty_timing.py), whose routines reproduce the genuine
timing as B6 gives it (the measurement and its quirk, output bits about count + 70,
input read right up to 2400 baud at the nominal rate):

- BAUD: count = the start bit's length + about 4 (its two polling loops) - 44, the
  44 taken from the low byte only: when the low byte is below 44 the count is 256
  too large (300 baud: $0D05 + 4 = $0D09 gives $0DDD, not $0CDD).
- GETTTY: after the start edge it waits about 1.5 counts + 95 cycles, then samples
  PB6 once every count + 52 to 58 cycles (DELAY's T2 run, its polling loop, the
  sample and shift; the 7-cycle polling loops make the figure depend on the count).
  A terminal whose bit time is count + 56 has every sample within about 25 cycles
  of its bit's middle.
- OUTTTY: each bit lasts count + 66 to 74 cycles, about count + 70.

So at 9600 baud (a count of about 61) the AIM reads a terminal right at about 8500
baud and sends at about 7600.
"""
from __future__ import annotations

from aim65.firmware.entries import MONITOR_RAM

CPU_HZ = 1_000_000
CNTH30, CNTL30 = MONITOR_RAM["CNTH30"], MONITOR_RAM["CNTL30"]
MEASURE_EXTRA = 4 - 44      # BAUD's count = start-bit cycles + this (when the quirk does not strike)
INPUT_BIT_EXTRA = 56        # a terminal bit of count + this is sampled by GETTTY nearest its middle
OUTPUT_BIT_EXTRA = 70       # OUTTTY's bits last about count + this many cycles


def measured_count(baud: float) -> int:
    """CNTH30/CNTL30 as BAUD leaves them for a start bit at `baud`, without its quirk."""
    return round(CPU_HZ / baud) + MEASURE_EXTRA


def quirk_strikes(baud: float) -> bool:
    """Whether BAUD's low-byte subtraction makes the count 256 too large at `baud`
    (the raw count's low byte below 44; a read straddling a wrap, which cancels the
    error, needs the low byte within a few cycles of 0 and is not counted here)."""
    return (round(CPU_HZ / baud) + MEASURE_EXTRA + 44) & 0xFF < 44


def stored_count(peek) -> int:
    """The count in CNTH30/CNTL30; peek(addr) reads a byte (machine.peek)."""
    return peek(CNTH30) << 8 | peek(CNTL30)


def input_bit_cycles(count: int) -> int:
    """The bit time GETTTY samples at for a count: a terminal with this bit time is read right."""
    return count + INPUT_BIT_EXTRA


def output_bit_cycles(count: int) -> int:
    """The length of OUTTTY's bits for a count."""
    return count + OUTPUT_BIT_EXTRA
