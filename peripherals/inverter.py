"""One gate of a 74LS04 hex inverter: it turns each demultiplexer output (active
low) into a register clock that rises when that controller is selected."""
from __future__ import annotations


def invert(level: int) -> int:
    return 0 if level else 1
