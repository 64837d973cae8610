"""The keyboard: the matrix, the chords that type each character, and the typists that
press the keys (scripted exactly at the firmware's key waits; a person's typist on the whole
machine: tests/test_human_typist.py)."""
import pytest
from rigs import KEY_ECHO, FakeCpu, assemble_monitor

from aim65.config import MachineConfig
from aim65.core.scheduler import Scheduler
from aim65.devices.keyboard import CTRL, F1, MATRIX, RETURN, Keyboard, chord_for, decode, shifted
from aim65.machine import Machine
from aim65.keynotation import Key
from aim65.typist import HOLD_LIMIT


class FakeRiot:
    """Port A levels set by the test; port B read through the keyboard."""

    def __init__(self):
        self.columns = 0xFF
        self.source = None

    def output_levels(self, port):
        return self.columns, 0xFF

    def set_input_source(self, port, fn):
        self.source = fn


def matrix():
    sched = Scheduler()
    sched.cpu = FakeCpu()
    kb = Keyboard(sched)
    riot = FakeRiot()
    kb.attach(riot)
    return kb, riot


def rows(kb, riot, columns):
    riot.columns = columns
    return kb.rows()[1]


@pytest.mark.parametrize("ch,chord", [
    ("A", ("A", False, False)), ("\n", (RETURN, False, False)),
    ("!", ("1", True, False)), ("<", (",", True, False)), ("=", ("-", True, False)),
    ("*", (":", True, False)), ("+", (";", True, False)), ("?", ("/", True, False)),
    ("[", (F1, False, False)), ("\x7f", ("DEL", False, False)), ("\x1b", ("ESC", False, False)),
    ("\x0f", ("O", False, True)), ("@", ("LF", True, False)), (" ", ("SPACE", False, False)),
    ('"', ("2", True, False)), ("\x0b", ("ESC", True, False)),
])
def test_chords(ch, chord):
    assert chord_for(ch) == chord


@pytest.mark.parametrize("ch", ["a", "|", "~", "{"])
def test_characters_the_keyboard_cannot_make_have_no_chord(ch):
    assert chord_for(ch) is None


def test_shift_and_ctrl_rules_of_the_monitor():
    assert shifted(ord("1")) == ord("!") and shifted(ord(";")) == ord("+")
    assert shifted(ord(",")) == ord("<") and shifted(ord("/")) == ord("?")
    assert shifted(ord("0")) == ord("0") and shifted(ord("A")) == ord("A")   # letters: bit 6 set
    assert shifted(0x1B) == 0x0B and shifted(0x60) == 0x40                 # ESC, LF
    assert decode("A", ctrl=True) == 0x01 and decode(F1, ctrl=True) == 0x1B
    assert decode("DEL", ctrl=True) == 0x3F and decode("LF", ctrl=True) == 0x20


def test_matrix_positions_from_the_reference():
    assert MATRIX[F1] == (7, 7)
    assert MATRIX["A"] == (1, 6)
    assert MATRIX[RETURN] == (3, 0)
    assert MATRIX[CTRL] == (4, 0)


def test_a_key_pulls_its_row_low_only_while_its_column_is_driven_low():
    kb, riot = matrix()
    kb.press("A")                              # PA1, PB6
    assert rows(kb, riot, 0xFF) == 0xFF
    assert rows(kb, riot, 0xFD) == 0xBF
    assert rows(kb, riot, 0xFE) == 0xFF
    assert rows(kb, riot, 0x00) == 0xBF        # several columns: the AND
    kb.release()
    assert rows(kb, riot, 0x00) == 0xFF


def test_modifiers_are_keys_of_row_pb0():
    kb, riot = matrix()
    kb.press("1", shift=True)                  # 1 = PA4/PB7, LSHIFT = PA5/PB0
    assert rows(kb, riot, 0xEF) == 0x7F
    assert rows(kb, riot, 0xDF) == 0xFE
    assert rows(kb, riot, 0x8F) == 0x7E        # PA4-PA6 together: the modifier check


def echo_machine():
    return Machine(MachineConfig().with_rom("Z23+Z22", assemble_monitor(KEY_ECHO)))


def test_the_script_typist_types_at_each_key_wait_of_a_column_scan():
    m = echo_machine()
    assert m.run(100_000) == "keywait"
    m.type("AB1\n")
    assert m.run(5_000_000) == "keywait"
    assert m.transcript == "AB1\n"


def test_a_key_the_matrix_cannot_make_goes_down_as_a_stand_in_and_getky_returns_it():
    m = echo_machine()
    m.type("a|")
    assert m.run(5_000_000) == "keywait"
    assert m.transcript == "a|"


def test_the_display_stream_writes_a_rubout_as_one_backspace():
    code = KEY_ECHO.replace("echo:\n", "    lda #$41\n    jsr OUTDIS\n    jsr PSLS\n    lda #$c2\n"
                            "    jsr OUTDIS\n    lda #$8d\n    jsr OUTDIS\necho:\n", 1)
    m = Machine(MachineConfig().with_rom("Z23+Z22", assemble_monitor(code)))
    assert m.run(100_000) == "keywait"
    assert m.transcript == "A\bB\n"              # bit 7 cleared, $8D a newline, PSLS's blank left out
    assert m.stream.raw == bytearray(b"A\x08\xc2\x8d")


def test_display_lines_are_noted_at_each_key():
    m = echo_machine()
    m.type_keys("X{SPACE}")
    assert m.run(5_000_000) == "keywait"
    assert [line[23:] for line in m.typist.lines] == ["X", "{SPACE}"]


# BASIC's break check: PA7 alone driven low, the rows read, F1 = PB7 low
BREAK_POLL = """
    ldx #$ff
    txs
    lda #$ff
    sta DDRA2
poll:
    lda #$7f
    sta DRA2
    lda DRB2
    bmi poll
    inc $10
    jmp poll
"""


def test_a_key_nothing_decodes_comes_up_after_the_hold_limit():
    endless = BREAK_POLL.replace("bmi poll", "jmp poll")
    m = Machine(MachineConfig().with_rom("Z23+Z22", assemble_monitor(endless)))
    m.run(1000)
    m.typist.press(Key("A"), HOLD_LIMIT)
    start = m.cycles
    m.run(HOLD_LIMIT - 100)
    assert m.keyboard.pressed
    m.run(200)
    assert not m.keyboard.pressed and m.cycles - start >= HOLD_LIMIT


def test_a_key_getky_handles_itself_is_followed_by_the_next_when_it_scans_again():
    # this GETKY treats Z as LF is treated: acted on inside, then it waits for another key
    # in its own loop, without entering GETKY again (the typist must see that it still waits)
    code = KEY_ECHO.replace("GETKY:\nscan:", "GETKY:\n    nop\nscan:")
    code = code.replace("    lda keys,x\n    rts\n", "    lda keys,x\n    cmp #$5a\n    beq scan\n    rts\n")
    m = Machine(MachineConfig().with_rom("Z23+Z22", assemble_monitor(code)))
    m.type("AZB")
    assert m.run(5_000_000) == "keywait"
    assert m.transcript == "AB"
