"""Notebook 10's figures: what is left of the misfit, and what the poses can tell about each term (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .style import SERIES_COLORS, axis_label, series_label

__all__ = ["held_out_residuals", "term_effects"]


def held_out_residuals(held_out, *, floor, labels):
    """Each pose's held-out position and tip-angle error against the measured bend, by series, beside the tracker's floor.

    Parameters
    ----------
    held_out : pandas.DataFrame
        :func:`flexpanel.studies.model_terms.held_out_table`.
    floor : (float, float)
        The tracker's noise floor: position rms (mm), tip-angle rms (deg), drawn as a band.
    labels : dict
        Model key ("geometry", "terms") -> legend text.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2))
    markers = {"geometry": "o", "terms": "s"}
    for ax, column, unit, name, limit in ((axes[0], "position_mm", "mm", "position error", floor[0]),
                                          (axes[1], "dbeta_deg", "deg", "tip-angle error", floor[1])):
        low = 0.0 if column == "position_mm" else -limit
        ax.axhspan(low, limit, color="0.85", zorder=0)
        for k, (series, rows) in enumerate(held_out.groupby("series", sort=True)):
            colour = SERIES_COLORS[k % len(SERIES_COLORS)]
            for key, marker in markers.items():
                ax.plot(rows["beta_deg"], rows[f"{key}_{column}"], marker=marker, color=colour,
                        markerfacecolor=colour if key == "terms" else "none", linestyle="-" if key == "terms" else ":",
                        linewidth=0.8)
        ax.axhline(0.0, color="0.4", linewidth=0.6)
        ax.set_xlabel(axis_label("beta", "deg") + ", measured")
        ax.set_ylabel(f"held-out {name} ({unit})")
    axes[0].set_ylim(bottom=0.0)
    series = [Line2D([], [], color=SERIES_COLORS[k % len(SERIES_COLORS)], marker="o", linestyle="",
                     label=series_label(L_b))
              for k, L_b in enumerate(held_out.groupby("series", sort=True)["L_b"].first())]
    models = [Line2D([], [], color="0.2", marker=markers[key], markerfacecolor="0.2" if key == "terms" else "none",
                     linestyle="-" if key == "terms" else ":", label=text) for key, text in labels.items()]
    band = [plt.Rectangle((0, 0), 1, 1, color="0.85", label="the tracker's noise (rms)")]
    axes[0].legend(handles=series, fontsize=8, loc="upper left", title="series", title_fontsize=8)
    axes[1].legend(handles=models + band, fontsize=8, loc="lower left")
    fig.suptitle("Each Table 1 pose predicted without itself (nested leave-one-out): what the models leave",
                 fontsize=11)
    fig.tight_layout()
    return fig


def term_effects(sensitivity, *, floor):
    """Each term's effect on the poses over its plausible range, and the part no calibrated parameter can make.

    Parameters
    ----------
    sensitivity : pandas.DataFrame
        :func:`flexpanel.studies.model_terms.sensitivity_tables`' ``terms``.
    floor : float
        The tracker's position rms (mm), drawn as a line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(8.0, 5.4))
    y = np.arange(len(sensitivity))[::-1]
    ax.barh(y + 0.2, sensitivity["effect_rms_mm"], height=0.4, color="#7570b3", label="effect over its range")
    ax.barh(y - 0.2, sensitivity["unique_effect_mm"], height=0.4, color="#d95f02",
            label="the part no combination of the calibration's parameters makes")
    ax.axvline(floor, color="0.3", linestyle="--", linewidth=0.8, label="the tracker's noise (position rms)")
    ax.set_yticks(y, [f"{term} ({group})" for term, group in zip(sensitivity["term"], sensitivity["group"])],
                  fontsize=8)
    ax.set_xscale("symlog", linthresh=0.01)
    ax.set_xlim(0.0, 100.0)
    ax.set_xlabel("rms over the poses of the weighted pose change (mm)")
    ax.set_title("What the 15 poses can tell: each term moved across its plausible range (first order)", fontsize=10)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.4, -0.13), ncol=2, frameon=False)
    fig.tight_layout()
    return fig
