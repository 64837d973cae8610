"""Every debugger command with its exact output, and one line for every bad input.

The machine has no monitor and runs the program below from RAM, so the
cycles are those of the 6502's table (the machine starts at cycle 7, after reset).
"""
from __future__ import annotations

import io

import pytest

from aim65.config import MachineConfig
from basic.debugview import BasicView
from aim65.debugger import Debugger
from aim65.debugger.console import HELP, Console, typed_text
from aim65.machine import Machine

# 0300 A9 41     LDA #$41        2
# 0302 20 10 03  JSR $0310       6
# 0305 8D 00 04  STA $0400       4
# 0308 4C 08 03  JMP $0308       3
# 0310 E8        INX             2
# 0311 60        RTS             6
CODE = {0x0300: [0xA9, 0x41, 0x20, 0x10, 0x03, 0x8D, 0x00, 0x04, 0x4C, 0x08, 0x03],
        0x0310: [0xE8, 0x60]}
START = 7


@pytest.fixture
def con():
    m = Machine(MachineConfig(monitor="none"))
    for addr, data in CODE.items():
        for i, b in enumerate(data):
            m.poke(addr + i, b)
    m.cpu.pc, m.cpu.sp = 0x0300, 0xFD
    out = io.StringIO()
    console = Console(Debugger(m, basic=BasicView(m.peek)), out)

    def run(*commands) -> str:
        out.seek(0)
        out.truncate()
        for command in commands:
            console.execute(command)
        return out.getvalue()
    run.machine, run.console = m, console
    return run


# -- run control ---------------------------------------------------------------------

def test_step(con):
    assert con("step") == ("[step] PC=$0302 cycles=9\n"
                           "PC=0302 A=41 X=00 Y=00 SP=FD P=34 ..-B.I..   JSR $0310\n")


def test_step_n(con):
    assert con("step 3") == ("[step] PC=$0311 cycles=17\n"
                             "PC=0311 A=41 X=01 Y=00 SP=FB P=34 ..-B.I..   RTS\n")


def test_next(con):
    assert con("s", "next").splitlines()[2:] == ["[next] PC=$0305 cycles=23",
                                                 "PC=0305 A=41 X=01 Y=00 SP=FD P=34 ..-B.I..   STA $0400"]


def test_finish(con):
    assert con("step 2", "finish").splitlines()[2:] == [
        "[finish] PC=$0305 cycles=23", "PC=0305 A=41 X=01 Y=00 SP=FD P=34 ..-B.I..   STA $0400"]


def test_until(con):
    assert con("until 0308") == ("[until] PC=$0308 cycles=27\n"
                                 "PC=0308 A=41 X=01 Y=00 SP=FD P=34 ..-B.I..   JMP $0308\n")


def test_continue_with_a_cycle_limit(con):
    assert con("continue 100") == "[limit] PC=$0308 cycles=108  100 cycles\n"


# -- breakpoints, watches ------------------------------------------------------------------

def test_break_and_continue(con):
    assert con("break 0310", "continue") == ("#1 break $0310  hits=0\n"
                                            "[break] PC=$0310 cycles=15  #1 break $0310  hits=1\n"
                                            "PC=0310 A=41 X=00 Y=00 SP=FB P=34 ..-B.I..   INX\n")


def test_break_with_condition_and_count(con):
    assert con("break 0308 if A==41 count 3") == "#1 break $0308 if A==41 ignore 2  hits=0\n"
    con("continue")
    assert con.machine.cycles == 27 + 2 * 3 and con.console.dbg.points.get(1).hits == 3


def test_break_on_a_label(con):
    assert con("break OUTPUT") == "#1 break $E97A (OUTPUT)  hits=0\n"


def test_break_lists_every_point(con):
    assert con("break") == "no breakpoints, watches or catches\n"
    con("break 0310", "watch 0400", "watch via ORB r")
    assert con("break") == ("#1 break $0310  hits=0\n"
                            "#2 watch store $0400  hits=0\n"
                            "#3 watch load user_via ORB ($A000)  hits=0\n")


def test_watch(con):
    assert con("watch 0400-04FF w", "continue") == (
        "#1 watch store $0400-$04FF  hits=0\n"
        "[watch] PC=$0308 cycles=27  #1 store $0400 = $41 by $0305\n"
        "PC=0308 A=41 X=01 Y=00 SP=FD P=34 ..-B.I..   JMP $0308\n")


def test_disable_enable_ignore_delete(con):
    con("break 0310")
    assert con("disable 1") == "#1 break $0310  hits=0 [disabled]\n"
    assert con("enable 1") == "#1 break $0310  hits=0\n"
    assert con("ignore 1 4") == "#1 break $0310 ignore 4  hits=0\n"
    assert con("delete 1") == "deleted #1\n"
    assert con("delete") == "deleted every breakpoint, watch and catch\n"


def test_catch_without_a_robot(con):
    assert con("catch load") == \
        "error: no peripheral reports events (run without --no-robot for the robot's)\n"


# -- machine state ---------------------------------------------------------------------------

def test_registers_show_and_set_in_hex(con):
    assert con("registers") == "PC=0300 A=00 X=00 Y=00 SP=FD P=34 ..-B.I..\n"
    assert con("registers A=41 X=+10 P=B5") == "PC=0300 A=41 X=0A Y=00 SP=FD P=B5 N.-B.I.C\n"


def test_registers_and_break_conditions_agree_on_numbers(con):
    con("registers A=41", "break 0300 if A==41")
    assert con.console.dbg.points.get(1).condition.evaluate(con.console.dbg.context()) == 1


def test_mem(con):
    assert con("mem 0300 16") == "0300  A9 41 20 10 03 8D 00 04 4C 08 03 00 00 00 00 00  .A .....L.......\n"


def test_fill(con):
    assert con("fill 0400 5 EA 60", "mem 0400 5") == ("filled $0400-$0404\n"
                                                      "0400  EA 60 EA 60 EA" + " " * 33 + "  .`.`.\n")


def test_disasm(con):
    assert con("disasm 0300 3") == (">0300  A9 41                LDA #$41\n"
                                    " 0302  20 10 03             JSR $0310\n"
                                    " 0305  8D 00 04             STA $0400\n")


def test_disasm_shows_documented_names(con):
    con.machine.poke(0x0300, 0x20)
    con.machine.poke(0x0301, 0x7A)
    con.machine.poke(0x0302, 0xE9)
    assert con("disasm 0300 1") == ">0300  20 7A E9             JSR OUTPUT\n"


def test_history(con):
    assert con("history") == "no instructions stepped yet\n"
    con("step 2")
    assert con("history 1") == "           9 0302 A=41 X=00 Y=00 SP=FD P=34  JSR $0310\n"


def test_trace(con, tmp_path):
    path = tmp_path / "trace.txt"
    assert con(f"trace {path}") == f"tracing every instruction to {path}\n"
    con("step 2")
    assert con("trace off") == "trace off\n"
    assert path.read_text() == ("           7 0300 A=00 X=00 Y=00 SP=FD P=34  LDA #$41\n"
                                "           9 0302 A=41 X=00 Y=00 SP=FD P=34  JSR $0310\n")


def test_cycles(con):
    con("step 2")
    assert con("cycles") == "15 cycles = 0.000015 s of emulated time at 1 MHz\n"


def test_where(con):
    assert con("where 0300", "where A010", "where E97A", "where B000") == (
        "$0300 ram\n$A010 user_via ORB\n$E97A Z23 OUTPUT\n$B000 Z26\n")


def test_print(con):
    assert con("print A", "print +65", "print [0301]", "print w[0303] + 2", "print OUTPUT") == (
        "$00 (0)\n$41 (65)\n$41 (65)\n$0312 (786)\n$E97A (59770)\n")


def test_via(con):
    text = con("via")
    assert text.splitlines()[:3] == ["name       user VIA", "cycle      7", "ORA        $00"]


def test_legs_without_a_robot(con):
    assert con("legs") == "no robot attached\n"


# -- typing -------------------------------------------------------------------------------------

def test_type_backslash_n_is_return(con):
    assert con("type RUN\\n") == "typed 4 keys\n"
    assert typed_text("RUN\\n") == "RUN\n"


def test_type_in_quotes(con):
    assert con('type "RUN\\n"') == "typed 4 keys\n"
    assert typed_text('"A B\\n"') == "A B\n" and typed_text('PRINT "HI"\\n') == 'PRINT "HI"\n'
    assert typed_text("A\\\\B") == "A\\B"


def test_keys_notation(con):
    assert con("keys M{ESC}") == "typed 2 keys\n"


# -- help and bad input ---------------------------------------------------------------------------

def test_help_for_one_command(con):
    assert con("help until") == "until ADDR\n    run until PC reaches ADDR\n    aliases: u\n"
    assert con("help s") == "step [N]\n    execute N instructions (default 1)\n    aliases: s\n"


def test_help_lists_every_command_and_how_to_write_decimal(con):
    text = con("help")
    for usage, _ in HELP.values():
        assert usage in text
    assert "decimal is written +65" in text


@pytest.mark.parametrize("command, message", [
    ("until", "error: until needs an address: until ADDR (e.g. until E97A or until OUTPUT)\n"),
    ("step -1", "error: step must be 1 or more, not -1\n"),
    ("step x", "error: step must be a decimal number, not 'x'\n"),
    ("frobnicate", "unknown command 'frobnicate' (help lists the commands)\n"),
    ("break nowhere if", "error: break: a condition must follow if\n"),
    ("break 0300 if A==", "error: a value expected, found the end in 'A=='\n"),
    ("mem 10000", "error: 10000 is $10000, not an address ($0000-$FFFF)\n"),
    ("watch via XYZ", "error: unknown VIA register 'XYZ': one of ORB ORA DDRB DDRA T1C-L T1C-H T1L-L "
                      "T1L-H T2C-L T2C-H SR ACR PCR IFR IER ORA-NH\n"),
    ("watch 0400 x", "error: a watch is on load, store or both (r, w, rw), not 'x'\n"),
    ("delete 9", "error: no breakpoint, watch or catch #9\n"),
    ("registers Q=1", "error: unknown register 'Q': A X Y SP P PC\n"),
    ("registers A=100", "error: A takes $FF at most, not $100\n"),
    ("registers A", "error: registers: write REG=VALUE, not 'A'\n"),
    ("fill 0400 2 100", "error: $100 is not a byte\n"),
    ("help nothing", "error: no command 'nothing' (help lists the commands)\n"),
    ("trace", "error: usage: trace FILE | trace off\n"),
    ("print", "error: usage: print EXPR\n"),
    ("print (1", "error: ')' expected, found the end in '(1'\n"),
])
def test_bad_input_gives_one_line(con, command, message):
    assert con(command) == message
    assert con.machine.cpu.pc == 0x0300


def test_comments_and_empty_lines_do_nothing(con):
    assert con("", "# a comment", "   ") == ""


def test_quit(con):
    con("quit")
    assert con.console.quit
