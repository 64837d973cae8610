"""Emulated time: the CPU's cycle counter, timed events, and the run loop's deadline.

Devices never tick per instruction. They read `now` when the CPU touches them
and catch up lazily; when something must happen at a given cycle whether or not
the CPU looks (an interrupt, a leg reaching its target) they `schedule` it.
The run loop executes instructions until `deadline`, the earliest of the next
event, the caller's cycle limit, and any stop request, so a device can end the
current batch at once by calling `request_stop` or `wake`.
"""
from __future__ import annotations

import heapq
import itertools

NEVER = float("inf")


class Scheduler:
    def __init__(self) -> None:
        self.cpu = None            # set by the machine; must have .processorCycles
        self._heap: list = []
        self._seq = itertools.count()
        self._cancelled: set[int] = set()
        self.limit = NEVER         # the run loop's own stop point
        self.deadline = NEVER      # min(next event, limit); 0 forces the batch to end
        self.stop_reason: str | None = None

    @property
    def now(self) -> int:
        return self.cpu.processorCycles if self.cpu is not None else 0

    def schedule(self, when: int, callback) -> int:
        """Call callback(when) once the CPU has reached cycle `when`. Returns a token."""
        token = next(self._seq)
        heapq.heappush(self._heap, (when, token, callback))
        if when < self.deadline:
            self.deadline = when
        return token

    def cancel(self, token: int | None) -> None:
        if token is not None:
            self._cancelled.add(token)

    def next_event(self) -> float:
        heap = self._heap
        while heap and heap[0][1] in self._cancelled:
            self._cancelled.discard(heapq.heappop(heap)[1])
        return heap[0][0] if heap else NEVER

    def run_due(self) -> None:
        """Run every event due at or before now, then recompute the deadline."""
        now = self.now
        heap = self._heap
        while heap and heap[0][0] <= now:
            when, token, callback = heapq.heappop(heap)
            if token in self._cancelled:
                self._cancelled.discard(token)
                continue
            callback(when)
        self.refresh()

    def refresh(self) -> None:
        self.deadline = 0 if self.stop_reason else min(self.next_event(), self.limit)

    def request_stop(self, reason: str) -> None:
        """End the current batch and make the run loop return `reason`."""
        self.stop_reason = reason
        self.deadline = 0

    def wake(self) -> None:
        """End the current batch (e.g. the IRQ line changed) without stopping the run."""
        self.deadline = 0
