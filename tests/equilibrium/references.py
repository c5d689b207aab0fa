"""Plain references for the equilibrium room's checks: what a hand-written fast path is compared with.

- :func:`segments_cross`: whether any segment of one set properly crosses any of another, by brute force
  (every pair), the reference of :func:`flexpanel.equilibrium.contact.contact`'s cheap tests;
- :func:`bending_energy`: each panel's bending energy, by Gauss-Legendre quadrature of the interpolant;
- :func:`spectral_tail`: how well the grid resolves a shape (its last Chebyshev coefficients);
- :func:`agree`: two results are the same equilibrium.
"""

import numpy as np
from numpy.polynomial import chebyshev

from flexpanel.equilibrium.collocation import chebyshev_grid


def agree(a, b, tol=1e-6):
    """Same equilibrium: nodal angles within ``tol`` rad (both converged)."""
    close = np.abs(a.phi_nodes - b.phi_nodes).max(axis=(-1, -2)) < tol
    return np.asarray(a.converged) & np.asarray(b.converged) & close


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


def bending_energy(phi_nodes, L_a, L_b, *, L_d, clamps=0.0, stiffness_ratio=1.0):
    """Bending energy of each panel per unit EI_A, E_p = (k_p / 2) int_0^{l_p} phi_p'^2 ds, 1/mm, shape (..., 2).

    Exact for the nodal interpolant: Gauss-Legendre quadrature of its derivative squared
    (as many points as nodes); k = (1, stiffness_ratio), l_p = L_p - clamps.

    >>> phi = -0.7 * np.broadcast_to(chebyshev_grid(21).nodes, (2, 21))   # constant curvature 0.7 / L
    >>> print(np.round(bending_energy(phi, 300.0, 200.0, L_d=210.0), 8))
    [0.00081667 0.001225  ]
    """
    phi = np.asarray(phi_nodes, dtype=float)
    grid = chebyshev_grid(phi.shape[-1])
    x, w = np.polynomial.legendre.leggauss(grid.n_nodes)
    derivative = phi @ (grid.interpolation((x + 1) / 2) @ grid.D).T          # phi_sigma at the Gauss points
    lengths = np.stack(np.broadcast_arrays(np.asarray(L_a, float), np.asarray(L_b, float)), axis=-1) - clamps
    k = np.array([1.0, stiffness_ratio])
    return 0.5 * k * (derivative**2 @ (w / 2)) / lengths


def spectral_tail(phi, grid):
    """Relative size of the last three Chebyshev coefficients of the nodal angles, (M,).

    Above ~1e-3 the grid does not resolve the shape (the solution may be an artefact)."""
    coefficients = phi @ np.linalg.inv(chebyshev.chebvander(2 * grid.nodes - 1, grid.n_nodes - 1)).T
    scale = np.maximum(np.abs(coefficients).max(axis=-1), 1e-300)
    return (np.abs(coefficients[..., -3:]).max(axis=-1) / scale).max(axis=-1)
