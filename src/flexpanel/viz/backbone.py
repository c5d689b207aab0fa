"""Figures of Section 4's virtual backbone (notebook 02): Figure 4a to scale, and θ against β (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..backbone.arc import arc_pose
from .style import SYMBOLS, axis_label, series_label

__all__ = ["figure4a", "theta_vs_beta"]

#: Figure 4a's drawing limits (mm): every platform of Table 1, the bases and M'.
FIGURE4A_LIMITS = {"xlim": (-25.0, 410.0), "ylim": (-300.0, 15.0)}


def _backbones(ax, poses, rows, arc, measured, *, L_d, color, arc_width):
    """The platforms (translucent, thick), the arcs M'M on top, and M as an open marker on top of both."""
    (x_A, z_A), (x_B, z_B) = measured
    fractions = np.linspace(0.0, 1.0, 101)[1:]
    for row in rows:
        arc_x, arc_z = arc_pose(fractions * arc.L_m[row], fractions * arc.theta[row], L_d)
        ax.plot([x_A[row], x_B[row]], [z_A[row], z_B[row]], "-", color=color, lw=2.6, alpha=0.45,
                solid_capstyle="butt", zorder=2)
        ax.plot(np.r_[0.0, arc_x], np.r_[-L_d / 2, arc_z], "-", color=color, lw=arc_width, zorder=3)
        ax.plot(poses.x_M[row], poses.z_M[row], "o", ms=4.5, mfc="white", mec=color, mew=1.3, zorder=4)


def _bases(ax, L_d, *, labels):
    ax.plot([0, 0], [0, -L_d], "k-", lw=3, solid_capstyle="butt")
    ax.plot([0], [-L_d / 2], "kx", ms=5)
    if labels:
        for name, z, va in (("C", 0.0, "top"), ("D", -L_d, "bottom")):  # right of the bar, clear of the arcs
            ax.annotate(name, (0, z), xytext=(5, 0), textcoords="offset points", fontsize=9, va=va)
        ax.annotate("$M'$", (0, -L_d / 2), xytext=(-5, 5), textcoords="offset points", ha="right", fontsize=9)


def figure4a(poses, arc, measured, *, L_d, colors):
    """Figure 4a to scale: the platforms reconstructed from Table 1 and the virtual backbone arcs M'M.

    All fifteen poses in the first panel; then one panel per Table 1 series, on the same
    scale, where each arc can be followed to its own platform (in the first panel the
    platforms of neighbouring poses cross where the arcs end).

    Parameters
    ----------
    poses : pandas.DataFrame
        Table 1.
    arc : BackboneArc
        :func:`flexpanel.backbone_arc` of the poses.
    measured : ((x_A, z_A), (x_B, z_B))
        The platforms' end points.
    L_d : float
    colors : sequence
        One colour per series.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.2), sharex=True, sharey=True, constrained_layout=True)
    overview, panels = axes.flat[0], axes.flat[1:]
    for i, ((series, group), ax) in enumerate(zip(poses.groupby("series"), panels)):
        _backbones(overview, poses, group.index, arc, measured, L_d=L_d, color=colors[i], arc_width=1.0)
        _backbones(ax, poses, group.index, arc, measured, L_d=L_d, color=colors[i], arc_width=1.5)
        ax.set_title(f"series {series:.0f}: {series_label(group.L_b.iloc[0])}", fontsize=10, color=colors[i])
    overview.set_title(f"all {len(poses)} poses", fontsize=10)
    for ax in axes.flat:
        _bases(ax, L_d, labels=True)
        ax.set(aspect="equal", **FIGURE4A_LIMITS)
    for ax in axes[-1]:
        ax.set_xlabel(axis_label("x", "mm"))
    for ax in axes[:, 0]:
        ax.set_ylabel(axis_label("z", "mm"))
    handles = [
        plt.Line2D([], [], color="0.45", lw=2.6, alpha=0.45, label="platform AB, reconstructed from Table 1"),
        plt.Line2D([], [], color="0.45", lw=1.5, label="virtual backbone arc from $M'$ (midpoint of CD) to M"),
        plt.Line2D([], [], ls="", marker="o", ms=4.5, mfc="white", mec="0.45", mew=1.3,
                   label=f"M = ({SYMBOLS['x_M']}, {SYMBOLS['z_M']}), measured"),
        plt.Line2D([], [], color="k", lw=3, label=f"panel bases C–D at {SYMBOLS['x']} = 0"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=4, fontsize=9)
    fig.suptitle("Figure 4a to scale: the platforms and virtual backbones of Table 1's poses", fontsize=11)
    return fig


def theta_vs_beta(angles, *, colors):
    """The measured tip angle β and the arc's end angle θ against ΔL, and β − θ, one colour per series.

    Parameters
    ----------
    angles : pandas.DataFrame
        :func:`flexpanel.backbone.tables.theta_vs_beta`.
    colors : sequence
        One colour per series.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax_angle, ax_diff) = plt.subplots(1, 2, figsize=(9.0, 3.8))
    for i, (_, group) in enumerate(angles.groupby("series")):
        delta_L = group["L_a"] - group["L_b"]
        ax_angle.plot(delta_L, group["beta_deg"], "o-", color=colors[i])
        ax_angle.plot(delta_L, group["theta_deg"], "s--", color=colors[i], mfc="none")
        ax_diff.plot(delta_L, group["beta_minus_theta_deg"], "o-", color=colors[i],
                     label=series_label(group["L_b"].iloc[0]))
    beta, theta = SYMBOLS["beta"], SYMBOLS["theta"]
    ax_angle.legend(handles=[plt.Line2D([], [], color="k", marker="o", label=f"{beta}, measured tip angle"),
                             plt.Line2D([], [], color="k", marker="s", ls="--", mfc="none",
                                        label=f"{theta}, arc end angle")],
                    fontsize=8, loc="upper left", title="colours: series, as on the right", title_fontsize=8)
    ax_angle.set(xlabel=axis_label("delta_L=", "mm"), ylabel="angle (deg)")
    ax_angle.set_title(f"measured tip angle {beta} and arc end angle {theta}", fontsize=10)
    ax_diff.set(xlabel=axis_label("delta_L=", "mm"), ylabel=axis_label("beta-theta", "deg"))
    ax_diff.set_title(SYMBOLS["beta-theta"], fontsize=10)
    ax_diff.set_ylim(bottom=0)
    ax_diff.legend(fontsize=8, loc="lower right")
    fig.suptitle(f"Table 1's measured tip angle {beta} and the virtual backbone arc's end angle {theta}, against "
                 f"{SYMBOLS['delta_L']}", fontsize=11)
    fig.tight_layout()
    return fig
