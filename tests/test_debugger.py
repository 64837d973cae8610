"""The debugger, through its Python API and through `aim65 debug --commands` scripts."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from aim65.debugger import Debugger
from aim65.debugger.basicview import BasicView
from aim65.debugger.conditions import Expression, ExpressionError, parse_number
from aim65.debugger.console import Console
from aim65.frontend import scripted
from aim65.machine import Machine
from thesis.listing_model import run_listing
from peripherals.robot import Robot

REPO = Path(__file__).resolve().parents[1]
APPENDIX_A = REPO / "thesis" / "programs" / "appendix_a.bas"


def basic_machine(program: str | None = None, robot: bool = False):
    m = Machine()
    bot = Robot(m.user_via, m.scheduler, pps=2000.0) if robot else None
    scripted.boot(m, enter_basic=True)
    m.keyboard.type("\n\n")
    assert m.run(20_000_000) == "keywait"
    if program is not None:
        from basic.loader import load_program
        load_program(m, program)
    return m, bot


def run_debug(tmp_path, commands: str, keys: str | None = None, *extra) -> str:
    cmd_file = tmp_path / "commands.txt"
    cmd_file.write_text(commands)
    argv = [sys.executable, "-m", "cli", "debug", "--commands", str(cmd_file), *extra]
    if keys is not None:
        keys_file = tmp_path / "keys.txt"
        keys_file.write_text(keys)
        argv += ["--keys", str(keys_file)]
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc.stdout


# -- conditions and numbers ------------------------------------------------------

class _Cpu:
    a, x, y, sp, pc, p = 0x41, 3, 0, 0xFD, 0xE97A, 0x01


def test_conditions_read_registers_flags_and_memory():
    mem = {0x81: 10, 0x82: 2}
    peek = lambda a: mem.get(a, 0)  # noqa: E731
    assert Expression("A == $41 && X < 4").evaluate(_Cpu(), peek)
    assert Expression("C == 1 && Z == 0").evaluate(_Cpu(), peek)
    assert Expression("[$81] == 10 && w[$81] == $020A").evaluate(_Cpu(), peek)
    assert not Expression("!(A == %1000001)").evaluate(_Cpu(), peek)


def test_conditions_refuse_code():
    with pytest.raises(ExpressionError):
        Expression("__import__('os')")
    with pytest.raises(ExpressionError):
        Expression("A ==")


def test_numbers_and_labels():
    labels = {"OUTPUT": 0xE97A}
    assert parse_number("e97a", labels, radix=16) == 0xE97A
    assert parse_number("$E97A") == parse_number("0xE97A") == 0xE97A
    assert parse_number("output+2", labels, radix=16) == 0xE97C
    assert parse_number("330") == 330


# -- 6502 level ------------------------------------------------------------------

def test_step_over_jsr_to_output():
    m, _ = basic_machine()
    # a tiny program: LDA #'A'; JSR OUTPUT; BRK
    for i, b in enumerate([0xA9, 0x41, 0x20, 0x7A, 0xE9, 0xEA, 0x00]):
        m.poke(0x0300 + i, b)
    m.cpu.pc = 0x0300
    dbg = Debugger(m)
    dbg.step()
    assert m.cpu.pc == 0x0302
    sp = m.cpu.sp
    before = len(m.transcript)
    stop = dbg.next()
    assert stop.reason == "step"
    assert m.cpu.pc == 0x0305 and m.cpu.sp == sp
    assert m.transcript[before:] == "A"
    assert m.cpu.a == 0x41            # OUTPUT keeps A


def test_finish_returns_from_a_subroutine():
    m, _ = basic_machine()
    for i, b in enumerate([0xA9, 0x42, 0x20, 0x7A, 0xE9, 0xEA, 0x00]):
        m.poke(0x0300 + i, b)
    m.cpu.pc = 0x0300
    dbg = Debugger(m)
    dbg.step(2)                        # inside OUTPUT now
    assert m.cpu.pc == 0xE97A
    assert dbg.finish().reason == "finish"
    assert m.cpu.pc == 0x0305


def test_conditional_breakpoint_with_count():
    m, _ = basic_machine()
    dbg = Debugger(m)
    bp = dbg.break_at(0xE97A, condition="A == $35", count=1)     # OUTPUT of the character '5'
    m.keyboard.type("PRINT 1525\n")
    stop = dbg.cont(50_000_000)                 # BASIC echoes the typed '5'
    assert stop.reason == "break" and m.cpu.a == 0x35
    assert bp.hits == 1
    stop = dbg.cont(50_000_000)                 # ... and the second one, after the '2'
    assert stop.reason == "break" and m.cpu.a == 0x35 and bp.hits == 2
    dbg.delete(bp.id)
    # the '2' of the result is the first '2' from now on: a count of 2 is never reached
    bp2 = dbg.break_at(0xE97A, condition="A == $32", count=2)
    stop = dbg.cont(50_000_000)
    assert stop.reason == "keywait"
    assert bp2.hits == 1


def test_watch_reports_writes_and_history_records():
    m, _ = basic_machine()
    dbg = Debugger(m)
    w = dbg.watch(0x03E8, access="w")
    m.keyboard.type("POKE 1000,77\n")
    stop = dbg.cont(50_000_000)
    assert stop.reason == "watch" and "$03E8 = $4D" in stop.detail
    assert m.peek(1000) == 77
    assert w.hits == 1 and dbg.history
    assert len(dbg.history_lines(5)) == 5


def test_stepping_does_not_change_results():
    keys = "10 FOR I=1 TO 30:A=A+I*I:NEXT\n20 PRINT A\nRUN\n"
    plain, _ = basic_machine()
    plain.keyboard.type(keys)
    assert plain.run(100_000_000) == "keywait"
    stepped, _ = basic_machine()
    stepped.keyboard.type(keys)
    dbg = Debugger(stepped)
    dbg.break_at(0xE97A)                 # every OUTPUT
    dbg.watch(0x0300, 0x03FF, "rw")
    while True:
        stop = dbg.cont(100_000_000)
        if stop.reason != "break" and stop.reason != "watch":
            break
        dbg.step(3)
    assert stop.reason == "keywait"
    assert stepped.transcript == plain.transcript
    assert stepped.cycles == plain.cycles
    assert (stepped.cpu.pc, stepped.cpu.a, stepped.cpu.x, stepped.cpu.y, stepped.cpu.sp) == \
        (plain.cpu.pc, plain.cpu.a, plain.cpu.x, plain.cpu.y, plain.cpu.sp)
    assert [stepped.peek(a) for a in range(0x1000)] == [plain.peek(a) for a in range(0x1000)]


# -- BASIC level -------------------------------------------------------------------

def test_bline_at_520_of_appendix_a_reads_n_of_k():
    m, robot = basic_machine(APPENDIX_A.read_text(), robot=True)
    dbg = Debugger(m, robot)
    dbg.break_line(520)
    view = BasicView(m.peek)
    m.keyboard.type("RUN\n0,0,20,0,0,0\n")
    stop = dbg.cont(200_000_000)
    assert stop.reason == "bline"
    expected = run_listing((0, 0, 20, 0, 0, 0), "printed").counts
    assert view.evaluate("K") == 0
    assert view.evaluate("N(K)") == expected[0] - 496
    assert view.evaluate("D(0)") == expected[0]
    assert "520" in view.current()
    stop = dbg.cont(200_000_000)
    assert stop.reason == "bline" and view.evaluate("K") == 1
    assert view.evaluate("N(K)") == expected[1] - 496


def test_bstep_walks_statements_and_vars_decode():
    m, _ = basic_machine("10 A=1:B%=-2:C$=\"HI\"\n20 DIM Z(3):Z(2)=7.5\n30 END\n")
    dbg = Debugger(m)
    m.keyboard.type("RUN\n")
    dbg.break_line(20)
    assert dbg.cont(50_000_000).reason == "bline"
    view = BasicView(m.peek)
    names = {v.name: v.value for v in view.variables()}
    assert names == {"A": " 1", "B%": -2, "C$": "HI"}
    stop = dbg.bstep()
    assert stop.reason == "bstep"
    stop = dbg.bstep()
    assert stop.reason == "bstep"
    dbg.bstep()
    arrays = view.arrays()
    assert arrays[0][0] == "Z" and arrays[0][1] == [4] and arrays[0][2][2] == " 7.5"
    assert view.evaluate("Z(2)*2+A") == 16.0
    assert [line.strip() for line in view.listing()] == ['10 A=1:B%=-2:C$="HI"', "20 DIM Z(3):Z(2)=7.5",
                                                         "30 END"]


# -- the command line ---------------------------------------------------------------

def test_commands_script_covers_every_command(tmp_path):
    prog = tmp_path / "prog.bas"
    prog.write_text(APPENDIX_A.read_text())
    script = """
help
registers
disasm
step 2
cycles
bline 520
watch via ORB w
break
disable 2
continue
line
print N(K)
print K
vars
list 500-540
enable 2
continue
via
legs
delete 2
break load 1
continue
continue
delete 1
delete 3
break pb4
continue
delete 4
break OUTPUT if A == $4D
continue
history 3
next
finish
until e97a
mem 0073 16
fill 0300 4 ea
mem 0300 4
trace {trace}
step 5
trace off
delete
bstep
quit
""".format(trace=tmp_path / "trace.txt")
    out = run_debug(tmp_path, script, "\n\nRUN\n0,0,20,0,0,0\n",
                    "--basic", "--load", str(prog), "--pps", "500")
    assert "[bline]" in out and "line 520" in out
    expected = run_listing((0, 0, 20, 0, 0, 0), "printed").counts
    lines = out.splitlines()
    assert str(expected[0] - 496) in lines[lines.index("(aim65) print N(K)") + 1]
    assert "#2 watch w VIA ORB" in out
    assert "[watch]" in out and "$A000" in out
    assert "register" in out and "PB4" in out
    assert "0300  EA EA EA EA" in out
    trace = (tmp_path / "trace.txt").read_text().splitlines()
    assert len(trace) == 5
    assert "[event]" in out and "load" in out
    assert "unknown command" not in out and "error:" not in out


def test_bad_command_line_gives_one_line(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "cli", "debug", "--commands", str(tmp_path / "nope")],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr


def test_console_reports_bad_input_without_traceback():
    m, _ = basic_machine()
    import io
    out = io.StringIO()
    console = Console(Debugger(m), out)
    console.execute("break nowhere")
    console.execute("mem zz")
    console.execute("frobnicate")
    console.execute("watch via XYZ")
    text = out.getvalue()
    assert text.count("error:") == 3 and "unknown command" in text
