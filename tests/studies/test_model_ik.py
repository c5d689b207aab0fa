"""studies.selection and studies.model_ik: the rule that chooses what to fit, the nested leave-one-out, the comparisons."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, Geometry, calibrate, forward_kinematics, load_table1
from flexpanel.backbone.ik import leave_one_out_errors
from flexpanel.studies import model_ik, selection

L_D = PAPER_L_D
TABLE1 = load_table1()


def candidates_frame(rows):
    return pd.DataFrame([{"parameters": p, "admissible": ok, "identified": ok, "loo_rms": rms} for p, ok, rms in rows])


def test_select_fit_prefers_fewer_parameters_unless_more_predict_clearly_better():
    rows = [("a", True, 1.00), ("b", True, 1.20), ("a+b", True, 0.97)]
    assert selection.select_fit(candidates_frame(rows)) == ("a",)  # 0.97 is within 5 % of 1.00
    rows = [("a", True, 1.00), ("b", True, 1.20), ("a+b", True, 0.80)]
    assert selection.select_fit(candidates_frame(rows)) == ("a", "b")
    rows = [("a", False, 0.50), ("b", True, 1.20)]
    assert selection.select_fit(candidates_frame(rows)) == ("b",)  # a set that is not admissible is not chosen
    assert selection.select_fit(candidates_frame([("a", False, 0.5)])) == selection.NOTHING  # the idealised model


def made_poses(geometry, noise=0.3, seed=0):
    L_a, L_b = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
    made = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(**geometry))
    rng = np.random.default_rng(seed)
    return pd.DataFrame({"L_a": L_a, "L_b": L_b, "x_M": made.x_M + rng.normal(0, noise, 15),
                         "z_M": made.z_M + rng.normal(0, noise, 15), "beta_deg": np.degrees(made.beta)})


def test_candidates_on_poses_made_with_a_base_clamp_choose_the_base_clamp():
    frame, fits = selection.candidate_fits(made_poses({"base_clamp": 15.0}), L_d=L_D, objective="pose",
                                           candidates=(("platform_width",), ("base_clamp",), ("platform_clamp",)))
    assert selection.select_fit(frame) == ("base_clamp",)
    chosen = frame.set_index("parameters").loc["base_clamp"]
    assert chosen["admissible"] and chosen["loo_rms"] < 1.0  # noise of 0.3 mm: a clamp that is right predicts
    assert fits["base_clamp"].parameters["base_clamp"] == pytest.approx(15.0, abs=1.0)


def test_a_fit_outside_its_plausible_range_is_not_admissible():
    # Poses made with a stiffness ratio of 0.3, outside the plausible 0.5 to 2: identified, but not admissible.
    frame, _ = selection.candidate_fits(made_poses({"stiffness_ratio": 0.3}, noise=0.05), L_d=L_D, objective="pose",
                                        candidates=(("stiffness_ratio",),))
    row = frame.iloc[0]
    assert row["identified"] and not row["plausible"] and not row["admissible"]
    assert selection.select_fit(frame) == selection.NOTHING and selection.select_fit(frame, "identified") == (
        "stiffness_ratio",)


def test_each_fold_chooses_and_fits_without_its_pose():
    poses = made_poses({"base_clamp": 15.0}).iloc[:6]
    candidates = (("platform_width",), ("base_clamp",))
    nested = selection.nested_leave_one_out(poses, L_d=L_D, objective="pose", candidates=candidates)
    assert list(nested.folds["fold"]) == list(range(6))
    fold = nested.folds.iloc[2]
    others = poses.iloc[[0, 1, 3, 4, 5]]
    table, fits = selection.candidate_fits(others, L_d=L_D, objective="pose", candidates=candidates)
    assert fold["chosen"] == "+".join(selection.select_fit(table))
    alone = calibrate(others, L_d=L_D, fit=tuple(fold["chosen"].split("+")), leave_one_out=False)
    assert fold[fold["chosen"]] == pytest.approx(alone.parameters[fold["chosen"]], abs=1e-8)


def test_the_simplified_row_is_notebook_04s_leave_one_out(study):
    simplified = study.comparison.set_index("method").loc[model_ik.METHODS["simplified"]]
    _, error_a, error_b = leave_one_out_errors(TABLE1, L_d=L_D)
    assert simplified["max_abs_error_pct"] == pytest.approx(np.max(np.abs(np.r_[error_a, error_b])), rel=1e-12)
    assert simplified["max_abs_error_pct"] == pytest.approx(1.81, abs=0.005)  # the 1.81 % of notebook 04


def test_the_calibrated_rows_are_the_nested_folds(study):
    per_pose = study.per_pose
    for key, objective in (("pose_fit", "pose"), ("ik_fit", "ik_lengths")):
        np.testing.assert_array_equal(per_pose[[f"{key}_a_pct", f"{key}_b_pct"]].to_numpy(),
                                      study.nested[objective].ik_errors)
    assert len(study.folds) == 2 * len(TABLE1)


def test_tables_have_their_rows(study):
    assert list(study.comparison["method"]) == list(model_ik.METHODS.values())
    assert len(study.calibration) == 2 * len(model_ik.STAGES)
    assert study.candidate_table.groupby("objective")["chosen"].sum().eq(1).all()
    assert list(study.paired["statistic"]) == ["rms difference", "max difference", "poses where the first is better"]


def paired_frame(first, second):
    frame = pd.DataFrame({"L_a": np.zeros(len(first))})
    frame["ik_fit_a_pct"], frame["ik_fit_b_pct"] = first[:, 0], first[:, 1]
    frame["simplified_a_pct"], frame["simplified_b_pct"] = second[:, 0], second[:, 1]
    return frame


def test_moving_one_pose_across_the_criterion_flips_the_paired_verdict():
    rng = np.random.default_rng(5)
    second = rng.normal(0.0, 1.0, (15, 2))
    first = 0.4 * second  # clearly smaller on every pose
    clear = model_ik.paired_comparison(paired_frame(first, second), samples=2000).set_index("statistic")
    assert clear.loc["rms difference", "verdict"] == model_ik.VERDICTS["smaller"]
    assert clear.loc["rms difference", "high"] < 0 and clear.loc["poses where the first is better", "estimate"] == 15
    moved = first.copy()
    moved[3] = 8.0  # one pose now predicted far worse by the first method
    flipped = model_ik.paired_comparison(paired_frame(moved, second), samples=2000).set_index("statistic")
    assert flipped.loc["rms difference", "verdict"] != model_ik.VERDICTS["smaller"]


def test_the_paired_comparison_is_reproducible_from_its_seed(study):
    again = model_ik.paired_comparison(study.per_pose)
    pd.testing.assert_frame_equal(again, study.paired)


def test_the_reading_follows_the_numbers(study):
    lines = model_ik.reading(study)
    line = next(line for line in lines if line.startswith("Exact IK calibrated for the IK against"))
    verdict = study.paired.set_index("statistic").loc["rms difference", "verdict"]
    assert verdict in line
    paired = study.paired.copy()
    paired.loc[paired["statistic"] == "rms difference", ["estimate", "low", "high", "verdict"]] = \
        [-0.3, -0.4, -0.2, model_ik.VERDICTS["smaller"]]
    flipped = model_ik.reading(dataclasses.replace(study, paired=paired))
    line = next(line for line in flipped if line.startswith("Exact IK calibrated for the IK against"))
    assert "-0.300 points" in line and model_ik.VERDICTS["smaller"] in line
