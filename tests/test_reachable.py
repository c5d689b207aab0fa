"""Tests of the reachable surface and of the position-only fit (they use flexpanel.forward_kinematics)."""

import numpy as np
import pytest

from flexpanel import forward_kinematics
from flexpanel.reachable import lengths_for_position, reachable_surface


def test_surface_is_the_batch_of_single_solves():
    s = reachable_surface([150.0, 275.0, 400.0], [150.0, 300.0], L_d=210.0)
    assert s["x_M"].shape == (2, 3) and s["success"].all()
    single = forward_kinematics(275.0, 300.0, L_d=210.0)
    np.testing.assert_allclose([s["x_M"][1, 1], s["z_M"][1, 1], s["beta"][1, 1]],
                               [single.x_M, single.z_M, single.beta], atol=1e-9)
    assert s["beta"][0, 0] == pytest.approx(0.0, abs=1e-12)  # L_a = L_b: straight


@pytest.mark.parametrize("L_a, L_b", [(350.0, 200.0), (180.0, 320.0)])
def test_position_fit_recovers_the_lengths_and_angle(L_a, L_b):
    target = forward_kinematics(L_a, L_b, L_d=210.0)
    fit = lengths_for_position(target.x_M, target.z_M, L_d=210.0, start=(0.5 * (L_a + L_b) + 10, 0.5 * (L_a + L_b) - 10))
    assert fit["success"], fit["message"]
    np.testing.assert_allclose([fit["L_a"], fit["L_b"], fit["beta"]], [L_a, L_b, target.beta], atol=1e-6)


def test_position_out_of_reach_is_reported():
    fit = lengths_for_position(50.0, 400.0, L_d=210.0, start=(200.0, 200.0))  # far above the base, unreachable
    assert not fit["success"] and "missed" in fit["message"]


@pytest.mark.parametrize("kwargs, name", [
    (dict(x_M=np.nan, z_M=-100.0, L_d=210.0, start=(200.0, 150.0)), "x_M"),
    (dict(x_M=200.0, z_M=-100.0, L_d=210.0, start=(200.0, -1.0)), "start"),
])
def test_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        lengths_for_position(**kwargs)
    with pytest.raises(ValueError, match="lengths_a"):
        reachable_surface([], [150.0], L_d=210.0)
