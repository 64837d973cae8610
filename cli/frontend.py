"""The interactive front ends as the command line chooses them: the full-screen panel or
the line front end, and how the panel shows the robot (a view of its report)."""
from __future__ import annotations

import os
import sys

from aim65.frontend.views import Column, Gauge, PeripheralView
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN
from peripherals.motor import BACKWARD, FORWARD, STOP

PANEL_MIN_SIZE = (80, 24)

ROBOT_VIEW = PeripheralView(
    name="robot", title="robot: six controller boards", unit_heading="leg",
    columns=(Column("motors", "dir", 3, marks={FORWARD: "+", BACKWARD: "-", STOP: "="}, sep=""),
             Column("registers", "register", 8), Column("counters", "counter", 7, sep="/")),
    gauge=Gauge(Column("lengths_in", "length", 6), MIN_LENGTH_IN, MAX_LENGTH_IN, "in"),
    flags=(("movement_complete", "PB4"),),
    pin_labels={**{f"PA{i}": f"data {i}" for i in range(8)}, "PB0": "select C", "PB1": "select B",
                "PB2": "select A", "PB4": "movement complete", "PB6": "data 8", "PB7": "data 9"},
    legend="robot, per leg K:length in inches, motor (+ out, - in, = stopped), register/counter; "
           "PB4 = movement complete",
)
VIEWS = (ROBOT_VIEW,)


def add_frontend_arguments(parser) -> None:
    group = parser.add_argument_group("at a terminal")
    choice = group.add_mutually_exclusive_group()
    choice.add_argument("--plain", action="store_true",
                        help="the line front end instead of the full-screen panel")
    choice.add_argument("--panel", action="store_true",
                        help="the full-screen panel even where it would not be the default")
    group.add_argument("--no-caps-lock", action="store_true",
                       help="type lowercase letters as lowercase (default: as capitals, as the AIM's "
                            "keyboard types them); F7 toggles it")


def use_panel(args) -> bool:
    """The panel at a terminal of at least 80x24 (not TERM=dumb), unless --plain."""
    if getattr(args, "plain", False):
        return False
    if getattr(args, "panel", False):
        return True
    if not (sys.stdin.isatty() and sys.stdout.isatty()) or os.environ.get("TERM", "") in ("", "dumb"):
        return False
    try:
        size = os.get_terminal_size(sys.stdout.fileno())     # the terminal's own, not $COLUMNS
    except OSError:
        return False
    return size.columns >= PANEL_MIN_SIZE[0] and size.lines >= PANEL_MIN_SIZE[1]


def run_interactive(machine, args, enter_basic: bool, after_dialogue=None, observers=(),
                    title: str = "AIM 65", boot: bool = True) -> int:
    """A person at the machine: the panel or the line front end (`use_panel`); the exit status.
    observers: callables(live) -> text for the terminal, after every slice (the panel only).
    boot=False: the machine is running already (at a key wait)."""
    caps_lock = not getattr(args, "no_caps_lock", False)
    max_cycles = getattr(args, "max_cycles", None)
    if not use_panel(args):
        from aim65.frontend import terminal
        return terminal.run(machine, enter_basic=enter_basic, max_cycles=max_cycles,
                            after_dialogue=after_dialogue, caps_lock=caps_lock, views=VIEWS, boot=boot)
    from aim65.frontend.live import LiveMachine
    from aim65.frontend.panel.app import run_panel
    from aim65.frontend.panel.model import Runner
    from aim65.frontend.views import views_for

    live = LiveMachine(machine, enter_basic=enter_basic, max_cycles=max_cycles,
                       after_dialogue=after_dialogue, caps_lock=caps_lock)
    runner = Runner(live, views_for(machine, VIEWS), observers, boot=boot)
    status = run_panel(runner, title)
    # what the panel showed last stays readable after it closes
    for line in runner.terminal.tail(8):
        print(line.lstrip("\x00"))
    return status


def debugger_front_end(args):
    """The debugger's live `continue` on the panel (None: its own line loop, for --plain)."""
    if not use_panel(args):
        return None
    caps_lock = not getattr(args, "no_caps_lock", False)

    def continue_on_panel(console, max_cycles):
        from aim65.frontend.live import LiveMachine
        from aim65.frontend.panel.app import run_panel
        from aim65.frontend.panel.model import Runner
        from aim65.frontend.views import views_for
        from aim65.typist import ScriptTypist

        machine, dbg = console.m, console.dbg
        stops = []

        def run(cycles):
            stops.append(dbg.cont(cycles))
            return stops[-1].reason

        typed = [key for key in getattr(machine.typist, "queue", ()) if hasattr(key, "chord")]
        open_bus = machine.stop_on_open_bus
        live = LiveMachine(machine, caps_lock=caps_lock, run=run,
                           max_cycles=None if max_cycles is None else machine.cycles + max_cycles,
                           limit_name="continue's limit of {n} cycles")
        live.typist.add(typed)                 # keys typed before continue go first
        runner = Runner(live, views_for(machine, VIEWS), boot=False,
                        until=lambda live: live.stopped is not None)
        try:
            run_panel(runner, "AIM 65 · debugger continue")
        finally:
            machine.use_typist(ScriptTypist(machine, []))
            machine.set_stop_on_open_bus(open_bus)
        last = stops[-1] if stops else None
        if last is not None and last.reason not in ("keywait", "limit"):
            return last
        if live.stopped == "cycle limit":
            return dbg._stop("limit", f"{max_cycles} cycles")
        return dbg._stop("interrupt", "Ctrl-C")
    return continue_on_panel
