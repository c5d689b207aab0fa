"""Reading the errata's evidence: rows of the result tables by what they describe, and printed cells as printed.

Everything here reads: the result tables (:class:`flexpanel.report.results.Results`)
and the paper's printed numbers in ``data/`` with their printed decimals. Nothing is
computed beyond picking rows and writing numbers as the paper prints them.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..backbone.tables import MM_PER_M, TABLES2_6_VALUES
from ..data import load_table1, load_tables2_6
from .results import RESULTS, ResultMissing, labelled_row, tables2_6_frame
from .templates import phrase

__all__ = ["HEADS", "table1", "require", "cells", "long_cells", "row_at", "printed_rows", "printed_cell", "table1_cell", "table1_index",
           "pose_of", "dl", "cell_name", "arc_form", "form_text", "paper_form", "misprint", "listed",
           "tables_in"]

#: Printed column of Tables 2-6 -> how the paper heads it.
HEADS = {"delta_L": "ΔL", "X_m": "X_m", "Z_m": "Z_m", "L_m": "L_m", "mean_length": "(L_a + L_b)/2", "e_L": "e_L"}


def table1():
    """Table 1 as printed (data/table1.csv)."""
    return load_table1()


def require(frame, columns, result):
    """The frame, or ResultMissing naming the columns that a stale ``figures/<result>.csv`` lacks."""
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        notebook = RESULTS.get(result, (result,))[0]
        raise ResultMissing(f"{result}: no column(s) {missing}; rerun notebooks/{notebook}.ipynb (make reproduce)")
    return frame


def cells(results):
    """Tables 2-6 from the results, one row per printed row, with ``table`` (and each column's ``_source``)."""
    for number in range(2, 7):
        require(results[f"table{number}"], [f"{c}_source" for c in TABLES2_6_VALUES], f"table{number}")
    return tables2_6_frame(results)


def long_cells(results):
    """One row per printed cell of Tables 2-6: table, delta_L, column, source (from the results)."""
    frame = cells(results)
    return pd.DataFrame([
        {"table": int(row["table"]), "delta_L": float(row["delta_L_m"]), "column": column,
         "source": row[f"{column}_source"]}
        for _, row in frame.iterrows() for column in TABLES2_6_VALUES
    ])


def row_at(frame, table, delta_L):
    """The row of ``frame`` (with ``table`` and ``delta_L_m`` or ``delta_L``) of one printed row of Tables 2-6."""
    key = "delta_L_m" if "delta_L_m" in frame.columns else "delta_L"
    rows = frame[(frame["table"] == table) & np.isclose(frame[key], delta_L)]
    if len(rows) != 1:
        raise ResultMissing(f"Tables 2-6: no single row Table {table}, ΔL = {delta_L}")
    return rows.iloc[0]


def printed_rows():
    """data/tables2_6.csv as printed, rows numbered from 0, with each row's ``position`` within its table."""
    printed = load_tables2_6()
    rows = printed.reset_index(drop=True)
    rows["position"] = rows.groupby("table").cumcount()
    rows.attrs = printed.attrs
    return rows


def printed_cell(table, delta_L, column, *, position=None):
    """A printed cell of Tables 2-6 as the paper prints it (data/tables2_6.csv, its printed decimals).

    The row is the one with this ΔL, or the row at ``position`` (0-based) in the table.
    """
    printed = printed_rows()
    if position is None:
        index = row_at(printed, table, delta_L).name
    else:
        index = int(np.flatnonzero((printed.table == table) & (printed.position == position))[0])
    places = printed.attrs["cell_decimals"][column][index]
    return f"{printed[column].iloc[index]:.{places}f}"


def table1_cell(row_index, column, value=None):
    """A printed cell of Table 1 (data/table1.csv) at its printed decimals, or ``value`` at the same decimals."""
    t1 = load_table1()
    places = t1.attrs["cell_decimals"][column][row_index]
    return f"{t1[column].iloc[row_index] if value is None else value:.{places}f}"


def table1_index(L_a, L_b):
    """The row of Table 1 with these commanded lengths (mm)."""
    t1 = load_table1()
    return int(np.flatnonzero(np.isclose(t1.L_a, L_a) & np.isclose(t1.L_b, L_b))[0])


def pose_of(table, delta_L):
    """The Table 1 row of a printed row of Tables 2-6 (the caption's L_b and L_b + ΔL, data/)."""
    row = row_at(printed_rows(), table, delta_L)
    return table1_index(MM_PER_M * (row.L_b + row.delta_L), MM_PER_M * row.L_b)


def dl(delta_L):
    """ΔL as Tables 2-6 print it (two decimals, metres)."""
    return f"{delta_L:.2f}"


def cell_name(table, delta_L, column):
    """A printed cell of Tables 2-6 by name: 'Table 2 ΔL = 0.05 L_m'."""
    return phrase("cell_name", table=table, dl=dl(delta_L), head=HEADS[column])


def listed(frame):
    """The cells of a frame of :func:`long_cells`, by name, joined by '; '."""
    return "; ".join(cell_name(c.table, c.delta_L, c.column) for c in frame.itertuples())


def arc_form(results, name):
    """The row of ``figures/arc_printed_forms.csv`` for one printed form of Eqs 12-18."""
    return labelled_row(results["arc_printed_forms"], "form", name, result="arc_printed_forms")


def form_text(results, name):
    """What one form of Eqs 12-18 gives for the first pose, and how many printed L_m it reproduces."""
    row = arc_form(results, name)
    return phrase("arc_form", L_m=row.first_pose_L_m_m, reproduced=row.reproduced, poses=row.poses)


def paper_form(results, equation, lam):
    """The row of ``figures/paper_printed_forms.csv`` for one printed form of Eqs 2-8 at one lambda."""
    forms = require(results["paper_printed_forms"], ["reading", "in printed domain", "corrected (mm)",
                                                     "printed / quadrature"], "paper_printed_forms")
    return labelled_row(forms[np.isclose(forms["lambda"], lam)], "equation", equation, result="paper_printed_forms")


def misprint(results, table, delta_L, column):
    """The row of ``figures/tables2_6_misprints.csv`` of one misprinted cell."""
    evidence = require(results["tables2_6_misprints"], ["vary", "low_mm", "high_mm", "one_digit_from_row_above",
                                                          "same_in_tables"],
                       "tables2_6_misprints")
    return row_at(evidence[evidence["column"] == column], table, delta_L)


def tables_in(value):
    """The table numbers of a ``same_in_tables`` cell ("3, 6"; read back from a CSV as 3, 3.0 or NaN): a list of int."""
    if pd.isna(value) or str(value).strip() == "":
        return []
    return [int(float(part)) for part in str(value).split(",")]
