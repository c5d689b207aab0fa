"""The reproduction report: the paper's claims against the regenerated results.

The overview notebook (``notebooks/00_overview.ipynb``) builds its claims table from
the result tables that the other notebooks write into ``figures/``
(:mod:`flexpanel.report.results`), and from the paper's claims transcribed in
``data/claims.csv``: no reproduced number here is typed in. Each ``_claim_*`` function
reads the results of one notebook and returns the reproduced value, a status and the
reason for it.

Statuses: ``reproduced`` (the claim holds on the recomputation), ``differs`` (the
recomputation contradicts the claim or the printed value), ``not checkable`` (the
paper gives nothing that could be recomputed).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..data import claims as paper_claims
from ..data import load_tables2_6, paper_value
from ..prbm.mobility import FIGURE3_LABEL, FIGURE3_PRBM
from ..studies.noise import RUN_K_REFITTED
from ..studies.realtime import REAL_TIME_BUDGETS  # one cycle of a control loop, s
from ..studies.workspace import REGION_WHOLE
from .results import Results, figure3_mobility, k_fit_rows, labelled_row, tables2_6_frame

__all__ = ["claims_table", "STATUSES"]

STATUSES = ("reproduced", "differs", "not checkable")

# The criteria this report applies where the paper gives none (each is stated in the reason it produces):
LINEAR_R2 = 0.99              # "linearly proportional": the line through the origin explains >= 99 % of var(ΔL)
K_AGREEMENT_SE = 2.0          # k "is" L_d when it lies within 2 standard errors of it

# Which notebook writes which result file (for the error message of a missing one).
_WRITERS = {
    "table1": "01_table1",
    "table2": "02_backbone_arc", "table3": "02_backbone_arc", "table4": "02_backbone_arc",
    "table5": "02_backbone_arc", "table6": "02_backbone_arc", "arc_printed_forms": "02_backbone_arc",
    "k_estimates": "03_figure5_k",
    "ik_errors": "04_figure6_ik_error",
    "fk_vs_table1": "05_forward_kinematics",
    "paper_model_vs_equilibrium": "05b_paper_model_and_mobility",
    "paper_printed_forms": "05b_paper_model_and_mobility",
    "mobility": "05b_paper_model_and_mobility",
    "ik_workspace_summary": "06_ik_workspace",
    "ik_error_sources": "06_ik_workspace",
    "ik_noise_montecarlo": "06_ik_workspace",
    "ik_noise_summary": "06_ik_workspace",
    "realtime": "07_realtime",
}


def _claim_ratio_column(results):
    t1 = results["table1"]
    wrong = t1[t1["beyond_beta_rounding"]]
    rounding = t1[t1["differs"] & ~t1["beyond_beta_rounding"]]
    listed = "; ".join(
        f"L_a = {r.L_a:.0f}, L_b = {r.L_b:.0f}: printed {r.ratio_printed:.3f}, recomputed {r.ratio_recomputed:.4f}"
        for r in wrong.itertuples()
    )
    return (
        f"{len(t1) - len(wrong)} of {len(t1)} printed ratios consistent with the printed β and its rounding "
        f"({len(t1) - len(wrong) - len(rounding)} equal to the rounded recomputation, {len(rounding)} only within "
        f"β's rounding); {len(wrong)} not: {listed}",
        "differs" if len(wrong) else "reproduced",
        f"{len(wrong)} of the printed ratios cannot come from the printed β, even allowing for its rounding",
        "01",
    )


def _claimtables2_6_frame(results):
    tables = tables2_6_frame(results)
    flags = tables[[c for c in tables.columns if c.endswith("_differs")]]
    n_cells, n_bad = flags.size, int(flags.to_numpy().sum())
    per_column = ", ".join(f"{c.removesuffix('_differs')} {int(flags[c].sum())}" for c in flags.columns)
    return (
        f"{n_cells - n_bad} of {n_cells} printed cells reproduced at their printed precision "
        f"(differing: {per_column})",
        "differs" if n_bad else "reproduced",
        "misprints (Table 2 X_m and (L_a + L_b)/2), rounding slips, values computed from rounded inputs, "
        "Table 4's e_L copied from Table 3: see the errata",
        "02",
    )


def _claim_backbone_length(results, bound):
    tables = tables2_6_frame(results)
    recomputed = 1000 * tables["e_L_recomputed"].abs()
    relative = 100 * recomputed / (1000 * tables["mean_length_recomputed"])
    printed = load_tables2_6()["e_L"].abs()
    return (
        f"max |e_L| = {recomputed.max():.2f} mm ({relative.max():.2f} % of (L_a + L_b)/2); "
        f"the printed tables give at most {1000 * printed.max():.1f} mm",
        "reproduced" if relative.max() < bound else "differs",
        f"'very close' judged against the paper's own {bound:g} % accuracy: L_m differs from the mean panel length "
        f"by at most {relative.max():.2f} %; the printed tables understate the largest e_L because of Table 2's "
        "misprinted (L_a + L_b)/2",
        "02",
    )


def _claim_k_linear(results):
    t1 = results["table1"]
    _, fit, _ = k_fit_rows(results)
    delta_L, beta = t1["delta_L"], np.radians(t1["beta_deg"])
    residual = delta_L - fit.k_mm_per_rad * beta
    r2 = 1 - float((residual**2).sum() / ((delta_L - delta_L.mean()) ** 2).sum())
    return (
        f"ΔL = kβ through the origin: k = {fit.k_mm_per_rad:.2f} ± {fit.std_error_mm_per_rad:.2f} mm/rad "
        f"({fit.k_mm_per_deg:.4f} mm/deg), R² = {r2:.4f}, residuals {residual.min():+.2f} to {residual.max():+.2f} mm",
        "reproduced" if r2 >= LINEAR_R2 else "differs",
        f"the line through the origin explains {100 * r2:.2f} % of the variance of ΔL (criterion: "
        f"{100 * LINEAR_R2:.0f} %); the paper prints no value of k to compare with",
        "03",
    )


def _claim_k_material(results):
    k, fit, geometric = k_fit_rows(results)
    z = (fit.k_mm_per_rad - geometric.k_mm_per_rad) / fit.std_error_mm_per_rad
    spread = k.drop(index="geometry: k = L_d")["k_mm_per_rad"]
    return (
        f"fitted k = {fit.k_mm_per_rad:.2f} mm/rad, {z:+.2f} standard errors from L_d = "
        f"{geometric.k_mm_per_rad:.0f} mm; other estimators {spread.min():.2f} to {spread.max():.2f} mm/rad",
        "differs" if abs(z) <= K_AGREEMENT_SE else "reproduced",
        f"two panels kept L_d apart give k = L_d whatever their material; the data agree with that within "
        f"{K_AGREEMENT_SE:g} standard errors, so they show no material dependence (only one material was tested)",
        "03",
    )


def _claim_ik_under_2pct(results, bound):
    ik = results["ik_errors"]
    errors = np.abs(ik[["error_L_a_pct", "error_L_b_pct"]].to_numpy())
    loo = np.abs(ik[["error_L_a_loo_pct", "error_L_b_loo_pct"]].to_numpy())
    text = (
        f"max |error| {errors.max():.2f} % with k fitted to all 15 poses (as the paper does), "
        f"{loo.max():.2f} % with k fitted without the predicted pose (leave-one-out)"
    )
    holds = max(errors.max(), loo.max()) < bound
    return (
        text,
        "reproduced" if holds else "differs",
        f"margin {bound - errors.max():+.2f} points (leave-one-out {bound - loo.max():+.2f}) to the {bound:g} % bound",
        "04",
    )


def _claim_ik_workspace(results, bound):
    whole = labelled_row(results["ik_workspace_summary"], "region", REGION_WHOLE, result="ik_workspace_summary")
    return (
        f"against the forward model on notebook 06's grid of lengths ({whole.points:.0f} poses): max |error| "
        f"{whole.max_abs_error_pct:.2f} %, both panels under {bound:g} % on {100 * whole.fraction_both_under:.2f} % "
        "of the grid",
        "reproduced" if whole.max_abs_error_pct < bound else "differs",
        "beyond the 15 poses the bound holds almost everywhere but not everywhere: the method's own error "
        "(against an exact model) reaches the bound at the largest bends (notebook 06)",
        "06",
    )


def _claim_ik_noise(results, bound):
    refit = labelled_row(results["ik_noise_summary"], "run", RUN_K_REFITTED, result="ik_noise_summary")
    noise = results["ik_noise_montecarlo"]
    return (
        f"tracker noise {refit.sigma_mm:.2f} mm RMS per coordinate (assumed), k refitted per sample, "
        f"{refit.n_samples:.0f} samples: P(max |error| < {bound:g} %) = {refit.p_max_under_limit:.4f}, max |error| "
        f"95 % band {refit['max_error_p2.5_pct']:.2f} to {refit['max_error_p97.5_pct']:.2f} %",
        "reproduced" if refit.p_max_under_limit > 0.95 else "differs",
        f"the noise moves each Figure 6 error by at most {noise[['sd_a_pct', 'sd_b_pct']].to_numpy().max():.2f} "
        "points (one standard deviation): small against the margin",
        "06",
    )


def _claim_mobility(results, paper_value):
    mob, row = figure3_mobility(results)
    return (
        f"D_f = {row.D_f} from the Figure 3 model as data (n = {row.n_links}, P_L = {row.n_lower_pairs}); "
        f"textbook checks: " + ", ".join(f"{m} {d}" for m, d in mob["D_f"].items() if m != FIGURE3_LABEL),
        "reproduced" if row.D_f == paper_value else "differs",
        "the Grübler–Kutzbach count of Eq 11 is right for the pseudo-rigid-body model",
        "05b",
    )


def _claim_full_pose_control(results):
    d_f = int(figure3_mobility(results)[1].D_f)
    actuated = [pair.name for pair in FIGURE3_PRBM if pair.kind == "P"]
    return (
        f"D_f = {d_f}, with {len(actuated)} actuated pairs ({', '.join(actuated)}): the other "
        f"{d_f - len(actuated)} DOF is set by elastic equilibrium, so the reachable poses form a "
        f"{len(actuated)}-D surface in (x_M, z_M, beta)",
        "differs" if d_f > len(actuated) else "reproduced",
        "the actuators cannot command all the pose parameters independently; the IK is handed three numbers and "
        "uses position for L_m and beta for ΔL without checking that they agree",
        "05b",
    )


def _claim_real_time(results):
    rt = results["realtime"]
    single = labelled_row(rt, "quantity", "closed_form_single", result="realtime")
    batch = labelled_row(rt, "quantity", "closed_form_batch", result="realtime")
    budget_name = "1 kHz control loop"
    budget = REAL_TIME_BUDGETS[budget_name]
    return (
        f"closed form {single.wall:.2f} {single.unit} per call, {batch.wall / 1e6:.0f} million poses/s in batch "
        f"(medians recorded by make bench-record, {single.date})",
        "reproduced" if single.seconds_per_pose < budget else "differs",
        f"one call takes {single.seconds_per_pose / budget:.1e} of one cycle of a {budget_name}",
        "07",
    )


def _claim_numerical_not_real_time(results):
    numerical = labelled_row(results["realtime"], "quantity", "numerical_single", result="realtime")
    budget_name = "100 Hz control loop"
    budget = REAL_TIME_BUDGETS[budget_name]
    fits = numerical.seconds_per_pose < budget
    return (
        f"a numerical IK (least squares on the exact forward model): {numerical.wall:.2f} {numerical.unit} per pose, "
        f"cold start (recorded by make bench-record, {numerical.date})",
        "differs" if fits else "reproduced",
        f"{'within' if fits else 'beyond'} one cycle of a {budget_name} on a 2-core machine: numerical IK is "
        f"{'applicable' if fits else 'not applicable'} at that rate",
        "07",
    )


def _claim_forward_model(results):
    fk = results["fk_vs_table1"]
    paper = results["paper_model_vs_equilibrium"]
    solved = paper["dpos_paper_meas_mm"].notna()
    rms = float(np.sqrt(np.mean(fk["fk_position_error"] ** 2)))
    return (
        f"equilibrium model vs Table 1: position rms {rms:.2f} mm, max {fk.fk_position_error.max():.2f} mm, "
        f"tip angle max |error| {fk.fk_beta_error_deg.abs().max():.2f} deg; the paper's x-force model (Eq 4 "
        f"completed) solves {int(solved.sum())} of {len(paper)} inputs, median position error against Table 1 "
        f"{paper.loc[solved, 'dpos_paper_meas_mm'].median():.2f} mm",
        "not checkable",
        "the paper reports no accuracy of its forward model; the printed Eqs 2–8 and 4 need corrections to be "
        "solved at all (errata)",
        "05, 05b",
    )


def _paper_value(value, unit):
    """A number with its unit, a pointer to the printed table, or a note that nothing is printed."""
    if not value:
        return "(no value printed)"
    try:
        float(value)
    except ValueError:
        return value
    return f"{value} {unit}".strip()


def claims_table(results=None):
    """One row per claim of ``data/claims.csv``: paper value, reproduced value, status, reason.

    Parameters
    ----------
    results : Results or mapping of name to DataFrame, optional
        The result tables (:class:`flexpanel.report.results.Results`); default: read
        from ``figures/``.

    Returns
    -------
    pandas.DataFrame
        Columns ``claim``, ``section``, ``paper value``, ``reproduced``, ``status``,
        ``reason`` and ``notebook``, indexed by the claim id.
    """
    results = Results() if results is None else results
    claims = paper_claims()
    bound = paper_value("ik_under_2pct")
    checks = {
        "ratio_column": lambda: _claim_ratio_column(results),
        "tables2_6": lambda: _claimtables2_6_frame(results),
        "backbone_length": lambda: _claim_backbone_length(results, bound),
        "k_linear": lambda: _claim_k_linear(results),
        "k_material": lambda: _claim_k_material(results),
        "ik_under_2pct": lambda: _claim_ik_under_2pct(results, bound),
        "ik_under_2pct_workspace": lambda: _claim_ik_workspace(results, bound),
        "ik_under_2pct_noise": lambda: _claim_ik_noise(results, bound),
        "mobility": lambda: _claim_mobility(results, int(paper_value("mobility"))),
        "full_pose_control": lambda: _claim_full_pose_control(results),
        "real_time": lambda: _claim_real_time(results),
        "numerical_not_real_time": lambda: _claim_numerical_not_real_time(results),
        "forward_model": lambda: _claim_forward_model(results),
    }
    rows = []
    for claim_id, check in checks.items():
        variant = claim_id.partition("_2pct_")[2]  # the 2 % claim is checked three ways
        source = claims.loc["ik_under_2pct" if variant else claim_id]
        reproduced, status, reason, notebook = check()
        assert status in STATUSES, status
        printed = _paper_value(source.paper_value, source.unit)
        label = source.claim + {"": "", "workspace": " (over the whole workspace)",
                                "noise": " (under tracker noise)"}[variant]
        rows.append(
            {"id": claim_id, "claim": label, "section": source.section, "paper value": printed,
             "reproduced": reproduced, "status": status, "reason": reason, "notebook": notebook}
        )
    return pd.DataFrame(rows).set_index("id")


