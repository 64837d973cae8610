"""The CPU's /IRQ line: a wired-OR of every chip's interrupt output.

py65 has no IRQ line of its own (its irq() does nothing while I is set), so the
machine keeps the level here and re-asserts it while any source holds it low.
"""
from __future__ import annotations


class IrqLine:
    def __init__(self, scheduler=None) -> None:
        self._sources: set[str] = set()
        self.scheduler = scheduler

    def set(self, source: str, asserted: bool) -> None:
        before = bool(self._sources)
        if asserted:
            self._sources.add(source)
        else:
            self._sources.discard(source)
        if self._sources and not before and self.scheduler is not None:
            self.scheduler.wake()

    @property
    def asserted(self) -> bool:
        return bool(self._sources)

    @property
    def sources(self) -> frozenset:
        return frozenset(self._sources)
