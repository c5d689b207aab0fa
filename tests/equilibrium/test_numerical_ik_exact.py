"""inverse_kinematics_numerical with the exact Jacobian: exactness, the least-squares optimum, warm starts, batches, geometry.

The model's own poses must come back to their lengths to ~1e-9 mm; measured (unreachable)
poses give the least-squares lengths of the reference values (central differences, to 1e-6
mm), at a stationary point of the exact objective; along a trajectory each pose costs two
evaluations of the model's equations; one target at a time and a batch give the same answers.
"""

import math

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.studies.realtime import sample_poses

L_D = PAPER_L_D
TABLE1 = load_table1()
TARGETS = (TABLE1.x_M.to_numpy(float), TABLE1.z_M.to_numpy(float), np.radians(TABLE1.beta_deg.to_numpy(float)))
GEOMETRIES = {
    "default": Geometry(),
    "clamped": Geometry(base_clamp=10.0, platform_clamp=15.0),
    "other": Geometry(platform_width=190.0, base_clamp=10.0, platform_clamp=15.0, stiffness_ratio=1.3),
    "wide-soft": Geometry(platform_width=235.0, base_clamp=3.0, platform_clamp=20.0, stiffness_ratio=0.6),
}

# (L_a, L_b) of the 15 Table 1 poses by Levenberg-Marquardt on central differences of the forward model, full
# pose then position only (provenance: docs/verification.md, "Reference values").
PREVIOUS_FULL_POSE = np.array([
    [197.3478301935122, 152.8180087583943],
    [247.14329413265472, 152.65280557845435],
    [297.6355890489462, 154.68559104699452],
    [349.11327622030757, 155.20952407087105],
    [397.482325767037, 153.60719042598043],
    [248.27886158100486, 200.9380816956532],
    [297.2502287489316, 203.862825128222],
    [346.68637828764, 203.21306982033343],
    [396.471571269246, 204.28907324466593],
    [298.4695937356158, 249.86854624055042],
    [348.0559049541744, 251.06771897114203],
    [397.0566916298486, 252.24234322466938],
    [347.9143512798254, 297.9562148503481],
    [398.3726454825469, 300.04116324571714],
    [400.2034339110275, 348.9561402129224],
])
PREVIOUS_POSITION_ONLY = np.array([
    [194.0150541273298, 156.01333464074844],
    [243.1822689131207, 156.1434894309604],
    [294.071254235491, 157.45836794480428],
    [345.4479121218592, 157.574588000646],
    [393.46611607561084, 155.58662255530373],
    [246.54885105048706, 202.55143132803525],
    [293.51809944305654, 207.0501211262572],
    [343.39326444935153, 205.63578843407979],
    [392.5983449566008, 206.63458257909352],
    [297.6120581124632, 250.64834335899675],
    [346.699905632148, 252.15746317132013],
    [395.39824149700826, 253.37621211296954],
    [347.5503220766224, 298.2790732726948],
    [397.52771835619404, 300.6902092054812],
    [400.0271824719465, 349.10859937758073],
])
PREVIOUS_RESIDUAL = np.array([3.5322012892603283, 4.815176588602055, 4.777647984667027, 5.023248504713451, 5.019464087885769, 2.6069580312961866, 6.305539098744344, 5.833053326818076, 6.842734331297503, 1.7485549465147354, 2.966605727035497, 3.72562776823389, 0.9626407044009659, 2.343008504991366, 0.5948936679336934])


def lengths_of(result):
    return np.stack([result.L_a, result.L_b], axis=-1)


@pytest.mark.parametrize("single", [False, True], ids=["batch", "single"])
def test_table1_poses_as_the_previous_implementation(single):
    for beta, reference in ((TARGETS[2], PREVIOUS_FULL_POSE), (None, PREVIOUS_POSITION_ONLY)):
        if single:
            results = [inverse_kinematics_numerical(x, z, None if beta is None else b, L_d=L_D)
                       for x, z, b in zip(TARGETS[0], TARGETS[1], TARGETS[2])]
            lengths = np.array([[r.L_a, r.L_b] for r in results])
            residual = np.array([r.residual for r in results])
            assert all(r.success for r in results)
        else:
            result = inverse_kinematics_numerical(TARGETS[0], TARGETS[1], beta, L_d=L_D)
            lengths, residual = lengths_of(result), result.residual
            assert result.success.all()
        np.testing.assert_allclose(lengths, reference, rtol=0, atol=1e-6)      # mm
        if beta is not None:
            # The same minimum (flat there: the residuals agree to round-off).
            np.testing.assert_allclose(residual, PREVIOUS_RESIDUAL, rtol=1e-12)


@pytest.mark.parametrize("name", ["default", "other"])
def test_unreachable_poses_give_a_stationary_point_of_the_objective(name):
    """The gradient J^T W^2 r of the weighted squared pose error vanishes at the result
    (J from forward_kinematics(jacobian=True) at the returned lengths), and no nearby
    lengths do better."""
    geometry = GEOMETRIES[name]
    weight = L_D / 2
    result = inverse_kinematics_numerical(*TARGETS, L_d=L_D, geometry=geometry)
    assert result.success.all() and (result.residual > 0.1).all()
    model = forward_kinematics(result.L_a, result.L_b, L_d=L_D, jacobian=True, geometry=geometry)
    scale = np.array([1.0, 1.0, weight])
    error = (np.stack([model.x_M, model.z_M, model.beta], -1) - np.stack(TARGETS, -1)) * scale
    gradient = np.einsum("ni,nij->nj", error, model.jacobian * scale[:, None])
    assert np.abs(gradient).max() < 1e-8 * np.abs(error).max()               # mm (of a ~5 mm error)
    np.testing.assert_allclose(result.residual, np.linalg.norm(error, axis=1), rtol=1e-12)
    for d_a, d_b in [(1e-3, 0), (-1e-3, 0), (0, 1e-3), (0, -1e-3)]:
        near = forward_kinematics(result.L_a + d_a, result.L_b + d_b, L_d=L_D, geometry=geometry)
        near_error = (np.stack([near.x_M, near.z_M, near.beta], -1) - np.stack(TARGETS, -1)) * scale
        assert (np.linalg.norm(near_error, axis=1) > result.residual).all()


@pytest.mark.parametrize("name", list(GEOMETRIES))
@pytest.mark.parametrize("position_only", [False, True], ids=["full", "position"])
def test_round_trip_on_model_poses(name, position_only):
    geometry = GEOMETRIES[name]
    L_a, L_b = np.meshgrid(np.arange(150.0, 401.0, 25.0), np.arange(150.0, 401.0, 25.0))
    pose = forward_kinematics(L_a, L_b, L_d=L_D, geometry=geometry)
    beta = None if position_only else pose.beta
    batch = inverse_kinematics_numerical(pose.x_M, pose.z_M, beta, L_d=L_D, geometry=geometry)
    assert batch.success.all() and batch.L_a.shape == L_a.shape
    np.testing.assert_allclose(batch.L_a, L_a, rtol=0, atol=1e-9)
    np.testing.assert_allclose(batch.L_b, L_b, rtol=0, atol=1e-9)
    assert batch.residual.max() < 1e-9
    np.testing.assert_allclose(batch.beta, pose.beta, rtol=0, atol=1e-12)
    # The returned Jacobian is the model's there (evaluated within 3e-9 L_d of the solution).
    exact = forward_kinematics(batch.L_a, batch.L_b, L_d=L_D, jacobian=True, geometry=geometry)
    row_size = np.abs(exact.jacobian).max(axis=-1, keepdims=True)
    assert (np.abs(batch.jacobian - exact.jacobian) <= 2e-8 * row_size).all()
    # One target at a time (a batch of one) gives the same.
    for i, j in [(0, 0), (3, 7), (10, 2), (6, 6)]:
        single = inverse_kinematics_numerical(float(pose.x_M[i, j]), float(pose.z_M[i, j]),
                                              None if position_only else float(pose.beta[i, j]), L_d=L_D,
                                              geometry=geometry)
        assert single.success and np.ndim(single.L_a) == 0
        assert abs(single.L_a - L_a[i, j]) < 1e-9 and abs(single.L_b - L_b[i, j]) < 1e-9
        assert (np.abs(single.jacobian - exact.jacobian[i, j]) <= 2e-8 * row_size[i, j]).all()
        assert single.status == batch.status[i, j]


def trajectory(step=1.0, geometry=None):
    """Model poses along a path in lengths, resampled so that the target moves ``step`` mm per pose."""
    L_a = np.linspace(250.0, 350.0, 2001)
    L_b = 200.0 + (L_a - 250.0) / 3
    fine = forward_kinematics(L_a, L_b, L_d=L_D, geometry=geometry)
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fine.x_M), np.diff(fine.z_M)))])
    at = np.arange(0.0, travelled[-1], step)
    L_a, L_b = np.interp(at, travelled, L_a), np.interp(at, travelled, L_b)
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_D, geometry=geometry)


@pytest.mark.parametrize("name", ["default", "other"])
@pytest.mark.parametrize("position_only", [False, True], ids=["full", "position"])
def test_warm_starts_along_a_trajectory(name, position_only):
    """Target moving in 1 mm steps, each solve started from the previous result: exact, and
    two evaluations of the model's equations per pose."""
    geometry = GEOMETRIES[name]
    L_a, L_b, pose = trajectory(1.0, geometry)
    assert len(L_a) > 60
    previous = None
    for i in range(len(L_a)):
        target = (float(pose.x_M[i]), float(pose.z_M[i]), None if position_only else float(pose.beta[i]))
        result = inverse_kinematics_numerical(*target, L_d=L_D, initial=previous, geometry=geometry)
        assert result.success
        assert abs(result.L_a - L_a[i]) < 1e-9 and abs(result.L_b - L_b[i]) < 1e-9
        if previous is not None:
            assert result.nfev <= 2 and result.nit == result.nfev
        previous = result
    # The same from a batch result: a whole trajectory moved by one step at once.
    batch = inverse_kinematics_numerical(pose.x_M[:-1], pose.z_M[:-1], None if position_only else pose.beta[:-1],
                                         L_d=L_D, geometry=geometry)
    moved = inverse_kinematics_numerical(pose.x_M[1:], pose.z_M[1:], None if position_only else pose.beta[1:],
                                         L_d=L_D, initial=batch, geometry=geometry)
    assert moved.success.all() and moved.nit.max() <= 2 and moved.nfev <= 2
    np.testing.assert_allclose(moved.L_a, L_a[1:], rtol=0, atol=1e-9)


def test_warm_start_on_unreachable_targets():
    """Measured-like targets (constant-curvature poses) 1 mm apart: warm equals cold."""
    x, z, beta = sample_poses(1, L_d=PAPER_L_D, seed=11)
    previous = inverse_kinematics_numerical(float(x[0]), float(z[0]), float(beta[0]), L_d=L_D)
    for k in range(1, 15):
        target = (float(x[0]) + 0.8 * k, float(z[0]) - 0.6 * k, float(beta[0]) + 0.002 * k)
        warm = inverse_kinematics_numerical(*target, L_d=L_D, initial=previous)
        cold = inverse_kinematics_numerical(*target, L_d=L_D)
        assert warm.success and cold.success and warm.residual > 0.01
        assert abs(warm.L_a - cold.L_a) < 1e-6 and abs(warm.L_b - cold.L_b) < 1e-6
        assert warm.residual == pytest.approx(cold.residual, rel=1e-10)
        assert warm.nit < cold.nit
        previous = warm


def test_large_batch_in_chunks():
    """More targets than a chunk (1024): reachable ones exactly, unreachable ones at their optimum."""
    rng = np.random.default_rng(8)
    L_a, L_b = rng.uniform(150.0, 400.0, size=(2, 1500))
    pose = forward_kinematics(L_a, L_b, L_d=L_D)
    result = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D)
    assert result.success.all()
    assert np.abs(result.L_a - L_a).max() < 1e-9 and np.abs(result.L_b - L_b).max() < 1e-9
    x, z, beta = sample_poses(1500, L_d=PAPER_L_D, seed=9)
    fit = inverse_kinematics_numerical(x, z, beta, L_d=L_D)
    assert fit.success.all()
    for i in (0, 777, 1499):                                   # a batch gives what a single call gives
        alone = inverse_kinematics_numerical(float(x[i]), float(z[i]), float(beta[i]), L_d=L_D)
        assert abs(alone.L_a - fit.L_a[i]) < 1e-8 and abs(alone.L_b - fit.L_b[i]) < 1e-8


def test_failures_on_the_single_pose_path():
    pose = forward_kinematics(350.0, 180.0, L_d=L_D)
    target = (float(pose.x_M), float(pose.z_M), float(pose.beta))
    diverged = inverse_kinematics_numerical(*target, L_d=L_D, initial=(60.0, 1.0))   # the forward model fails there
    assert diverged.status == 2 and not diverged.success and math.isnan(diverged.L_a) and math.isnan(diverged.x_M)
    assert diverged.message == "failed: the forward model does not converge at the starting lengths"
    short = inverse_kinematics_numerical(*target, L_d=L_D, max_iter=1, xtol=1e-14)
    assert short.status == 1 and np.isfinite(short.L_a) and short.forward.success
    # The reported pose is the model's at the returned lengths, even when not converged.
    model = forward_kinematics(short.L_a, short.L_b, L_d=L_D)
    assert abs(model.x_M - short.x_M) < 1e-10 and abs(model.beta - short.beta) < 1e-13


def test_result_fields_and_warm_starting_the_forward_model():
    geometry = GEOMETRIES["other"]
    pose = forward_kinematics(320.0, 210.0, L_d=L_D, geometry=geometry)
    result = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D, angle_weight=50.0, geometry=geometry)
    assert result.angle_weight == 50.0
    assert result.geometry == Geometry(190.0, 10.0, 15.0, 1.3) and isinstance(result.nfev, int)
    np.testing.assert_array_equal(result.forward.jacobian, result.jacobian)
    assert result.forward.success and result.forward.geometry_jacobian is None
    # Its forward result warm-starts forward_kinematics (with the predictor).
    nxt = forward_kinematics(321.0, 210.5, L_d=L_D, initial=result.forward, geometry=geometry)
    assert nxt.nit <= 2 and abs(nxt.beta - forward_kinematics(321.0, 210.5, L_d=L_D, geometry=geometry).beta) < 1e-13
    position = inverse_kinematics_numerical(pose.x_M, pose.z_M, None, L_d=L_D, geometry=geometry)
    assert math.isnan(position.angle_weight) and math.isnan(position.pose_error[2])
    # A previous result for another geometry is only a start.
    other = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D,
                                         initial=inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D))
    again = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=L_D, initial=other, geometry=geometry)
    assert again.success and abs(again.L_a - 320.0) < 1e-9 and abs(again.L_b - 210.0) < 1e-9


@pytest.mark.parametrize("kwargs, message", [
    ({"platform_width": 0.0}, "platform_width must be > 0"),
    ({"platform_width": [200.0, 210.0]}, (TypeError, "platform_width must be a single number")),
    ({"base_clamp": -1.0}, "base_clamp must be >= 0"),
    ({"platform_clamp": math.nan}, "platform_clamp must be finite"),
    ({"stiffness_ratio": -1.0}, "stiffness_ratio must be > 0"),
    ({"stiffness_ratio": math.inf}, "stiffness_ratio must be finite"),
    ({"base_clamp": 10.0, "platform_clamp": 10.0, "initial": (300.0, 20.0)},
     r"initial L_b must be longer than base_clamp \+ platform_clamp"),
    ({"n_nodes": 2}, "n_nodes"),
])
def test_bad_geometry_is_refused_by_name(kwargs, message):
    error, message = message if isinstance(message, tuple) else (ValueError, message)
    values = {name: kwargs.pop(name) for name in list(kwargs) if name in Geometry.__dataclass_fields__}
    with pytest.raises(error, match=message):
        inverse_kinematics_numerical(250.0, -150.0, 0.2, L_d=L_D, geometry=Geometry(**values), **kwargs)


def test_a_geometry_that_is_not_a_geometry_is_refused():
    with pytest.raises(TypeError, match="geometry must be a flexpanel.Geometry"):
        inverse_kinematics_numerical(250.0, -150.0, 0.2, L_d=L_D, geometry={"base_clamp": 5.0})


def test_a_start_at_the_solution_converges_at_once():
    # Started at its own answer (a calibration re-solving with a slightly changed geometry does this), the IK
    # converges at once: a trial within the base's own linearisation error is accepted (docs/verification.md).
    from flexpanel import PAPER_L_D, inverse_kinematics_numerical, load_table1
    from flexpanel.data import pose_arrays

    p = pose_arrays(load_table1())
    for geometry in (Geometry(), Geometry(platform_width=219.27934608549128)):
        first = inverse_kinematics_numerical(p.x_M, p.z_M, p.beta, L_d=PAPER_L_D, geometry=geometry)
        again = inverse_kinematics_numerical(p.x_M, p.z_M, p.beta, L_d=PAPER_L_D, initial=(first.L_a, first.L_b),
                                             geometry=geometry)
        assert again.success.all(), again.status
        assert np.abs(again.L_a - first.L_a).max() < 1e-6 and np.abs(again.L_b - first.L_b).max() < 1e-6
        assert again.nit.max() <= first.nit.max()
        for i in (0, 1, 5):
            one = inverse_kinematics_numerical(float(p.x_M[i]), float(p.z_M[i]), float(p.beta[i]), L_d=PAPER_L_D,
                                               initial=(float(first.L_a[i]), float(first.L_b[i])), geometry=geometry)
            assert one.success
