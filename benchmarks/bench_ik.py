"""Benchmark of the inverse kinematics (issue 6, "Real-time figures"), run by `make bench`.

Medians over repeats on whatever machine runs it (the recorded figures were taken on
the 2-core development machine, shared with other work: expect noise):

- the closed form (flexpanel.inverse_kinematics, Eqs 18-22): throughput on a batch of
  10^6 poses (goal >= 50 million poses/s) and the latency of one call (goal <= 5 us);
- the numerical IK (flexpanel.inverse_kinematics_numerical, the forward model inverted
  by least squares): latency per pose, full pose and position only (goal <= 10 ms), and
  per pose in a batch;
- the forward model (flexpanel.forward_kinematics), one cold solve, for comparison;
- the accuracy of the closed form against the numerical IK (exact for the model), in mm,
  on the 15 Table 1 poses and on the model's poses over a 10 mm grid of lengths.

Prints a table. With --record it also writes the medians, with the date and the machine,
to benchmarks/results_ik.csv, which notebook 07 and the overview show (they time nothing
themselves unless FLEXPANEL_LIVE_TIMING=1): after recording, run `make reproduce` and
commit the file with the notebooks (`make bench-record` does both runs).

Usage: python benchmarks/bench_ik.py [--quick] [--record]   (--quick: rough, never recorded)
"""

import sys

import numpy as np

from flexpanel import load_table1
from flexpanel.realtime import closed_form_vs_numerical, measure_timings, model_grid, table1_k
from flexpanel.timing import BENCHMARKS_DIR, machine, write_results


def accuracy_rows():
    """Largest |closed form - numerical IK| (mm) on Table 1 and on the model grid; deterministic."""
    k = table1_k()
    table = load_table1()
    on_table1 = closed_form_vs_numerical(table.x_M, table.z_M, np.radians(table.beta_deg), k=k)
    L_a, L_b, forward = model_grid()
    on_grid = closed_form_vs_numerical(forward.x_M.ravel(), forward.z_M.ravel(), forward.beta.ravel(), k=k)
    exact = max(np.abs(on_grid.L_a_numerical - L_a.ravel()).max(), np.abs(on_grid.L_b_numerical - L_b.ravel()).max())
    rows = []
    for quantity, label, frame in (("gap_table1", "Table 1 poses (15)", on_table1),
                                   ("gap_grid", f"model poses, 10 mm grid ({len(on_grid)})", on_grid)):
        gap = float(np.maximum(np.abs(frame.gap_a), np.abs(frame.gap_b)).max())
        rows.append({"quantity": quantity, "description": f"largest |closed form - numerical IK|, {label}",
                     "wall": gap, "cpu": gap, "unit": "mm", "seconds_per_pose": "", "target": "", "met": "",
                     "repeats": ""})
    rows.append({"quantity": "numerical_exactness", "description": "largest |numerical IK - true lengths|, model grid",
                 "wall": float(exact), "cpu": float(exact), "unit": "mm", "seconds_per_pose": "", "target": "",
                 "met": "", "repeats": ""})
    return rows


def main(quick=False, record=False):
    where = machine()
    rows = measure_timings(quick=quick) + accuracy_rows()
    width = max(len(row["description"]) for row in rows)
    print(f"{where['date']}; {where['machine']}; {where['cpus']} CPUs; Python {where['python']}, NumPy {where['numpy']}")
    print(f"{'measurement':<{width}}  {'median wall':>14}  {'median CPU':>14}  {'unit':<8}  {'goal':<17}  met")
    for row in rows:
        print(f"{row['description']:<{width}}  {row['wall']:>14.4g}  {row['cpu']:>14.4g}  {row['unit']:<8}  "
              f"{row['target']:<17}  {row['met']}")
    if quick or not record:
        print("(not recorded: --record writes benchmarks/results_ik.csv)")
    else:
        path = write_results(BENCHMARKS_DIR / "results_ik.csv", rows, where)
        print(f"written: {path.relative_to(BENCHMARKS_DIR.parent)}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:], record="--record" in sys.argv[1:])
