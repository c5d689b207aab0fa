"""Figure 6 and its companions: the IK's percent errors of both panels against L_a / L_d (presentation only).

Notebook 04 draws Figure 6 (:func:`figure6`) and the maximum error against k
(:func:`error_vs_k`); notebook 06 draws Figure 6 with noise bands (:func:`figure6_noise`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MultipleLocator

from ..backbone.k import K_GEOMETRY, K_INTERCEPT, K_MEAN_RATIO, K_REVERSED, K_THROUGH_ORIGIN
from .style import SYMBOLS, axis_label, series_label

__all__ = ["error_panel", "error_legend_handles", "error_definition", "figure6", "figure6_noise", "error_vs_k",
           "K_LABELS", "ERROR_LABEL"]

#: The y-label of the error panels; :func:`error_definition` says what the error is.
ERROR_LABEL = "length error (%)"

#: Legend labels of the estimates of k (the row labels of :func:`flexpanel.backbone.k.k_estimates`).
K_LABELS = {
    K_THROUGH_ORIGIN: "least squares through the origin",
    K_MEAN_RATIO: rf"mean of the ratios {SYMBOLS['delta_L']}/{SYMBOLS['beta']}",
    K_INTERCEPT: "least squares with an intercept (slope)",
    K_REVERSED: rf"reversed ({SYMBOLS['beta']} on {SYMBOLS['delta_L']})",
    K_GEOMETRY: "geometry: $k = L_d$",
}

def _signed(value):
    return f"{value:+.2f}".replace("-", "\u2212")  # the typographic minus, as on the axes


# Panel A: filled circles, solid; panel B: open squares, dashed (both in the series' colour).
_PANELS = (("A", "o", "-", -0.006), ("B", "s", "--", 0.006))


def error_panel(ax, L_a_over_L_d, error_a, error_b, *, color, limit, bands=None, title=None):
    """One panel: the errors of L_a (filled circles, solid) and L_b (open squares, dashed), the ±limit lines.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    L_a_over_L_d, error_a, error_b : array_like
        The abscissa and the percent errors of each panel.
    color : colour
    limit : float
        The bound drawn dotted at ±limit (percent).
    bands : ((low_a, high_a), (low_b, high_b)), optional
        Error bars: the band of each error (percent); the two panels' points are then
        shifted slightly apart so that the bars do not overlap.
    title : str, optional
    """
    L_a_over_L_d = np.asarray(L_a_over_L_d, dtype=float)
    for (panel, marker, style, shift), error in zip(_PANELS, (np.asarray(error_a), np.asarray(error_b))):
        fill = color if panel == "A" else "white"
        label = f"panel {panel} ({SYMBOLS['L_' + panel.lower()]})"
        if bands is None:
            ax.plot(L_a_over_L_d, error, marker + style, color=color, mfc=fill, label=label)
        else:
            low, high = (np.asarray(b) for b in (bands[0] if panel == "A" else bands[1]))
            ax.errorbar(L_a_over_L_d + shift, error, yerr=[error - low, high - error], fmt=marker + style, color=color,
                        mfc=fill, capsize=3, lw=1.0, label=label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    for bound in (-limit, limit):
        ax.axhline(bound, color="k", lw=0.8, ls=":")
    if title:
        ax.set_title(title, fontsize=10)


def error_legend_handles(limit, *, bands=False):
    """Legend entries for :func:`error_panel` in black, for one legend of a figure of several panels."""
    handles = [plt.Line2D([], [], color="k", marker=marker, ls=style, mfc="k" if panel == "A" else "white",
                          label=f"panel {panel} ({SYMBOLS['L_' + panel.lower()]})"
                          + (": error and its 95 % band" if bands else ""))
               for panel, marker, style, _ in _PANELS]
    return handles + [plt.Line2D([], [], color="k", lw=0.8, ls=":", label=f"±{limit:g} %, the paper's bound")]


def error_definition(L_d):
    """What the plotted error is, in words and symbols, for a figure's legend title (L_d in mm).

    >>> print(error_definition(210.0))
    length error = 100 ($L_{IK} - L$)/$L$: the simplified IK's length for the measured pose ($x_M$, $z_M$, $\\beta$)
    against the commanded length $L$ ($L_a$ or $L_b$) of each panel; $L_d$ = 210 mm, the panel separation
    """
    return ("length error = 100 ($L_{IK} - L$)/$L$: the simplified IK's length for the measured pose "
            f"({SYMBOLS['x_M']}, {SYMBOLS['z_M']}, {SYMBOLS['beta']})\nagainst the commanded length $L$ "
            f"({SYMBOLS['L_a']} or {SYMBOLS['L_b']}) of each panel; {SYMBOLS['L_d']} = {L_d:g} mm, "
            "the panel separation")


def figure6(errors, *, limit, k, L_d, colors):
    """Figure 6: one panel per Table 1 series with several poses (four, as the paper's panels; which four the paper
    shows its text cannot tell), the errors against L_a/L_d.

    The legend's title defines the error (:func:`error_definition`) and names the poses of
    the series left out (one pose each), with their errors.

    Parameters
    ----------
    errors : pandas.DataFrame
        :func:`flexpanel.backbone.ik.ik_errors` (``L_a``, ``L_b``, ``error_L_a_pct``, ``error_L_b_pct``).
    limit : float
        The bound (percent).
    k, L_d : float
        mm/rad and mm.
    colors : sequence
        One colour per series.

    Returns
    -------
    matplotlib.figure.Figure
    """
    per_L_b = errors.groupby("L_b").size()
    panels = per_L_b.index[per_L_b > 1]  # four panels, as Figure 6 has: the series with several poses
    fig, axes = plt.subplots(2, 2, figsize=(7.6, 6.0), sharex=True, sharey=True, constrained_layout=True)
    for ax, L_b, color in zip(axes.flat, panels, colors):
        rows = errors[errors["L_b"] == L_b]
        error_panel(ax, rows["L_a"] / L_d, rows["error_L_a_pct"], rows["error_L_b_pct"], color=color, limit=limit,
                    title=series_label(L_b))
    axes[0, 0].set_ylim(-2.5, 2.5)
    for ax in axes[-1]:
        ax.set_xlabel(axis_label("L_a/L_d"))
    for ax in axes[:, 0]:
        ax.set_ylabel(ERROR_LABEL)
    note = error_definition(L_d)
    for row in errors[errors["L_b"].isin(per_L_b.index[per_L_b == 1])].itertuples():
        note += (f"\nnot drawn: the single pose of {series_label(row.L_b)} ({SYMBOLS['L_a']} = {row.L_a:.0f} mm), "
                 f"errors {_signed(row.error_L_a_pct)} % ({SYMBOLS['L_a']}), {_signed(row.error_L_b_pct)} % "
                 f"({SYMBOLS['L_b']})")
    fig.legend(handles=error_legend_handles(limit), loc="outside lower center", ncols=3, fontsize=9, title=note,
               title_fontsize=8.5)
    fig.suptitle(f"Figure 6: the simplified IK's length errors on Table 1 ({SYMBOLS['k']} = {k:.1f} mm/rad)",
                 fontsize=11)
    return fig


def figure6_noise(bands, max_refitted, max_fixed, *, limit, sigma_mm, n_samples, L_d, colors):
    """Figure 6 for every series with 95 % bands of tracker noise, and the maximum error's distribution.

    Parameters
    ----------
    bands : pandas.DataFrame
        :func:`flexpanel.studies.noise.noise_bands` (``series``, ``L_a``, ``L_b``, ``error_a_pct``,
        ``low_a_pct``, ``high_a_pct`` and the same for b).
    max_refitted, max_fixed : array_like
        Maximum |error| (percent) per sample, with k refitted and with k fixed.
    limit, sigma_mm : float
        The bound (percent) and the tracker noise (mm).
    n_samples : int
    L_d : float
        mm.
    colors : sequence

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.6), constrained_layout=True)
    axes = axes.ravel()
    for ax, (_, rows), color in zip(axes, bands.groupby("series"), colors):
        error_panel(ax, rows.L_a / L_d, rows.error_a_pct, rows.error_b_pct, color=color, limit=limit,
                    bands=((rows.low_a_pct, rows.high_a_pct), (rows.low_b_pct, rows.high_b_pct)),
                    title=series_label(rows.L_b.iloc[0]))
        ax.set(ylim=(-2.5, 2.5), xlim=(0.85, 2.0), xlabel=axis_label("L_a/L_d"), ylabel=ERROR_LABEL)
    hist = axes[-1]
    bins = np.linspace(1.0, 2.1, 56)
    hist.hist(max_refitted, bins=bins, color="0.6", label=f"{SYMBOLS['k']} refitted to each sample")
    hist.hist(max_fixed, bins=bins, histtype="step", color="k", label=f"{SYMBOLS['k']} fixed")
    hist.axvline(limit, color="k", ls=":", lw=0.8)
    hist.set(xlabel="max |error| over 30 lengths (%)", ylabel="samples", xlim=(1.0, 2.1))
    hist.set_title("maximum error", fontsize=10)
    hist.legend(fontsize=8, loc="upper left")
    fig.legend(handles=error_legend_handles(limit, bands=True), loc="outside lower center", ncols=3, fontsize=9,
               title=error_definition(L_d), title_fontsize=8.5)
    fig.suptitle(f"Figure 6 with 95 % bands of tracker noise ({sigma_mm:.2f} mm RMS per coordinate, assumed; "
                 f"{n_samples} samples)", fontsize=11)
    return fig


def error_vs_k(k_grid, max_by_k, estimates, max_at_estimates, *, k_loo, limit, colors):
    """The maximum IK error over the thirty lengths against k, with the estimates of k marked.

    The estimates within 1 mm/rad of their median lie on top of each other at this scale; an inset
    enlarges them.

    Parameters
    ----------
    k_grid, max_by_k : array_like
        k (mm/rad) and the maximum |error| (percent) there.
    estimates : pandas.Series
        k (mm/rad) by estimate name (:data:`K_LABELS` keys).
    max_at_estimates : array_like
        The maximum |error| at each estimate.
    k_loo : array_like
        The leave-one-out k (their range is shaded).
    limit : float
        The bound (percent).
    colors : sequence

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    inset = ax.inset_axes([0.07, 0.06, 0.29, 0.22])  # below the left branch of the V: empty
    k_values = estimates.to_numpy(dtype=float)
    close_by = np.abs(k_values - np.median(k_values)) < 1.0
    for axis in (ax, inset):
        axis.plot(k_grid, max_by_k, "k-", lw=1.2)
        axis.axhline(limit, color="k", ls=":", lw=0.8)
        axis.axvspan(np.min(k_loo), np.max(k_loo), color="0.85", lw=0,
                     label="range of leave-one-out $k$" if axis is ax else None)
        for (name, value), error, color, marker, size in zip(estimates.items(), max_at_estimates, colors, "osD^v",
                                                             (9, 6, 6, 6, 6)):
            axis.plot(value, error, marker, color=color, ms=size, mfc="none" if size > 6 else color, mew=1.5,
                      label=f"{K_LABELS.get(name, name)}: {value:.1f}" if axis is ax else None)
    lo, hi = k_values[close_by].min(), k_values[close_by].max()
    errors_near = np.asarray(max_at_estimates, dtype=float)[close_by]
    inset.set(xlim=(lo - 0.4, hi + 0.4), ylim=(errors_near.min() - 0.12, errors_near.max() + 0.12))
    inset.xaxis.set_major_locator(MultipleLocator(0.5))
    inset.yaxis.set_major_locator(MultipleLocator(0.1))
    inset.tick_params(labelsize=7)
    inset.grid(False)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")
    ax.set(xlabel=axis_label("k", "mm/rad"), ylabel="max |error| over 30 lengths (%)")
    ax.set_title(f"the simplified IK's largest |length error| on Table 1 against Eq 20's {SYMBOLS['k']}", fontsize=11)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7.5, loc="upper center", title="$k$ (mm/rad)", title_fontsize=8)
    fig.tight_layout()
    return fig
