"""The reproduction report: the paper's claims against the regenerated results.

The overview notebook (``notebooks/00_overview.ipynb``) builds its claims table and
its errata from the CSV files that the other notebooks write into ``figures/``, and
from the paper's claims transcribed in ``data/claims.csv``: no reproduced number
here is typed in. Each ``_claim_*`` function reads what one notebook wrote and
returns the reproduced value, a status and the reason for it.

Statuses: ``reproduced`` (the claim holds on the recomputation), ``differs`` (the
recomputation contradicts the claim or the printed value), ``not checkable`` (the
paper gives nothing that could be recomputed).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .data import DATA_DIR, FIGURES_DIR, paper_value
from .realtime import REAL_TIME_BUDGETS  # one cycle of a control loop, s

__all__ = ["read_result", "claims_table", "errata_table", "STATUSES"]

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


def read_result(name, folder=None, **read_csv_args):
    """Read ``figures/<name>.csv``, written by one of the notebooks.

    Raises
    ------
    ValueError
        If the file is missing, naming the notebook that writes it.
    """
    path = (FIGURES_DIR if folder is None else folder) / f"{name}.csv"
    if not path.is_file():
        writer = _WRITERS.get(name, "the notebook that writes it")
        raise ValueError(f"{path} is missing: run notebooks/{writer}.ipynb first (make reproduce)")
    return pd.read_csv(path, **read_csv_args)


def _k_fit_and_geometry(folder):
    """Rows of figures/k_estimates.csv: the through-origin fit and the geometric k = L_d."""
    k = read_result("k_estimates", folder).set_index("estimate")
    return k, k.loc["through the origin (fit_k)"], k.loc["geometry: k = L_d"]


def _figure3_mobility(folder):
    """figures/mobility.csv indexed by mechanism, and the row of the Figure 3 model."""
    mob = read_result("mobility", folder).set_index("mechanism")
    return mob, mob.loc[[m for m in mob.index if m.startswith("Figure 3")][0]]


def _tables2_6(folder):
    return pd.concat(
        [read_result(f"table{n}", folder).assign(table=n) for n in range(2, 7)], ignore_index=True
    )


def _claim_ratio_column(folder):
    t1 = read_result("table1", folder)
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


def _claim_tables2_6(folder):
    tables = _tables2_6(folder)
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


def _claim_backbone_length(folder, bound):
    tables = _tables2_6(folder)
    recomputed = 1000 * tables["e_L_recomputed"].abs()
    relative = 100 * recomputed / (1000 * tables["mean_length_recomputed"])
    printed = pd.read_csv(DATA_DIR / "tables2_6.csv")["e_L"].abs()
    return (
        f"max |e_L| = {recomputed.max():.2f} mm ({relative.max():.2f} % of (L_a + L_b)/2); "
        f"the printed tables give at most {1000 * printed.max():.1f} mm",
        "reproduced" if relative.max() < bound else "differs",
        f"'very close' judged against the paper's own {bound:g} % accuracy: L_m differs from the mean panel length "
        f"by at most {relative.max():.2f} %; the printed tables understate the largest e_L because of Table 2's "
        "misprinted (L_a + L_b)/2",
        "02",
    )


def _claim_k_linear(folder):
    t1 = read_result("table1", folder)
    _, fit, _ = _k_fit_and_geometry(folder)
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


def _claim_k_material(folder):
    k, fit, geometric = _k_fit_and_geometry(folder)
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


def _claim_ik_under_2pct(folder, bound):
    ik = read_result("ik_errors", folder)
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


def _claim_ik_workspace(folder, bound):
    whole = read_result("ik_workspace_summary", folder).set_index("region").loc["whole grid"]
    return (
        f"against the forward model on notebook 06's grid of lengths ({whole.points:.0f} poses): max |error| "
        f"{whole.max_abs_error_pct:.2f} %, both panels under {bound:g} % on {100 * whole.fraction_both_under:.2f} % "
        "of the grid",
        "reproduced" if whole.max_abs_error_pct < bound else "differs",
        "beyond the 15 poses the bound holds almost everywhere but not everywhere: the method's own error "
        "(against an exact model) reaches the bound at the largest bends (notebook 06)",
        "06",
    )


def _claim_ik_noise(folder, bound):
    runs = read_result("ik_noise_summary", folder).set_index("run")
    refit = runs.loc["k refitted"]
    noise = read_result("ik_noise_montecarlo", folder)
    return (
        f"tracker noise {refit.sigma_mm:.2f} mm RMS per coordinate (assumed), k refitted per sample, "
        f"{refit.n_samples:.0f} samples: P(max |error| < {bound:g} %) = {refit.p_max_under_limit:.4f}, max |error| "
        f"95 % band {refit['max_error_p2.5_pct']:.2f} to {refit['max_error_p97.5_pct']:.2f} %",
        "reproduced" if refit.p_max_under_limit > 0.95 else "differs",
        f"the noise moves each Figure 6 error by at most {noise[['sd_a_pct', 'sd_b_pct']].to_numpy().max():.2f} "
        "points (one standard deviation): small against the margin",
        "06",
    )


def _claim_mobility(folder, paper_value):
    mob, row = _figure3_mobility(folder)
    return (
        f"D_f = {row.D_f} from the Figure 3 model as data (n = {row.n_links}, P_L = {row.n_lower_pairs}); "
        f"textbook checks: " + ", ".join(f"{m} {d}" for m, d in mob["D_f"].items() if not m.startswith("Figure 3")),
        "reproduced" if row.D_f == paper_value else "differs",
        "the Grübler–Kutzbach count of Eq 11 is right for the pseudo-rigid-body model",
        "05b",
    )


def _claim_full_pose_control(folder):
    from .mobility import FIGURE3_PRBM  # the Figure 3 model as data: which pairs are driven

    d_f = int(_figure3_mobility(folder)[1].D_f)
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


def _claim_real_time(folder):
    rt = read_result("realtime", folder).set_index("quantity")
    single, batch = rt.loc["closed_form_single"], rt.loc["closed_form_batch"]
    budget_name = "1 kHz control loop"
    budget = REAL_TIME_BUDGETS[budget_name]
    return (
        f"closed form {single.wall:.2f} {single.unit} per call, {batch.wall / 1e6:.0f} million poses/s in batch "
        f"(medians recorded by make bench-record, {single.date})",
        "reproduced" if single.seconds_per_pose < budget else "differs",
        f"one call takes {single.seconds_per_pose / budget:.1e} of one cycle of a {budget_name}",
        "07",
    )


def _claim_numerical_not_real_time(folder):
    rt = read_result("realtime", folder).set_index("quantity")
    numerical = rt.loc["numerical_single"]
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


def _claim_forward_model(folder):
    fk = read_result("fk_vs_table1", folder)
    paper = read_result("paper_model_vs_equilibrium", folder)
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


def claims_table(folder=None):
    """One row per claim of ``data/claims.csv``: paper value, reproduced value, status, reason.

    Parameters
    ----------
    folder : path-like, optional
        Where the notebooks wrote their results; default ``figures/``.

    Returns
    -------
    pandas.DataFrame
        Columns ``claim``, ``section``, ``paper value``, ``reproduced``, ``status``,
        ``reason`` and ``notebook``, indexed by the claim id.
    """
    folder = FIGURES_DIR if folder is None else folder
    claims = pd.read_csv(DATA_DIR / "claims.csv", dtype=str, keep_default_na=False).set_index("id")
    bound = paper_value("ik_under_2pct")
    checks = {
        "ratio_column": lambda: _claim_ratio_column(folder),
        "tables2_6": lambda: _claim_tables2_6(folder),
        "backbone_length": lambda: _claim_backbone_length(folder, bound),
        "k_linear": lambda: _claim_k_linear(folder),
        "k_material": lambda: _claim_k_material(folder),
        "ik_under_2pct": lambda: _claim_ik_under_2pct(folder, bound),
        "ik_under_2pct_workspace": lambda: _claim_ik_workspace(folder, bound),
        "ik_under_2pct_noise": lambda: _claim_ik_noise(folder, bound),
        "mobility": lambda: _claim_mobility(folder, int(paper_value("mobility"))),
        "full_pose_control": lambda: _claim_full_pose_control(folder),
        "real_time": lambda: _claim_real_time(folder),
        "numerical_not_real_time": lambda: _claim_numerical_not_real_time(folder),
        "forward_model": lambda: _claim_forward_model(folder),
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


# ---------------------------------------------------------------------------------------------
# Errata: each inconsistency of the paper, what is printed, what is consistent, and the evidence
# computed from the results the notebooks wrote.


def _row(frame, **where):
    """The single row of ``frame`` matching every column = value given."""
    mask = np.logical_and.reduce([np.isclose(frame[c], v) for c, v in where.items()])
    return frame[mask].iloc[0]


def _form(folder, name):
    forms = read_result("arc_printed_forms", folder).set_index("form")
    row = forms.loc[name]
    return f"{row['first pose L_m (m)']:.4f} m ({row['printed L_m reproduced']} printed L_m reproduced)"


def _printed_form(folder, equation, quantity, lam):
    forms = read_result("paper_printed_forms", folder)
    row = forms[(forms.equation == equation) & (forms.quantity == quantity) & np.isclose(forms["lambda"], lam)].iloc[0]
    return row


def _evidence_ratio(folder):
    row = read_result("table1", folder).query("beyond_beta_rounding").iloc[0]
    return (f"L_a = {row.L_a:.0f}, L_b = {row.L_b:.0f}: ΔL/β = {row.ratio_recomputed:.4f} mm/deg; the rounding of β "
            f"allows {row.ratio_low:.4f} to {row.ratio_high:.4f}, the printed {row.ratio_printed:.3f} is outside")


def _evidence_series_text(folder):
    t1 = pd.read_csv(DATA_DIR / "table1.csv")
    first = t1[t1.series == 1]
    return (f"series 1 rows have L_b = {first.L_b.iloc[0]} throughout and L_a = "
            f"{', '.join(str(v) for v in first.L_a)}")


def _evidence_eq12(folder):
    first = pd.read_csv(DATA_DIR / "tables2_6.csv")["L_m"].iloc[0]
    return (f"first pose: Eq 12's centre gives L_m = {_form(folder, 'Eq 12 centre, Eq 14 as printed, Eq 16, Eq 17')}, "
            f"Eq 13's centre with the corrected radius {_form(folder, 'Eq 13 centre, Eq 14 corrected, Eq 16, Eq 17')}; "
            f"Table 2 prints {first:.4f} m")


def _evidence_eq14(folder):
    return (f"Eq 13 with Eq 14 as printed gives {_form(folder, 'Eq 13 centre, Eq 14 as printed, Eq 16, Eq 17')} "
            f"(r + L_d); corrected, {_form(folder, 'Eq 13 centre, Eq 14 corrected, Eq 16, Eq 17')}")


def _evidence_eq18(folder):
    return (f"as printed {_form(folder, 'Eq 18 as printed')}; numerator corrected only "
            f"{_form(folder, 'Eq 18, numerator x_M(2z_M + L_d), factor as printed')}; both corrected "
            f"{_form(folder, 'Eq 18 corrected (backbone_length_eq18)')}")


def _evidence_table2_x(folder):
    row = _row(read_result("table2", folder), delta_L_m=0.20)
    return (f"printed X_m {row.X_m_printed:.4f} m, Table 1 gives {row.X_m_recomputed:.5f} m; the printed L_m "
            f"{row.L_m_printed:.4f} m fits the misprinted X_m, the arc through Table 1's point is "
            f"{row.L_m_recomputed:.5f} m (e_L {1000 * row.e_L_recomputed:+.2f} mm, printed {1000 * row.e_L_printed:+.1f})")


def _evidence_table2_mean(folder):
    row = _row(read_result("table2", folder), delta_L_m=0.25)
    printed = _row(pd.read_csv(DATA_DIR / "tables2_6.csv"), table=2, delta_L=0.25)  # caption's L_b and ΔL
    largest = 1000 * _tables2_6(folder)["e_L_recomputed"].abs().max()
    return (f"printed (L_a + L_b)/2 = {row.mean_length_printed:.4f} m for L_a = {printed.L_b + printed.delta_L:.2f}, "
            f"L_b = {printed.L_b:.2f} m, which is {row.mean_length_recomputed:.4f} m; e_L is then "
            f"{1000 * row.e_L_recomputed:+.2f} mm, not the printed {1000 * row.e_L_printed:+.1f} mm "
            f"(the largest |e_L| of the data set is {largest:.2f} mm)")


def _evidence_table4_z(folder):
    row = _row(read_result("table4", folder), delta_L_m=0.10)
    return f"printed Z_m {row.Z_m_printed:.4f} m, Table 1 gives {row.Z_m_recomputed:.5f} m (rounds to {row.Z_m_recomputed:.4f})"


def _evidence_table4_eL(folder):
    printed = pd.read_csv(DATA_DIR / "tables2_6.csv")
    t3, t4 = printed[printed.table == 3].e_L.to_numpy(), printed[printed.table == 4].e_L.to_numpy()
    recomputed = 1000 * read_result("table4", folder)["e_L_recomputed"].to_numpy()
    return (f"Table 4 e_L {', '.join(f'{v:.4f}' for v in t4)} m; Table 3 e_L {', '.join(f'{v:.4f}' for v in t3)} m; "
            f"recomputed for Table 4: {', '.join(f'{v:+.2f}' for v in recomputed)} mm")


def _evidence_L_m_neither(folder):
    rows = []
    for n in (3, 4, 5):
        table = read_result(f"table{n}", folder)
        for r in table[table.L_m_differs].itertuples():
            rows.append(f"Table {n} ΔL = {r.delta_L_m:.2f}: printed {r.L_m_printed:.4f}, recomputed {r.L_m_recomputed:.5f} m")
    return "; ".join(rows)


def _evidence_printed_form(folder, equation, quantity, lam):
    row = _printed_form(folder, equation, quantity, lam)
    return (f"λ = {lam:g}: printed form {row['printed (mm)']:.2f} mm, quadrature of the first form "
            f"{row['quadrature (mm)']:.2f} mm")


def _evidence_eq6(folder):
    row = _printed_form(folder, "Eq 6, second branch", "panel 2 x", -0.5)
    return (f"λ = -0.5: printed {row['printed (mm)']:.2f} mm, quadrature {row['quadrature (mm)']:.2f} mm, ratio "
            f"{row['printed (mm)'] / row['quadrature (mm)']:.6f} (√2 = {np.sqrt(2):.6f}); the printed domain "
            "θ ≤ arcsin(−λ₂) should be θ ≤ arccos(−λ₂)")


def _evidence_force_direction(folder):
    eq = read_result("paper_model_vs_equilibrium", folder)
    ratio = (eq.pz_Ld2_equil / eq.px_Ld2_equil).abs()
    return (f"the equilibrium end force has a transverse part |p_z/p_x| = {ratio.min():.3f} to {ratio.max():.3f} over "
            "the 15 Table 1 inputs; with the force along X_1 only, Eq 4 (completed) solves "
            f"{int(eq.dpos_paper_meas_mm.notna().sum())} of {len(eq)} inputs, median position error against the "
            f"equilibrium {eq.dpos_paper_equil_mm.median():.2f} mm")


def _evidence_k(folder):
    _, fit, geo = _k_fit_and_geometry(folder)
    return (f"fitted k = {fit.k_mm_per_rad:.2f} ± {fit.std_error_mm_per_rad:.2f} mm/rad; two panels L_d apart "
            f"give k = L_d = {geo.k_mm_per_rad:.0f} mm/rad whatever their material")


def _evidence_mobility(folder):
    d_f = int(_figure3_mobility(folder)[1].D_f)
    return f"D_f = {d_f} counted from Figure 3 as data, with 2 actuated pairs (a, f): the reachable set is 2-D"


_ERRATA = [
    ("Table 1, ratio column", "a ratio that the printed row's ΔL and β cannot give", "ΔL/β of the printed row",
     _evidence_ratio, "01"),
    ("Section 4, text above Table 1", "'For series 1, L_b … changes from 200 mm to 400 mm'",
     "L_a changes from 200 mm to 400 mm", _evidence_series_text, "01"),
    ("Eqs 12 and 13", "Eq 12 puts the centre at (0, −z_o), Eq 13 solves for a centre at (0, +z_o)",
     "z_o = (x_M² + z_M² − L_d²/4)/(2z_M + L_d) is the centre's Z (what Eqs 15–16 use)", _evidence_eq12, "02"),
    ("Eq 14", "r = −(z_o − L_d/2)", "r = −(z_o + L_d/2) = |z_o + L_d/2|", _evidence_eq14, "02"),
    ("Eq 18", "arctan numerator 2x_M z_M + L_d; prefactor L_d/2 − z_o (Eq 14's sign)",
     "numerator x_M(2z_M + L_d); prefactor −(z_o + L_d/2)", _evidence_eq18, "02"),
    ("Table 2, ΔL = 0.20 m", "X_m, and the L_m computed from it", "Table 1's x_M", _evidence_table2_x, "02"),
    ("Table 2, ΔL = 0.25 m", "(L_a + L_b)/2, and the e_L computed from it", "the mean of the row's panel lengths",
     _evidence_table2_mean, "02, 04"),
    ("Table 4, ΔL = 0.10 m", "Z_m", "Table 1's z_M, rounded to the printed decimals", _evidence_table4_z, "02"),
    ("Table 4, e_L column", "rows 1–2 repeat Table 3's e_L", "e_L of Table 4's own poses", _evidence_table4_eL, "02"),
    ("Tables 3–5, L_m", "L_m that the arc through Table 1's pose does not give (notebook 02 traces which come from "
     "the rounded X_m, Z_m and which from neither)", "the arc length through the pose",
     _evidence_L_m_neither, "02"),
    ("Sections 4–5, equation references", "'Equation (19) … then Equation (22) and Equation (23)'; "
     "'From Equations (20) and (21)'", "L_m from Eq 18, then Eqs 21 and 22; 'From Eqs 19 and 20'",
     lambda folder: "the paper displays no Eq 23; Eqs 21–22 are the solution of Eqs 19–20", "04"),
    ("Eq 2", "domain 1 > λ₁ > 0", "λ₁ > 1 (as Eqs 5 and 7 print): λ₁ − cos θ > 0 at θ = 0",
     lambda folder: "for λ₁ < 1, λ₁ − cos θ < 0 near θ = 0 and the length integral is not real", "05b"),
    ("Eqs 2–3, definition of λ", "λ_i = k_{i,L_i} − cos θ_{i,L_i}", "λ₁ = k₁ + cos θ₁ (panel 1), λ₂ = k₂ − cos θ₂",
     lambda folder: "from the first integrals θ'² = (2F/EI)(λ₁ − cos θ) and (2F/EI)(λ₂ + cos θ) at s = L", "05b"),
    ("Eq 3, second form", "√(2EI/F)/√(λ₂+1) F(θ/2, √((1+λ₂)/2))", "the integral of its first form",
     lambda folder: _evidence_printed_form(folder, "Eq 3, second form", "panel 2 length", -0.5), "05b"),
    ("Eq 5", "(1 − λ₁) Π(…) (Π read as F)", "the integral of cos θ dθ/√(λ₁ − cos θ)",
     lambda folder: _evidence_printed_form(folder, "Eq 5 (Π read as F)", "panel 1 x", 1.3), "05b"),
    ("Eq 6, second branch", "2E(…) − F(…), domain θ ≤ arcsin(−λ₂)", "the integral, domain θ ≤ arccos(−λ₂)",
     _evidence_eq6, "05b"),
    ("Eq 8", "z₂ = √(2EI/F)(√(λ₂ + cos θ) − √(λ₂ + 1)) − L_d", "the opposite sign of the bracket (panels bend together)",
     lambda folder: _evidence_printed_form(folder, "Eq 8 (+ L_d)", "panel 2 z", -0.5), "05b"),
    ("Eq 4", "objective (M_b − M_a − F L_d cos β)²; 5 unknowns, 3 constraints",
     "moment balance M₁ + M₂ − F L_d cos β; the tip-slope condition θ₁ = θ₂ added to fix a pose",
     lambda folder: "as printed, SLSQP from different starts stops at different poses (notebook 05b)", "05b"),
    ("Eq 1 and Figure 2", "the end load is an axial force F_x along X₁", "a force with both components",
     _evidence_force_direction, "05, 05b"),
    ("Section 4, after Eq 20", "k is 'the constant coefficient depending on the material of the two panels'",
     "k = L_d, a geometric constant", _evidence_k, "03"),
    ("Section 3", "the flexibility of the panels gives 'full pose control' with two actuators",
     "three DOF, two actuated: poses on a 2-D surface", _evidence_mobility, "05b"),
]


def errata_table(folder=None):
    """Every inconsistency found in the paper, with evidence computed from the notebooks' results.

    Returns
    -------
    pandas.DataFrame
        Columns ``where``, ``printed``, ``consistent``, ``evidence`` and ``notebook``,
        one row per erratum, numbered from 1.
    """
    folder = FIGURES_DIR if folder is None else folder
    rows = [
        {"where": where, "printed": printed, "consistent": consistent, "evidence": evidence(folder), "notebook": nb}
        for where, printed, consistent, evidence, nb in _ERRATA
    ]
    table = pd.DataFrame(rows)
    table.index = pd.RangeIndex(1, len(table) + 1, name="erratum")
    return table
