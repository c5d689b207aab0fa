"""Benchmark of the exact numerical IK (flexpanel.inverse_kinematics_numerical), run by `make bench`.

The IK iterates the forward model's Newton step and a Gauss-Newton step of the lengths
together, with the model's exact Jacobian (implicit-function theorem). Medians over
repeats, wall time and CPU time (time.process_time) side by side, on whatever machine
runs it; every figure is also given as a ratio to one cold forward solve timed in the
same run, which carries over to other machines:

(0) the forward model, one cold solve (forward_kinematics(300, 200), constant-curvature start);
(1) warm start along a trajectory: the target moves in 1 mm steps, each solve started
    from the previous result; per pose, target <= 0.5 ms, i.e. <= 1.5 forward solves
    (full pose on the model's poses, and position only);
(2) cold start from the closed form: the 15 Table 1 poses (measured, so the full pose is
    a least-squares fit), one pose per call; target <= 2 ms, i.e. <= 5 forward solves;
(3) a batch of 10,000 targets in one call: poses per second, target >= 5,000 /s (model
    poses over the paper's range; also measured-like ones, constant-curvature poses that
    the model does not reach exactly, for information);
(4) for scale, plain shooting (benchmarks/bench_forward.py's ``shooting``: solve_ivp in
    least_squares) for one forward pose.

Also checks, deterministically, that the timed results are exact: the largest length
error on the model's poses (mm).

Usage: python benchmarks/bench_ik_exact.py [--quick]
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.studies.realtime import sample_poses
from flexpanel.timing import machine, median_time

L_D = PAPER_L_D
TARGETS = {"warm": (0.5e-3, 1.5), "cold": (2e-3, 5.0), "batch": 5000.0}


def shooting_reference():
    """bench_forward.py's ``shooting`` (imported from its file, beside this one)."""
    path = Path(__file__).with_name("bench_forward.py")
    spec = importlib.util.spec_from_file_location("bench_forward", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.shooting


def trajectory(step=1.0):
    """Model poses along a path in lengths (from (250, 200) to (350, 233) mm), resampled so that
    the target's midpoint moves ``step`` mm from one pose to the next; and a straight midpoint
    line in 1 mm steps for the position only."""
    L_a = np.linspace(250.0, 350.0, 2001)
    L_b = 200.0 + (L_a - 250.0) / 3
    fine = forward_kinematics(L_a, L_b, L_d=L_D)
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fine.x_M), np.diff(fine.z_M)))])
    at = np.arange(0.0, travelled[-1], step)
    L_a, L_b = np.interp(at, travelled, L_a), np.interp(at, travelled, L_b)
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_D)


def follow(x_M, z_M, beta):
    """Solve pose after pose, each from the previous result (as a controller would)."""
    previous, results = None, []
    for i in range(len(x_M)):
        previous = inverse_kinematics_numerical(x_M[i], z_M[i], None if beta is None else beta[i], L_d=L_D,
                                                initial=previous)
        results.append(previous)
    return results


def main(quick=False):
    where = machine()
    print(f"{where['date']}; {where['machine']}; {where['cpus']} CPUs; Python {where['python']}, NumPy {where['numpy']}")
    rows = []
    forward_kinematics(300.0, 200.0, L_d=L_D)                      # warm up caches (grids, imports)
    inverse_kinematics_numerical(250.0, -150.0, 0.2, L_d=L_D)
    forward_repeats = 60 if quick else 400

    def forward_cold():
        return median_time(lambda: forward_kinematics(300.0, 200.0, L_d=L_D), forward_repeats)

    forward_first = forward_cold()

    # (1) Warm starts along a trajectory, 1 mm steps (Python floats, one pose per call).
    L_a, L_b, path = trajectory(1.0)
    x_M, z_M, beta = (np.asarray(v).tolist() for v in (path.x_M, path.z_M, path.beta))
    n_path = len(x_M)
    results = follow(x_M, z_M, beta)
    error = max(max(abs(r.L_a - a), abs(r.L_b - b)) for r, a, b in zip(results, L_a, L_b))
    evaluations = np.mean([r.nfev for r in results[1:]])
    repeats = 3 if quick else 15
    # Timed: the whole path, per pose (the first, cold, pose included: 1 in ~76).
    warm_full = [t / n_path for t in median_time(lambda: follow(x_M, z_M, beta), repeats)]
    line_x = (220.0 + np.arange(n_path) * 0.8).tolist()              # a straight midpoint line, 1 mm per step
    line_z = (-140.0 - np.arange(n_path) * 0.6).tolist()
    line = follow(line_x, line_z, None)
    line_error = max(np.hypot(r.x_M - x, r.z_M - z) for r, x, z in zip(line, line_x, line_z))
    warm_position = [t / n_path for t in median_time(lambda: follow(line_x, line_z, None), repeats)]
    rows.append(("warm", f"(1) warm start, trajectory in 1 mm steps, full pose ({n_path} model poses; "
                 f"{evaluations:.2f} evaluations/pose; max |L - L_true| = {error:.1e} mm)", warm_full))
    rows.append(("warm", f"(1) warm start, straight midpoint line in 1 mm steps, position only "
                 f"({n_path} poses; max position error {line_error:.1e} mm)", warm_position))

    # (2) Cold starts from the closed form: the 15 Table 1 poses, one per call.
    table = load_table1()
    poses = list(zip(table.x_M.astype(float), table.z_M.astype(float), np.radians(table.beta_deg.astype(float))))
    repeats = 5 if quick else 31
    for position_only, label in ((False, "full pose (least squares)"), (True, "position only")):
        samples = [median_time(lambda: inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_D),
                               repeats) for x, z, b in poses]
        nit = np.mean([inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_D).nit
                       for x, z, b in poses])
        cold = [float(np.median(column)) for column in zip(*samples)]
        rows.append(("cold", f"(2) cold start from the closed form, Table 1 poses, {label} "
                     f"({nit:.1f} evaluations/pose)", cold))

    # (3) A batch of 10,000 targets in one call.
    n_batch = 10_000
    lengths = np.random.default_rng(5).uniform(150.0, 400.0, size=(2, n_batch))
    model = forward_kinematics(lengths[0], lengths[1], L_d=L_D)
    result = inverse_kinematics_numerical(model.x_M, model.z_M, model.beta, L_d=L_D)
    batch_error = max(np.abs(result.L_a - lengths[0]).max(), np.abs(result.L_b - lengths[1]).max())
    repeats = 3 if quick else 7
    wall, cpu = median_time(lambda: inverse_kinematics_numerical(model.x_M, model.z_M, model.beta, L_d=L_D), repeats)
    rows.append(("batch", f"(3) batch of {n_batch:,} model poses, full pose ({int(result.success.sum()):,} converged, "
                 f"mean {result.nit.mean():.2f} evaluations; max |L - L_true| = {batch_error:.1e} mm)",
                 [wall / n_batch, cpu / n_batch]))
    x, z, b = sample_poses(n_batch, L_d=PAPER_L_D)
    fit = inverse_kinematics_numerical(x, z, b, L_d=L_D)
    wall, cpu = median_time(lambda: inverse_kinematics_numerical(x, z, b, L_d=L_D), repeats)
    rows.append(("batch-info", f"(3) batch of {n_batch:,} constant-curvature poses (unreachable: least squares; "
                 f"{int(fit.success.sum()):,} converged, mean {fit.nit.mean():.2f} evaluations)",
                 [wall / n_batch, cpu / n_batch]))

    forward_last = forward_cold()
    forward = [float(np.median([a, b])) for a, b in zip(forward_first, forward_last)]

    # (4) Shooting, for scale.
    shooting = shooting_reference()
    reference = forward_kinematics(300.0, 200.0, L_d=L_D)
    solution = shooting(300.0, 200.0)
    shot = median_time(lambda: shooting(300.0, 200.0), 1 if quick else 3)

    width = max(len(row[1]) for row in rows) + 2
    print(f"{'benchmark':<{width}} {'median wall':>14} {'median CPU':>14} {'/ forward':>10}  {'target':<24} met")
    print("(ratios: wall time per pose over the forward cold solve's wall time; batches per pose)")
    print(f"{'(0) forward model, one cold solve (the unit of the ratios)':<{width}} "
          f"{forward[0] * 1e3:>11.3f} ms {forward[1] * 1e3:>11.3f} ms {1.0:>10.2f}  {'':<24}")
    for kind, label, (wall, cpu) in rows:
        ratio = wall / forward[0]
        if kind.startswith("batch"):
            rate = 1.0 / wall
            value, cpu_value = f"{rate:>9,.0f} /s", f"{1.0 / cpu:>9,.0f} /s"
            if kind == "batch":
                target, verdict = f">= {TARGETS['batch']:,.0f} poses/s", "yes" if rate >= TARGETS["batch"] else "NO"
            else:
                target, verdict = "(information)", ""
            print(f"{label:<{width}} {value:>14} {cpu_value:>14} {ratio:>10.3f}  {target:<24} {verdict}")
            continue
        limit, limit_ratio = TARGETS[kind]
        met = wall <= limit and ratio <= limit_ratio
        target = f"<= {limit * 1e3:.1f} ms, <= {limit_ratio:.1f} forward"
        print(f"{label:<{width}} {wall * 1e3:>11.3f} ms {cpu * 1e3:>11.3f} ms {ratio:>10.2f}  {target:<24} "
              f"{'yes' if met else 'NO'}")
    gap = abs(solution.x[2] - reference.beta)
    print(f"{'(4) scipy shooting (solve_ivp in least_squares), one forward pose; |beta - FK| = ' + f'{gap:.1e} rad':<{width}} "
          f"{shot[0] * 1e3:>11.1f} ms {shot[1] * 1e3:>11.1f} ms {shot[0] / forward[0]:>10.0f}  (for scale)")
    print(f"forward cold solve: {forward_first[0] * 1e3:.3f} ms at the start, {forward_last[0] * 1e3:.3f} ms at the end "
          "(wall; the ratios use their mean)")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
