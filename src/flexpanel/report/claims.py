"""The reproduction report: the paper's claims against the regenerated results.

The overview notebook (``notebooks/00_overview.ipynb``) builds its claims table from
the result tables that the other notebooks write into ``figures/``
(:mod:`flexpanel.report.results`), from the paper's claims transcribed in
``data/claims.csv`` and from this project's criterion for each claim,
``data/claim_criteria.csv`` (the rule in words and its threshold, as data). No
reproduced number here is typed in: each ``_claim_*`` function reads the results, applies
the criterion and returns a :class:`Verdict` whose reason is formatted from the numbers
that decided it, so that a result crossing its criterion changes both the status and the
reason (``tests/report/test_claims.py``).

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

from ..backbone.tables import SOURCE_MISPRINT
from ..data import claim_criteria, load_tables2_6, paper_count, paper_value
from ..data import claims as paper_claims
from ..prbm.mobility import FIGURE3_LABEL, FIGURE3_PRBM
from ..studies.k_model import (K_DATA, K_DATA_GROWTH, K_MODEL_FIT, K_MODEL_LARGEST, K_MODEL_SMALLEST,
                               K_SMALL_BEND, K_STIFFNESS, STIFFNESS_RATIOS)
from ..studies.model_ik import METHODS
from ..studies.noise import RUN_K_REFITTED
from ..studies.realtime import REAL_TIME_BUDGETS  # one cycle of a control loop, s
from ..studies.workspace import REGION_WHOLE
from .results import Results, figure3_mobility, k_fit_rows, labelled_row, tables2_6_frame

__all__ = ["claims_table", "reading", "STATUSES", "Verdict", "EXTENSIONS"]

STATUSES = ("reproduced", "contradicted", "not checkable", "beyond the paper")

#: Rows that extend a paper claim (their id -> the claim they extend, and the words added to its text).
EXTENSIONS = {
    "ik_under_2pct_workspace": ("ik_under_2pct", " (over the whole workspace)"),
    "ik_under_2pct_noise": ("ik_under_2pct", " (under tracker noise)"),
    "model_ik": ("numerical_not_real_time", " (and the accuracy that an exact IK buys on the paper's data)"),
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


def _ratio_column(results, criterion):
    t1 = results["table1"]
    wrong = t1[t1["beyond_beta_rounding"]]
    rounding = t1[t1["differs"] & ~t1["beyond_beta_rounding"]]
    listed = "; ".join(
        f"L_a = {r.L_a:.0f}, L_b = {r.L_b:.0f}: printed {r.ratio_printed:.3f}, recomputed {r.ratio_recomputed:.4f} "
        f"(β = {r.beta_reproducing_ratio:.2f}° would give the printed ratio, the printed β is {r.beta_deg:.2f}°)"
        for r in wrong.itertuples())
    bad = len(wrong) > criterion.threshold
    return Verdict(
        f"{len(t1) - len(wrong)} of {len(t1)} printed ratios consistent with the printed β and its rounding "
        f"({len(t1) - len(wrong) - len(rounding)} equal to the rounded recomputation, {len(rounding)} only within "
        f"β's rounding)" + (f"; {len(wrong)} not: {listed}" if len(wrong) else ""),
        "contradicted" if bad else "reproduced",
        f"{len(wrong)} row(s) whose printed ratio is not ΔL/β of the printed row even within β's rounding "
        f"(criterion: at most {criterion.threshold:.0f})" + ("; either that ratio or that β is misprinted, and the "
                                                            "paper's numbers cannot tell which" if bad else ""),
        f"{len(wrong)} of {len(t1)} rows inconsistent",
        "01")


def _tables2_6(results, criterion):
    tables = tables2_6_frame(results)
    sources = tables[[c for c in tables.columns if c.endswith("_source")]]
    counts = pd.Series(sources.to_numpy().ravel()).value_counts()
    misprints = int(counts.get(SOURCE_MISPRINT, 0))
    flags = tables[[c for c in tables.columns if c.endswith("_differs")]]
    n_cells, n_bad = flags.size, int(flags.to_numpy().sum())
    by_source = ", ".join(f"{n} {source}" for source, n in counts.items())
    bad = misprints > criterion.threshold
    return Verdict(
        f"{n_cells - n_bad} of {n_cells} printed cells reproduced from Table 1 at their printed precision; every "
        f"cell's source: {by_source}",
        "contradicted" if bad else "reproduced",
        f"{misprints} cell(s) are misprints, neither Table 1's values nor their own printed inputs nor a consequence "
        f"of another misprint (criterion: at most {criterion.threshold:.0f}); the errata list them",
        f"{misprints} of {n_cells} cells misprinted",
        "02")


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
    t1 = results["table1"]
    _, fit, _ = k_fit_rows(results)
    growth = labelled_row(results["k_model"], "estimate", K_DATA_GROWTH, result="k_model")
    delta_L, beta = t1["delta_L"], np.radians(t1["beta_deg"])
    residual = delta_L - fit.k_mm_per_rad * beta
    r2 = 1 - float((residual**2).sum() / ((delta_L - delta_L.mean()) ** 2).sum())
    holds = r2 >= criterion.threshold
    return Verdict(
        f"ΔL = kβ through the origin: k = {fit.k_mm_per_rad:.2f} ± {fit.std_error_mm_per_rad:.2f} mm/rad "
        f"({fit.k_mm_per_deg:.4f} mm/deg), R² = {r2:.4f}, residuals {residual.min():+.2f} to {residual.max():+.2f} mm; "
        f"with k = k0 + k2 β²: k2 = {growth.k2_mm_per_rad3:.2f} ± {growth.k2_std_error_mm_per_rad3:.2f} mm/rad³",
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


def _k_material(results, criterion):
    frame = results["k_model"]

    def row(label):
        return labelled_row(frame, "estimate", label, result="k_model")

    data, growth, small = row(K_DATA), row(K_DATA_GROWTH), row(K_SMALL_BEND)
    low, high, model_fit = row(K_MODEL_SMALLEST), row(K_MODEL_LARGEST), row(K_MODEL_FIT)
    stiff = [row(K_STIFFNESS[ratio]) for ratio in STIFFNESS_RATIOS]
    z = data.minus_L_d_mm_per_rad / data.std_error_mm_per_rad
    materials = paper_count("panel_materials")
    checkable = materials >= criterion.threshold
    ratios = ", ".join(f"{r.stiffness_ratio:g}" for r in stiff)
    return Verdict(
        f"data: one k {data.k_mm_per_rad:.2f} ± {data.std_error_mm_per_rad:.2f} mm/rad ({z:+.2f} standard errors "
        f"from L_d); k0 + k2 β²: k0 {growth.k_mm_per_rad:.2f} ± {growth.std_error_mm_per_rad:.2f}, k2 "
        f"{growth.k2_mm_per_rad3:.2f} ± {growth.k2_std_error_mm_per_rad3:.2f} mm/rad³; exact model at Table 1's "
        f"inputs: ΔL/β {low.k_mm_per_rad:.2f} to {high.k_mm_per_rad:.2f} mm/rad, fit {model_fit.k_mm_per_rad:.2f}; at "
        f"({stiff[0].L_a:.0f}, {stiff[0].L_b:.0f}) mm, EI_B/EI_A = {ratios}: "
        + ", ".join(f"{r.k_mm_per_rad:.2f}" for r in stiff) + " mm/rad",
        "not checkable" if not checkable else "reproduced",
        f"{materials} panel material tested (criterion: at least {criterion.threshold:.0f} to show a dependence on "
        f"it). The data give k = L_d only as one constant ({z:+.1f} standard errors); allowed to grow with β, their k "
        f"does ({growth.k2_mm_per_rad3 / growth.k2_std_error_mm_per_rad3:+.1f} standard errors). The exact model gives "
        f"L_d only in the small-bend limit ({small.k_mm_per_rad:.2f} mm/rad), a k growing with the bend, and one that "
        "depends on the stiffness ratio of the two panels, not on EI, which cancels",
        f"{materials} material tested",
        "03")


def _ik_under_2pct(results, criterion, bound):
    ik = results["ik_errors"]
    errors = np.abs(ik[["error_L_a_pct", "error_L_b_pct"]].to_numpy())
    loo = np.abs(ik[["error_L_a_loo_pct", "error_L_b_loo_pct"]].to_numpy())
    worst = max(errors.max(), loo.max())
    holds = worst < bound
    return Verdict(
        f"max |error| {errors.max():.2f} % with k fitted to all 15 poses (as the paper does), {loo.max():.2f} % with k "
        "fitted without the predicted pose (leave-one-out)",
        "reproduced" if holds else "contradicted",
        f"both {'below' if holds else 'not both below'} the paper's {bound:g} % (margins {bound - errors.max():+.2f} "
        f"and {bound - loo.max():+.2f} points)",
        f"max {errors.max():.2f} %, leave-one-out {loo.max():.2f} %",
        "04")


def _ik_workspace(results, criterion, bound):
    whole = labelled_row(results["ik_workspace_summary"], "region", REGION_WHOLE, result="ik_workspace_summary")
    outside = round(whole.points * (1 - whole.fraction_both_under))
    return Verdict(
        f"against the exact forward model on notebook 06's grid of lengths ({whole.points:.0f} poses): max |error| "
        f"{whole.max_abs_error_pct:.2f} %, both panels under {bound:g} % on {100 * whole.fraction_both_under:.2f} % of "
        "the grid",
        "beyond the paper",
        f"the paper claims the bound for its measured poses only; over the whole workspace {outside} of "
        f"{whole.points:.0f} grid poses reach or exceed it (largest {whole.max_abs_error_pct:.2f} %), at the largest "
        "bends, where the method's own error against an exact model is largest",
        f"max {whole.max_abs_error_pct:.2f} % over {whole.points:.0f} poses",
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
    return labelled_row(results["realtime"], "quantity", quantity, result="realtime")


def _machine(row):
    return f"recorded by make bench-record on {row.machine}, {row.cpus} CPUs, {row.date}"


def _real_time(results, criterion):
    single, batch = _timing(results, "closed_form_single"), _timing(results, "closed_form_batch")
    label = "1 kHz control loop"
    margin = REAL_TIME_BUDGETS[label] / single.seconds_per_pose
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
    margin = REAL_TIME_BUDGETS[label] / cold.seconds_per_pose
    yardstick = _timing(results, "shooting_reference").seconds_per_pose
    if margin >= criterion.threshold:
        status, verdict = "contradicted", (f"a machine up to {margin:.0f} times slower (a scipy-shooting yardstick "
                                           f"up to {margin * yardstick:.2g} s, against {yardstick:.2g} s on the "
                                           "recording machine) still runs it at that rate")
    elif margin < 1:
        status, verdict = "reproduced", "it exceeds the budget"
    else:
        status, verdict = "not checkable", "below the criterion, the verdict depends on the machine"
    return Verdict(
        f"the exact numerical IK (least squares on the equilibrium model, its exact Jacobian): "
        f"{cold.seconds_per_pose * 1e3:.2g} ms per pose from a cold start (the time of {cold.forward_solves:.2g} cold "
        f"forward solve(s), {cold.evaluations:.2g} model evaluations), {warm.seconds_per_pose * 1e3:.2g} ms warm along a "
        f"trajectory ({warm.evaluations:.2g} evaluations) ({_machine(cold)})",
        status,
        f"a cold solve fits one cycle of a {label} {margin:.0f} times over (criterion: at least "
        f"{criterion.threshold:.0f} times): {verdict}; its cost, the time of {cold.forward_solves:.2g} forward "
        "solve(s), does not depend on the machine",
        f"{margin:.0f}x within a 100 Hz cycle",
        "07, 09")


def _forward_model(results, criterion):
    forms = results["paper_printed_forms"]
    inside = forms[forms["in printed domain"].astype(bool)]
    wrong = inside[~inside["printed = quadrature"].astype(bool)]
    paper = results["paper_model_vs_equilibrium"]
    solved = paper["dpos_paper_meas_mm"].notna()
    fk = results["fk_vs_table1"]
    rms = float(np.sqrt(np.mean(fk["fk_position_error"] ** 2)))
    failures = len(wrong) + int((~solved).sum())
    holds = failures <= criterion.threshold
    return Verdict(
        f"printed forms: {len(inside) - len(wrong)} of {len(inside)} evaluated inside their printed domain equal "
        f"their quadrature; the completed x-force model (Eq 4) solves {int(solved.sum())} of {len(paper)} inputs, "
        f"median position error against Table 1 {paper.loc[solved, 'dpos_paper_meas_mm'].median():.2f} mm; the exact "
        f"equilibrium model solves all {len(fk)}, position rms {rms:.2f} mm",
        "reproduced" if holds else "contradicted",
        f"as printed the equations do not give the pose: {len(wrong)} printed form(s) differ from their quadrature "
        f"and the completed model fails on {int((~solved).sum())} input(s) (criterion: at most "
        f"{criterion.threshold:.0f}); corrected forms and the equilibrium model do (errata; notebooks 05, 05b)",
        f"{len(wrong)} printed forms wrong, {int((~solved).sum())} inputs unsolved",
        "05, 05b")


def _model_ik(results, criterion):
    summary = results["ik_model_vs_simplified"].set_index("method")
    simplified = float(summary.loc[METHODS["simplified"], "max_abs_error_pct"])
    calibrated = summary.loc[METHODS["ik_fit"]]
    idealised = float(summary.loc[METHODS["idealised"], "max_abs_error_pct"])
    below = calibrated.max_abs_error_pct < simplified
    return Verdict(
        f"Table 1, leave-one-out: exact IK on the model calibrated for the IK ({calibrated.parameters}) max "
        f"{calibrated.max_abs_error_pct:.2f} %, rms {calibrated.rms_error_pct:.2f} %; simplified IK max "
        f"{simplified:.2f} %; exact IK on the idealised model max {idealised:.2f} %",
        "beyond the paper",
        f"an extension: the calibrated exact IK's maximum is {'below' if below else 'not below'} the simplified IK's "
        f"({calibrated.max_abs_error_pct - simplified:+.2f} points), with one fitted parameter against the closed "
        "form's one (k); uncalibrated, the exact IK is worse than both",
        f"{calibrated.max_abs_error_pct:.2f} % vs {simplified:.2f} %",
        "09")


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
        "ratio_column": lambda c: _ratio_column(results, c),
        "tables2_6": lambda c: _tables2_6(results, c),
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
        "forward_model": lambda c: _forward_model(results, c),
    }
    return {claim_id: (criteria.loc[claim_id], check(criteria.loc[claim_id])) for claim_id, check in checks.items()}


def claims_table(results=None):
    """One row per claim of ``data/claims.csv`` (and per extension): paper value, reproduced, status, reason.

    Parameters
    ----------
    results : Results or mapping of name to DataFrame, optional
        The result tables (:class:`flexpanel.report.results.Results`); default: read
        from ``figures/``.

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
