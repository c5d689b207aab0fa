"""Tables 2-6: the transcription, the recomputation from Table 1 and the cell-by-cell check."""

import numpy as np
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
