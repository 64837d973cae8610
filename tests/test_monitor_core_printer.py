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


def fill(monitor, data: bytes) -> None:
    for i in range(20):
        monitor.poke(IBUFM + i, data[i] if i < len(data) else 0x20)


def test_the_font_is_64_distinct_glyphs_of_7_rows_with_a_blank_space():
    table = font()
    glyphs = [table[i:i + 5] for i in range(0, FONT_BYTES, 5)]
    assert len(set(glyphs)) == 64
    assert glyphs[glyph_index(" ")] == bytes(5)
    assert all(b < 0x80 for b in table)                # rows 0-6 only: row 7 is the line gap
    assert all(any(g) for i, g in enumerate(glyphs) if i != glyph_index(" "))


def test_the_font_ends_before_the_6502_vectors():
    assert label("FONT") + FONT_BYTES == 0xFFFA


def test_ipso_prints_the_buffer_dot_for_dot_with_the_font(monitor):
    text = b"AIM 65 PRINTS 0-9 ?!"
    fill(monitor, text)
    assert monitor.call("IPSO") == "returned"
    (paper_line,) = monitor.head.lines
    table = font()
    for i, code in enumerate(text):
        g = glyph_index(chr(code)) * 5
        assert paper_line.cell(i) == table[g:g + 5], chr(code)
    assert monitor.paper == [text.decode()]
    assert monitor.peek(PCR) == 0xE1                       # motor off again


@pytest.mark.parametrize("first", [0x20, 0x30, 0x40, 0x50])
def test_every_glyph_prints_as_itself(monitor, first):
    codes = bytes(range(first, first + 16))
    fill(monitor, codes)
    monitor.call("IPSO")
    assert monitor.paper == [codes.decode().rstrip(" ")]


def test_the_glyph_is_chosen_by_bits_0_to_5(monitor):
    fill(monitor, bytes([0x01, 0x1A, 0x61, 0x7F, 0xC8, 0xBF, 0x00]))
    monitor.call("IPSO")
    assert monitor.paper == ["AZ!?H?@"]


def test_ipst_prints_only_with_the_printer_on(monitor):
    fill(monitor, b"OFF")
    monitor.poke(PRIFLG, 0x00)
    monitor.call("IPST")
    assert monitor.paper == []
    monitor.poke(PRIFLG, 0x80)
    monitor.call("IPST")
    assert monitor.paper == ["OFF"]


def test_outpri_prints_a_full_line_at_the_21st_character(monitor):
    monitor.poke(PRIFLG, 0x80)
    monitor.poke(CURPOS, 0)
    for ch in b"ABCDEFGHIJKLMNOPQRSTU":
        monitor.call("OUTPRI", a=ch)
    assert monitor.paper == ["ABCDEFGHIJKLMNOPQRST"]
    assert monitor.peek(CURPOS) == 1
    monitor.call("OUTPRI", a=0x0D)
    assert monitor.paper == ["ABCDEFGHIJKLMNOPQRST", "U"]


def test_the_lf_key_feeds_one_empty_line_whatever_priflg_says(monitor):
    fill(monitor, b"NOT PRINTED")
    assert monitor.call("GETKEY", keys="{LF}A") == "returned"
    assert monitor.cpu.a == ord("A")
    assert monitor.paper == [""]


def test_the_print_key_prints_the_buffer_with_the_printer_off(monitor):
    fill(monitor, b"PRINT KEY")
    assert monitor.call("GETKEY", keys="{PRINT}B") == "returned"
    assert monitor.cpu.a == ord("B")
    assert monitor.paper == ["PRINT KEY"]


def test_ctrl_print_toggles_the_printer_and_shows_on_off_over_the_line(monitor):
    monitor.poke(CURPO2, 1)
    monitor.poke(CURPOS, 1)
    monitor.call("GETKEY", keys="{CTRL-PRINT}C")
    assert monitor.peek(PRIFLG) == 0x80
    assert monitor.display == "<ON" + " " * 17
    assert (monitor.peek(CURPO2), monitor.peek(CURPOS)) == (1, 1)
    monitor.poke(PRIFLG, 0x81)                             # any non-zero value becomes $00
    monitor.call("GETKEY", keys="{CTRL-PRINT}D")
    assert monitor.peek(PRIFLG) == 0x00
    assert monitor.stream == "ON OFF"


def test_no_start_signal_is_printer_down(monitor):
    monitor.head.powered = False
    monitor.poke(PRIFLG, 0x80)
    fill(monitor, b"LOST")
    start = monitor.m.cycles
    assert monitor.call("IPSO") == "keywait"               # back at the prompt (COMIN)
    assert 2 * 255 * 1024 <= monitor.m.cycles - start < 600_000
    assert monitor.peek(PRIFLG) == 0x00
    assert monitor.peek(PCR) == 0xE1
    assert monitor.stream == " PRINTER DOWN\n<"


def test_power_up_without_a_printer_says_printer_down_instead_of_the_greeting():
    r = CoreRig(printer=False)
    assert r.cold_boot() == "keywait"
    assert r.stream == " PRINTER DOWN\n<"
    assert r.display == "<PRINTER DOWN" + " " * 7
    assert r.peek(PRIFLG) == 0x00
