"""One sweep task: Appendix A typed a batch of poses on one booted machine, a table row per pose.

Booting the AIM-65 and loading the listing cost about as much as two poses, so a
task boots one machine and types every pose of its batch at the program's
prompt. So that a row depends only on its pose (not on the batch, the order or
the worker), each pose starts with the robot as at power-up: before every pose
the six boards are put back to their power-up state (legs at 15.5 in, counters
and registers 0). Before RUN the sweep sets
port B of the user VIA to outputs with nothing selected (what lines 500-510 do
for each leg), so the first pose of a batch sees the VIA as every later one does
and its trace of register loads has no extra load from the DDRB write.

Motor speed: fast motors by default (`FAST_PPS`). The program loads the
registers before it looks at PB4, and its arithmetic and its decisions never
depend on time, so the registers, the counters after the move, the final
lengths and the message are the same at any speed; only the number of WAIT
lines and the cycles change (tests/test_sweep.py checks poses at two speeds).
The same holds for the printer: by default the sweep turns the printer echo
off before RUN (PRIFLG = 0, as CTRL-PRINT does), which halves the time of a
pose (the ROM waits for the print head line by line); `printer=True` keeps it.

A pose that raises inside the emulator is recorded as `crashed`, one that is
still running after the cycle limit as `cycle_limit`; either way the machine is
dropped and the next pose of the batch boots a new one.
"""
from __future__ import annotations

import time
import traceback
from dataclasses import asdict, dataclass

import numpy as np

from peripherals import kinematics
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN
from peripherals.robot import LEGS, RobotOptions, cycles_per_turn
from thesis import listing_model
from thesis.fidelity import FAST_PPS
from thesis.session import PROMPT, ThesisRun, basic_number

LISTINGS = ("printed", "corrected")
BASE_CYCLES = 20_000_000      # a pose's arithmetic and typing take under 6 M cycles
STILL_RUNNING = "(still running"
# Typed before RUN: the user VIA's port B as outputs (PB4 input) selecting 7 = no controller,
# and (unless the settings keep it) the printer echo off, as CTRL-PRINT turns it off: PRIFLG = 0.
VIA_SETUP = "POKE 40962,239:POKE 40960,7"
PRINTER_OFF = ":POKE 42001,0"

# How a run ended; the order is the legend's.
OUTCOMES = ("reached", "wrong_lengths", "infeasible", "unreachable", "fc_error", "error",
            "crashed", "cycle_limit")
OUTCOME_MEANING = {
    "reached": "MOVEMENT COMPLETE, every counter within one count of the reference IK",
    "wrong_lengths": "MOVEMENT COMPLETE, a leg more than one count off the reference IK "
                     "(or the reference cannot reach the pose)",
    "infeasible": "INFEASIBLE SOLUTION, though the reference reaches the pose",
    "unreachable": "INFEASIBLE SOLUTION, and the reference cannot reach the pose at all "
                   "(a leg outside 15.5..25.5 in)",
    "fc_error": "?FC ERROR (N = 256 or 320 in the 0-255 branch)",
    "error": "the program stopped with another message",
    "crashed": "the emulator raised an exception",
    "cycle_limit": "still running after the cycle limit",
}
COUNT_TOLERANCE = 1


@dataclass(frozen=True)
class SweepSettings:
    """What every pose of a sweep shares (part of the table: a resumed sweep must match)."""

    pps: float = FAST_PPS
    max_cycles: int = 0              # 0: default_max_cycles(pps)
    engine: str = "translate"
    printer: bool = False            # the printer echoing the program's output (half the time of a pose)

    def cycle_limit(self) -> int:
        return self.max_cycles or default_max_cycles(self.pps)

    def as_dict(self) -> dict:
        return asdict(self)


def default_max_cycles(pps: float) -> int:
    """Room for the arithmetic plus twice a full stroke of 320 turns at this speed."""
    return BASE_CYCLES + 2 * 320 * cycles_per_turn(pps)


def pose_key(listing: str, pose) -> tuple[str, str]:
    """What identifies a row: the listing and the pose as typed at the prompt."""
    return listing, typed(pose)


def typed(pose) -> str:
    return ",".join(basic_number(float(v)) for v in pose)


class SweepSession(ThesisRun):
    """A booted machine with the listing at its prompt, typing one pose at a time from power-up."""

    def __init__(self, listing: str, settings: SweepSettings) -> None:
        from aim65.config import MachineConfig
        from basic.session import machine_with_basic

        self.settings = settings
        self.robot_options = RobotOptions(pps=settings.pps)
        machine = machine_with_basic(MachineConfig(peripherals=(self.robot_options,), engine=settings.engine))
        super().__init__(listing, machine=machine)
        self.loads: list = []
        self.robot.add_listener(self._heard)
        self.start()

    def start(self, dialogue: str = "\n\n", max_cycles: int = 50_000_000) -> str:
        """Boot, load the listing, set up the user VIA, RUN: what RUN printed."""
        from basic.session import boot_basic

        m = self.machine
        boot_basic(m, tuple(dialogue.split("\n")[:2]), self.source, max_cycles)
        m.type(VIA_SETUP + ("" if self.settings.printer else PRINTER_OFF) + "\n")
        if m.run(max_cycles) != "keywait":
            raise RuntimeError("the VIA set-up line did not finish")
        printed = self._run_program(max_cycles)
        if not self.running:
            raise RuntimeError(f"the program did not reach its prompt after RUN: {printed[-80:]!r}")
        return printed

    def _heard(self, kind: str, detail: dict, cycle: int) -> None:
        if kind == "load":
            self.loads.append((detail["leg"], detail["value"]))

    def sweep_pose(self, pose):
        """(PoseOutcome, the register loads during the pose), the robot at power-up before it."""
        options = self.robot_options
        self.robot.power_up(options.lengths_in, options.counters, options.registers)
        self.loads = []
        outcome = self.pose(tuple(float(v) for v in pose), max_cycles=self.settings.cycle_limit())
        return outcome, list(self.loads)

    def close(self) -> None:
        self.machine.close()


# -- rows ----------------------------------------------------------------------------------------

POSE_COLUMNS = ("x0", "y0", "z0", "alpha", "beta", "gamma")
LEG_COLUMNS = (("register", int), ("counter", int), ("length", float), ("reference", float), ("diff", float),
               ("reference_count", int))
# The table's columns and their types (the CSV is text; the Parquet copy and read_rows use these).
COLUMN_TYPES = dict(
    [("program", str), ("typed", str)] + [(c, float) for c in POSE_COLUMNS]
    + [("outcome", str), ("message", str), ("messages", str), ("waits", int), ("loads", str)]
    + [(f"{name}{k}", kind) for name, kind in LEG_COLUMNS for k in range(LEGS)]
    + [("reference_feasible", bool), ("max_count_error", int), ("max_diff_in", float)]
    + [(f"reached_{c}", float) for c in POSE_COLUMNS]
    + [("reached_distance_in", float), ("reached_angle_deg", float), ("cycles", int), ("seconds", float),
       ("cpu_seconds", float),
       ("restarted", bool), ("error", str), ("pps", float), ("max_cycles", int), ("engine", str),
       ("printer", bool)])
COLUMNS = tuple(COLUMN_TYPES)


def reference(pose) -> dict:
    """The reference IK of a pose: lengths, counts, whether every leg is within its stroke."""
    lengths = kinematics.leg_lengths(np.asarray(pose, float))
    feasible = bool(np.all((lengths >= MIN_LENGTH_IN) & (lengths <= MAX_LENGTH_IN)))
    counts = [int(c) for c in kinematics.leg_counts(lengths)]
    return {"lengths": [float(x) for x in lengths], "counts": counts, "feasible": feasible}


def classify(message: str, counters, ref: dict) -> str:
    if message.startswith(STILL_RUNNING):
        return "cycle_limit"
    if message == listing_model.MESSAGE_DONE:
        if ref["feasible"] and all(abs(c - r) <= COUNT_TOLERANCE for c, r in zip(counters, ref["counts"])):
            return "reached"
        return "wrong_lengths"
    if message == listing_model.MESSAGE_INFEASIBLE:
        return "infeasible" if ref["feasible"] else "unreachable"
    if message.startswith("?FC ERROR"):
        return "fc_error"
    return "error"


def _messages(output: str) -> tuple[str, int]:
    """What the program printed for the pose: (its lines joined by ' | ', the number of WAIT lines)."""
    lines = output.split("\n")[1:]                      # the first is the echo of the typed pose
    if lines and lines[-1].startswith(PROMPT):
        lines = lines[:-1]
    waits = sum(1 for line in lines if line.strip() == "WAIT")
    text = [line.strip() for line in lines if line.strip() and line.strip() != "WAIT"]
    return " | ".join(text), waits


def base_row(listing: str, pose, settings: SweepSettings) -> dict:
    row = dict.fromkeys(COLUMNS, "")
    row.update(program=listing, typed=typed(pose), **dict(zip(POSE_COLUMNS, (float(v) for v in pose))))
    row.update(settings.as_dict(), max_cycles=settings.cycle_limit())
    ref = reference(pose)
    row["reference_feasible"] = ref["feasible"]
    for k in range(LEGS):
        row[f"reference{k}"] = ref["lengths"][k]
        row[f"reference_count{k}"] = ref["counts"][k]
    return row


def outcome_row(listing: str, pose, settings: SweepSettings, outcome, loads, seconds: float,
                cpu_seconds: float = 0.0) -> dict:
    row = base_row(listing, pose, settings)
    ref = reference(pose)
    rep = outcome.report
    messages, waits = _messages(outcome.output)
    row.update(outcome=classify(outcome.message, rep["counters"], ref), message=outcome.message,
               messages=messages, waits=waits, loads=" ".join(f"{k}:{v}" for k, v in loads),
               cycles=outcome.cycles, seconds=round(seconds, 4), cpu_seconds=round(cpu_seconds, 4),
               restarted=outcome.restarted)
    diffs = []
    for k in range(LEGS):
        row[f"register{k}"] = rep["registers"][k]
        row[f"counter{k}"] = rep["counters"][k]
        row[f"length{k}"] = rep["lengths_in"][k]
        diffs.append(rep["lengths_in"][k] - ref["lengths"][k])
        row[f"diff{k}"] = diffs[-1]
    row["max_diff_in"] = max(abs(d) for d in diffs)
    row["max_count_error"] = max(abs(c - r) for c, r in zip(rep["counters"], ref["counts"]))
    if outcome.reached is not None:
        for name, value in zip(POSE_COLUMNS, outcome.reached):
            row[f"reached_{name}"] = value
        distance, angle = kinematics.pose_difference(outcome.reached, pose)
        row["reached_distance_in"], row["reached_angle_deg"] = distance, angle
    return row


def failure_row(listing: str, pose, settings: SweepSettings, error: str, seconds: float) -> dict:
    row = base_row(listing, pose, settings)
    row.update(outcome="crashed", error=error, seconds=round(seconds, 4))
    return row


def _error_text(exc: BaseException) -> str:
    last = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
    where = f" at {last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno}" if last else ""
    return f"{type(exc).__name__}: {exc}{where}"


def run_batch(listing: str, poses, settings: SweepSettings = SweepSettings(), session_factory=SweepSession):
    """Every pose of the batch on one machine (a new one after a crash or a cycle limit): the rows."""
    rows = []
    session = None
    boot_error = None
    for pose in poses:
        started = time.perf_counter()
        cpu = time.process_time()
        if boot_error is not None:
            rows.append(failure_row(listing, pose, settings, boot_error, 0.0))
            continue
        try:
            if session is None:
                session = session_factory(listing, settings)
                started = time.perf_counter()
                cpu = time.process_time()
        except Exception as exc:          # a machine that cannot boot: every pose of the batch says so
            boot_error = "boot: " + _error_text(exc)
            rows.append(failure_row(listing, pose, settings, boot_error, time.perf_counter() - started))
            continue
        try:
            outcome, loads = session.sweep_pose(pose)
        except Exception as exc:
            rows.append(failure_row(listing, pose, settings, _error_text(exc), time.perf_counter() - started))
            session = _drop(session)
            continue
        row = outcome_row(listing, pose, settings, outcome, loads, time.perf_counter() - started,
                          time.process_time() - cpu)
        rows.append(row)
        if row["outcome"] == "cycle_limit":
            session = _drop(session)      # the program is still in its WAIT loop
    _drop(session)
    return rows


def _drop(session) -> None:
    if session is not None:
        try:
            session.close()
        except Exception:
            pass
    return None
