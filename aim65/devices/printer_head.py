"""The AIM 65 thermal printer mechanism, on the system VIA's pins (monitor reference B4, B1).

Lines: CB2 (VIA output, low = motor on), CB1 (start signal, in), CA1 (dot strobe,
in), and ten heating elements, left to right PB1 PB0 PA7 PA6 ... PA0, element e
covering characters 2e and 2e+1 (dot columns 10e .. 10e+9 of the 100 of a line).

One line cycle, in emulated time (1 cycle = 1 us):
  - the motor starts (CB2 driven low while the printer is switched on);
  - `start_delay_us` later the start signal: CB1 low for `start_pulse_us` (the ROM
    waits for the falling edge);
  - `first_edge_us` after the start (default: one strobe period), CA1 (low until
    then) has its first edge, a rising one, and then one edge every `strobe_us`: 90
    edges, edge k beginning dot position k, which lasts until the next edge (the last
    one, one period);
  - dot position k is pass r = k // 10, printing dot row r, at step p = k % 10 of the
    pass: even passes run right to left (element e's dot column 10e + 9 - p: columns
    5..1 of the right character, then 5..1 of the left one), odd passes left to right
    (10e + p). Rows 7 and 8 are the blank gap to the next line;
  - an element driven high (DDR bit 1, output 1) at any moment while the head is at
    a dot position prints that dot;
  - after the 90th position the line is on the paper and the paper has moved on. If
    the motor still runs, the next cycle starts: its start signal comes one strobe
    period later (no start delay: the motor is up to speed).
The motor stopping (CB2 high, the VIA's reset, or the switch turned off) ends the
cycle at once: the head goes home (CA1 low, CB1 high), and if the start signal had
come the line printed so far goes on the paper. Switched off, the printer never
gives a start signal (the ROM then says PRINTER DOWN).

Cost: one scheduled event per strobe edge and per start pulse edge while the
motor runs; a VIA write listener that returns at once while no line is printing.
The strobe line is pulled low when the model is attached: attach it before the
machine's reset (or the firmware clears the VIA flags itself).
"""
from __future__ import annotations

from aim65.devices.printer_paper import DEFAULT_SCALE, DOT_COLUMNS, Paper, PaperLine

ELEMENTS = 10
PASSES = 9
STEPS = 10                          # dot positions per pass
DOTS = PASSES * STEPS
ELEMENT_WIDTH = DOT_COLUMNS // ELEMENTS
ELEMENT_REGISTERS = (0x0, 0x1, 0x2, 0x3, 0xF)    # ORB ORA DDRB DDRA ORA-NH

STROBE_US = 2100                    # a real head: a little over 2 ms (the ROM needs >= ~1.85 ms)
START_DELAY_US = 60_000             # motor up to speed, head at home (the ROM waits ~522 ms)
START_PULSE_US = 500


def dot_position(k: int, element: int) -> tuple[int, int]:
    """(dot column on the line, dot row) where `element` is at dot position k (0-89)."""
    row, step = divmod(k, STEPS)
    offset = ELEMENT_WIDTH - 1 - step if row % 2 == 0 else step
    return element * ELEMENT_WIDTH + offset, row


class PrinterHead:
    """The print mechanism on a VIA; the paper it prints on is `paper` (also `lines`, `text()`, `png()`).

    via: the system VIA (aim65.via6522.VIA6522); scheduler: the machine's scheduler.
    monitor_image: the monitor ROM's bytes (or an aim65.rombuild.Rom), searched for the
    font to read the paper as text; font: the 320-byte font table itself, instead.
    """

    def __init__(self, via, scheduler, monitor_image=None, font=None, *, strobe_us: int = STROBE_US,
                 start_delay_us: int = START_DELAY_US, start_pulse_us: int = START_PULSE_US,
                 first_edge_us: int | None = None, powered: bool = True) -> None:
        first_edge_us = strobe_us if first_edge_us is None else first_edge_us
        if not 0 < start_pulse_us < first_edge_us:
            raise ValueError("the start pulse must end before the first strobe edge")
        self.via = via
        self.scheduler = scheduler
        image = getattr(monitor_image, "image", monitor_image)
        self.paper = Paper(font=font, image=image)
        self.strobe_us = strobe_us
        self.start_delay_us = start_delay_us
        self.start_pulse_us = start_pulse_us
        self.first_edge_us = first_edge_us
        self._powered = powered
        self._listeners = []
        self._running = False
        self._token = None
        self._line: PaperLine | None = None      # the line being printed (after the start signal)
        self._first_edge = 0                     # cycle of strobe edge 0 of this line
        self._edges = 0                          # strobe edges given in this line
        self._on = 0                             # elements on: bit 9 - e = element e (PB1 PB0 PA7..PA0)
        self._on_since = 0
        via.set_control("CB1", 1)
        via.set_control("CA1", 0)
        via.add_control_listener(self._control_changed)
        via.add_write_listener(self._via_written)
        self._motor_check(scheduler.now)

    # -- API -----------------------------------------------------------------

    @property
    def lines(self) -> list[PaperLine]:
        return self.paper.lines

    def text(self) -> str:
        """The paper as text: one line per line of paper, trailing spaces removed, each ended by \\n."""
        return self.paper.text()

    def png(self, path, scale: int = DEFAULT_SCALE) -> None:
        """Write a picture of the paper (white, dark dots; `scale` pixels per dot) to a PNG file."""
        self.paper.png(path, scale)

    def add_line_listener(self, callback) -> None:
        """callback(line: PaperLine, text: str) each time a line is finished (paper fed)."""
        self._listeners.append(callback)

    @property
    def powered(self) -> bool:
        """The printer's switch (and cable): False = no start signal ever comes."""
        return self._powered

    @powered.setter
    def powered(self, on: bool) -> None:
        self._powered = bool(on)
        self._motor_check(self.scheduler.now)

    @property
    def printing(self) -> bool:
        """The motor runs."""
        return self._running

    # -- the motor -----------------------------------------------------------

    def _control_changed(self, line: str, level: int, cycle: int) -> None:
        if line == "CB2":
            self._motor_check(cycle)

    def _motor_check(self, cycle: int) -> None:
        running = self._powered and self.via.control_level("CB2") == 0
        if running == self._running:
            return
        self._running = running
        if running:
            self._schedule(cycle + self.start_delay_us, self._start_signal)
        else:
            self._stop(cycle)

    def _schedule(self, when: int, action) -> None:
        def fire(cycle: int) -> None:
            self._token = None
            action(cycle)
        self._token = self.scheduler.schedule(when, fire)

    def _stop(self, cycle: int) -> None:
        self.scheduler.cancel(self._token)
        self._token = None
        if self._line is not None:
            self._finish_line(cycle)
        self.via.set_control("CB1", 1)
        self.via.set_control("CA1", 0)

    # -- the line cycle (scheduled events) -----------------------------------

    def _start_signal(self, when: int) -> None:
        self._line = PaperLine()
        self._edges = 0
        self._first_edge = when + self.first_edge_us
        self._on, self._on_since = self._elements_on(), when
        self.via.set_control("CB1", 0)
        self._schedule(when + self.start_pulse_us, self._start_signal_end)

    def _start_signal_end(self, when: int) -> None:
        self.via.set_control("CB1", 1)
        self._schedule(self._first_edge, self._strobe_edge)

    def _strobe_edge(self, when: int) -> None:
        self.via.set_control("CA1", 1 if self._edges % 2 == 0 else 0)
        self._edges += 1
        if self._edges < DOTS:
            self._schedule(self._first_edge + self._edges * self.strobe_us, self._strobe_edge)
        else:
            self._schedule(self._first_edge + DOTS * self.strobe_us, self._end_of_line)

    def _end_of_line(self, when: int) -> None:
        self._finish_line(when)
        self._schedule(when + self.strobe_us, self._start_signal)

    def _finish_line(self, cycle: int) -> None:
        self._burn(min(cycle, self._first_edge + DOTS * self.strobe_us))
        line, self._line = self._line, None
        self.paper.add(line)
        if self._listeners:
            text = self.paper.line_text(line)
            for callback in self._listeners:
                callback(line, text)

    # -- the heating elements ------------------------------------------------

    def _via_written(self, register: int, value: int, cycle: int) -> None:
        if self._line is None or register not in ELEMENT_REGISTERS:
            return
        on = self._elements_on()
        if on != self._on:
            self._burn(cycle)
            self._on = on

    def _elements_on(self) -> int:
        levels_a, driven_a = self.via.output_levels("A")
        levels_b, driven_b = self.via.output_levels("B")
        return (levels_b & driven_b & 0x03) << 8 | (levels_a & driven_a)

    def _burn(self, until: int) -> None:
        """Print the dots of the elements that were on from _on_since to `until`."""
        start, self._on_since = self._on_since, until
        on = self._on
        if not on or until <= start or until <= self._first_edge:
            return
        first = max(0, (start - self._first_edge) // self.strobe_us)
        last = min(DOTS - 1, (until - 1 - self._first_edge) // self.strobe_us)
        elements = [e for e in range(ELEMENTS) if on >> (ELEMENTS - 1 - e) & 1]
        for k in range(first, last + 1):
            for e in elements:
                self._line.set_dot(*dot_position(k, e))
