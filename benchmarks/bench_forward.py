"""Benchmark of flexpanel.forward_kinematics, run by `make bench` (prints) and `make bench-record` (records).

Medians over repeats, on whatever machine runs it, wall time and CPU time side by side;
each time per pose also as a multiple of one cold solve timed in the same run, with the
Newton iterations it took (both carry over to other machines):

- one cold solve (constant-curvature start), this benchmark's target <= 2 ms;
- warm-started solves along a path of poses, per pose, target <= 0.5 ms; the path is
  sampled finely (0.1 mm of L_a per step: a 1 kHz loop moving a panel at 100 mm/s) and
  coarsely (1.5 mm per step);
- a batch of 10,000 poses in one call, poses per second, target >= 20,000 /s;
- plain scipy shooting (solve_ivp inside least_squares) for one pose: the yardstick of
  the machine (``timing.shooting``).

The targets are data, ``benchmarks/targets.csv`` (with the reason for each). With --record it
writes the medians, with the date and the machine, to benchmarks/results_forward.csv (the
README's speed table is rendered from it).

Usage: python benchmarks/bench_forward.py [--quick] [--record]   (--quick: rough, never recorded)
"""

import sys

import numpy as np

from flexpanel import PAPER_L_D, forward_kinematics
from flexpanel.data.recorded import BENCHMARK_TARGETS as TARGETS
from flexpanel.formatting import below
from flexpanel.studies.realtime import line_in_lengths
from timing import BENCHMARKS_DIR, machine, median_time, result_row, shooting, with_forward_solves, write_results

RESULTS_FILE = BENCHMARKS_DIR / "results_forward.csv"

L_D = PAPER_L_D


def cold_solve():
    result = forward_kinematics(300.0, 200.0, L_d=L_D)
    assert result.success


def path(step):
    """A straight path in (L_a, L_b) from (250, 200) to (400, 250) mm, ``step`` mm of L_a apart."""
    L_a = np.arange(250.0, 400.0 + step / 2, step)
    return L_a, line_in_lengths(L_a)


def warm_path(L_a, L_b):
    result = forward_kinematics(L_a[0], L_b[0], L_d=L_D)
    iterations = 0
    for a, b in zip(L_a[1:], L_b[1:]):
        result = forward_kinematics(a, b, L_d=L_D, initial=result)
        iterations += int(result.nit)
        assert result.success
    return iterations / (len(L_a) - 1)


def batch_poses(n=10_000, seed=5):
    """Random poses over the paper's range: 150 <= L_b <= L_a <= 400 mm (either order)."""
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(150.0, 400.0, size=(2, n))
    return lengths[0], lengths[1]


def measure(quick=False):
    """Every measurement of this benchmark, as rows of a results file."""
    scale = 0.2 if quick else 1.0
    rows = []
    forward_kinematics(300.0, 200.0, L_d=L_D)  # warm up caches (grids, imports)
    repeats = max(20, int(300 * scale))
    cold, cold_cpu = median_time(cold_solve, repeats)
    nit = int(forward_kinematics(300.0, 200.0, L_d=L_D).nit)
    rows.append(result_row("forward_cold", "one cold solve (constant-curvature start)", cold, cold_cpu, "ms", 1e3,
                           cold, target=f"<= {TARGETS['forward_cold'] * 1e3:g} ms", met=cold <= TARGETS["forward_cold"], repeats=repeats,
                           evaluations=nit))
    for quantity, step, label in (("forward_warm_fine", 0.1, "0.1 mm"), ("forward_warm_coarse", 1.5, "1.5 mm")):
        L_a, L_b = path(step)
        iterations = warm_path(L_a, L_b)
        repeats = 3 if quick else 7
        per_pose, per_pose_cpu = (t / (len(L_a) - 1) for t in median_time(lambda: warm_path(L_a, L_b), repeats))
        rows.append(result_row(quantity, f"warm starts along a path sampled every {label} of L_a, per pose",
                               per_pose, per_pose_cpu, "ms", 1e3, per_pose, target=f"<= {TARGETS[quantity] * 1e3:g} ms",
                               met=per_pose <= TARGETS[quantity], repeats=repeats, evaluations=iterations))
    L_a, L_b = batch_poses()
    result = forward_kinematics(L_a, L_b, L_d=L_D)
    repeats = 3 if quick else 7
    batch, batch_cpu = median_time(lambda: forward_kinematics(L_a, L_b, L_d=L_D), repeats)
    rows.append(result_row("forward_batch", f"a batch of {len(L_a):,} random poses in the paper's range, one call "
                           f"({int(result.success.sum()):,} converged)", len(L_a) / batch, len(L_a) / batch_cpu,
                           "poses/s", 1.0, batch / len(L_a), target=f">= {1 / TARGETS['forward_batch']:,.0f} poses/s",
                           met=batch / len(L_a) <= TARGETS["forward_batch"], repeats=repeats,
                           evaluations=result.nit.mean()))
    reference = forward_kinematics(300.0, 200.0, L_d=L_D)
    solution = shooting(300.0, 200.0)
    repeats = 1 if quick else 3
    shot, shot_cpu = median_time(lambda: shooting(300.0, 200.0), repeats)
    gap = abs(solution.x[2] - reference.beta)
    rows.append(result_row("shooting_reference", f"scipy shooting (solve_ivp in least_squares), one pose, the "
                           f"yardstick of this machine (|beta - forward model| {below(gap, 1e-9, 'rad')})", shot, shot_cpu, "s",
                           1.0, shot, repeats=repeats))
    return with_forward_solves(rows, cold)


def main(quick=False, record=False):
    where = machine()
    rows = measure(quick=quick)
    print(f"{where['date']}; {where['machine']}; {where['cpus']} CPUs; Python {where['python']}, NumPy {where['numpy']}")
    width = max(len(row["description"]) for row in rows)
    print(f"{'measurement':<{width}}  {'median wall':>12}  {'median CPU':>12}  {'unit':<7}  {'/ cold':>8}  "
          f"{'iter.':>5}  {'target':<18}  met")
    for row in rows:
        iterations = f"{row['evaluations']:5.2f}" if row["evaluations"] == row["evaluations"] else " " * 5
        print(f"{row['description']:<{width}}  {row['wall']:>12.4g}  {row['cpu']:>12.4g}  {row['unit']:<7}  "
              f"{row['forward_solves']:>8.3g}  {iterations}  {row['target']:<18}  {row['met']}")
    print("/ cold: wall time per pose over one cold solve's, same run; iter.: Newton iterations per pose")
    if quick or not record:
        print(f"(not recorded: --record writes {RESULTS_FILE.relative_to(BENCHMARKS_DIR.parent)})")
        return
    print(f"written: {write_results(RESULTS_FILE, rows, where).relative_to(BENCHMARKS_DIR.parent)}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:], record="--record" in sys.argv[1:])
