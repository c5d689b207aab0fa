"""The exact model with effective geometry parameters, calibrated on Table 1 and inverted (notebook 09), against the simplified IK.

The paper trades accuracy for speed: its closed form (Eqs 18-22) instead of inverting a
mechanics model, which it calls too slow for real time. Here the equilibrium model is
given geometry parameters (platform width, clamps, stiffness ratio), some of them
calibrated on the measured poses (:func:`flexpanel.calibrate`), and inverted exactly
(:func:`flexpanel.inverse_kinematics_numerical`). The model misses the measured poses
whatever its geometry (three measured numbers per pose against two inputs), so the fitted
values are effective parameters of a misspecified model, not the robot's dimensions, and
the two objectives (the poses, or the IK's lengths) choose differently.

Every method predicts each Table 1 pose's lengths from its measured (x_M, z_M, beta) with
everything it fits determined *without* that pose. For the calibrated models that
includes the choice of which parameters to fit: the rule of :mod:`.selection` is run on the
other fourteen poses in every fold (a nested leave-one-out). The exact IK calibrated for
the IK is then compared with the simplified IK pose by pose (:func:`paired_comparison`):
differences per pose, a bootstrap over the poses, and the count of poses each predicts
better, so that a difference is only called one where fifteen poses resolve it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..backbone.ik import closed_form_k_beta, leave_one_out_errors
from ..backbone.k import fit_k_beta
from ..data import pose_arrays
from ..equilibrium.calibration import calibrate, pose_error_summary, pose_errors
from ..equilibrium.numerical_ik import inverse_kinematics_numerical
from .selection import CANDIDATES, candidate_fits, nested_leave_one_out, select_fit

__all__ = ["ik_comparison", "paired_comparison", "paired_statistics", "METHODS", "COMPARED",
           "VERDICTS", "calibration_table", "candidate_table", "fold_table", "OBJECTIVE_LABELS", "STAGES",
           "BOOTSTRAP_SAMPLES", "BOOTSTRAP_SEED", "CONFIDENCE", "model_ik_study", "ModelIKStudy", "reading"]

#: The methods of :func:`ik_comparison`, in order (row labels of ``figures/ik_model_vs_simplified.csv``).
METHODS = {
    "simplified": "simplified IK (Eqs 18-22), k leave-one-out",
    "corrected": "closed form with k(beta) = k0 + k2 beta^2, leave-one-out",
    "idealised": "exact IK, idealised model (no parameter fitted)",
    "pose_fit": "exact IK, model calibrated on the poses, nested leave-one-out",
    "ik_fit": "exact IK, model calibrated for the IK, nested leave-one-out",
}
#: The pair :func:`paired_comparison` compares by default: the exact IK calibrated for the IK, the simplified IK.
COMPARED = ("ik_fit", "simplified")
#: Row labels of the calibration tables, per objective of :func:`flexpanel.calibrate`.
OBJECTIVE_LABELS = {"pose": "calibrated on the poses", "ik_lengths": "calibrated for the IK"}
#: The stages of :func:`calibration_table`: the idealised robot, the fit to all poses, each pose left out (nested).
STAGES = ("before", "after", "leave-one-out")
#: The bootstrap of :func:`paired_comparison`: resamples of the poses, its seed, and the interval's coverage.
BOOTSTRAP_SAMPLES, BOOTSTRAP_SEED, CONFIDENCE = 10_000, 20230104, 0.95
#: What :func:`paired_comparison` can say about a difference (first method minus second).
VERDICTS = {"smaller": "smaller for the first", "larger": "larger for the first",
            "unresolved": "not resolved by these poses"}


def _percent(lengths, p):
    return np.column_stack([100 * (lengths[0] - p.L_a) / p.L_a, 100 * (lengths[1] - p.L_b) / p.L_b])


def ik_comparison(poses, *, L_d, nested):
    """Every method's percent errors of L_a and L_b on the measured poses, each fitted without the predicted pose.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    nested : dict
        Objective ("pose", "ik_lengths") -> :func:`flexpanel.studies.selection.nested_leave_one_out`.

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
    errors["idealised"] = _percent((ideal.L_a, ideal.L_b), p)
    errors["pose_fit"], errors["ik_fit"] = nested["pose"].ik_errors, nested["ik_lengths"].ik_errors
    per_pose = pd.DataFrame({"L_a": p.L_a, "L_b": p.L_b})
    for key, values in errors.items():
        per_pose[f"{key}_a_pct"], per_pose[f"{key}_b_pct"] = values[:, 0], values[:, 1]

    def choices(folds):
        counts = folds["chosen"].value_counts()
        return "chosen per fold: " + ", ".join(f"{name} ({n} of {len(folds)})" for name, n in counts.items())

    described = {"simplified": f"k {k_loo.min():.2f} to {k_loo.max():.2f} mm/rad", "corrected": "k0, k2 per pose",
                 "idealised": "none", "pose_fit": choices(nested["pose"].folds),
                 "ik_fit": choices(nested["ik_lengths"].folds)}
    rows = []
    for key, values in errors.items():
        worst = np.unravel_index(np.argmax(np.abs(values)), values.shape)
        rows.append({"method": METHODS[key], "parameters": described[key],
                     "max_abs_error_pct": float(np.max(np.abs(values))),
                     "rms_error_pct": float(np.sqrt(np.mean(values**2))),
                     "worst": f"{'L_a' if worst[1] == 0 else 'L_b'} at L_a = {p.L_a[worst[0]]:.0f}, "
                              f"L_b = {p.L_b[worst[0]]:.0f} mm"})
    return per_pose, pd.DataFrame(rows)


def paired_comparison(per_pose, methods=COMPARED, *, samples=BOOTSTRAP_SAMPLES, seed=BOOTSTRAP_SEED,
                      confidence=CONFIDENCE):
    """Two methods' errors compared pose by pose: the rms and max differences with bootstrap intervals, and who wins.

    The poses are resampled with replacement (both lengths of a pose together: the unit of
    the experiment is the pose), ``samples`` times from ``numpy.random.default_rng(seed)``;
    the interval is the percentile interval of the resampled differences.

    Parameters
    ----------
    per_pose : pandas.DataFrame
        :func:`ik_comparison`'s per-pose errors.
    methods : (str, str)
        Method keys of :data:`METHODS`: the first minus the second.

    Returns
    -------
    pandas.DataFrame
        ``figures/ik_paired_comparison.csv``: rows ``statistic`` = "rms difference" and
        "max difference" (percentage points, first minus second, over the 30 lengths) with
        ``estimate``, ``low``, ``high`` (the interval) and ``verdict`` (:data:`VERDICTS`:
        the interval below zero, above it, or around it); and "poses where the first is
        better" (by the rms of the pose's two errors) with ``estimate`` the count, out of
        ``poses``.
    """
    first, second = (per_pose[[f"{key}_a_pct", f"{key}_b_pct"]].to_numpy(float) for key in methods)
    return paired_statistics(first, second, labels=(METHODS[methods[0]], METHODS[methods[1]]), samples=samples,
                             seed=seed, confidence=confidence)


def paired_statistics(first, second, *, labels, samples=BOOTSTRAP_SAMPLES, seed=BOOTSTRAP_SEED,
                      confidence=CONFIDENCE):
    """Two methods' errors (n poses, m errors each) compared pose by pose, as :func:`paired_comparison` describes.

    Parameters
    ----------
    first, second : ndarray, shape (n, m)
        Each pose's errors under the two methods (rows are resampled together).
    labels : (str, str)
        The methods' names (columns ``first``, ``second``).

    Returns
    -------
    pandas.DataFrame
        Rows "rms difference", "max difference" (of |error|, first minus second, over all
        n m errors; unit of the errors) and "poses where the first is better" (by the rms of
        the pose's errors).

    >>> table = paired_statistics(np.array([[1.0], [1.0], [1.0]]), np.array([[2.0], [2.0], [2.0]]),
    ...                           labels=("a", "b"), samples=100)
    >>> table[["statistic", "estimate", "verdict"]].values.tolist()[0]
    ['rms difference', -1.0, 'smaller for the first']
    """
    first, second = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    n = first.shape[0]

    def statistics(rows):
        a, b = first[rows], second[rows]
        return (np.sqrt(np.mean(a**2)) - np.sqrt(np.mean(b**2)), np.max(np.abs(a)) - np.max(np.abs(b)))

    estimate = statistics(np.arange(n))
    draws = np.random.default_rng(seed).integers(0, n, size=(samples, n))
    resampled = np.array([statistics(rows) for rows in draws])
    tail = 100 * (1 - confidence) / 2
    low, high = np.percentile(resampled, [tail, 100 - tail], axis=0)
    rows = []
    for k, name in enumerate(("rms difference", "max difference")):
        verdict = "smaller" if high[k] < 0 else "larger" if low[k] > 0 else "unresolved"
        rows.append({"statistic": name, "first": labels[0], "second": labels[1],
                     "estimate": float(estimate[k]), "low": float(low[k]), "high": float(high[k]),
                     "poses": n, "verdict": VERDICTS[verdict]})
    wins = int(np.sum(np.sqrt(np.mean(first**2, axis=1)) < np.sqrt(np.mean(second**2, axis=1))))
    rows.append({"statistic": "poses where the first is better", "first": labels[0], "second": labels[1],
                 "estimate": float(wins), "low": np.nan, "high": np.nan, "poses": n, "verdict": ""})
    return pd.DataFrame(rows)


def candidate_table(candidates, chosen):
    """Both objectives' candidate fits to all poses in one table (``figures/calibration_candidates.csv``).

    Parameters
    ----------
    candidates : dict
        Objective -> :func:`flexpanel.studies.selection.candidate_fits`' table for it.
    chosen : dict
        Objective -> the set the rule chose on all poses.

    Returns
    -------
    pandas.DataFrame
        The candidates' rows with an ``objective`` column (:data:`OBJECTIVE_LABELS`) first and
        ``chosen`` last.
    """
    frames = []
    for objective, frame in candidates.items():
        frame = frame.assign(chosen=frame["parameters"] == "+".join(chosen[objective]))
        frame.insert(0, "objective", OBJECTIVE_LABELS[objective])
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def fold_table(nested):
    """Which parameters each fold of the nested leave-one-out chose, and their values (``figures/calibration_folds.csv``).

    Returns
    -------
    pandas.DataFrame
        Per objective (:data:`OBJECTIVE_LABELS`) and pose left out: ``fold``, ``L_a``,
        ``L_b``, ``chosen``, the four geometry values of the chosen fit, and
        ``chosen_without_ranges`` (the rule's choice without the plausible ranges).
    """
    columns = ["fold", "L_a", "L_b", "chosen", "platform_width", "base_clamp", "platform_clamp", "stiffness_ratio",
               "chosen_without_ranges"]
    return pd.concat([result.folds[columns].assign(objective=OBJECTIVE_LABELS[objective])[["objective", *columns]]
                      for objective, result in nested.items()], ignore_index=True)


def calibration_table(poses, *, L_d, fits, nested):
    """The chosen calibrations' parameters and the model's pose errors before, after and leave-one-out (nested).

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    fits : dict
        Objective -> the CalibrationResult the rule chose on all poses (None: nothing chosen).
    nested : dict
        Objective -> its nested leave-one-out.

    Returns
    -------
    pandas.DataFrame
        ``figures/calibration.csv``: one row per objective (:data:`OBJECTIVE_LABELS`) and
        stage (:data:`STAGES`): ``parameters`` (fitted values with their standard errors
        clustered by pose, text; for the leave-one-out the folds' choices),
        ``position_rms_mm``, ``position_max_mm``, ``beta_rms_deg``, ``beta_max_deg``: the
        forward model at the commanded lengths against the measured pose ("before" is the
        idealised robot, the same for both).
    """
    before, _ = pose_errors(poses, None, L_d=L_d)
    rows = []
    for objective, result in fits.items():
        after = before if result is None else pose_errors(poses, result.geometry, L_d=L_d)[0]
        summary = pose_error_summary({"before": before, "after": after, "leave-one-out": nested[objective].pose_errors})
        described = "none (no set admissible)" if result is None else ", ".join(
            f"{name} {result.parameters[name]:.4g} +- {result.clustered_errors[name]:.2g}" for name in result.fitted)
        folds = nested[objective].folds["chosen"].value_counts()
        texts = {"before": "none (idealised robot)", "after": described,
                 "leave-one-out": "chosen per fold: " + ", ".join(f"{k} ({v})" for k, v in folds.items())}
        for stage in STAGES:
            rows.append({"objective": OBJECTIVE_LABELS[objective], "stage": stage, "parameters": texts[stage],
                         **summary.loc[stage].to_dict()})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class ModelIKStudy:
    """Notebook 09's results (:func:`model_ik_study`).

    Attributes
    ----------
    candidates : dict
        Objective -> :func:`flexpanel.studies.selection.candidate_fits`' table on all poses.
    chosen : dict
        Objective -> the set the rule chose on all poses.
    fits : dict
        Objective -> the chosen set's CalibrationResult on all poses, with its leave-one-out
        (so with jackknife standard errors; None where nothing was chosen).
    nested : dict
        Objective -> :func:`flexpanel.studies.selection.nested_leave_one_out`.
    per_pose, comparison : pandas.DataFrame
        :func:`ik_comparison` (``comparison`` is ``figures/ik_model_vs_simplified.csv``).
    paired : pandas.DataFrame
        :func:`paired_comparison` (``figures/ik_paired_comparison.csv``).
    calibration, candidate_table, folds : pandas.DataFrame
        :func:`calibration_table`, :func:`candidate_table`, :func:`fold_table`
        (``figures/calibration.csv``, ``calibration_candidates.csv``, ``calibration_folds.csv``).
    """

    candidates: dict
    chosen: dict
    fits: dict
    nested: dict
    per_pose: pd.DataFrame
    comparison: pd.DataFrame
    paired: pd.DataFrame
    calibration: pd.DataFrame
    candidate_table: pd.DataFrame
    folds: pd.DataFrame


def model_ik_study(poses, *, L_d, candidates=CANDIDATES):
    """The rule on all poses (for the calibrated models shown), the nested leave-one-out, the comparisons.

    >>> from flexpanel import PAPER_L_D, load_table1
    >>> study = model_ik_study(load_table1().iloc[:6], L_d=PAPER_L_D, candidates=(("platform_width",),))
    >>> study.chosen, sorted(study.nested)
    ({'pose': ('platform_width',), 'ik_lengths': ('platform_width',)}, ['ik_lengths', 'pose'])
    """
    found, chosen, fits, nested = {}, {}, {}, {}
    for objective in OBJECTIVE_LABELS:
        found[objective], all_fits = candidate_fits(poses, L_d=L_d, objective=objective, candidates=candidates)
        chosen[objective] = select_fit(found[objective])
        if chosen[objective]:  # refitted with its leave-one-out, for the jackknife standard errors
            start = {name: all_fits["+".join(chosen[objective])].parameters[name] for name in chosen[objective]}
            fits[objective] = calibrate(poses, L_d=L_d, fit=chosen[objective], objective=objective, start=start)
        else:
            fits[objective] = None
        nested[objective] = nested_leave_one_out(poses, L_d=L_d, objective=objective, candidates=candidates,
                                                 starts=all_fits)
    per_pose, comparison = ik_comparison(poses, L_d=L_d, nested=nested)
    return ModelIKStudy(candidates=found, chosen=chosen, fits=fits, nested=nested, per_pose=per_pose,
                        comparison=comparison, paired=paired_comparison(per_pose),
                        calibration=calibration_table(poses, L_d=L_d, fits=fits, nested=nested),
                        candidate_table=candidate_table(found, chosen), folds=fold_table(nested))


def reading(study):
    """The comparison's conclusions as sentences, each formatted from the numbers that decide it.

    Returns
    -------
    list of str
        The idealised exact IK against the others; the pose calibration's position gain and
        the tip-angle price of the IK calibration; the nested choices; the IK calibration
        against the simplified IK, by the paired comparison; the corrected closed form;
        where the plausible ranges decided a fold.
    """
    summary = study.comparison.set_index("method")
    worst = {key: float(summary.loc[label, "max_abs_error_pct"]) for key, label in METHODS.items()}
    rms = {key: float(summary.loc[label, "rms_error_pct"]) for key, label in METHODS.items()}
    calibration = study.calibration.set_index(["objective", "stage"])
    pose_label, ik_label = OBJECTIVE_LABELS["pose"], OBJECTIVE_LABELS["ik_lengths"]
    before = calibration.loc[(pose_label, "before")]
    paired = study.paired.set_index("statistic")
    rms_row, max_row = paired.loc["rms difference"], paired.loc["max difference"]
    wins = int(paired.loc["poses where the first is better", "estimate"])
    n = int(paired.loc["poses where the first is better", "poses"])
    lines = [
        f"Exact IK on the idealised robot: max {worst['idealised']:.2f} %, rms {rms['idealised']:.2f} %; the idealised "
        f"model misses the measured positions by {before['position_rms_mm']:.2f} mm rms.",
        f"Calibrated on the poses: the model's position rms goes from {before['position_rms_mm']:.2f} to "
        f"{calibration.loc[(pose_label, 'leave-one-out'), 'position_rms_mm']:.2f} mm (nested leave-one-out); its "
        f"exact IK has max {worst['pose_fit']:.2f} %, rms {rms['pose_fit']:.2f} %.",
        f"Calibrated for the IK: the model's tip-angle error, rms over the poses at the commanded lengths, goes from "
        f"{before['beta_rms_deg']:.2f} to {calibration.loc[(ik_label, 'after'), 'beta_rms_deg']:.2f} deg: the fit buys "
        f"length accuracy with tip angle.",
    ]
    for objective, result in study.nested.items():
        counts = result.folds["chosen"].value_counts()
        lines.append(f"{OBJECTIVE_LABELS[objective][0].upper() + OBJECTIVE_LABELS[objective][1:]}: the rule chose "
                     + ", ".join(f"{name} in {k} of {len(result.folds)} folds" for name, k in counts.items()) + ".")
    lines.append(
        f"Exact IK calibrated for the IK against the simplified IK, pose by pose: max {worst['ik_fit']:.2f} % against "
        f"{worst['simplified']:.2f} %, rms {rms['ik_fit']:.3f} % against {rms['simplified']:.3f} %; the rms difference "
        f"{rms_row['estimate']:+.3f} points ({100 * CONFIDENCE:.0f} % bootstrap interval {rms_row['low']:+.3f} to "
        f"{rms_row['high']:+.3f}): {rms_row['verdict']}; the max difference {max_row['estimate']:+.2f} points "
        f"({max_row['low']:+.2f} to {max_row['high']:+.2f}): {max_row['verdict']}; better on {wins} of {n} poses.")
    lines.append(f"Closed form with k(beta): max {worst['corrected']:.2f} %, rms {rms['corrected']:.3f} % "
                 f"({worst['corrected'] - worst['simplified']:+.2f} points of max against the simplified IK).")
    for objective, result in study.nested.items():
        folds = result.folds
        decided = folds[folds["chosen"] != folds["chosen_without_ranges"]]
        if len(decided):
            without = np.r_[folds["error_a_pct_without_ranges"], folds["error_b_pct_without_ranges"]]
            alternatives = decided["chosen_without_ranges"].value_counts()
            where = ", ".join(f"({r.L_a:.0f}, {r.L_b:.0f})" for r in decided.head(3).itertuples())
            lines.append(
                f"{OBJECTIVE_LABELS[objective][0].upper() + OBJECTIVE_LABELS[objective][1:]}: the plausible ranges "
                f"decide {len(decided)} of {len(folds)} folds (" + ", ".join(
                    f"{name} without them in {k}" for name, k in alternatives.items())
                + f"; left out: {where}{' ...' if len(decided) > 3 else ''} mm); without the ranges its exact IK "
                f"has max {np.max(np.abs(without)):.2f} %, rms {np.sqrt(np.mean(without**2)):.3f} %.")
    return lines
