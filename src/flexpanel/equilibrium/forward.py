"""Forward kinematics: the static equilibrium of the two panels and the platform (Section 2).

The model of the paper's Section 2 (Eqs 1–10), solved as one boundary-value problem
rather than through the paper's elliptic-integral optimisation:

- Frame of Figure 2 and Table 1: X along the undeformed panels, Z up. Panel A (length
  L_a) leaves its rollers at C = (0, 0), panel B (length L_b) at D = (0, -L_d), both
  horizontally: the tangent angle phi(s), measured from +X counter-clockwise, is 0 at
  s = 0 (the rollers clamp the panels).
- Each panel is an elastica (Eq 1, here with a general end force, not only along X_1):
  phi'' = p_x sin(phi) - p_z cos(phi) for panel A, where p is the force the platform
  applies on A's tip per unit EI, and the same with -p for panel B (see
  :mod:`flexpanel.elastica`). Both panels have the same EI, which cancels.
- The platform AB is rigid, |AB| = L_d, and both panel ends are clamped perpendicular
  to it: phi_A(L_a) = phi_B(L_b) = -beta and A - B = L_d (sin beta, cos beta) (Eq 10).
- The platform carries no load: the forces balance by construction (+p and -p), and
  the moments give phi_A'(L_a) + phi_B'(L_b) + (A - B) x p = 0.

With L_a > L_b the robot bends toward -Z with beta > 0, as in Table 1.

Geometry beyond the paper: ``geometry``, a :class:`flexpanel.Geometry` (platform width w,
clamps c_0 and c_1 at the rollers and at the platform, stiffness ratio kappa = EI_B / EI_A;
its docstring says what each means). The default is the model above. Internally each
panel's elastic part l = L - c_0 - c_1 is solved for, with A - B = w (sin beta, cos beta),
panel B's load divided by kappa and the moment balance
phi_A'(l_a) + kappa phi_B'(l_b) + (A - B) x p = 0; the clamps cancel in A - B and shift the
pose by (c_0 + c_1 cos beta, -c_1 sin beta).

Sensitivities: ``forward_kinematics(..., jacobian=True)`` also returns
d(x_M, z_M, beta)/d(L_a, L_b) and d(x_M, z_M, beta)/d(w, c_0, c_1, kappa), exactly
(to the discretisation), by the implicit-function theorem on the converged collocation
equations R(u, theta) = 0 (u the nodal angles, beta and p; theta the elastic lengths,
w / L_d and kappa): du/dtheta = -(dR/du)^-1 dR/dtheta, with the same block elimination as
Newton's method, and the pose's derivatives by the chain rule (see :func:`_pose_sensitivity`).

Which equilibrium (``branch``, ``check``; :mod:`flexpanel.equilibrium.reliability`): the
equations have more than one solution once the panels differ much in length, and Newton's
method from the constant-curvature start converges to whichever attracts it. ``success``
means the physical pose:

- the **primary branch**, the equilibrium connected to the pose of equal (elastic)
  lengths by continuous changes of the lengths (for a platform width w != L_d: to the
  straight pose through the width at equal lengths first). A cold solve lands on it
  inside the verified region |theta| <= theta_v(lambda_s) (the docstring of
  :func:`forward_kinematics`); beyond it the primary branch is reached by continuation
  from the region's boundary, all poses of a batch together;
- **contact-free**: no panel crosses itself, the other panel or the platform AB other
  than at its own end (the model has no contact: such a pose is kept, flagged, and not a
  success);
- **stable**: the second variation of the bending energy under the closure is positive
  definite (the index from the KKT matrix's inertia; ``stability_index``).

Inside the verified region the primary branch was found contact-free and stable at every
verification point, so cold solves there (the paper's range) are not checked again; every
other pose is (warm starts, continued poses, ``branch="nearest"`` beyond the region, node
counts outside those verified, or ``check="always"``).

Discretisation: Chebyshev–Lobatto collocation of each panel (:mod:`flexpanel.collocation`),
tip positions by Clenshaw–Curtis quadrature; Newton's method with the analytic
Jacobian, each panel's block eliminated so that only a 3 x 3 system in (beta, p_x, p_z)
remains; a batch of poses is solved at once with stacked linear algebra. Internally
lengths are in units of L_d (forces in units of EI / L_d^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import chebyshev
from scipy.linalg.lapack import dgesv as _dgesv

from .._checks import (SCALE_RANGE, broadcast_shape, choice, count, flag, nonnegative_array, positive_array,
                       positive_scalar, within_scale)
from .collocation import chebyshev_grid
from .elastica import elastica_rows
from .geometry import GEOMETRY_PARAMETERS, as_geometry, check_scale
from .reliability import (CONTINUATION_STEP, MAX_HALVINGS, VERIFIED_STIFFNESS, VERIFIED_THETA, VERIFIED_THETA_STIFFNESS,
                          VERIFIED_WIDTH, contact_flags, stability_index, verified_theta)

__all__ = [
    "forward_kinematics", "ForwardResult", "PanelShape", "DEFAULT_NODES", "STATUS_MESSAGES", "CONVERGED_STATUS",
]

#: Collocation nodes per panel. The convergence study (tests/test_forward.py and
#: notebook 05) shows the pose converged to about 2e-11 mm over Table 1's inputs with
#: this many nodes (19 nodes: 2e-10 mm; 17: 3e-9 mm).
DEFAULT_NODES = 21

#: Meaning of ``ForwardResult.status``.
STATUS_MESSAGES = {
    0: "converged",
    1: "not converged: maximum number of Newton iterations reached",
    2: "diverged: the Newton iteration produced a non-finite or runaway state",
    3: "not converged: the Newton step vanished but the equations are not satisfied",
    4: "continuation failed: a step from the verified region did not converge after halving it 3 times",
    5: "self-contact: a panel crosses itself (the model has no contact; the solution is kept)",
    6: "panel contact: the panels cross each other (the model has no contact; the solution is kept)",
    7: "platform contact: a panel crosses the platform AB (the model has no contact; the solution is kept)",
    8: "unstable: the second variation of the energy is not positive definite (see stability_index)",
    9: "unverified branch: a cold solve outside the verified region may be another equilibrium (branch='nearest')",
}
#: Status codes of poses whose Newton iteration converged (the solution is returned, not nan).
CONVERGED_STATUS = (0, 5, 6, 7, 8, 9)
#: Node counts at which the region of cold solves was verified (outside them every pose is checked).
VERIFIED_NODES = (15, 31)
#: With a platform width w != L_d, cold solves are verified only for panels long enough to bridge
#: the difference: lambda_s >= max(a |w / L_d - 1|^(1/2), b |w / L_d - 1|^(1/3)) with (a, b) = MIN_BRIDGE
#: (below, the pose of equal lengths folds in the width, at |w / L_d - 1| = 0.0085, 0.065, 0.2, 0.61
#: for lambda_s = 0.1, 0.2, 0.3, 0.5).
MIN_BRIDGE = (0.8, 0.6)

# The force on panel B is minus the force on A; the closure A - B enters with the same signs.
_PANEL_SIGN = np.array([1.0, -1.0])
# Base points in units of L_d: C = (0, 0), D = (0, -1).
_BASE_Z = np.array([0.0, -1.0])
# A state beyond this (radians, or units of L_d) is a runaway Newton iteration.
RUNAWAY = 50.0
# The equations hold to round-off at a solution; more than this after the step has
# vanished means Newton stalled away from one. The round-off of the collocated second
# derivative grows with the largest entry of D2 (~ n^4), hence the second term.
RESIDUAL_LIMIT = 1e-8
ROUNDOFF_FACTOR = 100 * np.finfo(float).eps
_SHAPE_POINTS = 101
_CHUNK = 1024


@dataclass(frozen=True)
class PanelShape:
    """One panel's deformed curve, sampled uniformly in arc length.

    Attributes
    ----------
    s, x, z : ndarray, shape (..., n_points)
        Arc length from the rollers and position, mm.
    phi : ndarray, shape (..., n_points)
        Tangent angle, radians.
    """

    s: np.ndarray
    x: np.ndarray
    z: np.ndarray
    phi: np.ndarray


@dataclass(frozen=True)
class ForwardResult:
    """The equilibrium pose for each pair of panel lengths (see :func:`forward_kinematics`).

    ``success`` is True only for the physical pose: converged, on the primary branch,
    contact-free and stable. Pose quantities are nan where the iteration did not converge
    (status 1-4); a converged pose that fails a check (status 5-9) keeps its values, so
    that it can be inspected. Arrays have the broadcast shape of the inputs (numpy
    scalars for scalar inputs), with trailing axes where noted.

    Attributes
    ----------
    x_M, z_M : ndarray
        Platform midpoint, mm (Eq 9).
    beta : ndarray
        Tip angle, radians (Eq 10), beta = arctan((x_1 - x_2) / (z_1 - z_2)).
    success : ndarray of bool
    status : ndarray of int
        Key of :data:`STATUS_MESSAGES`.
    message : str
        Summary over the batch.
    residual : ndarray
        Largest absolute equation residual at the returned state (dimensionless:
        angles in radians, lengths in units of L_d).
    nit : ndarray of int
        Newton iterations.
    force : ndarray, shape (..., 2)
        (p_x, p_z): force of the platform on panel A's tip per unit EI, 1/mm^2 (on
        panel B it is the opposite).
    moment_A, moment_B : ndarray
        Moments of the platform on each panel's tip per unit EI, phi'(L), 1/mm.
    A, B : ndarray, shape (..., 2)
        Tip points (x, z) of panels A and B, mm: (x_1, z_1) and (x_2, z_2) of Eqs 9–10.
    shape_A, shape_B : PanelShape or None
        The panel curves, when requested.
    phi_nodes : ndarray, shape (..., 2, n_nodes)
        Tangent angles of panels A and B at the collocation nodes (for warm starts).
    continuation : tuple or None
        L_d, the elastic lengths solved for and, for a warm-started solve (or one with
        ``jacobian=True``), the derivatives of the solution with respect to them
        (dimensionless, internal; nan for a cold solve), and the geometry
        (platform_width, base_clamp, platform_clamp, stiffness_ratio), with which the next
        warm start predicts its starting state to first order.
    jacobian : ndarray, shape (..., 3, 2), or None
        With ``jacobian=True``: d(x_M, z_M, beta)/d(L_a, L_b), mm/mm and rad/mm, exact
        (implicit-function theorem on the converged equations); nan where ``success``
        is False.
    geometry_jacobian : ndarray, shape (..., 3, 4), or None
        With ``jacobian=True``: d(x_M, z_M, beta)/d(geometry parameters), in the order of
        ``geometry_parameters`` (mm/mm or rad/mm for the three lengths; mm and rad per
        unit of stiffness_ratio).
    geometry_parameters : tuple of str
        :data:`GEOMETRY_PARAMETERS`: ("platform_width", "base_clamp", "platform_clamp",
        "stiffness_ratio").
    converged : ndarray of bool
        Newton's method converged to a solution of the equations (status 0 or 5-9).
    self_contact, panel_contact, platform_contact : ndarray of bool
        A panel crosses itself; the panels cross each other; a panel crosses the
        platform segment AB other than at its own end
        (:func:`flexpanel.equilibrium.reliability.contact`).
    stable : ndarray of bool
        The second variation of the energy is positive definite on the constraints
        (:func:`flexpanel.equilibrium.reliability.stability`).
    stability_index : ndarray of int
        Its number of unstable directions (0 stable; -1 where not converged).
    checked : ndarray of bool
        Whether contact and stability were computed for the pose; where False (cold
        solves inside the verified region) they are the verification's result: no
        contact, stable.
    continuation_steps : ndarray of int
        Warm-started solves spent beyond the cold one (0 inside the verified region).
    primary : ndarray of bool
        The pose is known to be on the primary branch: a cold solve inside the verified
        region or continued from it, or a warm start that follows such a pose (lengths
        within L_d / 4 of it, the same L_d and geometry). A warm start from anything else
        may be on another branch (its checks still run); ``branch="nearest"`` beyond the
        region is not.

    For results made by :func:`flexpanel.inverse_kinematics_numerical` (its ``forward``)
    the check fields are filled in the same way (computed beyond the verified region).

    With the clamps of :func:`forward_kinematics`, ``A`` and ``B`` are the panels' ends on
    the platform (the ends of the platform clamps), ``phi_nodes`` the angles on the
    elastic parts, ``moment_A`` and ``moment_B`` phi'(l) at the ends of the elastic parts
    (each per unit of its own panel's EI) and ``force`` is per unit EI_A.
    """

    x_M: np.ndarray
    z_M: np.ndarray
    beta: np.ndarray
    success: np.ndarray
    status: np.ndarray
    message: str
    residual: np.ndarray
    nit: np.ndarray
    force: np.ndarray
    moment_A: np.ndarray
    moment_B: np.ndarray
    A: np.ndarray
    B: np.ndarray
    shape_A: PanelShape | None
    shape_B: PanelShape | None
    phi_nodes: np.ndarray
    continuation: tuple | None = field(default=None, repr=False)
    jacobian: np.ndarray | None = field(default=None, repr=False)
    geometry_jacobian: np.ndarray | None = field(default=None, repr=False)
    geometry_parameters: tuple = GEOMETRY_PARAMETERS
    converged: np.ndarray | None = field(default=None, repr=False)
    self_contact: np.ndarray | None = field(default=None, repr=False)
    panel_contact: np.ndarray | None = field(default=None, repr=False)
    platform_contact: np.ndarray | None = field(default=None, repr=False)
    stable: np.ndarray | None = field(default=None, repr=False)
    stability_index: np.ndarray | None = field(default=None, repr=False)
    checked: np.ndarray | None = field(default=None, repr=False)
    continuation_steps: np.ndarray | None = field(default=None, repr=False)
    primary: np.ndarray | None = field(default=None, repr=False)


def _positive_lengths(name, value):
    """``value`` as a float array, refusing non-real, non-finite or non-positive entries by name."""
    return _checked(name, value)


def _checked(name, value, *, allow_zero=False, unit="mm"):
    """``value`` as a float array, refusing non-real, non-finite, negative (and, unless ``allow_zero``, zero) entries."""
    if type(value) is float and (0.0 <= value if allow_zero else 0.0 < value) and value < math.inf:
        return np.asarray(value)                               # the common case, without array checks
    return nonnegative_array(name, value, unit) if allow_zero else positive_array(name, value, unit)


def _check_elastic_parts(lengths, clamps):
    """Refuse panel lengths that leave no elastic part: L - base_clamp - platform_clamp must be > 0."""
    for name, length in lengths.items():
        gap = length - clamps
        bad = ~(gap > 0)
        if bad.any():
            first = tuple(np.argwhere(bad)[0]) if bad.ndim else ()
            L = np.broadcast_to(length, bad.shape)[first]
            c = np.broadcast_to(clamps, bad.shape)[first]
            raise ValueError(
                f"{name} must be longer than base_clamp + platform_clamp (the elastic part, {name} - base_clamp - "
                f"platform_clamp, must have a positive length), got {name} = {float(L)!r} with "
                f"base_clamp + platform_clamp = {float(c)!r}"
            )


def collocation_equations(phi, globals_, lam, geo, grid, with_jacobian, n_params=0):
    """Residuals (and, if asked, the Jacobian blocks) of the collocation equations.

    The boundary conditions are imposed exactly: phi[..., 0] = 0 at the rollers and
    phi[..., -1] = -beta (ends perpendicular to AB), so the unknowns are the interior
    nodal angles of both panels' elastic parts and (beta, p_x, p_z).

    Shapes: phi (M, 2, n), globals_ (M, 3) = (beta, p_x, p_z) in units of L_d,
    lam (M, 2) = (l_a, l_b) / L_d, the elastic lengths, geo (M, 3) = (w / L_d, 1, kappa):
    the platform width and the panels' stiffnesses relative to EI_A. Returns F
    (M, 2, n - 2), the elastica at the interior nodes,

        F_p = D2 phi_p - lam_p^2 s_p (p_x sin(phi_p) - p_z cos(phi_p)),  s = (1, -1 / kappa),

    and G (M, 3), closure and moment balance,

        G_0 = lam_a W.cos(phi_a) - lam_b W.cos(phi_b) - omega sin(beta),
        G_1 = lam_a W.sin(phi_a) - lam_b W.sin(phi_b) + 1 - omega cos(beta),
        G_2 = phi_a'(1) / lam_a + kappa phi_b'(1) / lam_b + omega (sin(beta) p_z - cos(beta) p_x)

    (W the quadrature weights, ' the derivative in sigma, omega = w / L_d). With the
    Jacobian also the stacked right-hand sides [F, dF/dglobals] (M, 2, n - 2, 4),
    dF/dphi (M, 2, n - 2, n - 2), dG/dphi (M, 2, 3, n - 2) and dG/dglobals (M, 3, 3).
    With ``n_params`` = 2 or 4, the right-hand sides have a fifth column, each panel's
    dF/d(its own lam) (dF_b/dkappa is -lam_b / (2 kappa) times panel b's column), and
    dG/dtheta (M, 3, n_params) is returned last, theta = (lam_a, lam_b, omega, kappa)[:n_params].
    """
    beta, force_x, force_z = globals_[:, 0], globals_[:, 1:2], globals_[:, 2:3]
    omega, stiff = geo[:, 0], geo[:, 1:]
    signed = _PANEL_SIGN / stiff                               # s_p: the load on each panel per its own EI
    scale = lam * lam * signed                                 # L^2 s_p
    sin, cos = np.sin(phi), np.cos(phi)
    sin_i, cos_i = sin[..., 1:-1], cos[..., 1:-1]
    F, d_phi, _, _ = elastica_rows(phi, scale * force_x, scale * force_z, grid, sin_i, cos_i)

    weighted = (lam * _PANEL_SIGN)[..., None] * grid.weights   # closure: + for A, - for B
    slope = phi @ grid.D[-1]                                   # phi_sigma(1) = L phi'(L)
    stiff_lam = stiff / lam
    sin_b, cos_b = omega * np.sin(beta), omega * np.cos(beta)   # omega sin(beta), omega cos(beta)
    fx, fz = force_x[:, 0], force_z[:, 0]
    G = np.empty((phi.shape[0], 3))
    # A' - B' = w (sin beta, cos beta), with x = int cos(phi) ds, z = z_base + int sin(phi) ds
    # (elastic parts from (c_0, 0) and (c_0, -L_d); the clamps cancel in the difference).
    G[:, 0] = np.einsum("mpn,mpn->m", weighted, cos) - sin_b
    G[:, 1] = np.einsum("mpn,mpn->m", weighted, sin) + 1.0 - cos_b
    # Platform moments per unit EI_A: phi_A'(l_a) + kappa phi_B'(l_b) + (A - B) x p = 0.
    # (The operations in the order of the model without stiffness ratio, so that the
    # default geometry reproduces it to the last bit: x / lam * 1 == x / lam.)
    G[:, 2] = (slope / lam * stiff).sum(axis=1) + sin_b * fz - cos_b * fx
    if not with_jacobian:
        return F, G

    n = grid.n_nodes
    rhs = np.empty(F.shape + ((5,) if n_params else (4,)))
    rhs[..., 0] = F
    rhs[..., 1] = _tip_column(grid)                             # through phi(L) = -beta
    rhs[..., 2] = -scale[..., None] * sin_i
    rhs[..., 3] = scale[..., None] * cos_i
    dF = np.empty(F.shape + (n - 2,))
    dF[...] = grid.D2[1:-1, 1:-1]
    dF.reshape(F.shape[:2] + (-1,))[..., :: n - 1] += d_phi    # the diagonal

    weighted_i = weighted[..., 1:-1]
    dG = np.empty(phi.shape[:2] + (3, n - 2))
    dG[:, :, 0] = -weighted_i * sin_i
    dG[:, :, 1] = weighted_i * cos_i
    dG[:, :, 2] = grid.D[-1, 1:-1] / lam[..., None] * stiff[..., None]
    # d/d beta includes the tip node phi(L) = -beta of both panels.
    tip_w = weighted[..., -1]
    dG_globals = np.zeros((phi.shape[0], 3, 3))
    dG_globals[:, 0, 0] = (tip_w * sin[..., -1]).sum(axis=1) - cos_b
    dG_globals[:, 1, 0] = sin_b - (tip_w * cos[..., -1]).sum(axis=1)
    dG_globals[:, 2, 0] = (cos_b * fz + sin_b * fx) - grid.D[-1, -1] * stiff_lam.sum(axis=1)
    dG_globals[:, 2, 1] = -cos_b
    dG_globals[:, 2, 2] = sin_b
    if not n_params:
        return F, G, rhs, dF, dG, dG_globals
    # Sensitivity to the parameters (the lengths: for the predictor of warm starts along a
    # path and the pose Jacobian; omega and kappa: for the geometry Jacobian).
    rhs[..., 4] = -2 * (lam * signed)[..., None] * (force_x[:, :, None] * sin_i - force_z[:, :, None] * cos_i)
    dG_params = np.zeros((phi.shape[0], 3, n_params))
    dG_params[:, 0, :2] = _PANEL_SIGN * (cos @ grid.weights)
    dG_params[:, 1, :2] = _PANEL_SIGN * (sin @ grid.weights)
    dG_params[:, 2, :2] = -stiff_lam * slope / lam
    if n_params == 4:
        dG_params[:, 0, 2] = -sin_b / omega
        dG_params[:, 1, 2] = -cos_b / omega
        dG_params[:, 2, 2] = (sin_b * fz - cos_b * fx) / omega
        dG_params[:, 2, 3] = slope[:, 1] / lam[:, 1]
    return F, G, rhs, dF, dG, dG_globals, dG_params


def _tip_column(grid):
    """d(Eq 1 rows)/d beta through phi(L) = -beta: minus the last column of D2 (cached)."""
    column = getattr(grid, "_tip_column", None)
    if column is None:
        column = -np.array(grid.D2[1:-1, -1])
        object.__setattr__(grid, "_tip_column", column)
    return column


def linear_solve(equations, lam, geo, n_params=0):
    """The Newton step of the collocation equations, and the solution's derivatives with respect to theta.

    ``equations`` is the output of :func:`collocation_equations` with the Jacobian. Each panel's
    block is eliminated (dF is solved for [F, dF/dglobals, dF/dlam]), leaving the 3 x 3
    Schur complement S = dG/dglobals - dG dF^-1 dF/dglobals in (beta, p_x, p_z).
    The Newton step is d globals = S^-1 (dG dF^-1 F - G), d phi = -dF^-1 (F + dF/dglobals
    d globals). The derivatives of the solution u(theta) of R(u, theta) = 0 follow from
    the implicit-function theorem, du/dtheta = -(dR/du)^-1 dR/dtheta, with the same
    elimination: d globals/d theta = S^-1 (dG dF^-1 dF/dtheta - dG/dtheta),
    d phi/d theta = -dF^-1 (dF/dtheta + dF/dglobals d globals/d theta).

    Returns d_phi (M, 2, n - 2), d_globals (M, 3) and, with ``n_params`` (2 or 4),
    d phi/d theta (M, 2, n, n_params) (all nodes: zero at the rollers, -d beta/d theta
    at the tips) and d globals/d theta (M, 3, n_params), theta = (lam_a, lam_b, omega, kappa).
    At a converged state the derivatives are exact for the discretised model (the
    Jacobian is that of the solution); at an iterate they are the linearisation there.
    """
    G, rhs, dF, dG, dG_globals = equations[1:6]
    with np.errstate(all="ignore"):
        eliminated = _solve(dF, rhs)
        if n_params:
            by_panel = np.einsum("mpkn,mpnj->mpkj", dG, eliminated)
            reduced = by_panel[..., :4].sum(axis=1)
            dG_params = equations[6]
            right = np.empty(G.shape + (1 + n_params,))
            right[..., 0] = reduced[..., 0] - G
            right[..., 1] = by_panel[:, 0, :, 4] - dG_params[..., 0]
            right[..., 2] = by_panel[:, 1, :, 4] - dG_params[..., 1]
            if n_params == 4:
                kappa_factor = -lam[:, 1] / (2 * geo[:, 2])        # dF_b/dkappa = this x dF_b/dlam_b
                right[..., 3] = -dG_params[..., 2]
                right[..., 4] = kappa_factor[:, None] * by_panel[:, 1, :, 4] - dG_params[..., 3]
        else:
            reduced = np.einsum("mpkn,mpnj->mkj", dG, eliminated)
            right = (reduced[..., 0] - G)[..., None]
        solved = _solve(dG_globals - reduced[..., 1:4], right)
        d_globals = solved[..., 0]
        d_phi = -eliminated[..., 0] - (eliminated[..., 1:4] @ d_globals[:, None, :, None])[..., 0]
        if not n_params:
            return d_phi, d_globals
        tangent_globals = solved[..., 1:]
        interior = -(eliminated[..., 1:4] @ tangent_globals[:, None])
        interior[:, 0, :, 0] -= eliminated[:, 0, :, 4]
        interior[:, 1, :, 1] -= eliminated[:, 1, :, 4]
        if n_params == 4:
            interior[:, 1, :, 3] -= kappa_factor[:, None] * eliminated[:, 1, :, 4]
        tangent_phi = np.zeros(dG.shape[:2] + (dG.shape[-1] + 2, n_params))
        tangent_phi[:, :, 1:-1] = interior
        tangent_phi[:, :, -1] = -tangent_globals[:, None, 0]      # phi(L) = -beta
    return d_phi, d_globals, tangent_phi, tangent_globals


class DenseModel:
    """The collocation equations of ONE pose as a single dense linear system: a lean single-pose path.

    The same equations as :func:`collocation_equations` (see there), for one pose, with the unknowns
    stacked in one vector u = (interior angles of panel A, of panel B, beta, p_x, p_z)
    (2 (n - 2) + 3 entries, dimensionless as everywhere here), and the Jacobian assembled
    densely and solved in one LAPACK call (dgesv) instead of the batched block elimination:
    numpy's cost per call dominates a single pose (the arrays have ~20 entries), so
    this path does the same arithmetic in about half as many numpy calls and keeps
    the scalars in Python floats. Used by :func:`flexpanel.inverse_kinematics_numerical`
    for one target; ``tests/test_forward_jacobian.py`` checks it against the batched path.
    """

    def __init__(self, grid):
        n = grid.n_nodes
        m = n - 2
        size = 2 * m + 3
        self.grid, self.n, self.m, self.size = grid, n, m, size
        constant = np.zeros((size, size))
        interior = grid.D2[1:-1, 1:-1]
        constant[:m, :m] = interior
        constant[m:2 * m, m:2 * m] = interior
        constant[:2 * m, 2 * m] = np.tile(_tip_column(grid), 2)   # dF/dbeta through phi(L) = -beta
        self.constant = constant
        self.diagonal = np.arange(2 * m) * (size + 1)             # flat indices of the F rows' diagonal
        self.D2_rows = np.ascontiguousarray(grid.D2[1:-1].T)       # phi @ this = D2 phi at the interior nodes
        self.weights = np.asarray(grid.weights)
        self.weights_interior = np.asarray(grid.weights[1:-1])
        self.weight_tip = float(grid.weights[-1])
        self.slope_row = np.asarray(grid.D[-1])
        self.slope_interior = np.asarray(grid.D[-1, 1:-1])
        self.slope_tip = float(grid.D[-1, -1])

    def angles(self, u):
        """The nodal angles (2, n) of a state vector: 0 at the rollers, -beta at the tips."""
        m = self.m
        phi = np.empty((2, self.n))
        phi[:, 0] = 0.0
        phi[:, 1:-1] = u[:2 * m].reshape(2, m)
        phi[:, -1] = -u[2 * m]
        return phi

    def state(self, phi, beta, force_x, force_z):
        """The state vector u of nodal angles (2, n) and (beta, p_x, p_z) (units of L_d)."""
        u = np.empty(self.size)
        u[:2 * self.m] = phi[:, 1:-1].ravel()
        u[2 * self.m:] = (beta, force_x, force_z)
        return u

    def residual(self, u, lam_a, lam_b, omega, kappa, details=False):
        """max |F|, |G| at u: the residual of :func:`collocation_equations`.

        With ``details`` also the nodal angles (2, n), W.cos(phi_p), W.sin(phi_p) and
        phi_p'(1) (sigma derivative) of both panels (lists of 2 floats), for the pose.
        """
        phi = self.angles(u)
        beta, force_x, force_z = u[2 * self.m:].tolist()
        sin, cos = np.sin(phi), np.cos(phi)
        scale = np.array(((lam_a * lam_a,), (-lam_b * lam_b / kappa,)))
        F = phi @ self.D2_rows - scale * (force_x * sin[:, 1:-1] - force_z * cos[:, 1:-1])
        (cos_a, cos_b), (sin_a, sin_b) = (cos @ self.weights).tolist(), (sin @ self.weights).tolist()
        slope_a, slope_b = (phi @ self.slope_row).tolist()
        sin_beta, cos_beta = math.sin(beta), math.cos(beta)
        G = (lam_a * cos_a - lam_b * cos_b - omega * sin_beta,
             lam_a * sin_a - lam_b * sin_b + 1.0 - omega * cos_beta,
             slope_a / lam_a + kappa * slope_b / lam_b + omega * (sin_beta * force_z - cos_beta * force_x))
        residual = max(float(np.abs(F).max()), *(abs(value) for value in G))
        if details:
            return residual, phi, (cos_a, cos_b), (sin_a, sin_b), (slope_a, slope_b)
        return residual

    def _solved(self, u, lam_a, lam_b, omega, kappa):
        """The dense system at u, solved: R_u^-1 [R, R_lam] (size, 3), and the sums the pose needs."""
        m, size = self.m, self.size
        phi = self.angles(u)
        beta, force_x, force_z = u[2 * m:].tolist()
        sin, cos = np.sin(phi), np.cos(phi)
        sin_i, cos_i = sin[:, 1:-1], cos[:, 1:-1]
        scale = np.array(((lam_a * lam_a,), (-lam_b * lam_b / kappa,)))   # lam_p^2 s_p
        load = force_x * sin_i - force_z * cos_i
        jacobian = self.constant.copy()
        jacobian.flat[self.diagonal] -= (scale * (force_x * cos_i + force_z * sin_i)).ravel()
        jacobian[:2 * m, 2 * m + 1] = (-scale * sin_i).ravel()
        jacobian[:2 * m, 2 * m + 2] = (scale * cos_i).ravel()
        (cos_a, cos_b), (sin_a, sin_b) = (cos @ self.weights).tolist(), (sin @ self.weights).tolist()
        slope_a, slope_b = (phi @ self.slope_row).tolist()
        (tip_sin_a, tip_sin_b), (tip_cos_a, tip_cos_b) = sin[:, -1].tolist(), cos[:, -1].tolist()
        sin_beta, cos_beta = math.sin(beta), math.cos(beta)
        w_sin, w_cos = self.weights_interior * sin_i, self.weights_interior * cos_i
        jacobian[2 * m, :2 * m] = (w_sin * ((-lam_a,), (lam_b,))).ravel()
        jacobian[2 * m + 1, :2 * m] = (w_cos * ((lam_a,), (-lam_b,))).ravel()
        jacobian[2 * m + 2, :m] = self.slope_interior / lam_a
        jacobian[2 * m + 2, m:2 * m] = self.slope_interior * (kappa / lam_b)
        w_tip = self.weight_tip
        jacobian[2 * m:, 2 * m:] = (
            (w_tip * (lam_a * tip_sin_a - lam_b * tip_sin_b) - omega * cos_beta, 0.0, 0.0),
            (omega * sin_beta - w_tip * (lam_a * tip_cos_a - lam_b * tip_cos_b), 0.0, 0.0),
            (omega * (cos_beta * force_z + sin_beta * force_x) - self.slope_tip * (1.0 / lam_a + kappa / lam_b),
             -omega * cos_beta, omega * sin_beta),
        )
        right = np.zeros((size, 3))                                # [R, dR/dlam_a, dR/dlam_b]
        right[:2 * m, 0] = (phi @ self.D2_rows - scale * load).ravel()
        d_lengths = load * ((-2.0 * lam_a,), (2.0 * lam_b / kappa,))   # dF_p/dlam_p = -2 lam_p s_p (load)
        right[:m, 1] = d_lengths[0]
        right[m:2 * m, 2] = d_lengths[1]
        right[2 * m:] = (
            (lam_a * cos_a - lam_b * cos_b - omega * sin_beta, cos_a, -cos_b),
            (lam_a * sin_a - lam_b * sin_b + 1.0 - omega * cos_beta, sin_a, -sin_b),
            (slope_a / lam_a + kappa * slope_b / lam_b + omega * (sin_beta * force_z - cos_beta * force_x),
             -slope_a / lam_a**2, -kappa * slope_b / lam_b**2),
        )
        _, _, solved, info = _dgesv(jacobian, right, overwrite_a=True, overwrite_b=True)
        if info != 0:                                              # singular: a non-finite step, no exception
            solved = np.full((size, 3), np.nan)
        return solved, (w_sin, w_cos, sin_beta, cos_beta, beta, cos_a, cos_b, sin_a, sin_b, tip_sin_a, tip_sin_b,
                        tip_cos_a, tip_cos_b)

    def newton_step(self, u, lam_a, lam_b, omega, kappa):
        """The Newton step du_0 = -R_u^-1 R (size,) and du/dlam = -R_u^-1 R_lam (size, 2) at u (one dgesv)."""
        solved = self._solved(u, lam_a, lam_b, omega, kappa)[0]
        return -solved[:, 0], -solved[:, 1:]

    def linearise(self, u, lam_a, lam_b, omega, kappa, base, tip):
        """One evaluation at the state u and the elastic lengths (units of L_d).

        Returns the Newton step du_0 = -R_u^-1 R (size,), du/dlam = -R_u^-1 R_lam (size, 2),
        the pose h = (x_M / L_d, z_M / L_d, beta) corrected by the Newton step,
        h + h_u du_0 (a list of 3 floats), and the pose Jacobian J = h_lam + h_u du/dlam
        (3 x 2 nested list). ``base`` and ``tip`` are the clamps in units of L_d (they
        shift the pose, see the module docstring). At a solution (du_0 = 0), du/dlam and
        J are the implicit-function theorem's exact derivatives.
        """
        m, size = self.m, self.size
        solved, (w_sin, w_cos, sin_beta, cos_beta, beta, cos_a, cos_b, sin_a, sin_b, tip_sin_a, tip_sin_b, tip_cos_a,
                 tip_cos_b) = self._solved(u, lam_a, lam_b, omega, kappa)
        w_tip = self.weight_tip
        # The pose and its derivatives with respect to u (through phi(L) = -beta for the tips).
        pose_rows = np.zeros((3, size))
        pose_rows[0, :2 * m] = (w_sin * ((-0.5 * lam_a,), (-0.5 * lam_b,))).ravel()
        pose_rows[1, :2 * m] = (w_cos * ((0.5 * lam_a,), (0.5 * lam_b,))).ravel()
        pose_rows[:, 2 * m] = (0.5 * w_tip * (lam_a * tip_sin_a + lam_b * tip_sin_b) - tip * sin_beta,
                               -0.5 * w_tip * (lam_a * tip_cos_a + lam_b * tip_cos_b) - tip * cos_beta, 1.0)
        (c0, ca, cb), (d0, da, db), (e0, ea, eb) = (pose_rows @ solved).tolist()
        corrected = [0.5 * (lam_a * cos_a + lam_b * cos_b) + base + tip * cos_beta - c0,
                     0.5 * (lam_a * sin_a + lam_b * sin_b - 1.0) - tip * sin_beta - d0,
                     beta - e0]
        pose_jacobian = [[0.5 * cos_a - ca, 0.5 * cos_b - cb], [0.5 * sin_a - da, 0.5 * sin_b - db], [-ea, -eb]]
        return -solved[:, 0], -solved[:, 1:], corrected, pose_jacobian


def dense_model(grid):
    """The :class:`DenseModel` of a grid (cached on it)."""
    model = getattr(grid, "dense_model", None)
    if model is None:
        model = DenseModel(grid)
        object.__setattr__(grid, "dense_model", model)
    return model


def newton(phi, globals_, lam, geo, grid, tol, max_iter, tangent=False):
    """Newton's method on a batch, each pose iterated until its own error is below ``tol``.

    Newton's method converges quadratically: after an update of size s the error left
    is about C s^2. C is estimated from the last two updates (C = s_k / s_{k-1}^2, at
    least 1; it is about 0.5 for this problem), and a pose has converged when
    C s^2 <= tol. An iteration that is not contracting (s_k > s_{k-1} / 2) is not
    trusted with this estimate: it must reach s_k <= tol itself. Updates at round-off
    level (1e-14) always end the iteration.

    ``phi`` and ``globals_`` are updated in place. Returns status (0 converged, 1 out
    of iterations, 2 runaway) and the iteration count per pose; with ``tangent`` also
    the derivatives of the solution with respect to the elastic lengths (l_a, l_b) / L_d,
    from the Jacobian of each pose's last iteration: d phi (M, 2, n, 2) and d globals (M, 3, 2).
    """
    n_poses = phi.shape[0]
    status = np.ones(n_poses, dtype=int)
    nit = np.zeros(n_poses, dtype=int)
    # Working copies of the poses still iterating; finished poses are written back.
    index, ph, gl, lm, ge = np.arange(n_poses), phi, globals_, lam, geo
    previous = np.full(n_poses, np.inf)
    floor = max(tol, 1e-14)                                    # round-off level ends it anyway
    n_params = 2 if tangent else 0
    if tangent:
        tangent_phi = np.zeros(phi.shape + (2,))
        tangent_globals = np.full((n_poses, 3, 2), np.nan)
    for iteration in range(1, max_iter + 1):
        equations = collocation_equations(ph, gl, lm, ge, grid, with_jacobian=True, n_params=n_params)
        step_ = linear_solve(equations, lm, ge, n_params)
        d_phi, d_globals = step_[:2]
        with np.errstate(all="ignore"):
            if tangent:
                tangent_phi[index], tangent_globals[index] = step_[2:]
            ph[..., 1:-1] += d_phi
            gl += d_globals
            ph[..., -1] = -gl[:, :1]
            step = np.maximum(np.abs(d_phi).max(axis=(1, 2)), np.abs(d_globals).max(axis=1))
            runaway = ~(np.maximum(step, np.abs(gl).max(axis=1)) < RUNAWAY)  # nan counts as runaway
            # Error left ~ C step^2 with C = max(1, step / previous^2) (1 at the first step).
            left = np.maximum(step * step, step**3 / (previous * previous))
            done = ((step <= 0.5 * previous) & (left <= tol)) | (step <= floor)
        nit[index] = iteration
        finished = done | runaway
        if finished.all():
            if ph is not phi:
                phi[index], globals_[index] = ph, gl
            status[index[done & ~runaway]] = 0
            status[index[runaway]] = 2
            index = index[:0]
            break
        if finished.any():
            phi[index[finished]], globals_[index[finished]] = ph[finished], gl[finished]
            status[index[done & ~runaway]] = 0
            status[index[runaway]] = 2
            keep = ~finished
            index, ph, gl, lm, ge, previous = index[keep], ph[keep], gl[keep], lm[keep], ge[keep], step[keep]
        else:
            previous = step
    if index.size and ph is not phi:
        phi[index], globals_[index] = ph, gl
    if tangent:
        return status, nit, tangent_phi, tangent_globals
    return status, nit


def _sensitivities(phi, globals_, lam, geo, grid):
    """d phi/d theta (M, 2, n, 4) and d globals/d theta (M, 3, 4) at converged states (theta = lam_a, lam_b, omega, kappa).

    One evaluation of the Jacobian at the solution and the implicit-function theorem
    (:func:`linear_solve`); the Newton step it also gives is not applied.
    """
    tangents = np.empty(phi.shape + (4,)), np.empty(globals_.shape + (4,))
    for start in range(0, phi.shape[0], _CHUNK):
        part = slice(start, start + _CHUNK)
        equations = collocation_equations(phi[part], globals_[part], lam[part], geo[part], grid, with_jacobian=True, n_params=4)
        tangents[0][part], tangents[1][part] = linear_solve(equations, lam[part], geo[part], 4)[2:]
    return tangents


def _pose_sensitivity(phi, lam, tangent_phi, tangent_globals, grid):
    """d(x', z', beta)/d theta (M, 3, k), dimensionless: the elastic tips' midpoint M' (units of L_d) and beta.

    With x'_p = lam_p W.cos(phi_p) and z'_p = z_p + lam_p W.sin(phi_p) (W the quadrature
    weights), by the chain rule through phi(theta):

        dx'/dtheta = 1/2 sum_p [W.cos(phi_p) dlam_p/dtheta - lam_p (W sin(phi_p)).dphi_p/dtheta],
        dz'/dtheta = 1/2 sum_p [W.sin(phi_p) dlam_p/dtheta + lam_p (W cos(phi_p)).dphi_p/dtheta],

    and dbeta/dtheta from d globals/d theta (``tangent_*`` from :func:`linear_solve`;
    the first two parameters are the elastic lengths).
    """
    sin, cos = np.sin(phi), np.cos(phi)
    weighted = 0.5 * lam[..., None] * grid.weights
    out = np.empty(tangent_globals.shape)
    out[:, 0] = -np.einsum("mpn,mpnk->mk", weighted * sin, tangent_phi)
    out[:, 1] = np.einsum("mpn,mpnk->mk", weighted * cos, tangent_phi)
    out[:, 0, :2] += 0.5 * (cos @ grid.weights)
    out[:, 1, :2] += 0.5 * (sin @ grid.weights)
    out[:, 2] = tangent_globals[:, 0]
    return out


def _physical_jacobians(sensitivity, beta, L_d, tip):
    """d(x_M, z_M, beta)/d(L_a, L_b) (M, 3, 2) and /d(w, c_0, c_1, kappa) (M, 3, 4) from :func:`_pose_sensitivity`.

    The pose in mm is P = L_d M'(theta) + (c_0 + c_1 cos(beta), -c_1 sin(beta)), beta(theta),
    with theta = ((L_a - c_0 - c_1) / L_d, (L_b - c_0 - c_1) / L_d, w / L_d, kappa). With
    K = dP/dtheta (including the platform clamp's turn with beta):
    dP/dL_a = K_0 / L_d, dP/dL_b = K_1 / L_d, dP/dw = K_2 / L_d, dP/dkappa = K_3,
    dP/dc_0 = -(K_0 + K_1) / L_d + (1, 0, 0), dP/dc_1 = -(K_0 + K_1) / L_d + (cos beta, -sin beta, 0).
    ``sensitivity`` may have 2 parameters (the lengths only): then only the first result.
    """
    d_beta = sensitivity[:, 2]
    full = np.empty(sensitivity.shape)
    full[:, :2] = L_d[:, None, None] * sensitivity[:, :2]
    full[:, 0] -= (tip * np.sin(beta))[:, None] * d_beta        # the platform clamp turns with beta
    full[:, 1] -= (tip * np.cos(beta))[:, None] * d_beta
    full[:, 2] = d_beta
    lengths = full[..., :2] / L_d[:, None, None]
    if sensitivity.shape[-1] == 2:
        return lengths, None
    geometry = np.empty(full.shape)
    geometry[..., 0] = full[..., 2] / L_d[:, None]
    clamp = -lengths.sum(axis=-1)
    geometry[..., 1] = clamp
    geometry[:, 0, 1] += 1.0
    geometry[..., 2] = clamp
    geometry[:, 0, 2] += np.cos(beta)
    geometry[:, 1, 2] -= np.sin(beta)
    geometry[..., 3] = full[..., 3]
    return lengths, geometry


def _solve(matrices, rhs):
    """Stacked linear solves; singular systems (rare) are solved one by one, nan if singular."""
    try:
        return np.linalg.solve(matrices, rhs)
    except np.linalg.LinAlgError:
        return _solve_each(matrices, rhs)


def _solve_each(matrices, rhs):
    """Solve stacked systems one by one, giving nan for the singular ones."""
    out = np.full(rhs.shape, np.nan)
    for index in np.ndindex(matrices.shape[:-2]):
        try:
            out[index] = np.linalg.solve(matrices[index], rhs[index])
        except np.linalg.LinAlgError:
            pass
    return out


def _constant_curvature(lam, geo, grid):
    """Starting state: both panels bent uniformly by theta = (l_a - l_b) / L_d.

    The panels' end moments, -theta / l each (times each panel's stiffness), are balanced
    by a force perpendicular to AB (moment balance of the platform; in units of L_d).
    """
    theta = lam[:, 0] - lam[:, 1]
    phi = np.empty(lam.shape + (grid.n_nodes,))
    phi[...] = (-theta[:, None] * grid.nodes)[:, None, :]
    couple = -theta * (geo[:, 1:] / lam).sum(axis=1) / geo[:, 0]
    return phi, np.stack([theta, couple * np.cos(theta), -couple * np.sin(theta)], axis=1)


def initial_state(lam, L_d, geo, geometry, grid, initial, shape, with_unusable=False):
    """Constant-curvature guess, or the state of a previous result (warm start).

    Poses of ``initial`` that failed (nan) start from the constant-curvature guess; with
    ``with_unusable`` their mask (M,) bool is returned too (all True without ``initial``), and
    the mask of poses that follow a primary-branch pose of ``initial`` (``primary``) by at most
    a quarter of L_d in the lengths, with the same L_d and geometry.
    The tip angle of a previous state is its own (unwrapped, -phi at the tips), not the
    result's ``beta`` (wrapped by arctan2).
    """
    if initial is None:
        phi, globals_ = _constant_curvature(lam, geo, grid)
        if with_unusable:
            return phi, globals_, np.ones(lam.shape[0], dtype=bool), np.zeros(lam.shape[0], dtype=bool)
        return phi, globals_
    if not isinstance(initial, ForwardResult):
        raise ValueError(f"initial must be a ForwardResult, got initial={type(initial).__name__}")
    n_poses = lam.shape[0]
    previous = np.asarray(initial.phi_nodes, dtype=float)
    n_previous = previous.shape[-1]
    if shape == () and previous.shape == (2, grid.n_nodes):
        state = _one_previous_state(previous, initial, lam, L_d, geometry)
        if state is not None:
            phi, globals_, near = state
            if not with_unusable:
                return phi, globals_
            tracked = near and initial.primary is not None and bool(initial.primary)
            return phi, globals_, np.zeros(1, dtype=bool), np.array([tracked])
    if n_previous != grid.n_nodes:
        previous = previous @ chebyshev_grid(n_previous).interpolation(grid.nodes).T
    try:
        phi = as_batch(previous, shape, 2).copy()
        globals_ = np.empty((n_poses, 3))
        globals_[:, 0] = -phi[:, 0, -1]
        globals_[:, 1:] = as_batch(initial.force, shape, 1)
    except ValueError:
        raise ValueError(
            f"initial has pose shape {np.shape(initial.beta)}, which does not broadcast to the "
            f"input shape {shape}"
        ) from None
    globals_[:, 1:] *= L_d[:, None] ** 2                      # to units of EI_A / L_d^2
    near = np.zeros(n_poses, dtype=bool)
    if initial.continuation is not None and n_previous == grid.n_nodes:
        near = _predict(phi, globals_, lam, L_d, geometry, initial.continuation, shape)
    unusable = ~(np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(globals_).all(axis=1))
    if unusable.any():
        cold_phi, cold_globals = _constant_curvature(lam[unusable], geo[unusable], grid)
        phi[unusable], globals_[unusable] = cold_phi, cold_globals
    # The boundary conditions hold exactly in every iterate.
    phi[..., 0] = 0.0
    phi[..., -1] = -globals_[:, :1]
    if not with_unusable:
        return phi, globals_
    tracked = near & ~unusable
    if initial.primary is None:
        tracked[:] = False
    else:
        tracked &= as_batch(np.asarray(initial.primary, dtype=bool), shape, 0)
    return phi, globals_, unusable, tracked


def _one_previous_state(previous, initial, lam, L_d, geometry):
    """:func:`initial_state` for one pose from one previous pose, with the same predictor rule as
    :func:`_predict`, in few array operations; None if the state is not finite (the general path)."""
    phi = previous.reshape(1, 2, -1).copy()
    force = np.asarray(initial.force, dtype=float)
    scale = float(L_d[0]) ** 2
    globals_ = np.array([[-phi[0, 0, -1], force[0] * scale, force[1] * scale]])
    continuation = initial.continuation
    near = False
    if continuation is not None and len(continuation) == 5 and np.ndim(continuation[0]) == 0:
        previous_L_d, previous_lam, d_phi, d_globals, previous_geometry = continuation
        change = lam[0] - previous_lam
        near = (float(previous_L_d) == float(L_d[0]) and float(np.abs(change).max()) <= 0.25
                and bool((previous_geometry == geometry[0]).all()))
        if near and np.isfinite(d_phi).all() and np.isfinite(d_globals).all():
            phi[0] += d_phi @ change
            globals_[0] += d_globals @ change
    if not (np.isfinite(phi).all() and np.isfinite(globals_).all()):
        return None
    phi[0, :, 0] = 0.0
    phi[0, :, -1] = -globals_[0, 0]
    return phi, globals_, near


def as_batch(values, shape, trailing):
    """``values`` with pose axes broadcast to ``shape`` and flattened; ``trailing`` axes kept."""
    values = np.asarray(values)
    tail = values.shape[values.ndim - trailing:] if trailing else ()
    if values.shape[: values.ndim - trailing] != shape:
        values = np.broadcast_to(values, shape + tail)
    return values.reshape((-1,) + tail)


def _predict(phi, globals_, lam, L_d, geometry, continuation, shape):
    """First-order predictor along a path: previous state + derivative x change of lengths.

    Applied only where the previous solve used the same L_d and geometry and the lengths
    moved by less than a quarter of L_d (beyond that the plain previous state is the safer start).
    Returns that mask (M,) bool (where the derivative is known, it is applied there).
    """
    near = np.zeros(lam.shape[0], dtype=bool)
    if len(continuation) != 5:
        return near
    try:
        previous_L_d, previous_lam, d_phi, d_globals, previous_geometry = (
            as_batch(a, shape, trailing) for a, trailing in zip(continuation, (0, 1, 3, 2, 1))
        )
    except ValueError:
        return near
    change = lam - previous_lam
    with np.errstate(invalid="ignore"):
        near = ((previous_L_d == L_d) & (np.abs(change).max(axis=1) <= 0.25)
                & (previous_geometry == geometry).all(axis=1))
    usable = near & np.isfinite(d_phi).all(axis=(1, 2, 3)) & np.isfinite(d_globals).all(axis=(1, 2))
    if usable.any():
        phi[usable] += (d_phi[usable] @ change[usable, None, :, None])[..., 0]
        globals_[usable] += (d_globals[usable] @ change[usable, :, None])[..., 0]
    return near


def _scalar_geometry(L_a, L_b, L_d, geometry):
    """:func:`_prepare` for one pose given as Python (or numpy) floats that pass every check; else None.

    The same checks as the general path, on floats (the common single call along a path);
    anything else, or any value that fails, goes the general way, which names the failure.
    """
    if not (isinstance(L_a, float) and isinstance(L_b, float) and isinstance(L_d, float) and geometry.shape == ()):
        return None
    L_a, L_b, L_d = float(L_a), float(L_b), float(L_d)
    width, base, tip, ratio = geometry.values(L_d)
    low, high = SCALE_RANGE
    elastic_a, elastic_b = L_a - (base + tip), L_b - (base + tip)
    if not (0.0 < L_d < math.inf and low * L_d <= L_a <= high * L_d and low * L_d <= L_b <= high * L_d
            and low * L_d <= width <= high * L_d and base <= high * L_d and tip <= high * L_d
            and elastic_a > 0.0 and elastic_b > 0.0):
        return None
    L_d_batch = np.array([L_d])
    geometry = np.array([[width, base, tip, ratio]])
    lam = np.array([[elastic_a, elastic_b]]) / L_d_batch
    geo = np.array([[width / L_d, 1.0, ratio]])
    return (), L_d_batch, lam, geo, geometry


def _prepare(L_a, L_b, L_d, geometry):
    """Validate the lengths and check the geometry against L_d; flatten them to a batch.

    Returns the broadcast pose shape, L_d (M,), the elastic lengths lam (M, 2) in units
    of L_d, geo (M, 3) = (w / L_d, 1, kappa) for :func:`collocation_equations` and geometry (M, 4) =
    (w, c_0, c_1, kappa) in mm (and the ratio).
    """
    scalars = _scalar_geometry(L_a, L_b, L_d, geometry)
    if scalars is not None:
        return scalars
    L_a = _positive_lengths("L_a", L_a)
    L_b = _positive_lengths("L_b", L_b)
    L_d = _positive_lengths("L_d", L_d)
    for name, value in (("L_a", L_a), ("L_b", L_b)):
        within_scale(name, value, L_d, "L_d")
    check_scale(geometry, L_d)
    width, base, tip, ratio = (np.asarray(value, dtype=float) for value in geometry.values(L_d))
    clamps = base + tip
    if np.any(clamps):
        _check_elastic_parts({"L_a": L_a, "L_b": L_b}, clamps)
    if L_a.ndim == L_b.ndim == L_d.ndim == width.ndim == clamps.ndim == ratio.ndim == 0:
        # One pose (the common single call), without the broadcasting machinery.
        L_d = L_d.reshape(1)
        geometry = np.array([[width, base, tip, ratio]], dtype=float)
        lam = np.array([[L_a - clamps, L_b - clamps]], dtype=float) / L_d
        geo = np.array([[width / L_d[0], 1.0, ratio]], dtype=float)
        return (), L_d, lam, geo, geometry
    shape = broadcast_shape(L_a=L_a, L_b=L_b, L_d=L_d, platform_width=width, base_clamp=base, platform_clamp=tip,
                            stiffness_ratio=ratio)
    L_d = as_batch(L_d, shape, 0)
    lam = np.empty((L_d.size, 2))
    lam[:, 0], lam[:, 1] = as_batch(L_a, shape, 0), as_batch(L_b, shape, 0)
    geometry = np.empty((L_d.size, 4))
    for column, value in enumerate((width, base, tip, ratio)):
        geometry[:, column] = value if value.ndim == 0 else as_batch(value, shape, 0)
    if np.any(clamps):
        lam -= (geometry[:, 1] + geometry[:, 2])[:, None]
    lam /= L_d[:, None]
    geo = np.empty((L_d.size, 3))
    geo[:, 0] = geometry[:, 0] / L_d
    geo[:, 1] = 1.0
    geo[:, 2] = geometry[:, 3]
    return shape, L_d, lam, geo, geometry


def forward_kinematics(
    L_a, L_b, *, L_d, geometry=None, n_nodes=DEFAULT_NODES, initial=None, shapes=False, tol=1e-12, max_iter=30,
    jacobian=False, branch="primary", check="auto",
):
    """The platform pose (x_M, z_M, beta) for given panel lengths: Eqs 1–10 as equilibrium.

    Solves the static equilibrium of the two elastic panels clamped at their rollers
    and to the rigid platform (see the module docstring): each panel obeys Eq 1 with
    the force the platform applies on it, the platform's width closes the loop, and the
    platform's moments balance. EI cancels, so the pose depends on the lengths alone
    (and on the ratio of the panels' stiffnesses, if they differ).

    Parameters
    ----------
    L_a, L_b : float or array_like
        Lengths of the top panel A and the bottom panel B, mm; broadcast together. As
        the paper measures them: from the rollers to the panel's clamp point on the
        platform (A or B), clamps included.
    L_d : float or array_like
        Distance C–D between the rollers, mm (:data:`flexpanel.PAPER_L_D` for the
        paper's robot).
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`: platform width, clamps,
        stiffness ratio; its values may be arrays, broadcast with L_a and L_b); default
        the paper's robot. L_a and L_b include the clamps; each panel's elastic part
        L - base_clamp - platform_clamp must be positive.
    n_nodes : int
        Chebyshev–Lobatto nodes per panel (on its elastic part).
    initial : ForwardResult, optional
        A previous solution to start Newton's method from (its poses must broadcast to
        the inputs); otherwise the constant-curvature guess: both panels bent
        uniformly by (l_a - l_b) / L_d (elastic lengths), with the force that balances
        their end moments. A warm-started result also carries the derivative of the
        solution with respect to the lengths, so that along a path of warm starts each
        start is predicted to first order from the previous one (a predictor–corrector
        continuation; only where the geometry is the previous one's).
    shapes : bool or int
        Also return the panel curves, at 101 points per panel (or this many points).
    tol : float
        A pose has converged when the error left after the last Newton update,
        estimated from the quadratic convergence, is below ``tol`` (dimensionless:
        radians, and lengths in units of L_d; 1e-12 is 2e-10 mm for L_d = 210 mm).
    max_iter : int
        Newton iterations at most.
    jacobian : bool
        Also return the exact sensitivities of the pose: ``jacobian``,
        d(x_M, z_M, beta)/d(L_a, L_b), shape (..., 3, 2), and ``geometry_jacobian``,
        d(x_M, z_M, beta)/d(platform_width, base_clamp, platform_clamp, stiffness_ratio),
        shape (..., 3, 4) (order in ``geometry_parameters``), by the implicit-function
        theorem on the converged equations (one more evaluation of their Jacobian,
        about a Newton iteration's cost; no finite differences).
    branch : {"primary", "nearest"}
        For cold solves (no ``initial``, or its failed poses): "primary" (default) solves
        inside the verified region cold and beyond it by continuation from the region's
        boundary (Notes); "nearest" is the plain Newton iteration from the
        constant-curvature start, whatever equilibrium it converges to (beyond the
        verified region it is reported as status 9, never as a success). A warm start
        follows the caller's path: its branch is the previous solution's.
    check : {"auto", "always"}
        "auto" (default) computes contact and stability for every pose except cold
        solves inside the verified region (where the verification found the primary
        branch contact-free and stable); "always" for every pose.

    Returns
    -------
    ForwardResult
        ``x_M``, ``z_M`` (mm, Eq 9), ``beta`` (rad, Eq 10), ``success``, ``status``,
        ``message``, ``residual``, ``nit``, ``force`` (1/mm^2 per unit EI_A),
        ``moment_A``, ``moment_B`` (1/mm per unit EI), tip points ``A``, ``B`` (mm),
        ``shape_A``, ``shape_B``, ``phi_nodes``, the checks (``converged``,
        ``self_contact``, ``panel_contact``, ``platform_contact``, ``stable``,
        ``stability_index``, ``checked``, ``continuation_steps``) and, with
        ``jacobian``, ``jacobian`` and ``geometry_jacobian``.

    Raises
    ------
    ValueError
        If a length is not finite or not positive, a panel is not longer than its clamps,
        or a length or the geometry is beyond the scales the model is solved for
        (1e-3 to 1e3 L_d), naming it and its value; or for an ``initial`` that does not fit.
    TypeError
        For a ``geometry`` that is not a :class:`flexpanel.Geometry`.

    Notes
    -----
    ``success`` is True only for a converged, contact-free, stable pose on the primary
    branch (:data:`STATUS_MESSAGES`: 1-4 did not converge and have nan pose values; 5-9
    converged to a pose that is not physical or not verified, whose values are kept);
    the other poses of a batch are unaffected.

    **The verified region.** In units of U = min(w, L_d) (w the platform width; U = L_d
    for the paper's robot), with theta = (l_a - l_b) / U and lambda_s = min(l_a, l_b) / U on
    the elastic lengths l = L - base_clamp - platform_clamp (the clamps cancel in the
    equations), a cold solve lands on the primary branch for |theta| <= theta_v(lambda_s):

    - theta_v = 2 for 0.1 <= lambda_s <= 10, and 0.9 for 0.02 <= lambda_s <= 20
      (stiffness_ratio 1); with a stiffness ratio in [0.5, 2] other than 1, 1.8 for
      0.2 <= lambda_s <= 5 and 0.8 for 0.05 <= lambda_s <= 20;
    - with w != L_d, for w / L_d in [0.5, 2] and panels long enough to bridge the
      difference, min(l) / L_d >= max(0.8 g^(1/2), 0.6 g^(1/3)), g = |w / L_d - 1| (below,
      the pose of equal lengths folds in the width);
    - elsewhere theta_v = 0 (continuation from equal lengths).

    For the paper's robot (L_d = 210 mm): |L_a - L_b| <= 420 mm for min(L) >= 21 mm; the
    paper's range (|L_a - L_b| <= 250 mm, 150 <= L <= 400 mm) is always cold. The rule
    was verified against continuation from equal lengths in steps of 0.02 L_d (nodal
    angles within 1e-6 rad), with this model, on random points inside the region
    (lambda_s log-uniform over its range, theta uniform): 26,200 with w = L_d and equal
    stiffnesses (20,200 at 21 nodes, 3,000 each at 15 and 31), and 16,000 with w / L_d
    log-uniform in [0.5, 2], a stiffness ratio log-uniform in [0.5, 2] for half of them and
    clamps up to 0.3 L_d each (12,000 at 21 nodes, 2,000 each at 15 and 31): no cold solve
    disagreed or failed, and every one was contact-free and stable (so inside the region
    the checks are not run again). Earlier sweeps (48,861 grid and 66,000 random points at
    15, 21 and 31 nodes, w = L_d) set the thresholds. Units: the rule in units of L_d fails
    for w = L_d / 2 (the first disagreement along the longer panel's growth, theta*, is
    1.96 at lambda_s = 10 and 0.78 at 20) and in units of w for w = 2 L_d (theta* = 1.96 L_d
    at l_s = 20 L_d), while min(w, L_d) holds for both. At other node counts the rule is
    applied as it is and every pose is checked.

    **Beyond it** the primary branch is reached by continuation: a cold solve at the
    region's boundary (the shorter panel as given, the longer one theta_v U longer),
    then the longer panel grown to its length in equal steps of at most 0.5 U, each a
    warm start of the previous one (all poses of a batch together); a step that fails is
    retried with half the step, up to 3 times (then status 4). A continued pose that comes
    out unstable is continued again from the boundary in steps of 0.125 U (the primary
    branch was stable wherever it was explored; one of 4,000 random targets beyond the
    region needed it, deep in self-contact). This costs ceil((|theta| - theta_v) / 0.5)
    more solves and the checks (CPU time per pose against a cold solve at theta = 1: 3.2x
    at theta = 3 and 13x at theta = 12 for one pose, 4.8x and 27x in a batch of 1,000).
    Against fine continuation on 15,000 random targets beyond the region (theta up to
    theta_v + 8; 9,500 with w = L_d, 1,500 of them with lambda_s in [0.02, 0.1], and 5,500
    with the geometries above), every continued pose agreed with the reference where the
    reference converged (all but 6), one of them only after the unstable retry was added.
    Continuation fails (status 4) for panels shorter than about 0.01 L_d.

    A warm start (``initial``) is the caller's path and is not moved to the primary
    branch; its result is checked for contact and stability (``checked`` True), except
    where it follows a primary-branch pose of ``initial`` by at most L_d / 4 in the lengths
    and stays inside the verified region (``primary`` True, ``checked`` False): 37,339 such
    random steps, both lengths moving, all landed on the cold solve's pose (0.6 %, all with
    lambda_s <= 0.16, diverged and were reported so).

    Examples
    --------
    >>> r = forward_kinematics(250.0, 200.0, L_d=210.0)
    >>> print(f"x_M = {r.x_M:.2f} mm, z_M = {r.z_M:.2f} mm, beta = {np.degrees(r.beta):.2f} deg, {r.message}")
    x_M = 222.88 mm, z_M = -131.65 mm, beta = 13.64 deg, converged
    >>> batch = forward_kinematics([200.0, 250.0, 300.0], 200.0, L_d=210.0)
    >>> print(" ".join(f"{b:.4f}" for b in np.degrees(batch.beta)), batch.success.all())
    0.0000 13.6366 27.2243 True

    Far outside the paper's range the constant-curvature start leads Newton's method astray
    (here it diverges; elsewhere it may converge to another equilibrium); the default
    continues from the verified region instead:

    >>> far = forward_kinematics(1500.0, 100.0, L_d=210.0)
    >>> print(far.success, f"{np.degrees(far.beta):.2f} deg", far.continuation_steps, far.message)
    True 64.38 deg 10 converged
    >>> raw = forward_kinematics(1500.0, 100.0, L_d=210.0, branch="nearest")
    >>> print(raw.success, raw.x_M, raw.message)
    False nan diverged: the Newton iteration produced a non-finite or runaway state

    Exact sensitivities: rows x_M, z_M, beta; columns L_a, L_b (mm/mm, rad/mm), then the
    geometry parameters.

    >>> s = forward_kinematics(250.0, 200.0, L_d=210.0, jacobian=True)
    >>> print(np.round(s.jacobian, 4))
    [[ 0.4106  0.58  ]
     [-0.5867  0.4683]
     [ 0.0048 -0.0048]]
    >>> for name, column in zip(s.geometry_parameters, s.geometry_jacobian.T):
    ...     print(f"{name:>15}: " + " ".join(f"{value:8.4f}" for value in column))
     platform_width:   0.0318   0.2448  -0.0006
         base_clamp:   0.0094   0.1184   0.0000
     platform_clamp:  -0.0188  -0.1174   0.0000
    stiffness_ratio:  -0.0046   0.0030  -0.0000

    A base clamp c is the model of the elastic lengths L - c, shifted by (c, 0):

    >>> from flexpanel import Geometry
    >>> clamped = forward_kinematics(250.0, 200.0, L_d=210.0, geometry=Geometry(base_clamp=20.0))
    >>> shorter = forward_kinematics(230.0, 180.0, L_d=210.0)
    >>> print(f"{clamped.x_M - shorter.x_M:.9f} {abs(clamped.z_M - shorter.z_M):.9f} {clamped.beta - shorter.beta:.9f}")
    20.000000000 0.000000000 0.000000000
    """
    positive_scalar("tol", tol)
    count("max_iter", max_iter, 1)
    flag("jacobian", jacobian)
    branch = choice("branch", branch, ("primary", "nearest"))
    check = choice("check", check, ("auto", "always"))
    if not isinstance(shapes, (bool, np.bool_)):
        count("shapes", shapes, 2)
    grid = chebyshev_grid(n_nodes)
    shape, L_d, lam, geo, geometry = _prepare(L_a, L_b, L_d, as_geometry(geometry))

    n_poses = lam.shape[0]
    # A warm-started solve is taken to be a step along a path: it also returns the
    # solution's derivative with respect to the lengths, for the next step's predictor
    # (with ``jacobian`` the exact one at the solution replaces it below).
    path = initial is not None and not jacobian
    phi, globals_, cold, tracked = initial_state(lam, L_d, geo, geometry, grid, initial, shape, with_unusable=True)
    status, nit = np.empty(n_poses, dtype=int), np.empty(n_poses, dtype=int)
    steps = np.zeros(n_poses, dtype=int)
    if path:
        tangent_phi = np.full(phi.shape + (2,), np.nan)
        tangent_globals = np.full((n_poses, 3, 2), np.nan)
    tangents = (tangent_phi, tangent_globals) if path else None
    # Cold poses: the region rule, and continuation beyond it (branch="primary"). Warm poses that
    # follow a primary-branch pose (tracked) stay on it; inside the region they are not checked.
    if n_poses == 1:
        limit = np.array([verified_limit_one(float(lam[0, 0]), float(lam[0, 1]), float(geo[0, 0]),
                                             float(geo[0, 2]), grid.n_nodes)])
    else:
        limit = verified_limit(lam, geo, grid.n_nodes)
    inside = np.abs(lam[:, 0] - lam[:, 1]) <= limit * (1 + 1e-12)
    primary = (cold & (inside | (branch == "primary"))) | tracked
    checked = ~(primary & inside)
    unverified = np.zeros(n_poses, dtype=bool)
    continued = None
    solve_lam = lam
    if initial is None or cold.any():
        rows = np.flatnonzero(cold) if initial is not None else np.arange(n_poses)
        theta = lam[rows, 0] - lam[rows, 1]
        outside = ~inside[rows]
        limit = limit[rows]
        if branch == "nearest":
            unverified[rows[outside]] = True
        elif outside.any():
            # Cold at the region's boundary: the shorter panel as given, the longer theta_v L_d longer.
            continued = rows[outside]
            start_lam = lam[continued].copy()
            boundary = start_lam.min(axis=1) + limit[outside]
            longer_a = theta[outside] > 0
            start_lam[longer_a, 0] = boundary[longer_a]
            start_lam[~longer_a, 1] = boundary[~longer_a]
            phi[continued], globals_[continued] = _constant_curvature(start_lam, geo[continued], grid)
            solve_lam = lam.copy()
            solve_lam[continued] = start_lam
    # Newton's method is vectorised over the poses; large batches go in chunks (newton_batch).
    status[:], nit[:] = newton_batch(phi, globals_, solve_lam, geo, grid, tol, max_iter, tangents)
    alive = np.zeros(0, dtype=int)
    if continued is not None:
        alive = continued[status[continued] == 0]
        if alive.size:
            boundary = phi[alive], globals_[alive]             # copies: the start of a refined retry
            sub_phi, sub_globals = phi[alive], globals_[alive]
            code, iterations, steps[alive], sub_tangents = continue_lengths(
                sub_phi, sub_globals, solve_lam[alive], lam[alive], geo[alive], grid, tol, max_iter)
            phi[alive], globals_[alive] = sub_phi, sub_globals
            status[alive] = code
            nit[alive] += iterations
            if path:
                tangent_phi[alive], tangent_globals[alive] = sub_tangents
    if check == "always" or not verified_nodes(grid.n_nodes):
        checked[:] = True
    residual = residuals(phi, globals_, lam, geo, grid)
    status[(status == 0) & ~(residual <= residual_limit(grid))] = 3
    converged = status == 0
    primary &= converged
    failing = converged & checked
    clamps = geometry[:, 1:3] / L_d[:, None]
    selfc, panels, platform, stable, index = physical_checks(phi, globals_, lam, geo, clamps, grid, failing)
    if alive.size and not stable[alive].all():
        # The primary branch was stable wherever it was explored: a continued pose that is not
        # has jumped to another equilibrium on the way. Continue it again in steps 4x smaller.
        retry = np.flatnonzero(~stable[alive])
        rows = alive[retry]
        sub_phi, sub_globals = boundary[0][retry], boundary[1][retry]
        code, iterations, more, sub_tangents = continue_lengths(
            sub_phi, sub_globals, solve_lam[rows], lam[rows], geo[rows], grid, tol, max_iter,
            step=CONTINUATION_STEP / 4)
        redone = rows[code == 0]
        ok = code == 0
        phi[redone], globals_[redone] = sub_phi[ok], sub_globals[ok]
        steps[rows] += more
        nit[rows] += iterations
        if path:
            tangent_phi[redone], tangent_globals[redone] = sub_tangents[0][ok], sub_tangents[1][ok]
        residual[redone] = residuals(phi[redone], globals_[redone], lam[redone], geo[redone], grid)
        again = physical_checks(phi[redone], globals_[redone], lam[redone], geo[redone], clamps[redone], grid,
                                np.ones(redone.size, dtype=bool))
        for target, value in zip((selfc, panels, platform, stable, index), again):
            target[redone] = value
    index[~converged] = -1
    stable &= converged
    if failing.any() or unverified.any():
        status[converged & unverified] = 9
        status[failing & ~stable] = 8
        status[failing & platform] = 7
        status[failing & panels] = 6
        status[failing & selfc] = 5                            # the first failing check names the status
    changes = {}
    if jacobian:
        with np.errstate(all="ignore"):
            sens_phi, sens_globals = _sensitivities(phi, globals_, lam, geo, grid)
            sensitivity = _pose_sensitivity(phi, lam, sens_phi, sens_globals, grid)
            lengths, geometry_jacobian = _physical_jacobians(sensitivity, globals_[:, 0], L_d, geometry[:, 2])
        ok = converged[:, None, None]
        changes["jacobian"] = shaped(np.where(ok, lengths, np.nan), shape)
        changes["geometry_jacobian"] = shaped(np.where(ok, geometry_jacobian, np.nan), shape)
        tangent_phi, tangent_globals = sens_phi[..., :2], sens_globals[..., :2]
    if path or jacobian:
        changes["continuation"] = continuation_data(L_d, lam, tangent_phi, tangent_globals, geometry, converged, shape)
    else:
        # A cold solve's result records the lengths it solved for (so that a warm start from it
        # knows how far it moves), without the derivative (nan: no predictor from it).
        changes["continuation"] = (L_d.reshape(shape), lam.reshape(shape + (2,)),
                                   np.full(shape + phi.shape[1:] + (2,), np.nan), np.full(shape + (3, 2), np.nan),
                                   geometry.reshape(shape + (4,)))
    return forward_result(phi, globals_, lam, L_d, geometry, grid, converged, status, residual, nit, shape, shapes,
                          checks=(selfc, panels, platform, stable, index, checked, steps, primary), extra=changes)


def verified_nodes(n_nodes):
    """Whether the region rule was verified at this number of nodes (15 to 31; else every pose is checked)."""
    return VERIFIED_NODES[0] <= n_nodes <= VERIFIED_NODES[1]


def verified_limit(lam, geo, n_nodes):
    """theta_v L_d per pose (units of L_d): the largest |l_a - l_b| / L_d verified for a cold solve.

    The rule of :func:`flexpanel.equilibrium.reliability.verified_theta` in units of
    U = min(w, L_d), for the shorter elastic length lambda_s / U, with the stiffness ratio
    (geo = (omega, 1, kappa)); with a platform width other than L_d only for panels long
    enough to bridge it (lambda_s >= :func:`min_bridge` (omega)).
    """
    omega, kappa = geo[:, 0], geo[:, 2]
    unit = np.minimum(omega, 1.0)
    lam_short = np.minimum(lam[:, 0], lam[:, 1])
    theta = verified_theta(lam_short / unit, omega, kappa) * unit
    if np.any(omega != 1.0):
        theta = np.where(lam_short >= min_bridge(omega), theta, 0.0)
    return theta


def min_bridge(omega):
    """The shortest elastic length (units of L_d) for which cold solves are verified at platform width omega L_d."""
    gap = np.abs(np.asarray(omega, dtype=float) - 1.0)
    return np.where(gap > 0, np.maximum(MIN_BRIDGE[0] * np.sqrt(gap), MIN_BRIDGE[1] * np.cbrt(gap)), 0.0)


def verified_limit_one(lam_a, lam_b, omega, kappa, n_nodes):
    """:func:`verified_limit` for one pose, in Python floats (the same rule; theta_v in units of L_d)."""
    if not (VERIFIED_WIDTH[0] <= omega <= VERIFIED_WIDTH[1]
            and VERIFIED_STIFFNESS[0] <= kappa <= VERIFIED_STIFFNESS[1]):
        return 0.0
    short = min(lam_a, lam_b)
    if omega != 1.0:
        gap = abs(omega - 1.0)
        if not short >= max(MIN_BRIDGE[0] * math.sqrt(gap), MIN_BRIDGE[1] * gap ** (1.0 / 3.0)):
            return 0.0
    unit = min(omega, 1.0)
    x = short / unit
    for low, high, theta in (VERIFIED_THETA if kappa == 1.0 else VERIFIED_THETA_STIFFNESS):
        if low <= x <= high:
            return theta * unit
    return 0.0


def newton_batch(phi, globals_, lam, geo, grid, tol, max_iter, tangents=None):
    """:func:`newton` on a batch in chunks of 1024 poses (the stacked Jacobians of a chunk stay in cache,
    about 1.5x faster for 10,000 poses); ``tangents`` = (d phi, d globals) arrays to fill, or None.
    Returns status and iterations (M,)."""
    n_poses = lam.shape[0]
    if n_poses == 1:
        return newton_one(phi, globals_, lam, geo, grid, tol, max_iter, tangents)
    if n_poses <= _CHUNK:
        out = newton(phi, globals_, lam, geo, grid, tol, max_iter, tangent=tangents is not None)
        if tangents is not None:
            tangents[0][...], tangents[1][...] = out[2:]
        return out[:2]
    status, nit = np.empty(n_poses, dtype=int), np.empty(n_poses, dtype=int)
    for start in range(0, n_poses, _CHUNK):
        part = slice(start, start + _CHUNK)
        sub_phi, sub_globals = phi[part], globals_[part]
        out = newton(sub_phi, sub_globals, lam[part], geo[part], grid, tol, max_iter, tangent=tangents is not None)
        status[part], nit[part] = out[:2]
        if tangents is not None:
            tangents[0][part], tangents[1][part] = out[2:]
    return status, nit


def residual_limit(grid):
    """The largest equation residual of a converged state (see RESIDUAL_LIMIT and ROUNDOFF_FACTOR)."""
    return max(RESIDUAL_LIMIT, ROUNDOFF_FACTOR * float(np.abs(grid.D2).max()))


def residuals(phi, globals_, lam, geo, grid):
    """Largest absolute equation residual per pose (M,), nan where not finite (dense for one pose)."""
    with np.errstate(all="ignore"):
        if lam.shape[0] == 1:
            model = dense_model(grid)
            value = model.residual(model.state(phi[0], *globals_[0].tolist()), float(lam[0, 0]), float(lam[0, 1]),
                                   float(geo[0, 0]), float(geo[0, 2]))
            residual = np.array([value])
        else:
            F, G = collocation_equations(phi, globals_, lam, geo, grid, with_jacobian=False)
            residual = np.maximum(np.abs(F).max(axis=(1, 2)), np.abs(G).max(axis=1))
    return np.where(np.isfinite(residual), residual, np.nan)


def newton_one(phi, globals_, lam, geo, grid, tol, max_iter, tangents=None):
    """:func:`newton` for one pose on the dense single-pose model (:class:`DenseModel`): the same
    iteration and convergence test, one LAPACK solve per iteration (numpy's cost per call,
    not arithmetic, dominates a single pose). ``phi`` (1, 2, n) and ``globals_`` (1, 3) are
    updated in place; ``tangents`` as in :func:`newton_batch`. Returns status and iterations (1,)."""
    model = dense_model(grid)
    m = model.m
    u = model.state(phi[0], *globals_[0].tolist())
    lam_a, lam_b = lam[0].tolist()
    omega, kappa = float(geo[0, 0]), float(geo[0, 2])
    previous = math.inf
    floor = max(tol, 1e-14)
    status = 1
    for iteration in range(1, max_iter + 1):
        step_u, tangent = model.newton_step(u, lam_a, lam_b, omega, kappa)
        u = u + step_u
        step = float(np.abs(step_u).max())
        if not max(step, float(np.abs(u[2 * m:]).max())) < RUNAWAY:   # nan counts as runaway
            status = 2
            break
        # Error left ~ C step^2 with C = max(1, step / previous^2) (1 at the first step).
        left = max(step * step, step**3 / (previous * previous))
        if (step <= 0.5 * previous and left <= tol) or step <= floor:
            status = 0
            break
        previous = step
    phi[0] = model.angles(u)
    globals_[0] = u[2 * m:]
    if tangents is not None:
        tangents[0][0, :, 0] = 0.0
        tangents[0][0, :, 1:-1] = tangent[:2 * m].reshape(2, m, 2)
        tangents[0][0, :, -1] = -tangent[2 * m]
        tangents[1][0] = tangent[2 * m:]
    return np.array([status]), np.array([iteration])


def continue_lengths(phi, globals_, lam_start, lam_end, geo, grid, tol, max_iter, step=CONTINUATION_STEP):
    """Continuation of converged states from ``lam_start`` to ``lam_end`` (M, 2), all poses of the batch together.

    Equal steps of at most ``step`` x min(w, L_d) in the changing length, each
    a warm-started Newton solve from the previous state (with the first-order predictor
    where the step is at most L_d / 4 and the derivative is known, as a warm start of
    :func:`forward_kinematics` does). A pose whose step fails retries with half the step,
    at most MAX_HALVINGS times, and then gets status 4. ``phi`` and ``globals_`` are updated
    in place. Returns status (M,), Newton iterations (M,), solves spent (M,) and the
    derivatives (d phi, d globals) of the last accepted step (nan where none).
    """
    n_poses = lam_start.shape[0]
    span = lam_end - lam_start
    unit = np.minimum(geo[:, 0], 1.0)
    distance = np.abs(span).max(axis=1)
    increment = 1.0 / np.maximum(np.ceil(distance / (step * unit) - 1e-9), 1.0)
    done = np.zeros(n_poses)
    halvings = np.zeros(n_poses, dtype=int)
    alive = np.ones(n_poses, dtype=bool)
    current = lam_start.copy()
    steps, nit = np.zeros(n_poses, dtype=int), np.zeros(n_poses, dtype=int)
    tangent_phi = np.full(phi.shape + (2,), np.nan)
    tangent_globals = np.full((n_poses, 3, 2), np.nan)
    limit = residual_limit(grid)
    while True:
        active = np.flatnonzero(alive & (done < 1 - 1e-12))
        if active.size == 0:
            break
        target = np.minimum(done[active] + increment[active], 1.0)
        lam = lam_start[active] + target[:, None] * span[active]
        trial_phi, trial_globals = phi[active], globals_[active]
        change = lam - current[active]
        predict = (np.abs(change).max(axis=1) <= 0.25) & np.isfinite(tangent_globals[active]).all(axis=(1, 2))
        if predict.any():
            chosen = active[predict]
            trial_phi[predict] += (tangent_phi[chosen] @ change[predict, None, :, None])[..., 0]
            trial_globals[predict] += (tangent_globals[chosen] @ change[predict, :, None])[..., 0]
            trial_phi[..., 0] = 0.0
            trial_phi[..., -1] = -trial_globals[:, :1]
        sub = (np.empty(trial_phi.shape + (2,)), np.empty((active.size, 3, 2)))
        code, iterations = newton_batch(trial_phi, trial_globals, lam, geo[active], grid, tol, max_iter, sub)
        ok = (code == 0) & (residuals(trial_phi, trial_globals, lam, geo[active], grid) <= limit)
        steps[active] += 1
        nit[active] += iterations
        accepted = active[ok]
        phi[accepted], globals_[accepted] = trial_phi[ok], trial_globals[ok]
        tangent_phi[accepted], tangent_globals[accepted] = sub[0][ok], sub[1][ok]
        current[accepted] = lam[ok]
        done[accepted] = target[ok]
        failed = active[~ok]
        halvings[failed] += 1
        increment[failed] /= 2
        alive[failed[halvings[failed] > MAX_HALVINGS]] = False
    return np.where(alive, 0, 4), nit, steps, (tangent_phi, tangent_globals)


def physical_checks(phi, globals_, lam, geo, clamps, grid, rows):
    """Contact and stability of the poses ``rows`` (M,) bool; the others pass by default.

    Returns (self contact, panel contact, platform contact, stable, stability index),
    (M,) arrays; the index is 0 for poses not checked (verified region) and -1 where the
    iteration failed.
    """
    n_poses = lam.shape[0]
    if n_poses == 1:
        if not rows[0]:
            false = np.zeros(1, dtype=bool)
            return false, false.copy(), false.copy(), ~false, np.zeros(1, dtype=int)
        selfc, panels, platform, _ = contact_flags(phi, lam, clamps, grid)
        index = stability_index(phi, globals_, lam, geo, grid)[0]
        return selfc, panels, platform, index == 0, index
    selfc, panels, platform = (np.zeros(n_poses, dtype=bool) for _ in range(3))
    index = np.zeros(n_poses, dtype=int)
    where = np.flatnonzero(rows)
    if where.size:
        selfc[where], panels[where], platform[where], _ = contact_flags(phi[where], lam[where], clamps[where], grid)
        index[where] = stability_index(phi[where], globals_[where], lam[where], geo[where], grid)[0]
    return selfc, panels, platform, index == 0, index


def continuation_data(L_d, lam, tangent_phi, tangent_globals, geometry, success, shape):
    """The warm-start data of a ForwardResult: L_d, lam, d phi/d lam, d globals/d lam, geometry (nan where failed)."""
    ok = success[:, None, None]
    return (
        L_d.reshape(shape), lam.reshape(shape + (2,)),
        np.where(ok[..., None], tangent_phi, np.nan).reshape(shape + tangent_phi.shape[1:]),
        np.where(ok, tangent_globals, np.nan).reshape(shape + (3, 2)),
        geometry.reshape(shape + (4,)),
    )


def forward_result(phi, globals_, lam, L_d, geometry, grid, converged, status, residual, nit, shape, shapes,
                   checks=None, extra=None):
    """Turn the dimensionless solution into a ForwardResult in mm, nan where it did not converge.

    ``checks`` = (self contact, panel contact, platform contact, stable, stability index,
    checked, continuation steps, primary), (M,) arrays, or None (the fields are then None);
    ``extra``: further fields (continuation, jacobian, ...) by name.
    """
    success = status == 0
    if not converged.all():
        phi = np.where(converged[:, None, None], phi, np.nan)
        globals_ = np.where(converged[:, None], globals_, np.nan)
    base, tip = geometry[:, 1], geometry[:, 2]
    clamped = bool(np.any(base) or np.any(tip))
    length = lam * L_d[:, None]                               # elastic lengths (l_a, l_b) in mm
    tips = np.empty(lam.shape + (2,))                         # (pose, panel, x/z)
    tips[..., 0] = length * (np.cos(phi) @ grid.weights)
    tips[..., 1] = length * (np.sin(phi) @ grid.weights) + _BASE_Z * L_d[:, None]
    if clamped:
        end = -phi[:, 0, -1]                                   # beta: the clamps' direction is -beta
        tips[..., 0] += (base + tip * np.cos(end))[:, None]
        tips[..., 1] -= (tip * np.sin(end))[:, None]
    A, B = tips[:, 0], tips[:, 1]
    x_M, z_M = (A[:, 0] + B[:, 0]) / 2, (A[:, 1] + B[:, 1]) / 2           # Eq 9
    beta = np.arctan2(A[:, 0] - B[:, 0], A[:, 1] - B[:, 1])             # Eq 10
    moments = (phi @ grid.D[-1]) / length                     # phi'(l) = phi_sigma(1) / l
    force = globals_[:, 1:] / L_d[:, None] ** 2

    shape_A = shape_B = None
    if shapes:
        n_points = _SHAPE_POINTS if shapes is True else int(shapes)
        shape_A, shape_B = (
            _panel_shape(phi[:, panel], length[:, panel], _BASE_Z[panel] * L_d, base, tip, grid, n_points, shape,
                         clamped)
            for panel in range(2)
        )

    message = batch_message(status, STATUS_MESSAGES)
    return ForwardResult(
        x_M=shaped(x_M, shape),
        z_M=shaped(z_M, shape),
        beta=shaped(beta, shape),
        success=shaped(success, shape),
        status=shaped(status, shape),
        message=message,
        residual=shaped(residual, shape),
        nit=shaped(nit, shape),
        force=shaped(force, shape),
        moment_A=shaped(moments[:, 0], shape),
        moment_B=shaped(moments[:, 1], shape),
        A=shaped(A, shape),
        B=shaped(B, shape),
        shape_A=shape_A,
        shape_B=shape_B,
        phi_nodes=shaped(phi, shape),
        converged=shaped(converged, shape),
        **({} if checks is None else dict(zip(_CHECK_FIELDS, (shaped(value, shape) for value in checks)))),
        **({} if extra is None else extra),
    )


#: The ForwardResult fields of :func:`forward_result`'s ``checks``, in order.
_CHECK_FIELDS = ("self_contact", "panel_contact", "platform_contact", "stable", "stability_index", "checked",
                 "continuation_steps", "primary")


def _panel_shape(phi, elastic, base_z, base, tip, grid, n_points, shape, clamped):
    """One panel's curve at ``n_points`` points uniform in arc length over its whole length (clamps included).

    phi (M, n) on the elastic part of length ``elastic`` (M,), mm; the base clamp (length
    ``base``) runs along +X from (0, base_z), the platform clamp (``tip``) along -beta.
    """
    sigma = np.linspace(0.0, 1.0, n_points)
    if not clamped:
        cumulative, interpolation = grid.cumulative(sigma), grid.interpolation(sigma)
        L = elastic[:, None]
        return PanelShape(
            s=shaped(L * sigma, shape),
            x=shaped(L * (np.cos(phi) @ cumulative.T), shape),
            z=shaped(L * (np.sin(phi) @ cumulative.T) + base_z[:, None], shape),
            phi=shaped(phi @ interpolation.T, shape),
        )
    total = (elastic + base + tip)[:, None]
    s = total * sigma                                          # (M, n_points)
    local = np.clip((s - base[:, None]) / elastic[:, None], 0.0, 1.0)   # sigma on the elastic part
    beyond = np.maximum(s - (base + elastic)[:, None], 0.0)    # along the platform clamp
    to_coefficients = grid._coefficients().T
    t = 2 * local - 1

    def evaluate(values, integrate):
        coefficients = (values @ to_coefficients).T            # (n, M): Chebyshev coefficients in t
        if integrate:
            coefficients = chebyshev.chebint(coefficients, lbnd=-1, axis=0) / 2
        return chebyshev.chebval(t, coefficients[:, :, None], tensor=False)

    end = -phi[:, -1:]                                         # beta
    return PanelShape(
        s=shaped(s, shape),
        x=shaped(np.minimum(s, base[:, None]) + elastic[:, None] * evaluate(np.cos(phi), True) + beyond * np.cos(end),
                  shape),
        z=shaped(base_z[:, None] + elastic[:, None] * evaluate(np.sin(phi), True) - beyond * np.sin(end), shape),
        phi=shaped(evaluate(phi, False), shape),
    )


def batch_message(status, messages):
    """One message for a batch of per-pose status codes (0 = success), counting each kind of failure.

    Shared by the forward model and the numerical IK, whose results carry a status array.

    >>> print(batch_message(np.array([0, 2, 2, 1]), {0: "converged", 1: "out of iterations: ...", 2: "diverged: ..."}))
    3 of 4 poses failed (1 out of iterations; 2 diverged); see status
    """
    failed = status != 0
    if not failed.any():
        return messages[0]
    if status.size == 1:
        return messages[int(status.flat[0])]
    kinds = "; ".join(
        f"{int((status == code).sum())} {messages[code].split(':')[0]}" for code in sorted(set(status[failed].tolist()))
    )
    return f"{int(failed.sum())} of {status.size} poses failed ({kinds}); see status"


def shaped(values, shape):
    """Reshape a flat batch (with trailing axes) to the input shape; 0-d becomes a scalar."""
    out = values.reshape(shape + values.shape[1:])
    return out[()] if out.ndim == 0 else out
