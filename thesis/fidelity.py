"""Fidelity of the emulated thesis program: pose sets, and the comparison with the models.

For every pose typed into the emulated program (real 6502 BASIC, real VIA, real
boards) we compare what the controller registers end up holding with what the
listing model (`thesis.listing_model`) says that listing commands, and, for
the corrected listing, the counters after the movement with the thesis's own
inverse kinematics (`peripherals.kinematics`). Used by tests/test_fidelity.py and
benchmarks/fidelity.py (which prints the figures quoted in docs/fidelity.md).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from peripherals import kinematics
from thesis import listing_model

FAST_PPS = 100_000.0        # turns per second: the WAIT loop ends within a few ms of emulated time
BOUNDARY_IN = 1e-5           # a reference length this close to a count boundary may round either way


def workspace_poses(n: int, seed: int = 1983) -> np.ndarray:
    """n poses spread through the working volume (inches, degrees)."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), rng.uniform(16.5, 24.5, n),
                            rng.uniform(-20, 20, n), rng.uniform(-15, 15, n), rng.uniform(-20, 20, n)])


def vertical_pose_for(listing: str, leg: int, n: int) -> tuple:
    """A pure vertical translation at which the listing computes N(leg) = n (mid-count)."""
    c = float(listing_model.listing_lengths(np.array([0, 0, 0, 0, 0, 0.0]), listing)[leg]) ** 2
    target = (listing_model.LOW + n + 0.5) / 32
    z = float(np.sqrt(target * target - c))
    pose = (0.0, 0.0, round(z, 6), 0.0, 0.0, 0.0)
    assert int(listing_model.listing_counts(np.array(pose), listing)[leg]) - listing_model.LOW == n
    return pose


def special_poses(listing: str) -> list[tuple]:
    """The edge cases: N = 0, 255, 256, 320, PB6 poses, infeasible ones after loaded legs."""
    poses = [(0.0, 0.0, 20.0, 0.0, 0.0, 0.0)]
    for n in (0, 255, 256, 320, 300, 257, 1):
        poses.append(vertical_pose_for(listing, 0, n))
        poses.append((0.0, 0.0, 20.0, 0.0, 0.0, 0.0))       # load all legs again in between
    poses += [(0.0, 0.0, 30.0, 0.0, 0.0, 0.0),                 # every leg too long: nothing loads
              (0.0, 0.0, 22.0, 0.0, 0.0, 0.0),
              (0.2, -4.6, 21.9, 16.6, 6.8, 25.0),               # corrected: legs 0-2 load, leg 3 too long
              (0.0, 2.0, 23.0, 0.0, 0.0, 0.0),                  # printed: legs 0-3 load, leg 4 too long
              (0.0, 0.0, 14.0, 0.0, 0.0, 0.0),                  # too short
              (0.0, 0.0, 24.0, 10.0, 0.0, 0.0)]
    return poses


@dataclass
class Agreement:
    listing: str
    poses: int = 0
    register_matches: int = 0
    message_matches: int = 0
    counters_checked: int = 0            # corrected listing, complete moves: legs compared with the reference
    counter_matches: int = 0
    near_boundary: int = 0               # legs excluded from the reference comparison
    mismatches: list = field(default_factory=list)

    def summary(self) -> str:
        text = (f"{self.listing}: {self.poses} poses, registers equal to the listing model in "
                f"{self.register_matches}, messages equal in {self.message_matches}")
        if self.counters_checked:
            text += (f"; counters equal to INT(32 L) - 496 of the reference IK for {self.counter_matches} "
                     f"of {self.counters_checked} legs ({self.near_boundary} legs within {BOUNDARY_IN:g} in "
                     f"of a count boundary left out)")
        return text


def compare(session, poses, registers=None) -> Agreement:
    """Type each pose into a started ThesisRun and compare with the models."""
    agree = Agreement(session.listing)
    regs = list(registers) if registers is not None else list(session.robot.report()["registers"])
    for pose in poses:
        pose = tuple(float(v) for v in pose)
        model = listing_model.run_listing(pose, session.listing, regs)
        outcome = session.pose(pose)
        got = list(outcome.report["registers"])
        agree.poses += 1
        ok_regs = got == model.registers
        ok_msg = outcome.message == model.message
        agree.register_matches += ok_regs
        agree.message_matches += ok_msg
        if not (ok_regs and ok_msg):
            agree.mismatches.append((pose, model.registers, got, model.message, outcome.message))
        if session.listing == "corrected" and model.message == listing_model.MESSAGE_DONE:
            ref = kinematics.leg_lengths(np.array(pose))
            ref_counts = kinematics.leg_counts(ref)
            for k in range(6):
                x = 32 * ref[k]
                if abs(x - round(x)) < 32 * BOUNDARY_IN:
                    agree.near_boundary += 1
                    continue
                agree.counters_checked += 1
                if outcome.report["counters"][k] == int(ref_counts[k]):
                    agree.counter_matches += 1
                else:
                    agree.mismatches.append((pose, k, "counter", int(ref_counts[k]),
                                             outcome.report["counters"][k]))
        regs = got
    return agree
