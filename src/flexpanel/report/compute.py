"""Every result table that the report reads, computed afresh by the builders the notebooks call.

:func:`compute_results` is ``make reproduce`` without the notebooks: each builder of
:data:`flexpanel.report.results.RESULTS` called once on the paper's data, the tables
taken from what they return (:func:`flexpanel.report.results.result_tables`), so that
the claims table and the errata can be built (and tested) from fresh results in
seconds. It chooses nothing a notebook does not: the builders hold the seeds, grids and
fits. The timings are not a result table (``benchmarks/results_ik.csv``, recorded by
``make bench-record``, :mod:`flexpanel.data.recorded`).
"""

from __future__ import annotations

from ..backbone.ik import ik_errors
from ..backbone.k import k_estimates
from ..backbone.printed import printed_forms as arc_printed_forms
from ..backbone.tables import arc_forms_by_pose, misprint_evidence, platform_points_table, table1_ratio_check, \
    tables2_6_results
from ..data import load_table1, load_tables2_6, paper_parameter
from ..paper_fk.printed import eq4_printed_table, printed_form_verdicts
from ..paper_fk.printed import printed_forms as paper_printed_forms
from ..prbm.mobility import mobility_table
from ..studies.error_sources import ik_error_sources
from ..studies.k_model import k_model_table, model_k_at_poses
from ..studies.model_ik import model_ik_study
from ..studies.model_terms import model_terms_study
from ..studies.morphing import morphing_table
from ..studies.noise import N_SAMPLES, noise_study
from ..studies.paper_model import paper_model_study
from ..studies.validation import fk_vs_table1
from ..studies.workspace import ik_workspace
from .results import result_tables

__all__ = ["compute_results"]


def compute_results(*, n_samples=N_SAMPLES, study=None, terms_study=None):
    """The result tables of every notebook, by name (as :data:`flexpanel.report.results.RESULTS`).

    Parameters
    ----------
    n_samples : int
        Monte Carlo samples of each run of :func:`flexpanel.studies.noise.noise_study`
        (notebook 06's by default; fewer for a quick test).
    study : ModelIKStudy, optional
        :func:`flexpanel.studies.model_ik.model_ik_study` of Table 1, if already computed (it is
        the longest part: a test session computes it once).
    terms_study : ModelTermsStudy, optional
        :func:`flexpanel.studies.model_terms.model_terms_study` of Table 1, if already computed.

    Returns
    -------
    dict of str to pandas.DataFrame
    """
    table1, printed, L_d = load_table1(), load_tables2_6(), paper_parameter("L_d")
    returned = {
        table1_ratio_check: table1_ratio_check(table1),
        tables2_6_results: tables2_6_results(table1, printed, L_d=L_d),
        arc_printed_forms: arc_printed_forms(table1, printed, L_d=L_d),
        arc_forms_by_pose: arc_forms_by_pose(table1, L_d=L_d),
        platform_points_table: platform_points_table(table1, L_d=L_d),
        misprint_evidence: misprint_evidence(table1, printed, L_d=L_d),
        k_estimates: k_estimates(table1, L_d=L_d),
        k_model_table: k_model_table(table1, L_d=L_d),
        model_k_at_poses: model_k_at_poses(table1, L_d=L_d),
        ik_errors: ik_errors(table1, L_d=L_d),
        fk_vs_table1: fk_vs_table1(table1, L_d=L_d),
        paper_printed_forms: paper_printed_forms(L_d=L_d),
        printed_form_verdicts: printed_form_verdicts(L_d=L_d),
        eq4_printed_table: eq4_printed_table(L_d=L_d),
        paper_model_study: paper_model_study(table1, L_d=L_d),
        mobility_table: mobility_table(),
        ik_workspace: ik_workspace(table1, L_d=L_d),
        ik_error_sources: ik_error_sources(table1, L_d=L_d),
        noise_study: noise_study(table1, L_d=L_d, n_samples=n_samples),
        morphing_table: morphing_table(table1, L_d=L_d),
        model_ik_study: model_ik_study(table1, L_d=L_d) if study is None else study,
        model_terms_study: model_terms_study(table1, L_d=L_d) if terms_study is None else terms_study,
    }
    return result_tables(returned)
