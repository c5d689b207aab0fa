"""IK uniqueness: reached is separate from converged, two length pairs beyond the fold, the paper's range is unique.

Cases from the research on the forward model's reliability (L_d = 210 mm, 21 nodes;
the fold table: docs/verification.md).
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.equilibrium import uniqueness

L_D = PAPER_L_D
TABLE1 = load_table1()
T1_A, T1_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)


def test_reached_is_separate_from_converged():
    far = inverse_kinematics_numerical(60.0, -150.0, None, L_d=L_D, initial=(450.0, 90.0))
    assert not far.reached and not far.success and far.residual > 1.0
    assert far.status == 1 and far.position_det < 0.01                       # crawling along the fold
    pose = forward_kinematics(300.0, 200.0, L_d=L_D)
    ok = inverse_kinematics_numerical(pose.x_M, pose.z_M, None, L_d=L_D)
    assert ok.success and ok.reached and ok.residual < uniqueness.REACH_TOL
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
    """No two pairs of the paper's box reach one pose; three of its most bent poses, (350, 150), (400, 150) and
    (400, 200) mm, have a partner far outside it (the longer panel over 2 m), which the IK names, and the rest are decided unique (the far-side table, or
    the ray along which the far side ends before coming back down to their tip angle)."""
    poses = forward_kinematics(T1_A, T1_B, L_d=L_D)
    r = inverse_kinematics_numerical(poses.x_M, poses.z_M, None, L_d=L_D)
    assert r.success.all() and r.reached.all()
    np.testing.assert_allclose(r.L_a, T1_A, atol=1e-6)
    assert r.position_det.min() > 0.4
    found = np.isfinite(r.partner[:, 0])
    np.testing.assert_allclose(r.partner[found], [[2664.1, 150.1], [2034.5, 150.2], [3415.1, 200.3]], atol=0.1)
    assert all(r.ambiguous[found]) and not any(r.ambiguous[~found]) and None not in list(r.ambiguous)
    assert set(r.uniqueness[~found]) <= {"table", "ended"}
    other = forward_kinematics(r.partner[found, 0], r.partner[found, 1], L_d=L_D)
    assert other.success.all()
    np.testing.assert_allclose(np.hypot(other.x_M - poses.x_M[found], other.z_M - poses.z_M[found]), 0.0, atol=1e-6)
    assert uniqueness.range_is_unique((150.0, 400.0), (150.0, 400.0), L_d=L_D)
    assert not uniqueness.range_is_unique((50.0, 800.0), (50.0, 800.0), L_d=L_D)
    assert not uniqueness.range_is_unique((5.0, 100.0), (5.0, 100.0), L_d=L_D)   # outside the fold table


def test_a_partner_far_beyond_the_fold_band_is_found():
    """(891.303, 55.082) and (306.154, 55.064) mm reach the same pose; from the near pair |theta| = 0.59 theta_f,
    below the fold band, and the far one lies outside the [50, 800]^2 mm box where the band was verified: the
    search along the ray of the shorter length finds it."""
    far = forward_kinematics(891.303, 55.082, L_d=L_D)
    r = inverse_kinematics_numerical(far.x_M, far.z_M, far.beta, L_d=L_D)
    assert r.success and r.position_det > 0
    np.testing.assert_allclose([r.L_a, r.L_b], [306.154, 55.064], atol=1e-3)
    assert r.ambiguous is True and r.uniqueness == "found"
    np.testing.assert_allclose(r.partner, [891.303, 55.082], atol=1e-6)
    back = inverse_kinematics_numerical(far.x_M, far.z_M, far.beta, L_d=L_D, initial=(891.0, 55.0))
    assert back.ambiguous is True and back.position_det < 0
    np.testing.assert_allclose(back.partner, [r.L_a, r.L_b], atol=1e-6)


@pytest.mark.parametrize("geometry", [Geometry(), Geometry(base_clamp=6.0, platform_clamp=9.0),
                                      Geometry(platform_width=150.0, stiffness_ratio=1.3),
                                      Geometry(platform_width=260.0, base_clamp=4.0, stiffness_ratio=0.8)],
                         ids=["paper", "clamps", "narrow, stiff B", "wide, soft B"])
def test_the_ik_of_a_pose_reports_the_other_physical_pair(geometry):
    """Property over random physical length pairs on both sides of the fold (seeded): when the IK of their pose
    returns another pair, it names theirs as the partner, or says it has not decided (never "unique"). With
    the tables' geometry (w = L_d, equal stiffnesses, any clamps) it always names it."""
    rng = np.random.default_rng(11)
    n = 16
    short = rng.uniform(20.0, 300.0, n) + geometry.base_clamp + geometry.platform_clamp
    longer = short + rng.uniform(0.2, 1.0, n) * (3.5 + 0.045 * short) * L_D   # up to the far side's end
    swap = rng.random(n) < 0.5
    L_a, L_b = np.where(swap, short, longer), np.where(swap, longer, short)
    pose = forward_kinematics(L_a, L_b, L_d=L_D, geometry=geometry)
    ok = pose.success
    assert ok.sum() >= 6
    r = inverse_kinematics_numerical(pose.x_M[ok], pose.z_M[ok], pose.beta[ok], L_d=L_D, geometry=geometry)
    assert r.success.all()
    pairs = np.stack([L_a[ok], L_b[ok]], axis=1)
    other = np.abs(np.stack([r.L_a, r.L_b], axis=1) - pairs).max(axis=1) > 1e-3
    named = np.abs(r.partner - pairs).max(axis=1) < 1e-6
    tables = geometry.platform_width is None and geometry.stiffness_ratio == 1.0
    assert (named | ~other).all() if tables else (named | ~other | (r.ambiguous == None)).all()  # noqa: E711
    assert all(r.ambiguous[other & named]) and not any(r.ambiguous[other] == False)  # noqa: E712
    assert other.sum() >= 3 and (named.sum() >= 3 or not tables)


def test_position_fold_table():
    np.testing.assert_allclose(uniqueness.position_fold_theta(90.0 / L_D), 2.40, atol=0.03)
    r = forward_kinematics([90.0 + 2.30 * L_D, 90.0 + 2.50 * L_D], [90.0, 90.0], L_d=L_D, jacobian=True)
    det = r.jacobian[:, 0, 0] * r.jacobian[:, 1, 1] - r.jacobian[:, 0, 1] * r.jacobian[:, 1, 0]
    assert det[0] > 0 > det[1]
    assert np.isnan(uniqueness.position_fold_theta(0.01))


def test_ik_starts_beyond_the_region_from_the_primary_branch():
    """A start at (1500, 100) mm (theta = 6.7), where the cold forward solve diverges, starts from the
    primary branch there and reaches a nearby target."""
    target = forward_kinematics(1450.0, 110.0, L_d=L_D)
    for start in ((1500.0, 100.0), (np.array([1500.0]), np.array([100.0]))):
        r = inverse_kinematics_numerical(np.atleast_1d(target.x_M) if isinstance(start[0], np.ndarray)
                                         else float(target.x_M), float(target.z_M), None, L_d=L_D, initial=start)
        assert np.all(r.success) and np.all(r.reached)
        assert np.all(r.forward.checked) and np.all(r.forward.success)
