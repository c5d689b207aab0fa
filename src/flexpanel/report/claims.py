"""The reproduction report: the paper's claims against the regenerated results.

The overview notebook (``notebooks/00_overview.ipynb``) builds its claims table from
the result tables that the other notebooks write into ``figures/``
(:mod:`flexpanel.report.results`), from the recorded timings and the real-time budgets
(:mod:`flexpanel.data.recorded`), from the paper's claims transcribed in
``data/claims.csv`` and from this project's criterion for each claim,
``data/claim_criteria.csv`` (the rule in words and its threshold, as data). No
reproduced number here is typed in: each ``_claim_*`` function reads the results, applies
the criterion and returns a :class:`Verdict` whose reason is formatted from the numbers
that decided it, so that a result crossing its criterion changes both the status and the
reason (``tests/report/test_claims.py``). The table holds the paper's scientific claims
only: misprints, and tables that do not follow from their own inputs, are errata
(:mod:`flexpanel.report.errata`); every count in a reason counts distinct things (distinct
printed forms, distinct cells).

Statuses (:data:`STATUSES`):

- ``reproduced``: the claim holds on the recomputation, by its criterion;
- ``contradicted``: the recomputation contradicts it, by its criterion;
- ``not checkable``: the paper's data cannot decide it (the reason says why);
- ``beyond the paper``: an extension this project adds, with its own result; it is not
  counted for or against the paper.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..data import claim_criteria, load_tables2_6, paper_count, paper_value
from ..data.recorded import real_time_budgets
from ..data import claims as paper_claims
from ..prbm.mobility import FIGURE3_LABEL, FIGURE3_PRBM
from ..studies.k_model import (K_DATA, K_DATA_GROWTH, K_MODEL_FIT, K_MODEL_LARGEST, K_MODEL_SMALLEST,
                               K_SMALL_BEND, K_STIFFNESS, STIFFNESS_RATIOS)
from ..studies.model_ik import METHODS
from ..studies.model_terms import MODELS as TERM_MODELS
from ..studies.model_terms import TARGETS as TERM_TARGETS
from ..studies.noise import RUN_K_REFITTED
from ..studies.paper_model import FORCE_RATIO_TOL
from ..studies.workspace import REGION_WHOLE, REGION_WHOLE_MODEL_K
from ..formatting import power
from .evidence import require
from .results import Results, figure3_mobility, k_fit_rows, labelled_row, tables2_6_frame

__all__ = ["claims_table", "reading", "STATUSES", "Verdict", "EXTENSIONS"]

STATUSES = ("reproduced", "contradicted", "not checkable", "beyond the paper")

#: Rows that extend a paper claim (their id -> the claim they extend, and the words added to its text).
EXTENSIONS = {
    "ik_under_2pct_workspace": ("ik_under_2pct", " (over the whole workspace)"),
    "ik_under_2pct_noise": ("ik_under_2pct", " (under tracker noise)"),
    "model_ik": ("numerical_not_real_time", " (and the accuracy that an exact IK buys on the paper's data)"),
    "model_terms": ("forward_model", " (and how near the measured poses an exact model with physical terms comes)"),
}


@dataclass(frozen=True)
class Verdict:
    """What the results say about one claim.

    Attributes
    ----------
    reproduced : str
        The recomputed values, in words and numbers.
    status : str
        One of :data:`STATUSES`.
    reason : str
        Why, formatted from the numbers that decided the status and the criterion.
    headline : str
        The deciding number in a few words, for the reading.
    notebook : str
        The notebooks that show it.
    """

    reproduced: str
    status: str
    reason: str
    headline: str
    notebook: str


def _backbone_length(results, criterion, bound):
    tables = tables2_6_frame(results)
    recomputed = 1000 * tables["e_L_recomputed"].abs()
    relative = 100 * recomputed / (1000 * tables["mean_length_recomputed"])
    printed = load_tables2_6()["e_L"].abs()
    holds = relative.max() < bound
    return Verdict(
        f"max |e_L| = {recomputed.max():.2f} mm ({relative.max():.2f} % of (L_a + L_b)/2); the printed tables give at "
        f"most {1000 * printed.max():.1f} mm",
        "reproduced" if holds else "contradicted",
        f"L_m differs from the mean panel length by at most {relative.max():.2f} %, "
        f"{'below' if holds else 'not below'} the paper's own {bound:g} % accuracy bound (this project's reading of "
        "'very close')",
        f"|e_L| at most {relative.max():.2f} %",
        "02")


def _k_linear(results, criterion):
    _, fit, _ = k_fit_rows(results)
    require(results["k_estimates"], ["r_squared", "residual_min_mm", "residual_max_mm"], "k_estimates")
    growth = labelled_row(results["k_model"], "estimate", K_DATA_GROWTH, result="k_model")
    r2 = float(fit.r_squared)
    holds = r2 >= criterion.threshold
    return Verdict(
        f"ΔL = kβ through the origin: k = {fit.k_mm_per_rad:.2f} ± {fit.std_error_mm_per_rad:.2f} mm/rad "
        f"({fit.k_mm_per_deg:.4f} mm/deg), R² = {r2:.4f}, residuals {fit.residual_min_mm:+.2f} to "
        f"{fit.residual_max_mm:+.2f} mm; with k = k0 + k2 β²: k2 = {growth.k2_mm_per_rad3:.2f} ± "
        f"{growth.k2_std_error_mm_per_rad3:.2f} mm/rad³",
        "reproduced" if holds else "contradicted",
        f"the line through the origin explains {100 * r2:.2f} % of the variance of ΔL (criterion: at least "
        f"{100 * criterion.threshold:.4g} %): a good description, though not exact proportionality, since a k growing "
        f"with β fits better (k2 {growth.k2_mm_per_rad3 / growth.k2_std_error_mm_per_rad3:.1f} standard errors from "
        f"zero; residual sd {_fit_residual_sd(results):.2f} -> {growth.residual_sd_mm:.2f} mm); the paper prints no value "
        "of k to compare with",
        f"R² = {r2:.4f}",
        "03")


def _fit_residual_sd(results):
    """Residual standard deviation (mm) of Table 1's ΔL about the line through the origin (figures/k_model.csv)."""
    return float(labelled_row(results["k_model"], "estimate", K_DATA, result="k_model").residual_sd_mm)


#: How many standard errors make a difference between the data and the model worth stating as one (two: a
#: conventional, stated threshold, not a result).
SIGNIFICANT_SE = 2.0


def _small_bends(results):
    """The poses of the smallest ΔL in figures/k_at_poses.csv, by L_b: the measured and the model's ΔL/β."""
    at = require(results["k_at_poses"], ["delta_L", "ratio_mm_per_rad", "model_k_mm_per_rad"], "k_at_poses")
    return at[np.isclose(at["delta_L"], at["delta_L"].min())].sort_values("L_b")


def _k_material(results, criterion):
    frame = results["k_model"]

    def row(label):
        return labelled_row(frame, "estimate", label, result="k_model")

    data, growth, small = row(K_DATA), row(K_DATA_GROWTH), row(K_SMALL_BEND)
    low, high, model_fit = row(K_MODEL_SMALLEST), row(K_MODEL_LARGEST), row(K_MODEL_FIT)
    stiff = [row(K_STIFFNESS[ratio]) for ratio in STIFFNESS_RATIOS]
    z = data.minus_L_d_mm_per_rad / data.std_error_mm_per_rad
    z0 = (growth.k_mm_per_rad - small.k_mm_per_rad) / growth.std_error_mm_per_rad  # k0 against the model's limit
    k2_z = growth.k2_mm_per_rad3 / growth.k2_std_error_mm_per_rad3
    bends = _small_bends(results)
    materials = paper_count("panel_materials")
    checkable = materials >= criterion.threshold
    ratios = ", ".join(f"{r.stiffness_ratio:g}" for r in stiff)
    unexplained = abs(z0) >= SIGNIFICANT_SE
    small_bends = (f"at ΔL = {bends.delta_L.iloc[0]:.0f} mm the measured ΔL/β runs {bends.ratio_mm_per_rad.iloc[0]:.1f} "
                   f"-> {bends.ratio_mm_per_rad.iloc[-1]:.1f} mm/rad as L_b grows from {bends.L_b.iloc[0]:.0f} to "
                   f"{bends.L_b.iloc[-1]:.0f} mm, the model's {bends.model_k_mm_per_rad.min():.2f} to "
                   f"{bends.model_k_mm_per_rad.max():.2f} mm/rad")
    return Verdict(
        f"data: one k {data.k_mm_per_rad:.2f} ± {data.std_error_mm_per_rad:.2f} mm/rad ({z:+.2f} standard errors "
        f"from L_d); k0 + k2 β²: k0 {growth.k_mm_per_rad:.2f} ± {growth.std_error_mm_per_rad:.2f}, k2 "
        f"{growth.k2_mm_per_rad3:.2f} ± {growth.k2_std_error_mm_per_rad3:.2f} mm/rad³; exact model at Table 1's "
        f"inputs: ΔL/β {low.k_mm_per_rad:.2f} to {high.k_mm_per_rad:.2f} mm/rad, fit {model_fit.k_mm_per_rad:.2f}; at "
        f"({stiff[0].L_a:.0f}, {stiff[0].L_b:.0f}) mm, EI_B/EI_A = {ratios}: "
        + ", ".join(f"{r.k_mm_per_rad:.2f}" for r in stiff) + f" mm/rad; {small_bends}",
        "not checkable" if not checkable else "reproduced",
        f"{materials} panel material tested (criterion: at least {criterion.threshold:.0f} to show a dependence on "
        f"it). The data give k = L_d only as one constant ({z:+.1f} standard errors); allowed to grow with β as "
        f"k0 + k2 β², their k2 is {k2_z:+.1f} standard errors from zero and their k0 {z0:+.1f} standard errors from the "
        f"model's small-bend limit L_d. In the equilibrium model, weightless and frictionless, EI cancels: its k tends to L_d "
        f"({small.k_mm_per_rad:.2f} mm/rad) for small bends, grows with the bend and depends on the stiffness ratio of "
        "the two panels. "
        + (f"The data's small-bend k is a discrepancy this model does not explain: {small_bends}"
           if unexplained else f"The data's small-bend k is within {SIGNIFICANT_SE:g} standard errors of the model's"),
        f"{materials} material tested",
        "03")


def _ik_under_2pct(results, criterion, bound):
    ik = results["ik_errors"]
    errors = np.abs(ik[["error_L_a_pct", "error_L_b_pct"]].to_numpy())
    loo = np.abs(ik[["error_L_a_loo_pct", "error_L_b_loo_pct"]].to_numpy())
    worst = max(errors.max(), loo.max())
    holds = worst < bound
    return Verdict(
        f"max |error| {errors.max():.2f} % with k fitted to all {len(ik)} poses (the paper prints no k and does not "
        f"say how it was obtained; fitted here to the poses it is then tested on), {loo.max():.2f} % with k fitted "
        "without the predicted pose (leave-one-out)",
        "reproduced" if holds else "contradicted",
        f"both {'below' if holds else 'not both below'} the paper's {bound:g} % (margins {bound - errors.max():+.2f} "
        f"and {bound - loo.max():+.2f} points)",
        f"max {errors.max():.2f} %, leave-one-out {loo.max():.2f} %",
        "04")


def _ik_workspace(results, criterion, bound):
    summary = results["ik_workspace_summary"]
    whole = labelled_row(summary, "region", REGION_WHOLE, result="ik_workspace_summary")
    own = labelled_row(summary, "region", REGION_WHOLE_MODEL_K, result="ik_workspace_summary")
    outside, outside_own = (round(r.points * (1 - r.fraction_both_under)) for r in (whole, own))
    return Verdict(
        f"against the exact forward model on notebook 06's grid of lengths ({whole.points:.0f} poses): with k fitted "
        f"to Table 1 ({whole.k_mm_per_rad:.2f} mm/rad), max |error| {whole.max_abs_error_pct:.2f} %, both panels under "
        f"{bound:g} % on {100 * whole.fraction_both_under:.2f} % of the grid; with the k the model itself gives at "
        f"Table 1's inputs ({own.k_mm_per_rad:.2f} mm/rad), max |error| {own.max_abs_error_pct:.2f} %",
        "beyond the paper",
        f"the paper claims the bound for its measured poses only; over the whole workspace, with Table 1's k, "
        f"{outside} of {whole.points:.0f} grid poses reach or exceed it (largest {whole.max_abs_error_pct:.2f} %), at "
        f"the largest bends; with the model's own k, {outside_own} do (largest {own.max_abs_error_pct:.2f} %): against "
        "an exact model the method's own error, with k calibrated on that model, "
        + ("stays under the bound" if outside_own == 0 else "still reaches the bound"),
        f"max {whole.max_abs_error_pct:.2f} % over {whole.points:.0f} poses, {own.max_abs_error_pct:.2f} % with the "
        "model's k",
        "06")


def _ik_noise(results, criterion, bound):
    refit = labelled_row(results["ik_noise_summary"], "run", RUN_K_REFITTED, result="ik_noise_summary")
    noise = results["ik_noise_montecarlo"]
    robust = refit.p_max_under_limit >= criterion.threshold
    return Verdict(
        f"tracker noise {refit.sigma_mm:.2f} mm RMS per coordinate (assumed), k refitted per sample, "
        f"{refit.n_samples:.0f} samples: P(max |error| < {bound:g} %) = {refit.p_max_under_limit:.4f}, max |error| "
        f"95 % band {refit['max_error_p2.5_pct']:.2f} to {refit['max_error_p97.5_pct']:.2f} %",
        "beyond the paper",
        f"an extension: the probability is {'at least' if robust else 'below'} {criterion.threshold:g}; the noise "
        f"moves each Figure 6 error by at most {noise[['sd_a_pct', 'sd_b_pct']].to_numpy().max():.2f} points "
        "(one standard deviation)",
        f"P(under {bound:g} %) = {refit.p_max_under_limit:.3f}",
        "06")


def _mobility(results, criterion, printed):
    mob, row = figure3_mobility(results)
    holds = abs(row.D_f - printed) <= criterion.threshold
    return Verdict(
        f"D_f = {row.D_f} from the Figure 3 model as data (n = {row.n_links}, P_L = {row.n_lower_pairs}); textbook "
        "checks: " + ", ".join(f"{m} {d}" for m, d in mob["D_f"].items() if m != FIGURE3_LABEL),
        "reproduced" if holds else "contradicted",
        f"the Grübler–Kutzbach count of Eq 11 gives {row.D_f} for the pseudo-rigid-body model, "
        f"{'as' if holds else 'not as'} printed ({printed})",
        f"D_f = {row.D_f}",
        "05b")


def _full_pose_control(results, criterion):
    d_f = int(figure3_mobility(results)[1].D_f)
    actuated = [pair.name for pair in FIGURE3_PRBM if pair.kind == "P"]
    holds = len(actuated) >= criterion.threshold
    return Verdict(
        f"D_f = {d_f}, with {len(actuated)} actuated pairs ({', '.join(actuated)}): the other {d_f - len(actuated)} "
        f"DOF is set by elastic equilibrium, so the reachable poses form a {len(actuated)}-D surface in (x_M, z_M, β)",
        "reproduced" if holds else "contradicted",
        f"{len(actuated)} pose parameters can be commanded independently (criterion: at least "
        f"{criterion.threshold:.0f}); the IK is handed three numbers and uses position for L_m and β for ΔL without "
        "checking that they agree",
        f"{len(actuated)} of 3 pose parameters commanded",
        "05b, 07")


def _timing(results, quantity):
    return labelled_row(results.timings, "quantity", quantity, result="benchmarks/results_ik.csv")


def _machine(row):
    return f"recorded by make bench-record on {row.machine}, {row.cpus} CPUs, {row.date}"


def _real_time(results, criterion):
    single, batch = _timing(results, "closed_form_single"), _timing(results, "closed_form_batch")
    label = "1 kHz control loop"
    margin = real_time_budgets()[label] / single.seconds_per_pose
    holds, fails = margin >= criterion.threshold, margin < 1
    status = "reproduced" if holds else ("contradicted" if fails else "not checkable")
    yardstick = _timing(results, "shooting_reference").seconds_per_pose
    return Verdict(
        f"closed form {single.seconds_per_pose * 1e6:.2g} µs per call, {1 / batch.seconds_per_pose / 1e6:.0f} million "
        f"poses/s in batch ({_machine(single)})",
        status,
        f"one call fits a cycle of a {label} {margin:,.0f} times over (criterion: at least "
        f"{criterion.threshold:.0f} times): a machine up to {margin:,.0f} times slower (a scipy-shooting yardstick "
        f"up to {margin * yardstick:.3g} s, against {yardstick:.2g} s on the recording machine) still keeps it"
        + ("" if holds or fails else "; below the criterion, the verdict depends on the machine"),
        f"{margin:,.0f}x within a 1 kHz cycle",
        "07")


def _numerical_not_real_time(results, criterion):
    cold, warm = _timing(results, "numerical_single"), _timing(results, "numerical_warm")
    label = "100 Hz control loop"
    budgets = real_time_budgets()  # one cycle of a control loop, s
    margin = budgets[label] / cold.seconds_per_pose
    fast_label, fast = next(iter(budgets.items()))
    fast_cold, fast_warm = fast / cold.seconds_per_pose, fast / warm.seconds_per_pose
    yardstick = _timing(results, "shooting_reference").seconds_per_pose
    if margin >= criterion.threshold:
        status, verdict = "contradicted", (f"a machine up to {margin:.0f} times slower (a scipy-shooting yardstick "
                                           f"up to {margin * yardstick:.2g} s, against {yardstick:.2g} s on the "
                                           "recording machine) still runs it at that rate")
    elif margin < 1:
        status, verdict = "reproduced", "it exceeds the budget"
    else:
        status, verdict = "not checkable", "below the criterion, the verdict depends on the machine"
    thin = fast_cold < criterion.threshold
    return Verdict(
        f"the exact numerical IK (least squares on the equilibrium model, its exact Jacobian): "
        f"{cold.seconds_per_pose * 1e3:.2g} ms per pose from a cold start (the time of {cold.forward_solves:.2g} cold "
        f"forward solve(s), {cold.evaluations:.2g} model evaluations), {warm.seconds_per_pose * 1e3:.2g} ms warm along a "
        f"trajectory ({warm.evaluations:.2g} evaluations) ({_machine(cold)})",
        status,
        "the paper's sentence is about the literature's numerical methods (least squares [16], Newton-Raphson [17]), "
        "which are not reproduced here; what is checked is a numerical IK of this robot, this project's least squares "
        f"on the exact model. Against a {label}, a cold solve fits one cycle {margin:.0f} times over (criterion: at "
        f"least {criterion.threshold:.0f} times): {verdict}. Against a {fast_label}, the budget of the closed form's "
        f"claim, a cold solve fits {fast_cold:.1f} times and a warm one along a trajectory {fast_warm:.1f} times"
        + (": below the criterion, there the verdict depends on the machine" if thin else ", within the criterion")
        + f"; its cost, the time of {cold.forward_solves:.2g} forward solve(s), does not depend on the machine",
        f"{margin:.0f}x within a 100 Hz cycle, {fast_cold:.1f}x within {fast_label.split(' control')[0]}",
        "07, 09")


def _forward_model(results, criterion):
    verdicts = require(results["paper_printed_form_verdicts"], ["form", "value_wrong", "domain_not_real"],
                       "paper_printed_form_verdicts")
    wrong = verdicts.loc[verdicts["value_wrong"].astype(bool), "form"].tolist()
    domains = verdicts.loc[verdicts["domain_not_real"].astype(bool), "form"].tolist()
    paper = results["paper_model_vs_equilibrium"]
    solved = paper["dpos_paper_meas_mm"].notna()
    unsolved = int((~solved).sum())
    fk = results["fk_vs_table1"]
    rms = float(np.sqrt(np.mean(fk["fk_position_error"] ** 2)))
    failures = len(wrong) + len(domains) + unsolved
    holds = failures <= criterion.threshold

    def listed(forms):
        return f" ({', '.join(forms)})" if forms else ""

    return Verdict(
        f"of the {len(verdicts)} distinct printed forms of Eqs 2-8, {len(verdicts) - len(wrong)} equal their quadrature "
        f"wherever both are real and {len(wrong)} do not{listed(wrong)}; {len(domains)} printed domain(s) admit no point "
        f"where the integral is real{listed(domains)}; the completed x-force model (Eq 4) solves {int(solved.sum())} of "
        f"{len(paper)} inputs, median position error against Table 1 "
        f"{paper.loc[solved, 'dpos_paper_meas_mm'].median():.2f} mm; the exact equilibrium model solves all {len(fk)}, "
        f"position rms {rms:.2f} mm",
        "reproduced" if holds else "contradicted",
        f"as printed the equations do not give the pose: {len(wrong)} distinct printed form(s){listed(wrong)} differ "
        f"from their quadrature, {len(domains)} printed domain(s){listed(domains)} admit no real value, and the "
        f"completed model fails on {unsolved} input(s) (criterion: at most {criterion.threshold:.0f} in all); corrected "
        "forms and the equilibrium model do (errata; notebooks 05, 05b)",
        f"{_count(len(wrong), 'printed form')} and {_count(len(domains), 'domain')} wrong, "
        f"{_count(unsolved, 'input')} unsolved",
        "05, 05b")


def _count(n, thing):
    """'1 domain', '2 domains'."""
    return f"{n} {thing}{'' if n == 1 else 's'}"


def _end_force(results, criterion):
    paper = require(results["paper_model_vs_equilibrium"], ["Fz_over_Fx_equil", "Fz_over_Fx_is_minus_tan_half_beta"],
                    "paper_model_vs_equilibrium")
    ratio = paper["Fz_over_Fx_equil"].abs()
    minus_tan = bool(paper["Fz_over_Fx_is_minus_tan_half_beta"].all())
    perpendicular = paper["perp_defect_paper_deg"].dropna()
    unsolved = int(paper["perp_defect_paper_deg"].isna().sum())
    holds = ratio.max() <= criterion.threshold
    return Verdict(
        f"the equilibrium model with the paper's geometry (panels clamped at the rollers and normal to the platform, "
        f"which is as wide as the rollers are apart; weightless, frictionless) needs an end force with |F_z/F_x| from "
        f"{ratio.min():.3f} to {ratio.max():.3f} at Table 1's {len(paper)} inputs"
        + (f", F_z/F_x = -tan(β/2) at every one (within {power(FORCE_RATIO_TOL)})" if minus_tan else "")
        + f"; the completed Eq 4, with F along X only, solves {len(perpendicular)} of {len(paper)} with the platform "
        f"{perpendicular.min():.2f}° to {perpendicular.max():.2f}° off normal to the panel ends",
        "reproduced" if holds else "contradicted",
        f"a platform clamped normal to both panel ends needs a transverse end force: |F_z/F_x| up to "
        f"{ratio.max():.3f} (criterion: at most {criterion.threshold:g})"
        + (", zero only for the straight pose" if minus_tan else "")
        + f"; the paper's Eq 4, completed with F along X_1 only, gives up the ends' normality ({perpendicular.min():.2f}° "
        f"to {perpendicular.max():.2f}°) and has no solution at {unsolved} of Table 1's inputs (errata: Eq 4)",
        f"|F_z/F_x| up to {ratio.max():.3f}",
        "05, 05b")


def _model_ik(results, criterion):
    summary = results["ik_model_vs_simplified"].set_index("method")
    simplified = summary.loc[METHODS["simplified"]]
    calibrated = summary.loc[METHODS["ik_fit"]]
    idealised = float(summary.loc[METHODS["idealised"], "max_abs_error_pct"])
    paired = results["ik_paired_comparison"].set_index("statistic")
    rms, largest = paired.loc["rms difference"], paired.loc["max difference"]
    wins = paired.loc["poses where the first is better"]
    return Verdict(
        f"Table 1, each pose predicted without itself (the parameters chosen and fitted without it): exact IK on the "
        f"model calibrated for the IK max {calibrated.max_abs_error_pct:.2f} %, rms {calibrated.rms_error_pct:.3f} %; "
        f"simplified IK max {simplified.max_abs_error_pct:.2f} %, rms {simplified.rms_error_pct:.3f} %; the rms "
        f"difference {rms.estimate:+.3f} points, {rms.verdict}; exact IK on the idealised model max {idealised:.2f} %",
        "beyond the paper",
        f"an extension, decided pose by pose: the calibrated exact IK's rms minus the simplified IK's is "
        f"{rms.estimate:+.3f} points (95 % bootstrap interval over the poses {rms.low:+.3f} to {rms.high:+.3f}: "
        f"{rms.verdict}), its max minus the simplified IK's {largest.estimate:+.2f} points ({largest.low:+.2f} to "
        f"{largest.high:+.2f}: {largest.verdict}); it is better on {wins.estimate:.0f} of {wins.poses:.0f} poses; "
        f"uncalibrated, the exact IK is worse than both",
        f"rms {rms.estimate:+.3f} points ({rms.verdict})",
        "09")


def _model_terms(results, criterion):
    summary = results["model_terms_summary"].set_index("model")
    geometry, terms = summary.loc[TERM_MODELS["geometry"]], summary.loc[TERM_MODELS["terms"]]
    paired = results["model_terms_paired"].set_index(["quantity", "statistic"])
    position, angle = paired.loc[("position (mm)", "rms difference")], paired.loc[("tip angle (deg)", "rms difference")]
    met = {name: "met" if terms[name] <= target else "not met" for name, target in TERM_TARGETS.items()
           if name in ("position_rms_mm", "beta_rms_deg")}
    verdict = {key: row.verdict.replace("for the first", "with the terms") for key, row in (("position", position),
                                                                                  ("angle", angle))}
    return Verdict(
        f"Table 1, each pose predicted without itself (terms chosen and fitted without it): position rms "
        f"{terms.position_rms_mm:.2f} mm, tip-angle rms {terms.beta_rms_deg:.2f} deg with the terms; "
        f"{geometry.position_rms_mm:.2f} mm, {geometry.beta_rms_deg:.2f} deg with the geometry alone",
        "beyond the paper",
        f"an extension, against this benchmark's targets: position rms {terms.position_rms_mm:.2f} mm against "
        f"{TERM_TARGETS['position_rms_mm']:.1f} mm ({met['position_rms_mm']}), tip-angle rms "
        f"{terms.beta_rms_deg:.2f} deg against {TERM_TARGETS['beta_rms_deg']:.1f} deg ({met['beta_rms_deg']}); "
        f"against the geometry alone, pose by pose, the position rms difference is {position.estimate:+.2f} mm "
        f"(95 % interval {position.low:+.2f} to {position.high:+.2f}: {verdict['position']}), the tip angle's "
        f"{angle.estimate:+.2f} deg ({angle.low:+.2f} to {angle.high:+.2f}: {verdict['angle']})",
        f"position rms {terms.position_rms_mm:.2f} mm ({verdict['position']})",
        "10")


def _paper_value(value, unit):
    """A number with its unit, a pointer to the printed table, or a note that nothing is printed."""
    if not value:
        return "(no value printed)"
    try:
        float(value)
    except ValueError:
        return value
    return f"{value} {unit}".strip()


def _verdicts(results):
    criteria = claim_criteria()
    bound = paper_value("ik_under_2pct")
    checks = {
        "backbone_length": lambda c: _backbone_length(results, c, bound),
        "k_linear": lambda c: _k_linear(results, c),
        "k_material": lambda c: _k_material(results, c),
        "ik_under_2pct": lambda c: _ik_under_2pct(results, c, bound),
        "ik_under_2pct_workspace": lambda c: _ik_workspace(results, c, bound),
        "ik_under_2pct_noise": lambda c: _ik_noise(results, c, bound),
        "mobility": lambda c: _mobility(results, c, int(paper_value("mobility"))),
        "full_pose_control": lambda c: _full_pose_control(results, c),
        "real_time": lambda c: _real_time(results, c),
        "numerical_not_real_time": lambda c: _numerical_not_real_time(results, c),
        "model_ik": lambda c: _model_ik(results, c),
        "model_terms": lambda c: _model_terms(results, c),
        "forward_model": lambda c: _forward_model(results, c),
        "end_force": lambda c: _end_force(results, c),
    }
    return {claim_id: (criteria.loc[claim_id], check(criteria.loc[claim_id])) for claim_id, check in checks.items()}


def claims_table(results=None):
    """One row per claim of ``data/claims.csv`` (and per extension): paper value, reproduced, status, reason.

    Parameters
    ----------
    results : Results, optional
        The result tables and the timings (:class:`flexpanel.report.results.Results`);
        default: read from ``figures/`` and ``benchmarks/results_ik.csv``.

    Returns
    -------
    pandas.DataFrame
        Columns ``claim``, ``section``, ``paper value``, ``criterion`` (this project's, from
        ``data/claim_criteria.csv``), ``reproduced``, ``status``, ``reason``, ``headline``,
        ``short`` and ``notebook``, indexed by the claim id.
    """
    results = Results() if results is None else results
    claims = paper_claims()
    rows = []
    for claim_id, (criterion, verdict) in _verdicts(results).items():
        if verdict.status not in STATUSES:
            raise ValueError(f"claim {claim_id}: status {verdict.status!r} is not one of {STATUSES}")
        source_id, added = EXTENSIONS.get(claim_id, (claim_id, ""))
        source = claims.loc[source_id]
        threshold = "" if np.isnan(criterion.threshold) else f" {criterion.threshold:g} {criterion.unit}".rstrip()
        rows.append({"id": claim_id, "claim": source.claim + added, "section": source.section,
                     "paper value": _paper_value(source.paper_value, source.unit),
                     "criterion": criterion.criterion + threshold, "reproduced": verdict.reproduced,
                     "status": verdict.status, "reason": verdict.reason, "headline": verdict.headline,
                     "short": criterion.short, "notebook": verdict.notebook})
    return pd.DataFrame(rows).set_index("id")


def reading(table):
    """The claims table in a few sentences: each status with its claims and their deciding numbers.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`claims_table`.

    Returns
    -------
    list of str
        One sentence per status that occurs, in the order of :data:`STATUSES`.

    Examples
    --------
    >>> table = pd.DataFrame({"status": ["reproduced", "contradicted", "reproduced"],
    ...                       "short": ["one", "two", "three"], "headline": ["1 %", "2 cells", "3 x"]})
    >>> for line in reading(table):
    ...     print(line)
    Reproduced (2 of the paper's 3 claims): one (1 %); three (3 x).
    Contradicted (1 of the paper's 3 claims): two (2 cells).
    """
    paper = table[table["status"] != "beyond the paper"]
    lines = []
    for status in STATUSES:
        rows = table[table["status"] == status]
        if rows.empty:
            continue
        listed = "; ".join(f"{row.short} ({row.headline})" for row in rows.itertuples())
        if status == "beyond the paper":
            lines.append(f"Beyond the paper ({len(rows)} extensions of this project, not counted for or against "
                         f"it): {listed}.")
        else:
            lines.append(f"{status[0].upper() + status[1:]} ({len(rows)} of the paper's {len(paper)} claims): {listed}.")
    return lines
