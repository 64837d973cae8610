"""The monitor's text editor (editor.oph; monitor reference A6) on the real machine.

A test puts a text in memory as E leaves it, enters the editor as T at the
monitor prompt does, makes line `current` the current one while the command
loop waits for its key, and types. Expected display streams follow A1 and A6:
a command key shows `=<K>`, CRLF clears the display (a newline in the stream),
a line shown ends with CRCK (also a newline), END follows without one and is
overwritten by the next `=<`; Q, ESC and MEM FAIL end at the monitor's prompt
(CRCK and `<`). `print_requests` are the lines the editor has printed (with
the printer on, the paper; tests/monitor_core_rig.py).
"""
import pytest

from aim65.firmware.entries import MONITOR_RAM
# the editor's page zero (reference A6)
NOWLN, BOTLN, TEXT, END = 0xDF, 0xE1, 0xE3, 0xE5
INFLG = MONITOR_RAM["INFLG"]
TABUF = 0x0116                  # the tape output buffer (reference A12)
CR = 0x0D
PROMPT = "\n<"                  # the monitor's prompt after the editor left
ABC = ["ALPHA", "BETA", "GAMMA"]


def load_text(monitor, lines, start=0x0200, end=0x0400):
    """A text in memory as E leaves it: TEXT = start, END = end, the first line current."""
    body = b"".join(line.encode() + b"\r" for line in lines) + b"\x00"
    monitor.load(start, body)
    monitor.set_word(TEXT, start)
    monitor.set_word(NOWLN, start)
    monitor.set_word(BOTLN, start + len(body) - 1)
    monitor.set_word(END, end)


def text(monitor) -> bytes:
    """The text from TEXT up to and including its $00 (at BOTLN)."""
    start, bottom = monitor.word(TEXT), monitor.word(BOTLN)
    return bytes(monitor.memory(start, bottom - start + 1))


def lines(monitor) -> list[str]:
    body = text(monitor)
    assert body.endswith(b"\x00"), body
    return [line.decode() for line in body[:-1].split(b"\r")[:-1]]


def current(monitor) -> int:
    """The index of the current line (len(lines) = past the end)."""
    start = monitor.word(TEXT)
    return bytes(monitor.memory(start, monitor.word(NOWLN) - start)).count(CR)


def enter(monitor, lines=ABC, current=0, start=0x0200, end=0x0400):
    """The editor's command loop waiting for a key, on this text with line `current`
    current; the stream and the print requests emptied."""
    load_text(monitor, lines, start, end)
    assert monitor.keys("T") == "keywait"              # REENTR shows the first line
    monitor.set_word(NOWLN, start + sum(len(line) + 1 for line in lines[:current]))
    monitor.clear_stream()
    monitor.print_requests.clear()


@pytest.fixture
def edit(monitor):
    """edit(keys, lines=ABC, current=0, start=$0200, end=$0400): type keys in the
    command loop (see `enter`); the machine, waiting for the next key."""
    def edit(keys, lines=ABC, current=0, start=0x0200, end=0x0400):
        enter(monitor, lines, current, start, end)
        assert monitor.keys(keys) == "keywait"
        return monitor
    return edit


# ---- the command loop ------------------------------------------------------

def test_space_shows_the_current_line(edit):
    m = edit(" ", current=1)
    assert m.stream == "=< >\nBETA\n"
    assert lines(m) == ABC and current(m) == 1
    assert m.print_requests == ["=< >", "BETA"]
    assert m.display == "BETA" + " " * 16             # the next command key: no cursor


def test_unknown_key_and_return(edit):
    m = edit("X\n")
    assert m.stream == "=<X>?\n=<>?\n"
    assert m.print_requests == ["=<X>?", "=<>?"]


def test_del_is_no_command(edit, monitor):
    monitor.poke(MONITOR_RAM["PRIFLG"], 0x80)
    m = edit("{DEL}")
    assert m.stream == "=<\x7f>?\n"
    assert m.display == "=<{7F}>?" + " " * 15
    assert m.paper[-1] == "=<?>?"                      # $7F prints as ?


def test_t_goes_to_the_first_line(edit):
    m = edit("T", current=2)
    assert m.stream == "=<T>\nALPHA\n"
    assert current(m) == 0


def test_t_on_an_empty_text_is_end(edit):
    m = edit("T", lines=[])
    assert m.stream == "=<T>\n\nEND"
    assert m.display == "END" + " " * 17
    assert m.print_requests == ["=<T>"]               # an empty line is not printed by CRCK


def test_b_goes_to_the_last_line(edit):
    m = edit("B")
    assert m.stream == "=<B>\nGAMMA\n"
    assert current(m) == 2


def test_b_on_an_empty_text_is_end(edit):
    assert edit("B", lines=[]).stream == "=<B>\n\nEND"


def test_u_at_the_first_line_stays(edit):
    m = edit("UU", current=1)
    assert m.stream == "=<U>\nALPHA\n=<U>\nALPHA\n"
    assert current(m) == 0


def test_u_from_past_the_end_is_the_last_line(edit):
    m = edit("U", current=3)
    assert m.stream == "=<U>\nGAMMA\n"
    assert current(m) == 2


def test_d_walks_down_and_past_the_end(edit):
    m = edit("DDD")
    assert m.stream == "=<D>\nBETA\n=<D>\nGAMMA\n=<D>\n\nEND"
    assert current(m) == 3


def test_d_past_the_end_stays_there(edit):
    m = edit("D", current=3)
    assert m.stream == "=<D>\n\nEND"
    assert current(m) == 3


def test_end_is_overwritten_by_the_next_command(edit):
    m = edit("DT", current=2)
    assert m.stream == "=<D>\n\nEND=<T>\nALPHA\n"
    assert m.print_requests == ["=<D>", "=<T>", "ALPHA"]


def test_q_returns_to_the_monitor(edit):
    m = edit("Q")
    assert m.stream == "=<Q>\n\n" + PROMPT             # CRLF, CRLOW, the prompt
    assert m.print_requests == ["=<Q>", ""]
    assert m.display == "<" + " " * 19


def test_esc_in_the_command_loop_returns_to_the_monitor(edit):
    m = edit("{ESC}")
    assert m.stream == " " + PROMPT
    assert lines(m) == ABC


# ---- K -----------------------------------------------------------------------

def test_k_deletes_the_current_line(edit):
    m = edit("K", current=1)
    assert m.stream == "=<K>\nBETA\nGAMMA\n"
    assert lines(m) == ["ALPHA", "GAMMA"]
    assert current(m) == 1
    assert m.word(BOTLN) == 0x0200 + len("ALPHA\rGAMMA\r")


def test_k_of_the_last_line_then_end(edit):
    m = edit("K", current=2)
    assert m.stream == "=<K>\nGAMMA\n\nEND"
    assert lines(m) == ["ALPHA", "BETA"]
    assert current(m) == 2


def test_k_at_the_end_deletes_nothing(edit):
    m = edit("K", current=3)
    assert m.stream == "=<K>\n\nEND"
    assert lines(m) == ABC


def test_k_every_line_leaves_an_empty_text(edit):
    m = edit("KKKK")
    assert lines(m) == []
    assert m.word(BOTLN) == m.word(TEXT) == 0x0200
    assert m.peek(0x0200) == 0
    assert m.stream == "=<K>\nALPHA\nBETA\n=<K>\nBETA\nGAMMA\n=<K>\nGAMMA\n\nEND=<K>\n\nEND"


# ---- I and R -------------------------------------------------------------------

def test_i_inserts_before_the_current_line(edit):
    m = edit("INEW\n", current=1)
    # the prompt is a CR to the display only: it clears the display, prints nothing
    assert m.stream == "=<I>\n\nNEW\nBETA\n"
    assert m.display_lines[-4] == "|^" + " " * 19 + "| N"
    assert lines(m) == ["ALPHA", "NEW", "BETA", "GAMMA"]
    assert current(m) == 2
    assert m.print_requests == ["=<I>", "NEW", "BETA"]


def test_i_at_the_end_appends_and_shows_end(edit):
    m = edit("IZ\n", current=3)
    assert m.stream == "=<I>\n\nZ\n\nEND"
    assert lines(m) == ABC + ["Z"]
    assert current(m) == 4


def test_i_with_an_empty_line_inserts_nothing(edit):
    m = edit("I\n", current=1)
    assert m.stream == "=<I>\n\n\nBETA\n"
    assert lines(m) == ABC


def test_i_del_removes_typed_characters(edit):
    m = edit("I{DEL}AB{DEL}C\n", current=0)
    assert m.stream == "=<I>\n\nAB\bC\nALPHA\n"
    assert lines(m) == ["AC"] + ABC


def test_r_reads_lines_until_an_empty_one(edit):
    m = edit("R\nONE\nTWO\n\n", current=1)
    assert m.stream == "=<R>\nIN=\n\nONE\n\nTWO\n\n\nBETA\n"
    assert lines(m) == ["ALPHA", "ONE", "TWO", "BETA", "GAMMA"]
    assert current(m) == 3
    assert m.print_requests == ["=<R>", "IN=", "ONE", "TWO", "BETA"]


def test_a_line_keeps_at_most_60_characters(edit):
    typed = "".join(chr(ord("A") + i % 26) for i in range(65))
    m = edit("I" + typed + "\n", lines=[])
    kept = typed[:60]
    assert lines(m) == [kept]
    assert m.stream == "=<I>\n\n" + kept + "\n\nEND"   # the last five keys are not echoed
    assert m.print_requests == ["=<I>", kept[:20], kept[20:40], kept[40:]]


def test_del_still_works_on_a_full_line(edit):
    typed = "X" * 60
    m = edit("I" + typed + "YZ{DEL}Q\n", lines=[])
    assert lines(m) == ["X" * 59 + "Q"]
    assert m.stream == "=<I>\n\n" + typed + "\bQ\n\nEND"


def test_a_line_that_fits_the_text_area_exactly(edit):
    # $0300-$030F: the text and its $00 take 16 bytes at most
    m = edit("IABCDEF\nIABCDEF\n", lines=[], start=0x0300, end=0x0310)
    assert lines(m) == ["ABCDEF", "ABCDEF"]
    assert m.word(BOTLN) == 0x030E


def test_a_line_that_does_not_fit_is_end(edit):
    m = edit("IABCDEFG\nIABCDEFG\nT", lines=[], start=0x0300, end=0x0310)
    assert lines(m) == ["ABCDEFG"]
    assert m.stream == "=<I>\n\nABCDEFG\n\nEND=<I>\n\nABCDEFG\nEND=<T>\nABCDEFG\n"
    assert m.word(BOTLN) == 0x0308


def test_r_stops_at_a_full_text(edit):
    m = edit("R\nAAAAAA\nBBBBBB\nC\n", lines=[], start=0x0300, end=0x0310)
    assert lines(m) == ["AAAAAA", "BBBBBB"]
    assert m.stream.endswith("BBBBBB\n\nC\nEND")


def test_esc_while_reading_a_line_keeps_the_text(edit):
    m = edit("IAB{ESC}", current=1)
    assert m.stream == "=<I>\n\nAB " + PROMPT
    assert lines(m) == ABC


# ---- L -----------------------------------------------------------------------------

def test_l_with_a_count_to_the_terminal(edit, monitor):
    looks = monitor.watch("RCHEK")
    m = edit("L02\n")
    assert m.stream == "=<L>\n/02\nOUT=\nALPHA\nBETA\n\nEND"
    assert current(m) == 1
    assert looks == ["RCHEK"]                         # between the two lines
    assert m.print_requests == ["=<L>", "/02", "OUT=", "ALPHA", "BETA"]


def test_l_return_lists_one_line(edit):
    m = edit("L\n\n", current=1)
    assert m.stream == "=<L>\n/\nOUT=\nBETA\n\nEND"
    assert current(m) == 1


def test_l_stops_at_the_end_on_the_last_line(edit, monitor):
    looks = monitor.watch("RCHEK")
    m = edit("L10\n", current=1)
    assert m.stream == "=<L>\n/10\nOUT=\nBETA\nGAMMA\n\nEND"
    assert current(m) == 2
    assert looks == ["RCHEK"]


def test_l_at_the_end_lists_nothing(edit):
    m = edit("L05\n", current=3)
    assert m.stream == "=<L>\n/05\nOUT=\n\nEND"
    assert current(m) == 3


def test_l_to_the_x_device(edit, monitor):
    closed = monitor.watch("DU11")
    m = edit("L03X")
    assert m.stream == "=<L>\n/03\nOUT=X\n\nEND"
    assert current(m) == 2
    assert m.print_requests == ["=<L>", "/03", "OUT=X"]
    assert closed == []


def test_l_to_the_printer_prints_with_the_printer_off(edit):
    m = edit("L02P")
    assert m.stream == "=<L>\n/02\nOUT=P\nEND"         # nothing on the display after OUT=P
    assert m.print_requests == ["=<L>", "/02", "OUT=P", "ALPHA", "BETA", ""]
    assert m.paper == ["OUT=P", "ALPHA", "BETA", ""]   # forced on for the device P
    assert current(m) == 1


def test_l_to_tape_then_r_from_tape(edit, monitor):
    closed = monitor.watch("DU11")
    m = edit("L10TAB\n1\n")
    assert m.stream == "=<L>\n/10\nOUT=T F=AB T=1\n00\n\nEND"   # block 00 written at DU11
    assert closed == ["DU11"]
    # block 0 after its number: the name, the lines, the empty line that ends the file, zeros
    assert bytes(m.memory(TABUF + 1, 79)) == (b"AB   " + b"ALPHA\rBETA\rGAMMA\r\r").ljust(79, b"\x00")
    assert m.tapes.tapes[1].blank
    m.clear_stream()
    load_text(m, [])
    assert m.keys("{REWIND}RTAB\n1\n") == "keywait"
    assert lines(m) == ABC
    # no prompt and no echo from tape; a CRCK after each line read, the empty one too
    assert m.stream == "=<R>\nIN=T F=AB T=1\n00 SRCH F=AB    BLK= 00 LOAD\n\n\n\n\nEND"


def test_esc_at_a_keyboard_look_stops_a_listing(edit):
    m = edit("L10\n{POLL 2}{ESC}")
    assert m.stream == "=<L>\n/10\nOUT=\nALPHA\nBETA\n " + PROMPT


# ---- F and C ---------------------------------------------------------------------------

def test_f_finds_from_the_current_line(edit):
    m = edit("FMM\n", current=1)
    assert m.stream == "=<F>\n\nMM\nGAMMA\n"
    assert current(m) == 2


def test_f_finds_in_the_current_line_then_return_searches_on(edit):
    m = edit("FA\nF\nF\nF\n")
    assert m.stream == "=<F>\n\nA\nALPHA\n=<F>\n\nBETA\n=<F>\n\nGAMMA\n=<F>\n\nEND"
    assert current(m) == 3


def test_f_not_found_is_end_without_a_newline(edit):
    m = edit("FZZ\nT")
    assert m.stream == "=<F>\n\nZZ\nEND=<T>\nALPHA\n"
    assert m.print_requests == ["=<F>", "ZZ", "=<T>", "ALPHA"]


def test_find_string_of_19_characters(edit):
    s = "ABCDEFGHIJKLMNOPQRS"
    m = edit("F" + s + "\n", lines=["x", "--" + s + "--"])
    assert m.stream == "=<F>\n\n" + s + "\n--" + s + "--\n"
    assert current(m) == 1


def test_a_20th_find_character_is_a_question_mark(edit):
    s = "ABCDEFGHIJKLMNOPQRST"
    m = edit("F" + s + "D")
    assert m.stream == "=<F>\n\n" + s + "?\n=<D>\nBETA\n"
    assert m.print_requests == ["=<F>", s, "?", "=<D>", "BETA"]


def test_c_changes_the_string(edit):
    m = edit("CET\n\nIS\n", lines=["ALPHA", "BETA", "BETTER"])
    assert m.stream == "=<C>\n\nET\nBETA\nTO=IS\nBISA\n"
    assert lines(m) == ["ALPHA", "BISA", "BETTER"]
    assert current(m) == 1


def test_c_with_a_longer_replacement(edit):
    m = edit("CT\n\nTTT\n", lines=["AT", "B"])
    assert lines(m) == ["ATTT", "B"]
    assert m.word(BOTLN) == 0x0200 + len("ATTT\rB\r")


def test_c_with_an_empty_replacement_deletes_the_string(edit):
    m = edit("C TWO\n\n\n", lines=["ONE TWO", "TWO"])
    assert m.stream == "=<C>\n\n TWO\nONE TWO\nTO=\nONE\n"
    assert lines(m) == ["ONE", "TWO"]


def test_c_other_key_finds_the_next_line(edit):
    m = edit("CA\nX\nO\n", current=1)
    assert m.stream == "=<C>\n\nA\nBETA\nGAMMA\nTO=O\nGOMMA\n"
    assert lines(m) == ["ALPHA", "BETA", "GOMMA"]


def test_c_other_key_at_the_last_match_is_end(edit):
    m = edit("CALPHA\nX")
    assert m.stream == "=<C>\n\nALPHA\nALPHA\nEND"
    assert lines(m) == ABC


def test_c_return_alone_changes_the_last_string_from_the_next_line(edit):
    m = edit("FA\nC\n\nE\n")
    assert m.stream == "=<F>\n\nA\nALPHA\n=<C>\n\nBETA\nTO=E\nBETE\n"
    assert lines(m) == ["ALPHA", "BETE", "GAMMA"]


# ---- the devices a line is read from -------------------------------------------------

def test_r_from_paper_tape_has_no_prompt_no_echo_and_no_crck(monitor):
    enter(monitor, lines=[])
    tty = monitor.attach_teletype(1200)                 # the TTY input, switch on KB
    assert monitor.keys("RL") == "ttywait"
    assert monitor.send(b"X1\rX2\r\r") == "keywait"
    assert lines(monitor) == ["X1", "X2"]
    # IN=L and CRLOW; then nothing until END: CRCK does nothing while INFLG is L,
    # after each line read and in SHOW
    assert monitor.stream == "=<R>\nIN=L\nEND"
    assert tty.read() == b""


def test_on_tty_the_prompt_before_a_line_is_a_star(monitor):
    enter(monitor, current=1)
    tty = monitor.attach_teletype(1200)
    tty.switch = "TTY"                                  # the next key still comes from the keyboard
    assert monitor.keys("I") == "ttywait"
    assert monitor.send(b"NEW\r") == "ttywait"          # the command loop reads from the TTY
    assert lines(monitor) == ["ALPHA", "NEW", "BETA", "GAMMA"]
    # =<I>, CRLF (CR LF null on TTY), *, the echo, CRCK (CRLOW on TTY), BETA, CRCK
    assert tty.read() == b"=<I>\r\n\xff*NEW\r\n\xffBETA\r\n\xff"
    assert monitor.stream == "=<I>\n*NEW\nBETA\n"         # OUTTTY shows all but LF and $FF


# ---- E and T at the prompt -------------------------------------------------------------

def test_e_defaults_and_the_top_of_ram(monitor):
    monitor.poke(0x0800, 0x5A)
    assert monitor.keys("E\n\n\n\n") == "keywait"
    assert monitor.stream == "E>\nEDITOR\nFROM=0200  TO=1000\n\nIN=\n\n\n\nEND"
    assert (monitor.word(TEXT), monitor.word(BOTLN), monitor.word(NOWLN), monitor.word(END)) == (
        0x0200, 0x0200, 0x0200, 0x1000)
    assert monitor.peek(0x0200) == 0
    assert monitor.peek(0x0800) == 0x5A                # the probe puts back what it read


def test_e_asks_again_after_an_error(monitor):
    monitor.keys("E0G\n0300\n03X\n0380\n")
    assert monitor.stream == ("E>\nEDITOR\nFROM=0G ERROR      \nFROM=0300  TO=03X ERROR      \n"
                              "TO=0380\n\nIN=")
    assert (monitor.word(TEXT), monitor.word(END)) == (0x0300, 0x0380)


def test_e_mem_fail_below_to(monitor):
    monitor.keys("E\n2000\n")
    assert monitor.stream == "E>\nEDITOR\nFROM=0200  TO=2000\n MEM FAIL 1000" + PROMPT


def test_e_mem_fail_in_the_page_of_to(monitor):
    monitor.keys("E0F00\n1001\n")
    assert monitor.stream.endswith("TO=1001\n MEM FAIL 1000" + PROMPT)


def test_e_up_to_the_top_of_ram_is_no_mem_fail(monitor):
    monitor.keys("E0F00\n1000\n")
    assert monitor.stream.endswith("FROM=0F00  TO=1000\n\nIN=")


def test_t_at_the_prompt_reenters_with_the_text(monitor):
    load_text(monitor, ABC)
    monitor.set_word(NOWLN, 0x0206)
    monitor.keys("TD")
    assert monitor.stream == "T>\nALPHA\n=<D>\nBETA\n"


def test_e_then_r_then_the_command_loop(monitor):
    monitor.keys("E0300\n\n\nONE\n\nT")
    assert lines(monitor) == ["ONE"]
    assert monitor.stream.endswith("IN=\n\nONE\n\n\n\nEND=<T>\nONE\n")


# ---- TOPNO and MREAD -----------------------------------------------------------------------

def test_topno_makes_the_first_line_current_keeping_x_and_y(monitor):
    load_text(monitor, ABC)
    monitor.set_word(NOWLN, 0x0234)
    assert monitor.call("TOPNO", x=0x12, y=0x34) == "returned"
    assert monitor.word(NOWLN) == 0x0200
    assert (monitor.cpu.x, monitor.cpu.y) == (0x12, 0x34)


@pytest.mark.parametrize("addr", [0x0200, 0x02FF])
def test_mread_reads_at_nowln_and_advances_it(monitor, addr):
    monitor.poke(addr, 0x41)
    monitor.set_word(NOWLN, addr)
    assert monitor.call("MREAD", a=0, x=0x55, y=0xAA) == "returned"
    assert monitor.cpu.a == 0x41
    assert monitor.word(NOWLN) == addr + 1
    assert (monitor.cpu.x, monitor.cpu.y) == (0x55, 0xAA)


def test_mread_reads_the_text_in_order(monitor):
    load_text(monitor, ["LDA #1", "RTS"])
    monitor.call("TOPNO")
    got = []
    for _ in range(len("LDA #1\rRTS\r") + 1):
        monitor.call("MREAD")
        got.append(monitor.cpu.a)
    assert bytes(got) == b"LDA #1\rRTS\r\x00"


def test_inall_from_memory_is_mread(monitor):
    load_text(monitor, ["AB"])
    monitor.poke(INFLG, ord("M"))
    assert monitor.call("INALL", x=7) == "returned"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.word(NOWLN)) == (ord("A"), 7, 0x0201)
