"""Host-side AIM 65 BASIC tokeniser: program text -> the bytes BASIC stores, as if typed.

Spec: ../shared/reference/aim65-basic.md sections 5 (line storage), 7 (tokens), 8
(crunch rules) and 13 (line editor). Layers, each usable alone:

  edit_line(typed)      what the line editor keeps of a typed line: at most 71
                        characters; DEL ($7F) removes the last one; '@' discards
                        what came before it; BEL is kept; other controls, '}', '~'
                        and bytes >= $80 are dropped
  crunch(text)          the crunched bytes of a text (no terminator)
  parse_line(typed)     (line number or None for a direct line, crunched text)
  Program               lines entered one by one, as BASIC's main loop does: a later
                        line with the same number replaces, a bare number deletes
  build_program(text)   the whole image at TXTTAB = $0212 with links and the final
                        00 00, plus the pointer values BASIC would have afterwards

Lowercase is never crunched (the spec's rule). Note that the emulated keyboard only
has capitals, so text typed through aim65/keyboard.py arrives uppercased, while text
LOADed from tape keeps its case.

Malformed lines raise BasicError, whose `error` is BASIC's message ("?SN ERROR" for a
line number of 64000 or more, "?OM ERROR" when the program does not fit below MEMSIZ).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

# token $80 + index; KEYWORDS[i] is the text of token $80 + i (section 7)
KEYWORDS = (
    "END", "FOR", "NEXT", "DATA", "INPUT", "DIM", "READ", "LET",
    "GOTO", "RUN", "IF", "RESTORE", "GOSUB", "RETURN", "REM", "STOP",
    "ON", "NULL", "WAIT", "LOAD", "SAVE", "DEF", "POKE", "PRINT",
    "CONT", "LIST", "CLEAR", "GET", "NEW", "TAB(", "TO", "FN",
    "SPC(", "THEN", "NOT", "STEP", "+", "-", "*", "/",
    "^", "AND", "OR", ">", "=", "<", "SGN", "INT",
    "ABS", "USR", "FRE", "POS", "SQR", "RND", "LOG", "EXP",
    "COS", "SIN", "TAN", "ATN", "PEEK", "LEN", "STR$", "VAL",
    "ASC", "CHR$", "LEFT$", "RIGHT$", "MID$", "GO",
)
TOKEN = {word: 0x80 + i for i, word in enumerate(KEYWORDS)}
TK_DATA, TK_REM, TK_PRINT = TOKEN["DATA"], TOKEN["REM"], TOKEN["PRINT"]

TXTTAB = 0x0212
INBUF_LEN = 71            # characters the line editor keeps

# where BASIC keeps the pointers (aim65-basic.md section 4, basic/src/zeropage.oph)
ZERO_PAGE = {"TXTTAB": 0x73, "VARTAB": 0x75, "ARYTAB": 0x77, "STREND": 0x79,
             "FRETOP": 0x7B, "MEMSIZ": 0x7F, "DATPTR": 0x89}

DEL, BEL, QUOTE = 0x7F, 0x07, 0x22


class BasicError(ValueError):
    """A line BASIC would refuse; `error` is its message, e.g. "?SN ERROR"."""

    def __init__(self, error: str, line: str = "") -> None:
        super().__init__(f"{error}: {line!r}" if line else error)
        self.error = error
        self.line = line


def edit_line(typed: str) -> str:
    """The characters the line editor stores for a typed line (section 13)."""
    kept: list[str] = []
    for ch in typed:
        code = ord(ch)
        if code == DEL:
            if kept:
                kept.pop()
        elif ch == "@":
            kept = []
        elif code == BEL or 0x20 <= code < 0x7D:
            if len(kept) < INBUF_LEN:
                kept.append(ch)
        # other controls, '}', '~' and codes >= $80 are not stored
    return "".join(kept)


def crunch(text: str) -> bytes:
    """Tokenise text left to right by the crunch rules (section 8); no terminator added."""
    out = bytearray()
    i, n = 0, len(text)
    verbatim = None            # None, "quote", "data", "data-quote" or "rem"
    while i < n:
        ch = text[i]
        code = ord(ch) & 0xFF
        if verbatim == "rem":
            out.append(code)
        elif verbatim in ("quote", "data-quote"):
            out.append(code)
            if code == QUOTE:
                verbatim = None if verbatim == "quote" else "data"
        elif verbatim == "data":
            out.append(code)
            if code == QUOTE:
                verbatim = "data-quote"
            elif ch == ":":
                verbatim = None
        elif ch == " " or "0" <= ch <= ";":
            out.append(code)
        elif code == QUOTE:
            out.append(code)
            verbatim = "quote"
        elif ch == "?":
            out.append(TK_PRINT)
        else:
            token = _match_keyword(text, i)
            if token is None:
                out.append(code)
            else:
                out.append(token)
                i += len(KEYWORDS[token - 0x80])
                if token == TK_DATA:
                    verbatim = "data"
                elif token == TK_REM:
                    verbatim = "rem"
                continue
        i += 1
    return bytes(out)


def _match_keyword(text: str, i: int) -> int | None:
    """The first keyword in table order that text continues with at i (no word boundary)."""
    for index, word in enumerate(KEYWORDS):
        if text.startswith(word, i):
            return 0x80 + index
    return None


def parse_line(typed: str) -> tuple[int | None, bytes]:
    """(line number, crunched text) of a typed line; the number is None for a direct line.

    As BASIC's main loop: the line is edited and crunched, leading spaces are skipped,
    then digits (spaces between them are skipped too) make the number, and the text
    starts at the first non-space after it. ?SN if a digit follows a value >= 6400.
    """
    line = edit_line(typed)
    data = crunch(line)
    i = _skip_spaces(data, 0)
    if i == len(data) or not 0x30 <= data[i] <= 0x39:
        return None, data[i:]
    number = 0
    while i < len(data) and 0x30 <= data[i] <= 0x39:
        if number >= 6400:
            raise BasicError("?SN ERROR", typed)
        number = number * 10 + data[i] - 0x30
        i = _skip_spaces(data, i + 1)
    return number, data[i:]


def _skip_spaces(data: bytes, i: int) -> int:
    while i < len(data) and data[i] == 0x20:
        i += 1
    return i


@dataclass
class ProgramImage:
    """A program as it sits in memory, and the pointers BASIC has after entering it."""

    txttab: int
    data: bytes                                   # from TXTTAB to the final 00 00 included
    lines: list[tuple[int, bytes]] = field(default_factory=list)
    memsiz: int | None = None

    @property
    def vartab(self) -> int:
        return self.txttab + len(self.data)       # end of program + 2

    arytab = strend = vartab

    @property
    def pointers(self) -> dict[str, int]:
        """TXTTAB, VARTAB, ARYTAB, STREND, DATPTR (and FRETOP, MEMSIZ when memsiz is known)."""
        values = {"TXTTAB": self.txttab, "VARTAB": self.vartab, "ARYTAB": self.vartab,
                  "STREND": self.vartab, "DATPTR": self.txttab - 1}
        if self.memsiz is not None:
            values["FRETOP"] = values["MEMSIZ"] = self.memsiz
        return values

    def zero_page(self) -> dict[int, int]:
        """address -> byte for the pointers, ready to be poked into zero page."""
        out = {}
        for name, value in self.pointers.items():
            out[ZERO_PAGE[name]] = value & 0xFF
            out[ZERO_PAGE[name] + 1] = value >> 8
        return out

    def memory(self) -> dict[int, int]:
        """address -> byte for the program area, including the 0 at TXTTAB - 1."""
        out = {self.txttab - 1: 0}
        out.update({self.txttab + i: b for i, b in enumerate(self.data)})
        return out


class Program:
    """Lines entered one by one, as BASIC stores them."""

    def __init__(self, txttab: int = TXTTAB, memsiz: int | None = None) -> None:
        self.txttab = txttab
        self.memsiz = memsiz
        self.lines: dict[int, bytes] = {}

    def enter(self, typed: str) -> int | None:
        """Enter one typed line; returns its number (None for a blank line).

        A direct-mode line raises BasicError("direct-mode line"): BASIC would execute it.
        """
        number, text = parse_line(typed)
        if number is None:
            if text:
                raise BasicError("direct-mode line", typed)
            return None
        old = self.lines.pop(number, None)
        if text:
            # the room check of BASIC: the end of the new program area must stay below MEMSIZ
            if self.memsiz is not None and self.txttab + self._size() + len(text) + 5 >= self.memsiz:
                if old is not None:
                    self.lines[number] = old
                raise BasicError("?OM ERROR", typed)
            self.lines[number] = text
        return number

    def _size(self) -> int:
        return sum(len(text) + 5 for text in self.lines.values()) + 2

    def image(self) -> ProgramImage:
        data = bytearray()
        ordered = sorted(self.lines.items())
        for number, text in ordered:
            link = self.txttab + len(data) + len(text) + 5
            data += bytes((link & 0xFF, link >> 8, number & 0xFF, number >> 8)) + text + b"\x00"
        data += b"\x00\x00"
        return ProgramImage(self.txttab, bytes(data), ordered, self.memsiz)


def build_program(source: str | Iterable[str], txttab: int = TXTTAB,
                  memsiz: int | None = None, direct: str = "error") -> ProgramImage:
    """The image of a program typed line by line into an empty BASIC.

    source: the program text (or its lines). Blank lines are ignored; direct-mode lines
    raise BasicError (direct="error") or are skipped (direct="ignore").
    """
    lines = source.splitlines() if isinstance(source, str) else source
    program = Program(txttab, memsiz)
    for typed in lines:
        try:
            program.enter(typed)
        except BasicError as exc:
            if exc.error != "direct-mode line" or direct != "ignore":
                raise
    return program.image()


def tokenize_line(typed: str) -> bytes:
    """The stored form of one numbered line without its link: number lo, hi, text, 00."""
    number, text = parse_line(typed)
    if number is None:
        raise BasicError("direct-mode line", typed)
    return bytes((number & 0xFF, number >> 8)) + text + b"\x00"


def main(argv: list[str] | None = None) -> int:
    """python -m basic.tokenizer PROG.bas: each stored line in hex, then the pointers."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m basic.tokenizer PROG.bas", file=sys.stderr)
        return 2
    with open(args[0], encoding="latin-1") as f:
        source = f.read()
    try:
        image = build_program(source)
    except BasicError as exc:
        print(exc, file=sys.stderr)
        return 1
    addr = image.txttab
    for number, text in image.lines:
        stored = image.data[addr - image.txttab:addr - image.txttab + len(text) + 5]
        print(f"${addr:04X} {number:5d}: {stored.hex(' ').upper()}")
        addr += len(stored)
    print(" ".join(f"{name}=${value:04X}" for name, value in image.pointers.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
