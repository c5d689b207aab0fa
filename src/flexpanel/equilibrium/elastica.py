"""A single elastica: the collocation equations of one panel, and exact solutions to test them.

Each panel of the robot is an inextensible Euler–Bernoulli beam (the paper's Eq 1). With
no distributed load the internal force n is constant along the beam, and the balance
of moments m' + t x n = 0 with m = EI phi' and the tangent t = (cos phi, sin phi) gives,
per unit bending stiffness EI,

    phi''(s) = p_x sin(phi) - p_z cos(phi),

where p = (p_x, p_z) is the force applied on the beam's tip (1/mm^2 per unit EI) and
phi the tangent angle from +X, counter-clockwise. The paper's Eq 1 is the special case
p = (-F_x, 0) (force along the X_1 axis). :func:`elastica_rows` holds the collocation form
of this equation for the single cantilever here; the two-panel mechanism writes the same rows
for both panels and both load components at once (:mod:`flexpanel.equilibrium.solver`, compared
with the equations written out plainly in tests/equilibrium/test_solver.py).

Exact solutions used as tests of the collocation:

- :func:`cantilever_tip_load_exact`: a cantilever under a tip load perpendicular to its
  undeformed axis (Bisshopp & Drucker 1945, elliptic integrals);
- :func:`end_moment_arc`: a pure end moment bends the beam into a circular arc.

References
----------
K. E. Bisshopp and D. C. Drucker, "Large deflection of cantilever beams", Quarterly of
Applied Mathematics 3 (1945) 272–275.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

from .._checks import count, positive_scalar, real_scalar
from .collocation import chebyshev_grid

__all__ = [
    "elastica_rows",
    "solve_cantilever",
    "CantileverResult",
    "cantilever_tip_load_exact",
    "end_moment_arc",
]


def elastica_rows(second_derivative, load_x, load_z, sin, cos):
    """Collocation residual of Eq 1, phi'' = p_x sin(phi) - p_z cos(phi), at the interior nodes.

    The beam is parametrised by sigma = s / L in [0, 1], so that the equation reads
    phi_sigma_sigma = L^2 (p_x sin(phi) - p_z cos(phi)); the loads passed here are
    already multiplied by L^2 (dimensionless).

    Parameters
    ----------
    second_derivative : ndarray, shape (..., n_nodes - 2)
        phi_sigma_sigma at the interior nodes, ``phi @ grid.D2[1:-1].T``.
    load_x, load_z : ndarray, shape (...) or broadcasting with it
        L^2 p_x and L^2 p_z.
    sin, cos : ndarray, shape (..., n_nodes - 2)
        sin(phi) and cos(phi) at the interior nodes.

    Returns
    -------
    residual : ndarray, shape (..., n_nodes - 2)
        The equation at the interior nodes 1 .. n_nodes - 2.
    d_phi : ndarray, shape (..., n_nodes - 2)
        Derivative of each row with respect to phi at its own node, beyond the D2 part
        (the Jacobian is ``grid.D2[1:-1] + diag(d_phi)`` on the interior columns); the
        rows' derivatives with respect to ``load_x`` and ``load_z`` are -sin and cos.

    Examples
    --------
    A circular arc, phi = -c sigma, satisfies the unloaded equation (to round-off):

    >>> grid = chebyshev_grid(9)
    >>> phi = -0.7 * grid.nodes
    >>> residual, _ = elastica_rows(phi @ grid.D2[1:-1].T, 0.0, 0.0, np.sin(phi[1:-1]), np.cos(phi[1:-1]))
    >>> bool(np.abs(residual).max() < 1e-12)
    True
    """
    residual = second_derivative - (load_x * sin - load_z * cos)
    d_phi = -(load_x * cos + load_z * sin)
    return residual, d_phi


@dataclass(frozen=True)
class CantileverResult:
    """A clamped–free beam solved by collocation (see :func:`solve_cantilever`).

    Attributes
    ----------
    s, phi : ndarray
        Arc length (mm) and tangent angle (rad) at the collocation nodes.
    x_tip, z_tip : float
        Tip position (mm); the clamp is at the origin, the beam along +X.
    tip_angle : float
        phi at the tip, radians.
    success : bool
    nit : int
        Newton iterations.
    """

    s: np.ndarray
    phi: np.ndarray
    x_tip: float
    z_tip: float
    tip_angle: float
    success: bool
    nit: int


def solve_cantilever(length, *, force=(0.0, 0.0), moment=0.0, n_nodes=33, tol=1e-12, max_iter=50):
    """A cantilever clamped at s = 0 and loaded at its free tip, by Chebyshev collocation.

    Solves phi'' = p_x sin(phi) - p_z cos(phi) with phi(0) = 0 and phi'(L) = m (the
    paper's Eq 1 with a general tip force), by Newton's method on the same collocation
    equations as the two-panel mechanism. The force keeps its direction (a dead load).
    The load is applied in steps when Newton's method does not converge from the
    straight beam in one go.

    Parameters
    ----------
    length : float
        L, mm.
    force : (float, float)
        Tip force per unit EI, (p_x, p_z), 1/mm^2.
    moment : float
        Tip moment per unit EI (counter-clockwise positive), 1/mm.
    n_nodes : int
        Collocation nodes.
    tol : float
        Newton stops when the largest change of phi is below ``tol`` (rad).
    max_iter : int
        Newton iterations per load step.

    Returns
    -------
    CantileverResult

    Examples
    --------
    A pure end moment bends the beam into a quarter circle when m L = pi / 2:

    >>> r = solve_cantilever(100.0, moment=np.pi / 200)
    >>> print(f"{r.x_tip:.6f} {r.z_tip:.6f} {np.degrees(r.tip_angle):.6f}")
    63.661977 63.661977 90.000000
    """
    grid = chebyshev_grid(n_nodes)
    length = positive_scalar("length", length, "mm")
    moment = real_scalar("moment", moment)
    count("n_nodes", n_nodes, 3)
    positive_scalar("tol", tol)
    count("max_iter", max_iter, 1)
    p_x, p_z = (real_scalar(name, f) for name, f in zip(("force[0]", "force[1]"), force))
    nit, ok = 0, False
    for n_steps in (1, 2, 4, 8, 16):
        phi = np.zeros(n_nodes)
        for level in np.arange(1, n_steps + 1) / n_steps:
            converged, phi, used = _newton_cantilever(
                phi, level * length**2 * p_x, level * length**2 * p_z, level * length * moment,
                grid, tol, max_iter,
            )
            nit += used
            if not converged:
                break
        else:
            ok = True
            break
    s = length * grid.nodes
    return CantileverResult(
        s=s,
        phi=phi,
        x_tip=float(length * grid.weights @ np.cos(phi)),
        z_tip=float(length * grid.weights @ np.sin(phi)),
        tip_angle=float(phi[-1]),
        success=bool(ok),
        nit=nit,
    )


def _newton_cantilever(phi, load_x, load_z, end_slope, grid, tol, max_iter):
    """Newton's method for one load level; returns (converged, phi, iterations)."""
    n = grid.n_nodes
    jacobian = np.zeros((n, n))
    jacobian[0, 0] = 1.0                      # phi(0) = 0: clamped at the rollers
    jacobian[-1] = grid.D[-1]                 # phi_sigma(1) = L m: the tip moment
    for iteration in range(1, max_iter + 1):
        interior = phi[1:-1]
        residual_int, d_phi = elastica_rows(phi @ grid.D2[1:-1].T, load_x, load_z, np.sin(interior),
                                            np.cos(interior))
        residual = np.concatenate(([phi[0]], residual_int, [grid.D[-1] @ phi - end_slope]))
        jacobian[1:-1] = grid.D2[1:-1]
        jacobian[np.arange(1, n - 1), np.arange(1, n - 1)] += d_phi
        step = np.linalg.solve(jacobian, -residual)
        if not np.all(np.isfinite(step)):
            return False, phi, iteration
        phi = phi + step
        if np.max(np.abs(step)) < tol:
            return True, phi, iteration
    return False, phi, max_iter


def cantilever_tip_load_exact(alpha):
    """Bisshopp & Drucker (1945): a cantilever under a tip load perpendicular to its axis.

    A beam of length L clamped horizontally carries a vertical dead load P at its
    tip; alpha = P L^2 / EI. With the tip slope phi0 (magnitude, radians), the
    modulus k^2 = (1 + sin phi0) / 2 and sin(psi) = 1 / (k sqrt 2),

        alpha       = [K(k) - F(psi, k)]^2,
        x_tip / L   = sqrt(2 sin(phi0) / alpha),
        delta / L   = 1 - (2 / sqrt(alpha)) [E(k) - E(psi, k)],

    with F, E the incomplete and K, E the complete elliptic integrals of the first and
    second kind (scipy's parameter m = k^2). The first relation is solved for phi0.

    Parameters
    ----------
    alpha : float
        Dimensionless load P L^2 / EI, positive.

    Returns
    -------
    tip_slope : float
        phi0, radians (the tip points downward by this angle).
    x_tip_ratio : float
        Horizontal tip position over L.
    deflection_ratio : float
        Downward tip deflection over L.

    Examples
    --------
    The classical values for alpha = 1: tip slope 26.4 deg, x_tip = 0.9436 L, deflection 0.3017 L.

    >>> phi0, x_ratio, delta_ratio = cantilever_tip_load_exact(1.0)
    >>> print(f"{np.degrees(phi0):.3f} {x_ratio:.5f} {delta_ratio:.5f}")
    26.434 0.94357 0.30172
    """
    alpha = positive_scalar("alpha", alpha)

    def parts(phi0):
        m = (1 + np.sin(phi0)) / 2                       # k^2
        psi = np.arcsin(1 / np.sqrt(2 * m))
        return m, psi

    def load_of(phi0):
        m, psi = parts(phi0)
        return (ellipk(m) - ellipkinc(psi, m)) ** 2

    # alpha grows monotonically from 0 (phi0 = 0) to infinity (phi0 -> pi/2).
    phi0 = brentq(lambda a: load_of(a) - alpha, 1e-14, np.pi / 2 - 1e-14, xtol=1e-15, rtol=1e-15)
    m, psi = parts(phi0)
    x_ratio = np.sqrt(2 * np.sin(phi0) / alpha)
    deflection = 1 - (2 / np.sqrt(alpha)) * (ellipe(m) - ellipeinc(psi, m))
    return float(phi0), float(x_ratio), float(deflection)


def end_moment_arc(length, moment):
    """Exact tip of a cantilever under a pure end moment: a circular arc of curvature m.

    Parameters
    ----------
    length : float
        L, mm.
    moment : float
        Tip moment per unit EI, 1/mm (the curvature of the arc); nonzero.

    Returns
    -------
    x_tip, z_tip, tip_angle : float
        sin(m L) / m, (1 - cos(m L)) / m and m L.

    Examples
    --------
    >>> x, z, angle = end_moment_arc(100.0, np.pi / 200)
    >>> print(f"{x:.6f} {z:.6f} {np.degrees(angle):.1f}")
    63.661977 63.661977 90.0
    """
    angle = moment * length
    return float(np.sin(angle) / moment), float((1 - np.cos(angle)) / moment), float(angle)
