"""`aim65 workspace`: planar sections of the platform's range of motion (issue 7,
Chapter VI / Appendix B). Text grid with '+', --json, --png FILE, --all."""
from __future__ import annotations

import json
import sys

from thesis import workspace as ws
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN

PLOT_INSTALL = "pip install matplotlib  (or: pip install -e '.[plot]' in the project)"


def _fail(message: str) -> int:
    print(f"aim65 workspace: {message}", file=sys.stderr)
    return 2


def _angles(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(p) for p in text.split(",") if p.strip())
    except ValueError:
        raise ValueError(f"bad --angles {text!r}: want comma-separated degrees") from None
    if not values:
        raise ValueError("--angles: need at least one angle")
    return values


def run(args) -> int:
    try:
        planes = list(ws.THESIS_PLANES) if args.all else [args.plane]
        for plane in planes:
            ws.parse_plane(plane)
        h = ws.parse_range(args.h) if args.h else None
        v = ws.parse_range(args.v) if args.v else None
        angles = _angles(args.angles)
        low, high = args.min_length, args.max_length
        if not low < high:
            raise ValueError("--min-length must be below --max-length")
    except ValueError as error:
        return _fail(str(error))
    if args.png:
        from cli.options import UsageError, check_output_path
        try:
            check_output_path(args.png, "--png")
        except UsageError as error:
            return _fail(str(error))
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            return _fail(f"--png needs matplotlib, which is not installed: {PLOT_INSTALL}")
    sections = []
    for plane in planes:
        # With --all the default grid of each plane applies unless --h/--v are given.
        sections.append(ws.section(plane, h, v, angles, low, high))
    if args.json:
        data = [s.to_dict() for s in sections]
        print(json.dumps(data if args.all else data[0]))
    elif not args.png or args.text:
        print("\n\n".join(s.text() for s in sections))
    if args.png:
        ws.draw_png(sections, args.png)
        if not args.json:
            print(f"wrote {args.png}", file=sys.stderr)
    return 0


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "workspace", help="planar sections of the platform's range of motion (Figures 6-3..6-8)",
        description="A point (X0, Y0, Z0) is feasible when some Euler triple from the angle set puts "
                    "all six leg lengths within the limits (Appendix B).")
    parser.add_argument("--plane", default="x=0", metavar="AXIS=VALUE",
                        help="the section: x=0, x=5, y=0, y=5, z=16, z=13.5 or any AXIS=VALUE (default x=0)")
    parser.add_argument("--h", metavar="FROM:TO:STEP",
                        help="horizontal grid, e.g. --h=-8:8:0.5 (default -16:16:0.25; X for z sections)")
    parser.add_argument("--v", metavar="FROM:TO:STEP",
                        help="vertical grid (default Z 11:28:0.5; Y -16:16:0.25 for z sections)")
    parser.add_argument("--angles", default=",".join(f"{a:g}" for a in ws.ANGLES_DEG), metavar="DEG,...",
                        help="the angle set each Euler angle is taken from (default -30,-15,0,15,30)")
    parser.add_argument("--min-length", type=float, default=MIN_LENGTH_IN, metavar="IN",
                        help=f"shortest leg (default {MIN_LENGTH_IN})")
    parser.add_argument("--max-length", type=float, default=MAX_LENGTH_IN, metavar="IN",
                        help=f"longest leg (default {MAX_LENGTH_IN})")
    parser.add_argument("--all", action="store_true",
                        help="the six sections of Figures 6-3..6-8 (with --png: in one picture)")
    parser.add_argument("--json", action="store_true",
                        help="print the axes and the boolean grid as JSON (a list with --all)")
    parser.add_argument("--png", metavar="FILE",
                        help=f"draw the section(s) (needs matplotlib: {PLOT_INSTALL})")
    parser.add_argument("--text", action="store_true", help="print the text grid also when drawing a PNG")
    parser.set_defaults(run=run)
