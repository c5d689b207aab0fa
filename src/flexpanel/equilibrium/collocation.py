"""Chebyshev–Lobatto collocation on the unit interval: the discretisation of the panels.

A panel of length L is described by its tangent angle at the nodes sigma_j = s_j / L of
a Chebyshev–Lobatto grid on [0, 1]. Derivatives are taken with the spectral
differentiation matrix and integrals with the Clenshaw–Curtis weights of the same
grid, both exact for the polynomial interpolant of the nodal values, so that the
error of a smooth solution falls faster than any power of the number of nodes.

References
----------
L. N. Trefethen, *Spectral Methods in MATLAB*, SIAM (2000), chapters 6 and 12
(differentiation matrix, Clenshaw–Curtis quadrature).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev

from .._checks import count

__all__ = ["ChebyshevGrid", "chebyshev_grid"]


@dataclass(frozen=True, eq=False)
class ChebyshevGrid:
    """Nodes, differentiation matrices and quadrature weights on [0, 1].

    Attributes
    ----------
    n_nodes : int
        Number of nodes, N + 1 for polynomials of degree N.
    nodes : ndarray, shape (n_nodes,)
        sigma_j = (1 - cos(pi j / N)) / 2, ascending from 0 to 1.
    D, D2 : ndarray, shape (n_nodes, n_nodes)
        First and second derivative with respect to sigma of the interpolant.
    weights : ndarray, shape (n_nodes,)
        Clenshaw–Curtis weights: ``weights @ f`` is the integral over [0, 1] of the
        interpolant of f (they sum to 1).
    """

    n_nodes: int
    nodes: np.ndarray
    D: np.ndarray
    D2: np.ndarray
    weights: np.ndarray

    def _coefficients(self):
        """Map nodal values to Chebyshev coefficients (in t = 2 sigma - 1)."""
        vandermonde = chebyshev.chebvander(2 * self.nodes - 1, self.n_nodes - 1)
        return np.linalg.inv(vandermonde)

    def interpolation(self, sigma):
        """Matrix that evaluates the interpolant of nodal values at the points ``sigma``.

        Examples
        --------
        >>> grid = chebyshev_grid(9)
        >>> f = grid.nodes**3
        >>> print(f"{(grid.interpolation([0.3]) @ f)[0]:.12f}")
        0.027000000000
        """
        t = 2 * np.asarray(sigma, dtype=float) - 1
        basis = chebyshev.chebvander(t, self.n_nodes - 1)
        return basis @ self._coefficients()

    def cumulative(self, sigma):
        """Matrix giving the integral from 0 to each ``sigma`` of the interpolant.

        Examples
        --------
        >>> grid = chebyshev_grid(9)
        >>> f = np.cos(grid.nodes)
        >>> print(f"{(grid.cumulative([1.0]) @ f)[0]:.12f} {np.sin(1.0):.12f}")
        0.841470984808 0.841470984808
        """
        t = 2 * np.asarray(sigma, dtype=float) - 1
        degree = self.n_nodes - 1
        # Antiderivative of each T_k in t, zero at t = -1 (sigma = 0); d sigma = dt / 2.
        antiderivatives = chebyshev.chebint(np.eye(degree + 1), lbnd=-1, axis=0) / 2
        basis = chebyshev.chebvander(t, degree + 1)
        return basis @ antiderivatives @ self._coefficients()


def _barycentric_weights(n_nodes):
    """Barycentric weights of the Chebyshev–Lobatto points, (-1)^j, halved at both ends."""
    weights = (-1.0) ** np.arange(n_nodes)
    weights[[0, -1]] *= 0.5
    return weights


@lru_cache(maxsize=32)
def chebyshev_grid(n_nodes):
    """The Chebyshev–Lobatto grid with ``n_nodes`` nodes on [0, 1] (cached).

    Parameters
    ----------
    n_nodes : int
        At least 3 (two boundary nodes and one interior collocation node).

    Returns
    -------
    ChebyshevGrid

    Raises
    ------
    TypeError, ValueError
        If ``n_nodes`` is not an integer, or is less than 3.

    Examples
    --------
    >>> grid = chebyshev_grid(5)
    >>> print(" ".join(f"{s:.4f}" for s in grid.nodes))
    0.0000 0.1464 0.5000 0.8536 1.0000
    >>> f = grid.nodes**2            # derivative 2 sigma, integral 1/3
    >>> print(f"{(grid.D @ f)[-1]:.12f} {grid.weights @ f:.12f}")
    2.000000000000 0.333333333333
    """
    n_nodes = count("n_nodes", n_nodes, 3)
    degree = n_nodes - 1
    nodes = (1 - np.cos(np.pi * np.arange(n_nodes) / degree)) / 2
    # Differentiation matrix from the barycentric formula (Trefethen 2000, ch. 6); the
    # diagonal is minus the row sums, so that constants are differentiated exactly to 0.
    bary = _barycentric_weights(n_nodes)
    difference = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(difference, 1.0)
    D = (bary[None, :] / bary[:, None]) / difference
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    # Clenshaw–Curtis weights: integrate the Chebyshev series of the interpolant term by
    # term, int_{-1}^{1} T_k dt = 2 / (1 - k^2) for even k, 0 for odd k; d sigma = dt / 2.
    moments = np.zeros(n_nodes)
    even = np.arange(0, n_nodes, 2)
    moments[even] = 1.0 / (1.0 - even.astype(float) ** 2)
    vandermonde = chebyshev.chebvander(2 * nodes - 1, degree)
    weights = np.linalg.solve(vandermonde.T, moments)
    grid = ChebyshevGrid(n_nodes, nodes, D, D @ D, weights)
    for array in (grid.nodes, grid.D, grid.D2, grid.weights):
        array.setflags(write=False)
    return grid
