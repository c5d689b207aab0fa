"""The equilibrium model's solver core: the collocation equations of Section 2, their Newton step and derivatives.

The forward model (:mod:`.forward`) and the numerical IK (:mod:`.numerical_ik`,
:mod:`.levenberg_marquardt`) both solve the same discretised equations R(u, theta) = 0:
Eq 1 for each panel at the interior Chebyshev–Lobatto nodes (the rows of
:func:`.elastica.elastica_rows`), the closure of Eq 10 and the platform's moment balance.
Everything here is written once over a batch axis of M poses; a single pose is a batch of one.

A batch is dimensionless: lengths in units of L_d, forces in units of EI_A / L_d^2.

- ``phi`` (M, 2, n): the tangent angles of panels A and B at the nodes of their elastic
  parts; ``phi[..., 0] = 0`` (clamped at the rollers) and ``phi[..., -1] = -beta`` (clamped
  perpendicular to the platform) hold in every iterate, so the unknowns u are the interior
  angles and ``globals_`` (M, 3) = (beta, P_x, P_z);
- ``lam`` (M, 2): the elastic lengths (l_a, l_b) / L_d, l = L - c_0 - c_1;
- ``geo`` (M, 3): (omega, 1, kappa) = (w / L_d, EI_A / EI_A, EI_B / EI_A);
- ``clamps`` (M, 2): (c_0, c_1) / L_d (they shift the pose, not the equations).

A single pose costs numpy's overhead per call, not arithmetic (its arrays have ~20 entries):
the equations are written in few whole-array operations, the same for every batch size. What
depends on the lengths alone is computed once per Newton solve, in one product
(:class:`_Coefficients`); the arrays of an evaluation are allocated once per solve with their
constant entries (:class:`_Workspace`); both rows of Eq 1's load come out of one matrix product,
and G with the 3 x 3 border of the Jacobian out of another; the Newton step and du/dtheta come
back as directions over all nodes (zero at the rollers, -d beta at the tips), so that a state
u (M, 2 n + 3) moves by one addition and keeps its boundary conditions.

Internal API (for the modules of :mod:`flexpanel.equilibrium`):

- :func:`constant_curvature`: the cold start, both panels bent uniformly;
- :func:`collocation_equations`: R and, if asked, its Jacobian blocks (and dR/dtheta);
- :func:`linear_solve`: the Newton step by block elimination of the panels, and du/dtheta
  by the implicit-function theorem;
- :func:`newton`, :func:`newton_states`: Newton's method on a batch, each pose to its own tolerance;
  :func:`runaway_weights`, :func:`runaway_size`: what a runaway iteration is judged by (forces in units of
  the stiffer panel's EI, so that a pose and its mirror image are judged alike);
- :func:`residuals`, :func:`residual_limit`: the largest equation residual and what converged means;
  :func:`panel_sums`: the sums of the panels' angles the pose is made of;
- :func:`pose_change`: the derivatives of the platform pose along directions of the state;
- :func:`linearise`, :func:`linearise_state`: one evaluation for the numerical IK (Newton step, du/dlam,
  corrected pose, pose Jacobian);
- :func:`as_state`, :func:`state_parts`, :func:`tangents_of`: a state u (M, 2 n + 3), phi at all nodes
  then the globals, and directions in the same layout;
- :func:`sensitivities`, :func:`physical_jacobians`: the exact pose Jacobians in mm;
- :func:`stacked_solve`: stacked linear solves (numpy's, without its wrapper);
- :func:`chunks`: the slices in which large batches are solved;
- :data:`RUNAWAY`, :data:`RESIDUAL_LIMIT`, :data:`PANEL_SIGN`, :data:`BASE_Z`.
"""

from __future__ import annotations

import threading

import numpy as np
from numpy.linalg import _umath_linalg

from .collocation import chebyshev_grid

# numpy.linalg.solve's own stacked solver (a generalised ufunc over (m, m), (m, k)), called without the
# Python wrapper around it: its checks cost as much as the factorisation of these small systems, and
# under np.errstate(invalid="ignore") a singular system gives nan instead of raising (stacked_solve).
_solve = _umath_linalg.solve

__all__ = [
    "RUNAWAY", "RESIDUAL_LIMIT", "PANEL_SIGN", "BASE_Z", "CHUNK", "constant_curvature", "collocation_equations",
    "linear_solve", "newton", "newton_states", "runaway_weights", "runaway_size", "residuals", "residual_limit",
    "panel_sums", "pose_change", "linearise", "linearise_state", "sensitivities", "physical_jacobians",
    "stacked_solve", "chunks", "as_state", "state_parts", "tangents_of",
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

# (cos, sin) reversed and signed: (-sin, cos), the derivative of (cos, sin) of an angle.
_TURN = np.array([[-1.0], [1.0]])
# The (-p_z, p_x) row of the load matrix from (p_z, p_x).
_SWAP = np.array([-1.0, 1.0])
#: The terms G and dG/dglobals are combinations of, per pose: cos and sin of the tip angle, both rows of
#: Eq 1's load at the tip, 1, then per panel W.cos(phi), W.sin(phi) and phi_sigma(1) (the panel's sums).
_TERMS = 11
_TURN.setflags(write=False)
_SWAP.setflags(write=False)


def chunks(n_poses):
    """The slices of a batch of ``n_poses`` in chunks of :data:`CHUNK`."""
    return [slice(start, start + CHUNK) for start in range(0, n_poses, CHUNK)]


class _Operators:
    """The grid's matrices as the equations use them (cached on the grid by :func:`_operators`).

    A state u (M, 2 n + 3) holds phi of both panels at all nodes, then (beta, p_x, p_z);
    ``nodes`` = 2 n is where its globals begin.
    """

    def __init__(self, grid):
        n = grid.n_nodes
        self.n, self.m = n, n - 2
        self.nodes, self.size = 2 * n, 2 * n + 3
        # phi @ rows: D2 phi at the interior nodes (Eq 1's rows), then phi_sigma(1) (the end moments).
        self.rows = np.ascontiguousarray(np.column_stack([grid.D2[1:-1].T, grid.D[-1]]))
        self.D2_interior = np.ascontiguousarray(grid.D2[1:-1, 1:-1])
        self.D2_diagonal = np.ascontiguousarray(np.diagonal(self.D2_interior))
        self.tip_column = -np.array(grid.D2[1:-1, -1])           # d(Eq 1 rows)/d beta through phi(L) = -beta
        self.weights = np.asarray(grid.weights)
        self.pattern, self.segments = _coefficient_pattern(grid)


def _operators(grid):
    operators = getattr(grid, "_operators", None)
    if operators is None:
        operators = _Operators(grid)
        object.__setattr__(grid, "_operators", operators)
    return operators


def residual_limit(grid):
    """The largest equation residual of a converged state (:data:`RESIDUAL_LIMIT`, or the round-off of D2)."""
    limit = getattr(grid, "_residual_limit", None)
    if limit is None:
        limit = max(RESIDUAL_LIMIT, ROUNDOFF_FACTOR * float(np.abs(grid.D2).max()))
        object.__setattr__(grid, "_residual_limit", limit)
    return limit


# --------------------------------------------------------------------------------------
# What the equations need of the lengths and the geometry
# --------------------------------------------------------------------------------------
#: The powers of the lengths the coefficients are linear in, per pose: (1, omega, lam_a, lam_b, lam_a^2,
#: lam_b^2 / kappa, 1 / lam_a, kappa / lam_b, 1 / lam_b, 1 / lam_a^2, kappa / lam_b^2).
_POWERS = 11
#: The coefficients of :class:`_Coefficients` in order (see :func:`_coefficient_pattern`); the residual
#: alone needs the first three.
_SEGMENTS = ("scale", "border", "scale_turned", "node_weights", "slope_rows", "length_factor", "params", "half_lam",
             "pose_weights")
_RESIDUAL_SEGMENTS = 2


def _coefficient_pattern(grid):
    """The matrix (11, k) that maps the powers of the lengths (:data:`_POWERS`) to the coefficients, in order.

    With w_p = s_p lam_p (s = :data:`PANEL_SIGN`) and k_p = EI_p / EI_A / lam_p per panel:
    ``scale`` lam_p^2 s_p EI_A / EI_p (Eq 1's load per the panel's own EI); ``border`` G and dG/dglobals
    as combinations of the terms of :data:`_TERMS` (rows G_0, G_1, G_2, then dG/dglobals row by row;
    see :func:`_equations`): in omega, tip_w = (lam_a - lam_b) W_tip and c = D_tip (k_a + k_b) for the
    tip's terms, w_p and k_p for the closure's sums and the end moments; ``scale_turned`` (-1, 1) x scale and
    ``node_weights`` (-1, 1) x w_p W at the interior nodes (they multiply (sin, cos): d(cos, sin)/d phi),
    ``slope_rows`` k_p D(1) at the interior nodes; ``length_factor`` -2 / lam_p; ``params``
    (s_p, s_p, -k_p / lam_p) (dG/dlam); ``half_lam`` lam_p / 2 and ``pose_weights`` (-1, 1) x lam_p W / 2
    (the pose, Eq 9, and its derivative).
    Returns the pattern and the segments (name, first column, end, shape per pose).
    """
    n, m = grid.n_nodes, grid.n_nodes - 2
    weights, weights_interior, slope_interior = grid.weights, grid.weights[1:-1], grid.D[-1, 1:-1]
    weight_tip, slope_tip = float(grid.weights[-1]), float(grid.D[-1, -1])
    shapes = {"scale": (2, 1), "border": (12, _TERMS), "scale_turned": (2, 2, 1),
              "node_weights": (2, 2, m), "slope_rows": (2, m), "length_factor": (2, 1), "params": (2, 3),
              "half_lam": (1, 2), "pose_weights": (2, 2, n)}
    blocks = {name: np.zeros((_POWERS,) + shape) for name, shape in shapes.items()}
    blocks["scale"][4, 0], blocks["scale"][5, 1] = 1.0, -1.0
    blocks["scale_turned"][4, 0, :, 0], blocks["scale_turned"][5, 1, :, 0] = (-1.0, 1.0), (1.0, -1.0)
    border = blocks["border"]
    for row, column, sign in ((0, 1, 1), (1, 0, -1), (2, 3, -1), (3, 0, -1), (6, 1, -1), (9, 2, -1),
                              (10, 0, -1), (11, 1, -1)):
        border[1, row, column] = sign                          # omega
    border[2, 3, 1], border[3, 3, 1] = weight_tip, -weight_tip  # dG_0/d beta: + tip_w sin(-beta)
    border[2, 6, 0], border[3, 6, 0] = -weight_tip, weight_tip  # dG_1/d beta: - tip_w cos(beta)
    border[6, 9, 4] = border[7, 9, 4] = -slope_tip              # dG_2/d beta: - c
    border[0, 1, 4] = 1.0                                       # G_1: the rollers are L_d apart
    # Eq 10's closure, sum_p w_p W.(cos, sin)(phi_p), and the end moments sum_p k_p phi_p'(1).
    border[2, 0, 5], border[3, 0, 8], border[2, 1, 6], border[3, 1, 9] = 1.0, -1.0, 1.0, -1.0
    border[6, 2, 7], border[7, 2, 10] = 1.0, 1.0
    turn = np.array([-1.0, 1.0])[:, None]
    blocks["node_weights"][2, 0], blocks["node_weights"][3, 1] = turn * weights_interior, -turn * weights_interior
    blocks["slope_rows"][6, 0], blocks["slope_rows"][7, 1] = slope_interior, slope_interior
    blocks["length_factor"][6, 0], blocks["length_factor"][8, 1] = -2.0, -2.0
    params = blocks["params"]
    params[0, 0, :2], params[0, 1, :2], params[9, 0, 2], params[10, 1, 2] = 1.0, -1.0, -1.0, -1.0
    blocks["half_lam"][2, 0, 0], blocks["half_lam"][3, 0, 1] = 0.5, 0.5
    pose_weights = blocks["pose_weights"]                      # (x/z, panel, node)
    pose_weights[2, :, 0], pose_weights[3, :, 1] = 0.5 * turn * weights, 0.5 * turn * weights
    pattern = np.concatenate([blocks[name].reshape(_POWERS, -1) for name in _SEGMENTS], axis=1)
    pattern.setflags(write=False)
    bounds = np.cumsum([0] + [int(np.prod(shapes[name])) for name in _SEGMENTS])
    segments = {name: (int(begin), int(end), shapes[name]) for name, begin, end in zip(_SEGMENTS, bounds, bounds[1:])}
    return pattern, segments


class _Coefficients:
    """What the equations need of the lengths and the geometry alone, per pose (fixed during a Newton solve).

    The arrays named in :data:`_SEGMENTS` (see :func:`_coefficient_pattern`), views of one
    (M, k) array ``values`` made when first asked for, and ``lam``, ``geo``.
    """

    def __init__(self, values, lam, geo, segments):
        self.values, self.lam, self.geo, self.segments = values, lam, geo, segments

    def __getattr__(self, name):
        if name not in _SEGMENTS:
            raise AttributeError(name)
        begin, end, shape = self.segments[name]
        view = self.values[:, begin:end].reshape((self.values.shape[0],) + shape)
        setattr(self, name, view)
        return view

    def subset(self, keep):
        """The coefficients of the poses ``keep`` (a mask or indices)."""
        return _Coefficients(self.values[keep], self.lam[keep], self.geo[keep], self.segments)


def _coefficients(lam, geo, ops, jacobian=True):
    """The :class:`_Coefficients` of the poses (lam (M, 2), geo (M, 3)); without ``jacobian`` only those of R.

    One product: the powers of the lengths (:data:`_POWERS`) times :func:`_coefficient_pattern`.
    """
    powers = np.empty((lam.shape[0], _POWERS))
    powers[:, 0] = 1.0
    powers[:, 1] = geo[:, 0]
    powers[:, 2:4] = lam
    np.multiply(lam, lam, out=powers[:, 4:6])
    powers[:, 5] /= geo[:, 2]
    np.divide(geo[:, 1:], lam, out=powers[:, 6:8])
    np.divide(1.0, lam[:, 1], out=powers[:, 8])
    np.divide(powers[:, 6:8], lam, out=powers[:, 9:11])
    pattern = ops.pattern if jacobian else ops.pattern[:, :ops.segments[_SEGMENTS[_RESIDUAL_SEGMENTS]][0]]
    return _Coefficients(powers @ pattern, lam, geo, ops.segments)


# --------------------------------------------------------------------------------------
# Eqs 1 and 10: the collocation equations and their Jacobian
# --------------------------------------------------------------------------------------
def constant_curvature(lam, geo, grid, out=None):
    """Starting state: both panels bent uniformly by theta = (l_a - l_b) / L_d.

    The panels' end moments, -theta / l each (times each panel's stiffness), are balanced
    by a force perpendicular to AB (moment balance of the platform; in units of L_d).
    Returns phi (M, 2, n) and globals_ (M, 3), written into ``out`` = (phi, globals_) if given.
    """
    if out is None:
        out = (np.empty(lam.shape + (grid.n_nodes,)), np.empty((lam.shape[0], 3)))
    phi, globals_ = out
    theta = np.subtract(lam[:, 0], lam[:, 1], out=globals_[:, 0])
    np.multiply(-theta[:, None], grid.nodes, out=phi[:, 0])
    phi[:, 1] = phi[:, 0]
    couple = -theta * np.add.reduce(geo[:, 1:] / lam, axis=1) / geo[:, 0]
    np.multiply(couple, np.cos(theta), out=globals_[:, 1])
    np.multiply(-couple, np.sin(theta), out=globals_[:, 2])
    return phi, globals_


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
    """
    ops = _operators(grid)
    coefficients = _coefficients(lam, geo, ops, with_jacobian)
    workspace = _Workspace(phi.shape[0], ops, n_params, coefficients) if with_jacobian else None
    with np.errstate(all="ignore"):
        return _equations(phi, globals_, coefficients, ops, workspace, n_params)


class _Workspace:
    """The arrays of an evaluation of M poses, their constant entries set once (Newton's iterations reuse them).

    ``trig`` (M, 2, 2 = cos/sin, n) and ``terms`` (M, 11, 1) of :func:`_terms`; Eq 1's load matrix
    ``force`` (M, 1, 2, 2) of :func:`_equations`; the
    Jacobian's blocks ``rhs`` (M, 2, n - 2, 4 or 5), ``dF`` (M, 2, n - 2, n - 2) and dG over all
    nodes, ``dG_nodes`` (M, 3, 2, n) (zero at the rollers and tips; its moment row depends on the
    lengths: :meth:`lengths`); and for :func:`_eliminate` the eliminated columns over all nodes,
    ``eliminated`` (M, 2, n, columns) (zero at the rollers; the tip's row picks the beta column),
    the Schur right-hand sides ``right`` (M, 3, k) and the back substitution's ``combination``
    (M, 2, k, columns), k = 1 + n_params.
    """

    def __init__(self, n_poses, ops, n_params, coefficients=None):
        n, m, k = ops.n, ops.m, 1 + n_params
        columns = 5 if n_params else 4
        self.n_params = n_params
        self.trig = np.empty((n_poses, 2, 2, n))
        self.terms = np.empty((n_poses, _TERMS, 1))
        self.terms[:, 4] = 1.0
        self.force = np.empty((n_poses, 1, 2, 2))
        self.rhs = np.empty((n_poses, 2, m, columns))
        self.rhs[..., 1] = ops.tip_column
        self.dF = np.empty((n_poses, 2, m, m))
        self.dF[...] = ops.D2_interior
        self.diagonal = self.dF.reshape(n_poses, 2, m * m)[..., ::m + 1]
        self.dG_nodes = np.zeros((n_poses, 3, 2, n))
        self.dG = self.dG_nodes[..., 1:-1].swapaxes(1, 2)    # (M, 2, 3, n - 2)
        self.eliminated = np.zeros((n_poses, 2, n, columns))
        self.eliminated[:, :, -1, 1] = 1.0                    # the tip's angle is -beta: -(d beta)
        self.right = np.empty((n_poses, 3, k))
        self.combination = np.zeros((n_poses, 2, k, columns))
        self.combination[:, :, 0, 0] = -1.0                  # -dF^-1 F for the step; the own panel's column for
        if n_params:                                          # each length's derivative (kappa: _eliminate)
            self.combination[:, 0, 1, 4] = self.combination[:, 1, 2, 4] = -1.0
        if coefficients is not None:
            self.lengths(coefficients)

    def lengths(self, coefficients):
        """Set what depends on the lengths: the moment row of dG."""
        self.dG[:, :, 2] = coefficients.slope_rows
        return self


#: Batches up to this size keep their workspace between calls (each thread its own): allocating it and
#: setting its constants costs as much there as a Newton iteration's arithmetic. Larger ones make their own.
_KEPT = 8
_KEPT_WORKSPACES = threading.local()


def _workspace(n_poses, ops, n_params, coefficients):
    """The :class:`_Workspace` for an evaluation (reused for small batches), with the lengths of ``coefficients``."""
    if n_poses > _KEPT:
        return _Workspace(n_poses, ops, n_params, coefficients)
    kept = getattr(_KEPT_WORKSPACES, "by_size", None)
    if kept is None:
        kept = _KEPT_WORKSPACES.by_size = {}
    workspace = kept.get((ops.n, n_poses, n_params))
    if workspace is None:
        workspace = kept[ops.n, n_poses, n_params] = _Workspace(n_poses, ops, n_params)
    return workspace.lengths(coefficients)


def _terms(phi, ops, workspace=None):
    """cos and sin of the nodal angles (M, 2 panels, 2 = cos/sin, n); the terms of :data:`_TERMS` (M, 11, 1),
    of which the panels' sums are filled in (as ``sums`` (M, 2, 3) = W.cos, W.sin and phi_sigma(1) per panel,
    a view); and phi's linear images: D2 phi at the interior nodes and phi_sigma(1) (M, 2, n - 1)."""
    if workspace is None:
        trig, terms = np.empty((phi.shape[0], 2, 2, ops.n)), np.empty((phi.shape[0], _TERMS, 1))
        terms[:, 4] = 1.0
    else:
        trig, terms = workspace.trig, workspace.terms
    sums = terms[:, 5:, 0].reshape(phi.shape[0], 2, 3)
    np.cos(phi, out=trig[:, :, 0])
    np.sin(phi, out=trig[:, :, 1])
    linear = phi @ ops.rows
    np.matmul(trig, ops.weights, out=sums[:, :, :2])
    sums[:, :, 2] = linear[:, :, -1]
    return trig, terms, linear


def _sums(terms):
    """The panels' sums (M, 2, 3) in the terms of :func:`_terms` (a view)."""
    return terms[:, 5:, 0].reshape(terms.shape[0], 2, 3)


def _equations(phi, globals_, c, ops, workspace=None, n_params=0, state_terms=None, out=None):
    """:func:`collocation_equations` with the :class:`_Coefficients` (and the state's :func:`_terms` if known).

    Without a :class:`_Workspace` returns (F, G) (written into ``out`` = (F, G (M, 3, 1)) if given);
    with one the equations' tuple (written into it).
    """
    trig, terms, linear = _terms(phi, ops, workspace) if state_terms is None else state_terms
    n_poses, m = phi.shape[0], ops.m
    # Eq 1's load, both rows at once: (p_x sin - p_z cos, p_x cos + p_z sin) = [[-p_z, p_x], [p_x, p_z]] (cos, sin).
    force = np.empty((n_poses, 1, 2, 2)) if workspace is None else workspace.force
    np.multiply(globals_[:, :0:-1], _SWAP, out=force[:, 0, 0])
    force[:, 0, 1] = globals_[:, 1:]
    loads = force @ trig                                        # (M, 2, 2, n), per unit of the panel's scale
    # The tip's terms: cos, sin of the tip angle -beta and both load rows there (the same for both panels).
    terms[:, :2, 0] = trig[:, 0, :, -1]
    terms[:, 2:4, 0] = loads[:, 0, :, -1]
    # Eq 10's closure and the moments of the platform (G), and dG/dglobals, in one product.
    if workspace is None:
        G = np.matmul(c.border[:, :3], terms, out=None if out is None else out[1])[..., 0]
        F = np.subtract(linear[..., :m], c.scale * loads[:, :, 0, 1:-1], out=None if out is None else out[0])
        return F, G                                             # Eq 1
    border = c.border @ terms
    G = border[:, :3, 0]
    load = c.scale * loads[:, :, 0, 1:-1]

    rhs, dF, dG = workspace.rhs, workspace.dF, workspace.dG
    F = np.subtract(linear[..., :m], load, out=rhs[..., 0])     # Eq 1
    turned = trig[:, :, ::-1, 1:-1]                             # (sin, cos): with (-1, 1), d(cos, sin)/d phi
    np.multiply(c.scale_turned, turned, out=rhs[..., 2:4].swapaxes(-1, -2))
    np.subtract(ops.D2_diagonal, c.scale * loads[:, :, 1, 1:-1], out=workspace.diagonal)
    np.multiply(c.node_weights, turned, out=dG[:, :, :2])
    equations = (F, G, rhs, dF, dG, border[:, 3:, 0].reshape(n_poses, 3, 3))
    if not n_params:
        return equations
    # Sensitivity to the parameters (the lengths: for the predictor of warm starts along a
    # path and the pose Jacobian; omega and kappa: for the geometry Jacobian).
    np.multiply(c.length_factor, load, out=rhs[..., 4])
    sums = _sums(terms)
    dG_params = np.empty((n_poses, 3, n_params))
    np.multiply(c.params, sums, out=dG_params[..., :2].swapaxes(1, 2))
    if n_params == 4:
        # d/d omega: (-sin(beta), -cos(beta), sin(beta) p_z - cos(beta) p_x); d/d kappa: phi_b'(1) / lam_b.
        np.multiply(terms[:, [1, 0, 3], 0], [1.0, -1.0, -1.0], out=dG_params[..., 2])
        dG_params[:, :2, 3] = 0.0
        np.divide(sums[:, 1, 2], c.lam[:, 1], out=dG_params[:, 2, 3])
    return equations + (dG_params,)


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
    ops = _operators(chebyshev_grid(equations[0].shape[-1] + 2))
    workspace = _Workspace(lam.shape[0], ops, n_params)
    workspace.dG[...] = equations[4]
    with np.errstate(all="ignore"):
        directions = _eliminate(equations, ops, workspace, _kappa_factor(lam, geo, n_params))
    d_phi = _angles(directions[:, 0], ops)[..., 1:-1]
    if not n_params:
        return d_phi, directions[:, 0, ops.nodes:]
    return (d_phi, directions[:, 0, ops.nodes:]) + tangents_of(directions[:, 1:])


def _kappa_factor(lam, geo, n_params):
    """dF_b/dkappa over dF_b/dlam_b, -lam_b / (2 kappa), for the fourth parameter (else None)."""
    return -lam[:, 1] / (2 * geo[:, 2]) if n_params == 4 else None


def _angles(state, ops):
    """The nodal angles (..., 2, n) of states or directions (..., 2 n + 3) (a view)."""
    return state[..., :ops.nodes].reshape(state.shape[:-1] + (2, ops.n))


def state_parts(state):
    """The nodal angles (..., 2, n) and the globals (..., 3) of states or directions (..., 2 n + 3) (views)."""
    nodes = state.shape[-1] - 3
    return state[..., :nodes].reshape(state.shape[:-1] + (2, nodes // 2)), state[..., nodes:]


def as_state(phi, globals_):
    """States (M, 2 n + 3) from nodal angles (M, 2, n) and globals (M, 3) (a new array)."""
    n_poses, nodes = phi.shape[0], 2 * phi.shape[-1]
    state = np.empty((n_poses, nodes + 3))
    state[:, :nodes] = phi.reshape(n_poses, nodes)
    state[:, nodes:] = globals_
    return state


def tangents_of(directions):
    """d phi/d theta (M, 2, n, k) and d globals/d theta (M, 3, k) of directions (M, k, 2 n + 3) (views)."""
    angles, globals_ = state_parts(directions)
    return angles.transpose(0, 2, 3, 1), globals_.swapaxes(1, 2)


def _eliminate(equations, ops, workspace, kappa_factor=None, directions=None):
    """:func:`linear_solve`'s elimination: the directions (M, 1 + n_params, 2 n + 3) in the layout of a state.

    Row 0 is the Newton step, rows 1.. du/dtheta: the angles over all nodes (0 at the rollers,
    -d beta at the tips, so that a state plus a direction keeps its boundary conditions), then
    the globals. ``workspace`` holds dG over all nodes; ``directions``: an array to write them into,
    else a new one.
    """
    G, rhs, dF = equations[1:4]
    dG_globals = equations[5]
    n_params = workspace.n_params
    n_poses, k, n = G.shape[0], 1 + n_params, ops.n
    eliminated = workspace.eliminated                         # (M, 2, n, columns), over all nodes
    _solve(dF, rhs, out=eliminated[:, :, 1:-1])
    # dG dF^-1 [F, dF/dglobals, ...], summed over the panels in one product.
    reduced = workspace.dG_nodes.reshape(n_poses, 3, 2 * n) @ eliminated.reshape(n_poses, 2 * n, -1)
    right = workspace.right
    np.subtract(reduced[..., 0], G, out=right[..., 0])
    if n_params:
        dG_params = equations[6]
        by_panel = workspace.dG @ eliminated[:, :, 1:-1, 4:]   # each panel's own dF/dlam column
        np.subtract(by_panel[..., 0].swapaxes(1, 2), dG_params[..., :2], out=right[..., 1:3])
        if n_params == 4:
            np.negative(dG_params[..., 2], out=right[..., 3])
            np.subtract(kappa_factor[:, None] * by_panel[:, 1, :, 0], dG_params[..., 3], out=right[..., 4])
    solved = _solve(dG_globals - reduced[..., 1:4], right)    # (M, 3, k): d globals (/d theta)
    # Back to the angles: d phi = -dF^-1 F - dF^-1 dF/dglobals d globals for the step, and for each derivative
    # the same with the own panel's dF/dtheta column: one product of combinations with the eliminated columns
    # (whose rows at the rollers are zero and at the tips pick -d beta).
    combination = workspace.combination
    np.negative(solved.swapaxes(1, 2)[:, None], out=combination[..., 1:4])
    if n_params == 4:
        combination[:, 1, 4, 4] = -kappa_factor
    if directions is None:
        directions = np.empty((n_poses, k, ops.size))
    np.matmul(combination, eliminated.swapaxes(-1, -2), out=_angles(directions, ops).swapaxes(1, 2))
    directions[..., ops.nodes:] = solved.swapaxes(1, 2)
    return directions


def stacked_solve(matrices, rhs):
    """Solve the stacked systems ``matrices[i] x = rhs[i]``; nan for a singular one (no exception).

    numpy.linalg.solve's stacked solver called directly (:data:`_solve`): numpy.linalg.solve's
    wrapper costs about as much as the factorisation of the small systems here, and raises for
    a whole stack when one system is singular. tests/equilibrium/test_solver.py compares this
    with :func:`numpy.linalg.solve`.
    """
    with np.errstate(all="ignore"):
        return _solve(matrices, rhs)


# --------------------------------------------------------------------------------------
# Newton's method and the residual check
# --------------------------------------------------------------------------------------
def newton(phi, globals_, lam, geo, grid, tol, max_iter, tangents=None, with_residuals=False):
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
    runaway) and the iteration count per pose, (M,) each; ``with_residuals`` also the
    :func:`residuals` of the states reached and their panels' sums. :func:`newton_states`
    is the same on states (M, 2 n + 3).
    """
    state = as_state(phi, globals_)
    out = newton_states(state, lam, geo, grid, tol, max_iter, tangents, with_residuals)
    phi[...], globals_[...] = state_parts(state)
    return out


def newton_states(state, lam, geo, grid, tol, max_iter, tangents=None, with_residuals=False):
    """:func:`newton` on states (M, 2 n + 3), updated in place."""
    ops = _operators(grid)
    n_poses = lam.shape[0]
    status, nit = np.empty(n_poses, dtype=int), np.empty(n_poses, dtype=int)
    residual, sums = (np.empty(n_poses), np.empty((n_poses, 2, 3))) if with_residuals else (None, None)
    with np.errstate(all="ignore"):
        for part in chunks(n_poses) if n_poses > CHUNK or n_poses == 0 else (slice(None),):   # none for no pose
            sub_tangents = None if tangents is None else (tangents[0][part], tangents[1][part])
            results = None if residual is None else (residual[part], sums[part])
            status[part], nit[part] = _newton_chunk(state[part], lam[part], geo[part], ops, tol, max_iter,
                                                    sub_tangents, results)
    return (status, nit) if residual is None else (status, nit, residual, sums)


_max = np.maximum.reduce


def _newton_chunk(state, lam, geo, ops, tol, max_iter, tangents, results=None):
    """:func:`newton` on at most a chunk of states (M, 2 n + 3), updated in place (the iterating ones compacted
    as poses finish); ``tangents`` as there, ``results`` (residual (M,), sums (M, 2, 3)) arrays to fill."""
    n_poses = state.shape[0]
    status = np.ones(n_poses, dtype=int)
    nit = np.zeros(n_poses, dtype=int)
    # Working copies of the poses still iterating; finished poses are written back.
    index, current = np.arange(n_poses), state
    n_params = 0 if tangents is None else 2
    coefficients = _coefficients(lam, geo, ops)
    workspace = _workspace(n_poses, ops, n_params, coefficients)
    directions = np.empty((n_poses, 1 + n_params, ops.size))
    previous = np.full(n_poses, np.inf)
    floor = max(tol, FLOOR)
    weights = runaway_weights(geo, ops.size)
    for iteration in range(1, max_iter + 1):
        equations = _equations(_angles(current, ops), current[:, ops.nodes:], coefficients, ops, workspace,
                               n_params)
        _eliminate(equations, ops, workspace, directions=directions)
        step_ = directions[:, 0]
        current += step_                                       # the boundary conditions move with the state
        step = _max(np.abs(step_), axis=1)
        runaway = ~(runaway_size(step_, current, weights, step) < RUNAWAY)     # nan: runaway
        # Error left ~ C step^2 with C = max(1, step / previous^2) (1 at the first step).
        left = np.maximum(step * step, step**3 / (previous * previous))
        done = ((step <= 0.5 * previous) & (left <= tol)) | (step <= floor)
        finished = done | runaway
        last = iteration == max_iter
        if last or finished.any():
            every = last or finished.all()
            written = index if every else index[finished]
            nit[written] = iteration
            reached = current if every else current[finished]
            if current is not state:
                state[written] = reached
            if n_params:
                tangents[0][written], tangents[1][written] = tangents_of((directions if every else
                                                                          directions[finished])[:, 1:])
            if results is not None:
                results[0][written], results[1][written] = _residual(
                    _angles(reached, ops), reached[:, ops.nodes:], coefficients if every else
                    coefficients.subset(finished), ops)
            status[index[done & ~runaway]] = 0
            status[index[runaway]] = 2
            if every:
                return status, nit
            keep = ~finished
            index, current, previous, directions = index[keep], current[keep], step[keep], directions[keep]
            weights = None if weights is None else weights[keep]
            coefficients = coefficients.subset(keep)
            workspace = _workspace(index.size, ops, n_params, coefficients)
        else:
            previous = step
    return status, nit


def runaway_weights(geo, size):
    """Weights (M, size) of a state's entries in the runaway test, or None where they are all 1.

    The forces are in units of EI_A / L_d^2; the test takes them in units of the stiffer panel's
    EI (weight 1 / max(1, kappa)), so that a pose and its mirror image (lengths swapped, kappa
    inverted, whose forces in its own units are those divided by kappa) are judged alike.
    """
    kappa = geo[:, 2]
    if not (kappa > 1.0).any():
        return None
    weights = np.ones((geo.shape[0], size))
    weights[:, size - 2:] = (1.0 / np.maximum(kappa, 1.0))[:, None]
    return weights


def runaway_size(step, state, weights, step_size=None):
    """The size (M,) a runaway is judged by: the larger of the step's and the globals' largest entries (weighted).

    ``step_size`` the step's unweighted largest entry, if known (used where ``weights`` is None).
    """
    size = step.shape[1]
    if weights is None:
        step_size = _max(np.abs(step), axis=1) if step_size is None else step_size
        return np.maximum(step_size, _max(np.abs(state[:, size - 3:]), axis=1))
    return np.maximum(_max(np.abs(step) * weights, axis=1),
                      _max(np.abs(state[:, size - 3:]) * weights[:, size - 3:], axis=1))


def residuals(phi, globals_, lam, geo, grid, with_sums=False):
    """Largest absolute equation residual per pose (M,), nan where not finite.

    With ``with_sums`` also each panel's (W.cos(phi), W.sin(phi), phi_sigma(1)) (M, 2, 3), from
    which the pose follows (Eqs 9-10: :func:`.forward.forward_result`).
    """
    ops = _operators(grid)
    with np.errstate(all="ignore"):
        residual, sums = _residual(phi, globals_, _coefficients(lam, geo, ops, False), ops)
    return (residual, sums) if with_sums else residual


def _residual(phi, globals_, coefficients, ops):
    """:func:`residuals` (and the panels' sums) with the :class:`_Coefficients`."""
    n_poses, m = phi.shape[0], ops.m
    equations = np.empty((n_poses, 2 * m + 3))                 # F, then G
    state_terms = _terms(phi, ops)
    F, G = _equations(phi, globals_, coefficients, ops, state_terms=state_terms,
                      out=(equations[:, :2 * m].reshape(n_poses, 2, m), equations[:, 2 * m:, None]))
    residual = _max(np.abs(equations), axis=1)
    residual[~np.isfinite(residual)] = np.nan
    return residual, _sums(state_terms[1])


def panel_sums(phi, grid):
    """Each panel's (W.cos(phi), W.sin(phi), phi_sigma(1)) (M, 2, 3) (as :func:`residuals` gives them)."""
    return _sums(_terms(phi, _operators(grid))[1])


# --------------------------------------------------------------------------------------
# Eqs 9-10: the pose of a state, and its derivatives
# --------------------------------------------------------------------------------------
def pose_change(trig, sums, pose_weights, directions, lengths=None, tip=None):
    """Derivatives of the pose (x_M, z_M, beta) (units of L_d and rad) along K directions of the state.

    The midpoint of the elastic tips is M' = sum_p lam_p W.(cos(phi_p), sin(phi_p)) / 2 (+ its
    base point); along a direction (M, K, 2 n + 3) of the state (d phi over all nodes, then
    d globals) and d lam = the unit vectors for the directions ``lengths`` = (k_a, k_b), or None,
    by the chain rule,

        dx' = 1/2 sum_p [W.cos(phi_p) d lam_p - lam_p (W sin(phi_p)).d phi_p],
        dz' = 1/2 sum_p [W.sin(phi_p) d lam_p + lam_p (W cos(phi_p)).d phi_p],

    and the platform clamp c_1, which turns with beta, adds (-c_1 sin(beta), -c_1 cos(beta)) d beta
    (through the tip node, whose direction is -d beta; ``tip`` (M, 2) = (-c_1, c_1) in units of L_d,
    or None). ``trig`` and ``sums`` are the state's :func:`_terms`, ``pose_weights`` (M, 2, 2, n)
    (-1, 1) x lam_p W / 2 per x/z and panel. Returns (M, 3, K).
    """
    n_poses, k, size = directions.shape
    rows = pose_weights * trig.swapaxes(1, 2)[:, ::-1]              # (M, x/z, panel, n): (-sin, cos) lam W / 2
    if tip is not None:
        rows[:, :, 0, -1] += tip * trig[:, 0, ::-1, -1]
    change = np.empty((n_poses, 3, k))
    np.matmul(rows.reshape(n_poses, 2, size - 3), directions[..., :size - 3].swapaxes(1, 2), out=change[:, :2])
    if lengths is not None:
        change[:, :2, lengths] += 0.5 * sums[:, :, :2].swapaxes(1, 2)
    change[:, 2] = directions[..., size - 3]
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
    tangent_globals (M, 3, 2), corrected pose (M, 3), J (M, 3, 2)). :func:`linearise_state`
    is the same on a state (M, 2 n + 3), in the layout of the directions.
    """
    ops = _operators(grid)
    with np.errstate(all="ignore"):
        directions, pose = linearise_state(as_state(phi, globals_), lam, geo, clamps, grid)
    return ((_angles(directions[:, 0], ops), directions[:, 0, ops.nodes:]) + tangents_of(directions[:, 1:])
            + (pose[..., 0], pose[..., 1:]))


def linearise_state(state, lam, geo, clamps, grid):
    """:func:`linearise` on states (M, 2 n + 3): the directions (M, 3, 2 n + 3) (the Newton step du_0, then
    du/dlam_a, du/dlam_b, as a state) and the pose's linearisation (M, 3, 3): h~, then J."""
    ops = _operators(grid)
    coefficients = _coefficients(lam, geo, ops)
    workspace = _workspace(state.shape[0], ops, 2, coefficients)
    equations = _equations(_angles(state, ops), state[:, ops.nodes:], coefficients, ops, workspace, 2)
    directions = _eliminate(equations, ops, workspace)
    trig, sums = workspace.trig, _sums(workspace.terms)
    pose = pose_change(trig, sums, coefficients.pose_weights, directions, slice(1, 3), clamps[:, 1:] * _SWAP)
    # The pose (Eq 9): M' = (A' + B') / 2 from the elastic tips, shifted by the clamps; plus its Newton correction.
    midpoint = coefficients.half_lam @ sums[:, :, :2]
    midpoint[:, 0] += clamps[:, 1:] * trig[:, 0, :, -1]
    pose[:, :2, 0] += midpoint[:, 0]
    pose[:, 0, 0] += clamps[:, 0]
    pose[:, 1, 0] -= 0.5
    pose[:, 2, 0] += state[:, ops.nodes]
    return directions, pose


def sensitivities(phi, globals_, lam, geo, grid):
    """d phi/d theta (M, 2, n, 4) and d globals/d theta (M, 3, 4) at converged states.

    theta = (lam_a, lam_b, omega, kappa).

    One evaluation of the Jacobian at the solution and the implicit-function theorem
    (:func:`linear_solve`), in chunks; the Newton step it also gives is not applied.
    """
    ops = _operators(grid)
    tangents = np.empty(phi.shape + (4,)), np.empty(globals_.shape + (4,))
    for part in chunks(phi.shape[0]):
        coefficients = _coefficients(lam[part], geo[part], ops)
        workspace = _Workspace(coefficients.lam.shape[0], ops, 4, coefficients)
        equations = _equations(phi[part], globals_[part], coefficients, ops, workspace, 4)
        directions = _eliminate(equations, ops, workspace, _kappa_factor(lam[part], geo[part], 4))
        tangents[0][part], tangents[1][part] = tangents_of(directions[:, 1:])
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
    ops = _operators(grid)
    n_poses, k = tangent_globals.shape[0], tangent_globals.shape[-1]
    trig, terms, _ = _terms(phi, ops)
    sums = _sums(terms)
    directions = np.empty((n_poses, k, ops.size))
    _angles(directions, ops)[...] = tangent_phi.transpose(0, 3, 1, 2)
    directions[..., ops.nodes:] = tangent_globals.swapaxes(1, 2)
    pose_weights = (0.5 * lam)[:, None, :, None] * (_TURN[:, :, None] * ops.weights)
    sensitivity = pose_change(trig, sums, pose_weights, directions, slice(0, 2))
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
