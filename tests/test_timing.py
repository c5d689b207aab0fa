"""The timing helpers and the real-time measurements shared by bench_ik.py and notebook 07."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics
from flexpanel.realtime import closed_form_vs_numerical, measure_timings, model_path, sample_poses, solve_path
from flexpanel.timing import RESULT_COLUMNS, machine, median_time, read_results, write_results


def test_median_time_calls_and_divides():
    calls = []
    wall, cpu = median_time(lambda: calls.append(1), repeats=3, number=7)
    assert len(calls) == 21 and 0 < wall < 1e-3 and 0 <= cpu < 1e-3
    with pytest.raises(ValueError, match="repeats and number must be >= 1"):
        median_time(lambda: None, repeats=0)


def test_results_round_trip(tmp_path):
    rows = [{"quantity": "q", "description": "d, with a comma", "wall": 1.23456789e-7, "cpu": 2.0, "unit": "s",
             "seconds_per_pose": 1.23456789e-7, "target": "<= 5 us", "met": "yes", "repeats": "3"},
            {"quantity": "gap", "description": "mm", "wall": 6.0, "cpu": 6.0, "unit": "mm", "seconds_per_pose": "",
             "target": "", "met": "", "repeats": ""}]
    where = {"date": "2026-01-01 00:00 UTC", "machine": "m", "cpus": "2", "python": "3.11", "numpy": "2.4"}
    path = write_results(tmp_path / "r.csv", rows, where)
    assert path.read_text().splitlines()[1].startswith("q,\"d, with a comma\",1.23457e-07,2,s,1.23457e-07,")
    table = read_results(path)
    assert list(table.columns) == list(RESULT_COLUMNS)
    assert table.wall.tolist() == [1.23457e-07, 6.0] and table.seconds_per_pose.tolist() == ["1.23457e-07", ""]
    assert (table.date == where["date"]).all() and table.met.tolist() == ["yes", ""]
    assert set(machine()) == {"date", "machine", "cpus", "python", "numpy"}
    with pytest.raises(ValueError, match="no such file"):
        read_results(tmp_path / "missing.csv")
    (tmp_path / "bad.csv").write_text("quantity,wall\nq,1\n")
    with pytest.raises(ValueError, match="missing column"):
        read_results(tmp_path / "bad.csv")


def test_sample_poses_are_seeded_and_cover_both_directions():
    first, again = sample_poses(1000), sample_poses(1000)
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a, b)
    x_M, z_M, beta = first
    assert (beta > 0).any() and (beta < 0).any()
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=PAPER_L_D, L_d=PAPER_L_D)  # constant curvature: exact
    assert 150.0 - 1e-9 <= min(L_a.min(), L_b.min()) and max(L_a.max(), L_b.max()) <= 400.0 + 1e-9


def test_closed_form_vs_numerical_on_model_poses():
    L_a, L_b = np.array([200.0, 400.0, 170.0]), np.array([150.0, 150.0, 390.0])
    pose = forward_kinematics(L_a, L_b, L_d=PAPER_L_D)
    frame = closed_form_vs_numerical(pose.x_M, pose.z_M, pose.beta, k=210.0)
    np.testing.assert_allclose(frame.L_a_numerical, L_a, atol=1e-6)
    np.testing.assert_allclose(frame.L_b_numerical, L_b, atol=1e-6)
    closed_a, closed_b = inverse_kinematics(pose.x_M, pose.z_M, pose.beta, k=210.0, L_d=PAPER_L_D)
    np.testing.assert_allclose(frame.gap_a, closed_a - L_a, atol=1e-6)
    np.testing.assert_allclose(frame.gap_b, closed_b - L_b, atol=1e-6)
    assert frame.success.all() and (frame.residual < 1e-6).all()


def test_solve_path_follows_the_lengths():
    L_a, L_b, pose = model_path()
    assert L_a[1] - L_a[0] == pytest.approx(0.1) and np.all(np.diff(L_b) > 0)
    L_a, L_b, x_M, z_M, beta = (values[:20] for values in (L_a, L_b, pose.x_M, pose.z_M, pose.beta))
    results = solve_path(x_M, z_M, beta)
    np.testing.assert_allclose([r.L_a for r in results], L_a, atol=1e-6)
    np.testing.assert_allclose([r.L_b for r in results], L_b, atol=1e-6)
    assert all(r.nfev <= 3 for r in results[1:])  # warm-started from the previous pose
    coarse = solve_path(x_M, z_M, beta, xtol=1e-4)
    np.testing.assert_allclose([r.L_a for r in coarse], L_a, atol=1e-4)
    assert all(r.nfev == 1 for r in coarse[1:]) and all(r.success for r in coarse)


def test_measure_timings_rows(tmp_path):
    rows = measure_timings(quick=True)
    assert [row["quantity"] for row in rows] == [
        "closed_form_batch", "closed_form_single", "numerical_single", "numerical_single_position",
        "numerical_batch", "numerical_path", "numerical_path_coarse", "forward_single"]
    for row in rows:
        assert row["wall"] > 0 and row["seconds_per_pose"] > 0 and row["met"] in ("yes", "no", "")
    assert rows[0]["unit"] == "poses/s" and rows[0]["seconds_per_pose"] == pytest.approx(1 / rows[0]["wall"])
    assert read_results(write_results(tmp_path / "t.csv", rows)).shape[0] == len(rows)
