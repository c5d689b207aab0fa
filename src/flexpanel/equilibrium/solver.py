"""The equilibrium model's solver core: the collocation equations of Section 2, their Newton step and derivatives.

The forward model (:mod:`.forward`) and the numerical IK (:mod:`.numerical_ik`,
:mod:`.levenberg_marquardt`) both solve the same discretised equations R(u, theta) = 0:
Eq 1 for each panel at the interior Chebyshev–Lobatto nodes (:func:`.elastica.elastica_rows`),
the closure of Eq 10 and the platform's moment balance. Everything here is written once
over a batch axis of M poses; a single pose is a batch of one.

A batch is dimensionless: lengths in units of L_d, forces in units of EI_A / L_d^2.

- ``phi`` (M, 2, n): the tangent angles of panels A and B at the nodes of their elastic
  parts; ``phi[..., 0] = 0`` (clamped at the rollers) and ``phi[..., -1] = -beta`` (clamped
  perpendicular to the platform) hold in every iterate, so the unknowns u are the interior
  angles and ``globals_`` (M, 3) = (beta, P_x, P_z);
- ``lam`` (M, 2): the elastic lengths (l_a, l_b) / L_d, l = L - c_0 - c_1;
- ``geo`` (M, 3): (omega, 1, kappa) = (w / L_d, EI_A / EI_A, EI_B / EI_A);
- ``clamps`` (M, 2): (c_0, c_1) / L_d (they shift the pose, not the equations).

Internal API (for the modules of :mod:`flexpanel.equilibrium`):

- :func:`constant_curvature`: the cold start, both panels bent uniformly;
- :func:`collocation_equations`: R and, if asked, its Jacobian blocks (and dR/dtheta);
- :func:`linear_solve`: the Newton step by block elimination of the panels, and du/dtheta
  by the implicit-function theorem;
- :func:`newton`: Newton's method on a batch, each pose to its own tolerance;
- :func:`residuals`, :func:`residual_limit`: the largest equation residual and what converged means;
- :func:`tips`, :func:`pose_change`: the platform pose of a state and its derivatives along directions;
- :func:`linearise`: one evaluation for the numerical IK (Newton step, du/dlam, corrected pose, pose Jacobian);
- :func:`sensitivities`, :func:`physical_jacobians`: the exact pose Jacobians in mm;
- :func:`stacked_solve`: stacked linear solves (a hand-written LAPACK route for small stacks);
- :func:`chunks`: the slices in which large batches are solved;
- :data:`RUNAWAY`, :data:`PANEL_SIGN`, :data:`BASE_Z`.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv

from .elastica import elastica_rows

__all__ = [
    "RUNAWAY", "PANEL_SIGN", "BASE_Z", "CHUNK", "constant_curvature", "collocation_equations", "linear_solve",
    "newton", "residuals", "residual_limit", "tips", "pose_change", "linearise", "sensitivities",
    "physical_jacobians", "stacked_solve", "chunks",
]

#: The force on panel B is minus the force on A; the closure A - B enters with the same signs.
PANEL_SIGN = np.array([1.0, -1.0])
PANEL_SIGN.setflags(write=False)
#: Base points in units of L_d: C = (0, 0), D = (0, -1).
BASE_Z = np.array([0.0, -1.0])
BASE_Z.setflags(write=False)
#: A state beyond this (radians, or units of L_d) is a runaway Newton iteration.
RUNAWAY = 50.0
#: The equations hold to round-off at a solution; more than this after the step has vanished means Newton
#: stalled away from one. The round-off of the collocated second derivative grows with the largest entry of
#: D2 (~ n^4), hence the second term of :func:`residual_limit`.
RESIDUAL_LIMIT = 1e-8
ROUNDOFF_FACTOR = 100 * np.finfo(float).eps
#: Poses per chunk of a large batch: the stacked Jacobians of a chunk stay in cache (about 1.5x faster for
#: 10,000 poses than one pass).
CHUNK = 1024
#: Updates at round-off level end a Newton iteration whatever its error estimate says.
FLOOR = 1e-14


def chunks(n_poses):
    """The slices of a batch of ``n_poses`` in chunks of :data:`CHUNK`."""
    return [slice(start, start + CHUNK) for start in range(0, n_poses, CHUNK)]


class _Operators:
    """The grid's matrices as the equations use them (cached on the grid by :func:`_operators`)."""

    def __init__(self, grid):
        n = grid.n_nodes
        self.n, self.m = n, n - 2
        # phi @ rows: D2 phi at the interior nodes (Eq 1's rows), then phi_sigma(1) (the end moments).
        self.rows = np.ascontiguousarray(np.column_stack([grid.D2[1:-1].T, grid.D[-1]]))
        self.D2_interior = np.ascontiguousarray(grid.D2[1:-1, 1:-1])
        self.tip_column = -np.array(grid.D2[1:-1, -1])           # d(Eq 1 rows)/d beta through phi(L) = -beta
        self.weights = np.asarray(grid.weights)
        self.weights_interior = np.ascontiguousarray(grid.weights[1:-1])
        self.weight_tip = float(grid.weights[-1])
        self.slope_interior = np.ascontiguousarray(grid.D[-1, 1:-1])
        self.slope_tip = float(grid.D[-1, -1])
        self.diagonal = slice(None, None, self.m + 1)            # the diagonal of a flattened (m, m) block


def _operators(grid):
    operators = getattr(grid, "_operators", None)
    if operators is None:
        operators = _Operators(grid)
        object.__setattr__(grid, "_operators", operators)
    return operators


def residual_limit(grid):
    """The largest equation residual of a converged state (:data:`RESIDUAL_LIMIT`, or the round-off of D2)."""
    return max(RESIDUAL_LIMIT, ROUNDOFF_FACTOR * float(np.abs(grid.D2).max()))


# --------------------------------------------------------------------------------------
# Eqs 1 and 10: the collocation equations and their Jacobian
# --------------------------------------------------------------------------------------
def constant_curvature(lam, geo, grid):
    """Starting state: both panels bent uniformly by theta = (l_a - l_b) / L_d.

    The panels' end moments, -theta / l each (times each panel's stiffness), are balanced
    by a force perpendicular to AB (moment balance of the platform; in units of L_d).
    Returns phi (M, 2, n) and globals_ (M, 3).
    """
    theta = lam[:, 0] - lam[:, 1]
    phi = np.empty(lam.shape + (grid.n_nodes,))
    phi[...] = (-theta[:, None] * grid.nodes)[:, None, :]
    couple = -theta * (geo[:, 1:] / lam).sum(axis=1) / geo[:, 0]
    return phi, np.stack([theta, couple * np.cos(theta), -couple * np.sin(theta)], axis=1)


def collocation_equations(phi, globals_, lam, geo, grid, with_jacobian=False, n_params=0):
    """Residuals (and, if asked, the Jacobian blocks) of the collocation equations.

    With phi[..., 0] = 0 and phi[..., -1] = -beta imposed exactly, the unknowns are the
    interior nodal angles of both panels' elastic parts and (beta, p_x, p_z). Returns F
    (M, 2, n - 2), Eq 1 at the interior nodes,

        F_p = D2 phi_p - lam_p^2 s_p (p_x sin(phi_p) - p_z cos(phi_p)),  s = (1, -1 / kappa),

    and G (M, 3), the closure of Eq 10 and the platform's moment balance,

        G_0 = lam_a W.cos(phi_a) - lam_b W.cos(phi_b) - omega sin(beta),
        G_1 = lam_a W.sin(phi_a) - lam_b W.sin(phi_b) + 1 - omega cos(beta),
        G_2 = phi_a'(1) / lam_a + kappa phi_b'(1) / lam_b + omega (sin(beta) p_z - cos(beta) p_x)

    (W the Clenshaw–Curtis weights, ' the derivative in sigma, omega = w / L_d). With the
    Jacobian also the stacked right-hand sides [F, dF/dglobals] (M, 2, n - 2, 4),
    dF/dphi (M, 2, n - 2, n - 2), dG/dphi (M, 2, 3, n - 2) and dG/dglobals (M, 3, 3).
    With ``n_params`` = 2 or 4, the right-hand sides have a fifth column, each panel's
    dF/d(its own lam) (dF_b/dkappa is -lam_b / (2 kappa) times panel b's column), and
    dG/dtheta (M, 3, n_params) is returned last, theta = (lam_a, lam_b, omega, kappa)[:n_params].

    The sums over the two panels are written out (a + b) rather than reduced: a single
    pose is a batch of one, and numpy's cost per call, not arithmetic, dominates it.
    """
    return _equations(_terms(phi, grid), globals_, lam, geo, grid, with_jacobian, n_params)


def _terms(phi, grid):
    """sin and cos of the nodal angles (M, 2 = sin/cos, 2 panels, n), their weighted sums W.sin, W.cos
    (M, 2, 2) and phi's linear images: D2 phi at the interior nodes and phi_sigma(1) (M, 2, n - 1)."""
    ops = _operators(grid)
    trig = np.empty((phi.shape[0], 2, 2, ops.n))
    np.sin(phi, out=trig[:, 0])
    np.cos(phi, out=trig[:, 1])
    return trig, trig @ ops.weights, phi @ ops.rows


def _equations(terms, globals_, lam, geo, grid, with_jacobian, n_params):
    """:func:`collocation_equations` from the state's :func:`_terms`."""
    ops = _operators(grid)
    trig, sums, linear = terms
    n_poses, m = trig.shape[0], ops.m
    beta, force_x, force_z = globals_[:, 0], globals_[:, 1], globals_[:, 2]
    omega, stiff = geo[:, 0], geo[:, 1:]
    sin, cos = trig[:, 0], trig[:, 1]
    sin_i, cos_i = sin[..., 1:-1], cos[..., 1:-1]
    scale = (lam * lam * PANEL_SIGN / stiff)[..., None]         # lam_p^2 s_p: the load per the panel's own EI
    load_x, load_z = scale * force_x[:, None, None], scale * force_z[:, None, None]
    F, d_phi = elastica_rows(linear[..., :m], load_x, load_z, sin_i, cos_i)                # Eq 1

    weighted = lam * PANEL_SIGN                                 # the closure: + for A, - for B
    stiff_lam = stiff / lam
    sin_beta, cos_beta = np.sin(beta), np.cos(beta)
    sin_b, cos_b = omega * sin_beta, omega * cos_beta
    # A' - B' = w (sin beta, cos beta) (Eq 10), x = int cos(phi) ds, z = z_base + int sin(phi) ds
    # (the elastic parts from (c_0, 0) and (c_0, -L_d); the clamps cancel in the difference).
    closure = weighted[:, None] * sums                          # (pose, sin/cos, panel)
    # The platform's moments per unit EI_A: phi_A'(l_a) + kappa phi_B'(l_b) + (A - B) x p = 0.
    moments = linear[..., m] * stiff_lam
    G = np.empty((n_poses, 3))
    G[:, 0] = closure[:, 1, 0] + closure[:, 1, 1] - sin_b
    G[:, 1] = closure[:, 0, 0] + closure[:, 0, 1] + 1.0 - cos_b
    G[:, 2] = moments[:, 0] + moments[:, 1] + sin_b * force_z - cos_b * force_x
    if not with_jacobian:
        return F, G

    rhs = np.empty(F.shape + ((5,) if n_params else (4,)))
    rhs[..., 0] = F
    rhs[..., 1] = ops.tip_column
    np.multiply(scale, sin_i, out=rhs[..., 2])
    np.negative(rhs[..., 2], out=rhs[..., 2])
    np.multiply(scale, cos_i, out=rhs[..., 3])
    dF = np.empty(F.shape + (m,))
    dF[...] = ops.D2_interior
    dF.reshape(F.shape[:2] + (-1,))[..., ops.diagonal] += d_phi
    weighted_i = weighted[..., None] * ops.weights_interior
    dG = np.empty((n_poses, 2, 3, m))
    np.multiply(weighted_i, sin_i, out=dG[:, :, 0])
    np.negative(dG[:, :, 0], out=dG[:, :, 0])
    np.multiply(weighted_i, cos_i, out=dG[:, :, 1])
    np.multiply(stiff_lam[..., None], ops.slope_interior, out=dG[:, :, 2])
    # d/d beta includes the tip node phi(L) = -beta of both panels (sin(phi) = -sin(beta) there).
    tip_w = (lam[:, 0] - lam[:, 1]) * ops.weight_tip
    dG_globals = np.zeros((n_poses, 3, 3))
    dG_globals[:, 0, 0] = -tip_w * sin_beta - cos_b
    dG_globals[:, 1, 0] = sin_b - tip_w * cos_beta
    dG_globals[:, 2, 0] = cos_b * force_z + sin_b * force_x - ops.slope_tip * (stiff_lam[:, 0] + stiff_lam[:, 1])
    dG_globals[:, 2, 1] = -cos_b
    dG_globals[:, 2, 2] = sin_b
    if not n_params:
        return F, G, rhs, dF, dG, dG_globals
    # Sensitivity to the parameters (the lengths: for the predictor of warm starts along a
    # path and the pose Jacobian; omega and kappa: for the geometry Jacobian).
    rhs[..., 4] = (-2 / lam[..., None]) * (load_x * sin_i - load_z * cos_i)
    dG_params = np.zeros((n_poses, 3, n_params))
    dG_params[:, 0, :2] = PANEL_SIGN * sums[:, 1]
    dG_params[:, 1, :2] = PANEL_SIGN * sums[:, 0]
    dG_params[:, 2, :2] = -moments / lam
    if n_params == 4:
        dG_params[:, 0, 2] = -sin_beta
        dG_params[:, 1, 2] = -cos_beta
        dG_params[:, 2, 2] = sin_beta * force_z - cos_beta * force_x
        dG_params[:, 2, 3] = linear[:, 1, m] / lam[:, 1]
    return F, G, rhs, dF, dG, dG_globals, dG_params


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
    A singular system gives nan, not an exception.
    """
    G, rhs, dF, dG, dG_globals = equations[1:6]
    eliminated = stacked_solve(dF, rhs)
    by_panel = dG @ eliminated                                 # (M, 2, 3, columns)
    reduced = by_panel[:, 0, :, :4] + by_panel[:, 1, :, :4]
    if n_params:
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
        right = (reduced[..., 0] - G)[..., None]
    solved = stacked_solve(dG_globals - reduced[..., 1:4], right)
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


def stacked_solve(matrices, rhs):
    """Solve the stacked systems ``matrices[i] x = rhs[i]``; nan for a singular one (no exception).

    A stack of one or two systems is solved by LAPACK's dgesv directly, one call each:
    :func:`numpy.linalg.solve` costs about 5 us of its own per call (its checks and
    error-state handling), as much as the factorisation of these small systems, and a
    single pose's Newton step solves three of them. Larger stacks go to
    :func:`numpy.linalg.solve` in one call (the singular ones, rare, one by one).
    tests/equilibrium/test_solver.py compares both routes with :func:`numpy.linalg.solve`.
    """
    n = matrices.shape[-1]
    if matrices.size <= 2 * n * n:
        flat_matrices, flat_rhs = matrices.reshape(-1, n, n), rhs.reshape((-1,) + rhs.shape[-2:])
        out = np.empty(flat_rhs.shape)
        for i in range(flat_matrices.shape[0]):
            _, _, solution, info = _dgesv(flat_matrices[i], flat_rhs[i])
            out[i] = solution if info == 0 else np.nan
        return out.reshape(rhs.shape)
    try:
        return np.linalg.solve(matrices, rhs)
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan)
        for index in np.ndindex(matrices.shape[:-2]):
            try:
                out[index] = np.linalg.solve(matrices[index], rhs[index])
            except np.linalg.LinAlgError:
                pass
        return out


# --------------------------------------------------------------------------------------
# Newton's method and the residual check
# --------------------------------------------------------------------------------------
def newton(phi, globals_, lam, geo, grid, tol, max_iter, tangents=None):
    """Newton's method on a batch, each pose iterated until its own error is below ``tol``.

    Newton's method converges quadratically: after an update of size s the error left is
    about C s^2. C is estimated from the last two updates (C = s_k / s_{k-1}^2, at least 1;
    it is about 0.5 for this problem), and a pose has converged when C s^2 <= tol. An
    iteration that is not contracting (s_k > s_{k-1} / 2) is not trusted with this
    estimate: it must reach s_k <= tol itself. Updates at round-off level (1e-14) always
    end the iteration.

    ``phi`` and ``globals_`` are updated in place, in chunks of :data:`CHUNK` poses. With
    ``tangents`` = (d phi (M, 2, n, 2), d globals (M, 3, 2)), arrays to fill, also the
    derivatives of the solution with respect to the elastic lengths, from the Jacobian of
    each pose's last iteration. Returns status (0 converged, 1 out of iterations, 2
    runaway) and the iteration count per pose, (M,) each.
    """
    n_poses = lam.shape[0]
    if n_poses <= CHUNK:
        return _newton_chunk(phi, globals_, lam, geo, grid, tol, max_iter, tangents)
    status, nit = np.empty(n_poses, dtype=int), np.empty(n_poses, dtype=int)
    for part in chunks(n_poses):
        sub_phi, sub_globals = phi[part], globals_[part]
        sub_tangents = None if tangents is None else (tangents[0][part], tangents[1][part])
        status[part], nit[part] = _newton_chunk(sub_phi, sub_globals, lam[part], geo[part], grid, tol, max_iter,
                                                sub_tangents)
        phi[part], globals_[part] = sub_phi, sub_globals
    return status, nit


def _newton_chunk(phi, globals_, lam, geo, grid, tol, max_iter, tangents):
    """:func:`newton` on at most a chunk of poses (the iterating ones compacted as poses finish)."""
    n_poses = phi.shape[0]
    status = np.ones(n_poses, dtype=int)
    nit = np.zeros(n_poses, dtype=int)
    # Working copies of the poses still iterating; finished poses are written back.
    index, ph, gl, lm, ge = np.arange(n_poses), phi, globals_, lam, geo
    previous = np.full(n_poses, np.inf)
    floor = max(tol, FLOOR)
    n_params = 0 if tangents is None else 2
    with np.errstate(all="ignore"):
        for iteration in range(1, max_iter + 1):
            step_ = linear_solve(collocation_equations(ph, gl, lm, ge, grid, True, n_params), lm, ge, n_params)
            d_phi, d_globals = step_[:2]
            if n_params:
                tangents[0][index], tangents[1][index] = step_[2:]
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
            if finished.any():
                if ph is not phi:
                    phi[index[finished]], globals_[index[finished]] = ph[finished], gl[finished]
                status[index[done & ~runaway]] = 0
                status[index[runaway]] = 2
                if finished.all():
                    return status, nit
                keep = ~finished
                index, ph, gl, lm, ge, previous = index[keep], ph[keep], gl[keep], lm[keep], ge[keep], step[keep]
            else:
                previous = step
    if ph is not phi:
        phi[index], globals_[index] = ph, gl
    return status, nit


def residuals(phi, globals_, lam, geo, grid):
    """Largest absolute equation residual per pose (M,), nan where not finite."""
    with np.errstate(all="ignore"):
        F, G = collocation_equations(phi, globals_, lam, geo, grid)
        residual = np.maximum(np.abs(F).max(axis=(1, 2)), np.abs(G).max(axis=1))
    return np.where(np.isfinite(residual), residual, np.nan)


# --------------------------------------------------------------------------------------
# Eqs 9-10: the pose of a state, and its derivatives
# --------------------------------------------------------------------------------------
def tips(phi, lam, clamps, grid):
    """The panels' ends A and B (M, 2 panels, 2 = x/z) in units of L_d, the platform clamps included.

    The elastic part of panel p ends at lam_p (W.cos(phi_p), W.sin(phi_p)) from its start
    (c_0, z_p) (z_p = 0 for A, -1 for B: :data:`BASE_Z`); the platform clamp continues it by
    c_1 along the end tangent, at angle -beta. ``clamps`` (M, 2) = (c_0, c_1), or None for none.
    """
    out = np.empty(lam.shape + (2,))
    out[..., 0] = lam * (np.cos(phi) @ grid.weights)
    out[..., 1] = lam * (np.sin(phi) @ grid.weights) + BASE_Z
    if clamps is not None:
        end = -phi[:, 0, -1]                                    # beta: the clamps' direction is -beta
        base, tip = clamps[:, 0], clamps[:, 1]
        out[..., 0] += (base + tip * np.cos(end))[:, None]
        out[..., 1] -= (tip * np.sin(end))[:, None]
    return out


def pose_change(trig, lam, directions, d_beta, lengths, grid, tip=None):
    """Derivatives of the pose (x_M, z_M, beta) (units of L_d and rad) along k directions of the state.

    The midpoint of the elastic tips is M' = sum_p lam_p W.(cos(phi_p), sin(phi_p)) / 2 (+ its
    base point); along a direction (d phi (M, 2, n, k) over all nodes, d beta (M, k), and
    d lam (M, 2) = the unit vectors of the columns ``lengths`` = (j_a, j_b), or None), by the chain rule,

        dx' = 1/2 sum_p [W.cos(phi_p) d lam_p - lam_p (W sin(phi_p)).d phi_p],
        dz' = 1/2 sum_p [W.sin(phi_p) d lam_p + lam_p (W cos(phi_p)).d phi_p],

    and the platform clamp c_1 (``tip`` (M,) in units of L_d, or None), which turns with
    beta, adds (-c_1 sin(beta), -c_1 cos(beta)) d beta. ``trig`` holds sin and cos of the
    nodal angles, (M, 2 = sin/cos, 2, n). Returns (M, 3, k).
    """
    n_poses, k = d_beta.shape
    weighted = 0.5 * lam[..., None] * grid.weights             # (M, 2, n)
    rows = trig * weighted[:, None]                            # (M, sin/cos, 2, n)
    rows[:, 0] *= -1.0
    change = np.empty((n_poses, 3, k))
    change[:, :2] = rows.reshape(n_poses, 2, -1) @ directions.reshape(n_poses, -1, k)
    if lengths is not None:
        sums = 0.5 * (trig @ grid.weights)                     # (M, sin/cos, 2)
        change[:, 0, lengths] += sums[:, 1]
        change[:, 1, lengths] += sums[:, 0]
    change[:, 2] = d_beta
    if tip is not None:                                        # sin and cos of the tips' angle, -beta
        change[:, 0] += (tip * trig[:, 0, 0, -1])[:, None] * d_beta
        change[:, 1] -= (tip * trig[:, 1, 0, -1])[:, None] * d_beta
    return change


def linearise(phi, globals_, lam, geo, clamps, grid):
    """One evaluation for the numerical IK: the Newton step, du/dlam, the corrected pose h~ and J = dh/dlam.

    At the state (phi, globals_) and the elastic lengths lam (units of L_d), one evaluation of
    R and its Jacobian gives the Newton step at fixed lengths du_0 = -R_u^-1 R, the
    derivatives du/dlam = -R_u^-1 R_lam (:func:`linear_solve`), the pose h = (x_M, z_M) / L_d
    and beta (Eq 9, the clamps (M, 2) = (c_0, c_1) included), the pose after the Newton
    correction h~ = h + h_u du_0 and the pose Jacobian J = h_lam + h_u du/dlam
    (:func:`pose_change`). At a solution (du_0 = 0) du/dlam and J are the implicit-function
    theorem's exact derivatives.

    Returns (d_phi (M, 2, n) over all nodes, d_globals (M, 3), tangent_phi (M, 2, n, 2),
    tangent_globals (M, 3, 2), corrected pose (M, 3), J (M, 3, 2)).
    """
    terms = _terms(phi, grid)
    equations = _equations(terms, globals_, lam, geo, grid, True, 2)
    step_interior, d_globals, tangent_phi, tangent_globals = linear_solve(equations, lam, geo, 2)
    n_poses = phi.shape[0]
    # The Newton step as a third direction beside the two lengths.
    directions = np.empty(tangent_phi.shape[:3] + (3,))
    directions[..., 1:] = tangent_phi
    directions[:, :, 0, 0] = 0.0
    directions[:, :, 1:-1, 0] = step_interior
    directions[:, :, -1, 0] = -d_globals[:, None, 0]
    d_beta = np.empty((n_poses, 3))
    d_beta[:, 0] = d_globals[:, 0]
    d_beta[:, 1:] = tangent_globals[:, 0]
    trig, sums = terms[:2]
    base, tip = clamps[:, 0], clamps[:, 1]
    change = pose_change(trig, lam, directions, d_beta, slice(1, 3), grid, tip)
    # The pose (Eq 9): M' = (A' + B') / 2 from the elastic tips, shifted by the clamps.
    corrected = np.empty((n_poses, 3))
    corrected[:, 0] = 0.5 * (lam[:, 0] * sums[:, 1, 0] + lam[:, 1] * sums[:, 1, 1]) + base + tip * trig[:, 1, 0, -1]
    corrected[:, 1] = 0.5 * (lam[:, 0] * sums[:, 0, 0] + lam[:, 1] * sums[:, 0, 1] - 1.0) + tip * trig[:, 0, 0, -1]
    corrected[:, 2] = globals_[:, 0]
    corrected += change[..., 0]
    return directions[..., 0], d_globals, tangent_phi, tangent_globals, corrected, change[..., 1:]


def sensitivities(phi, globals_, lam, geo, grid):
    """d phi/d theta (M, 2, n, 4) and d globals/d theta (M, 3, 4) at converged states.

    theta = (lam_a, lam_b, omega, kappa).

    One evaluation of the Jacobian at the solution and the implicit-function theorem
    (:func:`linear_solve`), in chunks; the Newton step it also gives is not applied.
    """
    tangents = np.empty(phi.shape + (4,)), np.empty(globals_.shape + (4,))
    for part in chunks(phi.shape[0]):
        equations = collocation_equations(phi[part], globals_[part], lam[part], geo[part], grid, True, 4)
        tangents[0][part], tangents[1][part] = linear_solve(equations, lam[part], geo[part], 4)[2:]
    return tangents


def physical_jacobians(phi, lam, tangent_phi, tangent_globals, L_d, tip, grid):
    """d(x_M, z_M, beta)/d(L_a, L_b) (M, 3, 2) and /d(w, c_0, c_1, kappa) (M, 3, 4), mm/mm, rad/mm, mm and rad.

    From the state's derivatives with respect to theta = (lam_a, lam_b, omega, kappa)
    (:func:`sensitivities`; with only the two lengths, only the first result, the second
    None). The pose in mm is P = L_d M'(theta) + (c_0 + c_1 cos(beta), -c_1 sin(beta)), beta(theta),
    with theta = ((L_a - c_0 - c_1) / L_d, (L_b - c_0 - c_1) / L_d, w / L_d, kappa). With
    K = dP/dtheta (including the platform clamp's turn with beta, ``tip`` (M,) in mm):
    dP/dL_a = K_0 / L_d, dP/dL_b = K_1 / L_d, dP/dw = K_2 / L_d, dP/dkappa = K_3,
    dP/dc_0 = -(K_0 + K_1) / L_d + (1, 0, 0), dP/dc_1 = -(K_0 + K_1) / L_d + (cos beta, -sin beta, 0).
    """
    sensitivity = pose_change(_terms(phi, grid)[0], lam, tangent_phi, tangent_globals[:, 0], slice(0, 2), grid)
    beta = -phi[:, 0, -1]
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
