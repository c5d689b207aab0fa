"""Notebook 09's comparison: every IK's percent errors on Table 1, one Figure 6-style panel per method (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .style import SERIES_COLORS, SYMBOLS, axis_label, series_label

__all__ = ["methods_side_by_side"]


def methods_side_by_side(poses, per_pose, methods, *, L_d, limit, titles):
    """One panel per method: the errors of L_a (filled circles) and L_b (open squares) against L_a/L_d, by series.

    The panels fill a grid of three columns, the key in the cell after the last: the series'
    colours, the two panels' markers, the bound, and the error and L_d defined. Each panel's
    title is its method's, on one line; its largest |error| is written inside it. The figure's
    title says what the inputs are: the IKs' errors on the given poses.

    Parameters
    ----------
    poses : pandas.DataFrame
        Table 1 (``L_a``, ``L_b``).
    per_pose : pandas.DataFrame
        :func:`flexpanel.studies.model_ik.ik_comparison`'s per-pose errors (``<key>_a_pct``,
        ``<key>_b_pct``).
    methods : sequence of str
        The method keys to draw, one panel each, left to right.
    L_d : float
    limit : float
        The bound drawn dotted at ±limit (percent): the paper's claim.
    titles : dict
        Method key -> panel title (line breaks in it are joined with spaces).

    Returns
    -------
    matplotlib.figure.Figure
    """
    L_a, L_b = poses["L_a"].to_numpy(float), poses["L_b"].to_numpy(float)
    series = np.unique(L_b)
    columns = 3
    rows = len(methods) // columns + 1  # room for the key after the last panel
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 3.0 * rows + 0.5), sharex=True, sharey=True,
                             squeeze=False, constrained_layout=True)
    panels = axes.ravel()
    for ax, key in zip(panels, methods):
        error_a, error_b = per_pose[f"{key}_a_pct"].to_numpy(), per_pose[f"{key}_b_pct"].to_numpy()
        for L_b_series, color in zip(series, SERIES_COLORS):
            chosen = L_b == L_b_series
            x = L_a[chosen] / L_d
            ax.plot(x, error_a[chosen], "o-", color=color, ms=5, lw=1.0)
            ax.plot(x, error_b[chosen], "s--", color=color, mfc="white", ms=5, lw=1.0)
        worst = float(np.max(np.abs(np.r_[error_a, error_b])))
        ax.axhline(0.0, color="0.5", lw=0.8)
        for bound in (-limit, limit):
            ax.axhline(bound, color="k", lw=0.8, ls=":")
        ax.set_title(" ".join(titles[key].split()), fontsize=10)
        ax.text(0.03, 0.96, f"max |error| {worst:.2f} %", transform=ax.transAxes, ha="left", va="top", fontsize=9.5,
                bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.85, "pad": 1.5})
    low, high = panels[0].get_ylim()
    panels[0].set_ylim(low, high + 0.15 * (high - low))  # room for the largest |error| above the points
    for index, ax in enumerate(panels[:len(methods)]):
        if index % columns == 0:
            ax.set_ylabel("length error (%)")
        if index + columns >= len(methods):  # the lowest panel of its column
            ax.set_xlabel(axis_label("L_a/L_d"))
            ax.xaxis.set_tick_params(labelbottom=True)
    handles = [Line2D([], [], color=color, marker="o", lw=1.0, label=series_label(value))
               for value, color in zip(series, SERIES_COLORS)]
    handles += [Line2D([], [], color="0.3", marker="o", lw=1.0, label=f"error of {SYMBOLS['L_a']} (panel A)"),
                Line2D([], [], color="0.3", marker="s", mfc="white", ls="--", lw=1.0,
                       label=f"error of {SYMBOLS['L_b']} (panel B)"),
                Line2D([], [], color="k", ls=":", lw=0.8, label=f"±{limit:g} %, the paper's bound")]
    for ax in panels[len(methods):]:
        ax.axis("off")
    panels[len(methods)].legend(
        handles=handles, loc="center", fontsize=9, title_fontsize=9, alignment="left",
        title=f"length error = 100 ($L_{{IK}} - L$)/$L$: each IK's\nlength $L_{{IK}}$ for the measured pose against\n"
              f"the commanded length $L$; {SYMBOLS['L_d']} = {L_d:g} mm")
    fig.suptitle(f"Each IK's length errors on the {len(poses)} measured poses of Table 1", fontsize=12)
    return fig
