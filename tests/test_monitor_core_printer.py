"""The new monitor's thermal printer: the print line on the system VIA and the 5x7 font
(monitor reference B4, A13), read back by the print head model (aim65/devices/printer_head.py).
"""
from __future__ import annotations

import pytest

from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import CoreRig, label, rom

CURPO2 = MONITOR_RAM["CURPO2"]
CURPOS = MONITOR_RAM["CURPOS"]
IBUFM = MONITOR_RAM["IBUFM"]
PRIFLG = MONITOR_RAM["PRIFLG"]
PCR = 0xA80C
FONT_BYTES = 320


def font() -> bytes:
    base = label("FONT") - 0xE000
    return bytes(rom().image[base:base + FONT_BYTES])


def glyph_index(ch: str) -> int:
    return ord(ch) & 0x3F


@pytest.fixture
def rig():
    r = CoreRig()
    assert r.warm_boot() == "keywait"
    r.clear_stream()
    return r


def fill(rig, data: bytes) -> None:
    for i in range(20):
        rig.poke(IBUFM + i, data[i] if i < len(data) else 0x20)


def test_the_font_is_64_distinct_glyphs_of_7_rows_with_a_blank_space():
    table = font()
    glyphs = [table[i:i + 5] for i in range(0, FONT_BYTES, 5)]
    assert len(set(glyphs)) == 64
    assert glyphs[glyph_index(" ")] == bytes(5)
    assert all(b < 0x80 for b in table)                # rows 0-6 only: row 7 is the line gap
    assert all(any(g) for i, g in enumerate(glyphs) if i != glyph_index(" "))


def test_the_font_ends_before_the_6502_vectors():
    assert label("FONT") + FONT_BYTES == 0xFFFA


def test_ipso_prints_the_buffer_dot_for_dot_with_the_font(rig):
    text = b"AIM 65 PRINTS 0-9 ?!"
    fill(rig, text)
    assert rig.call("IPSO") == "returned"
    (paper_line,) = rig.head.lines
    table = font()
    for i, code in enumerate(text):
        g = glyph_index(chr(code)) * 5
        assert paper_line.cell(i) == table[g:g + 5], chr(code)
    assert rig.paper == [text.decode()]
    assert rig.peek(PCR) == 0xE1                       # motor off again


@pytest.mark.parametrize("first", [0x20, 0x30, 0x40, 0x50])
def test_every_glyph_prints_as_itself(rig, first):
    codes = bytes(range(first, first + 16))
    fill(rig, codes)
    rig.call("IPSO")
    assert rig.paper == [codes.decode().rstrip(" ")]


def test_the_glyph_is_chosen_by_bits_0_to_5(rig):
    fill(rig, bytes([0x01, 0x1A, 0x61, 0x7F, 0xC8, 0xBF, 0x00]))
    rig.call("IPSO")
    assert rig.paper == ["AZ!?H?@"]


def test_ipst_prints_only_with_the_printer_on(rig):
    fill(rig, b"OFF")
    rig.poke(PRIFLG, 0x00)
    rig.call("IPST")
    assert rig.paper == []
    rig.poke(PRIFLG, 0x80)
    rig.call("IPST")
    assert rig.paper == ["OFF"]


def test_outpri_prints_a_full_line_at_the_21st_character(rig):
    rig.poke(PRIFLG, 0x80)
    rig.poke(CURPOS, 0)
    for ch in b"ABCDEFGHIJKLMNOPQRSTU":
        rig.call("OUTPRI", a=ch)
    assert rig.paper == ["ABCDEFGHIJKLMNOPQRST"]
    assert rig.peek(CURPOS) == 1
    rig.call("OUTPRI", a=0x0D)
    assert rig.paper == ["ABCDEFGHIJKLMNOPQRST", "U"]


def test_the_lf_key_feeds_one_empty_line_whatever_priflg_says(rig):
    fill(rig, b"NOT PRINTED")
    assert rig.call("GETKEY", keys="{LF}A") == "returned"
    assert rig.cpu.a == ord("A")
    assert rig.paper == [""]


def test_the_print_key_prints_the_buffer_with_the_printer_off(rig):
    fill(rig, b"PRINT KEY")
    assert rig.call("GETKEY", keys="{PRINT}B") == "returned"
    assert rig.cpu.a == ord("B")
    assert rig.paper == ["PRINT KEY"]


def test_ctrl_print_toggles_the_printer_and_shows_on_off_over_the_line(rig):
    rig.poke(CURPO2, 1)
    rig.poke(CURPOS, 1)
    rig.call("GETKEY", keys="{CTRL-PRINT}C")
    assert rig.peek(PRIFLG) == 0x80
    assert rig.display == "<ON" + " " * 17
    assert (rig.peek(CURPO2), rig.peek(CURPOS)) == (1, 1)
    rig.poke(PRIFLG, 0x81)                             # any non-zero value becomes $00
    rig.call("GETKEY", keys="{CTRL-PRINT}D")
    assert rig.peek(PRIFLG) == 0x00
    assert rig.stream == "ON OFF"


def test_no_start_signal_is_printer_down(rig):
    rig.head.powered = False
    rig.poke(PRIFLG, 0x80)
    fill(rig, b"LOST")
    start = rig.m.cycles
    assert rig.call("IPSO") == "keywait"               # back at the prompt (COMIN)
    assert 2 * 255 * 1024 <= rig.m.cycles - start < 600_000
    assert rig.peek(PRIFLG) == 0x00
    assert rig.peek(PCR) == 0xE1
    assert rig.stream == " PRINTER DOWN\n<"


def test_power_up_without_a_printer_says_printer_down_instead_of_the_greeting():
    r = CoreRig(printer=False)
    assert r.cold_boot() == "keywait"
    assert r.stream == " PRINTER DOWN\n<"
    assert r.display == "<PRINTER DOWN" + " " * 7
    assert r.peek(PRIFLG) == 0x00
