"""Reliability of the forward model's solutions: the primary branch, contact, stability, IK uniqueness.

The equilibrium equations of :mod:`flexpanel.equilibrium.forward` have more than one
solution for the same lengths once the panels differ much in length. This module holds
what :func:`flexpanel.forward_kinematics` and :func:`flexpanel.inverse_kinematics_numerical`
use to return only the physical pose:

- **The primary branch** (:func:`verified_theta`): the equilibrium connected to the
  pose of equal elastic lengths by continuous changes of the lengths. A cold solve (the
  constant-curvature start) lands on it where |theta| <= theta_v(lambda_s), with
  theta = (l_a - l_b) / U and lambda_s = min(l_a, l_b) / U on the elastic lengths,
  U = min(w, L_d); beyond, the forward model reaches it by continuation in the longer
  length from the boundary of that region (:data:`CONTINUATION_STEP`, :data:`MAX_HALVINGS`).
- **Contact** (:func:`contact`): the model has no contact, so a solution whose panels
  cross themselves, each other or the platform segment AB is not physical.
- **Stability** (:func:`stability`): the second variation of the bending energy under the
  closure constraint, positive definite on the constraints' tangent space for a stable
  equilibrium (a strict local minimum of the energy); the number of unstable directions
  (the index) from the inertia of the KKT matrix by block elimination.
- **IK uniqueness** (:func:`position_fold_theta`, :func:`fold_partner_start`,
  :func:`range_is_unique`): the position map (L_a, L_b) -> (x_M, z_M) on the primary
  branch folds at |theta| = theta_f(lambda_s), where det d(x_M, z_M)/d(L_a, L_b) changes
  sign; beyond it, a second length pair reaches the same pose (the same tip angle too).
  The table was computed for w = L_d and equal stiffnesses (clamps cancel); the numerical
  IK applies it in units of min(w, L_d) for other widths, unverified (det < 0 at a
  solution is exact for every geometry).

Model recap (units of L_d; lambda_p = l_p / L_d the elastic lengths, P = p L_d^2 the force
per unit EI_A, omega = w / L_d the platform width, k = (1, kappa) the bending stiffnesses
EI_p / EI_A, s = (1, -1) the sign of the force on each panel): the forward model's
equations are the stationarity conditions of the Lagrangian

    Lambda = sum_p (k_p / 2) int_0^lambda_p phi_p'^2 ds - P . g,
    g = A' - B' - omega (sin beta, cos beta),

A' and B' the ends of the elastic parts (the clamps are rigid and cancel in A - B, so
they change neither the energy nor the constraint). The numbers quoted (thresholds,
verified ranges) come from the sweeps described in the docstring of
:func:`flexpanel.forward_kinematics` and in tests/equilibrium/test_reliability.py.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev
from scipy.linalg.lapack import dpotrf as _dpotrf
from scipy.linalg.lapack import dpotrs as _dpotrs

from .._checks import positive_array, positive_scalar
from .collocation import chebyshev_grid
from .geometry import single_numbers

__all__ = [
    "VERIFIED_THETA", "VERIFIED_THETA_STIFFNESS", "VERIFIED_WIDTH", "VERIFIED_STIFFNESS", "CONTINUATION_STEP",
    "MAX_HALVINGS", "FOLD_TABLE", "PARTNER_BAND",
    "REACH_TOL", "CONTACT_POINTS", "verified_theta", "stability", "contact", "bending_energy", "panel_polylines",
    "segments_cross", "spectral_tail", "position_fold_theta", "fold_partner_start", "range_is_unique",
]

#: Where a cold solve (constant-curvature start) is verified to land on the primary branch:
#: |l_a - l_b| / U <= theta_v for lambda_s = min(l_a, l_b) / U in [low, high], as rows
#: (low, high, theta_v); the first row that contains lambda_s applies, else theta_v = 0
#: (continuation from equal lengths). U is the unit of :func:`verified_theta` (L_d).
VERIFIED_THETA = ((0.1, 10.0, 2.0), (0.02, 20.0, 0.9))
#: The same with a stiffness ratio kappa = EI_B / EI_A != 1 (a softer longer panel leaves the
#: primary branch earlier: theta* = 0.74 at lambda_s = 0.02 and 1.94 at lambda_s = 10 for kappa = 1/2).
VERIFIED_THETA_STIFFNESS = ((0.2, 5.0, 1.8), (0.05, 20.0, 0.8))
#: Platform widths w / L_d and stiffness ratios for which the region rule was verified (outside: theta_v = 0).
VERIFIED_WIDTH = (0.5, 2.0)
VERIFIED_STIFFNESS = (0.5, 2.0)
#: Largest change of the longer elastic length per continuation step, units of L_d.
CONTINUATION_STEP = 0.5
#: A continuation step that fails is retried with half the step, at most this many times.
MAX_HALVINGS = 3
#: Samples per panel's elastic part for the contact test (clamps added as straight segments).
CONTACT_POINTS = 129
#: The fold of the position map on the primary branch (21 nodes, platform width L_d):
#: rows (lambda_s, theta_f), det d(x_M, z_M)/d(L_a, L_b) = 0 at |l_a - l_b| = theta_f L_d.
FOLD_TABLE = np.array([
    (0.05, 1.1920), (0.075, 1.3571), (0.1, 1.4876), (0.15, 1.6932), (0.2, 1.8570),
    (0.3, 2.1197), (0.5, 2.5248), (0.75, 2.9400), (1.0, 3.3163), (1.5, 4.0341),
    (2.0, 4.7491), (2.5, 5.4763), (3.0, 6.2182), (3.8, 7.4336),
])
FOLD_TABLE.setflags(write=False)
#: A solution with det > 0 and |theta| > PARTNER_BAND theta_f may have a partner beyond the
#: fold (in [50, 800] mm^2 every partner of a det > 0 solution had |theta| >= 0.71 theta_f).
PARTNER_BAND = 0.6
#: An IK target counts as reached when the pose residual is at most this (mm): the forward
#: model is accurate to ~1e-10 mm in the paper's range and the IK's xtol is 1e-9 mm.
REACH_TOL = 1e-6

_SIGN = np.array([1.0, -1.0])
_BASE_Z = np.array([0.0, -1.0])


# --------------------------------------------------------------------------------------
# the verified region of cold solves
# --------------------------------------------------------------------------------------
def verified_theta(lam_short, omega=1.0, kappa=1.0):
    """theta_v for the shorter elastic length lambda_s (both in units of U), 0 where nothing is verified.

    ``omega`` = w / L_d (the platform width) and ``kappa`` = EI_B / EI_A: outside
    :data:`VERIFIED_WIDTH` and :data:`VERIFIED_STIFFNESS` nothing is verified (theta_v = 0:
    continuation from equal lengths); with kappa != 1 the table is
    :data:`VERIFIED_THETA_STIFFNESS`. The unit U is min(w, L_d) (the forward model applies
    it, see :func:`flexpanel.forward_kinematics`).

    >>> verified_theta(np.array([0.01, 0.05, 1.0, 15.0]))
    array([0. , 0.9, 2. , 0.9])
    """
    lam_short, omega, kappa = (np.asarray(a, dtype=float) for a in (lam_short, omega, kappa))
    out = np.zeros(np.broadcast_shapes(lam_short.shape, omega.shape, kappa.shape))
    for table, use in ((VERIFIED_THETA, kappa == 1.0), (VERIFIED_THETA_STIFFNESS, kappa != 1.0)):
        for low, high, theta in table[::-1]:
            out = np.where(use & (lam_short >= low) & (lam_short <= high), theta, out)
    inside = (omega >= VERIFIED_WIDTH[0]) & (omega <= VERIFIED_WIDTH[1])
    inside &= (kappa >= VERIFIED_STIFFNESS[0]) & (kappa <= VERIFIED_STIFFNESS[1])
    return np.where(inside, out, 0.0)


# --------------------------------------------------------------------------------------
# quadrature helpers (cached per number of nodes)
# --------------------------------------------------------------------------------------
@lru_cache(maxsize=16)
def _gauss_matrices(n_nodes):
    """Exact Gram matrices of the degree-(n-1) interpolant on [0, 1] (Gauss-Legendre).

    K (stiffness), Mass, and Q with |Q phi|^2 = int phi'^2."""
    grid = chebyshev_grid(n_nodes)
    x, w = np.polynomial.legendre.leggauss(n_nodes)
    sigma, w = (x + 1) / 2, w / 2
    interp = grid.interpolation(sigma)
    Q = np.sqrt(w)[:, None] * (interp @ grid.D)
    Qm = np.sqrt(w)[:, None] * interp
    K, Mass = Q.T @ Q, Qm.T @ Qm
    for a in (K, Mass, Q):
        a.setflags(write=False)
    return K, Mass, Q


@lru_cache(maxsize=16)
def _sampling(n_nodes, n_points):
    """Interpolation and cumulative-integral matrices at ``n_points`` uniform points (transposed, for phi @ M)."""
    grid = chebyshev_grid(n_nodes)
    sigma = np.linspace(0.0, 1.0, n_points)
    interpolation = np.ascontiguousarray(grid.interpolation(sigma).T)
    cumulative = np.ascontiguousarray(grid.cumulative(sigma).T)
    for a in (interpolation, cumulative):
        a.setflags(write=False)
    return interpolation, cumulative


@lru_cache(maxsize=16)
def _coefficient_matrix(n_nodes):
    grid = chebyshev_grid(n_nodes)
    matrix = np.linalg.inv(chebyshev.chebvander(2 * grid.nodes - 1, n_nodes - 1))
    matrix.setflags(write=False)
    return matrix


# --------------------------------------------------------------------------------------
# stability: the second variation on the tangent space of the constraints
# --------------------------------------------------------------------------------------
def _nodal_terms(phi, lam, P, kappa, grid):
    """Per-panel nodal Hessian (M, 2, n, n), gradient (M, 2, n) and constraint gradient (M, 2, 2, n).

    Lambda = sum_p k_p / (2 lambda_p) phi_p^T K phi_p - P . g with
    g = sum_p s_p lambda_p W . (cos phi_p, sin phi_p) - omega (sin beta, cos beta) + (0, 1)
    (W the Clenshaw-Curtis weights: the closure exactly as the forward model imposes it).
    """
    K = _gauss_matrices(grid.n_nodes)[0]
    w = grid.weights
    k = np.empty(lam.shape)
    k[:, 0], k[:, 1] = 1.0, kappa
    sin, cos = np.sin(phi), np.cos(phi)
    slw = (_SIGN * lam)[..., None] * w                          # (M, 2, n)
    Px, Pz = P[:, None, 0:1], P[:, None, 1:2]
    nodal_H = (k / lam)[..., None, None] * K
    idx = np.arange(phi.shape[-1])
    nodal_H[..., idx, idx] += slw * (Px * cos + Pz * sin)
    nodal_g = (k / lam)[..., None] * (phi @ K) - slw * (-Px * sin + Pz * cos)
    nodal_J = np.stack([-sin, cos], axis=2) * slw[:, :, None, :]
    return nodal_H, nodal_g, nodal_J, k


def _index_by_blocks(phi, lam, P, omega, kappa, grid):
    """Number of negative eigenvalues of the reduced Hessian, by inertia additivity on the KKT matrix.

    KKT = [[H, J^T], [J, 0]] ordered (phi_A interior, phi_B interior | beta, nu_x, nu_z) is
    [[H_AA, 0, C_A], [0, H_BB, C_B], [C_A^T, C_B^T, S0]] (the panels couple only through
    beta and the constraints). Haynsworth: In(KKT) = In(H_AA) + In(H_BB) + In(S),
    S = S0 - sum_p C_p^T H_pp^-1 C_p (3 x 3); J having full rank 2,
    #neg(KKT) = #neg(Z^T H Z) + 2 (Gould 1985), so index = #neg(H_AA) + #neg(H_BB) + #neg(S) - 2.
    H_pp (the panel held at both ends) is usually positive definite, which one batched
    Cholesky factorisation confirms. Returns the index (M,) and a flag (M,) of poses where a
    block is near-singular (then the projected eigenproblem decides).
    """
    nodal_H, _, nodal_J, _ = _nodal_terms(phi, lam, P, kappa, grid)
    beta = -phi[:, 0, -1]
    sin_b, cos_b = omega * np.sin(beta), omega * np.cos(beta)
    Hii = nodal_H[:, :, 1:-1, 1:-1]                                 # (M, 2, m, m)
    C = np.empty(Hii.shape[:3] + (3,))
    C[..., 0] = -nodal_H[:, :, 1:-1, -1]                            # coupling to beta (phi(L) = -beta)
    C[..., 1:] = np.swapaxes(nodal_J[:, :, :, 1:-1], 2, 3)           # constraint gradients
    S = np.zeros((phi.shape[0], 3, 3))
    S[:, 0, 0] = nodal_H[:, :, -1, -1].sum(axis=1) - P[:, 0] * sin_b - P[:, 1] * cos_b
    jb = -nodal_J[:, :, :, -1].sum(axis=1)
    jb[:, 0] -= cos_b
    jb[:, 1] += sin_b
    S[:, 0, 1:] = S[:, 1:, 0] = jb
    try:
        np.linalg.cholesky(Hii)
        negative_blocks = np.zeros(phi.shape[0], int)
        singular = np.zeros(phi.shape[0], bool)
    except np.linalg.LinAlgError:
        w = np.linalg.eigvalsh(Hii)                                  # (M, 2, m)
        negative_blocks = (w < 0).sum(axis=(1, 2))
        scale = np.abs(w).max(axis=-1, keepdims=True)
        singular = (np.abs(w) < 1e-10 * scale).any(axis=(1, 2))
    with np.errstate(all="ignore"):
        Y = np.linalg.solve(Hii, C)                                  # (M, 2, m, 3)
    S -= np.einsum("mpki,mpkj->mij", C, Y)
    ws = np.linalg.eigvalsh(0.5 * (S + np.swapaxes(S, 1, 2)))
    return negative_blocks + (ws < 0).sum(axis=1) - 2, singular | ~np.isfinite(ws).all(axis=1)


@lru_cache(maxsize=16)
def _stiffness_blocks(n_nodes):
    """K's interior block, its coupling column to the tip node and its tip entry (cached)."""
    K = _gauss_matrices(n_nodes)[0]
    blocks = np.ascontiguousarray(K[1:-1, 1:-1]), np.ascontiguousarray(K[1:-1, -1]), float(K[-1, -1])
    blocks[0].setflags(write=False)
    blocks[1].setflags(write=False)
    return blocks


def _negative_roots(c1, c2, c3):
    """Negative roots of x^3 + c1 x^2 + c2 x + c3 when all its roots are real (a symmetric matrix's
    characteristic polynomial): the sign changes of p(-x) (Descartes' rule is exact then). None if a root is ~0."""
    if abs(c3) <= 1e-12 * (1.0 + abs(c1) ** 3 + abs(c2) ** 1.5):
        return None
    signs = [v for v in (-1.0, c1, -c2, c3) if v != 0.0]
    return sum(1 for a, b in zip(signs, signs[1:]) if a * b < 0)


def _index_one(phi, globals_, lam, omega, kappa, grid):
    """:func:`_index_by_blocks` for one pose with LAPACK calls on the small blocks and the 3 x 3
    Schur complement's inertia in floats; None where a block is not positive definite, the
    state not finite or S near-singular (the batched routine then decides)."""
    if not (np.isfinite(phi).all() and np.isfinite(globals_).all()):
        return None
    K_int, K_tip, K_tt = _stiffness_blocks(grid.n_nodes)
    beta, Px, Pz = (float(v) for v in globals_)
    sin, cos = np.sin(phi), np.cos(phi)
    w = grid.weights
    S = [[-omega * (Px * math.sin(beta) + Pz * math.cos(beta)), -omega * math.cos(beta), omega * math.sin(beta)],
         [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    for p, (sign, k, length) in enumerate(((1.0, 1.0, lam[0]), (-1.0, kappa, lam[1]))):
        slw = (sign * length) * w
        q = slw * (Px * cos[p] + Pz * sin[p])
        H = (k / length) * K_int
        H.flat[:: H.shape[0] + 1] += q[1:-1]
        factor, info = _dpotrf(H, lower=1, clean=0, overwrite_a=1)
        if info != 0:
            return None
        C = np.empty((H.shape[0], 3))
        C[:, 0] = -(k / length) * K_tip
        C[:, 1] = -sin[p, 1:-1] * slw[1:-1]
        C[:, 2] = cos[p, 1:-1] * slw[1:-1]
        Y, info = _dpotrs(factor, C, lower=1)
        if info != 0:
            return None
        reduced = (C.T @ Y).tolist()
        S[0][0] += (k / length) * K_tt + float(q[-1])
        S[0][1] += float(sin[p, -1] * slw[-1])                 # -d g_x / d phi_tip, phi(L) = -beta
        S[0][2] -= float(cos[p, -1] * slw[-1])
        for i in range(3):
            for j in range(3):
                S[i][j] -= reduced[i][j]
    S[1][0], S[2][0] = S[0][1], S[0][2]
    S[2][1] = S[1][2] = 0.5 * (S[1][2] + S[2][1])
    (a, b, c), (_, d, e), (_, _, f) = S
    trace = a + d + f
    minors = a * d - b * b + a * f - c * c + d * f - e * e
    det = a * (d * f - e * e) - b * (b * f - c * e) + c * (b * e - c * d)
    negative = _negative_roots(-trace, minors, -det)
    if negative is None:
        return None
    return negative - 2


def _assemble(phi, lam, P, omega, kappa, grid):
    """Full Hessian H (M, N, N), constraint Jacobian J (M, 2, N), mass matrix (M, N, N) and
    gradient (M, N) in u = (phi_A interior, phi_B interior, beta), N = 2 (n - 2) + 1."""
    M, _, n = phi.shape
    m = n - 2
    N = 2 * m + 1
    Mass1 = _gauss_matrices(n)[1]
    nodal_H, nodal_g, nodal_J, _ = _nodal_terms(phi, lam, P, kappa, grid)
    beta = -phi[:, 0, -1]
    H = np.zeros((M, N, N))
    J = np.zeros((M, 2, N))
    Mu = np.zeros((M, N, N))
    grad = np.zeros((M, N))
    b = N - 1
    for panel in range(2):
        sl = slice(panel * m, (panel + 1) * m)
        Hn = nodal_H[:, panel]
        H[:, sl, sl] = Hn[:, 1:-1, 1:-1]
        H[:, sl, b] = -Hn[:, 1:-1, -1]
        H[:, b, sl] = -Hn[:, -1, 1:-1]
        H[:, b, b] += Hn[:, -1, -1]
        J[:, :, sl] = nodal_J[:, panel, :, 1:-1]
        J[:, :, b] -= nodal_J[:, panel, :, -1]
        grad[:, sl] = nodal_g[:, panel, 1:-1]
        grad[:, b] -= nodal_g[:, panel, -1]
        Mm = lam[:, panel, None, None] * Mass1
        Mu[:, sl, sl] += Mm[:, 1:-1, 1:-1]
        Mu[:, sl, b] -= Mm[:, 1:-1, -1]
        Mu[:, b, sl] -= Mm[:, -1, 1:-1]
        Mu[:, b, b] += Mm[:, -1, -1]
    sin_b, cos_b = omega * np.sin(beta), omega * np.cos(beta)
    H[:, b, b] += -P[:, 0] * sin_b - P[:, 1] * cos_b             # d2/dbeta2 of P . omega (sin, cos)
    J[:, 0, b] -= cos_b
    J[:, 1, b] += sin_b
    grad[:, b] += P[:, 0] * cos_b - P[:, 1] * sin_b
    return H, J, Mu, grad


def _projected_eigenvalues(phi, lam, P, omega, kappa, grid):
    """Eigenvalues (M, N - 2), ascending, of Z^T H Z v = mu Z^T Mass Z v (units 1/L_d^2), and max |gradient|."""
    H, J, Mu, grad = _assemble(phi, lam, P, omega, kappa, grid)
    Q, _ = np.linalg.qr(np.swapaxes(J, 1, 2), mode="complete")
    Z = Q[..., 2:]
    Zt = np.swapaxes(Z, 1, 2)
    Hr = Zt @ H @ Z
    Li = np.linalg.inv(np.linalg.cholesky(Zt @ Mu @ Z))
    S = Li @ Hr @ np.swapaxes(Li, 1, 2)
    return np.linalg.eigvalsh(0.5 * (S + np.swapaxes(S, 1, 2))), np.abs(grad).max(axis=1)


def stability_index(phi, globals_, lam, geo, grid, margin=False, n_modes=1, chunk=1024):
    """The stability index of solved states, in the forward model's internal (dimensionless) variables.

    ``phi`` (M, 2, n), ``globals_`` (M, 3) = (beta, P_x, P_z), ``lam`` (M, 2) elastic
    lengths and ``geo`` (M, 3) = (omega, 1, kappa), all as in
    :func:`flexpanel.equilibrium.forward.collocation_equations`. Returns the index (M,)
    int (-1 for a non-finite state) and, with ``margin``, mu L_d^2 (M, n_modes) and the
    gradient of the discrete Lagrangian (M,) (else None, None). See :func:`stability`.
    """
    M = phi.shape[0]
    if M == 1 and not margin:
        index = _index_one(phi[0], globals_[0], lam[0], float(geo[0, 0]), float(geo[0, 2]), grid)
        if index is not None:
            return np.array([index]), None, None
    P = globals_[:, 1:]
    omega, kappa = geo[:, 0], geo[:, 2]
    finite = np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(P).all(axis=1) & (lam > 0).all(axis=1)
    if not finite.all():
        phi = np.where(finite[:, None, None], phi, 0.0)
        P = np.where(finite[:, None], P, 0.0)
        lam = np.where(finite[:, None], lam, 1.0)
    index = np.empty(M, int)
    mu = np.full((M, n_modes), np.nan) if margin else None
    gradient = np.full(M, np.nan) if margin else None
    for start in range(0, M, chunk):
        part = slice(start, start + chunk)
        args = (phi[part], lam[part], P[part], omega[part], kappa[part], grid)
        idx, unsure = _index_by_blocks(*args)
        if margin or unsure.any():
            rows = np.arange(idx.size) if margin else np.flatnonzero(unsure)
            values, grad = _projected_eigenvalues(*(a[rows] for a in args[:5]), grid)
            if margin:
                mu[part] = values[:, :n_modes]
                gradient[part] = grad
            tol = 1e-9 * np.maximum(1.0, np.abs(values).max(axis=1))
            idx[rows[unsure[rows]]] = (values < -tol[:, None]).sum(axis=1)[unsure[rows]]
        index[part] = idx
    index[~finite] = -1
    if margin:
        mu[~finite] = np.nan
        gradient[~finite] = np.nan
    return index, mu, gradient


# --------------------------------------------------------------------------------------
# contact: crossings of the panels and the platform
# --------------------------------------------------------------------------------------
def polylines(phi, lam, clamps, grid, n_points=CONTACT_POINTS):
    """Panel curves (M, 2, n_points + 2, 2) in units of L_d: the base clamp, the elastic part, the platform clamp.

    ``clamps`` (M, 2) = (c_0, c_1) / L_d. Point 0 is the roller (0, z_p), point 1 the start
    of the elastic part (c_0, z_p), points 1 .. n_points the elastic part sampled uniformly
    in arc length (exact integrals of the interpolant), the last point the panel's end on
    the platform, c_1 along the end tangent (cos beta, -sin beta). A zero clamp repeats a point.
    """
    cumulative = _sampling(grid.n_nodes, n_points)[1]
    M = phi.shape[0]
    out = np.empty((M, 2, n_points + 2, 2))
    base, tip = clamps[:, 0, None, None], clamps[:, 1, None, None]
    out[:, :, 1:-1, 0] = lam[..., None] * (np.cos(phi) @ cumulative) + base
    out[:, :, 1:-1, 1] = lam[..., None] * (np.sin(phi) @ cumulative) + _BASE_Z[:, None]
    out[:, :, 0, 0] = 0.0
    out[:, :, 0, 1] = _BASE_Z
    end = -phi[:, 0, -1]                                                 # beta
    out[:, :, -1, 0] = out[:, :, -2, 0] + tip[..., 0] * np.cos(end)[:, None]
    out[:, :, -1, 1] = out[:, :, -2, 1] - tip[..., 0] * np.sin(end)[:, None]
    return out


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def segments_cross(p0, p1, q0, q1, exclude=None):
    """Whether any segment p0[i]-p1[i] properly crosses any segment q0[j]-q1[j], per pose (M,) bool (brute force).

    p0, p1 (M, I, 2), q0, q1 (M, J, 2); ``exclude`` (I, J) bool: pairs not to test. A
    proper crossing has each segment's end points strictly on opposite sides of the other's
    line (touching and collinear overlaps, of measure zero, are not counted).
    """
    dp = (p1 - p0)[:, :, None, :]
    dq = (q1 - q0)[:, None, :, :]
    o1 = _cross2(dp, q0[:, None, :, :] - p0[:, :, None, :])
    o2 = _cross2(dp, q1[:, None, :, :] - p0[:, :, None, :])
    o3 = _cross2(dq, p0[:, :, None, :] - q0[:, None, :, :])
    o4 = _cross2(dq, p1[:, :, None, :] - q0[:, None, :, :])
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)
    if exclude is not None:
        hit &= ~exclude
    return hit.any(axis=(1, 2))


def _polylines_cross(p, q, same=False, group=8):
    """Whether polyline p (M, I + 1, 2) properly crosses polyline q (M, J + 1, 2), per pose (M,) bool.

    Hierarchical: the segments are grouped in runs of ``group``; only pairs of runs whose
    bounding boxes overlap are tested segment by segment. With ``same`` (p is q: a
    self-crossing) adjacent segments are not tested.
    """
    def runs(points):
        seg0, seg1 = points[:, :-1], points[:, 1:]
        n = seg0.shape[1]
        pad = (-n) % group
        if pad:                                                  # zero-length segments never cross
            seg0 = np.concatenate([seg0, np.repeat(seg1[:, -1:], pad, axis=1)], axis=1)
            seg1 = np.concatenate([seg1, np.repeat(seg1[:, -1:], pad, axis=1)], axis=1)
        shape = (points.shape[0], -1, group, 2)
        seg0, seg1 = seg0.reshape(shape), seg1.reshape(shape)
        return seg0, seg1, np.minimum(seg0, seg1).min(axis=2), np.maximum(seg0, seg1).max(axis=2)

    p0, p1, plo, phi_ = runs(p)
    q0, q1, qlo, qhi = (p0, p1, plo, phi_) if same else runs(q)
    overlap = ((plo[:, :, None] <= qhi[:, None, :]) & (qlo[:, None, :] <= phi_[:, :, None])).all(axis=-1)
    if same:
        overlap &= np.triu(np.ones(overlap.shape[1:], bool))    # each pair of runs once
    m, gi, gj = np.nonzero(overlap)
    out = np.zeros(p.shape[0], bool)
    if m.size == 0:
        return out
    a0, a1, b0, b1 = p0[m, gi], p1[m, gi], q0[m, gj], q1[m, gj]  # (K, group, 2)
    dp = (a1 - a0)[:, :, None]
    dq = (b1 - b0)[:, None, :]
    o1 = _cross2(dp, b0[:, None] - a0[:, :, None])
    o2 = _cross2(dp, b1[:, None] - a0[:, :, None])
    o3 = _cross2(dq, a0[:, :, None] - b0[:, None])
    o4 = _cross2(dq, a1[:, :, None] - b0[:, None])
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)                          # (K, group, group)
    if same:
        i = gi[:, None, None] * group + np.arange(group)[None, :, None]
        j = gj[:, None, None] * group + np.arange(group)[None, None, :]
        hit &= np.abs(i - j) > 1
    out[np.unique(m[hit.any(axis=(1, 2))])] = True
    return out


_AXES = np.stack([np.cos(np.pi * np.arange(8) / 8), np.sin(np.pi * np.arange(8) / 8)])   # (2, 8)


def _separated(a, b):
    """Separating-axis test on 8 fixed directions, (M,) bool: True proves that point sets a and b are apart."""
    pa = a @ _AXES                                                # (M, I, 8)
    pb = b @ _AXES
    return ((pa.max(axis=1) < pb.min(axis=1)) | (pb.max(axis=1) < pa.min(axis=1))).any(axis=1)


def _graphs_apart(A_pts, B_pts, lo, hi, margin=0.05):
    """Exact no-crossing test for two polylines that are graphs over a common direction.

    If the tangent angles of both panels lie in an interval [lo, hi] shorter than
    pi - margin, both curves are strictly monotone along its mid direction u; they cross iff
    the difference of their heights (along the normal) changes sign on the common range,
    which for polylines is decided at the vertices of both. Returns (decided, crossing),
    (M,) bool each; undecided poses need the segment test.
    """
    decided = (hi - lo) < np.pi - margin
    crossing = np.zeros(A_pts.shape[0], bool)
    rows = np.flatnonzero(decided)
    if rows.size == 0:
        return decided, crossing
    alpha = 0.5 * (lo[rows] + hi[rows])
    u = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)[:, None, :]
    v = np.stack([-np.sin(alpha), np.cos(alpha)], axis=-1)[:, None, :]
    a, b = A_pts[rows], B_pts[rows]
    au, av = (a * u).sum(-1), (a * v).sum(-1)
    bu, bv = (b * u).sum(-1), (b * v).sum(-1)
    start = np.maximum(au[:, 0], bu[:, 0])[:, None]
    stop = np.minimum(au[:, -1], bu[:, -1])[:, None]
    hA = _interp_rows(au, av, bu)
    hB = _interp_rows(bu, bv, au)
    d1 = np.where((bu >= start) & (bu <= stop), hA - bv, np.nan)
    d2 = np.where((au >= start) & (au <= stop), av - hB, np.nan)
    d = np.concatenate([d1, d2], axis=1)
    with np.errstate(invalid="ignore"):
        crossing[rows] = (d > 0).any(axis=1) & (d < 0).any(axis=1)
    return decided, crossing


def _interp_rows(xs, ys, q):
    """Linear interpolation per row: xs (M, N) non-decreasing, ys (M, N), queries q (M, K).

    The queries are clipped to each row's range."""
    M, N = xs.shape
    lo, hi = xs[:, :1], xs[:, -1:]
    span = float(np.max(hi - lo)) + 1.0
    shift = (np.arange(M)[:, None] * 2.0 * span) - lo
    flat = (xs + shift).ravel()
    qq = np.clip(q, lo, hi) + shift
    j = np.searchsorted(flat, qq.ravel()).reshape(q.shape)
    base = (np.arange(M) * N)[:, None]
    j = np.clip(j, base + 1, base + N - 1)
    x0, x1 = flat[j - 1], flat[j]
    y0, y1 = ys.ravel()[j - 1], ys.ravel()[j]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(x1 > x0, (qq - x0) / (x1 - x0), 0.0)
    return y0 + t * (y1 - y0)


def _behind_platform(pts, tolerance=1e-9):
    """Both panels strictly behind the platform line AB but for their last two points, (M,) bool.

    The platform's outward normal is the panels' common end tangent e = (cos beta, -sin beta);
    if every other point p of both panels has (p - A) . e < 0, no panel meets the line AB.
    The last point is the panel's end on AB; the one before it is the end of the elastic
    part, c_1 behind AB (or the end itself, without a platform clamp).
    """
    tipA, tipB = pts[:, 0, -1], pts[:, 1, -1]
    d = tipA - tipB
    e = np.stack([d[:, 1], -d[:, 0]], axis=-1)                   # |A - B| (cos beta, -sin beta)
    reach = pts[:, :, :-2] @ e[:, None, :, None]                  # (M, 2, K, 1)
    reach = reach[..., 0] - (tipA * e).sum(axis=1)[:, None, None]
    return (reach < -tolerance * (e * e).sum(axis=1)[:, None, None]).all(axis=(1, 2))


def contact_flags(phi, lam, clamps, grid, n_points=CONTACT_POINTS, chunk=256):
    """Crossings of solved shapes, in the forward model's internal variables: see :func:`contact`.

    ``phi`` (M, 2, n), ``lam`` (M, 2) elastic lengths and ``clamps`` (M, 2) = (c_0, c_1),
    units of L_d. Returns (self, panels, platform) as (M,) bool arrays and the number of
    segment tests (pose x class) that ran.
    """
    M = phi.shape[0]
    if M == 1 and _apart_one(phi[0], lam[0], clamps[0], grid, n_points):
        return np.zeros(1, bool), np.zeros(1, bool), np.zeros(1, bool), 0
    if M > chunk:
        parts = [contact_flags(phi[i:i + chunk], lam[i:i + chunk], clamps[i:i + chunk], grid, n_points, chunk)
                 for i in range(0, M, chunk)]
        return tuple(np.concatenate([part[k] for part in parts]) for k in range(3)) + (sum(p[3] for p in parts),)
    finite = np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(lam).all(axis=1)
    if not finite.all():
        phi = np.where(finite[:, None, None], phi, 0.0)
        lam = np.where(finite[:, None], lam, 1.0)
    pts = polylines(phi, lam, clamps, grid, n_points)
    A_pts, B_pts = pts[:, 0], pts[:, 1]
    samples = phi @ _sampling(grid.n_nodes, n_points)[0]             # (M, 2, n_points)
    lo = np.minimum(samples.min(axis=-1), phi.min(axis=-1))          # (M, 2): the tangents' range
    hi = np.maximum(samples.max(axis=-1), phi.max(axis=-1))
    selfc, panels, platform = (np.zeros(M, bool) for _ in range(3))
    full = 0

    def segment_test(rows, p, q, same, target):
        nonlocal full
        full += rows.size
        for begin in range(0, rows.size, chunk):
            r = rows[begin:begin + chunk]
            target[r] |= _polylines_cross(p[r], q[r], same=same)

    # A panel whose tangents lie in an open half-plane (turning < pi) is injective.
    for panel in range(2):
        rows = np.flatnonzero(hi[:, panel] - lo[:, panel] >= np.pi)
        if rows.size:
            segment_test(rows, pts[:, panel], pts[:, panel], True, selfc)
    rows = np.flatnonzero(~_separated(A_pts, B_pts))
    if rows.size:
        decided, crossing = _graphs_apart(A_pts[rows], B_pts[rows], lo[rows].min(axis=1), hi[rows].max(axis=1))
        panels[rows] |= decided & crossing
        segment_test(rows[~decided], A_pts, B_pts, False, panels)
    rows = np.flatnonzero(~_behind_platform(pts))
    if rows.size:
        seg = np.stack([A_pts[:, -1], B_pts[:, -1]], axis=1)        # the platform AB, (M, 2, 2)
        for panel in range(2):
            body = pts[:, panel, :-1]                                # without the end segment (it ends on AB)
            near = rows[~_separated(body[rows], seg[rows])]
            if near.size:
                segment_test(near, body, seg, False, platform)
    return selfc & finite, panels & finite, platform & finite, full


def _apart_one(phi, lam, clamps, grid, n_points):
    """The cheap exact tests of :func:`contact_flags` for one pose, in few array operations: True if
    they prove that it has no contact (turning < pi on both panels, the panels apart on one of 8
    axes, both behind the platform line); False if the full test must decide."""
    interpolation, cumulative = _sampling(grid.n_nodes, n_points)
    samples = phi @ interpolation
    lo = np.minimum(samples.min(axis=1), phi.min(axis=1))
    hi = np.maximum(samples.max(axis=1), phi.max(axis=1))
    if not (hi - lo < np.pi).all():                              # also False for nan
        return False
    pts = np.empty((2, n_points + 2, 2))
    pts[:, 1:-1, 0] = lam[:, None] * (np.cos(phi) @ cumulative) + clamps[0]
    pts[:, 1:-1, 1] = lam[:, None] * (np.sin(phi) @ cumulative) + _BASE_Z[:, None]
    pts[:, 0, 0] = 0.0
    pts[:, 0, 1] = _BASE_Z
    end = -float(phi[0, -1])
    direction = clamps[1] * np.array([math.cos(end), -math.sin(end)])
    pts[:, -1] = pts[:, -2] + direction
    projection = pts @ _AXES                                     # (2, points, 8)
    top, bottom = projection.max(axis=1), projection.min(axis=1)
    if not ((top[0] < bottom[1]) | (top[1] < bottom[0])).any():
        return False
    tip_a = pts[0, -1]
    d = tip_a - pts[1, -1]
    e = np.array([d[1], -d[0]])                                  # |A - B| (cos beta, -sin beta)
    reach = pts[:, :-2] @ e - float(tip_a @ e)
    return bool((reach < -1e-9 * float(e @ e)).all())


# --------------------------------------------------------------------------------------
# the public, physical-unit versions
# --------------------------------------------------------------------------------------
def _physical(phi_nodes, L_a, L_b, L_d, geometry, force=None):
    """Flatten the arrays of a ForwardResult and the geometry to the internal variables."""
    phi = np.asarray(phi_nodes, dtype=float)                      # nan for failed poses: flagged, not refused
    if phi.ndim < 2 or phi.shape[-2] != 2:
        raise ValueError(f"phi_nodes must have shape (..., 2, n_nodes), got {phi.shape}")
    shape = phi.shape[:-2]
    n = phi.shape[-1]
    L_a, L_b = positive_array("L_a", L_a, "mm"), positive_array("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    width, base, tip, kappa = single_numbers(geometry, L_d)
    M = int(np.prod(shape, dtype=int))
    lam = np.empty((M, 2))
    lam[:, 0] = np.broadcast_to(L_a, shape).reshape(M)
    lam[:, 1] = np.broadcast_to(L_b, shape).reshape(M)
    lam = (lam - base - tip) / L_d
    if not (lam > 0).all():
        raise ValueError("the panels must be longer than base_clamp + platform_clamp")
    geo = np.empty((M, 3))
    geo[:] = (width / L_d, 1.0, kappa)
    clamps = np.empty((M, 2))
    clamps[:] = (base / L_d, tip / L_d)
    phi = phi.reshape(M, 2, n)
    globals_ = None
    if force is not None:
        force = np.asarray(force, dtype=float).reshape(M, 2)
        globals_ = np.empty((M, 3))
        globals_[:, 0] = -phi[:, 0, -1]
        globals_[:, 1:] = force * L_d**2
    return shape, phi, lam, geo, clamps, globals_, chebyshev_grid(n)


def stability(phi_nodes, force, L_a, L_b, *, L_d, geometry=None, margin=False, n_modes=1):
    """Second-order stability of solved equilibria: the second variation on the constraints' tangent space.

    An equilibrium is a strict local minimum of the bending energy
    E = sum_p (EI_p / 2) int phi_p'^2 ds (elastic parts) under phi_p(0) = 0,
    phi_A(l_a) = phi_B(l_b) = -beta and the closure A - B = w (sin beta, cos beta) if the
    second variation of the Lagrangian E - p . g (multiplier p = the solution's force per
    unit EI_A; k = (1, kappa))

        d2 Lambda = sum_p int_0^{l_p} [ k_p eta_p'^2 + s_p (p_x cos phi_p + p_z sin phi_p) eta_p^2 ] ds
                    - w (p_x sin beta + p_z cos beta) dbeta^2,

    with eta_p = d phi_p, eta_p(0) = 0, eta_p(l_p) = -dbeta, is positive for every variation
    satisfying the linearised closure d(A - B) = w (cos beta, -sin beta) dbeta. Discretised
    by Ritz on the nodal interpolant: the stiffness term integrated exactly (Gauss-Legendre),
    the potential term and the closure with the forward model's Clenshaw-Curtis weights;
    unknowns (interior angles of both panels, beta).

    The index (number of unstable directions) comes from the inertia of the KKT matrix by
    block elimination of the panels (one batched Cholesky, a solve and a 3 x 3
    eigenproblem per pose); with ``margin`` also the lowest eigenvalues mu of the Jacobi
    operator -(k eta')' + q eta on the admissible variations (projected eigenproblem,
    about 5x the cost), mu L_d^2 dimensionless; it passes through 0 at a fold of an
    equilibrium path.

    Parameters
    ----------
    phi_nodes : array_like, shape (..., 2, n_nodes)
        ``ForwardResult.phi_nodes`` (the tip angle is taken from it, unwrapped).
    force : array_like, shape (..., 2)
        ``ForwardResult.force``, 1/mm^2 per unit EI_A.
    L_a, L_b : float or array_like
        The panel lengths solved for, mm (clamps included); broadcast to the poses.
    L_d : float
        mm, as for :func:`flexpanel.forward_kinematics`.
    geometry : Geometry, optional
        The geometry solved for (:class:`flexpanel.Geometry`, single numbers).
    margin : bool
        Also return ``mu``.
    n_modes : int
        With ``margin``, how many of the lowest mu.

    Returns
    -------
    dict with ``stable`` (...) bool (index 0), ``index`` (...) int (-1 for a failed pose)
    and, with ``margin``, ``mu`` (..., n_modes) (mu L_d^2, ascending) and ``gradient``
    (...): max |grad| of the discrete Lagrangian at the solution, small (~1e-8 to 1e-4:
    collocation and Ritz differ by the discretisation error).

    Examples
    --------
    The straight pose's lowest mode is the clamped-clamped panel's, mu = (pi L_d / L)^2:

    >>> from flexpanel import forward_kinematics
    >>> r = forward_kinematics(210.0, 210.0, L_d=210.0)
    >>> s = stability(r.phi_nodes, r.force, 210.0, 210.0, L_d=210.0, margin=True)
    >>> print(bool(s["stable"]), int(s["index"]), f"{s['mu'][0] / np.pi**2:.8f}")
    True 0 1.00000000
    """
    shape, phi, lam, geo, _, globals_, grid = _physical(phi_nodes, L_a, L_b, L_d, geometry, force)
    index, mu, gradient = stability_index(phi, globals_, lam, geo, grid, margin=margin, n_modes=n_modes)
    out = {"stable": (index == 0).reshape(shape), "index": index.reshape(shape)}
    if margin:
        out["mu"], out["gradient"] = mu.reshape(shape + (n_modes,)), gradient.reshape(shape)
    return {key: (value[()] if value.ndim == 0 else value) for key, value in out.items()}


def contact(phi_nodes, L_a, L_b, *, L_d, geometry=None, n_points=CONTACT_POINTS):
    """Crossings of solved shapes (the model has no contact, so a crossing is not physical).

    Classes, each (...) bool, True where the shapes cross:

    - ``self``: a panel crosses itself;
    - ``panels``: panel A crosses panel B;
    - ``platform``: a panel crosses the platform segment AB other than at its own end.

    Each panel is a polyline: its base clamp, its elastic part sampled at ``n_points``
    points uniform in arc length (exact integrals of the interpolant) and its platform
    clamp. A crossing is a proper intersection of two segments (end points strictly on
    both sides), adjacent segments of a panel excluded; sampling can miss a crossing
    shallower than the chord error ~ (l / n_points)^2 curvature / 8.

    Cheap exact tests decide most poses in O(n_points); the segment test (hierarchical:
    runs of 8 segments, only pairs whose boxes overlap) runs only on the rest:

    - self: a panel whose tangents span less than pi (max phi - min phi) is injective;
    - panels: a separating-axis test on 8 directions; then, if the tangents of both panels
      span less than pi - 0.05, both are graphs over the mid direction and cross iff
      their height difference changes sign (decided at the vertices);
    - platform: every point strictly behind the platform line (its outward normal is the
      common end tangent (cos beta, -sin beta)); else a separating-axis test against AB.

    Parameters
    ----------
    phi_nodes : array_like, shape (..., 2, n_nodes)
        ``ForwardResult.phi_nodes``.
    L_a, L_b : float or array_like
        The panel lengths solved for, mm (clamps included).
    L_d : float
        mm, as for :func:`flexpanel.forward_kinematics`.
    geometry : Geometry, optional
        The geometry solved for (:class:`flexpanel.Geometry`, single numbers).
    n_points : int
        Samples per panel's elastic part.

    Returns
    -------
    dict with ``self``, ``panels``, ``platform`` and ``any``, (...) bool each, and
    ``segment_tests`` (int): how many segment tests (pose x class) ran.
    """
    shape, phi, lam, _, clamps, _, grid = _physical(phi_nodes, L_a, L_b, L_d, geometry)
    selfc, panels, platform, full = contact_flags(phi, lam, clamps, grid, n_points)
    out = {"self": selfc, "panels": panels, "platform": platform, "any": selfc | panels | platform}
    out = {key: (value.reshape(shape)[()] if not shape else value.reshape(shape)) for key, value in out.items()}
    out["segment_tests"] = full
    return out


def panel_polylines(phi_nodes, L_a, L_b, *, L_d, geometry=None, n_points=CONTACT_POINTS):
    """The panels as :func:`contact` samples them: (..., 2 panels, n_points + 2, 2 = (x, z)), mm.

    Point 0 is the roller, point 1 the start of the elastic part, the last point the
    panel's end on the platform (A or B); a zero clamp repeats a point.
    """
    shape, phi, lam, _, clamps, _, grid = _physical(phi_nodes, L_a, L_b, L_d, geometry)
    return (L_d * polylines(phi, lam, clamps, grid, n_points)).reshape(shape + (2, n_points + 2, 2))


def bending_energy(phi_nodes, L_a, L_b, *, L_d, geometry=None):
    """Bending energy of each panel per unit EI_A, E_p = (k_p / 2) int_0^{l_p} phi_p'^2 ds, 1/mm, shape (..., 2).

    Exact for the nodal interpolant (Gauss-Legendre quadrature of its derivative squared);
    k = (1, geometry.stiffness_ratio). Multiply by EI_A for the energy.

    >>> phi = -0.7 * np.broadcast_to(chebyshev_grid(21).nodes, (2, 21))   # constant curvature 0.7 / L
    >>> print(np.round(bending_energy(phi, 300.0, 200.0, L_d=210.0), 8))
    [0.00081667 0.001225  ]
    """
    shape, phi, lam, geo, _, _, grid = _physical(phi_nodes, L_a, L_b, L_d, geometry)
    Q = _gauss_matrices(grid.n_nodes)[2]
    derivative = phi @ Q.T
    k = np.stack([np.ones(lam.shape[0]), geo[:, 2]], axis=1)
    energy = 0.5 * k * (derivative * derivative).sum(axis=-1) / (lam * L_d)
    return energy.reshape(shape + (2,))


def spectral_tail(phi, grid):
    """Relative size of the last three Chebyshev coefficients of the nodal angles, (M,).

    Above ~1e-3 the grid does not resolve the shape (the solution may be an artefact)."""
    c = phi @ _coefficient_matrix(grid.n_nodes).T
    scale = np.maximum(np.abs(c).max(axis=-1), 1e-300)
    return (np.abs(c[..., -3:]).max(axis=-1) / scale).max(axis=-1)


# --------------------------------------------------------------------------------------
# inverse kinematics: the fold of the position map
# --------------------------------------------------------------------------------------
def position_fold_theta(lam_short):
    """theta_f(lambda_s): |l_a - l_b| / L_d of the position fold, interpolated in :data:`FOLD_TABLE` (nan outside it).

    >>> print(f"{float(position_fold_theta(1.0)):.4f}", bool(np.isnan(position_fold_theta(0.01))))
    3.3163 True
    """
    lam_short = np.asarray(lam_short, dtype=float)
    inside = (lam_short >= FOLD_TABLE[0, 0]) & (lam_short <= FOLD_TABLE[-1, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.interp(np.log(lam_short), np.log(FOLD_TABLE[:, 0]), FOLD_TABLE[:, 1])
    return np.where(inside, value, np.nan)


def fold_partner_start(lam, det, band=PARTNER_BAND):
    """Where a second IK solution may exist, and where to look for it (elastic lengths in units of L_d).

    ``lam`` (M, 2) is the solution, ``det`` (M,) det d(x_M, z_M)/d(L_a, L_b) there. A
    partner is possible where det < 0 (beyond the fold: the same pose is reached on the near
    side too, in every tested case), where |theta| > band theta_f, or where lambda_s is
    outside :data:`FOLD_TABLE`. The start is the solution reflected across the fold along
    the longer length, l_long' = l_short + (2 theta_f - |theta|) L_d (the IK converged from
    there to the partner in 4-5 steps in the tests), or for lambda_s outside the table the
    longer length moved by a quarter of L_d away from the solution's side.

    Returns (search (M,) bool, start (M, 2)).
    """
    short = lam.min(axis=1)
    theta = np.abs(lam[:, 0] - lam[:, 1])
    fold = position_fold_theta(short)
    known = np.isfinite(fold)
    search = (det < 0) | ~known | (theta > band * np.where(known, fold, 0.0))
    reflected = np.where(known, 2 * np.where(known, fold, 0.0) - theta, theta + np.where(det < 0, -0.25, 0.25))
    longer = short + np.maximum(reflected, 0.0)
    a_longer = lam[:, 0] >= lam[:, 1]
    start = np.stack([np.where(a_longer, longer, short), np.where(a_longer, short, longer)], axis=1)
    return search, start


def range_is_unique(L_a_range, L_b_range, *, L_d, geometry=None, band=PARTNER_BAND):
    """Whether position-only IK is unique on the primary branch for lengths in a box (the fold table's geometry).

    The fold |theta| = theta_f(lambda_s) rises with lambda_s, so over a box
    [a0, a1] x [b0, b1] the largest |theta| / theta_f is at a corner (a1, b0) or (a0, b1).
    The box is free of the fold and of its partner band if |theta| <= band theta_f at both
    corners (every two-solution target of [50, 800]^2 mm had |theta| >= 0.71 theta_f on the
    near side). False when a corner is outside the fold table (not verified). Of the
    ``geometry`` (:class:`flexpanel.Geometry`) only the clamps enter: the table is that of
    platform width L_d and equal stiffnesses.

    >>> range_is_unique((150.0, 400.0), (150.0, 400.0), L_d=210.0)       # the paper's range
    True
    >>> range_is_unique((50.0, 800.0), (50.0, 800.0), L_d=210.0)
    False
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    (a0, a1), (b0, b1) = (positive_array("L_a_range", L_a_range, "mm"), positive_array("L_b_range", L_b_range, "mm"))
    _, base, tip, _ = single_numbers(geometry, L_d)
    clamps = base + tip
    corners = (np.array([[a1, b0], [a0, b1]], dtype=float) - clamps) / L_d
    theta = np.abs(corners[:, 0] - corners[:, 1])
    fold = position_fold_theta(corners.min(axis=1))
    return bool(np.all(np.isfinite(fold)) and np.all(theta <= band * fold))
