"""IK uniqueness: reached is separate from converged, two length pairs beyond the fold, the paper's range is unique.

Cases from the research on the forward model's reliability (L_d = 210 mm, 21 nodes;
the fold table: docs/verification.md).
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics_numerical, load_table1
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
    poses = forward_kinematics(T1_A, T1_B, L_d=L_D)
    r = inverse_kinematics_numerical(poses.x_M, poses.z_M, None, L_d=L_D)
    assert r.success.all() and r.reached.all() and not r.ambiguous.any() and np.isnan(r.partner).all()
    assert r.position_det.min() > 0.4
    assert uniqueness.range_is_unique((150.0, 400.0), (150.0, 400.0), L_d=L_D)
    assert not uniqueness.range_is_unique((50.0, 800.0), (50.0, 800.0), L_d=L_D)
    assert not uniqueness.range_is_unique((5.0, 100.0), (5.0, 100.0), L_d=L_D)   # outside the fold table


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
