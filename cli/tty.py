"""The --tty / --tty-pty front end: the host terminal, or a new pseudo-terminal, as the AIM's teletype.

The machine runs at about real speed (the monitor polls the TTY line, it never waits for
a key), or as fast as the host can with --tty-fast. The teletype (`machine.teletype`,
built from the config) sends a RETURN when the monitor's reset starts measuring the rate
(BAUD), then one typed character each time the monitor enters GETTTY (as a typist types
at a key wait: a character sent while the monitor is busy printing would be lost, as on
the real machine) or RCHEK (a key typed during a listing pauses it: then SPACE goes on,
ESC stops); its receiver gives the AIM's output, bit 7 cleared, without the $FF
and NUL fill. Two ways to meet the AIM's timing (monitor reference B6):

- adapting (the default): after the measurement the teletype sends at the bit time the
  AIM reads at (count + GETTTY's loop, aim65/firmware/tty_timing.py), as a terminal set
  to the AIM's real rate would, and its receiver times each character from its own
  edges. Every rate works, 150 and 300 baud with the measurement's quirk too.
- strict (--baud-strict): a terminal at exactly RATE both ways, as a fixed-rate terminal
  is; the genuine routines' limits show (output unreadable from 2400 baud up, input
  misread above 2400, 300 baud misread both ways unless --baud-set).

With --baud-set the count the measurement gives without its quirk is stored in
CNTH30/CNTL30 once the measurement is done (at the first OUTTTY or GETTTY). `aim65 basic`
types 5 at the first prompt. Ctrl-C on the host terminal (or SIGINT) ends the session.
With --keys (or a stdin that is not a terminal) the keys are typed on the teletype
instead, unpaced, each at a key wait (none during listings), and the run ends when the
AIM waits for a key with none left.
docs/tty.md describes the session for users.
"""
from __future__ import annotations

import os
import select
import sys
import time
from collections import deque

from aim65.firmware.entries import ENTRY_POINTS
from aim65.firmware.tty_timing import CNTH30, CNTL30, input_bit_cycles, measured_count, stored_count

SLICE_CYCLES = 10_000
GETTTY, OUTTTY, RCHEK = ENTRY_POINTS["GETTTY"], ENTRY_POINTS["OUTTTY"], ENTRY_POINTS["RCHEK"]
GETTTY_WAIT = 9             # GETTTY's first bytes: up to the loop that waits for the start bit
IDLE_WAIT = 0.02            # --tty-fast: seconds to wait for a key while the monitor waits for one
CTRL_C, CR, LF = 0x03, 0x0D, 0x0A


class TeletypeLink:
    def __init__(self, machine, in_fd: int, out_fd: int, enter_basic: bool = False,
                 baud_set: bool = False, quit_on_ctrl_c: bool = True, strict: bool = False,
                 paced: bool = True) -> None:
        self.machine = machine
        self.tty = machine.teletype
        self.strict = strict
        self.paced = paced
        self.tty.receiver = "ideal" if strict else "tolerant"
        self.in_fd, self.out_fd = in_fd, out_fd
        self.queue: deque[int] = deque()
        self.first_prompt = True
        self.enter_basic = enter_basic
        self.baud_set = baud_set
        self.quit_on_ctrl_c = quit_on_ctrl_c
        self.quit = False
        self.tty.on_receive.append(self._received)
        machine.add_fetch_hook(GETTTY, self._at_gettty)
        machine.add_fetch_hook(RCHEK, self._at_rchek)
        if baud_set:
            machine.add_fetch_hook(OUTTTY, self._set_count)
        baud_entry = machine.labels.get("BAUD")
        self._return_sent = False
        # a monitor image without our labels: the keys typed before its first key wait go
        # out at once (type RETURN after the reset for the measurement, as on the real machine)
        self.measures_itself = baud_entry is not None
        if baud_entry is not None:
            machine.add_fetch_hook(baud_entry, self._at_baud)

    def _at_baud(self, pc) -> bool:
        if not self._return_sent:
            self._return_sent = True
            self.tty.send(bytes([CR]))
        return False

    def _set_count(self, pc) -> bool:
        """--baud-set: once the measurement is done (the first OUTTTY or GETTTY)."""
        if self.baud_set:
            self.baud_set = False
            count = measured_count(self.tty.baud)
            self.machine.poke(CNTH30, count >> 8)
            self.machine.poke(CNTL30, count & 0xFF)
        return False

    def _at_gettty(self, pc) -> bool:
        if self.first_prompt:
            self.first_prompt = False
            self._set_count(pc)
            if not self.strict:         # the measurement is done: follow the AIM's rate
                self.tty.send_bit_cycles = lambda: input_bit_cycles(stored_count(self.machine.peek))
            if self.enter_basic:
                self.queue.appendleft(ord("5"))
        if self.queue and self.tty.idle:
            self.tty.send(bytes([self.queue.popleft()]))
        return False

    def _at_rchek(self, pc) -> bool:
        """A key typed during a listing arrives as the monitor looks at the line: it pauses
        (the key is skipped), and the next key is SPACE (go on) or ESC (stop)."""
        if self.queue and self.tty.idle and not self.first_prompt:
            self.tty.send(bytes([self.queue.popleft()]))
        return False

    def _received(self, byte: int) -> None:
        byte &= 0x7F
        if byte not in (0, 0x7F):
            try:
                os.write(self.out_fd, bytes([byte]))
            except BlockingIOError:     # a pty nobody reads, full: the character is lost
                pass

    def feed(self, data: bytes) -> None:
        for b in data:
            if b == CTRL_C and self.quit_on_ctrl_c:
                self.quit = True
                return
            self.queue.append(CR if b == LF else b)

    def loop(self, max_cycles: int | None = None) -> int:
        machine = self.machine
        start_real, start_cycles = time.monotonic(), machine.cycles
        while not self.quit:
            if max_cycles is not None and machine.cycles >= max_cycles:
                return 1
            reason = machine.run(SLICE_CYCLES)
            if reason not in ("limit", None):
                os.write(self.out_fd, f"\r\n[aim65: stopped: {reason}]\r\n".encode())
                return 1
            if self.paced:
                wait = max(0.0, (machine.cycles - start_cycles) / 1e6 - (time.monotonic() - start_real))
            else:
                wait = IDLE_WAIT if not self.queue and self._waiting_for_a_key() else 0.0
            ready, _, _ = select.select([self.in_fd], [], [], wait)
            if ready:
                try:
                    data = os.read(self.in_fd, 256)
                except OSError:
                    data = b""
                if data:
                    self.feed(data)
            self._type_if_waiting()
        return 0

    def run_script(self, keys: bytes, max_cycles: int | None = None) -> int:
        """Type keys, one at each key wait, unpaced: 0 once the AIM waits for a key with
        none left, 1 at max_cycles or if the machine stops."""
        self.feed(keys)
        self.machine.remove_fetch_hook(RCHEK, self._at_rchek)     # typed ahead, not during listings
        machine = self.machine
        while max_cycles is None or machine.cycles < max_cycles:
            reason = machine.run(SLICE_CYCLES)
            if reason not in ("limit", None):
                os.write(self.out_fd, f"\r\n[aim65: stopped: {reason}]\r\n".encode())
                return 1
            if not self.queue and not self.first_prompt and self._waiting_for_a_key():
                return 0
            self._type_if_waiting()
        return 1

    def _type_if_waiting(self) -> None:
        """The monitor already waiting in GETTTY's start-bit loop (or, with a foreign
        monitor image, not yet measured): type the next key now."""
        if self.queue and self.tty.idle and (self._waiting_for_a_key()
                                             or self.first_prompt and not self.measures_itself):
            self.tty.send(bytes([self.queue.popleft()]))

    def _waiting_for_a_key(self) -> bool:
        return self.tty.idle and GETTTY <= self.machine.cpu.pc < GETTTY + GETTTY_WAIT


def run_tty_session(args, enter_basic: bool, keys: bytes | None = None) -> int:
    """`aim65 monitor|basic --tty|--tty-pty`; with keys (--keys, or a stdin that is not a
    terminal) they are typed on the teletype and what it receives goes to stdout."""
    import termios
    import tty as termtty

    from cli.options import build_machine
    machine = build_machine(args)
    saved = None
    try:
        if keys is not None:
            link = TeletypeLink(machine, -1, sys.stdout.fileno(), enter_basic, args.baud_set,
                                quit_on_ctrl_c=False, strict=args.baud_strict, paced=False)
            return link.run_script(keys, args.max_cycles)
        if getattr(args, "tty_pty", False):
            master, slave = os.openpty()
            termtty.setraw(slave)
            os.set_blocking(master, False)
            print(f"aim65: the teletype is on {os.ttyname(slave)} at {args.baud:g} baud", flush=True)
            link = TeletypeLink(machine, master, master, enter_basic, args.baud_set, quit_on_ctrl_c=False,
                                strict=args.baud_strict, paced=not args.tty_fast)
        else:
            fd = sys.stdin.fileno()
            saved = termios.tcgetattr(fd)
            termtty.setraw(fd)
            link = TeletypeLink(machine, fd, sys.stdout.fileno(), enter_basic, args.baud_set,
                                strict=args.baud_strict, paced=not args.tty_fast)
        if not link.measures_itself:
            os.write(sys.stderr.fileno(), b"aim65: type RETURN for the monitor to measure the rate\r\n")
        try:
            return link.loop(args.max_cycles)
        except KeyboardInterrupt:
            return 0
    finally:
        if saved is not None:
            termios.tcsetattr(sys.stdin.fileno(), termios.TCSADRAIN, saved)
        machine.cassettes.close()
        machine.close()
