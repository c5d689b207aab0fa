"""Recorded timings against real-time budgets, on one logarithmic scale (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.lines import Line2D

from .precision import log10_ticks, log10_values
from .style import SERIES_COLORS

__all__ = ["readable_duration", "timing_chart", "SHORT_NAMES"]

#: Short labels of the recorded quantities (``benchmarks/results_ik.csv``).
SHORT_NAMES = {
    "closed_form_batch": "closed form, per pose in a batch of $10^6$", "closed_form_single": "closed form, one call",
    "closed_form_k_beta_single": "closed form with $k(\\beta) = k_0 + k_2\\beta^2$, one call",
    "numerical_warm": "numerical IK, warm, 1 mm steps (full pose)",
    "numerical_warm_position": "numerical IK, warm, 1 mm steps (position)",
    "numerical_single": "numerical IK, cold (full pose)",
    "numerical_single_position": "numerical IK, cold (position only)",
    "numerical_batch": "numerical IK, per pose in a batch of $10^4$",
    "numerical_batch_measured": "numerical IK, batch, unreachable poses",
    "forward_single": "forward model, one cold solve",
    "shooting_reference": "scipy shooting, one forward pose",
}
_FAMILIES = {"closed_form": ("closed-form IK", SERIES_COLORS[0]),
             "numerical": ("numerical IK (forward model inverted)", SERIES_COLORS[1]),
             "forward": ("forward model", SERIES_COLORS[2]),
             "shooting": ("scipy shooting (yardstick)", SERIES_COLORS[3])}


def readable_duration(seconds):
    """A duration in ns, µs or ms, three significant digits.

    >>> readable_duration(4.56e-3), readable_duration(1.1e-6)
    ('4.56 ms', '1.1 µs')
    """
    for unit, scale in (("ns", 1e-9), ("µs", 1e-6), ("ms", 1e-3)):
        if seconds < 1000 * scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def timing_chart(recorded, *, budgets, targets):
    """Wall time per pose of every recorded timing, with the budgets (vertical lines) and targets (black ticks).

    Parameters
    ----------
    recorded : pandas.DataFrame
        :func:`flexpanel.data.recorded.read_recorded`.
    budgets : dict of str to float
        Label -> seconds (one cycle of a control loop; :data:`flexpanel.data.recorded.REAL_TIME_BUDGETS`).
    targets : dict of str to float
        Quantity -> the benchmark's target, seconds per pose (:data:`flexpanel.data.recorded.BENCHMARK_TARGETS`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    rows = recorded[recorded["seconds_per_pose"].notna()].iloc[::-1].reset_index(drop=True)
    where = recorded.iloc[0]
    low, high = -9, 0  # decades of seconds: a logarithmic axis drawn as log10 on a linear one (.precision)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for i, row in rows.iterrows():
        name, color = next(value for key, value in _FAMILIES.items() if row["quantity"].startswith(key))
        ax.barh(i, log10_values(row["seconds_per_pose"]) - low, left=low, color=color, label=name)
        ax.text(log10_values(max(row["seconds_per_pose"], targets.get(row["quantity"], 0)) * 1.6), i,
                readable_duration(row["seconds_per_pose"]), va="center", fontsize=8,
                bbox={"facecolor": "white", "edgecolor": "none", "pad": 1})
        if row["quantity"] in targets:
            ax.plot([log10_values(targets[row["quantity"]])] * 2, [i - 0.4, i + 0.4], color="black", lw=2)
    for (label, budget), style in zip(budgets.items(), ("--", ":")):
        ax.axvline(log10_values(budget), color="0.3", ls=style, lw=1, label=f"{label} ({budget * 1e3:g} ms)")
    ax.set_yticks(range(len(rows)), [SHORT_NAMES.get(q, q) for q in rows["quantity"]], fontsize=8)
    log10_ticks(ax, "x", low, high)
    ax.set(xlim=(low, high), xlabel="median wall time per pose (s)")
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    if targets:
        unique["this benchmark's target (per pose)"] = Line2D([], [], color="black", marker="|", ms=10, mew=2,
                                                               ls="none")
    ax.legend(unique.values(), unique.keys(), loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=3, fontsize=8)
    ax.set_title(f"Wall time per pose of the IKs and the forward model against control-loop budgets\n"
                 f"recorded {where['date']}, {where['cpus']} CPUs ({where['machine']})", fontsize=9.5)
    ax.grid(axis="y", visible=False)
    return fig
