"""forward_kinematics: the two-panel equilibrium against independent solutions and its own invariants."""

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.equilibrium.forward import DEFAULT_NODES, ForwardResult
from flexpanel.studies.validation import convergence_study

L_D = PAPER_L_D


def equilibrium_by_solve_bvp(L_a, L_b, L_d):
    """The same mechanics written as one 8-state BVP with 3 unknown parameters for scipy's
    solve_bvp: an independent discretisation (collocation with mesh refinement).
    Returns x_M, z_M, beta and the force (p_x, p_z) per unit EI."""

    def rhs(t, y, p):
        beta, p_x, p_z = p
        phi_a, k_a, _, _, phi_b, k_b, _, _ = y
        return np.vstack([
            L_a * k_a, L_a * (p_x * np.sin(phi_a) - p_z * np.cos(phi_a)), L_a * np.cos(phi_a), L_a * np.sin(phi_a),
            L_b * k_b, L_b * (-p_x * np.sin(phi_b) + p_z * np.cos(phi_b)), L_b * np.cos(phi_b), L_b * np.sin(phi_b),
        ])

    def bc(ya, yb, p):
        beta, p_x, p_z = p
        return np.array([
            ya[0], ya[2], ya[3], ya[4], ya[6], ya[7] + L_d,       # clamped at C and D
            yb[0] + beta, yb[4] + beta,                           # ends perpendicular to AB
            yb[2] - yb[6] - L_d * np.sin(beta), yb[3] - yb[7] - L_d * np.cos(beta),
            yb[1] + yb[5] + L_d * (np.sin(beta) * p_z - np.cos(beta) * p_x),
        ])

    t = np.linspace(0, 1, 41)
    theta = (L_a - L_b) / L_d
    y = np.zeros((8, t.size))
    y[0], y[1], y[2] = -theta * t, -theta / L_a, L_a * t
    y[4], y[5], y[6], y[7] = -theta * t, -theta / L_b, L_b * t, -L_d
    sol = solve_bvp(rhs, bc, t, y, p=[theta, 0.0, 0.0], tol=1e-8, max_nodes=20000)
    assert sol.success, sol.message
    A, B = sol.y[2:4, -1], sol.y[6:8, -1]
    return (A[0] + B[0]) / 2, (A[1] + B[1]) / 2, np.arctan2(A[0] - B[0], A[1] - B[1]), sol.p[1:]


@pytest.mark.parametrize("L_a, L_b", [(250.0, 200.0), (400.0, 150.0), (350.0, 300.0), (180.0, 320.0)])
def test_against_an_independent_bvp_solution(L_a, L_b):
    r = forward_kinematics(L_a, L_b, L_d=L_D)
    x_M, z_M, beta, force = equilibrium_by_solve_bvp(L_a, L_b, L_D)
    assert r.success
    # solve_bvp's own tolerance (1e-8 on its residuals) sets the agreement.
    assert abs(r.x_M - x_M) < 1e-7 and abs(r.z_M - z_M) < 1e-7      # mm
    assert abs(r.beta - beta) < 1e-9
    np.testing.assert_allclose(r.force, force, rtol=1e-7, atol=0)


def test_equal_lengths_give_the_straight_pose():
    r = forward_kinematics([150.0, 275.0, 400.0], [150.0, 275.0, 400.0], L_d=L_D)
    assert r.success.all()
    np.testing.assert_allclose(r.x_M, [150.0, 275.0, 400.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.z_M, -L_D / 2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.beta, 0.0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.force, 0.0, rtol=0, atol=1e-18)


def test_mirror_symmetry():
    t1 = load_table1()
    r = forward_kinematics(t1.L_a, t1.L_b, L_d=L_D)
    mirrored = forward_kinematics(t1.L_b, t1.L_a, L_d=L_D)
    np.testing.assert_allclose(mirrored.x_M, r.x_M, rtol=0, atol=1e-10)
    np.testing.assert_allclose(mirrored.z_M, -L_D - r.z_M, rtol=0, atol=1e-10)
    np.testing.assert_allclose(mirrored.beta, -r.beta, rtol=0, atol=1e-13)


def test_signs_follow_table1():
    """L_a > L_b bends toward -Z with beta > 0 (Table 1)."""
    t1 = load_table1()
    r = forward_kinematics(t1.L_a.to_numpy(), t1.L_b.to_numpy(), L_d=L_D)
    assert r.success.all()
    assert (r.beta > 0).all() and (r.z_M < -L_D / 2).all()
    np.testing.assert_array_equal(np.sign(r.beta), np.sign(np.radians(t1.beta_deg)))


def test_equilibrium_and_geometry_hold_in_the_outputs():
    r = forward_kinematics(np.array([300.0, 400.0]), np.array([200.0, 150.0]), L_d=L_D, shapes=True)
    AB = r.A - r.B
    np.testing.assert_allclose(np.hypot(AB[:, 0], AB[:, 1]), L_D, rtol=0, atol=1e-10)
    np.testing.assert_allclose(np.arctan2(AB[:, 0], AB[:, 1]), r.beta, atol=1e-13)       # Eq 10
    np.testing.assert_allclose((r.A + r.B) / 2, np.stack([r.x_M, r.z_M], -1), atol=1e-12)  # Eq 9
    # Ends perpendicular to AB: tip angles -beta.
    np.testing.assert_allclose(r.shape_A.phi[:, -1], -r.beta, atol=1e-13)
    np.testing.assert_allclose(r.shape_B.phi[:, -1], -r.beta, atol=1e-13)
    # Platform moments balance: m_A + m_B + (A - B) x p = 0 (per unit EI).
    cross = AB[:, 0] * r.force[:, 1] - AB[:, 1] * r.force[:, 0]
    np.testing.assert_allclose(r.moment_A + r.moment_B + cross, 0.0, atol=1e-14)
    # The curves start at the rollers C, D horizontally and end at A, B, with their lengths.
    for shape, base, tip, length in ((r.shape_A, 0.0, r.A, [300.0, 400.0]), (r.shape_B, -L_D, r.B, [200.0, 150.0])):
        np.testing.assert_allclose(shape.x[:, 0], 0.0, atol=1e-13)
        np.testing.assert_allclose(shape.z[:, 0], base, atol=1e-13)
        np.testing.assert_allclose(shape.phi[:, 0], 0.0, atol=1e-13)
        np.testing.assert_allclose(np.stack([shape.x[:, -1], shape.z[:, -1]], -1), tip, atol=1e-10)
        polyline = np.hypot(np.diff(shape.x), np.diff(shape.z)).sum(axis=1)
        np.testing.assert_allclose(polyline, length, rtol=1e-4)    # chords of 100 segments
        np.testing.assert_allclose(shape.s[:, -1], length)


def test_scale_invariance():
    """EI cancels and there is no other length scale: scaling all lengths scales the pose."""
    r = forward_kinematics(350.0, 250.0, L_d=210.0)
    scaled = forward_kinematics(3.5, 2.5, L_d=2.1)
    np.testing.assert_allclose([scaled.x_M, scaled.z_M], [r.x_M / 100, r.z_M / 100], rtol=1e-12)
    assert abs(scaled.beta - r.beta) < 1e-13
    np.testing.assert_allclose(scaled.force, r.force * 100**2, rtol=1e-10)


def test_convergence_with_the_number_of_nodes():
    t1 = load_table1()
    study = convergence_study(t1.L_a.to_numpy(), t1.L_b.to_numpy(), L_d=L_D,
                              node_counts=(7, 9, 11, 13, 15, 17, 19, DEFAULT_NODES))
    errors = study.pose_error_mm.to_numpy()
    # Spectral (geometric) convergence: each two more nodes gain at least a factor 5.
    assert all(b < a / 5 for a, b in zip(errors[:-2], errors[1:-1])), errors
    assert errors[-1] < 1e-10                                    # mm, with the default
    cantilever = study.cantilever_error_mm.to_numpy()
    assert cantilever[0] > 1e3 * cantilever[-1] and cantilever[-1] < 1e-9  # against Bisshopp-Drucker


def test_batch_equals_single_solves_and_broadcasts():
    L_a = np.array([[200.0, 260.0, 330.0], [380.0, 400.0, 150.0]])
    L_b = np.array([150.0, 210.0, 300.0])
    batch = forward_kinematics(L_a, L_b, L_d=L_D)
    assert batch.x_M.shape == (2, 3) and batch.force.shape == (2, 3, 2) and batch.A.shape == (2, 3, 2)
    for i in range(2):
        for j in range(3):
            single = forward_kinematics(L_a[i, j], L_b[j], L_d=L_D)
            assert single.x_M == pytest.approx(batch.x_M[i, j], abs=1e-11)
            assert single.z_M == pytest.approx(batch.z_M[i, j], abs=1e-11)
            assert single.beta == pytest.approx(batch.beta[i, j], abs=1e-13)


def test_scalar_input_gives_scalars():
    r = forward_kinematics(300.0, 250.0, L_d=L_D)
    assert np.ndim(r.x_M) == 0 and np.ndim(r.success) == 0 and np.ndim(r.nit) == 0
    assert isinstance(r.message, str) and r.force.shape == (2,) and r.A.shape == (2,)
    assert r.shape_A is None


def test_warm_start_reaches_the_same_solution_in_fewer_iterations():
    previous = forward_kinematics(300.0, 200.0, L_d=L_D)
    cold = forward_kinematics(300.1, 200.0, L_d=L_D)
    warm = forward_kinematics(300.1, 200.0, L_d=L_D, initial=previous)
    assert cold.success and warm.success
    assert warm.nit < cold.nit
    assert abs(warm.x_M - cold.x_M) < 1e-10 and abs(warm.z_M - cold.z_M) < 1e-10
    assert abs(warm.beta - cold.beta) < 1e-13
    # A warm start from a result with another number of nodes is interpolated.
    other = forward_kinematics(300.1, 200.0, L_d=L_D, initial=forward_kinematics(300.0, 200.0, L_d=L_D, n_nodes=15))
    assert abs(other.x_M - cold.x_M) < 1e-10


def test_warm_starts_along_a_path_predict_to_first_order():
    """A warm-started result carries the solution's derivative with respect to the lengths;
    the next warm start extrapolates with it (predictor) and needs fewer iterations still."""
    first = forward_kinematics(300.0, 200.0, L_d=L_D)
    second = forward_kinematics(301.5, 200.5, L_d=L_D, initial=first)       # plain warm start
    third = forward_kinematics(303.0, 201.0, L_d=L_D, initial=second)       # with the predictor
    # A cold result records its lengths but no derivative (nan): the first warm start has no predictor.
    assert np.isnan(first.continuation[2]).all() and np.isfinite(second.continuation[2]).all()
    assert third.nit < second.nit
    cold = forward_kinematics(303.0, 201.0, L_d=L_D)
    assert abs(third.x_M - cold.x_M) < 1e-10 and abs(third.z_M - cold.z_M) < 1e-10
    assert abs(third.beta - cold.beta) < 1e-13
    # The derivative is that of the solution: compare with a central difference of cold solves.
    step = 1e-3
    plus = forward_kinematics(301.5 + step, 200.5, L_d=L_D)
    minus = forward_kinematics(301.5 - step, 200.5, L_d=L_D)
    d_beta = second.continuation[3][0, 0] / L_D                                # d beta / d L_a
    assert abs(d_beta - (plus.beta - minus.beta) / (2 * step)) < 1e-8
    # Big jumps or another L_d skip the predictor and still converge to the right pose.
    for L_a, L_b, L_d in ((380.0, 160.0, L_D), (303.0, 201.0, 200.0)):
        jumped = forward_kinematics(L_a, L_b, L_d=L_d, initial=second)
        assert jumped.success
        assert abs(jumped.beta - forward_kinematics(L_a, L_b, L_d=L_d).beta) < 1e-13


def test_failure_is_reported_not_hidden():
    # L_a = 15 L_b, far outside the paper. The raw Newton iteration from the constant-curvature
    # start (branch="nearest") diverges there, and says so; the default continues to such poses from
    # the verified region (tests/equilibrium/test_branches.py).
    far = forward_kinematics(1500.0, 100.0, L_d=L_D, branch="nearest")
    assert not far.success and far.status == 2 and not far.converged
    assert np.isnan([far.x_M, far.z_M, far.beta]).all() and np.isnan(far.force).all()
    assert "diverged" in far.message
    # The default reaches the primary branch there by continuation, and says so.
    primary = forward_kinematics(1500.0, 100.0, L_d=L_D)
    assert primary.success and primary.continuation_steps == 10 and abs(np.degrees(primary.beta) - 64.38) < 0.01
    # Out of iterations is reported too.
    short = forward_kinematics(400.0, 150.0, L_d=L_D, max_iter=1)
    assert not short.success and short.status == 1 and "maximum number" in short.message
    assert np.isnan(short.x_M)


def test_a_batch_with_failures_returns_the_others():
    L_a = np.array([250.0, 1500.0, 400.0, 3000.0])
    L_b = np.array([200.0, 100.0, 150.0, 100.0])
    r = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")       # the raw cold solves fail at 1 and 3
    np.testing.assert_array_equal(r.success, [True, False, True, False])
    assert r.message.startswith("2 of 4 poses failed")
    for i in (0, 2):
        single = forward_kinematics(L_a[i], L_b[i], L_d=L_D)
        assert single.x_M == pytest.approx(r.x_M[i], abs=1e-11) and single.beta == pytest.approx(r.beta[i], abs=1e-13)
    assert np.isnan(r.x_M[[1, 3]]).all()
    # Warm-starting from a result with failures: the failed poses start cold.
    again = forward_kinematics(L_a, L_b, L_d=L_D, initial=r, branch="nearest")
    np.testing.assert_array_equal(again.success, r.success)
    # ... and with the default branch they are cold poses of the primary branch: (1500, 100) is
    # reached by continuation, (3000, 100) too, but there the longer panel crosses itself
    # (status 5): converged, its pose kept, not a success.
    primary = forward_kinematics(L_a, L_b, L_d=L_D, initial=r)
    np.testing.assert_array_equal(primary.status, [0, 0, 0, 5])
    np.testing.assert_array_equal(primary.converged, [True] * 4)
    assert np.isfinite(primary.x_M).all() and primary.self_contact.tolist() == [False, False, False, True]


@pytest.mark.parametrize("name", ["L_a", "L_b", "L_d"])
@pytest.mark.parametrize("bad", [0.0, -20.0, np.nan, np.inf, "long", None, True])
def test_bad_lengths_are_refused_by_name(name, bad):
    args = {"L_a": 300.0, "L_b": 200.0, "L_d": L_D}
    args[name] = bad
    error = TypeError if bad is None or isinstance(bad, (str, bool)) else ValueError
    with pytest.raises(error, match=rf"{name}.*{bad!s}" if error is ValueError else name):
        forward_kinematics(args["L_a"], args["L_b"], L_d=args["L_d"])


def test_bad_entry_in_an_array_is_named_with_its_index():
    with pytest.raises(ValueError, match=r"L_b\[2\] = -5"):
        forward_kinematics([300.0, 300.0, 300.0], [200.0, 250.0, -5.0], L_d=L_D)


def test_bad_options_are_refused():
    with pytest.raises(ValueError, match="n_nodes"):
        forward_kinematics(300.0, 200.0, L_d=L_D, n_nodes=2)
    with pytest.raises(ValueError, match="tol"):
        forward_kinematics(300.0, 200.0, L_d=L_D, tol=0.0)
    # Above the residual check's 1e-8, Newton stops where that check fails: refused, not "not converged".
    with pytest.raises(ValueError, match=r"tol must be <= 1e-08"):
        forward_kinematics(300.0, 200.0, L_d=L_D, tol=1e-2)
    assert forward_kinematics(np.array([300.0, 200.0]), 150.0, L_d=L_D, tol=1e-8).success.all()
    with pytest.raises(ValueError, match="max_iter"):
        forward_kinematics(300.0, 200.0, L_d=L_D, max_iter=0)
    with pytest.raises(ValueError, match="initial"):
        forward_kinematics(300.0, 200.0, L_d=L_D, initial={"beta": 0.1})
    pair = forward_kinematics([300.0, 310.0], 200.0, L_d=L_D)
    with pytest.raises(ValueError, match="initial"):
        forward_kinematics([300.0, 310.0, 320.0], 200.0, L_d=L_D, initial=pair)
    assert isinstance(pair, ForwardResult)


@pytest.mark.parametrize("options", [{}, {"jacobian": True, "shapes": True}, {"check": "always", "branch": "nearest"}])
def test_empty_inputs_give_empty_results(options):
    """As the closed form does: no pose in, arrays of no pose out (a warm start from them too)."""
    empty = forward_kinematics(np.ones((0, 3)), np.ones((0, 3)), L_d=L_D, **options)
    assert empty.x_M.shape == empty.success.shape == (0, 3) and empty.phi_nodes.shape == (0, 3, 2, 21)
    if options.get("jacobian"):
        assert empty.jacobian.shape == (0, 3, 3, 2) and empty.shape_A.x.shape == (0, 3, 101)
    again = forward_kinematics(np.ones((0, 3)), np.ones((0, 3)), L_d=L_D, initial=empty)
    assert again.beta.shape == (0, 3)


@pytest.mark.parametrize("L_d", [1e-100, 1e100, 1e-300, 1e308])
def test_far_scales_are_finite_or_refused_by_name(L_d):
    """The model is scale-free, its outputs in mm, 1/mm and 1/mm^2 are not: within L_D_RANGE every output of
    a success is finite and nonzero where it should be (the midpoint as A/2 + B/2, the force as p / L_d / L_d);
    beyond it L_d is refused by name, never a success with inf or 0."""
    lengths = (1.0 * L_d, 0.9 * L_d)
    if not 1e-100 <= L_d <= 1e100:
        with pytest.raises(ValueError, match=r"L_d = .* mm is outside \[1e-100, 1e\+100\] mm"):
            forward_kinematics(*lengths, L_d=L_d)
        with pytest.raises(ValueError, match=r"L_d = .* mm is outside"):
            forward_kinematics(np.array(lengths), 0.9 * L_d, L_d=np.array(L_d))
        with pytest.raises(ValueError, match=r"L_d = .* mm is outside"):
            inverse_kinematics_numerical(0.5 * L_d, -0.5 * L_d, 0.1, L_d=L_d)
        return
    with np.errstate(all="raise"):
        r = forward_kinematics(*lengths, L_d=L_d, jacobian=True)
    reference = forward_kinematics(1.0 * 210.0, 0.9 * 210.0, L_d=210.0)
    assert r.success
    for name, power in (("x_M", 1), ("z_M", 1), ("A", 1), ("B", 1), ("force", -2), ("moment_A", -1)):
        np.testing.assert_allclose(np.asarray(getattr(r, name)) / L_d ** power,
                                   np.asarray(getattr(reference, name)) / 210.0 ** power, rtol=1e-9)
    assert abs(r.beta - reference.beta) < 1e-12



def test_a_warm_start_that_fails_falls_back_to_the_cold_solve():
    """From the straight pose, Newton's method diverges at (1500, 100) and (900, 150) mm (lengths far beyond the
    warm-start rule's L_d / 4); those poses are solved cold instead (continued from the verified region), the
    others of the batch stay warm."""
    straight = forward_kinematics(np.full(3, 200.0), 200.0, L_d=L_D)
    L_a, L_b = np.array([1500.0, 900.0, 210.0]), np.array([100.0, 150.0, 200.0])
    warm = forward_kinematics(L_a, L_b, L_d=L_D, initial=straight, jacobian=True)
    cold = forward_kinematics(L_a, L_b, L_d=L_D, jacobian=True)
    assert warm.success.all() and warm.primary[:2].all()
    np.testing.assert_allclose(warm.beta, cold.beta, rtol=0, atol=1e-12)
    np.testing.assert_allclose(warm.jacobian, cold.jacobian, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(warm.continuation_steps, cold.continuation_steps)
    assert (warm.nit[:2] > cold.nit[:2]).all()                                  # both attempts count
    alone = forward_kinematics(210.0, 200.0, L_d=L_D, initial=forward_kinematics(200.0, 200.0, L_d=L_D))
    assert warm.nit[2] == alone.nit and warm.beta[2] == alone.beta                 # the third stays warm
    single = forward_kinematics(1500.0, 100.0, L_d=L_D, initial=forward_kinematics(200.0, 200.0, L_d=L_D))
    assert single.success and single.message == "converged" and np.ndim(single.x_M) == 0
