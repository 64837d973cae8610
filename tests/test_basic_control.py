"""Our BASIC's program and control statements, line editor and cold start, through the trap harness.

The expected transcripts are derived from aim65-basic.md (sections 2-8 and
11-15); the harness writes CR as a newline and PSLS as a backspace.
"""
from __future__ import annotations

import pytest

from basic.build import basic_rom
from basic.trapharness import TrapHarness, _Memory

BANNER = "\nMEMORY SIZE? \nWIDTH? \n\n 3566 BYTES FREE\n\n  AIM 65 BASIC V1.1\n\n"


def run(keys: str, ram_kib: int = 4, cycles: int = 30_000_000) -> str:
    return TrapHarness(basic_rom().image, ram_kib, keys).run(cycles)


def session(lines: str) -> str:
    """Run typed lines after the default dialogue; return what follows the banner."""
    out = run("\n\n" + lines)
    assert out.startswith(BANNER)
    return out[len(BANNER):]


def harness_after(lines: str) -> TrapHarness:
    h = TrapHarness(basic_rom().image, 4, "\n\n" + lines)
    h.run(30_000_000)
    return h


def peek(h: TrapHarness, addr: int, n: int) -> list[int]:
    return [h.mem[a] for a in range(addr, addr + n)]


# ---- cold start (section 2) ------------------------------------------------

def test_cold_start_default_dialogue():
    assert run("\n\n") == BANNER


def test_cold_start_memory_size_number_and_width():
    out = run("2048\n40\n")
    assert out == "\nMEMORY SIZE? 2048\nWIDTH? 40\n\n 1518 BYTES FREE\n\n  AIM 65 BASIC V1.1\n\n"
    h = TrapHarness(basic_rom().image, 4, "2048\n25\n")
    h.run(5_000_000)
    assert h.mem[0x12] == 25 and h.mem[0x13] == 20      # comma limit = n - n mod 10


def test_cold_start_bad_memory_size_repeats():
    assert run("X\n\n\n") == "\nMEMORY SIZE? X\n\n?SN ERROR" + BANNER


def test_cold_start_width_out_of_range_asks_again():
    out = run("\n10\n300\n30\n")
    assert out.startswith("\nMEMORY SIZE? \nWIDTH? 10\nWIDTH? 300\nWIDTH? 30\n\n 3566 BYTES FREE")


def test_cold_start_replies_as_the_genuine_rom_takes_them():
    # MEMORY SIZE?: a number with anything after it is ?SN; memory must end above TXTTAB
    # ($0212 = 530), else ?OM once WIDTH? is answered, and the dialogue starts again
    assert run("530\n\n531\n\n") == ("\nMEMORY SIZE? 530\nWIDTH? \n\n?OM ERROR"
                                       "\nMEMORY SIZE? 531\nWIDTH? \n\n 1 BYTES FREE\n\n"
                                       "  AIM 65 BASIC V1.1\n\n")
    assert run("40.\n").startswith("\nMEMORY SIZE? 40.\n\n?SN ERROR\nMEMORY SIZE? ")
    # WIDTH?: the number the reply starts with (17X is 17; +20 and 1.6E1 are asked again)
    out = run("\n+20\n1.6E1\n17X\n")
    assert out.startswith("\nMEMORY SIZE? \nWIDTH? +20\nWIDTH? 1.6E1\nWIDTH? 17X\n\n 3566 BYTES FREE")
    h = TrapHarness(basic_rom().image, 4, "\n20 X\n")
    h.run(5_000_000)
    assert h.mem[0x12] == 20 and h.mem[0x13] == 20


def test_cold_start_page_zero_setup():
    h = harness_after("")
    m = h.mem
    assert m[0x12] == 20 and m[0x13] == 10
    assert (m[0x73], m[0x74]) == (0x12, 0x02) and m[0x211] == 0
    assert peek(h, 0xD7, 4) == [0x80, 0x4F, 0xC7, 0x52]
    for vec in (0x03, 0xBB):                           # USR and ATN: JMP $BF87, as the genuine ROM
        assert peek(h, vec, 3) == [0x4C, 0x87, 0xBF]   # ($BF87 -> FCERR: the header test below)
    assert m[0x00] == 0x4C and m[0x01] | m[0x02] << 8 == basic_rom().labels["CRDO"]
    assert (m[0x7F], m[0x80]) == (0x00, 0x10)          # MEMSIZ = $1000 with 4K


def test_rom_header_and_fixed_entries_are_the_genuine_ones():
    rom = basic_rom()
    img, lab = rom.image, rom.labels
    assert img[:10] == bytes.fromhex("4CA3CE 4C7FB2 FEBE D1C0")     # aim65-basic.md 3
    for addr, target in ((0xCEA3, "COLD"), (0xB27F, "WARM"), (0xBEFE, "AYINT"), (0xC0D1, "GIVAYF"),
                         (0xBF87, "FCERR")):
        off = addr - 0xB000
        assert img[off:off + 3] == bytes([0x4C, lab[target] & 0xFF, lab[target] >> 8]), hex(addr)


def test_usr_and_atn_default_to_the_genuine_fc_entry():
    out = session("PRINT PEEK(4);PEEK(5);PEEK(188);PEEK(189)\nPRINT ATN(1)\n"
                  "POKE 4,0:POKE 5,0:POKE 4,135:POKE 5,191:PRINT USR(1)\n")
    assert out.split("\n")[1] == " 135  191  135  191 "
    assert out.count("?FC ERROR") == 2


def test_memory_probe_stops_at_a000():
    out = run("\n\n", ram_kib=40)
    assert " 40430 BYTES FREE" in out


# ---- program storage and crunch (sections 5, 8) ------------------------------

def test_worked_line_dump():
    h = harness_after("10 FORI=1TO9:PRINT I;:NEXT\n")
    assert peek(h, 0x212, 20) == [0x24, 0x02, 0x0A, 0x00, 0x81, 0x49, 0xAC, 0x31, 0x9E, 0x39, 0x3A,
                                  0x97, 0x20, 0x49, 0x3B, 0x3A, 0x82, 0x00, 0x00, 0x00]


@pytest.mark.parametrize("text, crunched", [
    ('DATA TO,"TO":REM', [0x83, 0x20, 0x54, 0x4F, 0x2C, 0x22, 0x54, 0x4F, 0x22, 0x3A, 0x8E]),
    ("TOTAL", [0x9E, 0x54, 0x41, 0x4C]),
    ("DONE", [0x44, 0x90, 0x45]),
    ("A>=B<>C", [0x41, 0xAB, 0xAC, 0x42, 0xAD, 0xAB, 0x43]),
    ("GO TO 40", [0xC5, 0x20, 0x9E, 0x20, 0x34, 0x30]),
    ("X=1E-5", [0x58, 0xAC, 0x31, 0x45, 0xA5, 0x35]),
    ('?"A B" TO', [0x97, 0x22, 0x41, 0x20, 0x42, 0x22, 0x20, 0x9E]),
    ("REM GOTO ?", [0x8E, 0x20, 0x47, 0x4F, 0x54, 0x4F, 0x20, 0x3F]),
    ("print 1", [0x70, 0x72, 0x69, 0x6E, 0x74, 0x20, 0x31]),
    ("PRINT TAB(3);SPC(2)", [0x97, 0x20, 0x9D, 0x33, 0x29, 0x3B, 0xA0, 0x32, 0x29]),
])
def test_crunch_rules(text, crunched):
    h = harness_after(f"7   {text}\n")
    n = len(crunched)
    assert peek(h, 0x216, n + 1) == crunched + [0]
    link = h.mem[0x212] | h.mem[0x213] << 8
    assert link == 0x216 + n + 1 and peek(h, link, 2) == [0, 0]


def test_lines_kept_in_order_replaced_and_deleted():
    h = harness_after("30 REM C\n10 REM A\n20 REM B\n20 REM BB\n30\n")
    p, seen = 0x212, []
    while h.mem[p + 1]:
        seen.append(h.mem[p + 2] | h.mem[p + 3] << 8)
        text = []
        q = p + 4
        while h.mem[q]:
            text.append(h.mem[q])
            q += 1
        seen.append(bytes(text))
        p = h.mem[p] | h.mem[p + 1] << 8
    assert seen == [10, b"\x8e A", 20, b"\x8e BB"]
    vartab = h.mem[0x75] | h.mem[0x76] << 8
    assert vartab == p + 2


def test_line_number_limit():
    assert session("63999 REM\n64000 REM\nLIST\n") == (
        "63999 REM\n64000 REM\n\n?SN ERROR\nLIST\n\n 63999 REM\n")


# ---- LIST (section 11) -------------------------------------------------------

LISTING = ("10 FORI=1TO9:PRINT I;:NEXT\n20 GO TO 40\n  15  PRINT  \"X\" \n30 ?\"Q\"\n"
           "40 REM TOTAL DONE\n50 DATA TO,\"TO\":REM X\n")


def test_list_forms():
    out = session(LISTING + "LIST\nLIST 20\nLIST 15-30\nLIST -15\nLIST 30-\n")
    lines = {10: " 10 FORI=1TO9:PRINT I;:NEXT", 15: ' 15 PRINT  "X" ', 20: " 20 GO TO 40",
             30: ' 30 PRINT"Q"', 40: " 40 REM TOTAL DONE", 50: ' 50 DATA TO,"TO":REM X'}

    def listing(nums, stopped):
        # CR LF before each line; a range that stops at a higher line ends with one more
        return "\n" + "\n".join(lines[n] for n in nums) + ("\n" if stopped else "") + "\n"
    want = (LISTING + "LIST\n" + listing([10, 15, 20, 30, 40, 50], False)
            + "LIST 20\n" + listing([20], True) + "LIST 15-30\n" + listing([15, 20, 30], True)
            + "LIST -15\n" + listing([10, 15], True) + "LIST 30-\n" + listing([30, 40, 50], False))
    assert out == want


def test_list_empty_and_bad_range():
    assert session("LIST\nLIST X\n") == "LIST\n\nLIST X\n\n?SN ERROR\n"


# ---- errors and direct mode (sections 3, 12) ---------------------------------

@pytest.mark.parametrize("line, code", [
    ("GOTO 100", "US"), ("RETURN", "RG"), ("NEXT", "NF"), ("CONT", "CN"),
    ("GO SUB 100", "SN"), ("END 5", "SN"), ("CLEAR 5", "SN"), ("print", "SN"),
])
def test_direct_errors(line, code):
    assert session(line + "\n") == f"{line}\n\n?{code} ERROR\n"


def test_error_in_program_names_the_line():
    assert session("10 GOTO 20\n20 GOTO 99\nRUN\n") == "10 GOTO 20\n20 GOTO 99\nRUN\n\n?US ERROR IN  20\n"


def test_empty_line_prints_nothing():
    assert session("\n\nLIST\n") == "\n\nLIST\n\n"


# ---- flow: GOTO, GO TO, GOSUB limits, STOP/END/CONT ----------------------------

def test_stop_end_cont():
    out = session("10 GOTO 30\n20 END\n30 STOP\n40 GO TO 20\nRUN\nCONT\nCONT\nSTOP\n")
    # CONT after STOP: 40 GO TO 20, END; CONT after END: line 30 again
    assert out == ("10 GOTO 30\n20 END\n30 STOP\n40 GO TO 20\nRUN\n\n BREAK IN  30\n"
                   "CONT\n\nCONT\n\n BREAK IN  30\nSTOP\n\n BREAK\n")


def test_cont_impossible_after_edit():
    out = session("10 STOP\nRUN\n20 END\nCONT\n")
    assert out == "10 STOP\nRUN\n\n BREAK IN  10\n20 END\nCONT\n\n?CN ERROR\n"


def test_run_from_line():
    assert session("10 STOP\n20 STOP\nRUN 20\n") == "10 STOP\n20 STOP\nRUN 20\n\n BREAK IN  20\n"


def test_gosub_return_and_return_without_gosub():
    out = session("10 GOSUB 100:GOSUB 100:STOP:END\n100 RETURN\nRUN\nCONT\n")
    assert out.endswith("RUN\n\n BREAK IN  10\nCONT\n\n")
    assert session("10 RETURN\nRUN\n").endswith("?RG ERROR IN  10\n")


class _BreakMemory(_Memory):
    """F1 held (PB7 low while PA7 is driven low) once `after` reads of DRB2 have passed."""

    def __init__(self, ram_top: int, after: int) -> None:
        super().__init__(ram_top)
        self.reads = 0
        self.after = after

    def __getitem__(self, addr):
        if isinstance(addr, int) and addr & 0xFFFF == 0xA482:
            self.reads += 1
            pressed = self.reads > self.after and self.data[0xA480] == 0x7F
            return 0x7F if pressed else 0xFF
        return super().__getitem__(addr)


def test_break_key_stops_a_running_program_and_cont_resumes():
    h = TrapHarness(basic_rom().image, 4, "\n\n10 GOTO 10\nRUN\n")
    mem = _BreakMemory(4096, after=200)
    mem.data = h.mem.data
    h.mem = h.cpu.memory = mem
    out = h.run(30_000_000)
    assert out.endswith("RUN\n\n BREAK IN  10\n")


# ---- line editor (section 13) ----------------------------------------------

def test_delete_key_and_cancel():
    out = session("10 REM ABX\x7fC\n20 REM @\nLIST\n")
    assert out == "10 REM ABX\bC\n20 REM @\n\nLIST\n\n 10 REM ABC\n"


def test_delete_on_empty_line_and_controls():
    out = session("\x7f10 REM A\x01B\x07C\n\x7e\x7dLIST\n")
    assert out == "\n10 REM A\x01B\x07C\nLIST\n\n 10 REM AB\x07C\n"


def test_line_length_limit_rings_the_bell():
    text = "10 REM " + "Y" * 70
    out = session(text + "\nLIST\n")
    kept = text[:71]
    assert out == kept + "\x07" * (len(text) - 71) + "\n" + "LIST\n\n " + kept + "\n"


def test_ctrl_o_suppresses_output_until_the_next_prompt():
    # as the genuine ROM does (../shared/conformance/fuzz_09, 11, 13, 31, 71): output is
    # off from the CTRL-O on, through the line's run, until the prompt that follows it
    # (a stored line has none); a second CTRL-O turns it back on and is echoed
    out = session("\x0f10 REM X\nLIST\n\x0fLIST\n")
    assert out == "\n\n"
    out = session("PRINT 3\x0f\nPRINT \x0f4\x0f\n")
    assert out == "PRINT 3\nPRINT \x0f\n 4 \n\n"


def test_save_lists_to_the_output_device():
    # the harness's WHEREO/DU11 do nothing, so the saved text shows on the terminal
    out = session("10 REM A\n20 REM B\nSAVE\n")
    assert out == "10 REM A\n20 REM B\nSAVE\n \n 10 REM A\n 20 REM B\n\n\x1a\n"


def test_load_merges_lines_until_ctrl_z():
    out = session("10 REM OLD\nLOAD\n20 REM NEW\n\x1aLIST\n")
    assert out == "10 REM OLD\nLOAD\n\n20 REM NEW\nLIST\n\n 10 REM OLD\n 20 REM NEW\n"


# ---- FOR/NEXT, IF, ON (needs the evaluator and the float core) ---------------

def test_20_nested_parentheses_inside_deep_loops():
    expr = "(" * 20 + "7" + ")" * 20
    assert session(f"PRINT {expr}\n").endswith(" 7 \n\n")


def test_for_next_semantics():
    out = session("FOR I=1 TO 3:PRINT I;:NEXT:PRINT I\n"
                  "FOR I=3 TO 1 STEP -1:FOR J=1 TO 2:NEXT J,I:PRINT I;J\n"
                  "FOR I=1 TO 2:FOR I=5 TO 6:NEXT:NEXT\n")
    assert out == ("FOR I=1 TO 3:PRINT I;:NEXT:PRINT I\n 1  2  3  4 \n\n"
                   "FOR I=3 TO 1 STEP -1:FOR J=1 TO 2:NEXT J,I:PRINT I;J\n 0  3 \n\n"
                   "FOR I=1 TO 2:FOR I=5 TO 6:NEXT:NEXT\n\n?NF ERROR\n")


def test_for_needs_a_simple_real_variable():
    assert session("FOR I%=1 TO 2\n").endswith("?SN ERROR\n")
    assert session("FOR I(0)=1 TO 2\n").endswith("?SN ERROR\n")
    # a string variable: the genuine ROM's LET stores the value, FOR wants a number after TO
    assert session("FOR A$=\"X\" TO 2\n").endswith("?TM ERROR\n")
    assert session("FOR A$=\"X\"\n").endswith("?SN ERROR\n")
    assert session("FOR A$=1 TO 2\n").endswith("?TM ERROR\n")


def test_next_in_a_loop_inside_a_gosub_and_return_drops_it():
    out = session("10 GOSUB 100:PRINT \"BACK\":END\n100 FOR I=1 TO 3:PRINT I;:RETURN\nRUN\n")
    assert out.endswith("RUN\n 1 BACK\n\n")


def test_if_then_goto_and_on():
    prog = ("10 IF 0 THEN PRINT \"NO\":PRINT \"NO2\"\n20 IF 1 THEN:PRINT \"A\";\n"
            "30 IF 1 GOTO 50\n40 PRINT \"SKIPPED\"\n50 ON 2 GOSUB 70,80:ON 9 GOTO 70:PRINT \"F\":END\n"
            "70 PRINT \"S70\":RETURN\n80 PRINT \"S80\":RETURN\n")
    assert session(prog + "RUN\nON 256 GOTO 10\nON 1 PRINT\n").endswith(
        "RUN\nAS80\nF\n\nON 256 GOTO 10\n\n?FC ERROR\nON 1 PRINT\n\n?SN ERROR\n")


def test_poke_wait_and_null():
    out = session("POKE 1000,77:WAIT 1000,64:WAIT 1000,2,2:PRINT PEEK(1000)\nNULL 5\n")
    assert out == "POKE 1000,77:WAIT 1000,64:WAIT 1000,2,2:PRINT PEEK(1000)\n 77 \n\nNULL 5\n\n?FC ERROR\n"


def test_clear_and_new():
    out = session("10 A=1\nA=5:CLEAR:PRINT A\nNEW\nLIST\nPRINT FRE(0)\n")
    assert out == "10 A=1\nA=5:CLEAR:PRINT A\n 0 \n\nNEW\n\nLIST\n\nPRINT FRE(0)\n 3564 \n\n"
