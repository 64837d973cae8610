"""`aim65 thesis`: the Appendix A program on the machine with the six controller boards.

    aim65 thesis                         type poses at the program's prompt
    aim65 thesis --pose 0,0,20,0,0,0     script it (repeatable)
    aim65 thesis --program corrected     the corrected listing
    aim65 thesis --keys FILE             exact transcript of FILE typed after RUN

After each pose: the leg table (register, counter, length, the reference IK
length and the difference) and the pose the legs really produce. The WAIT lines
of the polling loop are collapsed on screen; `--keys` and `--report` keep the
exact transcript.
"""
from __future__ import annotations

import argparse
import shutil
import sys

from cli.options import UsageError, add_machine_arguments, build_machine
from cli.session import read_keys


def _pose(text: str):
    from peripherals.kinematics import PoseError, parse_pose
    try:
        return parse_pose(text)
    except PoseError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def register(subparsers) -> None:
    p = subparsers.add_parser("thesis", help="run the thesis's Appendix A program with the robot",
                              description=__doc__.split("\n\n")[0])
    add_machine_arguments(p)
    p.add_argument("--program", choices=("printed", "corrected"), default="printed",
                   help="the listing as printed (default) or the corrected one")
    p.add_argument("--pose", type=_pose, action="append", metavar="X0,Y0,Z0,A,B,G",
                   help="a pose to type at the prompt (inches, degrees); repeatable")
    p.add_argument("--png", metavar="FILE", help="draw the platform at the commanded and reached pose")
    p.set_defaults(run=run)


def _show(outcome, prompt: str, out) -> None:
    """The prompt with the typed pose, what the program printed (WAIT collapsed), the leg table."""
    from thesis.session import PROMPT, collapse_repeats
    if outcome.restarted:
        out.write("(the program had stopped: RUN typed again)\n")
    lines = outcome.output.split("\n")
    if lines and lines[-1].startswith(PROMPT):
        lines = lines[:-1]                      # the next prompt is shown with the next pose
    out.write(collapse_repeats(prompt + "\n".join(lines)).rstrip("\n") + "\n")
    out.write(outcome.table() + "\n\n")
    out.flush()


def _live(machine, robot, out) -> None:
    """One overwritten line while the legs move: the AIM's display and the legs, fitted to
    the terminal's width (what the values are is said once, before the first move)."""
    from aim65.frontend.views import status_line
    from cli.frontend import ROBOT_VIEW

    global _live_explained
    width = shutil.get_terminal_size((100, 24)).columns - 1
    if not _live_explained:
        out.write(f"(while the legs move: [the AIM's display] {ROBOT_VIEW.legend})\n")
        _live_explained = True
    legs = status_line(ROBOT_VIEW, robot.report(), width)
    shown = machine.display.text.rstrip()[:max(0, width - len(legs) - 3)]    # the legs first
    out.write("\r\x1b[K" + (f"[{shown}] " if shown else "") + legs)
    out.flush()


_live_explained = False


def _prompt(machine) -> str:
    return machine.transcript.rsplit("\n", 1)[-1]


def run(args) -> int:
    from cli.frontend import use_panel
    from peripherals.kinematics import PoseError, parse_pose
    from thesis.session import PROMPT, ThesisRun

    if getattr(args, "no_robot", False):
        raise UsageError("aim65 thesis needs the robot (drop --no-robot)")
    if args.load if hasattr(args, "load") else False:
        raise UsageError("aim65 thesis loads its own program")
    keys = read_keys(args.keys) if args.keys is not None else None
    machine = build_machine(args)
    robot = machine.peripherals["robot"]
    out = sys.stdout
    outcomes = []
    status = 0
    try:
        session = ThesisRun(args.program, machine=machine)
        first = session.start()
        if keys is not None:
            machine.type(keys)
            reason = machine.run(args.max_cycles)
            sys.stdout.buffer.write(machine.transcript.encode("latin-1"))
            status = 0 if reason == "keywait" else 1
        else:
            limit = args.max_cycles or None
            poses = args.pose
            if poses is None and not sys.stdin.isatty():
                poses = []
                for line in sys.stdin.read().splitlines():
                    if line.strip():
                        try:
                            poses.append(parse_pose(line))
                        except PoseError as exc:
                            print(f"aim65: {exc}", file=sys.stderr)
                            return 2
            if poses is not None:
                out.write(first.lstrip("\n").rsplit("\n", 1)[0] + "\n")
                for pose in poses:
                    prompt = _prompt(machine) if session.running else ""
                    outcome = session.pose(pose, **({"max_cycles": limit} if limit else {}))
                    outcomes.append(outcome)
                    _show(outcome, prompt, out)
                    if outcome.message.startswith("(still running"):
                        status = 1
            elif use_panel(args):
                from cli.thesis_panel import run_thesis_panel
                status, panel_outcomes = run_thesis_panel(session, args, PROMPT)
                outcomes.extend(panel_outcomes)
            else:
                out.write(first.lstrip("\n"))
                while True:
                    tail = machine.transcript.rsplit("\n", 1)[-1]
                    try:
                        line = input("" if tail.startswith(PROMPT) else tail)
                    except (EOFError, KeyboardInterrupt):
                        out.write("\n")
                        break
                    if not session.running:
                        text, _ = session.type_line(line)
                        out.write(text.split("\n", 1)[-1])
                        session.running = session.at_prompt()
                        continue
                    try:
                        pose = parse_pose(line)
                    except PoseError:
                        text, _ = session.type_line(line)   # let BASIC answer (?REDO FROM START, ??)
                        out.write(text.split("\n", 1)[-1])
                        session.running = session.at_prompt()
                        continue
                    outcome = session.pose(pose, progress=lambda m: _live(m, robot, out))
                    out.write("\r\x1b[K")
                    outcomes.append(outcome)
                    outcome.output = outcome.output.split("\n", 1)[-1]   # the terminal echoed the line
                    _show(outcome, "", out)
                    out.write(_prompt(machine))
        if args.png and outcomes:
            from thesis.picture import MissingMatplotlib, draw_outcomes
            try:
                draw_outcomes(outcomes, args.png)
            except MissingMatplotlib as exc:
                raise UsageError(str(exc)) from None
        if args.report:
            import json

            from aim65.report import _plain, machine_report
            report = machine_report(machine)
            report["program"] = args.program
            report["transcript"] = machine.transcript
            report["poses"] = [{"pose": o.pose, "message": o.message, "registers": o.report["registers"],
                                "counters": o.report["counters"], "lengths_in": o.report["lengths_in"],
                                "reference_in": o.reference_in, "reference_counts": o.reference_counts,
                                "reached": o.reached, "cycles": o.cycles} for o in outcomes]
            with open(args.report, "w", encoding="utf-8") as f:
                json.dump(report, f, indent=2, default=_plain)
                f.write("\n")
    finally:
        machine.close()
    return status
