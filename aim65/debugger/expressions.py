"""The debugger's one expression language: conditions, `print`, and every value argument.

Numbers are hex, as everywhere in the debugger (`41`, `$41`, `0x41` are all $41);
`+65` is decimal (py65's and VICE's monitors write decimal so), and so is a number
with a decimal point (`2.5`, `10.`); `%1000001` is binary. Counts (`step 10`,
`count 3`, cycle limits) and BASIC line numbers are read by `parse_count`, decimal.

Names:
    A X Y SP PC P CYCLES             the CPU's registers and the cycle counter
    P.N P.V P.B P.D P.I P.Z P.C      one flag of P (0 or 1)
    [addr]  w[addr]                  a byte, a 16-bit word (lo, hi) of memory, read without side effects
    OUTPUT, START ...                a label: the documented entry points, then our ROMs' labels
    E97A, FF                         a word of hex digits is a number
    K, N(K), A$, B%                  any other name is a BASIC variable or array element (read from
                                     the zero page pointers every AIM 65 BASIC uses)
    @A, @C(2)                        a BASIC variable whose name is also a register or hex: `@` forces it
    leg, value, level                in a `catch` condition, the fields of the event

Operators, loosest first: `||`, `&&`, `!`, the comparisons `== != < <= > >=`, `|`, `^`, `&`,
`<< >>`, `+ -`, `* /`, unary `- ~`: comparisons bind looser than the bit operators, so
`X & 1 == 0` is `(X & 1) == 0`;
`=` and `<>` are read as `==` and `!=`, `and or not` as `&& || !`. Strings in quotes
compare with BASIC strings (`N$ == "Y"`). Comparisons give 1 or 0.

An expression is parsed once into a tree of closures; nothing of Python's `eval` is used.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

FLAGS = {"N": 0x80, "V": 0x40, "B": 0x10, "D": 0x08, "I": 0x04, "Z": 0x02, "C": 0x01}
REGISTERS = ("A", "X", "Y", "SP", "PC", "P", "CYCLES")
KEYWORDS = {"AND": "&&", "OR": "||", "NOT": "!"}
DECIMAL_HOW = "41, $41 and 0x41 are all hex $41; decimal is written +65 (or 65.), binary %1000001"


class ExpressionError(ValueError):
    """An expression, number or name the debugger cannot read or evaluate (one line for the user)."""


@dataclass
class Context:
    """What an expression reads: the CPU, memory without side effects, BASIC's variables,
    and the fields of the event being checked (for `catch` conditions)."""

    cpu: object
    peek: object
    cycles: int = 0
    basic: object = None                 # a BasicView, or None
    fields: dict = field(default_factory=dict)


_TOKEN = re.compile(r"""
    (?P<space>\s+)
  | (?P<hex>\$[0-9A-Fa-f]+|0[xX][0-9A-Fa-f]+)
  | (?P<bin>%[01]+)
  | (?P<dec>\d+\.\d*|\.\d+)
  | (?P<bare>\d[0-9A-Fa-f]*)
  | (?P<flag>[Pp]\.[NVBDIZCnvbdizc](?![A-Za-z0-9_]))
  | (?P<word>[A-Za-z_][A-Za-z0-9_]*[$%]?)
  | (?P<string>"[^"]*")
  | (?P<op>\|\||&&|==|!=|<>|<=|>=|<<|>>|[-+*/&|^~!<>=()\[\],@])
""", re.VERBOSE)


@dataclass
class _Token:
    kind: str
    text: str
    pos: int
    spaced: bool          # whitespace just before it


def _tokens(text: str) -> list[_Token]:
    out, pos, spaced = [], 0, False
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ExpressionError(f"cannot read {text[pos:]!r} in {text!r}")
        kind = m.lastgroup
        if kind == "space":
            spaced = True
        else:
            word = m.group()
            if kind == "word" and word.upper() in KEYWORDS:
                kind, word = "op", KEYWORDS[word.upper()]
            out.append(_Token(kind, word, pos, spaced))
            spaced = False
        pos = m.end()
    out.append(_Token("end", "", pos, spaced))
    return out


def _number(tok: _Token) -> int | float:
    t = tok.text
    if tok.kind == "hex":
        return int(t[1:] if t.startswith("$") else t[2:], 16)
    if tok.kind == "bin":
        return int(t[1:], 2)
    if tok.kind == "dec":
        v = float(t)
        return int(v) if v.is_integer() else v
    return int(t, 16)


def _truth(v) -> bool:
    return v != "" if isinstance(v, str) else v != 0


def _int(v, what: str) -> int:
    if isinstance(v, str):
        raise ExpressionError(f"{what} needs a number, not the string \"{v}\"")
    return int(v)


def _arith(op: str, a, b):
    if isinstance(a, str) or isinstance(b, str):
        if op == "+" and isinstance(a, str) and isinstance(b, str):
            return a + b
        raise ExpressionError(f"'{op}' needs numbers")
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if op == "/":
        if b == 0:
            raise ExpressionError("division by zero")
        if isinstance(a, int) and isinstance(b, int):
            quotient = abs(a) // abs(b)             # whole numbers: truncated toward 0, as in C
            return quotient if (a < 0) == (b < 0) else -quotient
        return a / b
    ia, ib = _int(a, op), _int(b, op)
    if op == "&":
        return ia & ib
    if op == "|":
        return ia | ib
    if op == "^":
        return ia ^ ib
    if op == "<<":
        return ia << ib
    return ia >> ib


def _negate(v):
    if isinstance(v, str):
        raise ExpressionError("'-' needs a number")
    return -v


def _compare(op: str, a, b) -> int:
    if isinstance(a, str) != isinstance(b, str):
        raise ExpressionError("a string compares only with a string")
    return int({"==": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op])


_COMPARE = {"==": "==", "=": "==", "!=": "!=", "<>": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}
_LEVELS = (("|",), ("^",), ("&",), ("<<", ">>"), ("+", "-"), ("*", "/"))


class Expression:
    """A parsed expression: `Expression(text, labels).evaluate(context)`.

    `hex_words` lists the words read as hex numbers that could also be BASIC variable
    names (`C`, `FF`), so the console can point out `@C`.
    """

    def __init__(self, text: str, labels: dict[str, int] | None = None) -> None:
        self.text = text.strip()
        if not self.text:
            raise ExpressionError("an expression is missing")
        self.labels = labels or {}
        self.hex_words: list[str] = []
        self._toks = _tokens(self.text)
        self._i = 0
        self._fn = self._or()
        if self._peek().kind != "end":
            raise ExpressionError(f"unexpected {self._peek().text!r} in {self.text!r}")
        del self._toks

    def evaluate(self, ctx: Context):
        return self._fn(ctx)

    def __str__(self) -> str:
        return self.text

    # -- the parser: each level returns a function of the context ------------------

    def _peek(self) -> _Token:
        return self._toks[self._i]

    def _take(self) -> _Token:
        tok = self._toks[self._i]
        self._i += 1
        return tok

    def _expect(self, text: str) -> None:
        tok = self._take()
        if tok.text != text:
            found = f"{tok.text!r}" if tok.kind != "end" else "the end"
            raise ExpressionError(f"'{text}' expected, found {found} in {self.text!r}")

    def _is_op(self, *ops: str) -> bool:
        tok = self._peek()
        return tok.kind == "op" and tok.text in ops

    def _or(self):
        left = self._and()
        while self._is_op("||"):
            self._take()
            a, b = left, self._and()
            left = lambda c, a=a, b=b: int(_truth(a(c)) or _truth(b(c)))  # noqa: E731
        return left

    def _and(self):
        left = self._not()
        while self._is_op("&&"):
            self._take()
            a, b = left, self._not()
            left = lambda c, a=a, b=b: int(_truth(a(c)) and _truth(b(c)))  # noqa: E731
        return left

    def _not(self):
        if self._is_op("!"):
            self._take()
            inner = self._not()
            return lambda c: int(not _truth(inner(c)))
        return self._comparison()

    def _comparison(self):
        left = self._binary(0)
        if self._peek().kind == "op" and self._peek().text in _COMPARE:
            op = _COMPARE[self._take().text]
            a, b = left, self._binary(0)
            return lambda c: _compare(op, a(c), b(c))
        return left

    def _binary(self, level: int):
        if level == len(_LEVELS):
            return self._unary()
        left = self._binary(level + 1)
        while self._is_op(*_LEVELS[level]):
            op = self._take().text
            a, b = left, self._binary(level + 1)
            left = lambda c, op=op, a=a, b=b: _arith(op, a(c), b(c))  # noqa: E731
        return left

    def _unary(self):
        if self._is_op("-"):
            self._take()
            inner = self._unary()
            return lambda c: _negate(inner(c))
        if self._is_op("~"):
            self._take()
            inner = self._unary()
            return lambda c: ~_int(inner(c), "~") & 0xFFFF
        if self._is_op("+"):
            self._take()
            nxt = self._peek()
            if nxt.kind == "bare" and not nxt.spaced and re.fullmatch(r"\d+", nxt.text):
                self._take()
                value = int(nxt.text, 10)          # +65: decimal
                return lambda c: value
            return self._unary()
        return self._atom()

    def _atom(self):
        tok = self._take()
        if tok.kind in ("hex", "bin", "dec", "bare"):
            value = _number(tok)
            return lambda c: value
        if tok.kind == "string":
            text = tok.text[1:-1]
            return lambda c: text
        if tok.kind == "flag":
            bit = FLAGS[tok.text[2].upper()]
            return lambda c: 1 if c.cpu.p & bit else 0
        if tok.kind == "op" and tok.text == "(":
            inner = self._or()
            self._expect(")")
            return inner
        if tok.kind == "op" and tok.text == "[":
            return self._memory(word=False)
        if tok.kind == "op" and tok.text == "@":
            name = self._take()
            if name.kind not in ("word", "bare"):
                raise ExpressionError(f"a BASIC variable name must follow '@' in {self.text!r}")
            return self._basic(name.text.upper())
        if tok.kind == "word":
            return self._word(tok)
        found = repr(tok.text) if tok.kind != "end" else "the end"
        raise ExpressionError(f"a value expected, found {found} in {self.text!r}")

    def _memory(self, word: bool):
        addr = self._or()
        self._expect("]")
        if word:
            return lambda c: (c.peek(_int(addr(c), "w[]") & 0xFFFF)
                              | c.peek((_int(addr(c), "w[]") + 1) & 0xFFFF) << 8)
        return lambda c: c.peek(_int(addr(c), "[]") & 0xFFFF)

    def _word(self, tok: _Token):
        name = tok.text.upper()
        if name == "W" and self._is_op("[") and not self._peek().spaced:
            self._take()
            return self._memory(word=True)
        if name in REGISTERS and not self._is_op("("):
            return _register(name)
        if name in self.labels and not self._is_op("("):
            value = self.labels[name]
            return lambda c: value
        if re.fullmatch(r"[0-9A-F]+", name) and not self._is_op("("):
            value = int(name, 16)
            if len(name) <= 2:
                self.hex_words.append(name)
            return lambda c: value
        return self._basic(name, field_name=tok.text)

    def _basic(self, name: str, field_name: str | None = None):
        subscripts = None
        if self._is_op("("):
            self._take()
            subscripts = [self._or()]
            while self._is_op(","):
                self._take()
                subscripts.append(self._or())
            self._expect(")")
        key = (field_name or name).lower()

        def read(c):
            if subscripts is None and field_name is not None and key in c.fields:
                return c.fields[key]
            if c.basic is None:
                raise ExpressionError(f"{name} is not a register, label or hex number")
            subs = None if subscripts is None else [_int(s(c), "a subscript") for s in subscripts]
            return c.basic.lookup(name, subs)
        return read


def _register(name: str):
    if name == "A":
        return lambda c: c.cpu.a
    if name == "X":
        return lambda c: c.cpu.x
    if name == "Y":
        return lambda c: c.cpu.y
    if name == "SP":
        return lambda c: c.cpu.sp
    if name == "PC":
        return lambda c: c.cpu.pc
    if name == "P":
        return lambda c: c.cpu.p
    return lambda c: c.cycles


# -- arguments of commands -------------------------------------------------------------

def parse_value(text: str, ctx: Context, labels: dict[str, int] | None = None) -> int:
    """A value argument (an address, a byte, a register value): an expression, hex by default."""
    value = Expression(text, labels).evaluate(ctx)
    if isinstance(value, str):
        raise ExpressionError(f"{text!r} is a string, not a number")
    if isinstance(value, float) and not value.is_integer():
        raise ExpressionError(f"{text!r} is {value:g}, not a whole number")
    return int(value)


def parse_count(text: str, what: str = "the count", minimum: int = 1) -> int:
    """A count or a BASIC line number: decimal (`$10` / `0x10` for hex), at least `minimum`."""
    t = text.strip()
    try:
        if t.startswith("$"):
            value = int(t[1:], 16)
        elif t.lower().startswith("0x"):
            value = int(t[2:], 16)
        else:
            value = int(t.lstrip("+"), 10)
    except ValueError:
        raise ExpressionError(f"{what} must be a decimal number, not {text!r}") from None
    if value < minimum:
        raise ExpressionError(f"{what} must be {minimum} or more, not {value}")
    return value


def format_value(value) -> str:
    """How `print` shows a value: numbers in hex and decimal, BASIC reals as BASIC prints them."""
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        if not value.is_integer():
            return f"{value:.9g}"
        value = int(value)
    if value < 0:
        return str(value)
    digits = 2 if value < 0x100 else 4 if value < 0x10000 else 0
    return f"${value:0{digits}X} ({value})"
