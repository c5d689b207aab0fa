"""Writing animations as GIF files that are byte-identical from run to run.

matplotlib's :class:`~matplotlib.animation.PillowWriter` renders each frame with
Agg and hands the frames to Pillow, which writes a GIF without dates or other
run-dependent metadata; only the frames themselves, the frame duration and the
loop count go into the file; each frame's data coordinates are rounded first, as a saved
figure's are (:func:`flexpanel.viz.precision.at_stated_precision`). Kept separate from :mod:`flexpanel.viz.style`, which
saves still figures.
"""

from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from .._checks import count
from ..data.perturbation import output_folder
from .morphing import MORPHING_LIMITS
from .precision import at_stated_precision
from .robot import draw_bases, draw_pose, set_pose
from .style import SERIES_COLORS, SYMBOLS, axis_label

__all__ = ["save_gif", "morphing_animation"]


def save_gif(animation, stem, *, fps=10, dpi=60, folder=None):
    """Save a matplotlib animation as ``<folder>/<stem>.gif`` (default folder: figures/).

    Parameters
    ----------
    animation : matplotlib.animation.Animation
    stem : str
        File name without extension.
    fps : int
        Frames per second (the GIF stores a duration of 1000/fps ms per frame), > 0.
    dpi : int
        Resolution of the frames, > 0: keep it modest, the file grows with its square.
    folder : path-like, optional

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    TypeError, ValueError
        For fps or dpi that is not a positive integer.
    """
    count("fps", fps, 1)
    count("dpi", dpi, 1)
    folder = output_folder(folder)
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{stem}.gif"
    animation.save(target, writer=_StatedPrecisionWriter(fps=fps), dpi=dpi)
    return target


class _StatedPrecisionWriter(PillowWriter):
    """Pillow's GIF writer with each frame's data coordinates rounded as a saved figure's are (:mod:`.precision`)."""

    def grab_frame(self, **savefig_kwargs):
        at_stated_precision(self.fig)
        super().grab_frame(**savefig_kwargs)


def morphing_animation(path, line, L_d):
    """The panels and the platform at the poses a tracked path reaches, frame by frame (notebook 08).

    Parameters
    ----------
    path : flexpanel.studies.morphing.TrackedPath
        Tracked with panel shapes (``shapes=True``).
    line : (ndarray, ndarray)
        The target line (x, z), mm.
    L_d : float
        Panel separation (mm), for the roller bases.

    Returns
    -------
    (animation, figure)
    """
    reached = path.reached
    fig, ax = plt.subplots(figsize=(4.6, 4.6))
    ax.plot(*line, "-", color="0.6", lw=3, alpha=0.5)
    draw_bases(ax, L_d)
    ax.set(aspect="equal", xlabel=axis_label("x", "mm"), ylabel=axis_label("z", "mm"), **MORPHING_LIMITS)
    pose_artists = draw_pose(ax, reached, 0, SERIES_COLORS[2])
    (trail,) = ax.plot([], [], ".", color=SERIES_COLORS[1], ms=4)
    (target_point,) = ax.plot([], [], "x", color="k", ms=7)
    label = ax.text(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=10, family="monospace")
    ax.set_title("closed-form IK on a straight path (×: target of M)", fontsize=9)
    fig.tight_layout()

    def update(i):
        set_pose(pose_artists, reached, i)
        trail.set_data(reached.x_M[: i + 1], reached.z_M[: i + 1])
        target_point.set_data([path.target_x_M[i]], [path.target_z_M[i]])
        beta = f"{np.degrees(reached.beta[i]):+6.1f}".replace("-", "\u2212")
        label.set_text(f"{SYMBOLS['L_a']} = {path.ik_L_a[i]:6.1f} mm  {SYMBOLS['L_b']} = {path.ik_L_b[i]:6.1f} mm\n"
                       f"{SYMBOLS['beta']} = {beta}°  M off × by {path.position_error[i]:4.2f} mm")
        return [*pose_artists, trail, target_point, label]

    return FuncAnimation(fig, update, frames=len(reached.x_M), blit=False), fig
