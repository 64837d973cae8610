"""`aim65 monitor --tty` over a pseudo-terminal at 300 and 9600 baud: the monitor's
greeting, M, R and K (paused and stopped from the teletype), then BASIC (5, its
dialogue, a line, RUN, LIST), every byte the AIM sends checked; --tty-pty on the pty it
makes; the strict terminal where the genuine routines' limits show (monitor reference
B6); real-time pacing. The sessions run unpaced (--tty-fast)."""
import os
import re
import select
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from aim65.config import MachineConfig
from aim65.firmware.tty_timing import measured_count, quirk_strikes
from aim65.machine import Machine
from basic.build import with_our_basic
from cli.tty import TeletypeLink
from tty import setraw

REPO = Path(__file__).resolve().parents[1]
GREETING = b"\r\n  ROCKWELL AIM 65\r\n\r\n\r\n<"
CNTH30_LINE = re.compile(rb"M>=A417 ([0-9A-F]{2}) ([0-9A-F]{2}) [0-9A-F]{2} [0-9A-F]{2}\r\n<")


def expected_count(baud):
    """CNTH30/CNTL30 as BAUD measures a RETURN at baud (reference B6), quirk included."""
    return measured_count(baud) + (256 if quirk_strikes(baud) else 0)


class Teletype:
    """The far end of the pty the AIM's teletype is on: writes keys, reads what comes back."""

    def __init__(self, fd):
        self.fd = fd
        self.out = b""

    def read_until(self, condition, timeout=90.0):
        end = time.monotonic() + timeout
        while not condition(self.out) and time.monotonic() < end:
            if select.select([self.fd], [], [], 0.05)[0]:
                try:
                    data = os.read(self.fd, 4096)
                except OSError:
                    break
                if not data:
                    break
                self.out += data
        return condition(self.out)

    def expect(self, text: bytes) -> None:
        """Read until len(text) more bytes came; they must be text."""
        start = len(self.out)
        self.read_until(lambda out: len(out) >= start + len(text))
        assert self.out[start:] == text, self.out[start:]

    def type(self, keys: bytes) -> None:
        os.write(self.fd, keys)


def talk_to_the_monitor_and_basic(tty, baud):
    tty.expect(GREETING)
    # the count BAUD measured from the teletype's RETURN (reference B6)
    tty.type(b"MA417\r")
    start = len(tty.out)
    assert tty.read_until(lambda out: CNTH30_LINE.search(out, start))
    high, low = CNTH30_LINE.search(tty.out, start).groups()
    assert abs(int(high + low, 16) - expected_count(baud)) <= 7
    if baud > 300:                          # (at 300 baud every character takes 37 ms)
        tty.type(b"R")
        tty.expect(b"R>\r\n **** PS AA XX YY SS\r\n 0000 00 00 00 00 FF\r\n<")
        tty.type(b"K")
        tty.expect(b"K>*=")
        tty.type(b"E182\r")                 # START: CLD, JSR CRCK (reference A3)
        tty.expect(b"E182\r\n/")
        tty.type(b"02")
        tty.expect(b"02\r\n E182 D8 CLD \r\n E183 20 JSR EA24\r\n\r\n<")
        # a key typed during a listing pauses it (RCHEK, reference B6); SPACE goes on, ESC stops
        tty.type(b"KE182\r03X ")
        tty.expect(b"K>*=E182\r\n/03\r\n E182 D8 CLD \r\n E183 20 JSR EA24\r\n E186 A9 LDA #BC\r\n\r\n<")
        tty.type(b"KE182\r00X\x1b")
        tty.expect(b"K>*=E182\r\n/00\r\n E182 D8 CLD \r\n\r\n<")
    tty.type(b"5")
    tty.expect(b"5>\r\nMEMORY SIZE? ")
    tty.type(b"\r")
    tty.expect(b"\r\nWIDTH? ")
    tty.type(b"\r")
    tty.expect(b"\r\n\r\n 3566 BYTES FREE\r\n\r\n  AIM 65 BASIC V1.1\r\n\r\n")
    tty.type(b'10 PRINT "HI";2*3\r')
    tty.expect(b'10 PRINT "HI";2*3\r\n')
    tty.type(b"RUN\r")
    tty.expect(b"RUN\r\nHI 6 \r\n\r\n")
    tty.type(b"LIST\r")
    tty.expect(b'LIST\r\n\r\n 10 PRINT "HI";2*3\r\n')


@pytest.mark.parametrize("baud", [300, 9600])
def test_the_monitor_and_basic_over_a_pty_with_tty(baud):
    import pty
    pid, fd = pty.fork()
    if pid == 0:                                # the child: aim65 with the pty as its terminal
        os.chdir(REPO)
        os.execv(sys.executable, [sys.executable, "-m", "cli", "monitor", "--no-robot", "--tty",
                                  "--tty-fast", "--baud", str(baud)])
    tty = Teletype(fd)
    try:
        talk_to_the_monitor_and_basic(tty, baud)
    finally:
        tty.type(b"\x03")                       # Ctrl-C ends the session
        tty.read_until(lambda out: False, timeout=2.0)
        _, status = os.waitpid(pid, 0)
        os.close(fd)
    assert os.waitstatus_to_exitcode(status) == 0
    assert b"\x7f" not in tty.out and b"\xff" not in tty.out    # CRLF's $FF fill is not passed on


def test_tty_pty_makes_a_pty_for_a_terminal_program():
    child = subprocess.Popen([sys.executable, "-m", "cli", "basic", "--no-robot", "--tty-pty", "--tty-fast",
                              "--baud", "9600"], cwd=REPO, stdout=subprocess.PIPE)
    try:
        line = child.stdout.readline().decode()
        path = re.match(r"aim65: the teletype is on (\S+) at 9600 baud", line).group(1)
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty = Teletype(fd)
        tty.expect(GREETING + b"5>\r\nMEMORY SIZE? ")           # `basic` types the 5
        tty.type(b"\r\r")
        tty.expect(b"\r\nWIDTH? \r\n\r\n 3566 BYTES FREE\r\n\r\n  AIM 65 BASIC V1.1\r\n\r\n")
        tty.type(b"?1/4\r")
        tty.expect(b"?1/4\r\n .25 \r\n\r\n")
        os.close(fd)
    finally:
        child.send_signal(signal.SIGINT)
        status = child.wait(timeout=30)
    assert status == 0


@contextmanager
def linked(baud, labels=True, **options):
    """A machine whose teletype is on a pty in this process (cli/tty.py's link, unpaced unless
    paced=True): (machine, link, the far end's fd)."""
    machine = Machine(with_our_basic(MachineConfig(tty=True, teletype_baud=baud)))
    if not labels:
        machine.labels.clear()
    ours, theirs = os.openpty()
    setraw(theirs)
    options.setdefault("paced", False)
    try:
        yield machine, TeletypeLink(machine, theirs, theirs, **options), ours
    finally:
        machine.close()
        os.close(ours)
        os.close(theirs)


def pending(fd) -> bytes:
    data = b""
    while select.select([fd], [], [], 0)[0]:
        data += os.read(fd, 4096)
    return data


def strict_session(baud, keys: bytes, cycles: int, prompts: int = 99, **options) -> bytes:
    """What a terminal at exactly baud gets from the AIM through a pty, typing keys (one at
    each key wait), until `cycles` after power-up or the AIM's `prompts`th CR LF <."""
    with linked(baud, strict=True, **options) as (machine, link, fd):
        seen = bytearray()

        def received(byte):
            if byte & 0x7F not in (0, 0x7F):          # as the link passes them on
                seen.append(byte & 0x7F)
            link.quit = seen.count(b"\n<") >= prompts
        machine.teletype.on_receive.append(received)
        os.write(fd, keys)
        link.loop(max_cycles=cycles)
        return pending(fd)


def count_shown(out: bytes) -> int:
    return int(b"".join(CNTH30_LINE.search(out).groups()), 16)


def test_a_strict_terminal_reads_the_monitor_at_1200_baud():
    out = strict_session(1200, b"MA417\r", 2_000_000, prompts=2)
    assert out.startswith(GREETING + b"M>=A417 ") and abs(count_shown(out) - expected_count(1200)) <= 7


def test_a_strict_terminal_cannot_read_the_monitor_at_9600_baud():
    # the AIM's bits are count + 70 long, a third of a bit too long at 9600 (reference B6)
    out = strict_session(9600, b"", 200_000)
    assert out and b"ROCKWELL" not in out


def test_a_strict_terminal_at_300_baud_needs_baud_set():
    # the measured count is 256 too large at 300 baud; --baud-set stores the right one
    assert b"ROCKWELL" not in strict_session(300, b"", 1_200_000)
    out = strict_session(300, b"MA417\r", 5_000_000, prompts=2, baud_set=True)
    assert out.startswith(GREETING + b"M>=A417 ") and count_shown(out) == measured_count(300) == 0x0CDD


def test_with_a_monitor_image_without_our_labels_the_first_key_typed_is_measured():
    # (the teletype cannot see where another image measures the rate: the user types RETURN)
    with linked(2400, labels=False) as (machine, link, fd):
        assert not link.measures_itself
        link.loop(max_cycles=100_000)
        assert pending(fd) == b""                       # waiting for the start bit
        os.write(fd, b"\r")
        link.loop(max_cycles=600_000)
        assert pending(fd) == GREETING


def test_without_tty_fast_the_machine_keeps_to_real_time():
    with linked(9600, paced=True) as (machine, link, fd):
        start = time.monotonic()
        link.loop(max_cycles=150_000)                   # 0.15 s of the AIM's time
        assert time.monotonic() - start >= 0.14
        assert pending(fd) == GREETING


def test_tty_with_keys_types_them_on_the_teletype_and_prints_what_it_receives(tmp_path):
    keys = tmp_path / "session.keys"
    keys.write_bytes(b"\n\n10 PRINT 7*6\nRUN\n")
    done = subprocess.run([sys.executable, "-m", "cli", "basic", "--no-robot", "--tty", "--baud", "2400",
                           "--keys", str(keys)], cwd=REPO, capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout == (GREETING + b"5>\r\nMEMORY SIZE? \r\nWIDTH? \r\n\r\n 3566 BYTES FREE\r\n\r\n"
                           b"  AIM 65 BASIC V1.1\r\n\r\n10 PRINT 7*6\r\nRUN\r\n 42 \r\n\r\n")
