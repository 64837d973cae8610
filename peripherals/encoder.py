"""Position feedback (section 4-6): a shaft encoder disk with one hole, a lamp and
a phototransistor, shaped by a 74LS221 (Schmitt-trigger input + monostable) into
one clean pulse per screw turn for the counter's clock.

Positions are integers in motion units measured from the leg's retracted stop,
`units_per_turn` units to one turn of the screw. The hole passes the
phototransistor at every whole turn (0, 1, 2, ... turns from the retracted stop,
so a stop is also a hole position). A pulse comes when the moving shaft *reaches*
the next hole ahead of where it started; a shaft resting on a hole (the normal
state, since the motor stops on the pulse that makes A=B) must turn a whole turn
before its next pulse, in either direction.
"""
from __future__ import annotations


class Monostable74LS221:
    """Non-retriggerable one-shot: a trigger starts a pulse of `width` cycles;
    triggers that arrive while the output is high are ignored."""

    def __init__(self, width: int) -> None:
        self.width = width

    def shape(self, triggers) -> list[tuple[int, int]]:
        """(rise, fall) cycles of the output pulses for the given trigger cycles."""
        pulses: list[tuple[int, int]] = []
        busy_until = None
        for t in sorted(triggers):
            if busy_until is not None and t < busy_until:
                continue
            busy_until = t + self.width
            pulses.append((t, busy_until))
        return pulses


MONOSTABLE_WIDTH = 50        # cycles (50 us, an RC guess): far shorter than a screw turn


class ShaftEncoder:
    def __init__(self, units_per_turn: int, monostable_width: int = MONOSTABLE_WIDTH) -> None:
        self.units_per_turn = units_per_turn
        self.monostable = Monostable74LS221(monostable_width)
        # A turn shorter than the one-shot's pulse would lose pulses on the real board.
        # Such speeds are only a fast-forward for tests, so every turn still counts.
        self.realistic = units_per_turn > monostable_width

    def next_pulse(self, position: int, direction: int) -> int:
        """Position of the next hole strictly ahead of `position` in `direction` (+1/-1)."""
        u = self.units_per_turn
        if direction > 0:
            return (position // u + 1) * u
        return (-(-position // u) - 1) * u

    def pulses_between(self, start: int, end: int) -> int:
        """Number of pulses a shaft moving from start to end produces."""
        u = self.units_per_turn
        if end >= start:
            return end // u - start // u
        return -(-start // u) - (-(-end // u))
