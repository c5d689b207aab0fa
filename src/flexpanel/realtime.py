"""Real-time figures of the inverse kinematics (issue 6): accuracies and timings.

Shared by ``benchmarks/bench_ik.py`` (``make bench``: measures, prints; ``make bench-record``: records
``benchmarks/results_ik.csv``) and notebook 07 (shows the accuracies, computed
afresh, and the recorded timings). Accuracies are deterministic; timings are
medians on whatever machine runs them.

The closed form is :func:`flexpanel.inverse_kinematics` (Eqs 18-22) with k fitted
to Table 1 (Eq 20, :func:`flexpanel.fit_k`); the numerical IK is
:func:`flexpanel.inverse_kinematics_numerical`, which inverts the forward model
(Eqs 1-10) and is therefore exact for the model.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .arc import constant_curvature_pose
from .data import PAPER_L_D, load_table1
from .forward import forward_kinematics
from .ik import fit_k, inverse_kinematics
from .numerical_ik import inverse_kinematics_numerical
from .timing import median_time

__all__ = [
    "table1_k",
    "sample_poses",
    "model_grid",
    "model_path",
    "solve_path",
    "closed_form_vs_numerical",
    "measure_timings",
    "REAL_TIME_BUDGETS",
    "PATH_XTOL",
]

#: Real-time budgets per pose, seconds: one cycle of a control loop at these rates.
REAL_TIME_BUDGETS = {"1 kHz control loop": 1e-3, "100 Hz control loop": 1e-2}
#: The issue's goals on the 2-core development machine (medians).
GOALS = {
    "closed_form_batch": 50e6,  # poses/s at 10^6 poses
    "closed_form_single": 5e-6,  # s per call
    "numerical_single": 10e-3,  # s per pose
}


def table1_k():
    """k of Eq 20 fitted to Table 1 (mm/rad), the calibration the paper prescribes."""
    table = load_table1()
    return fit_k((table.L_a - table.L_b).to_numpy(), np.radians(table.beta_deg.to_numpy()))


def sample_poses(n, seed=6, L_d=PAPER_L_D):
    """n poses over the paper's range: constant-curvature poses of lengths uniform in [150, 400] mm.

    Both bending directions (L_a < L_b as often as L_a > L_b); seeded.

    Returns
    -------
    x_M, z_M, beta : ndarray, shape (n,)
    """
    lengths = np.random.default_rng(seed).uniform(150.0, 400.0, size=(2, n))
    return constant_curvature_pose(lengths[0], lengths[1], L_d=L_d)


def model_grid(step=10.0, L_d=PAPER_L_D):
    """Poses of the forward model on a grid of lengths in [150, 400] mm (both bending directions).

    Returns
    -------
    L_a, L_b : ndarray, shape (m, m)
        The grid (mm); L_a varies along axis 1.
    forward : ForwardResult
        The model's poses there.
    """
    lengths = np.arange(150.0, 400.0 + step / 2, step)
    L_a, L_b = np.meshgrid(lengths, lengths)
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_d)


def model_path(step=0.1, L_d=PAPER_L_D):
    """Model poses along a straight path in (L_a, L_b), from (250, 200) to (300, 216.7) mm, ``step`` mm of L_a apart.

    A 1 kHz loop moving a panel at 100 mm/s advances 0.1 mm per cycle.

    Returns
    -------
    L_a, L_b : ndarray
        The lengths along the path (mm).
    forward : ForwardResult
        The model's poses there (targets for :func:`solve_path`).
    """
    L_a = np.arange(250.0, 300.0, step)
    L_b = 200.0 + (L_a - 250.0) / 3
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_d)


#: A looser tolerance for trajectories (mm): along a finely sampled path, one
#: Gauss-Newton step from the previous solution already lands this close, so each pose
#: costs one forward_kinematics call instead of two.
PATH_XTOL = 1e-4


def solve_path(x_M, z_M, beta, L_d=PAPER_L_D, xtol=1e-9):
    """The numerical IK pose after pose, each started from the previous solution (as a controller would).

    Returns
    -------
    list of NumericalIKResult
    """
    results, previous = [], None
    for target in zip(x_M, z_M, beta):
        previous = inverse_kinematics_numerical(*target, L_d=L_d, initial=previous, xtol=xtol)
        results.append(previous)
    return results


def closed_form_vs_numerical(x_M, z_M, beta, *, k, L_d=PAPER_L_D):
    """Lengths from the closed form and from the numerical IK for each target pose, and their gaps.

    Parameters
    ----------
    x_M, z_M, beta : array_like, shape (n,)
        Target poses (mm, mm, rad).
    k : float
        Eq 20's k for the closed form (mm/rad).

    Returns
    -------
    pandas.DataFrame
        One row per pose: the closed-form ``L_a_closed``, ``L_b_closed``; the
        numerical ``L_a_numerical``, ``L_b_numerical`` (least squares of the full
        pose, angle weighted by L_d/2); ``gap_a``, ``gap_b`` = closed - numerical
        (mm); ``residual`` (mm, the numerical IK's remaining pose error: zero when the
        model reaches the pose); ``success`` and ``nit`` of the numerical IK.
    """
    x_M, z_M, beta = (np.asarray(value, dtype=float) for value in (x_M, z_M, beta))
    closed_a, closed_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    numerical = inverse_kinematics_numerical(x_M, z_M, beta, L_d=L_d)
    return pd.DataFrame({
        "L_a_closed": closed_a,
        "L_b_closed": closed_b,
        "L_a_numerical": numerical.L_a,
        "L_b_numerical": numerical.L_b,
        "gap_a": closed_a - numerical.L_a,
        "gap_b": closed_b - numerical.L_b,
        "residual": numerical.residual,
        "success": numerical.success,
        "nit": numerical.nit,
    })


def _row(quantity, description, wall, cpu, unit, scale, seconds_per_pose, target, met, repeats):
    return {
        "quantity": quantity, "description": description, "wall": wall * scale, "cpu": cpu * scale,
        "unit": unit, "seconds_per_pose": seconds_per_pose, "target": target,
        "met": "" if met is None else ("yes" if met else "no"), "repeats": str(repeats),
    }


def measure_timings(quick=False, L_d=PAPER_L_D):
    """Measure the closed form, the numerical IK and the forward model; one dict per measurement.

    Parameters
    ----------
    quick : bool
        Fewer repeats and a 10^5-pose batch (a rough look, e.g. from notebook 07).

    Returns
    -------
    list of dict
        Keys ``quantity``, ``description``, ``wall``, ``cpu`` (medians, in ``unit``),
        ``unit``, ``seconds_per_pose`` (wall), ``target``, ``met``, ``repeats``: the
        rows of ``benchmarks/results_ik.csv`` (:func:`flexpanel.timing.write_results`).
    """
    k = table1_k()
    table = load_table1()
    poses = [(float(x), float(z), float(b)) for x, z, b in
             zip(table.x_M, table.z_M, np.radians(table.beta_deg))]
    rows = []

    n_batch = 10**5 if quick else 10**6
    x_M, z_M, beta = sample_poses(n_batch, L_d=L_d)
    inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)  # first touch of the code and memory
    repeats = 5 if quick else 21
    wall, cpu = median_time(lambda: inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d), repeats)
    goal = GOALS["closed_form_batch"]
    rows.append(_row("closed_form_batch", f"closed form, batch of {n_batch:,} poses", n_batch / wall,
                     n_batch / cpu if cpu > 0 else float("inf"), "poses/s", 1.0, wall / n_batch,
                     f">= {goal:.0e} poses/s", n_batch / wall >= goal, repeats))

    x, z, b = poses[0]
    number = 2000 if quick else 20000
    wall, cpu = median_time(lambda: inverse_kinematics(x, z, b, k=k, L_d=L_d), 5 if quick else 21, number)
    goal = GOALS["closed_form_single"]
    rows.append(_row("closed_form_single", "closed form, one pose per call (Python floats)", wall, cpu, "us", 1e6,
                     wall, f"<= {goal * 1e6:.0f} us", wall <= goal, f"{5 if quick else 21} x {number}"))

    goal = GOALS["numerical_single"]
    repeats = 1 if quick else 5
    for position_only, label in ((False, "full pose"), (True, "position only")):
        times = [median_time(lambda: inverse_kinematics_numerical(x, z, None if position_only else b, L_d=L_d),
                             repeats) for x, z, b in poses]
        wall, cpu = (float(np.median(column)) for column in zip(*times))
        quantity = "numerical_single_position" if position_only else "numerical_single"
        rows.append(_row(quantity, f"numerical IK, one pose per call ({label}, Table 1 poses)", wall, cpu, "ms",
                         1e3, wall, f"<= {goal * 1e3:.0f} ms", wall <= goal, f"15 poses x {repeats}"))

    targets = [np.array(column) for column in zip(*poses)]
    repeats = 1 if quick else 5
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
                         f"<= {goal * 1e3:.0f} ms", wall / n_path <= goal, repeats))

    forward_kinematics(300.0, 200.0, L_d=L_d)
    wall, cpu = median_time(lambda: forward_kinematics(300.0, 200.0, L_d=L_d), 20 if quick else 200)
    rows.append(_row("forward_single", "forward model, one pose (cold start), for comparison", wall, cpu, "ms",
                     1e3, wall, "", None, 20 if quick else 200))
    return rows
