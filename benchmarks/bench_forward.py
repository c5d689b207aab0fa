"""Benchmark of flexpanel.forward_kinematics, run by `make bench`.

Medians over repeats, on whatever machine runs it (the figures in the README were taken
on the 2-core development machine, shared with other work: expect noise):

(a) one cold solve (constant-curvature start), this benchmark's target <= 2 ms;
(b) warm-started solves along a path of poses, per pose, target <= 0.5 ms; the path is
    sampled finely (0.1 mm of L_a per step: a 1 kHz loop moving a panel at 100 mm/s) and
    coarsely (1.5 mm per step);
(c) a batch of 10,000 poses in one call, poses per second, target >= 20,000 /s;
(d) for scale, plain shooting: scipy.integrate.solve_ivp inside scipy.optimize.least_squares
    for one pose (two repeats).

Usage: python benchmarks/bench_forward.py [--quick]
"""

import sys

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

from flexpanel import PAPER_L_D, forward_kinematics
from flexpanel.timing import median_time

L_D = PAPER_L_D


def cold_solve():
    result = forward_kinematics(300.0, 200.0, L_d=L_D)
    assert result.success


def path(step):
    """A straight path in (L_a, L_b) from (250, 200) to (400, 250) mm, ``step`` mm of L_a apart."""
    L_a = np.arange(250.0, 400.0 + step / 2, step)
    return L_a, 200.0 + (L_a - 250.0) / 3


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


def shooting(L_a, L_b):
    """Plain shooting: integrate both panels from the rollers with solve_ivp, and let
    least_squares find the start curvatures, beta and the force that close the loop."""

    def panel(curvature, sign, p_x, p_z, length):
        def rhs(s, y):
            return [y[1], sign * (p_x * np.sin(y[0]) - p_z * np.cos(y[0])), np.cos(y[0]), np.sin(y[0])]

        return solve_ivp(rhs, (0.0, length), [0.0, curvature, 0.0, 0.0], rtol=1e-10, atol=1e-12).y[:, -1]

    def residual(u):
        k_a, k_b, beta, p_x, p_z = u[0] / L_D, u[1] / L_D, u[2], u[3] / L_D**2, u[4] / L_D**2
        a = panel(k_a, 1.0, p_x, p_z, L_a)
        b = panel(k_b, -1.0, p_x, p_z, L_b)
        return [
            a[0] + beta, b[0] + beta,
            (a[2] - b[2]) / L_D - np.sin(beta), (a[3] - b[3] + L_D) / L_D - np.cos(beta),
            (a[1] + b[1]) * L_D + np.sin(beta) * p_z * L_D**2 - np.cos(beta) * p_x * L_D**2,
        ]

    theta = (L_a - L_b) / L_D
    guess = [-theta * L_D / L_a, -theta * L_D / L_b, theta, 0.0, 0.0]
    solution = least_squares(residual, guess, xtol=1e-12, ftol=1e-12, gtol=1e-12)
    return solution


def main(quick=False):
    scale = 0.2 if quick else 1.0
    rows = []
    forward_kinematics(300.0, 200.0, L_d=L_D)  # warm up caches (grids, imports)

    cold, cold_cpu = median_time(cold_solve, max(20, int(300 * scale)))
    rows.append(("(a) one cold solve", f"{cold * 1e3:.3f} ms", f"{cold_cpu * 1e3:.3f} ms", "<= 2 ms", cold <= 2e-3))

    for step, label in ((0.1, "fine path, 0.1 mm steps"), (1.5, "coarse path, 1.5 mm steps")):
        L_a, L_b = path(step)
        iterations = warm_path(L_a, L_b)
        per_pose, per_pose_cpu = (
            t / (len(L_a) - 1) for t in median_time(lambda: warm_path(L_a, L_b), 3 if quick else 7)
        )
        rows.append((
            f"(b) warm start, {label} ({iterations:.1f} iterations/pose)",
            f"{per_pose * 1e3:.3f} ms/pose", f"{per_pose_cpu * 1e3:.3f} ms/pose", "<= 0.5 ms", per_pose <= 0.5e-3,
        ))

    L_a, L_b = batch_poses()
    result = forward_kinematics(L_a, L_b, L_d=L_D)
    failed = int((~result.success).sum())
    batch, batch_cpu = median_time(lambda: forward_kinematics(L_a, L_b, L_d=L_D), 3 if quick else 7)
    rate = len(L_a) / batch
    rows.append((
        f"(c) batch of {len(L_a)} poses ({failed} failed, mean {result.nit.mean():.2f} iterations)",
        f"{rate:,.0f} poses/s", f"{len(L_a) / batch_cpu:,.0f} poses/s", ">= 20,000 /s", rate >= 2e4,
    ))

    reference = forward_kinematics(300.0, 200.0, L_d=L_D)
    solution = shooting(300.0, 200.0)
    shot, shot_cpu = median_time(lambda: shooting(300.0, 200.0), 1 if quick else 2)
    beta_gap = abs(solution.x[2] - reference.beta)
    rows.append((
        f"(d) scipy shooting (solve_ivp in least_squares), one pose; |beta - FK| = {beta_gap:.1e} rad",
        f"{shot:.3f} s", f"{shot_cpu:.3f} s", "(for scale)", None,
    ))

    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'median wall':>16}  {'median CPU':>16}  {'target (wall)':>13}  met")
    for name, value, cpu, target, met in rows:
        verdict = "" if met is None else ("yes" if met else "NO")
        print(f"{name:<{width}}  {value:>16}  {cpu:>16}  {target:>13}  {verdict}")
    print(f"speed-up of (a) over (d): {shot / cold:,.0f}x (wall)")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv[1:])
