"""Sweep figures for docs/sweep.md: wall time, poses per second per core, scaling from 1 to 2 workers.

    python benchmarks/sweep.py [--out DIR] [--random 10000] [--scaling 120] [--skip x0,random,scaling]

1. The X=0 plane of Chapter VI at 1-inch steps (Y -16..16, Z 11..28: 594 points), both listings,
   on a process per core, with the outcome counts.
2. Scaling: the same random poses on 1 and on 2 local worker processes, and on a Dask
   LocalCluster of 2 workers.
3. A random sweep of N runs (default 10,000): N/2 random poses in the Chapter VI volume, each
   through both listings, on a process per core.
Each measurement writes a fresh table (and the X=0 figure) into DIR.
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from collections import Counter
from pathlib import Path

from thesis import sweep_poses
from thesis.sweep import SweepSettings
from thesis.sweep_runner import DaskBackend, LocalBackend, Progress, pending_tasks, run_tasks
from thesis.sweep_table import SweepTable, read_rows

LISTINGS = ("printed", "corrected")


def measure(name: str, poses, listings, backend, out_dir: Path, settings=SweepSettings(), batch=None,
            keep=False, budget=None):
    """Run the poses not yet in DIR/NAME.csv (a fresh table unless keep) and report the rate."""
    path = out_dir / f"{name}.csv"
    for old in (path, path.with_suffix(".png")):
        if old.exists() and not keep:
            old.unlink()
    table = SweepTable(str(path), settings)
    before = len(table.done)
    tasks = pending_tasks(poses, listings, table.done, batch, backend.workers)
    runs = sum(len(t.poses) for t in tasks)
    progress = Progress(runs, sys.stderr.isatty(), name)
    started = time.perf_counter()
    try:
        run_tasks(tasks, settings, backend, table, progress, stop_after=budget)
    finally:
        progress.close()
        table.close()
    wall = time.perf_counter() - started
    done = len(table.done) - before
    all_rows = read_rows(path)
    rows = all_rows[before:]
    busy = sum(r["seconds"] for r in rows)
    cpu = sum(r["cpu_seconds"] for r in rows)
    if done < runs:
        print(f"  ({name}: stopped after the {budget:g} s budget: {done} of {runs} runs)", flush=True)
    runs = done
    result = {"name": name, "runs": runs, "tasks": len(tasks), "workers": backend.workers, "wall": wall,
              "per_s": runs / wall, "per_s_core": runs / wall / backend.workers, "all_rows": all_rows,
              "pose_s": busy / max(1, len(rows)), "pose_cpu_s": cpu / max(1, len(rows)), "rows": rows,
              "path": path, "load": os.getloadavg()}
    print(f"- {name}: {runs} runs in {len(tasks)} tasks on {backend.name}: {wall:.1f} s wall, "
          f"{result['per_s']:.2f} poses/s, {result['per_s_core']:.2f} poses/s per worker; "
          f"a pose {result['pose_s']:.2f} s wall, {result['pose_cpu_s']:.2f} s CPU in its worker "
          f"(boot excluded); load average {result['load'][0]:.1f} at the end", flush=True)
    return result


def outcome_table(rows, listings) -> str:
    counts = {listing: Counter(r["outcome"] for r in rows if r["program"] == listing) for listing in listings}
    names = sorted({o for c in counts.values() for o in c})
    lines = ["| outcome | " + " | ".join(listings) + " |", "|---|" + "---|" * len(listings)]
    for name in names:
        lines.append(f"| {name} | " + " | ".join(str(counts[listing][name]) for listing in listings) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="sweep-benchmark",
                    help="folder for the tables (default sweep-benchmark)")
    ap.add_argument("--random", type=int, default=10_000, help="poses of the random sweep (default 10000)")
    ap.add_argument("--scaling", type=int, default=120, help="poses of the scaling runs (default 120)")
    ap.add_argument("--skip", default="", help="comma-separated: x0, scaling, random")
    ap.add_argument("--keep", action="store_true",
                    help="random sweep: resume the table in DIR (measure only the runs added now)")
    ap.add_argument("--budget", type=float, default=None, metavar="S",
                    help="random sweep: stop after S seconds and extrapolate to all N runs")
    args = ap.parse_args(argv)
    skip = {s.strip() for s in args.skip.split(",") if s.strip()}
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cores = os.cpu_count() or 1
    print(f"# aim65 sweep benchmark ({cores} cores)\n", flush=True)

    if "x0" not in skip:
        grid = sweep_poses.plane_grid("x=0", 1.0)
        backend = LocalBackend(cores)
        try:
            result = measure("x0-plane", grid.poses, LISTINGS, backend, out)
        finally:
            backend.close()
        from thesis.sweep_figure import draw_plane
        figure = str(result["path"].with_suffix(".png"))
        draw_plane(result["rows"], grid.plane, LISTINGS, (0.0, 0.0, 0.0), figure)
        print("\n" + outcome_table(result["rows"], LISTINGS) + "\n", flush=True)

    if "scaling" not in skip:
        half = args.scaling // 2
        poses = sweep_poses.random_poses(half, seed=7).poses
        results = []
        for name, make in (("scaling-1-process", lambda: LocalBackend(1)),
                           ("scaling-2-processes", lambda: LocalBackend(2)),
                           ("scaling-dask-2-workers", lambda: DaskBackend(workers=2))):
            backend = make()
            try:
                results.append(measure(name, poses, LISTINGS, backend, out, batch=10))
            finally:
                backend.close()
        one = results[0]["wall"]
        for r in results[1:]:
            print(f"  - {r['name']}: {one / r['wall']:.2f}x the single process", flush=True)
        print(flush=True)

    if "random" not in skip and args.random > 0:
        # N runs in all: N/2 random poses, each through both listings
        poses = sweep_poses.random_poses(args.random // 2, seed=sweep_poses.DEFAULT_SEED).poses
        backend = LocalBackend(cores)
        try:
            result = measure("random", poses, LISTINGS, backend, out, keep=args.keep, budget=args.budget)
        finally:
            backend.close(cancel=True)
        total = 2 * len(poses)
        in_table = len(result["all_rows"])
        print(f"  ({result['wall'] / 3600:.2f} h for {result['runs']} runs; {in_table} of {total} in the "
              f"table; all {total} at this rate: {total / result['per_s'] / 3600:.2f} h)", flush=True)
        print("\n" + outcome_table(result["all_rows"], LISTINGS), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
