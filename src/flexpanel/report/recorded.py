"""Recorded benchmark medians (``benchmarks/results_*.csv``), written by ``make bench-record`` and shown by the notebooks."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

__all__ = ["RESULT_COLUMNS", "NUMERIC_COLUMNS", "read_recorded", "speed_markdown"]

#: Columns of a recorded results file: what was measured, then where and when.
RESULT_COLUMNS = (
    "quantity", "description", "wall", "cpu", "unit", "seconds_per_pose", "forward_solves", "evaluations", "target",
    "met", "repeats", "date", "machine", "cpus", "python", "numpy",
)
#: The numeric columns: wall and CPU medians (in ``unit``), wall seconds per pose, that time as a multiple of one
#: cold forward solve timed in the same run (``forward_single``), and the model evaluations per pose.
NUMERIC_COLUMNS = ("wall", "cpu", "seconds_per_pose", "forward_solves", "evaluations")


def read_recorded(path):
    """A results file written by ``benchmarks/timing.py``'s ``write_results``, as a DataFrame.

    The :data:`NUMERIC_COLUMNS` are floats (nan where a row has no such number); the
    other columns are text.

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
    for column in NUMERIC_COLUMNS:  # numbers; an empty cell (not a timing) is nan
        table[column] = pd.to_numeric(table[column].replace("", float("nan")), errors="raise")
    return table


def _value(row):
    """A recorded median in its unit, for reading: poses/s with thousands separators, times to three digits."""
    value, unit = float(row["wall"]), row["unit"]
    if unit == "poses/s":
        return f"{value:,.0f} poses/s"
    return f"{value:.3g} {'µs' if unit == 'us' else unit}"


def speed_markdown(*recorded):
    """The README's speed tables, rendered from recorded results files (no number typed by hand).

    Parameters
    ----------
    *recorded : pandas.DataFrame
        :func:`read_recorded` of each results file (``benchmarks/results_forward.csv``,
        ``benchmarks/results_ik.csv``), in the order to show them.

    Returns
    -------
    str
        Markdown: the machine and date of each file, one table of its timings (median
        wall time, the multiple of one cold forward solve timed in the same run, model
        evaluations per pose, this benchmark's target, met), its accuracy rows (unit mm)
        as a list.

    Examples
    --------
    >>> import pandas as pd
    >>> row = {"quantity": "q", "description": "one thing", "wall": 0.5, "cpu": 0.5, "unit": "ms",
    ...        "seconds_per_pose": 5e-4, "forward_solves": 1.0, "evaluations": 3.0, "target": "<= 2 ms",
    ...        "met": "yes", "repeats": "5", "date": "2026-01-01 00:00 UTC", "machine": "Linux x86_64, a CPU",
    ...        "cpus": "2", "python": "3.11.7", "numpy": "2.4.6"}
    >>> print(speed_markdown(pd.DataFrame([row])))
    Recorded 2026-01-01 00:00 UTC on Linux x86_64, a CPU (2 CPUs; Python 3.11.7, NumPy 2.4.6):
    <BLANKLINE>
    | measurement | median (wall) | × one forward solve | evaluations per pose | target | met |
    |---|---|---|---|---|---|
    | one thing | 0.5 ms | 1 | 3 | ≤ 2 ms | yes |
    """
    parts = []
    for table in recorded:
        where = table.iloc[0]
        parts.append(f"Recorded {where['date']} on {where['machine']} ({where['cpus']} CPUs; Python "
                     f"{where['python']}, NumPy {where['numpy']}):")
        lines = ["| measurement | median (wall) | × one forward solve | evaluations per pose | target | met |",
                 "|---|---|---|---|---|---|"]
        timed = table[table["seconds_per_pose"].notna()]
        for _, row in timed.iterrows():
            ratio = "" if pd.isna(row["forward_solves"]) else f"{row['forward_solves']:.3g}"
            evaluations = "" if pd.isna(row["evaluations"]) else f"{row['evaluations']:.3g}"
            target = row["target"].replace("<=", "≤").replace(">=", "≥").replace(" us", " µs")
            description = row["description"].replace("|", "\\|")  # a bar inside a cell would end it
            lines.append(f"| {description} | {_value(row)} | {ratio} | {evaluations} | {target} | {row['met']} |")
        parts.append("\n".join(lines))
        accuracy = table[table["seconds_per_pose"].isna()]
        if len(accuracy):
            parts.append("\n".join(f"- {row['description']}: {float(row['wall']):.2g} {row['unit']}"
                                   for _, row in accuracy.iterrows()))
    return "\n\n".join(parts)
