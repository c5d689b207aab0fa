"""A drawing of the 2R pseudo-rigid-body model of Figure 3 (presentation only).

The mechanism's topology comes from :data:`flexpanel.prbm.mobility.FIGURE3_PRBM`; this module only
places its pairs on the page (an illustrative bent pose, in mm) and draws them.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle, Rectangle

from ..prbm.mobility import FIGURE3_PRBM, GROUND, count_links_and_pairs, mechanism_mobility
from .style import SYMBOLS, axis_label

__all__ = ["FIGURE3_LAYOUT", "draw_prbm", "figure3"]

#: Where each pair of Figure 3 is drawn (x, z in mm): an illustrative pose bent toward -Z,
#: the platform (part 3) at about 40 degrees, the sliders a and f on the roller axes z = 0
#: and z = -L_d.
FIGURE3_LAYOUT = {
    "a": (-40.0, 0.0),
    "b": (70.0, 0.0),
    "c": (235.0, -80.0),
    "d": (100.0, -241.0),
    "e": (45.0, -212.0),
    "f": (-40.0, -210.0),
}


#: Label offsets (mm) where the default (up and right of the pair) would sit on a link.
LABEL_OFFSETS = {"d": (-40.0, -16.0)}


def _body_ends(pairs):
    """For each moving body, the two pairs it carries (each body here has exactly two)."""
    ends = {}
    for p in pairs:
        for body in (p.body_1, p.body_2):
            if body != GROUND:
                ends.setdefault(body, []).append(p.name)
    return ends


def draw_prbm(ax, pairs=FIGURE3_PRBM, layout=FIGURE3_LAYOUT, platform="part 3"):
    """Draw the pairs (R as circles, P as sliders on a grounded rail) and the links between them.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    pairs : sequence of flexpanel.prbm.mobility.Pair
    layout : dict
        Pair name -> (x, z) position.
    platform : str
        The body drawn as the moving platform.
    """
    for body, (p1, p2) in _body_ends(pairs).items():
        (x1, z1), (x2, z2) = layout[p1], layout[p2]
        is_platform = body == platform
        ax.plot([x1, x2], [z1, z2], color="#7570b3" if is_platform else "0.2",
                lw=6 if is_platform else 3, solid_capstyle="round", zorder=2)
        xm, zm = 0.5 * (x1 + x2), 0.5 * (z1 + z2)
        dx, dz = x2 - x1, z2 - z1
        nx, nz = -dz / np.hypot(dx, dz), dx / np.hypot(dx, dz)  # label beside the link
        ax.annotate(body + (" (platform)" if is_platform else ""), (xm, zm),
                    xytext=(xm + 16 * nx, zm + 16 * nz), ha="center", va="center", fontsize=9)
    for p in pairs:
        x, z = layout[p.name]
        if p.kind == "R":
            ax.add_patch(Circle((x, z), 6, facecolor="white", edgecolor="black", lw=1.5, zorder=3))
            dx, dz = LABEL_OFFSETS.get(p.name, (10.0, 10.0))
            ax.annotate(f"{p.name} (R)", (x, z), xytext=(x + dx, z + dz), fontsize=9, color="#d95f02")
        elif p.kind == "P":
            # A slider block on its rail; the rail is part of the ground (hatched below it).
            ax.plot([x - 45, x + 35], [z - 7, z - 7], color="black", lw=1.2, zorder=1)
            ax.add_patch(Rectangle((x - 45, z - 13), 80, 6, hatch="////", fill=False, lw=0, zorder=1))
            ax.add_patch(Rectangle((x - 14, z - 7), 28, 14, facecolor="white", edgecolor="black", lw=1.5, zorder=3))
            ax.annotate(f"{p.name} (P)", (x, z), xytext=(x - 14, z + 12), fontsize=9, color="#d95f02")
    ax.set_aspect("equal")
    ax.set_xlabel(axis_label("x", "mm"))
    ax.set_ylabel(axis_label("z", "mm"))


def figure3(pairs=FIGURE3_PRBM):
    """Figure 3 drawn from its data, titled with the count of Eq 11 (links n, lower pairs P_L, mobility D_f).

    Returns
    -------
    matplotlib.figure.Figure
    """
    counts = count_links_and_pairs(pairs)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    draw_prbm(ax, pairs)
    ax.set_title(f"Figure 3 as data: {SYMBOLS['n']} = {counts['n_links']} links, {SYMBOLS['P_L']} = "
                 f"{counts['n_lower_pairs']} lower pairs,\nso by Eq 11 the mobility {SYMBOLS['D_f']} = "
                 f"{mechanism_mobility(pairs)}", fontsize=11)
    ax.set_xlim(-100, 290)
    ax.set_ylim(-290, 40)
    return fig
