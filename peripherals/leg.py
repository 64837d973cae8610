"""A screw-jack leg: 32 screw turns per inch, from 15.5 in (retracted stop) to
25.5 in (extended stop), i.e. a stroke of 320 turns.

Position is an integer in motion units from the retracted stop, `units_per_turn`
to a turn, and a running motor moves the leg one unit per CPU cycle (so
units_per_turn is also the number of cycles a turn takes). A motor driven into a
mechanical stop stalls: the leg stays there and the encoder gives no pulses.
"""
from __future__ import annotations

import numpy as np

TURNS_PER_INCH = 32
MIN_LENGTH_IN = 15.5
MAX_LENGTH_IN = 25.5
STROKE_TURNS = round((MAX_LENGTH_IN - MIN_LENGTH_IN) * TURNS_PER_INCH)    # 320
COUNT_OFFSET = round(MIN_LENGTH_IN * TURNS_PER_INCH)                       # 496


def length_counts(lengths):
    """The counter value of legs of these lengths, as the program computes it: INT(32 x L) - 496
    (the encoder holes a leg has passed since the retracted stop). Scalars or arrays."""
    counts = np.floor(np.asarray(lengths, dtype=float) * TURNS_PER_INCH).astype(int) - COUNT_OFFSET
    return int(counts) if counts.ndim == 0 else counts


class Leg:
    def __init__(self, length_in: float, units_per_turn: int) -> None:
        if not MIN_LENGTH_IN <= length_in <= MAX_LENGTH_IN:
            raise ValueError(f"leg length {length_in} in outside {MIN_LENGTH_IN}..{MAX_LENGTH_IN} in")
        self.units_per_turn = units_per_turn
        self.max_position = STROKE_TURNS * units_per_turn
        self.position = round((length_in - MIN_LENGTH_IN) * TURNS_PER_INCH * units_per_turn)

    @property
    def turns(self) -> float:
        return self.position / self.units_per_turn

    @property
    def length_in(self) -> float:
        return MIN_LENGTH_IN + self.turns / TURNS_PER_INCH

    def stop_position(self, direction: int) -> int:
        """Where the mechanical stop lies in the given direction of travel."""
        return self.max_position if direction > 0 else 0

    def at_stop(self, direction: int) -> bool:
        return self.position == self.stop_position(direction)
