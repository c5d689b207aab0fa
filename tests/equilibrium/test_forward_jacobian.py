"""forward_kinematics(..., jacobian=True): the exact sensitivities against finite differences, and their invariants.

The Jacobians come from the implicit-function theorem on the converged collocation
equations; here they are compared with fourth-order central differences of converged
solves (relative 1e-6), on Table 1's inputs, their mirror images (L_a < L_b),
near-straight and straight poses, with the default and with other geometries.
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, load_table1
from flexpanel.equilibrium.geometry import GEOMETRY_PARAMETERS

L_D = PAPER_L_D
TABLE1 = load_table1()
TABLE1_L_A, TABLE1_L_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
PARAMETERS = ("L_a", "L_b") + GEOMETRY_PARAMETERS
DEFAULTS = dict(platform_width=L_D, base_clamp=0.0, platform_clamp=0.0, stiffness_ratio=1.0)
OTHER = dict(platform_width=190.0, base_clamp=10.0, platform_clamp=15.0, stiffness_ratio=1.3)
# Finite-difference steps: 0.01 mm for the lengths, 1e-3 for the ratio (truncation O(h^4)).
STEPS = dict(L_a=1e-2, L_b=1e-2, platform_width=1e-2, base_clamp=1e-2, platform_clamp=1e-2, stiffness_ratio=1e-3)


def pose(values):
    kwargs = dict(values)
    r = forward_kinematics(kwargs.pop("L_a"), kwargs.pop("L_b"), L_d=L_D, tol=1e-14, geometry=Geometry(**kwargs))
    assert np.all(r.success)
    return np.stack([r.x_M, r.z_M, r.beta], axis=-1)


def finite_difference(values, name):
    """d pose / d name: fourth-order central differences; one-sided (second order, step / 10)
    for a clamp at 0, which cannot be negative."""
    h = STEPS[name]

    def at(delta):
        shifted = dict(values)
        shifted[name] = np.asarray(values[name], dtype=float) + delta
        return pose(shifted)

    if name in ("base_clamp", "platform_clamp") and np.all(np.asarray(values[name]) == 0):
        h = h / 10
        return (-3 * at(0.0) + 4 * at(h) - at(2 * h)) / (2 * h)
    return (8 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h)


def check_against_differences(L_a, L_b, geometry, rtol=1e-6):
    values = dict(L_a=np.asarray(L_a, dtype=float), L_b=np.asarray(L_b, dtype=float), **{**DEFAULTS, **geometry})
    kwargs = {k: v for k, v in values.items() if k not in ("L_a", "L_b")}
    r = forward_kinematics(values["L_a"], values["L_b"], L_d=L_D, jacobian=True, geometry=Geometry(**kwargs))
    assert np.all(r.success)
    exact = np.concatenate([r.jacobian, r.geometry_jacobian], axis=-1)    # (..., 3, 6)
    for column, name in enumerate(PARAMETERS):
        difference = finite_difference(values, name)
        derivative = exact[..., column]
        # Relative to the column's size (per row: mm or rad), with a floor where a
        # derivative vanishes (e.g. the geometry's at the straight pose).
        size = np.maximum(np.abs(derivative).max(axis=tuple(range(derivative.ndim - 1)), initial=0), 1e-3)
        np.testing.assert_array_less(np.abs(derivative - difference), np.broadcast_to(rtol * size, derivative.shape),
                                     err_msg=name)
    return r


@pytest.mark.parametrize("geometry", [{}, OTHER], ids=["default", "other"])
def test_table1_inputs(geometry):
    r = check_against_differences(TABLE1_L_A, TABLE1_L_B, geometry)
    assert r.jacobian.shape == (15, 3, 2) and r.geometry_jacobian.shape == (15, 3, 4)


@pytest.mark.parametrize("geometry", [{}, OTHER], ids=["default", "other"])
def test_mirror_poses(geometry):
    """L_a < L_b (bending toward +Z)."""
    check_against_differences(TABLE1_L_B, TABLE1_L_A, geometry)


@pytest.mark.parametrize("geometry", [{}, OTHER, dict(platform_width=230.0, stiffness_ratio=0.7)],
                         ids=["default", "other", "wide-soft"])
@pytest.mark.parametrize("difference", [0.0, 1e-3, -1e-3])
def test_near_straight_and_straight_poses(geometry, difference):
    L_b = np.array([150.0, 275.0, 400.0])
    check_against_differences(L_b + difference, L_b, geometry)


def test_mirror_symmetry_of_the_jacobian():
    """Swapping the panels mirrors the pose (z -> -L_d - z, beta -> -beta): the Jacobian's
    columns swap and its z and beta rows change sign."""
    r = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, jacobian=True, geometry=Geometry(**OTHER))
    m = forward_kinematics(TABLE1_L_B, TABLE1_L_A, L_d=L_D, jacobian=True,
                           geometry=Geometry(**{**OTHER, "stiffness_ratio": 1 / OTHER["stiffness_ratio"]}))
    flip = np.array([1.0, -1.0, -1.0])[:, None]
    np.testing.assert_allclose(m.jacobian[..., ::-1], flip * r.jacobian, rtol=1e-8, atol=1e-12)


def test_homogeneity_gives_the_derivative_in_L_d():
    """x_M, z_M are homogeneous of degree 1 in all lengths (L_a, L_b, L_d, w, c_0, c_1) and
    beta of degree 0 (EI cancels): Euler's theorem relates all the columns to d/dL_d."""
    values = dict(L_a=TABLE1_L_A, L_b=TABLE1_L_B, **OTHER)
    r = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, jacobian=True, geometry=Geometry(**OTHER))
    P = np.stack([r.x_M, r.z_M, r.beta], axis=-1)
    lengths = np.stack([TABLE1_L_A, TABLE1_L_B] + [np.full(15, OTHER[k]) for k in GEOMETRY_PARAMETERS[:3]], -1)
    euler = np.einsum("nj,nij->ni", lengths, np.concatenate([r.jacobian, r.geometry_jacobian[..., :3]], -1))
    degree = np.array([1.0, 1.0, 0.0])
    d_L_d = (degree * P - euler) / L_D

    def at(L_d):
        s = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_d, tol=1e-14, geometry=Geometry(**OTHER))
        return np.stack([s.x_M, s.z_M, s.beta], axis=-1)

    h = 1e-2
    difference = (8 * (at(L_D + h) - at(L_D - h)) - (at(L_D + 2 * h) - at(L_D - 2 * h))) / (12 * h)
    np.testing.assert_allclose(d_L_d, difference, rtol=1e-6, atol=1e-9)
    del values


def test_shapes_failures_and_the_continuation():
    L_a = np.array([[250.0, 1500.0, 300.0], [180.0, 320.0, 400.0]])
    # (1500, 200) fails as a raw cold solve (branch="nearest"; the default continues to it)
    r = forward_kinematics(L_a, 200.0, L_d=L_D, jacobian=True, branch="nearest")
    assert r.jacobian.shape == (2, 3, 3, 2) and r.geometry_jacobian.shape == (2, 3, 3, 4)
    np.testing.assert_array_equal(np.isnan(r.jacobian).all(axis=(-1, -2)), ~r.success)
    assert not r.success[0, 1] and np.isfinite(r.jacobian[r.success]).all()
    continued = forward_kinematics(L_a, 200.0, L_d=L_D, jacobian=True)
    assert continued.success.all() and np.isfinite(continued.jacobian).all()
    np.testing.assert_allclose(continued.jacobian[r.success], r.jacobian[r.success], rtol=0, atol=1e-12)
    # The exact derivatives also feed the warm-start predictor.
    assert r.continuation is not None
    single = forward_kinematics(300.0, 200.0, L_d=L_D, jacobian=True)
    assert single.jacobian.shape == (3, 2) and single.geometry_jacobian.shape == (3, 4)
    np.testing.assert_allclose(single.continuation[3][0] / L_D, single.jacobian[2], rtol=1e-12)   # d beta / d L
    nxt = forward_kinematics(301.0, 200.5, L_d=L_D, initial=single)
    assert nxt.nit <= 2 and abs(nxt.beta - forward_kinematics(301.0, 200.5, L_d=L_D).beta) < 1e-13
    with pytest.raises(TypeError, match="jacobian"):
        forward_kinematics(300.0, 200.0, L_d=L_D, jacobian="yes")
