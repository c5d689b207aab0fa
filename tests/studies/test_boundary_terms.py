"""The shooting model of the boundary terms: today's model in the limit, exact sensitivities, a screen that fits."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, calibrate, load_table1
from flexpanel.studies import boundary_terms as bt

TABLE1 = load_table1()
GENERAL = {"platform_width": 222.0, "base_clamp": 10.0, "platform_clamp": 5.0, "stiffness_ratio": 1.2,
           "frame_x": 1.0, "frame_angle": 0.01, "offset_a": 2.0, "marker_normal": 2.0, "marker_along": -1.0}
#: Central-difference steps, in each parameter's unit (about 1e-6 of its typical size).
STEPS = {"platform_width": 1e-4, "base_clamp": 1e-4, "platform_clamp": 1e-4, "stiffness_ratio": 1e-6,
         "frame_x": 1e-4, "frame_z": 1e-4, "frame_angle": 1e-6, "offset_a": 1e-4, "offset_b": 1e-4,
         "marker_normal": 1e-4, "marker_along": 1e-4, "tilt_a": 1e-6, "tilt_b": 1e-6, "compliance_a": 1e-4,
         "compliance_b": 1e-4, "load_x": 1e-10, "load_z": 1e-10, "panel_load_x": 1e-13, "panel_load_z": 1e-13,
         "curvature_a": 1e-8, "curvature_b": 1e-8}


@pytest.mark.parametrize("parameters", [{}, GENERAL], ids=["idealised", "general"])
def test_with_every_boundary_term_zero_the_shooting_model_is_the_equilibrium_model(parameters):
    position, angle = bt.equilibrium_check(TABLE1, parameters, L_d=PAPER_L_D)
    assert position < 1e-8 and angle < 1e-10


def test_a_small_boundary_term_moves_the_pose_continuously_from_todays():
    zero, _, _ = bt.shooting_poses(TABLE1.iloc[:3], GENERAL, L_d=PAPER_L_D)
    for name in bt.BOUNDARY_TERMS:
        small, _, _ = bt.shooting_poses(TABLE1.iloc[:3], {**GENERAL, name: 1e3 * STEPS[name]}, L_d=PAPER_L_D)
        assert 0 < np.abs(small - zero).max() < 0.1, name


def test_every_sensitivity_is_the_central_difference():
    rows = TABLE1.iloc[[0, 4, 14]]
    at = {**GENERAL, "tilt_a": 0.02, "compliance_b": 3.0, "load_x": 1e-6, "panel_load_z": 1e-9, "curvature_a": 2e-4}
    _, sensitivity, _ = bt.shooting_poses(rows, at, L_d=PAPER_L_D)
    assert sensitivity.shape == (3, 3, len(bt.ALL_PARAMETERS))
    for k, name in enumerate(bt.ALL_PARAMETERS):
        h = STEPS[name]
        plus, _, _ = bt.shooting_poses(rows, {**at, name: at.get(name, 0.0) + h}, L_d=PAPER_L_D)
        minus, _, _ = bt.shooting_poses(rows, {**at, name: at.get(name, 0.0) - h}, L_d=PAPER_L_D)
        difference = (plus - minus) / (2 * h)
        scale = np.abs(sensitivity[:, :, k]).max()
        assert np.abs(difference - sensitivity[:, :, k]).max() <= 1e-6 * scale, name


def test_the_curvatures_at_rest_enter_only_as_a_couple_on_the_platform():
    # EI_A kappa_A + EI_B kappa_B is all the platform's moment balance sees (EI_B / EI_A = stiffness_ratio).
    ratio = GENERAL["stiffness_ratio"]
    a, _, _ = bt.shooting_poses(TABLE1.iloc[:3], {**GENERAL, "curvature_a": 2e-4}, L_d=PAPER_L_D)
    b, _, _ = bt.shooting_poses(TABLE1.iloc[:3], {**GENERAL, "curvature_b": 2e-4 / ratio}, L_d=PAPER_L_D)
    np.testing.assert_allclose(a, b, atol=1e-9)


def test_equilibrium_check_refuses_boundary_terms():
    with pytest.raises(ValueError, match="without boundary terms"):
        bt.equilibrium_check(TABLE1.iloc[:2], {"tilt_a": 0.01}, L_d=PAPER_L_D)


def test_the_screen_refits_and_a_free_fit_is_no_worse_than_none():
    poses = TABLE1.iloc[::2]
    result = calibrate(poses, L_d=PAPER_L_D, fit=("base_clamp",), leave_one_out=False)
    table = bt.screen(result, poses, L_d=PAPER_L_D, groups={"platform weight": bt.GROUPS["platform weight"]})
    assert list(table["group"]) == ["none", "platform weight", "platform weight"]
    assert list(table["term"]) == ["", "load_x", "load_z"]
    weighted = np.hypot(table["position_rms_mm"], np.radians(table["beta_rms_deg"]) * PAPER_L_D / 2)
    assert weighted.iloc[1] <= weighted.iloc[0] + 1e-9  # the fit's objective, with a term more, cannot rise
    assert table["low"].iloc[1:].isna().all()  # weights have no plausible range: fitted free only
