"""The panel's machine side: the machine runs in a thread of its own (`Runner`), takes the
keys the screen sends it, and after every slice publishes a `Snapshot` of what the
panel shows. Only this thread touches the machine; the screen reads snapshots.
"""
from __future__ import annotations

import queue
import threading
import time
from collections import deque
from dataclasses import dataclass, field

from aim65.firmware.entries import MONITOR_RAM, PRIFLG_PRINTER_ON
from aim65.frontend.live import BootError, LiveMachine

KEEP_LINES = 400                   # terminal and paper lines kept for the screen
LINE_BUFFER = 60                   # the display driver's line (DIBUFF + IBUFM)
SNAPSHOT_EVERY_S = 1 / 30
NOTICE_S = 4.0


class TerminalText:
    """The display stream as a terminal shows it: lines, CR a new line, a rubout erasing."""

    def __init__(self) -> None:
        self.lines: deque = deque(maxlen=KEEP_LINES)
        self.current = ""

    def byte(self, value: int) -> None:
        value &= 0x7F
        if value == 0x0D:
            self.lines.append(self.current)
            self.current = ""
        elif value in (0x08, 0x7F):
            self.current = self.current[:-1]
        elif value >= 0x20:
            self.current += chr(value)

    def note(self, text: str) -> None:
        """A line of the front end's own (marked so the screen can tell it from the AIM's)."""
        if self.current:
            self.lines.append(self.current)
            self.current = ""
        for line in text.split("\n"):
            self.lines.append("\x00" + line)

    def tail(self, n: int) -> list[str]:
        lines = list(self.lines)[-n:] + [self.current]
        return lines[-n:]


@dataclass
class Snapshot:
    codes: list
    cursors: list
    line_buffer: str                  # the display driver's 60-character line, up to its column
    column: int                       # CURPO2, where the next character goes
    printer_on: bool
    paper: list                       # the printed lines, the last KEEP_LINES
    paper_count: int
    terminal: list                    # the terminal's last lines (front-end lines start with \0)
    pins: dict                        # user VIA: PA, PB, PA_driven, PB_driven
    reports: list                     # (view, report) per peripheral
    step_switch: bool
    caps_lock: bool
    cycles: int
    pc: int
    state: str                        # running / waiting for a key / stopped: ...
    notice: str = ""
    version: int = 0
    extra: dict = field(default_factory=dict)


class Runner:
    """The machine's thread. observers: callables(live) run after every step in this thread,
    returning text for the terminal pane (or None), e.g. the thesis's leg table."""

    def __init__(self, live: LiveMachine, views=(), observers=(), boot: bool = True,
                 until=None) -> None:
        self.live = live
        self.machine = live.machine
        self.views = list(views)
        # the units each view shows (the robot's six boards), for the screen's layout
        self.unit_counts = [view.units(self.machine.peripherals[view.name].report()) for view in self.views]
        self.observers = list(observers)
        self.boot_first = boot
        self.until = until            # until(live) -> True: the session is over (the debugger's stop)
        self.inputs: queue.Queue = queue.Queue()
        self.terminal = TerminalText()
        self.paper: deque = deque(maxlen=KEEP_LINES)
        self.paper_count = 0
        self.snapshot: Snapshot | None = None
        self.finished = threading.Event()
        self.error: str | None = None
        self._quit = False
        self._notice: tuple[str, float] | None = None
        self._version = 0
        self._thread = threading.Thread(target=self._main, name="aim65-machine", daemon=True)
        # what the machine showed and printed before the panel (a session already under way)
        for ch in self.machine.transcript[-4000:]:
            self.terminal.byte(0x0D if ch == "\n" else ord(ch))
        for line in self.machine.printer.text().splitlines()[-KEEP_LINES:]:
            self.paper.append(line)
        self.paper_count = len(self.machine.printer.lines)
        self.machine.stream.listeners.append(self.terminal.byte)
        self.machine.printer.add_line_listener(self._printed)
        live.notice_listeners.append(self._noticed)

    # -- from the screen --------------------------------------------------------------

    def start(self) -> None:
        self._thread.start()

    def key(self, name: str, character: str | None) -> None:
        self.inputs.put(("key", name, character))

    def text(self, text: str) -> None:
        self.inputs.put(("text", text))

    def stop(self) -> None:
        self._quit = True
        self.inputs.put(("quit",))
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout=5)

    def detach(self) -> None:
        """Take the panel's listeners off the machine (it goes on without the panel)."""
        if self.terminal.byte in self.machine.stream.listeners:
            self.machine.stream.listeners.remove(self.terminal.byte)
        listeners = getattr(self.machine.printer, "_listeners", None)
        if listeners is not None and self._printed in listeners:
            listeners.remove(self._printed)
        if self._noticed in self.live.notice_listeners:
            self.live.notice_listeners.remove(self._noticed)

    # -- the machine's thread -------------------------------------------------------

    def _printed(self, line, text: str) -> None:
        self.paper.append(text.rstrip())
        self.paper_count += 1

    def _noticed(self, text: str, lasting: bool) -> None:
        if lasting:
            self.terminal.note(f"[aim65: {text}]")
        self._notice = (text, time.monotonic() + NOTICE_S)

    def _apply(self, item) -> None:
        kind = item[0]
        if kind == "quit":
            self._quit = True
        elif kind == "key":
            typed = self.live.keys.named(item[1], item[2])
            if typed.action == "quit":
                self._quit = True
            else:
                self.live.press(typed)
        elif kind == "text":
            self.live.type_text(item[1])

    def _main(self) -> None:
        try:
            if self.boot_first:
                try:
                    self.live.boot()
                except BootError as exc:
                    self.error = str(exc)
                    self.live.status = 1
                    self.live.notice(str(exc), lasting=True)
                    self.live.stopped = "boot"
            published = 0.0
            while not self._quit:
                while True:
                    try:
                        self._apply(self.inputs.get_nowait())
                    except queue.Empty:
                        break
                if self._quit:
                    break
                wait = self.live.step()
                for observer in self.observers:
                    text = observer(self.live)
                    if text:
                        self.terminal.note(text)
                if self.until is not None and self.until(self.live):
                    break
                now = time.monotonic()
                if wait != 0.0 or now - published >= SNAPSHOT_EVERY_S:
                    self.snapshot = self.take()
                    published = now
                if wait is None or wait > 0:
                    try:
                        self._apply(self.inputs.get(timeout=0.25 if wait is None else wait))
                    except queue.Empty:
                        pass
        except Exception as exc:          # shown on the panel, and after it
            import traceback
            self.error = "".join(traceback.format_exception_only(type(exc), exc)).strip()
            self.terminal.note(f"[aim65: the machine's thread stopped: {self.error}]")
            self.live.status = 1
        finally:
            self.snapshot = self.take()
            self.finished.set()

    def take(self) -> Snapshot:
        machine = self.machine
        live = self.live
        ram = machine.bus.ram
        column = ram[MONITOR_RAM["CURPO2"]]
        base = MONITOR_RAM["DIBUFF"]
        line = "".join(chr(c & 0x7F) if 0x20 <= c & 0x7F < 0x7F else " "
                       for c in ram[base:base + min(column, LINE_BUFFER)])
        via = machine.user_via
        state = via.state()
        now = machine.scheduler.now
        # the levels with what the peripherals drive on the inputs (PB4 from the boards);
        # state() leaves the input sources out (it has no side effects)
        state["PA"], state["PB"] = via._pins("A", now), via._pins("B", now)
        reports = []
        for view in self.views:
            device = machine.peripherals.get(view.name)
            if device is not None:
                reports.append((view, device.report()))
        if live.stopped:
            what = f"stopped: {live.stopped}"
        elif live.waiting:
            what = "waiting for a key"
        else:
            what = "running"
        notice = ""
        if self._notice is not None and time.monotonic() < self._notice[1]:
            notice = self._notice[0]
        self._version += 1
        return Snapshot(
            codes=list(machine.display.codes), cursors=list(machine.display.cursors),
            line_buffer=line, column=column,
            printer_on=bool(ram[MONITOR_RAM["PRIFLG"]] & PRIFLG_PRINTER_ON),
            paper=list(self.paper), paper_count=self.paper_count, terminal=self.terminal.tail(KEEP_LINES),
            pins={k: state[k] for k in ("PA", "PB", "PA_driven", "PB_driven")},
            reports=reports, step_switch=machine.step_switch, caps_lock=live.caps_lock,
            cycles=machine.cycles, pc=machine.cpu.pc, state=what, notice=notice, version=self._version)
