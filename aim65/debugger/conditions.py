"""Breakpoint conditions and debugger numbers: a tiny, safe expression language.

    A == $41 && X < 3        registers A X Y SP PC P, flags N V B D I Z C (0/1), CYCLES
    [$81] == 10              a byte of memory;  w[$81] a 16-bit word (lo, hi)
    %1010, $FF, 255          binary, hex, decimal;  + - * / & | ^ << >> ! && || == != < <= > >=

Expressions are parsed with Python's ast and only these node kinds are allowed,
so a condition can never run arbitrary code.
"""
from __future__ import annotations

import ast
import re

_ALLOWED = (ast.Expression, ast.BoolOp, ast.BinOp, ast.UnaryOp, ast.Compare, ast.Name, ast.Load,
            ast.Constant, ast.Call, ast.And, ast.Or, ast.Not, ast.Add, ast.Sub, ast.Mult, ast.FloorDiv,
            ast.BitAnd, ast.BitOr, ast.BitXor, ast.LShift, ast.RShift, ast.USub, ast.Invert,
            ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.Mod)
FLAGS = {"N": 0x80, "V": 0x40, "B": 0x10, "D": 0x08, "I": 0x04, "Z": 0x02, "C": 0x01}


class ExpressionError(ValueError):
    """A condition or number the debugger cannot read."""


def _translate(text: str) -> str:
    s = text.strip()
    s = re.sub(r"\$([0-9A-Fa-f]+)", lambda m: str(int(m.group(1), 16)), s)
    s = re.sub(r"%([01]+)", lambda m: str(int(m.group(1), 2)), s)
    s = re.sub(r"\bw\[", "_W(", s, flags=re.IGNORECASE)
    s = s.replace("[", "_M(").replace("]", ")")
    s = s.replace("&&", " and ").replace("||", " or ")
    s = re.sub(r"!(?!=)", " not ", s)
    s = s.replace("/", "//")
    return s.strip()


class Expression:
    def __init__(self, text: str) -> None:
        self.text = text
        try:
            tree = ast.parse(_translate(text), mode="eval")
        except SyntaxError as exc:
            raise ExpressionError(f"cannot read {text!r}") from exc
        for node in ast.walk(tree):
            if not isinstance(node, _ALLOWED):
                raise ExpressionError(f"{text!r}: {type(node).__name__} is not allowed")
            if isinstance(node, ast.Call) and not (isinstance(node.func, ast.Name)
                                                   and node.func.id in ("_M", "_W")):
                raise ExpressionError(f"{text!r}: only [addr] and w[addr] may be called")
        self._code = compile(tree, "<condition>", "eval")

    def evaluate(self, cpu, peek, cycles: int = 0) -> int:
        env = {"A": cpu.a, "X": cpu.x, "Y": cpu.y, "SP": cpu.sp, "S": cpu.sp, "PC": cpu.pc, "P": cpu.p,
               "CYCLES": cycles,
               "_M": lambda a: peek(int(a) & 0xFFFF),
               "_W": lambda a: peek(int(a) & 0xFFFF) | (peek((int(a) + 1) & 0xFFFF) << 8)}
        for name, bit in FLAGS.items():
            env[name] = 1 if cpu.p & bit else 0
        env.update({k.lower(): v for k, v in env.items() if not k.startswith("_")})
        try:
            return eval(self._code, {"__builtins__": {}}, env)   # noqa: S307 - whitelisted AST
        except NameError as exc:
            raise ExpressionError(f"{self.text!r}: {exc}") from exc

    def __str__(self) -> str:
        return self.text


def parse_number(text: str, labels: dict[str, int] | None = None, radix: int = 10) -> int:
    """$FF / 0xFF / %1010 / a label (any case) / label+offset; bare digits in `radix`.

    Addresses use radix 16 (as in MAME's and VICE's monitors), counts and BASIC
    line numbers radix 10.
    """
    t = text.strip()
    m = re.fullmatch(r"(.+?)([+-])(\$?[0-9A-Fa-f]+)", t)
    if m and labels and m.group(1).upper() in labels:
        off = parse_number(m.group(3), radix=radix)
        base = labels[m.group(1).upper()]
        return base + off if m.group(2) == "+" else base - off
    if labels and t.upper() in labels:
        return labels[t.upper()]
    try:
        if t.startswith("$"):
            return int(t[1:], 16)
        if t.startswith("%"):
            return int(t[1:], 2)
        if t.lower().startswith("0x"):
            return int(t, 16)
        return int(t, radix)
    except ValueError:
        raise ExpressionError(f"not a number or known label: {text!r}") from None
