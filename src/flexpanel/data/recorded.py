"""The speed of the models as data: the benchmarks' recorded medians, their targets, and the real-time budgets.

Timings are the one result that is not recomputed on every run: ``make bench-record``
measures them (``benchmarks/bench_*.py``) and writes the medians, with the date and the
machine, into ``benchmarks/results_*.csv``. Everything that shows or judges them
(notebooks 07 and 09, the claims table, the README's speed tables) reads them here:

- :func:`read_recorded`: a recorded results file, by default the IK benchmark's
  (``benchmarks/results_ik.csv``);
- :func:`benchmark_targets`: what each benchmark aims at (``benchmarks/targets.csv``);
  ``BENCHMARK_TARGETS`` (s per pose) and ``FORWARD_SOLVE_TARGETS`` (multiples of one
  cold forward solve) are its two columns as dicts;
- :func:`real_time_budgets`: one cycle of the control loops the timings are judged against
  (``data/realtime_budgets.csv``, this project's assumptions: the paper names no rate);
  ``REAL_TIME_BUDGETS`` is it.

The constants are read when first asked for, not at import.
"""

from __future__ import annotations

from functools import lru_cache
from .._checks import file_path
from .paths import BENCHMARKS_DIR, DATA_DIR
from .tables import read_text_table

__all__ = ["RESULT_COLUMNS", "NUMERIC_COLUMNS", "RECORDED_IK", "read_recorded", "benchmark_targets",
           "real_time_budgets", "BENCHMARK_TARGETS", "FORWARD_SOLVE_TARGETS", "REAL_TIME_BUDGETS"]

#: Columns of a recorded results file: what was measured, then where and when.
RESULT_COLUMNS = (
    "quantity", "description", "wall", "cpu", "unit", "seconds_per_pose", "forward_solves", "evaluations", "target",
    "met", "repeats", "date", "machine", "cpus", "python", "numpy",
)
#: The numeric columns: wall and CPU medians (in ``unit``), wall seconds per pose, that time as a multiple of one
#: cold forward solve timed in the same run (``forward_single``), and the model evaluations per pose.
NUMERIC_COLUMNS = ("wall", "cpu", "seconds_per_pose", "forward_solves", "evaluations")
#: The IK benchmark's recorded medians (``benchmarks/bench_ik.py --record``), which the notebooks and the claims show.
RECORDED_IK = BENCHMARKS_DIR / "results_ik.csv"


def read_recorded(path=RECORDED_IK):
    """A results file written by ``benchmarks/timing.py``'s ``write_results``, as a DataFrame.

    Parameters
    ----------
    path : path-like, optional
        Default :data:`RECORDED_IK`, the IK benchmark's medians.

    Returns
    -------
    pandas.DataFrame
        The :data:`RESULT_COLUMNS`; the :data:`NUMERIC_COLUMNS` are floats (nan where a row
        has no such number), the others text.

    Raises
    ------
    ValueError
        If the file is missing or lacks a column, or for a number that is not written with
        the ASCII digits (the rule of :func:`flexpanel.read_table`), naming the file, the line,
        the row, the column and the cell.

    Examples
    --------
    >>> recorded = read_recorded()
    >>> recorded.set_index("quantity").loc["closed_form_single", "unit"]
    'us'
    """
    path = file_path("path", path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file (run `make bench-record` to record it)")
    numeric = set(NUMERIC_COLUMNS)
    return read_text_table(path, columns=[c for c in RESULT_COLUMNS if c not in numeric], numeric=NUMERIC_COLUMNS,
                           key="quantity", row_name="quantity")


@lru_cache(maxsize=None)
def _targets():
    path = BENCHMARKS_DIR / "targets.csv"
    return read_text_table(path, columns=["quantity", "basis"],
                           numeric=["seconds_per_pose", "forward_solves"], key="quantity",
                           row_name="quantity").set_index("quantity")


def benchmark_targets():
    """The benchmarks' targets (``benchmarks/targets.csv``), indexed by the recorded quantity.

    Returns
    -------
    pandas.DataFrame
        ``seconds_per_pose`` (wall time, s; a throughput target as its inverse),
        ``forward_solves`` (the time per pose as a multiple of one cold forward solve timed
        in the same run, which carries over to any machine; nan where there is none) and
        ``basis`` (which benchmark, and why this target).

    Examples
    --------
    >>> print(f"{1 / benchmark_targets().loc['closed_form_batch', 'seconds_per_pose']:.0e} poses/s")
    5e+07 poses/s
    """
    return _targets().copy()


@lru_cache(maxsize=None)
def _budgets():
    table = read_text_table(DATA_DIR / "realtime_budgets.csv", numeric=["seconds"], key="label", row_name="budget")
    return tuple(table.set_index("label")["seconds"].items())


def real_time_budgets():
    """One cycle of each control loop the timings are judged against (``data/realtime_budgets.csv``), s.

    Returns
    -------
    dict of str to float
        Label -> seconds, the fastest loop first.

    Examples
    --------
    >>> real_time_budgets()
    {'1 kHz control loop': 0.001, '100 Hz control loop': 0.01}
    """
    return dict(_budgets())


def __getattr__(name):
    # The targets and budgets as constants, read from their files when first asked for, not at import.
    if name == "BENCHMARK_TARGETS":
        return benchmark_targets()["seconds_per_pose"].dropna().to_dict()
    if name == "FORWARD_SOLVE_TARGETS":
        return benchmark_targets()["forward_solves"].dropna().to_dict()
    if name == "REAL_TIME_BUDGETS":
        return real_time_budgets()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
