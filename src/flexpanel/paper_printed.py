"""Eqs 2, 3, 5, 6 and 8 exactly as printed, to show where the print departs from the integrals.

Only for the comparison in notebook 05b: the model itself is :mod:`flexpanel.paper_model`.
Per unit EI: ``f = F_x/EI`` (1/mm^2); k denotes the modulus as printed, passed as the
parameter m = k^2 (also m > 1, through the reciprocal-modulus transformation, so that a
printed form is evaluated wherever it is real). NaN where the printed form is not real.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ellipeinc, ellipkinc

__all__ = ["eq2_printed_length", "eq3_printed_length", "eq5_printed_x", "eq6_printed_x_branch2", "eq8_printed_z"]


def _ellipf(phi, m):
    """F(phi|m) for any m, also m > 1 where scipy's ellipkinc returns NaN (reciprocal modulus,
    DLMF 19.7.4: F(phi|m) = F(b|1/m)/sqrt(m), sin b = sqrt(m) sin phi; real while sqrt(m) sin phi <= 1).

    >>> print(f"{_ellipf(0.45, 1.25):.6f}")
    0.470527
    """
    phi, m = np.broadcast_arrays(np.asarray(phi, float), np.asarray(m, float))
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.arcsin(np.sqrt(np.abs(m)) * np.sin(phi))
        high = ellipkinc(b, 1 / m) / np.sqrt(m)
    return np.where(m > 1, high, ellipkinc(phi, np.minimum(m, 1.0)))


def eq2_printed_length(f, lam, theta):
    """Eq 2, second form: sqrt(2/f)/sqrt(lam+1) F(arcsin sqrt((lam+1)(1-cos)/(2(lam-cos))), sqrt(2/(1+lam))).

    Examples
    --------
    >>> print(f"{eq2_printed_length(1e-4, 1.2, 0.5):.4f}")
    72.5888
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.cos(theta)
        phi = np.arcsin(np.sqrt((lam + 1) * (1 - c) / (2 * (lam - c))))
        return np.sqrt(2 / f) / np.sqrt(lam + 1) * _ellipf(phi, 2 / (1 + lam))


def eq3_printed_length(f, lam, theta):
    """Eq 3, second form: sqrt(2/f)/sqrt(lam+1) F(theta/2, k = sqrt((1+lam)/2)).

    Examples
    --------
    >>> print(f"{eq3_printed_length(1e-4, -0.5, 0.5):.4f}")
    50.1295
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(2 / f) / np.sqrt(lam + 1) * _ellipf(0.5 * theta, (1 + lam) / 2)


def eq5_printed_x(f, lam, theta):
    """Eq 5 with its symbol "Π" read as F (the only elliptic integral of its argument list printed
    elsewhere): sqrt(2/(f(lam+1))) (1 - lam) F(phi, sqrt(2/(1+lam))), phi as in Eq 2.

    Examples
    --------
    >>> print(f"{eq5_printed_x(1e-4, 1.2, 0.5):.4f}")
    -14.5178
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.cos(theta)
        phi = np.arcsin(np.sqrt((lam + 1) * (1 - c) / (2 * (lam - c))))
        return np.sqrt(2 / (f * (lam + 1))) * (1 - lam) * _ellipf(phi, 2 / (1 + lam))


def eq6_printed_x_branch2(f, lam, theta):
    """Eq 6, second branch: sqrt(2/f) {2 E(b, sqrt((1+lam)/2)) - F(b, sqrt((1+lam)/2))},
    b = arcsin sqrt((1 - cos theta)/(lam + 1)) (the missing arcsin of the printed F restored).

    Examples
    --------
    >>> print(f"{eq6_printed_x_branch2(1e-4, -0.5, 0.5):.4f}")
    70.8409
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.arcsin(np.sqrt((1 - np.cos(theta)) / (lam + 1)))
        n = (1 + lam) / 2
        return np.sqrt(2 / f) * (2 * ellipeinc(b, n) - ellipkinc(b, n))


def eq8_printed_z(f, lam, theta, L_d):
    """Eq 8: sqrt(2/f) (sqrt(lam + cos theta) - sqrt(lam + 1)) - L_d.

    Examples
    --------
    >>> print(f"{eq8_printed_z(1e-4, -0.5, 0.5, 210.0):.4f}")
    -223.0998
    """
    with np.errstate(invalid="ignore"):
        return np.sqrt(2 / f) * (np.sqrt(lam + np.cos(theta)) - np.sqrt(lam + 1)) - L_d
