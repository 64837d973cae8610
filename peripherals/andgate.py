"""The AND of the six comparators' A=B outputs: "movement complete" on PB4
(section 5-2, Figure 4-5). High only when every leg has reached its register."""
from __future__ import annotations

from collections.abc import Iterable


def and_all(levels: Iterable[int]) -> int:
    return 1 if all(levels) else 0
