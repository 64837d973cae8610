"""Fidelity: the emulated Appendix A program (real 6502 BASIC, VIA, boards) against the models.

Each listing runs in one BASIC session, pose after pose, as at the real keyboard.
Registers must equal what the listing model says the listing commands; for the
corrected listing, every counter must equal INT(32 x L) - 496 of the reference
inverse kinematics (Chapter III), except legs within 1e-5 in of a count boundary,
which are counted and reported.
"""
from __future__ import annotations

import pytest

from thesis.fidelity import FAST_PPS, compare, special_poses, workspace_poses
from thesis.session import ThesisRun
from peripherals import kinematics
from thesis import listing_model

RANDOM_POSES = 150


def started(listing: str) -> ThesisRun:
    run = ThesisRun(listing, pps=FAST_PPS)
    run.start()
    assert run.running, "the program should be waiting at its prompt"
    return run


@pytest.mark.parametrize("listing", ["printed", "corrected"])
def test_emulated_registers_equal_the_listing_model(listing):
    session = started(listing)
    poses = special_poses(listing) + [tuple(p) for p in workspace_poses(RANDOM_POSES)]
    agree = compare(session, poses)
    print(agree.summary())
    assert agree.poses == len(poses) >= 150
    assert agree.mismatches == []
    assert agree.register_matches == agree.message_matches == len(poses)
    if listing == "corrected":
        assert agree.counters_checked > 6 * 100
        assert agree.counter_matches == agree.counters_checked


def test_the_special_cases_do_what_the_defects_predict():
    session = started("printed")
    # N(0) = 256 falls into the 0-255 branch and line 520 fails
    from thesis.fidelity import vertical_pose_for
    out = session.pose(vertical_pose_for("printed", 0, 256))
    assert out.message == listing_model.MESSAGE_FC
    assert not session.running
    # the next pose restarts the program (RUN) and works
    out = session.pose((0, 0, 20, 0, 0, 0))
    assert out.restarted and out.message == listing_model.MESSAGE_DONE
    assert out.report["registers"] == [221, 221, 195, 195, 221, 0]
    # a pose needing PB6 for leg 1 lands 256 + the low byte in its register
    out = session.pose((0, 0, 22.6, 0, 0, 0))
    assert out.report["registers"] == [40, 296, 273, 273, 296, 0]
    assert out.report["counters"] == out.report["registers"]
    # infeasible: nothing new is loaded, the legs stay
    out = session.pose((0, 0, 30, 0, 0, 0))
    assert out.message == listing_model.MESSAGE_INFEASIBLE
    assert out.report["registers"] == [40, 296, 273, 273, 296, 0]


def test_corrected_listing_reaches_the_reference_pose():
    session = started("corrected")
    pose = (1.0, -0.5, 21.0, 5.0, -4.0, 3.0)
    out = session.pose(pose)
    assert out.message == listing_model.MESSAGE_DONE
    assert out.report["counters"] == out.reference_counts
    assert out.reached is not None
    distance, angle = kinematics.pose_difference(out.reached, pose)
    assert distance < 0.05          # inches: the counts are whole pulses of 1/32 in
    assert angle < 1.0              # degrees of rotation between the two orientations
