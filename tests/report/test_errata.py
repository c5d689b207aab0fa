"""The errata from fresh results: every number computed, evidence that follows the results, decidability computed,
the wording in data/ (templates filled from named result columns), the report's modules small."""

import re

import numpy as np
import pandas as pd
import pytest

from flexpanel.backbone.tables import SOURCE_MISPRINT, SOURCE_TABLE1, table1_ratio_check
from flexpanel.data import DATA_DIR, load_table1, load_tables2_6
from flexpanel.formatting import power
from flexpanel.paper_fk.printed import EQ4_RESIDUAL_TOL, EQ5, SAMPLE_LAMBDA_1
from flexpanel.report import errata as errata_module
from flexpanel.report import evidence as evidence_module
from flexpanel.report.errata import AMBIGUOUS, DECIDABLE_YES, ERRATA_COLUMNS, NOT_DECIDABLE, SEVERITIES, \
    errata_reading, errata_table
from flexpanel.report.results import Results, ResultMissing


@pytest.fixture(scope="module")
def errata(fresh):
    return errata_table(Results(frames=fresh))


def altered(fresh, name, change):
    """A copy of the fresh results with one table changed by ``change(frame)`` (or replaced by its return value)."""
    frames = {key: value.copy() for key, value in fresh.items()}
    replaced = change(frames[name])
    if replaced is not None:
        frames[name] = replaced
    return Results(frames=frames)


def row(table, where):
    """The single erratum whose ``where`` starts with ``where``."""
    found = table[table["where"].str.startswith(where)]
    assert len(found) == 1, (where, table["where"].tolist())
    return found.iloc[0]


def test_errata_build_from_fresh_results(errata):
    assert list(errata.columns) == list(ERRATA_COLUMNS)
    assert errata.index[0] == 1 and errata.index.is_monotonic_increasing
    assert (errata[list(ERRATA_COLUMNS)].map(len) > 0).all().all()
    assert errata["notebook"].str.match(r"^\d\d").all()
    decidable = errata["decidable"]
    assert (decidable.isin([DECIDABLE_YES, AMBIGUOUS]) | decidable.str.startswith(NOT_DECIDABLE + ": ")).all()
    assert errata["severity"].isin(SEVERITIES).all()


def test_product_wording(errata):
    text = " ".join(errata[list(ERRATA_COLUMNS)].to_numpy().ravel())
    for word in ("issue", "audit", "reviewer", "asked"):
        assert word not in text.lower()
    assert "this project counts every printed cell" in text


def test_claims_are_not_errata(errata):
    text = " ".join(errata[["where", "printed"]].to_numpy().ravel())
    for claim in ("full pose control", "depending on the material", "F_x along X"):
        assert claim not in text


def test_what_is_decidable(errata):
    ambiguous = errata[errata["decidable"] == AMBIGUOUS]["where"].tolist()
    assert ambiguous == ["Table 1, ratio column (L_a = 300, L_b = 200)", "Table 2, ΔL = 0.20 m, X_m (against Table 1)"]
    assert row(errata, "Section 5, Figure 6")["decidable"].startswith(NOT_DECIDABLE + ": ")
    assert row(errata, "Table 4, ΔL = 0.10 m, Z_m")["decidable"] == DECIDABLE_YES


def test_tables_2_6_errata_cover_every_misprinted_cell(errata):
    summary = row(errata, "Tables 2–6, all")
    assert summary["where"] == "Tables 2–6, all 90 printed cells"
    assert "70 round from Table 1's mm; 5 only from the table's own printed" in summary["evidence"]
    assert "6 follow from a misprint" in summary["evidence"] and "9 are misprints" in summary["evidence"]
    assert "Table 2 ΔL = 0.05 L_m; Table 4 ΔL = 0.10 L_m" in summary["evidence"]
    L_m = row(errata, "Tables 3–5, L_m")
    assert L_m["where"] == "Tables 3–5, L_m (4 cells)" and "0.2503" not in L_m["printed"]
    assert row(errata, "Table 4, e_L")["where"] == "Table 4, e_L (ΔL = 0.05, 0.10)"
    assert "not an erratum" in row(errata, "Table 4, e_L")["evidence"]


# --- the evidence follows the results ---------------------------------------------------------------------------

def test_table1_ratio_evidence_follows_the_result(fresh, errata):
    before = row(errata, "Table 1, ratio column")

    def shift(t1):
        t1.loc[t1.beyond_beta_rounding, "ratio_recomputed"] += 0.0123

    after = row(errata_table(altered(fresh, "table1", shift)), "Table 1, ratio column")
    assert "3.5638" in before["evidence"] and "3.5761" in after["evidence"] and "3.5638" not in after["evidence"]


def test_classification_count_follows_the_result(fresh, errata):
    def fix(table3):
        table3.loc[np.isclose(table3.delta_L_m, 0.20), "L_m_source"] = SOURCE_TABLE1

    changed = errata_table(altered(fresh, "table3", fix))
    summary = row(changed, "Tables 2–6, all")["evidence"]
    assert "71 round from Table 1's mm" in summary and "8 are misprints" in summary
    assert row(changed, "Tables 4–5, L_m")["where"] == "Tables 4–5, L_m (3 cells)"
    assert row(errata, "Tables 2–6, all")["evidence"] != summary


def test_printed_form_evidence_follows_the_result(fresh, errata):
    before = row(errata, "Eq 5")["evidence"]

    def change(forms):
        forms.loc[(forms.equation == EQ5) & np.isclose(forms["lambda"], SAMPLE_LAMBDA_1), "printed (mm)"] = -81.25

    after = row(errata_table(altered(fresh, "paper_printed_forms", change)), "Eq 5")["evidence"]
    assert "-92.49" in before and "-81.25" in after and "-92.49" not in after


def test_ambiguity_of_table1_is_computed(fresh, errata):
    assert row(errata, "Table 1, ratio column")["decidable"] == AMBIGUOUS
    t1 = load_table1()
    i = int(np.flatnonzero((t1.L_a == 300) & (t1.L_b == 200))[0])

    consistent = t1.copy()
    consistent.loc[i, "beta_deg"] = 28.09  # the beta that the printed ratio implies
    table = errata_table(altered(fresh, "table1", lambda _: table1_ratio_check(consistent)))
    assert not table["where"].str.startswith("Table 1, ratio column").any()
    assert (table["decidable"] == AMBIGUOUS).sum() == (errata["decidable"] == AMBIGUOUS).sum() - 1

    only_ratio = t1.copy()
    only_ratio.loc[i, "ratio_mm_per_deg"] = 3.562  # no beta at two decimals gives it
    ratio_row = row(errata_table(altered(fresh, "table1", lambda _: table1_ratio_check(only_ratio))),
                    "Table 1, ratio column")
    assert ratio_row["decidable"] == DECIDABLE_YES and "the ratio, 3.564" in ratio_row["consistent"]


def test_ambiguity_of_table2_X_m_is_computed(fresh):
    def L_m_from_table1(table2):  # as if the row's L_m followed Table 1's x_M instead of the printed X_m
        table2.loc[np.isclose(table2.delta_L_m, 0.20), "L_m_source"] = SOURCE_TABLE1

    table = errata_table(altered(fresh, "table2", L_m_from_table1))
    assert row(table, "Table 2, ΔL = 0.20 m, X_m")["decidable"] == DECIDABLE_YES


def test_a_stale_result_names_its_notebook(fresh):
    stale = altered(fresh, "table2", lambda t: t.drop(columns=["X_m_source"]))
    message = r"table2: no column\(s\) \['X_m_source'\]; rerun notebooks/02_backbone_arc"
    with pytest.raises(ResultMissing, match=message):
        errata_table(stale)


# --- no typed numbers ---------------------------------------------------------------------------------------------

NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")


def numbers_of(frames):
    values = []
    for frame in frames:
        for column in frame.columns:
            data = pd.to_numeric(frame[column], errors="coerce") if frame[column].dtype == object else frame[column]
            if data.dtype.kind in "fiu":
                values.append(np.asarray(data, float))
    values = np.concatenate(values)
    values = np.abs(values[np.isfinite(values)])
    return np.concatenate([values, values * 1000, values / 1000])


def test_every_number_comes_from_data_or_results(fresh, errata):
    data = [pd.read_csv(path) for path in sorted(DATA_DIR.glob("*.csv"))]
    pool = numbers_of(data + list(fresh.values()))
    text = " ".join(errata[["where", "printed", "consistent", "evidence"]].to_numpy().ravel()).replace("−", "-")
    unexplained = []
    stated = {power(EQ4_RESIDUAL_TOL)}  # a tolerance checked against ("below 1e-9"), not a result
    for token in NUMBER.findall(text):
        if token in stated and f"below {token}" in text:
            continue
        if "e" in token:  # a residual in scientific notation
            ok = any(f"{v:.0e}" == token.lstrip("+-") for v in pool[pool > 0])
        elif "." not in token and abs(int(token)) < 100:
            continue  # counts, equation and table numbers, exponents
        else:
            places = len(token.split(".")[1]) if "." in token else 0
            ok = np.any(np.abs(pool - abs(float(token))) <= 0.5 * 10.0**-places * (1 + 1e-9))
        if not ok:
            unexplained.append(token)
    assert unexplained == []


def test_the_paper_numbers_are_read_from_data(fresh, monkeypatch):
    t1, printed = load_table1(), load_tables2_6()
    t1.loc[(t1.L_a == 300) & (t1.L_b == 200), "ratio_mm_per_deg"] = 3.561
    printed.loc[(printed.table == 2) & np.isclose(printed.delta_L, 0.20), "X_m"] = 0.2203
    monkeypatch.setattr(evidence_module, "load_table1", lambda: t1)
    monkeypatch.setattr(evidence_module, "load_tables2_6", lambda: printed)
    table = errata_table(Results(frames=fresh))
    assert "= 3.561 mm/deg" in row(table, "Table 1, ratio column")["printed"]
    x_m = row(table, "Table 2, ΔL = 0.20 m, X_m")
    assert x_m["printed"].startswith("X_m = 0.2203 m") and "0.2201" not in x_m["printed"]


def test_misprints_of_the_results_only_are_listed(fresh):
    # No misprinted mean in the results: no erratum of it.
    def fix(table2):
        table2["mean_length_source"] = SOURCE_TABLE1

    table = errata_table(altered(fresh, "table2", fix))
    assert not table["where"].str.contains(r"\(L_a \+ L_b\)/2$").any()
    # A misprinted delta_L would be listed, with its recomputation.
    def bad_delta(table6):
        table6["delta_L_source"] = SOURCE_MISPRINT

    table = errata_table(altered(fresh, "table6", bad_delta))
    assert row(table, "Table 6 ΔL = 0.05 ΔL")["consistent"] == "0.0500 (Table 1)"


#: Errata whose evidence quotes data/ or the paper's text only (or package functions evaluated on data/), not the
#: result tables: all the others must change when the results do.
FROM_DATA_OR_TEXT = ("Section 4, text above Table 1", "Section 4, first paragraph", "Sections 4–5", "Section 5",
                     "Section 1", "Eq 1,", "Figure 2", "Section 2.1", "Eqs 2–3", "Eq 3, domain (subscript)",
                     "Section 2.2")
#: Errata whose evidence quotes only counts and labels of the results, which a change of the floats does not move
#: (test_classification_count_follows_the_result moves them).
COUNTS_ONLY = ("Tables 2–6, all",)


def test_every_evidence_that_quotes_the_results_follows_them(fresh, errata):
    keys = {"lambda", "delta_L_m", "theta (rad)", "L_a", "L_b", "series"}

    def perturbed(frame):
        frame = frame.copy()
        for column in frame.columns:
            if column not in keys and frame[column].dtype.kind == "f":
                frame[column] = frame[column] * 1.01
        return frame

    changed = errata_table(Results(frames={name: perturbed(frame) for name, frame in fresh.items()}))
    assert changed["where"].tolist() == errata["where"].tolist()
    same = errata["where"][errata["evidence"] == changed["evidence"]]
    assert all(where.startswith(FROM_DATA_OR_TEXT + COUNTS_ONLY) for where in same), same.tolist()
    moved = errata["where"][errata["evidence"] != changed["evidence"]]
    assert len(moved) >= 15 and not any(where.startswith(FROM_DATA_OR_TEXT + COUNTS_ONLY) for where in moved), \
        moved.tolist()


# --- the third pass: decided rows and new ones --------------------------------------------------------------------

def test_loose_wording_is_not_listed(errata):
    text = " ".join(errata["printed"])
    for loose in ("both panels start from 150 mm", "calculated by using Equations (9) and (10)",
                  "can be determined by Equations (9) and (10)"):
        assert loose not in text


def test_the_minor_errors_of_the_third_pass(errata):
    for where, quoted in (("Section 4, first paragraph", "(CMM)"), ("Section 1, the outline", "long beam theory"),
                          ("Eq 1, the differential equation", "d²s"), ("Section 2.2, after Eq 10", "continuous robot"),
                          ("Section 5, the steps", "proceeding section")):
        found = row(errata, where)
        assert quoted in found["printed"] and found["severity"] == "minor error"


def test_eq4_count_names_the_transverse_force_from_the_results(fresh, errata):
    before = row(errata, "Eq 4, unknowns")["consistent"]
    assert "F_z/F_x = −tan(β/2)" in before and "0.648" in before and "no solution at 3 of Table 1's 15" in before

    def not_minus_tan(paper):
        paper["Fz_over_Fx_is_minus_tan_half_beta"] = False
        paper.loc[3, "perp_defect_paper_deg"] = 1.0  # as if one more input were solved

    after = row(errata_table(altered(fresh, "paper_model_vs_equilibrium", not_minus_tan)), "Eq 4, unknowns")
    assert "−tan(β/2)" not in after["consistent"] and "no solution at 2 of Table 1's 15" in after["consistent"]


def test_the_reading_counts_errata_and_misprinted_cells(fresh, errata):
    lines = errata_reading(errata, Results(frames=fresh))
    severity = errata["severity"].value_counts()
    assert lines[0].startswith(f"{len(errata)} errata: {severity['error']} errors, {severity['minor error']} minor errors")
    assert "1 of Table 1's 15 rows" in lines[1] and "9 of the 90 printed cells" in lines[1]

    def consistent(t1):
        t1["beyond_beta_rounding"] = False

    def no_misprints(frame):
        for column in [c for c in frame.columns if c.endswith("_source")]:
            frame[column] = frame[column].replace({SOURCE_MISPRINT: SOURCE_TABLE1})

    frames = {key: value.copy() for key, value in fresh.items()}
    consistent(frames["table1"])
    for n in range(2, 7):
        no_misprints(frames[f"table{n}"])
    results = Results(frames=frames)
    fixed = errata_table(results)
    lines = errata_reading(fixed, results)
    assert "0 of Table 1's 15 rows" in lines[1] and "0 of the 90 printed cells" in lines[1]
    assert len(fixed) < len(errata) and not fixed["where"].str.startswith("Table 1, ratio column").any()


# --- the wording is data ---------------------------------------------------------------------------------------------

def test_every_template_has_its_reader_and_a_missing_value_is_named(fresh, monkeypatch):
    from flexpanel.data import errata_templates
    from flexpanel.report.templates import TemplateError, fill

    assert set(errata_templates().index) == set(errata_module.BUILDERS)
    broken = errata_templates().copy()
    broken.loc["eq5", "evidence"] = "λ₁ = {{no_such_value:g}}"
    monkeypatch.setattr(errata_module, "errata_templates", lambda: broken)
    with pytest.raises(TemplateError, match=r"data/errata.csv, eq5, evidence: no value 'no_such_value'"):
        errata_table(Results(frames=fresh))
    assert fill("{{x:+.2f}} and {{x:.1f}}", {"x": -0.001}) == "+0.00 and 0.0"  # never a negative zero


def test_the_report_modules_are_small():
    import ast
    from pathlib import Path

    import flexpanel.report

    for path in sorted(Path(flexpanel.report.__file__).parent.glob("*.py")):
        source = path.read_text(encoding="utf-8")
        assert source.count("\n") <= 900, path.name
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                body = node.body[1:] if ast.get_docstring(node) else node.body
                lines = body[-1].end_lineno - body[0].lineno + 1
                assert lines <= 120, f"{path.name}: {node.name} has a body of {lines} lines"
