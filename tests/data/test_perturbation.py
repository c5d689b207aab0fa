"""The round-off perturbation of the data (FLEXPANEL_ULPS): a few ulps, seeded, never zero, keys untouched."""

import numpy as np
import pytest

from flexpanel.data import load_table1, load_tables2_6, paper_parameter, perturbation


def test_unset_means_the_data_as_printed(monkeypatch):
    monkeypatch.delenv(perturbation.ENVIRONMENT, raising=False)
    assert perturbation.ulps() == 0
    assert load_table1()["x_M"].iloc[0] == 174.06


def test_the_measured_columns_move_by_a_few_ulps_and_the_keys_not_at_all(monkeypatch):
    monkeypatch.setenv(perturbation.ENVIRONMENT, "4")
    clean, moved = None, load_table1()
    monkeypatch.setenv(perturbation.ENVIRONMENT, "0")
    clean = load_table1()
    for column in ("x_M", "z_M", "beta_deg", "ratio_mm_per_deg"):
        steps = (moved[column] - clean[column]).abs() / np.spacing(clean[column].abs())
        assert ((steps >= 1) & (steps <= 4 + 1e-9)).all(), column  # never 0, at most 4 ulps
    for column in ("series", "L_a", "L_b"):
        assert moved[column].equals(clean[column])
    again = load_table1()
    assert again.equals(clean)
    monkeypatch.setenv(perturbation.ENVIRONMENT, "4")
    assert load_table1().equals(moved)  # seeded: the same moves every time
    tables = load_tables2_6()
    assert tables["table"].equals(load_tables2_6()["table"])


def test_the_parameters_move_too(monkeypatch):
    paper_parameter.cache_clear()
    monkeypatch.setenv(perturbation.ENVIRONMENT, "4")
    try:
        assert 0 < abs(paper_parameter("L_d") - 210.0) <= 4 * np.spacing(210.0)
    finally:
        paper_parameter.cache_clear()


@pytest.mark.parametrize("value", ["-1", "4.0", "four", "٤"])
def test_a_bad_setting_is_refused_by_name(monkeypatch, value):
    monkeypatch.setenv(perturbation.ENVIRONMENT, value)
    with pytest.raises(ValueError, match="FLEXPANEL_ULPS"):
        perturbation.ulps()
