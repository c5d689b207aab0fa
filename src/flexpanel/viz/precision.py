"""Figures at a stated precision: every data coordinate rounded before a figure is saved, so that files are the same on every machine.

Another machine computes the plotted values with other last bits, and a difference of
1e-13 in a coordinate is enough to move an anti-aliased pixel (Agg places vertices to
1/256 pixel) or a number in a PDF (written to 1e-10 point). :func:`at_stated_precision`
rounds, in place and just before saving, every coordinate that a figure holds in data
units to a millionth of its axis's span (the axis limits first, to a millionth of their
span, then the lines, markers, filled areas, contours, meshes, bars and texts in those
units; the colour limits and the values mapped to colours to a millionth of the colour span;
the axes' places in the figure, where a layout computed them once from unrounded limits,
to a millionth of the figure): a thousandth of a pixel at the sizes saved here, far below what the eye or
any reader of the file can tell, and far above round-off, so that files differ only where
a value differs by more than round-off (then the figure does too).

Axes on a logarithmic scale are not rounded (matplotlib takes their logarithm itself, with
the machine's own last bits): figures that need one plot ``log10`` of their values on a
linear axis instead (:func:`log10_ticks`).
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.collections import Collection, QuadMesh
from matplotlib.image import AxesImage
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Ellipse, Polygon, Rectangle
from matplotlib.text import Annotation, Text
from matplotlib.ticker import FixedLocator, FuncFormatter

__all__ = ["FIGURE_DIGITS", "at_stated_precision", "log10_ticks", "log10_values"]

#: Coordinates are rounded to 10**-FIGURE_DIGITS of their axis's span (its order of magnitude).
FIGURE_DIGITS = 6


def _decimals(lo, hi):
    """Decimals that round to 10**-FIGURE_DIGITS of the span |hi - lo| (None for an empty or non-finite span)."""
    span = abs(float(hi) - float(lo))
    if not math.isfinite(span) or span == 0.0:
        return None
    return FIGURE_DIGITS - math.floor(math.log10(span))


def _round(values, decimals):
    if decimals is None:
        return values
    return np.round(np.asarray(values, dtype=float), decimals) + 0.0


def _axis_decimals(ax):
    """(x decimals, y decimals) of an Axes after its limits were rounded; None for a log or other non-linear axis."""
    result = []
    for name in ("x", "y"):
        if getattr(ax, f"get_{name}scale")() != "linear":
            result.append(None)
            continue
        lo, hi = getattr(ax, f"get_{name}lim")()
        decimals = _decimals(lo, hi)
        if decimals is not None:
            getattr(ax, f"set_{name}lim")(float(_round(lo, decimals)), float(_round(hi, decimals)))
        result.append(_decimals(*getattr(ax, f"get_{name}lim")()))
    return tuple(result)


def _in_data(transform, ax):
    """(x in data units, y in data units) for an artist's transform."""
    if transform is None:
        return False, False
    try:
        return tuple(bool(b) for b in transform.contains_branch_seperately(ax.transData))
    except ValueError:  # not a 2-D separable transform
        return (transform.contains_branch(ax.transData),) * 2


def _xy(points, decimals, which):
    points = np.array(points, dtype=float, copy=True)
    if points.size:
        for k in (0, 1):
            if which[k]:
                points[..., k] = _round(points[..., k], decimals[k])
    return points


def _coordinate_system_in_data(coords):
    if isinstance(coords, str):
        return (coords == "data",) * 2
    if isinstance(coords, tuple) and len(coords) == 2 and all(isinstance(c, str) for c in coords):
        return tuple(c == "data" for c in coords)
    return False, False


def _round_axes(ax):
    decimals = _axis_decimals(ax)
    for artist in ax.get_children():
        if isinstance(artist, Line2D):
            which = _in_data(artist.get_transform(), ax)
            x, y = artist.get_data(orig=True)
            if which[0] and np.size(x):
                x = _round(x, decimals[0])
            if which[1] and np.size(y):
                y = _round(y, decimals[1])
            artist.set_data(x, y)
        elif isinstance(artist, Collection):
            offsets = artist.get_offsets()
            if offsets is not None and np.size(offsets):
                artist.set_offsets(_xy(offsets, decimals, _in_data(artist.get_offset_transform(), ax)))
            which = _in_data(artist.get_transform(), ax)
            if isinstance(artist, QuadMesh):
                coordinates = artist.get_coordinates()  # the mesh's own array, rounded in place
                coordinates[...] = _xy(coordinates, decimals, which)
            elif any(which):
                for path in artist.get_paths():
                    path.vertices = _xy(path.vertices, decimals, which)
        elif isinstance(artist, (Rectangle, Polygon, Circle, Ellipse)):
            which = _in_data(artist.get_data_transform(), ax)
            if isinstance(artist, Rectangle):
                x, y = _xy([[artist.get_x(), artist.get_y()], [artist.get_width(), artist.get_height()]], decimals,
                           which)
                artist.set_bounds(x[0], x[1], y[0], y[1])
            elif isinstance(artist, Polygon):
                artist.set_xy(_xy(artist.get_xy(), decimals, which))
            else:
                artist.set_center(tuple(_xy(artist.get_center(), decimals, which)))
        if isinstance(artist, Annotation):
            artist.xy = tuple(_xy(artist.xy, decimals, _coordinate_system_in_data(artist.xycoords)))
        if isinstance(artist, Text):
            which = _in_data(artist.get_transform(), ax)
            if isinstance(artist, Annotation):
                which = _coordinate_system_in_data(artist.anncoords)
            artist.set_position(tuple(_xy(artist.get_position(), decimals, which)))
            artist.set_rotation(_round(artist.get_rotation(), FIGURE_DIGITS - 3))
        if isinstance(artist, ScalarMappable) and artist.norm is not None:
            _round_colours(artist)


def _round_colours(mappable):
    """The colour limits, and the values mapped to colours, rounded to 10**-FIGURE_DIGITS of the colour span.

    A value that is zero in theory (a straight pose's error, ±1e-14) sits on the boundary of two
    colours of a diverging map: rounded, it is 0 on every machine, and so is its colour.
    """
    norm = mappable.norm
    if norm.vmin is None or norm.vmax is None or not norm.vmax > norm.vmin:
        return
    places = _decimals(norm.vmin, norm.vmax)
    vcenter = getattr(norm, "vcenter", None)
    norm.vmin, norm.vmax = float(_round(norm.vmin, places)), float(_round(norm.vmax, places))
    if vcenter is not None:
        norm.vcenter = float(_round(vcenter, places))
    values = mappable.get_array()
    if values is None or np.asarray(values).dtype.kind != "f":
        return
    rounded = np.ma.masked_invalid(_round(np.ma.filled(values, np.nan), places))
    if isinstance(mappable, AxesImage):
        mappable.set_data(rounded)
    else:
        mappable.set_array(rounded)


def at_stated_precision(fig):
    """Round every data coordinate of ``fig`` in place (see the module's docstring); returns ``fig``.

    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> line, = ax.plot([0.0, 1.0], [0.1 + 2e-17 * 7, 0.3])
    >>> _ = ax.set_xlim(0.0, 1.0 + 3e-14)
    >>> _ = at_stated_precision(fig)
    >>> [float(v) for v in ax.get_xlim()], line.get_ydata().tolist()
    ([0.0, 1.0], [0.1, 0.3])
    >>> plt.close(fig)
    """
    if isinstance(fig.get_layout_engine(), (type(None), PlaceHolderLayoutEngine)):  # laid out once (tight_layout)
        for ax in fig.axes:  # (a colorbar's locator places it from its original position too)
            ax.set_position([float(v) for v in _round(ax.get_position(original=True).bounds, FIGURE_DIGITS)],
                            which="original")
    for ax in _every_axes(fig):
        _round_axes(ax)
    return fig


def _every_axes(fig):
    """The figure's Axes with their inset (child) Axes and those of its subfigures, insets after their parents."""
    found = []

    def visit(ax):
        found.append(ax)
        for child in ax.child_axes:
            visit(child)

    for ax in fig.axes:
        visit(ax)
    for subfigure in getattr(fig, "subfigs", []):
        found.extend(a for a in _every_axes(subfigure) if a not in found)
    return found


def log10_values(values, floor=None, step=None):
    """``log10(values)`` rounded, for a logarithmic quantity on a linear axis.

    Parameters
    ----------
    values : array_like
        Positive values.
    floor : float, optional
        Values below it are drawn at ``log10(floor)``: beneath it, round-off decides the
        value, and it differs from machine to machine.
    step : float, optional
        Round to multiples of ``step`` decades (default 10**-FIGURE_DIGITS). A value that
        carries a round-off part of relative size r moves by r/2.3 decades: a figure of
        values just above the round-off floor rounds them coarser (a fiftieth of a decade
        is about half a pixel at the sizes saved here), so that r stays far below the step.

    >>> log10_values([1e-3, 2e-12], floor=1e-9).tolist(), log10_values([3.1e-5], step=0.02).tolist()
    ([-3.0, -9.0], [-4.5])
    """
    values = np.asarray(values, dtype=float)
    if floor is not None:
        values = np.maximum(values, floor)
    logs = np.log10(values)
    if step is None:
        return _round(logs, FIGURE_DIGITS)
    return _round(np.round(logs / step) * step, FIGURE_DIGITS)


def log10_ticks(ax, which, low, high):
    """Ticks of a linear axis of log10 values labelled as powers of ten, from decade ``low`` to ``high`` (integers).

    Major ticks at the decades, labelled ``10^k`` (mathtext), minor ticks at 2..9 times
    each decade; the axis limits are left to the caller.
    """
    axis = ax.xaxis if which == "x" else ax.yaxis
    decades = np.arange(int(low), int(high) + 1)
    minor = _round((decades[:, None] + np.log10(np.arange(2, 10))[None, :]).ravel(), FIGURE_DIGITS)
    axis.set_major_locator(FixedLocator(decades.astype(float)))
    axis.set_minor_locator(FixedLocator(minor[minor < high]))
    axis.set_major_formatter(FuncFormatter(lambda value, _: f"$10^{{{int(round(value))}}}$"))
