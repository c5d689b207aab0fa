"""The claims table and the errata are built from the notebooks' result files, and say so when one is missing."""

import shutil

import pandas as pd
import pytest

from flexpanel.data import FIGURES_DIR
from flexpanel.report import STATUSES, claims_table, errata_table, read_result


def test_claims_cover_every_claim_of_the_data_file():
    claims = claims_table()
    listed = pd.read_csv(FIGURES_DIR.parent / "data" / "claims.csv")["id"]
    assert set(listed) <= set(claims.index)
    assert claims["status"].isin(STATUSES).all()
    assert (claims["reproduced"].str.len() > 0).all()


def test_claims_follow_the_results(tmp_path):
    # Copy the results, then make the Figure 6 errors exceed the bound: the claim must flip to "differs".
    for csv in FIGURES_DIR.glob("*.csv"):
        shutil.copy(csv, tmp_path)
    before = claims_table(tmp_path).loc["ik_under_2pct", "status"]
    errors = read_result("ik_errors", tmp_path)
    errors.loc[0, "error_L_a_pct"] = 2.5
    errors.to_csv(tmp_path / "ik_errors.csv", index=False)
    after = claims_table(tmp_path).loc["ik_under_2pct"]
    assert before == "reproduced"
    assert after["status"] == "differs"
    assert "2.50 %" in after["reproduced"]


def test_missing_result_names_the_notebook(tmp_path):
    with pytest.raises(ValueError, match=r"fk_vs_table1.csv is missing: run notebooks/05_forward_kinematics.ipynb"):
        read_result("fk_vs_table1", tmp_path)


def test_errata_have_evidence():
    errata = errata_table()
    assert errata.index[0] == 1 and errata.index.is_monotonic_increasing
    assert (errata["evidence"].str.len() > 20).all()
    assert errata["notebook"].str.match(r"^\d\d").all()


def test_real_time_statuses_follow_the_recorded_timings(tmp_path):
    for csv in FIGURES_DIR.glob("*.csv"):
        shutil.copy(csv, tmp_path)
    assert claims_table(tmp_path).loc["numerical_not_real_time", "status"] == "differs"  # a few ms: fits 100 Hz
    timings = read_result("realtime", tmp_path)
    slow = timings["quantity"].isin(["numerical_single", "closed_form_single"])
    timings.loc[slow, "seconds_per_pose"] = 0.05  # 50 ms per pose: beyond both budgets
    timings.to_csv(tmp_path / "realtime.csv", index=False)
    claims = claims_table(tmp_path)
    assert claims.loc["numerical_not_real_time", "status"] == "reproduced"
    assert claims.loc["real_time", "status"] == "differs"
