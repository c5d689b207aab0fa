"""Results shared by the test files of one session (one computation per pytest-xdist worker)."""

import pytest

from flexpanel import PAPER_L_D, load_table1
from flexpanel.report.compute import compute_results
from flexpanel.studies.model_ik import model_ik_study
from flexpanel.studies.model_terms import model_terms_study


@pytest.fixture(scope="session")
def study():
    """Notebook 09's study of Table 1 (the longest computation of the fresh results)."""
    return model_ik_study(load_table1(), L_d=PAPER_L_D)


@pytest.fixture(scope="session")
def terms_study():
    """Notebook 10's study of Table 1 (the second longest)."""
    return model_terms_study(load_table1(), L_d=PAPER_L_D)


@pytest.fixture(scope="session")
def fresh(study, terms_study):
    """Every result table computed afresh by the package (no notebook run), with fewer Monte Carlo samples.

    Tests must not change these frames in place: they copy what they alter.
    """
    return compute_results(n_samples=200, study=study, terms_study=terms_study)
