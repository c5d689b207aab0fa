"""Eqs 2, 3, 5, 6, 8 and 4 exactly as printed, to show where the print departs from the integrals.

Only for the comparison in notebook 05b and the errata: the model itself is
:mod:`flexpanel.paper_fk.model`. Per unit EI: ``f = F_x/EI`` (1/mm^2); k denotes the
modulus as printed, passed as the parameter m = k^2 (also m > 1, through the
reciprocal-modulus transformation, so that a printed form is evaluated wherever it is
real). NaN where the printed form is not real.

Where a printed form cannot be evaluated as it stands, the reading used is stated
(column ``reading`` of :func:`printed_forms`): Eq 5's "Π" has two arguments and no
characteristic, and is read as the incomplete elliptic integral of the third kind
with characteristic n = k^2 (:func:`ellippi`); the F of Eq 6's second branch has an
amplitude without arcsin, and is evaluated both with the arcsin restored and literally.
Eq 4 as printed has five unknowns and three constraints (:func:`eq4_family`), and its
objective's sign is met without any force (:func:`eq4_printed_sign_zero_force`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.integrate import quad
from scipy.optimize import brentq, least_squares
from scipy.special import elliprf, elliprj, ellipeinc, ellipkinc

from .._checks import choice, nan_outside_domain, positive_scalar, real_array, real_scalar
from . import model

__all__ = ["ellippi", "eq2_printed_length", "eq3_printed_length", "eq5_printed_x", "eq5_corrected_x",
           "eq6_printed_x_branch2", "eq6_printed_x_branch2_literal", "eq8_printed_z", "first_form", "printed_forms",
           "eq4_family", "eq4_printed_sign_zero_force", "EQ2_SECOND_FORM", "EQ3_SECOND_FORM", "EQ5",
           "EQ6_FIRST_BRANCH", "EQ6_SECOND_BRANCH", "EQ6_SECOND_BRANCH_LITERAL", "EQ7", "EQ8", "EQ7_EQ8",
           "SAMPLE_F", "SAMPLE_THETA", "SAMPLE_LAMBDA_1", "SAMPLE_LAMBDA_2", "SAMPLE_LAMBDA_PRINTED_DOMAIN",
           "EQ4_FAMILY_FORCES", "LITERAL", "PRINTED_FORMS", "printed_form_verdicts", "EQ4_DEMO", "EQ4_FAMILY",
           "EQ4_NO_FORCE", "EQ4_RESIDUAL_TOL", "eq4_printed_table"]

#: Row labels (column ``equation``) of :func:`printed_forms` (``figures/paper_printed_forms.csv``), read by the report.
EQ2_SECOND_FORM = "Eq 2, second form"
EQ3_SECOND_FORM = "Eq 3, second form"
EQ5 = "Eq 5"
EQ6_FIRST_BRANCH = "Eq 6, first branch"
EQ6_SECOND_BRANCH = "Eq 6, second branch"
EQ6_SECOND_BRANCH_LITERAL = "Eq 6, second branch, F's amplitude as printed"
EQ7 = "Eq 7"
EQ8 = "Eq 8 (+ L_d)"
EQ7_EQ8 = "Eqs 7 and 8: z₁ − z₂"
#: Column ``reading`` of :func:`printed_forms` where the printed form is evaluated as it stands.
LITERAL = "as printed"
#: The distinct printed forms that the rows of :func:`printed_forms` evaluate (row label -> printed form): both
#: readings of Eq 6's second branch are one printed form; the row z1 - z2 evaluates Eqs 7 and 8 together and
#: is no form of its own (it shows what Eq 8 does to the closure).
PRINTED_FORMS = {EQ2_SECOND_FORM: "Eq 2", EQ3_SECOND_FORM: "Eq 3", EQ5: "Eq 5", EQ6_FIRST_BRANCH: "Eq 6, first branch",
                 EQ6_SECOND_BRANCH: "Eq 6, second branch", EQ6_SECOND_BRANCH_LITERAL: "Eq 6, second branch",
                 EQ7: "Eq 7", EQ8: "Eq 8"}

#: The sample point of :func:`printed_forms`: F/EI of the size the solutions of Table 1 have (1/mm^2), an end
#: slope (rad), lambda of panel 1 (> 1) and lambda of panel 2 on each of its branches (in (-1, 1), and > 1),
#: and a lambda inside the printed domain 1 > lambda > 0 of Eqs 2 and 3.
SAMPLE_F = 2e-5
SAMPLE_THETA = 0.9
SAMPLE_LAMBDA_1 = 1.3
SAMPLE_LAMBDA_2 = (-0.5, 1.5)
SAMPLE_LAMBDA_PRINTED_DOMAIN = 0.5

#: F L_d^2/EI at which :func:`eq4_family` solves Eq 4's own equations (the size of Table 1's solutions).
EQ4_FAMILY_FORCES = (0.2, 0.4, 0.6, 0.8)
#: The Table 1 input (L_a, L_b) at which notebook 05b and the errata solve Eq 4 as printed (mm).
EQ4_DEMO = (300.0, 200.0)
#: Column ``case`` of :func:`eq4_printed_table`: a member of :func:`eq4_family`, or the pose of
#: :func:`eq4_printed_sign_zero_force`.
EQ4_FAMILY = "given force"
EQ4_NO_FORCE = "printed sign, no force"
#: The residual (dimensionless) below which Eq 4's equations count as met in :func:`eq4_printed_table`: a stated
#: tolerance, far above the round-off that the solutions reach.
EQ4_RESIDUAL_TOL = 1e-9


def ellippi(n, phi, m):
    """Incomplete elliptic integral of the third kind, Pi(n; phi | m).

    Pi(n; phi | m) = int_0^phi dt / ((1 - n sin^2 t) sqrt(1 - m sin^2 t)), from Carlson's symmetric integrals
    (DLMF 19.25.14, with c = csc^2 phi multiplied out):
    ``Pi = s R_F(cos^2 phi, 1 - m s^2, 1) + (n/3) s^3 R_J(cos^2 phi, 1 - m s^2, 1, 1 - n s^2)``,
    s = sin phi, for 0 <= phi <= pi/2, m s^2 < 1 and n s^2 < 1 (NaN elsewhere).

    Examples
    --------
    >>> from scipy.integrate import quad
    >>> n, phi, m = 0.8, 0.7, 0.8
    >>> direct = quad(lambda t: 1 / ((1 - n * np.sin(t)**2) * np.sqrt(1 - m * np.sin(t)**2)), 0, phi)[0]
    >>> print(f"{ellippi(n, phi, m):.12f} {direct:.12f}")
    0.869074655363 0.869074655363
    """
    n, phi, m = np.broadcast_arrays(*(np.asarray(v, float) for v in (n, phi, m)))
    s, c = np.sin(phi), np.cos(phi)
    y, p = 1 - m * s**2, 1 - n * s**2
    valid = (phi >= 0) & (phi <= np.pi / 2) & (y > 0) & (p > 0)
    with np.errstate(invalid="ignore"):
        safe = lambda v: np.where(valid, v, 1.0)  # noqa: E731  (keeps Carlson's functions on their domain)
        value = s * elliprf(safe(c**2), safe(y), 1.0) + n / 3 * s**3 * elliprj(safe(c**2), safe(y), 1.0, safe(p))
    return np.where(valid, value, np.nan)[()]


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


def _eq5_parts(f, lam, theta):
    """Prefactor C = sqrt(2/(f(lam+1))), amplitude phi (as in Eq 2) and parameter m = k^2 = 2/(1+lam) of Eq 5."""
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.cos(theta)
        phi = np.arcsin(np.sqrt((lam + 1) * (1 - c) / (2 * (lam - c))))
        return np.sqrt(2 / (f * (lam + 1))), phi, 2 / (1 + lam)


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
def eq5_printed_x(f, lam, theta):
    """Eq 5 as printed, a single term: C (1 - lam) Pi(k^2; phi, k), C = sqrt(2/(f(lam+1))), k = sqrt(2/(1+lam)).

    The print gives Pi two arguments (amplitude phi as in Eq 2, modulus k) and no
    characteristic; it is read as the elliptic integral of the third kind with
    characteristic n = k^2, the one for which the term is part of the integral
    (:func:`eq5_corrected_x`). Negative on the printed domain lambda > 1, where
    x = int cos(theta) ds > 0.

    Examples
    --------
    >>> print(f"{eq5_printed_x(2e-5, 1.3, 0.9):.4f}")
    -92.4876
    """
    C, phi, m = _eq5_parts(f, lam, theta)
    return C * (1 - lam) * ellippi(m, phi, m)


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
def eq5_corrected_x(f, lam, theta):
    """Eq 5 with its missing term: C {lam F(phi, k) + (1 - lam) Pi(k^2; phi, k)}, equal to int cos(theta) ds.

    Examples
    --------
    >>> print(f"{eq5_corrected_x(2e-5, 1.3, 0.9):.4f}  {first_form('x', 2e-5, 1.3, 0.9, 1):.4f}")
    196.8580  196.8580
    """
    C, phi, m = _eq5_parts(f, lam, theta)
    return C * (lam * _ellipf(phi, m) + (1 - lam) * ellippi(m, phi, m))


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


@nan_outside_domain("where the printed form is real", ("f", "lam", "theta"))
def eq6_printed_x_branch2_literal(f, lam, theta):
    """Eq 6, second branch, with the F's amplitude as printed, sqrt((1 - cos theta)/(lam + 1)) without arcsin.

    Examples
    --------
    >>> print(f"{eq6_printed_x_branch2_literal(2e-5, -0.5, 0.9) / first_form('x', 2e-5, -0.5, 0.9, 2):.6f}")
    1.722566
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.sqrt((1 - np.cos(theta)) / (lam + 1))
        n = (1 + lam) / 2
        return np.sqrt(2 / f) * (2 * ellipeinc(np.arcsin(a), n) - ellipkinc(a, n))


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


def first_form_bound(lam, panel):
    """The largest end slope up to which the first form's integrand is real from theta = 0 (rad; NaN if not even there).

    Panel 1, (theta')^2 = 2f(lambda - cos theta): real for every theta if lambda >= 1,
    nowhere near theta = 0 if lambda < 1. Panel 2, 2f(lambda + cos theta): up to
    arccos(-lambda) for -1 < lambda < 1, every theta for lambda >= 1.

    >>> print(f"{first_form_bound(-0.5, 2):.4f} {first_form_bound(0.5, 2):.4f} {first_form_bound(0.5, 1)}")
    1.0472 2.0944 nan
    """
    lam = real_scalar("lam", lam)
    choice("panel", panel, (1, 2))
    if panel == 1:
        return np.pi if lam >= 1 else np.nan
    if lam <= -1:
        return np.nan
    return np.pi if lam >= 1 else float(np.arccos(-lam))


def first_form(kind, f, lam, theta, panel):
    """Quadrature of a panel's length, x or z from its first integral (the first forms of Eqs 2, 3, 5-8).

    (theta')^2 = 2 f (lambda - cos theta) for panel 1 and 2 f (lambda + cos theta) for
    panel 2, so ds = dtheta / theta' and L = int ds, x = int cos(theta) ds,
    z = int sin(theta) ds from 0 to the end slope ``theta``; NaN where the integrand is
    not real on [0, theta] (beyond :func:`first_form_bound`).

    >>> print(f"{first_form('L', 2e-5, 1.3, 0.9, 1):.4f}")
    222.5736
    >>> first_form('L', 2e-5, 0.5, 0.9, 1)  # Eq 2's printed domain 1 > lambda_1 > 0
    nan
    """
    choice("kind", kind, ("L", "x", "z"))
    choice("panel", panel, (1, 2))
    f, lam, theta = positive_scalar("f", f), real_scalar("lam", lam), real_scalar("theta", theta)
    if not theta <= first_form_bound(lam, panel):
        return np.nan
    weight = {"L": lambda t: 1.0, "x": np.cos, "z": np.sin}[kind]
    sign = 1.0 if panel == 1 else -1.0
    return quad(lambda t: weight(t) / np.sqrt(2 * f * (lam - sign * np.cos(t))), 0, theta, epsabs=1e-12)[0]


#: The printed domain of each row label of :func:`printed_forms`: (text as printed, predicate of (lambda, theta),
#: printed bound on theta as a function of lambda). Eq 8 prints none.
_DOMAINS = {
    EQ2_SECOND_FORM: ("1 > λ₁ > 0, 0 ≤ θ_{1,L_1} ≤ π/2", lambda lam, th: 0 < lam < 1 and 0 <= th <= np.pi / 2,
                      lambda lam: np.pi / 2),
    EQ3_SECOND_FORM: ("1 > λ₂ > 0, 0 ≤ θ_{2,L_1} ≤ π/2", lambda lam, th: 0 < lam < 1 and 0 <= th <= np.pi / 2,
                      lambda lam: np.pi / 2),
    EQ5: ("λ₁ > 1, 0 ≤ θ_{1,L_1} ≤ π/2", lambda lam, th: lam > 1 and 0 <= th <= np.pi / 2, lambda lam: np.pi / 2),
    EQ6_FIRST_BRANCH: ("0 < 1 < λ₂, 0 ≤ θ_{2,L_2} ≤ π/2", lambda lam, th: lam > 1 and 0 <= th <= np.pi / 2,
                       lambda lam: np.pi / 2),
    EQ6_SECOND_BRANCH: ("0 < |λ₂| < 1, 0 ≤ θ_{2,L_2} ≤ arcsin(−λ₂)",
                        lambda lam, th: 0 < abs(lam) < 1 and 0 <= th <= np.arcsin(-lam), lambda lam: np.arcsin(-lam)),
    EQ7: ("λ₁ > 1, 0 ≤ θ_{1,L_1} ≤ π/2", lambda lam, th: lam > 1 and 0 <= th <= np.pi / 2, lambda lam: np.pi / 2),
    EQ8: ("none printed", lambda lam, th: True, lambda lam: np.nan),
}
_DOMAINS[EQ6_SECOND_BRANCH_LITERAL] = _DOMAINS[EQ6_SECOND_BRANCH]
_DOMAINS[EQ7_EQ8] = _DOMAINS[EQ7]


def printed_forms(*, L_d, f=SAMPLE_F, theta=SAMPLE_THETA, lambda_1=SAMPLE_LAMBDA_1, lambda_2=SAMPLE_LAMBDA_2,
                  lambda_in_printed_domain=SAMPLE_LAMBDA_PRINTED_DOMAIN):
    """Each printed form of Eqs 2, 3 and 5-8 beside its correction, the closed form of :mod:`.model` and the quadrature.

    One sample point per branch (``figures/paper_printed_forms.csv``), and the lambda
    inside the printed domain 1 > lambda > 0 of Eqs 2 and 3 for the forms that print it
    (Eqs 2, 3 and Eqs 6 and 8, which are evaluated there too).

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
    lambda_in_printed_domain : float
        A lambda in (0, 1), the printed domain of Eqs 2 and 3.

    Returns
    -------
    pandas.DataFrame
        One row per form and sample point: ``equation`` (the labels ``EQ*`` of this
        module), ``quantity``, ``lambda`` (of the equation's panel; for :data:`EQ7_EQ8`
        lambda_2, with panel 1 at ``lambda_1``), ``theta (rad)``, ``reading`` (how the
        printed form was read to be evaluated; :data:`LITERAL` where it is evaluated as it
        stands), ``printed domain`` (as printed) and ``in printed domain`` (the sample
        point lies in it), ``printed θ bound (rad)`` and ``first-form θ bound (rad)``
        (:func:`first_form_bound`), ``printed modulus`` (the modulus k the form prints,
        at this lambda; NaN for Eqs 7 and 8), ``printed (mm)``, ``corrected (mm)`` (the
        printed form with the correction the errata state: Eq 5 with its term lambda F,
        Eq 3 with the modulus and amplitude of its branch, Eq 6's second branch with the
        prefactor sqrt(EI/F), Eq 8 with the opposite sign; the others as printed),
        ``closed form (mm)``, ``quadrature (mm)`` (NaN where the first form is not real),
        ``printed / quadrature`` and the flags ``printed = quadrature``,
        ``corrected = quadrature``, ``closed form = quadrature`` (relative 1e-9).

    Examples
    --------
    >>> forms = printed_forms(L_d=210.0)
    >>> forms.loc[forms.equation == EQ3_SECOND_FORM, "printed = quadrature"].tolist()
    [False, False, False]
    >>> eq5 = forms[forms.equation == EQ5].iloc[0]
    >>> print(f"{eq5['printed (mm)']:.2f} {eq5['corrected (mm)']:.2f} {eq5['quadrature (mm)']:.2f}")
    -92.49 196.86 196.86
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    low, high = lambda_2
    inside = real_scalar("lambda_in_printed_domain", lambda_in_printed_domain)
    mod_1 = lambda lam: np.sqrt(2 / (1 + lam))  # noqa: E731  (the moduli as printed)
    mod_2 = lambda lam: np.sqrt((1 + lam) / 2)  # noqa: E731
    none = lambda lam: np.nan  # noqa: E731
    eq8_printed = lambda f_, lam, th: eq8_printed_z.unchecked(f_, lam, th, L_d) + L_d  # noqa: E731
    eq8_corrected = model.panel2_z
    z_gap = {  # z_1 - z_2 with panel 1 at lambda_1 (Eq 7) and panel 2 at lambda (Eq 8 with its - L_d)
        "printed": lambda f_, lam, th: (model.panel1_z.unchecked(f_, lambda_1, th)
                                        - eq8_printed_z.unchecked(f_, lam, th, L_d)),
        "corrected": lambda f_, lam, th: (model.panel1_z.unchecked(f_, lambda_1, th)
                                          - (model.panel2_z.unchecked(f_, lam, th) - L_d)),
        "quadrature": lambda lam: first_form("z", f, lambda_1, theta, 1) - (first_form("z", f, lam, theta, 2) - L_d),
    }
    restored = "F's amplitude re-read as arcsin√((1 − cos θ₂)/(λ₂ + 1)), as in the E term"
    pi_reading = "Π read as the elliptic integral of the third kind with characteristic n = k² (no n printed)"
    rows = [
        # label, quantity, lambda, panel, kind, printed, corrected, closed, reading, printed modulus
        (EQ2_SECOND_FORM, "panel 1 length", lambda_1, 1, "L", eq2_printed_length, eq2_printed_length,
         model.panel1_length, LITERAL, mod_1),
        (EQ2_SECOND_FORM, "panel 1 length", inside, 1, "L", eq2_printed_length, eq2_printed_length,
         model.panel1_length, LITERAL, mod_1),
        (EQ5, "panel 1 x", lambda_1, 1, "x", eq5_printed_x, eq5_corrected_x, model.panel1_x, pi_reading, mod_1),
        (EQ7, "panel 1 z", lambda_1, 1, "z", model.panel1_z, model.panel1_z, model.panel1_z, LITERAL, none),
        (EQ3_SECOND_FORM, "panel 2 length", inside, 2, "L", eq3_printed_length, model.panel2_length,
         model.panel2_length, LITERAL, mod_2),
        (EQ3_SECOND_FORM, "panel 2 length", low, 2, "L", eq3_printed_length, model.panel2_length,
         model.panel2_length, LITERAL, mod_2),
        (EQ3_SECOND_FORM, "panel 2 length", high, 2, "L", eq3_printed_length, model.panel2_length,
         model.panel2_length, LITERAL, mod_2),
        (EQ6_FIRST_BRANCH, "panel 2 x", high, 2, "x", model.panel2_x, model.panel2_x, model.panel2_x, LITERAL, mod_1),
        (EQ6_SECOND_BRANCH, "panel 2 x", inside, 2, "x", eq6_printed_x_branch2, model.panel2_x, model.panel2_x,
         restored, mod_2),
        (EQ6_SECOND_BRANCH, "panel 2 x", low, 2, "x", eq6_printed_x_branch2, model.panel2_x, model.panel2_x,
         restored, mod_2),
        (EQ6_SECOND_BRANCH_LITERAL, "panel 2 x", inside, 2, "x", eq6_printed_x_branch2_literal, model.panel2_x,
         model.panel2_x, LITERAL, mod_2),
        (EQ6_SECOND_BRANCH_LITERAL, "panel 2 x", low, 2, "x", eq6_printed_x_branch2_literal, model.panel2_x,
         model.panel2_x, LITERAL, mod_2),
        (EQ8, "panel 2 z", inside, 2, "z", eq8_printed, eq8_corrected, model.panel2_z, LITERAL, none),
        (EQ8, "panel 2 z", low, 2, "z", eq8_printed, eq8_corrected, model.panel2_z, LITERAL, none),
        (EQ8, "panel 2 z", high, 2, "z", eq8_printed, eq8_corrected, model.panel2_z, LITERAL, none),
        (EQ7_EQ8, "z₁ − z₂ (|AB| = L_d needs at most L_d)", low, 2, "gap", z_gap["printed"], z_gap["corrected"],
         z_gap["corrected"], LITERAL, none),
    ]
    records = []
    for equation, quantity, lam, panel, kind, printed, corrected, closed, reading, modulus in rows:
        # NaN, not an error, where a form is not real: the table shows where each form holds.
        printed, corrected, closed = (getattr(form, "unchecked", form) for form in (printed, corrected, closed))
        text, in_domain, bound = _DOMAINS[equation]
        domain_lam = lambda_1 if equation == EQ7_EQ8 else lam  # Eq 8 prints no domain: Eq 7's, at panel 1's lambda
        quadrature = z_gap["quadrature"](lam) if kind == "gap" else first_form(kind, f, lam, theta, panel)
        records.append({
            "equation": equation, "quantity": quantity, "lambda": lam, "theta (rad)": theta, "reading": reading,
            "printed domain": text, "in printed domain": bool(in_domain(domain_lam, theta)),
            "printed θ bound (rad)": float(bound(lam)), "first-form θ bound (rad)": first_form_bound(lam, panel),
            "printed modulus": float(modulus(lam)),
            "printed (mm)": float(printed(f, lam, theta)), "corrected (mm)": float(corrected(f, lam, theta)),
            "closed form (mm)": float(closed(f, lam, theta)), "quadrature (mm)": float(quadrature),
        })
    table = pd.DataFrame(records)
    table["printed / quadrature"] = table["printed (mm)"] / table["quadrature (mm)"]
    for name in ("printed", "corrected", "closed form"):
        table[f"{name} = quadrature"] = np.isclose(table[f"{name} (mm)"], table["quadrature (mm)"], rtol=1e-9)
    return table


def printed_form_verdicts(*, L_d):
    """Each distinct printed form of Eqs 2-8, once: is its value wrong, does its printed domain hold it (``figures/paper_printed_form_verdicts.csv``).

    Read from :func:`printed_forms` at its sample points, grouped by :data:`PRINTED_FORMS`
    (the row of Eqs 7 and 8 together is left out: it is no printed form of its own).

    Parameters
    ----------
    L_d : float, keyword-only
        Panel separation (mm), for Eq 8.

    Returns
    -------
    pandas.DataFrame
        One row per printed form, in the order of :data:`PRINTED_FORMS`: ``form``,
        ``samples`` (rows of :func:`printed_forms` that evaluate it), ``value_wrong`` (at some sample
        point where both the printed form and the first form's quadrature are real, the
        two differ), ``domain_not_real`` (some sample point inside the printed domain
        has no real first form: the printed domain admits points where the integral it
        states does not exist), ``printed domain`` (as printed).

    Examples
    --------
    >>> verdicts = printed_form_verdicts(L_d=210.0).set_index("form")
    >>> verdicts.index[verdicts.value_wrong].tolist(), verdicts.index[verdicts.domain_not_real].tolist()
    (['Eq 3', 'Eq 5', 'Eq 6, second branch', 'Eq 8'], ['Eq 2'])
    """
    forms = printed_forms(L_d=L_d)
    rows = []
    for form in dict.fromkeys(PRINTED_FORMS.values()):
        block = forms[forms["equation"].map(PRINTED_FORMS) == form]
        real = block["printed (mm)"].notna() & block["quadrature (mm)"].notna()
        inside = block["in printed domain"].astype(bool)
        rows.append({"form": form, "samples": len(block),
                     "value_wrong": bool((real & ~block["printed = quadrature"].astype(bool)).any()),
                     "domain_not_real": bool((inside & block["quadrature (mm)"].isna()).any()),
                     "printed domain": block["printed domain"].iloc[0]})
    return pd.DataFrame(rows)


def _lambda_for_length(panel, f, theta, length):
    """lambda of panel 1 or 2 that gives the length at end slope theta (Eq 2 or 3; NaN if none does)."""
    fun = model.panel1_length if panel == 1 else model.panel2_length
    low = 1.0 + 1e-12 if panel == 1 else max(-1.0, -np.cos(theta)) + 1e-12
    g = lambda lam: float(fun(f, lam, theta)) - length  # noqa: E731  (the length falls as lambda grows)
    high = 2.0
    while g(high) > 0 and high < 1e12:
        high *= 4
    if not (np.isfinite(g(low)) and g(low) > 0 > g(high)):
        return np.nan
    return brentq(g, low, high, xtol=1e-14, rtol=1e-14)


def eq4_family(L_a, L_b, forces=EQ4_FAMILY_FORCES, *, L_d):
    """Eq 4's own equations solved at several given forces: each force gives a pose, so Eq 4 does not fix one.

    Eq 4 has five unknowns (F_x, theta_{1,L_1}, theta_{2,L_2}, lambda_1, lambda_2) and
    three constraints (the two lengths, |AB| = L_d); a zero objective (the moment
    balance, here with the derived sign of :func:`flexpanel.paper_fk.model.moment_balance`)
    adds a fourth equation. For each force F_x given, the other four unknowns are solved
    from these four equations (Eqs 2-3 for the lambdas, Eqs 5-10 for A, B and beta, in
    :mod:`.model`'s reading): one pose per force, a one-parameter family of them.

    Parameters
    ----------
    L_a, L_b : float
        Panel lengths (mm), L_a != L_b.
    forces : sequence of float
        F_x L_d^2 / EI of each member of the family.
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        One row per force: ``F_Ld2_per_EI``, ``x_M``, ``z_M`` (mm), ``beta_deg``,
        ``theta_A_deg``, ``theta_B_deg`` (end slopes of panels A and B) and
        ``slope_difference_deg`` (theta_A - theta_B: zero on a platform that clamps both
        ends), ``lambda_1``, ``lambda_2`` and ``residual`` (the largest |equation|, |AB| - L_d relative to L_d
        and L_d times the moment balance per EI).

    Examples
    --------
    >>> family = eq4_family(300.0, 200.0, L_d=210.0)
    >>> print(family[["x_M", "z_M", "theta_A_deg", "theta_B_deg"]].round(2).to_string(index=False))
       x_M     z_M  theta_A_deg  theta_B_deg
    248.98 -122.58        11.01         3.14
    247.48 -135.30        15.12        10.87
    245.10 -147.87        18.93        18.74
    241.88 -160.17        22.40        26.74
    """
    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: the straight pose, where Eqs 2-8 degenerate (F = 0)")
    forces = real_array("forces", forces).ravel()
    side = -1 if L_a > L_b else 1  # panel 1 (tension) is the shorter one, inside the bend
    L_in, L_out = min(L_a, L_b), max(L_a, L_b)
    rows = []
    for p in forces:
        f = positive_scalar("forces", p) / L_d**2

        def pieces(slopes):
            th1, th2 = slopes
            lam1, lam2 = _lambda_for_length(1, f, th1, L_in), _lambda_for_length(2, f, th2, L_out)
            A, B = model.end_points(f, th1, th2, lam1, lam2, L_d=L_d, side=side)
            beta = model.platform_pose(A, B)[2]
            balance = model.moment_balance(model.end_curvature(f, lam1, th1, 1), model.end_curvature(f, lam2, th2, 2),
                                           f, L_d, beta)
            return lam1, lam2, A, B, np.array([(np.hypot(*(A - B)) - L_d) / L_d, L_d * balance], dtype=float)

        def residual(slopes):
            r = pieces(slopes)[-1]
            return np.where(np.isfinite(r), r, 1e3)

        start = min(abs(L_a - L_b) / L_d, 1.5)
        sol = least_squares(residual, [start, start], bounds=([0.0, 0.0], [np.pi / 2, np.pi / 2]),
                            xtol=1e-15, ftol=1e-15, gtol=1e-15)
        lam1, lam2, A, B, r = pieces(sol.x)
        x_M, z_M, beta = model.platform_pose(A, B)
        th1, th2 = np.degrees(sol.x)
        theta_A, theta_B = (th2, th1) if side < 0 else (th1, th2)
        rows.append({"F_Ld2_per_EI": float(p), "x_M": float(x_M), "z_M": float(z_M),
                     "beta_deg": float(np.degrees(beta)),
                     "theta_A_deg": float(theta_A), "theta_B_deg": float(theta_B),
                     "slope_difference_deg": float(theta_A - theta_B), "lambda_1": float(lam1),
                     "lambda_2": float(lam2), "residual": float(np.max(np.abs(r)))})
    return pd.DataFrame(rows)


def eq4_printed_sign_zero_force(L_a, L_b, *, L_d):
    """Where Eq 4's printed objective vanishes without any force: two arcs of equal end curvature closing |AB| = L_d.

    The printed objective is (M_b - M_a - F_x L_d cos beta)^2. As F_x -> 0 it is zero
    when the end moments are equal, i.e. when both panels are circular arcs of one
    curvature kappa (Eq 1 with F_x = 0). The constraint |AB| = L_d then fixes kappa: a
    pose that meets the printed Eq 4 with two same-sense end moments and no force
    couple to balance them (not an equilibrium), and different end slopes
    kappa L_a and kappa L_b on one rigid platform.

    Returns
    -------
    dict
        ``kappa`` (1/mm), ``x_M``, ``z_M`` (mm), ``beta_deg``, ``theta_A_deg``,
        ``theta_B_deg`` (end slopes of panels A and B), ``AB`` (mm, = L_d).

    Examples
    --------
    >>> pose = eq4_printed_sign_zero_force(300.0, 200.0, L_d=210.0)
    >>> print(" ".join(f"{pose[k]:.2f}" for k in ("x_M", "z_M", "beta_deg", "theta_A_deg", "theta_B_deg")))
    247.31 -136.06 27.54 16.52 11.01
    """
    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: equal arcs close |AB| = L_d at any curvature")
    side = -1.0 if L_a > L_b else 1.0  # bend toward -Z when A is the longer panel

    def ends(kappa):
        A = np.array([np.sin(kappa * L_a) / kappa, side * (1 - np.cos(kappa * L_a)) / kappa])
        B = np.array([np.sin(kappa * L_b) / kappa, -L_d + side * (1 - np.cos(kappa * L_b)) / kappa])
        return A, B

    gap = lambda kappa: np.hypot(*np.subtract(*ends(kappa))) - L_d  # noqa: E731  (> 0 for straight panels)
    top = np.pi / (2 * max(L_a, L_b))  # both end slopes at most pi/2
    kappa = brentq(gap, 1e-12, top, xtol=1e-16)
    A, B = ends(kappa)
    x_M, z_M, beta = model.platform_pose(A, B)
    return {"kappa": float(kappa), "x_M": float(x_M), "z_M": float(z_M), "beta_deg": float(np.degrees(beta)),
            "theta_A_deg": float(np.degrees(kappa * L_a)), "theta_B_deg": float(np.degrees(kappa * L_b)),
            "AB": float(np.hypot(*(A - B)))}


def eq4_printed_table(L_a=EQ4_DEMO[0], L_b=EQ4_DEMO[1], *, L_d):
    """Eq 4 as printed at one input: its one-parameter family and its objective met without force (``figures/eq4_printed.csv``).

    Parameters
    ----------
    L_a, L_b : float, optional
        Panel lengths (mm), L_a != L_b; default :data:`EQ4_DEMO`, notebook 05b's input.
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        The rows of :func:`eq4_family` (``case`` :data:`EQ4_FAMILY`) and one row of
        :func:`eq4_printed_sign_zero_force` (``case`` :data:`EQ4_NO_FORCE`, force 0,
        slope difference theta_A - theta_B), with ``L_a``, ``L_b`` and
        ``meets_equations`` (the family's residual below :data:`EQ4_RESIDUAL_TOL`; the
        no-force pose meets them by construction) in place of the residual itself.

    Examples
    --------
    >>> table = eq4_printed_table(300.0, 200.0, L_d=210.0)
    >>> print(table[["case", "x_M", "z_M", "theta_A_deg", "theta_B_deg"]].round(2).to_string(index=False))
                      case    x_M     z_M  theta_A_deg  theta_B_deg
               given force 248.98 -122.58        11.01         3.14
               given force 247.48 -135.30        15.12        10.87
               given force 245.10 -147.87        18.93        18.74
               given force 241.88 -160.17        22.40        26.74
    printed sign, no force 247.31 -136.06        16.52        11.01
    """
    family = eq4_family(L_a, L_b, L_d=L_d)
    family.insert(0, "case", EQ4_FAMILY)
    family["meets_equations"] = family["residual"] < EQ4_RESIDUAL_TOL
    zero = eq4_printed_sign_zero_force(L_a, L_b, L_d=L_d)
    no_force = pd.DataFrame([{"case": EQ4_NO_FORCE, "F_Ld2_per_EI": 0.0, "x_M": zero["x_M"], "z_M": zero["z_M"],
                              "beta_deg": zero["beta_deg"], "theta_A_deg": zero["theta_A_deg"],
                              "theta_B_deg": zero["theta_B_deg"],
                              "slope_difference_deg": zero["theta_A_deg"] - zero["theta_B_deg"],
                              "meets_equations": True}])
    table = pd.concat([family.drop(columns="residual"), no_force], ignore_index=True)
    table.insert(1, "L_a", float(L_a))
    table.insert(2, "L_b", float(L_b))
    return table
