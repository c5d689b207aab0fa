"""Every claim's status and reason follow its results: a result moved across the criterion flips both.

Each case alters one result table of the fresh results (computed by the package, no
notebook run) so that the claim's deciding number crosses this project's criterion
(``data/claim_criteria.csv``), and checks that the status changes as the criterion says
and that the reason, formatted from the numbers, changes with it.
"""

import numpy as np
import pandas as pd
import pytest

from flexpanel.backbone.tables import SOURCE_MISPRINT, SOURCE_TABLE1
from flexpanel.data import claim_criteria
from flexpanel.report import STATUSES, claims_table, reading
from flexpanel.report.claims import EXTENSIONS
from flexpanel.report.results import Results
from flexpanel.studies.model_ik import METHODS
from flexpanel.studies.workspace import REGION_WHOLE


@pytest.fixture(scope="module")
def table(fresh):
    return claims_table(Results(frames=fresh))


def altered(fresh, changes):
    frames = {key: value.copy() for key, value in fresh.items()}
    for name, change in changes.items():
        change(frames[name])
    return claims_table(Results(frames=frames))


def _ratio_consistent(t1):
    t1["beyond_beta_rounding"] = False
    t1["differs"] = False


def _no_misprints(frame):
    for column in [c for c in frame.columns if c.endswith("_source")]:
        frame[column] = frame[column].replace({SOURCE_MISPRINT: SOURCE_TABLE1})


def _e_L_large(frame):
    frame["e_L_recomputed"] = 0.05 * frame["mean_length_recomputed"]  # 5 % of the mean length


def _not_linear(t1):
    t1["delta_L"] = t1["delta_L"] * (1 + 0.5 * np.sin(np.arange(len(t1))))


def _ik_over(errors):
    errors.loc[0, "error_L_a_pct"] = 2.5


def _slow_closed_form(timings):
    timings.loc[timings["quantity"] == "closed_form_single", "seconds_per_pose"] = 0.05


def _middling_closed_form(timings):
    timings.loc[timings["quantity"] == "closed_form_single", "seconds_per_pose"] = 1e-4  # 10x within 1 ms


def _slow_numerical(timings):
    timings.loc[timings["quantity"] == "numerical_single", "seconds_per_pose"] = 0.05


def _middling_numerical(timings):
    timings.loc[timings["quantity"] == "numerical_single", "seconds_per_pose"] = 5e-3  # 2x within 10 ms


def _printed_forms_right(forms):
    forms["printed = quadrature"] = True


def _all_solved(paper):
    paper["dpos_paper_meas_mm"] = paper["dpos_paper_meas_mm"].fillna(1.0)


def _mobility_two(mob):
    mob.loc[mob["mechanism"].str.contains("Figure 3"), "D_f"] = 2


@pytest.mark.parametrize("claim, changes, status", [
    ("ratio_column", {"table1": _ratio_consistent}, "reproduced"),
    ("tables2_6", {f"table{n}": _no_misprints for n in range(2, 7)}, "reproduced"),
    ("backbone_length", {f"table{n}": _e_L_large for n in range(2, 7)}, "contradicted"),
    ("k_linear", {"table1": _not_linear}, "contradicted"),
    ("ik_under_2pct", {"ik_errors": _ik_over}, "contradicted"),
    ("mobility", {"mobility": _mobility_two}, "contradicted"),
    ("real_time", {"realtime": _slow_closed_form}, "contradicted"),
    ("real_time", {"realtime": _middling_closed_form}, "not checkable"),
    ("numerical_not_real_time", {"realtime": _slow_numerical}, "reproduced"),
    ("numerical_not_real_time", {"realtime": _middling_numerical}, "not checkable"),
    ("forward_model", {"paper_printed_forms": _printed_forms_right, "paper_model_vs_equilibrium": _all_solved},
     "reproduced"),
])
def test_a_result_across_the_criterion_flips_status_and_reason(fresh, table, claim, changes, status):
    before = table.loc[claim]
    after = altered(fresh, changes).loc[claim]
    assert before["status"] != status and after["status"] == status
    assert after["reason"] != before["reason"] and after["headline"] != before["headline"]


def test_the_current_statuses(table):
    # What the committed data and models give (read with the reasons in the overview).
    assert table["status"].isin(STATUSES).all()
    assert table.loc["ik_under_2pct", "status"] == "reproduced"
    assert table.loc["full_pose_control", "status"] == "contradicted"
    assert table.loc["k_material", "status"] == "not checkable"
    assert (table.loc[list(EXTENSIONS), "status"] == "beyond the paper").all()


def test_an_extension_is_never_counted_against_the_paper(fresh, table):
    # Over the workspace the bound is exceeded at a few grid poses: still an extension, not a contradiction.
    def worse(summary):
        summary.loc[summary["region"] == REGION_WHOLE, "max_abs_error_pct"] = 3.0

    def calibrated_worse(comparison):
        comparison.loc[comparison["method"] == METHODS["ik_fit"], "max_abs_error_pct"] = 2.5

    after = altered(fresh, {"ik_workspace_summary": worse, "ik_model_vs_simplified": calibrated_worse})
    assert (after.loc[list(EXTENSIONS), "status"] == "beyond the paper").all()
    assert "3.00 %" in after.loc["ik_under_2pct_workspace", "reason"]
    assert "not below the simplified IK's" in after.loc["model_ik", "reason"]


def test_the_material_claim_needs_two_materials(fresh, table, monkeypatch):
    import flexpanel.report.claims as claims_module

    assert "1 panel material tested" in table.loc["k_material", "reason"]
    monkeypatch.setattr(claims_module, "paper_count", lambda name: 2)
    after = claims_table(Results(frames=fresh)).loc["k_material"]
    assert after["status"] != "not checkable" and "2 panel material" in after["reason"]


def test_criteria_are_data_and_every_claim_has_one(fresh, table, monkeypatch):
    criteria = claim_criteria()
    assert set(table.index) == set(criteria.index)
    assert table["criterion"].str.len().gt(20).all()
    # A criterion moved in the file moves the verdict: k_linear at R^2 >= 0.9999 is no longer met.
    import flexpanel.report.claims as claims_module

    stricter = criteria.copy()
    stricter.loc["k_linear", "threshold"] = 0.9999
    monkeypatch.setattr(claims_module, "claim_criteria", lambda: stricter)
    after = claims_table(Results(frames=fresh)).loc["k_linear"]
    assert after["status"] == "contradicted" and "at least 99.99 %" in after["reason"]


def test_a_bad_threshold_is_refused_by_name(tmp_path, monkeypatch):
    import flexpanel.data.paper as paper

    (tmp_path / "claim_criteria.csv").write_text("id,short,criterion,threshold,unit\nk_linear,k,R2,high,\n",
                                                 encoding="utf-8")
    monkeypatch.setattr(paper, "DATA_DIR", tmp_path)
    with pytest.raises(ValueError, match=r"claim_criteria.csv: claim 'k_linear', column threshold: 'high'"):
        paper.claim_criteria()


def test_the_reading_is_the_table(table):
    lines = reading(table)
    assert len(lines) == table["status"].nunique()
    for claim in table.itertuples():
        assert sum(f"{claim.short} ({claim.headline})" in line for line in lines) == 1
    # A flipped status moves its claim to another sentence.
    flipped = table.copy()
    flipped.loc["mobility", "status"] = "contradicted"
    line = next(line for line in reading(flipped) if line.startswith("Contradicted"))
    assert f"{table.loc['mobility', 'short']} (" in line
