"""What the interactive front ends show of a peripheral: taken from its `report()`.

The machine package knows no peripheral (tests/test_layers.py): a peripheral in
`machine.peripherals` gives a `report()` dict, and a `PeripheralView` says how to
show it: which list-valued keys are columns of a per-unit table (one row per
unit: the robot's six boards), which one is drawn as bars between two limits
(the legs' lengths), which booleans are flags, and names for the user VIA's
pins. Whoever builds the machine (the command line) passes the view; without
one, `default_view` shows every key of the report as it is.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Column:
    key: str                          # a list-valued key of report()
    heading: str
    width: int = 5
    marks: dict | None = None         # value -> what to show (e.g. a motor's direction)
    decimals: int = 2                 # for float values
    sep: str = " "                    # before it on the one-line status (after the unit's name: none)

    def text(self, value) -> str:
        if self.marks is not None and value in self.marks:
            return str(self.marks[value])
        if isinstance(value, float):
            return f"{value:.{self.decimals}f}"
        return str(value)


@dataclass(frozen=True)
class Gauge:
    column: Column
    low: float
    high: float
    unit: str = ""


@dataclass(frozen=True)
class PeripheralView:
    name: str                         # the key in machine.peripherals
    title: str
    unit_heading: str = "#"
    unit_names: tuple = ()            # a name per unit (default: its index)
    columns: tuple = ()               # Column, in the order shown
    gauge: Gauge | None = None
    flags: tuple = ()                 # (key, label) of boolean report values
    pin_labels: dict = field(default_factory=dict)   # "PB4" -> "movement complete" (user VIA)
    legend: str = ""                  # one line that says what the columns mean

    def units(self, report: dict) -> int:
        keys = [c.key for c in self.columns] + ([self.gauge.column.key] if self.gauge else [])
        return max((len(report.get(k, ())) for k in keys), default=0)

    def unit_name(self, k: int) -> str:
        return str(self.unit_names[k]) if k < len(self.unit_names) else str(k)


def default_view(name: str, report: dict) -> PeripheralView:
    """Every list-valued key a column, every boolean a flag."""
    columns = tuple(Column(key, key, max(5, len(key))) for key, value in report.items()
                    if isinstance(value, (list, tuple)))
    flags = tuple((key, key) for key, value in report.items() if isinstance(value, bool))
    return PeripheralView(name, name, columns=columns, flags=flags)


def views_for(machine, views=()) -> list[PeripheralView]:
    """The views of the machine's peripherals: the ones given, a default for the others."""
    given = {v.name: v for v in views}
    return [given.get(name) or default_view(name, device.report())
            for name, device in machine.peripherals.items() if hasattr(device, "report")]


def status_line(view: PeripheralView, report: dict, width: int) -> str:
    """One line of the peripheral's state that fits in width: the flags, then every unit
    with as many of its values as fit (the gauge's first, the columns in the view's order).
    What the values are is the view's legend (the front end shows it once)."""
    flags = " ".join(f"{label}={int(bool(report.get(key)))}" for key, label in view.flags)
    fields = ([view.gauge.column] if view.gauge else []) + list(view.columns)
    units = view.units(report)
    line = flags
    for n in range(len(fields), 0, -1):
        parts = []
        for k in range(units):
            text = f"{view.unit_name(k)}:"
            for i, column in enumerate(fields[:n]):
                values = report.get(column.key, ())
                if k < len(values):
                    text += ("" if i == 0 else column.sep) + column.text(values[k])
            parts.append(text)
        line = (flags + "  " if flags else "") + "  ".join(parts)
        if len(line) <= width:
            return line
    return line[:width]
