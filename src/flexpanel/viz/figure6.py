"""Figure 6-style panels: the IK's percent errors of both panels against L_a / L_d (presentation only)."""

from __future__ import annotations

__all__ = ["error_panel"]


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
    for panel, error, marker, fill, style, shift in (("A", error_a, "o", color, "-", -0.006),
                                                      ("B", error_b, "s", "white", "--", 0.006)):
        label = f"panel {panel} ($L_{panel.lower()}$)"
        if bands is None:
            ax.plot(L_a_over_L_d, error, marker + style, color=color, mfc=fill, label=label)
        else:
            low, high = bands[0] if panel == "A" else bands[1]
            ax.errorbar(L_a_over_L_d + shift, error, yerr=[error - low, high - error], fmt=marker + style, color=color,
                        mfc=fill, capsize=3, lw=1.0, label=label)
    ax.axhline(0.0, color="0.5", lw=0.8)
    for bound in (-limit, limit):
        ax.axhline(bound, color="k", lw=0.8, ls=":")
    if title:
        ax.set_title(title, fontsize=9)
