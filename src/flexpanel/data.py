"""The paper's data, read from the transcribed CSV files in ``data/`` and validated.

Every table of Wang et al. (2023) that this project compares against is transcribed
as printed into ``data/`` (see ``data/README.md`` for the provenance of each file).
The readers here turn a file into a :class:`pandas.DataFrame` and refuse a file they
cannot trust, with an error that names the file, the row and the column.

Rows are counted as in the file: row 1 is the first data row, which is line 2 of
the file (line 1 holds the column names).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

__all__ = ["PAPER_L_D", "DATA_DIR", "FIGURES_DIR", "read_table", "load_table1", "paper_value"]

_REPO_ROOT = Path(__file__).resolve().parents[2]
#: Folder of the transcribed tables (the repository's ``data/``).
DATA_DIR = _REPO_ROOT / "data"
#: Folder that the notebooks write regenerated tables and figures into.
FIGURES_DIR = _REPO_ROOT / "figures"

_TO_MM = {"m": 1000.0, "mm": 1.0}


def _paper_parameter_mm(name):
    """A length stated in the paper, read from ``data/parameters.csv`` and converted to mm."""
    table = pd.read_csv(DATA_DIR / "parameters.csv", dtype=str).set_index("name")
    return float(table.loc[name, "value"]) * _TO_MM[table.loc[name, "unit"]]


#: Panel separation L_d in mm: the distance C–D between the two roller sets, equal to
#: the platform width |AB| (paper, Section 5: "L_d = 0.21 m"; ``data/parameters.csv``).
PAPER_L_D = _paper_parameter_mm("L_d")

TABLE1_COLUMNS = ("series", "L_b", "L_a", "x_M", "z_M", "beta_deg", "ratio_mm_per_deg")


def _decimals(text: str) -> int:
    """Number of digits after the decimal point of a printed number ("3.560" -> 3)."""
    mantissa = text.strip().lower().split("e")[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def read_table(path, columns, *, key=(), positive=()):
    """Read a transcribed paper table and check every cell.

    Parameters
    ----------
    path : str or path-like
        CSV file with a header line.
    columns : sequence of str
        Columns that must be present; all of them must hold finite numbers.
    key : sequence of str, optional
        Columns whose combination must be unique over the rows.
    positive : sequence of str, optional
        Columns whose values must be strictly positive.

    Returns
    -------
    pandas.DataFrame
        The required columns as float64, in file order. ``df.attrs["decimals"]``
        maps each column to the largest number of decimals printed in it, and
        ``df.attrs["source"]`` holds the path, so a comparison can use the printed
        precision.

    Raises
    ------
    ValueError
        For a missing or empty file, a missing column, a non-numeric or non-finite
        cell, a non-positive value in a ``positive`` column, or a duplicated key.
        The message names the file, the row and the column.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    try:
        raw = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
    except pd.errors.EmptyDataError:
        raise ValueError(f"{path}: the file is empty (no header, no data rows)") from None
    missing = [c for c in columns if c not in raw.columns]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; found {list(raw.columns)}")
    if raw.empty:
        raise ValueError(f"{path}: no data rows below the header")

    values = {}
    for col in columns:
        parsed = []
        for row, text in enumerate(raw[col], start=1):
            where = f"{path}: row {row} (line {row + 1}), column '{col}'"
            try:
                number = float(text)
            except ValueError:
                raise ValueError(f"{where}: {text!r} is not a number") from None
            if not math.isfinite(number):
                raise ValueError(f"{where}: {text!r} is not finite")
            if col in positive and number <= 0:
                raise ValueError(f"{where}: {text!r} must be positive")
            parsed.append(number)
        values[col] = parsed
    table = pd.DataFrame(values, columns=list(columns), dtype="float64")

    if key:
        seen = {}
        for row, pair in enumerate(zip(*(table[c] for c in key)), start=1):
            if pair in seen:
                raise ValueError(
                    f"{path}: row {row} (line {row + 1}), columns {list(key)}: "
                    f"{dict(zip(key, pair))} duplicates row {seen[pair]}"
                )
            seen[pair] = row

    table.attrs["decimals"] = {c: max(_decimals(t) for t in raw[c]) for c in columns}
    table.attrs["source"] = str(path)
    return table


def load_table1(path=None):
    """The 15 measured poses of Table 1, as printed.

    Table 1 of the paper lists, for each pair of commanded panel lengths, the
    measured platform midpoint (x_M, z_M) (Eq 9), the measured tip angle beta
    (Eq 10, in degrees) and the ratio (L_a - L_b)/beta in mm/deg.

    Parameters
    ----------
    path : str or path-like, optional
        The CSV file; default ``data/table1.csv``.

    Returns
    -------
    pandas.DataFrame
        One row per pose, columns ``series``, ``L_b``, ``L_a``, ``x_M``, ``z_M``
        (mm), ``beta_deg`` (degrees) and ``ratio_mm_per_deg`` (the printed ratio
        column, mm/deg), all float64.

    Raises
    ------
    ValueError
        Naming the file, row and column, for a missing column, a non-numeric or
        non-finite cell, a duplicated (L_a, L_b) pair, a non-positive panel length,
        or an empty file.

    Examples
    --------
    >>> t1 = load_table1()
    >>> len(t1), t1.attrs["decimals"]["beta_deg"]
    (15, 2)
    >>> print(t1.loc[0, ["L_a", "L_b", "beta_deg"]].to_string())
    L_a         200.00
    L_b         150.00
    beta_deg     13.38
    """
    path = DATA_DIR / "table1.csv" if path is None else path
    return read_table(path, TABLE1_COLUMNS, key=("L_a", "L_b"), positive=("L_a", "L_b"))


def paper_value(claim_id):
    """The number the paper states for one of its claims (``data/claims.csv``), as a float.

    >>> paper_value("ik_under_2pct")  # "less than 2% error", in percent
    2.0

    Raises
    ------
    ValueError
        If the claim is unknown or the paper states no number for it.
    """
    claims = pd.read_csv(DATA_DIR / "claims.csv", dtype=str, keep_default_na=False).set_index("id")
    if claim_id not in claims.index:
        raise ValueError(f"{DATA_DIR / 'claims.csv'}: no claim {claim_id!r}; known: {list(claims.index)}")
    text = claims.loc[claim_id, "paper_value"]
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{DATA_DIR / 'claims.csv'}: claim {claim_id!r} has no numeric paper_value ({text!r})") from None
