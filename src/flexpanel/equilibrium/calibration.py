"""Calibration: the geometry of the real robot fitted to measured poses, with the exact Jacobian.

The equilibrium model (:func:`flexpanel.forward_kinematics`) has four geometry parameters
beyond the paper's (its defaults give the idealised robot): the platform width, a
straight clamp at the rollers and at the platform, and the stiffness ratio of the two
panels. :func:`calibrate` fits a chosen subset of them to measured poses by
:func:`scipy.optimize.least_squares`, with the exact sensitivities of the model
(``forward_kinematics(..., jacobian=True)``), and returns the fit with its standard
errors, the correlation of the parameters, the residuals per pose before and after,
and leave-one-out predictions (each pose predicted by a fit to the others).

The residuals of a real robot are model error, not tracker noise: correlated within a pose
(x, z and beta share one misfit) and along a series. So besides the textbook standard
errors, s^2 (J^T J)^-1 with s^2 = RSS / (m - p), which assume independent residuals, a
calibration reports standard errors clustered by pose (the sandwich estimator, valid for
any correlation within a pose and independent poses) and, with the leave-one-out refits,
the jackknife over poses; a fit that ends on a bound of its parameters, or whose Jacobian
does not have full rank, is not a success. Each parameter's nominal value and plausible
range are data (``data/geometry_ranges.csv``, :func:`geometry_ranges`).

The residual of a pose is (x_M, z_M, w beta) of the model at the commanded lengths minus
the measured ones, in mm: the angle is weighted by a length w (default L_d/2, which
makes the sum, to first order, the mean squared error of the platform's two end points,
the points the tracker measured). :func:`identifiability` says which parameters a set
of poses can tell apart: the singular values of the scaled Jacobian and the
correlations of all four.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from .._checks import choice, flag, positive_scalar, real_array, real_scalar
from ..data import DATA_DIR, Poses, read_table
from ..data.tables import POSE_COLUMNS
from ..data.tables import checked_poses as data_checked_poses
from .forward import forward_kinematics
from .geometry import GEOMETRY_PARAMETERS, IDEALISED, Geometry, as_geometry
from .numerical_ik import inverse_kinematics_numerical
from .terms import NO_TERMS, TERM_PARAMETERS, Terms, model_target, observed

__all__ = ["calibrate", "identifiability", "CalibrationResult", "PARAMETER_UNITS", "pose_errors", "ik_length_errors",
           "OBJECTIVES", "pose_error_summary", "checked_poses", "fit_bounds", "linearised_leave_one_out",
           "geometry_ranges", "ELASTIC_FRACTION", "POSE_COLUMNS", "PARAMETERS"]

#: What a calibration minimises: the model's pose errors at the commanded lengths ("pose"), or the percent errors
#: of the lengths the model's numerical IK returns for the measured poses ("ik_lengths", Figure 6's measure).
OBJECTIVES = ("pose", "ik_lengths")

#: Every parameter a calibration can fit: the robot's geometry (:class:`flexpanel.Geometry`) and the
#: measurement's terms (:class:`flexpanel.equilibrium.terms.Terms`).
PARAMETERS = GEOMETRY_PARAMETERS + TERM_PARAMETERS
#: Units of the parameters, for tables.
PARAMETER_UNITS = {"platform_width": "mm", "base_clamp": "mm", "platform_clamp": "mm", "stiffness_ratio": "",
                   "frame_x": "mm", "frame_z": "mm", "frame_angle": "rad", "offset_a": "mm", "offset_b": "mm",
                   "marker_normal": "mm", "marker_along": "mm"}
#: Typical sizes of the parameters, the fit's scales (mm, or 1 for the ratio, rad for the angle).
_TYPICAL = {"platform_width": 10.0, "base_clamp": 10.0, "platform_clamp": 10.0, "stiffness_ratio": 0.1,
            "frame_x": 1.0, "frame_z": 1.0, "frame_angle": 0.01, "offset_a": 1.0, "offset_b": 1.0,
            "marker_normal": 1.0, "marker_along": 1.0}


@dataclass(frozen=True)
class CalibrationResult:
    """A geometry fitted to measured poses (see :func:`calibrate`).

    Attributes
    ----------
    geometry : Geometry
        The fitted geometry: the fitted parameters' values and the others' fixed values
        (``platform_width`` in mm, never None).
    terms : Terms
        The measurement's fitted terms (frame, actuator offsets, tracked point; zero unless
        fitted or fixed: :mod:`flexpanel.equilibrium.terms`).
    parameters : dict
        Every value by name (the geometry's four and the terms' seven), for tables.
    fitted : tuple of str
        The names of the fitted parameters.
    standard_errors : dict
        Standard error of each fitted parameter, from s^2 (J^T J)^-1 with s^2 the residual
        variance (RSS / (m - p), m residuals): valid for independent residuals.
    clustered_errors : dict
        Standard errors clustered by pose: (J^T J)^-1 (sum_i J_i^T r_i r_i^T J_i) (J^T J)^-1
        times n/(n - 1), valid for model error correlated within a pose (independent poses).
    jackknife_errors : dict or None
        With ``leave_one_out``: sqrt((n - 1)/n sum_i (theta_(i) - mean)^2) over the refits
        without each pose (independent poses assumed too; no linearisation).
    correlation : pandas.DataFrame
        Correlation matrix of the fitted parameters (from the clustered covariance).
    on_bound : tuple of str
        Fitted parameters that ended on a bound of the fit (their standard errors are NaN).
    rank : int
        The numerical rank of the objective's Jacobian in the fitted parameters (fewer
        than their number: the poses cannot tell them apart; standard errors NaN).
    blocks : (ndarray, ndarray)
        The objective's residuals per pose (n, m_i) and their Jacobian (n, m_i, p) at the
        fit, in its unit (mm for "pose", percent for "ik_lengths"): what
        :func:`linearised_leave_one_out` needs.
    residuals : pandas.DataFrame
        Per pose: ``dx_mm``, ``dz_mm``, ``dbeta_deg`` (model minus measured) and
        ``position_mm``, before (``*_before``) and after the fit.
    summary : pandas.DataFrame
        rms and max of the position error (mm) and of |dbeta| (deg), indexed by
        ``before`` (default geometry), ``after`` and, if computed, ``leave-one-out``.
    loo : pandas.DataFrame or None
        Per pose: the pose predicted by a fit to the other poses (``dx_mm`` ...), and each
        refit's parameters.
    cost : float
        Half the sum of squared weighted residuals (mm^2, or percent^2).
    success : bool
        The optimiser converged, no fitted parameter is on a bound and the rank is full.
    message : str
    """

    geometry: Geometry
    terms: Terms
    parameters: dict
    fitted: tuple
    standard_errors: dict
    clustered_errors: dict
    jackknife_errors: dict | None
    correlation: pd.DataFrame
    on_bound: tuple
    rank: int
    blocks: tuple
    residuals: pd.DataFrame
    summary: pd.DataFrame
    loo: pd.DataFrame | None
    cost: float
    success: bool
    message: str


def _geometry(values, fitted, fixed, L_d):
    """The Geometry and Terms of the fitted ``values`` (in the order of ``fitted``) and the ``fixed`` ones (else idealised)."""
    given = {**fixed, **dict(zip(fitted, values))}
    geometry = Geometry(**{**IDEALISED.resolved(L_d).as_dict(), **{k: v for k, v in given.items()
                                                                    if k in GEOMETRY_PARAMETERS}})
    return geometry, Terms(**{k: v for k, v in given.items() if k in TERM_PARAMETERS})


def pose_errors(poses, geometry, *, L_d, jacobian=False, terms=NO_TERMS):
    """The model at each pose's commanded lengths, as the tracker sees it, minus the measured pose (mm, mm, rad).

    ``poses``: a table as :func:`flexpanel.load_table1`, or its :func:`flexpanel.data.pose_arrays`;
    ``geometry``: a :class:`flexpanel.Geometry` (None: the idealised robot); ``terms``: the
    measurement's :class:`~flexpanel.equilibrium.terms.Terms` (default none).

    Returns
    -------
    (errors, forward) : (ndarray, shape (n, 3), ForwardResult)
        The forward model's result in the robot's frame, at the commanded lengths plus the
        actuator offsets.
    """
    errors, forward, _ = _observed_errors(checked_poses(poses, L_d=L_d), geometry, terms, L_d, jacobian)
    return errors, forward


def _observed_errors(p, geometry, terms, L_d, jacobian):
    """(errors, forward, d errors / d (geometry, terms) of shape (n, 3, 11) or None)."""
    forward = forward_kinematics(p.L_a + terms.offset_a, p.L_b + terms.offset_b, L_d=L_d, jacobian=jacobian,
                                 geometry=geometry)
    if not np.all(forward.success):
        raise ValueError(f"the forward model fails at the poses' lengths with geometry {geometry}, terms {terms}: "
                         f"{forward.message}")
    pose, derivatives = observed(forward.x_M, forward.z_M, forward.beta, terms,
                                 (forward.jacobian, forward.geometry_jacobian) if jacobian else None)
    errors = pose - np.stack([p.x_M, p.z_M, p.beta], axis=-1)
    full = None if derivatives is None else np.concatenate([derivatives[1], derivatives[2]], axis=-1)
    return errors, forward, full


def ik_length_errors(poses, geometry, *, L_d, weights=None, jacobian=False, terms=NO_TERMS):
    """The model's numerical IK of each measured pose (full pose), minus the commanded lengths, in percent.

    ``geometry``: a :class:`flexpanel.Geometry` (None: the idealised robot); ``terms``: the
    measurement's :class:`~flexpanel.equilibrium.terms.Terms`: the measured pose is taken back
    into the model's frame (:func:`flexpanel.equilibrium.terms.model_target`), inverted, and
    the actuator offsets taken off the lengths.

    Returns
    -------
    errors : ndarray, shape (n, 2)
        100 (L_IK - L) / L for L_a and L_b.
    d_errors : ndarray, shape (n, 2, 11), only with ``jacobian``
        Their derivatives with respect to the parameters (order :data:`PARAMETERS`). The
        lengths L minimise |W r|^2, r = pose(L, g) - target(t), so that G = J_L^T W^2 r = 0
        and dL/dg = -(dG/dL)^-1 dG/dg, dL/dt = (dG/dL)^-1 J_L^T W^2 (implicit functions),
        with dG/dL = J_L^T W^2 J_L + sum_m (W^2 r)_m d^2 pose_m / dL^2 and
        dG/dg = J_L^T W^2 J_g + sum_m (W^2 r)_m d^2 pose_m / dL dg: the second derivatives by
        central differences (step :data:`_LENGTH_STEP`) of the model's exact Jacobians. (The
        first terms alone are Gauss-Newton's, exact only where the model reaches the pose: a
        few percent off at Table 1's poses, which lie off the reachable surface.)
    """
    p = checked_poses(poses, L_d=L_d)
    weights = _weights(weights, L_d)
    target, d_target = model_target(p.x_M, p.z_M, p.beta, terms)
    ik = inverse_kinematics_numerical(target[:, 0], target[:, 1], target[:, 2], L_d=L_d,
                                      angle_weight=weights[2] / weights[0], xtol=_IK_XTOL, ftol=_IK_FTOL,
                                      geometry=geometry)
    if not np.all(ik.success):
        raise ValueError(f"the numerical IK fails for a measured pose with geometry {geometry}, terms {terms}: "
                         f"{ik.message}")
    commanded = np.stack([p.L_a, p.L_b], axis=-1)
    lengths = np.stack([ik.L_a, ik.L_b], axis=-1)
    offsets = np.array([terms.offset_a, terms.offset_b])
    errors = 100 * (lengths - offsets - commanded) / commanded
    if not jacobian:
        return errors
    forward = forward_kinematics(ik.L_a, ik.L_b, L_d=L_d, jacobian=True, initial=ik.forward, geometry=geometry)
    w2 = (weights**2)[None, :]
    weighted = w2 * (np.stack([forward.x_M, forward.z_M, forward.beta], axis=-1) - target)  # W^2 r
    d_lengths_L = np.einsum("nmi,nm,nmj->nij", forward.jacobian, w2, forward.jacobian)  # J_L^T W^2 J_L
    d_lengths_g = np.einsum("nmi,nm,nmj->nij", forward.jacobian, w2, forward.geometry_jacobian)  # J_L^T W^2 J_g
    for k in range(2):  # the second-order terms, by central differences of the exact Jacobians along L_k
        moved = []
        for sign in (1.0, -1.0):
            shifted = lengths.copy()
            shifted[:, k] += sign * _LENGTH_STEP
            moved.append(forward_kinematics(shifted[:, 0], shifted[:, 1], L_d=L_d, jacobian=True, initial=forward,
                                            geometry=geometry))
        if not all(np.all(m.success) for m in moved):
            raise ValueError(f"the forward model fails {_LENGTH_STEP} mm from the IK's lengths with geometry {geometry}")
        d2_L = (moved[0].jacobian - moved[1].jacobian) / (2 * _LENGTH_STEP)  # d J_L / d L_k: (n, 3, 2)
        d2_g = (moved[0].geometry_jacobian - moved[1].geometry_jacobian) / (2 * _LENGTH_STEP)  # d J_g / d L_k
        d_lengths_L[:, :, k] += np.einsum("nm,nmi->ni", weighted, d2_L)
        d_lengths_g[:, k, :] += np.einsum("nm,nmj->nj", weighted, d2_g)
    d_geometry = -np.linalg.solve(d_lengths_L, d_lengths_g)  # (n, 2, 4)
    to_target = np.linalg.solve(d_lengths_L, np.einsum("nmi,nm->nim", forward.jacobian, w2))  # dL/dt: (n, 2, 3)
    d_terms = to_target @ d_target  # (n, 2, 7); the offsets come off the lengths:
    d_terms[:, 0, TERM_PARAMETERS.index("offset_a")] -= 1.0
    d_terms[:, 1, TERM_PARAMETERS.index("offset_b")] -= 1.0
    return errors, 100 * np.concatenate([d_geometry, d_terms], axis=-1) / commanded[..., None]


#: The IK inside :func:`ik_length_errors` converged to round-off (mm; fraction of the squared error),
#: not to the defaults' 1e-9 mm: a fit differentiates its answer, and a stopping point that moves with
#: the geometry by 1e-9 mm would be noise in the fit's derivatives and in where the fit ends.
_IK_XTOL, _IK_FTOL = 1e-12, 1e-24

#: Step (mm) of the central differences of :func:`ik_length_errors`' second-order terms: their
#: truncation error (about 1e-10 relative) and round-off (about 1e-11) both far below what is written.
_LENGTH_STEP = 1e-2


def _weights(weights, L_d):
    weights = (1.0, 1.0, L_d / 2) if weights is None else tuple(float(w) for w in real_array("weights", weights))
    if len(weights) != 3 or not all(w > 0 for w in weights):
        raise ValueError(f"weights must be three positive numbers (x_M, z_M: 1; beta: mm/rad); got {weights}")
    return np.array(weights)


def _fit(poses, fitted, fixed, start, weights, L_d, objective, bounds):
    """least_squares on the objective's residuals, with the model's exact geometry Jacobian, then polished.

    ``poses`` are :class:`flexpanel.data.Poses` (checked); ``bounds`` the fit's (2, p) box.
    Returns scipy's result with ``x``, ``fun``, ``jac`` and ``cost`` at the polished point and
    ``blocks``, the residuals and Jacobian per pose there.
    """
    columns = [PARAMETERS.index(name) for name in fitted]
    cache = {}

    def evaluate(values):
        key = values.tobytes()
        if key not in cache:
            cache.clear()
            geometry, terms = _geometry(values, fitted, fixed, L_d)
            if objective == "pose":
                errors, _, full = _observed_errors(poses, geometry, terms, L_d, True)
                residual, jacobian = errors * weights, full * weights[:, None]  # (n, 3, 11)
            else:
                residual, jacobian = ik_length_errors(poses, geometry, L_d=L_d, weights=weights, jacobian=True,
                                                      terms=terms)
            cache[key] = (residual, jacobian[..., columns])
        residual, jacobian = cache[key]
        return residual.ravel(), jacobian.reshape(-1, len(fitted))

    # A start on a bound (a clamp of 0) can end the trust-region iteration at once: start a tenth of a
    # typical size inside.
    scale = np.array([_TYPICAL[name] for name in fitted])
    inside = np.minimum(0.1 * scale, 0.25 * (bounds[1] - bounds[0]))
    start = np.clip(start, bounds[0] + inside, bounds[1] - inside)
    solution = least_squares(lambda v: evaluate(v)[0], start, jac=lambda v: evaluate(v)[1], bounds=bounds,
                             x_scale=scale, xtol=1e-10, ftol=1e-10, gtol=1e-10)
    solution.x, solution.fun, solution.jac = _polished(evaluate, solution.x, bounds, scale)
    solution.cost = 0.5 * float(solution.fun @ solution.fun)
    n = len(poses.L_a)
    solution.blocks = (solution.fun.reshape(n, -1), solution.jac.reshape(n, -1, len(fitted)))
    return solution


#: Gauss-Newton steps of the polish (:func:`_polished`) at most, and the step (relative to a typical size) that ends it.
_POLISH_STEPS, _POLISH_TOL = 12, 1e-12


def _polished(evaluate, x, bounds, scale):
    """Gauss-Newton steps from least_squares' answer to the zero of the gradient J^T r, to its noise floor.

    least_squares stops where the cost no longer decreases measurably. Near a minimum the cost
    is flat to round-off over about sqrt(eps) of the parameters, so that answer moves by up to
    1e-7 of a parameter with the last bits of the data (another machine's, or a perturbation
    of the data by an ulp). A Gauss-Newton step is computed from r and J themselves; repeated,
    it converges to where J^T r = 0, until the steps stop contracting (the residuals' own
    noise: round-off, or the numerical IK's tolerance inside the objective) or fall below
    :data:`_POLISH_TOL` of a typical size. Parameters on a bound stay there; a step that
    would leave the bounds ends the polish.

    Returns
    -------
    (x, r, J) at the polished point.
    """
    x = np.array(x, dtype=float)
    residual, jacobian = evaluate(x)
    free = (x > bounds[0] + _POLISH_TOL * scale) & (x < bounds[1] - _POLISH_TOL * scale)
    previous = np.inf
    for _ in range(_POLISH_STEPS if free.any() else 0):
        step = np.linalg.lstsq(jacobian[:, free], -residual, rcond=None)[0]
        size = float(np.max(np.abs(step) / scale[free]))
        trial = x.copy()
        trial[free] += step
        if size > 0.5 * previous or np.any(trial <= bounds[0]) or np.any(trial >= bounds[1]):
            break  # no longer contracting: at the noise floor (or at a bound)
        x, previous = trial, size
        residual, jacobian = evaluate(x)
        if size <= _POLISH_TOL:
            break
    return x, residual, jacobian


def _frame(errors, suffix=""):
    return pd.DataFrame({f"dx_mm{suffix}": errors[:, 0], f"dz_mm{suffix}": errors[:, 1],
                         f"dbeta_deg{suffix}": np.degrees(errors[:, 2]),
                         f"position_mm{suffix}": np.hypot(errors[:, 0], errors[:, 1])})


def pose_error_summary(rows):
    """rms and max of the position error (mm) and of |dbeta| (deg) of each named set of pose errors.

    Parameters
    ----------
    rows : dict of str to ndarray, shape (n, 3)
        Name -> (dx, dz, dbeta) per pose (mm, mm, rad), as :func:`pose_errors`.

    Returns
    -------
    pandas.DataFrame
        Indexed by the names: ``position_rms_mm``, ``position_max_mm``, ``beta_rms_deg``,
        ``beta_max_deg``.

    >>> errors = np.array([[3.0, 4.0, 0.0], [0.0, 0.0, np.radians(2.0)]])
    >>> pose_error_summary({"fit": errors}).round(3).to_dict("records")
    [{'position_rms_mm': 3.536, 'position_max_mm': 5.0, 'beta_rms_deg': 1.414, 'beta_max_deg': 2.0}]
    """
    return pd.DataFrame({name: {"position_rms_mm": float(np.sqrt(np.mean(np.hypot(e[:, 0], e[:, 1]) ** 2))),
                                "position_max_mm": float(np.max(np.hypot(e[:, 0], e[:, 1]))),
                                "beta_rms_deg": float(np.degrees(np.sqrt(np.mean(e[:, 2] ** 2)))),
                                "beta_max_deg": float(np.degrees(np.max(np.abs(e[:, 2]))))}
                         for name, e in rows.items()}).T


def calibrate(poses, *, L_d, fit=("base_clamp",), fixed=None, weights=None, objective="pose", leave_one_out=True,
              start=None):
    """Fit geometry parameters of the equilibrium model to measured poses.

    Parameters
    ----------
    poses : pandas.DataFrame
        Measured poses with commanded lengths: columns ``L_a``, ``L_b``, ``x_M``, ``z_M``
        (mm) and ``beta_deg``, as :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
        Distance C–D between the rollers (mm).
    fit : sequence of str
        The parameters to fit, among ``platform_width``, ``base_clamp``,
        ``platform_clamp``, ``stiffness_ratio`` (see :func:`identifiability` for which a
        set of poses can tell apart).
    fixed : dict, optional
        Values of the other parameters (default: the idealised robot).
    weights : (float, float, float), optional
        Weights of the pose components (x_M, z_M: dimensionless; beta: mm/rad);
        default (1, 1, L_d/2). With ``objective="ik_lengths"`` they weight the IK's pose
        match (its angle weight is weights[2] / weights[0]).
    objective : {"pose", "ik_lengths"}
        Minimise the weighted pose errors of the model at the commanded lengths (the
        forward model fitted to the measurements), or the percent errors of the lengths
        that the model's numerical IK returns for the measured poses (the model fitted
        for use as an IK, Figure 6's measure; :func:`ik_length_errors`).
    leave_one_out : bool
        Also predict each pose with the parameters fitted to the other poses (the rows are
        taken by position), and give the jackknife standard errors from those refits.
    start : dict, optional
        Starting values of fitted parameters (default: the idealised robot's, a clamp a
        tenth of a typical size inside its bound); a good start saves iterations, not
        accuracy. Each must lie within the fit's bounds.

    The fit's bounds keep every trial physical: clamps from 0 up to what leaves each panel
    an elastic part of at least :data:`ELASTIC_FRACTION` of the shortest commanded panel
    (both clamps fitted share that length), a width and a stiffness ratio above zero.

    Returns
    -------
    CalibrationResult

    Raises
    ------
    TypeError, ValueError
        Before any solve, naming the argument: ``poses`` not a table, a column missing, a
        value that is not a finite number (naming the column and the row), a length that
        is not positive; an unknown or repeated parameter, bad weights, a start that is
        not a number or lies outside the bounds, ``leave_one_out`` not a bool; and for a
        forward model that fails at a pose's lengths.

    Examples
    --------
    Poses made by the model with a 15 mm clamp at the rollers give the clamp back:

    >>> from flexpanel import forward_kinematics
    >>> import pandas as pd
    >>> L_a, L_b = np.array([250.0, 300.0, 350.0, 300.0]), np.array([200.0, 200.0, 250.0, 150.0])
    >>> from flexpanel import Geometry
    >>> made = forward_kinematics(L_a, L_b, L_d=210.0, geometry=Geometry(base_clamp=15.0))
    >>> poses = pd.DataFrame({"L_a": L_a, "L_b": L_b, "x_M": made.x_M, "z_M": made.z_M,
    ...                       "beta_deg": np.degrees(made.beta)})
    >>> result = calibrate(poses, L_d=210.0, fit=("base_clamp",), leave_one_out=False)
    >>> print(f"{result.geometry.base_clamp:.6f} mm")
    15.000000 mm
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    arrays = checked_poses(poses, L_d=L_d)
    fitted, fixed = _checked_parameters(fit, fixed)
    weights = _weights(weights, L_d)
    choice("objective", objective, OBJECTIVES)
    flag("leave_one_out", leave_one_out)
    bounds = fit_bounds(fitted, fixed, arrays, L_d)
    start_geometry, start_terms = _geometry([], (), fixed, L_d)
    start = _checked_start(start, fitted, {**start_geometry.as_dict(), **start_terms.as_dict()}, bounds)
    before, _ = pose_errors(arrays, None, L_d=L_d)  # the idealised robot, seen as it is

    solution = _fit(arrays, fitted, fixed, start, weights, L_d, objective, bounds)
    geometry, terms = _geometry(solution.x, fitted, fixed, L_d)
    after, _ = pose_errors(arrays, geometry, L_d=L_d, terms=terms)
    distinct = len(np.unique(np.stack([arrays.L_a, arrays.L_b], axis=-1), axis=0))  # different commanded poses
    statistics = _statistics(solution, fitted, bounds, distinct)
    rows = {"before": before, "after": after}
    loo, jackknife = None, None
    if leave_one_out:
        predicted, refits = np.empty_like(after), []
        for i in range(len(arrays.L_a)):
            others = _rows(arrays, np.arange(len(arrays.L_a)) != i)
            refit = _fit(others, fitted, fixed, solution.x, weights, L_d, objective, bounds)
            refits.append(dict(zip(fitted, refit.x)))
            refit_geometry, refit_terms = _geometry(refit.x, fitted, fixed, L_d)
            predicted[i] = pose_errors(_rows(arrays, [i]), refit_geometry, L_d=L_d, terms=refit_terms)[0][0]
        loo = pd.concat([_frame(predicted), pd.DataFrame(refits)], axis=1)
        rows["leave-one-out"] = predicted
        jackknife = _jackknife(np.array([[r[name] for name in fitted] for r in refits]), fitted,
                               statistics["on_bound"] or statistics["rank"] < len(fitted) or distinct <= len(fitted))
    residuals = pd.concat([_frame(after), _frame(before, "_before")], axis=1)
    problems = ([f"on its bound: {', '.join(statistics['on_bound'])}"] if statistics["on_bound"] else []) + (
        [f"the Jacobian has rank {statistics['rank']} in {len(fitted)} parameters: the poses cannot tell them apart"]
        if statistics["rank"] < len(fitted) else []) + (
        [f"{len(fitted)} parameter(s) from {distinct} distinct pose(s): their standard errors need more distinct "
         "poses than parameters"] if distinct <= len(fitted) else [])
    return CalibrationResult(
        geometry=geometry, terms=terms, parameters={**geometry.as_dict(), **terms.as_dict()}, fitted=fitted,
        standard_errors=statistics["iid"],
        clustered_errors=statistics["clustered"], jackknife_errors=jackknife, correlation=statistics["correlation"],
        on_bound=statistics["on_bound"], rank=statistics["rank"], blocks=solution.blocks, residuals=residuals,
        summary=pose_error_summary(rows), loo=loo, cost=float(solution.cost),
        success=bool(solution.success) and not problems,
        message="; ".join([str(solution.message), *problems]),
    )


#: The elastic part of each panel keeps at least this fraction of the shortest commanded panel: the fit's
#: bound on the clamps, so that no trial step asks the model for a panel of zero length.
ELASTIC_FRACTION = 0.1
#: A fitted parameter this close to a bound of the fit (relative to its typical size) is on it.
_ON_BOUND = 1e-6
#: Singular values below this fraction of the largest (of the Jacobian scaled by typical sizes) count as zero.
_RANK_RTOL = 1e-8


def checked_poses(poses, *, L_d=None):
    """A table of measured poses checked and turned into :class:`flexpanel.data.Poses` (mm, rad), rows by position.

    As :func:`flexpanel.data.tables.checked_poses`, with at least one row.

    Raises
    ------
    TypeError
        If ``poses`` is not a pandas DataFrame (or already Poses), or a column is not numeric.
    ValueError
        For a missing column, no row, a value that is not finite (naming the column and the
        row's position), a commanded length that is not positive, or (given ``L_d``) a column
        outside the scale of L_d (a table in metres).
    """
    return data_checked_poses(poses, L_d=L_d, needs="a calibration needs measured poses")


def _rows(poses, which):
    """The poses at positions ``which`` (a boolean mask or indices)."""
    return Poses(*(np.asarray(column)[which] for column in poses))


def _checked_parameters(fit, fixed):
    if fit is None or isinstance(fit, str):
        raise TypeError(f"fit must be a sequence of parameter names of {PARAMETERS}; got {fit!r}")
    fitted = tuple(fit)
    for name in fitted:
        choice("fit", name, PARAMETERS)
    if not fitted or len(set(fitted)) != len(fitted):
        raise ValueError(f"fit must name one or more different parameters of {PARAMETERS}; got {fitted}")
    if fixed is not None and not isinstance(fixed, dict):
        raise TypeError(f"fixed must be a dict of parameter values; got {type(fixed).__name__}")
    fixed = dict(fixed or {})
    for name, value in fixed.items():
        choice("fixed", name, PARAMETERS)
        if name in fitted:
            raise ValueError(f"{name} is both fitted and fixed")
        fixed[name] = real_scalar(f"fixed[{name!r}]", value)
    return fitted, fixed


def fit_bounds(fitted, fixed, poses, L_d):
    """The fit's (2, p) bounds: every trial physical (clamps within :data:`ELASTIC_FRACTION` of the shortest panel)."""
    shortest = float(min(np.min(poses.L_a), np.min(poses.L_b)))
    clamps = [name for name in ("base_clamp", "platform_clamp") if name in fitted]
    room = (1 - ELASTIC_FRACTION) * shortest - sum(float(fixed.get(name, 0.0))
                                                   for name in ("base_clamp", "platform_clamp") if name not in fitted)
    if clamps and room <= 0:
        raise ValueError(f"the fixed clamps leave no elastic length in the shortest panel ({shortest:g} mm)")
    offset = (1 - ELASTIC_FRACTION) * shortest / 2  # an actuator's offset keeps its panel an elastic length
    limits = {"platform_width": (1e-3 * L_d, np.inf), "stiffness_ratio": (1e-3, 1e3),
              **{name: (0.0, room / len(clamps)) for name in clamps},
              "frame_x": (-L_d, L_d), "frame_z": (-L_d, L_d), "frame_angle": (-np.pi / 4, np.pi / 4),
              "offset_a": (-offset, offset), "offset_b": (-offset, offset),
              "marker_normal": (-L_d / 2, L_d / 2), "marker_along": (-L_d / 2, L_d / 2)}
    return np.array([limits[name] for name in fitted]).T


def _checked_start(start, fitted, defaults, bounds):
    """The start of the fitted parameters (``defaults`` where not given), each within the fit's bounds."""
    if start is not None and not isinstance(start, dict):
        raise TypeError(f"start must be a dict of parameter values; got {type(start).__name__}")
    given = {}
    for name, value in dict(start or {}).items():
        if name not in fitted:
            raise ValueError(f"start names {name!r}, which is not fitted (fit = {fitted})")
        given[name] = real_scalar(f"start[{name!r}]", value)
    values = {**defaults, **given}
    for name, (low, high) in zip(fitted, bounds.T):
        if name in given and not low <= given[name] <= high:
            raise ValueError(f"start[{name!r}] = {given[name]!r} lies outside the fit's bounds [{low:g}, {high:g}]")
    return np.array([values[name] for name in fitted], dtype=float)


def _statistics(solution, fitted, bounds, distinct):
    """Standard errors (independent residuals; clustered by pose), correlation, parameters on a bound, rank.

    ``distinct``: the number of different commanded (L_a, L_b) among the poses. At the fit the
    poses' scores J_i^T r_i sum to zero, so that the clustered covariance has rank at most
    distinct - 1: with no more distinct poses than parameters its standard errors are not
    defined (NaN), nor are the textbook ones with no more residuals than parameters.
    """
    residual, jacobian = solution.blocks
    n, p = residual.shape[0], len(fitted)
    scale = np.array([_TYPICAL[name] for name in fitted])
    singular = np.linalg.svd(solution.jac * scale, compute_uv=False)
    rank = int(np.sum(singular > _RANK_RTOL * singular.max())) if singular.size and singular.max() > 0 else 0
    on_bound = tuple(name for name, value, low, high, size in zip(fitted, solution.x, bounds[0], bounds[1], scale)
                     if value - low <= _ON_BOUND * size or high - value <= _ON_BOUND * size)
    nan = {name: np.nan for name in fitted}
    if rank < p or distinct <= p:
        return {"iid": nan, "clustered": nan, "correlation": pd.DataFrame(np.nan, index=list(fitted),
                                                                          columns=list(fitted)),
                "on_bound": on_bound, "rank": rank}
    inverse = np.linalg.inv(solution.jac.T @ solution.jac)
    variance = 2 * solution.cost / max(solution.fun.size - p, 1)
    scores = np.einsum("nmp,nm->np", jacobian, residual)  # J_i^T r_i per pose
    meat = scores.T @ scores * (n / max(n - 1, 1))
    clustered = inverse @ meat @ inverse
    spread = np.sqrt(np.diag(clustered))
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = clustered / np.outer(spread, spread)

    def errors(values):
        return {name: (np.nan if name in on_bound else float(v)) for name, v in zip(fitted, values)}

    return {"iid": errors(np.sqrt(np.diag(variance * inverse))), "clustered": errors(spread),
            "correlation": pd.DataFrame(correlation, index=list(fitted), columns=list(fitted)),
            "on_bound": on_bound, "rank": rank}


def _jackknife(refits, fitted, undefined):
    """sqrt((n - 1)/n sum (theta_(i) - mean)^2) per parameter over the leave-one-out refits (NaN where undefined)."""
    n = refits.shape[0]
    if undefined or n < 2:
        return {name: np.nan for name in fitted}
    spread = np.sqrt((n - 1) / n * np.sum((refits - refits.mean(axis=0)) ** 2, axis=0))
    return dict(zip(fitted, map(float, spread)))


def linearised_leave_one_out(result):
    """Each pose's residuals predicted by the fit without it, to first order: one Gauss-Newton step from the fit.

    Removing pose i moves the parameters by delta_i = (J^T J - J_i^T J_i)^-1 J_i^T r_i (J^T r
    = 0 at the fit), and its residuals become r_i + J_i delta_i: exact for a model linear in
    its parameters, and a refit's first step otherwise, with no model evaluation.

    Returns
    -------
    ndarray, shape (n, m_i)
        In the objective's unit (weighted mm for "pose", percent for "ik_lengths"); NaN where
        the other poses cannot determine the parameters.
    """
    residual, jacobian = result.blocks
    information = np.einsum("nmp,nmq->pq", jacobian, jacobian)
    predicted = np.full_like(residual, np.nan)
    for i in range(residual.shape[0]):
        without = information - jacobian[i].T @ jacobian[i]
        try:
            delta = np.linalg.solve(without, jacobian[i].T @ residual[i])
        except np.linalg.LinAlgError:
            continue
        predicted[i] = residual[i] + jacobian[i] @ delta
    return predicted


def geometry_ranges(path=None):
    """Every parameter's nominal value and plausible range (``data/geometry_ranges.csv``: the geometry and the terms).

    >>> geometry_ranges().loc["stiffness_ratio", ["nominal", "low", "high"]].tolist()
    [1.0, 0.5, 2.0]
    """
    path = DATA_DIR / "geometry_ranges.csv" if path is None else path
    numbers = read_table(path, ["nominal", "low", "high"])
    text = pd.read_csv(path, dtype=str, keep_default_na=False)
    table = pd.concat([text[["name", "unit", "basis"]], numbers], axis=1).set_index("name")
    unknown = sorted(set(PARAMETERS) - set(table.index))
    if unknown:
        raise ValueError(f"{path}: no row for {unknown}")
    bad = table.index[~((table["low"] <= table["nominal"]) & (table["nominal"] <= table["high"]))]
    if len(bad):
        raise ValueError(f"{path}: {bad[0]}: nominal outside [low, high]")
    return table


def identifiability(poses, *, L_d, geometry=None, weights=None, scales=None):
    """Which geometry parameters a set of poses can tell apart: the scaled Jacobian's singular values.

    The weighted pose errors' Jacobian with respect to all four parameters, at ``geometry``
    (a :class:`flexpanel.Geometry`; default the idealised robot; give the fitted one to see
    the fit's own neighbourhood), each column scaled by its parameter's plausible range
    (``scales``; default the width of the ranges of :func:`geometry_ranges`: 40 mm for the
    width, 30 mm for each clamp, 1.5 for the stiffness ratio), so that the singular values
    compare the parameters on the scale where they could physically differ, not on an
    arbitrary step. A singular value near zero is a combination of parameters the poses
    cannot see; the correlation of all four (from the same Jacobian) names which ones are
    confounded.

    Returns
    -------
    (singular, correlation) : (pandas.DataFrame, pandas.DataFrame)
        ``singular``: per singular value (largest first) its value (mm of weighted pose
        error per plausible range) and the direction (the right singular vector, one column
        per parameter); ``correlation``: the parameters' correlation matrix, were all four
        fitted.
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    weights = _weights(weights, L_d)
    if scales is None:
        ranges = geometry_ranges()
        scales = (ranges["high"] - ranges["low"]).loc[list(GEOMETRY_PARAMETERS)].to_numpy(dtype=float)
    scales = real_array("scales", scales)
    if scales.shape != (len(GEOMETRY_PARAMETERS),) or not np.all(scales > 0):
        raise ValueError(f"scales must be {len(GEOMETRY_PARAMETERS)} positive numbers, one per parameter of "
                         f"{GEOMETRY_PARAMETERS}; got {scales}")
    _, forward = pose_errors(poses, as_geometry(geometry).resolved(L_d), L_d=L_d, jacobian=True)
    jacobian = (forward.geometry_jacobian * weights[:, None]).reshape(-1, len(GEOMETRY_PARAMETERS))
    _, values, directions = np.linalg.svd(jacobian * scales, full_matrices=False)
    singular = pd.DataFrame(directions, columns=list(GEOMETRY_PARAMETERS))
    singular.insert(0, "singular_value", values)
    covariance = np.linalg.pinv(jacobian.T @ jacobian)
    spread = np.sqrt(np.diag(covariance))
    correlation = pd.DataFrame(covariance / np.outer(spread, spread), index=list(GEOMETRY_PARAMETERS),
                               columns=list(GEOMETRY_PARAMETERS))
    return singular, correlation
