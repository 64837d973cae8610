"""Arithmetic typed into our BASIC against the Python float model (basic/floatmodel.py).

Random expressions of literals with + - * / and unary minus are PRINTed in direct
mode; the model evaluates the same text the way aim65-basic-math.md describes the
genuine ROM's evaluator: each literal is FIN'd (unrounded, with its extension byte),
operators of equal level group left to right, the left operand of a binary operator is
rounded when it is stacked (math 2.3), the right one is used as it is, unary minus
binds tighter than * and /, and PRINT shows FOUT of the unrounded result. So the
evaluator's use of the float core (where it rounds, in which order it applies what) is
checked, not just the routines one by one (tests/test_float_rom.py).
"""
from __future__ import annotations

import random
import re
from dataclasses import replace

from basic import floatmodel as fm
from basic.build import basic_rom
from basic.trapharness import TrapHarness

LEVEL = {"+": 0x79, "-": 0x79, "*": 0x7B, "/": 0x7B}
OPERATION = {"+": fm.fadd, "-": fm.fsub, "*": fm.fmul, "/": fm.fdiv}
ERRORS = {fm.FloatOverflow: "?OV ERROR", fm.DivisionByZero: "?/0 ERROR"}


def literal(rng: random.Random) -> str:
    kind = rng.random()
    if kind < 0.3:
        return str(rng.randint(0, 99999))
    if kind < 0.6:
        return f"{rng.randint(0, 9999)}.{rng.randint(0, 99999):05d}".rstrip("0")
    if kind < 0.8:
        return f".{rng.randint(1, 999999):06d}"
    return f"{rng.randint(1, 99)}E{rng.randint(0, 30)}"


def expression(rng: random.Random) -> str:
    parts = [("-" if rng.random() < 0.2 else "") + literal(rng)]
    for _ in range(rng.randint(1, 3)):
        parts.append(rng.choice("+-*/"))
        parts.append(("-" if rng.random() < 0.15 else "") + literal(rng))
    return "".join(parts)


class Model:
    """Precedence climbing over the tokens, with the genuine ROM's rounding points."""

    def __init__(self, text: str) -> None:
        self.tokens = re.findall(r"[\d.]+(?:E\d+)?|[-+*/]", text)
        self.pos = 0

    def value(self) -> str:
        try:
            result = self.expr(0)
        except tuple(ERRORS) as exc:
            return ERRORS[type(exc)]
        assert self.pos == len(self.tokens)
        return fm.fout(result) + " "

    def operand(self) -> fm.Fac:
        token = self.tokens[self.pos]
        self.pos += 1
        if token == "-":                          # unary minus: its operand above level $7D
            return fm.negate(self.expr(0x7D))
        value, used = fm.fin(token)
        assert used == len(token)
        return value

    def expr(self, floor: int) -> fm.Fac:
        left = self.operand()
        while self.pos < len(self.tokens) and LEVEL[self.tokens[self.pos]] > floor:
            op = self.tokens[self.pos]
            self.pos += 1
            arg = replace(fm.round_(left), ext=0)  # the left operand, rounded when stacked
            right = self.expr(LEVEL[op])
            left = OPERATION[op](arg, right)
        return left


def test_printed_arithmetic_matches_the_float_model():
    rng = random.Random(1717)
    exprs = [expression(rng) for _ in range(150)]
    keys = "\n\n" + "".join(f"PRINT {e}\n" for e in exprs)
    out = TrapHarness(basic_rom().image, 4, keys).run(400_000_000)
    lines = out.split("V1.1\n\n", 1)[1].split("\n")
    got = {}
    for i, line in enumerate(lines):
        if line.startswith("PRINT "):
            result = lines[i + 1] if lines[i + 1] else lines[i + 2]   # an error starts with CR LF
            got[line[6:]] = result
    assert len(got) == len(set(exprs))
    mismatches = [(e, got[e], Model(e).value()) for e in exprs if got[e] != Model(e).value()]
    assert not mismatches, mismatches[:5]
