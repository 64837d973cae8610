"""The --tty / --tty-pty front end: the host terminal, or a new pseudo-terminal, as the AIM's teletype.

The machine runs at about real speed (the monitor polls the TTY line, it never waits for
a key). The teletype (`machine.teletype`, built from the config) sends a RETURN when the
monitor's reset starts measuring the rate (BAUD), then one typed character each time the
monitor enters GETTTY (as a typist types at a key wait: a character sent while the
monitor is busy printing would be lost, as on the real machine); its tolerant receiver
gives the AIM's output, bit 7 cleared, without the $FF and NUL fill. With --baud-set
the rate's bit time is stored in CNTH30/CNTL30 at the first GETTTY. `aim65 basic` types
5 at the first prompt. Ctrl-C on the host terminal (or SIGINT) ends the session.
"""
from __future__ import annotations

import os
import select
import sys
import time
from collections import deque

from aim65.firmware.entries import ENTRY_POINTS

SLICE_CYCLES = 10_000
CNTH30, CNTL30 = 0xA417, 0xA418
GETTTY = ENTRY_POINTS["GETTTY"]
GETTTY_WAIT = 12            # GETTTY's first bytes: the loop that waits for the start bit
CTRL_C, CR, LF = 0x03, 0x0D, 0x0A


def baud_count(baud: float) -> int:
    """CNTH30/CNTL30 for a rate, as the monitor's measurement gives it without its quirk."""
    return round(1e6 / baud) + 4 - 44


class TeletypeLink:
    def __init__(self, machine, in_fd: int, out_fd: int, enter_basic: bool = False,
                 baud_set: bool = False, quit_on_ctrl_c: bool = True) -> None:
        self.machine = machine
        self.tty = machine.teletype
        self.tty.receiver = "tolerant"
        self.in_fd, self.out_fd = in_fd, out_fd
        self.queue: deque[int] = deque()
        self.first_prompt = True
        self.enter_basic = enter_basic
        self.baud_set = baud_set
        self.quit_on_ctrl_c = quit_on_ctrl_c
        self.quit = False
        self.tty.on_receive.append(self._received)
        machine.add_fetch_hook(GETTTY, self._at_gettty)
        baud_entry = machine.labels.get("BAUD")
        self._measured = False
        if baud_entry is not None:
            machine.add_fetch_hook(baud_entry, self._at_baud)

    def _at_baud(self, pc) -> bool:
        if not self._measured:
            self._measured = True
            self.tty.send(bytes([CR]))
        return False

    def _at_gettty(self, pc) -> bool:
        if self.first_prompt:
            self.first_prompt = False
            if self.baud_set:
                count = baud_count(self.tty.baud)
                self.machine.poke(CNTH30, count >> 8)
                self.machine.poke(CNTL30, count & 0xFF)
            if self.enter_basic:
                self.queue.appendleft(ord("5"))
        if self.queue and self.tty.idle:
            self.tty.send(bytes([self.queue.popleft()]))
        return False

    def _received(self, byte: int) -> None:
        byte &= 0x7F
        if byte not in (0, 0x7F):
            os.write(self.out_fd, bytes([byte]))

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
            ahead = (machine.cycles - start_cycles) / 1e6 - (time.monotonic() - start_real)
            ready, _, _ = select.select([self.in_fd], [], [], max(0.0, ahead))
            if ready:
                try:
                    data = os.read(self.in_fd, 256)
                except OSError:
                    data = b""
                if data:
                    self.feed(data)
            # the monitor already waiting in GETTTY's start-bit loop: type now
            if self.queue and self.tty.idle and GETTTY <= machine.cpu.pc < GETTTY + GETTTY_WAIT:
                self.tty.send(bytes([self.queue.popleft()]))
        return 0


def run_tty_session(args, enter_basic: bool) -> int:
    """`aim65 monitor|basic --tty|--tty-pty`."""
    import termios
    import tty as termtty

    from cli.options import build_machine
    machine = build_machine(args)
    saved = None
    try:
        if getattr(args, "tty_pty", False):
            master, slave = os.openpty()
            termtty.setraw(slave)
            print(f"aim65: the teletype is on {os.ttyname(slave)} at {args.baud:g} baud", flush=True)
            link = TeletypeLink(machine, master, master, enter_basic, args.baud_set, quit_on_ctrl_c=False)
        else:
            fd = sys.stdin.fileno()
            saved = termios.tcgetattr(fd)
            termtty.setraw(fd)
            link = TeletypeLink(machine, fd, sys.stdout.fileno(), enter_basic, args.baud_set)
        try:
            return link.loop(args.max_cycles)
        except KeyboardInterrupt:
            return 0
    finally:
        if saved is not None:
            termios.tcsetattr(sys.stdin.fileno(), termios.TCSADRAIN, saved)
        machine.cassettes.close()
        machine.close()
