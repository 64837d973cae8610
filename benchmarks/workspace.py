"""Time one full default workspace section: the vectorised numpy code against the
plain per-point loop (the HP 9825 program's order of work), and their ratio.

    .venv/bin/python benchmarks/workspace.py [--plane x=0] [--repeat 3]
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from thesis import workspace as ws


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plane", default="x=0")
    parser.add_argument("--repeat", type=int, default=3, help="best of N for the vectorised run")
    args = parser.parse_args()

    best = float("inf")
    for _ in range(args.repeat):
        began = time.perf_counter()
        section = ws.section(args.plane)
        best = min(best, time.perf_counter() - began)

    axis, value = ws.parse_plane(args.plane)
    began = time.perf_counter()
    loop = np.zeros_like(section.feasible)
    for i, vertical in enumerate(section.v):
        for j, horizontal in enumerate(section.h):
            point = {axis: value, section.h_axis: horizontal, section.v_axis: vertical}
            loop[i, j] = ws.feasible_reference(point["x"], point["y"], point["z"])
    plain = time.perf_counter() - began

    same = bool(np.array_equal(loop, section.feasible))
    print(f"section {section.name}: {section.feasible.size} points x {len(section.angles_deg) ** 3} "
          f"Euler triples, {int(section.feasible.sum())} feasible")
    print(f"vectorised  {best:8.3f} s  (best of {args.repeat})")
    print(f"plain loop  {plain:8.3f} s")
    print(f"ratio       {plain / best:8.1f} x   results identical: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
