"""`aim65 ik X0 Y0 Z0 A B G [--json]`: the six reference leg lengths of a pose.

Reference = Table III-1's geometry with the Chapter III formulas (as Appendix B
uses them), not the Appendix A program's as-printed defects. Counts are what a
controller register would get: INT(32 x L) - 496.
"""
from __future__ import annotations

import json
import sys

from peripherals.kinematics import (LEG_NAMES, POSE_NAMES, PoseError, feasible_lengths, leg_counts,
                                    leg_lengths, parse_pose)
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN

def solve(pose: list[float]) -> dict:
    lengths = leg_lengths(pose)
    counts = leg_counts(lengths)
    inside = (lengths >= MIN_LENGTH_IN) & (lengths <= MAX_LENGTH_IN)
    return {
        "pose": dict(zip(POSE_NAMES, pose)),
        "legs": [{"k": k, "name": LEG_NAMES[k], "length_in": float(lengths[k]),
                  "counts": int(counts[k]), "within_limits": bool(inside[k])} for k in range(6)],
        "lengths_in": [float(x) for x in lengths],
        "counts": [int(x) for x in counts],
        "feasible": bool(feasible_lengths(lengths)),
    }


def format_text(result: dict) -> str:
    lines = ["pose " + " ".join(f"{k}={v:g}" for k, v in result["pose"].items()),
             " K leg  length_in  counts"]
    for leg in result["legs"]:
        mark = "" if leg["within_limits"] else f"  outside {MIN_LENGTH_IN}..{MAX_LENGTH_IN} in"
        lines.append(f" {leg['k']} {leg['name']:<3} {leg['length_in']:10.4f} {leg['counts']:7d}{mark}")
    lines.append("feasible" if result["feasible"] else "INFEASIBLE")
    return "\n".join(lines)


def run(args) -> int:
    try:
        pose = parse_pose(args.pose)
    except PoseError as error:
        print(f"aim65 ik: {error}", file=sys.stderr)
        return 2
    result = solve(pose)
    print(json.dumps(result, indent=2) if args.json else format_text(result))
    return 0


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "ik", help="the six leg lengths (inches and counts) of a platform pose",
        description="Inverse kinematics with Table III-1's geometry: leg lengths in inches "
                    "and counts INT(32 x L) - 496. Angles in degrees (z-x-z Euler).")
    parser.add_argument("pose", nargs="*", metavar="X0 Y0 Z0 A B G",
                        help="platform origin (inches) and Euler angles alpha beta gamma (degrees)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(run=run)
