"""studies.model_ik: the choice of parameters to fit, the corrected closed form, and the leave-one-out comparison."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics, load_table1
from flexpanel.backbone.ik import leave_one_out_errors
from flexpanel.studies import model_ik

L_D = PAPER_L_D
TABLE1 = load_table1()


def candidates_frame(rows):
    return pd.DataFrame([{"parameters": p, "identifiable": ok, "loo_rms": rms} for p, ok, rms in rows])


def test_select_fit_prefers_fewer_parameters_unless_more_predict_clearly_better():
    rows = [("a", True, 1.00), ("b", True, 1.20), ("a+b", True, 0.97)]
    assert model_ik.select_fit(candidates_frame(rows)) == ("a",)  # 0.97 is within 5 % of 1.00
    rows = [("a", True, 1.00), ("b", True, 1.20), ("a+b", True, 0.80)]
    assert model_ik.select_fit(candidates_frame(rows)) == ("a", "b")
    rows = [("a", False, 0.50), ("b", True, 1.20)]
    assert model_ik.select_fit(candidates_frame(rows)) == ("b",)  # a set the poses cannot identify is not chosen
    with pytest.raises(ValueError, match="identifiable"):
        model_ik.select_fit(candidates_frame([("a", False, 0.5)]))


def test_candidates_on_poses_made_with_a_base_clamp_choose_the_base_clamp():
    L_a, L_b = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
    made = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(base_clamp=15.0))
    rng = np.random.default_rng(0)
    poses = pd.DataFrame({"L_a": L_a, "L_b": L_b, "x_M": made.x_M + rng.normal(0, 0.3, 15),
                          "z_M": made.z_M + rng.normal(0, 0.3, 15), "beta_deg": np.degrees(made.beta)})
    frame = model_ik.candidate_fits(poses, L_d=L_D, objective="pose",
                                    candidates=(("platform_width",), ("base_clamp",), ("platform_clamp",)))
    assert model_ik.select_fit(frame) == ("base_clamp",)
    chosen = frame.set_index("parameters").loc["base_clamp"]
    assert chosen["identifiable"] and chosen["loo_rms"] < 1.0  # noise of 0.3 mm: a clamp that is right predicts


def test_closed_form_with_constant_k_is_the_simplified_ik():
    x_M, z_M, beta = TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), np.radians(TABLE1.beta_deg.to_numpy())
    a, b = model_ik.closed_form_k_beta(x_M, z_M, beta, k0=209.4, k2=0.0, L_d=L_D)
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=209.4, L_d=L_D)
    np.testing.assert_allclose(a, L_a, rtol=1e-13)
    np.testing.assert_allclose(b, L_b, rtol=1e-13)


def test_fit_k_beta_recovers_a_quadratic_k():
    beta = np.linspace(0.2, 1.2, 8)
    k0, k2 = model_ik.fit_k_beta((210.0 + 5.0 * beta**2) * beta, beta)
    assert (k0, k2) == pytest.approx((210.0, 5.0), rel=1e-10)


def test_the_simplified_row_is_notebook_04s_leave_one_out(study):
    simplified = study.comparison.set_index("method").loc[model_ik.METHODS["simplified"]]
    _, error_a, error_b = leave_one_out_errors(TABLE1, L_d=L_D)
    assert simplified["max_abs_error_pct"] == pytest.approx(np.max(np.abs(np.r_[error_a, error_b])), rel=1e-12)
    assert simplified["max_abs_error_pct"] == pytest.approx(1.81, abs=0.005)  # the 1.81 % of notebook 04


def test_every_model_ik_refit_leaves_its_pose_out(study):
    # The leave-one-out parameters differ pose by pose (each refit saw different poses), around the all-pose fit.
    for objective, fit in study.fits.items():
        result, errors, refits = study.refits[objective]
        assert errors.shape == (15, 2) and len(refits) == 15
        for name in fit:
            values = np.array([refit[name] for refit in refits])
            assert np.ptp(values) > 0
            assert values.min() <= result.parameters[name] <= values.max()


def test_tables_have_their_rows(study):
    assert list(study.comparison["method"]) == list(model_ik.METHODS.values())
    assert len(study.calibration) == 2 * len(model_ik.STAGES)
    assert study.candidate_table.groupby("objective")["chosen"].sum().eq(1).all()


def test_the_reading_follows_the_numbers(study):
    lines = model_ik.reading(study)
    assert any("Calibrated for the IK" in line and "below the simplified IK's" in line for line in lines)
    # Move the IK calibration's maximum above the simplified IK's: the sentence says so.
    comparison = study.comparison.copy()
    simplified = comparison.loc[comparison["method"] == model_ik.METHODS["simplified"], "max_abs_error_pct"].item()
    comparison.loc[comparison["method"] == model_ik.METHODS["ik_fit"], "max_abs_error_pct"] = simplified + 0.5
    flipped = model_ik.reading(dataclasses.replace(study, comparison=comparison))
    line = next(line for line in flipped if line.startswith("Calibrated for the IK"))
    assert f"max {simplified + 0.5:.2f} %, not below" in line and "not under 1 %" in line
