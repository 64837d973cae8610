"""The cassette decks (aim65/devices/cassette.py) at the system VIA's pins, and the
monitor's tape code on them (reference A7 "Tape files by blocks", "KIM-1 format", B5):
T-format round trips at TSPEED $C7, $5A and $5B, a KIM round trip at $5A, several
blocks, a damaged block, rewind, end of tape. The tape is decoded here by the
reference's rules, independently of the ROM's reader."""

from aim65.devices.cassette import END_OF_TAPE, END_OF_TAPE_CYCLES, CassetteDecks, Tape
from aim65.devices.via6522 import VIA6522
from aim65.firmware.entries import MONITOR_RAM
from rigs import at, chip_rig

TSPEED, BKFLG = MONITOR_RAM["TSPEED"], MONITOR_RAM["BKFLG"]
ORB, DDRB, T1LL, T1CH, T1LH, ACR, PCR = 0x0, 0x2, 0x6, 0x5, 0x7, 0xB, 0xC
TAPE1, TAPE2 = 0x10, 0x20
SHORT_LIMIT = 312               # the AIM format's short/long threshold at TSPEED $C7, in cycles


def deck_rig():
    """The decks on a system VIA alone, on a scheduler whose CPU is a cycle counter."""
    sched, _, via = chip_rig(VIA6522, name="system VIA")
    via.write(DDRB, 0x37)
    return sched, via, CassetteDecks(via, sched)


# ---------------------------------------------------------------- decoding a tape here

def half_cycles(tape):
    t = tape.transitions
    return [(a[0], b[0] - a[0]) for a, b in zip(t, t[1:])]


def aim_bits(tape):
    """The AIM format's bits (B5): a short half-cycle starts a bit, the fourth is the bit."""
    hs = half_cycles(tape)
    bits, i = [], 0
    while i + 3 < len(hs):
        if hs[i][1] > SHORT_LIMIT:
            i += 1
            continue
        bits.append((hs[i][0], 1 if hs[i + 3][1] <= SHORT_LIMIT else 0))
        i += 4
    return bits


def byte_at(bits, i):
    return sum(bit << k for k, (_, bit) in enumerate(bits[i:i + 8]))


def aim_blocks(tape):
    """[(sync bytes, the 83 bytes after '#')] found on the tape."""
    bits, blocks, i = aim_bits(tape), [], 0
    while i + 8 <= len(bits):
        if byte_at(bits, i) != 0x16:
            i += 1
            continue
        sync = 0
        while i + 8 <= len(bits) and byte_at(bits, i) == 0x16:
            sync += 1
            i += 8
        if byte_at(bits, i) == ord("#"):
            i += 8
            blocks.append((sync, [byte_at(bits, i + 8 * k) for k in range(83)], bits[i][0]))
            i += 8 * 83
    return blocks


def pattern(n, seed=7):
    return [(seed * 37 + i * 11 + (i * i) % 13) & 0xFF for i in range(n)]


# ---------------------------------------------------------------- the tape

def test_blank_tape_plays_1():
    tape = Tape()
    assert tape.blank and tape.transitions == [] and tape.last_change == 0
    assert tape.level_at(0) == 1 and tape.level_at(10 ** 9) == 1


def test_recording_erases_what_follows():
    tape = Tape([(100, 0), (300, 1), (500, 0)])
    assert [tape.level_at(p) for p in (99, 100, 299, 300, 600)] == [1, 0, 0, 1, 0]
    tape.record(200, 1)
    assert tape.transitions == [(100, 0), (200, 1)]
    tape.record(250, 1)                      # no change of level: nothing new, the rest erased
    assert tape.transitions == [(100, 0), (200, 1)]
    assert tape.last_change == 200


def test_a_dropout_keeps_the_level_and_what_follows():
    tape = Tape([(100, 0), (200, 1), (300, 0), (400, 1)])
    tape.erase_between(150, 350)
    assert tape.transitions == [(100, 0), (400, 1)]
    assert tape.level_at(360) == 0


# ---------------------------------------------------------------- the deck at the pins

def test_relays_move_the_tapes_except_while_waiting_for_a_key():
    sched, via, decks = deck_rig()
    via.write(ORB, TAPE1)
    at(sched, 1000)
    assert decks.position(0) == 1000 and decks.position(1) == 0
    decks.pause()
    at(sched, 5000)
    decks.resume()
    at(sched, 5500)
    assert decks.position(0) == 1500
    via.write(ORB, TAPE2)
    at(sched, 6000)
    assert (decks.position(0), decks.position(1)) == (1500, 500)
    decks.rewind()
    assert (decks.position(0), decks.position(1)) == (0, 0)


def free_run(sched, via, latch, until):
    via.write(T1LL, latch & 0xFF)
    via.write(T1CH, latch >> 8)
    at(sched, until)


def test_t1_free_running_with_ca2_low_records_every_pb7_change():
    sched, via, decks = deck_rig()
    via.write(ORB, TAPE1)
    via.write(PCR, 0xEC)                     # CA2 low: record
    via.write(ACR, 0xC0)                     # T1 free-running on PB7
    free_run(sched, via, 0x00D0, 5000)
    lengths = {length for _, length in half_cycles(decks.tapes[0])}
    assert lengths == {210}                  # latch + 2 cycles
    assert decks.tapes[1].blank
    assert len(decks.tapes[0].transitions) >= 20


def test_playing_mode_records_nothing_and_reads_the_tape():
    sched, via, decks = deck_rig()
    decks.tapes[0] = Tape([(1000, 0), (1500, 1)])
    via.write(PCR, 0xEE)                     # CA2 high: play
    via.write(ACR, 0xC0)
    free_run(sched, via, 0x00D0, 900)
    via.write(ACR, 0x00)                     # PB7 an input again
    assert decks.tapes[0].transitions == [(1000, 0), (1500, 1)]
    assert via.read(ORB) & 0x80                # relay open: nothing plays, PB7 floats high
    via.write(ORB, TAPE1)
    levels = []
    for cycle in (1800, 2200, 2800):
        at(sched, cycle)
        levels.append(via.read(ORB) >> 7)
    assert levels == [1, 0, 1]               # positions 900, 1300, 1900


def test_end_of_tape_when_the_reader_polls_past_the_last_change():
    sched, via, decks = deck_rig()
    decks.tapes[0] = Tape([(100, 0), (300, 1)])
    via.write(ORB, TAPE1)
    cycle = END_OF_TAPE_CYCLES - 5000
    for _ in range(400):                     # sparse reads (TTYTST's) never stop the run
        cycle += 1000
        at(sched, cycle)
        via.read(ORB)
    assert sched.stop_reason is None
    for _ in range(300):                     # a polling loop does, once the tape is past its end
        cycle += 11
        at(sched, cycle)
        via.read(ORB)
    assert sched.stop_reason == END_OF_TAPE


# ---------------------------------------------------------------- the monitor's T files

def t_round_trip(monitor, tspeed, start, n, name="AB"):
    """D to a T file on tape 1, memory cleared, rewind, L it back; the data written."""
    data = pattern(n)
    name += "\n" if len(name) < 5 else ""         # the fifth key of a name ends it
    monitor.poke(TSPEED, tspeed)
    monitor.load(start, data)
    assert monitor.keys(f"D{start:04X} {start + n - 1:04X}\nT{name}1 N") == "keywait"
    monitor.load(start, [0] * n)
    assert monitor.keys(f"{{REWIND}}LT{name}1 ") == "keywait"
    return data


def test_t_file_of_several_blocks_at_c7(monitor):
    data = t_round_trip(monitor, 0xC7, 0x0300, 256)
    assert monitor.memory(0x0300, 256) == data
    blocks = aim_blocks(monitor.tapes.tapes[0])
    numbers = [b[1][0] for b in blocks]
    assert numbers == list(range(len(blocks))) and len(blocks) >= 4
    for sync, body, _ in blocks:
        assert sync == 32                    # 4 x GAP
        assert body[80] | body[81] << 8 == sum(body[:80]) & 0xFFFF
    assert bytes(blocks[0][1][1:6]) == b"AB   "
    # the file: CR, then the records as bytes, CR after each, the end record, zeros
    stream = b"".join(bytes(b[1][1:80]) for b in blocks)[5:]
    assert stream[0] == 0x0D and stream[1] == ord(";") and stream[2] == 24
    assert stream[3:5] == b"\x03\x00" and list(stream[5:29]) == data[:24]
    assert monitor.tapes.tapes[1].blank
    # the block numbers at column 18-19 while writing and reading, then the LOAD line
    numbers = "".join(f"{k:02X}" for k in range(len(blocks)))
    assert monitor.stream.endswith(f"OUT=T F=AB T=1\n{numbers[:-2]}MORE?N{numbers[-2:]}\n\n"
                                   f"<L>IN=T F=AB T=1\n00 SRCH F=AB    BLK= 00 LOAD{numbers[2:]}\n\n<")


def test_t_file_at_kim_speed_5a(monitor):
    data = t_round_trip(monitor, 0x5A, 0x0340, 8, name="TONES")
    assert monitor.memory(0x0340, 8) == data
    lengths = sorted({length for _, length in half_cycles(monitor.tapes.tapes[0])[2:]})
    assert lengths == [130, 204]             # after the lead-in: the KIM tones, latch $80 / $CA + 2


def kim_bursts(tape):
    """(high half-cycles, low half-cycles) of each bit on a KIM-tone tape."""
    bursts, high, low = [], 0, 0
    for _, length in half_cycles(tape):
        if length < 165:
            if low:
                bursts.append((high, low))
                high, low = 0, 0
            high += 1
        else:
            low += 1
    return bursts + [(high, low)]


def kim_bytes(bursts):
    """The bytes of KIM-tone bits (B5: a 1 has less high tone than low, a 0 more),
    least significant bit first."""
    bits = [1 if high < low else 0 for high, low in bursts]
    return bytes(sum(bit << k for k, bit in enumerate(bits[i:i + 8])) for i in range(0, len(bits) - 7, 8))


def test_t_file_at_kim_speed_5b_has_the_3x_bursts(monitor):
    data = t_round_trip(monitor, 0x5B, 0x0380, 4, name="FAST")
    assert monitor.memory(0x0380, 4) == data
    bursts = set(kim_bursts(monitor.tapes.tapes[0])[2:-2])
    assert bursts == {(6, 8), (12, 4)}        # 1: H high + 2L low, 0: 2H + L (H = 6, L = 4)


def test_kim_file_round_trip_at_5a(monitor):
    start, n = 0x0300, 12
    data = pattern(n, seed=3)
    monitor.poke(TSPEED, 0x5A)
    monitor.load(start, data)
    monitor.keys(f"D{start:04X} {start + n:04X}\nKAB\n1 ")     # K dumps FROM up to TO-1
    monitor.load(start, [0] * n)
    monitor.keys("{REWIND}LKAB\n1 ")
    assert monitor.memory(start, n) == data
    assert monitor.peek(start + n) == 0
    assert monitor.peek(BKFLG) == 0x01            # a KIM dump leaves BKFLG on
    assert monitor.stream == "D>\nFROM=0300  TO=030C\nOUT=K F=AB T=1\n\n\n<L>IN=K F=AB T=1\n\n\n<"
    # the file (A7): sync, '*', the ID, the start address low and high, the data, '/', the
    # checksum low and high, all as hex characters, two EOT
    bursts = kim_bursts(monitor.tapes.tapes[0])[1:]       # after the lead-in's half burst
    checksum = (start & 0xFF) + (start >> 8) + sum(data)
    hexes = "".join(f"{b:02X}" for b in [start & 0xFF, start >> 8] + data)
    file = b"\x16" * 32 + f"*AB{hexes}/{checksum & 0xFF:02X}{checksum >> 8:02X}".encode() + b"\x04\x04"
    assert kim_bytes(bursts) == file
    # each 1 is H = 18 high half-cycles and 2L = 24 low ones, each 0 2H high and L low; the
    # last bit of '*' has one low half-cycle more: after it the writer works out the ID
    # from the name (KIMID) while the low tone goes on
    star_end = 33 * 8 - 1
    shapes = [(18, 24) if high < low else (36, 12) for high, low in bursts]
    shapes[star_end] = (shapes[star_end][0], shapes[star_end][1] + 1)
    assert bursts[:-1] == shapes[:-1]                    # the last low tone ends with the write


def test_kim_load_searches_past_another_id(monitor):
    start = 0x0300
    monitor.poke(TSPEED, 0x5B)
    monitor.load(start, [1, 2, 3, 4])
    monitor.keys(f"D{start:04X} {start + 4:04X}\nK12\n1 ")
    monitor.keys(f"D{start:04X} {start + 4:04X}\nK34\n1 ")
    monitor.load(start, [0] * 4)
    monitor.keys("{REWIND}LK34\n1 ")
    assert monitor.memory(start, 4) == [1, 2, 3, 4]    # the second file holds the first data
    assert monitor.stream.endswith("<L>IN=K F=34 T=1\n\n\n<")


def test_damaged_block_is_an_error_not_a_silent_load(monitor):
    data = pattern(128, seed=5)
    monitor.load(0x0300, data)
    monitor.keys("D0300 037F\nTAB\n1 N")
    blocks = aim_blocks(monitor.tapes.tapes[0])
    assert len(blocks) == 3
    middle = blocks[1][2] + 10 * 8 * 1200         # some 10 bytes into block 1
    monitor.tapes.tapes[0].erase_between(middle, middle + 30_000)
    monitor.load(0x0300, [0] * 128)
    monitor.keys("{REWIND}LTAB\n1 ")
    tail = monitor.stream[monitor.stream.index("<L>IN=T F=AB T=1"):]
    assert tail.endswith("LOAD01\n ERROR      \n<"), tail         # block 1 is bad
    loaded = monitor.memory(0x0300, 128)
    assert loaded != data and loaded[:48] == data[:48]       # the records of block 0 were loaded


def test_verify_reads_the_file_and_checks_its_blocks(monitor):
    monitor.load(0x0300, pattern(128))
    monitor.keys("D0300 037F\nTAB\n1 N{REWIND}3TAB\n1 ")
    assert monitor.stream.endswith("<3>IN=T F=AB T=1\n00 SRCH F=AB    BLK= 00 LOAD0102\n\n<")


def test_without_rewind_the_search_runs_to_the_end_of_tape(monitor):
    assert monitor.keys("D0300 0307\nTAB\n1 NLTAB\n1 ") == END_OF_TAPE


def test_a_name_not_on_the_tape_ends_at_the_end_of_tape(monitor):
    assert monitor.keys("D0300 0307\nTAB\n1 N{REWIND}LTZZ\n1 ") == END_OF_TAPE
    assert monitor.stream.endswith("<L>IN=T F=ZZ T=1\n00 SRCH F=AB    BLK= 00")
    assert monitor.display == " SRCH F=AB    BLK=00"


def test_tape_two_records_and_plays_alone(monitor):
    monitor.load(0x0300, [9, 8, 7, 6])
    monitor.keys("D0300 0303\nTAB\n2 N")
    monitor.load(0x0300, [0] * 4)
    monitor.keys("{REWIND}LTAB\n2 ")
    assert monitor.tapes.tapes[0].blank and not monitor.tapes.tapes[1].blank
    assert monitor.memory(0x0300, 4) == [9, 8, 7, 6]
