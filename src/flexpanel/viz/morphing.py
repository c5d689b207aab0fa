"""Figures of a tracked midpoint path (notebook 08): the length profiles and errors, and a still of the poses
(presentation only; the animation is :func:`flexpanel.viz.animation.morphing_animation`)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .robot import PANEL_WIDTH, draw_bases, draw_pose
from .style import SERIES_COLORS, SYMBOLS, axis_label

__all__ = ["morphing_profiles", "morphing_still", "MORPHING_LIMITS"]

#: Drawing limits (mm) of the still and of the animation: every pose of notebook 08's path.
MORPHING_LIMITS = {"xlim": (-20, 440), "ylim": (-330, 130)}


def _degrees(value):
    """A signed angle in degrees with the typographic minus."""
    return f"{value:+.0f}°".replace("-", "\u2212")


def morphing_profiles(path, line, s, *, k):
    """Four panels: the midpoint path, the actuator length profiles, the tracking and length errors, the tip angle.

    Parameters
    ----------
    path : flexpanel.studies.morphing.TrackedPath
    line : (ndarray, ndarray)
        The target line (x, z), mm.
    s : ndarray
        Distance of each target along the line (mm).
    k : float
        The IK's k (mm/rad).

    Returns
    -------
    matplotlib.figure.Figure
    """
    line_x, line_z = line
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 7.0))
    ax = axes[0, 0]
    ax.plot(line_x, line_z, "-", color="0.6", lw=3, alpha=0.6, label="target line")
    ax.plot(path.reached.x_M, path.reached.z_M, ".", color=SERIES_COLORS[1], label="reached midpoints")
    ax.set(xlabel=axis_label("x", "mm"), ylabel=axis_label("z", "mm"), xlim=(line_x.min() - 12, line_x.max() + 12))
    ax.set_title(f"midpoint path ({SYMBOLS['x']} stretched)", fontsize=11)
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    for panel, color in (("a", SERIES_COLORS[0]), ("b", SERIES_COLORS[2])):
        name = SYMBOLS[f"L_{panel}"]
        ax.plot(s, getattr(path, f"exact_L_{panel}"), "-", color=color, lw=3.5, alpha=0.4, label=f"{name}, exact")
        ax.plot(s, getattr(path, f"ik_L_{panel}"), "--", color=color, label=f"{name}, closed-form IK")
    ax.set(xlabel="distance along the path (mm)", ylabel="panel length (mm)")
    ax.set_title("actuator length profiles", fontsize=11)
    ax.legend(fontsize=8, loc="upper center")
    ax = axes[1, 0]
    ax.plot(s, path.position_error, "o-", ms=3, color=SERIES_COLORS[1], label="midpoint error |reached M − target M|")
    ax.plot(s, path.ik_L_a - path.exact_L_a, "--", color=SERIES_COLORS[0], label=f"IK − exact {SYMBOLS['L_a']}")
    ax.plot(s, path.ik_L_b - path.exact_L_b, "--", color=SERIES_COLORS[2], label=f"IK − exact {SYMBOLS['L_b']}")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="distance along the path (mm)", ylabel="mm")
    ax.set_title("tracking error and length error", fontsize=11)
    ax.legend(fontsize=8, loc="lower left")
    ax = axes[1, 1]
    beta = SYMBOLS["beta"]
    error_line = ax.plot(s, np.degrees(path.beta_error), "o-", ms=3, color=SERIES_COLORS[3],
                         label="tip angle error (left axis)")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="distance along the path (mm)", ylabel=f"reached − target {beta} (deg)")
    ax.set_title("tip angle error", fontsize=11)
    twin = ax.twinx()
    target_line = twin.plot(s, np.degrees(path.target_beta), ":", color="0.4", lw=1.5,
                            label=f"target {beta} (right axis)")
    twin.set_ylabel(f"target {beta} (deg)", color="0.4")
    twin.grid(False)
    twin.spines["right"].set_visible(True)
    ax.legend(handles=error_line + target_line, fontsize=8, loc="lower left")
    fig.suptitle(f"Tracking a straight midpoint path with the closed-form IK ({SYMBOLS['k']} = {k:.1f} mm/rad), "
                 "forward model as the robot", fontsize=11)
    fig.tight_layout()
    return fig


def morphing_still(path, line, *, L_d, frames=5):
    """A few of the reached poses of a tracked path, with the target line and every reached midpoint.

    Parameters
    ----------
    path : flexpanel.studies.morphing.TrackedPath
        Tracked with panel shapes.
    line : (ndarray, ndarray)
        The target line (x, z), mm.
    L_d : float
        mm, for the roller bases.
    frames : int
        How many poses, evenly spread along the path, ends included.

    Returns
    -------
    matplotlib.figure.Figure
    """
    reached = path.reached
    fig, ax = plt.subplots(figsize=(6.0, 5.8))
    ax.plot(*line, "-", color="0.6", lw=3, alpha=0.5, label="target line")
    draw_bases(ax, L_d)
    ax.set(aspect="equal", xlabel=axis_label("x", "mm"), ylabel=axis_label("z", "mm"), **MORPHING_LIMITS)
    count = len(reached.x_M)
    shown = np.linspace(0, count - 1, frames).round().astype(int)
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, shown.size))
    for i, color in zip(shown, colors):
        draw_pose(ax, reached, i, color)
        ax.plot(reached.x_M[i], reached.z_M[i], "o", color=color, ms=5)
        ax.annotate(f"{SYMBOLS['beta']} = {_degrees(np.degrees(reached.beta[i]))}", (reached.A[i, 0], reached.A[i, 1]),
                    xytext=(6, 2), textcoords="offset points", fontsize=9, color=color)
    ax.plot(reached.x_M, reached.z_M, ".", color=SERIES_COLORS[1], ms=3, label="reached midpoints")
    handles = ax.get_lines()[:1] + ax.get_lines()[-1:] + [
        plt.Line2D([], [], color="0.3", lw=PANEL_WIDTH, label="panel A"),
        plt.Line2D([], [], color="0.3", lw=PANEL_WIDTH, ls="--", label="panel B")]
    ax.legend(handles=handles, fontsize=8, loc="lower left")
    ax.set_title(f"Shape morphing along a straight midpoint path ({frames} of {count} frames)", fontsize=11)
    fig.tight_layout()
    return fig
