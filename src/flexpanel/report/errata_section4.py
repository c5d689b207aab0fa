"""The values of the errata of Sections 4 and 5: Table 1 and its text, Eqs 12-18, Tables 2-6, the validation.

Each function reads the results (and the paper's printed cells in ``data/``) and
returns the values that its template of ``data/errata.csv`` names: a mapping, a list of
them (one erratum per item), or None where the results show no such erratum. The
wording is the template's; nothing here is computed beyond picking and counting.
"""

from __future__ import annotations

import numpy as np

from ..backbone.printed import FORM_CHORD, FORM_EQ12, FORM_EQ13_CORRECTED, FORM_EQ13_PRINTED, FORM_EQ18_CORRECTED, \
    FORM_EQ18_NUMERATOR
from ..backbone.tables import MM_PER_M, SOURCE_FOLLOWS, SOURCE_MISPRINT, SOURCE_OWN_INPUTS, SOURCE_TABLE1, SOURCES
from ..data import paper_parameter
from . import evidence as ev
from .templates import joined

__all__ = ["BUILDERS", "no_values"]

#: Printed input column of Tables 2-6 -> the name the text gives the coordinate.
_COORDINATE = {"X_m": "x_M", "Z_m": "z_M"}


# --- Table 1 and the text around it ------------------------------------------------------------------------------

def table1_ratio(results):
    check = ev.require(results["table1"], ["beta_from_ratio", "beta_reproducing_ratio"], "table1")
    rounding = check[check["differs"] & ~check["beyond_beta_rounding"]]
    within = joined("ratio_within_rounding", [
        {"ratio": ev.table1_cell(ev.table1_index(r.L_a, r.L_b), "ratio_mm_per_deg"), "L_a": r.L_a, "L_b": r.L_b,
         "ratio_recomputed": r.ratio_recomputed} for r in rounding.itertuples()])
    found = []
    for r in check[check["beyond_beta_rounding"]].itertuples():
        i = ev.table1_index(r.L_a, r.L_b)
        either = bool(np.isfinite(r.beta_reproducing_ratio))
        found.append({
            "L_a": r.L_a, "L_b": r.L_b, "delta_L": r.delta_L, "ratio": ev.table1_cell(i, "ratio_mm_per_deg"),
            "beta": ev.table1_cell(i, "beta_deg"), "ratio_recomputed": r.ratio_recomputed, "ratio_low": r.ratio_low,
            "ratio_high": r.ratio_high, "beta_from_ratio": r.beta_from_ratio, "either": either,
            "fixed_ratio": ev.table1_cell(i, "ratio_mm_per_deg", r.ratio_recomputed),
            "beta_fix": ev.table1_cell(i, "beta_deg", r.beta_reproducing_ratio) if either else "",
            "within": within,
        })
    return found


def series_text(results):
    t1 = ev.table1()
    first = t1[t1.series == t1.series.min()]
    return {"L_b": first.L_b.iloc[0], "L_a_min": first.L_a.min(), "L_a_max": first.L_a.max(),
            "L_a_list": ", ".join(f"{v:.0f}" for v in first.L_a)}


# --- Eqs 12-18 ---------------------------------------------------------------------------------------------------

def _first_pose(results):
    return ev.require(results["arc_forms_by_pose"], ["z_o_eq13", "r_corrected"], "arc_forms_by_pose").iloc[0]


def eq12_13(results):
    first = _first_pose(results)
    L_m = ev.long_cells(results).query("column == 'L_m'")
    top = ev.cells(results).iloc[0]
    return {"L_a": first.L_a, "L_b": first.L_b, "z_o_eq13": first.z_o_eq13, "z_o_eq12": first.z_o_eq12,
            "residual": first.eq12_residual_of_eq13, "form_eq12": ev.form_text(results, FORM_EQ12),
            "form_corrected": ev.form_text(results, FORM_EQ13_CORRECTED), "table": int(top.table),
            "printed_L_m": ev.printed_cell(int(top.table), top.delta_L_m, "L_m"), "n_L_m": len(L_m),
            "from_table1": int((L_m.source == SOURCE_TABLE1).sum()),
            "from_either": int(L_m.source.isin([SOURCE_TABLE1, SOURCE_OWN_INPUTS, SOURCE_FOLLOWS]).sum())}


def eq14(results):
    first = _first_pose(results)
    return {"r_printed_eq13": first.r_eq14_printed_eq13, "r": first.r_corrected,
            "r_printed_eq12": first.r_eq14_printed_eq12, "form_printed": ev.form_text(results, FORM_EQ13_PRINTED),
            "form_numerator": ev.form_text(results, FORM_EQ18_NUMERATOR),
            "form_corrected": ev.form_text(results, FORM_EQ13_CORRECTED)}


def eq18(results):
    first = _first_pose(results)
    return {"in_mm": first.L_m_eq18_printed_mm, "in_m": first.L_m_eq18_printed_m,
            "unsound": not np.isclose(first.L_m_eq18_printed_mm, first.L_m_eq18_printed_m, rtol=1e-9),
            "form_numerator": ev.form_text(results, FORM_EQ18_NUMERATOR),
            "form_corrected": ev.form_text(results, FORM_EQ18_CORRECTED)}


def eq18_beta(results):
    return {"form_corrected": ev.form_text(results, FORM_EQ18_CORRECTED), "form_chord": ev.form_text(results, FORM_CHORD)}


# --- Tables 2-6 --------------------------------------------------------------------------------------------------

def tables_sources(results):
    cells, frame = ev.long_cells(results), ev.cells(results)
    counts = cells["source"].value_counts().reindex(SOURCES, fill_value=0)
    mixed = [ev.cell_name(c.table, c.delta_L, c.column) for c in cells[cells.source == SOURCE_TABLE1].itertuples()
             if f"{c.column}_rounds_from_own_inputs" in frame.columns
             and not bool(ev.row_at(frame, c.table, c.delta_L)[f"{c.column}_rounds_from_own_inputs"])]
    return {"n_cells": len(cells), "n_rows": len(frame), "n_columns": cells["column"].nunique(),
            "table1": counts[SOURCE_TABLE1], "own": counts[SOURCE_OWN_INPUTS], "follows": counts[SOURCE_FOLLOWS],
            "misprints": counts[SOURCE_MISPRINT], **{f"{key}_list": ev.listed(cells[cells.source == source])
                                                      for key, source in (("own", SOURCE_OWN_INPUTS),
                                                                          ("follows", SOURCE_FOLLOWS),
                                                                          ("misprint", SOURCE_MISPRINT))},
            "mixed": "; ".join(mixed), "n_mixed": len(mixed)}


def _input_misprints(results, follows):
    """Misprinted X_m or Z_m whose row's L_m follows from them (``follows``) or from Table 1 (a slip)."""
    cells, frame = ev.long_cells(results), ev.cells(results)
    found = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & cells.column.isin(list(_COORDINATE))].itertuples():
        row = ev.row_at(frame, c.table, c.delta_L)
        if (row["L_m_source"] == SOURCE_FOLLOWS) != follows:
            continue
        i, evidence = ev.pose_of(c.table, c.delta_L), ev.misprint(results, c.table, c.delta_L, c.column)
        own = ev.printed_cell(c.table, c.delta_L, c.column)
        places = len(own.split(".")[1])
        consequences = [k for k in ("L_m", "e_L") if row[f"{k}_source"] == SOURCE_FOLLOWS]
        position = int(ev.row_at(ev.printed_rows(), c.table, c.delta_L).position)
        found.append({
            "table": c.table, "dl": ev.dl(c.delta_L), "column": c.column, "own": own, "name": _COORDINATE[c.column],
            "table1_value": ev.table1_cell(i, _COORDINATE[c.column]), "L_a": ev.table1().L_a.iloc[i],
            "L_b": ev.table1().L_b.iloc[i], "consequences": " and ".join(
                f"{ev.HEADS[k]} {ev.printed_cell(c.table, c.delta_L, k)}" for k in consequences),
            "L_m": ev.printed_cell(c.table, c.delta_L, "L_m"), "L_m_recomputed": row.L_m_recomputed,
            "e_L_recomputed": row.e_L_recomputed, "L_m_from_printed_xz": row.L_m_from_printed_xz,
            "low": evidence.low_mm, "high": evidence.high_mm, "cell_low": evidence.cell_low_mm,
            "cell_high": evidence.cell_high_mm, "truncated": bool(evidence.truncated),
            "above": (ev.printed_cell(c.table, None, c.column, position=position - 1)
                      if bool(evidence.one_digit_from_row_above) else ""),
            "rounded": f"{row[f'{c.column}_recomputed']:.{places}f}",
            "from_table1": row["L_m_source"] == SOURCE_TABLE1,
        })
    return found


def input_misprint_follows(results):
    return _input_misprints(results, follows=True)


def input_misprint_slip(results):
    return _input_misprints(results, follows=False)


def mean_misprint(results):
    cells, frame = ev.long_cells(results), ev.cells(results)
    largest = MM_PER_M * frame["e_L_recomputed"].abs().max()
    found = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "mean_length")].itertuples():
        row, i = ev.row_at(frame, c.table, c.delta_L), ev.pose_of(c.table, c.delta_L)
        caption = ev.row_at(ev.printed_rows(), c.table, c.delta_L)
        found.append({
            "table": c.table, "dl": ev.dl(c.delta_L), "mean": ev.printed_cell(c.table, c.delta_L, "mean_length"),
            "delta_L": ev.printed_cell(c.table, c.delta_L, "delta_L"), "caption_L_b": caption.L_b,
            "consequence": row["e_L_source"] == SOURCE_FOLLOWS, "e_L": ev.printed_cell(c.table, c.delta_L, "e_L"),
            "mean_recomputed": row.mean_length_recomputed, "e_L_recomputed": row.e_L_recomputed,
            "mean_from_printed_cells": row.mean_length_from_printed_cells,
            "agree": abs(row.mean_length_from_printed_cells - row.mean_length_recomputed) < 0.5e-9,
            "L_a": ev.table1().L_a.iloc[i], "L_b": ev.table1().L_b.iloc[i],
            "e_L_mm": MM_PER_M * row.e_L_recomputed, "e_L_printed_mm": MM_PER_M * row.e_L_printed,
            "largest": largest,
        })
    return found


def e_L_misprint(results):
    cells, frame = ev.long_cells(results), ev.cells(results)
    bad = cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "e_L")]
    found = []
    for table, group in bad.groupby("table", sort=True):
        rows = [ev.row_at(frame, table, d) for d in group.delta_L]
        same = [set(ev.tables_in(ev.misprint(results, table, d, "e_L").same_in_tables)) for d in group.delta_L]
        copied = sorted(set.intersection(*same))
        positions = [int(ev.row_at(ev.printed_rows(), table, d).position) for d in group.delta_L]
        fine = cells[(cells.table == table) & (cells.column == "e_L") & (cells.source == SOURCE_OWN_INPUTS)]
        fine_rows = [ev.row_at(frame, table, d) for d in fine.delta_L]
        found.append({
            "table": table, "which": ", ".join(ev.dl(d) for d in group.delta_L),
            "values": ", ".join(ev.printed_cell(table, d, "e_L") for d in group.delta_L),
            "copied": copied[0] if copied else "",
            "theirs": ", ".join(ev.printed_cell(copied[0], None, "e_L", position=p) for p in positions) if copied else "",
            "from_cells": ", ".join(f"{r.e_L_from_printed_cells:+.4f}" for r in rows),
            "from_table1": ", ".join(f"{r.e_L_recomputed:+.5f}" for r in rows),
            "table1_mm": ", ".join(f"{MM_PER_M * r.e_L_recomputed:+.2f}" for r in rows),
            "from_xz_mm": ", ".join(f"{MM_PER_M * r.e_L_from_printed_xz:+.2f}" for r in rows),
            "fine": joined("e_L_fine", [{"dl": ev.dl(r.delta_L_m), "e_L": ev.printed_cell(table, r.delta_L_m, "e_L"),
                                         "from_xz_mm": MM_PER_M * r.e_L_from_printed_xz} for r in fine_rows],
                           separator=""),
        })
    return found


def L_m_misprint(results):
    cells, frame = ev.long_cells(results), ev.cells(results)
    bad = cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "L_m")]
    if bad.empty:
        return None
    rows = [ev.row_at(frame, c.table, c.delta_L) for c in bad.itertuples()]
    intervals = [ev.misprint(results, c.table, c.delta_L, "L_m") for c in bad.itertuples()]
    offsets = [MM_PER_M * abs(r.L_m_printed - r.L_m_recomputed) for r in rows]
    tables = sorted(set(bad.table))
    hints = [{"table": c.table, "dl": ev.dl(c.delta_L), "e_L": ev.printed_cell(c.table, c.delta_L, "e_L"),
              "L_m": ev.printed_cell(c.table, c.delta_L, "L_m"), "from_xz": r.L_m_from_printed_xz}
             for c, r in zip(bad.itertuples(), rows) if r["e_L_source"] == SOURCE_OWN_INPUTS]
    return {
        "tables": f"Tables {tables[0]}–{tables[-1]}" if len(tables) > 1 else f"Table {tables[0]}", "n": len(rows),
        "printed": joined("L_m_printed_item", [{"L_m": ev.printed_cell(c.table, c.delta_L, "L_m"), "table": c.table,
                                                "dl": ev.dl(c.delta_L)} for c in bad.itertuples()]),
        "consistent": joined("L_m_consistent_item", [{"recomputed": f"{r.L_m_recomputed:.4f}",
                                                      "from_xz": f"{r.L_m_from_printed_xz:.4f}",
                                                      "differs": f"{r.L_m_from_printed_xz:.4f}" != f"{r.L_m_recomputed:.4f}"}
                                                     for r in rows]),
        "low": min(offsets), "high": max(offsets),
        "common": max(i.low_mm for i in intervals) <= min(i.high_mm for i in intervals),
        "intervals": ", ".join(f"[{i.low_mm:.2f}, {i.high_mm:.2f}]" for i in intervals), "L_d": paper_parameter("L_d"),
        "hints": joined("L_m_hint", hints, separator=""),
    }


def other_misprint(results):
    """Any misprinted cell the errata above do not cover (a ΔL, say): printed against recomputed."""
    cells, frame = ev.long_cells(results), ev.cells(results)
    covered = ("X_m", "Z_m", "mean_length", "e_L", "L_m")
    found = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & ~cells.column.isin(covered)].itertuples():
        row = ev.row_at(frame, c.table, c.delta_L)
        found.append({"table": c.table, "dl": ev.dl(c.delta_L), "head": ev.HEADS[c.column],
                      "printed": ev.printed_cell(c.table, c.delta_L, c.column),
                      "recomputed": row["delta_L_recomputed" if c.column == "delta_L" else f"{c.column}_recomputed"]})
    return found


# --- Sections 4 and 5 --------------------------------------------------------------------------------------------

def no_values(results):
    """An erratum whose wording quotes the paper's text only."""
    return {}


def validation_data(results):
    t1 = ev.table1()
    return {"n": len(t1), "beta_min": t1.beta_deg.min(), "beta_max": t1.beta_deg.max()}


def figure6_count(results):
    per = ev.table1().groupby("L_b").size()
    return {"n": len(per), "low": per.index.min(), "high": per.index.max(),
            "L_b_list": ", ".join(f"{v:.0f}" for v in per.index), "counts": ", ".join(str(n) for n in per),
            "last": per.index.max(), "last_count": per.iloc[-1]}


#: Template id of ``data/errata.csv`` -> the function that reads its values.
BUILDERS = {
    "cmm": no_values, "table1_ratio": table1_ratio, "series_text": series_text,
    "eq12_13": eq12_13, "eq14": eq14, "eq18": eq18, "eq18_beta": eq18_beta,
    "tables_sources": tables_sources, "input_misprint_follows": input_misprint_follows,
    "input_misprint_slip": input_misprint_slip, "mean_misprint": mean_misprint, "e_L_misprint": e_L_misprint,
    "L_m_misprint": L_m_misprint, "other_misprint": other_misprint,
    "equation_references": no_values, "validation_data": validation_data, "proceeding": no_values,
    "figure6_count": figure6_count,
}
