"""The IK over the workspace: the batched grid against single solves, symmetry, regions."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, calibrate_k, forward_kinematics, inverse_kinematics, load_table1
from flexpanel.studies.workspace import ik_error_grid, ik_on_model, ik_workspace_summary, table1_hull

TABLE1 = load_table1()
K = calibrate_k(TABLE1)
LINES = np.linspace(150.0, 400.0, 26)  # symmetric lines, 10 mm apart
GRID = ik_error_grid(LINES, LINES, k=K, L_d=PAPER_L_D)


def test_grid_converges_and_has_the_grid_shape():
    assert GRID.error_a.shape == GRID.error_b.shape == (26, 26)
    assert GRID.success.all()
    assert np.all(GRID.L_a[:, 0] == LINES) and np.all(GRID.L_b[0, :] == LINES)


@pytest.mark.parametrize("i, j", [(0, 25), (25, 0), (5, 17), (20, 3), (12, 12), (25, 24)])
def test_grid_agrees_with_single_solves(i, j):
    L_a, L_b = LINES[i], LINES[j]
    single = forward_kinematics(L_a, L_b, L_d=PAPER_L_D)  # scalar call: its own Newton run
    assert single.success
    assert GRID.x_M[i, j] == pytest.approx(single.x_M, abs=1e-9)
    assert GRID.z_M[i, j] == pytest.approx(single.z_M, abs=1e-9)
    assert GRID.beta[i, j] == pytest.approx(single.beta, abs=1e-11)
    ik_a, ik_b = inverse_kinematics(single.x_M, single.z_M, single.beta, k=K, L_d=PAPER_L_D)
    assert GRID.error_a[i, j] == pytest.approx(100 * (ik_a / L_a - 1), abs=1e-9)
    assert GRID.error_b[i, j] == pytest.approx(100 * (ik_b / L_b - 1), abs=1e-9)


def test_mirror_symmetry_on_the_grid():
    # Exchanging the panels mirrors the pose about z = -L_d/2, and the IK exchanges its answers.
    assert np.allclose(GRID.x_M, GRID.x_M.T, atol=1e-9, rtol=0)
    assert np.allclose(GRID.z_M, -PAPER_L_D - GRID.z_M.T, atol=1e-9, rtol=0)
    assert np.allclose(GRID.beta, -GRID.beta.T, atol=1e-12, rtol=0)
    assert np.allclose(GRID.error_a, GRID.error_b.T, atol=1e-9, rtol=0)


def test_straight_poses_are_inverted_exactly():
    diagonal = np.arange(26)
    assert np.abs(GRID.error_a[diagonal, diagonal]).max() < 1e-10
    assert np.abs(GRID.error_b[diagonal, diagonal]).max() < 1e-10


def test_scalar_and_bad_input():
    one = ik_on_model(300.0, 200.0, k=K, L_d=PAPER_L_D)
    assert np.ndim(one.error_a) == 0 and bool(one.success)
    assert one.error_a == pytest.approx(GRID.error_a[15, 5], abs=1e-9)
    with pytest.raises(ValueError, match="L_b"):
        ik_on_model(300.0, -1.0, k=K, L_d=PAPER_L_D)
    with pytest.raises(ValueError, match="k"):
        ik_on_model(300.0, 200.0, k=0.0, L_d=PAPER_L_D)
    with pytest.raises(ValueError, match="L_a_values"):
        ik_error_grid([[200.0]], [200.0], k=K, L_d=PAPER_L_D)
    failed = ik_on_model([300.0, 3000.0], [200.0, 100.0], k=K, L_d=PAPER_L_D)  # the second panel crosses itself
    assert failed.success.tolist() == [True, False] and np.isnan(failed.error_a[1])
    with pytest.raises(ValueError, match="failed"):
        ik_workspace_summary(failed, TABLE1, limit=2.0)


def test_table1_hull_is_the_triangle_of_the_table():
    L_a, L_b = np.meshgrid(np.arange(100.0, 451.0, 5.0), np.arange(100.0, 451.0, 5.0), indexing="ij")
    triangle = (L_b >= 150) & (L_a <= 400) & (L_a - L_b >= 50)
    assert np.array_equal(table1_hull(L_a, L_b, TABLE1), triangle)
    assert table1_hull(TABLE1.L_a, TABLE1.L_b, TABLE1).all()


def test_summary_against_direct_counts():
    summary = ik_workspace_summary(GRID, TABLE1, limit=0.5)
    a, b = np.abs(GRID.error_a), np.abs(GRID.error_b)
    whole = summary.loc["whole grid"]
    assert whole.points == 26 * 26
    assert whole.max_abs_error_a_pct == a.max() and whole.max_abs_error_b_pct == b.max()
    assert whole.fraction_both_under == pytest.approx(np.count_nonzero((a < 0.5) & (b < 0.5)) / 676)
    inside = (GRID.L_b >= 150) & (GRID.L_a <= 400) & (GRID.L_a - GRID.L_b >= 50)
    assert summary.loc["Table 1 range"].points == inside.sum()
    assert summary.loc["Table 1 range"].max_abs_error_a_pct == a[inside].max()
    # By the mirror symmetry, the mirrored range has the panels' maxima exchanged.
    mirrored = summary.loc["Table 1 range, mirrored"]
    assert mirrored.max_abs_error_a_pct == pytest.approx(summary.loc["Table 1 range"].max_abs_error_b_pct, abs=1e-9)
    with pytest.raises(ValueError, match="limit"):
        ik_workspace_summary(GRID, TABLE1, limit=0.0)
