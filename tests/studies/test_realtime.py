"""Accuracies of the closed form against the numerical IK (flexpanel.studies.realtime)."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics
from flexpanel.studies.realtime import closed_form_vs_numerical, model_grid, model_path, solve_path, tip_angle_identity



def test_closed_form_vs_numerical_on_model_poses():
    L_a, L_b = np.array([200.0, 400.0, 170.0]), np.array([150.0, 150.0, 390.0])
    pose = forward_kinematics(L_a, L_b, L_d=PAPER_L_D)
    frame = closed_form_vs_numerical(pose.x_M, pose.z_M, pose.beta, k=210.0, L_d=PAPER_L_D)
    np.testing.assert_allclose(frame.L_a_numerical, L_a, atol=1e-6)
    np.testing.assert_allclose(frame.L_b_numerical, L_b, atol=1e-6)
    closed_a, closed_b = inverse_kinematics(pose.x_M, pose.z_M, pose.beta, k=210.0, L_d=PAPER_L_D)
    np.testing.assert_allclose(frame.gap_a, closed_a - L_a, atol=1e-6)
    np.testing.assert_allclose(frame.gap_b, closed_b - L_b, atol=1e-6)
    assert frame.success.all() and (frame.residual < 1e-6).all()



def test_solve_path_follows_the_lengths():
    L_a, L_b, pose = model_path(L_d=PAPER_L_D)
    assert L_a[1] - L_a[0] == pytest.approx(0.1) and np.all(np.diff(L_b) > 0)
    L_a, L_b, x_M, z_M, beta = (values[:20] for values in (L_a, L_b, pose.x_M, pose.z_M, pose.beta))
    results = solve_path(x_M, z_M, beta, L_d=PAPER_L_D)
    np.testing.assert_allclose([r.L_a for r in results], L_a, atol=1e-6)
    np.testing.assert_allclose([r.L_b for r in results], L_b, atol=1e-6)
    assert all(r.nfev <= 3 for r in results[1:])  # warm-started from the previous pose
    coarse = solve_path(x_M, z_M, beta, L_d=PAPER_L_D, xtol=1e-4)
    np.testing.assert_allclose([r.L_a for r in coarse], L_a, atol=1e-4)
    assert all(r.nfev == 1 for r in coarse[1:]) and all(r.success for r in coarse)




def test_the_model_tip_angle_is_the_arc_end_angle():
    L_a, L_b, forward = model_grid(L_d=PAPER_L_D, step=50.0)
    assert L_a[1, 0] - L_a[0, 0] == 50.0 and L_b[0, 1] - L_b[0, 0] == 50.0  # [i, j] = (L_a[i], L_b[j])
    identity = tip_angle_identity(forward, L_d=PAPER_L_D)
    assert identity["max_angle_gap_rad"] < 1e-12 and identity["max_chord_sine"] < 1e-12
    assert identity["max_abs_beta_rad"] > 1.0
