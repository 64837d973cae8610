"""Pictures of the platform: base hexagon, platform and six legs, commanded vs reached.

matplotlib is an optional extra (`pip install 'aim65-robot[plot]'`); without it
the caller gets a one-line MissingMatplotlib message saying how to install it.
"""
from __future__ import annotations

import numpy as np

from peripherals import kinematics


class MissingMatplotlib(RuntimeError):
    pass


def _pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingMatplotlib("--png needs matplotlib: pip install 'aim65-robot[plot]' "
                                "(or pip install matplotlib)") from None
    return plt


def _hexagon(points: np.ndarray) -> np.ndarray:
    """The joints in order around the hexagon, closed."""
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    ring = points[order]
    return np.vstack([ring, ring[:1]])


def draw_platform(ax, pose, style: dict, label: str) -> None:
    base = kinematics.BASE_JOINTS
    top = kinematics.platform_points(np.asarray(pose, float))
    ring = _hexagon(top)
    ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], label=label, **style)
    for k in range(6):
        ax.plot([base[k, 0], top[k, 0]], [base[k, 1], top[k, 1]], [base[k, 2], top[k, 2]], **style)


def draw_outcomes(outcomes, path: str) -> None:
    """One panel per pose: the commanded pose (dashed) and where the legs put the platform (solid)."""
    plt = _pyplot()
    n = len(outcomes)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(5 * cols, 4.6 * rows))
    base_ring = _hexagon(kinematics.BASE_JOINTS)
    for i, o in enumerate(outcomes):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        ax.plot(base_ring[:, 0], base_ring[:, 1], base_ring[:, 2], color="black", linewidth=2, label="base")
        draw_platform(ax, o.pose, {"color": "tab:gray", "linestyle": "--"}, "commanded")
        if o.reached is not None:
            draw_platform(ax, o.reached, {"color": "tab:red", "linewidth": 2}, "reached")
        ax.set_title(f"pose {', '.join(f'{v:g}' for v in o.pose)}\n{o.message[:40]}", fontsize=9)
        ax.set_xlabel("X in")
        ax.set_ylabel("Y in")
        ax.set_zlabel("Z in")
        ax.set_xlim(-12, 12)
        ax.set_ylim(-12, 12)
        ax.set_zlim(0, 28)
        if i == 0:
            ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
