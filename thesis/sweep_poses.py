"""The pose sets a sweep runs: a grid on a Chapter VI plane, a box, random poses, a file.

Every pose is six numbers X0, Y0, Z0 (inches), alpha, beta, gamma (degrees).
Grid and random poses are rounded to `DECIMALS` places, so what is typed at the
program's prompt is exactly the pose recorded in the table (and short to type:
BASIC's INPUT spends about 40,000 cycles on each digit).

A plane grid uses the ranges of the Chapter VI figures (`thesis.workspace`):
the horizontal axis -16..16 in, Z 11..28 in (Y -16..16 in for the Z planes),
at the given step, with one orientation for every point (default 0, 0, 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from peripherals.kinematics import PoseError, parse_pose
from thesis import workspace as ws

DECIMALS = 3
MAX_POSES = 1_000_000
MAX_MAGNITUDE = 1e6              # larger numbers make the reference IK meaningless
# The volume of the Chapter VI figures, and the span of its angle set.
CHAPTER_VI_BOX = ((-16.0, 16.0), (-16.0, 16.0), (11.0, 28.0))
ANGLE_SPAN_DEG = (-30.0, 30.0)
DEFAULT_SEED = 1983


@dataclass(frozen=True)
class PoseSet:
    """The poses, (n, 6), and what they are (the plane, for the figure)."""

    poses: np.ndarray
    description: str
    plane: tuple | None = None          # (axis, value) for a plane grid
    step: float | None = None


def _rounded(poses: np.ndarray) -> np.ndarray:
    out = np.round(np.asarray(poses, float), DECIMALS)
    out[out == 0] = 0.0                  # no -0
    return out


def _checked(poses: np.ndarray, description: str) -> np.ndarray:
    if len(poses) == 0:
        raise ValueError(f"{description}: no poses")
    if len(poses) > MAX_POSES:
        raise ValueError(f"{description}: {len(poses)} poses, more than {MAX_POSES:,}")
    return poses


def parse_orientation(text: str) -> tuple[float, float, float]:
    parts = [p for p in text.replace(",", " ").split() if p]
    if len(parts) != 3:
        raise ValueError(f"bad orientation {text!r}: want ALPHA,BETA,GAMMA in degrees")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise ValueError(f"bad orientation {text!r}: want three numbers (degrees)") from None
    if not all(math.isfinite(v) and abs(v) < MAX_MAGNITUDE for v in values):
        raise ValueError(f"bad orientation {text!r}: not finite numbers of a sensible size")
    return values


def _check_step(step: float) -> float:
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f"bad step {step:g}: want a positive number of inches")
    if round(step, DECIMALS) != step:
        raise ValueError(f"bad step {step:g}: at most {DECIMALS} decimals")
    return step


def plane_grid(plane: str, step: float = 1.0, orientation=(0.0, 0.0, 0.0), h=None, v=None) -> PoseSet:
    """Every point of the plane's grid (the Chapter VI ranges unless h/v = (from, to)), one orientation."""
    axis, value = ws.parse_plane(plane)
    _check_step(step)
    h_axis, v_axis = ws.SECTION_AXES[axis]
    h_range = h or ws.HORIZONTAL[:2]
    v_range = v or (ws.VERTICAL_Z[:2] if v_axis == "z" else ws.HORIZONTAL[:2])
    hs = ws.grid_axis(h_range[0], h_range[1], step)
    vs = ws.grid_axis(v_range[0], v_range[1], step)
    if len(hs) * len(vs) > MAX_POSES:
        raise ValueError(f"plane {plane} at step {step:g}: {len(hs) * len(vs):,} poses, "
                         f"more than {MAX_POSES:,}")
    vv, hh = np.meshgrid(vs, hs, indexing="ij")
    poses = np.zeros((vv.size, 6))
    poses[:, ws.AXES.index(axis)] = value
    poses[:, ws.AXES.index(h_axis)] = hh.ravel()
    poses[:, ws.AXES.index(v_axis)] = vv.ravel()
    poses[:, 3:] = orientation
    name = f"{axis.upper()}={value:g}"
    return PoseSet(_checked(_rounded(poses), f"plane {name}"),
                   f"plane {name} at {step:g} in, orientation {','.join(f'{a:g}' for a in orientation)}",
                   (axis, value), step)


def parse_box(text: str) -> tuple[tuple[float, float], ...]:
    """XMIN:XMAX,YMIN:YMAX,ZMIN:ZMAX (inches)."""
    parts = text.split(",")
    if len(parts) != 3:
        raise ValueError(f"bad box {text!r}: want XMIN:XMAX,YMIN:YMAX,ZMIN:ZMAX")
    box = []
    for name, part in zip("XYZ", parts):
        ends = part.split(":")
        try:
            low, high = (float(e) for e in ends)
        except ValueError:
            raise ValueError(f"bad box {text!r}: {name} wants MIN:MAX") from None
        if not (math.isfinite(low) and math.isfinite(high) and low <= high and
                max(abs(low), abs(high)) < MAX_MAGNITUDE):
            raise ValueError(f"bad box {text!r}: {name} wants finite MIN <= MAX")
        box.append((low, high))
    return tuple(box)


def box_grid(box, step: float = 1.0, orientation=(0.0, 0.0, 0.0)) -> PoseSet:
    _check_step(step)
    axes = [ws.grid_axis(low, high, step) for low, high in box]
    count = math.prod(len(a) for a in axes)
    if count > MAX_POSES:
        raise ValueError(f"box at step {step:g}: {count:,} poses, more than {MAX_POSES:,}")
    xx, yy, zz = np.meshgrid(*axes, indexing="ij")
    poses = np.zeros((xx.size, 6))
    poses[:, 0], poses[:, 1], poses[:, 2] = xx.ravel(), yy.ravel(), zz.ravel()
    poses[:, 3:] = orientation
    text = " x ".join(f"{a:g}..{b:g}" for a, b in box)
    return PoseSet(_checked(_rounded(poses), "box"), f"box {text} in at {step:g} in", None, step)


def random_poses(n: int, seed: int = DEFAULT_SEED, box=CHAPTER_VI_BOX, angles=ANGLE_SPAN_DEG) -> PoseSet:
    """n poses drawn uniformly: the origin in the box, each Euler angle in the span."""
    if not 0 < n <= MAX_POSES:
        raise ValueError(f"bad --random {n}: want 1..{MAX_POSES:,} poses")
    rng = np.random.default_rng(seed)
    columns = [rng.uniform(low, high, n) for low, high in box]
    columns += [rng.uniform(angles[0], angles[1], n) for _ in range(3)]
    text = " x ".join(f"{a:g}..{b:g}" for a, b in box)
    return PoseSet(_rounded(np.column_stack(columns)),
                   f"{n} random poses (seed {seed}) in {text} in, angles {angles[0]:g}..{angles[1]:g} deg")


def read_pose_file(path: str) -> PoseSet:
    """Six numbers a line (commas or spaces); blank lines and '#' comments are skipped."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise ValueError(f"cannot read the pose file {path}: {reason}") from None
    poses = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        try:
            pose = parse_pose(line)
        except PoseError as exc:
            raise ValueError(f"{path}:{number}: {exc}") from None
        if max(abs(v) for v in pose) >= MAX_MAGNITUDE:
            raise ValueError(f"{path}:{number}: a number of {MAX_MAGNITUDE:g} or more")
        poses.append(pose)
    if not poses:
        raise ValueError(f"{path}: no poses in the file")
    return PoseSet(_checked(np.array(poses, float), path), f"{len(poses)} poses from {Path(path).name}")
