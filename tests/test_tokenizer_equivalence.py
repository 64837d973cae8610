"""The host tokeniser and the 6502 one agree: typing a program into our BASIC stores the
same bytes that `--load` places (basic/tokenizer.py via aim65/loader.py).

Programs: ours (basic/programs), the benchmarks and every numbered line of the
conformance transcripts (../shared/conformance), plus tokeniser edge cases.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from basic.session import boot_basic, machine_with_basic
from basic.tokenizer import BasicError, Program

REPO = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("AIM65_SHARED", REPO.parent / "shared"))
TXTTAB = 0x0212

EDGE_CASES = """\
10 FORI=1TO9:PRINT I;:NEXT
20 GO TO 40
  15  PRINT  "X" {trailing}
30 ?"Q";TAB(3);SPC(2)
40 REM TOTAL DONE "UNCLOSED
50 DATA TO,"TO":REM X
60 TOTAL=5:DONE=1:SCORE=2
70 IFX=1THEN20
80 print 1:A$="print":B=1E-5
90 A>=B:C<>D:E=<F
100 DATA  HI THERE ,"A:B",3:PRINT TO
110 X=.5E+3+1E-2-ATN(1)+FNA(2)
120 "STRING AT START
63999 END
""".format(trailing="")


def programs() -> dict[str, str]:
    found = {"edge cases": EDGE_CASES}
    for p in sorted((REPO / "basic" / "programs").glob("*.bas")):
        found[p.name] = p.read_text()
    for p in sorted((SHARED / "bench").glob("*.bas")):
        found[p.name] = p.read_text()
    for p in sorted((SHARED / "conformance").glob("*.keys")):
        lines = p.read_bytes().decode("latin-1").split("\n")[2:]
        numbered = [line for line in lines if line.strip()[:1].isdigit()
                    and all(32 <= ord(c) < 125 for c in line) and "@" not in line]
        if numbered:
            found[p.name] = "\n".join(numbered) + "\n"
    return found


def host_image(source: str) -> bytes:
    program = Program(TXTTAB)
    for line in source.splitlines():
        try:
            program.enter(line)
        except BasicError:
            continue                  # BASIC answers ?SN and stores nothing
    return program.image().data


def typed_image(source: str) -> bytes:
    m = machine_with_basic()
    boot_basic(m)
    m.type(source if source.endswith("\n") else source + "\n")
    assert m.run(400_000_000) == "keywait"
    start = m.peek(0x73) | m.peek(0x74) << 8
    end = m.peek(0x75) | m.peek(0x76) << 8
    assert start == TXTTAB
    return bytes(m.peek(a) for a in range(start, end))


@pytest.mark.parametrize("name", sorted(programs()))
def test_typed_program_equals_host_tokeniser(name):
    source = programs()[name]
    assert typed_image(source) == host_image(source)
