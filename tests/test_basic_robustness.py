"""Bad input never hangs or breaks the interpreter (issue 3): random junk lines.

Seeded random lines of keywords, functions, names, numbers, strings and punctuation
are typed in direct mode and as program lines that are then RUN. Words that can loop
(GOTO, GOSUB, ON, NEXT, RUN inside a line, CONT, WAIT), those that read keys (INPUT, GET:
they would eat the lines typed after them) and the tape commands are left
out, so every run must come back to the prompt: after each session BASIC still waits
for a key, still computes, and still stores and lists a program correctly.
"""
from __future__ import annotations

import random

import pytest

from basic.build import basic_rom
from basic.trapharness import TrapHarness

WORDS = (
    "PRINT ? LET DIM READ DATA IF THEN FOR TO STEP REM STOP END RESTORE DEF FN POKE CLEAR "
    "LIST NULL NEW TAB( SPC( ! SGN( INT( ABS( USR( FRE( POS( SQR( RND( LOG( EXP( COS( SIN( TAN( ATN( "
    "PEEK( LEN( STR$( VAL( ASC( CHR$( LEFT$( RIGHT$( MID$( NOT AND OR "
    "A B A$ B$ AB X1 A( B$( C( I FNA( Z$( "
    "0 1 2 10 -1 .5 2.5 1E10 1E-40 1E38 1E39 255 256 32767 32768 65535 -32769 1.5E 12345678901 "
    '"X" "" "HELLO" "A,B" " ( ) , ; : = < > + - * / ^ . <= <> $ % #'
).split(" ")


def junk_line(r: random.Random) -> str:
    body = r.choice(["", " "]).join(r.choice(WORDS) for _ in range(r.randint(1, 12)))
    if r.random() < 0.4:
        return f"{r.choice([10, 20, 30, 63999, 64000, 65535])} {body}"
    return body


def session(seed: int) -> str:
    r = random.Random(seed)
    lines = [junk_line(r) for _ in range(r.randint(4, 14))]
    lines.insert(r.randint(1, len(lines)), "RUN")
    return "\n".join(lines)


@pytest.mark.parametrize("seed", range(100))
def test_random_junk_returns_to_the_prompt_and_leaves_basic_working(seed):
    check = "NEW\n10 PRINT 7*6\nLIST\nRUN\nPRINT 12345"
    keys = "\n\n" + session(seed) + "\n" + check + "\n"
    h = TrapHarness(basic_rom().image, 4, keys)
    out = h.run(20_000_000)
    assert h.waiting, f"seed {seed}: no key wait (hang or crash) at PC ${h.cpu.pc:04X}\n{out[-400:]}"
    want = "NEW\n\n10 PRINT 7*6\nLIST\n\n 10 PRINT 7*6\nRUN\n 42 \n\nPRINT 12345\n 12345 \n\n"
    assert out.endswith(want), f"seed {seed}:\n{out[-600:]}"
