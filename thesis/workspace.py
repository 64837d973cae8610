"""Range of motion (Chapter VI, Appendix B): planar sections of the reachable volume.

A platform origin (X0, Y0, Z0) is feasible when some Euler triple with every
angle taken from the set (default -30, -15, 0, 15, 30 degrees) puts all six
Table III-1 leg lengths within [15.5, 25.5] inches (bounds included, as the HP
9825 program's test `N > 25.5 or N < 15.5` rejects only outside values).

Vectorised over the whole grid and the whole angle set at once: the rotated
platform joints are computed once per triple, then every grid point is tested
against every triple by array arithmetic (in chunks to bound memory).
`feasible_reference` is the plain per-point loop, kept to check and time it.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from peripherals.kinematics import BASE_JOINTS, PLATFORM_JOINTS, euler_matrix
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN

ANGLES_DEG = (-30.0, -15.0, 0.0, 15.0, 30.0)
HORIZONTAL = (-16.0, 16.0, 0.25)
VERTICAL_Z = (11.0, 28.0, 0.5)
AXES = "xyz"
# The plane's axis -> (horizontal axis, vertical axis) of the drawing.
SECTION_AXES = {"x": ("y", "z"), "y": ("x", "z"), "z": ("x", "y")}
# Figures 6-3 .. 6-8.
THESIS_PLANES = ("x=0", "x=5", "y=0", "y=5", "z=16", "z=13.5")
CHUNK_POINTS = 4096


def grid_axis(start: float, stop: float, step: float) -> np.ndarray:
    """start, start+step, ... up to and including stop (within rounding)."""
    if not step > 0 or stop < start:
        raise ValueError(f"bad grid {start}:{stop}:{step} (need FROM <= TO and STEP > 0)")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return start + step * np.arange(n)


def parse_range(text: str) -> tuple[float, float, float]:
    parts = text.split(":")
    if len(parts) != 3:
        raise ValueError(f"bad grid {text!r}: want FROM:TO:STEP")
    try:
        start, stop, step = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"bad grid {text!r}: want numbers FROM:TO:STEP") from None
    grid_axis(start, stop, step)
    return start, stop, step


def parse_plane(text: str) -> tuple[str, float]:
    axis, sep, value = text.strip().lower().partition("=")
    if not sep or axis not in AXES:
        raise ValueError(f"bad plane {text!r}: want x=VALUE, y=VALUE or z=VALUE")
    try:
        number = float(value)
    except ValueError:
        raise ValueError(f"bad plane {text!r}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise ValueError(f"bad plane {text!r}: not a finite number")
    return axis, number


def angle_triples(angles_deg=ANGLES_DEG) -> np.ndarray:
    """Every (alpha, beta, gamma) from the set, (n^3, 3), in degrees."""
    return np.array(list(itertools.product(angles_deg, repeat=3)), dtype=float)


def feasible_points(points, angles_deg=ANGLES_DEG, low=MIN_LENGTH_IN, high=MAX_LENGTH_IN,
                    base=BASE_JOINTS, platform=PLATFORM_JOINTS) -> np.ndarray:
    """(N, 3) platform origins -> (N,) bool."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    triples = np.radians(angle_triples(angles_deg))
    a = euler_matrix(triples[:, 0], triples[:, 1], triples[:, 2])          # (M, 3, 3)
    # Leg vector of triple m, leg k at origin t: t + o[m, k], with o = A^T p - base.
    # Leg-major order (6*M, 3), so the reductions over the six legs run along a
    # leading axis with the M triples contiguous (much faster than a last axis of 6).
    offsets = (np.einsum("mji,kj->kmi", a, platform) - base[:, None, :]).reshape(-1, 3)
    # |t + o|^2 = |t|^2 + 2 t.o + |o|^2: one matrix product per chunk instead of
    # an (n, M, 6, 3) array, and squared limits instead of square roots.
    offsets_sq = np.einsum("jd,jd->j", offsets, offsets)
    low_sq, high_sq = low * low, high * high
    m = len(triples)
    result = np.empty(len(points), dtype=bool)
    for first in range(0, len(points), CHUNK_POINTS):
        chunk = points[first:first + CHUNK_POINTS]
        squares = (np.einsum("nd,nd->n", chunk, chunk)[:, None] + 2.0 * (chunk @ offsets.T)
                   + offsets_sq).reshape(len(chunk), 6, m)
        ok = (squares.min(axis=1) >= low_sq) & (squares.max(axis=1) <= high_sq)     # (n, M)
        result[first:first + CHUNK_POINTS] = ok.any(axis=1)
    return result


def feasible_reference(x0: float, y0: float, z0: float, angles_deg=ANGLES_DEG,
                       low=MIN_LENGTH_IN, high=MAX_LENGTH_IN) -> bool:
    """The plain loop, one point at a time, as the HP 9825 program does it."""
    for alpha, beta, gamma in itertools.product(angles_deg, repeat=3):
        s1, s2, s3 = (math.sin(math.radians(t)) for t in (alpha, beta, gamma))
        c1, c2, c3 = (math.cos(math.radians(t)) for t in (alpha, beta, gamma))
        for (x, y, z), (bx, by, bz) in zip(PLATFORM_JOINTS.tolist(), BASE_JOINTS.tolist()):
            fx = x * (c1 * c3 - s1 * c2 * s3) - y * (c1 * s3 + s1 * c2 * c3) + z * s1 * s2 + x0
            fy = x * (s1 * c3 + c1 * c2 * s3) - y * (s1 * s3 - c1 * c2 * c3) - z * c1 * s2 + y0
            fz = x * s2 * s3 + y * s2 * c3 + z * c2 + z0
            length = math.sqrt((fx - bx) ** 2 + (fy - by) ** 2 + (fz - bz) ** 2)
            if length > high or length < low:
                break
        else:
            return True
    return False


@dataclass
class Section:
    axis: str                 # the plane: axis = value
    value: float
    h_axis: str
    v_axis: str
    h: np.ndarray
    v: np.ndarray
    feasible: np.ndarray      # (len(v), len(h)), row i = v[i]
    angles_deg: tuple
    limits_in: tuple

    @property
    def name(self) -> str:
        return f"{self.axis.upper()}={self.value:g}"

    def to_dict(self) -> dict:
        return {"plane": self.name, "h_axis": self.h_axis.upper(), "v_axis": self.v_axis.upper(),
                "h": self.h.tolist(), "v": self.v.tolist(), "feasible": self.feasible.tolist(),
                "feasible_count": int(self.feasible.sum()), "angles_deg": list(self.angles_deg),
                "limits_in": list(self.limits_in)}

    def text(self) -> str:
        """The grid as text: '+' for feasible points, top row = highest v."""
        lines = [f"{self.name}: {self.h_axis.upper()} across {self.h[0]:g}..{self.h[-1]:g}, "
                 f"{self.v_axis.upper()} up {self.v[0]:g}..{self.v[-1]:g}, "
                 f"{int(self.feasible.sum())} of {self.feasible.size} points feasible"]
        for value, row in zip(self.v[::-1], self.feasible[::-1]):
            lines.append(f"{value:7.2f} |" + "".join("+" if ok else " " for ok in row).rstrip())
        lines.extend(self._ruler())
        return "\n".join(lines)

    def _ruler(self) -> list[str]:
        """Tick marks and labels under the grid at round values of the horizontal axis."""
        span = self.h[-1] - self.h[0]
        step = self.h[1] - self.h[0] if len(self.h) > 1 else 1.0
        tick = next((t for t in (0.5, 1, 2, 4, 5, 8, 10, 20, 50, 100)
                     if span / t <= 8 and t / step >= 4), span or 1)
        marks = [" "] * len(self.h)
        labels = [" "] * (len(self.h) + 8)
        for i, x in enumerate(self.h):
            if abs(x / tick - round(x / tick)) < 1e-9:
                marks[i] = "|"
                text = f"{x:g}"
                start = max(0, i - len(text) // 2)
                if all(c == " " for c in labels[max(0, start - 1):start + len(text) + 1]):
                    labels[start:start + len(text)] = text
        return [" " * 8 + "+" + "".join(marks).rstrip(),
                " " * 9 + "".join(labels).rstrip() + f"   {self.h_axis.upper()}"]


def section(plane: str = "x=0", h=None, v=None, angles_deg=ANGLES_DEG,
            low=MIN_LENGTH_IN, high=MAX_LENGTH_IN) -> Section:
    axis, value = parse_plane(plane)
    h_axis, v_axis = SECTION_AXES[axis]
    h_range = h or HORIZONTAL
    v_range = v or (VERTICAL_Z if v_axis == "z" else HORIZONTAL)
    hs, vs = grid_axis(*h_range), grid_axis(*v_range)
    hh, vv = np.meshgrid(hs, vs)
    points = np.empty(hh.shape + (3,))
    points[..., AXES.index(axis)] = value
    points[..., AXES.index(h_axis)] = hh
    points[..., AXES.index(v_axis)] = vv
    ok = feasible_points(points.reshape(-1, 3), angles_deg, low, high).reshape(hh.shape)
    return Section(axis, value, h_axis, v_axis, hs, vs, ok, tuple(angles_deg), (low, high))


PANEL_SIZE_IN = (6.4, 3.9)       # one section; the title is above all panels, on two lines
PNG_DPI = 110


def png_title(sections: list[Section]) -> str:
    limits = sections[0].limits_in
    return ("Stewart platform range of motion (Chapter VI): '+' = feasible origin (X0, Y0, Z0)\n"
            "each Euler angle from " + ", ".join(f"{a:g}" for a in sections[0].angles_deg)
            + f" deg, every leg within {limits[0]:g}..{limits[1]:g} in")


def draw_png(sections: list[Section], path: str) -> None:
    """Draw the sections with '+' markers, one panel each (needs matplotlib)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = min(3, len(sections))
    rows = math.ceil(len(sections) / columns)
    width, height = PANEL_SIZE_IN
    fig, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows + 0.6), squeeze=False,
                             layout="constrained")
    for ax in axes.flat[len(sections):]:
        ax.set_visible(False)
    for ax, sec in zip(axes.flat, sections):
        vv, hh = np.nonzero(sec.feasible)
        ax.plot(sec.h[hh], sec.v[vv], "+", markersize=4, markeredgewidth=0.7, color="black")
        ax.set_xlim(sec.h[0] - 1, sec.h[-1] + 1)
        ax.set_ylim(sec.v[0] - 1, sec.v[-1] + 1)
        ax.set_xlabel(f"{sec.h_axis.upper()} (in)")
        ax.set_ylabel(f"{sec.v_axis.upper()} (in)")
        figure = THESIS_PLANES.index(sec.name.lower()) + 3 if sec.name.lower() in THESIS_PLANES else None
        title = f"{sec.name} plane" + (f" (Figure 6-{figure})" if figure else "")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.grid(True, linewidth=0.3)
    fig.suptitle(png_title(sections), fontsize=10 if columns == 1 else 12)
    fig.savefig(path, dpi=PNG_DPI)
    plt.close(fig)
