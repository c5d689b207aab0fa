"""Comparing recomputed numbers with the paper's printed ones, at the printed precision."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["half_unit", "differs_from_printed", "check_table1_ratio"]


def half_unit(decimals):
    """Half a unit in the last printed place: the rounding error of a printed number.

    >>> half_unit(3)
    0.0005
    >>> half_unit([2, 4]).tolist()
    [0.005, 5e-05]
    """
    if np.ndim(decimals) == 0:
        return 0.5 * 10.0 ** -float(decimals)
    return 0.5 * 10.0 ** (-np.asarray(decimals, dtype=float))


def differs_from_printed(printed, computed, decimals):
    """True where ``computed`` does not round to ``printed`` at ``decimals`` places.

    A printed value p with d decimals stands for any number in
    [p - 0.5 * 10**-d, p + 0.5 * 10**-d]; a recomputed value outside that interval
    (with a tiny allowance for binary floating point) is a discrepancy.

    >>> differs_from_printed([3.560, 3.584], [3.5638, 3.5842], 3).tolist()
    [True, False]
    """
    printed, computed = np.asarray(printed, float), np.asarray(computed, float)
    tolerance = half_unit(decimals) * (1 + 1e-9)
    return np.abs(computed - printed) > tolerance


def check_table1_ratio(table1):
    """Recompute Table 1's ratio column (L_a - L_b)/beta from the measured values.

    Parameters
    ----------
    table1 : pandas.DataFrame
        As returned by :func:`flexpanel.load_table1`.

    Returns
    -------
    pandas.DataFrame
        Per pose: ``delta_L`` (mm), ``ratio_printed`` and ``ratio_recomputed``
        (mm/deg), their difference, ``ratio_low``/``ratio_high`` (the range of the
        ratio when beta is anywhere within its printed rounding, +/- 0.005 deg),
        ``differs`` (the printed ratio is not the recomputed one rounded to its
        printed precision) and ``beyond_beta_rounding`` (the printed ratio lies
        outside even the range that beta's rounding allows: a transcription or
        arithmetic error in the paper rather than a rounding effect).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> check = check_table1_ratio(load_table1())
    >>> check.loc[check.differs, ["L_b", "L_a", "ratio_printed"]].values.tolist()
    [[200.0, 300.0, 3.56], [250.0, 400.0, 3.67]]
    """
    decimals = table1.attrs["decimals"]
    delta_L = table1.L_a - table1.L_b
    beta = table1.beta_deg
    beta_step = half_unit(decimals["beta_deg"])
    ratio = delta_L / beta
    printed = table1.ratio_mm_per_deg
    low, high = delta_L / (beta + beta_step), delta_L / (beta - beta_step)
    ratio_step = half_unit(decimals["ratio_mm_per_deg"])
    out = pd.DataFrame(
        {
            "series": table1.series.astype(int),
            "L_b": table1.L_b,
            "L_a": table1.L_a,
            "delta_L": delta_L,
            "beta_deg": beta,
            "ratio_printed": printed,
            "ratio_recomputed": ratio,
            "difference": printed - ratio,
            "ratio_low": low,
            "ratio_high": high,
        }
    )
    out["differs"] = differs_from_printed(printed, ratio, decimals["ratio_mm_per_deg"])
    out["beyond_beta_rounding"] = (printed + ratio_step < low) | (printed - ratio_step > high)
    return out
