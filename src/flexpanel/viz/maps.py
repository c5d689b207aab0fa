"""Maps over the lengths and over the reachable positions (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patheffects
from matplotlib.colors import TwoSlopeNorm

from .style import SYMBOLS, axis_label

__all__ = ["workspace_maps", "reachable_maps", "WORKSPACE_LEVELS"]


#: Contour levels (percent) of :func:`workspace_maps`, besides the bound: labelled on the maps themselves.
WORKSPACE_LEVELS = (0.25, 0.5, 1.0)

# White text with a dark outline: legible on every colour of the maps.
_HALO = [patheffects.withStroke(linewidth=2.2, foreground="0.1")]


def _signed_percent(value):
    return f"{value:+g} %".replace("-", "\u2212")  # the typographic minus, as on the axes


def _percent(value):
    return f"{value:g} %"


def _label_points(L_a, L_b, values, level):
    """Where the contour ``level`` crosses the grid's anti-diagonal, away from its two corners (label anchors).

    On a square grid of equal lines the nodes [n-1-j, j] run from (L_a max, L_b min) to
    (L_a min, L_b max), across every contour that closes off a corner; a label there sits
    on its contour, the labels of one corner one above the other.
    """
    n = values.shape[0]
    if values.shape != (n, n) or not np.allclose(L_a[:, 0], L_b[0, :]):
        return []
    j = np.arange(n)
    along = values[n - 1 - j, j] - level
    points = []
    for i in np.flatnonzero(np.sign(along[:-1]) * np.sign(along[1:]) < 0):
        s = i + along[i] / (along[i] - along[i + 1])  # linear interpolation between the nodes
        if 0.03 <= s / (n - 1) <= 0.97:  # labels at a corner would be cut off by the axes
            x = np.interp(s, j, L_a[n - 1 - j, 0])
            points.append((float(x), float(np.interp(s, j, L_b[0, j]))))
    return points


def _labelled_contours(ax, L_a, L_b, values, levels, *, limit, color, fmt):
    """Contours at ``levels`` (dashed) and at ±``limit`` (solid, thick), each labelled with its value where it
    crosses the anti-diagonal (:func:`_label_points`)."""
    for chosen, width, style in ((sorted(levels), 0.9, "--"), ([-limit, limit], 1.8, "-")):
        chosen = [v for v in chosen if values.min() < v < values.max()]
        if not chosen:
            continue
        contours = ax.contour(L_a, L_b, values, levels=chosen, colors=color, linewidths=width, linestyles=style)
        anchors = [point for v in chosen for point in _label_points(L_a, L_b, values, v)]
        if anchors:
            for label in ax.clabel(contours, fmt=fmt, fontsize=9, inline=True, inline_spacing=3, manual=anchors):
                label.set_path_effects(_HALO)
                label.set_color("white")


def workspace_maps(grid, poses, hull, *, limit):
    """The IK's error of L_a, of L_b and the larger of the two over a grid of lengths (notebook 06).

    Every contour carries its value (dashed at 0.25, 0.5 and 1 %, solid at the bound); the
    legend below names the markers and the outlines drawn on all three maps.

    Parameters
    ----------
    grid : flexpanel.studies.workspace.IKOnModel
        On a grid, index [i, j] = (L_a[i], L_b[j]).
    poses : (L_a, L_b)
        Table 1's commanded lengths, drawn on top with their mirror images.
    hull : ndarray, shape (m, 2)
        Vertices (L_a, L_b) of Table 1's range, drawn with its mirror image.
    limit : float
        The bound (percent).

    Returns
    -------
    matplotlib.figure.Figure
    """
    L_a, L_b = poses
    both = np.maximum(np.abs(grid.error_a), np.abs(grid.error_b))
    scale = max(np.abs(grid.error_a).max(), np.abs(grid.error_b).max())
    fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.4), constrained_layout=True)
    extent = dict(shading="nearest", rasterized=True)
    signed = [v for level in WORKSPACE_LEVELS for v in (-level, level)]
    for ax, values, name in ((axes[0], grid.error_a, "L_a"), (axes[1], grid.error_b, "L_b")):
        mesh = ax.pcolormesh(grid.L_a, grid.L_b, values, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -scale, scale), **extent)
        fig.colorbar(mesh, ax=ax, shrink=0.8, label="error (%)")
        _labelled_contours(ax, grid.L_a, grid.L_b, values, signed, limit=limit, color="k", fmt=_signed_percent)
        ax.set_title(f"error of {SYMBOLS[name]}", fontsize=11)
    mesh = axes[2].pcolormesh(grid.L_a, grid.L_b, both, cmap="viridis", vmin=0.0, vmax=scale, **extent)
    fig.colorbar(mesh, ax=axes[2], shrink=0.8, label="|error| (%)")
    _labelled_contours(axes[2], grid.L_a, grid.L_b, both, WORKSPACE_LEVELS, limit=limit, color="w", fmt=_percent)
    axes[2].set_title("the larger of the two |errors|", fontsize=11)
    over = both >= limit  # the grid points past the bound, marked so that they show at any size
    for ax, outline in zip(axes, ("0.2", "0.2", "0.75")):  # light outlines on the dark map
        ax.plot([150, 400], [150, 400], color=outline, lw=0.9, ls=":", label=f"{SYMBOLS['L_a']} = {SYMBOLS['L_b']}: "
                "the straight pose")
        for polygon in (hull, hull[:, ::-1]):  # Table 1's range and its mirror image
            ax.add_patch(plt.Polygon(polygon, closed=True, fill=False, ec=outline, lw=0.9, ls="-."))
        ax.plot(L_a, L_b, "o", ms=5, mfc="w", mec="k", mew=1.0, label="Table 1 inputs")
        ax.plot(L_b, L_a, "o", ms=4, mfc="none", mec=outline if outline != "0.2" else "0.4", mew=0.8,
                label="their mirror images")
        ax.plot(grid.L_a[over], grid.L_b[over], "x", color="red", ms=9, mew=2.0,
                label=f"grid points with an error ≥ {limit:g} % ({int(over.sum())} of {over.size})")
        ax.set(xlabel=axis_label("L_a", "mm"), ylabel=axis_label("L_b", "mm"), aspect="equal", xlim=(144, 406),
               ylim=(144, 406))
        ax.grid(False)
    handles = axes[0].get_lines()
    handles.insert(1, plt.Line2D([], [], color="0.2", lw=0.9, ls="-.", label="Table 1's range and its mirror image"))
    handles.append(plt.Line2D([], [], color="0.5", lw=0.9, ls="--", label="contours, labelled (%)"))
    fig.legend(handles=handles, fontsize=9, loc="outside lower center", ncols=3)
    fig.suptitle(f"Simplified IK against the forward model ({SYMBOLS['k']} = {grid.k:.1f} mm/rad)", fontsize=12)
    return fig


def reachable_maps(surface, poses, off_surface_deg, *, every=5):
    """β over the reachable (x_M, z_M), and how far the measured poses lie off that surface along β (notebook 05b).

    Parameters
    ----------
    surface : dict
        :func:`flexpanel.studies.reachable.reachable_surface`, index [i, j] = (L_a[i], L_b[j]).
    poses : pandas.DataFrame
        Table 1 (``x_M``, ``z_M``, ``beta_deg``).
    off_surface_deg : array_like
        Measured β minus the surface's β at each measured position (deg).
    every : int
        Draw every ``every``-th grid line of constant L_a and of constant L_b.

    Returns
    -------
    matplotlib.figure.Figure
    """
    beta_deg = np.degrees(surface["beta"])
    beta = SYMBOLS["beta"]
    norm = plt.Normalize(beta_deg.min(), beta_deg.max())
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 4.9))
    mesh = ax.pcolormesh(surface["x_M"], surface["z_M"], beta_deg, shading="gouraud", cmap="viridis", norm=norm)
    for i in range(0, beta_deg.shape[0], every):  # lines of constant L_b (columns, solid) and L_a (rows, dashed)
        ax.plot(surface["x_M"][:, i], surface["z_M"][:, i], color="white", lw=0.7, alpha=0.8)
        ax.plot(surface["x_M"][i, :], surface["z_M"][i, :], color="white", lw=0.7, alpha=0.8, ls="--")
    ax.scatter(poses.x_M, poses.z_M, c=poses.beta_deg, cmap="viridis", norm=norm, edgecolors="black", s=40, zorder=3,
               label=f"Table 1, measured\n(colour: measured {beta})")
    ax.plot([], [], color="0.3", lw=0.7, label=f"{SYMBOLS['L_b']} = const (white)")
    ax.plot([], [], color="0.3", lw=0.7, ls="--", label=f"{SYMBOLS['L_a']} = const (white)")
    fig.colorbar(mesh, ax=ax, label=axis_label("beta", "deg"))
    ax.set_title(f"{beta} over the reachable ({SYMBOLS['x_M']}, {SYMBOLS['z_M']})", fontsize=11)
    ax.legend(loc="lower right", fontsize=8, frameon=True, framealpha=0.9, edgecolor="none")  # outside the surface
    ax2.pcolormesh(surface["x_M"], surface["z_M"], np.zeros_like(beta_deg), cmap="Greys", vmin=-2, vmax=8,
                   shading="gouraud")
    off = np.asarray(off_surface_deg, dtype=float)
    largest = np.abs(off).max()
    points = ax2.scatter(poses.x_M, poses.z_M, c=off, cmap="RdBu_r", vmin=-largest, vmax=largest, edgecolors="black",
                         s=45, zorder=3)
    for x, z, value in zip(poses.x_M, poses.z_M, off):
        ax2.annotate(f"{value:+.1f}°".replace("-", "\u2212"), (x, z), xytext=(6, 4), textcoords="offset points",
                     fontsize=8)
    fig.colorbar(points, ax=ax2, label=f"measured {beta} − model {beta} at the measured position (deg)")
    ax2.set_title("how far off the surface the measured poses lie, along " + beta, fontsize=11)
    for axis in (ax, ax2):
        axis.set(xlabel=axis_label("x_M", "mm"), ylabel=axis_label("z_M", "mm"), aspect="equal")
    fig.tight_layout()
    return fig
