"""Timing helpers shared by the benchmark scripts (``make bench``, ``make bench-record``).

Timings are medians over repeats, wall time and CPU time of this process side by
side: on a machine shared with other work the wall time includes waiting for a
core, the CPU time is what the code itself costs. Recorded results live in
``benchmarks/results_*.csv`` with the date and the machine, so that a notebook can
show them without measuring (a strict nbval run compares stored outputs); the
package reads them with :func:`flexpanel.report.recorded.read_recorded`.
"""

from __future__ import annotations

import csv
import datetime
import os
import platform
import time
from pathlib import Path

import numpy as np

from flexpanel.report.recorded import RESULT_COLUMNS

__all__ = ["BENCHMARKS_DIR", "median_time", "machine", "write_results"]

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


def write_results(path, rows, where=None):
    """Write measured rows (dicts with the first nine :data:`RESULT_COLUMNS`) and ``where`` to a CSV file.

    Numbers are written with six significant digits; ``where`` defaults to :func:`machine`.
    """
    where = machine() if where is None else where
    path = Path(path)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=RESULT_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            record = {key: (f"{value:.6g}" if isinstance(value, float) else value) for key, value in row.items()}
            writer.writerow({**record, **where})
    return path
