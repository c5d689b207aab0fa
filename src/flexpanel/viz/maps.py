"""Maps over the lengths and over the reachable positions (presentation only)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import TwoSlopeNorm

__all__ = ["workspace_maps", "reachable_maps"]


def workspace_maps(grid, poses, hull, *, limit):
    """The IK's error of L_a, of L_b and the larger of the two over a grid of lengths (notebook 06).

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
    fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.6), constrained_layout=True)
    extent = dict(shading="nearest", rasterized=True)
    for ax, values, title in ((axes[0], grid.error_a, "error of $L_a$ (%)"), (axes[1], grid.error_b, "error of $L_b$ (%)")):
        mesh = ax.pcolormesh(grid.L_a, grid.L_b, values, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -scale, scale), **extent)
        fig.colorbar(mesh, ax=ax, shrink=0.85)
        ax.contour(grid.L_a, grid.L_b, values, levels=[-limit, limit], colors="k", linewidths=1.2)
        ax.contour(grid.L_a, grid.L_b, values, levels=[-1.0, 1.0], colors="k", linewidths=0.6, linestyles="--")
        ax.contour(grid.L_a, grid.L_b, values, levels=[-0.5, 0.5], colors="0.5", linewidths=0.5, linestyles="--")
        ax.set_title(title, fontsize=10)
    mesh = axes[2].pcolormesh(grid.L_a, grid.L_b, both, cmap="viridis", vmin=0.0, vmax=scale, **extent)
    fig.colorbar(mesh, ax=axes[2], shrink=0.85)
    right_levels = [0.1, 0.25, 0.5, 1.0, limit]
    levels = axes[2].contour(grid.L_a, grid.L_b, both, levels=right_levels, colors="w", linewidths=0.7)
    axes[2].clabel(levels, fmt="%.2g %%", fontsize=7)
    over = both >= limit  # the grid points past the bound, marked so that they show at any size
    axes[2].set_title(f"larger of the two |errors| (%); red ×: ≥ {limit:g} %", fontsize=10)
    for ax in axes:
        ax.plot([150, 400], [150, 400], color="0.3", lw=0.8, ls=":")  # L_a = L_b: the straight pose
        for polygon in (hull, hull[:, ::-1]):  # Table 1's range and its mirror image
            ax.add_patch(plt.Polygon(polygon, closed=True, fill=False, ec="0.2", lw=0.8, ls="-."))
        ax.plot(L_a, L_b, "o", ms=5, mfc="w", mec="k", mew=1.0, label="Table 1 inputs")
        ax.plot(L_b, L_a, "o", ms=4, mfc="none", mec="0.4", mew=0.8, label="mirror images")
        ax.set(xlabel="$L_a$ (mm)", ylabel="$L_b$ (mm)", aspect="equal", xlim=(144, 406), ylim=(144, 406))
        ax.grid(False)
    axes[2].plot(grid.L_a[over], grid.L_b[over], "x", color="red", ms=9, mew=2.0,
                 label=f"grid points with an error ≥ {limit:g} % ({int(over.sum())} of {over.size})")
    fig.legend(handles=axes[0].get_lines()[-2:] + axes[2].get_lines()[-1:], fontsize=7, loc="outside lower center",
               ncols=3)
    fig.suptitle(
        f"Simplified IK against the forward model (k = {grid.k:.1f} mm/rad). Left, centre: solid black ±{limit:g} %, "
        "dashed black ±1 %, dashed grey ±0.5 %; right: white contours at " + ", ".join(f"{v:g}" for v in right_levels)
        + " %.\nAll: dash-dot, Table 1's range and its mirror; dotted, $L_a = L_b$", fontsize=10)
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
    norm = plt.Normalize(beta_deg.min(), beta_deg.max())
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.5, 4.8))
    mesh = ax.pcolormesh(surface["x_M"], surface["z_M"], beta_deg, shading="gouraud", cmap="viridis", norm=norm)
    for i in range(0, beta_deg.shape[0], every):  # lines of constant L_b (columns, solid) and L_a (rows, dashed)
        ax.plot(surface["x_M"][:, i], surface["z_M"][:, i], color="white", lw=0.6, alpha=0.7)
        ax.plot(surface["x_M"][i, :], surface["z_M"][i, :], color="white", lw=0.6, alpha=0.7, ls="--")
    ax.scatter(poses.x_M, poses.z_M, c=poses.beta_deg, cmap="viridis", norm=norm, edgecolors="black", s=40, zorder=3,
               label="Table 1, measured\n(colour: measured β)")
    fig.colorbar(mesh, ax=ax, label="β (deg)")
    ax.set_title("β over the reachable $(x_M, z_M)$: white lines $L_b$ (solid), $L_a$ (dashed) = const", fontsize=8)
    ax.legend(loc="upper right", fontsize=8)
    ax2.pcolormesh(surface["x_M"], surface["z_M"], np.zeros_like(beta_deg), cmap="Greys", vmin=-2, vmax=8,
                   shading="gouraud")
    off = np.asarray(off_surface_deg, dtype=float)
    largest = np.abs(off).max()
    points = ax2.scatter(poses.x_M, poses.z_M, c=off, cmap="RdBu_r", vmin=-largest, vmax=largest, edgecolors="black",
                         s=45, zorder=3)
    for x, z, value in zip(poses.x_M, poses.z_M, off):
        ax2.annotate(f"{value:+.1f}°", (x, z), xytext=(6, 4), textcoords="offset points", fontsize=7)
    fig.colorbar(points, ax=ax2, label="measured β − model β at the measured position (deg)")
    ax2.set_title("how far off the surface the measured poses lie, along β", fontsize=8)
    for axis in (ax, ax2):
        axis.set(xlabel="$x_M$ (mm)", ylabel="$z_M$ (mm)", aspect="equal")
    fig.tight_layout()
    return fig
