"""The new monitor ROM's text editor (editor.oph), run on a bare 6502 with
the monitor routines it calls played in Python (tests/editor_rig.py).

Expected display streams follow reference A6 and the conformance
transcripts: a command key shows `=<K>`, CRLF clears the display (a newline
in the stream), a line shown ends with CRCK (also a newline), END follows
without one and is overwritten by the next `=<`.
"""
import pytest

from editor_rig import BOTLN, CR, END, INFLG, NOWLN, TEXT, EditorRig


ABC = ["ALPHA", "BETA", "GAMMA"]


def edit(keys, lines=ABC, current=0, start=0x0200, end=0x0400):
    """Run the command loop on a text, current line `current`; the rig after it."""
    rig = EditorRig(keys)
    rig.load_text(lines, start, end)
    now = start + sum(len(ln) + 1 for ln in lines[:current])
    rig.set_word(NOWLN, now)
    rig.why = rig.enter("EDLOOP")
    return rig


def stream(rig):
    return rig.term.text()


# ---- the command loop ------------------------------------------------------

def test_space_shows_the_current_line():
    rig = edit(" ", current=1)
    assert stream(rig) == "=< >\nBETA\n"
    assert rig.lines() == ABC and rig.current() == 1
    assert rig.why == "end"
    assert rig.term.printed == ["=< >", "BETA"]
    assert rig.display_section().splitlines()[-1] == "|BETA                | (end)"


def test_unknown_key_and_return():
    rig = edit("X\n")
    assert stream(rig) == "=<X>?\n=<>?\n"
    assert rig.term.printed == ["=<X>?", "=<>?"]


def test_del_is_no_command():
    rig = edit("{DEL}")
    assert stream(rig) == "=<\x7f>?\n"
    assert rig.display_section().splitlines()[-1] == "|=<{7F}>?               | (end)"
    assert rig.term.printed == ["=<?>?"]        # $7F prints as ?


def test_t_goes_to_the_first_line():
    rig = edit("T", current=2)
    assert stream(rig) == "=<T>\nALPHA\n"
    assert rig.current() == 0


def test_t_on_an_empty_text_is_end():
    rig = edit("T", lines=[])
    assert stream(rig) == "=<T>\n\nEND"
    assert rig.display_section().splitlines()[-1] == "|END                 | (end)"
    assert rig.term.printed == ["=<T>"]


def test_b_goes_to_the_last_line():
    rig = edit("B")
    assert stream(rig) == "=<B>\nGAMMA\n"
    assert rig.current() == 2


def test_b_on_an_empty_text_is_end():
    rig = edit("B", lines=[])
    assert stream(rig) == "=<B>\n\nEND"


def test_u_at_the_first_line_stays():
    rig = edit("UU", current=1)
    assert stream(rig) == "=<U>\nALPHA\n=<U>\nALPHA\n"
    assert rig.current() == 0


def test_u_from_past_the_end_is_the_last_line():
    rig = edit("U", current=3)
    assert stream(rig) == "=<U>\nGAMMA\n"
    assert rig.current() == 2


def test_d_walks_down_and_past_the_end():
    rig = edit("DDD")
    assert stream(rig) == "=<D>\nBETA\n=<D>\nGAMMA\n=<D>\n\nEND"
    assert rig.current() == 3
    rig = edit("D", current=3)
    assert stream(rig) == "=<D>\n\nEND"
    assert rig.current() == 3


def test_end_is_overwritten_by_the_next_command():
    rig = edit("DT", current=2)
    assert stream(rig) == "=<D>\n\nEND=<T>\nALPHA\n"
    assert rig.term.printed == ["=<D>", "=<T>", "ALPHA"]


def test_q_returns_to_the_monitor():
    rig = edit("Q")
    assert stream(rig) == "=<Q>\n\n"
    assert rig.why == "comin"
    assert rig.term.printed == ["=<Q>", ""]


def test_esc_in_the_command_loop():
    rig = edit("{ESC}")
    assert rig.why == "esc"
    assert rig.lines() == ABC


# ---- K -----------------------------------------------------------------------

def test_k_deletes_the_current_line():
    rig = edit("K", current=1)
    assert stream(rig) == "=<K>\nBETA\nGAMMA\n"
    assert rig.lines() == ["ALPHA", "GAMMA"]
    assert rig.current() == 1
    assert rig.word(BOTLN) == 0x0200 + len("ALPHA\rGAMMA\r")


def test_k_of_the_last_line_then_end():
    rig = edit("K", current=2)
    assert stream(rig) == "=<K>\nGAMMA\n\nEND"
    assert rig.lines() == ["ALPHA", "BETA"]
    assert rig.current() == 2


def test_k_at_the_end_deletes_nothing():
    rig = edit("K", current=3)
    assert stream(rig) == "=<K>\n\nEND"
    assert rig.lines() == ABC


def test_k_every_line_leaves_an_empty_text():
    rig = edit("KKKK")
    assert rig.lines() == []
    assert rig.word(BOTLN) == rig.word(TEXT) == 0x0200
    assert rig.mem[0x0200] == 0
    assert stream(rig) == "=<K>\nALPHA\nBETA\n=<K>\nBETA\nGAMMA\n=<K>\nGAMMA\n\nEND=<K>\n\nEND"


# ---- I and R -------------------------------------------------------------------

def test_i_inserts_before_the_current_line():
    rig = edit("INEW\n", current=1)
    assert stream(rig) == "=<I>\n\nNEW\nBETA\n"
    assert rig.lines() == ["ALPHA", "NEW", "BETA", "GAMMA"]
    assert rig.current() == 2
    assert rig.term.printed == ["=<I>", "NEW", "BETA"]


def test_i_at_the_end_appends_and_shows_end():
    rig = edit("IZ\n", current=3)
    assert stream(rig) == "=<I>\n\nZ\n\nEND"
    assert rig.lines() == ABC + ["Z"]
    assert rig.current() == 4


def test_i_with_an_empty_line_inserts_nothing():
    rig = edit("I\n", current=1)
    assert stream(rig) == "=<I>\n\n\nBETA\n"
    assert rig.lines() == ABC


def test_i_del_removes_typed_characters():
    rig = edit("I{DEL}AB{DEL}C\n", current=0)
    assert stream(rig) == "=<I>\n\nAB\bC\nALPHA\n"
    assert rig.lines() == ["AC"] + ABC


def test_r_reads_lines_until_an_empty_one():
    rig = edit("R\nONE\nTWO\n\n", current=1)
    assert stream(rig) == "=<R>\nIN=\n\nONE\n\nTWO\n\n\nBETA\n"
    assert rig.lines() == ["ALPHA", "ONE", "TWO", "BETA", "GAMMA"]
    assert rig.current() == 3
    assert rig.term.printed == ["=<R>", "IN=", "ONE", "TWO", "BETA"]


def test_r_from_tape_has_no_prompt():
    rig = EditorRig("RT")
    rig.load_text([])
    rig.tape_in = list(b"X1\rX2\r\r")
    rig.why = rig.enter("EDLOOP")
    assert rig.lines() == ["X1", "X2"]
    # a CRCK after each line read (two, then the empty one), then SHOW at the end
    assert stream(rig) == "=<R>\nIN=T\n\n\n\nEND"


@pytest.mark.parametrize("device, tty, shown", [
    (CR, False, "\n"),        # keyboard: CR to the display only, which clears it
    (CR, True, "*"),          # teletype
    (ord("T"), False, ""),    # tape: no prompt
    (ord("L"), True, ""),     # paper tape: no prompt
])
def test_the_prompt_before_a_line(device, tty, shown):
    rig = EditorRig()
    rig.tty = tty
    rig.mem[INFLG] = device
    rig.call("PROMPT")
    assert stream(rig) == shown
    assert rig.term.printed == []


def test_a_line_keeps_at_most_60_characters():
    typed = "".join(chr(ord("A") + i % 26) for i in range(65))
    rig = edit("I" + typed + "\n", lines=[], current=0)
    kept = typed[:60]
    assert rig.lines() == [kept]
    assert stream(rig) == "=<I>\n\n" + kept + "\n\nEND"
    assert rig.term.printed == ["=<I>", kept[:20], kept[20:40], kept[40:]]


def test_del_still_works_on_a_full_line():
    typed = "X" * 60
    rig = edit("I" + typed + "YZ{DEL}Q\n", lines=[], current=0)
    assert rig.lines() == ["X" * 59 + "Q"]
    assert stream(rig) == "=<I>\n\n" + typed + "\bQ\n\nEND"


def test_a_line_that_does_not_fit_is_end():
    # $0300-$030F: the text and its $00 take 16 bytes at most.
    rig = edit("IABCDEF\nIABCDEF\n", lines=[], start=0x0300, end=0x0310)
    assert rig.lines() == ["ABCDEF", "ABCDEF"]
    assert rig.word(BOTLN) == 0x030E
    rig = edit("IABCDEFG\nIABCDEFG\nT", lines=[], start=0x0300, end=0x0310)
    assert rig.lines() == ["ABCDEFG"]
    assert stream(rig) == ("=<I>\n\nABCDEFG\n\nEND=<I>\n\nABCDEFG\nEND=<T>\nABCDEFG\n")
    assert rig.word(BOTLN) == 0x0308


def test_r_stops_at_a_full_text():
    rig = edit("R\nAAAAAA\nBBBBBB\nC\n", lines=[], start=0x0300, end=0x0310)
    assert rig.lines() == ["AAAAAA", "BBBBBB"]
    assert stream(rig).endswith("BBBBBB\n\nC\nEND")


def test_esc_while_reading_a_line_keeps_the_text():
    rig = edit("IAB{ESC}", current=1)
    assert rig.why == "esc"
    assert rig.lines() == ABC


# ---- L -----------------------------------------------------------------------------

def test_l_with_a_count_to_the_terminal():
    rig = edit("L02\n")
    assert stream(rig) == "=<L>\n/02\nOUT=\nALPHA\nBETA\n\nEND"
    assert rig.current() == 1
    assert rig.rchek_calls == 1         # between the two lines
    assert rig.term.printed == ["=<L>", "/02", "OUT=", "ALPHA", "BETA"]


def test_l_return_lists_one_line():
    rig = edit("L\n\n", current=1)
    assert stream(rig) == "=<L>\n/\nOUT=\nBETA\n\nEND"
    assert rig.current() == 1


def test_l_stops_at_the_end_on_the_last_line():
    rig = edit("L10\n", current=1)
    assert stream(rig) == "=<L>\n/10\nOUT=\nBETA\nGAMMA\n\nEND"
    assert rig.current() == 2
    assert rig.rchek_calls == 1


def test_l_at_the_end_lists_nothing():
    rig = edit("L05\n", current=3)
    assert stream(rig) == "=<L>\n/05\nOUT=\n\nEND"
    assert rig.current() == 3


def test_l_to_the_x_device():
    rig = edit("L03X")
    assert stream(rig) == "=<L>\n/03\nOUT=X\n\nEND"
    assert rig.current() == 2
    assert rig.term.printed == ["=<L>", "/03", "OUT=X"]
    assert rig.tape_closed == 0


def test_l_to_the_printer():
    rig = edit("L02P")
    assert stream(rig) == "=<L>\n/02\nOUT=P\nEND"
    assert rig.term.printed == ["=<L>", "/02", "OUT=P", "ALPHA", "BETA", ""]
    assert rig.current() == 1


def test_l_to_tape_ends_with_an_empty_line_and_closes_the_file():
    rig = edit("L10T")
    assert bytes(rig.tape_out) == b"ALPHA\rBETA\rGAMMA\r\r"
    assert rig.tape_closed == 1
    assert stream(rig) == "=<L>\n/10\nOUT=T\n\nEND"


def test_esc_at_rchek_stops_a_listing():
    rig = EditorRig("L10\n")
    rig.load_text(ABC)
    rig.esc_at_rchek = 2
    assert rig.enter("EDLOOP") == "esc"
    assert stream(rig) == "=<L>\n/10\nOUT=\nALPHA\nBETA\n "


# ---- F and C ---------------------------------------------------------------------------

def test_f_finds_from_the_current_line():
    rig = edit("FMM\n", current=1)
    assert stream(rig) == "=<F>\n\nMM\nGAMMA\n"
    assert rig.current() == 2


def test_f_finds_in_the_current_line_then_return_searches_on():
    rig = edit("FA\nF\nF\nF\n")
    assert stream(rig) == ("=<F>\n\nA\nALPHA\n=<F>\n\nBETA\n=<F>\n\nGAMMA\n"
                           "=<F>\n\nEND")
    assert rig.current() == 3


def test_f_not_found_is_end_without_a_newline():
    rig = edit("FZZ\nT")
    assert stream(rig) == "=<F>\n\nZZ\nEND=<T>\nALPHA\n"
    assert rig.term.printed == ["=<F>", "ZZ", "=<T>", "ALPHA"]


def test_find_string_of_19_characters():
    s = "ABCDEFGHIJKLMNOPQRS"
    rig = edit("F" + s + "\n", lines=["x", "--" + s + "--"])
    assert stream(rig) == "=<F>\n\n" + s + "\n--" + s + "--\n"
    assert rig.current() == 1


def test_a_20th_find_character_is_a_question_mark():
    s = "ABCDEFGHIJKLMNOPQRST"
    rig = edit("F" + s + "D", lines=ABC)
    assert stream(rig) == "=<F>\n\n" + s + "?\n=<D>\nBETA\n"
    assert rig.term.printed == ["=<F>", s, "?", "=<D>", "BETA"]


def test_c_changes_the_string():
    rig = edit("CET\n\nIS\n", lines=["ALPHA", "BETA", "BETTER"])
    assert stream(rig) == "=<C>\n\nET\nBETA\nTO=IS\nBISA\n"
    assert rig.lines() == ["ALPHA", "BISA", "BETTER"]
    assert rig.current() == 1


def test_c_with_a_longer_replacement():
    rig = edit("CT\n\nTTT\n", lines=["AT", "B"])
    assert rig.lines() == ["ATTT", "B"]
    assert rig.word(BOTLN) == 0x0200 + len("ATTT\rB\r")


def test_c_with_an_empty_replacement_deletes_the_string():
    rig = edit("C TWO\n\n\n", lines=["ONE TWO", "TWO"])
    assert stream(rig) == "=<C>\n\n TWO\nONE TWO\nTO=\nONE\n"
    assert rig.lines() == ["ONE", "TWO"]


def test_c_other_key_finds_the_next_line():
    rig = edit("CA\nX\nO\n", lines=["ALPHA", "BETA", "GAMMA"], current=1)
    assert stream(rig) == "=<C>\n\nA\nBETA\nGAMMA\nTO=O\nGOMMA\n"
    assert rig.lines() == ["ALPHA", "BETA", "GOMMA"]


def test_c_other_key_at_the_last_match_is_end():
    rig = edit("CALPHA\nX", lines=ABC)
    assert stream(rig) == "=<C>\n\nALPHA\nALPHA\nEND"
    assert rig.lines() == ABC


def test_c_return_alone_changes_the_last_string_from_the_next_line():
    rig = edit("FA\nC\n\nE\n", lines=ABC)
    assert stream(rig) == "=<F>\n\nA\nALPHA\n=<C>\n\nBETA\nTO=E\nBETE\n"
    assert rig.lines() == ["ALPHA", "BETE", "GAMMA"]


# ---- E and T at the prompt -------------------------------------------------------------

def test_e_defaults_and_the_top_of_ram():
    rig = EditorRig("\n\n\n\n")
    rig.mem[0x0800] = 0x5A
    why = rig.enter("EDIT")
    assert why == "end"
    assert stream(rig) == "\nEDITOR\nFROM=0200  TO=1000\n\nIN=\n\n\n\nEND"
    assert (rig.word(TEXT), rig.word(BOTLN), rig.word(NOWLN), rig.word(END)) == (
        0x0200, 0x0200, 0x0200, 0x1000)
    assert rig.mem[0x0200] == 0
    assert rig.mem[0x0800] == 0x5A          # the probe puts back what it read


def test_e_asks_again_after_an_error():
    rig = EditorRig("0G\n0300\n03X\n0380\n")
    rig.enter("EDIT")
    assert stream(rig).startswith(
        "\nEDITOR\nFROM=0G ERROR      \nFROM=0300  TO=03X ERROR      \nTO=0380\n\nIN=")
    assert (rig.word(TEXT), rig.word(END)) == (0x0300, 0x0380)


def test_e_mem_fail_below_to():
    rig = EditorRig("\n2000\n")
    assert rig.enter("EDIT") == "memfail"
    assert stream(rig) == "\nEDITOR\nFROM=0200  TO=2000\n MEM FAIL 1000"


def test_e_mem_fail_in_the_page_of_to():
    rig = EditorRig("0F00\n1001\n")
    assert rig.enter("EDIT") == "memfail"
    assert stream(rig).endswith("TO=1001\n MEM FAIL 1000")
    rig = EditorRig("0F00\n1000\n")
    assert rig.enter("EDIT") == "end"


def test_t_at_the_prompt_reenters_with_the_text():
    rig = EditorRig("D")
    rig.load_text(ABC)
    rig.set_word(NOWLN, 0x0206)
    assert rig.enter("REENTR") == "end"
    assert stream(rig) == "\nALPHA\n=<D>\nBETA\n"


def test_e_then_r_then_the_command_loop():
    rig = EditorRig("0300\n\n\nONE\n\nT")
    rig.enter("EDIT")
    assert rig.lines() == ["ONE"]
    assert stream(rig).endswith("IN=\n\nONE\n\n\n\nEND=<T>\nONE\n")


# ---- TOPNO and MREAD -----------------------------------------------------------------------

def test_topno():
    rig = EditorRig()
    rig.load_text(ABC)
    rig.set_word(NOWLN, 0x0234)
    rig.call("TOPNO", x=0x12, y=0x34)
    assert rig.word(NOWLN) == 0x0200
    assert (rig.mpu.x, rig.mpu.y) == (0x12, 0x34)


@pytest.mark.parametrize("addr", [0x0200, 0x02FF])
def test_mread(addr):
    rig = EditorRig()
    rig.mem[addr] = 0x41
    rig.set_word(NOWLN, addr)
    rig.call("MREAD", a=0, x=0x55, y=0xAA)
    assert rig.mpu.a == 0x41
    assert rig.word(NOWLN) == addr + 1
    assert (rig.mpu.x, rig.mpu.y) == (0x55, 0xAA)


def test_mread_reads_the_text_in_order():
    rig = EditorRig()
    rig.load_text(["LDA #1", "RTS"])
    rig.call("TOPNO")
    got = []
    for _ in range(len("LDA #1\rRTS\r") + 1):
        rig.call("MREAD")
        got.append(rig.mpu.a)
    assert bytes(got) == b"LDA #1\rRTS\r\x00"
