"""The `--report FILE.json`: the machine's end state, plus each peripheral's report keys at top level."""
from __future__ import annotations

import json


def machine_report(machine) -> dict:
    cpu = machine.cpu
    report = {
        "cycles": machine.cycles,
        "stop_reason": machine.stop_reason,
        "cpu": {"pc": cpu.pc, "a": cpu.a, "x": cpu.x, "y": cpu.y, "sp": cpu.sp, "p": cpu.p},
        "via": machine.user_via.state(),
        "display": machine.display.text,
        "printer": machine.printer.text().splitlines() or list(machine.hostport.printer.lines),
    }
    for device in machine.peripherals.values():
        report.update(device.report())
    return report


def write_report(path, machine) -> None:
    with open(path, "w", encoding="utf-8") as f:
        json.dump(machine_report(machine), f, indent=2, default=_plain)
        f.write("\n")


def _plain(value):
    """JSON for what json does not know (numpy numbers and arrays, sets, tuples)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    return str(value)
