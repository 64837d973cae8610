"""The thesis's control program running on the emulated machine, pose by pose.

A `ThesisRun` boots the AIM-65 with the six controller boards, places the
Appendix A listing in memory as BASIC would have stored it, types RUN and then
answers the program's `PLATFORM COORDINATE SYSTEM?` prompt one pose at a time,
exactly as a person at the keyboard would. After each pose it collects what the
program printed and what the boards did, next to the thesis's own mathematics
(the reference inverse kinematics) and the pose the legs really produce
(forward kinematics from their lengths).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from peripherals.kinematics import LEG_NAMES, PoseError

PROGRAMS = Path(__file__).resolve().parent / "programs"
LISTING_FILES = {"printed": "appendix_a.bas", "corrected": "appendix_a_corrected.bas"}
PROMPT = "PLATFORM COORDINATE SYSTEM?"
NEUTRAL_POSE = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)
PROGRESS_CYCLES = 250_000          # a quarter of a second of emulated time
# a pose whose legs all move from 15.5 to 25.5 in at 4 turns/s needs 80 s of motion
POSE_CYCLES = 400_000_000


def basic_number(v: float) -> str:
    """A number as a person would type it at an INPUT prompt."""
    text = ("%.9g" % v).upper()
    return "0" if text in ("-0", "0") else text


def listing_source(listing: str) -> str:
    if listing not in LISTING_FILES:
        raise PoseError(f"unknown program {listing!r}: printed or corrected")
    return (PROGRAMS / LISTING_FILES[listing]).read_text()


def collapse_repeats(text: str) -> str:
    """Show runs of the same line (the WAIT loop) once, with a count."""
    out: list[str] = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        j = i
        while j + 1 < len(lines) and lines[j + 1] == lines[i] and lines[i]:
            j += 1
        out.append(lines[i] if j == i else f"{lines[i]}   (x{j - i + 1})")
        i = j + 1
    return "\n".join(out)


@dataclass
class PoseOutcome:
    pose: tuple
    output: str                     # what the program printed for this pose (exact)
    message: str                    # MOVEMENT COMPLETE / INFEASIBLE ... / ?FC ERROR IN  520 / ...
    report: dict                    # the robot's registers, counters, motors, lengths_in, movement_complete
    reference_in: list              # reference IK lengths (Chapter III, Table III-1)
    reference_counts: list          # INT(32 L) - 496
    reached: tuple | None           # forward kinematics of the legs' real lengths
    reached_note: str = ""
    cycles: int = 0
    restarted: bool = False         # the program had stopped; RUN was typed before this pose
    extra: dict = field(default_factory=dict)

    def table(self) -> str:
        rep = self.report
        rows = [" K leg  register  counter  length in  reference in  diff in  motor"]
        for k in range(6):
            length = rep["lengths_in"][k]
            ref = self.reference_in[k]
            rows.append(f" {k} {LEG_NAMES[k]}  {rep['registers'][k]:>8}  {rep['counters'][k]:>7}  "
                        f"{length:9.4f}  {ref:12.4f}  {length - ref:+7.4f}  {rep['motors'][k]}")
        rows.append(f"movement complete (PB4): {'yes' if rep['movement_complete'] else 'no'}")
        if self.reached is not None:
            x0, y0, z0, a, b, g = self.reached
            rows.append(f"pose reached: X0={x0:.3f} Y0={y0:.3f} Z0={z0:.3f} in, "
                        f"A={a:.2f} B={b:.2f} G={g:.2f} deg{self.reached_note}")
        else:
            rows.append(f"pose reached: {self.reached_note.strip()}")
        return "\n".join(rows)


class ThesisRun:
    """The machine, the boards and the program, driven pose by pose."""

    def __init__(self, listing: str = "printed", machine=None, **robot_options) -> None:
        """machine: one built with the robot (default: 4 KiB, our ROMs, RobotOptions(**robot_options))."""
        from aim65.config import MachineConfig
        from basic.session import machine_with_basic
        from peripherals.robot import RobotOptions

        self.listing = listing
        self.source = listing_source(listing)
        if machine is None:
            machine = machine_with_basic(MachineConfig(peripherals=(RobotOptions(**robot_options),)))
        self.machine = machine
        self.robot = machine.peripherals["robot"]
        self.running = False
        self._last_pose = None

    def start(self, dialogue: str = "\n\n", max_cycles: int = 50_000_000) -> str:
        """Boot, answer MEMORY SIZE?/WIDTH?, load the listing, RUN: returns what was printed."""
        from basic.session import boot_basic

        answers = tuple(dialogue.split("\n")[:2])
        boot_basic(self.machine, answers, self.source, max_cycles)
        return self._run_program(max_cycles)

    def _run_program(self, max_cycles: int) -> str:
        m = self.machine
        before = len(m.transcript)
        m.type("RUN\n")
        reason = m.run(max_cycles)
        self.running = reason == "keywait" and self.at_prompt()
        return m.transcript[before:]

    def at_prompt(self) -> bool:
        tail = self.machine.transcript.rsplit("\n", 1)[-1]
        return tail.startswith(PROMPT) or tail == "?? "

    def type_line(self, text: str, max_cycles: int = POSE_CYCLES, progress=None) -> tuple[str, str]:
        """Type one line at the machine; (what it printed, stop reason).

        progress(machine), if given, is called every PROGRESS_CYCLES while the
        program runs (a live view for a person watching the legs move).
        """
        m = self.machine
        before = len(m.transcript)
        m.type(text + "\n")
        if progress is None:
            reason = m.run(max_cycles)
        else:
            end = m.cycles + max_cycles
            while True:
                reason = m.run(min(PROGRESS_CYCLES, end - m.cycles))
                if reason != "limit" or m.cycles >= end:
                    break
                progress(m)
        return m.transcript[before:], reason

    def pose(self, pose, max_cycles: int = POSE_CYCLES, progress=None) -> PoseOutcome:
        restarted = False
        if not self.running:
            self._run_program(50_000_000)
            restarted = True
        start = self.machine.cycles
        line = ",".join(basic_number(v) for v in pose)
        output, reason = self.type_line(line, max_cycles, progress)
        self.running = reason == "keywait" and self.at_prompt()
        return self.outcome(tuple(pose), output, reason, self.machine.cycles - start, restarted)

    def outcome(self, pose, output: str, reason: str, cycles: int, restarted: bool = False) -> PoseOutcome:
        from peripherals import kinematics

        message = ""
        for line in reversed(output.split("\n")):
            text = line.strip()
            if text and not text.startswith(PROMPT) and text != "WAIT":
                message = text
                break
        if reason == "limit":
            message = f"(still running after {cycles} cycles) " + message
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
        return PoseOutcome(pose, output, message, rep, [float(x) for x in ref], ref_counts, reached, note,
                           cycles, restarted)
