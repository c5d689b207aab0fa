"""Figure 5: the tip angle against the length difference, with the fitted and the geometric k (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..backbone.k import MM_PER_RAD_TO_MM_PER_DEG
from .style import SYMBOLS, axis_label, series_label

__all__ = ["figure5", "GEOMETRY_COLOR"]

#: The line k = L_d: a colour apart from the series colours.
GEOMETRY_COLOR = "#1f78b4"


def figure5(poses, *, k, k_geometry, colors):
    """β against ΔL for Table 1, the line ΔL = kβ of the fit and that of k = L_d; their difference below.

    On Figure 5's scale the two lines lie within a line width of each other, so the upper
    panel draws the geometric line dashed in colour over the solid fit (both show), and the
    lower panel shows what the upper one cannot: each pose's β and the geometric line
    relative to the fit.

    Parameters
    ----------
    poses : pandas.DataFrame
        Table 1 (``series``, ``L_a``, ``L_b``, ``beta_deg``).
    k, k_geometry : float
        The fitted k and k = L_d (mm/rad). The legend gives them in mm/rad and in mm/deg, Table 1's
        unit; the constant-curvature k is L_d per radian (a length per unit of angle).
    colors : sequence
        One colour per series.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax, below) = plt.subplots(2, 1, figsize=(5.6, 5.0), sharex=True, height_ratios=(3.0, 1.3))
    delta_L_max = float((poses["L_a"] - poses["L_b"]).max())
    line = np.linspace(0.0, 1.05 * delta_L_max, 50)
    for i, (_, group) in enumerate(poses.groupby("series")):
        delta_L = group["L_a"] - group["L_b"]
        ax.plot(delta_L, group["beta_deg"], "o", color=colors[i], label=series_label(group["L_b"].iloc[0]), zorder=3)
        below.plot(delta_L, group["beta_deg"] - np.degrees(delta_L / k), "o", color=colors[i], zorder=3)
    k_label = f"{SYMBOLS['delta_L']} = {SYMBOLS['k']}{SYMBOLS['beta']}"
    fit = (f"fit: {k_label}, {SYMBOLS['k']} = {k:.1f} mm/rad\n"
           f"({k * MM_PER_RAD_TO_MM_PER_DEG:.3f} mm/deg)")
    geometry = (f"constant curvature: {SYMBOLS['k']} = {SYMBOLS['L_d']} per radian = {k_geometry:.1f} mm/rad\n"
                f"({k_geometry * MM_PER_RAD_TO_MM_PER_DEG:.3f} mm/deg; dashed, on the fit)")
    for axis, offset in ((ax, 0.0), (below, 1.0)):  # the lower panel: relative to the fit line
        axis.plot(line, np.degrees(line / k) * (1 - offset), "k-", lw=2.2, label=fit)
        axis.plot(line, np.degrees(line / k_geometry) - offset * np.degrees(line / k), "--", color=GEOMETRY_COLOR,
                  lw=1.4, dashes=(4, 2.5), label=geometry)
    ax.set_ylabel(f"tip angle {axis_label('beta', 'deg')}")
    ax.set_title(f"Figure 5: tip angle against length difference, Table 1 ({len(poses)} poses)", fontsize=11)
    ax.set_ylim(bottom=0)
    points, lines = ax.get_legend_handles_labels()[0][:-2], ax.get_lines()[-2:]  # the series, the two lines
    ax.add_artist(ax.legend(handles=points, fontsize=8, loc="upper left", title="panel B length",
                            title_fontsize=8))  # above the lines: empty
    ax.legend(handles=lines, fontsize=8, loc="lower right")  # below them: empty
    below.set(xlabel="length difference " + axis_label("delta_L=", "mm"),
              ylabel=f"{SYMBOLS['beta']} − {SYMBOLS['delta_L']}/{SYMBOLS['k']}\n(deg)")
    below.set_xlim(0, line[-1])
    below.set_title("the same, relative to the fit: the poses and the line $k = L_d$", fontsize=9)
    fig.tight_layout()
    return fig
