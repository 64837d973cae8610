"""The line front end: the host terminal as the AIM's keyboard, the display stream as lines.

The terminal is put in raw mode; typed keys go through the key map
(`hostkeys.py`: caps lock, F1-F3, PRINT, LF, the front end's own keys) to a
person-like typist (`aim65/typist.py` HumanTypist), and the machine runs live
(`live.py`). The display stream is shown as a terminal would show it (CR as a
new line, rubout erasing the last character). The last row is a status row: the
peripherals' state fitted to the width (`views.py`), or the key legend, and for
a few seconds what the front end has to say about a key (one the AIM lacks).
Events of the run (RESET, a stop, a loaded program) are lines of their own.

Ctrl-C ends the session cleanly (or calls `on_interrupt(machine)`, which the
debugger uses; it returns True to go on).
"""
from __future__ import annotations

import os
import select
import shutil
import sys
import time

from aim65.firmware.entries import BASIC_COLD
from aim65.frontend.hostkeys import LEGEND, TerminalInput
from aim65.frontend.live import BootError, LiveMachine
from aim65.frontend.views import status_line, views_for

STATUS_EVERY_S = 0.2
NOTICE_S = 3.0
SEQUENCE_WAIT_S = 0.03          # the rest of an escape sequence comes within this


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


def key_help(caps_lock: bool) -> str:
    keys = ", ".join(f"{host} = {aim}" for host, aim in LEGEND)
    return (f"keys: {keys}; caps lock {'on' if caps_lock else 'off'} (F7); F5 = RESET, "
            "F6 = the RUN/STEP switch, Ctrl-C = quit")


def wrapped(text: str, width: int) -> str:
    """A front-end line as [aim65: ...], cut at spaces to the terminal's width."""
    import textwrap
    return "\r\n".join(textwrap.wrap(f"[aim65: {text}]", max(20, width - 1), subsequent_indent="  "))


class TerminalSession:
    def __init__(self, live: LiveMachine, in_fd: int = 0, out_fd: int = 1, on_interrupt=None,
                 views=()) -> None:
        self.live = live
        self.machine = live.machine
        self.input = TerminalInput(live.keys)
        self.in_fd = in_fd
        self.out_fd = out_fd
        self.on_interrupt = on_interrupt
        self.views = views_for(self.machine, views)
        self.quit = False
        self._status_at = 0.0
        self._status_line = None
        self._notice: tuple[str, float] | None = None
        self._size = (0, 0)
        live.notice_listeners.append(self.on_notice)

    # -- output -----------------------------------------------------------

    def write(self, text: str) -> None:
        if text:
            os.write(self.out_fd, text.encode("latin-1", "replace"))

    def on_terminal_byte(self, value: int) -> None:
        self.write(terminal_text(value))

    def on_notice(self, text: str, lasting: bool) -> None:
        if lasting:
            self.write(f"\r\n{wrapped(text, self._size[0])}\r\n")
        else:
            self.write("\a")
            self._notice = (text, time.monotonic() + NOTICE_S)
            self.show_status(force=True)

    def start_screen(self) -> None:
        """Keep the last row for the status row (a scroll region above it)."""
        columns, rows = shutil.get_terminal_size((80, 24))
        if self._size[1]:
            self.write(f"\x1b7\x1b[{self._size[1]};1H\x1b[2K\x1b8")   # the old status row
        self._size = (columns, rows)
        self.write(f"\x1b[1;{rows - 1}r\x1b[{rows - 1};1H")
        self._status_line = None

    def end_screen(self) -> None:
        rows = self._size[1]
        self.write(f"\x1b[r\x1b[{rows};1H\x1b[2K")

    def status_text(self, width: int) -> str:
        if self._notice is not None:
            if time.monotonic() < self._notice[1]:
                return self._notice[0][:width]
            self._notice = None
        for view in self.views:
            device = self.machine.peripherals[view.name]
            return status_line(view, device.report(), width)
        caps = "CAPS" if self.live.caps_lock else "caps off"
        step = "STEP" if self.machine.step_switch else "RUN"
        return f"{step} {caps} | [ ] ^ = F1 F2 F3, \\ = PRINT, ` = LF, F5 RESET, Ctrl-C quit"[:width]

    def show_status(self, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._status_at < STATUS_EVERY_S:
            return
        self._status_at = now
        size = shutil.get_terminal_size((80, 24))
        if tuple(size) != self._size:
            self.start_screen()
        line = self.status_text(size.columns - 1)
        if line == self._status_line:
            return
        self._status_line = line
        # save the cursor, the last row: clear it, write, restore the cursor
        self.write(f"\x1b7\x1b[{size.lines};1H\x1b[2K{line}\x1b8")

    # -- input ------------------------------------------------------------

    def feed(self, data: bytes, final: bool = True) -> None:
        for typed in self.input.feed(data, final):
            if typed.action == "quit":
                if self.on_interrupt is None or not self.on_interrupt(self.machine):
                    self.quit = True
                    return
                continue
            self.live.press(typed)

    def read_available(self, timeout: float | None) -> bool:
        ready, _, _ = select.select([self.in_fd], [], [], timeout)
        if not ready:
            return False
        data = os.read(self.in_fd, 256)
        if not data:
            self.quit = True
            return False
        # an escape sequence cut by the read: its rest comes at once
        while data[-3:].rfind(b"\x1b") >= 0 and select.select([self.in_fd], [], [], SEQUENCE_WAIT_S)[0]:
            more = os.read(self.in_fd, 256)
            if not more:
                break
            data += more
        self.feed(data)
        return True

    # -- the loop ---------------------------------------------------------

    def loop(self) -> int:
        live = self.live
        while not self.quit:
            wait = live.step()
            self.show_status()
            if live.stopped == "cycle limit":
                return live.status
            if wait is None:
                # nothing to do until a key comes: wake now and then for the status row
                self.read_available(STATUS_EVERY_S if self._notice else None)
            else:
                self.read_available(wait)
        return live.status


def run(machine, enter_basic: bool = True, max_cycles: int | None = None, after_dialogue=None,
        on_interrupt=None, caps_lock: bool = True, views=(), boot: bool = True) -> int:
    """Run the machine at the terminal until the person quits; the exit status. boot=False:
    the machine runs already (its display stream from now on)."""
    import termios
    import tty

    live = LiveMachine(machine, enter_basic=enter_basic, max_cycles=max_cycles,
                       after_dialogue=after_dialogue, caps_lock=caps_lock)
    session = TerminalSession(live, on_interrupt=on_interrupt, views=views)
    fd = sys.stdin.fileno()
    saved = termios.tcgetattr(fd)
    tty.setraw(fd)
    try:
        session.start_screen()
        width = session._size[0]
        session.write(wrapped(key_help(caps_lock), width) + "\r\n")
        for view in session.views:
            if view.legend:
                session.write(wrapped(f"the last row: {view.legend}", width) + "\r\n")
        if enter_basic and boot:
            # BASIC's display stream starts at its cold start (as the scripted front end's)
            def basic_started(pc):
                machine.remove_fetch_hook(BASIC_COLD, basic_started)
                machine.stream.listeners.append(session.on_terminal_byte)
                return False
            machine.add_fetch_hook(BASIC_COLD, basic_started)
        else:
            machine.stream.listeners.append(session.on_terminal_byte)
        if boot:
            try:
                live.boot()
            except BootError as exc:
                session.write(f"aim65: {exc}\r\n")
                return 1
        return session.loop()
    finally:
        if session.on_terminal_byte in machine.stream.listeners:
            machine.stream.listeners.remove(session.on_terminal_byte)
        session.end_screen()
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)
        session.write("\r\n")
