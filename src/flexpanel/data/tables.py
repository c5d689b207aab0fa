"""The paper's tables, read from the transcribed CSV files in ``data/`` and validated.

Every table of Wang et al. (2023) that this project compares against is transcribed
as printed into ``data/`` (see ``data/README.md`` for the provenance of each file).
The reader here turns a file into a :class:`pandas.DataFrame` and refuses a file it
cannot trust, with an error that names the file, the line, the row and the column.

Rows are counted as data rows (row 1 is the first one below the header); lines are
the file's physical lines (line 1 holds the column names), so the two differ by one,
or by more where blank lines stand between the rows.

The checks run over whole columns at once (:mod:`.csvgrid` finds the cells,
:mod:`.numbers` reads them), so that a file of a million rows reads in about the time
pandas takes; a bad file is refused with the first offending cell in file order.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd

from .._checks import file_path, names, positive_scalar
from .csvgrid import read_grid
from .numbers import cell_problem, read_cells
from .paths import DATA_DIR
from .perturbation import perturbed

__all__ = ["read_table", "load_table1", "load_tables2_6", "TABLE1_COLUMNS", "TABLES2_6_COLUMNS",
           "Poses", "pose_arrays", "POSE_COLUMNS", "POSE_SCALE", "checked_pose_columns", "checked_poses",
           "read_text_table"]

TABLE1_COLUMNS = ("series", "L_b", "L_a", "x_M", "z_M", "beta_deg", "ratio_mm_per_deg")
TABLES2_6_COLUMNS = ("table", "L_b", "delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")


def read_table(path, columns, *, key=(), positive=(), integer=()):
    """Read a transcribed paper table and check every cell.

    Parameters
    ----------
    path : str or path-like
        CSV file (UTF-8) with a header line. A relative path is read from the working
        directory; name the repository's own files with
        :func:`flexpanel.data.repo_path` (``repo_path("data/table1.csv")``).
    columns : str or sequence of str
        Columns that must be present, each named once; all of them must hold finite numbers.
    key : str or sequence of str, optional
        Columns (of ``columns``) whose combination must be unique over the rows.
    positive : str or sequence of str, optional
        Columns (of ``columns``) whose values must be strictly positive.
    integer : str or sequence of str, optional
        Columns (of ``columns``) whose cells must be written as integers (``3``, not ``3.0``).

    A single string is one column name in each of these (``key="id"`` is a one-column key).
    Cells are numbers written with the ASCII digits 0-9 (an optional sign, decimal point
    and exponent, white space around them allowed): ``1_200`` and other digits
    (Arabic-Indic, full-width ...) are refused (:func:`flexpanel.data.numbers.cell_problem`).

    Returns
    -------
    pandas.DataFrame
        The required columns as float64, in file order (rows numbered 0, 1, ...).
        ``df.attrs["decimals"]`` maps each column to the largest number of decimals
        printed in it, ``df.attrs["cell_decimals"]`` to the decimals of each of its
        cells, and ``df.attrs["source"]`` holds the path, so that a comparison can use
        the printed precision.

    Raises
    ------
    TypeError
        For a path that is not a str or path-like, or names that are not strings.
    ValueError
        Before the file is read: for an empty path, a column named twice, no column,
        or ``key``, ``positive`` or ``integer`` naming a column not in ``columns``.
        Then for a missing, unreadable, empty or non-UTF-8 file, a duplicated or
        missing column name, a row whose number of cells is not the header's, a
        non-numeric, non-finite, underflowing or (in ``integer`` columns) non-integer
        cell, a non-positive value in a ``positive`` column, or a duplicated key. The
        message names the file, the line and, for a cell, the row, the column and the
        cell as written; for several bad cells, the first row's (and in it, the first
        of ``columns``).

    Examples
    --------
    >>> from flexpanel.data import repo_path
    >>> t = read_table(repo_path("data/table1.csv"), ["L_a", "L_b"], key=("L_a", "L_b"))
    >>> len(t), t.attrs["decimals"]
    (15, {'L_a': 0, 'L_b': 0})
    """
    given = path
    path = file_path("path", path)
    columns = names("columns", columns)
    if not columns:
        raise ValueError("columns must name at least one column; got []")
    key, positive, integer = (names(name, value, within=columns, within_name="columns")
                              for name, value in (("key", key), ("positive", positive), ("integer", integer)))
    grid = read_grid(path, _read_bytes(given, path))
    position = _positions(path, grid, columns)
    wrong = np.flatnonzero(grid.counts != len(grid.header))
    stop = int(wrong[0]) if wrong.size else len(grid.lines)  # the rows before the first with a wrong number of cells
    values, printed, bad = np.empty((len(columns), stop)), {}, {}  # one row per column: the frame's block
    for j, column in enumerate(columns):
        values[j], printed[column], bad[column] = read_cells(
            *grid.cells(position[column], stop), integer=column in integer, positive=column in positive)
    _refuse_first_bad_cell(path, grid, columns, position, bad, integer, positive)
    if stop < len(grid.lines):
        raise ValueError(f"{path}: line {grid.lines[stop]} (row {stop + 1}) has {grid.counts[stop]} cells, the "
                         f"header has {len(grid.header)}; every row must have exactly the header's cells")
    table = pd.DataFrame(values.T, columns=list(columns), copy=False)
    if key:
        _refuse_duplicated_key(path, grid, table, key)
    table.attrs["decimals"] = {c: int(printed[c].max()) for c in columns}
    table.attrs["cell_decimals"] = {c: printed[c].tolist() for c in columns}
    table.attrs["source"] = str(path)
    return table


def _read_bytes(given, path):
    """The file's bytes; ValueError naming the path as given for a file that is missing or cannot be read."""
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise ValueError(f"{given}: no such file") from None
    except OSError as error:
        raise ValueError(f"{given}: cannot be read ({error.strerror or error})") from None
    except ValueError as error:  # a path the system cannot name (an embedded null byte)
        raise ValueError(f"{given!r}: cannot be read ({error})") from None


def _positions(path, grid, columns):
    """Each column's position in the header; ValueError for an empty file, repeated or missing names, no rows."""
    if not grid.header_line:
        raise ValueError(f"{path}: the file is empty (no header, no data rows)")
    header = grid.header
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise ValueError(f"{path}: line {grid.header_line}: column name(s) {repeated} appear more than once")
    missing = [c for c in columns if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; found {header}")
    if not len(grid.lines):
        raise ValueError(f"{path}: no data rows below the header")
    return {column: header.index(column) for column in columns}


def _refuse_first_bad_cell(path, grid, columns, position, bad, integer, positive):
    """ValueError naming the first bad cell, rows in file order and in a row the columns in the order asked for."""
    first = {column: int(np.argmax(flags)) for column, flags in bad.items() if flags.any()}
    if not first:
        return
    row = min(first.values())
    column = next(c for c in columns if first.get(c) == row)
    text = grid.text(position[column], row)
    problem = cell_problem(text, column in integer, column in positive)
    raise ValueError(f"{path}: row {row + 1} (line {grid.lines[row]}), column '{column}': {text!r} {problem}")


def _refuse_duplicated_key(path, grid, table, key):
    """ValueError naming the first row whose key repeats an earlier row's (and that row)."""
    combinations = table[list(key)].to_numpy() + 0.0  # + 0.0: -0.0 and 0.0 are one value
    repeated = pd.DataFrame(combinations, copy=False).duplicated().to_numpy()
    if not repeated.any():
        return
    row = int(np.argmax(repeated))
    same = (combinations == combinations[row]).all(axis=1)
    combination = {c: float(table[c].iloc[row]) for c in key}
    raise ValueError(f"{path}: row {row + 1} (line {grid.lines[row]}), columns {list(key)}: {combination} "
                     f"duplicates row {int(np.argmax(same)) + 1}")


def read_text_table(path, *, columns=(), numeric=(), integer=(), key=None, row_name="row"):
    """A small CSV of text and numbers (this project's own data and records), every cell as text but the numbers.

    The cells of ``numeric`` and ``integer`` columns are read by the rule of
    :func:`read_table` (:func:`flexpanel.data.numbers.cell_problem`: ASCII digits, no ``_``,
    finite); an empty cell is nan. Quoted cells may hold commas and line breaks.

    Parameters
    ----------
    path : str or path-like
    columns : sequence of str
        Columns that must be present (besides ``numeric`` and ``integer``).
    numeric, integer : sequence of str
        Columns read as floats, and as integers (``3``, not ``3.0``; as float, nan where empty).
    key, row_name : str, optional
        A column that names each row, and what a row is (``key="id", row_name="claim"``): a
        bad cell's row is then named by it too.

    Returns
    -------
    pandas.DataFrame
        Rows in file order; the other columns as text ("" where empty).

    Raises
    ------
    ValueError
        For a missing or unreadable file, a missing column, or a cell that is not a number,
        naming the file, the line, the row, the column and the cell as written.

    Examples
    --------
    >>> table = read_text_table(DATA_DIR / "realtime_budgets.csv", columns=["label"], numeric=["seconds"])
    >>> table["seconds"].tolist()
    [0.001, 0.01]
    """
    path = file_path("path", path)
    columns, numeric, integer = names("columns", columns), names("numeric", numeric), names("integer", integer)
    raw = _read_bytes(path, path)
    grid = read_grid(path, raw)  # also refuses what is not UTF-8 or not CSV, naming the line
    table = pd.read_csv(io.BytesIO(raw), dtype=str, keep_default_na=False, encoding="utf-8-sig")
    missing = [c for c in (*columns, *numeric, *integer, *names("key", key or ())) if c not in table.columns]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; found {list(table.columns)}")
    for column in (*numeric, *integer):
        values = np.full(len(table), np.nan)
        for row, text in enumerate(table[column].str.strip()):
            if not text:
                continue
            problem = cell_problem(text, integer=column in integer)
            if problem:
                where = f"row {row + 1}" + (f", line {grid.lines[row]}" if len(grid.lines) == len(table) else "")
                named = f"{row_name} {table[key].iloc[row]!r}" if key else where
                raise ValueError(f"{path}: {named}, column {column}: {text!r} {problem}" + (f" ({where})" if key else ""))
            values[row] = float(text)
        table[column] = values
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
        As :func:`read_table`: naming the file, line, row and column.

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
    table = read_table(path, TABLE1_COLUMNS, key=("L_a", "L_b"), positive=("L_a", "L_b"), integer=("series",))
    return _measured(table, path, ("x_M", "z_M", "beta_deg", "ratio_mm_per_deg"))


def load_tables2_6(path=None):
    """Tables 2-6 as printed, one row per pose, in metres.

    Parameters
    ----------
    path : str or path-like, optional
        Default ``data/tables2_6.csv``.

    Returns
    -------
    pandas.DataFrame
        Columns ``table`` (2-6), ``L_b`` (from the caption), ``delta_L``, ``X_m``,
        ``Z_m``, ``L_m``, ``mean_length`` ((L_a + L_b)/2) and ``e_L``, all float64.
        ``attrs["cell_decimals"]`` holds, per column, the decimals printed in each
        cell (Table 2 prints its first e_L as "0.000", three decimals, the others four).

    Raises
    ------
    ValueError
        As :func:`read_table`, naming file, line, row and column.

    Examples
    --------
    >>> t = load_tables2_6()
    >>> len(t), sorted(t.table.astype(int).unique().tolist())
    (15, [2, 3, 4, 5, 6])
    >>> t.attrs["cell_decimals"]["e_L"][:2]
    [3, 4]
    """
    path = DATA_DIR / "tables2_6.csv" if path is None else path
    table = read_table(path, TABLES2_6_COLUMNS, key=("table", "delta_L"), positive=("table", "L_b", "delta_L"),
                       integer=("table",))
    return _measured(table, path, ("X_m", "Z_m", "L_m", "mean_length", "e_L"))


def _measured(table, path, columns):
    """The table with its measured ``columns`` moved by the round-off perturbation of :mod:`.perturbation` (if set)."""
    for column in columns:
        table[column] = perturbed(table[column].to_numpy(), f"{Path(path).name}:{column}")
    return table


class Poses(NamedTuple):
    """Measured (or commanded) poses as arrays: lengths and midpoint in mm, beta in radians."""

    L_a: np.ndarray
    L_b: np.ndarray
    x_M: np.ndarray
    z_M: np.ndarray
    beta: np.ndarray


def pose_arrays(table):
    """The columns ``L_a``, ``L_b``, ``x_M``, ``z_M``, ``beta_deg`` of a table as :class:`Poses` (beta in rad).

    >>> poses = pose_arrays(load_table1())
    >>> print(f"{poses.L_a[0]:.0f} {poses.beta[0]:.6f}")
    200 0.233525
    """
    columns = [table[name].to_numpy(dtype=float) for name in ("L_a", "L_b", "x_M", "z_M")]
    return Poses(*columns, np.radians(table["beta_deg"].to_numpy(dtype=float)))


# ---------------------------------------------------------------------------------------------------------------
# A table of poses given to a function: checked once, here, before any model sees it.

#: The columns of a table of poses (:func:`load_table1`): commanded lengths, measured midpoint (mm), tip angle (deg).
POSE_COLUMNS = ("L_a", "L_b", "x_M", "z_M", "beta_deg")
#: The commanded lengths, which must be > 0.
_LENGTHS = ("L_a", "L_b")
#: The columns in mm whose scale is checked against L_d.
_IN_MM = ("L_a", "L_b", "x_M", "z_M")
#: The largest |value| of each length column lies within these multiples of L_d: Table 1's lie between 0.5 and
#: 2 L_d, a column in metres a thousand times lower (Tables 2-6 print metres).
POSE_SCALE = (1e-2, 1e2)


def checked_pose_columns(poses, columns=POSE_COLUMNS, *, name="poses", L_d=None, needs=None):
    """The ``columns`` of a table of poses as float arrays (rows by position), each checked, before any model runs.

    Parameters
    ----------
    poses : pandas.DataFrame
        As :func:`load_table1` (any index: rows are taken by position, never by label).
    columns : sequence of str
        The columns needed (of :data:`POSE_COLUMNS`, or others: then only finite).
    name : str
        The argument's name, for the messages.
    L_d : float, optional
        Panel separation (mm): each length column's largest |value| must lie within
        :data:`POSE_SCALE` times it (a table in metres is refused, naming the column).
    needs : str, optional
        What the rows are for, if at least one is needed (an empty table is refused with it);
        default: an empty table gives empty arrays.

    Returns
    -------
    dict of str to numpy.ndarray
        Each column as float64.

    Raises
    ------
    TypeError
        If ``poses`` is not a DataFrame, or a column does not hold numbers (text, objects, bools).
    ValueError
        For a missing column, no row (with ``needs``), a value that is not finite or a
        commanded length that is not positive (naming the column, the row's position and the
        value), or a column outside the scale of L_d.

    Examples
    --------
    >>> table = load_table1()
    >>> checked_pose_columns(table, ("L_a",))["L_a"][:2].tolist()
    [200.0, 250.0]
    >>> metres = table.assign(x_M=table["x_M"] / 1000)
    >>> checked_pose_columns(metres, L_d=210.0)
    Traceback (most recent call last):
    ...
    ValueError: poses column 'x_M': its largest |value| is 0.37091 = 0.00177 L_d, outside [0.01, 100] L_d (L_d = 210 mm); lengths are in mm, not metres
    """
    if not isinstance(poses, pd.DataFrame):
        raise TypeError(f"{name} must be a pandas DataFrame with columns {list(columns)} "
                        f"(e.g. flexpanel.load_table1()); got {type(poses).__name__}")
    columns = names("columns", columns)
    missing = [c for c in columns if c not in poses.columns]
    if missing:
        raise ValueError(f"{name} has no column {missing[0]!r} (needed: {list(columns)}; has {list(poses.columns)})")
    if needs is not None and len(poses) == 0:
        raise ValueError(f"{name} has no row: {needs}")
    if poses.columns.duplicated().any():
        repeated = sorted({str(c) for c in poses.columns[poses.columns.duplicated()]})
        raise ValueError(f"{name} has more than one column named {repeated}")
    arrays = {column: _checked_column(name, poses[column], column) for column in columns}
    if L_d is not None:
        L_d = positive_scalar("L_d", L_d, "mm")
        for column in (c for c in _IN_MM if c in arrays and arrays[c].size):
            largest = float(np.max(np.abs(arrays[column])))
            if largest and not POSE_SCALE[0] <= largest / L_d <= POSE_SCALE[1]:
                raise ValueError(f"{name} column {column!r}: its largest |value| is {largest:.5g} = "
                                 f"{largest / L_d:.3g} L_d, outside [{POSE_SCALE[0]:g}, {POSE_SCALE[1]:g}] L_d "
                                 f"(L_d = {L_d:g} mm); lengths are in mm, not metres")
    return arrays


def _checked_column(name, values, column):
    """One column as finite floats (> 0 for a commanded length); errors name the row's position."""
    if values.dtype.kind not in "iuf":
        first = values.iloc[0] if len(values) else None
        raise TypeError(f"{name} column {column!r} holds {values.dtype} values, not numbers (first: {first!r}); "
                        "read the file with flexpanel.read_table, which converts them")
    array = values.to_numpy(dtype=float)
    finite = np.isfinite(array)
    bad = ~finite | (~(array > 0) if column in _LENGTHS else False)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        what = "finite" if not finite[row] else "positive"
        raise ValueError(f"{name} column {column!r}, row {row} (by position): {values.iloc[row].item()!r} is not "
                         f"{what}")
    return array


def checked_poses(poses, *, name="poses", L_d=None, needs=None):
    """A table of poses checked (:func:`checked_pose_columns`) and turned into :class:`Poses` (mm, rad).

    :class:`Poses` themselves (made by the package) are returned as they are.
    """
    if isinstance(poses, Poses):
        return poses
    arrays = checked_pose_columns(poses, name=name, L_d=L_d, needs=needs)
    return Poses(*(arrays[c] for c in _IN_MM), np.radians(arrays["beta_deg"]))
