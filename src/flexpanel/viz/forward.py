"""Figures of the equilibrium forward model (notebook 05): its convergence, and the residual's what-ifs.

Presentation only.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..formatting import power
from .precision import log10_ticks, log10_values
from .style import SERIES_COLORS, SYMBOLS, axis_label

__all__ = ["ROUND_OFF_FLOOR_MM", "convergence_figure", "residual_causes_figure"]


#: Errors below this (mm) are drawn on it: near it their round-off part, which differs from machine to
#: machine, is already 1e-3 of them (at 1e-11 mm, the default 21 nodes' error, it is most of them).
ROUND_OFF_FLOOR_MM = 1e-8
#: Decades to which the errors are rounded: just above the floor their round-off part is 1e-3 of them.
_LOG_STEP = 0.02


def convergence_figure(convergence, *, default_nodes, alpha, floor=ROUND_OFF_FLOOR_MM):
    """Error of the collocation against the number of nodes per panel, on a logarithmic scale.

    Parameters
    ----------
    convergence : pandas.DataFrame
        :func:`flexpanel.studies.validation.convergence_study` (indexed by node count).
    default_nodes : int
        Marked by a vertical line.
    alpha : float
        The cantilever's load PL²/EI in the study.
    floor : float
        Errors below it (mm) are drawn on it, in a shaded band.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    ax.plot(convergence.index, log10_values(convergence.pose_error_mm, floor, _LOG_STEP), "o-",
            color=SERIES_COLORS[0], label="platform position, 15 Table 1 poses (max)")
    ax.plot(convergence.index, log10_values(convergence.cantilever_error_mm, floor, _LOG_STEP), "s--",
            color=SERIES_COLORS[1],
            label=f"cantilever tip, load {SYMBOLS['alpha']} = $PL^2/EI$ = {alpha:g}, against Bisshopp–Drucker")
    low, high = np.log10(floor) - 1, 0
    ax.axhspan(low, np.log10(floor), color="0.9", lw=0)
    ax.annotate(f"below {power(floor)} mm, drawn on the line: there the last digits vary by machine", (1, np.log10(floor)),
                xycoords=("axes fraction", "data"), xytext=(-4, -3), textcoords="offset points", ha="right",
                va="top", color="0.35", fontsize=8)
    ax.axvline(default_nodes, color="0.5", lw=0.8, ls=":")
    ax.annotate(f"default: {default_nodes}", (default_nodes, 0.5), xycoords=("data", "axes fraction"),
                xytext=(4, 0), textcoords="offset points", color="0.35", fontsize=9)
    log10_ticks(ax, "y", low, high)  # a logarithmic axis, drawn as log10 on a linear one (.precision)
    ax.set(xlabel="collocation nodes per panel", ylabel="error (mm)", ylim=(low, high + 0.3))
    ax.set_title("Chebyshev collocation converges spectrally", fontsize=11)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return fig


def residual_causes_figure(by_straight, by_width, *, L_d):
    """The rms errors over Table 1 against a straight length at the rollers and against the platform width.

    Parameters
    ----------
    by_straight, by_width : pandas.DataFrame
        :func:`flexpanel.studies.validation.residual_what_if`.
    L_d : float
        The nominal width (mm), marked.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, sweep in ((left, by_straight), (right, by_width)):
        ax.plot(sweep.index, sweep.position_rms_mm, "o-", color=SERIES_COLORS[0], label="position (mm)")
        ax.plot(sweep.index, sweep.beta_rms_deg, "s--", color=SERIES_COLORS[1],
                label=f"tip angle {SYMBOLS['beta']} (deg)")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
    left.set_xlabel(f"straight length {SYMBOLS['c']} at the rollers (mm)")
    left.set_ylabel("rms error over Table 1")
    left.set_title("rollers' depth", fontsize=10)
    right.axvline(L_d, color="0.5", lw=0.8, ls=":")
    right.annotate(f"nominal {SYMBOLS['L_d']}", (L_d, 0.97), xycoords=("data", "axes fraction"), xytext=(4, 0),
                   textcoords="offset points", color="0.35", fontsize=9, va="top")
    right.set_xlabel("effective platform width " + axis_label("L_d'", "mm"))
    right.set_title("attachment width", fontsize=10)
    fig.suptitle("Two simple causes of the forward model's error against Table 1: a straight length at the rollers, "
                 "an effective platform width", fontsize=11)
    fig.tight_layout()
    return fig
