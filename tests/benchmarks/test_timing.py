"""The benchmark helpers (benchmarks/timing.py) and the IK benchmark's driver (benchmarks/bench_ik.py)."""

import sys

import numpy as np
import pytest

from flexpanel import PAPER_L_D, inverse_kinematics
from flexpanel.data.paths import BENCHMARKS_DIR
from flexpanel.report.recorded import RESULT_COLUMNS, read_recorded
from flexpanel.studies.realtime import sample_poses

sys.path.insert(0, str(BENCHMARKS_DIR))
from bench_ik import measure_timings  # noqa: E402
from timing import machine, median_time, write_results  # noqa: E402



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
    table = read_recorded(path)
    assert list(table.columns) == list(RESULT_COLUMNS)
    assert table.wall.tolist() == [1.23457e-07, 6.0] and table.seconds_per_pose.iloc[0] == 1.23457e-07
    assert np.isnan(table.seconds_per_pose.iloc[1])
    assert (table.date == where["date"]).all() and table.met.tolist() == ["yes", ""]
    assert set(machine()) == {"date", "machine", "cpus", "python", "numpy"}
    with pytest.raises(ValueError, match="no such file"):
        read_recorded(tmp_path / "missing.csv")
    (tmp_path / "bad.csv").write_text("quantity,wall\nq,1\n")
    with pytest.raises(ValueError, match="missing column"):
        read_recorded(tmp_path / "bad.csv")



def test_sample_poses_are_seeded_and_cover_both_directions():
    first, again = sample_poses(1000, L_d=PAPER_L_D), sample_poses(1000, L_d=PAPER_L_D)
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a, b)
    x_M, z_M, beta = first
    assert (beta > 0).any() and (beta < 0).any()
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=PAPER_L_D, L_d=PAPER_L_D)  # constant curvature: exact
    assert 150.0 - 1e-9 <= min(L_a.min(), L_b.min()) and max(L_a.max(), L_b.max()) <= 400.0 + 1e-9



def test_measure_timings_rows(tmp_path):
    rows = measure_timings(quick=True)
    assert [row["quantity"] for row in rows] == [
        "closed_form_batch", "closed_form_single", "numerical_single", "numerical_single_position",
        "numerical_batch", "numerical_path", "numerical_path_coarse", "forward_single"]
    for row in rows:
        assert row["wall"] > 0 and row["seconds_per_pose"] > 0 and row["met"] in ("yes", "no", "")
    assert rows[0]["unit"] == "poses/s" and rows[0]["seconds_per_pose"] == pytest.approx(1 / rows[0]["wall"])
    assert read_recorded(write_results(tmp_path / "t.csv", rows)).shape[0] == len(rows)
