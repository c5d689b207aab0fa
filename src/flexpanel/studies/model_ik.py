"""The model-based inverse kinematics on the paper's own data (notebook 09), against the simplified IK.

The paper trades accuracy for speed: its closed form (Eqs 18-22) instead of inverting a
mechanics model, which it calls too slow for real time. Here the equilibrium model is
calibrated on the measured poses (:func:`flexpanel.calibrate`) and inverted exactly
(:func:`flexpanel.inverse_kinematics_numerical`), and every method predicts each Table 1
pose's lengths from its measured (x_M, z_M, beta) with parameters fitted *without* that
pose (leave-one-out), the honest measure of an IK calibrated once and used on poses it
was not fitted to.

Which geometry parameters to fit is decided by this project's criterion, computed
(:func:`candidate_fits`, :func:`select_fit`): a set of parameters is identifiable when
every pair of them correlates by less than :data:`MAX_CORRELATION`, each has a relative
standard error below :data:`MAX_RELATIVE_SE` and none sits on its bound; among the
identifiable sets, the smallest whose leave-one-out error is within 5 % of the best
(:data:`PARSIMONY`) is chosen: fewer parameters unless more clearly predict better.
A calibration on the poses is scored by its leave-one-out pose error, one for the IK by
the leave-one-out length error of the model's exact IK.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from ..backbone.ik import inverse_kinematics, leave_one_out_errors
from ..data import pose_arrays
from ..equilibrium.calibration import calibrate, ik_length_errors, pose_error_summary, pose_errors
from ..equilibrium.numerical_ik import inverse_kinematics_numerical
from ..formatting import on_bound

__all__ = ["CANDIDATES", "MAX_CORRELATION", "MAX_RELATIVE_SE", "BOUND_TOLERANCE", "PARSIMONY", "candidate_fits", "select_fit", "loo_model_ik",
           "fit_k_beta", "closed_form_k_beta", "ik_comparison", "METHODS", "calibration_table", "candidate_table",
           "OBJECTIVE_LABELS", "STAGES", "loo_refits", "model_ik_study", "ModelIKStudy", "reading"]

#: The parameter sets tried: each parameter alone and the pairs a reader might expect.
CANDIDATES = (("platform_width",), ("base_clamp",), ("platform_clamp",), ("stiffness_ratio",),
              ("base_clamp", "platform_width"), ("base_clamp", "stiffness_ratio"),
              ("platform_width", "stiffness_ratio"))
#: This project's criteria for a set of parameters the poses can identify.
MAX_CORRELATION = 0.9
MAX_RELATIVE_SE = 0.5
#: A fitted parameter this close to its bound (mm, or for the ratio dimensionless) is on it: printed as the
#: bound (:func:`flexpanel.formatting.on_bound`), not as where the fit stopped, and not identifiable.
BOUND_TOLERANCE = 1e-6
#: Parsimony: the smallest identifiable set whose leave-one-out rms is within this factor of the best one's.
PARSIMONY = 1.05
#: The methods of :func:`ik_comparison`, in order (row labels of ``figures/ik_model_vs_simplified.csv``).
METHODS = {
    "simplified": "simplified IK (Eqs 18-22), k leave-one-out",
    "corrected": "closed form with k(beta) = k0 + k2 beta^2, leave-one-out",
    "idealised": "exact IK, idealised model (no parameter fitted)",
    "pose_fit": "exact IK, model calibrated on the poses, leave-one-out",
    "ik_fit": "exact IK, model calibrated for the IK, leave-one-out",
}


#: Row labels of the calibration tables, per objective of :func:`flexpanel.calibrate`.
OBJECTIVE_LABELS = {"pose": "calibrated on the poses", "ik_lengths": "calibrated for the IK"}
#: The stages of :func:`calibration_table`: the idealised robot, the fit to all poses, each pose left out.
STAGES = ("before", "after", "leave-one-out")


def loo_model_ik(poses, fit, *, L_d, objective, start=None):
    """Percent length errors of the model's exact IK for each pose, the geometry fitted to the other poses.

    Returns
    -------
    (errors, parameters) : (ndarray, shape (n, 2), list of dict)
    """
    errors, parameters = np.empty((len(poses), 2)), []
    for i in range(len(poses)):
        others = calibrate(poses.drop(index=poses.index[i]), L_d=L_d, fit=fit, objective=objective,
                           leave_one_out=False, start=start)
        parameters.append({name: float(others.parameters[name]) for name in fit})
        errors[i] = ik_length_errors(poses.iloc[[i]], others.geometry, L_d=L_d)[0]
    return errors, parameters


def _score(errors):
    return float(np.max(np.abs(errors))), float(np.sqrt(np.mean(errors**2)))


def _pose_score(errors, weight):
    """Largest and rms weighted pose error, sqrt(dx^2 + dz^2 + (w dbeta)^2), mm."""
    size = np.sqrt(errors["dx_mm"] ** 2 + errors["dz_mm"] ** 2 + (weight * np.radians(errors["dbeta_deg"])) ** 2)
    return float(size.max()), float(np.sqrt(np.mean(size**2)))


def candidate_fits(poses, *, L_d, objective="ik_lengths", candidates=CANDIDATES, details=False):
    """Each candidate set of parameters fitted to all poses, its identifiability, and (if identifiable) its LOO error.

    Parameters
    ----------
    details : bool
        Also return, per identifiable candidate, what :func:`loo_refits` gives for it
        (the leave-one-out refits are the ones its score comes from).

    Returns
    -------
    pandas.DataFrame, or (pandas.DataFrame, dict) with ``details``
        One row per candidate (``parameters``, names joined by "+"): ``values`` and
        ``standard_errors`` (text), ``max_correlation``, ``max_relative_se``,
        ``at_bound`` (a parameter on its bound), ``identifiable`` (this project's
        criterion), and the objective's error: ``fit_max``, ``fit_rms`` (all poses
        fitted) and, for identifiable sets, ``loo_max``, ``loo_rms`` (leave-one-out), in
        mm of weighted pose error (objective "pose") or in percent of length (objective
        "ik_lengths"), as ``unit`` says. ``details``: "+"-joined names -> (all-pose
        result, leave-one-out IK errors, refits' parameters).
    """
    rows, kept = [], {}
    for fit in candidates:
        result = calibrate(poses, L_d=L_d, fit=fit, objective=objective, leave_one_out=False)
        values = np.array([result.parameters[name] for name in fit], dtype=float)
        errors = np.array([result.standard_errors[name] for name in fit])
        correlation = result.correlation.to_numpy()
        off_diagonal = np.abs(correlation[~np.eye(len(fit), dtype=bool)]) if len(fit) > 1 else np.zeros(1)
        lower = np.array([1e-3 if name == "stiffness_ratio" else 0.0 for name in fit])
        at_bound = bool(np.any(values - lower <= BOUND_TOLERANCE))
        with np.errstate(all="ignore"):
            relative = np.where(values - lower > BOUND_TOLERANCE, errors / np.abs(values), np.inf)
        identifiable = (off_diagonal.max() < MAX_CORRELATION) and (relative.max() < MAX_RELATIVE_SE) and not at_bound
        row = {"parameters": "+".join(fit),
               "values": ", ".join(on_bound(v, low, tolerance=BOUND_TOLERANCE) for v, low in zip(values, lower)),
               "standard_errors": ", ".join(f"{e:.2g}" for e in errors),
               "max_correlation": float(off_diagonal.max()), "max_relative_se": float(relative.max()),
               "at_bound": at_bound, "identifiable": bool(identifiable),
               "unit": "mm" if objective == "pose" else "%"}
        if objective == "pose":
            row["fit_max"], row["fit_rms"] = _pose_score(result.residuals, L_d / 2)
        else:
            row["fit_max"], row["fit_rms"] = _score(ik_length_errors(poses, result.geometry, L_d=L_d))
        row["loo_max"] = row["loo_rms"] = np.nan
        if identifiable:
            start = {name: result.parameters[name] for name in fit}
            if objective == "pose":
                loo = calibrate(poses, L_d=L_d, fit=fit, objective="pose", start=start).loo
                row["loo_max"], row["loo_rms"] = _pose_score(loo, L_d / 2)
                if details:
                    refits = [{name: float(loo.loc[i, name]) for name in fit} for i in loo.index]
                    ik_errors = np.concatenate([ik_length_errors(poses.iloc[[i]], replace(result.geometry, **refit),
                                                                 L_d=L_d) for i, refit in enumerate(refits)])
                    kept[row["parameters"]] = (result, ik_errors, refits)
            else:
                ik_errors, refits = loo_model_ik(poses, fit, L_d=L_d, objective=objective, start=start)
                row["loo_max"], row["loo_rms"] = _score(ik_errors)
                kept[row["parameters"]] = (result, ik_errors, refits)
        rows.append(row)
    return (pd.DataFrame(rows), kept) if details else pd.DataFrame(rows)


def select_fit(candidates):
    """The smallest identifiable candidate whose leave-one-out rms is within :data:`PARSIMONY` of the best.

    Returns
    -------
    tuple of str

    Raises
    ------
    ValueError
        If no candidate is identifiable.
    """
    identifiable = candidates[candidates["identifiable"]]
    if identifiable.empty:
        raise ValueError("no candidate set of parameters is identifiable by this project's criterion")
    good = identifiable[identifiable["loo_rms"] <= PARSIMONY * identifiable["loo_rms"].min()]
    size = good["parameters"].str.count(r"\+")
    chosen = good[size == size.min()].sort_values("loo_rms").iloc[0]
    return tuple(chosen["parameters"].split("+"))


def fit_k_beta(delta_L, beta):
    """(k0, k2) of L_a - L_b = (k0 + k2 beta^2) beta by least squares: Eq 20 with the growth of k that the model shows.

    >>> k0, k2 = fit_k_beta([50.0, 100.0, 150.0], [0.2381, 0.4755, 0.7104])
    >>> print(f"{k0:.1f} {k2:.1f}")
    209.7 2.8
    """
    delta_L, beta = np.asarray(delta_L, float), np.asarray(beta, float)
    design = np.column_stack([beta, beta**3])
    k0, k2 = np.linalg.lstsq(design, delta_L, rcond=None)[0]
    return float(k0), float(k2)


def closed_form_k_beta(x_M, z_M, beta, *, k0, k2, L_d):
    """Eqs 18-22 with k(beta) = k0 + k2 beta^2 in Eq 20: the simplified IK plus one cubic term.

    L_a - L_b = (k0 + k2 beta^2) beta, so the lengths are those of
    :func:`flexpanel.inverse_kinematics` with k = k0, moved apart by k2 beta^3 / 2 each
    (its fast path for Python floats is kept: a few float operations more).

    >>> a, b = closed_form_k_beta(174.06, -120.79, 0.2335, k0=209.7, k2=2.8, L_d=210.0)
    >>> print(f"{a:.2f} {b:.2f}")
    199.51 150.51
    """
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=k0, L_d=L_d)  # Eqs 18-22 with k0; raises on bad input
    cubic = k2 * beta**3 / 2  # the rest of Eq 20 with k(beta), halved
    return L_a + cubic, L_b - cubic


def loo_refits(poses, *, L_d, pose_fit, ik_fit):
    """Both chosen calibrations on all poses and refitted without each pose, with the exact IK's errors.

    Returns
    -------
    dict
        Objective ("pose", "ik_lengths") -> (all-pose :class:`~flexpanel.CalibrationResult`
        (no leave-one-out inside), errors (n, 2) of the exact IK leave-one-out, list of
        the refits' parameters), each refit started from the all-pose fit.
    """
    refits = {}
    for objective, fit in (("pose", pose_fit), ("ik_lengths", ik_fit)):
        result = calibrate(poses, L_d=L_d, fit=fit, objective=objective, leave_one_out=False)
        errors, parameters = loo_model_ik(poses, fit, L_d=L_d, objective=objective,
                                          start={name: result.parameters[name] for name in fit})
        refits[objective] = (result, errors, parameters)
    return refits


def ik_comparison(poses, *, L_d, pose_fit, ik_fit, refits=None):
    """Every method's percent errors of L_a and L_b on the measured poses, each fitted without the predicted pose.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    pose_fit, ik_fit : tuple of str
        The parameters of the model calibrated on the poses and of the model calibrated
        for the IK (from :func:`select_fit`).
    refits : dict, optional
        :func:`loo_refits` for these fits, if already computed.

    Returns
    -------
    (per_pose, summary) : (pandas.DataFrame, pandas.DataFrame)
        ``per_pose``: ``L_a``, ``L_b`` and, for each method key of :data:`METHODS`,
        ``<key>_a_pct`` and ``<key>_b_pct``. ``summary`` (``figures/ik_model_vs_simplified.csv``):
        one row per method (``method``, labelled by :data:`METHODS`), ``parameters``
        (what each fit determined), ``max_abs_error_pct``, ``rms_error_pct`` over the 30
        lengths, and ``worst`` (the pose and panel of the largest error).
    """
    p = pose_arrays(poses)
    delta_L = p.L_a - p.L_b
    errors = {}
    k_loo, error_a, error_b = leave_one_out_errors(poses, L_d=L_d)
    errors["simplified"] = np.column_stack([error_a, error_b])
    corrected = np.empty((len(poses), 2))
    for i in range(len(poses)):
        keep = np.arange(len(poses)) != i
        k0, k2 = fit_k_beta(delta_L[keep], p.beta[keep])
        a, b = closed_form_k_beta(p.x_M[i], p.z_M[i], p.beta[i], k0=k0, k2=k2, L_d=L_d)
        corrected[i] = 100 * (a - p.L_a[i]) / p.L_a[i], 100 * (b - p.L_b[i]) / p.L_b[i]
    errors["corrected"] = corrected
    ideal = inverse_kinematics_numerical(p.x_M, p.z_M, p.beta, L_d=L_d)
    errors["idealised"] = np.column_stack([100 * (ideal.L_a - p.L_a) / p.L_a, 100 * (ideal.L_b - p.L_b) / p.L_b])
    refits = refits or loo_refits(poses, L_d=L_d, pose_fit=pose_fit, ik_fit=ik_fit)
    _, errors["pose_fit"], pose_parameters = refits["pose"]
    _, errors["ik_fit"], ik_parameters = refits["ik_lengths"]
    per_pose = pd.DataFrame({"L_a": p.L_a, "L_b": p.L_b})
    for key, values in errors.items():
        per_pose[f"{key}_a_pct"], per_pose[f"{key}_b_pct"] = values[:, 0], values[:, 1]

    def spread(parameters, names):
        return "; ".join(f"{name} {min(q[name] for q in parameters):.4g} to {max(q[name] for q in parameters):.4g}"
                         for name in names)

    described = {"simplified": f"k {k_loo.min():.2f} to {k_loo.max():.2f} mm/rad", "corrected": "k0, k2 per pose",
                 "idealised": "none", "pose_fit": spread(pose_parameters, pose_fit),
                 "ik_fit": spread(ik_parameters, ik_fit)}
    rows = []
    for key, values in errors.items():
        worst = np.unravel_index(np.argmax(np.abs(values)), values.shape)
        rows.append({"method": METHODS[key], "parameters": described[key],
                     "max_abs_error_pct": float(np.max(np.abs(values))),
                     "rms_error_pct": float(np.sqrt(np.mean(values**2))),
                     "worst": f"{'L_a' if worst[1] == 0 else 'L_b'} at L_a = {p.L_a[worst[0]]:.0f}, "
                              f"L_b = {p.L_b[worst[0]]:.0f} mm"})
    return per_pose, pd.DataFrame(rows)


def candidate_table(candidates):
    """Both objectives' candidate fits in one table (``figures/calibration_candidates.csv``).

    Parameters
    ----------
    candidates : dict
        Objective ("pose", "ik_lengths") -> :func:`candidate_fits` for it.

    Returns
    -------
    pandas.DataFrame
        The candidates' rows with an ``objective`` column (:data:`OBJECTIVE_LABELS`) first
        and ``chosen`` (the set :func:`select_fit` picks) last.
    """
    frames = []
    for objective, frame in candidates.items():
        chosen = "+".join(select_fit(frame))
        frames.append(pd.concat([pd.DataFrame({"objective": OBJECTIVE_LABELS[objective]}, index=frame.index),
                                 frame.assign(chosen=frame["parameters"] == chosen)], axis=1))
    return pd.concat(frames, ignore_index=True)


def calibration_table(poses, *, L_d, pose_fit, ik_fit, refits=None):
    """The chosen calibrations' parameters and the model's pose errors before, after and leave-one-out.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    pose_fit, ik_fit : tuple of str
        The parameter sets chosen for each objective (:func:`select_fit`).
    refits : dict, optional
        :func:`loo_refits` for these fits, if already computed.

    Returns
    -------
    pandas.DataFrame
        ``figures/calibration.csv``: one row per objective (:data:`OBJECTIVE_LABELS`) and
        stage (:data:`STAGES`): ``parameters`` (fitted values with their standard errors,
        text), ``position_rms_mm``, ``position_max_mm``, ``beta_rms_deg``,
        ``beta_max_deg``: the forward model at the commanded lengths against the measured
        pose ("before" is the idealised robot, the same for both).
    """
    refits = refits or loo_refits(poses, L_d=L_d, pose_fit=pose_fit, ik_fit=ik_fit)
    rows = []
    for objective, fit in (("pose", pose_fit), ("ik_lengths", ik_fit)):
        result, _, parameters = refits[objective]
        # Leave-one-out: each pose by the forward model with the geometry fitted to the other poses.
        predicted = np.concatenate([pose_errors(poses.iloc[[i]], replace(result.geometry, **refit), L_d=L_d)[0]
                                    for i, refit in enumerate(parameters)])
        summary = pd.concat([result.summary, pose_error_summary({"leave-one-out": predicted})])
        described = ", ".join(f"{name} {result.parameters[name]:.4g} +- {result.standard_errors[name]:.2g}"
                              for name in fit)
        for stage in STAGES:
            rows.append({"objective": OBJECTIVE_LABELS[objective], "stage": stage,
                         "parameters": "none (idealised robot)" if stage == "before" else described,
                         **summary.loc[stage].to_dict()})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class ModelIKStudy:
    """Notebook 09's results (:func:`model_ik_study`).

    Attributes
    ----------
    candidates : dict
        Objective -> :func:`candidate_fits`.
    fits : dict
        Objective -> the chosen parameter set (:func:`select_fit`).
    refits : dict
        :func:`loo_refits` for the chosen sets.
    per_pose, comparison : pandas.DataFrame
        :func:`ik_comparison` (``comparison`` is ``figures/ik_model_vs_simplified.csv``).
    calibration : pandas.DataFrame
        :func:`calibration_table` (``figures/calibration.csv``).
    candidate_table : pandas.DataFrame
        :func:`candidate_table` (``figures/calibration_candidates.csv``).
    """

    candidates: dict
    fits: dict
    refits: dict
    per_pose: pd.DataFrame
    comparison: pd.DataFrame
    calibration: pd.DataFrame
    candidate_table: pd.DataFrame


def model_ik_study(poses, *, L_d, candidates=CANDIDATES):
    """Choose, fit and compare: the candidates for both objectives, the chosen fits, their leave-one-out IK.

    >>> from flexpanel import PAPER_L_D, load_table1
    >>> study = model_ik_study(load_table1(), L_d=PAPER_L_D, candidates=(("platform_width",),))
    >>> study.fits
    {'pose': ('platform_width',), 'ik_lengths': ('platform_width',)}
    """
    found, fits, refits = {}, {}, {}
    for objective in OBJECTIVE_LABELS:
        found[objective], details = candidate_fits(poses, L_d=L_d, objective=objective, candidates=candidates,
                                                   details=True)
        fits[objective] = select_fit(found[objective])
        refits[objective] = details["+".join(fits[objective])]
    per_pose, comparison = ik_comparison(poses, L_d=L_d, pose_fit=fits["pose"], ik_fit=fits["ik_lengths"],
                                         refits=refits)
    calibration = calibration_table(poses, L_d=L_d, pose_fit=fits["pose"], ik_fit=fits["ik_lengths"], refits=refits)
    return ModelIKStudy(candidates=found, fits=fits, refits=refits, per_pose=per_pose, comparison=comparison,
                        calibration=calibration, candidate_table=candidate_table(found))


def reading(study):
    """The comparison's conclusions as sentences, each formatted from the numbers that decide it.

    Parameters
    ----------
    study : ModelIKStudy

    Returns
    -------
    list of str
        The idealised exact IK against the others; the pose calibration's position gain and
        its IK; the IK calibration against the simplified IK (and 1 %); the corrected closed
        form against the simplified IK; how many identifiable candidates come close to the
        chosen one (what fifteen poses cannot decide).
    """
    summary = study.comparison.set_index("method")
    worst = {key: float(summary.loc[label, "max_abs_error_pct"]) for key, label in METHODS.items()}
    simplified = worst["simplified"]
    calibration = study.calibration.set_index(["objective", "stage"])

    def versus(key):
        relation = "below" if worst[key] < simplified else "not below"
        return f"max {worst[key]:.2f} %, {relation} the simplified IK's {simplified:.2f} %"

    ranked = sorted(worst, key=worst.get)
    place = {0: "the smallest", len(ranked) - 1: "the largest"}.get(ranked.index("idealised"),
                                                                   f"number {ranked.index('idealised') + 1}")
    before = calibration.loc[(OBJECTIVE_LABELS["pose"], "before")]
    pose_loo = calibration.loc[(OBJECTIVE_LABELS["pose"], "leave-one-out")]
    lines = [
        f"Exact IK on the idealised robot: {versus('idealised')}, {place} of the {len(ranked)} methods; the "
        f"idealised model misses the measured positions by {before['position_rms_mm']:.2f} mm rms.",
        f"Calibrated on the poses ({' + '.join(study.fits['pose'])}): the model's position rms goes from "
        f"{before['position_rms_mm']:.2f} to {pose_loo['position_rms_mm']:.2f} mm (leave-one-out), and its exact IK "
        f"has {versus('pose_fit')}.",
        f"Calibrated for the IK ({' + '.join(study.fits['ik_lengths'])}): {versus('ik_fit')}; "
        f"{'under' if worst['ik_fit'] < 1 else 'not under'} 1 %.",
        f"Closed form with k(beta): {versus('corrected')} (a change of {worst['corrected'] - simplified:+.2f} "
        f"percentage points).",
    ]
    for objective, frame in study.candidates.items():
        good = frame[frame["identifiable"]]
        close = good[good["loo_rms"] <= 1.2 * good["loo_rms"].min()]
        label = OBJECTIVE_LABELS[objective]
        lines.append(f"{label[0].upper() + label[1:]}: {len(good)} of {len(frame)} candidate sets are "
                     f"identifiable, {len(close)} within 20 % of the best leave-one-out rms "
                     f"({', '.join(close['parameters'])}).")
    return lines
