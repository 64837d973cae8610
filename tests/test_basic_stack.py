"""Where ?OM comes from a full stack: our BASIC against a model of the genuine ROM's free-stack test.

The genuine AIM 65 BASIC V1.1 checks the free stack (aim65-basic.md 10: "each nesting level
checks free stack"; aim65-hardware.md 11: the stack "can reach about $0140") before it
pushes a FOR frame (9 two-byte units), a GOSUB frame (3 units) and each level of an
expression (1 unit): ?OM when SP, read inside the check routine (under its return
address), is below 2 * units + 68. So where ?OM comes depends on how many stack bytes
each construct takes there:

- between statements SP is $FD (after RUN, an error, NEW) less the frames still open; a
  statement handler runs 2 bytes deeper (its return address);
- a FOR frame is 18 bytes, checked after the statement's return address is dropped; a
  GOSUB level is 7 (the 5-byte frame over the statement's return address);
- an expression started by a statement whose SP before the call is C is checked at
  C - 5 (the call's return address, a precedence byte, the check's return address);
  PRINT and IF call it at the handler's SP, LET 2 bytes deeper, ON and POKE 4, FOR's
  initial value 4, its TO value 4 below FOR's SP, its STEP value 9 below it;
- inside, every pending binary operator and every unary - or NOT takes 12 bytes and is
  checked 2 bytes below them; an operand is parsed 2 bytes below the current level;
  "(" starts an expression there, a numeric function's "(" 3 bytes deeper, an FN's
  argument 4, an FN's body 11, an array subscript 11.

The model below applies these rules to a statement and reports whether ?OM comes; each
case runs the statement in our ROM (trap harness) at several depths, so the first depth
that fails is the model's. The constants are the ones the transcripts recorded on the
genuine machine require (../shared/conformance/fuzz_01, 05, 17, 19, 23: GOSUB recursion
with D=D+1, ten nested FORs, a FOR left open before GOSUB recursion, STEP -1 there) and the
depths measured there in direct mode (unary - 14, NOT 14, "-(" 10, "1+(" 10).
"""
from __future__ import annotations

import re

import pytest

from basic.build import basic_rom
from basic.trapharness import TrapHarness

RESERVE = 68                  # the genuine check: SP >= 2 * units + RESERVE
STATEMENT_SP = 0xFD           # SP between statements with no frame open
FOR_FRAME, GOSUB_LEVEL = 18, 7
PREC = {"+": 0x79, "-": 0x79, "*": 0x7B, "/": 0x7B, "^": 0x7F, "AND": 0x50, "OR": 0x46,
        "<": 0x64, "=": 0x64, ">": 0x64}
UNARY = {"-": 0x7D, "NOT": 0x5A}
FUNCTIONS = ("SIN", "INT", "ABS", "SGN", "SQR")


class OutOfStack(Exception):
    pass


class GenuineStack:
    """The genuine ROM's stack use for one statement's expressions (see the module doc)."""

    def __init__(self, fn_body: str | None = None) -> None:
        self.fn_body = fn_body

    @staticmethod
    def check(sp: int, units: int = 1) -> None:
        if sp < 2 * units + RESERVE:
            raise OutOfStack

    def expression(self, text: str, caller_sp: int) -> None:
        """Evaluate `text` as an expression called with SP = caller_sp; OutOfStack on ?OM."""
        self.tokens = re.findall(r"AND|OR|NOT|FN[A-Z]|[A-Z]+\(|[A-Z]|\d+|[-+*/^()<=>,]", text)
        self.pos = 0
        self.frmevl(caller_sp)
        assert self.pos == len(self.tokens), text

    def peek(self) -> str | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self) -> str:
        self.pos += 1
        return self.tokens[self.pos - 1]

    def frmevl(self, c: int) -> None:
        self.check(c - 5)
        top = c - 3                               # SP with the level's precedence byte
        pending: list[int] = []                   # pending operators and unary frames
        self.operand(top, pending)
        while self.peek() in PREC:
            prec = PREC[self.take()]
            while pending and pending[-1] >= prec:
                pending.pop()
            self.check(top - 12 * len(pending) - 14)
            pending.append(prec)
            self.operand(top, pending)

    def operand(self, top: int, pending: list[int]) -> None:
        token = self.take()
        while token in UNARY:                     # the operand's own frame, at this level
            self.check(top - 12 * len(pending) - 14)
            pending.append(UNARY[token])
            token = self.take()
        eval_sp = top - 12 * len(pending) - 2     # EVAL runs under its return address
        if token == "(":
            self.frmevl(eval_sp)
        elif token.endswith("(") and token[:-1] in FUNCTIONS:
            self.frmevl(eval_sp - 3)
        elif token.endswith("("):                 # an array element
            self.frmevl(eval_sp - 11)
        elif token.startswith("FN"):
            assert self.take() == "("
            self.frmevl(eval_sp - 4)
            assert self.take() == ")"
            body = GenuineStack(self.fn_body)
            body.expression(self.fn_body, eval_sp - 11)
            return
        else:
            return                                # a number or a simple variable
        assert self.take() == ")"


def handler_sp(fors: int = 0, gosubs: int = 0) -> int:
    return STATEMENT_SP - FOR_FRAME * fors - GOSUB_LEVEL * gosubs - 2


def genuine_om(statement: str, fors: int = 0, gosubs: int = 0, fn_body: str | None = None) -> bool:
    """True if the genuine ROM gives ?OM in `statement` run with those frames open."""
    sp = handler_sp(fors, gosubs)
    model = GenuineStack(fn_body)
    try:
        if statement.startswith("PRINT "):
            model.expression(statement[6:], sp)
        elif statement.startswith("IF "):
            model.expression(statement[3:statement.index(" THEN")], sp)
        elif statement.startswith("X="):
            model.expression(statement[2:], sp - 2)
        elif statement.startswith("POKE 800,"):                 # GETNUM: JSR FRMNUM (address);
            model.expression("800", sp - 4)                     # the byte: JMP GETBYT, JSR FRMNUM
            model.expression(statement[9:], sp - 4)
        elif statement.startswith("ON "):                       # JSR GETBYT, JSR FRMNUM
            model.expression(statement[3:statement.index(" GOTO")], sp - 4)
        else:
            raise ValueError(statement)
    except OutOfStack:
        return True
    return False


def run(keys: str) -> str:
    return TrapHarness(basic_rom().image, 4, "\n\n" + keys).run(60_000_000)


def ours_om(statement: str, fors: int = 0, gosubs: int = 0, fn_body: str | None = None) -> bool:
    """Run `statement` as line 500 with `fors` FOR frames (lines 1-) and `gosubs` GOSUB
    levels (lines 100-) open; True on ?OM in line 500, False if it ran to its STOP."""
    lines = [f"{1 + n} FOR {chr(65 + n)}=1 TO 1" for n in range(fors)]
    lines += [f"{100 + n} GOSUB {101 + n}" for n in range(gosubs)]
    if fn_body is not None:
        lines.insert(0, f"0 DEF FNA(Q)={fn_body}")
    lines += [f"{100 + gosubs} GOTO 500", f"500 {statement}", "510 STOP", "RUN"]
    out = run("\n".join(lines) + "\n")
    if "?OM ERROR IN  500" in out:
        return True
    assert out.endswith(" BREAK IN  510\n"), out[-200:]
    return False


def check_edge(make, depths, **frames) -> None:
    """The model's first depth in `depths` that gives ?OM, and the one before it, are
    ?OM and fine in our ROM too (a deeper nesting only needs more stack)."""
    model = next((d for d in depths if genuine_om(make(d), **frames)), None)
    assert model is not None and model > depths[0], "the edge is not inside the range"
    assert not ours_om(make(model - 1), **frames)
    assert ours_om(make(model), **frames)


# ---- the frames themselves ---------------------------------------------------

def for_chain(depth: int) -> str:
    lines = "".join(f"{10 * (n + 1)} FOR {chr(65 + n)}=1 TO 1\n" for n in range(depth))
    return lines + f"{10 * (depth + 1)} STOP\nRUN\n"


def test_ten_nested_fors_work_the_eleventh_is_out_of_memory():
    # the k-th FOR is checked with k-1 frames open: SP $FB - 18 (k-1) >= 2*9 + 68
    passing = [k for k in range(1, 15) if STATEMENT_SP - 2 - FOR_FRAME * (k - 1) >= 18 + RESERVE]
    assert max(passing) == 10
    assert run(for_chain(10)).endswith("RUN\n\n BREAK IN  110\n")
    assert run(for_chain(11)).endswith("RUN\n\n?OM ERROR IN  110\n")


def gosub_chain(depth: int) -> str:
    lines = "".join(f"{n} GOSUB {n + 1}\n" for n in range(1, depth + 1))
    return lines + f"{depth + 1} STOP\nRUN\n"


def test_twenty_six_chained_gosubs_work_the_twenty_seventh_is_out_of_memory():
    # the k-th GOSUB is checked at its handler's SP - 2 with k-1 levels open: >= 2*3 + 68
    passing = [k for k in range(1, 30) if handler_sp(gosubs=k - 1) - 2 >= 6 + RESERVE]
    assert max(passing) == 26
    assert run(gosub_chain(26)).endswith("RUN\n\n BREAK IN  27\n")
    assert run(gosub_chain(27)).endswith("RUN\n\n?OM ERROR IN  27\n")


def test_gosub_recursion_with_an_increment_stops_in_its_expression():
    # 10 N=N+1:GOSUB 10: level n's LET checks its "+" at SP $FB - 7n - 2 - 3 - 14
    levels = [n for n in range(30) if handler_sp(gosubs=n) - 2 - 3 - 14 >= 2 + RESERVE]
    assert max(levels) == 23                  # so N counts 24 when level 24 fails
    out = run("10 N=N+1:GOSUB 10\nRUN\nPRINT N\n")
    assert out.endswith("RUN\n\n?OM ERROR IN  10\nPRINT N\n 24 \n\n")


def test_the_genuine_transcripts_of_deep_stacks():
    # fuzz_01: 24 GOSUB levels, then D=D+1 fails (the genuine's ?OM IN 10)
    assert genuine_om("X=D+1", gosubs=24) and not genuine_om("X=D+1", gosubs=23)
    # fuzz_17: 23 levels and a FOR frame, then PRINT D fails
    assert genuine_om("PRINT D", fors=1, gosubs=23)
    # fuzz_05 / fuzz_23: ten FOR frames, then PRINT O fails
    assert genuine_om("PRINT O", fors=10) and not genuine_om("PRINT O", fors=9)
    # the depths measured in direct mode, PRINT at the handler's SP $FB
    for prefix, deepest in (("-", 14), ("NOT ", 14), ("-(", 10), ("1+(", 10)):
        closing = ")" * prefix.count("(")
        assert not genuine_om("PRINT " + prefix * deepest + "1" + closing * deepest)
        assert genuine_om("PRINT " + prefix * (deepest + 1) + "1" + closing * (deepest + 1))


def test_direct_mode_unary_minus_depth():
    assert run("PRINT" + "-" * 14 + "3\n").endswith(" 3 \n\n")
    assert run("PRINT" + "-" * 15 + "3\n").endswith("\n?OM ERROR\n")
    assert run("PRINT" + "-(" * 10 + "3" + ")" * 10 + "\n").endswith(" 3 \n\n")
    assert run("PRINT" + "-(" * 11 + "3" + ")" * 11 + "\n").endswith("\n?OM ERROR\n")


# ---- expressions at the edge, in programs ---------------------------------------

NESTINGS = {
    "parentheses": lambda d: "PRINT " + "(" * d + "1" + ")" * d,
    "unary minus": lambda d: "PRINT " + "-" * d + "1",
    "NOT": lambda d: "PRINT " + "NOT " * d + "1",
    "minus parenthesis": lambda d: "PRINT " + "-(" * d + "1" + ")" * d,
    "sum parenthesis": lambda d: "PRINT " + "1+(" * d + "1" + ")" * d,
    "power parenthesis": lambda d: "PRINT " + "1^(" * d + "2" + ")" * d,
    "functions": lambda d: "PRINT " + "SIN(" * d + "1" + ")" * d,
    "array subscripts": lambda d: "PRINT " + "Z(" * d + "0" + ")" * d,
    "in a LET": lambda d: "X=" + "(" * d + "1" + ")" * d,
    "in an IF": lambda d: "IF " + "(" * d + "1" + ")" * d + "=1 THEN 510",
    "in a POKE": lambda d: "POKE 800," + "(" * d + "1" + ")" * d,
    "in an ON": lambda d: "ON " + "(" * d + "1" + ")" * d + " GOTO 510",
}


def depths_that_fit(make) -> list[int]:
    return [d for d in range(0, 30) if len(f"500 {make(d)}") <= 71]   # a typed line's limit


def edge_inside(make, fors: int) -> bool:
    depths = depths_that_fit(make)
    return any(genuine_om(make(d), fors=fors) for d in depths[1:]) and not genuine_om(make(0), fors=fors)


# for each nesting, the fewest and the most FOR frames that put its edge on a typed line
CASES = []
for _kind, _make in sorted(NESTINGS.items()):
    _fors = [f for f in range(10) if edge_inside(_make, f)]
    CASES += sorted({(_kind, _fors[0]), (_kind, _fors[-1])})


@pytest.mark.parametrize("kind,fors", CASES)
def test_expression_depth_matches_the_model(kind, fors):
    make = NESTINGS[kind]
    check_edge(make, depths_that_fit(make), fors=fors)


@pytest.mark.parametrize("gosubs", [10, 20])
def test_expression_depth_inside_gosubs(gosubs):
    check_edge(NESTINGS["minus parenthesis"], list(range(0, 12)), gosubs=gosubs)


def test_fn_body_depth():
    # an FN's argument and body are expressions of their own, deeper than the caller's
    check_edge(lambda d: "PRINT " + "(" * d + "FNA(1)" + ")" * d, list(range(0, 16)),
               fors=5, fn_body="((Q))")
