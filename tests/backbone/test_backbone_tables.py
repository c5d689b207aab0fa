"""Tables 2-6: the transcription, the recomputation from Table 1 and the cell-by-cell check."""

import numpy as np
import pandas as pd
import pytest

from flexpanel import load_table1
from flexpanel.backbone.tables import check_tables2_6, recompute_tables2_6
from flexpanel.data import load_tables2_6
from flexpanel.data import DATA_DIR


def test_transcription_as_printed():
    t = load_tables2_6()
    assert t.groupby("table").size().tolist() == [5, 4, 3, 2, 1]
    assert t.iloc[0][["delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L"]].tolist() == [
        0.05, 0.1741, -0.1208, 0.1750, 0.1750, 0.0]
    assert t.iloc[-1][["table", "L_b", "L_m", "e_L"]].tolist() == [6, 0.35, 0.3745, -0.0005]
    assert t.attrs["cell_decimals"]["e_L"] == [3] + [4] * 14
    assert set(t.attrs["cell_decimals"]["X_m"]) == {4}


def test_recompute_from_table1_in_metres():
    t1 = load_table1()
    r = recompute_tables2_6(t1, L_d=210.0)
    np.testing.assert_allclose(r.X_m * 1000, t1.x_M, rtol=1e-15)
    np.testing.assert_allclose(r.mean_length * 1000, (t1.L_a + t1.L_b) / 2, rtol=1e-15)
    np.testing.assert_allclose(r.e_L, r.L_m - r.mean_length, rtol=0, atol=1e-15)
    assert r.table.tolist() == (t1.series + 1).tolist()
    # Independent: the caption's L_b and the printed delta_L of each row.
    printed = load_tables2_6()
    np.testing.assert_allclose(r.L_b, printed.L_b, rtol=1e-15)
    np.testing.assert_allclose(r.delta_L, printed.delta_L, rtol=1e-12)


def test_check_finds_the_known_discrepancies():
    check = check_tables2_6(load_tables2_6(), recompute_tables2_6(load_table1(), L_d=210.0), L_d=210.0)
    assert len(check) == 15 * 6
    bad = check[check.differs]
    flagged = {(int(t), round(d, 2), c) for t, d, c in zip(bad.table, bad.delta_L, bad.column)}
    assert (2, 0.20, "X_m") in flagged and (4, 0.10, "Z_m") in flagged and (2, 0.25, "mean_length") in flagged
    assert not any(c in ("delta_L",) for _, _, c in flagged)
    # The printed L_m of Table 2, dL = 0.20, is the arc through the printed X_m = 0.2201, not Table 1's 219.17.
    row = check[(check.table == 2) & np.isclose(check.delta_L, 0.20) & (check.column == "L_m")].iloc[0]
    assert row.differs and row.matches_printed_xz


def test_check_refuses_mismatched_rows():
    printed = load_tables2_6()
    recomputed = recompute_tables2_6(load_table1(), L_d=210.0)
    with pytest.raises(ValueError, match="same poses"):
        check_tables2_6(printed, recomputed.iloc[::-1].reset_index(drop=True), L_d=210.0)


def test_bad_file_is_refused(tmp_path):
    bad = tmp_path / "t.csv"
    bad.write_text((DATA_DIR / "tables2_6.csv").read_text().replace("0.1741", "0.17a1"))
    with pytest.raises(ValueError, match=r"row 1 \(line 2\), column 'X_m'"):
        load_tables2_6(bad)


# --- where each printed cell comes from -------------------------------------------------------------------------

from flexpanel.backbone.tables import (  # noqa: E402
    SOURCE_FOLLOWS,
    SOURCE_MISPRINT,
    SOURCE_OWN_INPUTS,
    SOURCE_TABLE1,
    SOURCES,
    L_m_reproducing_interval,
    arc_forms_by_pose,
    classify_cells,
    table1_ratio_check,
    tables2_6_results,
)

#: Every printed cell of Tables 2-6 that does not round from Table 1, with its source: the independent
#: classification of the cells (all 90 recomputed without the package), cell by cell.
EXPECTED_NOT_TABLE1 = {
    (2, 0.20, "X_m"): SOURCE_MISPRINT,
    (2, 0.20, "L_m"): SOURCE_FOLLOWS,
    (2, 0.20, "e_L"): SOURCE_FOLLOWS,
    (2, 0.25, "mean_length"): SOURCE_MISPRINT,
    (2, 0.25, "e_L"): SOURCE_FOLLOWS,
    (3, 0.10, "L_m"): SOURCE_OWN_INPUTS,
    (3, 0.10, "e_L"): SOURCE_OWN_INPUTS,
    (3, 0.20, "L_m"): SOURCE_MISPRINT,
    (3, 0.20, "e_L"): SOURCE_FOLLOWS,
    (4, 0.05, "e_L"): SOURCE_MISPRINT,
    (4, 0.10, "Z_m"): SOURCE_MISPRINT,
    (4, 0.10, "e_L"): SOURCE_MISPRINT,
    (4, 0.15, "L_m"): SOURCE_MISPRINT,
    (4, 0.15, "e_L"): SOURCE_OWN_INPUTS,
    (5, 0.05, "L_m"): SOURCE_MISPRINT,
    (5, 0.05, "e_L"): SOURCE_FOLLOWS,
    (5, 0.10, "L_m"): SOURCE_MISPRINT,
    (5, 0.10, "e_L"): SOURCE_FOLLOWS,
    (6, 0.05, "L_m"): SOURCE_OWN_INPUTS,
    (6, 0.05, "e_L"): SOURCE_OWN_INPUTS,
}


@pytest.fixture(scope="module")
def cells():
    return classify_cells(check_tables2_6(load_tables2_6(), recompute_tables2_6(load_table1(), L_d=210.0), L_d=210.0))


def test_every_cell_has_the_expected_source(cells):
    assert len(cells) == 90 and set(cells["source"]) <= set(SOURCES)
    found = {(int(t), round(d, 2), c): s for t, d, c, s in zip(cells.table, cells.delta_L, cells.column, cells.source)}
    expected = {key: EXPECTED_NOT_TABLE1.get(key, SOURCE_TABLE1) for key in found}
    assert found == expected
    assert cells["source"].value_counts().reindex(SOURCES).tolist() == [70, 5, 6, 9]


def test_consequences_name_the_cell_they_follow_from(cells):
    follows = cells[cells.source == SOURCE_FOLLOWS]
    named = {(int(t), round(d, 2), c): f for t, d, c, f in zip(follows.table, follows.delta_L, follows.column,
                                                                 follows.follows_from)}
    assert named == {(2, 0.20, "L_m"): "X_m", (2, 0.20, "e_L"): "X_m", (2, 0.25, "e_L"): "mean_length",
                     (3, 0.20, "e_L"): "L_m", (5, 0.05, "e_L"): "L_m", (5, 0.10, "e_L"): "L_m"}
    own = cells[cells.source == SOURCE_OWN_INPUTS]
    assert set(own.source_candidate) == {"from_printed_xz"}


def test_a_sound_input_makes_a_consequence_an_own_input_cell():
    # With Table 2's X_m (dL = 0.20) printed as Table 1 has it, the row's L_m and e_L no longer follow from a misprint.
    printed = load_tables2_6()
    printed.loc[3, "X_m"] = 0.2192
    check = check_tables2_6(printed, recompute_tables2_6(load_table1(), L_d=210.0), L_d=210.0)
    row = classify_cells(check).query("table == 2 and column in ['X_m', 'L_m', 'e_L'] and delta_L > 0.19 "
                                      "and delta_L < 0.21")
    assert row.source.tolist() == [SOURCE_TABLE1, SOURCE_MISPRINT, SOURCE_FOLLOWS]  # e_L: printed L_m - mean


def test_results_frames_carry_the_sources_of_all_90_cells():
    frames = tables2_6_results(load_table1(), load_tables2_6(), L_d=210.0)
    sources = [c for c in frames["table2"].columns if c.endswith("_source")]
    assert sources == [f"{c}_source" for c in ("delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")]
    counts = pd.concat([f[sources] for f in frames.values()]).stack().value_counts()
    assert counts.reindex(SOURCES).tolist() == [70, 5, 6, 9]
    flags = pd.concat([f[[c for c in f.columns if c.endswith("_differs")]] for f in frames.values()])
    assert flags.size == 90 and int(flags.to_numpy().sum()) == 20
    t2 = frames["table2"]
    np.testing.assert_allclose(t2.loc[3, "L_m_from_printed_xz"], 0.25134874, atol=1e-8)
    np.testing.assert_allclose(t2.loc[4, "mean_length_from_printed_cells"], 0.275, atol=1e-12)


def test_table1_ratio_either_cell_could_be_the_misprint():
    check = table1_ratio_check(load_table1())
    wrong = check[check.beyond_beta_rounding]
    assert wrong[["L_a", "L_b"]].values.tolist() == [[300.0, 200.0]]
    np.testing.assert_allclose(wrong.beta_from_ratio, 100 / 3.560)
    np.testing.assert_allclose(wrong.beta_reproducing_ratio, 28.09)
    # A printed ratio that no beta at two decimals gives: only the ratio can be wrong.
    t1 = load_table1()
    t1.loc[6, "ratio_mm_per_deg"] = 3.562
    assert np.isnan(table1_ratio_check(t1).loc[6, "beta_reproducing_ratio"])
    # With beta printed as the ratio implies, the row is consistent.
    t1 = load_table1()
    t1.loc[6, "beta_deg"] = 28.09
    assert not table1_ratio_check(t1).loc[6, "differs"]


@pytest.mark.parametrize("vary, row, expected", [
    ("L_d", 8, (210.71, 211.06)), ("L_d", 11, (209.02, 209.47)), ("L_d", 12, (213.41, 214.76)),
    ("L_d", 13, (211.19, 211.85)),
])
def test_L_d_that_would_reproduce_the_misprinted_L_m(vary, row, expected):
    t1, printed = load_table1(), load_tables2_6()
    low, high = L_m_reproducing_interval(t1.x_M[row], t1.z_M[row], printed.L_m[row], 4, L_d=210.0, vary=vary)
    np.testing.assert_allclose([low, high], expected, atol=0.006)


def test_inputs_that_reproduce_a_printed_L_m():
    # Table 2, dL = 0.20: the printed L_m needs Table 2's X_m, not Table 1's x_M.
    low, high = L_m_reproducing_interval(220.1, -208.7, 0.2513, 4, L_d=210.0, vary="x_M")
    np.testing.assert_allclose([low, high], [219.99, 220.10], atol=0.006)
    assert not low <= 219.17 <= high
    # Table 4, dL = 0.10: the printed L_m needs z_M in [-171.39, -171.06], which excludes all that -0.1710 stands for.
    low, high = L_m_reproducing_interval(289.4, -171.0, 0.2994, 4, L_d=210.0, vary="z_M")
    np.testing.assert_allclose([low, high], [-171.393, -171.059], atol=0.002)
    assert high < -171.05
    assert np.isnan(L_m_reproducing_interval(289.4, -171.0, 0.5, 4, L_d=210.0, vary="z_M")[0])
    with pytest.raises(ValueError, match="vary"):
        L_m_reproducing_interval(289.4, -171.0, 0.2994, 4, L_d=210.0, vary="beta")


def test_arc_forms_by_pose_eq12_eq14_and_eq18_units():
    forms = arc_forms_by_pose(load_table1(), L_d=210.0)
    first = forms.iloc[0]
    np.testing.assert_allclose(forms.z_o_eq12, -forms.z_o_eq13)
    assert (forms.eq12_residual_of_eq13.abs() > 1e3).all()
    np.testing.assert_allclose([first.r_eq14_printed_eq13, first.r_eq14_printed_eq12, first.r_corrected],
                               [1177.26, -967.26, 967.26], atol=0.006)
    np.testing.assert_allclose([first.L_m_eq18_printed_mm, first.L_m_eq18_printed_m], [1.1160, -1.6408], atol=6e-5)
