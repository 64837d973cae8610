"""The thesis's control program running on the emulated machine, pose by pose.

A `ThesisRun` boots the AIM-65 with the six controller boards, places the
Appendix A listing in memory as BASIC would have stored it, types RUN and then
answers the program's `PLATFORM COORDINATE SYSTEM?` prompt one reply at a time,
exactly as a person at the keyboard would. Once the program has read a whole
reply (in one line, or over several at BASIC's `??`), it collects what the
program printed and what the boards did, next to the thesis's own mathematics
(the reference inverse kinematics) and the pose the legs really produce
(forward kinematics from their lengths). The pose in the outcome is the one the
program read (its variables X0, Y0, Z0, A1, A2, A3), whatever the typing was.

`cycle_limit` is a budget counted from power-up (the machine's cycle count):
every run stops there, and `limit_hit` says it did.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from peripherals.kinematics import LEG_NAMES, PoseError

PROGRAMS = Path(__file__).resolve().parent / "programs"
LISTING_FILES = {"printed": "appendix_a.bas", "corrected": "appendix_a_corrected.bas"}
DEFECTS_FILE = "thesis/programs/appendix_a.md"
PROMPT = "PLATFORM COORDINATE SYSTEM?"
CONTINUE_PROMPT = "?? "              # BASIC's INPUT asks for the values still missing
REDO = "?REDO FROM START"
POSE_VARIABLES = ("X0", "Y0", "Z0", "A1", "A2", "A3")    # line 20's INPUT
INPUT_LINE = 20
NEUTRAL_POSE = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)
PROGRESS_CYCLES = 250_000          # a quarter of a second of emulated time
START_CYCLES = 50_000_000          # boot, the cold-start dialogue, RUN up to the first prompt
# a pose whose legs all move from 15.5 to 25.5 in at 4 turns/s needs 80 s of motion
POSE_CYCLES = 400_000_000
WAIT_NOTE = "lines 940-960 print WAIT while they poll PB4 for movement complete"


def basic_number(v: float) -> str:
    """A number as a person would type it at an INPUT prompt."""
    text = ("%.9g" % v).upper()
    return "0" if text in ("-0", "0") else text


def listing_source(listing: str) -> str:
    if listing not in LISTING_FILES:
        raise PoseError(f"unknown program {listing!r}: printed or corrected")
    return (PROGRAMS / LISTING_FILES[listing]).read_text()


def collapse_repeats(text: str, notes: dict | None = None) -> str:
    """Show runs of the same line (the WAIT loop) once, with a count (and notes[line], if given)."""
    notes = notes or {}
    out: list[str] = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        j = i
        while j + 1 < len(lines) and lines[j + 1] == lines[i] and lines[i]:
            j += 1
        if j == i:
            out.append(lines[i])
        else:
            note = notes.get(lines[i].strip())
            out.append(f"{lines[i]}   (x{j - i + 1}" + (f": {note})" if note else ")"))
        i = j + 1
    return "\n".join(out)


@dataclass
class PoseOutcome:
    pose: tuple                     # the pose the program read (X0, Y0, Z0, A1, A2, A3)
    output: str                     # what the program printed for this reply (exact)
    message: str                    # MOVEMENT COMPLETE / INFEASIBLE ... / ?FC ERROR IN  520 / ...
    report: dict                    # the robot's registers, counters, motors, lengths_in, movement_complete
    reference_in: list              # reference IK lengths (Chapter III, Table III-1)
    reference_counts: list          # INT(32 L) - 496
    reached: tuple | None           # forward kinematics of the legs' real lengths
    reached_note: str = ""
    cycles: int = 0
    restarted: bool = False         # the program had stopped; RUN was typed before this pose
    extra: dict = field(default_factory=dict)
    listing: str = "printed"
    registers_before: list | None = None
    stopped: str = ""               # why the run stopped before the program was done ("" = it was)
    samples: list = field(default_factory=list)    # (cycle, six leg lengths, six registers) while it ran

    @property
    def reached_pose(self):
        """The reached pose told against the commanded one (thesis.reached.ReachedPose), or None."""
        if self.reached is None:
            return None
        from thesis.reached import reached_pose
        return reached_pose(self.pose, self.reached)

    def why_not_reached(self) -> list[str]:
        """Short reasons the legs do not hold the commanded pose (empty when they do, within a count)."""
        from thesis.diagnosis import reasons
        return reasons(self)

    def table(self) -> str:
        rep = self.report
        rows = [" K leg  register  counter  length in  reference in  diff in  motor"]
        for k in range(6):
            length = rep["lengths_in"][k]
            ref = self.reference_in[k]
            rows.append(f" {k} {LEG_NAMES[k]}  {rep['registers'][k]:>8}  {rep['counters'][k]:>7}  "
                        f"{length:9.4f}  {ref:12.4f}  {length - ref:+7.4f}  {rep['motors'][k]}")
        rows.append(f"movement complete (PB4): {'yes' if rep['movement_complete'] else 'no'}")
        reached = self.reached_pose
        if reached is not None:
            lines = reached.lines()
            lines[0] += self.reached_note
            rows.extend(lines)
        else:
            rows.append(f"pose reached: none{self.reached_note}")
        return "\n".join(rows)


class ThesisRun:
    """The machine, the boards and the program, driven reply by reply."""

    def __init__(self, listing: str = "printed", machine=None, cycle_limit: int | None = None,
                 **robot_options) -> None:
        """machine: one built with the robot (default: 4 KiB, our ROMs, RobotOptions(**robot_options)).
        cycle_limit: stop every run at this machine cycle count (from power-up)."""
        from aim65.config import MachineConfig
        from basic.session import machine_with_basic
        from peripherals.robot import RobotOptions

        self.listing = listing
        self.source = listing_source(listing)
        if machine is None:
            machine = machine_with_basic(MachineConfig(peripherals=(RobotOptions(**robot_options),)))
        self.machine = machine
        self.robot = machine.peripherals["robot"]
        self.cycle_limit = cycle_limit
        self.limit_hit = False
        self.running = False            # the program waits at its INPUT (the prompt or ??)
        self._reply = None              # a reply begun at the prompt and not yet read whole

    # -- running -----------------------------------------------------------

    def _run(self, max_cycles: int | None, progress=None, period: int = PROGRESS_CYCLES) -> str:
        """Run for at most max_cycles (None: no bound) and not past cycle_limit; progress(machine)
        every `period` cycles."""
        m = self.machine
        end = m.cycles + max_cycles if max_cycles is not None else float("inf")
        if self.cycle_limit is not None:
            end = min(end, self.cycle_limit)
        while True:
            step = end - m.cycles if progress is None else min(period, end - m.cycles)
            if step <= 0:
                reason = "limit"
                break
            reason = m.run(None if step == float("inf") else int(step))
            if reason != "limit" or m.cycles >= end:
                break
            progress(m)
        if reason == "limit" and self.cycle_limit is not None and m.cycles >= self.cycle_limit:
            self.limit_hit = True
        return reason

    def start(self, dialogue: str = "\n\n", max_cycles: int = START_CYCLES) -> str:
        """Boot, answer MEMORY SIZE?/WIDTH?, load the listing, RUN: returns what was printed."""
        from aim65.frontend.scripted import boot
        from basic.loader import load_program
        from basic.session import BootError

        m = self.machine
        if boot(m, enter_basic=True, max_cycles=self.cycle_limit) == "limit":
            self.limit_hit = True
            return m.transcript
        answers = dialogue.split("\n")[:2] + ["", ""]
        m.type(f"{answers[0]}\n{answers[1]}\n")
        reason = self._run(max_cycles)
        if self.limit_hit:
            return m.transcript
        if reason != "keywait":
            raise BootError(f"BASIC's cold start did not finish ({reason})")
        load_program(m, self.source)
        return self._run_program(max_cycles)

    def restart(self) -> str:
        """The program had stopped: type RUN (what was printed up to its prompt)."""
        return self._run_program(START_CYCLES)

    def _run_program(self, max_cycles: int) -> str:
        m = self.machine
        before = len(m.transcript)
        m.type("RUN\n")
        reason = self._run(max_cycles)
        self.running = reason == "keywait" and self.at_input()
        return m.transcript[before:]

    def at_prompt(self) -> bool:
        """The program waits at line 20's prompt, or at BASIC's ?? for more values."""
        return self.at_input()

    def at_input(self) -> bool:
        tail = self.machine.transcript.rsplit("\n", 1)[-1]
        return tail.startswith(PROMPT) or tail == CONTINUE_PROMPT

    def type_line(self, text: str, max_cycles: int = POSE_CYCLES, progress=None,
                  period: int = PROGRESS_CYCLES) -> tuple[str, str]:
        """Type one line at the machine; (what it printed, stop reason).

        progress(machine), if given, is called every `period` cycles while the
        program runs (a live view for a person watching the legs move).
        """
        m = self.machine
        before = len(m.transcript)
        m.type(text + "\n")
        reason = self._run(max_cycles, progress, period)
        return m.transcript[before:], reason

    def reply(self, text: str, max_cycles: int = POSE_CYCLES, progress=None, sample_cycles: int = 0):
        """Type one line of a reply at the program's INPUT; the PoseOutcome once the program has read it all.

        None while BASIC asks for more (??) or threw the reply away (?REDO FROM START).
        sample_cycles > 0: note the legs' lengths every so many cycles (for an animation).
        """
        m = self.machine
        if self._reply is None:
            self._reply = {"start": m.cycles, "before": len(m.transcript),
                           "registers": list(self.robot.report()["registers"])}
        samples = self._reply.setdefault("samples", [])
        period = PROGRESS_CYCLES
        if sample_cycles:
            sampler = _Sampler(self.robot, samples)
            sampler(m)
            progress, period = sampler.chain(progress), min(period, sample_cycles)
        output, reason = self.type_line(text, max_cycles, progress, period)
        if sample_cycles:
            sampler(m)
        tail = m.transcript.rsplit("\n", 1)[-1]
        if reason == "keywait" and tail == CONTINUE_PROMPT:
            self.running = True
            return None
        reply, self._reply = self._reply, None
        self.running = reason == "keywait" and self.at_input()
        output = m.transcript[reply["before"]:]
        if self.running and REDO in output and not output.rsplit(REDO, 1)[1].strip("\n").count("\n"):
            return None                 # INPUT threw the reply away and asks again
        outcome = self.outcome(self.read_pose(), output, reason, m.cycles - reply["start"])
        outcome.registers_before = reply["registers"]
        outcome.samples = samples
        return outcome

    def interrupt(self) -> PoseOutcome | None:
        """The reply being run was interrupted (Ctrl-C): its outcome as things stand, or None
        (no reply, or the program was still reading it at line 20)."""
        from basic.debugview import BasicView

        reply, self._reply = self._reply, None
        self.running = False
        m = self.machine
        if reply is None or BasicView(m.peek).line_number() in (INPUT_LINE, None):
            return None
        outcome = self.outcome(self.read_pose(), m.transcript[reply["before"]:], "interrupted",
                               m.cycles - reply["start"])
        outcome.registers_before = reply["registers"]
        outcome.samples = reply.get("samples", [])
        return outcome

    def pose(self, pose, max_cycles: int = POSE_CYCLES, progress=None, sample_cycles: int = 0) -> PoseOutcome:
        """Type a whole pose at the prompt (RUN first if the program had stopped)."""
        restarted = False
        if not self.running:
            self._run_program(START_CYCLES)
            restarted = True
        if not self.running:            # stopped by cycle_limit, or the program does not reach line 20
            outcome = self.outcome(tuple(pose), "", "limit" if self.limit_hit else "keywait", 0)
            outcome.restarted = restarted
            return outcome
        outcome = self.reply(",".join(basic_number(v) for v in pose), max_cycles, progress, sample_cycles)
        if outcome is None:             # cannot happen for six numbers; keep the caller's pose
            outcome = self.outcome(tuple(pose), "", "keywait", 0)
        outcome.restarted = restarted
        return outcome

    def read_pose(self) -> tuple:
        """X0, Y0, Z0, A1, A2, A3 as the program holds them (what line 20 read)."""
        from basic.debugview import BasicView
        view = BasicView(self.machine.peek)
        return tuple(float(view.lookup(name)) for name in POSE_VARIABLES)

    # -- what happened -------------------------------------------------------

    def outcome(self, pose, output: str, reason: str, cycles: int, restarted: bool = False) -> PoseOutcome:
        from peripherals import kinematics

        message = ""
        for line in reversed(output.split("\n")):
            text = line.strip()
            if text and not text.startswith(PROMPT) and text != "WAIT" and text != CONTINUE_PROMPT.strip():
                message = text
                break
        stopped = ""
        if reason == "limit":
            stopped = "max-cycles" if self.limit_hit else "pose-cycles"
            message = f"(still running after {cycles} cycles) " + message
        elif reason == "interrupted":
            stopped = "interrupted"
            message = f"(interrupted after {cycles} cycles) " + message
        rep = self.robot.report()
        ref = kinematics.leg_lengths(np.asarray(pose, float))
        ref_counts = [int(c) for c in kinematics.leg_counts(ref)]
        reached, note = None, ""
        for start in (pose, NEUTRAL_POSE):
            try:
                found = kinematics.forward_kinematics(rep["lengths_in"], start=start)
                reached = tuple(float(v) for v in found)
                note = "" if start is pose else " (Newton started from the neutral pose)"
                break
            except kinematics.ForwardKinematicsError as exc:
                note = f" (forward kinematics did not converge: {exc})"
                if exc.impossible:
                    note = f" ({exc})"
                    break
        return PoseOutcome(pose, output, message, rep, [float(x) for x in ref], ref_counts, reached, note,
                           cycles, restarted, listing=self.listing, stopped=stopped)


class _Sampler:
    """Notes (cycle, six leg lengths, six registers) each time it is called at a new cycle."""

    def __init__(self, robot, samples: list) -> None:
        self.robot = robot
        self.samples = samples

    def __call__(self, machine) -> None:
        if not self.samples or self.samples[-1][0] != machine.cycles:
            report = self.robot.report()
            self.samples.append((machine.cycles, list(report["lengths_in"]), list(report["registers"])))

    def chain(self, progress):
        """self, and progress(machine) at most every PROGRESS_CYCLES (a live view needs no more)."""
        last = [self.samples[-1][0] if self.samples else 0]

        def both(machine):
            self(machine)
            if progress is not None and machine.cycles - last[0] >= PROGRESS_CYCLES:
                last[0] = machine.cycles
                progress(machine)
        return both
