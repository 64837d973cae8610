"""Host-side LIST: stored AIM 65 BASIC bytes -> the text LIST shows (aim65-basic.md 11).

Each line is the line number printed as a number (leading space), exactly one space,
then the stored bytes with tokens $80-$C5 expanded and nothing added ('?' was stored
as PRINT, so it lists as PRINT). Bytes that are no token (>= $C6) are shown as the
character with bit 7 cleared.

  list_line(number, text)              " 10 FORI=1TO9:PRINT I;:NEXT"
  program_lines(memory, txttab, base)  [(number, text bytes)] following the links; memory
                                       is a whole memory (base 0), a piece of one starting
                                       at address base, a peek(addr) function (e.g.
                                       Machine.peek) or a tokenizer.ProgramImage
  list_program(memory, ...)            the listing, one string per line
  list_output(memory, ...)             what BASIC sends for LIST: CR LF before every line
"""
from __future__ import annotations

from basic.tokenizer import KEYWORDS, TXTTAB

FIRST_TOKEN = 0x80
LAST_TOKEN = FIRST_TOKEN + len(KEYWORDS) - 1


def expand(text: bytes) -> str:
    """The stored text of a line with its tokens expanded."""
    out = []
    for b in text:
        if FIRST_TOKEN <= b <= LAST_TOKEN:
            out.append(KEYWORDS[b - FIRST_TOKEN])
        else:
            out.append(chr(b & 0x7F))
    return "".join(out)


def list_line(number: int, text: bytes) -> str:
    return f" {number} {expand(text)}"


def program_lines(memory, txttab: int = TXTTAB, base: int = 0) -> list[tuple[int, bytes]]:
    """[(number, text)] following the links from txttab; memory[addr - base] is the byte at addr.

    memory: a whole memory (bytes, bytearray, list; base 0), a piece of one that starts at
    address base, a peek(addr) function, or a basic.tokenizer.ProgramImage.
    """
    if hasattr(memory, "data") and hasattr(memory, "txttab"):
        memory, txttab, base = memory.data, memory.txttab, memory.txttab
    elif callable(memory):
        memory = _PeekedMemory(memory)
    lines = []
    addr = txttab
    while memory[addr + 1 - base] != 0:
        link = memory[addr - base] | memory[addr + 1 - base] << 8
        number = memory[addr + 2 - base] | memory[addr + 3 - base] << 8
        end = addr + 4
        while memory[end - base] != 0:
            end += 1
        lines.append((number, bytes(memory[addr + 4 - base:end - base])))
        if link <= addr or len(lines) > 0x8000:
            raise ValueError(f"bad program link ${link:04X} at ${addr:04X}")
        addr = link
    return lines


class _PeekedMemory:
    """Index a peek(addr) function like a bytes object (ints and slices)."""

    def __init__(self, peek) -> None:
        self.peek = peek

    def __getitem__(self, key):
        if isinstance(key, slice):
            return bytes(self.peek(a) for a in range(key.start, key.stop))
        return self.peek(key)


def list_program(memory, txttab: int = TXTTAB, first: int = 0, last: int = 65535,
                 base: int = 0) -> list[str]:
    """The LIST lines for line numbers first..last."""
    return [list_line(n, text) for n, text in program_lines(memory, txttab, base) if first <= n <= last]


def list_output(memory, txttab: int = TXTTAB, first: int = 0, last: int = 65535, base: int = 0) -> str:
    """The characters LIST outputs before BASIC's closing prompt.

    As BASIC: CR LF, then the line, for each line from the first >= first; the CR LF of
    the first line beyond last is sent before the range check ends the listing.
    """
    out = []
    for number, text in program_lines(memory, txttab, base):
        if number < first:
            continue
        out.append("\r\n")
        if number > last:
            break
        out.append(list_line(number, text))
    return "".join(out)
