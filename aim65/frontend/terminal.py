"""The interactive front end: the host terminal as the AIM's keyboard and display line.

The terminal is put in raw mode; typed keys go to a person-like typist
(`aim65/typist.py` HumanTypist: each key held and released for human times, in
the order typed; '[' is F1, BASIC's break key). The display stream is shown as
a terminal would show it (CR as a new line, rubout erasing the last character).
With the robot attached, its status line stays on the last row.

The machine runs in slices; when it waits for a key the host sleeps in select()
until one arrives, unless a timed event is pending (a leg still moving), in which
case emulated time goes on at about real speed meanwhile. Ctrl-C ends the
session cleanly (or calls `on_interrupt(machine)`, which the debugger can use;
it returns True to go on).
"""
from __future__ import annotations

import os
import select
import shutil
import sys
import time

from aim65.core.scheduler import NEVER
from aim65.frontend.scripted import BootError, boot
from aim65.typist import HumanTypist

SLICE_CYCLES = 20_000
IDLE_TICK_S = 0.01
IDLE_TICK_CYCLES = 10_000          # 10 ms at 1 MHz
STATUS_EVERY_S = 0.2
CTRL_C = 0x03


def terminal_text(value: int) -> str:
    """How a terminal shows one byte of the AIM's terminal stream."""
    value &= 0x7F
    if value == 0x0D:
        return "\r\n"
    if value in (0x08, 0x7F):
        return "\b \b"
    if value < 0x20:
        return ""
    return chr(value)


class TerminalSession:
    def __init__(self, machine, in_fd: int = 0, out_fd: int = 1, on_interrupt=None) -> None:
        self.machine = machine
        self.robot = machine.peripherals.get("robot")
        self.typist = HumanTypist(machine)
        machine.use_typist(self.typist)
        self.in_fd = in_fd
        self.out_fd = out_fd
        self.on_interrupt = on_interrupt
        self.returns_typed = 0
        self._status_at = 0.0
        self._status_line = None
        self._rows = shutil.get_terminal_size((80, 24)).lines
        self.quit = False

    # -- output -----------------------------------------------------------

    def write(self, text: str) -> None:
        if text:
            os.write(self.out_fd, text.encode("latin-1", "replace"))

    def on_terminal_byte(self, value: int) -> None:
        self.write(terminal_text(value))

    def show_status(self, force: bool = False) -> None:
        if self.robot is None:
            return
        now = time.monotonic()
        if not force and now - self._status_at < STATUS_EVERY_S:
            return
        self._status_at = now
        line = self.robot.status_line()[: shutil.get_terminal_size((80, 24)).columns - 1]
        if line == self._status_line:
            return
        self._status_line = line
        # save cursor, last row, clear it, write, restore cursor
        self.write(f"\x1b7\x1b[{self._rows};1H\x1b[2K{line}\x1b8")

    # -- input ------------------------------------------------------------

    def feed(self, data: bytes) -> None:
        machine = self.machine
        for b in data:
            if b == CTRL_C:
                if self.on_interrupt is None or not self.on_interrupt(self.machine):
                    self.quit = True
                    return
                continue
            if b in (0x0D, 0x0A):
                machine.type("\n")
                self.returns_typed += 1
            elif b in (0x7F, 0x08):
                machine.type("\x7f")
            else:
                machine.type(chr(b))

    def read_available(self, timeout: float) -> bool:
        ready, _, _ = select.select([self.in_fd], [], [], timeout)
        if not ready:
            return False
        data = os.read(self.in_fd, 256)
        if not data:
            self.quit = True
            return False
        self.feed(data)
        return True

    # -- the loop ---------------------------------------------------------

    def loop(self, max_cycles: int | None = None, load=None) -> int:
        machine = self.machine
        while not self.quit:
            budget = SLICE_CYCLES
            if max_cycles is not None:
                budget = min(budget, max_cycles - machine.cycles)
                if budget <= 0:
                    self.write(f"\r\n[aim65: stopped at the cycle limit {max_cycles}]\r\n")
                    return 1
            reason = machine.run(budget)
            self.read_available(0)
            self.show_status()
            if reason == "keywait":
                # the dialogue is over only once BASIC has taken both RETURNs from the queue
                if load is not None and self.returns_typed >= 2 and not self.typist.queue:
                    self._load(load)
                    load = None
                self.wait_for_key()
            elif reason not in ("limit", None):
                self.write(f"\r\n[aim65: stopped: {reason} at PC=${machine.cpu.pc:04X}]\r\n")
                return 1
        return 0

    def wait_for_key(self) -> None:
        """Sleep until a key arrives; keep emulated time going while an event is pending."""
        machine = self.machine
        typist = self.typist
        while not self.quit and not typist.queue:
            self.show_status(force=True)
            if machine.scheduler.next_event() == NEVER:
                self.read_available(None)
                continue
            start = time.monotonic()
            typist.stop_at_keywait = False
            try:
                machine.run(IDLE_TICK_CYCLES)
            finally:
                typist.stop_at_keywait = True
            self.read_available(max(0.0, IDLE_TICK_S - (time.monotonic() - start)))

    def _load(self, load) -> None:
        try:
            end = load(self.machine)
        except ValueError as exc:
            self.write(f"\r\n[aim65: --load: {exc}]\r\n")
            return
        self.write(f"[aim65: program loaded, ends at ${end:04X}]\r\n")


def run(machine, enter_basic: bool = True, max_cycles: int | None = None,
        load=None, on_interrupt=None) -> int:
    import termios
    import tty

    session = TerminalSession(machine, on_interrupt=on_interrupt)
    robot = session.robot
    fd = sys.stdin.fileno()
    saved = termios.tcgetattr(fd)
    tty.setraw(fd)
    try:
        if robot is not None:
            # keep the last row for the status line
            session.write(f"\x1b[1;{session._rows - 1}r\x1b[{session._rows - 1};1H")
        if not enter_basic:
            machine.stream.listeners.append(session.on_terminal_byte)
        try:
            boot(machine, enter_basic)
        except BootError as exc:
            session.write(f"aim65: {exc}\r\n")
            return 1
        if enter_basic:
            machine.stream.listeners.append(session.on_terminal_byte)
        return session.loop(max_cycles, load)
    finally:
        if robot is not None:
            session.write(f"\x1b[r\x1b[{session._rows};1H\r\n")
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)
        session.write("\r\n")
