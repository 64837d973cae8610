"""`aim65 thesis`: the Appendix A program on the machine with the six controller boards.

    aim65 thesis                         type poses at the program's prompt
    aim65 thesis --pose 0,0,20,0,0,0     script it (repeatable)
    aim65 thesis --program corrected     the corrected listing
    aim65 thesis --keys FILE             exact transcript of FILE typed after RUN
    aim65 thesis --png FILE --animate FILE.gif   the platform, still and moving

After each reply the program has read: the leg table (register, counter,
length, the reference IK length and the difference), the pose the legs really
produce with its error, and for the printed listing why it is not the pose
commanded. The WAIT lines of the polling loop are collapsed on screen;
`--keys` and `--report` keep the exact transcript. `--max-cycles` counts from
power-up, as for `basic` and `monitor`.
"""
from __future__ import annotations

import argparse
import shutil
import sys

from cli.options import UsageError, add_machine_arguments, build_machine, check_output_path
from cli.session import read_keys

PRINTED_NOTICE = ("note: this is Appendix A as printed, with its known defects (listed in {defects}):\n"
                  "      leg 5 is never loaded and the lengths are off. --program corrected runs the "
                  "corrected listing.\n")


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
    p.add_argument("--png", metavar="FILE",
                   help="draw each pose: base, platform and named legs, commanded and reached, leg lengths")
    p.add_argument("--animate", metavar="FILE.gif",
                   help="the platform moving as the boards drive the legs (.gif; .mp4 with imageio-ffmpeg)")
    p.set_defaults(run=run)


# -- what the person sees ----------------------------------------------------------

def _write_output(text: str, out) -> None:
    from thesis.session import WAIT_NOTE, collapse_repeats
    if text:
        out.write(collapse_repeats(text, {"WAIT": WAIT_NOTE}).rstrip("\n") + "\n")


def _show_outcome(outcome, out) -> None:
    """The leg table, the pose reached and its error, and why it is not the commanded pose."""
    out.write(outcome.table() + "\n")
    reasons = outcome.why_not_reached()
    if reasons:
        label = "why (listing as printed): " if outcome.listing == "printed" else "why: "
        out.write(label + reasons[0] + "\n")
        for reason in reasons[1:]:
            out.write(" " * len(label) + reason + "\n")
    out.write("\n")
    out.flush()


def _show(outcome, out) -> None:
    """What the program printed after the typed pose (WAIT collapsed), the leg table."""
    from thesis.session import PROMPT
    lines = outcome.output.split("\n")[1:]      # the typed line is already on the screen
    if lines and lines[-1].startswith(PROMPT):
        lines = lines[:-1]                      # the next prompt is shown with the next pose
    _write_output("\n".join(lines), out)
    _show_outcome(outcome, out)


def _live(machine, robot, out) -> None:
    """One overwritten line while the legs move: the AIM's display and the legs, fitted to
    the terminal's width (what the values are is said once, before the first move)."""
    from aim65.frontend.views import status_line
    from cli.frontend import ROBOT_VIEW

    global _live_explained
    width = shutil.get_terminal_size((100, 24)).columns - 3     # room for a ^C echo: no wrap
    if not _live_explained:
        out.write(f"(while the legs move: [the AIM's display] {ROBOT_VIEW.legend})\n")
        _live_explained = True
    legs = status_line(ROBOT_VIEW, robot.report(), width)
    shown = machine.display.text.rstrip()[:max(0, width - len(legs) - 3)]    # the legs first
    out.write("\r\x1b[K" + (f"[{shown}] " if shown else "") + legs)
    out.flush()


_live_explained = False


def _end_live(out) -> None:
    out.write("\r\x1b[K")
    out.flush()


def _prompt(machine) -> str:
    return machine.transcript.rsplit("\n", 1)[-1]


def _limit_notice(args, where: str) -> None:
    print(f"aim65: stopped by --max-cycles {args.max_cycles} (cycles from power-up) {where}", file=sys.stderr)


def _check_outputs(args) -> None:
    """Every output file this run writes can be written, and the pictures can be drawn: before the run."""
    check_output_path(args.png, "--png")
    check_output_path(args.animate, "--animate")
    if args.png or args.animate:
        from thesis.picture import MissingMatplotlib, require_matplotlib
        try:
            require_matplotlib("--png" if args.png else "--animate")
        except MissingMatplotlib as exc:
            raise UsageError(str(exc)) from None
    if args.animate:
        from thesis.animation import AnimationError, check_format
        try:
            check_format(args.animate)
        except AnimationError as exc:
            raise UsageError(f"--animate {args.animate}: {exc}") from None


# -- the run -------------------------------------------------------------------

def run(args) -> int:
    from cli.frontend import use_panel
    from peripherals.kinematics import PoseError, parse_pose
    from thesis.session import DEFECTS_FILE, PROMPT, ThesisRun

    if getattr(args, "no_robot", False):
        raise UsageError("aim65 thesis needs the robot (drop --no-robot)")
    if args.load if hasattr(args, "load") else False:
        raise UsageError("aim65 thesis loads its own program")
    _check_outputs(args)
    if args.keys is not None and (args.png or args.animate):
        raise UsageError("--png and --animate draw the poses typed at the prompt (--pose, or interactively), "
                         "not a --keys file")
    keys = read_keys(args.keys) if args.keys is not None else None
    poses = args.pose
    if keys is None and poses is None and not sys.stdin.isatty():
        poses = []
        for line in sys.stdin.read().splitlines():
            if line.strip():
                try:
                    poses.append(parse_pose(line))
                except PoseError as exc:
                    raise UsageError(str(exc)) from None
    machine = build_machine(args)
    out = sys.stdout
    notice = PRINTED_NOTICE.format(defects=DEFECTS_FILE) if args.program == "printed" else ""
    outcomes: list = []
    status = 0
    sample_cycles = 0
    if args.animate:
        from thesis.animation import sample_period
        sample_cycles = sample_period(args.pps)
    try:
        session = ThesisRun(args.program, machine=machine, cycle_limit=args.max_cycles)
        first = session.start()
        if keys is not None:
            if notice:
                sys.stderr.write(notice)
            if not session.limit_hit:
                machine.type(keys)
                reason = session._run(None)
            sys.stdout.buffer.write(machine.transcript.encode("latin-1"))
            if session.limit_hit:
                _limit_notice(args, "while the program ran")
            status = 0 if not session.limit_hit and reason == "keywait" else 1
        elif session.limit_hit:
            _limit_notice(args, "before the program reached its first prompt (booting takes about "
                                f"{machine.cycles / 1e6:.1f} M cycles): nothing was typed")
            status = 1
        elif poses is not None:
            status = _scripted(args, session, poses, first, notice, outcomes, sample_cycles, out)
        elif use_panel(args):
            from cli.thesis_panel import run_thesis_panel
            status, more = run_thesis_panel(session, args, PROMPT)
            outcomes.extend(more)
        else:
            status = _interactive(args, session, first, notice, outcomes, sample_cycles, out)
        _write_files(args, machine, outcomes)
    finally:
        machine.close()
    return status


def _scripted(args, session, poses, first, notice, outcomes, sample_cycles, out) -> int:
    """--pose (or poses on stdin): each pose typed whole at the prompt."""
    machine, robot = session.machine, session.robot
    live = (lambda m: _live(m, robot, out)) if out.isatty() else None
    out.write(notice + first.lstrip("\n").rsplit("\n", 1)[0] + "\n")
    status = 0
    for pose in poses:
        if not session.running:
            text = session.restart()
            out.write("(the program had stopped: RUN typed again)\n")
            _write_output(text.rsplit("\n", 1)[0], out)
            if not session.running:
                _limit_notice(args, "while the program started again")
                return 1
        out.write(_prompt(machine) + basic_line(pose) + "\n")
        out.flush()
        try:
            outcome = session.pose(pose, progress=live, sample_cycles=sample_cycles)
        except KeyboardInterrupt:
            if live:
                _end_live(out)
            outcome = session.interrupt()
            if outcome is not None:
                outcomes.append(outcome)
                _show(outcome, out)
            out.write("(interrupted)\n")
            return 130
        if live:
            _end_live(out)
        if outcome.stopped == "max-cycles":
            _write_output("\n".join(outcome.output.split("\n")[1:]), out)
            _limit_notice(args, f"while the program handled the pose {_pose_text(pose)}: the legs had "
                                "not finished (--report has where they are)")
            outcomes.append(outcome)
            return 1
        outcomes.append(outcome)
        _show(outcome, out)
        if outcome.stopped:
            status = 1
    return status


def basic_line(pose) -> str:
    from thesis.session import basic_number
    return ",".join(basic_number(v) for v in pose)


def _pose_text(pose) -> str:
    return ",".join(f"{v:g}" for v in pose)


def _interactive(args, session, first, notice, outcomes, sample_cycles, out) -> int:
    """A person at the keyboard: every line goes to the machine; after each reply the program
    has read whole (one line, or several at BASIC's ??), the same table."""
    from thesis.session import PROMPT
    machine, robot = session.machine, session.robot
    out.write(notice)
    text = first.lstrip("\n")
    _write_output(text.rsplit("\n", 1)[0] if "\n" in text else "", out)
    while True:
        try:
            line = input(_prompt(machine))
        except (EOFError, KeyboardInterrupt):
            out.write("\n")
            return 0
        before = len(machine.transcript)
        outcome = None
        interrupted = False
        try:
            if session.running:
                outcome = session.reply(line, progress=lambda m: _live(m, robot, out),
                                        sample_cycles=sample_cycles)
            else:                       # the program has stopped: the line goes to BASIC
                session.type_line(line, progress=lambda m: _live(m, robot, out))
                session.running = session.at_input()
        except KeyboardInterrupt:
            interrupted = True
            outcome = session.interrupt()
        _end_live(out)
        text = machine.transcript[before:]
        body = text.split("\n", 1)[1] if "\n" in text else ""    # the terminal echoed the line typed
        if not interrupted:
            body = body.rsplit("\n", 1)[0] if "\n" in body else ""  # the prompt: shown by input()
        _write_output(body, out)
        if outcome is not None:
            outcomes.append(outcome)
            if outcome.stopped == "max-cycles":
                _limit_notice(args, "while the legs moved (--report has where they are)")
                return 1
            _show_outcome(outcome, out)
        if interrupted:
            out.write("(interrupted)\n")
            return 130
        if session.limit_hit:
            _limit_notice(args, "while the program ran")
            return 1
        if not session.running and _prompt(machine).startswith(PROMPT):
            session.running = True


def _write_files(args, machine, outcomes) -> None:
    if (args.png or args.animate) and not outcomes:
        print("aim65: no pose was typed: nothing to draw", file=sys.stderr)
    if args.png and outcomes:
        from thesis.picture import draw_outcomes
        draw_outcomes(outcomes, args.png)
    if args.animate and outcomes:
        from thesis.animation import animate
        animate(outcomes, args.animate)
    if args.report:
        import json

        from aim65.report import _plain, machine_report
        report = machine_report(machine)
        report["program"] = args.program
        report["transcript"] = machine.transcript
        report["poses"] = []
        for o in outcomes:
            reached = o.reached_pose
            report["poses"].append({
                "pose": o.pose, "message": o.message, "registers": o.report["registers"],
                "counters": o.report["counters"], "lengths_in": o.report["lengths_in"],
                "reference_in": o.reference_in, "reference_counts": o.reference_counts,
                "reached": o.reached, "reached_form": reached.to_dict() if reached else None,
                "why_not_reached": o.why_not_reached(), "stopped": o.stopped, "cycles": o.cycles})
        with open(args.report, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=2, default=_plain)
            f.write("\n")
