"""Tests of the paper's formulation (Eqs 1–10) against independent computations.

The closed forms are checked against numerical quadrature of the first forms of Eqs 2, 3
and of x = int cos(theta) ds, z = int sin(theta) ds, and against direct integration of the
differential equation of Eq 1 (which does not use the first integral at all).
"""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from flexpanel.paper_fk import printed as paper_printed
from flexpanel.paper_fk.model import (
    end_curvature,
    end_points,
    moment_balance,
    panel1_length,
    panel1_x,
    panel1_z,
    panel2_length,
    panel2_x,
    panel2_z,
    platform_pose,
    tip_slope_closure,
    tip_slope_sweep,
)
from flexpanel.paper_fk import model as paper_model
from flexpanel.paper_fk.eq4 import paper_forward_kinematics

F = 2e-5  # F/EI in 1/mm^2, of the size found for Table 1
L_D = 210.0  # mm
TENSION = [(1.0001, 0.3), (1.05, 0.8), (1.3, 1.2), (3.0, 1.5), (50.0, 0.2)]
# Compression: both branches (lambda >= 1 and -1 < lambda < 1), up to the inflection limit.
COMPRESSION = [(-0.95, 0.3), (-0.5, 1.0), (0.0, 1.5), (0.3, 1.5), (1.0, 1.0), (1.5, 0.5), (20.0, 1.4)]


def first_forms(lam, theta, sign):
    """Length, x and z from quadrature of d(theta)/sqrt(2 f (lam - sign cos theta))."""
    w = lambda t: 1.0 / np.sqrt(2 * F * (lam - sign * np.cos(t)))  # noqa: E731
    opts = dict(epsabs=1e-12, epsrel=1e-12, limit=200)
    return (quad(w, 0, theta, **opts)[0], quad(lambda t: np.cos(t) * w(t), 0, theta, **opts)[0],
            quad(lambda t: np.sin(t) * w(t), 0, theta, **opts)[0])


@pytest.mark.parametrize("lam, theta", TENSION)
def test_panel1_closed_forms_match_quadrature(lam, theta):
    length, x, z = first_forms(lam, theta, +1)
    np.testing.assert_allclose([panel1_length(F, lam, theta), panel1_x(F, lam, theta), panel1_z(F, lam, theta)],
                               [length, x, z], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("lam, theta", COMPRESSION)
def test_panel2_closed_forms_match_quadrature(lam, theta):
    length, x, z = first_forms(lam, theta, -1)
    np.testing.assert_allclose([panel2_length(F, lam, theta), panel2_x(F, lam, theta), panel2_z(F, lam, theta)],
                               [length, x, z], rtol=1e-7, atol=1e-7)


def test_panel2_at_the_inflection_limit():
    """theta = arccos(-lambda): the integrand's end singularity, integrated with quad's algebraic weight."""
    lam = -0.8
    top = np.arccos(-lam)
    def smooth(t):  # sqrt(top - t) / sqrt(2 f (lam + cos t)), with its limit at t = top
        if top - t < 1e-12:
            return 1.0 / np.sqrt(2 * F * np.sin(top))
        return np.sqrt((top - t) / (2 * F * (lam + np.cos(t))))

    length = quad(smooth, 0, top, weight="alg", wvar=(0, -0.5))[0]
    x = quad(lambda t: np.cos(t) * smooth(t), 0, top, weight="alg", wvar=(0, -0.5))[0]
    np.testing.assert_allclose([panel2_length(F, lam, top), panel2_x(F, lam, top)], [length, x], rtol=1e-9)


def test_panel2_branches_join_at_lambda_one():
    theta = 0.9
    below = [g(F, 1 - 1e-10, theta) for g in (panel2_length, panel2_x)]
    above = [g(F, 1 + 1e-10, theta) for g in (panel2_length, panel2_x)]
    np.testing.assert_allclose(below, above, rtol=1e-8)


@pytest.mark.parametrize("panel, lam, theta", [(1, 1.1, 0.7), (1, 2.0, 1.3), (2, -0.6, 0.8), (2, 1.8, 1.2)])
def test_closed_forms_solve_the_differential_equation_of_eq1(panel, lam, theta):
    """Integrate theta'' = -(-1)^i f sin(theta) (Eq 1) from the clamp, with theta'(0) from lambda."""
    sign = 1.0 if panel == 1 else -1.0  # -(-1)^i
    length = (panel1_length if panel == 1 else panel2_length)(F, lam, theta)
    slope0 = np.sqrt(2 * F * (lam - sign))  # theta'(0) of the first integral at theta = 0
    rhs = lambda s, y: [y[1], sign * F * np.sin(y[0]), np.cos(y[0]), np.sin(y[0])]  # noqa: E731
    sol = solve_ivp(rhs, (0, float(length)), [0.0, slope0, 0.0, 0.0], rtol=1e-11, atol=1e-12)
    theta_end, curvature_end, x_end, z_end = sol.y[:, -1]
    x = (panel1_x if panel == 1 else panel2_x)(F, lam, theta)
    z = (panel1_z if panel == 1 else panel2_z)(F, lam, theta)
    np.testing.assert_allclose([theta_end, x_end, z_end], [theta, x, z], rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(curvature_end, end_curvature(F, lam, theta, panel), rtol=1e-7)


@pytest.mark.parametrize("function, args, what", [
    (panel1_length, (F, 0.5, 0.3), "lambda_1 > 1"),  # Eq 2's printed domain 0 < lambda_1 < 1
    (panel2_length, (F, -0.5, 1.2), "lambda_2 \\+ cos"),  # beyond arccos(-lambda): would need an inflection
    (panel2_z, (F, -1.5, 0.1), "lambda_2 > -1"),
])
def test_outside_the_domain_is_refused_and_unchecked_gives_nan(function, args, what):
    with pytest.raises(ValueError, match=f"{function.__name__} is undefined here .*{what}.* for f = 2e-05, lam ="):
        function(*args)
    assert np.isnan(function.unchecked(*args))


@pytest.mark.parametrize("bad, error", [("0.3", TypeError), (None, TypeError), (np.nan, ValueError), (True, TypeError)])
def test_closed_forms_refuse_bad_arguments(bad, error):
    with pytest.raises(error, match="theta"):
        panel1_length(F, 1.3, bad)


def test_printed_forms_where_they_depart():
    lam, theta = -0.5, 0.5
    # Eq 3's printed modulus sqrt((1+lambda)/2) gives another length than the integral.
    assert abs(paper_printed.eq3_printed_length(F, lam, theta) - panel2_length(F, lam, theta)) > 0.01
    assert abs(paper_printed.eq3_printed_length(F, 1.5, 0.9) - panel2_length(F, 1.5, 0.9)) > 0.01
    # Eq 6's second branch is too large by exactly sqrt(2).
    np.testing.assert_allclose(paper_printed.eq6_printed_x_branch2(F, lam, theta) / panel2_x(F, lam, theta), np.sqrt(2))
    # Eq 5's single printed term (Pi of the third kind) is negative on its domain lambda > 1; the integral is positive.
    assert paper_printed.eq5_printed_x(F, 1.3, 1.0) < 0 < panel1_x(F, 1.3, 1.0)
    # Eq 2's second form is right (where lambda > 1).
    np.testing.assert_allclose(paper_printed.eq2_printed_length(F, 1.3, 1.0), panel1_length(F, 1.3, 1.0))
    # Eq 8 deflects panel 2 away from panel 1's deflection of Eq 7.
    np.testing.assert_allclose(paper_printed.eq8_printed_z(F, lam, theta, 210.0), -210.0 - panel2_z(F, lam, theta))


def test_platform_pose_eqs_9_10():
    x_M, z_M, beta = platform_pose([110.0, -10.0], [90.0, -200.0])
    assert (x_M, z_M) == (100.0, -105.0)
    np.testing.assert_allclose(beta, np.arctan2(20.0, 190.0))


def test_moment_balance_forms():
    assert moment_balance(1.0, 2.0, 0.01, 100.0, 0.0) == pytest.approx(2.0)
    assert moment_balance(1.0, 2.0, 0.01, 100.0, 0.0, form="printed") == pytest.approx(0.0)
    with pytest.raises(ValueError, match="form"):
        moment_balance(1.0, 2.0, 0.01, 100.0, 0.0, form="other")


def solution_checks(r):
    """Re-check a solution with quadrature: lengths, |AB| = L_d, equal slopes and moment balance."""
    L_in, L_out = sorted((r.L_a, r.L_b))
    assert first_forms_f(r.f, r.lambda_1, r.theta_1, +1) == pytest.approx(L_in, abs=1e-5)
    assert first_forms_f(r.f, r.lambda_2, r.theta_2, -1) == pytest.approx(L_out, abs=1e-5)
    assert np.hypot(*(r.A - r.B)) == pytest.approx(r.L_d, abs=1e-5)
    k1, k2 = end_curvature(r.f, r.lambda_1, r.theta_1, 1), end_curvature(r.f, r.lambda_2, r.theta_2, 2)
    assert abs(k1 + k2 - r.f * r.L_d * np.cos(r.beta)) * r.L_d < 1e-5


def first_forms_f(f, lam, theta, sign):
    return quad(lambda t: 1.0 / np.sqrt(2 * f * (lam - sign * np.cos(t))), 0, theta, epsabs=1e-12, limit=200)[0]


@pytest.mark.parametrize("L_a, L_b", [(200.0, 150.0), (300.0, 200.0), (400.0, 300.0)])
def test_completed_solution_satisfies_its_equations(L_a, L_b):
    r = paper_forward_kinematics(L_a, L_b, L_d=L_D)
    assert r.success, r.message
    assert r.theta_1 == pytest.approx(r.theta_2, abs=1e-9)
    assert r.beta > 0 and r.z_M < -105.0  # Table 1's signs: bends toward -Z
    solution_checks(r)


def test_mirror_symmetry():
    a = paper_forward_kinematics(300.0, 200.0, L_d=L_D)
    b = paper_forward_kinematics(200.0, 300.0, L_d=L_D)
    assert a.success and b.success
    np.testing.assert_allclose([b.x_M, b.z_M, b.beta], [a.x_M, -210.0 - a.z_M, -a.beta], atol=1e-6)


def test_failure_is_reported():
    r = paper_forward_kinematics(400.0, 150.0, L_d=L_D)  # the outer panel would need an inflection
    assert not r.success
    assert "moment balance" in r.message or "violated" in r.message
    assert np.isnan(r.x_M) and np.isnan(r.beta)  # no pose for a failure
    assert np.isfinite(r.moment_residual) and np.all(np.isfinite(r.A))  # but where it stopped is kept


@pytest.mark.parametrize("kwargs, name", [
    (dict(L_a=-1.0, L_b=150.0), "L_a"), (dict(L_a=200.0, L_b=np.nan), "L_b"),
    (dict(L_a=200.0, L_b=150.0, L_d=0.0), "L_d"), (dict(L_a=200.0, L_b=200.0), "L_a = L_b"),
    (dict(L_a=200.0, L_b=150.0, variant="rigid"), "variant"), (dict(L_a=200.0, L_b=150.0, x0=[1.0, 2.0]), "x0"),
])
def test_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        paper_forward_kinematics(**{"L_d": L_D, **kwargs})


@pytest.mark.parametrize("kwargs, name", [
    (dict(L_a=np.array([200.0, 250.0]), L_b=150.0), "L_a must be a single number"),
    (dict(L_a="200", L_b=150.0), "L_a must be a real number"), (dict(L_a=200.0, L_b=None), "L_b must be a real"),
    (dict(L_a=200.0, L_b=150.0, maxiter=2.5), "maxiter must be an integer"),
])
def test_wrong_types_are_refused(kwargs, name):
    with pytest.raises(TypeError, match=name):
        paper_forward_kinematics(**{"L_d": L_D, **kwargs})


def test_tip_slope_closure_only_closes_as_the_force_vanishes():
    """With both ends normal to AB, the x-force model closes only for F -> 0: concentric arcs."""
    gaps = [tip_slope_closure(200.0, 150.0, f, L_d=L_D)["normal_gap"] for f in (1e-8, 1e-7, 1e-6)]
    assert all(g < 0 for g in gaps)
    np.testing.assert_allclose(np.array(gaps[1:]) / gaps[:-1], 10.0, rtol=2e-2)  # gap proportional to F
    closure = tip_slope_closure(200.0, 150.0, 1e-9, L_d=L_D)
    assert closure["theta"] == pytest.approx(50.0 / 210.0, rel=1e-5)  # the constant-curvature angle
    assert closure["moment_residual"] == pytest.approx(closure["theta"] * (1 / 150 + 1 / 200), rel=1e-3)


@pytest.mark.parametrize("L_a, L_b", [(200.0, 150.0), (300.0, 200.0), (400.0, 300.0), (150.0, 250.0)])
def test_tip_slope_sweep_is_the_closure_for_every_force(L_a, L_b):
    """The array version against the scalar reference, over forces where it closes and where it does not."""
    forces = np.geomspace(1e-8, 6e-5, 9)
    gap, moment = tip_slope_sweep(L_a, L_b, forces, L_d=L_D)
    reference = [tip_slope_closure(L_a, L_b, f, L_d=L_D) for f in forces]
    expected_gap = np.array([c["normal_gap"] for c in reference])
    expected_moment = L_D * np.array([c["moment_residual"] for c in reference])
    np.testing.assert_array_equal(np.isnan(gap), np.isnan(expected_gap))
    np.testing.assert_allclose(gap, expected_gap, rtol=0, atol=1e-9)  # mm
    np.testing.assert_allclose(moment, expected_moment, rtol=0, atol=1e-11)


def test_tip_slope_sweep_refuses_bad_forces():
    with pytest.raises(ValueError, match="forces"):
        tip_slope_sweep(200.0, 150.0, [1e-6, 0.0], L_d=L_D)
    with pytest.raises(ValueError, match="no bend"):
        tip_slope_sweep(200.0, 200.0, [1e-6], L_d=L_D)


@pytest.mark.parametrize("side", [-1, 1])
def test_eq4_state_is_the_public_functions_bit_for_bit(side):
    """The fast evaluation inside the SLSQP loop gives exactly what the public functions give."""
    rng = np.random.default_rng(7)
    points = [(F, 0.3, 0.4, 1.08, -0.94), (F, 0.9, 0.7, 1.3, 0.5), (F, 0.5, 0.5, 1.2, 1.5), (F, 0.5, 0.5, 0.9, -0.5),
              (F, 0.5, 1.2, 1.2, -0.5), (-F, 0.5, 0.5, 1.2, -0.5)]  # both branches of lambda_2, outside the domains
    points += [(F * np.exp(rng.uniform(-2, 2)), *rng.uniform(0, 1.5, 2), 1 + rng.exponential(0.2), rng.uniform(-1, 3))
               for _ in range(40)]
    for f, th1, th2, lam1, lam2 in points:
        A, B, beta, k1, k2, length_1, length_2 = paper_model.eq4_state(f, th1, th2, lam1, lam2, L_D, side)
        A_ref, B_ref = end_points.unchecked(f, th1, th2, lam1, lam2, L_d=L_D, side=side)
        with np.errstate(invalid="ignore"):
            expected = [*A_ref, *B_ref, platform_pose(A_ref, B_ref)[2], end_curvature.unchecked(f, lam1, th1, 1),
                        end_curvature.unchecked(f, lam2, th2, 2), panel1_length.unchecked(f, lam1, th1),
                        panel2_length.unchecked(f, lam2, th2)]
        got = [*A, *B, beta, k1, k2, length_1, length_2]
        np.testing.assert_array_equal(np.array(got, dtype=float), np.array(expected, dtype=float))


def test_end_points_sides():
    A, B = end_points(1e-5, 0.2, 0.2, 1.08, -0.94, L_d=210.0, side=-1)
    A2, B2 = end_points(1e-5, 0.2, 0.2, 1.08, -0.94, L_d=210.0, side=1)
    np.testing.assert_allclose([B2[0], B2[1]], [A[0], -210.0 - A[1]])
    np.testing.assert_allclose([A2[0], A2[1]], [B[0], -210.0 - B[1]])
    with pytest.raises(ValueError, match="side"):
        end_points(1e-5, 0.2, 0.2, 1.08, -0.94, L_d=210.0, side=0)


# --- the printed forms, read faithfully, against quadrature ------------------------------------------------------

@pytest.mark.parametrize("n, phi, m", [(0.3, 0.4, 0.2), (0.9, 1.2, 0.9), (-0.5, 1.0, 0.5), (0.8, np.pi / 2, 0.6)])
def test_ellippi_is_the_third_kind(n, phi, m):
    direct = quad(lambda t: 1 / ((1 - n * np.sin(t) ** 2) * np.sqrt(1 - m * np.sin(t) ** 2)), 0, phi,
                  epsabs=1e-14, epsrel=1e-13)[0]
    np.testing.assert_allclose(paper_printed.ellippi(n, phi, m), direct, rtol=1e-11)
    assert np.isnan(paper_printed.ellippi(2.0, 1.2, 0.5))  # 1 - n sin^2 phi < 0: outside its domain


@pytest.mark.parametrize("lam, printed, integral", [(1.3, -92.4876, 196.8580), (2.0, -151.0576, 117.7040)])
def test_eq5_printed_term_misses_lambda_F(lam, printed, integral):
    theta = 0.9
    x = first_forms(lam, theta, +1)[1]
    np.testing.assert_allclose(x, integral, atol=5e-5)
    np.testing.assert_allclose(paper_printed.eq5_printed_x(F, lam, theta), printed, atol=5e-5)
    np.testing.assert_allclose(paper_printed.eq5_corrected_x(F, lam, theta), x, rtol=1e-10)
    C = np.sqrt(2 / (F * (lam + 1)))
    phi = np.arcsin(np.sqrt((lam + 1) * (1 - np.cos(theta)) / (2 * (lam - np.cos(theta)))))
    missing = C * lam * quad(lambda t: 1 / np.sqrt(1 - 2 / (1 + lam) * np.sin(t) ** 2), 0, phi)[0]
    np.testing.assert_allclose(paper_printed.eq5_printed_x(F, lam, theta) + missing, x, rtol=1e-9)


def test_eq3_second_form_inside_its_printed_domain():
    lam, theta = 0.5, 0.9
    np.testing.assert_allclose(paper_printed.eq3_printed_length(F, lam, theta), 119.2134, atol=5e-5)
    np.testing.assert_allclose(first_forms(lam, theta, -1)[0], 121.8929, atol=5e-5)
    np.testing.assert_allclose(panel2_length(F, lam, theta), first_forms(lam, theta, -1)[0], rtol=1e-9)


@pytest.mark.parametrize("lam, ratio", [(0.5, 1.493570), (-0.5, 1.722566)])
def test_eq6_second_branch_read_literally(lam, ratio):
    theta = 0.9
    x = first_forms(lam, theta, -1)[1]
    np.testing.assert_allclose(paper_printed.eq6_printed_x_branch2_literal(F, lam, theta) / x, ratio, atol=1e-6)
    np.testing.assert_allclose(paper_printed.eq6_printed_x_branch2(F, lam, theta) / x, np.sqrt(2), rtol=1e-9)


def test_printed_forms_table():
    forms = paper_printed.printed_forms(L_d=L_D)
    assert forms["corrected = quadrature"][forms["quadrature (mm)"].notna()].all()
    eq2 = forms[forms.equation == paper_printed.EQ2_SECOND_FORM].set_index("lambda")
    assert eq2.loc[0.5, "in printed domain"] and np.isnan(eq2.loc[0.5, "quadrature (mm)"])
    np.testing.assert_allclose(eq2.loc[0.5, "printed modulus"], np.sqrt(2 / 1.5))
    assert not eq2.loc[1.3, "in printed domain"] and eq2.loc[1.3, "printed = quadrature"]
    eq6 = forms[forms.equation == paper_printed.EQ6_SECOND_BRANCH].set_index("lambda")
    assert not eq6["in printed domain"].any()
    np.testing.assert_allclose(eq6["printed θ bound (rad)"], np.arcsin(-eq6.index.to_numpy()))
    np.testing.assert_allclose(eq6["first-form θ bound (rad)"], np.arccos(-eq6.index.to_numpy()))
    gap = forms[forms.equation == paper_printed.EQ7_EQ8].iloc[0]
    np.testing.assert_allclose([gap["printed (mm)"], gap["quadrature (mm)"]], [410.584, 183.924], atol=1e-3)
    assert gap["in printed domain"]
    eq5 = forms[forms.equation == paper_printed.EQ5].iloc[0]
    assert eq5["reading"] != paper_printed.LITERAL and eq5["in printed domain"]


def test_eq4_as_printed_leaves_a_family():
    family = paper_printed.eq4_family(300.0, 200.0, L_d=L_D)
    assert (family.residual < 1e-12).all()
    np.testing.assert_allclose(family.x_M, [248.98, 247.48, 245.10, 241.88], atol=0.006)
    np.testing.assert_allclose(family.z_M, [-122.58, -135.30, -147.87, -160.17], atol=0.006)
    np.testing.assert_allclose(family.slope_difference_deg.abs(), [7.87, 4.25, 0.19, 4.35], atol=0.006)
    assert (family.lambda_1 > 1).all() and (family.lambda_2 > -1).all()  # inside Eqs 2-8's domains
    for row in family.itertuples():  # each member meets the lengths, checked by quadrature
        f = row.F_Ld2_per_EI / L_D**2
        assert first_forms_f(f, row.lambda_1, np.radians(row.theta_B_deg), +1) == pytest.approx(200.0, abs=1e-6)
        assert first_forms_f(f, row.lambda_2, np.radians(row.theta_A_deg), -1) == pytest.approx(300.0, abs=1e-6)


def test_eq4_printed_sign_is_met_without_a_force():
    pose = paper_printed.eq4_printed_sign_zero_force(300.0, 200.0, L_d=L_D)
    np.testing.assert_allclose([pose["x_M"], pose["z_M"], pose["beta_deg"]], [247.31, -136.06, 27.54], atol=0.006)
    np.testing.assert_allclose(pose["theta_A_deg"] - pose["theta_B_deg"], 5.51, atol=0.006)
    np.testing.assert_allclose(pose["AB"], L_D, rtol=1e-12)
    np.testing.assert_allclose(pose["kappa"], 0.000961, atol=5e-7)
    with pytest.raises(ValueError, match="equal arcs"):
        paper_printed.eq4_printed_sign_zero_force(200.0, 200.0, L_d=L_D)
