"""Maps over the lengths and over the reachable positions (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patheffects
from matplotlib.colors import TwoSlopeNorm
from matplotlib.path import Path

from .style import SYMBOLS, axis_label

__all__ = ["workspace_maps", "reachable_maps", "WORKSPACE_LEVELS"]


#: Contour levels (percent) of :func:`workspace_maps`, besides the bound: labelled on the maps themselves.
WORKSPACE_LEVELS = (0.25, 0.5, 1.0)

# White text with a dark outline: legible on every colour of the maps.
_HALO = [patheffects.withStroke(linewidth=2.2, foreground="0.1")]


def _signed_value(value):
    return f"{value:+g}".replace("-", "\u2212")  # the typographic minus, as on the axes


def _value(value):
    return f"{value:g}"


#: Where on each contour of one corner its label sits, from the contour nearest the corner outward: the
#: offset along the diagonal (x + y) from the anti-diagonal, in sides of the map. Neighbours alternate
#: either side of it, so that their labels stand apart along the contours and not only across them (where
#: neighbours lie little more than a label's height apart); none sits on the anti-diagonal itself, which
#: passes through markers (Table 1's (150, 400), (200, 350), ... and their mirror images).
LABEL_STAGGER = (-0.1, 0.1)


def _label_points(contours, lo, hi, *, avoid=None, margin=0.03, stagger=LABEL_STAGGER, window=0.08):
    """Label anchors on the contours of a square map [lo, hi]² that close off its corners.

    Each contour line gets one anchor near x + y = lo + hi + ``stagger[rank]`` · (hi − lo), ``rank``
    counting the lines of its corner (above or below the diagonal) from the corner outward: of the
    line's points within ``window`` sides of that (in x + y), the one farthest from the points
    ``avoid`` (markers a label would cover), or the nearest to it without them. Only the line's part
    farther than ``margin`` sides from the map's edge counts (a label there is cut off); a line
    shorter than a twentieth of the side there gets none.
    """
    inner_lo, inner_hi = lo + margin * (hi - lo), hi - margin * (hi - lo)
    lines = []
    for path in contours.get_paths():
        starts = np.flatnonzero(path.codes == Path.MOVETO) if path.codes is not None else [0]
        for vertices in np.split(path.vertices, starts[1:]):  # every vertex (to_polygons would simplify)
            if len(vertices) < 2:
                continue
            length = np.r_[0.0, np.cumsum(np.hypot(*np.diff(vertices, axis=0).T))]
            at = np.linspace(0.0, length[-1], 400)  # evenly along the line, so that clipping keeps its shape
            dense = np.column_stack([np.interp(at, length, vertices[:, 0]), np.interp(at, length, vertices[:, 1])])
            inside = dense[np.all((dense >= inner_lo) & (dense <= inner_hi), axis=1)]
            if len(inside) < 2 or np.hypot(*np.ptp(inside, axis=0)) < 0.05 * (hi - lo):
                continue
            inside = inside[np.argsort(inside.sum(axis=1), kind="stable")]  # along the diagonal
            lines.append((float(np.mean(inside[:, 1] - inside[:, 0])), inside))
    points = []
    for above in (True, False):  # the two corners, each from the contour nearest it outward
        corner = sorted((line for line in lines if (line[0] > 0) == above), key=lambda line: -abs(line[0]))
        for rank, (_, inside) in enumerate(corner):
            off = np.abs(inside.sum(axis=1) - (lo + hi + stagger[rank % len(stagger)] * (hi - lo)))
            within = off <= max(window * (hi - lo), off.min())
            near = inside[within]
            if avoid is None or not len(avoid):
                best = near[np.argmin(off[within])]
            else:
                gaps = near[:, None, :] - np.asarray(avoid, dtype=float)[None, :, :]
                best = near[np.argmax(np.min(np.hypot(gaps[..., 0], gaps[..., 1]), axis=1))]
            points.append((float(best[0]), float(best[1])))
    return points


def _labelled_contours(ax, L_a, L_b, values, levels, *, limit, color, fmt, lo, hi, avoid=None):
    """Contours at ``levels`` (dashed) and at ±``limit`` (solid, thick), each labelled with its value on a square
    map [lo, hi]² (:func:`_label_points`)."""
    for chosen, width, style in ((sorted(levels), 0.9, "--"), ([-limit, limit], 1.8, "-")):
        chosen = [v for v in chosen if values.min() < v < values.max()]
        if not chosen:
            continue
        contours = ax.contour(L_a, L_b, values, levels=chosen, colors=color, linewidths=width, linestyles=style)
        anchors = _label_points(contours, lo, hi, avoid=avoid)
        if anchors:
            for label in ax.clabel(contours, fmt=fmt, fontsize=9, inline=True, inline_spacing=3, manual=anchors):
                label.set_path_effects(_HALO)
                label.set_color("white")


def workspace_maps(grid, poses, hull, *, limit):
    """The IK's error of L_a, of L_b and the larger of the two over a grid of lengths (notebook 06).

    Every contour carries its value in percent (dashed at :data:`WORKSPACE_LEVELS`, solid at the
    bound), the labels of one corner apart along their contours and beside the markers
    (:func:`_label_points`); the legend below defines the error and names the markers, the
    outlines and the contours (black on the signed maps, white on the third) drawn on the maps.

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
    fig, axes = plt.subplots(1, 3, figsize=(14.0, 5.4), gridspec_kw=dict(
        left=0.05, right=0.93, bottom=0.28, top=0.9, wspace=0.6))  # maps large enough for their labels
    colour_bar = dict(bounds=[1.05, 0.1, 0.05, 0.8])  # right of its map
    extent = dict(shading="nearest", rasterized=True)
    signed = [v for level in WORKSPACE_LEVELS for v in (-level, level)]
    labelling = dict(lo=float(min(grid.L_a.min(), grid.L_b.min())), hi=float(max(grid.L_a.max(), grid.L_b.max())),
                     avoid=np.r_[np.column_stack([L_a, L_b]), np.column_stack([L_b, L_a])])  # beside the markers
    for ax, values, name in ((axes[0], grid.error_a, "L_a"), (axes[1], grid.error_b, "L_b")):
        mesh = ax.pcolormesh(grid.L_a, grid.L_b, values, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -scale, scale), **extent)
        _labelled_contours(ax, grid.L_a, grid.L_b, values, signed, limit=limit, color="k", fmt=_signed_value,
                           **labelling)
        ax.set_title(f"length error of {SYMBOLS[name]}", fontsize=11)
    fig.colorbar(mesh, cax=axes[1].inset_axes(**colour_bar), label="length error (%), both maps")  # one scale
    mesh = axes[2].pcolormesh(grid.L_a, grid.L_b, both, cmap="viridis", vmin=0.0, vmax=scale, **extent)
    fig.colorbar(mesh, cax=axes[2].inset_axes(**colour_bar), label="|length error| (%)")
    _labelled_contours(axes[2], grid.L_a, grid.L_b, both, WORKSPACE_LEVELS, limit=limit, color="w", fmt=_value,
                       **labelling)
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
        ax.set(xlabel=axis_label("L_a", "mm"), ylabel=axis_label("L_b", "mm"), xlim=(144, 406), ylim=(144, 406))
        ax.set_box_aspect(1.0)  # equal scales (the same limits), and a layout that fills the figure
        ax.grid(False)
    handles = axes[0].get_lines()
    handles.insert(1, plt.Line2D([], [], color="0.2", lw=0.9, ls="-.", label="Table 1's range and its mirror image"))
    signed_levels = ", ".join(f"±{v:g}" for v in WORKSPACE_LEVELS)
    handles += [plt.Line2D([], [], color=color, lw=0.9, ls="--", path_effects=effects, label=label)
                for color, effects, label in (  # as drawn: black on the signed maps, white on the third
                    ("k", None, f"contours of the errors, labelled (%):\n{signed_levels} (solid: ±{limit:g})"),
                    ("w", _HALO, "contours of the larger |error|, labelled (%):\n"
                     f"{', '.join(map(_value, WORKSPACE_LEVELS))} (solid: {limit:g})"))]
    fig.legend(handles=handles, fontsize=9, loc="lower center", ncols=3, title_fontsize=9,
               title="length error = 100 ($L_{IK} - L$)/$L$: the simplified IK's length $L_{IK}$ for the forward "
               f"model's pose at ({SYMBOLS['L_a']}, {SYMBOLS['L_b']}), against the commanded length $L$")
    fig.suptitle(f"Simplified IK ({SYMBOLS['k']} = {grid.k:.1f} mm/rad) against the forward model, {SYMBOLS['L_a']} "
                 f"and {SYMBOLS['L_b']} from {labelling['lo']:g} to {labelling['hi']:g} mm ({grid.L_a.shape[0]} × "
                 f"{grid.L_a.shape[1]} grid)", fontsize=12)
    return fig


def _label_line_end(ax, x, z, text, *, distance=9.0):
    """``text`` beyond the last point of the line (x, z), along its last segment, ``distance`` points away."""
    step = np.array([x[-1] - x[-2], z[-1] - z[-2]])
    step = step / np.hypot(*step)
    ax.annotate(text, (x[-1], z[-1]), xytext=tuple(distance * step), textcoords="offset points", fontsize=8,
                ha="center" if abs(step[0]) < 0.4 else ("left" if step[0] > 0 else "right"),
                va="center" if abs(step[1]) < 0.4 else ("bottom" if step[1] > 0 else "top"))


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
    x_M, z_M = surface["x_M"], surface["z_M"]
    norm = plt.Normalize(beta_deg.min(), beta_deg.max())
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 5.6))
    mesh = ax.pcolormesh(x_M, z_M, beta_deg, shading="gouraud", cmap="viridis", norm=norm)
    for i in range(0, beta_deg.shape[0], every):  # lines of constant L_b (columns, solid) and L_a (rows, dashed)
        ax.plot(x_M[:, i], z_M[:, i], color="white", lw=0.7, alpha=0.8)
        ax.plot(x_M[i, :], z_M[i, :], color="white", lw=0.7, alpha=0.8, ls="--")
        for name, line_x, line_z, value in (("L_b", x_M[::-1, i], z_M[::-1, i], surface["L_b"][0, i]),
                                            ("L_a", x_M[i, :], z_M[i, :], surface["L_a"][i, 0])):
            _label_line_end(ax, line_x, line_z, f"{SYMBOLS[name]} = {value:g}")  # L_b at the L_a-min end, ...
    ax.scatter(poses.x_M, poses.z_M, c=poses.beta_deg, cmap="viridis", norm=norm, edgecolors="black", s=40, zorder=3,
               label=f"Table 1, measured (colour: measured {beta})")
    ax.plot([], [], color="0.3", lw=0.7, label=f"{SYMBOLS['L_b']} = const, mm (white, solid)")
    ax.plot([], [], color="0.3", lw=0.7, ls="--", label=f"{SYMBOLS['L_a']} = const, mm (white, dashed)")
    fig.colorbar(mesh, ax=ax, label=f"model {axis_label('beta', 'deg')}", shrink=0.85)
    ax.set_title(f"the model's {beta} over the reachable ({SYMBOLS['x_M']}, {SYMBOLS['z_M']})", fontsize=11)
    ax2.pcolormesh(x_M, z_M, np.zeros_like(beta_deg), cmap="Greys", vmin=-2, vmax=8, shading="gouraud")
    off = np.asarray(off_surface_deg, dtype=float)
    largest = np.abs(off).max()
    points = ax2.scatter(poses.x_M, poses.z_M, c=off, cmap="RdBu_r", vmin=-largest, vmax=largest, edgecolors="black",
                         s=45, zorder=3)
    for x, z, value in zip(poses.x_M, poses.z_M, off):
        ax2.annotate(f"{value:+.1f}°".replace("-", "\u2212"), (x, z), xytext=(6, 4), textcoords="offset points",
                     fontsize=8)
    fig.colorbar(points, ax=ax2, label=f"measured {beta} − model {beta} at the measured position (deg)", shrink=0.85)
    ax2.set_title("how far off the surface the measured poses lie, along " + beta, fontsize=11)
    edge = np.r_[np.column_stack([x_M[:, 0], z_M[:, 0]]), np.column_stack([x_M[-1, :], z_M[-1, :]]),
                 np.column_stack([x_M[::-1, -1], z_M[::-1, -1]]), np.column_stack([x_M[0, ::-1], z_M[0, ::-1]])]
    margin = 0.12 * max(np.ptp(x_M), np.ptp(z_M))  # room for the lines' labels outside the surface
    for axis in (ax, ax2):
        axis.plot(edge[:, 0], edge[:, 1], color="0.25", lw=0.9, label=f"edge: {SYMBOLS['L_a']}, {SYMBOLS['L_b']} = "
                  f"{surface['L_a'].min():g} or {surface['L_a'].max():g} mm")  # smooth, over the mesh's steps
        axis.set(xlabel=axis_label("x_M", "mm"), ylabel=axis_label("z_M", "mm"), aspect="equal",
                 xlim=(x_M.min() - margin, x_M.max() + margin), ylim=(z_M.min() - 0.3 * margin, z_M.max() + margin))
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncols=2, fontsize=8.5)  # below the maps: no pose covered
    fig.suptitle(f"The equilibrium model's reachable poses, {SYMBOLS['L_a']} and {SYMBOLS['L_b']} from "
                 f"{surface['L_a'].min():g} to {surface['L_a'].max():g} mm: a surface in ({SYMBOLS['x_M']}, "
                 f"{SYMBOLS['z_M']}, {beta}), and Table 1 against it", fontsize=12)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return fig
