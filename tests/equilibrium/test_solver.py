"""The solver core against plain references: the equations written out, a dense solve, numpy's solve.

- the collocation equations against the same equations written out plainly for one pose,
  and their Jacobian blocks against central differences of that plain residual;
- the Newton step and the implicit-function derivatives by block elimination
  (:func:`flexpanel.equilibrium.solver.linear_solve`) against :func:`numpy.linalg.solve`
  of the dense system assembled from the blocks;
- the hand-written stacked solve (LAPACK's dgesv for small stacks) against numpy.linalg.solve;
- the numerical IK's evaluation at a solution against forward_kinematics(jacobian=True).
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics
from flexpanel.equilibrium import solver
from flexpanel.equilibrium.collocation import chebyshev_grid

L_D = PAPER_L_D
GRID = chebyshev_grid(21)
GEOMETRIES = {"default": (1.0, 1.0), "other": (190.0 / L_D, 1.3)}     # (omega, kappa)


def perturbed_states(n_poses, omega, kappa, seed=3):
    """Arbitrary states near solutions (away from them: the residual is not zero), with their lengths."""
    rng = np.random.default_rng(seed)
    lam = np.column_stack([rng.uniform(1.0, 1.9, n_poses), rng.uniform(0.7, 1.0, n_poses)])
    geo = np.tile([omega, 1.0, kappa], (n_poses, 1))
    phi, globals_ = solver.constant_curvature(lam, geo, GRID)
    solver.newton(phi, globals_, lam, geo, GRID, 1e-12, 30)
    phi = phi + 0.02 * rng.standard_normal(phi.shape)
    globals_ = globals_ + np.array([0.01, 0.03, -0.02])
    phi[..., 0] = 0.0
    phi[..., -1] = -globals_[:, :1]
    return phi, globals_, lam, geo


def plain_residual(u, lam, omega, kappa, grid=GRID):
    """R(u) of one pose written out: Eq 1 at the interior nodes of both panels, the closure, the moments."""
    n, m = grid.n_nodes, grid.n_nodes - 2
    phi = np.zeros((2, n))
    phi[:, 1:-1] = u[:2 * m].reshape(2, m)
    phi[:, -1] = -u[2 * m]
    beta, px, pz = u[2 * m:]
    lam_a, lam_b = lam
    load = px * np.sin(phi) - pz * np.cos(phi)
    F_a = grid.D2[1:-1] @ phi[0] - lam_a**2 * load[0, 1:-1]
    F_b = grid.D2[1:-1] @ phi[1] + lam_b**2 / kappa * load[1, 1:-1]
    w, slope = grid.weights, grid.D[-1]
    G = [lam_a * w @ np.cos(phi[0]) - lam_b * w @ np.cos(phi[1]) - omega * np.sin(beta),
         lam_a * w @ np.sin(phi[0]) - lam_b * w @ np.sin(phi[1]) + 1.0 - omega * np.cos(beta),
         slope @ phi[0] / lam_a + kappa * slope @ phi[1] / lam_b + omega * (np.sin(beta) * pz - np.cos(beta) * px)]
    return np.r_[F_a, F_b, G]


def state_vector(phi, globals_):
    return np.r_[phi[:, 1:-1].ravel(), globals_]


def dense_system(equations, pose):
    """The dense Jacobian R_u and the columns [R, R_lam_a, R_lam_b] of one pose, assembled from the blocks."""
    F, G, rhs, dF, dG, dG_globals, dG_params = (part[pose] for part in equations)
    m = F.shape[-1]
    size = 2 * m + 3
    jacobian = np.zeros((size, size))
    right = np.zeros((size, 3))
    for p in range(2):
        rows = slice(p * m, (p + 1) * m)
        jacobian[rows, rows] = dF[p]
        jacobian[rows, 2 * m:] = rhs[p, :, 1:4]
        jacobian[2 * m:, rows] = dG[p]
        right[rows, 0] = F[p]
        right[rows, 1 + p] = rhs[p, :, 4]
    jacobian[2 * m:, 2 * m:] = dG_globals
    right[2 * m:, 0] = G
    right[2 * m:, 1:] = dG_params[:, :2]
    return jacobian, right


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_the_equations_are_the_plain_ones_and_their_jacobian_their_derivative(name):
    omega, kappa = GEOMETRIES[name]
    phi, globals_, lam, geo = perturbed_states(3, omega, kappa)
    equations = solver.collocation_equations(phi, globals_, lam, geo, GRID, True, 2)
    for pose in range(3):
        u = state_vector(phi[pose], globals_[pose])
        plain = plain_residual(u, lam[pose], omega, kappa)
        assert np.abs(plain).max() > 1e-3                                   # away from a solution
        jacobian, right = dense_system(equations, pose)
        np.testing.assert_allclose(right[:, 0], plain, rtol=0, atol=1e-11)
        h = 1e-6
        numeric = np.stack([(plain_residual(u + h * e, lam[pose], omega, kappa)
                             - plain_residual(u - h * e, lam[pose], omega, kappa)) / (2 * h)
                            for e in np.eye(u.size)], axis=1)
        scale = np.abs(numeric).max()
        np.testing.assert_allclose(jacobian, numeric, rtol=0, atol=1e-7 * scale)
        for j in range(2):
            step = np.zeros(2)
            step[j] = h
            d_lam = (plain_residual(u, lam[pose] + step, omega, kappa)
                     - plain_residual(u, lam[pose] - step, omega, kappa)) / (2 * h)
            np.testing.assert_allclose(right[:, 1 + j], d_lam, rtol=0, atol=1e-7 * np.abs(d_lam).max())


@pytest.mark.parametrize("n_poses", [1, 2, 5])
@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_block_elimination_is_the_dense_solve(name, n_poses):
    """The Newton step and du/dlam by block elimination against numpy.linalg.solve of the dense system
    (a batch of one and two takes the dgesv route of stacked_solve, five the numpy one)."""
    omega, kappa = GEOMETRIES[name]
    phi, globals_, lam, geo = perturbed_states(n_poses, omega, kappa, seed=n_poses)
    equations = solver.collocation_equations(phi, globals_, lam, geo, GRID, True, 2)
    d_phi, d_globals, tangent_phi, tangent_globals = solver.linear_solve(equations, lam, geo, 2)
    m = GRID.n_nodes - 2
    for pose in range(n_poses):
        jacobian, right = dense_system(equations, pose)
        reference = -np.linalg.solve(jacobian, right)
        np.testing.assert_allclose(d_phi[pose].ravel(), reference[:2 * m, 0], rtol=0, atol=1e-11)
        np.testing.assert_allclose(d_globals[pose], reference[2 * m:, 0], rtol=0, atol=1e-11)
        np.testing.assert_allclose(tangent_phi[pose, :, 1:-1].reshape(2 * m, 2), reference[:2 * m, 1:], rtol=0,
                                   atol=1e-10)
        np.testing.assert_allclose(tangent_globals[pose], reference[2 * m:, 1:], rtol=0, atol=1e-10)
        np.testing.assert_array_equal(tangent_phi[pose, :, 0], 0.0)
        np.testing.assert_array_equal(tangent_phi[pose, :, -1], np.tile(-tangent_globals[pose, 0], (2, 1)))
    # Without the derivatives: the same step.
    plain = solver.linear_solve(solver.collocation_equations(phi, globals_, lam, geo, GRID, True), lam, geo)
    np.testing.assert_allclose(plain[0], d_phi, rtol=0, atol=1e-12)
    np.testing.assert_allclose(plain[1], d_globals, rtol=0, atol=1e-12)


@pytest.mark.parametrize("stack", [(1,), (2,), (1, 2), (3,), (7, 2)])
def test_stacked_solve_is_numpy_solve(stack):
    rng = np.random.default_rng(len(stack) * 10 + stack[0])
    matrices = rng.standard_normal(stack + (6, 6)) + 4 * np.eye(6)
    rhs = rng.standard_normal(stack + (6, 3))
    np.testing.assert_allclose(solver.stacked_solve(matrices, rhs), np.linalg.solve(matrices, rhs), rtol=1e-12,
                               atol=1e-13)
    # A singular system gives nan (not an exception) on both routes, the others their solutions.
    matrices[(0,) * len(stack)] = 0.0
    solved = solver.stacked_solve(matrices, rhs)
    assert np.isnan(solved[(0,) * len(stack)]).all()
    others = np.ones(stack, dtype=bool)
    others[(0,) * len(stack)] = False
    np.testing.assert_allclose(solved[others], np.linalg.solve(matrices[others], rhs[others]), rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("geometry", [Geometry(), Geometry(platform_width=190.0, base_clamp=10.0, platform_clamp=15.0,
                                                           stiffness_ratio=1.3)], ids=["default", "other"])
def test_the_ik_evaluation_at_a_solution_is_the_forward_models_jacobian(geometry):
    exact = forward_kinematics(300.0, 200.0, L_d=L_D, jacobian=True, geometry=geometry)
    width, base, tip, ratio = geometry.values(L_D)
    lam = (np.array([[300.0, 200.0]]) - base - tip) / L_D
    geo = np.array([[width / L_D, 1.0, ratio]])
    phi = exact.phi_nodes[None]
    globals_ = np.r_[-exact.phi_nodes[0, -1], exact.force * L_D**2][None]
    d_phi, d_globals, _, _, corrected, jacobian = solver.linearise(phi, globals_, lam, geo,
                                                                   np.array([[base, tip]]) / L_D, GRID)
    assert np.abs(d_phi).max() < 1e-12 and np.abs(d_globals).max() < 1e-12      # at a solution
    jacobian = jacobian[0].copy()
    jacobian[2] /= L_D
    np.testing.assert_allclose(jacobian, exact.jacobian, rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(corrected[0] * [L_D, L_D, 1.0], [exact.x_M, exact.z_M, exact.beta], rtol=0, atol=1e-10)
