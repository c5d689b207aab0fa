"""Stability of a solved equilibrium: the second variation of the bending energy on the closure (Section 2).

An equilibrium of :mod:`.solver`'s equations is physical only if it is stable: a strict
local minimum of the panels' bending energy under the closure of Eq 10. The model's
equations are the stationarity conditions of the Lagrangian (units of L_d; lambda_p = l_p / L_d
the elastic lengths, P = p L_d^2 the force per unit EI_A, omega = w / L_d, k = (1, kappa)
the bending stiffnesses EI_p / EI_A, s = (1, -1) the sign of the force on each panel)

    Lambda = sum_p (k_p / 2) int_0^lambda_p phi_p'^2 ds - P . g,
    g = A' - B' - omega (sin beta, cos beta),

A' and B' the ends of the elastic parts (the clamps are rigid and cancel in A - B, so they
change neither the energy nor the constraint). The number of unstable directions (the
index) comes from the inertia of the KKT matrix by block elimination of the panels; the 3 x 3
Schur complement's inertia by Descartes' rule of signs on its characteristic polynomial
(:func:`negative_eigenvalues`, compared with :func:`numpy.linalg.eigvalsh` in the tests).

Public: :func:`stability` (physical units, the arrays of a ForwardResult).
Internal API (for :mod:`.forward`): :func:`stability_index`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .._checks import positive_array, positive_scalar
from .collocation import chebyshev_grid
from .geometry import as_geometry, model_inputs, single_numbers
from .solver import PANEL_SIGN as _SIGN

__all__ = ["stability", "stability_index", "negative_eigenvalues", "physical_state"]


# --------------------------------------------------------------------------------------
# the Gram matrices of the interpolant (cached per number of nodes)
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


# --------------------------------------------------------------------------------------
# the second variation on the tangent space of the constraints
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


def negative_eigenvalues(S):
    """The number of negative eigenvalues of symmetric 3 x 3 matrices S (M, 3, 3), and where it is uncertain.

    Descartes' rule of signs on the characteristic polynomial x^3 + c1 x^2 + c2 x + c3: its
    roots are all real (S is symmetric), so the number of negative ones is exactly the
    number of sign changes of p(-x)'s coefficients (-1, c1, -c2, c3), zeros skipped. Where a
    root is about zero (|c3| tiny against the coefficients' scale) or S is not finite, the
    count is flagged uncertain. A few products and comparisons per matrix instead of an
    eigenvalue decomposition; tests/equilibrium/test_stability.py compares it with
    :func:`numpy.linalg.eigvalsh`. Returns (count (M,) int, uncertain (M,) bool).
    """
    a, b, c = S[:, 0, 0], S[:, 0, 1], S[:, 0, 2]
    d, e, f = S[:, 1, 1], S[:, 1, 2], S[:, 2, 2]
    c1 = -(a + d + f)                                          # minus the trace
    c2 = a * d - b * b + a * f - c * c + d * f - e * e        # the sum of the principal 2 x 2 minors
    c3 = -(a * (d * f - e * e) - b * (b * f - c * e) + c * (b * e - c * d))   # minus the determinant
    with np.errstate(all="ignore"):
        uncertain = ~(np.abs(c3) > 1e-12 * (1.0 + np.abs(c1) ** 3 + np.abs(c2) ** 1.5))
    coefficients = np.stack([-np.ones_like(c1), c1, -c2, c3], axis=1)   # p(-x) = -x^3 + c1 x^2 - c2 x + c3
    signs = np.sign(coefficients)
    count = np.zeros(S.shape[0], dtype=int)
    last = signs[:, 0]
    for j in range(1, 4):
        current = signs[:, j]
        change = (current != 0) & (current != last)
        count += change
        last = np.where(current != 0, current, last)
    return count, uncertain


def _index_by_blocks(phi, lam, P, omega, kappa, grid):
    """Number of negative eigenvalues of the reduced Hessian, by inertia additivity on the KKT matrix.

    KKT = [[H, J^T], [J, 0]] ordered (phi_A interior, phi_B interior | beta, nu_x, nu_z) is
    [[H_AA, 0, C_A], [0, H_BB, C_B], [C_A^T, C_B^T, S0]] (the panels couple only through
    beta and the constraints). Haynsworth: In(KKT) = In(H_AA) + In(H_BB) + In(S),
    S = S0 - sum_p C_p^T H_pp^-1 C_p (3 x 3); J having full rank 2,
    #neg(KKT) = #neg(Z^T H Z) + 2 (Gould 1985), so index = #neg(H_AA) + #neg(H_BB) + #neg(S) - 2.
    H_pp (the panel held at both ends) is usually positive definite, which one batched
    Cholesky factorisation confirms. Returns the index (M,) and a flag (M,) of poses where a
    block is near-singular or S's inertia uncertain (then the projected eigenproblem decides).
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
    negative, uncertain = negative_eigenvalues(0.5 * (S + np.swapaxes(S, 1, 2)))
    return negative_blocks + negative - 2, singular | uncertain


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
    :func:`.solver.collocation_equations`. Returns the index (M,)
    int (-1 for a non-finite state) and, with ``margin``, mu L_d^2 (M, n_modes) and the
    gradient of the discrete Lagrangian (M,) (else None, None). See :func:`stability`.
    """
    M = phi.shape[0]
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
# the public, physical-unit version
# --------------------------------------------------------------------------------------
def physical_state(phi_nodes, L_a, L_b, L_d, geometry, force=None):
    """Flatten the arrays of a ForwardResult and the geometry (checked) to the internal variables of :mod:`.solver`.

    ``L_a``, ``L_b`` broadcast to the poses of ``phi_nodes`` (..., 2, n); ``L_d`` and the
    ``geometry`` single numbers. Returns (shape, phi (M, 2, n), lam (M, 2), geo (M, 3),
    clamps (M, 2), globals_ (M, 3) or None, grid).
    """
    phi = np.asarray(phi_nodes, dtype=float)                      # nan for failed poses: flagged, not refused
    if phi.ndim < 2 or phi.shape[-2] != 2:
        raise ValueError(f"phi_nodes must have shape (..., 2, n_nodes), got {phi.shape}")
    shape, n = phi.shape[:-2], phi.shape[-1]
    L_d = positive_scalar("L_d", L_d, "mm")
    geometry = as_geometry(geometry)
    single_numbers(geometry, L_d)
    L_a, L_b = positive_array("L_a", L_a, "mm"), positive_array("L_b", L_b, "mm")
    inputs = model_inputs(np.broadcast_to(L_a, shape), np.broadcast_to(L_b, shape), L_d, geometry)
    M = inputs.lam.shape[0]
    phi = phi.reshape(M, 2, n)
    globals_ = None
    if force is not None:
        globals_ = np.empty((M, 3))
        globals_[:, 0] = -phi[:, 0, -1]
        globals_[:, 1:] = np.asarray(force, dtype=float).reshape(M, 2) * L_d**2
    return shape, phi, inputs.lam, inputs.geo, inputs.geometry[:, 1:3] / L_d, globals_, chebyshev_grid(n)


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
    shape, phi, lam, geo, _, globals_, grid = physical_state(phi_nodes, L_a, L_b, L_d, geometry, force)
    index, mu, gradient = stability_index(phi, globals_, lam, geo, grid, margin=margin, n_modes=n_modes)
    out = {"stable": (index == 0).reshape(shape), "index": index.reshape(shape)}
    if margin:
        out["mu"], out["gradient"] = mu.reshape(shape + (n_modes,)), gradient.reshape(shape)
    return {key: (value[()] if value.ndim == 0 else value) for key, value in out.items()}
