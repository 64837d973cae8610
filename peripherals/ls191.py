"""74LS191 synchronous 4-bit up/down counter and the chain of four that holds one
controller's actual leg length (section 4-4, Table IV-3).

Pins modelled: CLK (counts on its low-to-high transition), /CTEN (low enables),
D/U (low counts up, high counts down), /LOAD (asynchronous parallel load) and the
MAX/MIN output (high at 15 counting up, at 0 counting down). The chain is cascaded
synchronously: one common clock, and each stage is enabled only while every lower
stage shows MAX/MIN, so the sixteen bits count as one binary number.

On the board D/U comes from A>B through an inverter (A>B high: count up) and the
count is inhibited while A=B (Figure 4-7); the clock is the shaped encoder pulse.
"""
from __future__ import annotations


class LS191:
    def __init__(self, value: int = 0) -> None:
        self.q = value & 0xF

    def max_min(self, down: int) -> int:
        return 1 if self.q == (0 if down else 15) else 0

    def count(self, down: int) -> None:
        """One enabled rising clock edge."""
        self.q = (self.q + (-1 if down else 1)) & 0xF

    def load(self, value: int) -> None:
        self.q = value & 0xF


class CounterChain:
    """Four LS191 with a common clock: a 16-bit up/down counter."""

    def __init__(self, value: int = 0) -> None:
        self.stages = [LS191() for _ in range(4)]
        self.load(value)
        self._clock = 0

    @property
    def value(self) -> int:
        return sum(stage.q << (4 * i) for i, stage in enumerate(self.stages))

    def load(self, value: int) -> None:
        """/LOAD low on all four stages with `value` on the data inputs."""
        for i, stage in enumerate(self.stages):
            stage.load(value >> (4 * i))

    def clock(self, level: int, down: int, enable_n: int = 0) -> bool:
        """Set the common clock to `level`; returns True if a count happened."""
        rising = bool(level) and not self._clock
        self._clock = 1 if level else 0
        if not rising or enable_n:
            return False
        # Synchronous: every enable is decided from the state before the edge.
        enabled = []
        carry = 1
        for stage in self.stages:
            enabled.append(carry)
            carry = carry and stage.max_min(down)
        for stage, on in zip(self.stages, enabled):
            if on:
                stage.count(down)
        return True

    def pulse(self, down: int, enable_n: int = 0) -> bool:
        """One complete clock pulse (low, then high), as the monostable delivers it."""
        self.clock(0, down, enable_n)
        return self.clock(1, down, enable_n)
