"""The hand-written Levenberg-Marquardt of the numerical IK against plain references.

- one step, the 2 x 2 damped normal equations solved explicitly (:func:`lm_step`), against
  numpy.linalg.lstsq of the augmented least-squares problem it stands for;
- the whole iteration (the numerical IK) against scipy.optimize.least_squares on the forward
  model as a black box: the same least-squares lengths for measured (unreachable) full poses,
  with the default and another geometry.
"""

import numpy as np
import pytest
from scipy.optimize import least_squares

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.equilibrium.levenberg_marquardt import lm_step

L_D = PAPER_L_D
TABLE1 = load_table1()


@pytest.mark.parametrize("damping", [0.0, 1e-3, 0.7, 40.0])
@pytest.mark.parametrize("m", [2, 3])
def test_one_step_is_the_damped_least_squares_solution(m, damping):
    """-(J^T J + d diag(J^T J))^-1 J^T r minimises |J s + r|^2 + d |diag(J^T J)^(1/2) s|^2: lstsq of
    [J; sqrt(d) diag(J^T J)^(1/2)] s = [-r; 0]. The predicted reduction is |r|^2 - |r + J s|^2."""
    rng = np.random.default_rng(m * 100 + int(damping * 10))
    jacobian = rng.standard_normal((20, m, 2))
    residual = rng.standard_normal((20, m))
    weighted = np.concatenate([residual[..., None], jacobian], axis=2)
    step, predicted, squared = lm_step(weighted, np.full(20, damping))
    for pose in range(20):
        J, r = jacobian[pose], residual[pose]
        augmented = np.vstack([J, np.sqrt(damping) * np.diag(np.sqrt(np.diag(J.T @ J)))])
        reference = np.linalg.lstsq(augmented, np.r_[-r, 0.0, 0.0], rcond=None)[0]
        np.testing.assert_allclose(step[pose], reference, rtol=1e-10, atol=1e-12)
        expected = r @ r - (r + J @ reference) @ (r + J @ reference)
        assert predicted[pose] == pytest.approx(expected, rel=1e-9, abs=1e-12)
        assert squared[pose] == pytest.approx(r @ r, rel=1e-14)
    # A singular system: a non-finite step, no exception.
    singular = lm_step(np.concatenate([np.ones((1, m, 1)), np.zeros((1, m, 2))], axis=2), np.zeros(1))[0]
    assert not np.isfinite(singular).all()


def scipy_fit(target, start, geometry, weight=L_D / 2):
    """The weighted pose error's least squares by scipy.optimize.least_squares, each residual one forward solve."""
    def residual(lengths):
        r = forward_kinematics(lengths[0], lengths[1], L_d=L_D, geometry=geometry, tol=1e-14)
        return [r.x_M - target[0], r.z_M - target[1], weight * (r.beta - target[2])]

    return least_squares(residual, start, x_scale=L_D, xtol=1e-15, ftol=1e-15, gtol=1e-15)


@pytest.mark.parametrize("geometry", [Geometry(), Geometry(platform_width=219.3, base_clamp=5.0)],
                         ids=["default", "calibrated-like"])
@pytest.mark.parametrize("row", [0, 6, 14])
def test_the_full_pose_fit_is_scipys_least_squares(row, geometry):
    target = (float(TABLE1.x_M[row]), float(TABLE1.z_M[row]), float(np.radians(TABLE1.beta_deg[row])))
    result = inverse_kinematics_numerical(*target, L_d=L_D, geometry=geometry)
    reference = scipy_fit(target, [float(TABLE1.L_a[row]), float(TABLE1.L_b[row])], geometry)
    assert result.success and not result.reached and reference.success
    assert result.L_a == pytest.approx(reference.x[0], abs=1e-6)
    assert result.L_b == pytest.approx(reference.x[1], abs=1e-6)
    assert result.residual == pytest.approx(np.linalg.norm(reference.fun), rel=1e-9)
