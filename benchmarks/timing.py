"""Timing helpers shared by the benchmark scripts (``make bench``, ``make bench-record``).

Timings are medians over repeats, wall time and CPU time of this process side by
side: on a machine shared with other work the wall time includes waiting for a
core, the CPU time is what the code itself costs. Recorded results live in
``benchmarks/results_*.csv`` with the date and the machine, so that a notebook can
show them without measuring (a strict nbval run compares stored outputs); the
package reads them with :func:`flexpanel.data.recorded.read_recorded`. What each benchmark aims at is
data too, ``benchmarks/targets.csv`` (:func:`flexpanel.data.recorded.benchmark_targets`), which the
notebooks read beside the medians.
"""

from __future__ import annotations

import csv
import datetime
import os
import platform
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

from flexpanel import PAPER_L_D
from flexpanel.data.recorded import RESULT_COLUMNS

__all__ = ["BENCHMARKS_DIR", "median_time", "machine", "write_results", "shooting", "L_D", "result_row",
           "with_forward_solves"]

#: The paper's roller separation (mm), which every benchmark uses.
L_D = PAPER_L_D
#: Folder of the benchmark scripts and their recorded results.
BENCHMARKS_DIR = Path(__file__).resolve().parent


def median_time(function, repeats, number=1):
    """Median wall time and median CPU time of one call of ``function()``, seconds.

    Each of ``repeats`` samples times ``number`` consecutive calls and divides by
    ``number`` (use number > 1 for calls of microseconds, whose single timing would
    be dominated by the clock's own overhead).

    Examples
    --------
    >>> wall, cpu = median_time(lambda: sum(range(100)), repeats=5, number=10)
    >>> print(wall > 0, cpu >= 0)
    True True
    """
    if repeats < 1 or number < 1:
        raise ValueError(f"repeats and number must be >= 1; got repeats = {repeats!r}, number = {number!r}")
    wall, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        for _ in range(number):
            function()
        wall.append((time.perf_counter() - start) / number)
        cpu.append((time.process_time() - start_cpu) / number)
    return float(np.median(wall)), float(np.median(cpu))


def _cpu_model():
    """The CPU's model name (from /proc/cpuinfo on Linux), else platform.processor()."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def machine():
    """Where a benchmark runs: date (UTC), machine, CPU count, Python and NumPy versions.

    Examples
    --------
    >>> sorted(machine())
    ['cpus', 'date', 'machine', 'numpy', 'python']
    """
    return {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": f"{platform.system()} {platform.machine()}, {_cpu_model()}",
        "cpus": str(os.cpu_count()),
        "python": platform.python_version(),
        "numpy": np.__version__,
    }


def result_row(quantity, description, wall, cpu, unit, scale, seconds_per_pose, *, target="", met=None, repeats="",
               evaluations=float("nan")):
    """One measurement as a row of a results file: medians ``wall`` and ``cpu`` (s) shown times ``scale`` in ``unit``.

    ``met`` is True, False or None (no target); ``forward_solves`` is left nan for
    :func:`with_forward_solves`.

    >>> row = result_row("q", "a thing", 2e-3, 1e-3, "ms", 1e3, 2e-3, target="<= 5 ms", met=True, repeats=3)
    >>> row["wall"], row["met"], row["repeats"]
    (2.0, 'yes', '3')
    """
    return {
        "quantity": quantity, "description": description, "wall": wall * scale, "cpu": cpu * scale,
        "unit": unit, "seconds_per_pose": seconds_per_pose, "forward_solves": float("nan"),
        "evaluations": float(evaluations), "target": target,
        "met": "" if met is None else ("yes" if met else "no"), "repeats": str(repeats),
    }


def with_forward_solves(rows, unit, ratio_targets=None):
    """Fill in each timed row's ``forward_solves`` (its seconds per pose over ``unit``, one cold forward solve's).

    A row whose quantity has a target in ``ratio_targets`` (forward solves per pose) meets
    its target only if it meets both that and its time target.
    """
    ratio_targets = ratio_targets or {}
    for row in rows:
        if isinstance(row["seconds_per_pose"], float):
            row["forward_solves"] = row["seconds_per_pose"] / unit
        if row["quantity"] in ratio_targets and row["met"] == "yes":
            row["met"] = "yes" if row["forward_solves"] <= ratio_targets[row["quantity"]] else "no"
    return rows


def write_results(path, rows, where=None):
    """Write measured rows (dicts with the measured :data:`RESULT_COLUMNS`, up to ``repeats``) and ``where`` to a CSV file.

    Numbers are written with six significant digits; ``where`` defaults to :func:`machine`.
    """
    where = machine() if where is None else where
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=RESULT_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            record = {key: ("" if isinstance(value, float) and value != value else f"{value:.6g}")
                      if isinstance(value, float) else value for key, value in row.items()}
            writer.writerow({**record, **where})
    return path


def shooting(L_a, L_b):
    """Plain shooting, the yardstick of a machine's speed: both panels integrated from the rollers with solve_ivp,
    least_squares finding the start curvatures, beta and the force that close the loop (one forward pose).

    Every benchmark times it once (``make bench``), so that timings taken on different machines can be
    compared as ratios to it."""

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
