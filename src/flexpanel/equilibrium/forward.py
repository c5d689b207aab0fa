"""Forward kinematics: the static equilibrium of the two panels and the platform (Section 2).

The model of the paper's Section 2 (Eqs 1-10), solved as one boundary-value problem rather
than through the paper's elliptic-integral optimisation:

- Frame of Figure 2 and Table 1: X along the undeformed panels, Z up. Panel A (length
  L_a) leaves its rollers at C = (0, 0), panel B (length L_b) at D = (0, -L_d), both
  horizontally: the tangent angle phi(s), measured from +X counter-clockwise, is 0 at
  s = 0 (the rollers clamp the panels).
- Each panel is an elastica (Eq 1, here with a general end force, not only along X_1):
  phi'' = p_x sin(phi) - p_z cos(phi) for panel A, where p is the force the platform
  applies on A's tip per unit EI, and the same with -p for panel B
  (:mod:`flexpanel.equilibrium.elastica`). Both panels have the same EI, which cancels.
- The platform AB is rigid, |AB| = L_d, and both panel ends are clamped perpendicular
  to it: phi_A(L_a) = phi_B(L_b) = -beta and A - B = L_d (sin beta, cos beta) (Eq 10).
- The platform carries no load: the forces balance by construction (+p and -p), and
  the moments give phi_A'(L_a) + phi_B'(L_b) + (A - B) x p = 0.

With L_a > L_b the robot bends toward -Z with beta > 0, as in Table 1. The robot's
geometry beyond the paper's (platform width, clamps, stiffness ratio) is one
:class:`flexpanel.Geometry`; its docstring says how each parameter enters.

The equations, their Newton step and their exact derivatives are those of
:mod:`flexpanel.equilibrium.solver` (Chebyshev-Lobatto collocation, Newton's method with
the panels' blocks eliminated, over a batch axis). ``success`` means the physical pose:
on the primary branch (:mod:`.branches`), contact-free (:mod:`.contact`) and stable
(:mod:`.stability`). How the rules that decide it were verified: docs/verification.md.

Internal API (for :mod:`.numerical_ik` and :mod:`.calibration`): :func:`solve` (the forward
model on checked inputs), :func:`initial_state`, :func:`forward_result`,
:func:`continuation_data`, :func:`as_batch`, :func:`batch_message`, :func:`shaped`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.polynomial import chebyshev

from .._checks import choice, count, flag, positive_scalar
from .branches import CONTINUATION_STEP, continue_lengths, verified_limit, verified_nodes
from .collocation import chebyshev_grid
from .contact import contact_flags
from .geometry import GEOMETRY_PARAMETERS, ModelInputs, as_geometry, model_inputs
from .solver import (BASE_Z, RESIDUAL_LIMIT, constant_curvature, newton_states, panel_sums, physical_jacobians, residual_limit,
                     residuals, sensitivities, state_parts)
from .stability import stability_index

__all__ = [
    "forward_kinematics", "ForwardResult", "PanelShape", "DEFAULT_NODES", "STATUS_MESSAGES", "CONVERGED_STATUS",
    "solve", "newton_tol", "initial_state", "forward_result", "continuation_data", "as_batch", "batch_message", "shaped",
]

#: Collocation nodes per panel (the pose converged to about 2e-11 mm over Table 1's inputs; docs/verification.md).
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
_SHAPE_POINTS = 101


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
        (:func:`flexpanel.equilibrium.contact.contact`).
    stable : ndarray of bool
        The second variation of the energy is positive definite on the constraints
        (:func:`flexpanel.equilibrium.stability.stability`).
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


def forward_kinematics(
    L_a, L_b, *, L_d, geometry=None, n_nodes=DEFAULT_NODES, initial=None, shapes=False, tol=1e-12, max_iter=30,
    jacobian=False, branch="primary", check="auto",
):
    """The platform pose (x_M, z_M, beta) for given panel lengths: Eqs 1–10 as an equilibrium.

    Solves the static equilibrium of the two elastic panels clamped at their rollers and
    to the rigid platform (see the module docstring): each panel obeys Eq 1 with the force
    the platform applies on it, the platform's width closes the loop (Eq 10), and the
    platform's moments balance. EI cancels, so the pose depends on the lengths alone (and
    on the ratio of the panels' stiffnesses, if they differ).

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
        A previous solution to start Newton's method from (its poses must broadcast to the
        inputs); otherwise the constant-curvature guess: both panels bent uniformly by
        (l_a - l_b) / L_d (elastic lengths), with the force that balances their end
        moments. A warm-started result also carries the derivative of the solution with
        respect to the lengths, so that along a path of warm starts each start is
        predicted to first order from the previous one (where the geometry is the same).
    shapes : bool or int
        Also return the panel curves, at 101 points per panel (or this many points).
    tol : float
        A pose has converged when the error left after the last Newton update, estimated
        from the quadratic convergence, is below ``tol`` (dimensionless: radians, and
        lengths in units of L_d; 1e-12 is 2e-10 mm for L_d = 210 mm); at most 1e-8, the
        residual a converged pose is checked against.
    max_iter : int
        Newton iterations at most.
    jacobian : bool
        Also return the exact sensitivities of the pose: ``jacobian``,
        d(x_M, z_M, beta)/d(L_a, L_b), shape (..., 3, 2), and ``geometry_jacobian``,
        d(x_M, z_M, beta)/d(geometry parameters), shape (..., 3, 4) (order in
        ``geometry_parameters``), by the implicit-function theorem on the converged
        equations (one more evaluation of their Jacobian, no finite differences).
    branch : {"primary", "nearest"}
        For cold solves (no ``initial``, or its failed poses): "primary" (default) solves
        inside the verified region cold and beyond it by continuation from the region's
        boundary (Notes); "nearest" is the plain Newton iteration from the
        constant-curvature start, whatever equilibrium it converges to (beyond the
        verified region it is reported as status 9, never as a success). A warm start
        follows the caller's path: its branch is the previous solution's.
    check : {"auto", "always"}
        "auto" (default) computes contact and stability for every pose except cold solves
        inside the verified region (where the verification found the primary branch
        contact-free and stable); "always" for every pose.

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
        (1e-3 to 1e3 L_d) or L_d beyond [1e-100, 1e100] mm (where the outputs overflow or
        underflow), naming it and its value; for ``tol`` not in (0, 1e-8]; or for an
        ``initial`` that does not fit.
    TypeError
        For a ``geometry`` that is not a :class:`flexpanel.Geometry`.

    Notes
    -----
    ``success`` is True only for a converged, contact-free, stable pose on the primary
    branch (:data:`STATUS_MESSAGES`: 1-4 did not converge and have nan pose values; 5-9
    converged to a pose that is not physical or not verified, whose values are kept); the
    other poses of a batch are unaffected.

    The equations have more than one solution once the panels differ much in length, and
    Newton's method from the constant-curvature start converges to whichever attracts it.
    A cold solve lands on the primary branch inside the verified region
    |l_a - l_b| <= theta_v(lambda_s) min(w, L_d) (:func:`flexpanel.equilibrium.branches.verified_theta`;
    for the paper's robot |L_a - L_b| <= 420 mm for min(L) >= 21 mm, so the paper's range
    is always solved cold). Beyond it the primary branch is reached by continuation: a
    cold solve at the region's boundary, then the longer panel grown to its length in
    steps of at most 0.5 min(w, L_d) (a failed step halved up to 3 times, then status 4;
    a continued pose that comes out unstable continued again in steps 4x smaller). A warm
    start is the caller's path and is not moved to the primary branch; its result is
    checked, except where it follows a primary-branch pose by at most L_d / 4 inside the
    region. A warm start that does not converge (say, from a solution far away, where
    Newton's method may diverge) falls back to the cold solve, as if without ``initial``. The sweeps behind these rules: docs/verification.md.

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
    newton_tol(tol)
    count("max_iter", max_iter, 1)
    flag("jacobian", jacobian)
    branch = choice("branch", branch, ("primary", "nearest"))
    check = choice("check", check, ("auto", "always"))
    if not isinstance(shapes, (bool, np.bool_)):
        count("shapes", shapes, 2)
    grid = chebyshev_grid(n_nodes)
    inputs = model_inputs(L_a, L_b, L_d, as_geometry(geometry))
    return solve(inputs, grid, initial=initial, shapes=shapes, tol=tol, max_iter=max_iter, jacobian=jacobian,
                 branch=branch, check=check)


def newton_tol(tol):
    """``tol`` checked: a number in (0, :data:`.solver.RESIDUAL_LIMIT`].

    A Newton iteration stopped at an error estimate above the residual check's limit (1e-8)
    leaves equations that fail that check: easy poses would come out "not converged" (status 3).
    """
    tol = positive_scalar("tol", tol)
    if tol > RESIDUAL_LIMIT:
        raise ValueError(f"tol must be <= {RESIDUAL_LIMIT:g} (the residual a converged pose is checked against); "
                         f"got tol = {tol!r}")
    return tol


def solve(inputs, grid, *, initial=None, shapes=False, tol=1e-12, max_iter=30, jacobian=False, branch="primary",
          check="auto"):
    """:func:`forward_kinematics` on checked inputs: the forward model's internal entry.

    ``inputs`` is a :class:`flexpanel.equilibrium.geometry.ModelInputs` (from
    :func:`flexpanel.equilibrium.geometry.model_inputs`), ``grid`` the collocation grid; the
    options as for :func:`forward_kinematics`, already checked. Returns the ForwardResult.
    """
    shape, L_d, lam, geo, geometry = inputs
    n_poses = lam.shape[0]
    # A warm-started solve is taken to be a step along a path: it also returns the
    # solution's derivative with respect to the lengths, for the next step's predictor
    # (with ``jacobian`` the exact one at the solution replaces it below).
    path = initial is not None and not jacobian
    state, cold, tracked = initial_state(inputs, grid, initial)
    phi, globals_ = state_parts(state)
    tangents = (np.empty(phi.shape + (2,)), np.empty((n_poses, 3, 2))) if path else None     # newton fills them
    # Cold poses: the region rule, and continuation beyond it (branch="primary"). Warm poses that
    # follow a primary-branch pose (tracked) stay on it; inside the region they are not checked.
    limit = verified_limit(lam, geo)
    inside = np.abs(lam[:, 0] - lam[:, 1]) <= limit * (1 + 1e-12)
    beyond = cold & ~inside
    primary = (cold | tracked) if branch == "primary" else ((cold & inside) | tracked)
    checked = ~(primary & inside)
    unverified = beyond if branch == "nearest" else None
    continued = np.flatnonzero(beyond) if branch == "primary" and beyond.any() else np.zeros(0, dtype=int)
    solve_lam = _boundary_starts(phi, globals_, lam, geo, grid, continued, limit)
    # The residuals of the states reached (those continued, solved first at the region's boundary, again below).
    status, nit, residual, sums = newton_states(state, solve_lam, geo, grid, tol, max_iter, tangents, True)
    steps = np.zeros(n_poses, dtype=int)
    alive = continued
    if continued.size:
        alive = continued[status[continued] == 0]
        boundary = phi[alive], globals_[alive]                 # copies: the start of a refined retry
        if alive.size:
            _continue(phi, globals_, solve_lam, lam, geo, grid, tol, max_iter, alive, boundary, CONTINUATION_STEP,
                      status, nit, steps, tangents)
        residual[continued], sums[continued] = residuals(phi[continued], globals_[continued], lam[continued],
                                                         geo[continued], grid, with_sums=True)
    if check == "always" or not verified_nodes(grid.n_nodes):
        checked[:] = True
    stalled = ~(residual <= residual_limit(grid))
    if stalled.any():
        status[(status == 0) & stalled] = 3
    converged = status == 0
    primary &= converged
    failing = converged & checked
    checks = physical_checks(phi, globals_, lam, geo, geometry[:, 1:3] / L_d[:, None], grid, failing)
    if alive.size and not checks[3][alive].all():
        _retry_unstable(phi, globals_, inputs, solve_lam, grid, tol, max_iter, alive, boundary, checks, nit, steps,
                        tangents, residual, sums)
    selfc, panels, platform, stable, index = checks
    if not converged.all():
        index[~converged] = -1
        stable &= converged
    if failing.any() or (unverified is not None and unverified.any()):
        if unverified is not None:
            status[converged & unverified] = 9
        status[failing & ~stable] = 8
        status[failing & platform] = 7
        status[failing & panels] = 6
        status[failing & selfc] = 5                            # the first failing check names the status
    extra = _derivatives(phi, globals_, inputs, grid, converged, jacobian, tangents)
    result = forward_result(phi, globals_, lam, L_d, geometry, grid, converged, status, residual, nit, shape, shapes,
                            checks=(selfc, panels, platform, stable, index, checked, steps, primary), extra=extra,
                            sums=sums)
    retry = ~(cold | converged)                                # warm starts that did not converge
    if retry.any():
        result = _cold_retry(result, inputs, grid, np.flatnonzero(retry), nit,
                             dict(shapes=shapes, tol=tol, max_iter=max_iter, jacobian=jacobian, branch=branch,
                                  check=check))
    return result


def _cold_retry(result, inputs, grid, rows, nit, options):
    """``result`` with the poses ``rows`` solved again cold (the region rule, continuation beyond it).

    A warm start is taken as the caller's path, whatever the rule of :func:`initial_state`
    says of it; one that did not converge (from a previous solution far away, Newton's method
    may diverge where the cold solve converges) falls back to what a cold solve gives there.
    Their iterations count both attempts.
    """
    shape, L_d, lam, geo, geometry = inputs
    cold = solve(ModelInputs((rows.size,), L_d[rows], lam[rows], geo[rows], geometry[rows]), grid, **options)
    n_poses = lam.shape[0]

    def merged(value, again):
        if value is None or isinstance(value, str):
            return value
        if isinstance(value, tuple):
            return tuple(merged(part, other) for part, other in zip(value, again))
        if isinstance(value, PanelShape):
            return PanelShape(*(merged(getattr(value, name), getattr(again, name)) for name in ("s", "x", "z", "phi")))
        flat = np.array(value).reshape((n_poses,) + np.shape(value)[len(shape):])
        flat[rows] = np.reshape(again, (rows.size,) + flat.shape[1:])
        return shaped(flat, shape)

    changes = {name: merged(getattr(result, name), getattr(cold, name)) for name in _MERGED_FIELDS}
    changes["nit"] = shaped(nit + np.bincount(rows, np.ravel(cold.nit), n_poses).astype(int), shape)
    changes["message"] = batch_message(np.reshape(changes["status"], n_poses), STATUS_MESSAGES)
    return replace(result, **changes)


def _retry_unstable(phi, globals_, inputs, solve_lam, grid, tol, max_iter, alive, boundary, checks, nit, steps,
                    tangents, residual, sums):
    """Continued poses that came out unstable, continued again from the boundary in steps 4x smaller.

    The primary branch was stable wherever it was explored: a continued pose that is not has
    jumped to another equilibrium on the way. Updates the states, checks and residuals in place.
    """
    _, L_d, lam, geo, geometry = inputs
    clamps = geometry[:, 1:3] / L_d[:, None]
    retry = np.flatnonzero(~checks[3][alive])
    rows = alive[retry]
    redone = _continue(phi, globals_, solve_lam, lam, geo, grid, tol, max_iter, rows,
                       (boundary[0][retry], boundary[1][retry]), CONTINUATION_STEP / 4, None, nit, steps, tangents)
    residual[redone], sums[redone] = residuals(phi[redone], globals_[redone], lam[redone], geo[redone], grid, True)
    again = physical_checks(phi[redone], globals_[redone], lam[redone], geo[redone], clamps[redone], grid,
                            np.ones(redone.size, dtype=bool))
    for target, value in zip(checks, again):
        target[redone] = value


def _boundary_starts(phi, globals_, lam, geo, grid, continued, limit):
    """The lengths a batch is first solved at: its own, but for the poses ``continued`` beyond the verified region.

    Those start cold at the region's boundary (the shorter panel as given, the longer one
    theta_v L_d longer), their constant-curvature state written into ``phi``, ``globals_``.
    """
    if continued.size == 0:
        return lam
    start_lam = lam[continued].copy()
    boundary = start_lam.min(axis=1) + limit[continued]
    longer_a = lam[continued, 0] - lam[continued, 1] > 0
    start_lam[longer_a, 0] = boundary[longer_a]
    start_lam[~longer_a, 1] = boundary[~longer_a]
    phi[continued], globals_[continued] = constant_curvature(start_lam, geo[continued], grid)
    solve_lam = lam.copy()
    solve_lam[continued] = start_lam
    return solve_lam


def _continue(phi, globals_, start_lam, lam, geo, grid, tol, max_iter, rows, start, step, status, nit, steps,
              tangents):
    """Continue the poses ``rows`` from ``start`` (their states at ``start_lam``) to ``lam`` in steps of ``step``.

    Writes the states, iterations, steps (and, with ``tangents``, the derivatives) of the
    poses in place; with ``status`` their status too (every pose), else only those that
    converged are written. Returns the rows written.
    """
    sub_phi, sub_globals = start[0].copy(), start[1].copy()
    code, iterations, more, sub_tangents = continue_lengths(sub_phi, sub_globals, start_lam[rows], lam[rows], geo[rows],
                                                            grid, tol, max_iter, step=step)
    steps[rows] += more
    nit[rows] += iterations
    ok = np.ones(rows.size, dtype=bool) if status is not None else code == 0
    written = rows[ok]
    phi[written], globals_[written] = sub_phi[ok], sub_globals[ok]
    if status is not None:
        status[rows] = code
    if tangents is not None:
        tangents[0][written], tangents[1][written] = sub_tangents[0][ok], sub_tangents[1][ok]
    return written


def _derivatives(phi, globals_, inputs, grid, converged, jacobian, tangents):
    """The ForwardResult's ``continuation`` and, with ``jacobian``, its exact Jacobians (nan where not converged)."""
    shape, L_d, lam, geo, geometry = inputs
    extra = {}
    if jacobian:
        with np.errstate(all="ignore"):
            sens_phi, sens_globals = sensitivities(phi, globals_, lam, geo, grid)
            lengths, geometry_jacobian = physical_jacobians(phi, lam, sens_phi, sens_globals, L_d, geometry[:, 2], grid)
        ok = converged[:, None, None]
        extra["jacobian"] = shaped(np.where(ok, lengths, np.nan), shape)
        extra["geometry_jacobian"] = shaped(np.where(ok, geometry_jacobian, np.nan), shape)
        tangents = sens_phi[..., :2], sens_globals[..., :2]
    if tangents is not None:
        extra["continuation"] = continuation_data(L_d, lam, tangents[0], tangents[1], geometry, converged, shape)
    else:
        # A cold solve's result records the lengths it solved for (so that a warm start from it
        # knows how far it moves), without the derivative (nan: no predictor from it).
        extra["continuation"] = (shaped(L_d, shape), shaped(lam, shape), np.full(shape + phi.shape[1:] + (2,), np.nan),
                                 np.full(shape + (3, 2), np.nan), shaped(geometry, shape))
    return extra


def initial_state(inputs, grid, initial):
    """Constant-curvature guess, or the state of a previous result (warm start), for a batch of :class:`ModelInputs`.

    Returns the states (M, 2 n + 3) (:mod:`.solver`), the mask (M,) bool of poses that start cold (all
    without ``initial``; with it, its failed poses, nan) and the mask of poses that follow a
    primary-branch pose of ``initial`` (``primary``) by at most a quarter of L_d in the
    lengths, with the same L_d and geometry. The tip angle of a previous state is its own
    (unwrapped, -phi at the tips), not the result's ``beta`` (wrapped by arctan2).
    """
    shape, L_d, lam, geo, geometry = inputs
    n_poses = lam.shape[0]
    state = np.empty((n_poses, 2 * grid.n_nodes + 3))
    phi, globals_ = state_parts(state)
    if initial is None:
        constant_curvature(lam, geo, grid, out=(phi, globals_))
        return state, np.ones(n_poses, dtype=bool), np.zeros(n_poses, dtype=bool)
    if not isinstance(initial, ForwardResult):
        raise ValueError(f"initial must be a ForwardResult, got initial={type(initial).__name__}")
    previous = np.asarray(initial.phi_nodes, dtype=float)
    n_previous = previous.shape[-1]
    if n_previous != grid.n_nodes:
        previous = previous @ chebyshev_grid(n_previous).interpolation(grid.nodes).T
    try:
        phi[...] = as_batch(previous, shape, 2)
        force = as_batch(initial.force, shape, 1)
    except ValueError:
        raise ValueError(
            f"initial has pose shape {np.shape(initial.beta)}, which does not broadcast to the "
            f"input shape {shape}"
        ) from None
    np.negative(phi[:, 0, -1], out=globals_[:, 0])
    np.multiply(force, (L_d * L_d)[:, None], out=globals_[:, 1:])     # to units of EI_A / L_d^2
    near = None
    if initial.continuation is not None and n_previous == grid.n_nodes:
        near = _predict(phi, globals_, lam, L_d, geometry, initial.continuation, shape)
    unusable = ~(np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(globals_).all(axis=1))
    if unusable.any():
        cold_phi, cold_globals = constant_curvature(lam[unusable], geo[unusable], grid)
        phi[unusable], globals_[unusable] = cold_phi, cold_globals
    # The boundary conditions hold exactly in every iterate.
    phi[..., 0] = 0.0
    phi[..., -1] = -globals_[:, :1]
    if near is None or initial.primary is None:
        return state, unusable, np.zeros(n_poses, dtype=bool)
    tracked = near & ~unusable
    tracked &= as_batch(np.asarray(initial.primary, dtype=bool), shape, 0)
    return state, unusable, tracked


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
    near = (_max(np.abs(change), axis=1) <= 0.25) & (previous_L_d == L_d)
    near &= _all(previous_geometry == geometry, axis=1)
    usable = near & _all(np.isfinite(d_globals).reshape(lam.shape[0], 6), axis=1)
    usable &= _all(np.isfinite(d_phi).reshape(lam.shape[0], math.prod(d_phi.shape[1:])), axis=1)
    if usable.all():
        phi += (d_phi @ change[:, None, :, None])[..., 0]
        globals_ += (d_globals @ change[:, :, None])[..., 0]
    elif usable.any():
        phi[usable] += (d_phi[usable] @ change[usable, None, :, None])[..., 0]
        globals_[usable] += (d_globals[usable] @ change[usable, :, None])[..., 0]
    return near


# numpy's reductions called directly: the ndarray methods add a Python layer, which a batch of one feels.
_max, _all = np.maximum.reduce, np.logical_and.reduce


def physical_checks(phi, globals_, lam, geo, clamps, grid, rows):
    """Contact and stability of the poses ``rows`` (M,) bool; the others pass by default.

    Returns (self contact, panel contact, platform contact, stable, stability index),
    (M,) arrays; the index is 0 for poses not checked (verified region) and -1 where the
    iteration failed.
    """
    n_poses = lam.shape[0]
    selfc, panels, platform = (np.zeros(n_poses, dtype=bool) for _ in range(3))
    index = np.zeros(n_poses, dtype=int)
    if not rows.any():
        return selfc, panels, platform, np.ones(n_poses, dtype=bool), index
    where = np.flatnonzero(rows)
    selfc[where], panels[where], platform[where], _ = contact_flags(phi[where], lam[where], clamps[where], grid)
    index[where] = stability_index(phi[where], globals_[where], lam[where], geo[where], grid)[0]
    return selfc, panels, platform, index == 0, index


def continuation_data(L_d, lam, tangent_phi, tangent_globals, geometry, success, shape):
    """The warm-start data of a ForwardResult: L_d, lam, d phi/d lam, d globals/d lam, geometry (nan where failed)."""
    if not success.all():
        ok = success[:, None, None]
        tangent_phi, tangent_globals = np.where(ok[..., None], tangent_phi, np.nan), np.where(ok, tangent_globals, np.nan)
    return (shaped(L_d, shape), shaped(lam, shape), shaped(tangent_phi, shape), shaped(tangent_globals, shape),
            shaped(geometry, shape))


def forward_result(phi, globals_, lam, L_d, geometry, grid, converged, status, residual, nit, shape, shapes,
                   checks=None, extra=None, sums=None):
    """Turn the dimensionless solution into a ForwardResult in mm, nan where it did not converge.

    ``checks`` = (self contact, panel contact, platform contact, stable, stability index,
    checked, continuation steps, primary), (M,) arrays, or None (the fields are then None);
    ``extra``: further fields (continuation, jacobian, ...) by name; ``sums`` the state's
    :func:`.solver.panel_sums` if known.
    """
    success = status == 0
    if sums is None:
        sums = panel_sums(phi, grid)
    if not converged.all():
        phi = np.where(converged[:, None, None], phi, np.nan)
        globals_ = np.where(converged[:, None], globals_, np.nan)
        sums = np.where(converged[:, None, None], sums, np.nan)
    base, tip = geometry[:, 1], geometry[:, 2]
    clamped = bool(geometry[:, 1:3].any())
    length = lam * L_d[:, None]                               # elastic lengths (l_a, l_b) in mm
    tips = length[..., None] * sums[..., :2]                  # (pose, panel, x/z)
    tips[..., 1] += BASE_Z * L_d[:, None]
    if clamped:
        end = -phi[:, 0, -1]                                   # beta: the clamps' direction is -beta
        tips[..., 0] += (base + tip * np.cos(end))[:, None]
        tips[..., 1] -= (tip * np.sin(end))[:, None]
    A, B = tips[:, 0], tips[:, 1]
    midpoint = A / 2 + B / 2                                  # Eq 9, in a form that cannot overflow
    chord = A - B
    beta = np.arctan2(chord[:, 0], chord[:, 1])               # Eq 10
    moments = sums[..., 2] / length                           # phi'(l) = phi_sigma(1) / l
    force = globals_[:, 1:] / L_d[:, None] / L_d[:, None]     # L_d^2 itself may overflow

    shape_A = shape_B = None
    if shapes:
        n_points = _SHAPE_POINTS if shapes is True else int(shapes)
        shape_A, shape_B = (
            _panel_shape(phi[:, panel], length[:, panel], BASE_Z[panel] * L_d, base, tip, grid, n_points, shape,
                         clamped)
            for panel in range(2)
        )

    message = batch_message(status, STATUS_MESSAGES)
    return ForwardResult(
        x_M=shaped(midpoint[:, 0], shape),
        z_M=shaped(midpoint[:, 1], shape),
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


#: The ForwardResult fields a cold retry (:func:`_cold_retry`) replaces at its poses.
_MERGED_FIELDS = ("x_M", "z_M", "beta", "success", "status", "residual", "force", "moment_A", "moment_B", "A", "B",
                  "shape_A", "shape_B", "phi_nodes", "continuation", "jacobian", "geometry_jacobian", "converged",
                  "self_contact", "panel_contact", "platform_contact", "stable", "stability_index", "checked",
                  "continuation_steps", "primary")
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
    if shape == ():                                           # a single pose: its entry (a numpy scalar or a view)
        return values[0]
    return values.reshape(shape + values.shape[1:])
