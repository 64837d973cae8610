"""BASIC's page-zero map for the host side, read from its one home, basic/src/zeropage.oph.

Every `.alias NAME $XX` of the assembly source becomes `ADDRESS[NAME]` and a module
attribute, so the loader, the debugger's BASIC view and the test harnesses use the
genuine addresses the 6502 source uses (TXTTAB $73, VARTAB $75, CURLIN $81, TXTPTR
$C6, ...; BASIC reference section 4) without a second copy to keep in step.
"""
from __future__ import annotations

import re
from pathlib import Path

SOURCE = Path(__file__).resolve().parent / "src" / "zeropage.oph"
_ALIAS = re.compile(r"^\.alias\s+([A-Za-z_][A-Za-z0-9_]*)\s+(\$[0-9A-Fa-f]+|\d+)\b", re.M)


def _read(source: Path = SOURCE) -> dict[str, int]:
    values = {}
    for name, value in _ALIAS.findall(source.read_text()):
        values[name.upper()] = int(value[1:], 16) if value.startswith("$") else int(value)
    return values


ADDRESS: dict[str, int] = _read()
globals().update(ADDRESS)
