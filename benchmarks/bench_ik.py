"""Benchmark of the inverse kinematics, run by `make bench` (prints) and `make bench-record` (records).

Medians over repeats on whatever machine runs it (the recorded figures were taken on
the 2-core development machine, shared with other work: expect noise):

- the closed form (flexpanel.inverse_kinematics, Eqs 18-22): throughput on a batch of
  10^6 poses (this benchmark's target: >= 50 million poses/s) and the latency of one
  call (target: <= 5 us);
- the numerical IK (flexpanel.inverse_kinematics_numerical, the forward model inverted
  by least squares): latency per pose, full pose and position only (target: <= 10 ms),
  per pose in a batch, and along a trajectory;
- the forward model (flexpanel.forward_kinematics), one cold solve, for comparison;
- the accuracy of the closed form against the numerical IK (exact for the model), in mm,
  on the 15 Table 1 poses and on the model's poses over a 10 mm grid of lengths.

Prints a table. With --record it also writes the medians, with the date and the machine,
to benchmarks/results_ik.csv, which notebook 07 and the overview show (they time nothing
themselves): after recording, run `make reproduce` and commit the file with the
notebooks (`make bench-record` does both).

Usage: python benchmarks/bench_ik.py [--quick] [--record]   (--quick: rough, never recorded)
"""

import sys

import numpy as np

from flexpanel import PAPER_L_D, calibrate_k, forward_kinematics, inverse_kinematics
from flexpanel import inverse_kinematics_numerical, load_table1
from flexpanel.data import pose_arrays
from flexpanel.studies.realtime import BENCHMARK_TARGETS as TARGETS
from flexpanel.studies.realtime import PATH_XTOL, closed_form_vs_numerical, model_grid, model_path, sample_poses
from flexpanel.studies.realtime import solve_path
from timing import BENCHMARKS_DIR, machine, median_time, write_results


def _row(quantity, description, wall, cpu, unit, scale, seconds_per_pose, target, met, repeats):
    return {
        "quantity": quantity, "description": description, "wall": wall * scale, "cpu": cpu * scale,
        "unit": unit, "seconds_per_pose": seconds_per_pose, "target": target,
        "met": "" if met is None else ("yes" if met else "no"), "repeats": str(repeats),
    }


def measure_timings(quick=False, L_d=PAPER_L_D):
    """Measure the closed form, the numerical IK and the forward model; one dict per measurement."""
    table = load_table1()
    k = calibrate_k(table)
    p = pose_arrays(table)
    poses = [(float(x), float(z), float(b)) for x, z, b in zip(p.x_M, p.z_M, p.beta)]
    rows = []

    n_batch = 10**5 if quick else 10**6
    x_M, z_M, beta = sample_poses(n_batch, L_d=L_d)
    inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)  # first touch of the code and memory
    repeats = 5 if quick else 21
    wall, cpu = median_time(lambda: inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d), repeats)
    target = 1 / TARGETS["closed_form_batch"]  # poses/s
    rows.append(_row("closed_form_batch", f"closed form, batch of {n_batch:,} poses", n_batch / wall,
                     n_batch / cpu if cpu > 0 else float("inf"), "poses/s", 1.0, wall / n_batch,
                     f">= {target:.0e} poses/s", n_batch / wall >= target, repeats))

    x, z, b = poses[0]
    number = 2000 if quick else 20000
    wall, cpu = median_time(lambda: inverse_kinematics(x, z, b, k=k, L_d=L_d), 5 if quick else 21, number)
    target = TARGETS["closed_form_single"]
    rows.append(_row("closed_form_single", "closed form, one pose per call (Python floats)", wall, cpu, "us", 1e6,
                     wall, f"<= {target * 1e6:.0f} us", wall <= target, f"{5 if quick else 21} x {number}"))

    target = TARGETS["numerical_single"]
    repeats = 1 if quick else 5
    for position_only, label in ((False, "full pose"), (True, "position only")):
        times = [median_time(lambda: inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_d),
                             repeats) for x, z, b in poses]
        wall, cpu = (float(np.median(column)) for column in zip(*times))
        quantity = "numerical_single_position" if position_only else "numerical_single"
        rows.append(_row(quantity, f"numerical IK, one pose per call ({label}, Table 1 poses)", wall, cpu, "ms",
                         1e3, wall, f"<= {target * 1e3:.0f} ms", wall <= target, f"15 poses x {repeats}"))

    targets = [np.array(column) for column in zip(*poses)]
    wall, cpu = median_time(lambda: inverse_kinematics_numerical(*targets, L_d=L_d), repeats)
    rows.append(_row("numerical_batch", "numerical IK, the 15 Table 1 poses in one call, per pose (full pose)",
                     wall / 15, cpu / 15, "ms", 1e3, wall / 15, "", None, repeats))

    _, _, on_path = model_path(L_d=L_d)
    path = (on_path.x_M, on_path.z_M, on_path.beta)
    repeats = 1 if quick else 3
    n_path = len(path[0])
    for quantity, xtol in (("numerical_path", 1e-9), ("numerical_path_coarse", PATH_XTOL)):
        wall, cpu = median_time(lambda: solve_path(*path, L_d=L_d, xtol=xtol), repeats)
        rows.append(_row(quantity, f"numerical IK along a path ({n_path} poses 0.1 mm apart), warm-started, "
                         f"xtol = {xtol:.0e} mm, per pose", wall / n_path, cpu / n_path, "ms", 1e3, wall / n_path,
                         f"<= {target * 1e3:.0f} ms", wall / n_path <= target, repeats))

    forward_kinematics(300.0, 200.0, L_d=L_d)
    wall, cpu = median_time(lambda: forward_kinematics(300.0, 200.0, L_d=L_d), 20 if quick else 200)
    rows.append(_row("forward_single", "forward model, one pose (cold start), for comparison", wall, cpu, "ms",
                     1e3, wall, "", None, 20 if quick else 200))
    return rows


def accuracy_rows(L_d=PAPER_L_D):
    """Largest |closed form - numerical IK| (mm) on Table 1 and on the model grid; deterministic."""
    table = load_table1()
    k = calibrate_k(table)
    p = pose_arrays(table)
    on_table1 = closed_form_vs_numerical(p.x_M, p.z_M, p.beta, k=k, L_d=L_d)
    L_a, L_b, forward = model_grid(L_d=L_d)
    on_grid = closed_form_vs_numerical(forward.x_M.ravel(), forward.z_M.ravel(), forward.beta.ravel(), k=k, L_d=L_d)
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
    print(f"{'measurement':<{width}}  {'median wall':>14}  {'median CPU':>14}  {'unit':<8}  {'target':<17}  met")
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
