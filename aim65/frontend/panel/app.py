"""The front panel: a full-screen view of the AIM as a person at it sees it (Textual).

    +- display ------------------------------------+ +- printer ---------+
    | the 20 LED positions, the 60-character line   | | the paper tape,   |
    +- terminal ------------------------------------+ | 20 columns, the   |
    | the terminal stream, the front end's notes    | | newest line last  |
    +-----------------------------------------------+ +-------------------+
    +- user VIA and the peripherals ------------------------------------------+
    | PA / PB pins (outputs and inputs), a peripheral's units (the six legs)  |
    +-------------------------------------------------------------------------+
     RUN/STEP, caps lock, printer, cycle, the front end's keys, the key map

Every key goes to the AIM through the key map (`hostkeys.py`); F5 is RESET, F6 the
RUN/STEP switch, F7 the caps lock, Ctrl-C quits. The machine runs in its own thread
(`model.py`); the screen redraws from its snapshots 20 times a second.
"""
from __future__ import annotations

from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import Screen

from aim65.frontend.panel.model import Runner
from aim65.frontend.panel.widgets import KeyLegend, LedDisplay, MachinePane, PrinterTape, TerminalPane

REDRAW_S = 1 / 20

CSS = """
PanelScreen { layout: vertical; background: rgb(16,16,16); }
#top { height: 1fr; }
#left { width: 1fr; }
#led { height: 4; border: round rgb(160,40,40); border-title-color: rgb(230,90,90); }
#terminal { height: 1fr; border: round rgb(90,90,140); }
#tape { width: 24; border: round rgb(200,200,190); }
#machine { border: round rgb(60,140,60); }
#legend { height: 2; }
"""


class PanelScreen(Screen, inherit_bindings=False):
    """The one screen: no focus keys, every key is the AIM's."""


class PanelApp(App, inherit_bindings=False):
    CSS = CSS
    ENABLE_COMMAND_PALETTE = False
    BINDINGS = [Binding("ctrl+c", "quit_panel", show=False, priority=True)]

    def __init__(self, runner: Runner, title: str = "AIM 65") -> None:
        super().__init__()
        self.runner = runner
        self.panel_title = title
        self._shown = -1

    def get_default_screen(self) -> Screen:
        return PanelScreen()

    def compose(self) -> ComposeResult:
        with Horizontal(id="top"):
            with Vertical(id="left"):
                led = LedDisplay(id="led")
                led.border_title = f"{self.panel_title}: display"
                yield led
                terminal = TerminalPane(id="terminal")
                terminal.border_title = "terminal"
                yield terminal
            tape = PrinterTape(id="tape")
            tape.border_title = "printer"
            yield tape
        machine = MachinePane(id="machine")
        machine.border_title = "user VIA pins" + "".join(f" · {v.title}" for v in self.runner.views)
        machine.styles.height = 2 + 1 + sum(1 + n for n in self.runner.unit_counts)
        yield machine
        yield KeyLegend(id="legend")

    def on_mount(self) -> None:
        self.runner.start()
        self.set_interval(REDRAW_S, self.redraw)

    def redraw(self) -> None:
        snapshot = self.runner.snapshot
        if snapshot is not None and snapshot.version != self._shown:
            self._shown = snapshot.version
            for part in self.query("LedDisplay, TerminalPane, PrinterTape, MachinePane, KeyLegend"):
                part.show(snapshot)
            self.query_one("#led").border_subtitle = f"{snapshot.state} · cycle {snapshot.cycles:,} · " \
                                                     f"PC ${snapshot.pc:04X}"
            self.query_one("#tape").border_subtitle = f"{snapshot.paper_count} lines"

        if self.runner.finished.is_set() and self.runner.until is not None:
            self.exit()

    def on_key(self, event) -> None:
        event.stop()
        event.prevent_default()
        self.runner.key(event.key, event.character)

    def on_paste(self, event) -> None:
        self.runner.text(event.text)

    def action_quit_panel(self) -> None:
        self.exit()


def run_panel(runner: Runner, title: str = "AIM 65") -> int:
    """Show the panel until the person quits (or the runner's `until` says the session is
    over); the live machine's exit status."""
    app = PanelApp(runner, title)
    try:
        app.run()
    finally:
        runner.stop()
        runner.detach()
    return runner.live.status
