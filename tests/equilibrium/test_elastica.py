"""The single elastica: collocation against exact solutions, and the exact solutions themselves."""

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from flexpanel.equilibrium.collocation import chebyshev_grid
from flexpanel.equilibrium.elastica import cantilever_tip_load_exact, end_moment_arc, solve_cantilever


def cantilever_by_solve_bvp(alpha):
    """Tip load alpha = P L^2/EI on a unit cantilever, by scipy's solve_bvp (independent of
    both the elliptic integrals and the collocation). Returns (tip slope, x/L, delta/L)."""

    def rhs(s, y):  # y = (phi, phi', x, z); phi'' = P cos(phi) for a downward load P
        return np.vstack([y[1], alpha * np.cos(y[0]), np.cos(y[0]), np.sin(y[0])])

    def bc(ya, yb):
        return np.array([ya[0], yb[1], ya[2], ya[3]])

    s = np.linspace(0, 1, 21)
    guess = np.zeros((4, s.size))
    guess[2] = s
    sol = solve_bvp(rhs, bc, s, guess, tol=1e-11, max_nodes=200000)
    assert sol.success, sol.message
    tip = sol.y[:, -1]
    return -tip[0], tip[2], -tip[3]


@pytest.mark.parametrize("alpha", [0.3, 1.0, 2.5, 6.0])
def test_bisshopp_drucker_formulas_against_solve_bvp(alpha):
    exact = cantilever_tip_load_exact(alpha)
    numeric = cantilever_by_solve_bvp(alpha)
    np.testing.assert_allclose(exact, numeric, rtol=0, atol=1e-8)


@pytest.mark.parametrize("alpha", [0.3, 1.0, 2.5, 6.0])
def test_collocation_cantilever_against_bisshopp_drucker(alpha):
    length = 300.0
    phi0, x_ratio, deflection = cantilever_tip_load_exact(alpha)
    r = solve_cantilever(length, force=(0.0, -alpha / length**2), n_nodes=33)
    assert r.success
    assert abs(-r.tip_angle - phi0) < 1e-12
    assert abs(r.x_tip - length * x_ratio) < 1e-10          # mm
    assert abs(-r.z_tip - length * deflection) < 1e-10


def test_collocation_cantilever_converges_spectrally():
    phi0, x_ratio, deflection = cantilever_tip_load_exact(3.0)
    errors = []
    for n in (7, 9, 11, 13, 15, 17):
        r = solve_cantilever(1.0, force=(0.0, -3.0), n_nodes=n)
        errors.append(np.hypot(r.x_tip - x_ratio, -r.z_tip - deflection))
    assert all(b < a / 3 for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-9


@pytest.mark.parametrize("curvature", [-0.02, 0.004, 0.015])
def test_pure_end_moment_gives_the_exact_arc(curvature):
    length = 250.0
    r = solve_cantilever(length, moment=curvature, n_nodes=25)
    x, z, angle = end_moment_arc(length, curvature)
    np.testing.assert_allclose([r.x_tip, r.z_tip, r.tip_angle], [x, z, angle], rtol=0, atol=1e-10)
    # The curvature is constant along the arc.
    grid = chebyshev_grid(25)
    np.testing.assert_allclose(grid.D @ r.phi / length, curvature, rtol=0, atol=1e-12)


def test_grid_is_exact_for_polynomials():
    grid = chebyshev_grid(9)
    sigma = grid.nodes
    f = 3 * sigma**8 - sigma**5 + 2 * sigma
    np.testing.assert_allclose(grid.D @ f, 24 * sigma**7 - 5 * sigma**4 + 2, atol=1e-11)
    np.testing.assert_allclose(grid.D2 @ f, 168 * sigma**6 - 20 * sigma**3, atol=1e-9)
    assert abs(grid.weights @ f - (3 / 9 - 1 / 6 + 1)) < 1e-14
    points = np.array([0.0, 0.25, 0.7, 1.0])
    np.testing.assert_allclose(grid.cumulative(points) @ f, points**9 / 3 - points**6 / 6 + points**2, atol=1e-14)
    np.testing.assert_allclose(grid.interpolation(points) @ f, 3 * points**8 - points**5 + 2 * points, atol=1e-14)


@pytest.mark.parametrize("bad, error", [(2, ValueError), (0, ValueError), (-4, ValueError), (5.0, TypeError),
                                        (True, TypeError), ("9", TypeError)])
def test_grid_refuses_bad_node_counts(bad, error):
    with pytest.raises(error, match="n_nodes"):
        chebyshev_grid(bad)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan, np.inf])
def test_single_beam_refuses_bad_input(bad):
    with pytest.raises(ValueError, match="length"):
        solve_cantilever(bad)
    with pytest.raises(ValueError, match="alpha"):
        cantilever_tip_load_exact(bad)
