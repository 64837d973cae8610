"""The keyboard: the matrix, chords for each character, and the idle-poll/hold typing model."""
import pytest
from chip_rigs import FakeCpu
from machine_rigs import EMPTY_BASIC, KEY_ECHO, assemble_monitor

from aim65.devices.keyboard import CTRL, F1, HOLD_CYCLES, LSHIFT, MATRIX, RETURN, Keyboard, chord_for
from aim65.machine import Machine
from aim65.core.scheduler import Scheduler


class FakeRiot:
    """Port A levels set by the test; port B read through the keyboard."""
    def __init__(self):
        self.columns = 0xFF
        self.source = None

    def output_levels(self, port):
        return self.columns, 0xFF

    def set_input_source(self, port, fn):
        self.source = fn


def keyboard():
    sched = Scheduler()
    sched.cpu = FakeCpu()
    kb = Keyboard(sched)
    riot = FakeRiot()
    kb.attach(riot)
    return kb, riot, sched


def rows(kb, riot, columns):
    riot.columns = columns
    return kb.rows()[1]


@pytest.mark.parametrize("ch,chord", [
    ("A", ("A", False, False)), ("a", ("A", False, False)), ("\n", (RETURN, False, False)),
    ("!", ("1", True, False)), ("<", (",", True, False)), ("=", ("-", True, False)),
    ("*", (":", True, False)), ("+", (";", True, False)), ("?", ("/", True, False)),
    ("[", (F1, False, False)), ("\x7f", ("DEL", False, False)), ("\x1b", ("ESC", False, False)),
    ("\x0f", ("O", False, True)), ("@", ("LF", True, False)), (" ", ("SPACE", False, False)),
    ('"', ("2", True, False)),
])
def test_chords(ch, chord):
    assert chord_for(ch) == chord


def test_matrix_positions_from_the_reference():
    assert MATRIX[F1] == (7, 7)
    assert MATRIX["A"] == (1, 6)
    assert MATRIX[RETURN] == (3, 0)
    assert MATRIX[CTRL] == (4, 0)


def test_idle_poll_presses_the_next_key_and_the_matrix_reads_it():
    kb, riot, sched = keyboard()
    kb.type("A")
    assert rows(kb, riot, 0x00) == 0xFF ^ (1 << 6)    # pressed at the idle poll
    assert rows(kb, riot, 0xFF ^ (1 << 1)) == 0xFF ^ (1 << 6)   # column PA1 alone
    assert rows(kb, riot, 0xFF ^ (1 << 2)) == 0xFF              # another column: nothing


def test_shifted_key_holds_shift_too():
    kb, riot, sched = keyboard()
    kb.type("!")
    rows(kb, riot, 0x00)
    col, row = MATRIX[LSHIFT]
    assert rows(kb, riot, 0xFF ^ (1 << col)) == 0xFF ^ (1 << row)


def test_hold_then_release_then_next_key_at_a_later_idle_poll():
    kb, riot, sched = keyboard()
    kb.type("AB")
    rows(kb, riot, 0x00)
    sched.cpu.processorCycles = HOLD_CYCLES - 1
    assert rows(kb, riot, 0x00) != 0xFF                 # still held
    sched.cpu.processorCycles = HOLD_CYCLES
    assert rows(kb, riot, 0x00) == 0xFF                 # the release is seen
    assert rows(kb, riot, 0x00) == 0xFF ^ (1 << 4)      # B (PA0, PB4) goes down now
    assert not kb.queue


def test_a_key_goes_down_only_when_all_columns_are_strobed():
    kb, riot, sched = keyboard()
    kb.type("A")
    assert rows(kb, riot, 0x7F) == 0xFF                 # the break check: no idle poll
    assert kb.queue


def test_empty_queue_at_an_idle_poll_stops_the_run():
    kb, riot, sched = keyboard()
    rows(kb, riot, 0x00)
    assert sched.stop_reason == "keywait"
    assert kb.waiting


def test_press_now_is_immediate():
    kb, riot, sched = keyboard()
    kb.press_now(F1)
    assert rows(kb, riot, 0x7F) == 0x7F                 # PA7 low: F1 pulls PB7 low


def test_typing_through_the_machine_sees_every_key_once():
    m = Machine(basic_rom=EMPTY_BASIC, monitor_rom=assemble_monitor(KEY_ECHO))
    m.run(100_000)
    m.keyboard.type("HELLO WORLD")
    assert m.run(10_000_000) == "keywait"
    assert m.transcript == "*" * 11


KEYCHAR_ECHO = KEY_ECHO.replace("    lda #$2a\n", "    lda $a7f5\n    bne +\n    lda #$2a\n*\n")


def test_characters_without_keys_come_through_keychar():
    from aim65.devices.keyboard import SPACE, extended_code
    assert chord_for("|") == (SPACE, False, False) and extended_code("|") == ord("|")
    assert chord_for("p") == ("P", False, False) and extended_code("p") == ord("p")
    assert extended_code("P") == 0 and extended_code("\n") == 0 and extended_code("?") == 0
    m = Machine(basic_rom=EMPTY_BASIC, monitor_rom=assemble_monitor(KEYCHAR_ECHO))
    m.run(100_000)
    m.keyboard.type("p|A")
    assert m.run(10_000_000) == "keywait"
    assert m.transcript == "p|*"
    assert m.peek(0xA7F5) == 0
