"""Writing animations as GIF files that are byte-identical from run to run.

matplotlib's :class:`~matplotlib.animation.PillowWriter` renders each frame with
Agg and hands the frames to Pillow, which writes a GIF without dates or other
run-dependent metadata; only the frames themselves, the frame duration and the
loop count go into the file. Kept separate from :mod:`flexpanel.plotting`, which
saves still figures.
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.animation import PillowWriter

from .data import FIGURES_DIR

__all__ = ["save_gif"]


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
    ValueError
        For fps or dpi that is not a positive integer.
    """
    for name, value in (("fps", fps), ("dpi", dpi)):
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            raise ValueError(f"{name} must be a positive integer; got {name}={value!r}")
    folder = Path(FIGURES_DIR if folder is None else folder)
    folder.mkdir(parents=True, exist_ok=True)
    target = folder / f"{stem}.gif"
    animation.save(target, writer=PillowWriter(fps=fps), dpi=dpi)
    return target
