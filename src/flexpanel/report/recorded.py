"""Recorded benchmark medians (``benchmarks/results_*.csv``), written by ``make bench-record`` and shown by the notebooks."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

__all__ = ["RESULT_COLUMNS", "read_recorded"]

#: Columns of a recorded results file: what was measured, then where and when.
RESULT_COLUMNS = (
    "quantity", "description", "wall", "cpu", "unit", "seconds_per_pose", "target", "met", "repeats",
    "date", "machine", "cpus", "python", "numpy",
)


def read_recorded(path):
    """A results file written by ``benchmarks/timing.py``'s ``write_results``, as a DataFrame.

    ``wall``, ``cpu`` and ``seconds_per_pose`` are floats (nan where the row is not a
    timing); the other columns are text.

    Raises
    ------
    ValueError
        If the file is missing or lacks a column.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file (run `make bench-record` to record it)")
    table = pd.read_csv(path, keep_default_na=False, dtype={"met": str, "target": str})
    missing = [column for column in RESULT_COLUMNS if column not in table.columns]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}")
    for column in ("wall", "cpu", "seconds_per_pose"):  # numbers; an empty cell (not a timing) is nan
        table[column] = pd.to_numeric(table[column].replace("", float("nan")), errors="raise")
    return table
