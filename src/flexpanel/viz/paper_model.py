"""Figures of the paper's x-force model (Section 2.2, notebook 05b): its tip-slope sweep, and its poses
against the equilibrium model and the measurements (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .precision import log10_ticks, log10_values
from .style import SERIES_COLORS, SYMBOLS, axis_label

__all__ = ["tip_slope_figure", "paper_vs_equilibrium_figure", "SWEEP_STYLES"]

#: Line styles and widths of the length pairs of :func:`tip_slope_figure`, in order: a later curve lying on an
#: earlier one (as the moment residuals of 200/150 and 400/300 mm do as F -> 0) still shows through it.
SWEEP_STYLES = (("-", 1.6), ("--", 1.8), (":", 2.6))


def tip_slope_figure(sweeps, *, L_d):
    """The normal gap and the moment residual of the x-force model with both ends normal to AB, against F_x.

    Parameters
    ----------
    sweeps : sequence of ((L_a, L_b), forces, gap, moment)
        Per pair of lengths (mm): the forces F_x/EI (1/mm^2) and
        :func:`flexpanel.paper_fk.model.tip_slope_sweep` at them.
    L_d : float
        mm.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.8))
    for ((L_a, L_b), forces, gap, moment), color, (style, width) in zip(sweeps, SERIES_COLORS, SWEEP_STYLES):
        label = f"{SYMBOLS['L_a']} = {L_a:.0f}, {SYMBOLS['L_b']} = {L_b:.0f} mm"
        for ax, values in zip(axes, (gap, moment)):
            ax.plot(log10_values(np.asarray(forces) * L_d**2), values, style, color=color, lw=width, label=label)
    decades = [np.floor(log10_values(min(np.min(s[1]) for s in sweeps) * L_d**2)),
               np.ceil(log10_values(max(np.max(s[1]) for s in sweeps) * L_d**2))]
    names = (r"normal gap $(A - B)\cdot n - L_d$ (mm)" + "\n($n$: the unit normal of the panels' ends)",
             rf"{SYMBOLS['L_d']} × moment residual")
    for ax, name in zip(axes, names):
        ax.axhline(0, color="0.5", lw=0.8)
        log10_ticks(ax, "x", *decades)  # a logarithmic axis, drawn as log10 on a linear one (.precision)
        ax.set(xlabel=f"x force, scaled: {axis_label('F_x L_d^2/EI')} ({SYMBOLS['EI']}: bending stiffness)", ylabel=name)
    axes[0].legend(fontsize=8, loc="lower left")
    fig.suptitle("x-force model with both ends normal to AB: closure and moment balance cannot both hold", fontsize=10)
    fig.tight_layout()
    return fig


#: The bars of :func:`paper_vs_equilibrium_figure`: (left, right) of the comparison columns, label, colour.
COMPARISONS = (("paper", "meas", "x-force model (Eq 4 completed) − measured", SERIES_COLORS[1]),
               ("equil", "meas", "equilibrium − measured", SERIES_COLORS[0]),
               ("paper", "equil", "x-force model − equilibrium", SERIES_COLORS[2]))


def paper_vs_equilibrium_figure(comparison, solved):
    """Midpoint distance and tip-angle difference per Table 1 input: x-force model, equilibrium, measurement.

    Parameters
    ----------
    comparison : pandas.DataFrame
        :func:`flexpanel.studies.paper_model.paper_model_vs_equilibrium`.
    solved : array_like of bool
        Where the completed Eq 4 has a solution; the others are marked.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(1, 2, figsize=(9.4, 3.9))
    index = np.arange(len(comparison))
    labels = [f"{a:.0f}/{b:.0f}" for a, b in zip(comparison.L_a, comparison.L_b)]
    for ax, quantity, unit in [(axes[0], "dpos", "mm"), (axes[1], "dbeta", "deg")]:
        for offset, (left, right, name, color) in zip((-0.27, 0.0, 0.27), COMPARISONS):
            ax.bar(index + offset, comparison[f"{quantity}_{left}_{right}_{unit}"], width=0.27, color=color, label=name)
        for i in np.flatnonzero(~np.asarray(solved, dtype=bool)):
            ax.annotate("Eq 4: no solution", (i - 0.27, 0), xytext=(0, 3), textcoords="offset points", rotation=90,
                        fontsize=7, color=SERIES_COLORS[1], ha="center", va="bottom")
        ax.set_xticks(index, labels, rotation=90, fontsize=8)
        ax.set_xlabel(f"{SYMBOLS['L_a']} / {SYMBOLS['L_b']} (mm)")
    axes[0].set_ylabel("midpoint distance (mm)")
    axes[1].set_ylabel(f"tip-angle difference {SYMBOLS['beta']} (deg)")
    axes[1].axhline(0, color="0.5", lw=0.8)
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle("The paper's x-force model (Eq 4 completed), the equilibrium model and Table 1, pose by pose",
                 fontsize=11)
    fig.tight_layout()
    return fig
