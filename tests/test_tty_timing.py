"""The TTY timing of the monitor's routines that aim65/firmware/tty_timing.py gives, on the
real machine (reference B6): where GETTTY samples a character, the rate the AIM reads and
sends at 110 to 9600 baud after its own measurement (quirk included), and what a terminal
at exactly the nominal rate gets (cli/tty.py's strict mode, the table in docs/tty.md)."""
import pytest

from aim65.devices.teletype import CPU_HZ
from aim65.firmware.tty_timing import (CNTH30, CNTL30, input_bit_cycles, measured_count,
                                       output_bit_cycles, quirk_strikes, stored_count)
from monitor_core_rig import label, tty_bit_count

RATES = [110, 150, 300, 600, 1200, 2400, 4800, 9600]
LDA_DRB = (0xAD, 0x00, 0xA8)            # lda DRB: GETTTY's sample of PB6


@pytest.fixture
def tty_at(monitor):
    """tty_at(baud): a teletype (switch on TTY) attached to the machine's TTY lines."""
    def tty_at(baud):
        return monitor.attach_teletype(baud, switch="TTY", wait_stops=False)
    return tty_at


def set_bit_time(monitor, count):
    monitor.poke(CNTH30, count >> 8)
    monitor.poke(CNTL30, count & 0xFF)


def gettty_samples(monitor, tty, count, phase):
    """The cycles after the start edge at which GETTTY reads PB6 for bits 0-6, for a
    count in CNTH30/CNTL30 and a start edge `phase` cycles into its waiting loop."""
    m = monitor.m
    start_of = label("GETTTY")
    sample = next(a for a in range(start_of, start_of + 40) if tuple(monitor.memory(a, 3)) == LDA_DRB)
    reads = []

    def hook(pc):
        reads.append(m.cycles + 3)             # the read is the instruction's fourth cycle
        return False
    m.add_fetch_hook(sample, hook)
    set_bit_time(monitor, count)
    edge = []

    def start_bit(cycle):
        edge.append(m.scheduler.now)
        tty.send(b"\x00")
    m.scheduler.schedule(m.scheduler.now + 100 + phase, start_bit)
    assert monitor.call("GETTTY") == "returned"
    m.remove_fetch_hook(sample, hook)
    monitor.idle(round(3 * tty.bit_cycles))             # its stop bits
    return [when - edge[0] for when in reads]


@pytest.mark.parametrize("count", [40, 61, 64, 67, 100, 377, 3293, 3549, 9051])
def test_gettty_samples_a_terminal_at_count_plus_56_near_its_bits_middles(monitor, tty_at, count):
    bit = input_bit_cycles(count)
    assert bit == count + 56
    tty = tty_at(CPU_HZ / bit)
    for phase in (0, 3, 6):
        samples = gettty_samples(monitor, tty, count, phase)
        assert len(samples) == 7
        assert all(abs(when - (k + 1.5) * bit) <= 30 for k, when in enumerate(samples)), samples


def test_the_quirk_is_predicted_at_150_and_300_baud_only():
    assert [baud for baud in RATES if quirk_strikes(baud)] == [150, 300]
    assert measured_count(1200) == tty_bit_count(1200)


def measured_teletype(monitor, tty_at, baud):
    """A teletype at baud after BAUD has measured the RETURN it sent."""
    tty = tty_at(baud)
    tty.send(b"\r")
    assert monitor.call("BAUD") == "returned"
    monitor.idle(round(12 * CPU_HZ / baud))      # the rest of the RETURN
    return tty


@pytest.mark.parametrize("baud", RATES)
def test_a_terminal_at_the_rate_the_aim_reads_is_read_right_at_every_rate(monitor, tty_at, baud):
    # the adapting terminal of cli/tty.py: after the measurement (quirk included) it
    # sends at count + 56
    tty = measured_teletype(monitor, tty_at, baud)
    count = stored_count(monitor.peek)
    assert count == pytest.approx(measured_count(baud) + (256 if quirk_strikes(baud) else 0), abs=8)
    tty.send_bit_cycles = lambda: input_bit_cycles(stored_count(monitor.peek))
    text = b"AIM 65\r" if baud >= 600 else b"K2\r"
    tty.send(text)
    got = []
    for _ in text:
        assert monitor.call("GETTTY") == "returned"
        got.append(monitor.cpu.a)
    assert bytes(got) == text


# what a terminal at exactly the nominal rate gets (cli/tty.py --baud-strict, docs/tty.md):
# rate: (the AIM reads it right, it reads the AIM right), after BAUD's own measurement
STRICT = {110: (True, True), 150: (True, True), 300: (False, False), 600: (True, True),
          1200: (True, True), 2400: (True, False), 4800: (False, False), 9600: (False, False)}


@pytest.mark.parametrize("baud", RATES)
def test_a_terminal_at_the_nominal_rate_meets_the_genuine_limits(monitor, tty_at, baud):
    # input is read right up to 2400 baud, output up to 1200 (reference B6); at 300 baud
    # the measurement's quirk (256 cycles too many per bit, 8 %) spoils both ways, at 150
    # baud (4 %) neither
    tty = measured_teletype(monitor, tty_at, baud)
    text = b"AIM\r"
    tty.send(text)
    got = []
    for _ in text:
        assert monitor.call("GETTTY") == "returned"
        got.append(monitor.cpu.a)
    monitor.idle(round(12 * CPU_HZ / baud))
    for c in text:
        monitor.call("OUTTTY", a=c)
    monitor.idle(round(12 * output_bit_cycles(stored_count(monitor.peek))))
    assert (bytes(got) == text, tty.read() == text) == STRICT[baud]


@pytest.mark.parametrize("baud", RATES)
def test_the_tolerant_receiver_reads_outtty_at_every_rate(monitor, tty_at, baud):
    tty = measured_teletype(monitor, tty_at, baud)
    tty.receiver = "tolerant"
    text = b"ROCKWELL AIM 65\r\n" if baud >= 1200 else b"AIM\r\n"
    for c in text:
        monitor.call("OUTTTY", a=c)
    bit = output_bit_cycles(stored_count(monitor.peek))
    monitor.idle(round(12 * bit))
    assert tty.read() == text
    assert tty.framing_errors == 0
    assert tty.rx_bit_cycles == pytest.approx(bit, abs=4)
