"""The monitor's object commands D, L, 3, 1, 2 and the device dialogues (reference A4,
A5, A7, A8) on the real machine (tests/monitor_core_rig.py): the record format and its
checksum, D/L round trips through the record text, MORE?, the end record, checksum
errors, the devices. (Tape files by blocks and KIM tapes: tests/test_cassette.py.)"""
import re

import pytest

from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import label

BKFLG, INFLG, OUTFLG = MONITOR_RAM["BKFLG"], MONITOR_RAM["INFLG"], MONITOR_RAM["OUTFLG"]
CKSUM, NAME, TAPOUT = MONITOR_RAM["CKSUM"], MONITOR_RAM["NAME"], MONITOR_RAM["TAPOUT"]
UIN, UOUT = MONITOR_RAM["UIN"], MONITOR_RAM["UOUT"]
RECCNT, TABUF, BLKO, TABUFZ = 0x0106, 0x0116, 0x0168, 0x00AD
ORB, ACR = 0x0, 0xB                          # system VIA registers


def record(addr, data):
    """A record as the reference writes it: ;NNAAAA data CCCC."""
    body = [len(data), addr >> 8, addr & 0xFF] + list(data)
    return ";" + "".join(f"{b:02X}" for b in body) + f"{sum(body) & 0xFFFF:04X}"


def end_record(records):
    return f";00{records:04X}{records:04X}"


def pattern(n, seed=1):
    return [(seed * 29 + i * 7 + (i >> 3)) & 0xFF for i in range(n)]


# ---------------------------------------------------------------- D

def test_dump_records_of_24_bytes_and_the_end_record(monitor):
    data = pattern(65)
    monitor.load(0x0400, data)
    monitor.keys("D0400 0440\n\nN")
    lines = [record(0x0400, data[:24]), record(0x0418, data[24:48]), record(0x0430, data[48:])]
    assert monitor.stream == ("D>\nFROM=0400  TO=0440\nOUT=\n\n" + "\n".join(lines)
                              + "\nMORE?N" + end_record(4) + "\n\n\n<")
    assert monitor.word(RECCNT) == 4                   # in breakpoint 3's bytes


def test_dump_runs_through_ffff_when_from_is_above_to(monitor):
    monitor.load(0x0000, [0x11, 0x22, 0x33, 0x44])
    monitor.keys("DFFF8 0003\n\nN")
    data = monitor.memory(0xFFF8, 8) + [0x11, 0x22, 0x33, 0x44]
    assert "\n" + record(0xFFF8, data) + "\nMORE?N" + end_record(2) + "\n" in monitor.stream


def test_more_y_asks_again_and_the_counter_goes_on(monitor):
    monitor.load(0x0300, [1, 2, 3, 4, 5, 6])
    monitor.keys("D0300 0301\n\nY0302 0305\nN")
    assert monitor.stream == (f"D>\nFROM=0300  TO=0301\nOUT=\n\n{record(0x0300, [1, 2])}\nMORE?Y\n"
                              f"FROM=0302  TO=0305\n\n{record(0x0302, [3, 4, 5, 6])}\n"
                              f"MORE?N{end_record(3)}\n\n\n<")


def test_dump_asks_again_after_an_address_error(monitor):
    monitor.keys("D03G0 0300 0300\n\nN")
    assert monitor.stream.startswith("D>\nFROM=03G0  ERROR      \nFROM=0300  TO=0300\n")


def test_dump_keeps_bkflg_except_for_kim(monitor):
    monitor.poke(BKFLG, 0x80)
    monitor.keys("D0300 0300\nXN")
    assert monitor.peek(BKFLG) == 0x80


def test_dump_to_x_sends_nothing_and_to_p_only_the_printer(monitor):
    monitor.load(0x0300, [0xAB, 0xCD])
    monitor.keys("D0300 0301\nXND0300 0301\nPN")
    assert monitor.stream == ("D>\nFROM=0300  TO=0301\nOUT=X\nMORE?N\n\n<D>\nFROM=0300  TO=0301\n"
                              "OUT=PMORE?N\n\n<")
    rec = record(0x0300, [0xAB, 0xCD])
    assert monitor.print_requests[-9:] == ["OUT=X", "MORE?N", "<D>", "FROM=0300  TO=0301", "OUT=P",
                                           "", rec, "MORE?N" + end_record(2), ""]
    # with the printer off, what went to the device P is printed all the same
    assert monitor.paper == ["OUT=P", "", rec, "MORE?N" + end_record(2)]


# ---------------------------------------------------------------- L

def test_dump_and_load_round_trip_through_the_record_text(monitor):
    data = pattern(53, seed=9)
    monitor.load(0x0500, data)
    monitor.keys("D0500 0534\n\nN")
    text = monitor.stream
    records = re.findall(r"^;[0-9A-F]+$", text, re.M)
    assert len(records) == 3 and text.endswith("MORE?N" + end_record(4) + "\n\n\n<")
    monitor.load(0x0500, [0] * 53)
    monitor.clear_stream()
    keys = "L\n" + "\n".join(records) + end_record(4) + "000000\n"   # six characters and a key
    monitor.keys(keys + "M0500\n")
    assert monitor.memory(0x0500, 53) == data
    assert monitor.stream.endswith(f"\n\n<M>=0500 {data[0]:02X} {data[1]:02X} {data[2]:02X} "
                                   f"{data[3]:02X}\n<")


def test_load_skips_to_the_semicolon_and_ignores_the_end_record(monitor):
    text = "JUNK" + record(0x0340, [7, 8, 9]) + end_record(2) + "123456X"
    monitor.keys("L\n" + text)
    assert monitor.memory(0x0340, 3) == [7, 8, 9]
    assert monitor.stream == "L>IN=" + text + "\n\n<"


def test_load_checksum_error_shows_the_address_after_the_data(monitor):
    bad = record(0x0360, [0x10, 0x20, 0x30])[:-2] + "00"
    monitor.keys("L\n" + bad)
    assert monitor.stream == "L>IN=" + bad + "\n ERROR      0363\n<"
    assert monitor.memory(0x0360, 3) == [0x10, 0x20, 0x30]   # stored before the check


def test_load_mem_fail_at_the_first_byte_that_does_not_read_back(monitor):
    monitor.keys("L\n" + record(0x0FFE, [1, 2, 3, 4])[:13])    # up to the third byte
    assert monitor.stream == "L>IN=;040FFE010203\n MEM FAIL 1000\n<"
    assert monitor.memory(0x0FFE, 2) == [1, 2]


# ---------------------------------------------------------------- 3

def test_verify_a_text_file_reads_up_to_two_returns(monitor):
    monitor.keys("3\nLINE 1\nLINE 2\n\nM0300\n")
    assert monitor.stream.startswith("3>IN=LINE 1LINE 2\n\n<M>=0300")


def test_verify_an_object_file_skips_records_by_their_counts(monitor):
    text = record(0x0300, [0x3B, 0x3B]) + record(0x0302, [5]) + ";00"     # ends at the count 0
    monitor.load(0x0300, [9, 9, 9])
    monitor.keys("3\n\n" + text + "M0300\n")
    assert monitor.stream.startswith("3>IN=" + text + "\n\n<M>=0300 09 09 09")   # nothing stored


# ---------------------------------------------------------------- devices

def test_out_t_opens_a_file_with_block_0_and_the_name(monitor):
    monitor.keys("D0300 0300\nTNAME\n2 ")
    assert monitor.stream.endswith("OUT=T F=NAME T=2\nMORE?")
    assert monitor.peek(TAPOUT) == 1 and monitor.peek(OUTFLG) == ord("T")
    assert monitor.memory(TABUF, 6) == [0] + list(b"NAME ") and monitor.peek(BLKO) == 0


def test_file_dialogue_name_of_five_keys_del_and_a_bad_unit(monitor):
    monitor.keys("D0300 0300\nTAB{DEL}CDEFG3\n ")
    assert monitor.stream.endswith("OUT=T F=AB\x08CDEF T=G?T=3?T=\nMORE?")   # the fifth key ends the name
    assert monitor.memory(NAME, 5) == list(b"ACDEF") and monitor.peek(TAPOUT) == 0


def test_both_devices_t_use_the_page_zero_buffer(monitor):
    monitor.poke(INFLG, ord("T"))               # as if a tape file were open for input too
    monitor.keys("D0300 0300\nTAB\n1 ")
    assert monitor.memory(TABUFZ, 6) == [0] + list(b"AB   ")


@pytest.mark.parametrize("command, vector", [("L", UIN), ("D0300 0300\n", UOUT)])
def test_user_device_is_entered_with_c_clear_and_a_u(monitor, command, vector):
    # $0380: STA $0390 / PHP / PLA / STA $0391 / JMP COMIN
    comin = label("COMIN")
    monitor.load(0x0380, [0x8D, 0x90, 0x03, 0x08, 0x68, 0x8D, 0x91, 0x03,
                          0x4C, comin & 0xFF, comin >> 8])
    monitor.set_word(vector, 0x0380)
    assert monitor.keys(command + "U") == "keywait"
    assert monitor.peek(0x0390) == ord("U") and not monitor.peek(0x0391) & 0x01


def test_kim_id_is_the_names_last_two_hex_digits(monitor):
    for name, want in ((b"AB   ", 0xAB), (b"PROG1", 0x01), (b"12345", 0x45), (b"A B  ", 0xAB)):
        monitor.load(NAME, name)
        assert monitor.call("KIMID") == "returned"
        assert monitor.cpu.a == want, name


def test_tape_relays_toggle_with_1_and_2(monitor):
    monitor.keys("1121")
    assert monitor.stream == "1>OFF\n<1>ON \n<2>OFF\n<1>OFF\n<"
    assert monitor.m.system_via.output_levels("B")[0] & 0x30 == 0


def test_du13_resets_the_devices_and_turns_both_tapes_on(monitor):
    via = monitor.m.system_via
    monitor.poke(INFLG, ord("T"))
    monitor.poke(OUTFLG, ord("K"))
    via.write(ACR, 0xC0)
    via.write(ORB, 0x00)
    assert monitor.call("DU13") == "returned"
    assert monitor.peek(INFLG) == monitor.peek(OUTFLG) == 0x0D
    assert via.read(ACR) == 0 and via.read(ORB) & 0x37 == 0x34


def test_outck_and_chekar_add_to_the_sum(monitor):
    # A after OUTCK is whatever NUMA leaves (A11 promises X and Y only); CHEKAR keeps A
    monitor.poke(OUTFLG, ord("X"))
    monitor.load(CKSUM, [0xF0, 0x12])
    assert monitor.call("OUTCK", a=0x25) == "returned"
    assert monitor.memory(CKSUM, 2) == [0x15, 0x13]
    assert monitor.call("CHEKAR", keys="3C") == "returned"      # RBYTE: two hex keys
    assert monitor.cpu.a == 0x3C
    assert monitor.memory(CKSUM, 2) == [0x51, 0x13]
