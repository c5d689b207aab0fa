"""Benchmark of the inverse kinematics, run by `make bench` (prints) and `make bench-record` (records).

Medians over repeats on whatever machine runs it, wall time and CPU time side by side.
Every time per pose is also given as a multiple of one cold forward solve
(``forward_kinematics(300, 200)``) timed in the same run, and with the model evaluations it
took: both carry over to other machines, where the times in milliseconds do not. Timed:

- the closed form (flexpanel.inverse_kinematics, Eqs 18-22): throughput on a batch of
  10^6 poses (this benchmark's target: >= 50 million poses/s) and the latency of one call
  (target: <= 5 us), and of the closed form with k(beta) = k0 + k2 beta^2 (notebook 09);
- the exact numerical IK (flexpanel.inverse_kinematics_numerical: the forward model
  inverted with its exact Jacobian), one pose per call as a controller calls it:
  warm-started along a trajectory whose target moves 1 mm per pose (target: <= 0.5 ms and
  <= 1.5 forward solves per pose), full pose and position only; cold from the closed form
  on the 15 Table 1 poses (target: <= 2 ms and <= 5 forward solves); a batch of 10,000
  model poses in one call (target: >= 5,000 poses/s), and, for information, 10,000
  constant-curvature poses that the model does not reach exactly (least squares);
- the forward model (flexpanel.forward_kinematics), one cold solve: the unit of the ratios;
- plain scipy shooting (solve_ivp inside least_squares) for one forward pose: the
  yardstick of the machine (``timing.shooting``);
- the accuracy of the closed form against the numerical IK (exact for the model), in mm,
  on the 15 Table 1 poses and on the model's poses over a 10 mm grid of lengths, and the
  numerical IK's own error on model poses (deterministic).

The targets are data, ``benchmarks/targets.csv`` (with the reason for each), which notebooks
07 and 09 read too (:mod:`flexpanel.data.recorded`). Prints a table. With --record it also
writes the medians, with the date and the machine, to benchmarks/results_ik.csv, which
notebooks 07 and 09, the overview's claims and the README show (they time nothing
themselves); `make bench-record` records, rewrites the README's speed table from the file
and reruns the notebooks.

Usage: python benchmarks/bench_ik.py [--quick] [--record]   (--quick: rough, never recorded)
"""

import sys

import numpy as np

from flexpanel import PAPER_L_D, calibrate_k, forward_kinematics, inverse_kinematics
from flexpanel import inverse_kinematics_numerical, load_table1
from flexpanel.data import pose_arrays
from flexpanel.formatting import below
from flexpanel.data.recorded import BENCHMARK_TARGETS as TARGETS
from flexpanel.data.recorded import FORWARD_SOLVE_TARGETS, read_recorded
from flexpanel.backbone.ik import closed_form_k_beta
from flexpanel.backbone.k import fit_k_beta
from flexpanel.studies.realtime import closed_form_vs_numerical, midpoint_line, model_grid
from flexpanel.studies.realtime import model_trajectory, sample_poses, solve_path
from timing import BENCHMARKS_DIR, machine, median_time, result_row, shooting, with_forward_solves, write_results

RESULTS_FILE = BENCHMARKS_DIR / "results_ik.csv"


def _time_target(quantity, wall):
    """This benchmark's target for a time per pose, as text, and whether ``wall`` meets it (before the ratio)."""
    limit = TARGETS[quantity]
    text = f"<= {limit * 1e3:g} ms"
    if quantity in FORWARD_SOLVE_TARGETS:
        text += f", <= {FORWARD_SOLVE_TARGETS[quantity]:g} forward solves"
    return text, wall <= limit


def measure_timings(quick=False, L_d=PAPER_L_D):
    """Measure the closed form, the exact numerical IK, the forward model and the shooting yardstick.

    Returns
    -------
    list of dict
        One row per measurement (columns of ``benchmarks/results_ik.csv`` up to ``repeats``),
        ``forward_solves`` filled in from the forward solve timed in the same run.
    """
    table = load_table1()
    k = calibrate_k(table)
    p = pose_arrays(table)
    poses = [(float(x), float(z), float(b)) for x, z, b in zip(p.x_M, p.z_M, p.beta)]
    forward_kinematics(300.0, 200.0, L_d=L_d)  # first touch of the grids and imports
    inverse_kinematics_numerical(*poses[0], L_d=L_d)
    rows = []

    # The forward model, one cold solve: the unit of the ratios (timed again at the end; the mean is used).
    forward_repeats = 40 if quick else 400
    first = median_time(lambda: forward_kinematics(300.0, 200.0, L_d=L_d), forward_repeats)
    forward_nit = int(forward_kinematics(300.0, 200.0, L_d=L_d).nit)

    n_batch = 10**5 if quick else 10**6
    x_M, z_M, beta = sample_poses(n_batch, L_d=L_d)
    inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)  # first touch of the code and memory
    repeats = 5 if quick else 21
    wall, cpu = median_time(lambda: inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d), repeats)
    target = 1 / TARGETS["closed_form_batch"]
    rows.append(result_row("closed_form_batch", f"closed form, batch of {n_batch:,} poses", n_batch / wall,
                     n_batch / cpu if cpu > 0 else float("inf"), "poses/s", 1.0, wall / n_batch,
                     target=f">= {target:.0e} poses/s", met=n_batch / wall >= target, repeats=repeats))

    x, z, b = poses[0]
    number = 2000 if quick else 20000
    wall, cpu = median_time(lambda: inverse_kinematics(x, z, b, k=k, L_d=L_d), 5 if quick else 21, number)
    rows.append(result_row("closed_form_single", "closed form, one pose per call (Python floats)", wall, cpu, "us", 1e6,
                     wall, target=f"<= {TARGETS['closed_form_single'] * 1e6:g} us",
                     met=wall <= TARGETS["closed_form_single"], repeats=f"{5 if quick else 21} x {number}"))

    k0, k2 = fit_k_beta(p.L_a - p.L_b, p.beta)
    wall, cpu = median_time(lambda: closed_form_k_beta(x, z, b, k0=k0, k2=k2, L_d=L_d), 5 if quick else 21, number)
    rows.append(result_row("closed_form_k_beta_single", "closed form with k(beta) = k0 + k2 beta^2, one pose per call "
                           "(Python floats)", wall, cpu, "us", 1e6, wall,
                           target=f"<= {TARGETS['closed_form_k_beta_single'] * 1e6:g} us",
                           met=wall <= TARGETS["closed_form_k_beta_single"], repeats=f"{5 if quick else 21} x {number}"))

    # Warm starts along a trajectory, 1 mm per pose, one pose per call (the first, cold, pose included).
    L_a, L_b, path = model_trajectory(L_d=L_d, step=1.0)
    targets = [path.x_M.tolist(), path.z_M.tolist(), path.beta.tolist()]
    line = midpoint_line(len(L_a), step=1.0)
    repeats = 3 if quick else 15
    for quantity, label, (tx, tz, tb) in (
            ("numerical_warm", "full pose, model poses", targets),
            ("numerical_warm_position", "position only, a straight midpoint line", (*line, None))):
        solved = solve_path(tx, tz, tb, L_d=L_d)
        n = len(solved)
        wall, cpu = (t / n for t in median_time(lambda: solve_path(tx, tz, tb, L_d=L_d), repeats))
        evaluations = np.mean([r.nfev for r in solved[1:]])
        if tb is not None:
            error = max(max(abs(r.L_a - a), abs(r.L_b - b)) for r, a, b in zip(solved, L_a, L_b))
            exact = f"max |L - L_true| {below(error, 1e-9, 'mm')}"
        else:
            error = max(np.hypot(r.x_M - x, r.z_M - z) for r, x, z in zip(solved, tx, tz))
            exact = f"max position error {below(error, 1e-9, 'mm')}"
        text, met = _time_target(quantity, wall)
        rows.append(result_row(quantity, f"numerical IK, warm start along a trajectory in 1 mm steps, {label} "
                         f"({n} poses; {exact})", wall, cpu, "ms", 1e3, wall, target=text, met=met,
                         repeats=repeats, evaluations=evaluations))

    # Cold starts from the closed form: the 15 Table 1 poses (measured: the full pose is a least-squares fit).
    repeats = 3 if quick else 15
    for quantity, position_only, label in (("numerical_single", False, "full pose"),
                                           ("numerical_single_position", True, "position only")):
        times = [median_time(lambda: inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_d),
                             repeats) for x, z, b in poses]
        wall, cpu = (float(np.median(column)) for column in zip(*times))
        evaluations = np.mean([inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_d).nfev
                               for x, z, b in poses])
        text, met = _time_target(quantity, wall)
        rows.append(result_row(quantity, f"numerical IK, cold start from the closed form, one pose per call ({label}, "
                         "Table 1 poses)", wall, cpu, "ms", 1e3, wall, target=text, met=met,
                         repeats=f"15 poses x {repeats}", evaluations=evaluations))

    # A batch of 10,000 targets in one call.
    n_batch = 2_000 if quick else 10_000
    lengths = np.random.default_rng(5).uniform(150.0, 400.0, size=(2, n_batch))
    model = forward_kinematics(lengths[0], lengths[1], L_d=L_d)
    repeats = 3 if quick else 7
    solved = inverse_kinematics_numerical(model.x_M, model.z_M, model.beta, L_d=L_d)
    error = max(np.abs(solved.L_a - lengths[0]).max(), np.abs(solved.L_b - lengths[1]).max())
    wall, cpu = median_time(lambda: inverse_kinematics_numerical(model.x_M, model.z_M, model.beta, L_d=L_d), repeats)
    rows.append(result_row("numerical_batch", f"numerical IK, batch of {n_batch:,} model poses in one call, full pose "
                     f"({int(solved.success.sum()):,} converged; max |L - L_true| {below(error, 1e-9, 'mm')})",
                     n_batch / wall, n_batch / cpu, "poses/s", 1.0, wall / n_batch,
                     target=f">= {1 / TARGETS['numerical_batch']:,.0f} poses/s",
                     met=wall / n_batch <= TARGETS["numerical_batch"], repeats=repeats,
                     evaluations=solved.nit.mean()))
    x, z, b = sample_poses(n_batch, L_d=L_d)
    fitted = inverse_kinematics_numerical(x, z, b, L_d=L_d)
    wall, cpu = median_time(lambda: inverse_kinematics_numerical(x, z, b, L_d=L_d), repeats)
    rows.append(result_row("numerical_batch_measured", f"numerical IK, batch of {n_batch:,} constant-curvature poses "
                     f"(not reached exactly: least squares; {int(fitted.success.sum()):,} converged)",
                     n_batch / wall, n_batch / cpu, "poses/s", 1.0, wall / n_batch, repeats=repeats,
                     evaluations=fitted.nit.mean()))

    last = median_time(lambda: forward_kinematics(300.0, 200.0, L_d=L_d), forward_repeats)
    wall, cpu = (first[0] + last[0]) / 2, (first[1] + last[1]) / 2
    rows.append(result_row("forward_single", "forward model, one pose (cold start): the unit of forward_solves", wall,
                     cpu, "ms", 1e3, wall, repeats=f"2 x {forward_repeats}", evaluations=forward_nit))

    shooting(300.0, 200.0)
    wall, cpu = median_time(lambda: shooting(300.0, 200.0), 1 if quick else 3)
    rows.append(result_row("shooting_reference", "scipy shooting (solve_ivp in least_squares), one forward pose: "
                     "the yardstick of this machine", wall, cpu, "s", 1.0, wall, repeats=1 if quick else 3))

    return with_forward_solves(rows, rows[-2]["seconds_per_pose"], FORWARD_SOLVE_TARGETS)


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
        rows.append(result_row(quantity, f"largest |closed form - numerical IK|, {label}", gap, gap, "mm", 1.0,
                               float("nan")))
    rows.append(result_row("numerical_exactness", "largest |numerical IK - true lengths|, model grid", float(exact),
                           float(exact), "mm", 1.0, float("nan")))
    return rows


def print_table(rows, where):
    print(f"{where['date']}; {where['machine']}; {where['cpus']} CPUs; Python {where['python']}, NumPy {where['numpy']}")
    width = max(len(row["description"]) for row in rows)
    print(f"{'measurement':<{width}}  {'median wall':>12}  {'median CPU':>12}  {'unit':<7}  {'/ forward':>9}  "
          f"{'evals':>5}  {'target':<34}  met")
    for row in rows:
        ratio = row["forward_solves"]
        ratio = f"{ratio:9.3g}" if ratio == ratio else " " * 9
        evaluations = row["evaluations"]
        evaluations = f"{evaluations:5.2f}" if evaluations == evaluations else " " * 5
        print(f"{row['description']:<{width}}  {row['wall']:>12.4g}  {row['cpu']:>12.4g}  {row['unit']:<7}  {ratio}  "
              f"{evaluations}  {row['target']:<34}  {row['met']}")
    print("/ forward: wall time per pose over one cold forward solve's, same run; evals: model evaluations per pose")


def main(quick=False, record=False):
    where = machine()
    rows = measure_timings(quick=quick) + accuracy_rows()
    print_table(rows, where)
    if quick or not record:
        print(f"(not recorded: --record writes {RESULTS_FILE.relative_to(BENCHMARKS_DIR.parent)})")
        return
    path = write_results(RESULTS_FILE, rows, where)
    read_recorded(path)  # what was written reads back
    print(f"written: {path.relative_to(BENCHMARKS_DIR.parent)}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:], record="--record" in sys.argv[1:])
