"""The teletype model on the system VIA, and the monitor's TTY routines against it
(reference B6): BAUD's measurement and its quirk, GETTTY and OUTTTY at 110, 300, 1200
and 2400 baud, DELAY/DEHALF."""
import pytest

from aim65.devices.teletype import CPU_HZ, Teletype
from aim65.devices.via6522 import VIA6522
from aim65.firmware.tty_timing import (input_bit_cycles, measured_count, output_bit_cycles,
                                       quirk_strikes, stored_count)
from monitor_rig import MonitorRig

CNTH30, CNTL30, DILINK = 0xA417, 0xA418, 0xA406
DISPLAY_HOOK = 0x0300           # DILINK points here in these tests: an RTS, trapped
PB2, PB3, PB6 = 0x04, 0x08, 0x40


def tty_rig(baud, **options):
    rig = MonitorRig("")
    rig.store(DISPLAY_HOOK, 0x60)
    rig.store(DILINK, DISPLAY_HOOK & 0xFF)
    rig.store(DILINK + 1, DISPLAY_HOOK >> 8)
    rig.displayed = []

    def display():
        rig.displayed.append(rig.cpu.a)
        rig._rts()
    rig.traps[DISPLAY_HOOK] = display
    return rig, Teletype(rig.via, rig.scheduler, baud=baud, **options)


def set_bit_time(rig, count):
    rig.store(CNTH30, count >> 8)
    rig.store(CNTL30, count & 0xFF)


def good_count(baud):
    """CNTH30/CNTL30 as BAUD leaves them when the quirk does not strike: the low
    period (the bit time, as BAUD's two loops see it) less 44."""
    return round(CPU_HZ / baud) + 4 - 44


def idle(rig, cycles):
    rig.cpu.processorCycles += cycles
    rig.scheduler.run_due()


# ---------------------------------------------------------------- the model alone

def test_model_drives_the_switch_and_an_idle_line():
    rig, tty = tty_rig(1200)
    assert rig.via.read(0) & (PB3 | PB6) == PB6          # TTY selected, line idle
    tty.switch = "KB"
    assert rig.via.read(0) & (PB3 | PB6) == PB3 | PB6
    with pytest.raises(ValueError):
        tty.switch = "TELEX"


def test_model_sends_start_data_and_stop_bits_at_the_baud_rate():
    rig, tty = tty_rig(300, stop_bits=1)
    t0 = rig.scheduler.now
    tty.send(b"\xA5")
    bit = CPU_HZ / 300
    levels = []
    for k in range(11):
        rig.cpu.processorCycles = t0 + round((k + 0.5) * bit)
        rig.scheduler.run_due()
        levels.append((rig.via.read(0) >> 6) & 1)
    assert levels == [0, 1, 0, 1, 0, 0, 1, 0, 1, 1, 1]     # start, $A5 LSB first, stop, idle
    assert tty.idle


def test_model_decodes_what_pb2_carries():
    rig, tty = tty_rig(1200)
    via = rig.via
    via.write(2, 0x37)
    via.write(0, PB2)
    bit = CPU_HZ / 1200
    t0 = rig.scheduler.now + 100
    frame = [0] + [(0x4B >> i) & 1 for i in range(8)] + [1]
    for k, level in enumerate(frame):
        rig.cpu.processorCycles = t0 + round(k * bit)
        rig.scheduler.run_due()
        via.write(0, PB2 * level)
    idle(rig, round(2 * bit))
    assert tty.read() == b"\x4B"
    assert tty.framing_errors == 0


def test_model_ignores_a_glitch_and_counts_a_framing_error():
    rig, tty = tty_rig(1200)
    via = rig.via
    via.write(2, 0x37)
    via.write(0, PB2)
    via.write(0, 0)                         # a few cycles low, as at reset
    idle(rig, 4)
    via.write(0, PB2)
    idle(rig, 20000)
    assert tty.read() == b"" and tty.framing_errors == 0
    via.write(0, 0)                         # a start bit that never ends
    idle(rig, 20000)
    assert tty.read() == b"" and tty.framing_errors == 1


# ---------------------------------------------------------------- BAUD

@pytest.mark.parametrize("baud", [110, 600, 1200, 2400])
def test_baud_measures_the_start_bit(baud):
    rig, tty = tty_rig(baud)
    tty.send(b"\r")                         # bit 0 = 1: the low time is the start bit alone
    rig.call(rig.labels["BAUD"])
    count = rig.mem(CNTH30) << 8 | rig.mem(CNTL30)
    assert abs(count - (CPU_HZ / baud - 44)) <= 8


@pytest.mark.parametrize("baud", [150, 300])
def test_baud_quirk_a_low_byte_below_44_gives_256_too_much(baud):
    # 150 baud: $1A0B, 300 baud: $0D05 cycles; 44 comes off the low byte only
    rig, tty = tty_rig(baud)
    tty.send(b"\x7F")
    rig.call(rig.labels["BAUD"])
    count = rig.mem(CNTH30) << 8 | rig.mem(CNTL30)
    assert abs(count - (CPU_HZ / baud - 44 + 256)) <= 8


def measure(low_time):
    """BAUD's CNTH30/CNTL30 for a start bit of low_time cycles."""
    rig = MonitorRig("")
    start = rig.scheduler.now + 50
    rig.scheduler.schedule(start, lambda c: rig.via.set_input("B", PB6, 0))
    rig.scheduler.schedule(start + low_time, lambda c: rig.via.set_input("B", PB6, PB6))
    rig.call(rig.labels["BAUD"])
    return rig.mem(CNTH30) << 8 | rig.mem(CNTL30)


def test_baud_quirk_cancels_when_the_reads_straddle_a_wrap():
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

def test_delay_and_dehalf_wait_one_and_half_a_bit_time():
    rig, _ = tty_rig(1200)
    set_bit_time(rig, 1000)
    t0 = rig.cpu.processorCycles
    rig.call(rig.labels["DELAY"])
    one = rig.cpu.processorCycles - t0
    t0 = rig.cpu.processorCycles
    rig.call(rig.labels["DEHALF"])
    half = rig.cpu.processorCycles - t0
    assert 1000 <= one <= 1045
    assert 500 <= half <= 560


# ---------------------------------------------------------------- GETTTY

@pytest.mark.parametrize("baud", [110, 300, 1200, 2400])
def test_gettty_reads_seven_bit_characters(baud):
    rig, tty = tty_rig(baud)
    set_bit_time(rig, good_count(baud))
    text = b"AIM 65\r"
    tty.send(bytes(c | 0x80 for c in text))       # the eighth bit (parity) is ignored
    rig.cpu.x, rig.cpu.y = 0x12, 0x34
    got = []
    for _ in text:
        got.append(rig.call(rig.labels["GETTTY"]))
        assert (rig.cpu.x, rig.cpu.y) == (0x12, 0x34)
    assert bytes(got) == text


def test_gettty_waits_for_the_start_bit():
    rig, tty = tty_rig(1200)
    set_bit_time(rig, good_count(1200))
    rig.scheduler.schedule(rig.scheduler.now + 50_000, lambda c: tty.send(b"Q"))
    t0 = rig.cpu.processorCycles
    assert rig.call(rig.labels["GETTTY"]) == ord("Q")
    assert rig.cpu.processorCycles - t0 > 50_000


# ---------------------------------------------------------------- OUTTTY

@pytest.mark.parametrize("baud", [110, 300, 1200])
def test_outtty_is_decoded_by_a_mid_bit_receiver(baud):
    rig, tty = tty_rig(baud)
    set_bit_time(rig, good_count(baud))
    text = b"ROCKWELL AIM 65\r\n"
    rig.cpu.x, rig.cpu.y = 0x56, 0x78
    for c in text:
        assert rig.call(rig.labels["OUTTTY"], a=c) == c
        assert (rig.cpu.x, rig.cpu.y) == (0x56, 0x78)
    idle(rig, round(12 * CPU_HZ / baud))
    assert tty.read() == text
    assert tty.framing_errors == 0


def test_outtty_at_2400_baud_drifts_past_half_a_bit():
    rig, tty = tty_rig(2400)
    set_bit_time(rig, good_count(2400))
    text = b"ROCKWELL"
    for c in text:
        rig.call(rig.labels["OUTTTY"], a=c)
    idle(rig, 10_000)
    assert tty.read() != text


def test_outtty_bit_lasts_the_count_plus_seventy():
    rig, _ = tty_rig(1200)
    count = 1000
    set_bit_time(rig, count)
    edges = []
    rig.via.add_port_listener("B", lambda levels, driven, cycle: edges.append(cycle))
    rig.call(rig.labels["OUTTTY"], a=0x55)        # every data bit changes the line
    bits = [b - a for a, b in zip(edges, edges[1:])][:8]      # the start bit and bits 0-6
    assert all(count + 66 <= b <= count + 74 for b in bits), bits


def test_outtty_also_writes_the_display_except_lf_and_ff():
    rig, tty = tty_rig(2400)
    set_bit_time(rig, good_count(2400))
    for c in (ord("A"), 0x0A, 0xFF, 0x0D):
        rig.call(rig.labels["OUTTTY"], a=c)
    assert rig.displayed == [ord("A"), 0x0D]


# ---------------------------------------------------------------- the timing the ROM gives (tty_timing)

def gettty_samples(count, phase, monkeypatch):
    """The cycles after the start edge at which GETTTY reads PB6 for bits 0-6, for a
    count in CNTH30/CNTL30 and a start edge `phase` cycles into the waiting loop."""
    reads = []
    original = VIA6522.read

    def read(via, addr):
        value = original(via, addr)
        if addr & 0xF == 0:
            reads.append((via.scheduler.now, value & PB6))
        return value
    monkeypatch.setattr(VIA6522, "read", read)
    rig = MonitorRig("")
    set_bit_time(rig, count)
    start = rig.scheduler.now + 100 + phase
    rig.scheduler.schedule(start, lambda c: rig.via.set_input("B", PB6, 0))
    rig.call(rig.labels["GETTTY"])
    seen = next(when for when, level in reads if level == 0)
    return [when - start for when, _ in reads if when > seen]


@pytest.mark.parametrize("count", [40, 61, 64, 67, 100, 377, 3293, 3549, 9051])
@pytest.mark.parametrize("phase", [0, 3, 6])
def test_gettty_samples_a_terminal_at_count_plus_56_near_its_bits_middles(count, phase, monkeypatch):
    samples = gettty_samples(count, phase, monkeypatch)
    bit = input_bit_cycles(count)
    assert bit == count + 56
    assert len(samples) == 7
    assert all(abs(when - (k + 1.5) * bit) <= 30 for k, when in enumerate(samples)), samples


def test_the_quirk_is_predicted_at_150_and_300_baud_only():
    standard = [110, 150, 300, 600, 1200, 2400, 4800, 9600]
    assert [baud for baud in standard if quirk_strikes(baud)] == [150, 300]


def measure_rate(baud):
    """A rig after BAUD has measured a RETURN sent at baud, and its teletype."""
    rig, tty = tty_rig(baud)
    tty.send(b"\r")
    rig.call(rig.labels["BAUD"])
    idle(rig, round(12 * CPU_HZ / baud))          # the rest of the RETURN
    return rig, tty


RATES = [110, 150, 300, 600, 1200, 2400, 4800, 9600]


@pytest.mark.parametrize("baud", RATES)
def test_a_terminal_at_the_rate_the_aim_reads_is_read_right_at_every_rate(baud):
    # the adapting terminal of cli/tty.py: after the measurement (quirk included) it
    # sends at count + 56
    rig, tty = measure_rate(baud)
    count = stored_count(rig.mem)
    assert count == pytest.approx(measured_count(baud) + (256 if quirk_strikes(baud) else 0), abs=8)
    tty.send_bit_cycles = lambda: input_bit_cycles(stored_count(rig.mem))
    text = b"AIM 65\r" if baud >= 600 else b"K2\r"
    tty.send(text)
    assert bytes(rig.call(rig.labels["GETTTY"]) for _ in text) == text


# what a terminal at exactly the nominal rate gets (cli/tty.py --baud-strict, docs/tty.md):
# rate: (the AIM reads it right, it reads the AIM right), after BAUD's own measurement
STRICT = {110: (True, True), 150: (True, True), 300: (False, False), 600: (True, True),
          1200: (True, True), 2400: (True, False), 4800: (False, False), 9600: (False, False)}


@pytest.mark.parametrize("baud", RATES)
def test_a_terminal_at_the_nominal_rate_meets_the_genuine_limits(baud):
    # input is read right up to 2400 baud, output up to 1200 (reference B6); at 300 baud
    # the measurement's quirk (256 cycles too many per bit, 8 %) spoils both ways, at 150
    # baud (4 %) neither
    rig, tty = measure_rate(baud)
    text = b"AIM\r"
    tty.send(text)
    got_in = bytes(rig.call(rig.labels["GETTTY"]) for _ in text)
    idle(rig, round(12 * CPU_HZ / baud))
    for c in text:
        rig.call(rig.labels["OUTTTY"], a=c)
    idle(rig, round(12 * output_bit_cycles(stored_count(rig.mem))))
    assert (got_in == text, tty.read() == text) == STRICT[baud]


@pytest.mark.parametrize("baud", RATES)
def test_the_tolerant_receiver_reads_outtty_at_every_rate(baud):
    rig, tty = measure_rate(baud)
    tty.receiver = "tolerant"
    text = b"ROCKWELL AIM 65\r\n" if baud >= 1200 else b"AIM\r\n"
    for c in text:
        rig.call(rig.labels["OUTTTY"], a=c)
    idle(rig, round(12 * output_bit_cycles(stored_count(rig.mem))))
    assert tty.read() == text
    assert tty.framing_errors == 0
    assert tty.rx_bit_cycles == pytest.approx(output_bit_cycles(stored_count(rig.mem)), abs=4)
