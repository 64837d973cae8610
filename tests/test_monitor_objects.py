"""The monitor's object commands D, L, 3, 1, 2 and the device dialogues (reference A4,
A5, A7, A8), run in the new ROM with the rest of the monitor modelled in Python
(tests/monitor_rig.py): the record format and its checksum, D/L round trips through
the record text, MORE?, the end record, checksum errors, the devices; and the
genuine transcripts of these commands."""
import re

import pytest

from monitor_rig import MonitorRig

TSPEED, BKFLG, PRIFLG, INFLG, OUTFLG = 0xA408, 0xA410, 0xA411, 0xA412, 0xA413
ADDR, CKSUM, NAME, TAPIN, TAPOUT, TAPTR2 = 0xA41C, 0xA41E, 0xA42E, 0xA434, 0xA435, 0xA437
RECCNT, UIN, UOUT, TABUF, BLKO, TABUFZ = 0x0106, 0x0108, 0x010A, 0x0116, 0x0168, 0x00AD
DRB, ACR = 0xA800, 0xA80B


def record(addr, data):
    """A record as the reference writes it: ;NNAAAA data CCCC."""
    body = [len(data), addr >> 8, addr & 0xFF] + list(data)
    return ";" + "".join(f"{b:02X}" for b in body) + f"{sum(body) & 0xFFFF:04X}"


def end_record(records):
    return f";00{records:04X}{records:04X}"


def stream(transcript):
    return transcript.split("\n=== printer ===\n")[0]


def printer(transcript):
    return transcript.split("\n=== printer ===\n")[1].split("=== display ===\n")[0].splitlines()


def fill(rig, start, data):
    for i, b in enumerate(data):
        rig.store(start + i, b)


def memory(rig, start, n):
    return [rig.mem(start + i) for i in range(n)]


def pattern(n, seed=1):
    return [(seed * 29 + i * 7 + (i >> 3)) & 0xFF for i in range(n)]


# ---------------------------------------------------------------- D

def test_dump_records_of_24_bytes_and_the_end_record():
    data = pattern(65)
    rig = MonitorRig("D0400 0440\n\nN")
    fill(rig, 0x0400, data)
    out = stream(rig.run())
    lines = [record(0x0400, data[:24]), record(0x0418, data[24:48]), record(0x0430, data[48:])]
    assert out.endswith("<D>\nFROM=0400  TO=0440\nOUT=\n\n" + "\n".join(lines)
                        + "\nMORE?N" + end_record(4) + "\n\n\n<")
    assert rig.mem(RECCNT) | rig.mem(RECCNT + 1) << 8 == 4     # in breakpoint 3's bytes


def test_dump_runs_through_ffff_when_from_is_above_to():
    rig = MonitorRig("DFFF8 0003\n\nN")
    fill(rig, 0x0000, [0x11, 0x22, 0x33, 0x44])
    out = stream(rig.run())
    data = [rig.mem(0xFFF8 + i) for i in range(8)] + [0x11, 0x22, 0x33, 0x44]
    assert "\n" + record(0xFFF8, data) + "\nMORE?N" + end_record(2) in out


def test_more_y_asks_again_and_the_counter_goes_on():
    rig = MonitorRig("D0300 0301\n\nY0302 0305\nN")
    fill(rig, 0x0300, [1, 2, 3, 4, 5, 6])
    out = stream(rig.run())
    assert out.endswith(f"OUT=\n\n{record(0x0300, [1, 2])}\nMORE?Y\nFROM=0302  TO=0305\n\n"
                        f"{record(0x0302, [3, 4, 5, 6])}\nMORE?N{end_record(3)}\n\n\n<")


def test_dump_asks_again_after_an_address_error():
    rig = MonitorRig("D03G0 0300 0300\n\nN")
    out = stream(rig.run())
    assert "FROM=03G0  ERROR      \nFROM=0300  TO=0300\n" in out


def test_dump_keeps_bkflg_except_for_kim():
    rig = MonitorRig("D0300 0300\nXN")
    rig.store(BKFLG, 0x80)
    rig.run()
    assert rig.mem(BKFLG) == 0x80


def test_dump_to_x_sends_nothing_and_to_p_only_the_printer():
    rig = MonitorRig("D0300 0301\nXND0300 0301\nPN")
    fill(rig, 0x0300, [0xAB, 0xCD])
    transcript = rig.run()
    out = stream(transcript)
    assert out.endswith("OUT=X\nMORE?N\n\n<D>\nFROM=0300  TO=0301\nOUT=PMORE?N\n\n<")
    rec = record(0x0300, [0xAB, 0xCD])
    assert printer(transcript)[-9:] == ["OUT=X", "MORE?N", "<D>", "FROM=0300  TO=0301", "OUT=P", "",
                                        rec, "MORE?N" + end_record(2), ""]


# ---------------------------------------------------------------- L

def test_dump_and_load_round_trip_through_the_record_text():
    data = pattern(53, seed=9)
    rig = MonitorRig("D0500 0534\n\nN")
    fill(rig, 0x0500, data)
    text = stream(rig.run())
    records = re.findall(r"^;[0-9A-F]+$", text, re.M)
    assert len(records) == 3 and text.endswith("MORE?N" + end_record(4) + "\n\n\n<")
    keys = "L\n" + "\n".join(records) + end_record(4) + "000000\n"   # six characters and a key
    rig = MonitorRig(keys + "M0500\n")
    out = stream(rig.run())
    assert memory(rig, 0x0500, 53) == data
    assert out.endswith(f"\n\n<M>=0500 {data[0]:02X} {data[1]:02X} {data[2]:02X} {data[3]:02X}\n<")


def test_load_skips_to_the_semicolon_and_ignores_the_end_record():
    rig = MonitorRig("L\nJUNK" + record(0x0340, [7, 8, 9]) + end_record(2) + "123456X")
    out = stream(rig.run())
    assert memory(rig, 0x0340, 3) == [7, 8, 9]
    assert out.endswith("<L>IN=JUNK" + record(0x0340, [7, 8, 9]) + end_record(2) + "123456X\n\n<")


def test_load_checksum_error_shows_the_address_after_the_data():
    bad = record(0x0360, [0x10, 0x20, 0x30])[:-2] + "00"
    rig = MonitorRig("L\n" + bad)
    out = stream(rig.run())
    assert out.endswith("<L>IN=" + bad + "\n ERROR      0363\n<")
    assert memory(rig, 0x0360, 3) == [0x10, 0x20, 0x30]      # stored before the check


def test_load_mem_fail_at_the_first_byte_that_does_not_read_back():
    rig = MonitorRig("L\n" + record(0x0FFE, [1, 2, 3, 4])[:13])      # up to the third byte
    out = stream(rig.run())
    assert out.endswith("<L>IN=;040FFE010203\n MEM FAIL 1000\n<")
    assert memory(rig, 0x0FFE, 2) == [1, 2]


# ---------------------------------------------------------------- 3

def test_verify_a_text_file_reads_up_to_two_returns():
    rig = MonitorRig("3\nLINE 1\nLINE 2\n\nM0300\n")
    out = stream(rig.run())
    assert "<3>IN=LINE 1LINE 2\n\n<M>=0300" in out


def test_verify_an_object_file_skips_records_by_their_counts():
    text = record(0x0300, [0x3B, 0x3B]) + record(0x0302, [5]) + ";00"     # ends at the count 0
    rig = MonitorRig("3\n\n" + text + "M0300\n")
    fill(rig, 0x0300, [9, 9, 9])
    out = stream(rig.run())
    assert "<3>IN=" + text + "\n\n<M>=0300 09 09 09" in out     # nothing stored


# ---------------------------------------------------------------- devices

def test_out_t_opens_a_file_with_block_0_and_the_name():
    rig = MonitorRig("D0300 0300\nTNAME\n2 ")
    out = stream(rig.run())
    assert out.endswith("OUT=T F=NAME T=2\nMORE?")
    assert rig.mem(TAPOUT) == 1 and rig.mem(OUTFLG) == ord("T")
    assert memory(rig, TABUF, 6) == [0] + list(b"NAME ") and rig.mem(BLKO) == 0


def test_file_dialogue_name_of_five_keys_del_and_a_bad_unit():
    rig = MonitorRig("D0300 0300\nTAB{DEL}CDEFG3\n ")
    out = stream(rig.run())
    assert out.endswith("OUT=T F=AB\x08CDEF T=G?T=3?T=\nMORE?")        # the fifth key ends the name
    assert memory(rig, NAME, 5) == list(b"ACDEF") and rig.mem(TAPOUT) == 0


def test_both_devices_t_use_the_page_zero_buffer():
    rig = MonitorRig("D0300 0300\nTAB\n1 ")
    rig.store(INFLG, ord("T"))          # as if a tape file were open for input too
    rig.run()
    assert memory(rig, TABUFZ, 6) == [0] + list(b"AB   ")


@pytest.mark.parametrize("which, vector", [("L", UIN), ("D0300 0300\n", UOUT)])
def test_user_device_is_entered_with_c_clear_and_a_u(which, vector):
    rig = MonitorRig(which + "U")
    seen = []
    rig.store(vector, 0x00)
    rig.store(vector + 1, 0x03)
    rig.store(0x0300, 0x60)

    def user():
        seen.append((rig.cpu.a, rig.cpu.p & 1))
        rig.events.clear()
        rig._rts()
    rig.traps[0x0300] = user
    rig.run()
    assert seen == [(ord("U"), 0)]


def test_kim_id_is_the_names_last_two_hex_digits():
    rig = MonitorRig("")
    for name, want in ((b"AB   ", 0xAB), (b"PROG1", 0x01), (b"12345", 0x45), (b"A B  ", 0xAB)):
        fill(rig, NAME, list(name))
        assert rig.call(rig.labels["KIMID"]) == want


def test_tape_relays_toggle_with_1_and_2():
    rig = MonitorRig("1121")
    out = stream(rig.run())
    assert out.endswith("<1>OFF\n<1>ON \n<2>OFF\n<1>OFF\n<")
    assert rig.mem(DRB) & 0x30 == 0


def test_du13_resets_the_devices_and_turns_both_tapes_on():
    rig = MonitorRig("")
    rig.store(INFLG, ord("T"))
    rig.store(OUTFLG, ord("K"))
    rig.via.write(0xB, 0xC0)
    rig.via.write(0x0, 0x00)
    rig.call(rig.labels["DU13"])
    assert rig.mem(INFLG) == rig.mem(OUTFLG) == 0x0D
    assert rig.via.read(0xB) == 0 and rig.via.read(0) & 0x37 == 0x34


def test_outck_and_chekar_keep_the_sum():
    rig = MonitorRig("")
    rig.store(OUTFLG, ord("X"))
    rig.store(CKSUM, 0xF0)
    rig.store(CKSUM + 1, 0x12)
    assert rig.call(rig.labels["OUTCK"], a=0x25) == 0x25
    assert (rig.mem(CKSUM), rig.mem(CKSUM + 1)) == (0x15, 0x13)
