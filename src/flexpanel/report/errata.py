"""The errata: each inconsistency of the paper, what is printed, what is consistent, and the evidence.

The evidence of every erratum is computed from the result tables the notebooks wrote
(:mod:`flexpanel.report.results`) and from the transcribed tables in ``data/``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..backbone.printed import FORM_EQ12, FORM_EQ13_CORRECTED, FORM_EQ13_PRINTED, FORM_EQ18_CORRECTED, \
    FORM_EQ18_NUMERATOR, FORM_EQ18_PRINTED
from ..data import load_table1, load_tables2_6
from ..paper_fk.printed import EQ3_SECOND_FORM, EQ5, EQ6_SECOND_BRANCH, EQ8
from .results import Results, figure3_mobility, k_fit_rows, labelled_row, tables2_6_frame

__all__ = ["errata_table"]

def _row(frame, **where):
    """The single row of ``frame`` matching every column = value given."""
    mask = np.logical_and.reduce([np.isclose(frame[c], v) for c, v in where.items()])
    return frame[mask].iloc[0]


def _form(results, name):
    row = labelled_row(results["arc_printed_forms"], "form", name, result="arc_printed_forms")
    return f"{row.first_pose_L_m_m:.4f} m ({row.reproduced} of {row.poses} printed L_m reproduced)"


def _printed_form(results, equation, quantity, lam):
    forms = results["paper_printed_forms"]
    row = forms[(forms.equation == equation) & (forms.quantity == quantity) & np.isclose(forms["lambda"], lam)].iloc[0]
    return row


def _evidence_ratio(results):
    row = results["table1"].query("beyond_beta_rounding").iloc[0]
    return (f"L_a = {row.L_a:.0f}, L_b = {row.L_b:.0f}: ΔL/β = {row.ratio_recomputed:.4f} mm/deg; the rounding of β "
            f"allows {row.ratio_low:.4f} to {row.ratio_high:.4f}, the printed {row.ratio_printed:.3f} is outside")


def _evidence_series_text(results):
    t1 = load_table1()
    first = t1[t1.series == 1]
    return (f"series 1 rows have L_b = {first.L_b.iloc[0]:.0f} throughout and L_a = "
            f"{', '.join(f'{v:.0f}' for v in first.L_a)}")


def _evidence_eq12(results):
    first = load_tables2_6()["L_m"].iloc[0]
    return (f"first pose: Eq 12's centre gives L_m = {_form(results, FORM_EQ12)}, "
            f"Eq 13's centre with the corrected radius {_form(results, FORM_EQ13_CORRECTED)}; "
            f"Table 2 prints {first:.4f} m")


def _evidence_eq14(results):
    return (f"Eq 13 with Eq 14 as printed gives {_form(results, FORM_EQ13_PRINTED)} "
            f"(r + L_d); corrected, {_form(results, FORM_EQ13_CORRECTED)}")


def _evidence_eq18(results):
    return (f"as printed {_form(results, FORM_EQ18_PRINTED)}; numerator corrected only "
            f"{_form(results, FORM_EQ18_NUMERATOR)}; both corrected "
            f"{_form(results, FORM_EQ18_CORRECTED)}")


def _evidence_table2_x(results):
    row = _row(results["table2"], delta_L_m=0.20)
    return (f"printed X_m {row.X_m_printed:.4f} m, Table 1 gives {row.X_m_recomputed:.5f} m; the printed L_m "
            f"{row.L_m_printed:.4f} m fits the misprinted X_m, the arc through Table 1's point is "
            f"{row.L_m_recomputed:.5f} m (e_L {1000 * row.e_L_recomputed:+.2f} mm, printed {1000 * row.e_L_printed:+.1f})")


def _evidence_table2_mean(results):
    row = _row(results["table2"], delta_L_m=0.25)
    printed = _row(load_tables2_6(), table=2, delta_L=0.25)  # caption's L_b and ΔL
    largest = 1000 * tables2_6_frame(results)["e_L_recomputed"].abs().max()
    return (f"printed (L_a + L_b)/2 = {row.mean_length_printed:.4f} m for L_a = {printed.L_b + printed.delta_L:.2f}, "
            f"L_b = {printed.L_b:.2f} m, which is {row.mean_length_recomputed:.4f} m; e_L is then "
            f"{1000 * row.e_L_recomputed:+.2f} mm, not the printed {1000 * row.e_L_printed:+.1f} mm "
            f"(the largest |e_L| of the data set is {largest:.2f} mm)")


def _evidence_table4_z(results):
    row = _row(results["table4"], delta_L_m=0.10)
    return f"printed Z_m {row.Z_m_printed:.4f} m, Table 1 gives {row.Z_m_recomputed:.5f} m (rounds to {row.Z_m_recomputed:.4f})"


def _evidence_table4_eL(results):
    printed = load_tables2_6()
    t3, t4 = printed[printed.table == 3].e_L.to_numpy(), printed[printed.table == 4].e_L.to_numpy()
    recomputed = 1000 * results["table4"]["e_L_recomputed"].to_numpy()
    return (f"Table 4 e_L {', '.join(f'{v:.4f}' for v in t4)} m; Table 3 e_L {', '.join(f'{v:.4f}' for v in t3)} m; "
            f"recomputed for Table 4: {', '.join(f'{v:+.2f}' for v in recomputed)} mm")


def _evidence_L_m_neither(results):
    rows = []
    for n in (3, 4, 5):
        table = results[f"table{n}"]
        for r in table[table.L_m_differs].itertuples():
            rows.append(f"Table {n} ΔL = {r.delta_L_m:.2f}: printed {r.L_m_printed:.4f}, recomputed {r.L_m_recomputed:.5f} m")
    return "; ".join(rows)


def _evidence_printed_form(results, equation, quantity, lam):
    row = _printed_form(results, equation, quantity, lam)
    return (f"λ = {lam:g}: printed form {row['printed (mm)']:.2f} mm, quadrature of the first form "
            f"{row['quadrature (mm)']:.2f} mm")


def _evidence_eq6(results):
    row = _printed_form(results, EQ6_SECOND_BRANCH, "panel 2 x", -0.5)
    return (f"λ = -0.5: printed {row['printed (mm)']:.2f} mm, quadrature {row['quadrature (mm)']:.2f} mm, ratio "
            f"{row['printed (mm)'] / row['quadrature (mm)']:.6f} (√2 = {np.sqrt(2):.6f}); the printed domain "
            "θ ≤ arcsin(−λ₂) should be θ ≤ arccos(−λ₂)")


def _evidence_force_direction(results):
    eq = results["paper_model_vs_equilibrium"]
    ratio = (eq.pz_Ld2_equil / eq.px_Ld2_equil).abs()
    return (f"the equilibrium end force has a transverse part |p_z/p_x| = {ratio.min():.3f} to {ratio.max():.3f} over "
            "the 15 Table 1 inputs; with the force along X_1 only, Eq 4 (completed) solves "
            f"{int(eq.dpos_paper_meas_mm.notna().sum())} of {len(eq)} inputs, median position error against the "
            f"equilibrium {eq.dpos_paper_equil_mm.median():.2f} mm")


def _evidence_k(results):
    _, fit, geo = k_fit_rows(results)
    return (f"fitted k = {fit.k_mm_per_rad:.2f} ± {fit.std_error_mm_per_rad:.2f} mm/rad; two panels L_d apart "
            f"give k = L_d = {geo.k_mm_per_rad:.0f} mm/rad whatever their material")


def _evidence_mobility(results):
    d_f = int(figure3_mobility(results)[1].D_f)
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
     lambda results: "the paper displays no Eq 23; Eqs 21–22 are the solution of Eqs 19–20", "04"),
    ("Eq 2", "domain 1 > λ₁ > 0", "λ₁ > 1 (as Eqs 5 and 7 print): λ₁ − cos θ > 0 at θ = 0",
     lambda results: "for λ₁ < 1, λ₁ − cos θ < 0 near θ = 0 and the length integral is not real", "05b"),
    ("Eqs 2–3, definition of λ", "λ_i = k_{i,L_i} − cos θ_{i,L_i}", "λ₁ = k₁ + cos θ₁ (panel 1), λ₂ = k₂ − cos θ₂",
     lambda results: "from the first integrals θ'² = (2F/EI)(λ₁ − cos θ) and (2F/EI)(λ₂ + cos θ) at s = L", "05b"),
    ("Eq 3, second form", "√(2EI/F)/√(λ₂+1) F(θ/2, √((1+λ₂)/2))", "the integral of its first form",
     lambda results: _evidence_printed_form(results, EQ3_SECOND_FORM, "panel 2 length", -0.5), "05b"),
    ("Eq 5", "(1 − λ₁) Π(…) (Π read as F)", "the integral of cos θ dθ/√(λ₁ − cos θ)",
     lambda results: _evidence_printed_form(results, EQ5, "panel 1 x", 1.3), "05b"),
    ("Eq 6, second branch", "2E(…) − F(…), domain θ ≤ arcsin(−λ₂)", "the integral, domain θ ≤ arccos(−λ₂)",
     _evidence_eq6, "05b"),
    ("Eq 8", "z₂ = √(2EI/F)(√(λ₂ + cos θ) − √(λ₂ + 1)) − L_d", "the opposite sign of the bracket (panels bend together)",
     lambda results: _evidence_printed_form(results, EQ8, "panel 2 z", -0.5), "05b"),
    ("Eq 4", "objective (M_b − M_a − F L_d cos β)²; 5 unknowns, 3 constraints",
     "moment balance M₁ + M₂ − F L_d cos β; the tip-slope condition θ₁ = θ₂ added to fix a pose",
     lambda results: "as printed, SLSQP from different starts stops at different poses (notebook 05b)", "05b"),
    ("Eq 1 and Figure 2", "the end load is an axial force F_x along X₁", "a force with both components",
     _evidence_force_direction, "05, 05b"),
    ("Section 4, after Eq 20", "k is 'the constant coefficient depending on the material of the two panels'",
     "k = L_d, a geometric constant", _evidence_k, "03"),
    ("Section 3", "the flexibility of the panels gives 'full pose control' with two actuators",
     "three DOF, two actuated: poses on a 2-D surface", _evidence_mobility, "05b"),
]


def errata_table(results=None):
    """Every inconsistency found in the paper, with evidence computed from the notebooks' results.

    Returns
    -------
    pandas.DataFrame
        Columns ``where``, ``printed``, ``consistent``, ``evidence`` and ``notebook``,
        one row per erratum, numbered from 1.
    """
    results = Results() if results is None else results
    rows = [
        {"where": where, "printed": printed, "consistent": consistent, "evidence": evidence(results), "notebook": nb}
        for where, printed, consistent, evidence, nb in _ERRATA
    ]
    table = pd.DataFrame(rows)
    table.index = pd.RangeIndex(1, len(table) + 1, name="erratum")
    return table
