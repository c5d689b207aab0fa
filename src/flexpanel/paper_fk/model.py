"""The paper's own forward formulation (Section 2.2, Eqs 1–10), in a self-consistent reading.

Wang et al. (2023) restrict the load between the panels and the platform to an axial
force F_x along X (Eq 1): one panel is pushed, the other pulled, with no transverse
force. Each panel is then an elastica under a pure axial end force, whose first integral
gives its length and end point in incomplete elliptic integrals (Eqs 2, 3, 5–8), and the
pose follows from a constrained minimisation (Eq 4) solved with SQP (:mod:`.eq4`, which uses
:func:`eq4_state` of this module).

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

import numpy as np
from scipy.optimize.elementwise import find_root
from scipy.special import ellipeinc, ellipkinc

from .._checks import nan_outside_domain, positive_scalar, real_array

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
    "eq4_state",
    "tip_slope_closure",
    "moment_balance",
    "tip_slope_sweep",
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


def eq4_state(f, theta_1, theta_2, lambda_1, lambda_2, L_d, side):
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
