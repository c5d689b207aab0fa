"""Tables 2-6: the backbone length per pose, printed and recomputed from Table 1.

Tables 2-6 of the paper (one per L_b, i.e. one per Table 1 series) print, in
metres, the platform midpoint, the backbone length L_m of Eqs 13-17, the mean
panel length (L_a + L_b)/2 of Eq 19 and their difference e_L. This module reads
the transcription ``data/tables2_6.csv``, recomputes every cell from Table 1 (the
only place where millimetres become metres), and sets the two side by side.
"""

from __future__ import annotations

import pandas as pd

from .arc import backbone_arc
from .compare import differs_from_printed
from .data import DATA_DIR, PAPER_L_D, _decimals, read_table

__all__ = ["TABLES2_6_VALUES", "load_tables2_6", "recompute_tables2_6", "check_tables2_6"]

TABLES2_6_COLUMNS = ("table", "L_b", "delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")
#: The printed value columns of Tables 2-6 (all in metres).
TABLES2_6_VALUES = ("delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")
MM_PER_M = 1000.0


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
        As :func:`flexpanel.data.read_table`, naming file, row and column.

    Examples
    --------
    >>> t = load_tables2_6()
    >>> len(t), sorted(t.table.astype(int).unique().tolist())
    (15, [2, 3, 4, 5, 6])
    >>> t.attrs["cell_decimals"]["e_L"][:2]
    [3, 4]
    """
    path = DATA_DIR / "tables2_6.csv" if path is None else path
    table = read_table(path, TABLES2_6_COLUMNS, key=("table", "delta_L"), positive=("table", "L_b", "delta_L"))
    raw = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
    table.attrs["cell_decimals"] = {c: [_decimals(text) for text in raw[c]] for c in TABLES2_6_COLUMNS}
    return table


def recompute_tables2_6(table1, L_d=PAPER_L_D):
    """Every cell of Tables 2-6 recomputed from Table 1, in metres.

    Parameters
    ----------
    table1 : pandas.DataFrame
        As returned by :func:`flexpanel.load_table1` (mm).
    L_d : float
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        One row per Table 1 pose, in Table 1's order (which is that of Tables 2-6):
        ``table`` (series + 1), ``L_b``, ``L_a``, ``delta_L``, ``X_m``, ``Z_m``,
        ``L_m`` (backbone arc, Eqs 13-17), ``mean_length`` and ``e_L = L_m - mean_length``,
        all in metres, unrounded.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> row = recompute_tables2_6(load_table1()).iloc[0]
    >>> print(f"{row.L_m:.4f} {row.mean_length:.4f} {row.e_L:+.5f}")
    0.1750 0.1750 +0.00001
    """
    arc = backbone_arc(table1["x_M"].to_numpy(), table1["z_M"].to_numpy(), L_d)
    mm = pd.DataFrame(
        {
            "table": table1["series"] + 1,
            "L_b": table1["L_b"],
            "L_a": table1["L_a"],
            "delta_L": table1["L_a"] - table1["L_b"],
            "X_m": table1["x_M"],
            "Z_m": table1["z_M"],
            "L_m": arc.L_m,
            "mean_length": (table1["L_a"] + table1["L_b"]) / 2,  # Eq 19's right-hand side
        }
    )
    metres = mm.assign(**{c: mm[c] / MM_PER_M for c in mm.columns if c != "table"})
    metres["e_L"] = metres["L_m"] - metres["mean_length"]
    return metres.reset_index(drop=True)


def check_tables2_6(printed, recomputed, L_d=PAPER_L_D):
    """Each printed cell beside its recomputation, and what the printed L_m and e_L follow from.

    Parameters
    ----------
    printed : pandas.DataFrame
        From :func:`load_tables2_6`.
    recomputed : pandas.DataFrame
        From :func:`recompute_tables2_6` (same rows, same order).
    L_d : float
        Panel separation (mm), for L_m from the printed X_m, Z_m.

    Returns
    -------
    pandas.DataFrame
        Long format, one row per printed cell: ``table``, ``delta_L``, ``column``,
        ``printed``, ``recomputed``, ``decimals`` (of that cell) and ``differs``
        (the recomputation does not round to the printed value). For L_m and e_L,
        the candidate sources a printed value may have come from instead, each with
        a ``matches_...`` flag (the printed cell is the candidate at its printed
        precision):

        ``from_printed_xz``
            L_m: the arc through the table's own *printed* (X_m, Z_m), i.e. from
            the rounded metres; e_L: that unrounded L_m minus the printed (L_a + L_b)/2.
        ``from_printed_cells``
            e_L only: the printed L_m minus the printed (L_a + L_b)/2.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> check = check_tables2_6(load_tables2_6(), recompute_tables2_6(load_table1()))
    >>> bad = check[check.differs & (check.column == "mean_length")]
    >>> print(bad[["table", "delta_L", "printed", "recomputed"]].to_string(index=False))
     table  delta_L  printed  recomputed
       2.0     0.25   0.2725       0.275
    """
    if len(printed) != len(recomputed) or not (
        (printed["table"].to_numpy() == recomputed["table"].to_numpy()).all()
        and differs_from_printed(printed["delta_L"], recomputed["delta_L"], 2).sum() == 0
    ):
        raise ValueError("printed and recomputed Tables 2-6 do not list the same poses in the same order")
    arc_printed = backbone_arc(printed["X_m"].to_numpy() * MM_PER_M, printed["Z_m"].to_numpy() * MM_PER_M, L_d)
    L_m_printed_xz = arc_printed.L_m / MM_PER_M
    candidates = {
        "L_m": {"from_printed_xz": L_m_printed_xz},
        "e_L": {
            "from_printed_xz": L_m_printed_xz - printed["mean_length"].to_numpy(),
            "from_printed_cells": (printed["L_m"] - printed["mean_length"]).to_numpy(),
        },
    }
    rows = []
    for column in TABLES2_6_VALUES:
        decimals = printed.attrs["cell_decimals"][column]
        block = pd.DataFrame(
            {
                "table": printed["table"],
                "delta_L": printed["delta_L"],
                "column": column,
                "printed": printed[column],
                "recomputed": recomputed[column],
                "decimals": decimals,
                "differs": differs_from_printed(printed[column], recomputed[column], decimals),
            }
        )
        for name, values in candidates.get(column, {}).items():
            block[name] = values
            block[f"matches_{name.removeprefix('from_')}"] = ~differs_from_printed(printed[column], values, decimals)
        rows.append(block)
    return pd.concat(rows, ignore_index=True)
