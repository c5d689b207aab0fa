"""figures/*.csv are the fresh results at the precision RESULTS states for each table, byte for byte."""

import pandas as pd
import pytest

from flexpanel.data import perturbation
from flexpanel.data.paths import FIGURES_DIR, REPO_FIGURES_DIR
from flexpanel.report.compute import compute_results
from flexpanel.report.results import RESULTS, save_result, stated_precision


@pytest.fixture(scope="module")
def written(study, terms_study, tmp_path_factory):
    """Every result table computed afresh, as the notebooks compute it (all Monte Carlo samples), and saved."""
    folder = tmp_path_factory.mktemp("results")
    for name, frame in compute_results(study=study, terms_study=terms_study).items():
        save_result(frame, name, folder)
    return folder


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_every_stored_table_is_the_fresh_one_at_its_stated_precision(written, name):
    assert (written / f"{name}.csv").read_text() == (FIGURES_DIR / f"{name}.csv").read_text()


def test_stated_precision_rounds_every_float_column_and_removes_negative_zeros():
    frame = pd.DataFrame({"k_mm_per_rad": [210.408019672, -2.8e-14], "estimate": ["a", "b"]})
    stated = stated_precision(frame, "k_estimates")
    assert stated["k_mm_per_rad"].tolist() == [210.40802, 0.0]
    assert str(stated["k_mm_per_rad"].iloc[1]) == "0.0"  # not -0.0
    with pytest.raises(ValueError, match="columns it does not have"):
        stated_precision(pd.DataFrame({"x": [1.0]}), "table2")  # Table 2's stated columns are absent


def test_perturbed_results_are_not_written_into_the_repository(monkeypatch, tmp_path):
    frame = pd.DataFrame({"estimate": ["a"], "k_mm_per_rad": [1.0]})
    monkeypatch.setenv(perturbation.ENVIRONMENT, "4")
    with pytest.raises(ValueError, match="for the machine test only"):
        save_result(frame, "k_estimates", REPO_FIGURES_DIR)
    assert save_result(frame, "k_estimates", tmp_path).is_file()  # elsewhere: written
