"""Stability: the index of solved equilibria, its modes, and its fast kernels against plain references.

Cases from the research on the forward model's reliability (L_d = 210 mm, 21 nodes): unstable
equilibria, the clamped-clamped modes of the straight pose, a fold of a spurious branch.
"""

import dataclasses

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics
from flexpanel.equilibrium import stability
from flexpanel.equilibrium.collocation import chebyshev_grid
from flexpanel.equilibrium.solver import collocation_equations
from references import spectral_tail

L_D = PAPER_L_D


def test_an_unstable_contact_free_equilibrium():
    """(675, 40): the cold solve converges to an equilibrium with one unstable direction and no contact."""
    for L_a, L_b in ((675.0, 40.0), (40.0, 675.0)):
        cold = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
        assert cold.converged and cold.status == 8 and cold.stability_index == 1 and not cold.stable
        assert not (cold.self_contact or cold.panel_contact or cold.platform_contact)
        assert "unstable" in cold.message
        assert forward_kinematics(L_a, L_b, L_d=L_D).success


def test_unstable_indices():
    a, b = np.array([1200.0, 1175.0, 995.0, 895.0]), np.array([210.0, 195.0, 370.0, 245.0])
    r = forward_kinematics(a, b, L_d=L_D, branch="nearest")
    np.testing.assert_array_equal(r.stability_index, [1, 2, 2, 1])
    s = stability.stability(r.phi_nodes, r.force, a, b, L_d=L_D, margin=True)
    assert (s["mu"][:, 0] < 0).all() and not s["stable"].any()


@pytest.mark.parametrize("L", [100.0, 210.0, 400.0])
def test_straight_pose_lowest_modes_are_clamped_clamped(L):
    r = forward_kinematics(L, L, L_d=L_D)
    s = stability.stability(r.phi_nodes, r.force, L, L, L_d=L_D, margin=True, n_modes=3)
    np.testing.assert_allclose(s["mu"], np.array([1.0, 4.0, 4.0]) * (np.pi * L_D / L) ** 2, rtol=1e-8)


@pytest.mark.parametrize("geometry", [Geometry(), Geometry(platform_width=195.0, stiffness_ratio=0.85),
                                      Geometry(platform_width=225.0, base_clamp=10.0, platform_clamp=5.0,
                                               stiffness_ratio=1.2)], ids=["default", "narrow", "wide"])
def test_block_inertia_agrees_with_the_eigenproblem_and_the_state_determinant(geometry):
    """The index by block elimination against the projected eigenproblem; its parity against the sign
    of det of the forward model's Jacobian (a simple eigenvalue through 0 flips both); and the
    Lagrangian's gradient at the collocation solutions is small: the energy (with the platform width
    and the stiffness ratio) is the one whose stationary points the forward model solves."""
    rng = np.random.default_rng(3)
    clamps = geometry.base_clamp + geometry.platform_clamp
    a = np.r_[rng.uniform(600, 1500, 150), rng.uniform(150, 400, 40), 1200.0, 1175.0, 995.0, 895.0] + clamps
    b = np.r_[rng.uniform(30, 500, 150), rng.uniform(150, 400, 40), 210.0, 195.0, 370.0, 245.0] + clamps
    # Unstable equilibria: the raw cold solves of the default geometry, warm-started into this one.
    r = forward_kinematics(a - clamps, b - clamps, L_d=L_D, branch="nearest")
    if geometry != Geometry():
        r = forward_kinematics(a, b, L_d=L_D, initial=r, geometry=geometry)
    ok = r.converged
    s = stability.stability(r.phi_nodes[ok], r.force[ok], a[ok], b[ok], L_d=L_D, margin=True, n_modes=37,
                              geometry=geometry)
    np.testing.assert_array_equal(s["index"], (s["mu"] < -1e-9).sum(axis=1))
    np.testing.assert_array_equal(s["index"], r.stability_index[ok])
    assert (s["index"] > 0).any() and (s["index"] == 0).any()
    # parity against det of the collocation Jacobian
    lam = np.stack([a[ok], b[ok]], axis=1) / L_D - clamps / L_D
    geo = np.empty((lam.shape[0], 3))
    geo[:] = (geometry.resolved(L_D).platform_width / L_D, 1.0, geometry.stiffness_ratio)
    phi = r.phi_nodes[ok]
    globals_ = np.concatenate([-phi[:, 0, -1:], r.force[ok] * L_D**2], axis=1)
    _, _, rhs, dF, dG, dG_globals = collocation_equations(phi, globals_, lam, geo, chebyshev_grid(21), True)
    schur = dG_globals - np.einsum("mpkn,mpnj->mkj", dG, np.linalg.solve(dF, rhs[..., 1:4]))
    sign = np.linalg.slogdet(dF)[0].prod(axis=1) * np.sign(np.linalg.det(schur))
    straight = sign[s["index"] == 0][0]
    np.testing.assert_array_equal(sign * straight, (-1.0) ** s["index"])
    resolved = spectral_tail(phi, chebyshev_grid(21)) < 1e-3
    assert np.median(s["gradient"]) < 1e-4 and s["gradient"][resolved & (s["index"] == 0)].max() < 1e-3


@pytest.mark.parametrize("rho", [0.5, 2.0])
def test_stiffness_ratio_mirror_identity(rho):
    """Swapping the panels maps (L_a, L_b, rho) to (L_b, L_a, 1 / rho) with the energy per unit EI_A divided
    by rho: the stability eigenvalues scale by 1 / rho."""
    stiffer, softer = Geometry(stiffness_ratio=rho), Geometry(stiffness_ratio=1 / rho)
    r = forward_kinematics(350.0, 200.0, L_d=L_D, geometry=stiffer)
    m = forward_kinematics(200.0, 350.0, L_d=L_D, geometry=softer)
    np.testing.assert_allclose(m.phi_nodes, -r.phi_nodes[::-1], atol=1e-11)
    s = stability.stability(r.phi_nodes, r.force, 350.0, 200.0, L_d=L_D, geometry=stiffer, margin=True, n_modes=3)
    t = stability.stability(m.phi_nodes, m.force, 200.0, 350.0, L_d=L_D, geometry=softer, margin=True, n_modes=3)
    np.testing.assert_allclose(t["mu"], s["mu"] / rho, rtol=1e-8)
    u = stability.stability(r.phi_nodes, r.force, 350.0, 200.0, L_d=L_D, margin=True)
    assert abs(u["mu"][0] - s["mu"][0]) > 1e-2                                 # and the ratio matters


def test_a_fold_of_a_spurious_branch():
    """The stable equilibrium of the cold solve at (1290, 320), followed down in L_a by warm starts
    (the caller's path), folds at L_a = 802.05 mm: mu -> 0, and the partner equilibrium at the same
    lengths has one unstable direction; warm-started results carry the checks."""
    b = 320.0
    r = forward_kinematics(1290.0, b, L_d=L_D, branch="nearest")
    mus = {}
    for a in np.r_[np.linspace(1290, 810, 49), 805, 803, 802.5, 802.1]:
        r = forward_kinematics(a, b, L_d=L_D, initial=r)
        assert r.converged and r.checked and r.stable
        if a in (900.0, 802.1):
            mus[a] = stability.stability(r.phi_nodes, r.force, a, b, L_d=L_D, margin=True)["mu"][0]
    assert 0 < mus[802.1] < 0.05 < 0.2 < mus[900.0]
    past = forward_kinematics(801.9, b, L_d=L_D, initial=r)
    assert not past.converged or np.abs(past.phi_nodes - r.phi_nodes).max() > 0.1
    # The partner: Newton from the state moved along the Jacobian's null vector.
    grid = chebyshev_grid(21)
    lam = np.array([802.1, b]) / L_D
    u = _state(r.phi_nodes, r.force)
    null = np.linalg.svd(_dense_jacobian(u, lam, grid))[2][-1]
    for t in (0.32, -0.32):
        moved = u + t * null
        start = dataclasses.replace(r, phi_nodes=_angles(moved, grid.n_nodes), force=moved[-2:] / L_D**2,
                                    continuation=None)
        q = forward_kinematics(802.1, b, L_d=L_D, initial=start)
        if q.converged and np.abs(q.phi_nodes - r.phi_nodes).max() > 1e-3:
            break
    else:
        pytest.fail("no partner found")
    assert q.stability_index == 1 and not q.stable and not q.success
    assert q.status == 6 and q.panel_contact                                 # its panels cross, too
    mu = stability.stability(q.phi_nodes, q.force, 802.1, b, L_d=L_D, margin=True)["mu"][0]
    assert -0.05 < mu < 0


def _state(phi, force):
    """The unknowns as one vector: both panels' interior angles, beta, the force (units of L_d)."""
    return np.r_[phi[:, 1:-1].ravel(), -phi[0, -1], force * L_D**2]


def _angles(u, n):
    """The nodal angles (2, n) of a state vector: 0 at the rollers, -beta at the tips."""
    phi = np.zeros((2, n))
    phi[:, 1:-1] = u[:2 * (n - 2)].reshape(2, n - 2)
    phi[:, -1] = -u[2 * (n - 2)]
    return phi


def _dense_jacobian(u, lam, grid, h=1e-7):
    """R_u by central differences of the residual vector, written out plainly (for the null vector at the fold)."""
    def residual(v):
        phi = _angles(v, grid.n_nodes)
        beta, px, pz = v[-3:]
        sin, cos = np.sin(phi), np.cos(phi)
        scale = np.array([[lam[0] ** 2], [-lam[1] ** 2]])
        F = phi @ grid.D2[1:-1].T - scale * (px * sin[:, 1:-1] - pz * cos[:, 1:-1])
        g, slope = grid.weights, grid.D[-1]
        G = [lam[0] * cos[0] @ g - lam[1] * cos[1] @ g - np.sin(beta),
             lam[0] * sin[0] @ g - lam[1] * sin[1] @ g + 1 - np.cos(beta),
             phi[0] @ slope / lam[0] + phi[1] @ slope / lam[1] + np.sin(beta) * pz - np.cos(beta) * px]
        return np.r_[F.ravel(), G]
    return np.stack([(residual(u + h * e) - residual(u - h * e)) / (2 * h) for e in np.eye(u.size)], axis=1)


# ----------------------------------------------------------------------------- the 3 x 3 inertia
def test_descartes_rule_counts_what_eigvalsh_counts():
    """negative_eigenvalues (Descartes' rule of signs on the characteristic polynomial) against
    numpy.linalg.eigvalsh on symmetric 3 x 3 matrices of every inertia, scaled over many decades;
    a near-singular matrix is flagged uncertain rather than counted (the kernel's floor is absolute
    below unit scale: the matrices it decides are dimensionless, O(1))."""
    rng = np.random.default_rng(11)
    matrices, expected, scales = [], [], []
    for negative in range(4):
        for scale in (1e-6, 1e-2, 1.0, 1e3, 1e6):
            for _ in range(25):
                q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
                values = np.abs(rng.uniform(0.1, 10.0, 3)) * scale
                values[:negative] *= -1.0
                matrices.append(q @ np.diag(values) @ q.T)
                expected.append(negative)
                scales.append(scale)
    S = np.array(matrices)
    S = 0.5 * (S + np.swapaxes(S, 1, 2))
    count, uncertain = stability.negative_eigenvalues(S)
    reference = (np.linalg.eigvalsh(S) < 0).sum(axis=1)
    np.testing.assert_array_equal(reference, expected)
    np.testing.assert_array_equal(count[~uncertain], reference[~uncertain])
    assert not uncertain[np.array(scales) >= 1e-2].any()
    near = np.diag([1.0, -2.0, 1e-14])[None]
    assert stability.negative_eigenvalues(near)[1][0]
    assert stability.negative_eigenvalues(np.full((1, 3, 3), np.nan))[1][0]
