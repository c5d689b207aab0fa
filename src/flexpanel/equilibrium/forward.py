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

Discretisation: Chebyshev–Lobatto collocation of each panel (:mod:`flexpanel.collocation`),
tip positions by Clenshaw–Curtis quadrature; Newton's method with the analytic
Jacobian, each panel's block eliminated so that only a 3 x 3 system in (beta, p_x, p_z)
remains; a batch of poses is solved at once with stacked linear algebra. Internally
lengths are in units of L_d (forces in units of EI / L_d^2).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .._checks import broadcast_shape, count, positive_array, positive_scalar
from .collocation import chebyshev_grid
from .elastica import elastica_rows

__all__ = ["forward_kinematics", "ForwardResult", "PanelShape", "DEFAULT_NODES", "STATUS_MESSAGES"]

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
}

# The force on panel B is minus the force on A; the closure A - B enters with the same signs.
_PANEL_SIGN = np.array([1.0, -1.0])
# Base points in units of L_d: C = (0, 0), D = (0, -1).
_BASE_Z = np.array([0.0, -1.0])
# A state beyond this (radians, or units of L_d) is a runaway Newton iteration.
_RUNAWAY = 50.0
# The equations hold to round-off at a solution; more than this after the step has
# vanished means Newton stalled away from one. The round-off of the collocated second
# derivative grows with the largest entry of D2 (~ n^4), hence the second term.
_RESIDUAL_LIMIT = 1e-8
_ROUNDOFF_FACTOR = 100 * np.finfo(float).eps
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

    Pose quantities are nan where ``success`` is False. Arrays have the broadcast shape
    of the inputs (numpy scalars for scalar inputs), with trailing axes where noted.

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
        For a warm-started solve: the lengths solved for and the derivatives of the
        solution with respect to them (dimensionless, internal), with which the next warm
        start predicts its starting state to first order.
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


def _equations(phi, globals_, lam, grid, with_jacobian, tangent=False):
    """Residuals (and, if asked, the Jacobian blocks) of the collocation equations.

    The boundary conditions are imposed exactly: phi[..., 0] = 0 at the rollers and
    phi[..., -1] = -beta (ends perpendicular to AB), so the unknowns are the interior
    nodal angles of both panels and (beta, p_x, p_z).

    Shapes: phi (M, 2, n), globals_ (M, 3) = (beta, p_x, p_z) in units of L_d,
    lam (M, 2) = (L_a, L_b) / L_d. Returns F (M, 2, n - 2), Eq 1 at the interior nodes,
    and G (M, 3), closure and moment balance; with the Jacobian also the stacked
    right-hand sides [F, dF/dglobals] (M, 2, n - 2, 4), dF/dphi (M, 2, n - 2, n - 2),
    dG/dphi (M, 2, 3, n - 2) and dG/dglobals (M, 3, 3). With ``tangent`` the right-hand
    sides have a fifth column, each panel's dF/d(its own L / L_d), and dG/d(L_a, L_b)/L_d
    (M, 3, 2) is returned last.
    """
    beta, force_x, force_z = globals_[:, 0], globals_[:, 1:2], globals_[:, 2:3]
    scale = lam * lam * _PANEL_SIGN                            # L^2 and the sign of the force
    sin, cos = np.sin(phi), np.cos(phi)
    sin_i, cos_i = sin[..., 1:-1], cos[..., 1:-1]
    F, d_phi, _, _ = elastica_rows(phi, scale * force_x, scale * force_z, grid, sin_i, cos_i)

    weighted = (lam * _PANEL_SIGN)[..., None] * grid.weights   # closure: + for A, - for B
    slope = phi @ grid.D[-1]                                   # phi_sigma(1) = L phi'(L)
    sin_b, cos_b = np.sin(beta), np.cos(beta)
    fx, fz = force_x[:, 0], force_z[:, 0]
    G = np.empty((phi.shape[0], 3))
    # A - B = L_d (sin beta, cos beta), with x = int cos(phi) ds, z = z_base + int sin(phi) ds
    # (C at z = 0, D at z = -L_d).
    G[:, 0] = np.einsum("mpn,mpn->m", weighted, cos) - sin_b
    G[:, 1] = np.einsum("mpn,mpn->m", weighted, sin) + 1.0 - cos_b
    # Platform moments: phi_A'(L_a) + phi_B'(L_b) + (A - B) x p = 0, phi'(L) = phi_sigma(1) / L.
    G[:, 2] = (slope / lam).sum(axis=1) + sin_b * fz - cos_b * fx
    if not with_jacobian:
        return F, G

    n = grid.n_nodes
    rhs = np.empty(F.shape + ((5,) if tangent else (4,)))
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
    dG[:, :, 2] = grid.D[-1, 1:-1] / lam[..., None]
    # d/d beta includes the tip node phi(L) = -beta of both panels.
    tip_w = weighted[..., -1]
    dG_globals = np.zeros((phi.shape[0], 3, 3))
    dG_globals[:, 0, 0] = (tip_w * sin[..., -1]).sum(axis=1) - cos_b
    dG_globals[:, 1, 0] = sin_b - (tip_w * cos[..., -1]).sum(axis=1)
    dG_globals[:, 2, 0] = cos_b * fz + sin_b * fx - grid.D[-1, -1] * (1 / lam).sum(axis=1)
    dG_globals[:, 2, 1] = -cos_b
    dG_globals[:, 2, 2] = sin_b
    if not tangent:
        return F, G, rhs, dF, dG, dG_globals
    # Sensitivity to the lengths (for the predictor of warm starts along a path).
    rhs[..., 4] = -2 * (lam * _PANEL_SIGN)[..., None] * (force_x[:, :, None] * sin_i - force_z[:, :, None] * cos_i)
    dG_lengths = np.empty((phi.shape[0], 3, 2))
    dG_lengths[:, 0] = _PANEL_SIGN * (cos @ grid.weights)
    dG_lengths[:, 1] = _PANEL_SIGN * (sin @ grid.weights)
    dG_lengths[:, 2] = -slope / lam**2
    return F, G, rhs, dF, dG, dG_globals, dG_lengths


def _tip_column(grid):
    """d(Eq 1 rows)/d beta through phi(L) = -beta: minus the last column of D2 (cached)."""
    column = getattr(grid, "_tip_column", None)
    if column is None:
        column = -np.array(grid.D2[1:-1, -1])
        object.__setattr__(grid, "_tip_column", column)
    return column


def _newton(phi, globals_, lam, grid, tol, max_iter, tangent=False):
    """Newton's method on a batch, each pose iterated until its own error is below ``tol``.

    Newton's method converges quadratically: after an update of size s the error left
    is about C s^2. C is estimated from the last two updates (C = s_k / s_{k-1}^2, at
    least 1; it is about 0.5 for this problem), and a pose has converged when
    C s^2 <= tol. An iteration that is not contracting (s_k > s_{k-1} / 2) is not
    trusted with this estimate: it must reach s_k <= tol itself. Updates at round-off
    level (1e-14) always end the iteration.

    ``phi`` and ``globals_`` are updated in place. Returns status (0 converged, 1 out
    of iterations, 2 runaway) and the iteration count per pose; with ``tangent`` also
    the derivatives of the solution with respect to (L_a, L_b) / L_d, from the Jacobian
    of each pose's last iteration: d phi (M, 2, n, 2) and d globals (M, 3, 2).
    """
    n_poses = phi.shape[0]
    status = np.ones(n_poses, dtype=int)
    nit = np.zeros(n_poses, dtype=int)
    # Working copies of the poses still iterating; finished poses are written back.
    index, ph, gl, lm = np.arange(n_poses), phi, globals_, lam
    previous = np.full(n_poses, np.inf)
    floor = max(tol, 1e-14)                                    # round-off level ends it anyway
    if tangent:
        tangent_phi = np.zeros(phi.shape + (2,))
        tangent_globals = np.full((n_poses, 3, 2), np.nan)
    for iteration in range(1, max_iter + 1):
        equations = _equations(ph, gl, lm, grid, with_jacobian=True, tangent=tangent)
        _, G, rhs, dF, dG, dG_globals = equations[:6]
        with np.errstate(all="ignore"):
            # Eliminate each panel's block: solve for [F, dF/dglobals], then the 3 x 3
            # Schur complement in (beta, p_x, p_z).
            eliminated = _solve(dF, rhs)
            if tangent:
                by_panel = np.einsum("mpkn,mpnj->mpkj", dG, eliminated)
                reduced = by_panel[..., :4].sum(axis=1)
                right = np.empty(G.shape + (3,))
                right[..., 0] = reduced[..., 0] - G
                right[..., 1:] = by_panel[..., 4].transpose(0, 2, 1) - equations[6]
            else:
                reduced = np.einsum("mpkn,mpnj->mkj", dG, eliminated)
                right = (reduced[..., 0] - G)[..., None]
            solved = _solve(dG_globals - reduced[..., 1:4], right)
            d_globals = solved[..., 0]
            d_phi = -eliminated[..., 0] - (eliminated[..., 1:4] @ d_globals[:, None, :, None])[..., 0]
            if tangent:
                d_lengths = solved[..., 1:]                      # d globals / d (L_a, L_b)/L_d
                tangent_globals[index] = d_lengths
                interior = -(eliminated[..., 1:4] @ d_lengths[:, None])
                interior[:, 0, :, 0] -= eliminated[:, 0, :, 4]
                interior[:, 1, :, 1] -= eliminated[:, 1, :, 4]
                tangent_phi[index, :, 1:-1] = interior
                tangent_phi[index, :, -1] = -d_lengths[:, None, 0]  # phi(L) = -beta
            ph[..., 1:-1] += d_phi
            gl += d_globals
            ph[..., -1] = -gl[:, :1]
            step = np.maximum(np.abs(d_phi).max(axis=(1, 2)), np.abs(d_globals).max(axis=1))
            runaway = ~(np.maximum(step, np.abs(gl).max(axis=1)) < _RUNAWAY)  # nan counts as runaway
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
            index, ph, gl, lm, previous = index[keep], ph[keep], gl[keep], lm[keep], step[keep]
        else:
            previous = step
    if index.size and ph is not phi:
        phi[index], globals_[index] = ph, gl
    if tangent:
        return status, nit, tangent_phi, tangent_globals
    return status, nit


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


def _constant_curvature(lam, grid):
    """Starting state: both panels bent uniformly by theta = (L_a - L_b) / L_d.

    The panels' end moments, -theta / L each, are balanced by a force perpendicular
    to AB (moment balance of the platform; in units of L_d).
    """
    theta = lam[:, 0] - lam[:, 1]
    phi = np.empty(lam.shape + (grid.n_nodes,))
    phi[...] = (-theta[:, None] * grid.nodes)[:, None, :]
    couple = -theta * (1 / lam).sum(axis=1)
    return phi, np.stack([theta, couple * np.cos(theta), -couple * np.sin(theta)], axis=1)


def _initial_state(lam, width, grid, initial, shape):
    """Constant-curvature guess, or the state of a previous result (warm start).

    Poses of ``initial`` that failed (nan) start from the constant-curvature guess.
    """
    if initial is None:
        return _constant_curvature(lam, grid)
    if not isinstance(initial, ForwardResult):
        raise ValueError(f"initial must be a ForwardResult, got initial={type(initial).__name__}")
    n_poses = lam.shape[0]
    previous = np.asarray(initial.phi_nodes, dtype=float)
    n_previous = previous.shape[-1]
    if n_previous != grid.n_nodes:
        previous = previous @ chebyshev_grid(n_previous).interpolation(grid.nodes).T
    try:
        phi = _as_batch(previous, shape, 2).copy()
        globals_ = np.empty((n_poses, 3))
        globals_[:, 0] = _as_batch(initial.beta, shape, 0)
        globals_[:, 1:] = _as_batch(initial.force, shape, 1)
    except ValueError:
        raise ValueError(
            f"initial has pose shape {np.shape(initial.beta)}, which does not broadcast to the "
            f"input shape {shape}"
        ) from None
    globals_[:, 1:] *= width[:, None] ** 2                    # to units of EI / L_d^2
    if initial.continuation is not None and n_previous == grid.n_nodes:
        _predict(phi, globals_, lam, width, initial.continuation, shape)
    unusable = ~(np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(globals_).all(axis=1))
    if unusable.any():
        cold_phi, cold_globals = _constant_curvature(lam[unusable], grid)
        phi[unusable], globals_[unusable] = cold_phi, cold_globals
    # The boundary conditions hold exactly in every iterate.
    phi[..., 0] = 0.0
    phi[..., -1] = -globals_[:, :1]
    return phi, globals_


def _as_batch(values, shape, trailing):
    """``values`` with pose axes broadcast to ``shape`` and flattened; ``trailing`` axes kept."""
    values = np.asarray(values)
    tail = values.shape[values.ndim - trailing:] if trailing else ()
    if values.shape[: values.ndim - trailing] != shape:
        values = np.broadcast_to(values, shape + tail)
    return values.reshape((-1,) + tail)


def _predict(phi, globals_, lam, width, continuation, shape):
    """First-order predictor along a path: previous state + derivative x change of lengths.

    Applied only where the previous solve used the same L_d and the lengths moved by less
    than a quarter of L_d (beyond that the plain previous state is the safer start).
    """
    try:
        previous_width, previous_lam, d_phi, d_globals = (
            _as_batch(a, shape, trailing) for a, trailing in zip(continuation, (0, 1, 3, 2))
        )
    except ValueError:
        return
    change = lam - previous_lam
    usable = (previous_width == width) & (np.abs(change).max(axis=1) <= 0.25)
    usable &= np.isfinite(d_phi).all(axis=(1, 2, 3)) & np.isfinite(d_globals).all(axis=(1, 2))
    if usable.any():
        phi[usable] += (d_phi[usable] @ change[usable, None, :, None])[..., 0]
        globals_[usable] += (d_globals[usable] @ change[usable, :, None])[..., 0]


def forward_kinematics(
    L_a, L_b, *, L_d, n_nodes=DEFAULT_NODES, initial=None, shapes=False, tol=1e-12, max_iter=30
):
    """The platform pose (x_M, z_M, beta) for given panel lengths: Eqs 1–10 as equilibrium.

    Solves the static equilibrium of the two elastic panels clamped at their rollers
    and to the rigid platform (see the module docstring): each panel obeys Eq 1 with
    the force the platform applies on it, the platform's width closes the loop, and the
    platform's moments balance. EI cancels, so the pose depends on the lengths alone.

    Parameters
    ----------
    L_a, L_b : float or array_like
        Lengths of the top panel A and the bottom panel B, mm; broadcast together.
    L_d : float or array_like
        Distance C–D between the rollers, equal to the platform width |AB|, mm
        (:data:`flexpanel.PAPER_L_D` for the paper's robot).
    n_nodes : int
        Chebyshev–Lobatto nodes per panel.
    initial : ForwardResult, optional
        A previous solution to start Newton's method from (its poses must broadcast to
        the inputs); otherwise the constant-curvature guess: both panels bent
        uniformly by (L_a - L_b) / L_d, with the force that balances their end moments.
        A warm-started result also carries the derivative of the solution with respect
        to the lengths, so that along a path of warm starts each start is predicted to
        first order from the previous one (a predictor–corrector continuation).
    shapes : bool or int
        Also return the panel curves, at 101 points per panel (or this many points).
    tol : float
        A pose has converged when the error left after the last Newton update,
        estimated from the quadratic convergence, is below ``tol`` (dimensionless:
        radians, and lengths in units of L_d; 1e-12 is 2e-10 mm for L_d = 210 mm).
    max_iter : int
        Newton iterations at most.

    Returns
    -------
    ForwardResult
        ``x_M``, ``z_M`` (mm, Eq 9), ``beta`` (rad, Eq 10), ``success``, ``status``,
        ``message``, ``residual``, ``nit``, ``force`` (1/mm^2 per unit EI),
        ``moment_A``, ``moment_B`` (1/mm per unit EI), tip points ``A``, ``B`` (mm),
        ``shape_A``, ``shape_B`` and ``phi_nodes``.

    Raises
    ------
    ValueError
        If a length is not finite or not positive, naming it and its value; or for an
        ``initial`` that does not fit.

    Notes
    -----
    A pose that does not converge (or whose iteration runs away, e.g. far outside the
    paper's range) has ``success`` False, a nonzero ``status`` and nan pose values; the
    other poses of the batch are unaffected.

    Examples
    --------
    >>> r = forward_kinematics(250.0, 200.0, L_d=210.0)
    >>> print(f"x_M = {r.x_M:.2f} mm, z_M = {r.z_M:.2f} mm, beta = {np.degrees(r.beta):.2f} deg, {r.message}")
    x_M = 222.88 mm, z_M = -131.65 mm, beta = 13.64 deg, converged
    >>> batch = forward_kinematics([200.0, 250.0, 300.0], 200.0, L_d=210.0)
    >>> print(" ".join(f"{b:.4f}" for b in np.degrees(batch.beta)), batch.success.all())
    0.0000 13.6366 27.2243 True
    >>> far = forward_kinematics(1500.0, 100.0, L_d=210.0)
    >>> print(far.success, far.x_M, far.message)
    False nan diverged: the Newton iteration produced a non-finite or runaway state
    """
    L_a = positive_array("L_a", L_a, "mm")
    L_b = positive_array("L_b", L_b, "mm")
    L_d = positive_array("L_d", L_d, "mm")
    positive_scalar("tol", tol)
    count("max_iter", max_iter, 1)
    if not isinstance(shapes, (bool, np.bool_)):
        count("shapes", shapes, 2)
    grid = chebyshev_grid(n_nodes)
    shape = broadcast_shape(L_a=L_a, L_b=L_b, L_d=L_d)
    width = _as_batch(L_d, shape, 0)
    lam = np.empty((width.size, 2))
    lam[:, 0], lam[:, 1] = _as_batch(L_a, shape, 0), _as_batch(L_b, shape, 0)
    lam /= width[:, None]

    phi, globals_ = _initial_state(lam, width, grid, initial, shape)
    # Newton's method is vectorised over the poses; large batches go in chunks, so that
    # the stacked Jacobians of a chunk stay in cache (about 1.5x faster for 10,000 poses).
    n_poses = lam.shape[0]
    status, nit = np.empty(n_poses, dtype=int), np.empty(n_poses, dtype=int)
    # A warm-started solve is taken to be a step along a path: it also returns the
    # solution's derivative with respect to the lengths, for the next step's predictor.
    path = initial is not None
    if path:
        tangent_phi = np.empty(phi.shape + (2,))
        tangent_globals = np.empty((n_poses, 3, 2))
    for start in range(0, n_poses, _CHUNK):
        part = slice(start, start + _CHUNK)
        out = _newton(phi[part], globals_[part], lam[part], grid, tol, max_iter, tangent=path)
        status[part], nit[part] = out[:2]
        if path:
            tangent_phi[part], tangent_globals[part] = out[2:]
    with np.errstate(all="ignore"):
        F, G = _equations(phi, globals_, lam, grid, with_jacobian=False)
        residual = np.maximum(np.abs(F).max(axis=(1, 2)), np.abs(G).max(axis=1))
    residual = np.where(np.isfinite(residual), residual, np.nan)
    limit = max(_RESIDUAL_LIMIT, _ROUNDOFF_FACTOR * np.abs(grid.D2).max())
    status[(status == 0) & ~(residual <= limit)] = 3
    success = status == 0
    result = _result(phi, globals_, lam, width, grid, success, status, residual, nit, shape, shapes)
    if path:
        ok = success[:, None, None]
        continuation = (
            width.reshape(shape), lam.reshape(shape + (2,)),
            np.where(ok[..., None], tangent_phi, np.nan).reshape(shape + phi.shape[1:] + (2,)),
            np.where(ok, tangent_globals, np.nan).reshape(shape + (3, 2)),
        )
        result = replace(result, continuation=continuation)
    return result


def _result(phi, globals_, lam, width, grid, success, status, residual, nit, shape, shapes):
    """Turn the dimensionless solution into a ForwardResult in mm, nan where it failed."""
    if not success.all():
        phi = np.where(success[:, None, None], phi, np.nan)
        globals_ = np.where(success[:, None], globals_, np.nan)
    length = lam * width[:, None]                             # (L_a, L_b) in mm
    tips = np.empty(lam.shape + (2,))                         # (pose, panel, x/z)
    tips[..., 0] = length * (np.cos(phi) @ grid.weights)
    tips[..., 1] = length * (np.sin(phi) @ grid.weights) + _BASE_Z * width[:, None]
    A, B = tips[:, 0], tips[:, 1]
    x_M, z_M = (A[:, 0] + B[:, 0]) / 2, (A[:, 1] + B[:, 1]) / 2           # Eq 9
    beta = np.arctan2(A[:, 0] - B[:, 0], A[:, 1] - B[:, 1])             # Eq 10
    moments = (phi @ grid.D[-1]) / length                     # phi'(L) = phi_sigma(1) / L
    force = globals_[:, 1:] / width[:, None] ** 2

    shape_A = shape_B = None
    if shapes:
        n_points = _SHAPE_POINTS if shapes is True else int(shapes)
        sigma = np.linspace(0.0, 1.0, n_points)
        cumulative, interpolation = grid.cumulative(sigma), grid.interpolation(sigma)
        panels = []
        for panel in range(2):
            L = length[:, panel, None]
            panels.append(
                PanelShape(
                    s=_shaped(L * sigma, shape),
                    x=_shaped(L * (np.cos(phi[:, panel]) @ cumulative.T), shape),
                    z=_shaped(L * (np.sin(phi[:, panel]) @ cumulative.T) + _BASE_Z[panel] * width[:, None], shape),
                    phi=_shaped(phi[:, panel] @ interpolation.T, shape),
                )
            )
        shape_A, shape_B = panels

    message = batch_message(status, STATUS_MESSAGES)
    return ForwardResult(
        x_M=_shaped(x_M, shape),
        z_M=_shaped(z_M, shape),
        beta=_shaped(beta, shape),
        success=_shaped(success, shape),
        status=_shaped(status, shape),
        message=message,
        residual=_shaped(residual, shape),
        nit=_shaped(nit, shape),
        force=_shaped(force, shape),
        moment_A=_shaped(moments[:, 0], shape),
        moment_B=_shaped(moments[:, 1], shape),
        A=_shaped(A, shape),
        B=_shaped(B, shape),
        shape_A=shape_A,
        shape_B=shape_B,
        phi_nodes=_shaped(phi, shape),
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


def _shaped(values, shape):
    """Reshape a flat batch (with trailing axes) to the input shape; 0-d becomes a scalar."""
    out = values.reshape(shape + values.shape[1:])
    return out[()] if out.ndim == 0 else out
