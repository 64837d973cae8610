"""74LS273 octal D flip-flop with clear, and the pair of them that forms one
controller's 16-bit desired-length register (section 4-3).

Data are taken only on the positive-going edge of the clock (pin 11); /CLR low
forces every Q low whatever the clock does. On the board only ten of the sixteen
D inputs are fed (PA0-PA7, PB6-PB7); we take the other six as tied low.
"""
from __future__ import annotations


class LS273:
    """Eight D flip-flops sharing a clock and an active-low clear."""

    def __init__(self, q: int = 0, clock: int = 0) -> None:
        self.q = q & 0xFF
        self._clock = 1 if clock else 0

    def clock(self, level: int, d: int) -> bool:
        """Set the clock input to `level` with data `d` on D1-D8.

        Returns True when this was a rising edge and the data were taken.
        """
        rising = bool(level) and not self._clock
        self._clock = 1 if level else 0
        if rising:
            self.q = d & 0xFF
        return rising

    def clear(self) -> None:
        """A low pulse on /CLR."""
        self.q = 0


class RegisterPair:
    """Two 74LS273 with common clock and clear: a 16-bit register."""

    def __init__(self, value: int = 0, clock: int = 0) -> None:
        self.low = LS273(value, clock)
        self.high = LS273(value >> 8, clock)

    @property
    def value(self) -> int:
        return self.high.q << 8 | self.low.q

    def clock(self, level: int, d: int) -> bool:
        self.high.clock(level, d >> 8)
        return self.low.clock(level, d)

    def clear(self) -> None:
        self.low.clear()
        self.high.clear()
