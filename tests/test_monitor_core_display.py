"""The new monitor's display driver, rubout and printer buffer (monitor reference A1, B3).

OUTDIS keeps a 60-character line and shows columns 0-19 (the last 20 once the line
is longer); bit 7 = 0 blanks the columns to the right of a character. PSLS backs
up one column and rebuilds the printer buffer; OUTPRI fills the 20-byte buffer.
"""
from __future__ import annotations

import pytest

from aim65 import board
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import CoreRig, label

CURPO2 = MONITOR_RAM["CURPO2"]
CURPOS = MONITOR_RAM["CURPOS"]
DIBUFF = MONITOR_RAM["DIBUFF"]
IBUFM = MONITOR_RAM["IBUFM"]
PRIFLG = MONITOR_RAM["PRIFLG"]
ALPHABET = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"


@pytest.fixture
def rig():
    """Booted warm with the printer off; display and line empty (CR), stream emptied."""
    r = CoreRig()
    assert r.warm_boot() == "keywait"
    r.call("OUTDIS", a=0x0D)
    r.poke(CURPOS, 0)
    r.clear_stream()
    return r


def show(rig, text, routine="OUTDIS", bit7=False):
    for ch in text:
        assert rig.call(routine, a=ord(ch) | (0x80 if bit7 else 0)) == "returned"


def line(rig, n):
    return "".join(chr(rig.peek(DIBUFF + i)) for i in range(n))


def test_a_character_with_bit7_clear_blanks_the_columns_to_its_right(rig):
    show(rig, "ABCDEFGH")
    rig.call("OUTDIS", a=0x8D)
    assert rig.display == "ABCDEFGH" + " " * 12
    show(rig, "XY")
    assert rig.display == "XY" + " " * 18


def test_a_character_with_bit7_set_leaves_the_right_side(rig):
    show(rig, "ABCDEFGH")
    rig.call("OUTDIS", a=0x8D)
    show(rig, "XY", bit7=True)
    assert rig.display == "XYCDEFGH" + " " * 12
    assert rig.peek(DIBUFF) == 0xD8                    # the buffer keeps the character as given


def test_8d_blanks_the_column_at_curpo2_and_resets_both_pointers(rig):
    show(rig, "ABCD")
    rig.poke(CURPO2, 2)
    rig.poke(CURPOS, 5)
    rig.call("OUTDIS", a=0x8D)
    assert rig.display == "AB D" + " " * 16
    assert (rig.peek(CURPO2), rig.peek(CURPOS)) == (0, 0)


def test_0d_blanks_the_display_and_resets_curpo2_only(rig):
    show(rig, "ABCD")
    rig.poke(CURPOS, 5)
    rig.call("OUTDIS", a=0x0D)
    assert rig.display == " " * 20
    assert (rig.peek(CURPO2), rig.peek(CURPOS)) == (0, 5)


def test_from_the_21st_character_the_display_shows_the_last_20(rig):
    show(rig, ALPHABET[:20])
    assert rig.display == ALPHABET[:20]
    show(rig, ALPHABET[20:25])
    assert rig.display == ALPHABET[5:25]
    assert rig.peek(CURPO2) == 25
    assert line(rig, 25) == ALPHABET[:25]


def test_the_line_keeps_60_characters_and_drops_the_rest(rig):
    text = (ALPHABET * 3)[:65]
    show(rig, text)
    assert rig.peek(CURPO2) == 60
    assert line(rig, 60) == text[:60]
    assert rig.display == text[40:60]


def test_the_display_shows_bits_0_to_6(rig):
    for code in (0xC1, 0xE2, 0x81):                   # 'A', 'b', $01 with bit 7 set
        rig.call("OUTDIS", a=code)
    assert rig.display == "Ab{01}" + " " * 17


def test_psls_near_the_start_blanks_the_column_and_rebuilds_the_printer_buffer(rig):
    show(rig, "ABCDE", routine="OUTPUT")
    rig.clear_stream()
    assert rig.call("PSLS", a=0x11, x=0x22, y=0x33) == "returned"
    assert (rig.cpu.a, rig.cpu.x, rig.cpu.y) == (0x11, 0x22, 0x33)
    assert rig.display == "ABCD" + " " * 16
    assert (rig.peek(CURPO2), rig.peek(CURPOS)) == (4, 4)
    assert bytes(rig.peek(IBUFM + i) for i in range(20)) == b"ABCD" + b" " * 16
    assert rig.stream == "\b"


def test_psls_past_20_redraws_the_20_characters_before_the_new_column(rig):
    rig.poke(PRIFLG, 0x01)                             # the low bits are cleared by a redraw
    show(rig, ALPHABET[:25], routine="OUTDP")
    rig.call("PSLS")
    assert rig.peek(CURPO2) == 24
    assert rig.display == ALPHABET[4:24]
    assert rig.peek(PRIFLG) == 0x00
    assert rig.peek(CURPOS) == 4                       # 24 is in the second 20 of the line
    assert bytes(rig.peek(IBUFM + i) for i in range(20)) == ALPHABET[20:24].encode() + b" " * 16


def test_psls_at_column_0_does_nothing(rig):
    rig.call("PSLS")
    assert (rig.peek(CURPO2), rig.display) == (0, " " * 20)


def test_psls_on_tty_prints_a_slash(rig):
    sent = []
    rig.m.add_fetch_hook(label("OUTTTY"), lambda pc: sent.append(rig.cpu.a) or False)
    board.set_switches(rig.m, kb=False)
    show(rig, "AB")
    rig.call("PSLS", a=0x44)
    assert sent[-1] == ord("/")
    assert rig.cpu.a == 0x44


def test_outpri_collects_20_characters_and_blanks_after_bit7_clear_ones(rig):
    show(rig, "HELLO", routine="OUTPRI")
    assert rig.peek(CURPOS) == 5
    assert bytes(rig.peek(IBUFM + i) for i in range(20)) == b"HELLO" + b" " * 15
    rig.poke(CURPOS, 1)
    rig.call("OUTPRI", a=ord("A") | 0x80)
    assert bytes(rig.peek(IBUFM + i) for i in range(5)) == b"H\xc1LLO"
    assert rig.display == " " * 20                     # the printer buffer only


def test_outpri_cr_blanks_the_rest_and_keeps_the_text_when_not_printing(rig):
    show(rig, "HELLO", routine="OUTPRI")
    rig.poke(CURPOS, 2)
    rig.call("OUTPRI", a=0x0D)
    assert rig.peek(CURPOS) == 0
    assert bytes(rig.peek(IBUFM + i) for i in range(20)) == b"HE" + b" " * 18
    assert rig.paper == []                             # PRIFLG bit 7 = 0: nothing printed


def test_output_goes_to_the_printer_buffer_then_the_display(rig):
    show(rig, "AIM", routine="OUTPUT")
    assert rig.display.startswith("AIM")
    assert bytes(rig.peek(IBUFM + i) for i in range(3)) == b"AIM"
    assert rig.stream == "AIM"


def test_output_with_priflg_bit0_goes_to_the_display_only(rig):
    rig.poke(PRIFLG, 0x81)
    show(rig, "ON", routine="OUTPUT")
    assert rig.display.startswith("ON")
    assert rig.peek(CURPOS) == 0


def test_crck_prints_a_line_only_if_it_holds_something(rig):
    rig.poke(PRIFLG, 0x80)
    show(rig, "LINE", routine="OUTPUT")
    rig.call("CRCK", x=3, y=4)
    assert (rig.cpu.x, rig.cpu.y) == (3, 4)
    assert rig.paper == ["LINE"]
    assert rig.display == "LINE" + " " * 16            # the text stays
    rig.call("CRCK")
    assert rig.paper == ["LINE"]
    assert rig.stream == "LINE\n\n"


def test_crlow_clears_the_display_and_prints_even_an_empty_line(rig):
    rig.poke(PRIFLG, 0x80)
    rig.poke(MONITOR_RAM["OUTFLG"], ord("X"))
    show(rig, "AB", routine="OUTPUT")
    rig.call("CRLOW", a=0x5C)
    rig.call("CRLOW")
    assert rig.cpu.a == 0
    assert rig.paper == ["AB", ""]
    assert rig.display == " " * 20
    assert rig.peek(MONITOR_RAM["OUTFLG"]) == ord("X")


def test_crlf_to_the_discard_device_shows_nothing(rig):
    rig.poke(MONITOR_RAM["OUTFLG"], ord("X"))
    show(rig, "AB", routine="OUTPUT")
    rig.call("CRLF")
    assert rig.display.startswith("AB")
    assert rig.stream == "AB"
