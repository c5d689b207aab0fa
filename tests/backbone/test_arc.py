"""backbone_arc and its helpers, against computations that do not share its formulas."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from flexpanel import PAPER_L_D, arc_pose, backbone_arc, constant_curvature_pose, load_table1
from flexpanel.backbone.arc import backbone_length_eq18, platform_points
from flexpanel.backbone.printed import centre_offset_eq13, end_angle_eq16, radius_eq14_corrected

L_D = PAPER_L_D
TABLE1 = load_table1()


def arc_by_root_finding(x_M, z_M, L_d):
    """Centre (0, z_c) below M' found numerically as the point equidistant from M' and M."""
    def mismatch(z_c):
        return math.hypot(x_M, z_M - z_c) - (-L_d / 2 - z_c)

    z_c = brentq(mismatch, -1e7, -L_d / 2 - 1e-9, xtol=1e-13, rtol=1e-15)
    radius = -L_d / 2 - z_c
    theta = math.atan2(x_M, z_M - z_c)  # angle at the centre from the start radius (pointing +Z)
    return z_c, radius, theta, radius * theta


@pytest.mark.parametrize("row", range(len(TABLE1)))
def test_table1_poses_against_root_finding(row):
    x_M, z_M = TABLE1.x_M[row], TABLE1.z_M[row]
    z_c, radius, theta, length = arc_by_root_finding(x_M, z_M, L_D)
    arc = backbone_arc(x_M, z_M, L_D)
    assert arc.z_o == pytest.approx(z_c, rel=1e-10)
    assert arc.r == pytest.approx(radius, rel=1e-10)
    assert arc.theta == pytest.approx(theta, rel=1e-10)
    assert arc.L_m == pytest.approx(length, rel=1e-12)
    assert arc.curvature == pytest.approx(1 / radius, rel=1e-10)


def test_vectorised_matches_scalar_calls():
    arc = backbone_arc(TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), L_D)
    assert arc.L_m.shape == (15,)
    for i, (x_M, z_M) in enumerate(zip(TABLE1.x_M, TABLE1.z_M)):
        assert arc.L_m[i] == backbone_arc(x_M, z_M, L_D).L_m
    assert np.ndim(backbone_arc(200.0, -150.0, L_D).L_m) == 0
    grid = backbone_arc(np.array([[200.0], [250.0]]), np.array([-150.0, -120.0, -105.0]), L_D)
    assert grid.theta.shape == (2, 3)


def test_eq18_and_corrected_eqs13_to_17_agree():
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    z_o = centre_offset_eq13(x_M, z_M, L_D)
    by_eqs_13_to_17 = radius_eq14_corrected(z_o, L_D) * end_angle_eq16(x_M, z_M, z_o)
    np.testing.assert_allclose(backbone_length_eq18(x_M, z_M, L_D), by_eqs_13_to_17, rtol=1e-12)
    np.testing.assert_allclose(backbone_arc(x_M, z_M, L_D).L_m, by_eqs_13_to_17, rtol=1e-12)
    # Eq 18 (corrected) also holds for the mirror case.
    np.testing.assert_allclose(backbone_length_eq18(x_M, -L_D - z_M, L_D), by_eqs_13_to_17, rtol=1e-12)


def test_straight_pose_is_exact():
    arc = backbone_arc(180.0, -L_D / 2, L_D)  # warnings are errors (pyproject): none may be emitted
    assert arc.L_m == 180.0
    assert arc.theta == 0.0 and math.copysign(1, arc.theta) == 1
    assert arc.curvature == 0.0
    assert arc.r == math.inf and arc.z_o == -math.inf
    arrays = backbone_arc(np.array([180.0, 200.0]), np.array([-L_D / 2, -150.0]), L_D)
    assert arrays.L_m[0] == 180.0 and np.isfinite(arrays.L_m).all()


def series_length(x_M, offset):
    """L_m = x (1 + a^2) atan(a)/a with a = |w|/x, by its Taylor series (exact for tiny a)."""
    a = abs(offset) / x_M
    atan_over_a = sum((-1) ** n * a ** (2 * n) / (2 * n + 1) for n in range(6))
    return x_M * (1 + a * a) * atan_over_a


@pytest.mark.parametrize("offset", [1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2])
@pytest.mark.parametrize("side", [-1.0, 1.0])
def test_near_straight_is_accurate(offset, side):
    x_M = 180.0
    w = side * offset
    arc = backbone_arc(x_M, -L_D / 2 + w, L_D)
    z_M_as_stored = -L_D / 2 + w  # the offset that the float z_M really carries
    w_exact = z_M_as_stored + L_D / 2
    assert arc.L_m == pytest.approx(series_length(x_M, w_exact), rel=1e-9)
    assert arc.theta == pytest.approx(-2 * math.atan(w_exact / x_M), rel=1e-9)
    assert math.isfinite(arc.r) and math.isfinite(arc.z_o)


def test_mirror_case():
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    down = backbone_arc(x_M, z_M, L_D)
    up = backbone_arc(x_M, -L_D - z_M, L_D)  # reflected in the line Z = -L_d/2
    np.testing.assert_allclose(up.L_m, down.L_m, rtol=1e-15)
    np.testing.assert_allclose(up.theta, -down.theta, rtol=1e-15)
    np.testing.assert_allclose(up.r, down.r, rtol=1e-12)
    np.testing.assert_allclose(up.z_o, -L_D - down.z_o, rtol=1e-12)
    assert (up.theta < 0).all() and (up.curvature < 0).all()


@pytest.mark.parametrize(
    "args, message",
    [
        ((math.nan, -150.0, L_D), "x_M must be finite"),
        ((200.0, math.inf, L_D), "z_M must be finite"),
        ((200.0, -150.0, math.nan), "L_d must be finite"),
        ((0.0, -150.0, L_D), r"x_M must be > 0 \(mm\); got x_M = 0.0"),
        ((np.array([200.0, -5.0]), -150.0, L_D), r"x_M must be > 0 \(mm\); got x_M\[1\] = -5.0"),
        ((200.0, -150.0, 0.0), "L_d must be > 0"),
        ((200.0, -150.0, -210.0), "L_d must be > 0"),
        ((100.0, -205.5, L_D), r"z_M = -205.5 .*outside Eq 15's range"),
        ((100.0, -4.0, L_D), r"z_M = -4.0 .*outside Eq 15's range"),
    ],
)
def test_bad_input_is_refused_by_name(args, message):
    with pytest.raises(ValueError, match=message):
        backbone_arc(*args)


@pytest.mark.parametrize("x_M", ["abc", "174.06", None, True, 1 + 2j, [200.0, "x"]])
def test_wrong_types_are_refused_by_name(x_M):
    with pytest.raises(TypeError, match="x_M must be a real number"):
        backbone_arc(x_M, -150.0, L_D)


def test_range_edge_is_accepted():
    arc = backbone_arc(100.0, -L_D / 2 - 100.0, L_D)  # theta = pi/2 exactly: a quarter circle
    assert arc.theta == pytest.approx(math.pi / 2, rel=1e-15)
    assert arc.L_m == pytest.approx(100.0 * math.pi / 2, rel=1e-15)


def test_eq18_refuses_its_singular_and_out_of_branch_points():
    with pytest.raises(ValueError, match="0/0"):
        backbone_length_eq18(180.0, -L_D / 2, L_D)
    with pytest.raises(ValueError, match="pi/2"):
        backbone_length_eq18(100.0, -L_D / 2 - 100.0, L_D)
    with pytest.raises(ValueError, match="x_M must be > 0"):
        backbone_length_eq18(-1.0, -150.0, L_D)


@pytest.mark.parametrize("theta", [0.0, 1e-9, -1e-9, 0.3, -0.3, 1.2, -1.2, math.pi / 2, -math.pi / 2])
def test_arc_pose_round_trip(theta):
    L_m = 260.0
    x_M, z_M = arc_pose(L_m, theta, L_D)
    if abs(theta) < 1e-3:
        # Independent: Taylor series of sin(theta)/theta and (1 - cos theta)/theta.
        assert x_M == pytest.approx(L_m * (1 - theta**2 / 6), rel=1e-15)
        assert z_M == pytest.approx(-L_D / 2 - L_m * (theta / 2 - theta**3 / 24), rel=1e-15)
    else:
        # Independent: the end point from the centre and the angle.
        radius = L_m / abs(theta)
        z_c = -L_D / 2 - math.copysign(radius, theta)
        assert x_M == pytest.approx(radius * math.sin(abs(theta)), rel=1e-12)
        assert z_M == pytest.approx(z_c + math.copysign(radius, theta) * math.cos(theta), rel=1e-9, abs=1e-9)
    arc = backbone_arc(x_M, z_M, L_D)
    assert arc.L_m == pytest.approx(L_m, rel=1e-13)
    assert arc.theta == pytest.approx(theta, rel=1e-12, abs=1e-15)


def test_arc_pose_vectorised_and_bad_input():
    x_M, z_M = arc_pose(np.array([200.0, 300.0]), np.array([0.2, -0.2]), L_D)
    assert x_M.shape == z_M.shape == (2,)
    assert x_M[0] == pytest.approx(x_M[0])
    for args, message in [
        ((0.0, 0.1, L_D), "L_m must be > 0"),
        ((200.0, math.pi, L_D), "theta must satisfy"),
        ((200.0, math.nan, L_D), "theta must be finite"),
        ((200.0, 0.1, -1.0), "L_d must be > 0"),
    ]:
        with pytest.raises(ValueError, match=message):
            arc_pose(*args)


def concentric_panels(L_a, L_b, L_d):
    """Ends of two concentric arcs L_d apart (lengths L_a on top, L_b below), Eqs 9-10 applied."""
    theta = (L_a - L_b) / L_d
    if theta == 0:
        x_A, z_A, x_B, z_B = L_a, 0.0, L_b, -L_d
    else:
        radius_mid = (L_a + L_b) / 2 / theta  # signed
        z_c = -L_d / 2 - radius_mid
        r_A, r_B = radius_mid + L_d / 2, radius_mid - L_d / 2
        assert r_A * theta == pytest.approx(L_a) and r_B * theta == pytest.approx(L_b)
        x_A, z_A = r_A * math.sin(theta), z_c + r_A * math.cos(theta)
        x_B, z_B = r_B * math.sin(theta), z_c + r_B * math.cos(theta)
    beta = math.atan((x_A - x_B) / (z_A - z_B))  # Eq 10
    return (x_A + x_B) / 2, (z_A + z_B) / 2, beta  # Eq 9


@pytest.mark.parametrize("L_a, L_b", [(200, 150), (400, 150), (300, 300), (150, 400), (351, 350)])
def test_constant_curvature_pose_against_concentric_panels(L_a, L_b):
    expected = concentric_panels(float(L_a), float(L_b), L_D)
    got = constant_curvature_pose(float(L_a), float(L_b), L_d=L_D)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


def test_constant_curvature_pose_mirror_vectorised_and_bad_input():
    L_a, L_b = TABLE1.L_a.to_numpy(), TABLE1.L_b.to_numpy()
    x_down, z_down, beta_down = constant_curvature_pose(L_a, L_b, L_d=L_D)
    x_up, z_up, beta_up = constant_curvature_pose(L_b, L_a, L_d=L_D)
    assert x_down.shape == (15,)
    np.testing.assert_allclose(x_up, x_down, rtol=1e-15)
    np.testing.assert_allclose(z_up, -L_D - z_down, rtol=1e-14)
    np.testing.assert_allclose(beta_up, -beta_down, rtol=1e-15)
    assert np.ndim(constant_curvature_pose(200.0, 150.0, L_d=L_D)[2]) == 0
    for args, message in [
        ((0.0, 150.0), "L_a must be > 0"),
        ((200.0, math.inf), "L_b must be finite"),
        ((1000.0, 150.0), r"\(L_a - L_b\)/L_d = "),
    ]:
        with pytest.raises(ValueError, match=message):
            constant_curvature_pose(*args, L_d=L_D)
    with pytest.raises(ValueError, match="L_d must be > 0"):
        constant_curvature_pose(200.0, 150.0, L_d=0.0)


def test_platform_points_invert_eqs_9_and_10():
    x_M, z_M = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy()
    beta = np.radians(TABLE1.beta_deg.to_numpy())
    (x_A, z_A), (x_B, z_B) = platform_points(x_M, z_M, beta, L_D)
    np.testing.assert_allclose(np.hypot(x_A - x_B, z_A - z_B), L_D, rtol=1e-14)
    np.testing.assert_allclose((x_A + x_B) / 2, x_M, rtol=1e-14)
    np.testing.assert_allclose((z_A + z_B) / 2, z_M, rtol=1e-14)
    np.testing.assert_allclose(np.arctan((x_A - x_B) / (z_A - z_B)), beta, rtol=1e-13)


def test_a_radius_that_overflows_is_refused_but_the_straight_arc_keeps_its_infinite_radius():
    # x_M = 1.27e155 bends the arc by 7e-154 rad, whose radius overflows (an extreme input of the property tests).
    with pytest.raises(ValueError, match="radius"):
        backbone_arc(1.2719763446605773e155, -150.0, 210.0)
    straight = backbone_arc(180.0, -105.0, 210.0)
    assert straight.r == np.inf and straight.z_o == -np.inf and straight.theta == 0.0
