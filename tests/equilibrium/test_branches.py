"""The primary branch: the verified region of cold solves, continuation beyond it, and its rule's details.

The cases are those of the research on the forward model's reliability (L_d = 210 mm, 21
nodes; docs/verification.md): cold solves that converge to another equilibrium, and the
continuation that reaches the primary branch where they fail. Each test of a failure class
fails if its check is removed (the pose would then come back with status 0).
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, load_table1
from flexpanel.equilibrium import contact, stability
from flexpanel.equilibrium.branches import VERIFIED_NODES, min_bridge, verified_limit, verified_theta
from flexpanel.equilibrium.forward import STATUS_MESSAGES
from flexpanel.equilibrium.numerical_ik import NUMERICAL_IK_STATUS
from primary_reference import fine_continuation
from references import agree, bending_energy

L_D = PAPER_L_D
TABLE1 = load_table1()
T1_A, T1_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)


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
    s = stability.stability(r.phi_nodes, r.force, T1_A, T1_B, L_d=L_D, margin=True)
    assert s["mu"][:, 0].min() > 3.0 and s["gradient"].max() < 1e-4
    c = contact.contact(r.phi_nodes, T1_A, T1_B, L_d=L_D)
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
    energy = [bending_energy(r.phi_nodes, L_a, L_b, L_d=L_D).sum() for r in (cold, primary)]
    assert energy[0] > 1.3 * energy[1]


def test_the_stable_contact_free_wrong_branch_passes_every_check_but_the_region():
    cold = forward_kinematics(361.6356, 12.12, L_d=L_D, branch="nearest")
    assert cold.stable and not (cold.self_contact or cold.panel_contact or cold.platform_contact)
    assert cold.status == 9 and "unverified branch" in cold.message
    assert np.hypot(*(cold.A - forward_kinematics(361.6356, 12.12, L_d=L_D).A)) > 10.0


@pytest.mark.parametrize("L_a, L_b", [(1500.0, 200.0), (200.0, 1500.0), (700.0, 20.0), (3000.0, 600.0),
                                      (1500.0, 100.0)])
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


# ----------------------------------------------------------------------------- region and options
def test_verified_region_rule():
    np.testing.assert_allclose(verified_theta([0.01, 0.05, 0.1, 1.0, 10.0, 15.0, 25.0]),
                               [0.0, 0.9, 2.0, 2.0, 2.0, 0.9, 0.0])
    np.testing.assert_allclose(verified_theta([0.05, 0.1, 0.2, 5.0, 6.0, 20.0], kappa=0.5),
                               [0.8, 0.8, 1.8, 1.8, 0.8, 0.8])
    assert verified_theta(1.0, omega=2.5) == 0.0 and verified_theta(1.0, kappa=3.0) == 0.0
    # a platform width w != L_d: the rule in units of min(w, L_d), for panels long enough to bridge it
    lam = np.array([[1.0, 1.0], [1.0, 1.0], [0.1, 0.1], [5.0, 5.0]])
    geo = np.array([[0.5, 1, 1], [2.0, 1, 1], [0.8, 1, 1], [0.5, 1, 1]])
    np.testing.assert_allclose(verified_limit(lam, geo), [1.0, 2.0, 0.0, 1.0])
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
