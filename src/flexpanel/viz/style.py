"""House style for the figures, and a saver that writes byte-identical files.

Only presentation lives here; the models are elsewhere in the package.
"""

from __future__ import annotations

import re

import matplotlib as mpl
import matplotlib.pyplot as plt

from ..data.perturbation import output_folder
from .precision import at_stated_precision

__all__ = ["use_style", "savefig", "close", "html_table", "SERIES_COLORS", "SYMBOLS", "axis_label", "series_label",
           "plain_symbols"]

#: One colour per Table 1 series (L_b = 150, 200, 250, 300, 350 mm).
SERIES_COLORS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e")

#: The paper's symbols as mathtext, one spelling for every label, tick, legend and title:
#: ``f"{SYMBOLS['L_a']} = 300 mm"``. Keys are the names the code uses.
SYMBOLS = {
    "L_a": "$L_a$", "L_b": "$L_b$", "L_d": "$L_d$", "L_m": "$L_m$", "e_L": "$e_L$",
    "x_M": "$x_M$", "z_M": "$z_M$", "x": "$x$", "z": "$z$",
    "beta": r"$\beta$", "theta": r"$\theta$", "delta_L": r"$\Delta L$", "k": "$k$",
    "F_x": "$F_x$", "EI": "$EI$", "alpha": r"$\alpha$", "n": "$n$", "P_L": "$P_L$", "D_f": "$D_f$",
    "delta_L=": r"$\Delta L = L_a - L_b$", "L_a/L_d": "$L_a/L_d$", "beta-theta": r"$\beta - \theta$",
    "F_x L_d^2/EI": "$F_x L_d^2/EI$", "L_d'": "$L_d'$", "c": "$c$",
}


def axis_label(name, unit=None):
    """An axis label from :data:`SYMBOLS`, with its unit in parentheses.

    >>> print(axis_label("L_a", "mm"), axis_label("beta-theta", "deg"), axis_label("L_a/L_d"), sep="; ")
    $L_a$ (mm); $\\beta - \\theta$ (deg); $L_a/L_d$
    """
    return SYMBOLS[name] + (f" ({unit})" if unit else "")


def series_label(L_b):
    """The label of a Table 1 series, by its bottom panel length (mm).

    >>> series_label(150.0)
    '$L_b$ = 150 mm'
    """
    return f"{SYMBOLS['L_b']} = {L_b:.0f} mm"


# A symbol written as plain text: a subscripted name, a Greek letter's name or letter, or x, z
# or k standing alone as a variable ("x (mm)", "k = 210"). Mathtext ($...$) is removed first.
_PLAIN = re.compile(r"\b(?:[LexzFPD]_[A-Za-z]+|beta|theta|alpha|lambda|delta_L)\b|[αβθλΔΠ]|"
                    r"(?<![\w'])[xzk](?= \(| =|$)")


def plain_symbols(fig):
    """Every text of a figure that writes a symbol in plain text instead of mathtext.

    Titles, axis labels, tick labels, legends, annotations and colour-bar labels: the
    texts a reader sees. An empty list means every symbol is set as mathtext.

    >>> fig, ax = plt.subplots()
    >>> _ = ax.set(xlabel=axis_label("L_a", "mm"), ylabel="beta (deg)", title="k = 210 mm/rad")
    >>> plain_symbols(fig)
    ['beta (deg)', 'k = 210 mm/rad']
    >>> close(fig)
    """
    found = []
    for text in fig.findobj(mpl.text.Text):
        content = text.get_text()
        if text.get_visible() and content and _PLAIN.search(re.sub(r"\$[^$]*\$", "", content)):
            found.append(content)
    return found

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
    """Save ``fig`` as ``<folder>/<stem>.<fmt>`` for each format, reproducibly, on any machine.

    The files carry no date or software version, and the figure's data coordinates are
    rounded first to a millionth of their axis's span
    (:func:`flexpanel.viz.precision.at_stated_precision`), so that another machine's last
    bits do not change a byte.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    stem : str
        File name without extension, e.g. ``"figure5"``.
    formats : sequence of {"png", "pdf"}
    folder : path-like, optional
        Default: :data:`flexpanel.data.paths.FIGURES_DIR` (the repository's ``figures/``).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    folder = output_folder(folder)
    folder.mkdir(parents=True, exist_ok=True)
    at_stated_precision(fig)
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
