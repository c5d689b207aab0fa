"""The k of Eq 20 against the bend: the equilibrium model, constant curvature and the data (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .style import SERIES_COLORS

__all__ = ["k_model_figure", "RATIO_STYLES"]

#: Colour and line style of each stiffness ratio's curve (others get grey dash-dots).
RATIO_STYLES = {0.5: ("#2166ac", "--"), 1.0: ("0.15", "-"), 2.0: ("#b2182b", "-.")}


def _data_panel(ax, curves, at_poses, by_series, *, L_d, data_fit, data_growth):
    for i, (short, line) in enumerate(curves[curves.direction == 1].groupby("L_short")):
        color = SERIES_COLORS[i % len(SERIES_COLORS)]
        line = line.sort_values("beta_deg")
        ax.plot(line.beta_deg, line.k_mm_per_rad, "-", color=color, lw=1.4)
        poses = at_poses[at_poses.L_b == short]
        fit = by_series[by_series.L_b == short]
        ax.errorbar(fit.beta_weighted_deg, fit.k_mm_per_rad, yerr=fit.std_error_mm_per_rad, fmt="D", color=color,
                    mfc="white", ms=7, capsize=3, lw=1.0, zorder=2)
        ax.plot(poses.beta_deg, poses.ratio_mm_per_rad, "o", color=color, ms=4.5, zorder=3)  # inside its diamond
    k, k_se = data_fit
    ax.axhspan(k - k_se, k + k_se, color="0.6", alpha=0.35, lw=0)
    ax.axhline(L_d, color="k", ls="--", lw=1.0)
    growth = []
    if data_growth is not None:
        k0, k2 = data_growth
        beta = np.linspace(0.0, np.radians(at_poses.beta_deg.max()), 60)
        growth = ax.plot(np.degrees(beta), k0 + k2 * beta**2, color="0.25", ls=":", lw=1.6,
                         label=r"data: fit $k_0 + k_2\beta^2$")
    ax.set(xlabel=r"tip angle $\beta$ (deg)", ylabel=r"$k = \Delta L/\beta$ (mm/rad)")
    ax.set_title(r"(a) equal panels ($EI_B = EI_A$): model and Table 1, $L_a > L_b$", fontsize=11)
    ax.set_xlim(left=0.0)
    styles = [Line2D([], [], color="0.3", lw=1.4, label="model (equilibrium)"),
              Line2D([], [], color="0.3", marker="o", ls="none", ms=4.5, label="data: each pose"),
              Line2D([], [], color="0.3", marker="D", mfc="white", ls="none", ms=7,
                     label="data: fit per series ± standard error (from the\nscatter of all poses, so that a one-pose "
                     "series has one)"),
              Patch(color="0.6", alpha=0.35, label="data: fit over all poses ± standard error"),
              Line2D([], [], color="k", ls="--", lw=1.0, label=f"constant curvature: $k = L_d$ ({L_d:g} mm/rad)")]
    series = [Patch(color=SERIES_COLORS[i % len(SERIES_COLORS)], label=f"{short:.0f}")
              for i, short in enumerate(sorted(curves.L_short.unique()))]
    return styles[:4] + growth + styles[4:], series


def _ratio_panel(ax, stiffness_curves, *, L_d):
    handles = []
    for ratio, curve in stiffness_curves.groupby("stiffness_ratio"):
        color, style = RATIO_STYLES.get(float(ratio), ("0.5", ":"))
        ordered = curve.sort_values("beta_deg")
        (line,) = ax.plot(ordered.beta_deg, ordered.k_mm_per_rad, style, color=color, lw=1.5,
                          label=f"model, $EI_B/EI_A$ = {ratio:g}")
        handles.append(line)
    handles.append(ax.axhline(L_d, color="k", ls="--", lw=1.0, label="constant curvature: $k = L_d$"))
    short = stiffness_curves.L_short.iloc[0]
    ax.set(xlabel=r"tip angle $\beta$ (deg)", ylabel=r"$k = \Delta L/\beta$ (mm/rad)")
    ax.set_title(f"(b) panels of unequal bending stiffness $EI$, the shorter one {short:.0f} mm", fontsize=11)
    for x, text, align in ((0.98, "$L_a > L_b$", "right"), (0.02, "$L_b > L_a$", "left")):
        ax.text(x, 0.03, text, transform=ax.transAxes, ha=align, va="bottom", fontsize=9)
    return handles


def k_model_figure(curves, at_poses, by_series, stiffness_curves, *, L_d, data_fit, data_growth=None):
    """ΔL/β against β: the model along Table 1's series with the data, and the model for unequal panels.

    Parameters
    ----------
    curves : pandas.DataFrame
        :func:`flexpanel.studies.k_model.k_over_workspace` (its direction +1 rows are drawn).
    at_poses : pandas.DataFrame
        :func:`flexpanel.studies.k_model.model_k_at_poses`: the measured ratios per pose.
    by_series : pandas.DataFrame
        :func:`flexpanel.studies.k_model.model_k_by_series`: the data's fit per series, drawn
        at its weighted tip angle with its standard error.
    stiffness_curves : pandas.DataFrame
        :func:`flexpanel.studies.k_model.k_vs_stiffness_ratio` (one shorter-panel length).
    L_d : float, keyword-only
        The constant-curvature k (mm/rad).
    data_fit : (float, float), keyword-only
        The data's k through the origin and its standard error (mm/rad), drawn as a band.
    data_growth : (float, float), optional
        The data's k0 (mm/rad) and k2 (mm/rad³) of
        :func:`flexpanel.studies.k_model.fit_k_growth`, drawn as k0 + k2 β².

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (left, right) = plt.subplots(1, 2, figsize=(11.0, 4.9), constrained_layout=True)
    left_handles, series = _data_panel(left, curves, at_poses, by_series, L_d=L_d, data_fit=data_fit,
                                       data_growth=data_growth)
    right_handles = _ratio_panel(right, stiffness_curves, L_d=L_d)
    low = min(left.get_ylim()[0], right.get_ylim()[0])
    high = max(left.get_ylim()[1], right.get_ylim()[1])
    for ax in (left, right):
        ax.set_ylim(low, high)  # the same scale
    left.add_artist(left.legend(handles=series, fontsize=8, loc="lower right", ncols=len(series), handlelength=1.0,
                                columnspacing=1.0, title="colour: the series' $L_b$ (mm)", title_fontsize=8))
    left.legend(handles=left_handles, fontsize=8, loc="upper left")
    right.legend(handles=right_handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 0.9))
    fig.suptitle(r"Eq 20's $k$ as $\Delta L/\beta$ ($\Delta L = L_a - L_b$) against the tip angle: the equilibrium "
                 "model, constant curvature and Table 1", fontsize=12)
    right.set_xlim(-np.abs(stiffness_curves.beta_deg).max() * 1.05, np.abs(stiffness_curves.beta_deg).max() * 1.05)
    return fig
