"""The measurement's terms: zero terms are today's model, the inverse takes a pose back, the derivatives are exact."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, Geometry, calibrate, forward_kinematics, load_table1
from flexpanel.equilibrium.calibration import PARAMETERS, ik_length_errors, pose_errors
from flexpanel.equilibrium.terms import NO_TERMS, TERM_PARAMETERS, Terms, model_target, observed

L_D = PAPER_L_D
TABLE1 = load_table1()
SOME = Terms(frame_x=2.0, frame_z=-3.0, frame_angle=0.01, offset_a=1.5, offset_b=-2.0, marker_normal=4.0,
             marker_along=-1.0)


def test_zero_terms_are_the_model_as_it_is():
    L_a, L_b = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
    f = forward_kinematics(L_a, L_b, L_d=L_D, jacobian=True)
    pose, (d_lengths, d_geometry, _) = observed(f.x_M, f.z_M, f.beta, NO_TERMS, (f.jacobian, f.geometry_jacobian))
    np.testing.assert_array_equal(pose, np.stack([f.x_M, f.z_M, f.beta], axis=-1))
    np.testing.assert_array_equal(d_lengths, f.jacobian)
    np.testing.assert_array_equal(d_geometry, f.geometry_jacobian)
    errors, _ = pose_errors(TABLE1, None, L_d=L_D)
    with_zero, _ = pose_errors(TABLE1, None, L_d=L_D, terms=Terms())
    np.testing.assert_array_equal(errors, with_zero)


def test_the_model_target_is_the_inverse_of_the_observation():
    rng = np.random.default_rng(2)
    x, z, beta = rng.uniform(150, 350, 6), rng.uniform(-250, -50, 6), rng.uniform(-1, 1, 6)
    pose, _ = observed(x, z, beta, SOME)
    back, _ = model_target(pose[:, 0], pose[:, 1], pose[:, 2], SOME)
    np.testing.assert_allclose(back, np.stack([x, z, beta], axis=-1), atol=1e-12)


def central(function, terms, name, step):
    up = function(dataclasses.replace(terms, **{name: getattr(terms, name) + step}))
    down = function(dataclasses.replace(terms, **{name: getattr(terms, name) - step}))
    return (up - down) / (2 * step)


STEPS = {"frame_angle": 1e-6}


@pytest.mark.parametrize("name", TERM_PARAMETERS)
def test_the_pose_errors_derivatives_are_exact(name):
    poses = TABLE1.iloc[[0, 4, 9, 14]]
    from flexpanel.equilibrium.calibration import _observed_errors, checked_poses  # the fit's own residuals

    def errors(terms):
        return _observed_errors(checked_poses(poses), None, terms, L_D, False)[0]

    _, _, full = _observed_errors(checked_poses(poses), None, SOME, L_D, True)
    exact = full[..., PARAMETERS.index(name)]
    np.testing.assert_allclose(exact, central(errors, SOME, name, STEPS.get(name, 1e-4)), rtol=1e-5, atol=1e-8)


@pytest.mark.parametrize("name", TERM_PARAMETERS)
def test_the_ik_length_errors_derivatives_are_exact(name):
    poses = TABLE1.iloc[[1, 6, 12]]
    geometry = Geometry(platform_width=219.0)
    _, d_errors = ik_length_errors(poses, geometry, L_d=L_D, jacobian=True, terms=SOME)

    def errors(terms):
        return ik_length_errors(poses, geometry, L_d=L_D, terms=terms)

    np.testing.assert_allclose(d_errors[..., PARAMETERS.index(name)], central(errors, SOME, name,
                                                                             STEPS.get(name, 1e-4)),
                               rtol=1e-4, atol=1e-7)


def test_known_terms_are_recovered_from_poses_made_with_them():
    truth = Terms(frame_x=1.5, frame_z=-2.0, frame_angle=0.008)
    L_a, L_b = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
    f = forward_kinematics(L_a, L_b, L_d=L_D)
    pose, _ = observed(f.x_M, f.z_M, f.beta, truth)
    poses = pd.DataFrame({"L_a": L_a, "L_b": L_b, "x_M": pose[:, 0], "z_M": pose[:, 1],
                          "beta_deg": np.degrees(pose[:, 2])})
    result = calibrate(poses, L_d=L_D, fit=("frame_x", "frame_z", "frame_angle"), leave_one_out=False)
    assert result.success
    for name in ("frame_x", "frame_z", "frame_angle"):
        assert result.parameters[name] == pytest.approx(getattr(truth, name), abs=1e-7)
    assert result.summary.loc["after", "position_max_mm"] < 1e-6


def test_an_unknown_or_bad_term_is_refused_by_name():
    with pytest.raises(TypeError, match="frame_angle"):
        Terms(frame_angle="0.1")
    with pytest.raises(ValueError, match="fit"):
        calibrate(TABLE1, L_d=L_D, fit=("frame_tilt",), leave_one_out=False)
