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


def words(r: random.Random, pool: list[str], least: int, most: int) -> str:
    """least..most words of pool, with or without spaces between them."""
    return r.choice(["", " "]).join(r.choice(pool) for _ in range(r.randint(least, most)))


def junk_line(r: random.Random) -> str:
    body = words(r, WORDS, 1, 12)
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


REPLY_WORDS = ('1 -2 .5 1E5 1E39 1E 12345678901 A B X Y HELLO " "Q,R" "" '
               ', , : ; + - . E $ ! ( ) ? 0').split(" ")
PROGRAMS = [
    '10 INPUT A,B$,C\n20 PRINT A;B$;C\n30 INPUT "N";X$:PRINT X$',
    '10 DATA {d}\n20 READ A,B$,C:PRINT A;B$;C\n30 INPUT X:PRINT X',
    '10 INPUT ! A$:PRINT LEN(A$);A$\n20 INPUT Z(1),Z$(2):PRINT Z(1);Z$(2)',
]


@pytest.mark.parametrize("seed", range(60))
def test_random_replies_to_input_and_data_never_hang(seed):
    r = random.Random(1000 + seed)
    program = r.choice(PROGRAMS).format(d=words(r, REPLY_WORDS, 0, 8).replace(":", ""))
    replies = [words(r, REPLY_WORDS, 0, 8) for _ in range(r.randint(1, 8))]
    # empty lines end the run whatever INPUT still asks ('??' takes them as 0 / "")
    keys = "\n\n" + program + "\nRUN\n" + "\n".join(replies) + "\n\n\n\n\n\n\nPRINT 12345\n"
    h = TrapHarness(basic_rom().image, 4, keys)
    out = h.run(20_000_000)
    assert h.waiting, f"seed {seed}: no key wait at PC ${h.cpu.pc:04X}\n{out[-400:]}"
    assert out.endswith("PRINT 12345\n 12345 \n\n"), f"seed {seed}:\n{out[-600:]}"
