"""The debugger's BASIC view on our BASIC: bline, bstep, line, list, vars, print of variables.

Everything is read from the genuine zero page (TXTTAB, VARTAB, ARYTAB, STREND,
CURLIN, TXTPTR) and statement starts are found at the break check and CHRGET, so
nothing here depends on our ROM's labels.
"""
from __future__ import annotations

import io

import pytest

from basic.debugview import BasicView
from aim65.debugger import Debugger
from aim65.debugger.console import Console
from basic.session import boot_basic, machine_with_basic

PROGRAM = ('10 A=1:B%=-2:C$="HI"\n20 DIM Z(3):Z(2)=7.5\n30 FOR K=1 TO 12\n40 S=S+K\n50 NEXT\n'
           '60 END\n')
RUN_LIMIT = 50_000_000


@pytest.fixture
def session():
    """(machine, debugger, console, its output) with PROGRAM in memory, BASIC at its prompt."""
    m = machine_with_basic()
    boot_basic(m, program=PROGRAM)
    dbg = Debugger(m, basic=BasicView(m.peek))
    out = io.StringIO()
    yield m, dbg, Console(dbg, out), out
    m.close()


def run(console, out, *commands) -> str:
    out.seek(0)
    out.truncate()
    for command in commands:
        console.execute(command)
    return out.getvalue()


def test_bline_stops_when_the_line_starts(session):
    m, dbg, console, out = session
    dbg.break_line(20)
    m.type("RUN\n")
    stop = dbg.cont(RUN_LIMIT)
    assert (stop.reason, stop.detail) == ("bline", "#1 BASIC line 20 starts")
    assert dbg.basic.line_number() == 20
    assert run(console, out, "line") == "line 20, TXTPTR=$022C\n 20 DIM Z(3):Z(2)=7.5\n    ^\n"


def test_bline_condition_reads_basic_variables(session):
    m, dbg, console, out = session
    dbg.break_line(40, "K==3")
    m.type("RUN\n")
    assert dbg.cont(RUN_LIMIT).reason == "bline"
    assert run(console, out, "print K", "print S") == "$03 (3)\n$03 (3)\n"


def test_bline_condition_numbers_are_hex_and_plus_is_decimal(session):
    m, dbg, console, out = session
    hex_point = dbg.break_line(40, "K==10")          # K never reaches 16
    dbg.break_line(40, "K==+10")
    m.type("RUN\n")
    assert dbg.cont(RUN_LIMIT).detail == "#2 BASIC line 40 starts"
    assert run(console, out, "print K") == "$0A (10)\n"
    assert hex_point.hits == 0


def test_bline_fires_once_per_entry_not_for_a_next_inside_the_line(session):
    m, dbg, console, out = session
    m.type("10 FOR I=1 TO 3:A=A+I:NEXT\n20 END\n")
    dbg.break_line(10)
    m.type("RUN\n")
    assert dbg.cont(RUN_LIMIT).reason == "bline"
    assert dbg.cont(RUN_LIMIT).reason == "keywait"
    assert dbg.points.get(1).hits == 1


def test_bline_fires_again_when_a_goto_reenters_the_line(session):
    m, dbg, console, out = session
    m.type("10 A=A+1:IF A<3 THEN GOTO 10\n20 END\n")
    point = dbg.break_line(10)
    m.type("RUN\n")
    for _ in range(3):
        assert dbg.cont(RUN_LIMIT).reason == "bline"
    assert dbg.cont(RUN_LIMIT).reason == "keywait" and point.hits == 3


def test_bline_count_stops_from_the_nth_start(session):
    m, dbg, console, out = session
    dbg.break_line(40, count=5)
    m.type("RUN\n")
    dbg.cont(RUN_LIMIT)
    assert run(console, out, "print K") == "$05 (5)\n"


def test_bline_condition_with_at_for_a_hex_looking_variable(session):
    m, dbg, console, out = session
    text = run(console, out, "bline 20 if C==2")
    assert text == "#1 bline 20 if C==2  hits=0\nnote: C read as hex; write @C for a BASIC variable\n"
    assert run(console, out, "bline 20 if @C$==\"HI\"") == '#2 bline 20 if @C$=="HI"  hits=0\n'
    m.type("RUN\n")
    assert dbg.cont(RUN_LIMIT).detail == "#2 BASIC line 20 starts"


def test_bstep_walks_the_statements(session):
    m, dbg, console, out = session
    dbg.break_line(10)
    m.type("RUN\n")
    dbg.cont(RUN_LIMIT)
    text = run(console, out, "bstep", "bstep", "bstep")
    lines = [line for line in text.splitlines() if not line.startswith(("[bstep]", "| "))]
    assert lines == ["line 10, TXTPTR=$021A", ' 10 A=1:B%=-2:C$="HI"', "        ^",
                     "line 10, TXTPTR=$0220", ' 10 A=1:B%=-2:C$="HI"', "              ^",
                     "line 20, TXTPTR=$022C", " 20 DIM Z(3):Z(2)=7.5", "    ^"]
    first = [line for line in text.splitlines() if line.startswith("[bstep]")][0]
    assert first.startswith("[bstep] PC=$") and first.endswith("  line 10")


def test_bstep_does_not_change_what_the_program_computes(session):
    m, dbg, console, out = session
    m.type("RUN\n")
    while dbg.bstep(RUN_LIMIT).reason == "bstep":
        pass
    assert run(console, out, "print S") == "$4E (78)\n"


def test_line_in_direct_mode(session):
    m, dbg, console, out = session
    assert run(console, out, "line") == "direct mode, TXTPTR=$0016\n"


def test_list_all_and_ranges(session):
    m, dbg, console, out = session
    assert run(console, out, "list") == \
        ' 10 A=1:B%=-2:C$="HI"\n 20 DIM Z(3):Z(2)=7.5\n 30 FOR K=1 TO 12\n 40 S=S+K\n 50 NEXT\n 60 END\n'
    assert run(console, out, "list 20-40") == " 20 DIM Z(3):Z(2)=7.5\n 30 FOR K=1 TO 12\n 40 S=S+K\n"
    assert run(console, out, "list 30") == " 30 FOR K=1 TO 12\n"
    assert run(console, out, "list 50-") == " 50 NEXT\n 60 END\n"
    assert run(console, out, "list 41-49") == "no BASIC lines there\n"


def test_vars_decodes_every_kind(session):
    m, dbg, console, out = session
    assert run(console, out, "vars") == "no variables\n"
    dbg.break_line(40, "K==3")
    m.type("RUN\n")
    dbg.cont(RUN_LIMIT)
    assert run(console, out, "vars") == ("A      real      1\n"
                                         "B%     integer  -2\n"
                                         'C$     string   "HI"\n'
                                         "K      real      3\n"
                                         "S      real      3\n"
                                         "Z(3)   0,  0,  7.5,  0\n")


def test_print_of_array_elements_strings_and_arithmetic(session):
    m, dbg, console, out = session
    dbg.break_line(40, "K==3")
    m.type("RUN\n")
    dbg.cont(RUN_LIMIT)
    assert run(console, out, "print Z(2)", "print Z(2)*2", "print C$", "print K*2+@A", "print B%") == \
        '7.5\n$0F (15)\n"HI"\n$07 (7)\n-2\n'


def test_print_of_an_array_element_outside_its_dim(session):
    m, dbg, console, out = session
    dbg.break_line(40)
    m.type("RUN\n")
    dbg.cont(RUN_LIMIT)
    assert run(console, out, "print Z(4)") == "error: ?BS: Z(4) is outside DIM Z(3)\n"
