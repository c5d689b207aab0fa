"""Every claim's status and reason follow its results: a result moved across the criterion flips both.

Each case alters one result table of the fresh results (computed by the package, no
notebook run), or the recorded timings, so that the claim's deciding number crosses this project's criterion
(``data/claim_criteria.csv``), and checks that the status changes as the criterion says
and that the reason, formatted from the numbers, changes with it.
"""

import numpy as np
import pandas as pd
import pytest

from flexpanel.backbone.k import K_THROUGH_ORIGIN
from flexpanel.data import claim_criteria
from flexpanel.data.recorded import read_recorded
from flexpanel.report import STATUSES, claims_table, reading
from flexpanel.report.claims import EXTENSIONS
from flexpanel.report.results import Results
from flexpanel.studies.k_model import K_DATA_GROWTH
from flexpanel.studies.model_ik import METHODS, VERDICTS
from flexpanel.studies.workspace import REGION_WHOLE, REGION_WHOLE_MODEL_K


@pytest.fixture(scope="module")
def table(fresh):
    return claims_table(Results(frames=fresh))


def altered(fresh, changes):
    """The claims table of the fresh results with tables changed; "timings" changes the recorded timings."""
    frames = {key: value.copy() for key, value in fresh.items()}
    timings = read_recorded()
    for name, change in changes.items():
        change(timings if name == "timings" else frames[name])
    return claims_table(Results(frames=frames, timings=timings))


def _e_L_large(frame):
    frame["e_L_recomputed"] = 0.05 * frame["mean_length_recomputed"]  # 5 % of the mean length


def _not_linear(estimates):
    estimates.loc[estimates["estimate"] == K_THROUGH_ORIGIN, "r_squared"] = 0.9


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


def _printed_forms_right(verdicts):
    verdicts["value_wrong"] = False
    verdicts["domain_not_real"] = False


def _all_solved(paper):
    paper["dpos_paper_meas_mm"] = paper["dpos_paper_meas_mm"].fillna(1.0)


def _force_along_x(paper):
    paper["Fz_over_Fx_equil"] = 0.01 * np.sign(paper["Fz_over_Fx_equil"])


def _mobility_two(mob):
    mob.loc[mob["mechanism"].str.contains("Figure 3"), "D_f"] = 2


@pytest.mark.parametrize("claim, changes, status", [
    ("backbone_length", {f"table{n}": _e_L_large for n in range(2, 7)}, "contradicted"),
    ("k_linear", {"k_estimates": _not_linear}, "contradicted"),
    ("ik_under_2pct", {"ik_errors": _ik_over}, "contradicted"),
    ("mobility", {"mobility": _mobility_two}, "contradicted"),
    ("real_time", {"timings": _slow_closed_form}, "contradicted"),
    ("real_time", {"timings": _middling_closed_form}, "not checkable"),
    ("numerical_not_real_time", {"timings": _slow_numerical}, "reproduced"),
    ("numerical_not_real_time", {"timings": _middling_numerical}, "not checkable"),
    ("forward_model", {"paper_printed_form_verdicts": _printed_forms_right, "paper_model_vs_equilibrium": _all_solved},
     "reproduced"),
    ("end_force", {"paper_model_vs_equilibrium": _force_along_x}, "reproduced"),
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
    assert table.loc["end_force", "status"] == "contradicted"
    assert table.loc["forward_model", "status"] == "contradicted"
    # Misprints and tables that do not follow from their inputs are errata, not claims.
    assert "ratio_column" not in table.index and "tables2_6" not in table.index
    assert (table.loc[list(EXTENSIONS), "status"] == "beyond the paper").all()


def test_an_extension_is_never_counted_against_the_paper(fresh, table):
    # Over the workspace the bound is exceeded at a few grid poses: still an extension, not a contradiction.
    def worse(summary):
        summary.loc[summary["region"] == REGION_WHOLE, "max_abs_error_pct"] = 3.0

    def calibrated_worse(paired):
        paired.loc[paired["statistic"] == "rms difference", ["estimate", "low", "high", "verdict"]] = \
            [0.4, 0.2, 0.6, VERDICTS["larger"]]

    after = altered(fresh, {"ik_workspace_summary": worse, "ik_paired_comparison": calibrated_worse})
    assert (after.loc[list(EXTENSIONS), "status"] == "beyond the paper").all()
    assert "3.00 %" in after.loc["ik_under_2pct_workspace", "reason"]
    assert "+0.400 points" in after.loc["model_ik", "reason"] and VERDICTS["larger"] in after.loc["model_ik", "reason"]


def test_the_calibrated_ik_claim_follows_the_paired_comparison(fresh, table):
    verdict = fresh["ik_paired_comparison"].set_index("statistic").loc["rms difference", "verdict"]
    assert verdict in table.loc["model_ik", "reason"] and verdict in table.loc["model_ik", "reproduced"]
    assert "one fitted parameter" not in table.loc["model_ik", "reason"]

    def resolved(paired):
        paired.loc[paired["statistic"] == "rms difference", ["estimate", "low", "high", "verdict"]] = \
            [-0.3, -0.4, -0.2, VERDICTS["smaller"]]

    after = altered(fresh, {"ik_paired_comparison": resolved})
    assert VERDICTS["smaller"] in after.loc["model_ik", "reproduced"]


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


# --- the reasons say what the numbers say -------------------------------------------------------------------------

def test_the_forward_model_counts_distinct_forms(table):
    reason = table.loc["forward_model", "reason"]
    assert "4 distinct printed form(s) (Eq 3, Eq 5, Eq 6, second branch, Eq 8)" in reason
    assert "1 printed domain(s) (Eq 2)" in reason
    assert table.loc["forward_model", "headline"] == "4 printed forms and 1 domain wrong, 3 inputs unsolved"


def test_the_numerical_ik_is_judged_at_both_budgets(fresh, table):
    reason = table.loc["numerical_not_real_time", "reason"]
    assert "least squares [16], Newton-Raphson [17]" in reason and "not reproduced here" in reason
    assert "100 Hz control loop, a cold solve fits one cycle 18 times over" in reason
    assert "1 kHz control loop" in reason and "cold solve fits 1.8 times" in reason and "warm one" in reason
    assert "there the verdict depends on the machine" in reason

    def fast(timings):
        timings.loc[timings["quantity"] == "numerical_single", "seconds_per_pose"] = 5e-5  # 20x within 1 ms

    after = altered(fresh, {"timings": fast}).loc["numerical_not_real_time", "reason"]
    assert "fits 20.0 times" in after and "within the criterion" in after


def test_the_ik_claim_does_not_say_how_the_paper_got_k(table):
    assert "as the paper does" not in table.loc["ik_under_2pct", "reproduced"]
    assert "does not say how it was obtained" in table.loc["ik_under_2pct", "reproduced"]


def test_the_material_claim_says_what_grows_and_what_the_model_does_not_explain(fresh, table):
    reason = table.loc["k_material", "reason"]
    assert "weightless and frictionless, EI cancels" in reason
    assert "as k0 + k2 β², their k2 is +6.5 standard errors from zero and their k0 -5.3 standard errors" in reason
    assert "a discrepancy this model does not explain: at ΔL = 50 mm the measured ΔL/β runs 214.1 -> 201.0" in reason
    assert "the model's 210.05 to 210.22 mm/rad" in reason

    def near_L_d(k_model):
        k_model.loc[k_model["estimate"] == K_DATA_GROWTH, "k_mm_per_rad"] = 209.9

    after = altered(fresh, {"k_model": near_L_d}).loc["k_material", "reason"]
    assert "does not explain" not in after and "within 2 standard errors of the model's" in after


def test_the_workspace_extension_names_the_k(fresh, table):
    reason = table.loc["ik_under_2pct_workspace", "reason"]
    assert "with Table 1's k, 2 of 10201 grid poses" in reason and "with the model's own k, 0 do (largest 1.61 %)" in reason
    assert reason.endswith("stays under the bound")

    def worse(summary):
        summary.loc[summary["region"] == REGION_WHOLE_MODEL_K, "fraction_both_under"] = 0.999

    after = altered(fresh, {"ik_workspace_summary": worse}).loc["ik_under_2pct_workspace", "reason"]
    assert after.endswith("still reaches the bound") and "with the model's own k, 10 do" in after


def test_the_physical_terms_claim_follows_its_targets_and_the_paired_comparison(fresh, table):
    from flexpanel.studies.model_terms import MODELS as TERM_MODELS
    from flexpanel.studies.model_terms import TARGETS as TERM_TARGETS
    summary = fresh["model_terms_summary"].set_index("model")
    position = float(summary.loc[TERM_MODELS["terms"], "position_rms_mm"])
    before = "met" if position <= TERM_TARGETS["position_rms_mm"] else "not met"
    assert table.loc["model_terms", "status"] == "beyond the paper"
    assert f"{position:.2f} mm against {TERM_TARGETS['position_rms_mm']:.1f} mm ({before})" in table.loc[
        "model_terms", "reason"]

    def crossed(frame):  # the terms' held-out position rms moved to the other side of the target
        row = frame["model"] == TERM_MODELS["terms"]
        frame.loc[row, "position_rms_mm"] = 0.5 if before == "not met" else 5.0

    def unresolved(paired):
        rows = (paired["quantity"] == "position (mm)") & (paired["statistic"] == "rms difference")
        paired.loc[rows, ["estimate", "low", "high", "verdict"]] = [-0.1, -0.5, 0.3, VERDICTS["unresolved"]]

    after = altered(fresh, {"model_terms_summary": crossed, "model_terms_paired": unresolved})
    flipped = "met" if before == "not met" else "not met"
    assert f"({flipped})" in after.loc["model_terms", "reason"].split(", tip-angle")[0]
    assert VERDICTS["unresolved"] in after.loc["model_terms", "headline"]
