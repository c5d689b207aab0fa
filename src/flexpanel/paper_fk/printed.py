"""Eqs 2, 3, 5, 6 and 8 exactly as printed, to show where the print departs from the integrals.

Only for the comparison in notebook 05b: the model itself is :mod:`flexpanel.paper_fk.model`.
Per unit EI: ``f = F_x/EI`` (1/mm^2); k denotes the modulus as printed, passed as the
parameter m = k^2 (also m > 1, through the reciprocal-modulus transformation, so that a
printed form is evaluated wherever it is real). Where a printed form is not real it is refused
(ValueError; ``.unchecked`` gives NaN).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.integrate import quad
from scipy.special import ellipeinc, ellipkinc

from .._checks import choice, nan_outside_domain, positive_scalar, real_scalar
from . import model

__all__ = ["eq2_printed_length", "eq3_printed_length", "eq5_printed_x", "eq6_printed_x_branch2", "eq8_printed_z",
           "first_form", "printed_forms", "EQ2_SECOND_FORM", "EQ3_SECOND_FORM", "EQ5", "EQ6_FIRST_BRANCH",
           "EQ6_SECOND_BRANCH", "EQ7", "EQ8", "SAMPLE_F", "SAMPLE_THETA", "SAMPLE_LAMBDA_1", "SAMPLE_LAMBDA_2"]

#: Row labels (column ``equation``) of :func:`printed_forms` (``figures/paper_printed_forms.csv``), read by the report.
EQ2_SECOND_FORM = "Eq 2, second form"
EQ3_SECOND_FORM = "Eq 3, second form"
EQ5 = "Eq 5 (Π read as F)"
EQ6_FIRST_BRANCH = "Eq 6, first branch"
EQ6_SECOND_BRANCH = "Eq 6, second branch"
EQ7 = "Eq 7"
EQ8 = "Eq 8 (+ L_d)"

#: The sample point of :func:`printed_forms`: F/EI of the size the solutions of Table 1 have (1/mm^2), an end
#: slope (rad), lambda of panel 1 (> 1) and lambda of panel 2 on each of its branches (in (-1, 1), and > 1).
SAMPLE_F = 2e-5
SAMPLE_THETA = 0.9
SAMPLE_LAMBDA_1 = 1.3
SAMPLE_LAMBDA_2 = (-0.5, 1.5)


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


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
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


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
def eq3_printed_length(f, lam, theta):
    """Eq 3, second form: sqrt(2/f)/sqrt(lam+1) F(theta/2, k = sqrt((1+lam)/2)).

    Examples
    --------
    >>> print(f"{eq3_printed_length(1e-4, -0.5, 0.5):.4f}")
    50.1295
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(2 / f) / np.sqrt(lam + 1) * _ellipf(0.5 * theta, (1 + lam) / 2)


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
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


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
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


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta", "L_d"))
def eq8_printed_z(f, lam, theta, L_d):
    """Eq 8: sqrt(2/f) (sqrt(lam + cos theta) - sqrt(lam + 1)) - L_d.

    Examples
    --------
    >>> print(f"{eq8_printed_z(1e-4, -0.5, 0.5, 210.0):.4f}")
    -223.0998
    """
    with np.errstate(invalid="ignore"):
        return np.sqrt(2 / f) * (np.sqrt(lam + np.cos(theta)) - np.sqrt(lam + 1)) - L_d


def first_form(kind, f, lam, theta, panel):
    """Quadrature of a panel's length, x or z from its first integral (the first forms of Eqs 2, 3, 5-8).

    (theta')^2 = 2 f (lambda - cos theta) for panel 1 and 2 f (lambda + cos theta) for
    panel 2, so ds = dtheta / theta' and L = int ds, x = int cos(theta) ds,
    z = int sin(theta) ds from 0 to the end slope ``theta``.

    >>> print(f"{first_form('L', 2e-5, 1.3, 0.9, 1):.4f}")
    222.5736
    """
    choice("kind", kind, ("L", "x", "z"))
    choice("panel", panel, (1, 2))
    f, lam, theta = positive_scalar("f", f), real_scalar("lam", lam), real_scalar("theta", theta)
    weight = {"L": lambda t: 1.0, "x": np.cos, "z": np.sin}[kind]
    sign = 1.0 if panel == 1 else -1.0
    return quad(lambda t: weight(t) / np.sqrt(2 * f * (lam - sign * np.cos(t))), 0, theta, epsabs=1e-12)[0]


def printed_forms(*, L_d, f=SAMPLE_F, theta=SAMPLE_THETA, lambda_1=SAMPLE_LAMBDA_1, lambda_2=SAMPLE_LAMBDA_2):
    """Each printed form of Eqs 2, 3 and 5-8 beside the closed form of :mod:`.model` and the quadrature of the first form.

    One sample point per branch (``figures/paper_printed_forms.csv``).

    Parameters
    ----------
    L_d : float, keyword-only
        Panel separation (mm), for Eq 8.
    f, theta : float
        F/EI (1/mm^2: the size the solutions of Table 1 have) and the end slope (rad).
    lambda_1 : float
        lambda of panel 1 (> 1).
    lambda_2 : (float, float)
        lambda of panel 2 on each branch: one in (-1, 1), one > 1.

    Returns
    -------
    pandas.DataFrame
        ``equation`` (the labels ``EQ*`` of this module), ``quantity``, ``lambda``,
        ``printed (mm)``, ``closed form (mm)``, ``quadrature (mm)``,
        ``printed = quadrature`` and ``closed form = quadrature`` (relative 1e-9).

    Examples
    --------
    >>> forms = printed_forms(L_d=210.0)
    >>> forms.loc[forms.equation == EQ3_SECOND_FORM, "printed = quadrature"].tolist()
    [False, False]
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    low, high = lambda_2
    rows = [
        (EQ2_SECOND_FORM, "panel 1 length", lambda_1, eq2_printed_length, model.panel1_length, "L", 1),
        (EQ5, "panel 1 x", lambda_1, eq5_printed_x, model.panel1_x, "x", 1),
        (EQ7, "panel 1 z", lambda_1, model.panel1_z, model.panel1_z, "z", 1),
        (EQ3_SECOND_FORM, "panel 2 length", low, eq3_printed_length, model.panel2_length, "L", 2),
        (EQ3_SECOND_FORM, "panel 2 length", high, eq3_printed_length, model.panel2_length, "L", 2),
        (EQ6_FIRST_BRANCH, "panel 2 x", high, model.panel2_x, model.panel2_x, "x", 2),
        (EQ6_SECOND_BRANCH, "panel 2 x", low, eq6_printed_x_branch2, model.panel2_x, "x", 2),
        (EQ8, "panel 2 z", low, lambda f_, lam, th: eq8_printed_z(f_, lam, th, L_d) + L_d, model.panel2_z, "z", 2),
    ]
    table = pd.DataFrame(
        [(equation, quantity, lam, float(printed(f, lam, theta)), float(closed(f, lam, theta)),
          first_form(kind, f, lam, theta, panel))
         for equation, quantity, lam, printed, closed, kind, panel in rows],
        columns=["equation", "quantity", "lambda", "printed (mm)", "closed form (mm)", "quadrature (mm)"],
    )
    table["printed = quadrature"] = np.isclose(table["printed (mm)"], table["quadrature (mm)"], rtol=1e-9)
    table["closed form = quadrature"] = np.isclose(table["closed form (mm)"], table["quadrature (mm)"], rtol=1e-9)
    return table
