"""Fidelity figures for docs/fidelity.md: the emulated Appendix A against the models.

    python benchmarks/fidelity.py [--poses N]

Prints (as Markdown) the agreement of the emulated runs with the listing model
and the reference inverse kinematics, and one demonstration pose per historical
defect with where each leg really ends, in inches, next to where the thesis's
mathematics puts it.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from thesis.fidelity import FAST_PPS, compare, special_poses, vertical_pose_for, workspace_poses
from peripherals.kinematics import LEG_NAMES
from thesis.session import ThesisRun
from peripherals import kinematics

DEMOS = [
    ("1. line 270 adds Y0 for X0: X0 is ignored, Y0 counts twice", (3.0, 0.0, 20.0, 0.0, 0.0, 0.0)),
    ("2. line 310 subtracts Z2 for Y2 (with 7, the DATA order, hidden at zero angles)",
     (0.0, 0.0, 20.0, 0.0, 0.0, 20.0)),
    ("3. leg 6 (K = 5, Ad) is never computed or loaded", (0.0, 0.0, 22.0, 0.0, 0.0, 0.0)),
    ("4. N = 256 falls into the 0-255 branch: ?FC in line 520", None),
    ("5. line 930 re-selects controller 0: register 0 gets leg 5's low byte", (0, 0, 22.6, 0, 0, 0)),
    ("6. a later leg infeasible: earlier legs already loaded", (0.0, 2.0, 23.0, 0.0, 0.0, 0.0)),
    ("7. DATA gives the base point as the moving one", (0.0, 0.0, 20.0, 10.0, 10.0, 0.0)),
]


def demo_table(title: str, pose) -> str:
    rows = [f"**{title}** - pose `{','.join(f'{v:g}' for v in pose)}`", "",
            "| leg | printed: register | printed: length in | corrected: length in | reference in |",
            "|---|---|---|---|---|"]
    outcome = {}
    for listing in ("printed", "corrected"):
        run = ThesisRun(listing, pps=FAST_PPS)
        run.start()
        outcome[listing] = run.pose(pose)
    ref = kinematics.leg_lengths(np.array(pose))
    p, c = outcome["printed"], outcome["corrected"]
    for k in range(6):
        rows.append(f"| {k} {LEG_NAMES[k]} | {p.report['registers'][k]} | {p.report['lengths_in'][k]:.4f} | "
                    f"{c.report['lengths_in'][k]:.4f} | {ref[k]:.4f} |")
    reached = ", ".join(f"{v:.2f}" for v in p.reached) if p.reached else p.reached_note
    rows += ["", f"printed program: `{p.message}`; the platform ends at ({reached}); "
             f"corrected: `{c.message}`.", ""]
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=150, help="random workspace poses per listing")
    args = ap.parse_args(argv)
    print("## Agreement\n")
    for listing in ("printed", "corrected"):
        t0 = time.time()
        run = ThesisRun(listing, pps=FAST_PPS)
        run.start()
        poses = special_poses(listing) + [tuple(p) for p in workspace_poses(args.poses)]
        agree = compare(run, poses)
        print(f"- {agree.summary()} ({time.time() - t0:.0f} s)")
        for m in agree.mismatches[:10]:
            print(f"  - mismatch: {m}")
    print("\n## The defects, pose by pose\n")
    for title, pose in DEMOS:
        if pose is None:
            pose = vertical_pose_for("printed", 0, 256)
        print(demo_table(title, pose))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
