"""The teletype model on the system VIA, and the monitor's TTY routines against it on the
real machine (reference B6): BAUD's measurement and its quirk, GETTTY and OUTTTY at 110,
300, 1200 and 2400 baud, DELAY/DEHALF."""
import pytest

from aim65.devices.teletype import CPU_HZ, Teletype
from aim65.devices.via6522 import VIA6522
from aim65.firmware.entries import MONITOR_RAM
from monitor_core_rig import tty_bit_count
from rigs import at, chip_rig

CNTH30, CNTL30 = MONITOR_RAM["CNTH30"], MONITOR_RAM["CNTL30"]
PB2, PB3, PB6 = 0x04, 0x08, 0x40
ORB, DDRB = 0x0, 0x2


def set_bit_time(monitor, count):
    monitor.poke(CNTH30, count >> 8)
    monitor.poke(CNTL30, count & 0xFF)


@pytest.fixture
def tty_at(monitor):
    """tty_at(baud): a teletype (switch on TTY) attached to the machine's TTY lines."""
    def tty_at(baud):
        return monitor.attach_teletype(baud, switch="TTY", wait_stops=False)
    return tty_at


# ---------------------------------------------------------------- the model alone

def via_with_teletype(baud, **options):
    """(scheduler, system VIA, teletype) on a scheduler whose CPU is a cycle counter."""
    sched, _, via = chip_rig(VIA6522, name="system VIA")
    return sched, via, Teletype(via, sched, baud=baud, **options)


def test_model_drives_the_switch_and_an_idle_line():
    _, via, tty = via_with_teletype(1200)
    assert via.read(ORB) & (PB3 | PB6) == PB6          # TTY selected, line idle
    tty.switch = "KB"
    assert via.read(ORB) & (PB3 | PB6) == PB3 | PB6
    with pytest.raises(ValueError):
        tty.switch = "TELEX"


def test_model_sends_start_data_and_stop_bits_at_the_baud_rate():
    sched, via, tty = via_with_teletype(300, stop_bits=1)
    tty.send(b"\xA5")
    bit = CPU_HZ / 300
    levels = []
    for k in range(11):
        at(sched, round((k + 0.5) * bit))
        levels.append((via.read(ORB) >> 6) & 1)
    assert levels == [0, 1, 0, 1, 0, 0, 1, 0, 1, 1, 1]     # start, $A5 LSB first, stop, idle
    assert tty.idle


def test_model_decodes_what_pb2_carries():
    sched, via, tty = via_with_teletype(1200)
    via.write(DDRB, 0x37)
    via.write(ORB, PB2)
    bit = CPU_HZ / 1200
    frame = [0] + [(0x4B >> i) & 1 for i in range(8)] + [1]
    for k, level in enumerate(frame):
        at(sched, 100 + round(k * bit))
        via.write(ORB, PB2 * level)
    at(sched, 100 + round(12 * bit))
    assert tty.read() == b"\x4B"
    assert tty.framing_errors == 0


def test_model_ignores_a_glitch_and_counts_a_framing_error():
    sched, via, tty = via_with_teletype(1200)
    via.write(DDRB, 0x37)
    via.write(ORB, PB2)
    via.write(ORB, 0)                       # a few cycles low, as at reset
    at(sched, 4)
    via.write(ORB, PB2)
    at(sched, 20_004)
    assert tty.read() == b"" and tty.framing_errors == 0
    via.write(ORB, 0)                       # a start bit that never ends
    at(sched, 40_004)
    assert tty.read() == b"" and tty.framing_errors == 1


# ---------------------------------------------------------------- BAUD

def baud_count(monitor):
    assert monitor.call("BAUD") == "returned"
    return monitor.peek(CNTH30) << 8 | monitor.peek(CNTL30)     # high byte first


@pytest.mark.parametrize("baud", [110, 600, 1200, 2400])
def test_baud_measures_the_start_bit(monitor, tty_at, baud):
    tty_at(baud).send(b"\r")                # bit 0 = 1: the low time is the start bit alone
    assert abs(baud_count(monitor) - (CPU_HZ / baud - 44)) <= 8


@pytest.mark.parametrize("baud", [150, 300])
def test_baud_quirk_a_low_byte_below_44_gives_256_too_much(monitor, tty_at, baud):
    # 150 baud: $1A0B, 300 baud: $0D05 cycles; 44 comes off the low byte only
    tty_at(baud).send(b"\x7F")
    assert abs(baud_count(monitor) - (CPU_HZ / baud - 44 + 256)) <= 8


def test_baud_quirk_cancels_when_the_reads_straddle_a_wrap(monitor):
    sched, via = monitor.m.scheduler, monitor.m.system_via

    def measure(low_time):
        """BAUD's CNTH30/CNTL30 for a start bit of low_time cycles."""
        start = sched.now + 50
        sched.schedule(start, lambda c: via.set_input("B", PB6, 0))
        sched.schedule(start + low_time, lambda c: via.set_input("B", PB6, PB6))
        return baud_count(monitor)

    # low times around $0E00: the count's low byte runs through 0..43
    excess = {low: measure(low) - (low - 44) for low in range(0x0DF0, 0x0E40, 2)}
    assert all(0 <= e <= 10 or 256 <= e <= 266 for e in excess.values()), excess
    quirked = [low for low, e in excess.items() if e >= 256]
    assert quirked == list(range(quirked[0], quirked[-1] + 2, 2))      # one run
    # the count's low byte is below 44 there, and also just before it, where the two
    # reads straddled the wrap and the errors cancel
    assert all((low + excess[low] - 256) & 0xFF < 44 for low in quirked)
    straddled = [low for low, e in excess.items() if e <= 10 and (low + e) & 0xFF < 44]
    assert straddled and max(straddled) < quirked[0]


# ---------------------------------------------------------------- DELAY, DEHALF

def test_delay_and_dehalf_wait_one_and_half_a_bit_time(monitor):
    set_bit_time(monitor, 1000)
    t0 = monitor.m.cycles
    monitor.call("DELAY")
    one = monitor.m.cycles - t0
    t0 = monitor.m.cycles
    monitor.call("DEHALF")
    half = monitor.m.cycles - t0
    assert 1000 <= one <= 1045
    assert 500 <= half <= 560


# ---------------------------------------------------------------- GETTTY

@pytest.mark.parametrize("baud", [110, 300, 1200, 2400])
def test_gettty_reads_seven_bit_characters(monitor, tty_at, baud):
    tty = tty_at(baud)
    set_bit_time(monitor, tty_bit_count(baud))
    text = b"AIM 65\r"
    tty.send(bytes(c | 0x80 for c in text))       # the eighth bit (parity) is ignored
    got = []
    for _ in text:
        assert monitor.call("GETTTY", x=0x12, y=0x34) == "returned"
        assert (monitor.cpu.x, monitor.cpu.y) == (0x12, 0x34)
        got.append(monitor.cpu.a)
    assert bytes(got) == text


def test_gettty_waits_for_the_start_bit(monitor, tty_at):
    tty = tty_at(1200)
    set_bit_time(monitor, tty_bit_count(1200))
    monitor.m.scheduler.schedule(monitor.m.scheduler.now + 50_000, lambda c: tty.send(b"Q"))
    t0 = monitor.m.cycles
    assert monitor.call("GETTTY") == "returned"
    assert monitor.cpu.a == ord("Q")
    assert monitor.m.cycles - t0 > 50_000


# ---------------------------------------------------------------- OUTTTY

@pytest.mark.parametrize("baud", [110, 300, 1200])
def test_outtty_is_decoded_by_a_mid_bit_receiver(monitor, tty_at, baud):
    tty = tty_at(baud)
    set_bit_time(monitor, tty_bit_count(baud))
    text = b"ROCKWELL AIM 65\r\n"
    for c in text:
        assert monitor.call("OUTTTY", a=c, x=0x56, y=0x78) == "returned"
        assert (monitor.cpu.a, monitor.cpu.x, monitor.cpu.y) == (c, 0x56, 0x78)
    monitor.idle(round(12 * CPU_HZ / baud))
    assert tty.read() == text
    assert tty.framing_errors == 0


def test_outtty_at_2400_baud_drifts_past_half_a_bit(monitor, tty_at):
    tty = tty_at(2400)
    set_bit_time(monitor, tty_bit_count(2400))
    text = b"ROCKWELL"
    for c in text:
        monitor.call("OUTTTY", a=c)
    monitor.idle(10_000)
    assert tty.read() != text


def test_outtty_bit_lasts_the_count_plus_seventy(monitor, tty_at):
    tty_at(1200)
    count = 1000
    set_bit_time(monitor, count)
    edges = []
    monitor.m.system_via.add_port_listener("B", lambda levels, driven, cycle: edges.append(cycle))
    monitor.call("OUTTTY", a=0x55)                 # every data bit changes the line
    bits = [b - a for a, b in zip(edges, edges[1:])][:8]      # the start bit and bits 0-6
    assert all(count + 66 <= b <= count + 74 for b in bits), bits


def test_outtty_also_writes_the_display_except_lf_and_ff(monitor, tty_at):
    tty_at(2400)
    set_bit_time(monitor, tty_bit_count(2400))
    for c in (ord("A"), 0x0A, 0xFF, 0x0D):
        monitor.call("OUTTTY", a=c)
    assert monitor.raw_stream == bytes([ord("A"), 0x0D])
