"""success means the physical pose: the primary branch, no contact, stable; and the IK says when it is not unique.

The cases are those of the research on the forward model's reliability (L_d = 210 mm, 21
nodes): cold solves that converge to another equilibrium, shapes in contact, unstable
equilibria, a fold of a spurious branch, and the fold of the position map that makes the
inverse kinematics ambiguous. Each test of a failure class fails if its check is removed
(the pose would then come back with status 0).
"""

import dataclasses

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.equilibrium import forward as fw
from flexpanel.equilibrium import reliability
from flexpanel.equilibrium.collocation import chebyshev_grid
from flexpanel.equilibrium.forward import STATUS_MESSAGES, VERIFIED_NODES, min_bridge, verified_limit
from flexpanel.equilibrium.numerical_ik import NUMERICAL_IK_STATUS
from primary_reference import fine_continuation

L_D = PAPER_L_D
TABLE1 = load_table1()
T1_A, T1_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)


def agree(a, b, tol=1e-6):
    """Same equilibrium: nodal angles within ``tol`` rad (both converged)."""
    return np.asarray(a.converged) & np.asarray(b.converged) & (np.abs(a.phi_nodes - b.phi_nodes).max(axis=(-1, -2)) < tol)


# ----------------------------------------------------------------------------- the sweep
def sweep_grid():
    """L_b from 20 to 800 mm, L_a up to 6 L_b (|L_a - L_b| <= 2600 mm), both bending directions, and the
    research's wrong-branch cases."""
    short = np.geomspace(20.0, 800.0, 7)
    ratio = np.array([1.0, 1.6, 2.5, 4.0, 6.0])
    S, R = np.meshgrid(short, ratio, indexing="ij")
    longer = S * R
    keep = (longer - S) <= 2600.0
    s, l = S[keep], longer[keep]
    extra_a = np.array([1290.0, 1200.0, 1175.0, 361.6356, 705.0, 2025.0, 1140.0, 1420.0, 995.0, 895.0, 675.0, 1300.0])
    extra_b = np.array([320.0, 210.0, 195.0, 12.12, 25.0, 185.0, 130.0, 465.0, 370.0, 245.0, 40.0, 20.0])
    L_a = np.r_[l, s, extra_a, extra_b]
    L_b = np.r_[s, l, extra_b, extra_a]
    return L_a, L_b


def test_every_success_agrees_with_continuation_over_a_wide_range():
    """Cold solves (the default and the raw branch="nearest") against fine continuation from equal
    lengths (steps of 0.05 L_d, 10x finer than the forward model's own): every success agrees.
    The raw cold solves converge to other equilibria at many of these poses, so the test fails if
    the region rule or the checks are removed."""
    L_a, L_b = sweep_grid()
    reference = fine_continuation(L_a, L_b, L_d=L_D, step=0.05)
    primary = forward_kinematics(L_a, L_b, L_d=L_D)
    nearest = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
    for result in (primary, nearest):
        assert agree(result, reference)[result.success].all()
    # The default finds the primary branch everywhere here (converged; success unless in contact).
    assert agree(primary, reference).all()
    in_contact = primary.self_contact | primary.panel_contact | primary.platform_contact
    np.testing.assert_array_equal(primary.success, ~in_contact)
    assert in_contact.sum() == 2 and (primary.status[in_contact] == 5).all()      # the figure-8 at (1300, 20)
    # The raw cold solves: wrong equilibria that converged, none of them a success.
    wrong = nearest.converged & ~agree(nearest, reference)
    assert wrong.sum() >= 20 and not nearest.success[wrong].any()
    assert set(nearest.status[wrong]) <= {5, 6, 7, 8, 9}


def test_the_paper_range_stays_on_the_fast_path_and_passes_every_check():
    r = forward_kinematics(T1_A, T1_B, L_d=L_D)
    assert r.success.all() and (r.continuation_steps == 0).all() and not r.checked.any()
    checked = forward_kinematics(T1_A, T1_B, L_d=L_D, check="always")
    assert checked.checked.all() and checked.success.all() and (checked.stability_index == 0).all()
    for name in ("x_M", "z_M", "beta", "phi_nodes", "force", "nit"):
        np.testing.assert_array_equal(getattr(checked, name), getattr(r, name))
    s = reliability.stability(r.phi_nodes, r.force, T1_A, T1_B, L_d=L_D, margin=True)
    assert s["mu"][:, 0].min() > 3.0 and s["gradient"].max() < 1e-4
    c = reliability.contact(r.phi_nodes, T1_A, T1_B, L_d=L_D)
    assert not c["any"].any() and c["segment_tests"] == 0
    # the whole paper box [150, 400]^2 is inside the verified region
    grid = np.linspace(150.0, 400.0, 11)
    A, B = np.meshgrid(grid, grid)
    box = forward_kinematics(A, B, L_d=L_D)
    assert box.success.all() and (box.continuation_steps == 0).all()


# ----------------------------------------------------------------------------- wrong branch
@pytest.mark.parametrize("L_a, L_b, beta_cold, beta_primary, status", [
    (1290.0, 320.0, -36.78, 104.27, 6),      # beta's sign flipped, stable, the panels cross
    (1200.0, 210.0, 69.02, 97.33, 6),        # unstable (index 1), panels and platform cross
    (1175.0, 195.0, 17.25, 95.98, 7),        # the platform only, index 2
    (361.6356, 12.12, 44.77, 53.09, 9),      # stable and contact-free: only the region rule tells
])
def test_a_cold_solve_on_another_equilibrium_is_no_success(L_a, L_b, beta_cold, beta_primary, status):
    cold = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
    assert cold.converged and not cold.success and cold.status == status
    assert abs(np.degrees(cold.beta) - beta_cold) < 0.01
    primary = forward_kinematics(L_a, L_b, L_d=L_D)
    assert primary.success and primary.continuation_steps > 0 and abs(np.degrees(primary.beta) - beta_primary) < 0.01
    reference = fine_continuation([L_a], [L_b], L_d=L_D)
    np.testing.assert_allclose(primary.phi_nodes, reference.phi_nodes[0], atol=1e-8)
    energy = [reliability.bending_energy(r.phi_nodes, L_a, L_b, L_d=L_D).sum() for r in (cold, primary)]
    assert energy[0] > 1.3 * energy[1]


def test_the_stable_contact_free_wrong_branch_passes_every_check_but_the_region():
    cold = forward_kinematics(361.6356, 12.12, L_d=L_D, branch="nearest")
    assert cold.stable and not (cold.self_contact or cold.panel_contact or cold.platform_contact)
    assert cold.status == 9 and "unverified branch" in cold.message
    assert np.hypot(*(cold.A - forward_kinematics(361.6356, 12.12, L_d=L_D).A)) > 10.0


@pytest.mark.parametrize("L_a, L_b", [(1500.0, 200.0), (200.0, 1500.0), (700.0, 20.0), (3000.0, 600.0), (1500.0, 100.0)])
def test_continuation_reaches_the_primary_branch_where_cold_fails(L_a, L_b):
    cold = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
    primary = forward_kinematics(L_a, L_b, L_d=L_D)
    assert primary.success and primary.continuation_steps >= 1 and primary.checked
    assert not cold.success
    np.testing.assert_allclose(primary.phi_nodes, fine_continuation([L_a], [L_b], L_d=L_D).phi_nodes[0], atol=1e-8)


def test_a_continued_pose_that_comes_out_unstable_is_continued_again_in_finer_steps():
    """At (4.31, 1860.33) mm (L_short = 0.02 L_d, theta = 8.8, deep in self-contact) steps of 0.5 L_d
    jump to an equilibrium with one unstable direction; the primary branch was stable wherever it
    was explored, so the pose is continued again in steps of 0.125 L_d, which land on it (one of
    4,000 random targets beyond the region needed that)."""
    L_a, L_b = 4.310123278200971, 1860.3317286803283
    r = forward_kinematics(L_a, L_b, L_d=L_D)
    assert r.stability_index == 0 and r.continuation_steps == 16 + 64
    assert r.status == 5 and r.self_contact                                   # the figure-8: converged, not physical
    np.testing.assert_allclose(r.phi_nodes, fine_continuation([L_a], [L_b], L_d=L_D).phi_nodes[0], atol=1e-8)


def test_batched_continuation_equals_single_poses():
    L_a = np.array([1500.0, 250.0, 700.0, 200.0, 3000.0])
    L_b = np.array([200.0, 200.0, 20.0, 1500.0, 600.0])
    batch = forward_kinematics(L_a, L_b, L_d=L_D)
    for i in range(L_a.size):
        single = forward_kinematics(L_a[i], L_b[i], L_d=L_D)
        assert single.status == batch.status[i] and single.continuation_steps == batch.continuation_steps[i]
        np.testing.assert_allclose(single.phi_nodes, batch.phi_nodes[i], atol=1e-10)


# ----------------------------------------------------------------------------- contact
def test_self_contact_on_the_primary_branch():
    """The longer panel's loop closes into a figure-8 at L_long ~ 1050 mm for L_short = 20 mm."""
    r = forward_kinematics([1000.0, 4000.0], [20.0, 20.0], L_d=L_D)
    np.testing.assert_array_equal(r.self_contact, [False, True])
    np.testing.assert_array_equal(r.status, [0, 5])
    assert r.converged.all() and r.stable.all() and np.isfinite(r.x_M).all()      # stable, kept, not physical
    assert not r.panel_contact.any() and not r.platform_contact.any()
    assert "1 self-contact" in r.message


@pytest.mark.parametrize("L_a, L_b, flags", [
    (1290.0, 320.0, (False, True, False)),
    (1420.0, 465.0, (False, True, False)),
    (1175.0, 195.0, (False, False, True)),
    (1200.0, 210.0, (False, True, True)),
    (705.0, 25.0, (True, False, True)),
])
def test_contact_classes_on_cold_solutions(L_a, L_b, flags):
    r = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
    assert (bool(r.self_contact), bool(r.panel_contact), bool(r.platform_contact)) == flags
    assert r.status == (5 if flags[0] else 6 if flags[1] else 7) and not r.success


def test_contact_fast_paths_agree_with_the_plain_segment_test():
    """The cheap exact tests decide most poses; on the others and on all, the plain O(n^2) test of
    every pair of segments gives the same classes (with clamps and another platform width too)."""
    rng = np.random.default_rng(5)
    a = np.r_[rng.uniform(300, 2500, 120), 1290.0, 1200.0, 1175.0, 705.0, 1420.0, 2025.0, 1140.0]
    b = np.r_[rng.uniform(20, 500, 120), 320.0, 210.0, 195.0, 25.0, 465.0, 185.0, 130.0]
    totals = np.zeros(3, int)
    for geometry in (Geometry(), Geometry(base_clamp=15.0, platform_clamp=25.0, platform_width=160.0)):
        clamps = geometry.base_clamp + geometry.platform_clamp
        cold = forward_kinematics(a + clamps, b + clamps, L_d=L_D, branch="nearest", geometry=geometry)
        primary = forward_kinematics(a + clamps, b + clamps, L_d=L_D, geometry=geometry)
        phi = np.concatenate([cold.phi_nodes[cold.converged], primary.phi_nodes[primary.converged]])
        la = np.concatenate([(a + clamps)[cold.converged], (a + clamps)[primary.converged]])
        lb = np.concatenate([(b + clamps)[cold.converged], (b + clamps)[primary.converged]])
        c = reliability.contact(phi, la, lb, L_d=L_D, geometry=geometry)
        pts = reliability.panel_polylines(phi, la, lb, L_d=L_D, geometry=geometry)
        n = pts.shape[2] - 1
        adjacent = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :]) <= 1
        plain_self = np.zeros(len(phi), bool)
        for p in range(2):
            plain_self |= reliability.segments_cross(pts[:, p, :-1], pts[:, p, 1:], pts[:, p, :-1], pts[:, p, 1:],
                                                     exclude=adjacent)
        plain_panels = reliability.segments_cross(pts[:, 0, :-1], pts[:, 0, 1:], pts[:, 1, :-1], pts[:, 1, 1:])
        seg = np.stack([pts[:, 0, -1], pts[:, 1, -1]], axis=1)
        plain_platform = np.zeros(len(phi), bool)
        for p in range(2):
            plain_platform |= reliability.segments_cross(pts[:, p, :-2], pts[:, p, 1:-1], seg[:, :1], seg[:, 1:])
        np.testing.assert_array_equal(c["self"], plain_self)
        np.testing.assert_array_equal(c["panels"], plain_panels)
        np.testing.assert_array_equal(c["platform"], plain_platform)
        totals += [plain_self.sum(), plain_panels.sum(), plain_platform.sum()]
        # the clamps are straight: the polyline's ends are at the rollers and at A, B
        np.testing.assert_allclose(pts[:, 0, 0], [[0.0, 0.0]] * len(phi), atol=1e-12)
    assert (totals > 0).all()


def test_synthetic_shapes():
    grid_nodes = chebyshev_grid(21).nodes
    phi = np.zeros((2, 2, 21))
    phi[0, 0] = -1.6 * 2 * np.pi * grid_nodes                 # more than a full turn: crosses itself
    phi[1, 0] = -0.9 * np.pi * grid_nodes                     # turns less than pi: cannot
    c = reliability.contact(phi, 300.0, 200.0, L_d=L_D)
    np.testing.assert_array_equal(c["self"], [True, False])


# ----------------------------------------------------------------------------- stability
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
    s = reliability.stability(r.phi_nodes, r.force, a, b, L_d=L_D, margin=True)
    assert (s["mu"][:, 0] < 0).all() and not s["stable"].any()


@pytest.mark.parametrize("L", [100.0, 210.0, 400.0])
def test_straight_pose_lowest_modes_are_clamped_clamped(L):
    r = forward_kinematics(L, L, L_d=L_D)
    s = reliability.stability(r.phi_nodes, r.force, L, L, L_d=L_D, margin=True, n_modes=3)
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
    s = reliability.stability(r.phi_nodes[ok], r.force[ok], a[ok], b[ok], L_d=L_D, margin=True, n_modes=37,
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
    _, _, rhs, dF, dG, dG_globals = fw.collocation_equations(phi, globals_, lam, geo, chebyshev_grid(21), True)
    schur = dG_globals - np.einsum("mpkn,mpnj->mkj", dG, np.linalg.solve(dF, rhs[..., 1:4]))
    sign = np.linalg.slogdet(dF)[0].prod(axis=1) * np.sign(np.linalg.det(schur))
    straight = sign[s["index"] == 0][0]
    np.testing.assert_array_equal(sign * straight, (-1.0) ** s["index"])
    resolved = reliability.spectral_tail(phi, chebyshev_grid(21)) < 1e-3
    assert np.median(s["gradient"]) < 1e-4 and s["gradient"][resolved & (s["index"] == 0)].max() < 1e-3


@pytest.mark.parametrize("rho", [0.5, 2.0])
def test_stiffness_ratio_mirror_identity(rho):
    """Swapping the panels maps (L_a, L_b, rho) to (L_b, L_a, 1 / rho) with the energy per unit EI_A divided
    by rho: the stability eigenvalues scale by 1 / rho."""
    stiffer, softer = Geometry(stiffness_ratio=rho), Geometry(stiffness_ratio=1 / rho)
    r = forward_kinematics(350.0, 200.0, L_d=L_D, geometry=stiffer)
    m = forward_kinematics(200.0, 350.0, L_d=L_D, geometry=softer)
    np.testing.assert_allclose(m.phi_nodes, -r.phi_nodes[::-1], atol=1e-11)
    s = reliability.stability(r.phi_nodes, r.force, 350.0, 200.0, L_d=L_D, geometry=stiffer, margin=True, n_modes=3)
    t = reliability.stability(m.phi_nodes, m.force, 200.0, 350.0, L_d=L_D, geometry=softer, margin=True, n_modes=3)
    np.testing.assert_allclose(t["mu"], s["mu"] / rho, rtol=1e-8)
    u = reliability.stability(r.phi_nodes, r.force, 350.0, 200.0, L_d=L_D, margin=True)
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
            mus[a] = reliability.stability(r.phi_nodes, r.force, a, b, L_d=L_D, margin=True)["mu"][0]
    assert 0 < mus[802.1] < 0.05 < 0.2 < mus[900.0]
    past = forward_kinematics(801.9, b, L_d=L_D, initial=r)
    assert not past.converged or np.abs(past.phi_nodes - r.phi_nodes).max() > 0.1
    # The partner: Newton from the state moved along the Jacobian's null vector.
    model = fw.dense_model(chebyshev_grid(21))
    lam = np.array([802.1, b]) / L_D
    u = model.state(r.phi_nodes, -r.phi_nodes[0, -1], *(r.force * L_D**2))
    null = np.linalg.svd(_dense_jacobian(model, u, lam))[2][-1]
    for t in (0.32, -0.32):
        moved = u + t * null
        start = dataclasses.replace(r, phi_nodes=model.angles(moved), force=moved[-2:] / L_D**2, continuation=None)
        q = forward_kinematics(802.1, b, L_d=L_D, initial=start)
        if q.converged and np.abs(q.phi_nodes - r.phi_nodes).max() > 1e-3:
            break
    else:
        pytest.fail("no partner found")
    assert q.stability_index == 1 and not q.stable and not q.success
    assert q.status == 6 and q.panel_contact                                 # its panels cross, too
    mu = reliability.stability(q.phi_nodes, q.force, 802.1, b, L_d=L_D, margin=True)["mu"][0]
    assert -0.05 < mu < 0


def _dense_jacobian(model, u, lam, h=1e-7):
    """R_u by central differences of the dense residual vector (for the null vector at the fold)."""
    def residual(v):
        phi = model.angles(v)
        beta, px, pz = v[-3:]
        sin, cos = np.sin(phi), np.cos(phi)
        scale = np.array([[lam[0] ** 2], [-lam[1] ** 2]])
        F = phi @ model.D2_rows - scale * (px * sin[:, 1:-1] - pz * cos[:, 1:-1])
        g = model.weights
        G = [lam[0] * cos[0] @ g - lam[1] * cos[1] @ g - np.sin(beta),
             lam[0] * sin[0] @ g - lam[1] * sin[1] @ g + 1 - np.cos(beta),
             phi[0] @ model.slope_row / lam[0] + phi[1] @ model.slope_row / lam[1] + np.sin(beta) * pz - np.cos(beta) * px]
        return np.r_[F.ravel(), G]
    return np.stack([(residual(u + h * e) - residual(u - h * e)) / (2 * h) for e in np.eye(u.size)], axis=1)


# ----------------------------------------------------------------------------- region and options
def test_verified_region_rule():
    np.testing.assert_allclose(reliability.verified_theta([0.01, 0.05, 0.1, 1.0, 10.0, 15.0, 25.0]),
                               [0.0, 0.9, 2.0, 2.0, 2.0, 0.9, 0.0])
    np.testing.assert_allclose(reliability.verified_theta([0.05, 0.1, 0.2, 5.0, 6.0, 20.0], kappa=0.5),
                               [0.8, 0.8, 1.8, 1.8, 0.8, 0.8])
    assert reliability.verified_theta(1.0, omega=2.5) == 0.0 and reliability.verified_theta(1.0, kappa=3.0) == 0.0
    # a platform width w != L_d: the rule in units of min(w, L_d), for panels long enough to bridge it
    lam = np.array([[1.0, 1.0], [1.0, 1.0], [0.1, 0.1], [5.0, 5.0]])
    geo = np.array([[0.5, 1, 1], [2.0, 1, 1], [0.8, 1, 1], [0.5, 1, 1]])
    np.testing.assert_allclose(verified_limit(lam, geo, 21), [1.0, 2.0, 0.0, 1.0])
    assert min_bridge(0.8) > 0.1 and min_bridge(1.0) == 0.0
    assert VERIFIED_NODES == (15, 31)


def test_other_node_counts_check_every_pose():
    r = forward_kinematics(T1_A, T1_B, L_d=L_D, n_nodes=11)
    assert r.checked.all() and r.success.all()
    assert not forward_kinematics(T1_A, T1_B, L_d=L_D, n_nodes=31).checked.any()


def test_status_codes_are_distinct_and_named():
    assert sorted(STATUS_MESSAGES) == list(range(10))
    assert len({m.split(":")[0] for m in STATUS_MESSAGES.values()}) == 9        # 1 and 3: "not converged"
    assert sorted(NUMERICAL_IK_STATUS) == list(range(7))
    with pytest.raises(ValueError, match="branch"):
        forward_kinematics(300.0, 200.0, L_d=L_D, branch="other")
    with pytest.raises(ValueError, match="check"):
        forward_kinematics(300.0, 200.0, L_d=L_D, check="never")


def test_continuation_failure_has_its_own_status():
    r = forward_kinematics(60.0, 1.0, L_d=L_D)                # L_b = 1 mm: outside every verified range
    assert r.status == 4 and not r.converged and np.isnan(r.x_M) and "continuation failed" in r.message


def test_width_and_clamps_follow_the_rule_in_their_units():
    """With a platform width w != L_d the rule is applied in units of min(w, L_d); clamps cancel (the rule
    is on the elastic lengths). A pose beyond the region is continued, and agrees with fine steps."""
    geometry = Geometry(platform_width=120.0, base_clamp=10.0, platform_clamp=20.0, stiffness_ratio=1.0)
    L_a = np.array([30.0 + 300.0, 30.0 + 900.0])
    L_b = np.array([30.0 + 150.0, 30.0 + 150.0])
    r = forward_kinematics(L_a, L_b, L_d=L_D, geometry=geometry)
    assert r.success.all() and r.continuation_steps[0] == 0 and r.continuation_steps[1] > 0
    reference = fine_continuation(L_a, L_b, L_d=L_D, geometry=geometry)
    np.testing.assert_allclose(r.phi_nodes, reference.phi_nodes, atol=1e-8)


# ----------------------------------------------------------------------------- inverse kinematics
def test_reached_is_separate_from_converged():
    far = inverse_kinematics_numerical(60.0, -150.0, None, L_d=L_D, initial=(450.0, 90.0))
    assert not far.reached and not far.success and far.residual > 1.0
    assert far.status == 1 and far.position_det < 0.01                       # crawling along the fold
    pose = forward_kinematics(300.0, 200.0, L_d=L_D)
    ok = inverse_kinematics_numerical(pose.x_M, pose.z_M, None, L_d=L_D)
    assert ok.success and ok.reached and ok.residual < reliability.REACH_TOL
    # A converged position-only iteration that misses the target by more than reach_tol is no success
    # (status 4): here with a tolerance below round-off (most of Table 1's positions are then missed by
    # ~1e-14 mm, a few hit exactly), on both paths.
    x, z = TABLE1.x_M.to_numpy(float), TABLE1.z_M.to_numpy(float)
    strict = inverse_kinematics_numerical(x, z, None, L_d=L_D, reach_tol=1e-300)
    np.testing.assert_array_equal(strict.status, np.where(strict.residual > 1e-300, 4, 0))
    np.testing.assert_array_equal(strict.reached, strict.success)
    assert (strict.status == 4).sum() >= 5 and "not reached" in strict.message
    singles = [inverse_kinematics_numerical(float(a), float(b), None, L_d=L_D, reach_tol=1e-300) for a, b in zip(x, z)]
    assert all(r.status == (4 if r.residual > 1e-300 else 0) for r in singles)
    assert sum(r.status == 4 for r in singles) >= 5
    measured = inverse_kinematics_numerical(TABLE1.x_M[0], TABLE1.z_M[0], np.radians(TABLE1.beta_deg[0]), L_d=L_D)
    assert measured.success and not measured.reached                         # a least-squares fit: converged
    with pytest.raises(ValueError, match="reach_tol"):
        inverse_kinematics_numerical(pose.x_M, pose.z_M, None, L_d=L_D, reach_tol=0.0)


@pytest.mark.parametrize("beta", [False, True], ids=["position", "full pose"])
def test_two_length_pairs_reach_the_same_pose(beta):
    """(450, 90) and (832.99946, 90.07468) mm give the same x_M, z_M and beta: both solutions are found,
    each names the other, and det d(x_M, z_M)/dL has opposite signs."""
    near = forward_kinematics(450.0, 90.0, L_d=L_D)
    target = (float(near.x_M), float(near.z_M), float(near.beta) if beta else None)
    first = inverse_kinematics_numerical(*target, L_d=L_D)
    assert first.success and first.reached and first.ambiguous and first.position_det > 0
    np.testing.assert_allclose([first.L_a, first.L_b], [450.0, 90.0], atol=1e-6)
    np.testing.assert_allclose(first.partner, [832.99946, 90.07468], atol=1e-4)
    second = inverse_kinematics_numerical(*target, L_d=L_D, initial=(833.0, 90.0))   # a start beyond theta ~ 3
    assert second.success and second.ambiguous and second.position_det < 0
    np.testing.assert_allclose([second.L_a, second.L_b], [832.99946, 90.07468], atol=1e-4)
    np.testing.assert_allclose(second.partner, [450.0, 90.0], atol=1e-6)
    assert abs(second.beta - first.beta) < 1e-9
    assert second.forward.checked and second.forward.success                 # verified beyond the region
    batch = inverse_kinematics_numerical(np.full(2, target[0]), np.full(2, target[1]),
                                         None if target[2] is None else np.full(2, target[2]), L_d=L_D,
                                         initial=(np.array([450.0, 833.0]), np.array([90.0, 90.0])))
    np.testing.assert_allclose(batch.partner, [[832.99946, 90.07468], [450.0, 90.0]], atol=1e-4)
    assert batch.ambiguous.all()
    alone = inverse_kinematics_numerical(*target, L_d=L_D, partner_search=False)
    assert np.isnan(alone.partner).all() and not alone.ambiguous


def test_the_paper_range_is_unique():
    poses = forward_kinematics(T1_A, T1_B, L_d=L_D)
    r = inverse_kinematics_numerical(poses.x_M, poses.z_M, None, L_d=L_D)
    assert r.success.all() and r.reached.all() and not r.ambiguous.any() and np.isnan(r.partner).all()
    assert r.position_det.min() > 0.4
    assert reliability.range_is_unique((150.0, 400.0), (150.0, 400.0), L_d=L_D)
    assert not reliability.range_is_unique((50.0, 800.0), (50.0, 800.0), L_d=L_D)
    assert not reliability.range_is_unique((5.0, 100.0), (5.0, 100.0), L_d=L_D)   # outside the fold table


def test_position_fold_table():
    np.testing.assert_allclose(reliability.position_fold_theta(90.0 / L_D), 2.40, atol=0.03)
    r = forward_kinematics([90.0 + 2.30 * L_D, 90.0 + 2.50 * L_D], [90.0, 90.0], L_d=L_D, jacobian=True)
    det = r.jacobian[:, 0, 0] * r.jacobian[:, 1, 1] - r.jacobian[:, 0, 1] * r.jacobian[:, 1, 0]
    assert det[0] > 0 > det[1]
    assert np.isnan(reliability.position_fold_theta(0.01))


def test_ik_starts_beyond_the_region_from_the_primary_branch():
    """A start at (1500, 100) mm (theta = 6.7) failed before (the cold forward solve diverges): it now
    starts from the primary branch there and reaches a nearby target."""
    target = forward_kinematics(1450.0, 110.0, L_d=L_D)
    for start in ((1500.0, 100.0), (np.array([1500.0]), np.array([100.0]))):
        r = inverse_kinematics_numerical(np.atleast_1d(target.x_M) if isinstance(start[0], np.ndarray)
                                         else float(target.x_M), float(target.z_M), None, L_d=L_D, initial=start)
        assert np.all(r.success) and np.all(r.reached)
        assert np.all(r.forward.checked) and np.all(r.forward.success)
