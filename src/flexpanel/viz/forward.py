"""Figures of the equilibrium forward model (notebook 05): its convergence, and the residual's what-ifs.

Presentation only.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from .style import SERIES_COLORS, SYMBOLS, axis_label

__all__ = ["convergence_figure", "residual_causes_figure"]


def convergence_figure(convergence, *, default_nodes, alpha):
    """Error of the collocation against the number of nodes per panel, on a logarithmic scale.

    Parameters
    ----------
    convergence : pandas.DataFrame
        :func:`flexpanel.studies.validation.convergence_study` (indexed by node count).
    default_nodes : int
        Marked by a vertical line.
    alpha : float
        The cantilever's load PL²/EI in the study.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    ax.semilogy(convergence.index, convergence.pose_error_mm, "o-", color=SERIES_COLORS[0],
                label="platform position, 15 Table 1 poses (max)")
    ax.semilogy(convergence.index, convergence.cantilever_error_mm, "s--", color=SERIES_COLORS[1],
                label=f"cantilever tip, {SYMBOLS['alpha']} = {alpha:g}, against Bisshopp–Drucker")
    ax.axvline(default_nodes, color="0.5", lw=0.8, ls=":")
    ax.annotate(f"default: {default_nodes}", (default_nodes, 0.5), xycoords=("data", "axes fraction"),
                xytext=(4, 0), textcoords="offset points", color="0.35", fontsize=9)
    ax.set(xlabel="collocation nodes per panel", ylabel="error (mm)")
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
    fig.tight_layout()
    return fig
