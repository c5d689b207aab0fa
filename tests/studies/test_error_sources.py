"""The split of Figure 6's errors into the IK's own and the model's."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, calibrate_k, forward_kinematics, inverse_kinematics, load_table1
from flexpanel.studies.error_sources import ik_error_sources

TABLE1 = load_table1()
K = calibrate_k(TABLE1)
SOURCES = ik_error_sources(TABLE1, k=K, L_d=PAPER_L_D)


def test_the_split_is_exact():
    for panel in "ab":
        total = SOURCES[f"ik_vs_measured_{panel}_pct"]
        parts = SOURCES[f"ik_vs_model_{panel}_pct"] + SOURCES[f"model_through_ik_{panel}_pct"]
        assert np.allclose(total, parts, atol=1e-12, rtol=0)


def test_each_source_against_direct_calls():
    L_a, L_b = TABLE1.L_a.to_numpy(), TABLE1.L_b.to_numpy()
    beta = np.radians(TABLE1.beta_deg.to_numpy())
    ik_a, ik_b = inverse_kinematics(TABLE1.x_M.to_numpy(), TABLE1.z_M.to_numpy(), beta, k=K, L_d=PAPER_L_D)
    assert np.allclose(SOURCES.ik_vs_measured_a_pct, 100 * (ik_a - L_a) / L_a, atol=1e-12)
    assert np.allclose(SOURCES.ik_vs_measured_b_pct, 100 * (ik_b - L_b) / L_b, atol=1e-12)
    for i in (0, 4, 14):  # single solves
        model = forward_kinematics(L_a[i], L_b[i], L_d=PAPER_L_D)
        m_a, m_b = inverse_kinematics(model.x_M, model.z_M, model.beta, k=K, L_d=PAPER_L_D)
        assert SOURCES.ik_vs_model_a_pct[i] == pytest.approx(100 * (m_a - L_a[i]) / L_a[i], abs=1e-9)
        assert SOURCES.ik_vs_model_b_pct[i] == pytest.approx(100 * (m_b - L_b[i]) / L_b[i], abs=1e-9)
        assert SOURCES.model_position_mm[i] == pytest.approx(
            np.hypot(model.x_M - TABLE1.x_M[i], model.z_M - TABLE1.z_M[i]), abs=1e-9)
        assert SOURCES.model_dbeta_deg[i] == pytest.approx(np.degrees(model.beta - beta[i]), abs=1e-9)
    assert list(SOURCES.L_a) == list(L_a) and len(SOURCES) == 15


def test_no_pose_gives_an_empty_table_and_no_fit():
    empty = ik_error_sources(TABLE1.iloc[:0], k=K, L_d=PAPER_L_D)
    assert list(empty.columns) == list(SOURCES.columns) and len(empty) == 0
    with pytest.raises(ValueError, match="poses has no row: k of Eq 20 is fitted to one pose or more"):
        ik_error_sources(TABLE1.iloc[:0], L_d=PAPER_L_D)


@pytest.mark.parametrize("arguments, error, message", [
    (dict(table1=TABLE1.to_numpy()), TypeError, r"table1 must be a pandas DataFrame"),
    (dict(table1=TABLE1.drop(columns="series")), ValueError, r"table1 has no column 'series'"),
    (dict(table1=TABLE1.assign(z_M=TABLE1.z_M.where(TABLE1.index != 9, np.inf))), ValueError,
     r"table1 column 'z_M', row 9 \(by position\): inf is not finite"),
    (dict(table1=TABLE1.assign(x_M=TABLE1.x_M / 1000)), ValueError, r"table1 column 'x_M': its largest"),
    (dict(k="210"), TypeError, r"k must be a real number"),
    (dict(k=-210.0), ValueError, r"k must be > 0"),
    (dict(L_d=np.nan), ValueError, r"L_d must be finite"),
    (dict(geometry={"base_clamp": 5.0}), TypeError, r"geometry must be a flexpanel.Geometry"),
])
def test_bad_arguments_are_named_before_any_solve(arguments, error, message):
    with pytest.raises(error, match=message):
        ik_error_sources(**{"table1": TABLE1, "k": K, "L_d": PAPER_L_D, **arguments})
