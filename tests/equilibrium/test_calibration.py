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
from flexpanel.data import pose_arrays
from flexpanel.equilibrium.geometry import GEOMETRY_PARAMETERS
from flexpanel.equilibrium.calibration import (ELASTIC_FRACTION, PARAMETERS, fit_bounds, geometry_ranges, identifiability,
                                               ik_length_errors, linearised_leave_one_out, pose_errors)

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
    assert result.geometry == Geometry(**{k: result.parameters[k] for k in GEOMETRY_PARAMETERS}) and result.geometry.platform_width == pytest.approx(222.0)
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
    with pytest.raises(ValueError, match="no column 'beta_deg'"):
        calibrate(TABLE1.drop(columns="beta_deg"), L_d=L_D, fit=("base_clamp",), leave_one_out=False)


def with_value(column, row, value):
    table = TABLE1.copy()
    table[column] = table[column].astype(object if isinstance(value, str) else float)
    table.loc[row, column] = value
    return table


@pytest.mark.parametrize("poses, error, message", [
    (TABLE1.to_numpy(), TypeError, "poses must be a pandas DataFrame"),
    (TABLE1.to_dict(), TypeError, "poses must be a pandas DataFrame"),
    (None, TypeError, "poses must be a pandas DataFrame"),
    (TABLE1.iloc[:0], ValueError, "no row"),
    (with_value("x_M", 4, np.nan), ValueError, r"column 'x_M', row 4 \(by position\): nan is not finite"),
    (with_value("beta_deg", 2, np.inf), ValueError, r"column 'beta_deg', row 2"),
    (with_value("L_b", 3, -150.0), ValueError, r"column 'L_b', row 3 .* not positive"),
    (with_value("z_M", 0, "-120.79"), TypeError, "column 'z_M' holds object values, not numbers"),
])
def test_bad_poses_are_refused_by_name_before_any_solve(poses, error, message):
    with pytest.raises(error, match=message):
        calibrate(poses, L_d=L_D, fit=("base_clamp",), leave_one_out=False)


@pytest.mark.parametrize("kwargs, error, message", [
    ({"fit": None}, TypeError, "fit must be a sequence"),
    ({"fit": "base_clamp"}, TypeError, "fit must be a sequence"),
    ({"leave_one_out": 1}, TypeError, "leave_one_out"),
    ({"start": {"base_clamp": "5"}}, TypeError, r"start\['base_clamp'\]"),
    ({"start": {"base_clamp": -5.0}}, ValueError, r"start\['base_clamp'\] = -5.0 lies outside the fit's bounds"),
    ({"start": {"base_clamp": 1e4}}, ValueError, "outside the fit's bounds"),
    ({"start": [5.0]}, TypeError, "start must be a dict"),
    ({"fixed": {"platform_clamp": "2"}}, TypeError, r"fixed\['platform_clamp'\]"),
    ({"fixed": {"roller_gap": 2.0}}, ValueError, r"fixed must be one of .*; got 'roller_gap'"),
    ({"start": {"roller_gap": 2.0}}, ValueError, r"start names 'roller_gap', which is not fitted"),
])
def test_bad_arguments_are_refused_before_any_solve(kwargs, error, message):
    with pytest.raises(error, match=message):
        calibrate(TABLE1, L_d=L_D, **{"fit": ("base_clamp",), "leave_one_out": False, **kwargs})


def test_leave_one_out_takes_rows_by_position_not_by_label():
    # Two copies of a table, labels 0..14 twice: each pose is left out alone, the refit sees the other 29.
    poses = made_poses({"base_clamp": 15.0})
    doubled = pd.concat([poses, made_poses({"base_clamp": 15.0}, seed=9)])
    result = calibrate(doubled, L_d=L_D, fit=("base_clamp",))
    assert len(result.loo) == 30
    alone = calibrate(doubled.iloc[1:], L_d=L_D, fit=("base_clamp",), leave_one_out=False)
    assert result.loo["base_clamp"].iloc[0] == pytest.approx(alone.parameters["base_clamp"], abs=1e-9)


def test_standard_errors_for_model_error_are_clustered_by_pose_and_jackknifed():
    # Table 1's residuals are model error, correlated within a pose: the clustered and jackknife
    # standard errors of the clamp exceed the textbook one, which assumes independent residuals.
    result = calibrate(TABLE1, L_d=L_D, fit=("base_clamp",))
    iid, clustered, jackknife = (e["base_clamp"] for e in (result.standard_errors, result.clustered_errors,
                                                            result.jackknife_errors))
    assert clustered > 1.2 * iid and jackknife > 1.2 * iid
    refits = result.loo["base_clamp"].to_numpy()
    n = refits.size
    assert jackknife == pytest.approx(np.sqrt((n - 1) / n * np.sum((refits - refits.mean()) ** 2)))
    # With independent tracker-sized noise the three agree (to a factor of about 2).
    noisy = calibrate(made_poses({"base_clamp": 15.0}), L_d=L_D, fit=("base_clamp",))
    ratios = [noisy.clustered_errors["base_clamp"] / noisy.standard_errors["base_clamp"],
              noisy.jackknife_errors["base_clamp"] / noisy.standard_errors["base_clamp"]]
    assert all(0.5 < r < 2.0 for r in ratios), ratios


def test_a_parameter_on_its_bound_or_a_rank_deficient_fit_is_not_a_success():
    on_bound = calibrate(TABLE1, L_d=L_D, fit=("platform_clamp",), leave_one_out=False)
    assert not on_bound.success and on_bound.on_bound == ("platform_clamp",)
    assert "on its bound: platform_clamp" in on_bound.message and np.isnan(on_bound.clustered_errors["platform_clamp"])
    # Four parameters from five copies of one pose: the poses cannot tell them apart.
    same = pd.concat([TABLE1.iloc[[6]]] * 5, ignore_index=True)
    result = calibrate(same, L_d=L_D, fit=("platform_width", "base_clamp", "platform_clamp", "stiffness_ratio"),
                       leave_one_out=False)
    assert not result.success and result.rank < 4 and "rank" in result.message
    assert all(np.isnan(list(result.standard_errors.values())))


def test_the_fit_bounds_keep_every_trial_physical():
    arrays = pose_arrays(TABLE1)
    bounds = fit_bounds(("base_clamp", "platform_clamp"), {}, arrays, L_D)
    assert bounds[1].sum() == pytest.approx((1 - ELASTIC_FRACTION) * 150.0)  # both clamps share the room
    assert fit_bounds(("base_clamp",), {"platform_clamp": 20.0}, arrays, L_D)[1, 0] == pytest.approx(0.9 * 150 - 20)
    with pytest.raises(ValueError, match="no elastic length"):
        fit_bounds(("base_clamp",), {"platform_clamp": 140.0}, arrays, L_D)
    # Both clamps fitted to Table 1: whatever the trial steps, every model evaluation is physical.
    result = calibrate(TABLE1, L_d=L_D, fit=("base_clamp", "platform_clamp"), leave_one_out=False)
    assert result.geometry.base_clamp + result.geometry.platform_clamp <= bounds[1].sum() + 1e-9


def test_the_linearised_leave_one_out_is_close_to_the_refits():
    result = calibrate(TABLE1, L_d=L_D, fit=("base_clamp",))
    linear = linearised_leave_one_out(result)  # weighted (x, z, w beta) per pose, mm
    exact = result.loo[["dx_mm", "dz_mm"]].to_numpy()
    np.testing.assert_allclose(linear[:, :2], exact, atol=0.02)


def test_scale_free_identifiability_uses_the_plausible_ranges_at_any_geometry():
    ranges = geometry_ranges()
    assert list(ranges.index[:4]) == list(GEOMETRY_PARAMETERS) and set(PARAMETERS) <= set(ranges.index)
    ranges = ranges.loc[list(GEOMETRY_PARAMETERS)]
    assert (ranges["low"] <= ranges["nominal"]).all() and (ranges["nominal"] <= ranges["high"]).all()
    at_fit, _ = identifiability(TABLE1, L_d=L_D, geometry=Geometry(base_clamp=16.9))
    doubled, _ = identifiability(TABLE1, L_d=L_D, geometry=Geometry(base_clamp=16.9),
                                 scales=2 * (ranges["high"] - ranges["low"]).to_numpy())
    np.testing.assert_allclose(doubled["singular_value"], 2 * at_fit["singular_value"])
    with pytest.raises(ValueError, match="scales must be 4 positive numbers"):
        identifiability(TABLE1, L_d=L_D, scales=[1.0, 2.0])


@pytest.mark.parametrize("columns", [("L_a", "L_b", "x_M", "z_M"), ("x_M",), ("z_M",), ("L_b",)])
def test_a_pose_table_in_metres_is_refused_by_its_scale_naming_the_column(columns):
    # Tables 2-6 print metres: a column of them, with L_d in mm, is a thousand times too small.
    metres = TABLE1.assign(**{column: TABLE1[column] / 1000 for column in columns})
    first = next(c for c in ("L_a", "L_b", "x_M", "z_M") if c in columns)
    with pytest.raises(ValueError, match=rf"poses column '{first}': its largest \|value\| is .* outside \[0.01, 100\] "
                                         r"L_d \(L_d = 210 mm\); lengths are in mm, not metres"):
        calibrate(metres, L_d=L_D, fit=("base_clamp",), leave_one_out=False)


@pytest.mark.parametrize("rows, fit", [
    ([6], ("base_clamp",)),  # one pose, one parameter
    ([6, 6, 6], ("base_clamp",)),  # three copies of one pose: still one distinct pose
    ([2, 6, 11], ("platform_width", "base_clamp", "stiffness_ratio")),  # as many poses as parameters
])
def test_a_fit_of_no_more_distinct_poses_than_parameters_is_not_a_success(rows, fit):
    poses = made_poses({"base_clamp": 15.0}).iloc[rows].reset_index(drop=True)
    result = calibrate(poses, L_d=L_D, fit=fit, leave_one_out=len(rows) > 1)
    assert not result.success
    assert f"{len(fit)} parameter(s) from {len(set(rows))} distinct pose(s)" in result.message
    errors = [result.standard_errors, result.clustered_errors] + ([result.jackknife_errors] if len(rows) > 1 else [])
    assert all(np.isnan(list(e.values())).all() for e in errors)
    # One more distinct pose than parameters: the standard errors are defined.
    enough = calibrate(made_poses({"base_clamp": 15.0}).iloc[[2, 6]], L_d=L_D, fit=("base_clamp",),
                       leave_one_out=False)
    assert enough.success and np.isfinite(enough.clustered_errors["base_clamp"])


def test_rows_are_taken_by_position_whatever_the_index():
    # Labels repeated, out of order and not integers: every check and every row is addressed by position.
    poses = made_poses({"base_clamp": 15.0})
    relabelled = poses.set_axis(["p"] * 5 + list(range(10, 0, -1)), axis=0)
    assert calibrate(relabelled, L_d=L_D, fit=("base_clamp",), leave_one_out=False).parameters == \
        calibrate(poses, L_d=L_D, fit=("base_clamp",), leave_one_out=False).parameters
    relabelled.iloc[7, relabelled.columns.get_loc("x_M")] = np.nan
    with pytest.raises(ValueError, match=r"column 'x_M', row 7 \(by position\): nan is not finite"):
        calibrate(relabelled, L_d=L_D, fit=("base_clamp",), leave_one_out=False)
