"""House style for the figures, and a saver that writes byte-identical files.

Only presentation lives here; the models are elsewhere in the package.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib as mpl
import matplotlib.pyplot as plt

from ..data.paths import FIGURES_DIR

__all__ = ["use_style", "savefig", "close", "html_table", "SERIES_COLORS"]

#: One colour per Table 1 series (L_b = 150, 200, 250, 300, 350 mm).
SERIES_COLORS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e")

_STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "figure.figsize": (6.4, 4.0),
    "font.size": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
    "lines.markersize": 5,
    "svg.hashsalt": "flexpanel",
}

# Metadata that would change from run to run (dates, producer versions) is dropped,
# so that rerunning a notebook rewrites identical files.
_METADATA = {
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None},
}


def use_style():
    """Apply the project's matplotlib style (call once at the top of a notebook)."""
    mpl.rcParams.update(_STYLE)


def savefig(fig, stem, formats=("png", "pdf"), folder=None):
    """Save ``fig`` as ``<folder>/<stem>.<fmt>`` for each format, reproducibly.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    stem : str
        File name without extension, e.g. ``"figure5"``.
    formats : sequence of {"png", "pdf"}
    folder : path-like, optional
        Default: the repository's ``figures/``.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    folder = Path(FIGURES_DIR if folder is None else folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in formats:
        target = folder / f"{stem}.{fmt}"
        fig.savefig(target, format=fmt, metadata=_METADATA[fmt], bbox_inches="tight")
        written.append(target)
    return written


def close(fig):
    """Close a figure once it has been shown and saved."""
    plt.close(fig)


def html_table(frame):
    """A DataFrame as an HTML table with left-aligned, top-aligned cells, for tables of text.

    Jupyter right-aligns DataFrame cells, which suits numbers but not sentences.

    >>> import pandas as pd
    >>> print(html_table(pd.DataFrame({"claim": ["k is a constant"]})).count('text-align: left'))
    1
    """
    return frame.to_html().replace("<td>", '<td style="text-align: left; vertical-align: top">')
