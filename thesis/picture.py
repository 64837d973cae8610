"""Pictures of the platform: the base, the platform and the six named legs, commanded vs reached.

One row per pose: on the left the robot in 3-D (Chapter III, Figure 3-4 (a)):
the base hexagon with its joints A-F, the commanded platform as a wide pale
blue ghost, the platform where the legs put it (forward kinematics) in dark red
with its joints a-f, and each leg in its own colour, named as in Table III-1
(K = 0..5: Fc, Eb, Da, Cf, Be, Ad). When no pose has the legs' lengths (the
printed listing: leg Ad is never loaded), each leg is drawn from its base joint
towards the commanded joint, as long as it really is, and ends in a cross: too
long and it overshoots the ghost, too short and it stops before it. On the
right the six lengths as bars between the 15.5 and 25.5 in limits, with the
reference length of the commanded pose as a black mark.

matplotlib is an optional extra (`pip install 'aim65-robot[plot]'`); without it
the caller gets a one-line MissingMatplotlib message saying how to install it.
`draw_scene` and `draw_bars` are shared with the animation (thesis.animation).
"""
from __future__ import annotations

import textwrap

import numpy as np

from peripherals import kinematics
from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN

LEG_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")
GHOST = "#7fb2e5"               # the commanded pose
REACHED = "#b2182b"             # the platform where the legs put it
BASE = "#333333"
ROW_SIZE_IN = (12.0, 5.6)       # one pose: the 3-D view and the bars
DPI = 100
LISTING_TITLES = {"printed": "Appendix A as printed", "corrected": "Appendix A corrected"}


class MissingMatplotlib(RuntimeError):
    pass


def require_matplotlib(option: str = "--png"):
    """pyplot (Agg backend), or MissingMatplotlib with the line that says how to install it."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingMatplotlib(f"{option} needs matplotlib: pip install 'aim65-robot[plot]' "
                                "(or pip install matplotlib)") from None
    return plt


_pyplot = require_matplotlib


def base_joint_names() -> list[str]:
    """The base joint of each leg K (capital letter, Table III-1)."""
    return [name[0] for name in kinematics.LEG_NAMES]


def platform_joint_names() -> list[str]:
    """The platform joint of each leg K (lower case)."""
    return [name[1] for name in kinematics.LEG_NAMES]


def _hexagon(points: np.ndarray) -> np.ndarray:
    """The joints in order around the hexagon, closed."""
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    ring = points[order]
    return np.vstack([ring, ring[:1]])


def leg_ends(lengths, pose) -> np.ndarray:
    """Where each leg ends when it points from its base joint towards its joint at `pose`."""
    base = kinematics.BASE_JOINTS
    towards = kinematics.platform_points(np.asarray(pose, float)) - base
    unit = towards / np.linalg.norm(towards, axis=1)[:, None]
    return base + unit * np.asarray(lengths, float)[:, None]


def _label_points(points: np.ndarray, radial: float, apart: float) -> np.ndarray:
    """Label positions: out from the hexagon's centre, and away from the joint's pair partner."""
    centre = points.mean(axis=0)
    out = np.empty_like(points)
    for k, p in enumerate(points):
        r = p - centre
        r[2] = 0.0
        r /= np.linalg.norm(r)
        others = [j for j in range(len(points)) if j != k]
        partner = points[min(others, key=lambda j: np.linalg.norm(points[j] - p))]
        t = p - partner
        t[2] = 0.0
        t /= max(np.linalg.norm(t), 1e-9)
        out[k] = p + radial * r + apart * t
    return out


VIEW_BOX = ((-10.0, 10.0), (-10.0, 10.0), (0.0, 25.0))    # X, Y, Z in inches: the legs' reach


def view_box(points) -> list[tuple[float, float]]:
    """VIEW_BOX widened (with a margin) to hold `points`, e.g. a commanded pose out of reach."""
    points = np.asarray(points, float).reshape(-1, 3)
    return [(min(lo, float(points[:, i].min()) - 1.0), max(hi, float(points[:, i].max()) + 1.0))
            for i, (lo, hi) in enumerate(VIEW_BOX)]


def setup_axes(ax, ticks: bool = True, box=VIEW_BOX) -> None:
    (x0, x1), (y0, y1), (z0, z1) = box
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0), zoom=1.12)
    ax.view_init(elev=16, azim=-70)
    if ticks:
        ax.set_xticks([-8, -4, 0, 4, 8])
        ax.set_yticks([-8, -4, 0, 4, 8])
        ax.set_zticks([0, 5, 10, 15, 20, 25])
        ax.set_xlabel("X in", labelpad=-6, fontsize=8)
        ax.set_ylabel("Y in", labelpad=-6, fontsize=8)
        ax.set_zlabel("Z in", labelpad=-6, fontsize=8)
        ax.tick_params(labelsize=7, pad=-2)
    else:
        ax.set_axis_off()


class Scene:
    """The robot drawn on a 3-D axes, its artists made once and moved by `show` (for animation)."""

    def __init__(self, ax, commanded, ticks: bool = True, labels: bool = True,
                 moving_labels: bool = True) -> None:
        """labels: the base joints' names; moving_labels: the platform joints' and the legs' too."""
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        self.ax = ax
        setup_axes(ax, ticks, view_box(kinematics.platform_points(np.asarray(commanded, float))))
        base = kinematics.BASE_JOINTS
        self.base = base
        if not ticks:                   # a floor to stand on instead of the axes' panes
            for v in np.arange(-10, 10.1, 5):
                ax.plot([v, v], [-10, 10], [0, 0], color="#dddddd", linewidth=0.6)
                ax.plot([-10, 10], [v, v], [0, 0], color="#dddddd", linewidth=0.6)
        ring = _hexagon(base)
        ax.add_collection3d(Poly3DCollection([ring[:-1]], facecolor="#bbbbbb", alpha=0.35, edgecolor="none"))
        ax.plot(*ring.T, color=BASE, linewidth=2.2)
        self.ghost_fill = Poly3DCollection([ring[:-1]], facecolor=GHOST, alpha=0.25, edgecolor="none")
        ax.add_collection3d(self.ghost_fill)
        (self.ghost_ring,) = ax.plot([], [], [], color=GHOST, linewidth=7, alpha=0.7, solid_capstyle="round")
        self.ghost_legs = [ax.plot([], [], [], color=GHOST, linewidth=5, alpha=0.45,
                                   solid_capstyle="round")[0] for _ in range(6)]
        self.fill = Poly3DCollection([ring[:-1]], facecolor=REACHED, alpha=0.25, edgecolor="none")
        ax.add_collection3d(self.fill)
        (self.ring,) = ax.plot([], [], [], color=REACHED, linewidth=2.6)
        self.legs = [ax.plot([], [], [], color=LEG_COLOURS[k], linewidth=2.4)[0] for k in range(6)]
        self.crosses = [ax.plot([], [], [], marker="x", markersize=9, markeredgewidth=2.2, linestyle="none",
                                color=LEG_COLOURS[k])[0] for k in range(6)]
        self.labels = labels and moving_labels
        self.platform_labels, self.leg_labels = [], []
        if labels:
            for p, name in zip(_label_points(base, 1.1, 0.9), base_joint_names()):
                ax.text(p[0], p[1], 0.0, name, fontsize=10, fontweight="bold", color=BASE,
                        ha="center", va="center")
        if self.labels:
            self.platform_labels = [ax.text(0, 0, 0, name, fontsize=9, ha="center", va="center")
                                    for name in platform_joint_names()]
            self.leg_labels = [ax.text(0, 0, 0, f" {k} {name}", fontsize=8, color=LEG_COLOURS[k],
                                       fontweight="bold") for k, name in enumerate(kinematics.LEG_NAMES)]
        self.set_commanded(commanded)

    def moving_artists(self) -> list:
        """What `show` changes (the rest of the scene stays as drawn)."""
        return [self.fill, self.ring, *self.legs, *self.crosses, *self.platform_labels, *self.leg_labels]

    def set_commanded(self, commanded) -> None:
        self.commanded = np.asarray(commanded, float)
        ghost = kinematics.platform_points(self.commanded)
        self.ghost = ghost
        ring = _hexagon(ghost)
        self.ghost_ring.set_data_3d(*ring.T)
        self.ghost_fill.set_verts([ring[:-1]])
        for k, line in enumerate(self.ghost_legs):
            line.set_data_3d(*np.stack([self.base[k], ghost[k]]).T)

    def show(self, lengths, reached) -> None:
        """The legs at `lengths`; the platform at `reached`, or (None) the legs' ends towards the ghost."""
        if reached is not None:
            ends = kinematics.platform_points(np.asarray(reached, float))
            ring = _hexagon(ends)
            self.ring.set_data_3d(*ring.T)
            self.fill.set_verts([ring[:-1]])
            self.fill.set_visible(True)
        else:
            ends = leg_ends(lengths, self.commanded)
            self.ring.set_data_3d([], [], [])
            self.fill.set_visible(False)
        for k in range(6):
            self.legs[k].set_data_3d(*np.stack([self.base[k], ends[k]]).T)
            self.crosses[k].set_data_3d(*([[v] for v in ends[k]] if reached is None else ([], [], [])))
        if not self.labels:
            return
        top = ends if reached is not None else self.ghost
        colour = REACHED if reached is not None else "#2060a0"
        for text, p in zip(self.platform_labels, _label_points(top, 0.9, 0.5) + np.array([0, 0, 0.8])):
            text.set_position_3d(p)
            text.set_color(colour)
        for k, text in enumerate(self.leg_labels):
            text.set_position_3d(self.base[k] + (ends[k] - self.base[k]) * 0.42)


def draw_scene(ax, commanded, lengths, reached, ticks: bool = True, labels: bool = True) -> Scene:
    """Base, ghost of the commanded pose, the legs at `lengths` and the platform at `reached` (or None)."""
    scene = Scene(ax, commanded, ticks, labels)
    scene.show(lengths, reached)
    return scene


def draw_bars(ax, lengths, reference, title: str = "leg lengths (in)", legend: bool = True):
    """The six legs' lengths as bars within the 15.5..25.5 in limits; the reference as a black mark
    (returned, or None)."""
    lengths = np.asarray(lengths, float)
    ks = np.arange(6)
    ax.axvspan(MIN_LENGTH_IN, MAX_LENGTH_IN, color="#eeeeee", zorder=0)
    ax.barh(ks, lengths - MIN_LENGTH_IN + 0.05, left=MIN_LENGTH_IN - 0.05, color=LEG_COLOURS, height=0.6,
            zorder=2)
    marks = None
    high = MAX_LENGTH_IN + 2.6          # room for the values, and for a reference beyond the range
    if reference is not None:
        reference = np.asarray(reference, float)
        shown = np.clip(reference, MIN_LENGTH_IN - 0.5, high - 0.15)
        marks = ax.scatter(shown, ks, marker="|", s=500, color="black", linewidths=2.5, zorder=3,
                           label="reference length (commanded pose)")
        for k in np.nonzero(shown != reference)[0]:        # out of the legs' range: its value at the edge
            beyond = reference[k] > shown[k]
            ax.annotate(f"{reference[k]:.2f} >" if beyond else f"< {reference[k]:.2f}",
                        (shown[k], k), xytext=(0, 12), textcoords="offset points", fontsize=7,
                        ha="right" if beyond else "left")
    for k in ks:
        ax.text(MAX_LENGTH_IN + 0.15, k, f"{lengths[k]:.3f}", va="center", fontsize=8,
                color=LEG_COLOURS[k])
    ax.set_yticks(ks, [f"{k} {name}" for k, name in enumerate(kinematics.LEG_NAMES)], fontsize=9)
    ax.invert_yaxis()
    ax.set_xlim(MIN_LENGTH_IN - 0.5, high)
    ax.set_xticks([15.5, 17.5, 19.5, 21.5, 23.5, 25.5])
    ax.tick_params(axis="x", labelsize=8)
    ax.set_title(title, fontsize=10)
    if reference is not None and legend:
        ax.legend(loc="upper center", fontsize=8, frameon=False, bbox_to_anchor=(0.5, -0.08))
    return marks


def outcome_title(outcome, width: int = 62) -> str:
    """The pose, what the program printed last, and whether (or why not) the pose is reached."""
    from thesis.diagnosis import headline
    pose = ", ".join(f"{v:g}" for v in outcome.pose)
    lines = [f"pose {pose}: {outcome.message}"]
    lines += textwrap.wrap(headline(outcome), width)
    return "\n".join(lines[:5])


def _legend(fig, reached_any: bool, unreached_any: bool) -> None:
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=BASE, linewidth=2.2, label="base, joints A-F"),
               Line2D([], [], color=GHOST, linewidth=7, alpha=0.7, label="commanded pose (ghost)")]
    if reached_any:
        handles.append(Line2D([], [], color=REACHED, linewidth=2.6, label="reached: platform, joints a-f"))
    if unreached_any:
        handles.append(Line2D([], [], color="black", marker="x", linestyle="none",
                              label="leg end (no pose has these lengths)"))
    fig.legend(handles=handles, loc="center left", fontsize=9, frameon=False, ncol=len(handles),
               bbox_to_anchor=(0.01, 0.5))


def draw_outcomes(outcomes, path: str) -> None:
    """One row per pose: the 3-D view and the leg lengths (see the module's description)."""
    plt = require_matplotlib()
    n = len(outcomes)
    width, height = ROW_SIZE_IN
    fig = plt.figure(figsize=(width, height * n + 0.35))
    top = fig.subfigures(2, 1, height_ratios=(0.35, height * n))
    _legend(top[0], any(o.reached is not None for o in outcomes), any(o.reached is None for o in outcomes))
    rows = top[1].subfigures(n, 1, squeeze=False)[:, 0] if n > 1 else [top[1]]
    for row, o in zip(rows, outcomes):
        row.suptitle(outcome_title(o, 110), x=0.01, ha="left", fontsize=10, y=0.99, va="top")
        ax = row.add_axes((0.0, 0.05, 0.56, 0.78), projection="3d")
        draw_scene(ax, o.pose, o.report["lengths_in"], o.reached)
        bars = row.add_axes((0.63, 0.14, 0.30, 0.64))
        draw_bars(bars, o.report["lengths_in"], o.reference_in,
                  f"{LISTING_TITLES.get(o.listing, o.listing)}: leg lengths (in)")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
