"""BASIC as the debugger sees it: the program, the current line, the variables,
and where a statement starts.

Read from RAM through the zero-page pointers every AIM 65 BASIC V1.1 uses
(TXTTAB $73, VARTAB $75, ARYTAB $77, STREND $79, CURLIN $81, TXTPTR $C6, the
CHRGET routine at $BF-$D6; BASIC reference section 4), so it works the same on
our ROM and on a genuine one.

A statement starts when the statement loop has made its break check (it writes
$7F to the keyboard columns, DRA2 $A480, from BASIC's ROM) and its CHRGET call
has returned: TXTPTR then points at the statement's first character and CURLIN
names its line.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from basic import floatmodel
from basic.lister import list_line as lister_line
from basic.zeropage import ARYTAB, CHRGET, CURLIN, STREND, TXTPTR, TXTTAB, VARTAB

CHRGET_FIRST, CHRGET_LAST = CHRGET, CHRGET + 23     # the 24-byte CHRGET routine in page zero
DIRECT_MODE = 0xFF                           # CURLIN's hi byte while a direct line runs


def list_line(number: int, body: bytes) -> str:
    return lister_line(number, body)


def word(peek, addr: int) -> int:
    return peek(addr) | peek(addr + 1) << 8


def float_text(raw) -> str:
    """A packed 5-byte number as PRINT would show it (no trailing space)."""
    return floatmodel.fout(floatmodel.unpack(bytes(raw)))


def float_value(raw) -> float:
    return floatmodel.to_float(floatmodel.unpack(bytes(raw)))


@dataclass
class Variable:
    name: str            # "A", "AB$", "C%", "FNA"
    kind: str            # real, string, integer, fn
    value: object        # float, str, int or a description
    address: int         # of the value bytes
    raw: bytes


def _name(b1: int, b2: int) -> tuple[str, str]:
    c1, c2 = chr(b1 & 0x7F), chr(b2 & 0x7F) if b2 & 0x7F else ""
    if b1 & 0x80 and b2 & 0x80:
        return c1 + c2 + "%", "integer"
    if b2 & 0x80:
        return c1 + c2 + "$", "string"
    if b1 & 0x80:
        return "FN" + c1 + c2, "fn"
    return c1 + c2, "real"


def _string(peek, length: int, ptr: int) -> str:
    return "".join(chr(peek((ptr + i) & 0xFFFF) & 0x7F) for i in range(length))


class BasicView:
    CHRGET_FIRST, CHRGET_LAST = CHRGET_FIRST, CHRGET_LAST     # where the statement loop's CHRGET runs

    def __init__(self, peek) -> None:
        self.peek = peek

    # -- program ----------------------------------------------------------

    def lines(self) -> list[tuple[int, int, bytes]]:
        """(line number, address of its link, stored bytes after the number) in memory order."""
        peek, out = self.peek, []
        addr = word(peek, TXTTAB)
        seen = 0
        while seen < 10000:
            link = word(peek, addr)
            if link >> 8 == 0:
                break
            number = word(peek, addr + 2)
            body = bytearray()
            a = addr + 4
            while peek(a & 0xFFFF) != 0 and len(body) < 256:
                body.append(peek(a & 0xFFFF))
                a += 1
            out.append((number, addr, bytes(body)))
            if link <= addr:
                break
            addr = link
            seen += 1
        return out

    def listing(self, first: int = 0, last: int = 63999) -> list[str]:
        return [list_line(n, body) for n, _, body in self.lines() if first <= n <= last]

    def line_number(self) -> int | None:
        """CURLIN, or None in direct mode."""
        cur = word(self.peek, CURLIN)
        return None if cur >> 8 == DIRECT_MODE else cur

    def at_line_start(self) -> bool:
        """Whether TXTPTR is at the first statement of line CURLIN (only spaces before it)."""
        cur, ptr = self.line_number(), word(self.peek, TXTPTR)
        if cur is None:
            return False
        for number, addr, _body in self.lines():
            if number == cur:
                body = addr + 4
                return body <= ptr and all(self.peek(a) == 0x20 for a in range(body, ptr))
        return False

    def current(self) -> str:
        """The line being executed, with the statement at TXTPTR marked."""
        peek = self.peek
        cur = word(peek, CURLIN)
        ptr = word(peek, TXTPTR)
        if cur >> 8 == 0xFF:
            return f"direct mode, TXTPTR=${ptr:04X}"
        for number, addr, body in self.lines():
            if number == cur:
                offset = ptr - (addr + 4)
                text = list_line(number, body)
                if 0 <= offset <= len(body):
                    before = list_line(number, body[:offset]) if offset else list_line(number, b"")
                    return f"line {cur}, TXTPTR=${ptr:04X}\n{text}\n{' ' * len(before)}^"
                return f"line {cur}, TXTPTR=${ptr:04X} (outside the line)\n{text}"
        return f"line {cur} (not in the program), TXTPTR=${ptr:04X}"

    # -- variables --------------------------------------------------------

    def variables(self) -> list[Variable]:
        peek, out = self.peek, []
        a, end = word(peek, VARTAB), word(peek, ARYTAB)
        while a + 7 <= end and len(out) < 2000:
            name, kind = _name(peek(a), peek(a + 1))
            raw = bytes(peek(a + 2 + i) for i in range(5))
            if kind == "real":
                value = float_text(raw)
            elif kind == "integer":
                v = raw[0] << 8 | raw[1]
                value = v - 0x10000 if v & 0x8000 else v
            elif kind == "string":
                value = _string(peek, raw[0], raw[1] | raw[2] << 8)
            else:
                value = f"body at ${raw[0] | raw[1] << 8:04X}, parameter at ${raw[2] | raw[3] << 8:04X}"
            out.append(Variable(name, kind, value, a + 2, raw))
            a += 7
        return out

    def arrays(self) -> list[tuple[str, list[int], list]]:
        """(name, dimension sizes first subscript first, element values flattened first subscript fastest)."""
        peek, out = self.peek, []
        a, end = word(peek, ARYTAB), word(peek, STREND)
        while a + 5 <= end and len(out) < 500:
            name, kind = _name(peek(a), peek(a + 1))
            size = word(peek, a + 2)
            ndims = peek(a + 4)
            # stored last dimension first, each hi/lo
            dims = [peek(a + 5 + 2 * i) << 8 | peek(a + 6 + 2 * i) for i in range(ndims)][::-1]
            data = a + 5 + 2 * ndims
            esize = {"real": 5, "integer": 2, "string": 3}.get(kind, 5)
            count = 1
            for d in dims:
                count *= d
            values = []
            for i in range(min(count, 1000)):
                e = data + i * esize
                raw = bytes(peek(e + j) for j in range(esize))
                if kind == "real":
                    values.append(float_text(raw))
                elif kind == "integer":
                    v = raw[0] << 8 | raw[1]
                    values.append(v - 0x10000 if v & 0x8000 else v)
                else:
                    values.append(_string(peek, raw[0], raw[1] | raw[2] << 8))
            out.append((name, dims, values))
            if size == 0:
                break
            a += size
        return out

    # -- expressions --------------------------------------------------------

    def lookup(self, name: str, subscripts: list[int] | None = None):
        """The value of a variable or array element (0 / "" if it does not exist, as BASIC reads it)."""
        name = name.upper()
        base = re.match(r"([A-Z][A-Z0-9]?)[A-Z0-9]*([$%]?)", name)
        key = base.group(1) + base.group(2) if base else name
        if subscripts is None:
            for v in self.variables():
                if v.name == key:
                    return float_value(v.raw) if v.kind == "real" else v.value
            return "" if key.endswith("$") else 0
        for aname, dims, _values in self.arrays():
            if aname == key:
                if len(subscripts) != len(dims) or any(not 0 <= s < d for s, d in zip(subscripts, dims)):
                    asked = ",".join(str(s) for s in subscripts)
                    bounds = ",".join(str(d - 1) for d in dims)
                    raise ValueError(f"?BS: {name}({asked}) is outside DIM {key}({bounds})")
                index, mult = 0, 1
                for s, d in zip(subscripts, dims):
                    index += s * mult
                    mult *= d
                return self._array_raw(aname, index)
        return "" if key.endswith("$") else 0

    def _array_raw(self, name: str, index: int):
        peek = self.peek
        a, end = word(peek, ARYTAB), word(peek, STREND)
        while a + 5 <= end:
            n, kind = _name(peek(a), peek(a + 1))
            size, ndims = word(peek, a + 2), peek(a + 4)
            if n == name:
                esize = {"real": 5, "integer": 2, "string": 3}[kind] if kind != "fn" else 5
                e = a + 5 + 2 * ndims + index * esize
                raw = bytes(peek(e + j) for j in range(esize))
                if kind == "real":
                    return float_value(raw)
                if kind == "integer":
                    v = raw[0] << 8 | raw[1]
                    return v - 0x10000 if v & 0x8000 else v
                return _string(peek, raw[0], raw[1] | raw[2] << 8)
            if size == 0:
                break
            a += size
        return 0
