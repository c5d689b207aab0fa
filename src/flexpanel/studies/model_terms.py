"""Physical terms of the measurement beside the geometry, chosen by nested leave-one-out (notebook 10).

Notebook 09 calibrates effective geometry parameters (a platform width, clamps, a stiffness
ratio) and finds the model still misses the measured poses by a few mm, with residuals
correlated along each series. This study asks which physical terms explain the misfit:

- the measurement's terms (:mod:`flexpanel.equilibrium.terms`): the tracker's frame
  registered to the robot's (``frame_x``, ``frame_z``, ``frame_angle``), the actuators'
  zero offsets (``offset_a``, ``offset_b``), the tracked point off the clamps' midpoint
  (``marker_normal``, ``marker_along``); they enter the forward model, its exact Jacobian,
  the exact IK and the calibration;
- terms at the panels' boundaries (:mod:`.boundary_terms`): a tilt or a torsional
  compliance at the rollers, weight, a curvature at rest; they need boundary conditions the
  solver does not have, so they are screened, in-sample, by a second model.

The steps, each a function here:

1. **What the poses can tell** (:func:`sensitivity_tables`): the exact sensitivities of the
   poses to every term with a plausible range (``data/geometry_ranges.csv``), each scaled
   by its range, at the chosen fit: each term's effect over its range, the singular values
   of the scaled Jacobian, and the correlation of every pair's fitted values (pairs above
   :data:`~.selection.MAX_CORRELATION` cannot be separated by these poses).
2. **Selection by nested leave-one-out**: :mod:`.selection`'s rule, unchanged, with the
   candidates :data:`TERM_CANDIDATES` (notebook 09's and the terms' sets, a fixed list),
   objective "pose", run without each pose in turn (:func:`~.selection.nested_leave_one_out`);
   the same for notebook 09's candidates alone, so that the two are compared pose by pose
   (:func:`~.model_ik.paired_statistics`) on held-out position and tip angle.
3. **The IK that follows**: each fold's chosen model inverted at the held-out pose (the
   exact IK), against the simplified IK with k fitted without the pose.
4. **What is left**: the held-out residuals per series and against the bend, beside the
   tracker's noise (:data:`~.noise.TRACKER_SIGMA_MM`: a midpoint averaged from two markers
   has position rms sigma and tip-angle rms sqrt(2) sigma / L_d), and the boundary screen
   (:func:`~.boundary_terms.screen`) at the chosen fit.

The targets of :data:`TARGETS` are this benchmark's, not the paper's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..backbone.ik import leave_one_out_errors
from ..data import pose_arrays
from ..equilibrium.calibration import PARAMETERS, geometry_ranges, pose_errors
from ..equilibrium.numerical_ik import inverse_kinematics_numerical
from ..equilibrium.terms import NO_TERMS, model_target
from .boundary_terms import ALL_PARAMETERS, BOUNDARY_UNITS, screen, shooting_poses
from .model_ik import paired_statistics
from .noise import TRACKER_SIGMA_MM
from .selection import (CANDIDATES, MAX_CORRELATION, candidate_fits, nested_leave_one_out, select_fit,
                        series_correlation)

__all__ = ["FRAME", "OFFSETS", "MARKER", "TERM_CANDIDATES", "TARGETS", "SENSITIVITY_TERMS", "MODELS",
           "noise_floor", "sensitivity_tables", "held_out_table", "summary_table", "paired_table",
           "model_terms_study", "ModelTermsStudy", "reading"]

#: The measurement's terms, by group (:mod:`flexpanel.equilibrium.terms`).
FRAME = ("frame_x", "frame_z", "frame_angle")
OFFSETS = ("offset_a", "offset_b")
MARKER = ("marker_normal", "marker_along")
#: The candidate sets: notebook 09's and, fixed before any score was seen, each group of terms alone, with the
#: base clamp (the actuators' common offset, in the geometry) or the platform width, and the frame with the marker.
TERM_CANDIDATES = CANDIDATES + (FRAME, FRAME + ("base_clamp",), FRAME + ("platform_width",), OFFSETS,
                                OFFSETS + ("base_clamp",), MARKER, MARKER + ("base_clamp",), FRAME + MARKER)
#: This benchmark's targets for the nested leave-one-out over Table 1 (and the exact IK's rms below the simplified
#: IK's): position rms (mm), tip-angle rms (deg), the exact IK's largest |error| (%).
TARGETS = {"position_rms_mm": 1.0, "beta_rms_deg": 0.3, "ik_max_pct": 1.0}
#: The terms whose sensitivities are scaled by a plausible range: the geometry, the measurement's, the boundary terms'.
SENSITIVITY_TERMS = PARAMETERS + ("tilt_a", "tilt_b", "compliance_a", "compliance_b", "curvature_a", "curvature_b")
_GROUP = {**{name: "geometry" for name in PARAMETERS[:4]}, **{name: "frame" for name in FRAME},
          **{name: "actuator offsets" for name in OFFSETS}, **{name: "tracked point" for name in MARKER},
          "tilt_a": "roller tilt", "tilt_b": "roller tilt", "compliance_a": "roller compliance",
          "compliance_b": "roller compliance", "curvature_a": "curvature at rest", "curvature_b": "curvature at rest"}
#: The models compared (row labels of ``figures/model_terms_summary.csv``).
MODELS = {"idealised": "idealised model (nothing fitted)",
          "geometry": "geometry chosen from notebook 09's candidates",
          "terms": "geometry and terms chosen from the terms' candidates",
          "simplified": "simplified IK (Eqs 18-22), k leave-one-out",
          "target": "this benchmark's target"}


def noise_floor(L_d, sigma=TRACKER_SIGMA_MM):
    """The pose errors the tracker alone makes: (position rms, mm; tip-angle rms, deg) of a midpoint of two markers.

    Each marker's coordinates carry independent noise sigma; their midpoint's then sigma / sqrt(2)
    per coordinate (position rms sigma), and the angle of the line through them sqrt(2) sigma / L_d.

    >>> [round(value, 3) for value in noise_floor(210.0)]
    [0.25, 0.096]
    """
    return float(sigma), float(np.degrees(np.sqrt(2) * sigma / L_d))


def _weights(L_d):
    return np.array([1.0, 1.0, L_d / 2])


def sensitivity_tables(result, poses, *, L_d):
    """What the poses can tell about each term at a fit: effects over the ranges, singular values, pair correlations.

    The shooting model's exact sensitivities (:func:`~.boundary_terms.shooting_poses`) at the
    fit's parameters, of the weighted pose (x_M, z_M, w beta; w = L_d / 2, the calibration's
    weight), each column multiplied by its term's plausible range (high - low): a column is
    the pose change when its term moves across its range.

    Returns
    -------
    dict of pandas.DataFrame
        ``terms`` (``figures/model_terms_sensitivity.csv``): per term of
        :data:`SENSITIVITY_TERMS`: ``group``, ``unit``, ``low``, ``high``, ``fitted`` (in the
        fit), ``effect_rms_mm`` (rms over the poses of the weighted pose change),
        ``position_max_mm``, ``beta_max_deg`` (largest position and tip-angle change),
        ``unique_effect_mm`` (the rms of the part of its effect that no combination of the
        calibration's parameters, :data:`~flexpanel.equilibrium.calibration.PARAMETERS`, the
        others for one of them, makes: zero for a term they mimic exactly), ``max_correlation``
        and ``most_correlated`` (the terms whose pair fit correlates most, all of
        those within :data:`_TIE` of the largest: terms with the same sensitivities tie exactly);
        ``pairs`` (``figures/model_terms_pairs.csv``): every pair's ``correlation`` (of the two
        values fitted together, to first order) and ``separable`` (|correlation| below
        :data:`~.selection.MAX_CORRELATION`); ``singular`` (``figures/model_terms_singular.csv``):
        the scaled Jacobian's singular values over sqrt(n) (mm) and relative to the largest, for
        the calibration's parameters and for all the terms (column ``terms``).
    """
    _, sensitivity, _ = shooting_poses(poses, dict(result.parameters), L_d=L_d)
    ranges = geometry_ranges().loc[list(SENSITIVITY_TERMS)]
    span = (ranges["high"] - ranges["low"]).to_numpy(float)
    columns = [ALL_PARAMETERS.index(name) for name in SENSITIVITY_TERMS]
    scaled = sensitivity[:, :, columns] * _weights(L_d)[None, :, None] * span[None, None, :]
    n = scaled.shape[0]
    flat = scaled.reshape(-1, len(columns))
    gram = flat.T @ flat
    correlation = -gram / np.sqrt(np.outer(np.diag(gram), np.diag(gram)))  # of a pair's fitted values
    off = np.abs(correlation) - 2 * np.eye(len(columns))
    names = list(SENSITIVITY_TERMS)
    unique = np.empty(len(names))
    calibrated = np.array([name in PARAMETERS for name in names])
    for j in range(len(names)):  # the part of a term's effect no combination of the calibration's (other) terms makes
        others = flat[:, calibrated & (np.arange(len(names)) != j)]
        residual = flat[:, j] - others @ np.linalg.lstsq(others, flat[:, j], rcond=None)[0]
        unique[j] = np.linalg.norm(residual) / np.sqrt(n)
    terms = pd.DataFrame({
        "term": names, "group": [_GROUP[name] for name in names],
        "unit": [ranges.loc[name, "unit"] for name in names],
        "low": ranges["low"].to_numpy(float), "high": ranges["high"].to_numpy(float),
        "fitted": [name in result.fitted for name in names],
        "effect_rms_mm": np.sqrt(np.sum(scaled**2, axis=(0, 1)) / n),
        "position_max_mm": np.max(np.hypot(scaled[:, 0], scaled[:, 1]), axis=0),
        "beta_max_deg": np.degrees(np.max(np.abs(scaled[:, 2]), axis=0) / _weights(L_d)[2]),
        "unique_effect_mm": unique, "max_correlation": np.max(off, axis=1),
        "most_correlated": [", ".join(names[j] for j in np.flatnonzero(row >= row.max() - _TIE)) for row in off]})
    first, second = np.triu_indices(len(names), k=1)
    pairs = pd.DataFrame({"first": [names[i] for i in first], "second": [names[j] for j in second],
                          "correlation": correlation[first, second]})
    pairs["separable"] = np.abs(pairs["correlation"]) < MAX_CORRELATION
    singular = []
    for label, subset in (("calibration's parameters", calibrated), ("all", np.ones(len(names), dtype=bool))):
        values = np.linalg.svd(flat[:, subset], compute_uv=False) / np.sqrt(n)
        singular.append(pd.DataFrame({"terms": label, "index": np.arange(1, len(values) + 1),
                                      "singular_value_mm": values, "relative": values / values[0]}))
    singular = pd.concat(singular, ignore_index=True)
    return {"terms": terms, "pairs": pairs, "singular": singular}


def held_out_table(poses, nested, simplified, fit, *, L_d):
    """Each pose predicted without itself by each model, beside the chosen fit's in-sample residuals.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    nested : dict
        Model key ("geometry", "terms") -> its :func:`~.selection.nested_leave_one_out` (objective "pose").
    simplified : ndarray, shape (n, 2)
        The simplified IK's percent errors, k leave-one-out.
    fit : CalibrationResult
        The terms' chosen fit on all poses.

    Returns
    -------
    pandas.DataFrame
        ``figures/model_terms_held_out.csv``: ``series``, ``L_a``, ``L_b``, ``beta_deg`` (the
        measured bend); per model key: ``<key>_chosen``, ``<key>_dx_mm``, ``<key>_dz_mm``,
        ``<key>_position_mm``, ``<key>_dbeta_deg``, ``<key>_a_pct``, ``<key>_b_pct`` (its exact IK);
        ``simplified_a_pct``, ``simplified_b_pct``; ``fit_position_mm``, ``fit_dbeta_deg``
        (the terms' fit to all poses, in-sample).
    """
    p = pose_arrays(poses)
    table = pd.DataFrame({"series": poses["series"].to_numpy(), "L_a": p.L_a, "L_b": p.L_b,
                          "beta_deg": np.degrees(p.beta)})
    for key, result in nested.items():
        folds = result.folds
        table[f"{key}_chosen"] = folds["chosen"].to_numpy()
        table[f"{key}_dx_mm"], table[f"{key}_dz_mm"] = folds["dx_mm"].to_numpy(), folds["dz_mm"].to_numpy()
        table[f"{key}_position_mm"] = np.hypot(folds["dx_mm"], folds["dz_mm"]).to_numpy()
        table[f"{key}_dbeta_deg"] = folds["dbeta_deg"].to_numpy()
        table[f"{key}_a_pct"], table[f"{key}_b_pct"] = folds["error_a_pct"].to_numpy(), folds["error_b_pct"].to_numpy()
    table["simplified_a_pct"], table["simplified_b_pct"] = simplified[:, 0], simplified[:, 1]
    in_sample, _ = pose_errors(poses, fit.geometry, L_d=L_d, terms=fit.terms)
    table["fit_position_mm"] = np.hypot(in_sample[:, 0], in_sample[:, 1])
    table["fit_dbeta_deg"] = np.degrees(in_sample[:, 2])
    return table


def _iterations(poses, fit, L_d):
    """Median and max iterations of the exact IK (cold, from the closed form) at Table 1's measured poses."""
    p = pose_arrays(poses)
    geometry, terms = (None, NO_TERMS) if fit is None else (fit.geometry, fit.terms)
    target, _ = model_target(p.x_M, p.z_M, p.beta, terms)
    ik = inverse_kinematics_numerical(target[:, 0], target[:, 1], target[:, 2], L_d=L_d, geometry=geometry)
    return float(np.median(ik.nit)), float(np.max(ik.nit))


def summary_table(poses, held_out, fits, *, L_d):
    """The models' held-out pose and IK errors over Table 1, with this benchmark's targets.

    Returns
    -------
    pandas.DataFrame
        ``figures/model_terms_summary.csv``, one row per :data:`MODELS` key (``model``,
        labelled): ``parameters`` (the folds' choices), ``position_rms_mm``,
        ``position_max_mm``, ``beta_rms_deg``, ``beta_max_deg`` (the idealised model's are
        its errors, nothing being fitted), ``series_correlation`` (lag-1, of the position
        residuals along each series), ``ik_max_pct``, ``ik_rms_pct`` (over the 30 lengths) and
        ``ik_iterations_median``, ``ik_iterations_max`` (the exact IK at the measured poses
        with the fit to all poses, cold from the closed form).
    """
    ideal, _ = pose_errors(poses, None, L_d=L_d)
    p = pose_arrays(poses)
    ideal_ik = inverse_kinematics_numerical(p.x_M, p.z_M, p.beta, L_d=L_d)
    ideal_pct = np.column_stack([100 * (ideal_ik.L_a - p.L_a) / p.L_a, 100 * (ideal_ik.L_b - p.L_b) / p.L_b])
    residuals = {"idealised": (ideal[:, :2], np.degrees(ideal[:, 2]), ideal_pct)}
    for key in ("geometry", "terms"):
        residuals[key] = (held_out[[f"{key}_dx_mm", f"{key}_dz_mm"]].to_numpy(float),
                          held_out[f"{key}_dbeta_deg"].to_numpy(float),
                          held_out[[f"{key}_a_pct", f"{key}_b_pct"]].to_numpy(float))
    rows = []
    for key, (position, beta, ik) in residuals.items():
        distance = np.hypot(position[:, 0], position[:, 1])
        chosen = (held_out[f"{key}_chosen"].value_counts() if key != "idealised" else None)
        median, largest = _iterations(poses, fits[key], L_d)
        rows.append({"model": MODELS[key],
                     "parameters": "none" if chosen is None else "chosen per fold: " + ", ".join(
                         f"{name} ({k} of {len(held_out)})" for name, k in chosen.items()),
                     "position_rms_mm": float(np.sqrt(np.mean(distance**2))), "position_max_mm": float(distance.max()),
                     "beta_rms_deg": float(np.sqrt(np.mean(beta**2))), "beta_max_deg": float(np.max(np.abs(beta))),
                     "series_correlation": series_correlation(position, held_out["series"]),
                     "ik_max_pct": float(np.max(np.abs(ik))), "ik_rms_pct": float(np.sqrt(np.mean(ik**2))),
                     "ik_iterations_median": median, "ik_iterations_max": largest})
    simplified = held_out[["simplified_a_pct", "simplified_b_pct"]].to_numpy(float)
    rows.append({"model": MODELS["simplified"], "parameters": "k per pose",
                 "ik_max_pct": float(np.max(np.abs(simplified))), "ik_rms_pct": float(np.sqrt(np.mean(simplified**2)))})
    rows.append({"model": MODELS["target"], "parameters": "", **TARGETS,
                 "ik_rms_pct": rows[-1]["ik_rms_pct"]})
    return pd.DataFrame(rows)


def paired_table(held_out):
    """The terms' model against notebook 09's, pose by pose (held-out position, tip angle); its exact IK against the simplified IK.

    Returns
    -------
    pandas.DataFrame
        ``figures/model_terms_paired.csv``: :func:`~.model_ik.paired_statistics`' rows with a
        ``quantity`` column first: "position (mm)" (each pose's distance from the measured
        midpoint), "tip angle (deg)", "IK lengths (%)".
    """
    frames = []
    for quantity, first, second, labels in (
            ("position (mm)", ["terms_position_mm"], ["geometry_position_mm"], ("terms", "geometry")),
            ("tip angle (deg)", ["terms_dbeta_deg"], ["geometry_dbeta_deg"], ("terms", "geometry")),
            ("IK lengths (%)", ["terms_a_pct", "terms_b_pct"], ["simplified_a_pct", "simplified_b_pct"],
             ("terms", "simplified"))):
        table = paired_statistics(held_out[first].to_numpy(float), held_out[second].to_numpy(float),
                                  labels=(MODELS[labels[0]], MODELS[labels[1]]))
        table.insert(0, "quantity", quantity)
        frames.append(table)
    return pd.concat(frames, ignore_index=True)


def _screen_table(result, poses, L_d):
    """:func:`~.boundary_terms.screen` at the chosen fit, values as text at four significant digits."""
    table = screen(result, poses, L_d=L_d)
    bounds = np.where(np.abs(table["value"] - table["low"]) < np.abs(table["value"] - table["high"]),
                      table["low"], table["high"])
    table["value"] = [("" if np.isnan(v) else f"{b:.4g} (on its bound)" if at else f"{v:.4g}")
                      for v, b, at in zip(table["value"], bounds, table["on_bound"])]
    table["clustered_se"] = [("" if np.isnan(v) else f"{v:.4g}") for v in table["clustered_se"]]
    table["unit"] = [BOUNDARY_UNITS.get(term, "") for term in table["term"]]
    return table


@dataclass(frozen=True)
class ModelTermsStudy:
    """Notebook 10's results (:func:`model_terms_study`).

    Attributes
    ----------
    candidates : pandas.DataFrame
        :func:`~.selection.candidate_fits` of :data:`TERM_CANDIDATES` on all poses (in-sample;
        ``figures/model_terms_candidates.csv``), with ``chosen``.
    chosen : tuple of str
        The rule's choice on all poses.
    fits : dict
        "idealised" (None), "geometry", "terms" -> the rule's chosen CalibrationResult on all poses.
    nested : dict
        "geometry", "terms" -> :func:`~.selection.nested_leave_one_out` (objective "pose").
    sensitivity, pairs, singular : pandas.DataFrame
        :func:`sensitivity_tables` at the terms' chosen fit.
    held_out, summary, paired : pandas.DataFrame
        :func:`held_out_table`, :func:`summary_table`, :func:`paired_table`.
    screen : pandas.DataFrame
        The boundary screen at the chosen fit (``figures/model_terms_screen.csv``).
    """

    candidates: pd.DataFrame
    chosen: tuple
    fits: dict
    nested: dict
    sensitivity: pd.DataFrame
    pairs: pd.DataFrame
    singular: pd.DataFrame
    held_out: pd.DataFrame
    summary: pd.DataFrame
    paired: pd.DataFrame
    screen: pd.DataFrame


def model_terms_study(poses, *, L_d):
    """Every step of the module's docstring on the given poses (Table 1 in notebook 10)."""
    found, chosen, fits, nested = {}, {}, {"idealised": None}, {}
    for key, candidates in (("geometry", CANDIDATES), ("terms", TERM_CANDIDATES)):
        found[key], all_fits = candidate_fits(poses, L_d=L_d, objective="pose", candidates=candidates)
        chosen[key] = select_fit(found[key])
        fits[key] = all_fits["+".join(chosen[key])] if chosen[key] else None
        nested[key] = nested_leave_one_out(poses, L_d=L_d, objective="pose", candidates=candidates, starts=all_fits)
    if fits["terms"] is None:
        raise ValueError("no candidate of TERM_CANDIDATES is admissible on these poses: nothing to study")
    _, error_a, error_b = leave_one_out_errors(poses, L_d=L_d)
    held_out = held_out_table(poses, nested, np.column_stack([error_a, error_b]), fits["terms"], L_d=L_d)
    tables = sensitivity_tables(fits["terms"], poses, L_d=L_d)
    candidates = found["terms"].assign(chosen=found["terms"]["parameters"] == "+".join(chosen["terms"]))
    return ModelTermsStudy(candidates=candidates, chosen=chosen["terms"], fits=fits, nested=nested,
                           sensitivity=tables["terms"], pairs=tables["pairs"], singular=tables["singular"],
                           held_out=held_out, summary=summary_table(poses, held_out, fits, L_d=L_d),
                           paired=paired_table(held_out), screen=_screen_table(fits["terms"], poses, L_d))


def _met(value, target, strict=False):
    return "met" if (value < target if strict else value <= target) else "not met"


def reading(study, *, L_d):
    """The study's conclusions as sentences, each formatted from the numbers that decide it.

    Returns
    -------
    list of str
        The choice; held-out position, tip angle and the IK against their targets and the
        paired comparisons; what the poses can tell (rank, mimicked terms, inseparable pairs);
        the boundary screen; what is left (the residuals against the tracker's floor).
    """
    summary = study.summary.set_index("model")
    geometry, terms, simplified = (summary.loc[MODELS[key]] for key in ("geometry", "terms", "simplified"))
    paired = study.paired.set_index(["quantity", "statistic"])
    floor_position, floor_beta = noise_floor(L_d)
    folds = study.nested["terms"].folds["chosen"].value_counts()
    lines = [f"Chosen on all {len(study.held_out)} poses: {'+'.join(study.chosen)}; without each pose in turn: "
             + ", ".join(f"{name} in {k} of {len(study.held_out)} folds" for name, k in folds.items()) + "."]

    def compared(quantity, unit, digits):
        rms = paired.loc[(quantity, "rms difference")]
        wins = paired.loc[(quantity, "poses where the first is better")]
        verdict = rms.verdict.replace("for the first", "with the terms")
        return (f"rms difference {rms.estimate:+.{digits}f} {unit}, 95 % bootstrap interval {rms.low:+.{digits}f} to "
                f"{rms.high:+.{digits}f}: {verdict}; better on {wins.estimate:.0f} of {wins.poses:.0f} poses")

    lines.append(f"Held-out position rms: {geometry.position_rms_mm:.2f} mm with the geometry's candidates, "
                 f"{terms.position_rms_mm:.2f} mm with the terms' ({compared('position (mm)', 'mm', 2)}); this "
                 f"benchmark's target {TARGETS['position_rms_mm']:.1f} mm: "
                 f"{_met(terms.position_rms_mm, TARGETS['position_rms_mm'])}; "
                 f"the tracker's floor {floor_position:.2f} mm.")
    lines.append(f"Held-out tip-angle rms: {geometry.beta_rms_deg:.2f} deg, {terms.beta_rms_deg:.2f} deg with the terms "
                 f"({compared('tip angle (deg)', 'deg', 2)}); target {TARGETS['beta_rms_deg']:.1f} deg: "
                 f"{_met(terms.beta_rms_deg, TARGETS['beta_rms_deg'])}; the tracker's floor {floor_beta:.2f} deg.")
    ik_met = _met(terms.ik_max_pct, TARGETS["ik_max_pct"], strict=True)
    lines.append(f"Exact IK with each fold's model: max {terms.ik_max_pct:.2f} %, rms {terms.ik_rms_pct:.3f} %, against "
                 f"the simplified IK's {simplified.ik_max_pct:.2f} %, {simplified.ik_rms_pct:.3f} % "
                 f"({compared('IK lengths (%)', 'points', 3)}); target max below {TARGETS['ik_max_pct']:.0f} %: {ik_met}; "
                 f"rms below the simplified IK's: {_met(terms.ik_rms_pct, simplified.ik_rms_pct, strict=True)}. Per "
                 f"solve, cold from the closed form at the measured poses, the exact IK takes "
                 f"{terms.ik_iterations_median:.0f} iterations (median; max {terms.ik_iterations_max:.0f}) with the "
                 f"terms, {geometry.ik_iterations_median:.0f} (max {geometry.ik_iterations_max:.0f}) with the geometry "
                 f"alone.")
    sensitivity = study.sensitivity
    singular = study.singular
    ranks = {label: (int(np.sum(group["relative"] > _RANK_TOL)), len(group))
             for label, group in singular.groupby("terms", sort=False)}
    mimicked = sensitivity[sensitivity["unique_effect_mm"] < _MIMICKED_MM]
    below = sensitivity[(sensitivity["unique_effect_mm"] >= _MIMICKED_MM)
                        & (sensitivity["unique_effect_mm"] <= floor_position)]
    pairs = study.pairs[~study.pairs["separable"]]
    strongest = pairs["correlation"].abs().round(6).sort_values(ascending=False, kind="stable").index
    lines.append(f"What the poses can tell, each term over its plausible range: the sensitivities have rank "
                 + " and ".join(f"{r} of {k} ({label})" for label, (r, k) in ranks.items())
                 + "; mimicked exactly by (the other of) the calibration's parameters: "
                 + (", ".join(mimicked["term"]) or "none")
                 + "; an effect of their own no larger than the tracker's floor: "
                 + (", ".join(f"{r.term} ({r.unique_effect_mm:.2f} mm)" for r in below.itertuples()) or "none")
                 + f"; {len(pairs)} of {len(study.pairs)} pairs correlate by {MAX_CORRELATION} or more, e.g. "
                 + ", ".join(f"{r.first} and {r.second} ({r.correlation:+.2f})"
                             for r in pairs.reindex(strongest).head(3).itertuples()) + ".")
    screen_rows = study.screen[study.screen["bounds"] != ""]
    base = study.screen.iloc[0]
    best = screen_rows.loc[screen_rows["beta_rms_deg"].idxmin()]
    inside = screen_rows[(screen_rows["group"] == best.group) & (screen_rows["bounds"] == "plausible range")]
    values = screen_rows[(screen_rows["group"] == best.group) & (screen_rows["bounds"] == best.bounds)]
    within = "" if inside.empty else (f"; within its plausible range ({', '.join(inside['value'])}) "
                                      f"{inside['position_rms_mm'].iloc[0]:.2f} mm and {inside['beta_rms_deg'].iloc[0]:.2f} deg")
    lines.append(f"Boundary terms added to the chosen fit (in-sample, every pose used): from {base.position_rms_mm:.2f} mm "
                 f"and {base.beta_rms_deg:.2f} deg, the largest gain in tip angle is the {best.group}, fitted "
                 f"{best.bounds} ({', '.join(f'{r.term} {r.value} {r.unit}' for r in values.itertuples())}): "
                 f"{best.position_rms_mm:.2f} mm and {best.beta_rms_deg:.2f} deg{within}.")
    held = study.held_out
    over = int(np.sum(held["terms_position_mm"] > floor_position))
    worst = held.loc[held["terms_position_mm"].idxmax()]
    slope, intercept = np.polyfit(held["beta_deg"], held["terms_dbeta_deg"], 1)
    trend = np.corrcoef(held["beta_deg"], held["terms_dbeta_deg"])[0, 1]
    lines.append(f"What is left: the held-out position error exceeds the tracker's floor at {over} of {len(held)} poses "
                 f"(largest {worst.terms_position_mm:.2f} mm at L_a = {worst.L_a:.0f}, L_b = {worst.L_b:.0f} mm); along "
                 f"each series it stays correlated (lag-1 {terms.series_correlation:.2f}, with the geometry alone "
                 f"{geometry.series_correlation:.2f}); the tip-angle error falls with the bend, "
                 f"{10 * slope:+.2f} deg per 10 deg of measured beta (correlation {trend:+.2f}; "
                 f"{intercept + slope * held['beta_deg'].min():+.2f} deg at {held['beta_deg'].min():.0f} deg, "
                 f"{intercept + slope * held['beta_deg'].max():+.2f} deg at {held['beta_deg'].max():.0f} deg): a "
                 f"systematic part that no candidate fitted here explains.")
    return lines


#: Correlations this close count as a tie (the curvatures at rest have one sensitivity: their ties are exact).
_TIE = 1e-9
#: Singular values above this fraction of the largest count in the rank; unique effects below this (mm) are zero.
_RANK_TOL, _MIMICKED_MM = 1e-9, 1e-3
