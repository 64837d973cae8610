"""The panel's parts, each drawn from the latest `Snapshot` (model.py)."""
from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from aim65.frontend.hostkeys import LEGEND

LED = "bold bright_red on rgb(40,0,0)"
LED_OFF = "rgb(90,0,0) on rgb(40,0,0)"
PAPER = "black on rgb(235,232,220)"
HIGH, LOW = "bold bright_yellow", "yellow"
IN_HIGH, IN_LOW = "bold bright_cyan", "cyan"
FRONT_END = "italic bright_magenta"


def chip_char(code: int) -> str:
    """What a DL1416 position shows for the code it holds (its 64 characters, $20-$5F)."""
    code &= 0x7F
    return chr(code) if 0x20 <= code < 0x7F else " "


class Part(Widget):
    """A part of the panel: redrawn when a new snapshot comes."""

    snapshot = None

    def show(self, snapshot) -> None:
        self.snapshot = snapshot
        self.refresh()

    def render(self) -> Text:
        if self.snapshot is None:
            return Text("")
        return self.draw(self.snapshot, self.size.width, self.size.height)

    def draw(self, s, width: int, height: int) -> Text:
        raise NotImplementedError


class LedDisplay(Part):
    """The 20 positions as the five chips show them, and the display driver's 60-character
    line with the part on the display marked."""

    def draw(self, s, width, height):
        text = Text()
        wide = width >= 42
        for i, code in enumerate(s.codes):
            style = LED if code & 0x7F != 0x20 else LED_OFF
            if s.cursors[i]:
                style += " reverse"
            ch = chip_char(code)
            text.append(ch if ch != " " else "·", style)
            if wide and i < 19:
                text.append(" ", LED_OFF)
        if height < 2:
            return text
        text.append("\n")
        # the line buffer: the display shows its last 20 characters once it passes 20
        line, column = s.line_buffer, s.column
        start = max(0, column - 20)
        label = f"line {column:>2}/60 "
        room = max(0, width - len(label))
        shown_from = max(0, column - room) if column > room else 0
        text.append(label, "dim")
        for i, ch in enumerate(line[shown_from:shown_from + room], shown_from):
            text.append(ch, "bright_red" if i >= start else "red dim")
        return text


class PrinterTape(Part):
    """The paper tape, 20 columns, the newest line at the bottom."""

    def draw(self, s, width, height):
        lines = s.paper[-height:] if height else []
        lines = [""] * (height - len(lines)) + lines
        text = Text()
        for n, line in enumerate(lines):
            text.append(f"{line[:20]:<20}".center(width)[:width], PAPER)
            if n < len(lines) - 1:
                text.append("\n")
        return text


class TerminalPane(Part):
    """The terminal stream (what a terminal on the AIM would show), front-end lines marked."""

    def draw(self, s, width, height):
        import textwrap
        rows: list[tuple[str, str]] = []
        for line in s.terminal[-height:] if height else []:
            if line.startswith("\x00[aim65:"):
                # the front end's notices wrap; its tables are cut
                rows += [(part, FRONT_END) for part in textwrap.wrap(line[1:], max(10, width),
                                                                     subsequent_indent="  ")]
            elif line.startswith("\x00"):
                line = line[1:]
                rows.append((line if len(line) <= width else line[:width - 1] + "…", FRONT_END))
            else:
                # a long line shows its end, as the cursor is there
                rows.append((line if len(line) <= width else line[-width:], ""))
        text = Text()
        for n, (row, style) in enumerate(rows[-height:] if height else []):
            if n:
                text.append("\n")
            text.append(row, style)
        return text


def _bits(value: int, driven: int, labels: dict, port: str, pick: set) -> Text:
    text = Text()
    for bit in range(7, -1, -1):
        high = value >> bit & 1
        out = driven >> bit & 1
        style = (HIGH if high else LOW) if out else (IN_HIGH if high else IN_LOW)
        if f"{port}{bit}" in pick:
            style += " underline"
        text.append(str(high), style)
    return text


class MachinePane(Part):
    """The user VIA's pins and the peripherals' units (the robot's boards and legs)."""

    def draw(self, s, width, height):
        text = Text()
        pins = s.pins
        labels = {}
        for view, _ in s.reports:
            labels.update(view.pin_labels)
        text.append("user VIA  PA ", "bold")
        text.append_text(_bits(pins["PA"], pins["PA_driven"], labels, "PA", set()))
        text.append(f" ${pins['PA']:02X}  PB ", "bold")
        text.append_text(_bits(pins["PB"], pins["PB_driven"], labels, "PB", {"PB4"} & set(labels)))
        text.append(f" ${pins['PB']:02X}", "bold")
        if "PB4" in labels:
            level = pins["PB"] >> 4 & 1
            text.append(f"  PB4 {labels['PB4']}: ", "")
            text.append("1" if level else "0", IN_HIGH if level else IN_LOW)
        text.append("  (", "dim")
        text.append("out", HIGH)
        text.append(" in", IN_HIGH)
        text.append(")", "dim")
        for view, report in s.reports:
            text.append("\n")
            text.append_text(self._units(view, report, width))
        return text

    @staticmethod
    def _units(view, report, width) -> Text:
        text = Text()
        columns = list(view.columns)
        head = f"{view.unit_heading:>3} " + " ".join(f"{c.heading[:c.width]:>{c.width}}" for c in columns)
        gauge = view.gauge
        fixed = len(head) + 1
        if gauge is not None:
            bar = max(8, width - fixed - gauge.column.width - 3)
            head += " " + f"{gauge.column.heading:>{gauge.column.width}}" + "  " + \
                f"{gauge.low:g}".ljust(bar - len(f"{gauge.high:g}")) + f"{gauge.high:g} {gauge.unit}"
        text.append(head[:width], "bold")
        for k in range(view.units(report)):
            text.append("\n")
            moving = False
            row = f"{view.unit_name(k):>3} "
            cells = []
            for c in columns:
                values = report.get(c.key, ())
                value = values[k] if k < len(values) else ""
                if c.marks and value in c.marks and c.marks[value] not in ("=", ""):
                    moving = True
                cells.append(f"{c.text(value):>{c.width}}")
            row += " ".join(cells)
            text.append(row, "bold bright_green" if moving else "")
            if gauge is not None:
                values = report.get(gauge.column.key, ())
                value = float(values[k]) if k < len(values) else gauge.low
                text.append(" " + f"{gauge.column.text(value):>{gauge.column.width}}" + "  ")
                bar = max(8, width - fixed - gauge.column.width - 3)
                span = gauge.high - gauge.low or 1.0
                filled = round(bar * min(1.0, max(0.0, (value - gauge.low) / span)))
                text.append("█" * filled, "bright_green" if moving else "green")
                text.append("░" * (bar - filled), "rgb(60,60,60)")
        return text


class KeyLegend(Part):
    """The switches, the caps lock, the printer, the front end's keys and the key map; a
    notice over the key map for a few seconds."""

    def draw(self, s, width, height):
        text = Text()
        text.append(" STEP " if s.step_switch else " RUN ", "bold black on yellow" if s.step_switch
                    else "bold black on green")
        text.append(" ")
        text.append(" CAPS " if s.caps_lock else " caps off ", "bold black on cyan" if s.caps_lock
                    else "bold white on blue")
        text.append(" ")
        text.append(" printer on " if s.printer_on else " printer off ", "black on white" if s.printer_on
                    else "white on rgb(60,60,60)")
        own = "  F5 RESET  F6 RUN/STEP  F7 caps  Ctrl-C quit"
        text.append(own[:max(0, width - text.cell_len)], "bold")
        text.append("\n")
        if s.notice:
            text.append(f" {s.notice}"[:width], "bold black on bright_yellow")
        else:
            legend = "  ".join(f"{host}={aim}" for host, aim in LEGEND)
            text.append(f" {legend}"[:width], "")
        return text
