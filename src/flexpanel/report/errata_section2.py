"""The values of the errata of Sections 1 and 2: the forward model's Eqs 1-10 and Eq 4.

As :mod:`flexpanel.report.errata_section4`: each function reads the results and returns
the values its template of ``data/errata.csv`` names; the wording is the template's.
"""

from __future__ import annotations

import numpy as np

from ..data import paper_parameter
from ..paper_fk.printed import EQ2_SECOND_FORM, EQ3_SECOND_FORM, EQ4_FAMILY, EQ4_NO_FORCE, EQ4_RESIDUAL_TOL, EQ5, \
    EQ6_SECOND_BRANCH, EQ6_SECOND_BRANCH_LITERAL, EQ7, EQ7_EQ8, EQ8, SAMPLE_LAMBDA_1, SAMPLE_LAMBDA_2, \
    SAMPLE_LAMBDA_PRINTED_DOMAIN
from ..formatting import power
from . import evidence as ev
from .errata_section4 import no_values

__all__ = ["BUILDERS"]


def _family(results):
    """The members of Eq 4's one-parameter family (``figures/eq4_printed.csv``) and its pose without force."""
    table = ev.require(results["eq4_printed"], ["case", "lambda_1", "lambda_2", "meets_equations"], "eq4_printed")
    return table[table["case"] == EQ4_FAMILY], table[table["case"] == EQ4_NO_FORCE].iloc[0]


def _form_row(row):
    """The columns of a printed-forms row that the templates quote."""
    return {"lambda": row["lambda"], "theta": row["theta (rad)"], "printed": row["printed (mm)"],
            "corrected": row["corrected (mm)"], "quadrature": row["quadrature (mm)"],
            "ratio": row["printed / quadrature"], "modulus": row["printed modulus"],
            "printed_bound": row["printed θ bound (rad)"], "first_bound": row["first-form θ bound (rad)"]}


def _prefixed(prefix, row):
    return {f"{prefix}_{key}": value for key, value in _form_row(row).items()}


def eq2_domain(results):
    family, _ = _family(results)
    inside = ev.paper_form(results, EQ2_SECOND_FORM, SAMPLE_LAMBDA_PRINTED_DOMAIN)
    right = ev.paper_form(results, EQ2_SECOND_FORM, SAMPLE_LAMBDA_1)
    return {"domain": inside["printed domain"], "no_quadrature": bool(np.isnan(inside["quadrature (mm)"])),
            **_prefixed("in", inside), **_prefixed("out", right), "L_a": family.L_a.iloc[0], "L_b": family.L_b.iloc[0],
            "lambda_low": family.lambda_1.min(), "lambda_high": family.lambda_1.max()}


def eq3_second_form(results):
    low, high = SAMPLE_LAMBDA_2
    rows = {"in": ev.paper_form(results, EQ3_SECOND_FORM, SAMPLE_LAMBDA_PRINTED_DOMAIN),
            "low": ev.paper_form(results, EQ3_SECOND_FORM, low), "high": ev.paper_form(results, EQ3_SECOND_FORM, high)}
    values = {key: value for prefix, row in rows.items() for key, value in _prefixed(prefix, row).items()}
    values["agree"] = all(bool(row["corrected = quadrature"]) for row in rows.values())
    values["continued"] = bool(rows["high"]["printed modulus"] > 1)
    return values


def eq3_domain_lambda(results):
    family, _ = _family(results)
    low, _ = SAMPLE_LAMBDA_2
    return {**_prefixed("low", ev.paper_form(results, EQ6_SECOND_BRANCH, low)),
            **_prefixed("in", ev.paper_form(results, EQ6_SECOND_BRANCH, SAMPLE_LAMBDA_PRINTED_DOMAIN)),
            "L_a": family.L_a.iloc[0], "L_b": family.L_b.iloc[0], "lambda_low": family.lambda_2.min(),
            "lambda_high": family.lambda_2.max()}


def eq4_count(results):
    family, _ = _family(results)
    paper = ev.require(results["paper_model_vs_equilibrium"], ["Fz_over_Fx_equil", "Fz_over_Fx_is_minus_tan_half_beta"],
                       "paper_model_vs_equilibrium")
    ratio, solved = paper["Fz_over_Fx_equil"], paper["perp_defect_paper_deg"].dropna()
    slopes = family.slope_difference_deg.abs()
    return {"L_a": family.L_a.iloc[0], "L_b": family.L_b.iloc[0],
            "forces": ", ".join(f"{p:g}" for p in family.F_Ld2_per_EI), "met": bool(family.meets_equations.all()),
            "tol": power(EQ4_RESIDUAL_TOL), "x_first": family.x_M.iloc[0], "x_last": family.x_M.iloc[-1],
            "z_first": family.z_M.iloc[0], "z_last": family.z_M.iloc[-1], "slope_low": slopes.min(),
            "slope_high": slopes.max(), "minus_tan": bool(paper["Fz_over_Fx_is_minus_tan_half_beta"].all()),
            "ratio_small": ratio.abs().min(), "ratio_large": ratio.abs().max(), "perp_low": solved.min(),
            "perp_high": solved.max(), "n_solved": len(solved), "unsolved": int(paper["perp_defect_paper_deg"].isna().sum()),
            "n": len(paper)}


def eq4_sign(results):
    _, zero = _family(results)
    return {"L_a": zero.L_a, "L_b": zero.L_b, "x_M": zero.x_M, "z_M": zero.z_M, "beta": zero.beta_deg,
            "theta_A": zero.theta_A_deg, "theta_B": zero.theta_B_deg}


def eq5(results):
    row = ev.paper_form(results, EQ5, SAMPLE_LAMBDA_1)
    return {"reading": row["reading"], **_form_row(row)}


def eq6_prefactor(results):
    low, _ = SAMPLE_LAMBDA_2
    restored = [ev.paper_form(results, EQ6_SECOND_BRANCH, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low)]
    literal = [ev.paper_form(results, EQ6_SECOND_BRANCH_LITERAL, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low)]
    ratios = [r["printed / quadrature"] for r in restored]
    return {"restored": " and ".join(f"{q:.6f} at λ₂ = {r['lambda']:g}" for q, r in zip(ratios, restored)),
            "root_two": all(np.isclose(q, np.sqrt(2), rtol=1e-9) for q in ratios),
            "literal": " and ".join(f"{r['printed / quadrature']:.6f}" for r in literal)}


def eq6_domain(results):
    low, _ = SAMPLE_LAMBDA_2
    return {**_prefixed("in", ev.paper_form(results, EQ6_SECOND_BRANCH, SAMPLE_LAMBDA_PRINTED_DOMAIN)),
            **_prefixed("low", ev.paper_form(results, EQ6_SECOND_BRANCH, low))}


def eq8(results):
    low, high = SAMPLE_LAMBDA_2
    points = ev.require(results["platform_points"], ["z_A"], "platform_points")
    eq8_rows = [ev.paper_form(results, EQ8, lam) for lam in (SAMPLE_LAMBDA_PRINTED_DOMAIN, low, high)]
    return {**_prefixed("gap", ev.paper_form(results, EQ7_EQ8, low)),
            "lambda_1": ev.paper_form(results, EQ7, SAMPLE_LAMBDA_1)["lambda"], "L_d": paper_parameter("L_d"),
            "eq8_ratios": ", ".join(f"{r['printed / quadrature']:.6f} at λ₂ = {r['lambda']:g}" for r in eq8_rows),
            "z_A_low": points.z_A.min(), "z_A_high": points.z_A.max()}


#: Template id of ``data/errata.csv`` -> the function that reads its values.
BUILDERS = {
    "long_beam": no_values, "eq1_derivative": no_values, "figure2_caption": no_values, "frames_of_B": no_values,
    "eq2_domain": eq2_domain, "lambda_definition": no_values, "eq3_second_form": eq3_second_form,
    "eq3_subscript": no_values, "eq3_domain_lambda": eq3_domain_lambda, "eq4_count": eq4_count, "eq4_sign": eq4_sign,
    "eq5": eq5, "eq6_prefactor": eq6_prefactor, "eq6_domain": eq6_domain, "eq8": eq8, "continuous": no_values,
}
