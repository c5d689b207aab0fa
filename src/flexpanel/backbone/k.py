"""The constant k of Eq 20, L_a - L_b = k beta: its estimators and the tables of notebook 03.

Eq 20 is the paper's second approximation: the panel length difference is
proportional to the tip angle. The paper does not print k; here it is fitted by
least squares through the origin (:func:`fit_k`, the estimator used everywhere in
this project) and compared with the estimators a reader might use instead, and with
the constant-curvature value k = L_d (:func:`flexpanel.constant_curvature_pose`). :func:`fit_k_beta` fits
the growth of k with the bend that the equilibrium model shows, k(beta) = k0 + k2 beta^2 (notebooks 03, 09).

k is in length per radian (mm/rad); the paper's Table 1 ratio column is mm/deg.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .._checks import positive_scalar, real_array
from ..data import pose_arrays
from ..data.tables import checked_pose_columns

__all__ = [
    "fit_k",
    "k_standard_error",
    "k_mean_ratio",
    "fit_k_with_intercept",
    "fit_k_reversed",
    "fit_k_beta",
    "leave_one_out_k",
    "calibrate_k",
    "k_estimates",
    "k_by_series",
    "K_THROUGH_ORIGIN",
    "K_MEAN_RATIO",
    "K_INTERCEPT",
    "K_REVERSED",
    "K_GEOMETRY",
    "MM_PER_RAD_TO_MM_PER_DEG",
]

#: Multiply a k in mm/rad by this to get mm/deg (Table 1's unit).
MM_PER_RAD_TO_MM_PER_DEG = np.pi / 180

#: Row labels of :func:`k_estimates` (``figures/k_estimates.csv``), read by the report.
K_THROUGH_ORIGIN = "through the origin (fit_k)"
K_MEAN_RATIO = "mean of the ratios"
K_INTERCEPT = "with an intercept (slope)"
K_REVERSED = "reversed (beta on delta_L)"
K_GEOMETRY = "geometry: k = L_d"


def _pairs(delta_L, beta, minimum):
    """delta_L and beta as 1-d float arrays of one length >= ``minimum``, not all beta zero."""
    delta_L = np.atleast_1d(real_array("delta_L", delta_L))
    beta = np.atleast_1d(real_array("beta", beta))
    if delta_L.ndim != 1 or beta.shape != delta_L.shape:
        raise ValueError(f"delta_L and beta must be 1-d of one length; got shapes {delta_L.shape} and {beta.shape}")
    if delta_L.size < minimum:
        raise ValueError(f"at least {minimum} (delta_L, beta) pairs are needed; got {delta_L.size}")
    if not np.any(beta):
        raise ValueError("beta is zero everywhere: k is undetermined")
    return delta_L, beta


def _scaled(delta_L, beta):
    """The pairs divided by their largest magnitudes, and the factor that turns a k of them into mm/rad.

    Every estimator is a ratio of sums of products; on values of magnitude <= 1 those sums
    neither overflow nor underflow, whatever the units of the caller.
    """
    scale_L = float(np.max(np.abs(delta_L))) or 1.0
    scale_beta = float(np.max(np.abs(beta)))
    return delta_L / scale_L, beta / scale_beta, scale_L / scale_beta


def _in_range(name, scaled, factor):
    """``scaled * factor`` as a float; ValueError if it overflows, or underflows to 0 from a non-zero ``scaled``."""
    with np.errstate(all="ignore"):  # an overflow (or 0 x inf) is refused by name, below
        value = scaled * factor
    if not np.isfinite(value) or (value == 0 and scaled != 0):
        raise ValueError(f"{name} = {float(scaled)!r} x {float(factor)!r} is out of the range of double precision (overflow "
                         "or underflow): rescale delta_L or beta")
    return float(value)


def fit_k(delta_L, beta):
    """k of Eq 20, L_a - L_b = k beta, by least squares through the origin.

    Eq 20 has no intercept, so k minimises sum (delta_L - k beta)^2:
    k = sum(beta delta_L) / sum(beta^2).

    Parameters
    ----------
    delta_L : array_like
        Panel length differences L_a - L_b (mm).
    beta : array_like
        Tip angles (rad), same length.

    Returns
    -------
    float
        k in mm/rad (multiply by pi/180 for the paper's mm/deg).

    Raises
    ------
    ValueError
        For non-finite values, mismatched shapes, no pair, or beta all zero.

    Examples
    --------
    >>> print(f"{fit_k([50.0, 100.0], np.radians([13.38, 27.55])):.2f} mm/rad")
    209.14 mm/rad
    """
    delta_L, beta, factor = _scaled(*_pairs(delta_L, beta, 1))
    return _in_range("k", np.dot(beta, delta_L) / np.dot(beta, beta), factor)


def k_standard_error(delta_L, beta):
    """Standard error of :func:`fit_k`: s / sqrt(sum beta^2), s^2 = RSS / (n - 1).

    Needs at least two pairs. Same units as k (mm/rad).

    Examples
    --------
    >>> print(f"{k_standard_error([50.0, 100.0, 150.0], [0.25, 0.5, 0.75]):.3f}")
    0.000
    """
    delta_L, beta, factor = _scaled(*_pairs(delta_L, beta, 2))
    k = np.dot(beta, delta_L) / np.dot(beta, beta)
    residual_variance = np.sum((delta_L - k * beta) ** 2) / (delta_L.size - 1)
    return _in_range("the standard error of k", np.sqrt(residual_variance / np.dot(beta, beta)), factor)


def k_mean_ratio(delta_L, beta):
    """The mean of the per-pose ratios delta_L / beta (what averaging Table 1's last column gives).

    Every beta must be non-zero.

    Examples
    --------
    >>> print(f"{k_mean_ratio([50.0, 100.0], [0.25, 0.4]):.2f}")
    225.00
    """
    delta_L, beta = _pairs(delta_L, beta, 1)
    if np.any(beta == 0):
        raise ValueError("k_mean_ratio needs every beta non-zero; got beta = 0.0")
    scaled_L, scaled_beta, factor = _scaled(delta_L, beta)
    with np.errstate(over="ignore", divide="ignore"):  # a ratio or their sum may overflow (a scaled beta may even ...
        mean = float(np.mean(scaled_L / scaled_beta))
    return _in_range("the mean ratio", mean, factor)  # ... underflow to 0), which this refuses, naming the result


def fit_k_with_intercept(delta_L, beta):
    """Least squares delta_L = k beta + c, the line a reader would fit without Eq 20's constraint.

    Returns
    -------
    (k, c) : tuple of float
        Slope (mm/rad) and intercept (mm).

    Examples
    --------
    >>> k, c = fit_k_with_intercept([60.0, 110.0, 160.0], [0.25, 0.5, 0.75])
    >>> print(f"{k:.1f} mm/rad, {c:.1f} mm")
    200.0 mm/rad, 10.0 mm
    """
    delta_L, beta = _pairs(delta_L, beta, 2)
    if np.ptp(beta) == 0:
        raise ValueError("fit_k_with_intercept needs at least two distinct beta values")
    scaled_L, scaled_beta, factor = _scaled(delta_L, beta)
    beta_mean, delta_mean = scaled_beta.mean(), scaled_L.mean()
    slope = np.dot(scaled_beta - beta_mean, scaled_L - delta_mean) / np.dot(scaled_beta - beta_mean,
                                                                          scaled_beta - beta_mean)
    scale_L = float(np.max(np.abs(delta_L))) or 1.0
    return _in_range("k", slope, factor), float((delta_mean - slope * beta_mean) * scale_L)


def fit_k_reversed(delta_L, beta):
    """k from least squares of beta on delta_L through the origin (Figure 5's axes: beta = delta_L / k).

    Minimises sum (beta - delta_L / k)^2, so k = sum(delta_L^2) / sum(delta_L beta).

    Examples
    --------
    >>> print(f"{fit_k_reversed([50.0, 100.0], [0.25, 0.5]):.1f}")
    200.0
    """
    delta_L, beta, factor = _scaled(*_pairs(delta_L, beta, 1))
    cross = np.dot(delta_L, beta)
    if cross == 0:
        raise ValueError("sum(delta_L * beta) is zero: the reversed fit is undetermined")
    return _in_range("k", np.dot(delta_L, delta_L) / cross, factor)


def fit_k_beta(delta_L, beta):
    """(k0, k2) of L_a - L_b = (k0 + k2 beta^2) beta by least squares: Eq 20 with the growth of k that the model shows.

    >>> k0, k2 = fit_k_beta([50.0, 100.0, 150.0], [0.2381, 0.4755, 0.7104])
    >>> print(f"{k0:.1f} {k2:.1f}")
    209.7 2.8
    """
    delta_L, beta = np.asarray(delta_L, float), np.asarray(beta, float)
    design = np.column_stack([beta, beta**3])
    k0, k2 = np.linalg.lstsq(design, delta_L, rcond=None)[0]
    return float(k0), float(k2)


def leave_one_out_k(delta_L, beta):
    """For each pair i, :func:`fit_k` on all the other pairs (k not fitted to the pose it predicts).

    Returns
    -------
    ndarray
        One k (mm/rad) per pair.

    Examples
    --------
    >>> print(", ".join(f"{k:.1f}" for k in leave_one_out_k([50.0, 100.0, 160.0], [0.25, 0.5, 0.75])))
    209.2, 212.0, 200.0
    """
    delta_L, beta = _pairs(delta_L, beta, 2)
    keep = ~np.eye(delta_L.size, dtype=bool)
    return np.array([fit_k(delta_L[row], beta[row]) for row in keep])


def calibrate_k(poses):
    """k of Eq 20 fitted to measured poses (:func:`fit_k` on their L_a - L_b and beta), mm/rad.

    Parameters
    ----------
    poses : pandas.DataFrame
        Columns ``L_a``, ``L_b`` (mm) and ``beta_deg``, as :func:`flexpanel.load_table1`;
        at least one row.

    Raises
    ------
    TypeError, ValueError
        As :func:`flexpanel.data.tables.checked_pose_columns`: a table that is not a DataFrame,
        a missing or non-numeric column, a value that is not finite, a length that is not
        positive (naming the column and the row), no row; and as :func:`fit_k`.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> print(f"{calibrate_k(load_table1()):.2f} mm/rad")
    210.41 mm/rad
    """
    arrays = checked_pose_columns(poses, ("L_a", "L_b", "beta_deg"), needs="k of Eq 20 is fitted to one pose or more")
    return fit_k(arrays["L_a"] - arrays["L_b"], np.radians(arrays["beta_deg"]))


def k_estimates(poses, *, L_d):
    """Every estimate of k for a set of poses, and the constant-curvature value L_d (``figures/k_estimates.csv``).

    Parameters
    ----------
    poses : pandas.DataFrame
        As :func:`calibrate_k`.
    L_d : float, keyword-only
        Panel separation (mm), the constant-curvature model's k (mm/rad).

    Returns
    -------
    pandas.DataFrame
        One row per estimate, labelled by the constants :data:`K_THROUGH_ORIGIN`,
        :data:`K_MEAN_RATIO`, :data:`K_INTERCEPT`, :data:`K_REVERSED` and
        :data:`K_GEOMETRY` in column ``estimate``; ``k_mm_per_rad``, ``k_mm_per_deg``,
        ``minus_fit_in_se`` (the estimate minus :func:`fit_k`, in standard errors of
        the fit), and for the through-origin row its ``std_error_mm_per_rad``,
        ``r_squared`` (the share of the variance of ΔL about its mean that the line
        through the origin explains, 1 - RSS/TSS) and its smallest and largest residual
        ΔL - kβ, ``residual_min_mm`` and ``residual_max_mm``; for the intercept row its
        ``intercept_mm`` (nan elsewhere).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> table = k_estimates(load_table1(), L_d=210.0).set_index("estimate")
    >>> print(f"{table.loc[K_THROUGH_ORIGIN, 'k_mm_per_rad']:.2f} +- {table.loc[K_THROUGH_ORIGIN, 'std_error_mm_per_rad']:.2f}")
    210.41 +- 0.90
    """
    arrays = pose_arrays(poses)
    delta_L, beta = arrays.L_a - arrays.L_b, arrays.beta
    k, k_se = fit_k(delta_L, beta), k_standard_error(delta_L, beta)
    slope, intercept = fit_k_with_intercept(delta_L, beta)
    values = {
        K_THROUGH_ORIGIN: k,
        K_MEAN_RATIO: k_mean_ratio(delta_L, beta),
        K_INTERCEPT: slope,
        K_REVERSED: fit_k_reversed(delta_L, beta),
        K_GEOMETRY: positive_scalar("L_d", L_d, "mm"),
    }
    table = pd.DataFrame({"estimate": list(values), "k_mm_per_rad": list(values.values())})
    table["k_mm_per_deg"] = table["k_mm_per_rad"] * MM_PER_RAD_TO_MM_PER_DEG
    table["minus_fit_in_se"] = (table["k_mm_per_rad"] - k) / k_se
    table["std_error_mm_per_rad"] = np.where(table["estimate"] == K_THROUGH_ORIGIN, k_se, np.nan)
    table["intercept_mm"] = np.where(table["estimate"] == K_INTERCEPT, intercept, np.nan)
    residual = delta_L - k * beta
    origin = table["estimate"] == K_THROUGH_ORIGIN
    r_squared = 1 - float(residual @ residual) / float(np.sum((delta_L - delta_L.mean()) ** 2))
    for column, value in (("r_squared", r_squared), ("residual_min_mm", residual.min()),
                          ("residual_max_mm", residual.max())):
        table[column] = np.where(origin, value, np.nan)
    return table


def k_by_series(poses):
    """:func:`fit_k` per Table 1 series (one L_b each): does k drift with the panel lengths?

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b`` (mm), ``poses``, ``k_mm_per_rad``.
    """
    rows = []
    for series, group in poses.groupby("series"):
        arrays = pose_arrays(group)
        rows.append({"series": int(series), "L_b": float(group["L_b"].iloc[0]), "poses": len(group),
                     "k_mm_per_rad": fit_k(arrays.L_a - arrays.L_b, arrays.beta)})
    return pd.DataFrame(rows)
