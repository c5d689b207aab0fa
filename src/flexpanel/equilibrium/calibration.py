"""Calibration: the geometry of the real robot fitted to measured poses, with the exact Jacobian.

The equilibrium model (:func:`flexpanel.forward_kinematics`) has four geometry parameters
beyond the paper's (its defaults give the idealised robot): the platform width, a
straight clamp at the rollers and at the platform, and the stiffness ratio of the two
panels. :func:`calibrate` fits a chosen subset of them to measured poses by
:func:`scipy.optimize.least_squares`, with the exact sensitivities of the model
(``forward_kinematics(..., jacobian=True)``), and returns the fit with its standard
errors, the correlation of the parameters, the residuals per pose before and after,
and leave-one-out predictions (each pose predicted by a fit to the others).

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

from .._checks import choice, positive_scalar, real_array
from ..data import Poses, pose_arrays
from .forward import forward_kinematics
from .geometry import GEOMETRY_PARAMETERS, IDEALISED, Geometry, as_geometry
from .numerical_ik import inverse_kinematics_numerical

__all__ = ["calibrate", "identifiability", "CalibrationResult", "PARAMETER_UNITS", "pose_errors", "ik_length_errors",
           "OBJECTIVES", "pose_error_summary"]

#: What a calibration minimises: the model's pose errors at the commanded lengths ("pose"), or the percent errors
#: of the lengths the model's numerical IK returns for the measured poses ("ik_lengths", Figure 6's measure).
OBJECTIVES = ("pose", "ik_lengths")

#: Units of the parameters, for tables.
PARAMETER_UNITS = {"platform_width": "mm", "base_clamp": "mm", "platform_clamp": "mm", "stiffness_ratio": ""}
#: Typical sizes used to scale the Jacobian's columns (mm, mm, mm, 1) for the singular values.
_TYPICAL = {"platform_width": 10.0, "base_clamp": 10.0, "platform_clamp": 10.0, "stiffness_ratio": 0.1}
#: Bounds of the fit: a positive width and ratio, clamps from zero.
_BOUNDS = {"platform_width": (1e-3, np.inf), "base_clamp": (0.0, np.inf), "platform_clamp": (0.0, np.inf),
           "stiffness_ratio": (1e-3, 1e3)}


@dataclass(frozen=True)
class CalibrationResult:
    """A geometry fitted to measured poses (see :func:`calibrate`).

    Attributes
    ----------
    geometry : Geometry
        The fitted geometry: the fitted parameters' values and the others' fixed values
        (``platform_width`` in mm, never None).
    parameters : dict
        The same four values by name (``geometry.as_dict()``), for tables.
    fitted : tuple of str
        The names of the fitted parameters.
    standard_errors : dict
        Standard error of each fitted parameter, from s^2 (J^T J)^-1 with s^2 the residual
        variance (RSS / (3n - p)).
    correlation : pandas.DataFrame
        Correlation matrix of the fitted parameters.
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
        Half the sum of squared weighted residuals (mm^2).
    success : bool
    message : str
    """

    geometry: Geometry
    parameters: dict
    fitted: tuple
    standard_errors: dict
    correlation: pd.DataFrame
    residuals: pd.DataFrame
    summary: pd.DataFrame
    loo: pd.DataFrame | None
    cost: float
    success: bool
    message: str


def _geometry(values, fitted, fixed, L_d):
    """The Geometry of the fitted ``values`` (in the order of ``fitted``) and the ``fixed`` ones (else idealised)."""
    return Geometry(**{**IDEALISED.resolved(L_d).as_dict(), **fixed, **dict(zip(fitted, values))})


def _arrays(poses):
    """The poses' columns as arrays (:func:`flexpanel.data.pose_arrays`), once: a fit evaluates them many times."""
    return poses if isinstance(poses, Poses) else pose_arrays(poses)


def pose_errors(poses, geometry, *, L_d, jacobian=False):
    """The model at each pose's commanded lengths, minus the measured pose: (dx, dz, dbeta) in mm, mm, rad.

    ``poses``: a table as :func:`flexpanel.load_table1`, or its :func:`flexpanel.data.pose_arrays`;
    ``geometry``: a :class:`flexpanel.Geometry` (None: the idealised robot).

    Returns
    -------
    (errors, forward) : (ndarray, shape (n, 3), ForwardResult)
    """
    p = _arrays(poses)
    forward = forward_kinematics(p.L_a, p.L_b, L_d=L_d, jacobian=jacobian, geometry=geometry)
    if not np.all(forward.success):
        raise ValueError(f"the forward model fails at the poses' lengths with geometry {geometry}: {forward.message}")
    errors = np.stack([forward.x_M - p.x_M, forward.z_M - p.z_M, forward.beta - p.beta], axis=-1)
    return errors, forward


def ik_length_errors(poses, geometry, *, L_d, weights=None, jacobian=False):
    """The model's numerical IK of each measured pose (full pose), minus the commanded lengths, in percent.

    ``geometry``: a :class:`flexpanel.Geometry` (None: the idealised robot).

    Returns
    -------
    errors : ndarray, shape (n, 2)
        100 (L_IK - L) / L for L_a and L_b.
    d_errors : ndarray, shape (n, 2, 4), only with ``jacobian``
        Their derivatives with respect to the geometry parameters (order
        :data:`~flexpanel.equilibrium.forward.GEOMETRY_PARAMETERS`). The lengths L minimise
        |W r|^2, r = pose(L, g) - target, so that G(L, g) = J_L^T W^2 r = 0 and
        dL/dg = -(dG/dL)^-1 dG/dg (implicit functions), with
        dG/dL = J_L^T W^2 J_L + sum_m (W^2 r)_m d^2 pose_m / dL^2 and
        dG/dg = J_L^T W^2 J_g + sum_m (W^2 r)_m d^2 pose_m / dL dg: the second derivatives by
        central differences (step :data:`_LENGTH_STEP`) of the model's exact Jacobians. (The
        first terms alone are Gauss-Newton's, exact only where the model reaches the pose: a
        few percent off at Table 1's poses, which lie off the reachable surface.)
    """
    p = _arrays(poses)
    weights = _weights(weights, L_d)
    ik = inverse_kinematics_numerical(p.x_M, p.z_M, p.beta, L_d=L_d, angle_weight=weights[2] / weights[0],
                                      xtol=_IK_XTOL, ftol=_IK_FTOL, geometry=geometry)
    if not np.all(ik.success):
        raise ValueError(f"the numerical IK fails for a measured pose with geometry {geometry}: {ik.message}")
    commanded = np.stack([p.L_a, p.L_b], axis=-1)
    lengths = np.stack([ik.L_a, ik.L_b], axis=-1)
    errors = 100 * (lengths - commanded) / commanded
    if not jacobian:
        return errors
    forward = forward_kinematics(ik.L_a, ik.L_b, L_d=L_d, jacobian=True, initial=ik.forward, geometry=geometry)
    w2 = (weights**2)[None, :]
    weighted = w2 * np.stack([forward.x_M - p.x_M, forward.z_M - p.z_M, forward.beta - p.beta], axis=-1)  # W^2 r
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
    d_lengths = -np.linalg.solve(d_lengths_L, d_lengths_g)  # (n, 2, 4)
    return errors, 100 * d_lengths / commanded[..., None]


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


def _fit(poses, fitted, fixed, start, weights, L_d, objective="pose"):
    """least_squares on the objective's residuals, with the model's exact geometry Jacobian."""
    columns = [GEOMETRY_PARAMETERS.index(name) for name in fitted]
    poses = _arrays(poses)
    cache = {}

    def evaluate(values):
        key = values.tobytes()
        if key not in cache:
            cache.clear()
            geometry = _geometry(values, fitted, fixed, L_d)
            if objective == "pose":
                errors, forward = pose_errors(poses, geometry, L_d=L_d, jacobian=True)
                residual, jacobian = errors * weights, forward.geometry_jacobian * weights[:, None]  # (n, 3, 4)
            else:
                residual, jacobian = ik_length_errors(poses, geometry, L_d=L_d, weights=weights, jacobian=True)
            cache[key] = (residual.ravel(), jacobian[..., columns].reshape(-1, len(fitted)))
        return cache[key]

    bounds = np.array([_BOUNDS[name] for name in fitted]).T
    # A start on a bound (a clamp of 0) can end the trust-region iteration at once: start a tenth of a
    # typical size inside.
    inside = np.array([0.1 * _TYPICAL[name] for name in fitted])
    start = np.clip(start, bounds[0] + inside, bounds[1])
    scale = np.array([_TYPICAL[name] for name in fitted])
    solution = least_squares(lambda v: evaluate(v)[0], start, jac=lambda v: evaluate(v)[1], bounds=bounds,
                             x_scale=scale, xtol=1e-10, ftol=1e-10, gtol=1e-10)
    solution.x, solution.fun, solution.jac = _polished(evaluate, solution.x, bounds, scale)
    solution.cost = 0.5 * float(solution.fun @ solution.fun)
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
        Also predict each pose with the parameters fitted to the other poses.
    start : dict, optional
        Starting values of fitted parameters (default: the idealised robot's, a clamp a
        millimetre inside its bound); a good start saves iterations, not accuracy.

    Returns
    -------
    CalibrationResult

    Raises
    ------
    ValueError
        For an unknown or repeated parameter, bad weights, or a forward model that fails
        at a pose's lengths.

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
    fitted = tuple(fit)
    for name in fitted:
        choice("fit", name, GEOMETRY_PARAMETERS)
    if not fitted or len(set(fitted)) != len(fitted):
        raise ValueError(f"fit must name one or more different parameters of {GEOMETRY_PARAMETERS}; got {fitted}")
    fixed = dict(fixed or {})
    for name in fixed:
        choice("fixed", name, GEOMETRY_PARAMETERS)
        if name in fitted:
            raise ValueError(f"{name} is both fitted and fixed")
    weights = _weights(weights, L_d)
    choice("objective", objective, OBJECTIVES)
    start_geometry = _geometry([], (), fixed, L_d)
    before, _ = pose_errors(poses, start_geometry, L_d=L_d)
    for name in dict(start or {}):
        if name not in fitted:
            raise ValueError(f"start names {name!r}, which is not fitted (fit = {fitted})")
    start = np.array([{**start_geometry.as_dict(), **(start or {})}[name] for name in fitted], dtype=float)

    solution = _fit(poses, fitted, fixed, start, weights, L_d, objective)
    geometry = _geometry(solution.x, fitted, fixed, L_d)
    after, _ = pose_errors(poses, geometry, L_d=L_d)
    n_residuals, n_parameters = solution.fun.size, len(fitted)
    variance = 2 * solution.cost / max(n_residuals - n_parameters, 1)
    jacobian = solution.jac
    covariance = variance * np.linalg.pinv(jacobian.T @ jacobian)
    errors = np.sqrt(np.diag(covariance))
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = covariance / np.outer(errors, errors)

    rows = {"before": before, "after": after}
    loo = None
    if leave_one_out:
        predicted, refits = np.empty_like(after), []
        for i in range(len(poses)):
            others = poses.drop(index=poses.index[i])
            refit = _fit(others, fitted, fixed, solution.x, weights, L_d, objective)
            refits.append(dict(zip(fitted, refit.x)))
            predicted[i] = pose_errors(poses.iloc[[i]], _geometry(refit.x, fitted, fixed, L_d), L_d=L_d)[0][0]
        loo = pd.concat([_frame(predicted), pd.DataFrame(refits)], axis=1)
        rows["leave-one-out"] = predicted
    residuals = pd.concat([_frame(after), _frame(before, "_before")], axis=1)
    return CalibrationResult(
        geometry=geometry, parameters=geometry.as_dict(), fitted=fitted, standard_errors=dict(zip(fitted, errors)),
        correlation=pd.DataFrame(correlation, index=list(fitted), columns=list(fitted)),
        residuals=residuals, summary=pose_error_summary(rows), loo=loo, cost=float(solution.cost),
        success=bool(solution.success), message=str(solution.message),
    )


def identifiability(poses, *, L_d, geometry=None, weights=None):
    """Which geometry parameters a set of poses can tell apart: the scaled Jacobian's singular values.

    The weighted pose errors' Jacobian with respect to all four parameters, at ``geometry``
    (a :class:`flexpanel.Geometry`; default the idealised robot), each column scaled by a typical size of its
    parameter (10 mm for the lengths, 0.1 for the stiffness ratio). A singular value
    near zero is a combination of parameters the poses cannot see; the correlation of
    all four (from the same Jacobian) names which ones are confounded.

    Returns
    -------
    (singular, correlation) : (pandas.DataFrame, pandas.DataFrame)
        ``singular``: per singular value (largest first) its value (mm per typical step)
        and the direction (the right singular vector, one column per parameter);
        ``correlation``: the parameters' correlation matrix, were all four fitted.
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    weights = _weights(weights, L_d)
    _, forward = pose_errors(poses, as_geometry(geometry).resolved(L_d), L_d=L_d, jacobian=True)
    jacobian = (forward.geometry_jacobian * weights[:, None]).reshape(-1, len(GEOMETRY_PARAMETERS))
    scaled = jacobian * np.array([_TYPICAL[name] for name in GEOMETRY_PARAMETERS])
    _, values, directions = np.linalg.svd(scaled, full_matrices=False)
    singular = pd.DataFrame(directions, columns=list(GEOMETRY_PARAMETERS))
    singular.insert(0, "singular_value", values)
    information = jacobian.T @ jacobian
    covariance = np.linalg.pinv(information)
    spread = np.sqrt(np.diag(covariance))
    correlation = pd.DataFrame(covariance / np.outer(spread, spread), index=list(GEOMETRY_PARAMETERS),
                               columns=list(GEOMETRY_PARAMETERS))
    return singular, correlation
