"""Every result table that the report reads, computed afresh by the functions the notebooks call.

:func:`compute_results` is the recipe of ``make reproduce`` without the notebooks: the
same package functions on the same data, so that the claims table and the errata can be
built (and tested) from fresh results in seconds. The notebooks show and save the same
tables; the timings are not a result table (``benchmarks/results_ik.csv``, recorded by
``make bench-record``, :mod:`flexpanel.data.recorded`).
"""

from __future__ import annotations

import numpy as np

from ..backbone.ik import ik_errors
from ..backbone.k import calibrate_k, k_estimates
from ..backbone.printed import printed_forms as arc_printed_forms
from ..backbone.tables import arc_forms_by_pose, check_tables2_6, misprint_evidence, platform_points_table, \
    recompute_tables2_6, table1_ratio_check, tables2_6_results, theta_vs_beta
from ..data import load_table1, load_tables2_6, paper_parameter, paper_value
from ..paper_fk.eq4 import paper_model_table
from ..paper_fk.printed import EQ4_DEMO, eq4_printed_table, printed_form_verdicts
from ..paper_fk.printed import printed_forms as paper_printed_forms
from ..prbm.mobility import mobility_table
from ..studies import noise
from ..studies.error_sources import ik_error_sources
from ..studies.k_model import k_model_table, model_k_at_poses, model_k_fit
from ..studies.model_ik import model_ik_study
from ..studies.morphing import PATH_END, PATH_POINTS, PATH_START, morphing_table, straight_midpoint_path
from ..studies.paper_model import paper_model_vs_equilibrium
from ..studies.validation import fk_vs_table1
from ..studies.workspace import GRID_LINES, ik_error_grid, ik_workspace_summary

__all__ = ["compute_results"]


def compute_results(*, n_samples=noise.N_SAMPLES, grid_lines=GRID_LINES, seed=noise.SEED, study=None):
    """The result tables of every notebook, by name (as :data:`flexpanel.report.results.RESULTS`).

    Parameters
    ----------
    n_samples : int
        Monte Carlo samples of the tracker-noise runs (notebook 06 uses 4000).
    grid_lines : array_like
        Grid lines of the workspace map (mm; notebook 06's by default).
    seed : int
        The Monte Carlo seed (notebook 06's).
    study : ModelIKStudy, optional
        :func:`flexpanel.studies.model_ik.model_ik_study` of Table 1, if already computed (it is
        the longest part: a test session computes it once).

    Returns
    -------
    dict of str to pandas.DataFrame
    """
    L_d = paper_parameter("L_d")
    limit = paper_value("ik_under_2pct")
    table1 = load_table1()
    k = calibrate_k(table1)
    results = {"table1": table1_ratio_check(table1)}
    printed = load_tables2_6()
    check = check_tables2_6(printed, recompute_tables2_6(table1, L_d=L_d), L_d=L_d)
    tables = tables2_6_results(check, theta_vs_beta(table1, L_d=L_d))
    results.update(tables)
    results["arc_printed_forms"] = arc_printed_forms(table1, printed, L_d=L_d)
    results["arc_forms_by_pose"] = arc_forms_by_pose(table1, L_d=L_d)
    results["platform_points"] = platform_points_table(table1, L_d=L_d)
    results["tables2_6_misprints"] = misprint_evidence(tables, printed, L_d=L_d)
    results["k_estimates"] = k_estimates(table1, L_d=L_d)
    results["k_model"] = k_model_table(table1, L_d=L_d)
    results["k_at_poses"] = model_k_at_poses(table1, L_d=L_d)
    results["ik_errors"] = ik_errors(table1, k=k, L_d=L_d)
    results["fk_vs_table1"] = fk_vs_table1(table1, L_d=L_d)
    results["paper_printed_forms"] = paper_printed_forms(L_d=L_d)
    results["paper_printed_form_verdicts"] = printed_form_verdicts(results["paper_printed_forms"])
    results["eq4_printed"] = eq4_printed_table(*EQ4_DEMO, L_d=L_d)
    results["paper_model_vs_equilibrium"] = paper_model_vs_equilibrium(table1, paper_model_table(table1, L_d=L_d)[0],
                                                                       L_d=L_d)
    results["mobility"] = mobility_table()
    results["ik_workspace_summary"] = ik_workspace_summary(ik_error_grid(grid_lines, grid_lines, k=k, L_d=L_d), table1,
                                                           limit=limit, model_k=model_k_fit(table1, L_d=L_d))
    results["ik_error_sources"] = ik_error_sources(table1, k=k, L_d=L_d)
    runs = {noise.RUN_K_REFITTED: noise.tracker_noise_montecarlo(table1, rng=np.random.default_rng(seed),
                                                                 n_samples=n_samples, L_d=L_d),
            noise.RUN_K_FIXED: noise.tracker_noise_montecarlo(table1, rng=np.random.default_rng(seed),
                                                              n_samples=n_samples, L_d=L_d, refit_k=False)}
    results["ik_noise_summary"] = noise.noise_summary(runs, sigma=noise.TRACKER_SIGMA_MM, seed=seed, limit=limit)
    rounded = noise.rounding_montecarlo(table1, rng=np.random.default_rng(seed + 1), n_samples=n_samples, L_d=L_d)
    results["ik_noise_montecarlo"] = noise.noise_table(noise.noise_bands(runs[noise.RUN_K_REFITTED], table1),
                                                       noise.noise_bands(rounded, table1))
    path, _, s = straight_midpoint_path(PATH_START, PATH_END, PATH_POINTS, k=k, L_d=L_d, shapes=False)
    results["morphing_path"] = morphing_table(path, s)
    study = model_ik_study(table1, L_d=L_d) if study is None else study
    results["ik_model_vs_simplified"] = study.comparison
    results["calibration"] = study.calibration
    results["calibration_candidates"] = study.candidate_table
    results["calibration_folds"] = study.folds
    results["ik_paired_comparison"] = study.paired
    return {name: frame.reset_index() if frame.index.name is not None else frame for name, frame in results.items()}
