"""Which geometry parameters to fit, chosen by a stated rule, and scored by a leave-one-out that repeats the choice.

A calibration of the equilibrium model on fifteen poses must choose which of its geometry
parameters to fit. The choice is part of the method, so a held-out score must make it
again without the held-out pose: :func:`nested_leave_one_out` runs the whole rule below on
the other poses for every pose, and only then predicts the pose left out.

The rule, fixed before any score is looked at:

1. **Candidates**: a fixed list of parameter sets, :data:`CANDIDATES` (each parameter alone
   and the pairs a reader might expect).
2. **Fit** each candidate to the poses at hand (:func:`flexpanel.calibrate`, with the
   chosen objective).
3. **Admissible**: the fit succeeded (no parameter on a bound of the fit, a Jacobian of
   full rank); every pair of its parameters correlates by less than
   :data:`MAX_CORRELATION`; each parameter's standard error, clustered by pose, is below
   :data:`MAX_RELATIVE_SE` of its departure from its nominal value; and every fitted value
   lies in its plausible range (``data/geometry_ranges.csv``).
4. **Score**: the objective's error over the poses at hand, each pose predicted by the fit
   without it, to first order (:func:`flexpanel.equilibrium.calibration.linearised_leave_one_out`:
   one Gauss-Newton step from the fit, so that the rule costs one fit per candidate).
5. **Choose** the smallest admissible set whose score (rms) is within :data:`PARSIMONY` of
   the best admissible score, the lowest score among those; if no set is admissible, fit
   nothing (the idealised model).

Scores are in the objective's unit: mm of weighted pose error (sqrt(dx^2 + dz^2 + (w
dbeta)^2) per pose, w = L_d/2) for "pose", percent of length (over the lengths) for
"ik_lengths".
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..equilibrium.calibration import (calibrate, geometry_ranges, ik_length_errors,
                                       linearised_leave_one_out, pose_errors)
from ..equilibrium.geometry import IDEALISED
from ..equilibrium.terms import NO_TERMS
from ..formatting import on_bound

__all__ = ["CANDIDATES", "MAX_CORRELATION", "MAX_RELATIVE_SE", "PARSIMONY", "NOTHING", "candidate_fits",
           "select_fit", "nested_leave_one_out", "NestedLeaveOneOut", "score", "series_correlation"]

#: The parameter sets tried: each parameter alone and the pairs a reader might expect.
CANDIDATES = (("platform_width",), ("base_clamp",), ("platform_clamp",), ("stiffness_ratio",),
              ("base_clamp", "platform_width"), ("base_clamp", "stiffness_ratio"),
              ("platform_width", "stiffness_ratio"))
#: Admissible sets: pairs correlating by less than this, ...
MAX_CORRELATION = 0.9
#: ... and standard errors (clustered by pose) below this fraction of each parameter's departure from nominal.
MAX_RELATIVE_SE = 0.5
#: Parsimony: the smallest admissible set whose score is within this factor of the best admissible score.
PARSIMONY = 1.05
#: The choice when no candidate is admissible: fit nothing (the idealised model).
NOTHING = ()


def series_correlation(residuals, series):
    """Lag-1 autocorrelation of residuals along each series: consecutive poses', each component about its mean, pooled.

    Parameters
    ----------
    residuals : ndarray, shape (n, m)
        Per pose (in Table 1's order, which runs along each series).
    series : array_like, shape (n,)
        The series of each pose.

    >>> series_correlation(np.array([[1.0], [1.0], [-1.0], [-1.0]]), [1, 1, 2, 2])
    1.0
    """
    series = np.asarray(series)
    same = series[1:] == series[:-1]
    centred = residuals - residuals.mean(axis=0)
    first, second = centred[:-1][same].ravel(), centred[1:][same].ravel()
    return float(np.sum(first * second) / np.sqrt(np.sum(first**2) * np.sum(second**2)))


def score(residuals, objective):
    """(max, rms) of an objective's residual blocks (n, m): per-pose sizes for "pose", every length for "ik_lengths".

    >>> score(np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]]), "pose")
    (5.0, 3.5355339059327378)
    """
    values = np.sqrt(np.sum(residuals**2, axis=1)) if objective == "pose" else np.abs(residuals).ravel()
    return float(np.max(values)), float(np.sqrt(np.mean(values**2)))


def _admissibility(result, ranges):
    """max |correlation|, max SE / |departure from nominal|, plausible, admissible for one fit."""
    fit = result.fitted
    values = np.array([result.parameters[name] for name in fit])
    nominal, low, high = (ranges.loc[list(fit), column].to_numpy(float) for column in ("nominal", "low", "high"))
    correlation = result.correlation.to_numpy()
    off_diagonal = np.abs(correlation[~np.eye(len(fit), dtype=bool)]) if len(fit) > 1 else np.zeros(1)
    errors = np.array([result.clustered_errors[name] for name in fit])
    with np.errstate(all="ignore"):
        relative = errors / np.abs(values - nominal)
    plausible = bool(np.all((values >= low) & (values <= high)))
    max_correlation = float(np.max(off_diagonal)) if np.all(np.isfinite(off_diagonal)) else np.inf
    max_relative = float(np.max(relative)) if np.all(np.isfinite(relative)) else np.inf
    identified = result.success and max_correlation < MAX_CORRELATION and max_relative < MAX_RELATIVE_SE
    return max_correlation, max_relative, plausible, bool(identified)


def _described(result):
    """Text of each fitted parameter: the bound itself where the fit ended on it (:func:`flexpanel.formatting.on_bound`)."""
    values = {name: result.parameters[name] for name in result.fitted}
    return ", ".join(on_bound(value, round(value, 6), tolerance=1e-6) if name in result.on_bound else f"{value:.4g}"
                     for name, value in values.items())


def candidate_fits(poses, *, L_d, objective, candidates=CANDIDATES, starts=None):
    """Steps 2-4 of the rule: every candidate fitted to ``poses``, its admissibility and its score.

    Parameters
    ----------
    poses : pandas.DataFrame
        Measured poses (:func:`flexpanel.load_table1`, or some of its rows).
    L_d : float, keyword-only
    objective : {"pose", "ik_lengths"}
    candidates : sequence of tuple of str
    starts : dict, optional
        "+"-joined candidate -> CalibrationResult to start from (a fold starts from the fit to all poses).

    Returns
    -------
    (table, fits) : (pandas.DataFrame, dict)
        One row per candidate: ``parameters`` ("+"-joined), ``values``, ``standard_errors``
        (clustered by pose) and ``iid_standard_errors`` (text), ``max_correlation``,
        ``max_relative_se`` (against the departure from nominal), ``plausible``,
        ``on_bound``, ``identified`` (step 3 but the ranges), ``admissible`` (all of step 3), ``unit``, ``fit_max``, ``fit_rms`` (the fit's own
        residuals) and ``loo_max``, ``loo_rms`` (linearised leave-one-out; NaN for a fit on a
        bound or of deficient rank); and the fits by "+"-joined name.
    """
    ranges = geometry_ranges()
    rows, fits = [], {}
    for fit in candidates:
        name = "+".join(fit)
        start = None if starts is None or name not in starts else {p: starts[name].parameters[p] for p in fit}
        try:
            result = calibrate(poses, L_d=L_d, fit=fit, objective=objective, leave_one_out=False, start=start)
        except ValueError:  # the model failed at the poses with a trial geometry: not admissible
            rows.append({"parameters": name, "values": "", "standard_errors": "", "iid_standard_errors": "",
                         "max_correlation": np.nan, "max_relative_se": np.nan, "plausible": False,
                         "on_bound": False, "identified": False, "admissible": False, "unit": _unit(objective),
                         "fit_max": np.nan,
                         "fit_rms": np.nan, "loo_max": np.nan, "loo_rms": np.nan})
            continue
        fits[name] = result
        max_correlation, max_relative, plausible, identified = _admissibility(result, ranges)
        fit_max, fit_rms = score(result.blocks[0], objective)
        loo_max, loo_rms = score(linearised_leave_one_out(result), objective) if result.success else (np.nan, np.nan)
        rows.append({"parameters": name, "values": _described(result),
                     "standard_errors": ", ".join(f"{result.clustered_errors[p]:.2g}" for p in fit),
                     "iid_standard_errors": ", ".join(f"{result.standard_errors[p]:.2g}" for p in fit),
                     "max_correlation": max_correlation, "max_relative_se": max_relative, "plausible": plausible,
                     "on_bound": bool(result.on_bound), "identified": identified,
                     "admissible": identified and plausible, "unit": _unit(objective),
                     "fit_max": fit_max, "fit_rms": fit_rms, "loo_max": loo_max, "loo_rms": loo_rms})
    return pd.DataFrame(rows), fits


def _unit(objective):
    return "mm" if objective == "pose" else "%"


def select_fit(candidates, admissible="admissible"):
    """Step 5 of the rule: the smallest admissible set within :data:`PARSIMONY` of the best score, or :data:`NOTHING`.

    ``admissible`` names the column that says which sets step 3 admits ("identified": the
    same rule without the plausible ranges, to show where the ranges decide).

    >>> table = pd.DataFrame({"parameters": ["a", "b", "a+b"], "admissible": [True, True, True],
    ...                       "loo_rms": [1.02, 1.20, 1.00]})
    >>> select_fit(table), select_fit(table.assign(admissible=False))
    (('a',), ())
    """
    admissible = candidates[candidates[admissible]]
    if admissible.empty:
        return NOTHING
    good = admissible[admissible["loo_rms"] <= PARSIMONY * admissible["loo_rms"].min()]
    size = good["parameters"].str.count(r"\+")
    chosen = good[size == size.min()].sort_values("loo_rms", kind="stable").iloc[0]
    return tuple(chosen["parameters"].split("+"))


@dataclass(frozen=True)
class NestedLeaveOneOut:
    """:func:`nested_leave_one_out` for one objective.

    Attributes
    ----------
    objective : str
    folds : pandas.DataFrame
        One row per pose left out (its position ``fold``, ``L_a``, ``L_b``): ``chosen`` (the
        set the rule chose without it, "+"-joined, "none" for the idealised model), the
        chosen fit's parameters (one column per parameter, the terms' included) and the pose predicted
        by it: the exact IK's percent errors ``error_a_pct``, ``error_b_pct`` and the forward
        model's pose errors ``dx_mm``, ``dz_mm``, ``dbeta_deg``.
    """

    objective: str
    folds: pd.DataFrame

    @property
    def ik_errors(self):
        """(n, 2) percent errors of L_a and L_b, each pose predicted without itself."""
        return self.folds[["error_a_pct", "error_b_pct"]].to_numpy(float)

    @property
    def pose_errors(self):
        """(n, 3) pose errors (mm, mm, rad), each pose predicted without itself."""
        return np.column_stack([self.folds["dx_mm"], self.folds["dz_mm"], np.radians(self.folds["dbeta_deg"])])


def _model(fits, chosen, L_d):
    """(geometry, terms) of the chosen fit, or of the idealised model when nothing is chosen."""
    if not chosen:
        return IDEALISED.resolved(L_d), NO_TERMS
    result = fits["+".join(chosen)]
    return result.geometry, result.terms


def nested_leave_one_out(poses, *, L_d, objective, candidates=CANDIDATES, starts=None):
    """For each pose: the whole rule (candidates, admissibility, score, choice) on the other poses, then the pose predicted.

    Parameters
    ----------
    poses : pandas.DataFrame
    L_d : float, keyword-only
    objective : {"pose", "ik_lengths"}
    candidates : sequence of tuple of str
    starts : dict, optional
        "+"-joined candidate -> CalibrationResult on all poses, each fold's start (it saves
        iterations, not accuracy).

    Returns
    -------
    NestedLeaveOneOut
    """
    rows = []
    for i in range(len(poses)):
        others = poses.iloc[np.arange(len(poses)) != i]
        table, fits = candidate_fits(others, L_d=L_d, objective=objective, candidates=candidates, starts=starts)
        held_out = poses.iloc[[i]]
        chosen, without = select_fit(table), select_fit(table, "identified")
        geometry, terms = _model(fits, chosen, L_d)
        ik = ik_length_errors(held_out, geometry, L_d=L_d, terms=terms)[0]
        pose = pose_errors(held_out, geometry, L_d=L_d, terms=terms)[0][0]
        if without == chosen:
            ik_without = ik
        else:
            other_geometry, other_terms = _model(fits, without, L_d)
            ik_without = ik_length_errors(held_out, other_geometry, L_d=L_d, terms=other_terms)[0]
        rows.append({"fold": i, "L_a": float(held_out["L_a"].iloc[0]), "L_b": float(held_out["L_b"].iloc[0]),
                     "chosen": "+".join(chosen) or "none", **geometry.as_dict(), **terms.as_dict(),
                     "error_a_pct": ik[0], "error_b_pct": ik[1], "dx_mm": pose[0], "dz_mm": pose[1],
                     "dbeta_deg": float(np.degrees(pose[2])), "chosen_without_ranges": "+".join(without) or "none",
                     "error_a_pct_without_ranges": ik_without[0], "error_b_pct_without_ranges": ik_without[1]})
    return NestedLeaveOneOut(objective=objective, folds=pd.DataFrame(rows))
