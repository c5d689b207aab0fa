"""Printed numbers and their precision: how many decimals a cell shows, and whether a recomputation rounds to it."""

from __future__ import annotations

import numpy as np

__all__ = ["decimals", "half_unit", "differs_from_printed"]


def decimals(text):
    """Number of digits after the decimal point of a printed number.

    >>> decimals("3.560"), decimals("-0.0004"), decimals("150"), decimals("2.5e-3")
    (3, 4, 0, 1)
    """
    mantissa = text.strip().lower().split("e")[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def half_unit(places):
    """Half a unit in the last printed place: the rounding error of a printed number.

    >>> half_unit(3)
    0.0005
    >>> half_unit([2, 4]).tolist()
    [0.005, 5e-05]
    """
    if np.ndim(places) == 0:
        return 0.5 * 10.0 ** -float(places)
    return 0.5 * 10.0 ** (-np.asarray(places, dtype=float))


def differs_from_printed(printed, computed, places):
    """True where ``computed`` does not round to ``printed`` at ``places`` decimals.

    A printed value p with d decimals stands for any number in
    [p - 0.5 * 10**-d, p + 0.5 * 10**-d]; a recomputed value outside that interval
    (with a tiny allowance for binary floating point) is a discrepancy.

    >>> differs_from_printed([3.560, 3.584], [3.5638, 3.5842], 3).tolist()
    [True, False]
    """
    printed, computed = np.asarray(printed, float), np.asarray(computed, float)
    tolerance = half_unit(places) * (1 + 1e-9)
    return np.abs(computed - printed) > tolerance
