"""The new monitor's entry points (monitor reference A11): registers kept, results, flags.

Each routine is called as a subroutine on a booted machine (tests/monitor_core_rig.py)
and checked against its contract: what it returns, what it keeps, what it prints.
"""
from __future__ import annotations

import pytest

from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import FLAG_C, FLAG_V, FLAG_Z, label

ADDR = MONITOR_RAM["ADDR"]
CKSUM = MONITOR_RAM["CKSUM"]
COUNT = MONITOR_RAM["COUNT"]
CURPO2 = MONITOR_RAM["CURPO2"]
CURPOS = MONITOR_RAM["CURPOS"]
INFLG = MONITOR_RAM["INFLG"]
OUTFLG = MONITOR_RAM["OUTFLG"]
PRIFLG = MONITOR_RAM["PRIFLG"]
SAVPC = MONITOR_RAM["SAVPC"]
HEXBUF = 0xA429


@pytest.mark.parametrize("a", [0x41, 0xC1, 0x0D, 0x8D, 0x20, 0x7F])
def test_output_keeps_a_x_y(monitor, a):
    assert monitor.call("OUTPUT", a=a, x=0x5A, y=0xA5) == "returned"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (a, 0x5A, 0xA5)


@pytest.mark.parametrize("routine", ["OUTDIS", "OUTPRI", "OUTDP"])
def test_display_and_printer_drivers_keep_a_x_y(monitor, routine):
    assert monitor.call(routine, a=0x4B, x=0x01, y=0xFE) == "returned"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (0x4B, 0x01, 0xFE)


def test_blank_at_column_0_returns_carry_set_overflow_clear(monitor):
    # a traced JSR BLANK shows P = $21 afterwards on the genuine monitor (trace_step)
    monitor.poke(CURPO2, 0)
    monitor.poke(CURPOS, 0)
    assert monitor.call("BLANK", a=0, p=0x40) == "returned"
    assert monitor.cpu.p & (FLAG_C | FLAG_V) == FLAG_C
    assert monitor.display == " " * 20


def test_kep_prints_to_the_first_bit7_byte_and_leaves_y_past_it(monitor):
    assert monitor.call("KEP", y=0x1C, x=0x77) == "returned"
    assert monitor.stream == "MORE?"
    assert (monitor.cpu.x, monitor.cpu.y) == (0x77, 0x21)


@pytest.mark.parametrize("routine, text", [("QM", "?"), ("EQUAL", "="), ("PSL1", "/"),
                                            ("BLANK", " "), ("BLANK2", "  ")])
def test_one_character_outputs_keep_x_y(monitor, routine, text):
    assert monitor.call(routine, x=0x12, y=0x34) == "returned"
    assert monitor.stream == text
    assert (monitor.cpu.x, monitor.cpu.y) == (0x12, 0x34)


def test_numa_wrax_nout(monitor):
    monitor.call("NUMA", a=0x3C, x=1, y=2)
    assert (monitor.stream, monitor.cpu.x, monitor.cpu.y) == ("3C", 1, 2)
    monitor.clear_stream()
    monitor.call("WRAX", a=0x12, x=0xAB, y=9)
    assert (monitor.stream, monitor.cpu.x, monitor.cpu.y) == ("12AB", 0xAB, 9)
    digits = ""
    for n in range(16):
        monitor.clear_stream()
        monitor.call("NOUT", a=0xF0 | n)
        digits += monitor.stream
    assert digits == "0123456789ABCDEF"


@pytest.mark.parametrize("ch, value", [("0", 0), ("9", 9), ("A", 10), ("F", 15)])
def test_hex_gives_the_digit_and_pack_shifts_it_in(monitor, ch, value):
    monitor.call("HEX", a=ord(ch), x=3, y=4)
    assert (monitor.cpu.a, monitor.cpu.p & FLAG_C, monitor.peek(HEXBUF)) == (value, 0, value)
    assert (monitor.cpu.x, monitor.cpu.y) == (3, 4)
    monitor.call("PACK", a=ord("7"))
    assert (monitor.cpu.a, monitor.peek(HEXBUF)) == ((value << 4 | 7) & 0xFF, (value << 4 | 7) & 0xFF)


@pytest.mark.parametrize("ch", ["/", ":", "@", "G", "a", " ", "\r"])
def test_hex_rejects_non_hex_characters_keeping_a(monitor, ch):
    monitor.poke(HEXBUF, 0x55)
    monitor.call("PACK", a=ord(ch), x=3, y=4)
    assert (monitor.cpu.a, monitor.cpu.p & FLAG_C, monitor.peek(HEXBUF)) == (ord(ch), FLAG_C, 0x55)
    assert (monitor.cpu.x, monitor.cpu.y) == (3, 4)


def test_pclld_and_lday_read_through_a_pointer_without_page_zero(monitor):
    monitor.poke(SAVPC, 0x00)
    monitor.poke(SAVPC + 1, 0x03)
    monitor.poke(0x0302, 0x5A)
    zero_page = [monitor.peek(a) for a in range(0x100)]
    monitor.call("PCLLD", y=2, x=0x99)
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (0x5A, 0x99, 2)
    monitor.poke(ADDR, 0x00)
    monitor.poke(ADDR + 1, 0xE0)
    monitor.call("LDAY", a=ADDR & 0xFF, y=1, x=0x42)
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (ord("R"), 0x42, 1)    # $E001: "FROM="
    assert [monitor.peek(a) for a in range(0x100)] == zero_page


def test_saddr_stores_and_compares(monitor):
    monitor.poke(ADDR, 0x00)
    monitor.poke(ADDR + 1, 0x03)
    monitor.call("SADDR", a=0x77, x=5, y=1)
    assert monitor.peek(0x0301) == 0x77
    assert monitor.cpu.p & FLAG_Z
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (0x77, 5, 1)
    monitor.poke(ADDR + 1, 0xE0)                                # ROM: does not read back
    monitor.call("SADDR", a=0x77, x=5, y=1)
    assert not monitor.cpu.p & FLAG_Z
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (0x77, 5, 1)


def test_phxy_plxy_keep_x_and_y_beneath_the_return_address(monitor):
    # $0200: JSR PHXY / LDX #0 / LDY #0 / LDA #0 / JSR PLXY / RTS
    phxy, plxy = label("PHXY"), label("PLXY")
    code = [0x20, phxy & 0xFF, phxy >> 8, 0xA2, 0, 0xA0, 0, 0xA9, 0x66,
            0x20, plxy & 0xFF, plxy >> 8, 0x60]
    for i, b in enumerate(code):
        monitor.poke(0x0200 + i, b)
    assert monitor.call(0x0200, a=0x33, x=0x11, y=0x22) == "returned"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y, monitor.cpu.sp) == (0x66, 0x11, 0x22, 0xFF)


def test_clr_and_clrck(monitor):
    monitor.poke(CURPO2, 7)
    monitor.poke(CURPOS, 9)
    monitor.call("CLR")
    assert (monitor.peek(CURPO2), monitor.peek(CURPOS)) == (0, 0)
    monitor.poke(CKSUM, 0x12)
    monitor.poke(CKSUM + 1, 0x34)
    monitor.call("CLRCK")
    assert (monitor.peek(CKSUM), monitor.peek(CKSUM + 1)) == (0, 0)


def test_ttytst_reads_the_switch_and_the_tty_line(monitor):
    from aim65 import board
    monitor.call("TTYTST")
    assert not monitor.cpu.p & FLAG_Z and monitor.cpu.p & FLAG_V      # KB, TTY line idle (1)
    board.set_switches(monitor.m, kb=False)
    monitor.call("TTYTST")
    assert monitor.cpu.p & FLAG_Z


def test_inlow_ll_outlow(monitor):
    for routine, expect in (("INLOW", (0x0D, ord("X"))), ("OUTLOW", (ord("X"), 0x0D)), ("LL", (0x0D, 0x0D))):
        monitor.poke(INFLG, ord("X"))
        monitor.poke(OUTFLG, ord("X"))
        monitor.call(routine)
        assert (monitor.peek(INFLG), monitor.peek(OUTFLG)) == expect, routine


def address_entry(monitor, keys):
    monitor.call("ADDNE", keys=keys)
    return monitor.peek(ADDR) | monitor.peek(ADDR + 1) << 8, monitor.cpu.p & FLAG_C


@pytest.mark.parametrize("keys, value", [("5\n", 0x0005), ("AB\n", 0x00AB), ("ABC\n", 0x0ABC),
                                         ("1234\n", 0x1234), ("FFFF ", 0xFFFF), ("12345\n", 0x2345),
                                         ("XYZ0123\n", 0x0123), ("0123456789\n", 0x6789)])
def test_addne_takes_the_last_four_characters(monitor, keys, value):
    assert address_entry(monitor, keys) == (value, 0)
    assert monitor.peek(CKSUM) == 0
    assert monitor.stream == keys.rstrip("\n")


def test_addne_ends_at_the_eleventh_character(monitor):
    assert address_entry(monitor, "0123456789A") == (0x789A, 0)
    assert monitor.reason == "returned"                   # no terminator was read
    assert monitor.stream == "0123456789A"


def test_addne_default_is_0200_with_flag_2(monitor):
    assert address_entry(monitor, "\n") == (0x0200, 0)
    assert monitor.peek(CKSUM) == 0x02
    assert monitor.stream == ""
    assert address_entry(monitor, " ") == (0x0200, 0)
    assert monitor.stream == " "


def test_addne_error_leaves_the_half_converted_bytes(monitor):
    assert address_entry(monitor, "12G4\n") == (0x1231, FLAG_C)
    assert (monitor.peek(CKSUM), monitor.peek(CKSUM + 1)) == (ord("G"), ord("4"))
    assert monitor.stream == "12G4 ERROR      \n"
    assert monitor.raw_stream[4:16] == bytes(c | 0x80 for c in b" ERROR      ")


def test_addne_del_removes_characters_and_does_nothing_at_the_start(monitor):
    assert address_entry(monitor, "{DEL}9{DEL}12{DEL}3\n") == (0x0013, 0)
    assert monitor.stream == "9\b12\b3"


def test_addin_prints_the_equals_sign(monitor):
    monitor.call("ADDIN", keys="7\n")
    assert monitor.stream == "=7"
    assert monitor.peek(ADDR) == 7


@pytest.mark.parametrize("keys, a, carry, echo", [
    ("3F", 0x3F, 0, "3F"), ("\n", 0x0D, FLAG_C, ""), (" ", 0x20, FLAG_C, " "), (".", 0x20, FLAG_C, "."),
    ("1 ", 0x20, FLAG_C, "1 "), ("1G", ord("G"), FLAG_C, "1G"), ("Q", ord("Q"), FLAG_C, "Q")])
def test_rd2(monitor, keys, a, carry, echo):
    monitor.call("RD2", keys=keys, x=0x21, y=0x43)
    assert (monitor.cpu.a, monitor.cpu.p & FLAG_C, monitor.stream) == (a, carry, echo)
    assert (monitor.cpu.x, monitor.cpu.y) == (0x21, 0x43)


@pytest.mark.parametrize("keys, count", [("\n", 0x01), (" ", 0x2C), (".", 0x2C), ("X", 0x54),
                                         ("25", 0x25), ("00", 0x00)])
def test_gcnt(monitor, keys, count):
    monitor.call("GCNT", keys=keys)
    assert monitor.peek(COUNT) == count


@pytest.mark.parametrize("count, after, done", [(0x10, 0x09, False), (0x01, 0x00, True),
                                                (0x00, 0x99, False), (0x2C, 0x2C, False),
                                                (0x21, 0x20, False)])
def test_done_counts_down_in_decimal(monitor, count, after, done):
    monitor.poke(COUNT, count)
    monitor.call("DONE")
    assert monitor.peek(COUNT) == after
    assert bool(monitor.cpu.p & FLAG_Z) == done
    assert not monitor.cpu.p & 0x08                          # decimal mode off again


def test_read_keeps_x_y_without_echo(monitor):
    monitor.call("READ", keys="M", x=0x0A, y=0x0B)
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y, monitor.stream) == (ord("M"), 0x0A, 0x0B, "")


def test_curead_shows_the_cursor_and_red1_does_not(monitor):
    line = [monitor.peek(MONITOR_RAM["DIBUFF"] + i) for i in range(60)]
    monitor.call("CUREAD", keys="A", x=7, y=8)
    assert monitor.m.typist.lines[-1] == "|<^                  | A"
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y, monitor.stream) == (ord("A"), 7, 8, "")
    # the cursor is written into the chips only: the line buffer and CURPO2 do not change,
    # and the next character at that column replaces it
    assert monitor.display == "<^" + " " * 18
    assert monitor.peek(CURPO2) == 1
    assert [monitor.peek(MONITOR_RAM["DIBUFF"] + i) for i in range(60)] == line
    monitor.call("OUTPUT", a=ord("B"))
    assert monitor.display == "<B" + " " * 18
    monitor.poke(CURPO2, 1)
    monitor.clear_stream()
    monitor.call("RED1", keys="C", x=7, y=8)
    assert monitor.m.typist.lines[-1] == "|<B                  | C"     # no cursor
    assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y, monitor.stream) == (ord("C"), 7, 8, "C")


def test_redout_echoes_unless_return(monitor):
    monitor.call("REDOUT", keys="Z")
    assert monitor.stream == "Z"
    monitor.call("REDOUT", keys="\n")
    assert (monitor.cpu.a, monitor.stream) == (0x0D, "Z")


def test_rdrub_counts_rubouts_in_y(monitor):
    monitor.call("RDRUB", keys="{DEL}K", y=0, x=0x31)
    assert (monitor.cpu.a, monitor.cpu.y, monitor.cpu.x, monitor.stream) == (ord("K"), 0, 0x31, "K")
    monitor.call("RDRUB", keys="{DEL}L", y=2)
    assert (monitor.cpu.a, monitor.cpu.y, monitor.stream) == (ord("L"), 1, "K\bL")


def test_kepr_is_kep_then_redout(monitor):
    monitor.call("KEPR", y=0x50, keys="2")
    assert (monitor.stream, monitor.cpu.a) == ("T=2", ord("2"))


def test_rchek_without_a_key_returns_at_once(monitor):
    start = monitor.m.cycles
    assert monitor.call("RCHEK") == "returned"
    assert monitor.m.cycles - start < 12_000               # one look: two 5 ms debounce waits at most


def test_rchek_escape_goes_to_the_monitor(monitor):
    monitor.poke(OUTFLG, ord("X"))
    assert monitor.call("RCHEK", keys="{POLL}{ESC}") == "keywait"
    assert monitor.stream == " \n<"
    assert monitor.peek(OUTFLG) == 0x0D


def test_rchek_space_pauses_until_the_next_key(monitor):
    assert monitor.call("RCHEK", keys="{POLL}{SPACE}Q") == "returned"
    assert monitor.m.typist.lines[-2].endswith("| {POLL 1}{SPACE} (poll)")
    assert monitor.m.typist.lines[-1].endswith("| Q")
    assert monitor.stream == ""


def test_memerr_adds_y_and_reports(monitor):
    monitor.poke(ADDR, 0x00)
    monitor.poke(ADDR + 1, 0x10)
    assert monitor.call("MEMERR", y=3) == "keywait"
    assert monitor.stream == "\n MEM FAIL 1003\n<"


def test_roonek_without_a_key_gives_y_0(monitor):
    monitor.call("ROONEK", y=5)
    assert monitor.cpu.y == 0


@pytest.mark.parametrize("key, row", [("Q", 8), ("SPACE", 1), ("M", 4), ("1", 8), ("DEL", 2)])
def test_onekey_gives_the_row_of_the_key_down(monitor, key, row):
    monitor.m.keyboard.press(key)
    monitor.call("ONEKEY", y=0)
    monitor.m.keyboard.release()
    assert monitor.cpu.y == row
