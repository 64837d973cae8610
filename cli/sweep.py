"""`aim65 sweep`: the Appendix A program over many poses, a table row per pose and a figure.

    aim65 sweep --plane x=0 --step 1 --out x0.csv        the X=0 plane of Chapter VI, both listings
    aim65 sweep --random 5000 --seed 7 --out r.csv       5000 random poses x 2 listings
    aim65 sweep --box=-2:2,-2:2,18:22 --out box.csv      a grid in a box
    aim65 sweep --poses FILE --program printed           six numbers a line
    ... --workers 2                                       a Dask LocalCluster of 2 workers
    ... --scheduler tcp://HOST:8786                       an existing Dask cluster

Running the same command again resumes: poses already in the table are not run.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

from cli.options import UsageError

PROGRAMS = {"printed": ("printed",), "corrected": ("corrected",), "both": ("printed", "corrected")}


def _positive_int(text: str) -> int:
    import argparse
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, not {value}")
    return value


def _number(text: str) -> float:
    import argparse
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def register(subparsers) -> None:
    import argparse

    from cli.options import cycles
    from thesis.fidelity import FAST_PPS
    from thesis.sweep import OUTCOME_MEANING

    epilog = "outcomes:\n" + "\n".join(f"  {name:<14}{text}" for name, text in OUTCOME_MEANING.items())
    p = subparsers.add_parser("sweep", help="run Appendix A over a grid, box, random set or file of poses",
                              description=__doc__, epilog=epilog,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    which = p.add_argument_group("poses (one of; default --plane x=0)")
    which.add_argument("--plane", metavar="AXIS=VALUE",
                       help="a Chapter VI plane (x=0, x=5, y=0, y=5, z=16, z=13.5 or any): "
                            "its grid at --step")
    which.add_argument("--box", metavar="XMIN:XMAX,YMIN:YMAX,ZMIN:ZMAX",
                       help="a grid in a box at --step (with --random: where random origins lie)")
    which.add_argument("--random", type=_positive_int, metavar="N",
                       help="N random poses: origin in the Chapter VI volume (or --box), angles -30..30")
    which.add_argument("--poses", metavar="FILE", help="a file of poses, X0,Y0,Z0,A,B,G a line")
    p.add_argument("--step", type=_number, default=1.0, metavar="IN", help="grid step in inches (default 1)")
    p.add_argument("--h", metavar="FROM:TO", help="plane grid: horizontal range (default -16:16)")
    p.add_argument("--v", metavar="FROM:TO", help="plane grid: vertical range (default Z 11:28, Y -16:16)")
    p.add_argument("--orientation", default="0,0,0", metavar="A,B,G",
                   help="Euler angles of every grid pose, degrees (default 0,0,0)")
    p.add_argument("--seed", type=int, default=None, metavar="S", help="--random: the seed (default 1983)")
    p.add_argument("--program", choices=tuple(PROGRAMS), default="both",
                   help="the listing as printed, the corrected one, or both (default)")
    p.add_argument("--out", default="sweep.csv", metavar="FILE.csv",
                   help="the table (default sweep.csv); an existing one is resumed")
    p.add_argument("--png", metavar="FILE", help="the figure (default: the table's name with .png)")
    p.add_argument("--no-figure", action="store_true", help="no figure")
    p.add_argument("--no-parquet", action="store_true", help="no Parquet copy of the table")
    p.add_argument("--pps", type=_number, default=FAST_PPS, metavar="TURNS",
                   help=f"motor speed, turns per second (default {FAST_PPS:g}: fast; "
                        "registers and messages do not depend on it)")
    p.add_argument("--max-cycles", type=cycles, default=0, metavar="N",
                   help="cycle limit of one pose (default 20 M plus two full strokes at --pps)")
    p.add_argument("--engine", choices=("translate", "step"), default="translate", help="the CPU engine")
    p.add_argument("--printer", action="store_true",
                   help="keep the printer echoing the program's output (twice as slow; same results)")
    run = p.add_argument_group("where it runs (default: a process per core)")
    run.add_argument("--jobs", type=_positive_int, metavar="N",
                     help="local worker processes (default: one per core)")
    run.add_argument("--workers", type=_positive_int, metavar="N", help="a Dask LocalCluster of N workers")
    run.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="an existing Dask scheduler")
    run.add_argument("--batch", type=_positive_int, metavar="N",
                     help="poses per task, one machine booted per task (default up to 40)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run_sweep)


def _range2(text: str, name: str) -> tuple[float, float]:
    parts = text.split(":")
    try:
        low, high = (float(x) for x in parts)
    except ValueError:
        raise ValueError(f"bad --{name} {text!r}: want FROM:TO") from None
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise ValueError(f"bad --{name} {text!r}: want finite FROM <= TO")
    return low, high


def pose_set(args):
    """The poses the options name (ValueError with one line for bad input)."""
    from thesis import sweep_poses as sp

    chosen = [name for name in ("plane", "random", "poses") if getattr(args, name) is not None]
    if len(chosen) > 1:
        both = " and ".join("--" + c for c in chosen)
        raise ValueError(f"choose one of --plane, --random, --poses (not {both})")
    if args.poses is not None and args.box is not None:
        raise ValueError("--box makes a grid or bounds --random: not with --poses")
    if args.plane is not None and args.box is not None:
        raise ValueError("--box and --plane are two grids: choose one")
    if (args.h or args.v) and (args.box is not None or args.random or args.poses):
        raise ValueError("--h and --v shape a plane grid only")
    if args.seed is not None and not args.random:
        raise ValueError("--seed goes with --random")
    orientation = sp.parse_orientation(args.orientation)
    if args.random:
        box = sp.parse_box(args.box) if args.box else sp.CHAPTER_VI_BOX
        return sp.random_poses(args.random, sp.DEFAULT_SEED if args.seed is None else args.seed, box)
    if args.poses is not None:
        return sp.read_pose_file(args.poses)
    if args.box is not None:
        return sp.box_grid(sp.parse_box(args.box), args.step, orientation)
    h = _range2(args.h, "h") if args.h else None
    v = _range2(args.v, "v") if args.v else None
    return sp.plane_grid(args.plane or "x=0", args.step, orientation, h, v)


def _backend(args):
    from thesis.sweep_runner import DaskBackend, LocalBackend
    if args.scheduler or args.workers:
        return DaskBackend(args.scheduler, args.workers)
    return LocalBackend(args.jobs)


def _check_figure_path(path: Path) -> None:
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise UsageError(f"no folder {folder} for the figure {path}")
    if path.is_dir():
        raise UsageError(f"{path} is a folder, not a figure file")


def run_sweep(args) -> int:
    from thesis.sweep import SweepSettings, pose_key
    from thesis.sweep_runner import Progress, WorkerLost, pending_tasks, run_tasks
    from thesis.sweep_table import SweepTable, TableError, check_output_path, read_rows, write_parquet

    try:
        poses = pose_set(args)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if not args.pps > 0:
        raise UsageError(f"--pps must be positive, not {args.pps:g}")
    if args.scheduler and args.workers:
        raise UsageError("--scheduler uses that cluster's workers: not with --workers")
    if args.jobs and (args.scheduler or args.workers):
        raise UsageError("--jobs is for local processes; Dask has --workers or --scheduler")
    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise UsageError(f"--scheduler wants an address like tcp://HOST:PORT, not {args.scheduler!r}")
    listings = PROGRAMS[args.program]
    settings = SweepSettings(pps=float(args.pps), max_cycles=args.max_cycles, engine=args.engine,
                             printer=args.printer)
    try:
        out = check_output_path(args.out)
    except TableError as exc:
        raise UsageError(str(exc)) from None
    figure = None if args.no_figure else Path(args.png) if args.png else out.with_suffix(".png")
    if figure is not None:
        _check_figure_path(figure)
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise UsageError("the figure needs matplotlib (pip install -e '.[sweep]'), "
                             "or give --no-figure") from None
        if figure.resolve() == out.resolve():
            raise UsageError("--png and --out name the same file")
    try:
        table = SweepTable(str(out), settings)
    except TableError as exc:
        raise UsageError(str(exc)) from None

    keys = {pose_key(listing, p) for listing in listings for p in poses.poses}
    already = len(keys & table.done)
    err = sys.stderr
    backend = None
    started = time.perf_counter()
    added = 0
    status = 0
    try:
        print(f"aim65 sweep: {poses.description}; {', '.join(listings)} listing"
              f"{'s' if len(listings) > 1 else ''}: {len(keys)} runs, {already} already in {out}", file=err)
        if len(keys) > already:
            backend = _backend(args)
            tasks = pending_tasks(poses.poses, listings, table.done, args.batch, backend.workers)
            runs = sum(len(t.poses) for t in tasks)
            print(f"aim65 sweep: {runs} runs in {len(tasks)} tasks on {backend.name}", file=err)
            progress = Progress(sum(len(t.poses) for t in tasks), not args.no_progress)
            try:
                added = run_tasks(tasks, settings, backend, table, progress)
            finally:
                progress.close()
    except KeyboardInterrupt:
        print(f"\naim65 sweep: interrupted; {len(table.done)} rows in {out}: run the same command to resume",
              file=err)
        status = 130
    except WorkerLost as exc:
        print(f"aim65 sweep: {exc}; {len(table.done)} rows in {out}: run the same command to resume",
              file=err)
        status = 1
    finally:
        table.close()
        if backend is not None:
            backend.close(cancel=status != 0)
    if status:
        return status
    seconds = time.perf_counter() - started
    if added:
        print(f"aim65 sweep: {added} runs in {seconds:.1f} s ({added / seconds:.2f} poses/s)", file=err)
    rows = [r for r in read_rows(out) if (r["program"], r["typed"]) in keys]
    counts = {}
    for r in rows:
        counts.setdefault(r["program"], {}).setdefault(r["outcome"], 0)
        counts[r["program"]][r["outcome"]] += 1
    for listing in listings:
        text = ", ".join(f"{o} {n}" for o, n in sorted(counts.get(listing, {}).items()))
        print(f"{listing}: {text}")
    print(f"table: {out}")
    if not args.no_parquet:
        parquet = out.with_suffix(".parquet")
        if write_parquet(out, parquet):
            print(f"parquet: {parquet}")
    if figure is not None:
        from thesis.sweep_figure import draw_counts, draw_plane
        if poses.plane is not None:
            orientation = tuple(float(a) for a in poses.poses[0, 3:])
            draw_plane(rows, poses.plane, listings, orientation, str(figure))
        else:
            draw_counts(rows, listings, poses.description, str(figure))
        print(f"figure: {figure}")
    return 0
