"""Drawings of the robot: the two panels, the platform and the roller bases (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Arc

from .style import SYMBOLS, axis_label, series_label


__all__ = ["draw_pose", "set_pose", "draw_bases", "shapes_by_series", "geometry_sketch", "PANEL_WIDTH",
           "PLATFORM_WIDTH"]

#: Line widths of the panels and of the platform.
PANEL_WIDTH = 1.4
PLATFORM_WIDTH = 3.5


def draw_pose(ax, forward, i, color, *, alpha=1.0):
    """Panel A (solid), panel B (dashed) and the platform AB of pose ``i`` of a ForwardResult solved with shapes.

    Returns
    -------
    list of matplotlib.lines.Line2D
        [panel A, panel B, platform], for :func:`set_pose`.
    """
    artists = ax.plot(forward.shape_A.x[i], forward.shape_A.z[i], "-", color=color, lw=PANEL_WIDTH, alpha=alpha)
    artists += ax.plot(forward.shape_B.x[i], forward.shape_B.z[i], "--", color=color, lw=PANEL_WIDTH, alpha=alpha)
    artists += ax.plot([forward.A[i, 0], forward.B[i, 0]], [forward.A[i, 1], forward.B[i, 1]], "-", color=color,
                       lw=PLATFORM_WIDTH, alpha=0.6 * alpha, solid_capstyle="butt")
    return artists


def set_pose(artists, forward, i):
    """Move the artists of :func:`draw_pose` to pose ``i`` (for animations)."""
    panel_a, panel_b, platform = artists
    panel_a.set_data(forward.shape_A.x[i], forward.shape_A.z[i])
    panel_b.set_data(forward.shape_B.x[i], forward.shape_B.z[i])
    platform.set_data([forward.A[i, 0], forward.B[i, 0]], [forward.A[i, 1], forward.B[i, 1]])


def draw_bases(ax, L_d, *, color="0.3"):
    """The roller points C = (0, 0) and D = (0, -L_d) where the panels leave their rollers."""
    ax.plot([0.0, 0.0], [0.0, -L_d], "s", color=color, ms=5)
    return np.array([[0.0, 0.0], [0.0, -L_d]])


def shapes_by_series(forward, poses, measured, *, L_d, colors):
    """Figure 2, as an equilibrium: the model's panels and platforms, one plot per Table 1 series, measured on top.

    Parameters
    ----------
    forward : ForwardResult
        The model at the poses' lengths, solved with shapes.
    poses : pandas.DataFrame
        Table 1 (``series``, ``L_b``, ``x_M``, ``z_M``).
    measured : ((x_A, z_A), (x_B, z_B))
        The measured platforms' end points (:func:`flexpanel.backbone.arc.platform_points`).
    L_d : float
    colors : sequence
        One colour per series.

    Returns
    -------
    matplotlib.figure.Figure
    """
    (x_A, z_A), (x_B, z_B) = measured
    series_of = poses["series"].to_numpy(int)
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.2))
    axes = axes.ravel()
    for ax, series in zip(axes, sorted(set(series_of))):
        for i in np.flatnonzero(series_of == series):
            draw_pose(ax, forward, i, colors[series - 1])
            ax.plot([x_A[i], x_B[i]], [z_A[i], z_B[i]], color="k", lw=1.0)
            ax.plot(poses["x_M"].iloc[i], poses["z_M"].iloc[i], "x", color="k", ms=4)
        draw_bases(ax, L_d)
        ax.set_title(f"series {series}: {series_label(poses['L_b'][series_of == series].iloc[0])}", fontsize=10)
        ax.set(xlim=(-20, 420), ylim=(-310, 25), aspect="equal", xlabel=axis_label("x", "mm"),
               ylabel=axis_label("z", "mm"))
    handles = [
        plt.Line2D([], [], color="0.4", lw=PANEL_WIDTH, label="panel A (model)"),
        plt.Line2D([], [], color="0.4", lw=PANEL_WIDTH, ls="--", label="panel B (model)"),
        plt.Line2D([], [], color="0.4", lw=PLATFORM_WIDTH, alpha=0.6, label="platform AB (model)"),
        plt.Line2D([], [], color="k", lw=1.0, marker="x", ms=4, label="platform, measured (Table 1)"),
    ]
    axes[-1].axis("off")
    axes[-1].legend(handles=handles, loc="center", fontsize=9)
    fig.suptitle("Equilibrium shapes for the Table 1 inputs, measured platforms on top", fontsize=10)
    fig.tight_layout()
    return fig


def geometry_sketch(ax, forward, i, geometry, *, L_d, color="#1b9e77"):
    """One pose drawn as a definition: the frame, the pose (x_M, z_M, beta) and the model's geometry parameters.

    The frame has its origin at the roller point C of panel A, x along the panels as
    they leave the rollers, z up (D, panel B's roller point, is at z = -L_d); the pose is
    the platform midpoint M = (x_M, z_M) and its tilt beta, the angle from the z axis to
    B->A, drawn as an arc at M from the z direction (dotted) to the platform. Clamps are drawn
    thick, over the x axis's arrow, whose head lies past the clamp at C.

    Parameters
    ----------
    forward : ForwardResult
        Solved with shapes and the given geometry (arrays of poses; ``i`` picks one).
    geometry : Geometry
        The geometry solved for (:class:`flexpanel.Geometry`, single numbers).
    """
    draw_pose(ax, forward, i, color)
    geometry = geometry.resolved(L_d)
    base, tip = geometry.base_clamp, geometry.platform_clamp
    beta = float(np.ravel(forward.beta)[i])
    A, B = forward.A[i], forward.B[i]
    M = (A + B) / 2
    thick = dict(color="k", lw=5, solid_capstyle="butt")
    for z0, end in ((0.0, A), (-L_d, B)):
        ax.plot([0.0, base], [z0, z0], **thick)  # the clamp at the rollers
        start = end - tip * np.array([np.cos(beta), -np.sin(beta)])
        ax.plot([start[0], end[0]], [start[1], end[1]], **thick)  # the clamp at the platform
    draw_bases(ax, L_d)
    small = dict(textcoords="offset points", fontsize=8)
    ax.annotate("C", (0, 0), xytext=(-12, -3), **small)
    ax.annotate("D", (0, -L_d), xytext=(-12, -3), **small)
    ax.annotate("A", A, xytext=(6, 2), **small)
    ax.annotate("B", B, xytext=(6, -8), **small)
    arrow = dict(arrowstyle="-|>", lw=0.8, color="0.35")
    ax.annotate("", xy=(0, 55), xytext=(0, 0), arrowprops=arrow, zorder=5)  # the frame at C
    x_end = base + 80  # x along the panel as it leaves the rollers: under the clamp and the panel, its head past them
    ax.annotate("", xy=(x_end, 0), xytext=(0, 0), arrowprops=arrow, zorder=1)
    ax.annotate("$z$", (0, 55), xytext=(4, -4), **small)
    ax.annotate("$x$", (x_end, 0), xytext=(-2, -11), **small)
    ax.annotate("", xy=(-40, 0), xytext=(-40, -L_d), arrowprops=dict(arrowstyle="<->", lw=0.8))
    ax.text(-46, -L_d / 2, "$L_d$", ha="right", va="center", fontsize=9)
    ax.plot(*M, "o", color="k", ms=4)
    ax.annotate("$M = (x_M, z_M)$", M, xytext=(-8, -4), ha="right", **small)
    ax.plot([M[0], M[0]], [M[1], M[1] + 70], ":", color="0.35", lw=0.8)  # the z direction through M
    toward_A = round(float(np.degrees(np.arctan2(A[1] - B[1], A[0] - B[0]))), 3)  # B->A from the x axis, in deg
    # (to a thousandth of a degree, as text rotations are saved: the arc's angles are not data coordinates)
    radius = 42.0  # beta: the angle from the z direction to B->A, drawn as an arc at M
    ax.add_patch(Arc(tuple(M), 2 * radius, 2 * radius, theta1=min(toward_A, 90.0), theta2=max(toward_A, 90.0),
                     color="k", lw=0.9))
    middle = np.radians((toward_A + 90.0) / 2)
    ax.text(*(M + (radius + 9) * np.array([np.cos(middle), np.sin(middle)])), r"$\beta$", ha="center", va="center",
            fontsize=9)
    ax.annotate(f"platform width $|AB|$ = {geometry.platform_width:.0f} mm", (M + A) / 2, xytext=(10, 0),
                va="center", **small)
    ax.annotate(f"clamp at the rollers, {base:.0f} mm", (base / 2, 0.0), xytext=(2, 10), **small)
    ax.annotate(f"clamp at the platform, {tip:.0f} mm", tuple(A), xytext=(-20, 16), ha="right", **small)
    ax.text(0.0, 0.0, f"panel A (length {SYMBOLS['L_a']}) solid, panel B ({SYMBOLS['L_b']}) dashed;\n"
            f"stiffness ratio $EI_B/EI_A$ = {geometry.stiffness_ratio:g} ($EI$: bending stiffness)",
            transform=ax.transAxes, fontsize=8, va="bottom")
    ends = np.array([A, B])
    ax.set(xlim=(-75, ends[:, 0].max() + 150), ylim=(min(ends[:, 1].min(), -L_d) - 35, 75), aspect="equal")
    ax.axis("off")
