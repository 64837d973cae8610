"""The sweep's figure: the plane coloured by outcome, one panel a listing, beside Chapter VI's section.

For a plane sweep: the first panel is the reference section as Chapter VI draws
it (Figures 6-3..6-8: '+' where some Euler triple from -30, -15, 0, 15, 30
degrees reaches the point, on the thesis's grid); then one panel per listing,
each grid point a cell coloured by how the run ended, with the dashed outline
of where the reference reaches the plane at the sweep's own orientation. For
other pose sets: the count of each outcome per listing.

The size is fixed (no tight bounding box), FIGURE_SIZE_PX for a plane sweep of
both listings, so a test can check the file.
"""
from __future__ import annotations

import numpy as np

from peripherals import kinematics
from thesis import workspace as ws
from thesis.sweep import OUTCOMES

COLOURS = {"reached": "#2ca02c", "wrong_lengths": "#ff7f0e", "infeasible": "#9467bd",
           "unreachable": "#d9d9d9", "fc_error": "#d62728", "error": "#8c564b", "crashed": "#000000",
           "cycle_limit": "#1f77b4"}
PANEL_WIDTH_IN = 5.0
# A panel's height: the Y-Z and X-Z planes span 34 x 19 in, the X-Y planes 34 x 34 in.
PANEL_HEIGHT_IN = {"z": 3.4, "y": 5.4}
COUNTS_HEIGHT_IN = 4.4
DPI = 100


def figure_size_px(panels: int, v_axis: str | None = None) -> tuple[int, int]:
    """The PNG's size: panels side by side; v_axis "z" (X and Y planes) or "y" (Z planes); None: the bars."""
    height = COUNTS_HEIGHT_IN if v_axis is None else PANEL_HEIGHT_IN[v_axis] + 1.0
    return round(PANEL_WIDTH_IN * panels * DPI), round(height * DPI)


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _reference_panel(ax, plane: tuple) -> None:
    axis, value = plane
    sec = ws.section(f"{axis}={value}")
    vv, hh = np.nonzero(sec.feasible)
    ax.plot(sec.h[hh], sec.v[vv], "+", markersize=3, color="black")
    name = f"{axis}={value:g}"
    figure = ws.THESIS_PLANES.index(name) + 3 if name in ws.THESIS_PLANES else None
    ax.set_title(f"{sec.name}: Chapter VI reference" + (f" (Figure 6-{figure})" if figure else "")
                 + f"\n{int(sec.feasible.sum())} of {sec.feasible.size} points, any angles from -30..30",
                 fontsize=9)


def _grid(rows, h_axis: str, v_axis: str):
    hs = np.unique([r[h_axis] for r in rows])
    vs = np.unique([r[v_axis] for r in rows])
    return hs, vs


def _outcome_panel(ax, rows, listing: str, plane: tuple, orientation) -> None:
    axis, value = plane
    h_axis, v_axis = ws.SECTION_AXES[axis]
    h_col, v_col = f"{h_axis}0", f"{v_axis}0"
    mine = [r for r in rows if r["program"] == listing]
    if not mine:
        ax.set_title(f"{listing} listing: no rows", fontsize=9)
        return
    hs, vs = _grid(mine, h_col, v_col)
    codes = np.full((len(vs), len(hs)), np.nan)
    h_index = {h: i for i, h in enumerate(hs)}
    v_index = {v: i for i, v in enumerate(vs)}
    counts = dict.fromkeys(OUTCOMES, 0)
    for r in mine:
        codes[v_index[r[v_col]], h_index[r[h_col]]] = OUTCOMES.index(r["outcome"])
        counts[r["outcome"]] += 1
    from matplotlib.colors import BoundaryNorm, ListedColormap
    cmap = ListedColormap([COLOURS[o] for o in OUTCOMES])
    norm = BoundaryNorm(np.arange(len(OUTCOMES) + 1) - 0.5, len(OUTCOMES))
    ax.pcolormesh(hs, vs, np.ma.masked_invalid(codes), cmap=cmap, norm=norm, shading="nearest",
                  edgecolors="white", linewidth=0.2)
    # Where the reference reaches the plane at the sweep's orientation, on a fine grid.
    fine_h = np.linspace(hs[0], hs[-1], 200) if len(hs) > 1 else hs
    fine_v = np.linspace(vs[0], vs[-1], 200) if len(vs) > 1 else vs
    if len(fine_h) > 1 and len(fine_v) > 1:
        gh, gv = np.meshgrid(fine_h, fine_v)
        poses = np.zeros(gh.shape + (6,))
        poses[..., ws.AXES.index(axis)] = value
        poses[..., ws.AXES.index(h_axis)] = gh
        poses[..., ws.AXES.index(v_axis)] = gv
        poses[..., 3:] = orientation
        ok = kinematics.feasible_lengths(kinematics.leg_lengths(poses)).astype(float)
        if 0 < ok.sum() < ok.size:
            ax.contour(gh, gv, ok, levels=[0.5], colors="black", linewidths=0.8, linestyles="dashed")
    summary = ", ".join(f"{o} {n}" for o, n in counts.items() if n)
    ax.set_title(f"{listing} listing, orientation {','.join(f'{a:g}' for a in orientation)} deg\n{summary}",
                 fontsize=9)


def draw_plane(rows, plane: tuple, listings, orientation, path: str) -> tuple[int, int]:
    """The reference section and one outcome map per listing; returns the PNG's size in pixels."""
    plt = _pyplot()
    from matplotlib.patches import Patch

    panels = 1 + len(listings)
    axis, _ = plane
    h_axis, v_axis = ws.SECTION_AXES[axis]
    width, height = figure_size_px(panels, v_axis)
    fig, axes = plt.subplots(1, panels, figsize=(width / DPI, height / DPI), dpi=DPI, squeeze=False)
    axes = axes[0]
    _reference_panel(axes[0], plane)
    for ax, listing in zip(axes[1:], listings):
        _outcome_panel(ax, rows, listing, plane, orientation)
    for ax in axes:
        ax.set_xlim(ws.HORIZONTAL[0] - 1, ws.HORIZONTAL[1] + 1)
        v_range = ws.VERTICAL_Z if v_axis == "z" else ws.HORIZONTAL
        ax.set_ylim(v_range[0] - 1, v_range[1] + 1)
        ax.set_xlabel(f"{h_axis.upper()}0 (in)")
        ax.set_ylabel(f"{v_axis.upper()}0 (in)")
        ax.set_aspect("equal")
        ax.grid(True, linewidth=0.3)
    handles = [Patch(color=COLOURS[o], label=o.replace("_", " ")) for o in OUTCOMES]
    handles.append(plt.Line2D([], [], color="black", linestyle="dashed", linewidth=0.8,
                              label="reference reaches (sweep orientation)"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False,
               handlelength=1.5, columnspacing=1.2)
    legend_in = 0.35
    fig.subplots_adjust(left=0.05, right=0.98, top=1 - 0.55 / (height / DPI),
                        bottom=(legend_in + 0.45) / (height / DPI), wspace=0.25)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return width, height


def draw_counts(rows, listings, description: str, path: str) -> tuple[int, int]:
    """Bars: how many poses of each listing ended each way."""
    plt = _pyplot()
    width, height = figure_size_px(2)
    fig, ax = plt.subplots(figsize=(width / DPI, height / DPI), dpi=DPI)
    x = np.arange(len(OUTCOMES))
    bar = 0.8 / max(1, len(listings))
    for i, listing in enumerate(listings):
        counts = [sum(1 for r in rows if r["program"] == listing and r["outcome"] == o) for o in OUTCOMES]
        bars = ax.bar(x + (i - (len(listings) - 1) / 2) * bar, counts, bar, label=f"{listing} listing",
                      color=["#555555", "#aaaaaa"][i % 2])
        ax.bar_label(bars, fontsize=8)
    ax.set_xticks(x, [o.replace("_", " ") for o in OUTCOMES], fontsize=9)
    ax.set_ylabel("poses")
    ax.set_title(description, fontsize=10)
    ax.legend()
    fig.subplots_adjust(left=0.08, right=0.98, top=0.9, bottom=0.12)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return width, height
