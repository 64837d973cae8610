"""The new monitor's keyboard routines on the RIOT matrix (monitor reference B2, A13):
the decode table, the CTRL and SHIFT rules, rollover, the scan's leftovers.
"""
from __future__ import annotations

import pytest

from aim65.devices import keyboard as kb
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import CoreRig

ROLLFL = MONITOR_RAM["ROLLFL"]
KSTROBE = 0xA42B
DRA2 = 0xA480


@pytest.fixture
def rig():
    r = CoreRig()
    assert r.warm_boot() == "keywait"
    r.clear_stream()
    return r


def getkey(rig, keys: str) -> int:
    assert rig.call("GETKEY", keys=keys) == "returned"
    return rig.cpu.a


PLAIN = [(k, c) for k, c in kb.KEY_CODE.items() if k not in (kb.LF, kb.PRINT)]


@pytest.mark.parametrize("key, code", PLAIN, ids=[k for k, _ in PLAIN])
def test_every_plain_key_gives_its_table_code(rig, key, code):
    name = {" ": "SPACE"}.get(key, key)
    notation = key if len(key) == 1 and key not in "{} " else "{" + name + "}"
    assert getkey(rig, notation) == code


@pytest.mark.parametrize("keys, code", [
    ("!", 0x21), ('"', 0x22), ("#", 0x23), ("(", 0x28), (")", 0x29), ("*", 0x2A), ("+", 0x2B),
    ("<", 0x3C), ("=", 0x3D), (">", 0x3E), ("?", 0x3F),
    ("{SHIFT-0}", 0x30), ("{SHIFT-A}", 0x41), ("{SHIFT-Z}", 0x5A), ("{SHIFT-ESC}", 0x0B),
    ("{SHIFT-LF}", 0x40), ("{SHIFT-F1}", 0x5B), ("{SHIFT-DEL}", 0x7F), ("{SHIFT-:}", 0x2A)])
def test_shift_rule(rig, keys, code):
    assert getkey(rig, keys) == code


@pytest.mark.parametrize("keys, code", [
    ("{CTRL-A}", 0x01), ("{CTRL-Z}", 0x1A), ("{CTRL-F1}", 0x1B), ("{CTRL-DEL}", 0x3F),
    ("{CTRL-LF}", 0x20), ("{CTRL-1}", 0x31), ("{CTRL-F3}", 0x1E)])
def test_ctrl_clears_bits_7_and_6(rig, keys, code):
    assert getkey(rig, keys) == code


def test_getky_debounces_and_decodes_in_about_10_ms(rig):
    start = rig.m.cycles
    assert rig.call("GETKY", keys="K") == "returned"
    assert rig.cpu.a == ord("K")
    assert 10_000 <= rig.m.cycles - start < 12_000


def test_a_key_is_read_once_while_held(rig):
    rig.call("GETKEY", keys="R")
    rig.m.keyboard.press("R")                          # still down
    assert rig.call("ROONEK", limit=200_000) == "limit"   # waits for the release
    rig.m.keyboard.release()
    assert rig.call("ROONEK") == "returned"
    assert rig.cpu.y == 0


def test_onekey_leaves_the_strobe_and_rows_of_the_column_it_found(rig):
    rig.m.keyboard.press("Q")                          # PA3, PB7
    rig.call("ONEKEY")
    assert (rig.cpu.y, rig.peek(KSTROBE), rig.peek(ROLLFL)) == (8, 0xF7, 0x7F)
    assert rig.m.riot.output_levels("A")[0] == 0xF7
    rig.m.keyboard.release()
    rig.call("ONEKEY")
    assert (rig.cpu.y, rig.peek(ROLLFL)) == (0, 0xFF)
    assert rig.m.riot.output_levels("A")[0] == 0xFF


def test_the_scan_drives_pa7_first(rig):
    rig.m.keyboard.press(kb.F1)                        # PA7, PB7
    rig.call("ONEKEY")
    assert (rig.cpu.y, rig.peek(KSTROBE)) == (8, 0x7F)
