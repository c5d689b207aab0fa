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
