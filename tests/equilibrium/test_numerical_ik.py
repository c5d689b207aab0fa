"""inverse_kinematics_numerical: round trips through the forward model, optimality, failures, bad input."""

import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.equilibrium import levenberg_marquardt

L_D = PAPER_L_D
TABLE1 = load_table1()
LENGTHS = [(300.0, 200.0), (400.0, 150.0), (150.0, 400.0), (250.0, 250.0), (351.0, 350.0), (180.0, 330.0)]


@pytest.mark.parametrize("L_a, L_b", LENGTHS)
def test_round_trip_full_pose(L_a, L_b):
    pose = forward_kinematics(L_a, L_b, L_d=L_D)
    result = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D)
    assert result.success and result.status == 0 and result.message == "converged"
    assert abs(result.L_a - L_a) < 1e-6 and abs(result.L_b - L_b) < 1e-6
    assert result.residual < 1e-6
    assert np.abs(result.pose_error).max() < 1e-6
    assert result.x_M == pytest.approx(pose.x_M, abs=1e-6) and result.beta == pytest.approx(pose.beta, abs=1e-9)


@pytest.mark.parametrize("L_a, L_b", LENGTHS)
def test_round_trip_position_only(L_a, L_b):
    pose = forward_kinematics(L_a, L_b, L_d=L_D)
    result = inverse_kinematics_numerical(pose.x_M, pose.z_M, None, L_d=L_D)
    assert result.success
    assert abs(result.L_a - L_a) < 1e-6 and abs(result.L_b - L_b) < 1e-6
    assert result.beta == pytest.approx(pose.beta, abs=1e-9)  # the tip angle follows from the model
    assert result.pose_error.shape == (3,) and math.isnan(result.pose_error[2])
    assert result.residual < 1e-6


def test_round_trip_batch_keeps_the_shape():
    L_a, L_b = np.meshgrid([160.0, 240.0, 330.0, 395.0], [155.0, 275.0, 390.0])
    pose = forward_kinematics(L_a, L_b, L_d=L_D)
    result = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D)
    assert result.L_a.shape == (3, 4) and result.pose_error.shape == (3, 4, 3) and result.nit.shape == (3, 4)
    assert result.success.all()
    assert np.abs(result.L_a - L_a).max() < 1e-6 and np.abs(result.L_b - L_b).max() < 1e-6
    # Each pose of a batch gives what it gives alone.
    alone = inverse_kinematics_numerical(pose.x_M[1, 2], pose.z_M[1, 2], pose.beta[1, 2], L_d=L_D)
    assert alone.L_a == pytest.approx(result.L_a[1, 2], abs=1e-8)


def weighted_cost(lengths, target, weight):
    pose = forward_kinematics(lengths[0], lengths[1], L_d=L_D)
    return np.array([pose.x_M - target[0], pose.z_M - target[1], weight * (pose.beta - target[2])])


@pytest.mark.parametrize("row", [0, 4, 13])
def test_unreachable_measured_pose_is_the_least_squares_optimum(row):
    """A measured pose (Table 1) is not exactly a model pose: compare with scipy's least_squares."""
    target = (TABLE1.x_M[row], TABLE1.z_M[row], math.radians(TABLE1.beta_deg[row]))
    result = inverse_kinematics_numerical(*target, L_d=L_D)
    assert result.success and result.residual > 0.1  # three numbers, two inputs
    reference = least_squares(weighted_cost, x0=[TABLE1.L_a[row], TABLE1.L_b[row]], args=(target, L_D / 2),
                              x_scale=100.0, xtol=1e-14, ftol=1e-14, gtol=1e-14, diff_step=1e-6)
    assert result.L_a == pytest.approx(reference.x[0], abs=1e-5)
    assert result.L_b == pytest.approx(reference.x[1], abs=1e-5)
    assert result.residual == pytest.approx(np.linalg.norm(reference.fun), rel=1e-9)
    # And no nearby lengths do better.
    best = np.sum(weighted_cost([result.L_a, result.L_b], target, L_D / 2) ** 2)
    for d_a, d_b in [(1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3)]:
        assert np.sum(weighted_cost([result.L_a + d_a, result.L_b + d_b], target, L_D / 2) ** 2) > best


def test_angle_weight_trades_position_for_angle():
    target = (TABLE1.x_M[4], TABLE1.z_M[4], math.radians(TABLE1.beta_deg[4]))
    light = inverse_kinematics_numerical(*target, L_d=L_D, angle_weight=1.0)
    heavy = inverse_kinematics_numerical(*target, L_d=L_D, angle_weight=1e4)
    assert abs(heavy.pose_error[2]) < abs(light.pose_error[2])
    assert np.hypot(*light.pose_error[:2]) < np.hypot(*heavy.pose_error[:2])


def test_warm_start_along_a_path():
    lengths = [(300.0 + 0.5 * i, 200.0 + 0.2 * i) for i in range(5)]
    previous = None
    for L_a, L_b in lengths:
        pose = forward_kinematics(L_a, L_b, L_d=L_D)
        cold = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D)
        warm = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D, initial=previous) if previous else cold
        assert warm.success and abs(warm.L_a - L_a) < 1e-6 and abs(warm.L_b - L_b) < 1e-6
        assert warm.nit <= cold.nit
        previous = warm
    from_pair = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D, initial=(290.0, 210.0))
    assert abs(from_pair.L_a - lengths[-1][0]) < 1e-6


def test_failures_are_reported():
    pose = forward_kinematics(350.0, 180.0, L_d=L_D)
    one_step = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D, max_iter=1, xtol=1e-14)
    assert not one_step.success and one_step.status == 1
    assert one_step.message == "not converged: maximum number of iterations reached"
    assert np.isfinite(one_step.L_a)  # the last iterate
    # A start where the forward model itself fails (L_b = 1 mm: its continuation from equal lengths
    # does not converge); the other pose of the batch is unaffected.
    batch = inverse_kinematics_numerical(
        np.full(2, pose.x_M), np.full(2, pose.z_M), np.full(2, pose.beta), L_d=L_D,
        initial=(np.array([60.0, 340.0]), np.array([1.0, 190.0])),
    )
    assert batch.success.tolist() == [False, True] and batch.status.tolist() == [2, 0]
    assert math.isnan(batch.L_a[0]) and math.isnan(batch.x_M[0])
    assert batch.message.startswith("1 of 2 poses failed (1 failed)")
    assert abs(batch.L_a[1] - 350.0) < 1e-6


@pytest.mark.parametrize(
    "args, kwargs, message",
    [
        ((math.nan, -150.0, 0.2), {}, "x_M must be finite"),
        ((200.0, math.inf, 0.2), {}, "z_M must be finite"),
        ((200.0, -150.0, math.nan), {}, "beta must be finite"),
        ((200.0, -150.0, 0.2), {"L_d": 0.0}, "L_d must be > 0"),
        ((200.0, -150.0, 0.2), {"L_d": [210.0, 210.0]}, (TypeError, "L_d must be a single number")),
        ((200.0, -150.0, 0.2), {"L_d": np.array([210.0])}, (TypeError, "L_d must be a single number")),
        ((200.0, -150.0, 0.2), {"k": np.array([210.0])}, (TypeError, "k must be a single number")),
        ((200.0, -150.0, 0.2), {"angle_weight": -1.0}, "angle_weight must be > 0"),
        ((200.0, -150.0, 0.2), {"angle_weight": 1e300}, "angle_weight / L_d"),
        ((200.0, -150.0, 0.2), {"angle_weight": 1e-300}, "angle_weight / L_d"),
        ((200.0, -150.0, 0.2), {"xtol": 0.0}, "xtol must be > 0"),
        ((200.0, -150.0, 0.2), {"max_iter": 0}, "max_iter must be an integer >= 1"),
        ((200.0, -150.0, 0.2), {"max_iter": 2.5}, (TypeError, "max_iter must be an integer")),
        ((200.0, -150.0, 0.2), {"initial": "start"}, "initial must be a pair"),
        ((200.0, -150.0, 0.2), {"initial": (200.0, -1.0)}, "initial L_b must be > 0"),
        ((200.0, -150.0, 0.2), {"initial": (np.ones(3), np.ones(3))}, "do not broadcast"),
        ((-5.0, -150.0, 0.2), {}, "x_M must be > 0"),
    ],
)
def test_bad_input(args, kwargs, message, monkeypatch):
    """Refused by name before any solve (the model is never evaluated)."""
    error, message = message if isinstance(message, tuple) else (ValueError, message)
    monkeypatch.setattr(levenberg_marquardt, "linearise_state", _never)
    with pytest.raises(error, match=message):
        inverse_kinematics_numerical(*args, **{"L_d": L_D, **kwargs})


def _never(*args, **kwargs):
    raise AssertionError("the model was evaluated before the inputs were checked")


@pytest.mark.parametrize("beta", [np.array([]), None], ids=["full pose", "position"])
def test_empty_targets_give_empty_results(beta):
    """As the closed form does: an empty batch is solved to empty arrays, with a warm start from it too."""
    empty = inverse_kinematics_numerical(np.array([]), np.array([]), beta, L_d=L_D)
    assert empty.L_a.shape == empty.partner.shape[:1] == (0,) and empty.jacobian.shape == (0, 3, 2)
    again = inverse_kinematics_numerical(np.array([]), np.array([]), beta, L_d=L_D, initial=empty)
    assert again.L_b.shape == (0,) and again.success.shape == (0,)


def test_targets_the_closed_form_refuses_get_a_start():
    """|z_M + L_d/2| > x_M is outside Eq 15's range, so the closed form refuses it (the IK raised
    there before); the arc and its length exist beyond it, which gives the start. Such poses are
    the model's (here L_a = 800, L_b = 120 mm, beta = 92 deg), and the IK reaches them."""
    pose = forward_kinematics(800.0, 120.0, L_d=L_D)
    assert abs(pose.z_M + L_D / 2) > pose.x_M
    with pytest.raises(ValueError, match="outside Eq 15's range"):
        inverse_kinematics(float(pose.x_M), float(pose.z_M), float(pose.beta), k=L_D, L_d=L_D)
    for beta in (None, float(pose.beta)):
        result = inverse_kinematics_numerical(float(pose.x_M), float(pose.z_M), beta, L_d=L_D)
        assert result.success and result.reached and result.residual < 1e-6
    # An unreachable one is not refused either: the least-squares fit converges, not reached.
    far = inverse_kinematics_numerical(50.0, -250.0, 0.2, L_d=L_D)
    assert far.success and not far.reached and far.residual > 100.0


@pytest.mark.parametrize("row", [0, 4, 8, 14])
def test_position_only_agrees_with_scipy_least_squares(row):
    """The same two equations solved by scipy's least_squares on single forward solves."""
    from scipy.optimize import least_squares

    x_M, z_M = TABLE1.x_M[row], TABLE1.z_M[row]

    def gap(lengths):
        r = forward_kinematics(lengths[0], lengths[1], L_d=L_D)
        return [r.x_M - x_M, r.z_M - z_M]

    reference = least_squares(gap, [TABLE1.L_a[row], TABLE1.L_b[row]], x_scale=L_D, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    result = inverse_kinematics_numerical(x_M, z_M, None, L_d=L_D)
    assert reference.success and result.success
    assert result.L_a == pytest.approx(reference.x[0], abs=1e-6)
    assert result.L_b == pytest.approx(reference.x[1], abs=1e-6)
    assert result.beta == pytest.approx(forward_kinematics(*reference.x, L_d=L_D).beta, abs=1e-9)
