"""`--load PROG.bas`: place a program in memory as BASIC would have stored it.

basic/tokenizer.py enters the lines as BASIC's main loop would (line editor,
crunch, replace/delete by number) and lays them out from TXTTAB with links and
the final 00 00. Here that image goes into RAM and VARTAB = ARYTAB = STREND are
set just past it (no variables). Only the genuine zero-page pointers are used
(TXTTAB $73, VARTAB $75, ARYTAB $77, STREND $79, MEMSIZ $7F read for the room
check), so this works with a genuine BASIC ROM as well as ours.
"""
from __future__ import annotations

from basic.zeropage import ARYTAB, MEMSIZ, STREND, TXTTAB, VARTAB

DEFAULT_TXTTAB = 0x0212


class LoadError(ValueError):
    pass


def _tokenizer():
    try:
        from basic import tokenizer
    except ImportError:
        raise LoadError("the BASIC tokenizer (basic/tokenizer.py) is not available") from None
    return tokenizer


def as_typed(source: str) -> str:
    """A program as it would have been typed at the AIM, whose keyboard types capitals:
    lowercase letters become capitals, except inside double quotes and in the rest of a
    line after REM (a string and a remark are kept as written). Keywords written in
    lowercase are so recognised."""
    lines = []
    for line in source.split("\n"):
        out, quoted = [], False
        for i, ch in enumerate(line):
            if ch == '"':
                quoted = not quoted
            if not quoted and "".join(out[-3:]) == "REM":
                out.append(line[i:])
                break
            out.append(ch if quoted else ch.upper())
        lines.append("".join(out))
    return "\n".join(lines)


def build_image(source: str, txttab: int = DEFAULT_TXTTAB, memsiz: int | None = None):
    """The tokenizer's ProgramImage of source (as typed: `as_typed`); LoadError for what
    BASIC would refuse."""
    tokenizer = _tokenizer()
    source = as_typed(source.replace("\r\n", "\n").replace("\r", "\n"))
    try:
        return tokenizer.build_program(source, txttab, memsiz)
    except tokenizer.BasicError as exc:
        raise LoadError(str(exc)) from None


def check_program(source: str) -> None:
    """Raise LoadError now if the program could not be entered (before any machine runs)."""
    build_image(source)


def load_program(machine, source: str) -> int:
    """Store the program at TXTTAB and set the pointers; returns its end (VARTAB)."""
    def word(addr):
        return machine.peek(addr) | machine.peek(addr + 1) << 8

    txttab = word(TXTTAB) or DEFAULT_TXTTAB
    memsiz = word(MEMSIZ) or machine.ram_kib * 1024
    image = build_image(source, txttab, memsiz)
    for addr, value in image.memory().items():
        machine.poke(addr, value)
    end = image.vartab
    for ptr in (VARTAB, ARYTAB, STREND):
        machine.poke(ptr, end & 0xFF)
        machine.poke(ptr + 1, end >> 8)
    return end
