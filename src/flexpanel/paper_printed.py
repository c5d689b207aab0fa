"""Eqs 2, 3, 5, 6 and 8 exactly as printed, to show where the print departs from the integrals.

Only for the comparison in notebook 05b: the model itself is :mod:`flexpanel.paper_model`.
Per unit EI: ``f = F_x/EI`` (1/mm^2); k denotes the modulus as printed, passed to scipy as
the parameter m = k^2. NaN where the printed form is not real.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ellipeinc, ellipkinc

__all__ = ["eq2_printed_length", "eq3_printed_length", "eq5_printed_x", "eq6_printed_x_branch2", "eq8_printed_z"]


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
        return np.sqrt(2 / f) / np.sqrt(lam + 1) * ellipkinc(phi, 2 / (1 + lam))


def eq3_printed_length(f, lam, theta):
    """Eq 3, second form: sqrt(2/f)/sqrt(lam+1) F(theta/2, k = sqrt((1+lam)/2)).

    Examples
    --------
    >>> print(f"{eq3_printed_length(1e-4, -0.5, 0.5):.4f}")
    50.1295
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(2 / f) / np.sqrt(lam + 1) * ellipkinc(0.5 * theta, (1 + lam) / 2)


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
        return np.sqrt(2 / (f * (lam + 1))) * (1 - lam) * ellipkinc(phi, 2 / (1 + lam))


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
