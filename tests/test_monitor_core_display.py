"""The new monitor's display driver, rubout and printer buffer (monitor reference A1, B3).

OUTDIS keeps a 60-character line and shows columns 0-19 (the last 20 once the line
is longer); bit 7 = 0 blanks the columns to the right of a character. PSLS backs
up one column and rebuilds the printer buffer; OUTPRI fills the 20-byte buffer.
"""
from __future__ import annotations

import pytest

from aim65 import board
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import label

CURPO2 = MONITOR_RAM["CURPO2"]
CURPOS = MONITOR_RAM["CURPOS"]
DIBUFF = MONITOR_RAM["DIBUFF"]
IBUFM = MONITOR_RAM["IBUFM"]
PRIFLG = MONITOR_RAM["PRIFLG"]
ALPHABET = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"


@pytest.fixture
def monitor(monitor):
    """The booted machine (conftest.py) with the display and the line emptied (a CR to
    OUTDIS) and the printer pointer at 0."""
    monitor.call("OUTDIS", a=0x0D)
    monitor.poke(CURPOS, 0)
    monitor.clear_stream()
    return monitor


def show(monitor, text, routine="OUTDIS", bit7=False):
    for ch in text:
        assert monitor.call(routine, a=ord(ch) | (0x80 if bit7 else 0)) == "returned"


def line(monitor, n):
    return "".join(chr(monitor.peek(DIBUFF + i)) for i in range(n))


def test_a_character_with_bit7_clear_blanks_the_columns_to_its_right(monitor):
    show(monitor, "ABCDEFGH")
    monitor.call("OUTDIS", a=0x8D)
    assert monitor.display == "ABCDEFGH" + " " * 12
    show(monitor, "XY")
    assert monitor.display == "XY" + " " * 18


def test_a_character_with_bit7_set_leaves_the_right_side(monitor):
    show(monitor, "ABCDEFGH")
    monitor.call("OUTDIS", a=0x8D)
    show(monitor, "XY", bit7=True)
    assert monitor.display == "XYCDEFGH" + " " * 12
    assert monitor.peek(DIBUFF) == 0xD8                    # the buffer keeps the character as given


def test_8d_blanks_the_column_at_curpo2_and_resets_both_pointers(monitor):
    show(monitor, "ABCD")
    monitor.poke(CURPO2, 2)
    monitor.poke(CURPOS, 5)
    monitor.call("OUTDIS", a=0x8D)
    assert monitor.display == "AB D" + " " * 16
    assert (monitor.peek(CURPO2), monitor.peek(CURPOS)) == (0, 0)


def test_0d_blanks_the_display_and_resets_curpo2_only(monitor):
    show(monitor, "ABCD")
    monitor.poke(CURPOS, 5)
    monitor.call("OUTDIS", a=0x0D)
    assert monitor.display == " " * 20
    assert (monitor.peek(CURPO2), monitor.peek(CURPOS)) == (0, 5)


def test_from_the_21st_character_the_display_shows_the_last_20(monitor):
    show(monitor, ALPHABET[:20])
    assert monitor.display == ALPHABET[:20]
    show(monitor, ALPHABET[20:25])
    assert monitor.display == ALPHABET[5:25]
    assert monitor.peek(CURPO2) == 25
    assert line(monitor, 25) == ALPHABET[:25]


def test_the_line_keeps_60_characters_and_drops_the_rest(monitor):
    text = (ALPHABET * 3)[:65]
    show(monitor, text)
    assert monitor.peek(CURPO2) == 60
    assert line(monitor, 60) == text[:60]
    assert monitor.display == text[40:60]


def test_the_display_shows_bits_0_to_6(monitor):
    for code in (0xC1, 0xE2, 0x81):                   # 'A', 'b', $01 with bit 7 set
        monitor.call("OUTDIS", a=code)
    assert monitor.display == "Ab{01}" + " " * 17


def test_psls_near_the_start_blanks_the_column_and_rebuilds_the_printer_buffer(monitor):
    show(monitor, "ABCDE", routine="OUTPUT")
    monitor.clear_stream()
    assert monitor.call("PSLS", a=0x11, x=0x22, y=0x33) == "returned"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (0x11, 0x22, 0x33)
    assert monitor.display == "ABCD" + " " * 16
    assert (monitor.peek(CURPO2), monitor.peek(CURPOS)) == (4, 4)
    assert bytes(monitor.peek(IBUFM + i) for i in range(20)) == b"ABCD" + b" " * 16
    assert monitor.stream == "\b"


def test_psls_past_20_redraws_the_20_characters_before_the_new_column(monitor):
    monitor.poke(PRIFLG, 0x01)                             # the low bits are cleared by a redraw
    show(monitor, ALPHABET[:25], routine="OUTDP")
    monitor.call("PSLS")
    assert monitor.peek(CURPO2) == 24
    assert monitor.display == ALPHABET[4:24]
    assert monitor.peek(PRIFLG) == 0x00
    assert monitor.peek(CURPOS) == 4                       # 24 is in the second 20 of the line
    assert bytes(monitor.peek(IBUFM + i) for i in range(20)) == ALPHABET[20:24].encode() + b" " * 16


def test_psls_at_column_0_does_nothing(monitor):
    monitor.call("PSLS")
    assert (monitor.peek(CURPO2), monitor.display) == (0, " " * 20)


def test_psls_on_tty_prints_a_slash(monitor):
    sent = []
    monitor.m.add_fetch_hook(label("OUTTTY"), lambda pc: sent.append(monitor.cpu.a) or False)
    board.set_switches(monitor.m, kb=False)
    show(monitor, "AB")
    monitor.call("PSLS", a=0x44)
    assert sent[-1] == ord("/")
    assert monitor.cpu.a == 0x44


def test_outpri_collects_20_characters_and_blanks_after_bit7_clear_ones(monitor):
    show(monitor, "HELLO", routine="OUTPRI")
    assert monitor.peek(CURPOS) == 5
    assert bytes(monitor.peek(IBUFM + i) for i in range(20)) == b"HELLO" + b" " * 15
    monitor.poke(CURPOS, 1)
    monitor.call("OUTPRI", a=ord("A") | 0x80)
    assert bytes(monitor.peek(IBUFM + i) for i in range(5)) == b"H\xc1LLO"
    assert monitor.display == " " * 20                     # the printer buffer only


def test_outpri_cr_blanks_the_rest_and_keeps_the_text_when_not_printing(monitor):
    show(monitor, "HELLO", routine="OUTPRI")
    monitor.poke(CURPOS, 2)
    monitor.call("OUTPRI", a=0x0D)
    assert monitor.peek(CURPOS) == 0
    assert bytes(monitor.peek(IBUFM + i) for i in range(20)) == b"HE" + b" " * 18
    assert monitor.paper == []                             # PRIFLG bit 7 = 0: nothing printed


def test_output_goes_to_the_printer_buffer_then_the_display(monitor):
    show(monitor, "AIM", routine="OUTPUT")
    assert monitor.display.startswith("AIM")
    assert bytes(monitor.peek(IBUFM + i) for i in range(3)) == b"AIM"
    assert monitor.stream == "AIM"


def test_output_with_priflg_bit0_goes_to_the_display_only(monitor):
    monitor.poke(PRIFLG, 0x81)
    show(monitor, "ON", routine="OUTPUT")
    assert monitor.display.startswith("ON")
    assert monitor.peek(CURPOS) == 0


def test_crck_prints_a_line_only_if_it_holds_something(monitor):
    monitor.poke(PRIFLG, 0x80)
    show(monitor, "LINE", routine="OUTPUT")
    monitor.call("CRCK", x=3, y=4)
    assert (monitor.cpu.x, monitor.cpu.y) == (3, 4)
    assert monitor.paper == ["LINE"]
    assert monitor.display == "LINE" + " " * 16            # the text stays
    monitor.call("CRCK")
    assert monitor.paper == ["LINE"]
    assert monitor.stream == "LINE\n\n"


def test_crlow_clears_the_display_and_prints_even_an_empty_line(monitor):
    monitor.poke(PRIFLG, 0x80)
    monitor.poke(MONITOR_RAM["OUTFLG"], ord("X"))
    show(monitor, "AB", routine="OUTPUT")
    monitor.call("CRLOW", a=0x5C)
    monitor.call("CRLOW")
    assert monitor.cpu.a == 0
    assert monitor.paper == ["AB", ""]
    assert monitor.display == " " * 20
    assert monitor.peek(MONITOR_RAM["OUTFLG"]) == ord("X")


def test_crlf_to_the_discard_device_shows_nothing(monitor):
    monitor.poke(MONITOR_RAM["OUTFLG"], ord("X"))
    show(monitor, "AB", routine="OUTPUT")
    monitor.call("CRLF")
    assert monitor.display.startswith("AB")
    assert monitor.stream == "AB"
