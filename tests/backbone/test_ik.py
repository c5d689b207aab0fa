"""fit_k and its alternatives, inverse_kinematics and its k(beta) variant, against independent computations."""

import math

import numpy as np
import pytest

from flexpanel import PAPER_L_D, constant_curvature_pose, fit_k, inverse_kinematics, load_table1
from flexpanel.backbone.printed import centre_offset_eq13, end_angle_eq16, radius_eq14_corrected
from flexpanel.backbone.ik import closed_form_k_beta
from flexpanel.backbone.k import fit_k_beta, fit_k_reversed, fit_k_with_intercept, k_mean_ratio, k_standard_error, \
    leave_one_out_k

L_D = PAPER_L_D
TABLE1 = load_table1()
DELTA_L = (TABLE1.L_a - TABLE1.L_b).to_numpy()
BETA = np.radians(TABLE1.beta_deg.to_numpy())


def test_fit_k_is_least_squares_through_the_origin():
    (k_lstsq,), residual, *_ = np.linalg.lstsq(BETA[:, None], DELTA_L, rcond=None)
    assert fit_k(DELTA_L, BETA) == pytest.approx(k_lstsq, rel=1e-13)
    assert isinstance(fit_k(DELTA_L, BETA), float)
    # Any other k has a larger sum of squares.
    k = fit_k(DELTA_L, BETA)
    rss = lambda kk: np.sum((DELTA_L - kk * BETA) ** 2)  # noqa: E731
    assert rss(k) < rss(k * 1.001) and rss(k) < rss(k * 0.999)


def test_fit_k_recovers_an_exact_line():
    beta = np.linspace(0.1, 1.2, 7)
    assert fit_k(210.0 * beta, beta) == pytest.approx(210.0, rel=1e-15)
    assert k_standard_error(210.0 * beta, beta) == pytest.approx(0.0, abs=1e-12)
    assert fit_k(-210.0 * beta, -beta) == pytest.approx(210.0, rel=1e-15)  # mirror poses


def test_standard_error_against_the_covariance_matrix():
    design = BETA[:, None]
    k, rss, *_ = np.linalg.lstsq(design, DELTA_L, rcond=None)
    covariance = rss[0] / (len(BETA) - 1) * np.linalg.inv(design.T @ design)
    assert k_standard_error(DELTA_L, BETA) == pytest.approx(math.sqrt(covariance[0, 0]), rel=1e-12)


def test_alternatives_against_numpy():
    slope, intercept = np.polyfit(BETA, DELTA_L, 1)
    got_slope, got_intercept = fit_k_with_intercept(DELTA_L, BETA)
    assert got_slope == pytest.approx(slope, rel=1e-12)
    assert got_intercept == pytest.approx(intercept, rel=1e-9)
    (inverse_k,), *_ = np.linalg.lstsq(DELTA_L[:, None], BETA, rcond=None)
    assert fit_k_reversed(DELTA_L, BETA) == pytest.approx(1 / inverse_k, rel=1e-13)
    ratios = TABLE1.L_a.sub(TABLE1.L_b).div(BETA)
    assert k_mean_ratio(DELTA_L, BETA) == pytest.approx(ratios.mean(), rel=1e-14)


def test_leave_one_out():
    loo = leave_one_out_k(DELTA_L, BETA)
    assert loo.shape == (15,)
    for i in range(15):
        keep = np.arange(15) != i
        (expected,), *_ = np.linalg.lstsq(BETA[keep, None], DELTA_L[keep], rcond=None)
        assert loo[i] == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: fit_k([50.0, np.nan], [0.2, 0.4]), "delta_L must be finite"),
        (lambda: fit_k([50.0, 100.0], [0.2, np.inf]), "beta must be finite"),
        (lambda: fit_k([50.0, 100.0], [0.2]), "same length|one length"),
        (lambda: fit_k([], []), "at least 1"),
        (lambda: fit_k([50.0, 100.0], [0.0, 0.0]), "beta is zero everywhere"),
        (lambda: k_standard_error([50.0], [0.2]), "at least 2"),
        (lambda: k_mean_ratio([50.0, 0.0], [0.2, 0.0]), "every beta non-zero"),
        (lambda: fit_k_with_intercept([50.0, 60.0], [0.2, 0.2]), "two distinct beta"),
        (lambda: fit_k_reversed([0.0, 0.0], [0.2, 0.3]), "reversed fit is undetermined"),
    ],
)
def test_fit_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def lengths_by_eqs_13_to_17(x_M, z_M, beta, k):
    """Independent path: the corrected Eqs 13, 14, 16, 17, then Eqs 21-22."""
    z_o = centre_offset_eq13(x_M, z_M, L_D)
    L_m = radius_eq14_corrected(z_o, L_D) * end_angle_eq16(x_M, z_M, z_o)
    return L_m + k * beta / 2, L_m - k * beta / 2


def test_inverse_kinematics_on_table1():
    k = fit_k(DELTA_L, BETA)
    L_a, L_b = inverse_kinematics(TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), BETA, k=k, L_d=L_D)
    expected_a, expected_b = lengths_by_eqs_13_to_17(TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), BETA, k)
    np.testing.assert_allclose(L_a, expected_a, rtol=1e-12)
    np.testing.assert_allclose(L_b, expected_b, rtol=1e-12)
    np.testing.assert_allclose(L_a - L_b, k * BETA, rtol=1e-12)  # Eq 20
    for i in range(15):  # scalars give the same numbers
        a, b = inverse_kinematics(TABLE1.x_M[i], TABLE1.z_M[i], BETA[i], k=k, L_d=L_D)
        assert np.ndim(a) == 0 and a == pytest.approx(L_a[i], rel=1e-15) and b == pytest.approx(L_b[i], rel=1e-15)


@pytest.mark.parametrize("L_a, L_b", [(200.0, 150.0), (400.0, 150.0), (300.0, 250.0), (150.0, 400.0), (275.0, 275.0)])
def test_round_trip_with_the_constant_curvature_model(L_a, L_b):
    x_M, z_M, beta = constant_curvature_pose(L_a, L_b, L_d=L_D)
    got_a, got_b = inverse_kinematics(x_M, z_M, beta, k=L_D, L_d=L_D)  # the model's own k = L_d
    assert got_a == pytest.approx(L_a, rel=1e-12)
    assert got_b == pytest.approx(L_b, rel=1e-12)


def test_round_trip_vectorised():
    L_a, L_b = TABLE1.L_a.to_numpy(), TABLE1.L_b.to_numpy()
    got_a, got_b = inverse_kinematics(*constant_curvature_pose(L_a, L_b, L_d=L_D), k=L_D, L_d=L_D)
    np.testing.assert_allclose(got_a, L_a, rtol=1e-12)
    np.testing.assert_allclose(got_b, L_b, rtol=1e-12)


def test_mirror_pose_swaps_the_panels():
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    k = fit_k(DELTA_L, BETA)
    down_a, down_b = inverse_kinematics(x_M, z_M, BETA, k=k, L_d=L_D)
    up_a, up_b = inverse_kinematics(x_M, -L_D - z_M, -BETA, k=k, L_d=L_D)
    np.testing.assert_allclose(up_a, down_b, rtol=1e-14)
    np.testing.assert_allclose(up_b, down_a, rtol=1e-14)


def test_straight_pose():
    L_a, L_b = inverse_kinematics(237.5, -L_D / 2, 0.0, k=210.4, L_d=L_D)
    assert L_a == 237.5 and L_b == 237.5


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(x_M=200.0, z_M=-150.0, beta=math.nan, k=210.0, L_d=L_D), "beta must be finite"),
        (dict(x_M=200.0, z_M=-150.0, beta=0.3, k=0.0, L_d=L_D), "k must be > 0"),
        (dict(x_M=200.0, z_M=-150.0, beta=0.3, k=-5.0, L_d=L_D), "k must be > 0"),
        (dict(x_M=200.0, z_M=-150.0, beta=0.3, k=math.inf, L_d=L_D), "k must be finite"),
        (dict(x_M=-200.0, z_M=-150.0, beta=0.3, k=210.0, L_d=L_D), "x_M must be > 0"),
        (dict(x_M=200.0, z_M=-150.0, beta=0.3, k=210.0, L_d=0.0), "L_d must be > 0"),
        (dict(x_M=50.0, z_M=-250.0, beta=0.3, k=210.0, L_d=L_D), "outside Eq 15's range"),
        (dict(x_M=200.0, z_M=-150.0, beta=3.0, k=210.0, L_d=L_D), r"L_b <= 0: the tip angle is too large .* beta = 3.0"),
        (dict(x_M=200.0, z_M=-60.0, beta=-3.0, k=210.0, L_d=L_D), r"L_a <= 0: the tip angle is too large .* beta = -3.0"),
    ],
)
def test_inverse_kinematics_bad_input(kwargs, message):
    with pytest.raises(ValueError, match=message):
        inverse_kinematics(**kwargs)


def test_percent_errors():
    from flexpanel.backbone.ik import ik_percent_errors

    k = 205.0
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    L_a, L_b = TABLE1.L_a.to_numpy(), TABLE1.L_b.to_numpy()
    ik_a, ik_b = lengths_by_eqs_13_to_17(x_M, z_M, BETA, k)
    e_a, e_b = ik_percent_errors(x_M, z_M, BETA, L_a, L_b, k=k, L_d=L_D)
    np.testing.assert_allclose(e_a, 100 * (ik_a / L_a - 1), rtol=1e-9)
    np.testing.assert_allclose(e_b, 100 * (ik_b / L_b - 1), rtol=1e-9)
    # Exact constant-curvature poses give zero error at k = L_d.
    cc = constant_curvature_pose(L_a, L_b, L_d=L_D)
    zero_a, zero_b = ik_percent_errors(*cc, L_a, L_b, k=L_D, L_d=L_D)
    assert np.max(np.abs(zero_a)) < 1e-12 and np.max(np.abs(zero_b)) < 1e-12
    with pytest.raises(ValueError, match="L_b must be > 0"):
        ik_percent_errors(200.0, -150.0, 0.2, 200.0, 0.0, k=k, L_d=L_D)


# The scalar (math) and array (chunked numpy) paths of inverse_kinematics.

K = 210.4


def agreement_poses():
    """Table 1, its mirror images, straight and near-straight poses, and the quarter circle."""
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    near = np.array([1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2])
    xs = np.concatenate([x_M, x_M, [180.0, 237.5], np.full(12, 180.0), [100.0]])
    zs = np.concatenate([z_M, -L_D - z_M, [-L_D / 2, -L_D / 2], -L_D / 2 + near, -L_D / 2 - near, [-L_D / 2 - 100.0]])
    betas = np.concatenate([BETA, -BETA, [0.0, 0.0], near, -near, [0.5]])
    return xs, zs, betas


def test_scalar_and_array_paths_agree():
    xs, zs, betas = agreement_poses()
    L_a, L_b = inverse_kinematics(xs, zs, betas, k=K, L_d=L_D)
    for x_M, z_M, beta, a, b in zip(xs.tolist(), zs.tolist(), betas.tolist(), L_a, L_b):
        got_a, got_b = inverse_kinematics(x_M, z_M, beta, k=K, L_d=L_D)  # Python floats: the math path
        assert type(got_a) is np.float64 and type(got_b) is np.float64
        # math.atan and numpy.arctan may differ in the last place: allow a few units (2.2e-16 each).
        assert got_a == pytest.approx(a, rel=1e-15) and got_b == pytest.approx(b, rel=1e-15)
    straight = (zs == -L_D / 2) & (betas == 0)
    np.testing.assert_array_equal(L_a[straight], xs[straight])  # exact on both paths
    assert inverse_kinematics(180.0, -L_D / 2, 0.0, k=K, L_d=L_D) == (180.0, 180.0)


@pytest.mark.parametrize("offset", [1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2])
@pytest.mark.parametrize("side", [-1.0, 1.0])
def test_near_straight_lengths_on_both_paths(offset, side):
    x_M, z_M = 180.0, -L_D / 2 + side * offset
    w = z_M + L_D / 2  # the offset the float z_M really carries
    a = abs(w) / x_M
    expected = x_M * (1 + a * a) * sum((-1) ** n * a ** (2 * n) / (2 * n + 1) for n in range(6))  # Taylor series
    scalar, _ = inverse_kinematics(x_M, z_M, 0.0, k=K, L_d=L_D)
    array, _ = inverse_kinematics(np.array([x_M]), np.array([z_M]), 0.0, k=K, L_d=L_D)
    assert scalar == pytest.approx(expected, rel=1e-15) and array[0] == pytest.approx(expected, rel=1e-15)


def test_numpy_scalars_and_0d_arrays():
    expected = inverse_kinematics(174.06, -120.79, 0.2335, k=K, L_d=L_D)
    for kind in (np.float64, np.float32, np.array):
        value = kind(174.06)
        got = inverse_kinematics(value, -120.79, 0.2335, k=K, L_d=L_D)
        assert all(type(length) is np.float64 for length in got)
        if kind is not np.float32:
            assert got == expected
    assert inverse_kinematics(200, -105, 0, k=210, L_d=210) == (200.0, 200.0)  # ints


def test_chunks_broadcasting_and_errors_in_a_late_chunk(monkeypatch):
    import flexpanel.backbone.ik as ik

    monkeypatch.setattr(ik, "_CHUNK", 7)  # many chunks and a remainder
    rng = np.random.default_rng(6)
    x_M = rng.uniform(170.0, 370.0, size=(5, 9))
    z_M = rng.uniform(-240.0, -120.0, size=(1, 9))
    beta = rng.uniform(-0.5, 1.0, size=(5, 1))
    L_d = rng.uniform(200.0, 220.0, size=9)
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=K, L_d=L_d)
    assert L_a.shape == L_b.shape == (5, 9)
    for i, j in np.ndindex(5, 9):
        a, b = inverse_kinematics(float(x_M[i, j]), float(z_M[0, j]), float(beta[i, 0]), k=K, L_d=float(L_d[j]))
        assert L_a[i, j] == pytest.approx(a, rel=1e-15) and L_b[i, j] == pytest.approx(b, rel=1e-15)
    x_far = x_M.copy()
    x_far[4, 8] = 1.0  # the very last pose is out of reach (|z_M + L_d/2| > 1 mm)
    with pytest.raises(ValueError, match="outside Eq 15's range"):
        inverse_kinematics(x_far, z_M, beta, k=K, L_d=L_d)
    steep = np.full(30, 0.3)
    steep[-1] = 3.0  # the last pose's tip angle makes L_b negative
    with pytest.raises(ValueError, match=r"L_b <= 0: .* beta = 3.0"):
        inverse_kinematics(np.full(30, 200.0), -150.0, steep, k=K, L_d=L_D)
    with pytest.raises(ValueError, match=r"x_M, z_M, beta and L_d do not broadcast together: shapes x_M \(3,\), z_M \(4,\)"):
        inverse_kinematics(np.ones(3) * 200, np.ones(4) * -150, 0.1, k=K, L_d=L_D)
    empty_a, empty_b = inverse_kinematics(np.empty(0), np.empty(0), np.empty(0), k=K, L_d=L_D)
    assert empty_a.shape == empty_b.shape == (0,)


def test_quarter_circle_edge_is_accepted_in_arrays():
    L_a, _ = inverse_kinematics(np.array([100.0, 200.0]), np.array([-L_D / 2 - 100.0, -150.0]), 0.0, k=K, L_d=L_D)
    assert L_a[0] == pytest.approx(100.0 * math.pi / 2, rel=1e-15)


def test_closed_form_with_constant_k_is_the_simplified_ik():
    x_M, z_M, beta = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), np.radians(TABLE1.beta_deg.to_numpy())
    a, b = closed_form_k_beta(x_M, z_M, beta, k0=209.4, k2=0.0, L_d=L_D)
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=209.4, L_d=L_D)
    np.testing.assert_allclose(a, L_a, rtol=1e-13)
    np.testing.assert_allclose(b, L_b, rtol=1e-13)


def test_fit_k_beta_recovers_a_quadratic_k():
    beta = np.linspace(0.2, 1.2, 8)
    k0, k2 = fit_k_beta((210.0 + 5.0 * beta**2) * beta, beta)
    assert (k0, k2) == pytest.approx((210.0, 5.0), rel=1e-10)
