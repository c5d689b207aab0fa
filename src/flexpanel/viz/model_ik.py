"""Notebook 09's comparison: every IK's percent errors on Table 1, one Figure 6-style panel per method (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .style import SERIES_COLORS

__all__ = ["methods_side_by_side"]


def methods_side_by_side(poses, per_pose, methods, *, L_d, limit, titles):
    """One panel per method: the errors of L_a (filled circles) and L_b (open squares) against L_a/L_d, by series.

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
        Method key -> panel title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    L_a, L_b = poses["L_a"].to_numpy(float), poses["L_b"].to_numpy(float)
    series = np.unique(L_b)
    fig, axes = plt.subplots(1, len(methods), figsize=(2.35 * len(methods) + 0.6, 3.3), sharey=True)
    for ax, key in zip(np.atleast_1d(axes), methods):
        error_a, error_b = per_pose[f"{key}_a_pct"].to_numpy(), per_pose[f"{key}_b_pct"].to_numpy()
        for L_b_series, color in zip(series, SERIES_COLORS):
            rows = L_b == L_b_series
            x = L_a[rows] / L_d
            ax.plot(x, error_a[rows], "o-", color=color, ms=4, lw=0.9)
            ax.plot(x, error_b[rows], "s--", color=color, mfc="white", ms=4, lw=0.9)
        worst = float(np.max(np.abs(np.r_[error_a, error_b])))
        ax.axhline(0.0, color="0.5", lw=0.8)
        for bound in (-limit, limit):
            ax.axhline(bound, color="k", lw=0.8, ls=":")
        ax.set_title(f"{titles[key]}\nmax |error| {worst:.2f} %", fontsize=8)
        ax.set_xlabel("$L_a / L_d$", fontsize=9)
    np.atleast_1d(axes)[0].set_ylabel("IK error (%)", fontsize=9)
    handles = [Line2D([], [], color=color, marker="o", lw=0.9, label=f"$L_b$ = {value:.0f} mm")
               for value, color in zip(series, SERIES_COLORS)]
    handles += [Line2D([], [], color="0.3", marker="o", lw=0.9, label="error of $L_a$"),
                Line2D([], [], color="0.3", marker="s", mfc="white", ls="--", lw=0.9, label="error of $L_b$"),
                Line2D([], [], color="k", ls=":", lw=0.8, label=f"±{limit:g} %")]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig
