"""The claims table and the errata, built from result tables: fresh ones, stored ones, and altered ones."""

import pandas as pd
import pytest

from flexpanel.backbone.k import K_THROUGH_ORIGIN
from flexpanel.data import claims
from flexpanel.report import STATUSES, claims_table, errata_table
from flexpanel.report.results import RESULTS, Results, ResultMissing, read_result, save_result, stated_precision
from flexpanel.studies.noise import RUN_K_REFITTED
from flexpanel.studies.workspace import REGION_WHOLE


def altered(fresh, name, change):
    """A copy of the fresh results with one table changed by ``change(frame)``."""
    frames = {key: value.copy() for key, value in fresh.items()}
    change(frames[name])
    return Results(frames=frames)


def test_fresh_results_cover_every_result_table(fresh):
    assert set(fresh) == set(RESULTS)


def test_claims_and_errata_build_from_fresh_results(fresh):
    table = claims_table(Results(frames=fresh))
    assert set(claims().index) <= set(table.index)
    assert table["status"].isin(STATUSES).all()
    assert (table["reproduced"].str.len() > 0).all() and (table["reason"].str.len() > 0).all()
    errata = errata_table(Results(frames=fresh))
    assert errata.index[0] == 1 and (errata["evidence"].str.len() > 20).all()
    assert errata["notebook"].str.match(r"^\d\d").all()


def test_stored_results_agree_with_fresh_ones(fresh):
    # figures/ as make reproduce wrote it: the claims read from it are those of the fresh results
    # (the Monte Carlo sample count aside).
    stored = claims_table()
    again = claims_table(Results(frames=fresh))
    same = [c for c in stored.index if c != "ik_under_2pct_noise"]
    assert stored.loc[same, "status"].tolist() == again.loc[same, "status"].tolist()


def test_a_renamed_label_fails_loudly(fresh):
    renamed = altered(fresh, "k_estimates", lambda k: k.replace({"estimate": {K_THROUGH_ORIGIN: "through 0"}},
                                                                 inplace=True))
    with pytest.raises(ResultMissing, match=r"k_estimates: no row with estimate = 'through the origin \(fit_k\)'"):
        claims_table(renamed)
    for name, column, label in (("ik_workspace_summary", "region", REGION_WHOLE),
                                ("ik_noise_summary", "run", RUN_K_REFITTED)):
        renamed = altered(fresh, name, lambda frame: frame.replace({column: {label: label + "!"}}, inplace=True))
        with pytest.raises(ResultMissing, match=f"{name}: no row with {column}"):
            claims_table(renamed)


def test_results_round_trip_and_a_missing_one_names_its_notebook(tmp_path, fresh):
    path = save_result(fresh["k_estimates"], "k_estimates", tmp_path)
    # The file holds the table at the precision RESULTS states for it, exactly.
    pd.testing.assert_frame_equal(read_result("k_estimates", tmp_path), stated_precision(fresh["k_estimates"],
                                                                                         "k_estimates"), check_exact=True)
    assert path.read_bytes() == save_result(read_result("k_estimates", tmp_path), "k_estimates", tmp_path).read_bytes()
    with pytest.raises(ResultMissing, match=r"fk_vs_table1.csv is missing: run notebooks/05_forward_kinematics.ipynb"):
        read_result("fk_vs_table1", tmp_path / "empty")
    with pytest.raises(ValueError, match="no result table 'nothing'"):
        save_result(fresh["k_estimates"], "nothing", tmp_path)
