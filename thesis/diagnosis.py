"""Why the legs do not hold the commanded pose after a reply: short reasons for a person.

The reasons come from comparing what the boards hold with the listing model
(`thesis.listing_model`: what the listing computes and pokes, defects included)
and with the thesis's own mathematics (`peripherals.kinematics`). The defects
are numbered as in thesis/programs/appendix_a.md.
"""
from __future__ import annotations

import numpy as np

from peripherals import kinematics
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN
from thesis import listing_model

COUNT_IN = 1 / 32               # one count of a leg


def reasons(outcome) -> list[str]:
    """The reasons, most telling first; [] when every leg is within a count of the reference."""
    rep = outcome.report
    lengths = np.asarray(rep["lengths_in"], float)
    reference = np.asarray(outcome.reference_in, float)
    out: list[str] = []
    if outcome.stopped:
        out.append("the run was stopped while the legs moved")
    message = outcome.message
    if listing_model.MESSAGE_INFEASIBLE in message:
        out.append(_infeasible(outcome))
    elif listing_model.MESSAGE_FC in message:
        out.append("?FC ERROR IN 520: N = 256 or 320 sent to PA (defect 4)")
    if outcome.listing == "printed":
        out.extend(_printed_defects(outcome))
    if not out and np.max(np.abs(lengths - reference)) > COUNT_IN:
        worst = int(np.argmax(np.abs(lengths - reference)))
        off = lengths[worst] - reference[worst]
        out.append(f"leg {worst} ({kinematics.LEG_NAMES[worst]}) is {off:+.2f} in off its reference length")
    return out


def _infeasible(outcome) -> str:
    """Which leg the program found out of range (as it computed it), and what it had loaded before."""
    before = outcome.registers_before if outcome.registers_before is not None else [0] * 6
    model = listing_model.run_listing(tuple(outcome.pose), outcome.listing, before)
    k = len(model.counts) - 1
    length = model.counts[k] / 32
    text = (f"infeasible: leg {k} ({kinematics.LEG_NAMES[k]}) would be {length:.2f} in, "
            f"outside {MIN_LENGTH_IN:g}..{MAX_LENGTH_IN:g} in")
    loaded = [j for j, _ in model.loads]
    if loaded:
        names = ", ".join(kinematics.LEG_NAMES[j] for j in loaded)
        return text + f"; {names} loaded before it, and moved (defect 6)"
    return text + "; nothing loaded, the legs stay"


def _printed_defects(outcome) -> list[str]:
    pose = np.asarray(outcome.pose, float)
    before = outcome.registers_before if outcome.registers_before is not None else outcome.report["registers"]
    model = listing_model.run_listing(tuple(pose), "printed", before)
    out = []
    if model.message != listing_model.MESSAGE_DONE:
        return out
    out.append("Ad (leg 5) never loaded: line 910 stops at K = 4 (defect 3)")
    meant = model.counts[0] - listing_model.LOW
    if model.registers[0] != meant:
        out.append(f"Fc (leg 0) reloaded with {model.registers[0]} (meant {meant}) by line 930's "
                   "POKE 40960,0 (defect 5)")
    computed = listing_model.listing_lengths(pose, "printed")[:5]
    wrong = float(np.max(np.abs(computed - kinematics.leg_lengths(pose)[:5])))
    if wrong > COUNT_IN:
        out.append(f"lengths computed up to {wrong:.2f} in off by lines 265, 270, 310 (defects 7, 1, 2)")
    return out


def headline(outcome) -> str:
    """One line: the pose is reached, or why not."""
    found = reasons(outcome)
    reached = outcome.reached_pose
    if not found and reached is not None:
        return (f"pose reached within {reached.distance_in:.3f} in and {reached.angle_deg:.2f} deg")
    lead = "no pose reached" if reached is None else (
        f"pose off by {reached.distance_in:.2f} in and {reached.angle_deg:.1f} deg")
    return lead + (": " + "; ".join(found) if found else "")
