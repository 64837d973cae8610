"""The interactive front ends: the host key map, and the line front end on a pseudo-terminal
(caps lock, keys the AIM lacks, the status row, the break key, N into the empty socket,
--max-cycles, Ctrl-C). The panel: tests/test_panel.py."""
import pytest
from pty_rig import PtySession

from aim65.devices import keyboard as kb
from aim65.frontend.hostkeys import HostKeys, TerminalInput
from aim65.frontend.views import status_line
from basic.loader import as_typed
from cli.frontend import ROBOT_VIEW


def chords(typed_list):
    return [k.chord for t in typed_list for k in t.keys]


# -- the key map ------------------------------------------------------------------------------

def test_caps_lock_types_lowercase_as_capitals():
    keys = HostKeys()
    assert chords(keys.text("print")) == [(c, False, False) for c in "PRINT"]


def test_without_caps_lock_lowercase_goes_in_as_its_code():
    typed = HostKeys(caps_lock=False).char("p")
    assert typed.keys[0].code == ord("p")


@pytest.mark.parametrize("host,aim", [
    ("[", (kb.F1, False, False)), ("]", (kb.F2, False, False)), ("^", (kb.F3, False, False)),
    ("\\", (kb.PRINT, False, False)), ("`", (kb.LF, False, False)), ("\x1c", (kb.PRINT, False, True)),
    ("\r", (kb.RETURN, False, False)), ("\n", (kb.RETURN, False, False)), ("\x7f", (kb.DEL, False, False)),
    ("\x08", (kb.DEL, False, False)), ("\x1b", (kb.ESC, False, False)), ("@", (kb.LF, True, False)),
    ("\x01", ("A", False, True)), ("!", ("1", True, False)),
])
def test_the_key_map(host, aim):
    assert chords([HostKeys().char(host)]) == [aim]


@pytest.mark.parametrize("ch", ["~", "}", "{", "|", "_"])
def test_a_character_the_aim_cannot_type_is_refused_with_a_notice(ch):
    typed = HostKeys().char(ch)
    assert not typed.keys and typed.notice == f"the AIM has no key for '{ch}': not typed"


def test_terminal_escape_sequences_are_keys_not_characters():
    decoder = TerminalInput(HostKeys())
    got = decoder.feed(b"\x1bOP\x1b[13~\x1b[15~\x1b[17~\x1b[18~\x1b[A\x03")
    assert [t.keys[0].chord if t.keys else (t.action or t.notice) for t in got] == [
        (kb.F1, False, False), (kb.F3, False, False), "reset", "step switch", "caps lock",
        "the AIM has no Up arrow key: not typed", "quit"]


def test_an_escape_sequence_cut_between_two_reads():
    decoder = TerminalInput(HostKeys())
    assert decoder.feed(b"A\x1b[1", final=False)[0].keys[0].chord == ("A", False, False)
    assert [t.action for t in decoder.feed(b"5~")] == ["reset"]
    assert decoder.feed(b"\x1b")[0].keys[0].chord == (kb.ESC, False, False)     # Esc alone


# -- the status row ------------------------------------------------------------------------

REPORT = {"registers": [1023, 512, 0, 3, 4, 5], "counters": [1023, 496, 0, 3, 4, 5],
          "motors": ["stop", "forward", "backward", "stop", "stop", "stop"],
          "lengths_in": [25.5, 15.5, 17.25, 16.0, 17.0, 18.0], "movement_complete": False}


@pytest.mark.parametrize("width", [120, 80])
def test_the_status_row_shows_all_six_legs_within_the_width(width):
    line = status_line(ROBOT_VIEW, REPORT, width)
    assert len(line) <= width
    assert line.startswith("PB4=0  0:25.50=") and "  5:18.00=" in line
    assert ("5:18.00= 5/5" in line) == (width == 120)     # register/counter where they fit


# -- --load ---------------------------------------------------------------------------------

def test_a_lowercase_program_loads_as_typed_at_the_aim():
    assert as_typed('10 print "Hi", a: rem as Written\n20 if x then goto 10') == \
        '10 PRINT "Hi", A: REM as Written\n20 IF X THEN GOTO 10'


# -- the line front end on a pseudo-terminal -----------------------------------------------

def basic_session(*options, columns=80, rows=24):
    session = PtySession(["basic", "--plain", *options], columns, rows)
    assert session.read_until(b"MEMORY SIZE?")
    session.send(b"\r")
    assert session.read_until(b"WIDTH?")
    session.send(b"\r")
    assert session.read_until(b"V1.1")
    return session


def test_lowercase_typed_at_basic_is_a_capital():
    session = basic_session("--no-robot")
    try:
        session.send(b"print 2+2\r")
        assert session.read_until(b"PRINT 2+2\r\n 4")
    finally:
        assert session.finish() == 0


def test_without_caps_lock_lowercase_reaches_basic_as_typed():
    session = basic_session("--no-robot", "--no-caps-lock")
    try:
        assert b"caps lock off" in session.text
        session.send(b"print 2+2\r")
        assert session.read_until(b"?SN ERROR")
    finally:
        session.finish()


def test_a_key_the_aim_lacks_is_said_on_the_status_row():
    session = basic_session("--no-robot")
    try:
        session.send(b"~")
        assert session.read_until(b"the AIM has no key for '~': not typed")
    finally:
        session.finish()


@pytest.mark.parametrize("columns", [80, 120])
def test_the_robot_status_row_fits_and_is_explained(columns):
    session = PtySession(["monitor", "--plain"], columns, 24)
    try:
        assert session.read_until(b"the last row: robot")
        assert session.read_until(b"5:15.50=")
        row = session.text.split(b"PB4=")[-1].split(b"\r")[0].split(b"\n")[0]
        assert len(b"PB4=" + row) <= columns - 1
        assert (b"5:15.50= 0/0" in row) == (columns == 120)
    finally:
        session.finish()


def test_f1_breaks_a_program_printing_on_the_printer_at_the_first_press():
    session = basic_session("--no-robot")
    try:
        session.send(b"10 I=I+1:PRINT I:GOTO 10\rRUN\r")
        assert session.read_until(b"\r\n 3 ")
        session.send(b"[")
        assert session.read_until(b"BREAK IN  10", timeout=20)
        session.send(b"PRINT 7\r")
        assert session.read_until(b"PRINT 7\r\n 7 ", timeout=20)
    finally:
        session.finish()


def test_n_into_the_empty_socket_stops_with_a_notice_and_f5_resets():
    session = PtySession(["monitor", "--plain", "--no-robot"])
    try:
        assert session.read_until(b"<")
        session.send(b"N")
        assert session.read_until(b"where there is no memory")
        assert b"$D000" in session.text
        session.send(b"\x1b[15~")                              # F5: RESET
        assert session.read_until(b"[aim65: RESET]\r\n\r\n  ROCKWELL AIM 65", timeout=30)
        session.type_slowly(b"M0200\r")
        assert session.wait_for(rb"<M>=0200 [0-9A-F]{2} [0-9A-F]{2} [0-9A-F]{2} [0-9A-F]{2}\r\n<")
    finally:
        session.finish()


def test_max_cycles_counts_from_power_up_and_says_so():
    # the monitor's reset takes about 0.8 M cycles: a limit of 0.5 M stops it on the way
    session = PtySession(["monitor", "--plain", "--no-robot", "--max-cycles", "500000"])
    assert session.read_until(b"stopped by --max-cycles 500000 (emulated cycles from power-up)")
    assert not session.text.rstrip().endswith(b"<")             # the prompt not reached
    assert session.finish() == 1


def test_max_cycles_stops_a_running_program_with_a_notice():
    session = basic_session("--no-robot", "--max-cycles", "30000000")
    session.send(b"10 GOTO 10\rRUN\r")
    assert session.read_until(b"stopped by --max-cycles 30000000 (emulated cycles")
    assert b"from power-up" in session.text
    assert session.finish() == 1


def test_ctrl_c_ends_the_line_front_end_cleanly():
    session = PtySession(["monitor", "--plain"])
    assert session.read_until(b"<")
    assert session.finish() == 0


# -- which front end ---------------------------------------------------------------------

def test_at_a_terminal_of_80x24_the_panel_is_the_default():
    session = PtySession(["monitor"], 80, 24)
    try:
        assert session.read_until(b"\x1b[?1049h", plain=False)          # the full screen
        assert session.read_until(b"F5 RESET")
        assert session.read_until(b"ROCKWELL AIM 65")
    finally:
        assert session.finish() == 0


@pytest.mark.parametrize("argv,size", [(["monitor", "--plain"], (80, 24)), (["monitor"], (79, 24))])
def test_plain_or_a_smaller_terminal_gives_the_line_front_end(argv, size):
    session = PtySession(argv, *size)
    try:
        assert session.read_until(b"[aim65: keys:")
        assert session.read_until(b"ROCKWELL AIM 65")
        assert b"\x1b[?1049h" not in session.out
    finally:
        assert session.finish() == 0
