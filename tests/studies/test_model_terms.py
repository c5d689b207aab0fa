"""Notebook 10's study: what the poses can tell, the paired comparisons and the reading follow the numbers."""

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, calibrate, load_table1
from flexpanel.studies import model_terms as mt
from flexpanel.studies.model_ik import VERDICTS

TABLE1 = load_table1()


@pytest.fixture(scope="module")
def tables():
    result = calibrate(TABLE1, L_d=PAPER_L_D, fit=("frame_x", "frame_z", "frame_angle", "platform_width"),
                       leave_one_out=False)
    return mt.sensitivity_tables(result, TABLE1, L_d=PAPER_L_D)


def test_the_clamps_are_reparametrisations_of_the_offsets_the_frame_and_the_marker(tables):
    # A base clamp is both actuators' offset with the frame moved along x; a platform clamp is the tracked point
    # moved along the platform's normal with the same offsets: no pose can tell them from those.
    terms = tables["terms"].set_index("term")
    assert terms.loc["base_clamp", "unique_effect_mm"] < 1e-9 * terms.loc["base_clamp", "effect_rms_mm"]
    assert terms.loc["platform_clamp", "unique_effect_mm"] < 1e-9 * terms.loc["platform_clamp", "effect_rms_mm"]
    assert terms.loc["platform_width", "unique_effect_mm"] > 1.0  # the platform width is not one of them
    singular = tables["singular"]
    calibration = singular[singular["terms"] == "calibration's parameters"]
    assert int(np.sum(calibration["relative"] > 1e-9)) == len(calibration) - 2


def test_the_pair_correlations_are_symmetric_and_name_the_curvatures(tables):
    pairs = tables["pairs"].set_index(["first", "second"])
    assert pairs.loc[("curvature_a", "curvature_b"), "correlation"] == pytest.approx(-1.0, abs=1e-9)
    assert not pairs.loc[("curvature_a", "curvature_b"), "separable"]
    assert len(pairs) == len(mt.SENSITIVITY_TERMS) * (len(mt.SENSITIVITY_TERMS) - 1) // 2
    assert (pairs["correlation"].abs() <= 1 + 1e-12).all()


def _held_out(better):
    """A held-out table in which the terms' model is better (or worse) than the geometry's at every pose."""
    n = 15
    rng = np.random.default_rng(0)
    base = 2.0 + rng.random(n)
    terms = base - 1.0 if better else base + 1.0
    return pd.DataFrame({"terms_position_mm": terms, "geometry_position_mm": base,
                         "terms_dbeta_deg": 0.1 * terms, "geometry_dbeta_deg": 0.1 * base,
                         "terms_a_pct": terms / 3, "terms_b_pct": terms / 3,
                         "simplified_a_pct": base / 3, "simplified_b_pct": base / 3})


@pytest.mark.parametrize("better, verdict", [(True, "smaller"), (False, "larger")])
def test_the_paired_table_says_which_model_is_better(better, verdict):
    paired = mt.paired_table(_held_out(better)).set_index(["quantity", "statistic"])
    for quantity in ("position (mm)", "tip angle (deg)", "IK lengths (%)"):
        assert paired.loc[(quantity, "rms difference"), "verdict"] == VERDICTS[verdict]
        assert paired.loc[(quantity, "poses where the first is better"), "estimate"] == (15 if better else 0)


def test_the_study_chooses_in_every_fold_and_its_reading_follows_the_targets(terms_study, monkeypatch):
    assert len(terms_study.nested["terms"].folds) == len(TABLE1)
    summary = terms_study.summary.set_index("model")
    terms = summary.loc[mt.MODELS["terms"]]
    lines = mt.reading(terms_study, L_d=PAPER_L_D)
    assert f"{terms.position_rms_mm:.2f} mm with the terms'" in lines[1]
    expected = "met" if terms.position_rms_mm <= mt.TARGETS["position_rms_mm"] else "not met"
    assert f"target {mt.TARGETS['position_rms_mm']:.1f} mm: {expected};" in lines[1]
    monkeypatch.setitem(mt.TARGETS, "position_rms_mm", 2 * float(terms.position_rms_mm))  # now met, or still
    assert "mm: met;" in mt.reading(terms_study, L_d=PAPER_L_D)[1]
    monkeypatch.setitem(mt.TARGETS, "position_rms_mm", 0.5 * float(terms.position_rms_mm))
    assert "mm: not met;" in mt.reading(terms_study, L_d=PAPER_L_D)[1]


def test_the_target_row_carries_the_simplified_iks_rms(terms_study):
    summary = terms_study.summary.set_index("model")
    assert summary.loc[mt.MODELS["target"], "ik_rms_pct"] == summary.loc[mt.MODELS["simplified"], "ik_rms_pct"]
    assert summary.loc[mt.MODELS["target"], "position_rms_mm"] == mt.TARGETS["position_rms_mm"]


def test_the_noise_floor_of_a_midpoint_of_two_markers():
    position, angle = mt.noise_floor(210.0, sigma=1.0)
    assert position == 1.0 and angle == pytest.approx(np.degrees(np.sqrt(2) / 210.0))
