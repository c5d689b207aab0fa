"""The paper's own forward formulation (Section 2.2, Eqs 1–10), in a self-consistent reading.

Wang et al. (2023) restrict the load between the panels and the platform to an axial
force F_x along X (Eq 1): one panel is pushed, the other pulled, with no transverse
force. Each panel is then an elastica under a pure axial end force, whose first integral
gives its length and end point in incomplete elliptic integrals (Eqs 2, 3, 5–8), and the
pose follows from a constrained minimisation (Eq 4) solved with SQP.

The reading implemented here (notebook 05b shows where and why it departs from the print):

* Lengths in mm, angles in rad, every force and moment per unit EI (EI cancels):
  ``f = F_x/EI`` in 1/mm^2, end moment per EI ``kappa = M/EI`` in 1/mm (a curvature).
* Angles theta are measured from +X toward the side the robot bends to; 0 <= theta <= pi/2.
* Panel 1 of Eq 1 (``theta'' = +f sin theta``) is the panel in TENSION, first integral
  ``theta'^2 = 2 f (lambda_1 - cos theta)`` with ``lambda_1 >= 1``; it is the panel on the
  INSIDE of the bend. Panel 2 (``theta'' = -f sin theta``) is in COMPRESSION,
  ``theta'^2 = 2 f (lambda_2 + cos theta)`` with ``lambda_2 > -1``, on the OUTSIDE. The
  platform's moment balance makes the outside panel push and the inside one pull.
  For Table 1 (L_a > L_b, bending toward -Z) panel 1 is B and panel 2 is A.
* Hence ``lambda_1 = kappa_1^2/(2f) + cos theta_1`` and ``lambda_2 = kappa_2^2/(2f) - cos theta_2``.
* Both panels deflect toward the bending side: z of Eq 7 and of Eq 8 (without L_d) are
  deflections of the same sign, taken along -Z when L_a > L_b.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import minimize
from scipy.optimize.elementwise import find_root
from scipy.special import ellipeinc, ellipkinc

from .._checks import choice, count, nan_outside_domain, positive_scalar, real_array, within_scale
from ..formatting import power

__all__ = [
    "panel1_length",
    "panel2_length",
    "panel1_x",
    "panel2_x",
    "panel1_z",
    "panel2_z",
    "end_curvature",
    "platform_pose",
    "end_points",
    "tip_slope_closure",
    "sqp_start",
    "START_FORCE_SCALES",
    "moment_balance",
    "paper_forward_kinematics",
    "PaperModelResult",
    "VARIANTS",
    "tip_slope_sweep",
    "printed_multistart",
    "spread_on_constraints",
    "paper_model_table",
]


def _as_arrays(f, lam, theta):
    f, lam, theta = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (f, lam, theta)))
    return f, lam, theta


def _panel1_amplitude(lam, theta):
    """Amplitude phi of Eq 2: sin^2 phi = (lambda+1)(1-cos theta) / (2 (lambda - cos theta))."""
    half = np.sin(0.5 * theta) ** 2  # (1 - cos theta)/2, without cancellation near 0
    return np.arcsin(np.sqrt(np.clip((lam + 1) * half / (lam - np.cos(theta)), 0.0, 1.0)))


@nan_outside_domain("f > 0, lambda_1 > 1", ("f", "lam", "theta"))
def panel1_length(f, lam, theta):
    """Arc length of the tension panel (panel 1) with end slope theta (Eq 2).

    ``L = sqrt(1/(2f)) int_0^theta dt / sqrt(lambda - cos t)
        = sqrt(2/f) / sqrt(lambda + 1) * F(phi | m)``, with ``m = k^2 = 2/(1 + lambda)`` and
    ``sin^2 phi = (lambda+1)(1 - cos theta) / (2 (lambda - cos theta))``, as printed in Eq 2;
    valid for ``lambda > 1`` (so that ``m < 1``), not for the printed ``1 > lambda > 0``.

    Parameters
    ----------
    f : float or array
        Axial force per unit stiffness, F_x/EI (1/mm^2), > 0.
    lam : float or array
        lambda_1 > 1 (dimensionless).
    theta : float or array
        End slope theta_{1,L} (rad), 0 <= theta <= pi/2.

    Returns
    -------
    ndarray
        Length (mm).

    Raises
    ------
    ValueError
        Outside the domain (``.unchecked`` returns NaN there instead).

    Examples
    --------
    >>> print(f"{panel1_length(1e-4, 1.2, 0.5):.4f}")
    72.5888
    """
    f, lam, theta = _as_arrays(f, lam, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = 2.0 / (1.0 + lam)
        out = np.sqrt(2.0 / f) / np.sqrt(lam + 1.0) * ellipkinc(_panel1_amplitude(lam, theta), m)
    return np.where((lam > 1) & (f > 0), out, np.nan)


@nan_outside_domain("f > 0, lambda_1 > 1", ("f", "lam", "theta"))
def panel1_x(f, lam, theta):
    """X extent of the tension panel (panel 1), x = int cos(theta) ds (Eq 5, re-derived).

    ``x = sqrt(2/f)/sqrt(lambda+1) * [lambda F(phi|m) - (lambda+1) E(phi|m)
    + 2 sin(phi) cos(theta/2)]`` with phi and m of :func:`panel1_length`. Eq 5 as printed,
    ``(1 - lambda) Pi(phi, k)``, is negative for its own domain lambda > 1 and cannot be
    this integral (it is positive for theta <= pi/2).

    Examples
    --------
    >>> print(f"{panel1_x(1e-4, 1.2, 0.5):.4f}")
    69.7930
    """
    f, lam, theta = _as_arrays(f, lam, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = 2.0 / (1.0 + lam)
        phi = _panel1_amplitude(lam, theta)
        bracket = lam * ellipkinc(phi, m) - (lam + 1) * ellipeinc(phi, m) + 2 * np.sin(phi) * np.cos(0.5 * theta)
        out = np.sqrt(2.0 / f) / np.sqrt(lam + 1.0) * bracket
    return np.where((lam > 1) & (f > 0), out, np.nan)


@nan_outside_domain("f > 0, lambda_1 >= 1", ("f", "lam", "theta"))
def panel1_z(f, lam, theta):
    """Deflection of the tension panel toward the bending side (Eq 7).

    ``z = sqrt(2/f) (sqrt(lambda - cos theta) - sqrt(lambda - 1))``, >= 0, as printed.

    Examples
    --------
    >>> print(f"{panel1_z(1e-4, 1.2, 0.5):.4f}")
    17.0561
    """
    f, lam, theta = _as_arrays(f, lam, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.sqrt(2.0 / f) * (np.sqrt(lam - np.cos(theta)) - np.sqrt(lam - 1.0))
    return np.where((lam >= 1) & (f > 0), out, np.nan)


def _panel2_branches(f, lam, theta):
    """F and E terms of the compression panel on both branches of lambda_2 (Eqs 3, 6).

    Returns (length, x). For lambda >= 1: modulus k = sqrt(2/(1+lambda)) (k <= 1),
    amplitude theta/2 (Eq 6, first branch). For -1 < lambda < 1 that modulus exceeds 1,
    and the reciprocal-modulus transformation F(u|m) = F(b|1/m)/sqrt(m),
    E(u|m) = sqrt(m) E(b|1/m) - (sqrt(m) - 1/sqrt(m)) F(b|1/m), sin b = sqrt(m) sin u
    (DLMF 19.7.4) gives modulus sqrt((1+lambda)/2) and amplitude
    b = arcsin sqrt((1 - cos theta)/(1 + lambda)) (Eq 6, second branch).
    """
    half = np.sin(0.5 * theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        # Branch lambda >= 1.
        lam_hi = np.maximum(lam, 1.0)
        m = 2.0 / (1.0 + lam_hi)
        scale = np.sqrt(2.0 / f) / np.sqrt(lam_hi + 1.0)
        length_hi = scale * ellipkinc(0.5 * theta, m)
        x_hi = scale * ((lam_hi + 1) * ellipeinc(0.5 * theta, m) - lam_hi * ellipkinc(0.5 * theta, m))
        # Branch -1 < lambda < 1 (reciprocal modulus); undefined beyond theta = arccos(-lambda).
        lam_lo = np.clip(lam, -1.0 + 1e-300, 1.0)
        n = 0.5 * (1.0 + lam_lo)
        sin_b = half / np.sqrt(n)
        b = np.arcsin(np.clip(sin_b, 0.0, 1.0))
        length_lo = ellipkinc(b, n) / np.sqrt(f)
        x_lo = (2 * ellipeinc(b, n) - ellipkinc(b, n)) / np.sqrt(f)
    valid = (f > 0) & (lam > -1) & (lam + np.cos(theta) >= 0)
    length = np.where(valid, np.where(lam >= 1, length_hi, length_lo), np.nan)
    x = np.where(valid, np.where(lam >= 1, x_hi, x_lo), np.nan)
    return length, x


@nan_outside_domain("f > 0, lambda_2 > -1, lambda_2 + cos(theta) >= 0", ("f", "lam", "theta"))
def panel2_length(f, lam, theta):
    """Arc length of the compression panel (panel 2) with end slope theta (Eq 3).

    ``L = sqrt(1/(2f)) int_0^theta dt / sqrt(lambda + cos t)``: for lambda >= 1
    ``sqrt(2/f)/sqrt(lambda+1) F(theta/2 | 2/(1+lambda))``; for -1 < lambda < 1
    ``sqrt(1/f) F(b | (1+lambda)/2)``, ``sin b = sqrt((1 - cos theta)/(1 + lambda))``.
    Eq 3 prints the first form's prefactor and amplitude with the second form's modulus.

    Parameters
    ----------
    f : float or array
        F_x/EI (1/mm^2), > 0.
    lam : float or array
        lambda_2 > -1.
    theta : float or array
        End slope (rad), 0 <= theta <= arccos(-lambda) (no inflection in the panel).

    Returns
    -------
    ndarray
        Length (mm).

    Raises
    ------
    ValueError
        Outside the domain (``.unchecked`` returns NaN there instead).

    Examples
    --------
    >>> print(f"{panel2_length(1e-4, -0.5, 0.5):.4f}  {panel2_length(1e-4, 1.5, 0.5):.4f}")
    52.3249  22.5489
    """
    return _panel2_branches(*_as_arrays(f, lam, theta))[0]


@nan_outside_domain("f > 0, lambda_2 > -1, lambda_2 + cos(theta) >= 0", ("f", "lam", "theta"))
def panel2_x(f, lam, theta):
    """X extent of the compression panel (panel 2), both branches of Eq 6.

    For lambda >= 1: ``sqrt(2/f)/sqrt(lambda+1) [(1+lambda) E(theta/2|m) - lambda F(theta/2|m)]``,
    m = 2/(1+lambda), as printed. For -1 < lambda < 1: ``sqrt(1/f) [2 E(b|n) - F(b|n)]``,
    n = (1+lambda)/2: Eq 6 prints the prefactor sqrt(2EI/F), too large by sqrt(2), and
    the domain theta <= arcsin(-lambda) where the first integral needs theta <= arccos(-lambda).

    Examples
    --------
    >>> print(f"{panel2_x(1e-4, -0.5, 0.5):.4f}  {panel2_x(1e-4, 1.5, 0.5):.4f}")
    50.0921  21.6148
    """
    return _panel2_branches(*_as_arrays(f, lam, theta))[1]


@nan_outside_domain("f > 0, lambda_2 > -1, lambda_2 + cos(theta) >= 0", ("f", "lam", "theta"))
def panel2_z(f, lam, theta):
    """Deflection of the compression panel toward the bending side (Eq 8 without L_d).

    ``z = sqrt(2/f) (sqrt(lambda + 1) - sqrt(lambda + cos theta))``, >= 0. Eq 8 prints the
    opposite sign (``sqrt(lambda+cos theta) - sqrt(lambda+1)``), so that with Eq 7 the two
    panels would deflect to opposite sides for the same sign of theta.

    Examples
    --------
    >>> print(f"{panel2_z(1e-4, -0.5, 0.5):.4f}")
    13.0998
    """
    f, lam, theta = _as_arrays(f, lam, theta)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.sqrt(2.0 / f) * (np.sqrt(lam + 1.0) - np.sqrt(lam + np.cos(theta)))
    return np.where((lam > -1) & (f > 0) & (lam + np.cos(theta) >= 0), out, np.nan)


@nan_outside_domain("f > 0 and a non-negative first integral at the end", ("f", "lam", "theta"))
def end_curvature(f, lam, theta, panel):
    """End moment per unit EI, M_{i,L}/EI = sqrt(2 f (lambda_1 - cos theta)) or sqrt(2 f (lambda_2 + cos theta)).

    The magnitude of the end curvature (1/mm) from the first integral of Eq 1; with
    ``k = M^2/(2 F EI)`` this is ``lambda_1 = k + cos theta`` for panel 1 and
    ``lambda_2 = k - cos theta`` for panel 2 (the paper prints the latter for both).

    Examples
    --------
    >>> print(f"{end_curvature(1e-4, 1.2, 0.5, 1):.6f}")
    0.008030
    """
    f, lam, theta = _as_arrays(f, lam, theta)
    sign = {1: -1.0, 2: 1.0}
    if panel not in sign:
        raise ValueError(f"panel must be 1 or 2, got {panel!r}")
    with np.errstate(invalid="ignore"):
        return np.sqrt(2 * f * (lam + sign[panel] * np.cos(theta)))


def platform_pose(A, B):
    """Platform midpoint and tip angle from its end points A and B (Eqs 9 and 10).

    Parameters
    ----------
    A, B : array_like, shape (2,) or (..., 2)
        (x, z) of the end points of panels A and B (mm).

    Returns
    -------
    x_M, z_M, beta : ndarray
        Midpoint (mm) and ``beta = arctan((x_A - x_B)/(z_A - z_B))`` (rad).

    Examples
    --------
    >>> x_M, z_M, beta = platform_pose([100.0, 0.0], [100.0, -210.0])
    >>> print(f"{x_M:.1f} {z_M:.1f} {beta:.3f}")
    100.0 -105.0 0.000
    """
    A, B = np.asarray(A, float), np.asarray(B, float)
    x_M = 0.5 * (A[..., 0] + B[..., 0])  # Eq 9
    z_M = 0.5 * (A[..., 1] + B[..., 1])
    beta = np.arctan((A[..., 0] - B[..., 0]) / (A[..., 1] - B[..., 1]))  # Eq 10
    return x_M, z_M, beta


def moment_balance(kappa_1, kappa_2, f, L_d, beta, form="derived"):
    """Platform moment balance per unit EI, the quantity squared in Eq 4's objective.

    ``form="printed"``: ``M_2 - M_1 - F L_d cos beta`` (Eq 4, with the printed bracket
    read as closing before ``- F L_d cos beta``). ``form="derived"``: ``M_1 + M_2 - F L_d cos beta``,
    the balance about B of a platform pulled back at the inside panel and pushed at the
    outside one, both end moments bending it the same way. Returned per EI (1/mm).

    Examples
    --------
    >>> print(f"{moment_balance(0.002, 0.003, 5e-5, 210.0, 0.0):.6f}")
    -0.005500
    """
    if form == "derived":
        return kappa_1 + kappa_2 - f * L_d * np.cos(beta)
    if form == "printed":
        return kappa_2 - kappa_1 - f * L_d * np.cos(beta)
    raise ValueError(f"form must be 'derived' or 'printed', got {form!r}")


@nan_outside_domain("the domains of Eqs 5-8 for both panels", ("f", "theta_1", "theta_2", "lambda_1", "lambda_2"))
def end_points(f, theta_1, theta_2, lambda_1, lambda_2, *, L_d, side):
    """End points A and B of the two panels (Eqs 5–8 in this module's reading).

    Parameters
    ----------
    f, theta_1, theta_2, lambda_1, lambda_2 : float
        F_x/EI (1/mm^2), the end slopes (rad) and lambdas of panel 1 (tension, inside of
        the bend) and panel 2 (compression, outside).
    L_d : float
        Distance C–D (mm); C = (0, 0) is A's base, D = (0, -L_d) is B's.
    side : {-1, +1}
        Direction of the bend along Z: -1 when L_a > L_b (Table 1; panel 1 is then B),
        +1 when L_a < L_b (panel 1 is A).

    Returns
    -------
    A, B : ndarray, shape (2,)
        (x, z) in mm.

    Examples
    --------
    >>> A, B = end_points(1e-5, 0.2, 0.2, 1.08, -0.94, L_d=210.0, side=-1)
    >>> print(f"A = ({A[0]:.2f}, {A[1]:.2f}), B = ({B[0]:.2f}, {B[1]:.2f})")
    A = (193.24, -20.03), B = (151.20, -224.88)
    """
    if side not in (-1, 1) or isinstance(side, bool):
        raise ValueError(f"side must be -1 or +1, got {side!r}")
    L_d = positive_scalar("L_d", L_d, "mm")
    inside = np.array([panel1_x.unchecked(f, lambda_1, theta_1), side * panel1_z.unchecked(f, lambda_1, theta_1)], dtype=float)
    outside = np.array([panel2_x.unchecked(f, lambda_2, theta_2), side * panel2_z.unchecked(f, lambda_2, theta_2)], dtype=float)
    if side > 0:  # bend toward +Z: A (base C) is inside, B (base D) outside
        return inside, outside + [0.0, -L_d]
    return outside, inside + [0.0, -L_d]


def _eq4_state(f, theta_1, theta_2, lambda_1, lambda_2, L_d, side):
    """End points, tip angle, end curvatures and lengths of one Eq 4 point, for scalars, fast.

    The same floating-point operations as :func:`end_points`, :func:`platform_pose`,
    :func:`end_curvature`, :func:`panel1_length` and :func:`panel2_length` called one
    after the other (each shared term computed once, only the lambda_2 branch that
    applies), so the SLSQP iterations of :func:`paper_forward_kinematics` take the same
    steps; the tests check that it equals those functions bit for bit.

    Returns
    -------
    (A, B, beta, kappa_1, kappa_2, length_1, length_2)
        NaN where a panel is outside its domain, as the ``.unchecked`` functions give.
    """
    nan = np.nan
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(2.0 / f)
        # Panel 1 (tension): Eqs 2, 5 (re-derived) and 7.
        cos_1 = np.cos(theta_1)
        half = np.sin(0.5 * theta_1) ** 2  # as in _panel1_amplitude
        amplitude = np.arcsin(np.sqrt(np.clip((lambda_1 + 1) * half / (lambda_1 - cos_1), 0.0, 1.0)))
        m = 2.0 / (1.0 + lambda_1)
        scale = root / np.sqrt(lambda_1 + 1.0)
        first_kind = ellipkinc(amplitude, m)
        bracket = (lambda_1 * first_kind - (lambda_1 + 1) * ellipeinc(amplitude, m)
                   + 2 * np.sin(amplitude) * np.cos(0.5 * theta_1))
        valid_1 = (lambda_1 > 1) & (f > 0)
        length_1 = scale * first_kind if valid_1 else nan
        x_1 = scale * bracket if valid_1 else nan
        z_1 = root * (np.sqrt(lambda_1 - cos_1) - np.sqrt(lambda_1 - 1.0)) if (lambda_1 >= 1) & (f > 0) else nan
        # Panel 2 (compression): Eqs 3, 6 and 8, on the branch of lambda_2.
        cos_2 = np.cos(theta_2)
        if lambda_2 >= 1:
            lam_hi = np.maximum(lambda_2, 1.0)
            m = 2.0 / (1.0 + lam_hi)
            scale = root / np.sqrt(lam_hi + 1.0)
            first_kind = ellipkinc(0.5 * theta_2, m)
            length_2 = scale * first_kind
            x_2 = scale * ((lam_hi + 1) * ellipeinc(0.5 * theta_2, m) - lam_hi * first_kind)
        else:
            n = 0.5 * (1.0 + np.clip(lambda_2, -1.0 + 1e-300, 1.0))
            b = np.arcsin(np.clip(np.sin(0.5 * theta_2) / np.sqrt(n), 0.0, 1.0))
            first_kind = ellipkinc(b, n)
            length_2 = first_kind / np.sqrt(f)
            x_2 = (2 * ellipeinc(b, n) - first_kind) / np.sqrt(f)
        valid_2 = (f > 0) & (lambda_2 > -1) & (lambda_2 + cos_2 >= 0)
        if not valid_2:
            length_2 = x_2 = nan
        z_2 = root * (np.sqrt(lambda_2 + 1.0) - np.sqrt(lambda_2 + cos_2)) if valid_2 else nan
        # End points (end_points), tip angle (Eq 10) and end curvatures.
        inside = np.array([x_1, side * z_1], dtype=float)
        outside = np.array([x_2, side * z_2], dtype=float)
        if side > 0:
            A, B = inside, outside + [0.0, -L_d]
        else:
            A, B = outside, inside + [0.0, -L_d]
        beta = np.arctan((A[0] - B[0]) / (A[1] - B[1]))
        kappa_1 = np.sqrt(2 * f * (lambda_1 - cos_1))
        kappa_2 = np.sqrt(2 * f * (lambda_2 + cos_2))
    return A, B, beta, kappa_1, kappa_2, length_1, length_2


def _lambda_for_length(panel, f, theta, length):
    """lambda_i that gives panel i the given length at end slope theta (a 1-D root of Eq 2 or 3)."""
    from scipy.optimize import brentq

    fun = panel1_length.unchecked if panel == 1 else panel2_length.unchecked
    low = 1.0 + 1e-14 if panel == 1 else max(-1.0, -np.cos(theta)) + 1e-14
    g = lambda lam: float(fun(f, lam, theta)) - length  # noqa: E731  (length falls as lambda grows)
    high = 2.0
    while g(high) > 0 and high < 1e15:
        high *= 10
    if not (g(low) > 0 > g(high)):
        return np.nan
    return brentq(g, low, high, xtol=1e-15, rtol=1e-14)


def tip_slope_closure(L_a, L_b, f, *, L_d):
    """Closure of the loop when both ends are perpendicular to AB, for a given axial force.

    With theta_1 = theta_2 = theta (the rigid platform's tip-slope condition) and F_x
    given, the lengths (Eqs 2, 3) fix lambda_1 and lambda_2, and theta is chosen so
    that AB is perpendicular to the panel ends. What is left of the closure
    A - B = L_d n (n the unit normal of the ends) is its normal component
    ``(A - B).n - L_d``: zero only where the x-force model can hold a rigid platform
    with its ends normal to AB. The moment balance (derived form) is returned too.

    Parameters
    ----------
    L_a, L_b : float
        Panel lengths (mm), different.
    f : float
        F_x/EI (1/mm^2), > 0.
    L_d : float, keyword-only

    Returns
    -------
    dict
        ``theta`` (rad), ``lambda_1``, ``lambda_2``, ``normal_gap`` (mm) and
        ``moment_residual`` (per EI, 1/mm); NaN where no theta closes the tangential
        component.

    Examples
    --------
    >>> c = tip_slope_closure(200.0, 150.0, 1e-6, L_d=210.0)
    >>> print(f"{c['theta']:.5f} {c['normal_gap']:.4f} {c['moment_residual']:.6f}")
    0.23816 -0.1133 0.002570
    """
    from scipy.optimize import brentq

    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d, f = positive_scalar("L_d", L_d, "mm"), positive_scalar("f", f, "1/mm^2")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: no bend, no force")
    side = -1 if L_a > L_b else 1
    L_in, L_out = min(L_a, L_b), max(L_a, L_b)

    def state(theta):
        lam1 = _lambda_for_length(1, f, theta, L_in)
        lam2 = _lambda_for_length(2, f, theta, L_out)
        A, B = end_points.unchecked(f, theta, theta, lam1, lam2, L_d=L_d, side=side)
        tangent = np.array([np.cos(theta), side * np.sin(theta)])
        normal = np.array([-side * np.sin(theta), np.cos(theta)])
        return lam1, lam2, (A - B) @ tangent, (A - B) @ normal - L_d

    grid = np.linspace(1e-3, np.pi / 2 - 1e-3, 64)
    along = np.array([state(t)[2] for t in grid])
    change = np.flatnonzero(np.isfinite(along[:-1]) & np.isfinite(along[1:]) & (np.sign(along[:-1]) != np.sign(along[1:])))
    nan = {"theta": np.nan, "lambda_1": np.nan, "lambda_2": np.nan, "normal_gap": np.nan, "moment_residual": np.nan}
    if change.size == 0:
        return nan
    i = change[0]
    theta = brentq(lambda t: state(t)[2], grid[i], grid[i + 1], xtol=1e-14)
    lam1, lam2, _, gap = state(theta)
    k1, k2 = end_curvature.unchecked(f, lam1, theta, 1), end_curvature.unchecked(f, lam2, theta, 2)
    return {"theta": theta, "lambda_1": lam1, "lambda_2": lam2, "normal_gap": float(gap),
            "moment_residual": float(moment_balance(k1, k2, f, L_d, theta))}


#: Variants of Eq 4. "printed": unknowns (F, theta_1, theta_2, lambda_1, lambda_2), the printed
#: objective (M_2 - M_1 - F L_d cos beta)^2 and the three printed constraints; the end slopes are
#: free, so four equations hold five unknowns (underdetermined). "completed": the derived moment
#: balance (M_1 + M_2 - F L_d cos beta) and the tip-slope condition of the rigid platform in the
#: form theta_1 = theta_2 (both ends clamped to one body): four equations, four unknowns. The
#: full condition, theta_1 = theta_2 = |beta| (ends perpendicular to AB), would make it five
#: equations besides the moment balance: see :func:`tip_slope_closure`.
VARIANTS = ("printed", "completed")


@dataclass
class PaperModelResult:
    """Solution of Eq 4 for one pair of panel lengths (mm, rad, per unit EI)."""

    L_a: float
    L_b: float
    L_d: float
    variant: str
    x_M: float  # NaN unless success
    z_M: float  # NaN unless success
    beta: float  # NaN unless success
    success: bool
    message: str  # the verdict (whether the constraints and the balance are met to _SOLVED)
    diagnosis: str  # where the best start stopped, and SLSQP's message: depends on the last bits
    f: float  # F_x / EI, 1/mm^2
    theta_1: float  # end slope of panel 1 (tension, inside), rad
    theta_2: float  # end slope of panel 2 (compression, outside), rad
    lambda_1: float
    lambda_2: float
    A: np.ndarray = field(repr=False)  # end points where SLSQP stopped (also on failure), mm
    B: np.ndarray = field(repr=False)
    moment_residual: float  # derived balance M_1 + M_2 - F L_d cos beta, per EI (1/mm)
    constraint_residual: float  # largest |equality constraint| (mm or rad)
    perpendicularity: float  # |beta| - mean end slope (rad): 0 when the ends are normal to AB
    nit: int
    starts_tried: int  # how many SLSQP starts were run (see START_FORCE_SCALES): depends on the last bits


def sqp_start(L_a, L_b, *, L_d):
    """The default SLSQP start for Eq 4, from the constant-curvature picture.

    Both panels bent by the common angle |L_a - L_b|/L_d, F from the moment balance of
    those arcs, the arc curvature put at the tension panel's base and at the
    compression panel's tip (so that both lambdas lie in their domains).

    Returns
    -------
    ndarray, shape (5,)
        The paper's unknowns (F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2).

    Examples
    --------
    >>> print(" ".join(f"{v:.4f}" for v in sqp_start(300.0, 200.0, L_d=210.0)))
    0.9376 0.4762 0.4762 1.1333 -0.8295
    """
    return _start(min(L_a, L_b), max(L_a, L_b), L_d)


def _start(L_in, L_out, L_d):
    theta = min(abs(L_out - L_in) / L_d, 1.5)
    k_in, k_out = theta / L_in, theta / L_out  # arc curvatures
    f = (k_in + k_out) / (L_d * np.cos(theta))  # the x-force couple balancing both end moments
    # The tension panel's curvature grows along it and the compression panel's shrinks, so
    # the arc curvature is put at the tension panel's base and the compression panel's tip:
    # both lambdas are then inside their domains (lambda_1 >= 1, lambda_2 + cos theta >= 0).
    return np.array([f * L_d**2, theta, theta, 1 + k_in**2 / (2 * f), k_out**2 / (2 * f) - np.cos(theta)])


#: Eq 4 counts as solved when its constraints (mm, rad) and L_d times its moment balance per EI are met
#: to this, far above where SLSQP and Newton's polish end (round-off).
_SOLVED = 1e-6

#: Factors applied to the start's force when the constant-curvature start fails (in this order).
START_FORCE_SCALES = (1.0, 0.5, 2.0, 0.3, 3.0)


def _scaled_start(base, scale):
    """The start with F scaled, keeping the base curvature of panel 1 and tip curvature of panel 2."""
    p, th1, th2, lam1, lam2 = base
    return np.array([p * scale, th1, th2, 1 + (lam1 - 1) / scale, (lam2 + np.cos(th2)) / scale - np.cos(th2)])


def _to_base_curvatures(v):
    """(p, th1, th2, lam1, lam2) -> (p, th1, th2, a1, a2), a_i = base curvature times L_d.

    From the first integrals at s = 0: lambda_1 = 1 + a_1^2/(2p), lambda_2 = -1 + a_2^2/(2p),
    so any a_i >= 0 keeps lambda_1 >= 1 and lambda_2 >= -1: SQP can then not leave the
    domain of Eqs 2–8, which it does with the lambdas as variables.
    """
    p, th1, th2, lam1, lam2 = v
    return np.array([p, th1, th2, np.sqrt(2 * p * max(lam1 - 1, 0.0)), np.sqrt(2 * p * max(lam2 + 1, 0.0))])


def _to_lambdas(u):
    p, th1, th2, a1, a2 = u
    return np.array([p, th1, th2, 1 + a1**2 / (2 * p), -1 + a2**2 / (2 * p)])


def paper_forward_kinematics(L_a, L_b, *, L_d, variant="completed", x0=None, tol=1e-12, maxiter=100):
    """Pose of the platform from the paper's formulation, Eq 4 solved by SLSQP (Eqs 2–10).

    Unknowns ``(F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2)``; equality constraints:
    the two lengths (Eqs 2 and 3) and ``|AB| = L_d`` (from Eqs 5–8), plus those of the
    variant (see :data:`VARIANTS`); objective: the square of the moment balance
    (:func:`moment_balance`, times L_d to make it dimensionless). Panel 1 is the shorter
    panel (tension, inside of the bend), panel 2 the longer; the bend goes toward -Z with
    beta > 0 when L_a > L_b (Table 1), toward +Z with beta < 0 when L_a < L_b.

    Parameters
    ----------
    L_a, L_b : float
        Panel lengths (mm), finite, positive and different (equal lengths give the
        straight pose, where the elliptic forms degenerate: F = 0, lambda infinite).
    L_d : float, keyword-only
        Distance C–D = |AB| (mm).
    variant : {"completed", "printed"}
    x0 : array_like of 5 floats, optional
        Start ``(F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2)``; default from the
        constant-curvature picture.
    tol, maxiter : passed to ``scipy.optimize.minimize(method="SLSQP")``.

    Returns
    -------
    PaperModelResult
        ``success`` when a start meets the constraints and the moment balance to 1e-6
        (then, for the completed variant, Newton's steps locate the root to round-off);
        ``message`` says which was not met otherwise, ``diagnosis`` where the best start
        stopped (that, and how many starts were tried, depend on the machine's last bits).

    Raises
    ------
    ValueError
        For non-finite or non-positive lengths, L_a == L_b, or an unknown variant.

    Examples
    --------
    >>> r = paper_forward_kinematics(200.0, 150.0, L_d=210.0)
    >>> print(r.success, f"{r.x_M:.2f} {r.z_M:.2f} {np.degrees(r.beta):.2f}")
    True 173.85 -122.35 13.65
    """
    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    within_scale("L_a", L_a, L_d, "L_d")
    within_scale("L_b", L_b, L_d, "L_d")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: the straight pose, where Eqs 2–8 degenerate (F = 0)")
    choice("variant", variant, VARIANTS)
    positive_scalar("tol", tol)
    count("maxiter", maxiter, 1)
    side = -1 if L_a > L_b else 1  # direction of the bend along Z
    L_in, L_out = min(L_a, L_b), max(L_a, L_b)

    evaluated = {}  # SLSQP asks for the objective and the constraints at the same points: evaluate each once

    def pieces(u):
        key = u.tobytes()
        if key not in evaluated:
            if len(evaluated) > 64:
                evaluated.clear()
            v = _to_lambdas(u)
            p, th1, th2, lam1, lam2 = v
            f = p / L_d**2
            A, B, beta, k1, k2, *lengths = _eq4_state(f, th1, th2, lam1, lam2, L_d, side)  # NaN: SLSQP's penalty below
            evaluated[key] = (v, f, A, B, beta, k1, k2, lengths)
        return evaluated[key]

    form = "printed" if variant == "printed" else "derived"

    def objective(u):
        v, f, A, B, beta, k1, k2, _ = pieces(u)
        value = (L_d * moment_balance(k1, k2, f, L_d, beta, form)) ** 2  # Eq 4, objective
        return float(value) if np.isfinite(value) else 1e6

    def equalities(u):
        v, f, A, B, beta, k1, k2, (length_1, length_2) = pieces(u)
        p, th1, th2, lam1, lam2 = v
        eq = [
            (length_1 - L_in) / L_d,  # Eq 4, first constraint
            (length_2 - L_out) / L_d,  # Eq 4, second constraint
            (np.hypot(*(A - B)) - L_d) / L_d,  # Eq 4, third constraint
        ]
        if variant == "completed":
            eq += [th1 - th2]  # both ends clamped to the rigid platform
        eq = np.array(eq, dtype=float)
        return np.where(np.isfinite(eq), eq, 1e3)

    # Variables: F L_d^2/EI, the end slopes, and the base curvatures (times L_d) that stand
    # for the lambdas (see _to_base_curvatures); lambda_1 > 1 strictly keeps Eq 2 finite.
    bounds = [(1e-8, 1e4), (0.0, np.pi / 2), (0.0, np.pi / 2), (1e-9, 1e3), (1e-9, 1e3)]
    constraints = [
        {"type": "eq", "fun": equalities},
        # No inflection inside the compression panel: lambda_2 + cos theta_2 >= 0 (Eq 6's domain).
        {"type": "ineq", "fun": lambda u: np.array([_to_lambdas(u)[4] + np.cos(u[2])])},
    ]
    if x0 is None:
        # The constant-curvature start, then the same with F scaled: SLSQP also stops at
        # constrained minima where the moment balance is not met (e.g. F -> 0).
        base = _start(L_in, L_out, L_d)
        starts = [_scaled_start(base, scale) for scale in START_FORCE_SCALES]
    else:
        start = real_array("x0", x0)
        if start.shape != (5,):
            raise ValueError(f"x0 must be 5 numbers (F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2); got shape {start.shape}")
        starts = [start]

    best = None
    for tried, start in enumerate(starts, start=1):
        sol = minimize(objective, _to_base_curvatures(start), method="SLSQP", bounds=bounds,
                       constraints=constraints, options={"ftol": tol, "maxiter": maxiter})
        v, f, A, B, beta, k1, k2, _ = pieces(sol.x)
        eq = equalities(sol.x)
        violation = float(np.max(np.abs(eq * np.r_[[L_d] * 3, np.ones(eq.size - 3)])))  # mm, rad
        balance = float(moment_balance(k1, k2, f, L_d, beta, form))
        feasible = np.isfinite(violation) and violation < _SOLVED
        balanced = np.isfinite(balance) and abs(balance) * L_d < _SOLVED
        if not feasible:
            diagnosis = f"{sol.message}; equality constraints violated by {violation:.3g}"
        elif not balanced:
            if v[4] + np.cos(v[2]) < 1e-4:
                why = (f"panel 2's end curvature is zero (lambda_2 + cos theta_2 = {v[4] + np.cos(v[2]):.1e}): "
                       "a balance needs an inflection in panel 2, outside Eqs 3 and 6")
            elif v[0] < 1e-3:
                why = f"F -> 0 (F L_d^2/EI = {v[0]:.1e}): the constant-curvature limit, where nothing balances the end moments"
            else:
                why = "a constrained minimum of the residual"
            diagnosis = f"{sol.message}, but the moment balance is not met: L_d*|residual| = {abs(balance) * L_d:.3g}; {why}"
        else:
            diagnosis = str(sol.message)
        score = (not (feasible and balanced), not feasible, abs(balance) if np.isfinite(balance) else np.inf)
        if best is None or score < best[0]:
            best = (score, sol, v, f, A, B, beta, k1, k2, violation, diagnosis, tried)
        if feasible and balanced:
            break
    score, sol, v, f, A, B, beta, k1, k2, violation, diagnosis, tried = best
    success = not score[0]
    if success:
        message = f"Eq 4 solved: constraints and moment balance met to {power(_SOLVED)}"
    elif score[1]:
        message = f"no start meets Eq 4's constraints to {power(_SOLVED)} mm"
    else:
        message = f"no start meets the moment balance to {power(_SOLVED)} (L_d times its residual per EI)"
    if success and variant == "completed":
        # Square: four equalities and the balance in five unknowns. SLSQP stops where the last bits
        # decide; Newton's steps from there find the root to round-off, the same on every machine.
        def square(u):
            v, f, A, B, beta, k1, k2, _ = pieces(u)
            return np.r_[equalities(u), L_d * moment_balance(k1, k2, f, L_d, beta, form)]

        polished = _newton_polish(square, sol.x)
        v, f, A, B, beta, k1, k2, _ = pieces(polished)
        eq = equalities(polished)
        violation = float(np.max(np.abs(eq * np.r_[[L_d] * 3, np.ones(eq.size - 3)])))
    x_M, z_M, beta = platform_pose(A, B)
    mean_slope = 0.5 * (v[1] + v[2])
    perpendicularity = float(abs(beta) - mean_slope)
    moment_residual = float(moment_balance(k1, k2, f, L_d, beta, "derived"))
    if not success:  # no pose is reported for a failure; A, B and the unknowns say where SLSQP stopped
        x_M = z_M = beta = np.nan
    return PaperModelResult(
        L_a=L_a, L_b=L_b, L_d=L_d, variant=variant,
        x_M=float(x_M), z_M=float(z_M), beta=float(beta),
        success=success, message=message, diagnosis=diagnosis,
        f=float(f), theta_1=float(v[1]), theta_2=float(v[2]), lambda_1=float(v[3]), lambda_2=float(v[4]),
        A=A, B=B,
        moment_residual=moment_residual,
        constraint_residual=violation,
        perpendicularity=perpendicularity,
        nit=int(sol.nit),
        starts_tried=tried,
    )


def _balance_terms(pieces):
    """(kappa_1, kappa_2, f) of :func:`moment_balance` from the evaluated pieces of :func:`paper_forward_kinematics`."""
    v, f, A, B, beta, k1, k2, _ = pieces
    return k1, k2, f


#: Newton steps of :func:`_newton_polish`, and the relative step of its central differences.
_NEWTON_STEPS, _DIFFERENCE_STEP = 12, 1e-6


def _newton_polish(residual, u):
    """Newton's method on a square system from ``u``, with a central-difference Jacobian; the best point it visits.

    Each step solves the linearised system; it ends when a step no longer reduces the
    largest |residual| (round-off reached) or after :data:`_NEWTON_STEPS` steps. The root
    is then located to round-off whatever the Jacobian's small error (which only slows the
    convergence), so that machines that differ in their last bits agree on it.
    """
    u = np.array(u, dtype=float)
    r = residual(u)
    best, best_norm = u, float(np.max(np.abs(r)))
    for _ in range(_NEWTON_STEPS):
        h = _DIFFERENCE_STEP * np.maximum(np.abs(u), 1e-3)
        jacobian = np.column_stack([(residual(u + h[k] * e) - residual(u - h[k] * e)) / (2 * h[k])
                                    for k, e in enumerate(np.eye(u.size))])
        try:
            u = u - np.linalg.solve(jacobian, r)
        except np.linalg.LinAlgError:
            break
        r = residual(u)
        norm = float(np.max(np.abs(r)))
        if not np.isfinite(norm) or norm >= best_norm:
            break
        best, best_norm = u, norm
    return best


def _lambdas_for_lengths(panel, f, theta, length):
    """:func:`_lambda_for_length` for arrays of (f, theta) at once: the same bracket, the same tolerances.

    The length falls monotonically as lambda grows. The bracket is the scalar version's
    (``lambda`` just above its domain's bound, and ``2, 20, 200, ...`` up to 1e15), the
    root is found by scipy's elementwise Chandrupatla search (``find_root``) to brentq's
    tolerances in the scalar version. NaN where the bracket holds no root.
    """
    fun = panel1_length.unchecked if panel == 1 else panel2_length.unchecked
    f, theta = np.broadcast_arrays(np.asarray(f, dtype=float), np.asarray(theta, dtype=float))
    low = (np.ones(theta.shape) if panel == 1 else np.maximum(-1.0, -np.cos(theta))) + 1e-14

    def g(lam, f, theta):
        return fun(f, lam, theta) - length

    high = np.full(theta.shape, 2.0)
    with np.errstate(invalid="ignore"):
        while True:
            grow = (g(high, f, theta) > 0) & (high < 1e15)
            if not grow.any():
                break
            high = np.where(grow, 10.0 * high, high)
        bracketed = (g(low, f, theta) > 0) & (g(high, f, theta) < 0)
        root = find_root(g, (low, high), args=(f, theta), tolerances={"xatol": 1e-15, "xrtol": 1e-14})
    return np.where(bracketed & root.success, root.x, np.nan)


def _tip_slope_states(L_in, L_out, f, theta, side, L_d):
    """lambda_1, lambda_2, and the tangential and normal components of A - B - L_d n, for arrays of (f, theta)."""
    lam1 = _lambdas_for_lengths(1, f, theta, L_in)
    lam2 = _lambdas_for_lengths(2, f, theta, L_out)
    inside = (panel1_x.unchecked(f, lam1, theta), side * panel1_z.unchecked(f, lam1, theta))
    outside = (panel2_x.unchecked(f, lam2, theta), side * panel2_z.unchecked(f, lam2, theta))
    if side > 0:  # as in end_points: A is inside when the bend goes toward +Z
        (x_A, z_A), (x_B, z_B) = inside, (outside[0], outside[1] - L_d)
    else:
        (x_A, z_A), (x_B, z_B) = outside, (inside[0], inside[1] - L_d)
    dx, dz = x_A - x_B, z_A - z_B
    along = dx * np.cos(theta) + dz * side * np.sin(theta)
    normal = -dx * side * np.sin(theta) + dz * np.cos(theta) - L_d
    return lam1, lam2, along, normal


def tip_slope_sweep(L_a, L_b, forces, *, L_d):
    """:func:`tip_slope_closure` over a range of axial forces: the normal gap (mm) and L_d x the moment residual.

    The same construction as :func:`tip_slope_closure` (the same grid of end slopes, the
    first sign change of the tangential closure, its root to 1e-14 rad), evaluated for
    all forces at once: scipy's elementwise root search (``find_root``) in place of the
    scalar ``brentq`` calls, to the same tolerances. The tests hold it to
    :func:`tip_slope_closure`.

    Parameters
    ----------
    L_a, L_b : float
        Panel lengths (mm), different.
    forces : array_like
        F_x/EI values (1/mm^2), > 0.
    L_d : float, keyword-only

    Returns
    -------
    (gap, moment) : tuple of ndarray, shape (len(forces),)
        NaN where no end slope closes the tangential component.

    Examples
    --------
    >>> gap, moment = tip_slope_sweep(200.0, 150.0, [1e-6], L_d=210.0)
    >>> print(f"{gap[0]:.4f} {moment[0] / 210.0:.6f}")
    -0.1133 0.002570
    """
    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: no bend, no force")
    forces = np.atleast_1d(real_array("forces", forces))
    if not np.all(forces > 0):
        raise ValueError(f"forces must be > 0 (F_x/EI in 1/mm^2); got {forces[~(forces > 0)][0]!r}")
    side = -1 if L_a > L_b else 1
    L_in, L_out = min(L_a, L_b), max(L_a, L_b)
    grid = np.linspace(1e-3, np.pi / 2 - 1e-3, 64)  # tip_slope_closure's grid of end slopes
    along = _tip_slope_states(L_in, L_out, forces[:, None], grid[None, :], side, L_d)[2]
    change = np.isfinite(along[:, :-1]) & np.isfinite(along[:, 1:]) & (np.sign(along[:, :-1]) != np.sign(along[:, 1:]))
    found = change.any(axis=1)
    first = np.argmax(change, axis=1)  # the first sign change, as in tip_slope_closure

    def along_at(theta, f):
        return _tip_slope_states(L_in, L_out, f, theta, side, L_d)[2]

    theta = np.full(forces.shape, np.nan)
    with np.errstate(invalid="ignore"):
        root = find_root(along_at, (grid[first[found]], grid[first[found] + 1]), args=(forces[found],),
                         tolerances={"xatol": 1e-14})  # brentq's xtol in tip_slope_closure
    theta[found] = np.where(root.success, root.x, np.nan)
    found = np.isfinite(theta)
    lam1, lam2, _, gap = _tip_slope_states(L_in, L_out, forces, theta, side, L_d)
    k1, k2 = end_curvature.unchecked(forces, lam1, theta, 1), end_curvature.unchecked(forces, lam2, theta, 2)
    moment = moment_balance(k1, k2, forces, L_d, theta)
    return np.where(found, gap, np.nan), np.where(found, moment * L_d, np.nan)


def printed_multistart(L_a, L_b, *, L_d, rng, n_starts=10):
    """Eq 4 as printed (variant "printed") from seeded random starts around the constant-curvature guess.

    Each start scales the force by exp(U(-1, 1)) and both end slopes by U(0.3, 1.5).

    Parameters
    ----------
    L_a, L_b, L_d : float
        Lengths (mm).
    rng : numpy.random.Generator
        The only source of randomness.
    n_starts : int

    Returns
    -------
    pandas.DataFrame
        One row per start: ``start``, ``success``, where SLSQP stopped (``x_M``, ``z_M``,
        ``beta_deg`` from the end points, also when it failed), ``theta_1_deg``,
        ``theta_2_deg``, ``F_Ld2_per_EI``, ``constraints_mm`` (largest equality
        violation) and ``solved`` (the verdict). The problem has a family of solutions
        (:func:`flexpanel.paper_fk.printed.eq4_family`), so where each start stops, and how
        many meet the printed objective, depend on the machine's last bits: report what is
        robust about them (:func:`spread_on_constraints`).
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator (numpy.random.default_rng(seed)); got {rng!r}")
    count("n_starts", n_starts, 1)
    base = sqp_start(L_a, L_b, L_d=L_d)
    runs = []
    for k in range(n_starts):
        start = base.copy()
        start[0] *= np.exp(rng.uniform(-1, 1))  # F L_d^2/EI
        start[1:3] *= rng.uniform(0.3, 1.5, 2)  # both end slopes
        r = paper_forward_kinematics(L_a, L_b, L_d=L_d, variant="printed", x0=start)
        x_M, z_M, beta = platform_pose(r.A, r.B)  # where SLSQP stopped, also when it failed
        runs.append({"start": k, "success": r.success, "x_M": float(x_M), "z_M": float(z_M),
                     "beta_deg": float(np.degrees(beta)), "theta_1_deg": np.degrees(r.theta_1),
                     "theta_2_deg": np.degrees(r.theta_2), "F_Ld2_per_EI": r.f * L_d**2,
                     "constraints_mm": r.constraint_residual, "solved": r.message})
    return pd.DataFrame(runs)


def spread_on_constraints(runs, tolerance=_SOLVED):
    """How far apart the starts of :func:`printed_multistart` that end on Eq 4's constraints stop: the span of x_M (mm).

    Where each start stops depends on the machine's last bits, but that they stop far apart
    (tens of millimetres at Table 1's inputs) does not: compare the span with a stated
    distance, far from it, to say so.

    >>> import pandas as pd
    >>> spread_on_constraints(pd.DataFrame({"x_M": [200.0, 240.0, 260.0], "constraints_mm": [0.0, 0.0, 5.0]}))
    40.0
    """
    feasible = runs[runs["constraints_mm"] < tolerance]
    return float(feasible["x_M"].max() - feasible["x_M"].min()) if len(feasible) else 0.0


def paper_model_table(poses, *, L_d):
    """The completed Eq 4 for each commanded pair of lengths of ``poses`` (Table 1's inputs).

    Returns
    -------
    (table, runs) : (pandas.DataFrame, list of PaperModelResult)
        ``L_a``, ``L_b``, ``success``, ``x_M``, ``z_M``, ``beta_deg``, ``theta_L_deg``,
        ``perp_defect_deg`` (|beta| - end slope: the angle between the platform and the
        panel ends' normal that this completion gives up), ``F_Ld2_per_EI``,
        ``lambda_1``, ``lambda_2``, all NaN where no start solves Eq 4 (where SLSQP stopped
        there depends on the machine's last bits); and the results themselves.
    """
    runs = [paper_forward_kinematics(a, b, L_d=L_d) for a, b in zip(poses["L_a"], poses["L_b"])]

    def solved(values):
        return [value if r.success else np.nan for value, r in zip(values, runs)]

    table = pd.DataFrame({
        "L_a": poses["L_a"].to_numpy(), "L_b": poses["L_b"].to_numpy(),
        "success": [r.success for r in runs],
        "x_M": [r.x_M for r in runs], "z_M": [r.z_M for r in runs],
        "beta_deg": [np.degrees(r.beta) for r in runs],
        "theta_L_deg": solved(np.degrees(r.theta_1) for r in runs),
        "perp_defect_deg": solved(np.degrees(r.perpendicularity) for r in runs),
        "F_Ld2_per_EI": solved(r.f * L_d**2 for r in runs),
        "lambda_1": solved(r.lambda_1 for r in runs), "lambda_2": solved(r.lambda_2 for r in runs),
    })
    return table, runs
