"""Numbers as text, at the precision their computation guarantees, so that every machine prints the same.

Machines differ in their last bits (SIMD paths, libm, BLAS kernels and threads), and an
iterative solver stops at a point that those bits decide. What this project prints is
therefore what survives such differences, by four rules:

- A quantity that is zero in theory, or bounded by a solver's tolerance, is printed as a
  check against a stated tolerance, far above round-off: :func:`below` gives
  ``"below 1e-9 mm"``; the value itself is printed only when it exceeds the tolerance
  (then the check has failed, and the number is what the reader needs).
- A number is printed with a fixed number of decimals and never as a negative zero:
  :func:`fixed`, and :func:`rounded` for a table (a ``-2.8e-14`` that is zero in theory
  prints ``0.00``, not ``-0.00``).
- A parameter that a bounded fit put on its bound is printed as the bound, with the words
  ``(on its bound)``: :func:`on_bound` (the fit's stopping point, ``1.1e-19``, is not a result).
- A tolerance is written as a power of ten in the short form ``1e-9`` (:func:`power`).

The notebooks and the report print through these functions; the result files are written
at the precision :data:`flexpanel.report.results.RESULTS` states for each table.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

__all__ = ["below", "fixed", "rounded", "on_bound", "power", "no_negative_zero"]


def power(tolerance):
    """A tolerance as text: a power of ten as ``1e-9``, anything else as ``%g``.

    >>> power(1e-9), power(0.001), power(2.5e-7), power(1.0)
    ('1e-9', '1e-3', '2.5e-07', '1e0')
    """
    tolerance = float(tolerance)
    exponent = round(math.log10(tolerance)) if tolerance > 0 else None
    if exponent is not None and tolerance == float(f"1e{exponent}"):
        return f"1e{exponent}"
    return f"{tolerance:g}"


def below(values, tolerance, unit=""):
    """The largest ``|values|`` checked against ``tolerance``: ``"below 1e-9 mm"``, or the value where it is not.

    Parameters
    ----------
    values : float or array_like
        Errors or differences that are zero in theory, or bounded by a solver's tolerance
        (NaN is not allowed: a NaN is a failure, and raises).
    tolerance : float
        The stated bound, > 0: far above round-off (on every machine and setting), so that
        a passing check prints the same text everywhere.
    unit : str
        Appended to the numbers (``"mm"``, ``"rad"``, ...).

    Returns
    -------
    str
        ``"below <tolerance> <unit>"`` when the largest magnitude is below the tolerance;
        otherwise ``"<value> <unit> (above the tolerance <tolerance> <unit>)"``.

    Examples
    --------
    >>> below([3e-12, -2e-11], 1e-9, "mm"), below(0.0, 1e-12)
    ('below 1e-9 mm', 'below 1e-12')
    >>> below(2.5e-7, 1e-9, "mm")
    '2.5e-07 mm (above the tolerance 1e-9 mm)'
    """
    largest = float(np.max(np.abs(np.asarray(values, dtype=float))))
    if not math.isfinite(largest):
        raise ValueError(f"below: the values are not all finite (largest |value| = {largest}); a failed check")
    if not float(tolerance) > 0:
        raise ValueError(f"below: tolerance must be > 0; got {tolerance!r}")
    suffix = f" {unit}" if unit else ""
    if largest < tolerance:
        return f"below {power(tolerance)}{suffix}"
    return f"{largest:.2g}{suffix} (above the tolerance {power(tolerance)}{suffix})"


def no_negative_zero(values):
    """``values`` with every ``-0.0`` made ``0.0`` (floats, arrays, or a DataFrame's float columns).

    >>> no_negative_zero(-0.0), no_negative_zero(np.array([-0.0, -1.0])).tolist()
    (0.0, [0.0, -1.0])
    """
    if isinstance(values, pd.DataFrame):
        return values.apply(lambda column: column + 0.0 if column.dtype.kind == "f" else column)
    if isinstance(values, pd.Series):
        return values + 0.0 if values.dtype.kind == "f" else values
    if isinstance(values, np.ndarray):
        return values + 0.0 if values.dtype.kind == "f" else values
    return values + 0.0 if isinstance(values, float) else values


def fixed(value, decimals, unit="", *, sign=False):
    """``value`` with ``decimals`` decimals, no negative zero; ``sign=True`` always writes the sign.

    >>> fixed(-2.8e-14, 2), fixed(-0.004, 2, "mm", sign=True), fixed(0.41, 2, sign=True), fixed(3.14159, 3, "rad")
    ('0.00', '+0.00 mm', '+0.41', '3.142 rad')
    """
    number = round(float(value), decimals) + 0.0
    text = f"{number:+.{decimals}f}" if sign else f"{number:.{decimals}f}"
    return f"{text} {unit}" if unit else text


def rounded(frame, decimals):
    """``frame.round(decimals)`` with negative zeros removed: a table to display.

    >>> rounded(pd.DataFrame({"a": [-2.8e-14, 1.236]}), 2)["a"].tolist()
    [0.0, 1.24]
    """
    return no_negative_zero(frame.round(decimals))


def on_bound(value, bound, *, tolerance, spec=".4g", unit=""):
    """A fitted value, or the bound itself with ``(on its bound)`` when the fit stopped within ``tolerance`` of it.

    Parameters
    ----------
    value : float
        Where the fit stopped.
    bound : float
        The bound of the parameter (e.g. 0 for a clamp length).
    tolerance : float
        How close counts as on the bound (in the parameter's unit; above the fit's own
        tolerance, so that the verdict does not depend on the last bits).
    spec : str
        Format of a value that is not on its bound (default four significant digits).
    unit : str

    >>> on_bound(1.142e-19, 0.0, tolerance=1e-6, unit="mm"), on_bound(16.913, 0.0, tolerance=1e-6, spec=".2f")
    ('0 mm (on its bound)', '16.91')
    """
    suffix = f" {unit}" if unit else ""
    if abs(float(value) - float(bound)) <= tolerance:
        return f"{float(bound) + 0.0:g}{suffix} (on its bound)"
    return f"{float(value) + 0.0:{spec}}{suffix}"
