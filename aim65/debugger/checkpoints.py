"""What stops a run: checkpoints on addresses, events of peripherals, BASIC lines.

Three record kinds share one numbering, one hit/ignore rule and one condition language:

- `Checkpoint` (as VICE's monitor has them): an address range with exec, load and
  store flags. A breakpoint is an exec checkpoint, a watch a load and/or store one.
  A checkpoint on a chip register covers the chip's whole range and matches the
  register offset under the chip's mirror mask (every mirror of the VIA's ORB).
- `EventPoint`: an event a peripheral reports to its listeners (the robot's
  register "load" and "pb4" change), by kind, from any peripheral or one named.
- `LinePoint`: a BASIC line starting.

A point hits when it is enabled and its condition holds; it stops the run once the
hits it was told to ignore have passed (`count N` = stop from the N-th hit on).
"""
from __future__ import annotations

from dataclasses import dataclass

from aim65.debugger.expressions import Context, Expression


@dataclass
class Point:
    id: int
    condition: Expression | None = None
    ignore: int = 0               # hits still to pass by without stopping
    hits: int = 0
    enabled: bool = True

    def hit(self, ctx: Context) -> bool:
        """Count a hit if enabled and the condition holds; True if the run must stop."""
        if not self.enabled:
            return False
        if self.condition is not None and not _truth(self.condition.evaluate(ctx)):
            return False
        self.hits += 1
        if self.ignore > 0:
            self.ignore -= 1
            return False
        return True

    def _tail(self) -> str:
        text = f" if {self.condition}" if self.condition is not None else ""
        text += f" ignore {self.ignore}" if self.ignore else ""
        text += f"  hits={self.hits}"
        return text + ("" if self.enabled else " [disabled]")


def _truth(v) -> bool:
    return v != "" if isinstance(v, str) else v != 0


@dataclass
class Checkpoint(Point):
    start: int = 0
    end: int = 0
    exec: bool = False
    load: bool = False
    store: bool = False
    register: int | None = None    # a chip register offset, matched under `mask`
    mask: int = 0
    where: str = ""                # how to name the place: a label, "user_via ORB"

    def covers(self, addr: int) -> bool:
        if not self.start <= addr <= self.end:
            return False
        return self.register is None or ((addr - self.start) & self.mask) == self.register

    @property
    def operations(self) -> str:
        ops = [name for name, on in (("exec", self.exec), ("load", self.load), ("store", self.store)) if on]
        return "/".join(ops)

    def describe(self) -> str:
        if self.register is not None:
            place = f"{self.where} (${self.start + self.register:04X})"
        else:
            place = f"${self.start:04X}" + (f"-${self.end:04X}" if self.end != self.start else "")
            place += f" ({self.where})" if self.where else ""
        kind = "break" if self.exec and not (self.load or self.store) else f"watch {self.operations}"
        return f"#{self.id} {kind} {place}{self._tail()}"


@dataclass
class EventPoint(Point):
    kind: str = ""
    device: str | None = None      # a name in machine.peripherals, None = any

    def matches(self, device: str, kind: str) -> bool:
        return self.enabled and kind == self.kind and self.device in (None, device)

    def describe(self) -> str:
        source = f" from {self.device}" if self.device else ""
        return f"#{self.id} catch {self.kind}{source}{self._tail()}"


@dataclass
class LinePoint(Point):
    line: int = 0

    def describe(self) -> str:
        return f"#{self.id} bline {self.line}{self._tail()}"


class PointTable:
    """The points, numbered from 1 in the order they were made."""

    def __init__(self) -> None:
        self._points: dict[int, Point] = {}
        self._next = 1

    def new_id(self) -> int:
        ident, self._next = self._next, self._next + 1
        return ident

    def add(self, point: Point) -> Point:
        self._points[point.id] = point
        return point

    def get(self, ident: int) -> Point:
        if ident not in self._points:
            raise ValueError(f"no breakpoint, watch or catch #{ident}")
        return self._points[ident]

    def remove(self, ident: int) -> Point:
        point = self.get(ident)
        del self._points[ident]
        return point

    def __iter__(self):
        return iter(list(self._points.values()))

    def __len__(self) -> int:
        return len(self._points)

    def of(self, kind: type) -> list:
        return [p for p in self._points.values() if isinstance(p, kind)]
