"""The new monitor's keyboard routines on the RIOT matrix (monitor reference B2, A13):
the decode table, the CTRL and SHIFT rules, rollover, the scan's leftovers.
"""
from __future__ import annotations

import pytest

from aim65.devices import keyboard as kb
from aim65.firmware.entries import MONITOR_RAM

ROLLFL = MONITOR_RAM["ROLLFL"]
KSTROBE = 0xA42B
DRA2 = 0xA480


def getkey(monitor, keys: str) -> int:
    assert monitor.call("GETKEY", keys=keys) == "returned"
    return monitor.cpu.a


PLAIN = [(k, c) for k, c in kb.KEY_CODE.items() if k not in (kb.LF, kb.PRINT)]


@pytest.mark.parametrize("key, code", PLAIN, ids=[k for k, _ in PLAIN])
def test_every_plain_key_gives_its_table_code(monitor, key, code):
    name = {" ": "SPACE"}.get(key, key)
    notation = key if len(key) == 1 and key not in "{} " else "{" + name + "}"
    assert getkey(monitor, notation) == code


@pytest.mark.parametrize("keys, code", [
    ("!", 0x21), ('"', 0x22), ("#", 0x23), ("(", 0x28), (")", 0x29), ("*", 0x2A), ("+", 0x2B),
    ("<", 0x3C), ("=", 0x3D), (">", 0x3E), ("?", 0x3F),
    ("{SHIFT-0}", 0x30), ("{SHIFT-A}", 0x41), ("{SHIFT-Z}", 0x5A), ("{SHIFT-ESC}", 0x0B),
    ("{SHIFT-LF}", 0x40), ("{SHIFT-F1}", 0x5B), ("{SHIFT-DEL}", 0x7F), ("{SHIFT-:}", 0x2A)])
def test_shift_rule(monitor, keys, code):
    assert getkey(monitor, keys) == code


@pytest.mark.parametrize("keys, code", [
    ("{CTRL-A}", 0x01), ("{CTRL-Z}", 0x1A), ("{CTRL-F1}", 0x1B), ("{CTRL-DEL}", 0x3F),
    ("{CTRL-LF}", 0x20), ("{CTRL-1}", 0x31), ("{CTRL-F3}", 0x1E)])
def test_ctrl_clears_bits_7_and_6(monitor, keys, code):
    assert getkey(monitor, keys) == code


def test_getky_debounces_and_decodes_in_about_10_ms(monitor):
    start = monitor.m.cycles
    assert monitor.call("GETKY", keys="K") == "returned"
    assert monitor.cpu.a == ord("K")
    assert 10_000 <= monitor.m.cycles - start < 12_000


def test_a_key_is_read_once_while_held(monitor):
    monitor.call("GETKEY", keys="R")
    monitor.m.keyboard.press("R")                          # still down
    assert monitor.call("ROONEK", limit=200_000) == "limit"   # waits for the release
    monitor.m.keyboard.release()
    assert monitor.call("ROONEK") == "returned"
    assert monitor.cpu.y == 0


def test_onekey_leaves_the_strobe_and_rows_of_the_column_it_found(monitor):
    monitor.m.keyboard.press("Q")                          # PA3, PB7
    monitor.call("ONEKEY")
    assert (monitor.cpu.y, monitor.peek(KSTROBE), monitor.peek(ROLLFL)) == (8, 0xF7, 0x7F)
    assert monitor.m.riot.output_levels("A")[0] == 0xF7
    monitor.m.keyboard.release()
    monitor.call("ONEKEY")
    assert (monitor.cpu.y, monitor.peek(ROLLFL)) == (0, 0xFF)
    assert monitor.m.riot.output_levels("A")[0] == 0xFF


def test_the_scan_drives_pa7_first(monitor):
    monitor.m.keyboard.press(kb.F1)                        # PA7, PB7
    monitor.call("ONEKEY")
    assert (monitor.cpu.y, monitor.peek(KSTROBE)) == (8, 0x7F)
