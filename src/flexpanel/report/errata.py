"""The errata: each inconsistency of the paper, what is printed, what is consistent, the evidence, whether decidable.

Every number of the evidence is computed: from the result tables the notebooks wrote
(:mod:`flexpanel.report.results`, given as ``results``), and, where a further
computation is needed, by documented package functions from those tables and from the
transcribed tables in ``data/`` (:func:`derived_evidence`). The paper's printed numbers
are read from ``data/``, with their printed decimals.

``decidable`` says whether the paper's own numbers and text decide the erratum:
``"yes"``; :data:`AMBIGUOUS` where two printed numbers disagree and nothing else the
paper prints tells which of them is wrong; ``"not decidable: ..."`` where the text
cannot tell at all. Where it can be, it is computed from the results (Table 1's ratio
against β, the sources of the cells of Tables 2-6, the unit dependence of Eq 18).

Counts of cells of Tables 2-6 are out of the 90 printed cells (15 rows x 6 columns,
ΔL included): this project's criterion counts every printed number.

Claims of the paper that are not misprints (the end force along X_1 only, k "depending
on the material", "full pose control") are in the claims table
(:mod:`flexpanel.report.claims`), not here.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..backbone.arc import platform_points
from ..backbone.printed import FORM_CHORD, FORM_EQ12, FORM_EQ13_CORRECTED, FORM_EQ13_PRINTED, FORM_EQ18_CORRECTED, \
    FORM_EQ18_NUMERATOR
from ..backbone.tables import MM_PER_M, SOURCE_FOLLOWS, SOURCE_MISPRINT, SOURCE_OWN_INPUTS, SOURCE_TABLE1, SOURCES, \
    TABLES2_6_VALUES, L_m_reproducing_interval, arc_forms_by_pose
from ..data import differs_from_printed, half_unit, load_table1, load_tables2_6, paper_parameter
from ..formatting import below
from ..paper_fk.printed import EQ2_SECOND_FORM, EQ3_SECOND_FORM, EQ5, EQ6_SECOND_BRANCH, EQ6_SECOND_BRANCH_LITERAL, \
    EQ7, EQ7_EQ8, EQ8, SAMPLE_LAMBDA_1, SAMPLE_LAMBDA_2, SAMPLE_LAMBDA_PRINTED_DOMAIN, eq4_family, \
    eq4_printed_sign_zero_force
from .results import RESULTS, ResultMissing, labelled_row, tables2_6_frame

__all__ = ["errata_table", "derived_evidence", "DECIDABLE_YES", "AMBIGUOUS", "NOT_DECIDABLE", "ERRATA_COLUMNS"]

RESIDUAL_TOL = 1e-9  #: a stated tolerance (far above round-off) that a residual zero in theory is checked against

#: Values of the column ``decidable``.
DECIDABLE_YES = "yes"
AMBIGUOUS = "ambiguous: the paper's numbers cannot tell which of the two is wrong"
NOT_DECIDABLE = "not decidable"
#: The columns of :func:`errata_table`.
ERRATA_COLUMNS = ("where", "printed", "consistent", "evidence", "decidable", "notebook")

#: Printed column of Tables 2-6 -> how the paper heads it.
_HEADS = {"delta_L": "ΔL", "X_m": "X_m", "Z_m": "Z_m", "L_m": "L_m", "mean_length": "(L_a + L_b)/2", "e_L": "e_L"}
#: Printed input column -> Table 1's column and the name the text gives it.
_TABLE1_OF = {"X_m": ("x_M", "x_M"), "Z_m": ("z_M", "z_M")}


# --- reading the results and data/ -------------------------------------------------------------------------------

def _require(frame, columns, result):
    """The frame, or ResultMissing naming the columns that a stale ``figures/<result>.csv`` lacks."""
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        notebook = RESULTS.get(result, (result,))[0]
        raise ResultMissing(f"{result}: no column(s) {missing}; rerun notebooks/{notebook}.ipynb (make reproduce)")
    return frame


def _cells(results):
    """Tables 2-6 from the results, one row per printed row, with ``table`` (and each column's ``_source``)."""
    for number in range(2, 7):
        _require(results[f"table{number}"], [f"{c}_source" for c in TABLES2_6_VALUES], f"table{number}")
    return tables2_6_frame(results)


def _long(results):
    """One row per printed cell of Tables 2-6: table, delta_L, column, source (from the results)."""
    return pd.DataFrame([{"table": int(row["table"]), "delta_L": float(row["delta_L_m"]), "column": column,
                          "source": row[f"{column}_source"]} for _, row in _cells(results).iterrows()
                         for column in TABLES2_6_VALUES])


def _at(frame, table, delta_L):
    """The row of ``frame`` (with ``table`` and ``delta_L_m`` or ``delta_L``) of one printed row of Tables 2-6."""
    key = "delta_L_m" if "delta_L_m" in frame.columns else "delta_L"
    rows = frame[(frame["table"] == table) & np.isclose(frame[key], delta_L)]
    if len(rows) != 1:
        raise ResultMissing(f"Tables 2-6: no single row Table {table}, ΔL = {delta_L}")
    return rows.iloc[0]


def _printed(table, delta_L, column):
    """A printed cell of Tables 2-6 as the paper prints it (data/tables2_6.csv, its printed decimals)."""
    printed = load_tables2_6()
    index = _at(printed.reset_index(drop=True), table, delta_L).name
    places = printed.attrs["cell_decimals"][column][index]
    return f"{printed[column].iloc[index]:.{places}f}"


def _t1(row_index, column):
    """A printed cell of Table 1 (data/table1.csv, its printed decimals)."""
    t1 = load_table1()
    return f"{t1[column].iloc[row_index]:.{t1.attrs['cell_decimals'][column][row_index]}f}"


def _t1_index(L_a, L_b):
    t1 = load_table1()
    return int(np.flatnonzero(np.isclose(t1.L_a, L_a) & np.isclose(t1.L_b, L_b))[0])


def _pose_of(table, delta_L):
    """The Table 1 row of a printed row of Tables 2-6 (the caption's L_b and L_b + ΔL, data/)."""
    row = _at(load_tables2_6().reset_index(drop=True), table, delta_L)
    return _t1_index(MM_PER_M * (row.L_b + row.delta_L), MM_PER_M * row.L_b)


def _dl(delta_L):
    """ΔL as Tables 2-6 print it (two decimals, metres)."""
    return f"{delta_L:.2f}"


def _cell_name(table, delta_L, column):
    return f"Table {table} ΔL = {_dl(delta_L)} {_HEADS[column]}"


def _form(results, name):
    return labelled_row(results["arc_printed_forms"], "form", name, result="arc_printed_forms")


def _form_text(results, name):
    row = _form(results, name)
    return f"{row.first_pose_L_m_m:.4f} m ({row.reproduced} of {row.poses} printed L_m)"


def _paper_form(results, equation, lam):
    forms = _require(results["paper_printed_forms"], ["reading", "in printed domain", "corrected (mm)",
                                                      "printed / quadrature"], "paper_printed_forms")
    return labelled_row(forms[np.isclose(forms["lambda"], lam)], "equation", equation, result="paper_printed_forms")


def _mm(value):
    return f"{value:.2f}"


def derived_evidence(results):
    """Frames the evidence quotes besides the result tables, computed by package functions from them and from data/.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``arc_forms_by_pose`` (:func:`flexpanel.backbone.tables.arc_forms_by_pose` on
        Table 1); ``platform_points`` (A and B of each Table 1 pose,
        :func:`flexpanel.backbone.arc.platform_points`, mm); ``eq4_family``
        (:func:`flexpanel.paper_fk.printed.eq4_family` for Table 1's first inputs);
        ``eq4_zero_force`` (:func:`flexpanel.paper_fk.printed.eq4_printed_sign_zero_force`,
        same inputs); ``intervals`` (for every misprinted X_m, Z_m or L_m of the results:
        the interval of x_M, z_M or L_d over which the arc rounds to the row's printed
        L_m, :func:`flexpanel.backbone.tables.L_m_reproducing_interval`, mm, and
        ``cell_low``, ``cell_high``, the range the printed cell itself stands for, mm).
    """
    L_d = paper_parameter("L_d")
    t1 = load_table1()
    (x_A, z_A), (x_B, z_B) = platform_points(t1.x_M.to_numpy(), t1.z_M.to_numpy(), np.radians(t1.beta_deg), L_d)
    first = t1.iloc[0]
    zero = eq4_printed_sign_zero_force(first.L_a, first.L_b, L_d=L_d)
    derived = {
        "arc_forms_by_pose": arc_forms_by_pose(t1, L_d=L_d),
        "platform_points": pd.DataFrame({"L_a": t1.L_a, "L_b": t1.L_b, "x_A": x_A, "z_A": z_A, "x_B": x_B, "z_B": z_B}),
        "eq4_family": eq4_family(first.L_a, first.L_b, L_d=L_d).assign(L_a=first.L_a, L_b=first.L_b),
        "eq4_zero_force": pd.DataFrame([dict(zero, L_a=first.L_a, L_b=first.L_b)]),
    }
    frame, printed = _cells(results), load_tables2_6()
    intervals = []
    for cell in _long(results).itertuples():
        if cell.source != SOURCE_MISPRINT or cell.column not in ("X_m", "Z_m", "L_m"):
            continue
        row = _at(frame, cell.table, cell.delta_L)
        index = _at(printed.reset_index(drop=True), cell.table, cell.delta_L).name
        places = printed.attrs["cell_decimals"]["L_m"][index]
        if cell.column == "L_m":  # which L_d would give the printed L_m from Table 1's point
            x, z, vary = MM_PER_M * row.X_m_recomputed, MM_PER_M * row.Z_m_recomputed, "L_d"
            centre, cell_places = L_d, 0
        else:  # which value of this coordinate would give the printed L_m, the other one as printed
            x, z = MM_PER_M * row.X_m_printed, MM_PER_M * row.Z_m_printed
            vary = _TABLE1_OF[cell.column][0]
            centre = MM_PER_M * row[f"{cell.column}_printed"]
            cell_places = printed.attrs["cell_decimals"][cell.column][index]
        low, high = L_m_reproducing_interval(x, z, row.L_m_printed, places, L_d=L_d, vary=vary)
        half = MM_PER_M * half_unit(cell_places) if cell.column != "L_m" else np.nan
        intervals.append({"table": cell.table, "delta_L": cell.delta_L, "column": cell.column, "vary": vary,
                          "low": low, "high": high, "cell_low": centre - half, "cell_high": centre + half})
    derived["intervals"] = pd.DataFrame(intervals, columns=["table", "delta_L", "column", "vary", "low", "high",
                                                            "cell_low", "cell_high"])
    return derived


def _interval(derived, table, delta_L, column):
    return _at(derived["intervals"][derived["intervals"]["column"] == column], table, delta_L)


# --- Table 1 and the text around it ------------------------------------------------------------------------------

def _table1_ratio(results, derived):
    check = _require(results["table1"], ["beta_from_ratio", "beta_reproducing_ratio"], "table1")
    rounding = check[check["differs"] & ~check["beyond_beta_rounding"]]
    within = "; ".join(f"the printed {_t1(_t1_index(r.L_a, r.L_b), 'ratio_mm_per_deg')} at L_a = {r.L_a:.0f}, "
                       f"L_b = {r.L_b:.0f} also differs from the rounded ΔL/β ({r.ratio_recomputed:.4f}) but lies "
                       "within β's rounding: not an erratum" for r in rounding.itertuples())
    rows = []
    for r in check[check["beyond_beta_rounding"]].itertuples():
        i = _t1_index(r.L_a, r.L_b)
        ratio, beta = _t1(i, "ratio_mm_per_deg"), _t1(i, "beta_deg")
        places = load_table1().attrs["cell_decimals"]["ratio_mm_per_deg"][i]
        fixed_ratio = f"{r.ratio_recomputed:.{places}f}"
        either = np.isfinite(r.beta_reproducing_ratio)
        beta_fix = f"{r.beta_reproducing_ratio:.{load_table1().attrs['cell_decimals']['beta_deg'][i]}f}"
        rows.append({
            "where": f"Table 1, ratio column (L_a = {r.L_a:.0f}, L_b = {r.L_b:.0f})",
            "printed": f"(L_a − L_b)/β_rea = {ratio} mm/deg beside β_rea = {beta}°",
            "consistent": (f"ΔL/β = {r.ratio_recomputed:.4f} mm/deg (β's rounding allows {r.ratio_low:.4f} to "
                           f"{r.ratio_high:.4f}): either the ratio ({fixed_ratio}) or β ({beta_fix}°, which gives "
                           "the printed ratio) is misprinted" if either else
                           f"ΔL/β = {r.ratio_recomputed:.4f} mm/deg: the ratio, {fixed_ratio}"),
            "evidence": (f"ΔL/β = {r.delta_L:.0f}/{beta} = {r.ratio_recomputed:.4f}; any β that rounds to {beta} "
                         f"gives {r.ratio_low:.4f} to {r.ratio_high:.4f}, and the printed {ratio} is outside. "
                         f"ΔL/{ratio} = {r.beta_from_ratio:.3f}°" +
                         (f", which rounds to {beta_fix}° and reproduces the printed ratio; nothing else the paper "
                          "prints depends on this pose's β (Tables 2–6 print none)" if either else
                          ": no β at the printed precision reproduces the printed ratio") +
                         (f". ({within})" if within else "")),
            "decidable": AMBIGUOUS if either else DECIDABLE_YES,
            "notebook": "01",
        })
    return rows


def _series_text(results, derived):
    t1 = load_table1()
    first = t1[t1.series == t1.series.min()]
    return {
        "where": "Section 4, text above Table 1",
        "printed": (f"'For series 1, L_b is at the initial position of {first.L_b.iloc[0]:.0f} mm and L_b changes "
                    f"from {first.L_a.min():.0f} mm to {first.L_a.max():.0f} mm'"),
        "consistent": f"L_a changes from {first.L_a.min():.0f} mm to {first.L_a.max():.0f} mm",
        "evidence": (f"Table 1's series 1 rows have L_b = {first.L_b.iloc[0]:.0f} throughout and L_a = "
                     f"{', '.join(f'{v:.0f}' for v in first.L_a)}; the next sentence says it of series 2 with L_a"),
        "decidable": DECIDABLE_YES,
        "notebook": "01",
    }


def _length_range_text(results, derived):
    t1 = load_table1()
    lengths = pd.concat([t1.L_a, t1.L_b])
    return {
        "where": "Section 4, text above Table 1 (the range of the lengths)",
        "printed": f"'both panels start from {lengths.min():.0f} mm and end at {lengths.max():.0f} mm'",
        "consistent": (f"L_b from {t1.L_b.min():.0f} to {t1.L_b.max():.0f} mm, L_a from {t1.L_a.min():.0f} to "
                       f"{t1.L_a.max():.0f} mm"),
        "evidence": (f"Table 1: L_b takes {', '.join(f'{v:.0f}' for v in sorted(set(t1.L_b)))} mm and L_a "
                     f"{', '.join(f'{v:.0f}' for v in sorted(set(t1.L_a)))} mm; as the text itself explains, L_a "
                     "starts after L_b in every series, so neither panel spans the whole range (minor)"),
        "decidable": DECIDABLE_YES,
        "notebook": "01",
    }


# --- Eqs 12-18 ---------------------------------------------------------------------------------------------------

def _eq12_13(results, derived):
    first = derived["arc_forms_by_pose"].iloc[0]
    top = load_tables2_6().iloc[0]
    L_m = _long(results).query("column == 'L_m'")
    from_table1 = int((L_m.source == SOURCE_TABLE1).sum())
    from_either = int(L_m.source.isin([SOURCE_TABLE1, SOURCE_OWN_INPUTS, SOURCE_FOLLOWS]).sum())
    return {
        "where": "Eqs 12 and 13",
        "printed": ("Eq 12, (L_d/2 − z_o)² = x_M² + (z_M + z_o)², is the circle with centre (0, −z_o); Eq 13, "
                    "z_o = (x_M² + z_M² − L_d²/4)/(2z_M + L_d), solves for a centre at (0, +z_o)"),
        "consistent": ("(z_o + L_d/2)² = x_M² + (z_M − z_o)², the centre at (0, z_o): as the text says ('the center "
                       "coordinate of the arc is 0 in X direction and z_0 in Z direction') and Eqs 13, 15 and 16 use"),
        "evidence": (f"first pose (L_a = {first.L_a:.0f}, L_b = {first.L_b:.0f}): Eq 13 gives z_o = "
                     f"{first.z_o_eq13:.2f} mm, Eq 12 solved as printed {first.z_o_eq12:.2f} mm, and Eq 13's z_o "
                     f"leaves Eq 12's two sides {first.eq12_residual_of_eq13:.1f} mm² apart. The literal chain "
                     f"Eqs 12, 14, 16, 17 gives L_m = {_form_text(results, FORM_EQ12)}; Eqs 13, 14 (corrected), 16, "
                     f"17 give {_form_text(results, FORM_EQ13_CORRECTED)}; Table {int(top.table)} prints "
                     f"{_printed(int(top.table), top.delta_L, 'L_m')} m. Of the {len(L_m)} printed L_m, "
                     f"{from_table1} round from Table 1's mm and {from_either} from Table 1 or from the table's own "
                     "printed X_m, Z_m"),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }


def _eq14(results, derived):
    first = derived["arc_forms_by_pose"].iloc[0]
    return {
        "where": "Eq 14 (and Eq 18's factor)",
        "printed": ("r = −(z_o − L_d/2); the sentence before it ('subtracting z_0 by the half of the distance between "
                    "the two panels') and Eq 18's factor L_d/2 − z_o carry the same sign"),
        "consistent": "r = −(z_o + L_d/2) = |z_o + L_d/2|: the centre (0, z_o) lies below M'(0, −L_d/2)",
        "evidence": (f"first pose: with Eq 13's z_o, Eq 14 gives {first.r_eq14_printed_eq13:.2f} mm, r + L_d for the "
                     f"radius r = {first.r_corrected:.2f} mm; with Eq 12's z_o, {first.r_eq14_printed_eq12:.2f} mm "
                     f"= −r. Eqs 13, 14 as printed, 16, 17 give L_m = {_form_text(results, FORM_EQ13_PRINTED)}; Eq "
                     f"18 with its numerator re-read and its factor as printed gives "
                     f"{_form_text(results, FORM_EQ18_NUMERATOR)}; corrected, "
                     f"{_form_text(results, FORM_EQ13_CORRECTED)}"),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }


def _eq18(results, derived):
    first = derived["arc_forms_by_pose"].iloc[0]
    unsound = not np.isclose(first.L_m_eq18_printed_mm, first.L_m_eq18_printed_m, rtol=1e-9)
    return {
        "where": "Eq 18, arctan numerator",
        "printed": ("'2x_M z_M + L_d' (as the text version prints it: mm² + mm, not dimensionally sound, so it has to "
                    "be re-read to be evaluated; the factor L_d/2 − z_o is Eq 14's sign, in the erratum of Eq 14)"),
        "consistent": "x_M(2z_M + L_d): the arctan's argument is then Eq 16's x_M/(z_M − z_o)",
        "evidence": (f"as printed, the value depends on the unit: first pose {first.L_m_eq18_printed_mm:.4f} m with "
                     f"x_M, z_M, L_d in mm, {first.L_m_eq18_printed_m:.4f} m with them in m. Re-read, with the "
                     f"factor as printed it gives {_form_text(results, FORM_EQ18_NUMERATOR)}, as Eqs 13, 14, 16, 17 "
                     f"as printed do; with the factor corrected too, {_form_text(results, FORM_EQ18_CORRECTED)}. The "
                     "text version may have garbled the numerator; the paper alone cannot tell"),
        "decidable": (DECIDABLE_YES if unsound else
                      f"{NOT_DECIDABLE}: the printed form gives the same value in mm and m"),
        "notebook": "02",
    }


def _eq18_beta(results, derived):
    return {
        "where": "Section 4, the sentence before Eq 18",
        "printed": "'the arc length of the middle backbone can be expressed in terms of (x_M, z_M), β and L_d'",
        "consistent": "in terms of (x_M, z_M) and L_d: Eq 18 has no β",
        "evidence": (f"the arc from M'(0, −L_d/2), tangent to X, through M is fixed by the position alone: Eq 18 "
                     f"(corrected), of x_M, z_M and L_d only, gives the first pose "
                     f"{_form_text(results, FORM_EQ18_CORRECTED)}; so does the chord form: "
                     f"{_form_text(results, FORM_CHORD)}"),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }


def _eq9_10_reference(results, derived):
    return {
        "where": "Section 4, text before Eq 18",
        "printed": "'the position of the moving platform x_M and z_M were calculated by using Equations (9) and (10)'",
        "consistent": "by Eq 9; Eq 10 gives β",
        "evidence": ("Eq 9 is the mean of A and B, x_M and z_M; Eq 10 is the tip angle β, which Tables 2–6 do not "
                     "print (their columns: ΔL, X_m, Z_m, L_m, (L_a + L_b)/2, e_L) (minor)"),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }


# --- Tables 2-6 --------------------------------------------------------------------------------------------------

def _tables_sources(results, derived):
    cells = _long(results)
    frame = _cells(results)
    counts = cells["source"].value_counts().reindex(SOURCES, fill_value=0)
    n_rows, n_columns = len(frame), len(TABLES2_6_VALUES)

    def listed(source):
        return "; ".join(_cell_name(c.table, c.delta_L, c.column) for c in cells[cells.source == source].itertuples())

    printed = load_tables2_6().reset_index(drop=True)
    mixed = []  # round from Table 1 but from none of their own printed inputs
    candidates = {"L_m": ["L_m_from_printed_xz"], "mean_length": ["mean_length_from_printed_cells"],
                  "e_L": ["e_L_from_printed_xz", "e_L_from_printed_cells"]}
    for c in cells[cells.source == SOURCE_TABLE1].itertuples():
        if c.column not in candidates:
            continue
        row, index = _at(frame, c.table, c.delta_L), _at(printed, c.table, c.delta_L).name
        places = printed.attrs["cell_decimals"][c.column][index]
        if all(differs_from_printed(printed[c.column].iloc[index], row[name], places) for name in candidates[c.column]):
            mixed.append(_cell_name(c.table, c.delta_L, c.column))
    return {
        "where": f"Tables 2–6, all {len(cells)} printed cells",
        "printed": ("'x_M and z_M were calculated … We further determined the center of the middle backbone and the "
                    "radius by Equations (13) and (14), and angle θ and the middle backbone length L_m by Equations "
                    "(16) and (17)': every cell from the measured poses"),
        "consistent": "every cell from Table 1's measured millimetres, at its printed precision",
        "evidence": (f"of the {len(cells)} printed cells ({n_rows} rows × {n_columns} columns, ΔL included: this "
                     f"project's criterion counts every printed cell), {counts[SOURCE_TABLE1]} round from Table 1's "
                     f"mm; {counts[SOURCE_OWN_INPUTS]} only from the table's own printed, rounded inputs, which are "
                     f"sound ({listed(SOURCE_OWN_INPUTS)}); {counts[SOURCE_FOLLOWS]} follow from a misprint of their "
                     f"row ({listed(SOURCE_FOLLOWS)}); {counts[SOURCE_MISPRINT]} are misprints, reproducible from "
                     f"neither ({listed(SOURCE_MISPRINT)}: the errata below). "
                     + (f"{len(mixed)} cells round from Table 1 but not from their own rounded inputs "
                        f"({'; '.join(mixed)}): the tables mix unrounded and rounded inputs" if mixed else "")),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }


def _one_digit_from_row_above(table, delta_L, column):
    """The printed cell of the row above in the same table, if the two differ in exactly one digit; else None."""
    printed = load_tables2_6().reset_index(drop=True)
    index = _at(printed, table, delta_L).name
    if index == 0 or printed.table.iloc[index - 1] != table:
        return None
    here, above = _printed(table, delta_L, column), _printed(table, printed.delta_L.iloc[index - 1], column)
    if len(here) != len(above) or sum(a != b for a, b in zip(here, above)) != 1:
        return None
    return above


def _input_misprints(results, derived):
    """A misprinted X_m or Z_m: which of the two printed values (Tables 2-6, Table 1) the row's L_m follows."""
    cells, frame = _long(results), _cells(results)
    rows = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & cells.column.isin(list(_TABLE1_OF))].itertuples():
        row = _at(frame, c.table, c.delta_L)
        t1_column, name = _TABLE1_OF[c.column]
        i = _pose_of(c.table, c.delta_L)
        lm_source = row["L_m_source"]
        interval = _interval(derived, c.table, c.delta_L, c.column)
        own = _printed(c.table, c.delta_L, c.column)
        table1_value = _t1(i, t1_column)
        places = len(own.split(".")[1])
        rounded = f"{row[f'{c.column}_recomputed']:.{places}f}"
        follows = lm_source == SOURCE_FOLLOWS
        above = _one_digit_from_row_above(c.table, c.delta_L, c.column)
        scaled = row[f"{c.column}_recomputed"] * 10**places
        truncated = (np.isclose(np.trunc(scaled) / 10**places, float(own))
                     and not np.isclose(np.round(scaled), np.trunc(scaled)))
        consequences = [col for col in ("L_m", "e_L") if row[f"{col}_source"] == SOURCE_FOLLOWS]
        pose = f"Table 1, L_a = {load_table1().L_a.iloc[i]:.0f}, L_b = {load_table1().L_b.iloc[i]:.0f}"
        printed = (f"{c.column} = {own} m (Table {c.table}, ΔL = {_dl(c.delta_L)}) against {name} = {table1_value} mm "
                   f"({pose})")
        if consequences:
            printed += ("; the row's " + " and ".join(f"{_HEADS[k]} {_printed(c.table, c.delta_L, k)}"
                                                       for k in consequences) + f" follow from {own}")
        where_L = (f"the printed L_m {_printed(c.table, c.delta_L, 'L_m')} needs {name} in [{interval.low:.2f}, "
                   f"{interval.high:.2f}] mm (the row's other coordinate as printed)")
        if follows:
            rows.append({
                "where": f"Table {c.table}, ΔL = {_dl(c.delta_L)} m, {c.column} (against Table 1)",
                "printed": printed,
                "consistent": (f"one of the two; with Table 1's value L_m = {row.L_m_recomputed:.4f} m, "
                               f"e_L = {row.e_L_recomputed:+.4f} m"),
                "evidence": (f"{where_L}: it holds {own} and not Table 1's {table1_value} mm, so {own} went into "
                             f"the computation of L_m (the arc through the printed point: "
                             f"{row.L_m_from_printed_xz:.5f} m), and a slip made only in setting the table is "
                             "excluded. Which measured value is right, nothing else the paper prints tells"
                             + (f" ({own} differs from the row above, {above}, in one digit: a plausible slip, not a "
                                "proof)" if above else "")),
                "decidable": AMBIGUOUS,
                "notebook": "02",
            })
        else:
            rows.append({
                "where": f"Table {c.table}, ΔL = {_dl(c.delta_L)} m, {c.column}",
                "printed": printed,
                "consistent": f"Table 1's {name} rounded to the printed decimals: {rounded} m",
                "evidence": (f"the row's L_m {_printed(c.table, c.delta_L, 'L_m')} is the arc through Table 1's point "
                             f"({row.L_m_recomputed:.5f} m), not through the printed X_m, Z_m "
                             f"({row.L_m_from_printed_xz:.5f} m); {where_L}, which excludes all of "
                             f"[{interval.cell_low:.2f}, {interval.cell_high:.2f}] mm that {own} stands for: the "
                             f"printed cell is a slip in setting the table"
                             + (f" ({table1_value} mm truncated instead of rounded)" if truncated else "")),
                "decidable": DECIDABLE_YES if lm_source == SOURCE_TABLE1 else AMBIGUOUS,
                "notebook": "02",
            })
    return rows


def _mean_misprints(results, derived):
    cells, frame = _long(results), _cells(results)
    largest = MM_PER_M * frame["e_L_recomputed"].abs().max()
    rows = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "mean_length")].itertuples():
        row = _at(frame, c.table, c.delta_L)
        printed = load_tables2_6().reset_index(drop=True)
        caption = _at(printed, c.table, c.delta_L)
        i = _pose_of(c.table, c.delta_L)
        agree = not differs_from_printed(row.mean_length_from_printed_cells, row.mean_length_recomputed, 9)
        consequence = row["e_L_source"] == SOURCE_FOLLOWS
        rows.append({
            "where": f"Table {c.table}, ΔL = {_dl(c.delta_L)} m, (L_a + L_b)/2",
            "printed": (f"(L_a + L_b)/2 = {_printed(c.table, c.delta_L, 'mean_length')} m for ΔL = "
                        f"{_printed(c.table, c.delta_L, 'delta_L')} m and the caption's L_b = {caption.L_b:.2f} m"
                        + (f"; the row's e_L {_printed(c.table, c.delta_L, 'e_L')} follows from it" if consequence
                           else "")),
            "consistent": f"{row.mean_length_recomputed:.4f} m; e_L = {row.e_L_recomputed:+.4f} m",
            "evidence": (f"the caption's L_b and the printed ΔL give {row.mean_length_from_printed_cells:.4f} m, "
                         + ("as " if agree else "and ") +
                         f"Table 1's L_a = {load_table1().L_a.iloc[i]:.0f}, L_b = {load_table1().L_b.iloc[i]:.0f} mm "
                         f"give {row.mean_length_recomputed:.4f} m; e_L is then "
                         f"{MM_PER_M * row.e_L_recomputed:+.2f} mm, not the printed {MM_PER_M * row.e_L_printed:+.1f} "
                         f"mm (the largest recomputed |e_L| of Tables 2–6 is {largest:.2f} mm)"),
            "decidable": DECIDABLE_YES if agree else AMBIGUOUS,
            "notebook": "02, 04",
        })
    return rows


def _e_L_misprints(results, derived):
    cells, frame = _long(results), _cells(results)
    printed = load_tables2_6().reset_index(drop=True)
    bad = cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "e_L")]
    rows = []
    for table, group in bad.groupby("table", sort=True):
        own = printed[printed.table == table].reset_index(drop=True)
        positions = [int(np.flatnonzero(np.isclose(own.delta_L, d))[0]) for d in group.delta_L]
        values = [_printed(table, d, "e_L") for d in group.delta_L]
        theirs_at = lambda other: [_printed(other, printed[printed.table == other].delta_L.iloc[p], "e_L")  # noqa: E731
                                   for p in positions]
        copied = []  # another table whose e_L at the same positions are the same printed values
        for other, theirs in printed[printed.table != table].groupby("table"):
            theirs = theirs.reset_index(drop=True)
            if len(theirs) > max(positions) and all(
                    _printed(int(other), theirs.delta_L[p], "e_L") == v for p, v in zip(positions, values)):
                copied.append(int(other))
        sources = [_at(frame, table, d) for d in group.delta_L]
        fine = cells[(cells.table == table) & (cells.column == "e_L") & (cells.source == SOURCE_OWN_INPUTS)]
        fine_rows = [_at(frame, table, d) for d in fine.delta_L]
        which = ", ".join(_dl(d) for d in group.delta_L)
        rows.append({
            "where": f"Table {table}, e_L (ΔL = {which})",
            "printed": (f"e_L = {', '.join(values)}"
                        + (f", identical to Table {copied[0]}'s at the same rows ({', '.join(theirs_at(copied[0]))})"
                           if copied else "")),
            "consistent": ("L_m − (L_a + L_b)/2 of the table's own rows: "
                           f"{', '.join(f'{r.e_L_from_printed_cells:+.4f}' for r in sources)} (from Table 1: "
                           f"{', '.join(f'{r.e_L_recomputed:+.5f}' for r in sources)})"),
            "evidence": (f"neither Table 1 ({', '.join(f'{MM_PER_M * r.e_L_recomputed:+.2f}' for r in sources)} mm), "
                         "nor "
                         "the row's printed L_m − mean "
                         f"({', '.join(f'{r.e_L_from_printed_cells:+.4f}' for r in sources)} m), nor the arc through "
                         "the printed X_m, Z_m "
                         f"({', '.join(f'{MM_PER_M * r.e_L_from_printed_xz:+.2f}' for r in sources)} mm) gives them"
                         + (f"; they repeat Table {copied[0]}'s" if copied else "")
                         + "".join(f"; the row ΔL = {_dl(r.delta_L_m)} ({_printed(table, r.delta_L_m, 'e_L')}) is the "
                                   f"arc through its printed X_m, Z_m minus the printed mean "
                                   f"({MM_PER_M * r.e_L_from_printed_xz:+.2f} mm): not an erratum" for r in fine_rows)),
            "decidable": DECIDABLE_YES,
            "notebook": "02",
        })
    return rows


def _L_m_misprints(results, derived):
    cells, frame = _long(results), _cells(results)
    bad = cells[(cells.source == SOURCE_MISPRINT) & (cells.column == "L_m")]
    if bad.empty:
        return []
    rows = [_at(frame, c.table, c.delta_L) for c in bad.itertuples()]
    intervals = [_interval(derived, c.table, c.delta_L, "L_m") for c in bad.itertuples()]
    offsets = [MM_PER_M * abs(r.L_m_printed - r.L_m_recomputed) for r in rows]
    common = max(i.low for i in intervals) <= min(i.high for i in intervals)
    L_d = paper_parameter("L_d")
    tables = sorted(set(bad.table))
    e_L_own = [(c, r) for c, r in zip(bad.itertuples(), rows) if r["e_L_source"] == SOURCE_OWN_INPUTS]
    return [{
        "where": (f"Tables {tables[0]}–{tables[-1]}" if len(tables) > 1 else f"Table {tables[0]}")
        + f", L_m ({len(rows)} cells)",
        "printed": "; ".join(f"{_printed(c.table, c.delta_L, 'L_m')} (Table {c.table}, ΔL = {_dl(c.delta_L)})"
                             for c in bad.itertuples()),
        "consistent": ("the arc through the row's pose: "
                       + "; ".join(f"{r.L_m_recomputed:.4f}" + (f" ({r.L_m_from_printed_xz:.4f} from the printed "
                                                                         "X_m, Z_m)" if f"{r.L_m_from_printed_xz:.4f}"
                                                                         != f"{r.L_m_recomputed:.4f}" else "")
                                   for r in rows)),
        "evidence": (f"off by {min(offsets):.2f} to {max(offsets):.2f} mm, more than the rounding of either source; "
                     + ("no single" if not common else "one") + " L_d reproduces them: the L_d that would are "
                     + ", ".join(f"[{i.low:.2f}, {i.high:.2f}]" for i in intervals) + f" mm (L_d = {L_d:.0f} mm)"
                     + "".join(f"; the printed e_L of Table {c.table}, ΔL = {_dl(c.delta_L)} "
                               f"({_printed(c.table, c.delta_L, 'e_L')}) follows the arc through the printed X_m, Z_m, "
                               f"not the printed L_m: a hint that {_printed(c.table, c.delta_L, 'L_m')} is a slip for "
                               f"{r.L_m_from_printed_xz:.4f}" for c, r in e_L_own)),
        "decidable": DECIDABLE_YES,
        "notebook": "02",
    }]


def _other_misprints(results, derived):
    """Any misprinted cell the errata above do not cover (a ΔL, say): printed against recomputed."""
    cells, frame = _long(results), _cells(results)
    covered = ("X_m", "Z_m", "mean_length", "e_L", "L_m")
    rows = []
    for c in cells[(cells.source == SOURCE_MISPRINT) & ~cells.column.isin(covered)].itertuples():
        row = _at(frame, c.table, c.delta_L)
        recomputed = row["delta_L_recomputed"] if c.column == "delta_L" else row[f"{c.column}_recomputed"]
        rows.append({"where": _cell_name(c.table, c.delta_L, c.column),
                     "printed": _printed(c.table, c.delta_L, c.column),
                     "consistent": f"{recomputed:.4f} (Table 1)",
                     "evidence": f"Table 1 gives {recomputed:.5f}, which does not round to the printed value",
                     "decidable": DECIDABLE_YES, "notebook": "02"})
    return rows


# --- Sections 4 and 5 --------------------------------------------------------------------------------------------

def _equation_references(results, derived):
    return {
        "where": "Sections 4–5, equation references",
        "printed": ("'Equation (19) is first used to determine L_m, and then Equation (22) and Equation (23) are "
                    "used'; 'From Equations (20) and (21), we can now solve the panel lengths'"),
        "consistent": "Eq 18 for L_m, then Eqs 21 and 22; 'From Eqs 19 and 20'",
        "evidence": ("the paper displays Eqs 1–22 and no Eq 23; L_m of a given pose is Eq 18's, and Eqs 21–22 are the "
                     "solution of Eqs 19–20: every one of these references is one higher than the equation it needs, "
                     "as a shift of the numbering would make it"),
        "decidable": DECIDABLE_YES,
        "notebook": "04",
    }


def _validation_data(results, derived):
    t1 = load_table1()
    return {
        "where": "Section 5, the data of the validation",
        "printed": "'To validate the proposed method, we use the experiment data recorded in Tables 2–6'",
        "consistent": "Table 1 (with Tables 2–6)",
        "evidence": (f"Eqs 21–22 need β, which only Table 1 prints ({len(t1)} values, {t1.beta_deg.min():.2f}° to "
                     f"{t1.beta_deg.max():.2f}°); Tables 2–6 print ΔL, X_m, Z_m, L_m, (L_a + L_b)/2 and e_L"),
        "decidable": DECIDABLE_YES,
        "notebook": "04",
    }


def _figure6_count(results, derived):
    t1 = load_table1()
    per = t1.groupby("L_b").size()
    return {
        "where": "Section 5, Figure 6",
        "printed": "'Figure 6 has four small figures covering four cases of different L_b'",
        "consistent": (f"{len(per)} values of L_b in Table 1 and Tables 2–6 ({per.index.min():.0f} to "
                       f"{per.index.max():.0f} mm), or Figure 6 leaves one out"),
        "evidence": (f"Table 1 has L_b = {', '.join(f'{v:.0f}' for v in per.index)} mm with "
                     f"{', '.join(str(n) for n in per)} poses; L_b = {per.index.max():.0f} mm has "
                     f"{per.iloc[-1]} pose"),
        "decidable": (f"{NOT_DECIDABLE}: the text version holds no figure, so it cannot tell whether Figure 6 leaves "
                      f"out L_b = {per.index.max():.0f} mm or the count is wrong"),
        "notebook": "04",
    }


# --- Section 2: Eqs 1-10 and Eq 4 --------------------------------------------------------------------------------

def _eq2_domain(results, derived):
    inside = _paper_form(results, EQ2_SECOND_FORM, SAMPLE_LAMBDA_PRINTED_DOMAIN)
    right = _paper_form(results, EQ2_SECOND_FORM, SAMPLE_LAMBDA_1)
    family = derived["eq4_family"]
    return {
        "where": "Eq 2, domain",
        "printed": f"[{inside['printed domain']}]",
        "consistent": "λ₁ ≥ 1 (λ₁ = 1: zero base curvature), as Eqs 5 and 7 print (λ₁ > 1)",
        "evidence": (f"at λ₁ = {inside['lambda']:g}, inside the printed domain, 1/√(λ₁ − cos θ) is not real from "
                     f"θ = 0 ({'no quadrature' if np.isnan(inside['quadrature (mm)']) else 'quadrature exists'}), "
                     f"and the printed modulus √(2/(1+λ₁)) is {inside['printed modulus']:.4f} > 1; at "
                     f"λ₁ = {right['lambda']:g}, outside it, the second form gives {right['printed (mm)']:.4f} mm, "
                     f"the quadrature {right['quadrature (mm)']:.4f} mm; the poses that Eq 4's own equations give "
                     f"for L_a = {family.L_a.iloc[0]:.0f}, L_b = {family.L_b.iloc[0]:.0f} have "
                     f"λ₁ = {family.lambda_1.min():.3f} to {family.lambda_1.max():.3f}"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _lambda_definition(results, derived):
    return {
        "where": "Eqs 2–3, definition of λ",
        "printed": "'λ_i = k_{i,L_i} − cos θ_{i,L_i}, k_{i,L_i} = M²_{l,L_i}/(2F_xEI)', for i = 1 and 2",
        "consistent": "λ₁ = k₁ + cos θ_{1,L_1} (panel 1), λ₂ = k₂ − cos θ_{2,L_2} (panel 2)",
        "evidence": ("from the first integrals θ'² = (2F_x/EI)(λ₁ − cos θ) and (2F_x/EI)(λ₂ + cos θ) at s = L; Eq 4's "
                     "own end moment √(2F_xEI(λ₁ − cos θ_{1,L_1})) is M₁ only if λ₁ = k₁ + cos θ₁: with the printed "
                     "definition λ₁ − cos θ₁ = k₁ − 2 cos θ₁"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq3_second_form(results, derived):
    low, high = SAMPLE_LAMBDA_2
    inside = _paper_form(results, EQ3_SECOND_FORM, SAMPLE_LAMBDA_PRINTED_DOMAIN)
    below, above = _paper_form(results, EQ3_SECOND_FORM, low), _paper_form(results, EQ3_SECOND_FORM, high)
    agree = all(r["corrected = quadrature"] for r in (inside, below, above))
    return {
        "where": "Eq 3, second form",
        "printed": "√(2EI/F_x)·(1/√(λ₂ + 1))·F(θ_{2,L_2}/2, √((1 + λ₂)/2))",
        "consistent": ("for λ₂ > 1, the modulus √(2/(1 + λ₂)), as in Eq 6's first branch; for |λ₂| < 1, "
                       "√(EI/F_x)·F(arcsin√((1 − cos θ₂)/(1 + λ₂)), √((1 + λ₂)/2))"),
        "evidence": (f"at λ₂ = {inside['lambda']:g}, inside the printed domain, θ = {inside['theta (rad)']:g} rad: "
                     f"printed {inside['printed (mm)']:.2f} mm, quadrature of the first form "
                     f"{inside['quadrature (mm)']:.2f} mm; at λ₂ = {below['lambda']:g} and {above['lambda']:g}: "
                     f"{below['printed (mm)']:.2f} and {above['printed (mm)']:.2f} mm against "
                     f"{below['quadrature (mm)']:.2f} and {above['quadrature (mm)']:.2f} mm"
                     + ("; the consistent forms equal the quadrature at all three" if agree else "")),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq3_domain_subscript(results, derived):
    return {
        "where": "Eq 3, domain (subscript)",
        "printed": "'0 ≤ θ_{2,L_1} ≤ π/2'",
        "consistent": "0 ≤ θ_{2,L_2} ≤ π/2: panel 2's end slope",
        "evidence": ("Eq 3 integrates dθ₂ from 0 to θ_{2,L_2}, its own upper limit; L_1 is panel 1's length, and "
                     "Eq 2's domain bounds θ_{1,L_1}"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq3_domain_lambda(results, derived):
    low, _ = SAMPLE_LAMBDA_2
    below = _paper_form(results, EQ6_SECOND_BRANCH, low)
    inside = _paper_form(results, EQ6_SECOND_BRANCH, SAMPLE_LAMBDA_PRINTED_DOMAIN)
    family = derived["eq4_family"]
    return {
        "where": "Eq 3, domain (λ₂)",
        "printed": "'1 > λ₂ > 0'",
        "consistent": "λ₂ > −1, with θ_{2,L_2} ≤ arccos(−λ₂) where |λ₂| < 1 (no inflection)",
        "evidence": (f"the first integral θ'² = (2F_x/EI)(λ₂ + cos θ) is real from θ = 0 for every λ₂ > −1: up to "
                     f"{below['first-form θ bound (rad)']:.4f} rad at λ₂ = {below['lambda']:g}, "
                     f"{inside['first-form θ bound (rad)']:.4f} rad at λ₂ = {inside['lambda']:g}; Eq 6 itself has "
                     "the branches λ₂ > 1 and 0 < |λ₂| < 1, negative λ₂ included; the poses that Eq 4's own "
                     f"equations give for L_a = {family.L_a.iloc[0]:.0f}, L_b = {family.L_b.iloc[0]:.0f} have "
                     f"λ₂ = {family.lambda_2.min():.3f} to {family.lambda_2.max():.3f}"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq5(results, derived):
    row = _paper_form(results, EQ5, SAMPLE_LAMBDA_1)
    return {
        "where": "Eq 5",
        "printed": ("x₁ = √(2EI/(F_x(λ₁ + 1)))·{(1 − λ₁)Π(arcsin√(…), √(2/(1 + λ₁)))}: a single term, and Π printed "
                    "with two arguments ('\\prod' in the text version); to be evaluated, "
                    f"{row['reading']}"),
        "consistent": "√(2EI/(F_x(λ₁ + 1)))·{λ₁F(φ, k) + (1 − λ₁)Π(k²; φ, k)}: the term λ₁F is missing",
        "evidence": (f"λ₁ = {row['lambda']:g}, θ = {row['theta (rad)']:g} rad: the quadrature of x = ∫cos θ ds is "
                     f"{row['quadrature (mm)']:.2f} mm; the printed term alone {row['printed (mm)']:.2f} mm (negative "
                     f"on the printed domain λ₁ > 1, where x > 0); with the term λ₁F, {row['corrected (mm)']:.2f} mm"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq6_prefactor(results, derived):
    low, _ = SAMPLE_LAMBDA_2
    restored = [_paper_form(results, EQ6_SECOND_BRANCH, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low)]
    literal = [_paper_form(results, EQ6_SECOND_BRANCH_LITERAL, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low)]
    ratios = [r["printed / quadrature"] for r in restored]
    root_two = all(np.isclose(q, np.sqrt(2), rtol=1e-9) for q in ratios)
    return {
        "where": "Eq 6, second branch, prefactor",
        "printed": ("x₂ = √(2EI/F_x){2E(arcsin√((1 − cos θ₂)/(λ₂ + 1)), k′) − F(√((1 − cos θ₂)/(λ₂ + 1)), k′)}, "
                    "k′ = √((1 + λ₂)/2): the F's amplitude is printed without arcsin, and is re-read with it (as in "
                    "the E term) to be evaluated"),
        "consistent": "√(EI/F_x){2E(b, k′) − F(b, k′)}, b = arcsin√((1 − cos θ₂)/(λ₂ + 1))",
        "evidence": (f"with the arcsin restored, printed / quadrature = "
                     + " and ".join(f"{q:.6f} at λ₂ = {r['lambda']:g}" for q, r in zip(ratios, restored))
                     + (": √2 exactly, the prefactor's factor" if root_two else "")
                     + "; read literally, " + " and ".join(f"{r['printed / quadrature']:.6f}" for r in literal)),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq6_domain(results, derived):
    low, _ = SAMPLE_LAMBDA_2
    inside, below = (_paper_form(results, EQ6_SECOND_BRANCH, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low))
    return {
        "where": "Eq 6, second branch, domain",
        "printed": "'0 ≤ θ_{2,L_2} ≤ arcsin(−λ₂)'",
        "consistent": "θ_{2,L_2} ≤ arccos(−λ₂), where λ₂ + cos θ₂ reaches 0",
        "evidence": (f"for 0 < λ₂ < 1 the printed bound is negative ({inside['printed θ bound (rad)']:.4f} rad at "
                     f"λ₂ = {inside['lambda']:g}) while the first form is real up to "
                     f"{inside['first-form θ bound (rad)']:.4f} rad; at λ₂ = {below['lambda']:g}: "
                     f"{below['printed θ bound (rad)']:.4f} against {below['first-form θ bound (rad)']:.4f} rad (this "
                     f"project's sample θ = {below['theta (rad)']:g} rad lies outside the printed bound and inside the "
                     "first form's)"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq8(results, derived):
    low, high = SAMPLE_LAMBDA_2
    gap = _paper_form(results, EQ7_EQ8, low)
    eq7 = _paper_form(results, EQ7, SAMPLE_LAMBDA_1)
    eq8 = [_paper_form(results, EQ8, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low, high)]
    points = derived["platform_points"]
    L_d = paper_parameter("L_d")
    return {
        "where": "Eq 8",
        "printed": "z₂ = √(2EI/F_x)(√(λ₂ + cos θ_{2,L_2}) − √(λ₂ + 1)) − L_d",
        "consistent": "z₂ = √(2EI/F_x)(√(λ₂ + 1) − √(λ₂ + cos θ_{2,L_2})) − L_d: both panels bend to the same side",
        "evidence": (f"with θ in [0, π/2], Eq 7 gives z₁ ≥ 0 and Eq 8 z₂ ≤ −L_d, so z₁ − z₂ > L_d for any bend: "
                     f"{gap['printed (mm)']:.2f} mm at λ₁ = {eq7['lambda']:g}, λ₂ = {gap['lambda']:g}, "
                     f"θ = {gap['theta (rad)']:g} rad (corrected, {gap['corrected (mm)']:.2f} mm), against "
                     f"|AB| = L_d = {L_d:.0f} mm of Eq 4; Eq 8 against its quadrature: "
                     + ", ".join(f"{r['printed / quadrature']:.6f} at λ₂ = {r['lambda']:g}" for r in eq8)
                     + ". Eq 1's (−1)^i makes the end forces equal and opposite on a common θ sense, so with Eq 7's A "
                     "toward +Z the slip is Eq 8's. As printed, Eqs 1, 2 and 7 describe the mirror of the experiment: "
                     f"Table 1's A ends at z = {points.z_A.min():.1f} to {points.z_A.max():.1f} mm (Eq 7: z₁ ≥ 0), "
                     "pushed (Figure 4b); the symmetry the paper states allows it, but it is not said"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _figure2_caption(results, derived):
    return {
        "where": "Figure 2, caption",
        "printed": "'M_{1,L_1} and M_{2,L_2} are moments generated by the bending of top panel A'",
        "consistent": "'… by the bending of panels A and B'",
        "evidence": "Eq 1's text: 'i=1 stands for panel A and i=2 for panel B', so M_{2,L_2} is panel B's end moment",
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _frames_of_B(results, derived):
    return {
        "where": "Section 2.1, the frame of point B",
        "printed": ("'x_2, z_2 the coordinates of the end point of the bottom panel (point B), in their respective "
                    "coordinate frames'"),
        "consistent": "in the frame of C (panel A's base), the common frame that Eq 8's '− L_d' and Eqs 9–10 need",
        "evidence": ("Eq 8 subtracts L_d, the offset of D from C along Z, and Eqs 9–10 take the mean and the "
                     "difference of (x_1, z_1) and (x_2, z_2): both only make sense in one frame"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _end_points_count(results, derived):
    points, t1 = derived["platform_points"].iloc[0], load_table1()
    return {
        "where": "Section 2.2, end",
        "printed": ("'for given robot's posture (x_M, z_M) and β, though x_1, x_2, z_1 and z_2 can be determined by "
                    "Equations (9) and (10)'"),
        "consistent": "by Eqs 9 and 10 and |AB| = L_d (Eq 4's third constraint)",
        "evidence": ("Eqs 9 and 10 are three equations (x_M, z_M, β) for the four coordinates; with |AB| = L_d they "
                     f"give A and B, e.g. for Table 1's first pose (L_a = {t1.L_a.iloc[0]:.0f}, "
                     f"L_b = {t1.L_b.iloc[0]:.0f}) A = ({points.x_A:.2f}, {points.z_A:.2f}) mm, "
                     f"B = ({points.x_B:.2f}, {points.z_B:.2f}) mm (minor)"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq4_count(results, derived):
    family = derived["eq4_family"]
    slopes = family.slope_difference_deg.abs()
    return {
        "where": "Eq 4, unknowns and equations",
        "printed": ("min f(F_x, θ_{1,L_1}, θ_{2,L_2}, λ₁, λ₂) subject to the two length integrals and "
                    "√((x_1 − x_2)² + (z_1 − z_2)²) − L_d = 0"),
        "consistent": "add θ_{1,L_1} = θ_{2,L_2}: both panels are clamped to the one rigid platform",
        "evidence": ("five unknowns against three constraints and a zero objective, a one-parameter family: for "
                     f"L_a = {family.L_a.iloc[0]:.0f}, L_b = {family.L_b.iloc[0]:.0f} (Table 1's first inputs), each "
                     f"of F_xL_d²/EI = {', '.join(f'{p:g}' for p in family.F_Ld2_per_EI)} gives a pose meeting both "
                     f"lengths, |AB| = L_d and the moment balance (largest residual {below(family.residual, RESIDUAL_TOL)}): x_M "
                     f"{family.x_M.max():.2f} to {family.x_M.min():.2f} mm, z_M {family.z_M.max():.2f} to {family.z_M.min():.2f} mm, "
                     f"with end slopes that differ by {slopes.min():.2f} to {slopes.max():.2f}°"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


def _eq4_sign(results, derived):
    zero = derived["eq4_zero_force"].iloc[0]
    return {
        "where": "Eq 4, objective",
        "printed": ("(√(2F_xEI(λ₂ + cos θ_{2,L_2})) − √(2F_xEI(λ₁ − cos θ_{1,L_1}) − F_xL_d cos β))²: the second root "
                    "encloses '− F_xL_d cos β', which adds N·m to N²·m², so it is re-read as "
                    "(M₂ − M₁ − F_xL_d cos β)², the bracket closing before the last term"),
        "consistent": ("(M₁ + M₂ − F_xL_d cos β)²: both end moments turn the platform the same way (Figure 4b: a push "
                       "at A, a pull at B)"),
        "evidence": ("the printed sign is met without any force: as F_x → 0 the objective vanishes for equal end "
                     f"moments, two arcs of one curvature; for L_a = {zero.L_a:.0f}, L_b = {zero.L_b:.0f} they close "
                     f"|AB| = L_d at x_M = {zero.x_M:.2f}, z_M = {zero.z_M:.2f} mm, β = {zero.beta_deg:.2f}°, with "
                     f"end slopes {zero.theta_A_deg:.2f}° and {zero.theta_B_deg:.2f}° on one rigid platform and two "
                     "same-sense end moments that no force balances: not an equilibrium (decided by the platform's "
                     "statics, not by a printed number)"),
        "decidable": DECIDABLE_YES,
        "notebook": "05b",
    }


#: The errata in the paper's order within each part: each function returns a row, a list of rows, or nothing.
_ERRATA = [
    _table1_ratio, _series_text, _length_range_text,
    _eq12_13, _eq14, _eq18, _eq18_beta, _eq9_10_reference,
    _tables_sources, _input_misprints, _mean_misprints, _e_L_misprints, _L_m_misprints, _other_misprints,
    _equation_references, _validation_data, _figure6_count,
    _figure2_caption, _frames_of_B, _eq2_domain, _lambda_definition, _eq3_second_form, _eq3_domain_subscript,
    _eq3_domain_lambda, _eq4_count, _eq4_sign, _eq5, _eq6_prefactor, _eq6_domain, _eq8, _end_points_count,
]


def errata_table(results=None):
    """Every inconsistency found in the paper, with evidence computed from the results, and whether it is decidable.

    Parameters
    ----------
    results : mapping of str to pandas.DataFrame, optional
        The result tables by name (:class:`flexpanel.report.results.Results`; default:
        those in ``figures/``).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`ERRATA_COLUMNS`: ``where``, ``printed`` (the paper's words or
        formula, and where it had to be re-read to be evaluated), ``consistent``,
        ``evidence`` (every number computed), ``decidable`` (:data:`DECIDABLE_YES`,
        :data:`AMBIGUOUS` or ``"not decidable: ..."``) and ``notebook``; one row per
        erratum, numbered from 1. An erratum whose discrepancy the results do not show
        is not listed.
    """
    from .results import Results

    results = Results() if results is None else results
    derived = derived_evidence(results)
    rows = []
    for build in _ERRATA:
        found = build(results, derived)
        rows.extend(found if isinstance(found, list) else [found] if found else [])
    table = pd.DataFrame(rows, columns=list(ERRATA_COLUMNS))
    table.index = pd.RangeIndex(1, len(table) + 1, name="erratum")
    return table
