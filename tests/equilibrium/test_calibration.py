"""calibrate: known geometry recovered from poses the model made (with noise), leave-one-out, identifiability, bad input.

The synthetic robot is Table 1's 15 commanded length pairs run through the model with a
chosen geometry; the "measured" poses are its poses plus Gaussian noise of a tracker's
size. A fit must give the geometry back within a few of its own standard errors, and
its standard errors must be of the size the noise implies.
"""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, Geometry, calibrate, forward_kinematics, load_table1
from flexpanel.equilibrium.calibration import identifiability, ik_length_errors, pose_errors

L_D = PAPER_L_D
TABLE1 = load_table1()
NOISE_MM = 0.5  # tracker-sized noise of x_M and z_M
NOISE_RAD = NOISE_MM / (L_D / 2)  # the same size through the default angle weight L_d/2


def made_poses(geometry, *, noise=True, seed=3):
    """Table 1's lengths, the poses the model gives them with ``geometry``, plus noise."""
    L_a, L_b = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
    made = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(**geometry))
    rng = np.random.default_rng(seed)
    scale = (NOISE_MM, NOISE_MM, NOISE_RAD) if noise else (0.0, 0.0, 0.0)
    dx, dz, dbeta = (rng.normal(0.0, s, L_a.size) for s in scale)
    return pd.DataFrame({"L_a": L_a, "L_b": L_b, "x_M": made.x_M + dx, "z_M": made.z_M + dz,
                         "beta_deg": np.degrees(made.beta + dbeta)})


@pytest.mark.parametrize("truth", [{"base_clamp": 15.0}, {"platform_width": 222.0},
                                   {"base_clamp": 12.0, "platform_width": 216.0}])
def test_known_geometry_recovered_within_its_standard_errors(truth):
    result = calibrate(made_poses(truth), L_d=L_D, fit=tuple(truth), leave_one_out=False)
    assert result.success
    for name, value in truth.items():
        error = result.standard_errors[name]
        assert 0 < error < 2.0, (name, error)  # 45 residuals of 0.5 mm pin a parameter to a few tenths of a mm
        assert abs(result.parameters[name] - value) < 3 * error, (name, result.parameters[name], value, error)


def test_standard_errors_describe_the_scatter_of_repeated_fits():
    # Ten noise draws: the spread of the estimates is the standard error the fit reports (to a factor 2).
    estimates, reported = [], []
    for seed in range(10):
        result = calibrate(made_poses({"base_clamp": 15.0}, seed=seed), L_d=L_D, fit=("base_clamp",),
                           leave_one_out=False)
        estimates.append(result.parameters["base_clamp"])
        reported.append(result.standard_errors["base_clamp"])
    spread = np.std(estimates, ddof=1)
    assert 0.5 < spread / np.median(reported) < 2.0, (spread, np.median(reported))


def test_noise_free_poses_are_fitted_exactly_and_their_residuals_vanish():
    result = calibrate(made_poses({"base_clamp": 15.0}, noise=False), L_d=L_D, fit=("base_clamp",))
    assert result.parameters["base_clamp"] == pytest.approx(15.0, abs=1e-6)
    assert result.summary.loc["after", "position_max_mm"] < 1e-6
    assert result.summary.loc["leave-one-out", "position_max_mm"] < 1e-6
    assert result.summary.loc["before", "position_max_mm"] > 1.0  # the idealised robot does miss them


def test_leave_one_out_predicts_each_pose_from_a_fit_to_the_others():
    poses = made_poses({"base_clamp": 15.0})
    result = calibrate(poses, L_d=L_D, fit=("base_clamp",))
    for i in (0, 7, 14):
        others = calibrate(poses.drop(index=poses.index[i]), L_d=L_D, fit=("base_clamp",), leave_one_out=False)
        assert result.loo.loc[i, "base_clamp"] == pytest.approx(others.parameters["base_clamp"], abs=1e-5)
        errors, _ = pose_errors(poses.iloc[[i]], others.geometry, L_d=L_D)
        assert result.loo.loc[i, "dx_mm"] == pytest.approx(errors[0, 0], abs=1e-5)
        assert result.loo.loc[i, "dbeta_deg"] == pytest.approx(np.degrees(errors[0, 2]), abs=1e-5)
    # A pose left out is predicted less well than when it is fitted, over the set.
    assert result.summary.loc["leave-one-out", "position_rms_mm"] >= result.summary.loc["after", "position_rms_mm"]


def test_ik_length_objective_recovers_the_geometry_and_its_sensitivities_are_exact():
    truth = {"platform_width": 222.0}
    poses = made_poses(truth, noise=False)
    result = calibrate(poses, L_d=L_D, fit=("platform_width",), objective="ik_lengths", leave_one_out=False)
    assert result.parameters["platform_width"] == pytest.approx(222.0, abs=1e-4)
    assert result.geometry == Geometry(**result.parameters) and result.geometry.platform_width == pytest.approx(222.0)
    # Gauss-Newton dL/dg against central differences, at a geometry where the model misses the poses.
    geometry = Geometry(platform_width=218.0, base_clamp=5.0, platform_clamp=0.0, stiffness_ratio=1.0)
    noisy = made_poses(truth).iloc[:4]
    _, d_errors = ik_length_errors(noisy, geometry, L_d=L_D, jacobian=True)
    step = 1e-3
    up = ik_length_errors(noisy, dataclasses.replace(geometry, platform_width=218.0 + step), L_d=L_D)
    down = ik_length_errors(noisy, dataclasses.replace(geometry, platform_width=218.0 - step), L_d=L_D)
    np.testing.assert_allclose(d_errors[..., 0], (up - down) / (2 * step), rtol=0.05, atol=1e-4)


def test_identifiability_names_the_confounded_parameters():
    singular, correlation = identifiability(TABLE1, L_d=L_D)
    values = singular["singular_value"].to_numpy()
    assert np.all(np.diff(values) <= 0) and values[0] > 0
    # Four parameters, 15 poses: the smallest direction is far weaker than the largest.
    assert values[-1] / values[0] < 0.1
    assert np.allclose(np.diag(correlation.to_numpy()), 1.0)


@pytest.mark.parametrize("kwargs, message", [
    ({"fit": ("roller_gap",)}, "roller_gap"),
    ({"fit": ()}, "fit must name"),
    ({"fit": ("base_clamp", "base_clamp")}, "fit must name"),
    ({"fit": ("base_clamp",), "fixed": {"base_clamp": 3.0}}, "both fitted and fixed"),
    ({"fit": ("base_clamp",), "weights": (1.0, -1.0, 105.0)}, "weights"),
    ({"fit": ("base_clamp",), "weights": (1.0, 1.0)}, "weights"),
    ({"fit": ("base_clamp",), "objective": "lengths"}, "lengths"),
])
def test_bad_arguments_are_refused_by_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        calibrate(TABLE1, L_d=L_D, leave_one_out=False, **kwargs)


def test_a_pose_table_without_a_column_is_refused_by_name():
    with pytest.raises((KeyError, ValueError), match="beta_deg"):
        calibrate(TABLE1.drop(columns="beta_deg"), L_d=L_D, fit=("base_clamp",), leave_one_out=False)
