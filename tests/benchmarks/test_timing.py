"""The benchmark helpers (benchmarks/timing.py), the IK benchmark's driver (benchmarks/bench_ik.py), its targets
(benchmarks/targets.csv) and the README's speed tables (benchmarks/readme_speed.py)."""

import sys

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, inverse_kinematics
from flexpanel.data.paths import BENCHMARKS_DIR
from flexpanel.data.recorded import RESULT_COLUMNS, benchmark_targets, read_recorded, real_time_budgets
from flexpanel.studies.realtime import sample_poses

sys.path.insert(0, str(BENCHMARKS_DIR))
import readme_speed  # noqa: E402
from bench_ik import measure_timings  # noqa: E402
from timing import machine, median_time, result_row, with_forward_solves, write_results  # noqa: E402



def test_median_time_calls_and_divides():
    calls = []
    wall, cpu = median_time(lambda: calls.append(1), repeats=3, number=7)
    assert len(calls) == 21 and 0 < wall < 1e-3 and 0 <= cpu < 1e-3
    with pytest.raises(ValueError, match="repeats and number must be >= 1"):
        median_time(lambda: None, repeats=0)



def test_results_round_trip(tmp_path):
    rows = [result_row("q", "d, with a comma", 1.23456789e-7, 2.0, "s", 1.0, 1.23456789e-7, target="<= 5 us",
                       met=True, repeats=3, evaluations=2.0),
            result_row("gap", "mm", 6.0, 6.0, "mm", 1.0, float("nan"))]
    where = {"date": "2026-01-01 00:00 UTC", "machine": "m", "cpus": "2", "python": "3.11", "numpy": "2.4"}
    path = write_results(tmp_path / "r.csv", with_forward_solves(rows, 1e-7), where)
    assert path.read_text().splitlines()[1].startswith("q,\"d, with a comma\",1.23457e-07,2,s,1.23457e-07,1.23457,2,")
    table = read_recorded(path)
    assert list(table.columns) == list(RESULT_COLUMNS)
    assert table.wall.tolist() == [1.23457e-07, 6.0] and table.seconds_per_pose.iloc[0] == 1.23457e-07
    assert np.isnan(table.seconds_per_pose.iloc[1]) and np.isnan(table.forward_solves.iloc[1])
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
        "closed_form_batch", "closed_form_single", "closed_form_k_beta_single", "numerical_warm", "numerical_warm_position", "numerical_single",
        "numerical_single_position", "numerical_batch", "numerical_batch_measured", "forward_single",
        "shooting_reference"]
    for row in rows:
        assert row["wall"] > 0 and row["seconds_per_pose"] > 0 and row["met"] in ("yes", "no", "")
        assert row["forward_solves"] == pytest.approx(row["seconds_per_pose"] / rows[-2]["seconds_per_pose"])
    assert rows[0]["unit"] == "poses/s" and rows[0]["seconds_per_pose"] == pytest.approx(1 / rows[0]["wall"])
    by_name = {row["quantity"]: row for row in rows}
    # Model evaluations per pose do not depend on the machine: a warm pose along 1 mm steps takes two.
    assert by_name["numerical_warm"]["evaluations"] == pytest.approx(2.0, abs=0.5)
    assert read_recorded(write_results(tmp_path / "t.csv", rows)).shape[0] == len(rows)


def test_a_target_in_forward_solves_is_met_only_with_the_time_target():
    rows = [result_row("fast", "", 1e-4, 1e-4, "ms", 1e3, 1e-4, met=True),
            result_row("slow", "", 3e-4, 3e-4, "ms", 1e3, 3e-4, met=True),
            result_row("late", "", 9e-4, 9e-4, "ms", 1e3, 9e-4, met=False)]
    with_forward_solves(rows, 1e-4, {"fast": 1.5, "slow": 1.5, "late": 100})
    assert [row["met"] for row in rows] == ["yes", "no", "no"]


def test_the_readme_speed_tables_are_the_recorded_files():
    # The README's block is rendered from benchmarks/results_*.csv (make bench-record): no typed copy of a timing.
    assert readme_speed.block(readme_speed.README.read_text(encoding="utf-8")) == readme_speed.rendered()


def test_the_speed_tables_render_a_recorded_row():
    row = {"quantity": "q", "description": "one thing", "wall": 0.5, "cpu": 0.5, "unit": "ms",
           "seconds_per_pose": 5e-4, "forward_solves": 1.0, "evaluations": 3.0, "target": "<= 2 ms",
           "met": "yes", "repeats": "5", "date": "2026-01-01 00:00 UTC", "machine": "Linux x86_64, a CPU",
           "cpus": "2", "python": "3.11.7", "numpy": "2.4.6"}
    assert readme_speed.speed_markdown(pd.DataFrame([row])) == (
        "Recorded 2026-01-01 00:00 UTC on Linux x86_64, a CPU (2 CPUs; Python 3.11.7, NumPy 2.4.6):\n\n"
        "| measurement | median (wall) | × one forward solve | evaluations per pose | target | met |\n"
        "|---|---|---|---|---|---|\n"
        "| one thing | 0.5 ms | 1 | 3 | ≤ 2 ms | yes |")


def test_every_recorded_target_is_in_the_targets_file():
    # The text target each recorded row carries was made from benchmarks/targets.csv, and every target there says why.
    targets = benchmark_targets()
    assert targets["basis"].str.len().gt(20).all() and (targets["seconds_per_pose"] > 0).all()
    for name in ("results_ik.csv", "results_forward.csv"):
        recorded = read_recorded(BENCHMARKS_DIR / name)
        with_target = set(recorded.loc[recorded["target"] != "", "quantity"])
        assert with_target <= set(targets.index), name
    assert list(real_time_budgets()) == ["1 kHz control loop", "100 Hz control loop"]
