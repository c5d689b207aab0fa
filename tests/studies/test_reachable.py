"""Tests of the reachable surface and of the position-only fit (they use flexpanel.forward_kinematics)."""

import numpy as np
import pytest

from flexpanel import forward_kinematics
from flexpanel.studies.reachable import reachable_surface


def test_surface_is_the_batch_of_single_solves():
    s = reachable_surface([150.0, 275.0, 400.0], [150.0, 300.0], L_d=210.0)
    assert s["x_M"].shape == (3, 2) and s["success"].all()  # [i, j] = (L_a[i], L_b[j])
    assert s["L_a"][1, 1] == 275.0 and s["L_b"][1, 1] == 300.0
    single = forward_kinematics(275.0, 300.0, L_d=210.0)
    np.testing.assert_allclose([s["x_M"][1, 1], s["z_M"][1, 1], s["beta"][1, 1]],
                               [single.x_M, single.z_M, single.beta], atol=1e-9)
    assert s["beta"][0, 0] == pytest.approx(0.0, abs=1e-12)  # L_a = L_b: straight


def test_bad_input():
    with pytest.raises(ValueError, match="lengths_a"):
        reachable_surface([], [150.0], L_d=210.0)
