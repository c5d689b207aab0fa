"""Numerical inverse kinematics: the panel lengths whose equilibrium pose best matches a target.

The closed form of Eqs 18-22 (:func:`flexpanel.inverse_kinematics`) rests on two
approximations (Eqs 19 and 20). This module inverts the forward model itself
(:func:`flexpanel.forward_kinematics`, Eqs 1-10 as an equilibrium): it finds
(L_a, L_b) such that the model's platform pose matches the target, by least squares,

    minimise  (x_FK - x_M)^2 + (z_FK - z_M)^2 + w^2 (beta_FK - beta)^2,

with the angle weighted by a length w (default L_d/2, see below), or, fitting the
position only, (x_FK, z_FK) = (x_M, z_M): two equations in two unknowns, the tip
angle then being whatever the model gives there.

Why w = L_d/2: the platform's end points are A, B = M +- (L_d/2)(sin beta, cos beta)
(Eqs 9-10), so (|dA|^2 + |dB|^2)/2 = |dM|^2 + (L_d/2)^2 (2 sin(dbeta/2))^2. With
w = L_d/2 the objective is, to first order in the angle error, the mean squared
error of the two points an optical tracker measures (the paper's experiment).

Method: Levenberg-Marquardt with a central-difference Jacobian, started from the
closed form (with k = L_d, the constant-curvature model's own k). Each iteration
evaluates the trial lengths and their four finite-difference neighbours in one
batched forward_kinematics call, warm-started from the previous call; a batch of
target poses is solved together, each pose with its own damping and its own
convergence test.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .._checks import count, positive_array, positive_scalar, real_array, unwrap
from ..backbone.arc import backbone_arc
from ..backbone.ik import inverse_kinematics
from .forward import ForwardResult, batch_message, forward_kinematics

__all__ = ["NumericalIKResult", "inverse_kinematics_numerical", "NUMERICAL_IK_STATUS"]

#: Meaning of ``NumericalIKResult.status``.
NUMERICAL_IK_STATUS = {
    0: "converged",
    1: "not converged: maximum number of iterations reached",
    2: "failed: the forward model does not converge at the starting lengths",
    3: "not converged: no step reduces the pose error (damping exhausted)",
}

# Central-difference step, relative to L_d: 5e-5 L_d is about 0.01 mm for the paper's
# robot. The Jacobian's truncation error is then ~1e-9 and the forward model's own
# error (~1e-10 mm) divided by the step ~1e-8. That accuracy matters for a target the
# model cannot reach (a measured pose): the least-squares lengths are off by about
# (Jacobian error) x (pose error), which forward differences (~1e-6) would make
# 1e-5 mm per mm of pose error.
_RELATIVE_STEP = 5e-5
# Levenberg-Marquardt damping: none while steps succeed (Gauss-Newton), raised
# tenfold from this value after each rejected step, and a failure beyond the limit.
_DAMPING_START = 1e-3
_DAMPING_LIMIT = 1e10


@dataclass(frozen=True)
class NumericalIKResult:
    """The panel lengths for each target pose (see :func:`inverse_kinematics_numerical`).

    Arrays have the broadcast shape of the target (numpy scalars for a single pose).

    Attributes
    ----------
    L_a, L_b : ndarray
        Panel lengths, mm: the solution, or the last iterate where ``success`` is
        False (nan if the forward model failed at the start).
    success : ndarray of bool
    status : ndarray of int
        Key of :data:`NUMERICAL_IK_STATUS`.
    message : str
        Summary over the batch.
    x_M, z_M, beta : ndarray
        The pose the forward model reaches with (L_a, L_b): mm, mm, rad.
    pose_error : ndarray, shape (..., 3)
        (x_M, z_M, beta) reached minus the target (mm, mm, rad); the angle entry is
        nan when only the position was fitted.
    residual : ndarray
        The minimised norm, sqrt(dx^2 + dz^2 + w^2 dbeta^2), mm (w the angle
        weight; no angle term when fitting the position only). Zero for a pose the
        model reaches; for a full pose (three numbers, two inputs) generally not.
    nit : ndarray of int
        Levenberg-Marquardt iterations (one trial step each).
    nfev : int
        Batched forward_kinematics calls made (each evaluates every pose still
        iterating at five pairs of lengths): the start (unless warm-started from a
        previous result) plus one per iteration.
    jacobian : ndarray, shape (..., 3, 2)
        d(x_M, z_M, beta)/d(L_a, L_b) of the model at (L_a, L_b) (mm/mm and rad/mm),
        by central differences.
    forward : ForwardResult
        The forward model at (L_a, L_b), for warm-starting the next call.
    """

    L_a: np.ndarray
    L_b: np.ndarray
    success: np.ndarray
    status: np.ndarray
    message: str
    x_M: np.ndarray
    z_M: np.ndarray
    beta: np.ndarray
    pose_error: np.ndarray
    residual: np.ndarray
    nit: np.ndarray
    nfev: int
    jacobian: np.ndarray
    forward: ForwardResult


def _pose_arrays(value, leading):
    """Whether ``value`` is an array (or a tuple of arrays) whose leading axes have shape ``leading``."""
    if isinstance(value, np.ndarray):
        return value.shape[: len(leading)] == leading
    if isinstance(value, np.generic):
        return leading == ()
    if isinstance(value, tuple):
        return bool(value) and all(_pose_arrays(item, leading) for item in value)
    return False


def _map_arrays(result, function, leading):
    """A ForwardResult with ``function`` applied to every pose array (leading axes ``leading``).

    Tuples of pose arrays (the forward model's warm-start data) are mapped item by item.
    """
    changes = {}
    for field in dataclasses.fields(result):
        value = getattr(result, field.name)
        if _pose_arrays(value, leading):
            if isinstance(value, tuple):
                changes[field.name] = tuple(function(np.asarray(item)) for item in value)
            else:
                changes[field.name] = function(np.asarray(value))
    return dataclasses.replace(result, **changes)


def _broadcast_poses(result, old, shape):
    """The pose arrays of a ForwardResult (pose shape ``old``) broadcast to ``shape`` and flattened."""
    n_poses = int(np.prod(shape, dtype=int))

    def flattened(value):
        trailing = value.shape[len(old):]
        return np.broadcast_to(value, shape + trailing).reshape((n_poses,) + trailing)

    return _map_arrays(result, flattened, old)


#: Rows of a stacked evaluation: the lengths, then L_a -+ step, then L_b -+ step.
_STENCIL = np.array([[0.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]])
_ROWS = len(_STENCIL)


def _stacked_evaluation(lengths, step, L_d, initial):
    """forward_kinematics at lengths (n, 2) and at its central-difference neighbours: shape (5, n)."""
    L_a = lengths[:, 0] + step * _STENCIL[:, :1]
    L_b = lengths[:, 1] + step * _STENCIL[:, 1:]
    return forward_kinematics(L_a, L_b, L_d=L_d, initial=initial)


def _poses(evaluation):
    """(x_M, z_M, beta) of a forward result, stacked on a last axis."""
    return np.stack([evaluation.x_M, evaluation.z_M, evaluation.beta], axis=-1)


def _pose_jacobian(poses, step):
    """d(x_M, z_M, beta)/d(L_a, L_b), (n, 3, 2), by central differences from stacked poses (5, n, 3)."""
    with np.errstate(invalid="ignore"):  # nan rows of failed evaluations stay nan
        return np.stack([poses[2] - poses[1], poses[4] - poses[3]], axis=-1) / (2 * step)


def inverse_kinematics_numerical(
    x_M, z_M, beta, *, L_d, initial=None, k=None, angle_weight=None, xtol=1e-9, ftol=1e-14, max_iter=30
):
    """Panel lengths (L_a, L_b) whose forward-model pose best matches a target pose.

    Least squares of :func:`flexpanel.forward_kinematics`'s platform pose (Eqs 1-10)
    against the target, by Levenberg-Marquardt (module docstring): for a full pose,
    minimise dx^2 + dz^2 + (w dbeta)^2 with w = ``angle_weight``; with ``beta=None``,
    solve x_FK = x_M, z_FK = z_M (two equations, two unknowns).

    Parameters
    ----------
    x_M, z_M : float or array_like
        Target platform midpoint (mm). Broadcast with beta.
    beta : float, array_like or None
        Target tip angle (rad), or None to fit the position only (the tip angle then
        follows from the model: the ``beta`` of the result).
    L_d : float, keyword-only
        Panel separation (mm), > 0.
    initial : NumericalIKResult or (L_a, L_b), optional
        Start here. A previous result (a trajectory's previous pose) also lends its
        pose and Jacobian, so that the first step needs no new evaluation, and
        warm-starts the forward model (a result with failed poses only warm-starts
        the forward model; one whose lengths are nan cannot be a start). Default: the closed form,
        :func:`flexpanel.inverse_kinematics` with ``k``; for the position only, with
        beta the end angle of the backbone arc through (x_M, z_M).
    k : float, optional
        Eq 20's k (mm/rad) for the closed-form start; default L_d (the
        constant-curvature model's k, see :func:`flexpanel.constant_curvature_pose`).
    angle_weight : float, optional
        w (mm/rad), > 0; default L_d/2, which makes the objective the mean squared
        error of the platform's end points A and B, to first order.
    xtol : float
        Converged when the next step changes neither length by more than this (mm)...
    ftol : float
        ... or when it would reduce the squared pose error by less than this fraction
        (a target the model cannot reach exactly: the error is at its minimum, and
        steps below the forward model's accuracy cannot reduce it further).
    max_iter : int
        Iterations at most (each one batched forward_kinematics call).

    Returns
    -------
    NumericalIKResult
        ``L_a``, ``L_b`` (mm), ``success``, ``status``, ``message``, the reached pose
        ``x_M``, ``z_M``, ``beta``, ``pose_error``, ``residual`` (mm), ``nit`` and
        ``forward``.

    Raises
    ------
    ValueError
        Naming the input: non-finite targets; L_d, k, angle_weight, xtol or ftol not
        a positive number; max_iter not a positive integer, starting lengths <= 0, or a target
        the closed-form start refuses (see :func:`flexpanel.inverse_kinematics`).

    Notes
    -----
    A pose whose iteration fails has ``success`` False and a nonzero ``status``; the
    other poses of a batch are unaffected. The lengths are exact for the model only
    to the forward model's own accuracy (about 1e-10 mm) plus ``xtol``.

    Examples
    --------
    Lengths back from a pose the model reaches (here made from L_a = 300, L_b = 200 mm):

    >>> from flexpanel import forward_kinematics
    >>> pose = forward_kinematics(300.0, 200.0, L_d=210.0)
    >>> result = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=210.0)
    >>> print(f"L_a = {result.L_a:.6f} mm, L_b = {result.L_b:.6f} mm, {result.message}")
    L_a = 300.000000 mm, L_b = 200.000000 mm, converged

    A measured pose (Table 1, L_a = 200, L_b = 150 mm) is not exactly a model pose:
    the least-squares lengths leave a pose error.

    >>> fit = inverse_kinematics_numerical(174.06, -120.79, np.radians(13.38), L_d=210.0)
    >>> print(f"L_a = {fit.L_a:.2f} mm, L_b = {fit.L_b:.2f} mm, residual {fit.residual:.2f} mm")
    L_a = 197.35 mm, L_b = 152.82 mm, residual 3.53 mm

    Position only: the model's tip angle comes with it.

    >>> at = inverse_kinematics_numerical(174.06, -120.79, None, L_d=210.0)
    >>> print(f"L_a = {at.L_a:.2f} mm, L_b = {at.L_b:.2f} mm, beta = {np.degrees(at.beta):.2f} deg")
    L_a = 194.02 mm, L_b = 156.01 mm, beta = 10.37 deg
    """
    x_M = real_array("x_M", x_M)
    z_M = real_array("z_M", z_M)
    position_only = beta is None
    beta = np.zeros(()) if position_only else real_array("beta", beta)
    L_d = positive_scalar("L_d", L_d)
    k = L_d if k is None else positive_scalar("k", k)
    weight = L_d / 2 if angle_weight is None else positive_scalar("angle_weight", angle_weight)
    xtol, ftol = positive_scalar("xtol", xtol), positive_scalar("ftol", ftol)
    count("max_iter", max_iter, 1)
    x_M, z_M, beta = np.broadcast_arrays(x_M, z_M, beta)
    shape = x_M.shape
    n_poses = int(np.prod(shape, dtype=int))

    previous = initial if isinstance(initial, NumericalIKResult) else None
    if initial is None:
        start_beta = backbone_arc(x_M, z_M, L_d).theta if position_only else beta
        start = inverse_kinematics(x_M, z_M, start_beta, k=k, L_d=L_d)
    elif previous is not None:
        start = (previous.L_a, previous.L_b)
    else:
        try:
            start = tuple(initial)
        except TypeError:
            raise ValueError(f"initial must be a NumericalIKResult or a pair (L_a, L_b); got initial = {initial!r}") from None
        if len(start) != 2:
            raise ValueError(f"initial must be a pair (L_a, L_b); got {len(start)} items")
    start_a, start_b = positive_array("initial L_a", start[0]), positive_array("initial L_b", start[1])
    try:
        start_a, start_b = (np.broadcast_to(value, shape).reshape(n_poses) for value in (start_a, start_b))
    except ValueError:
        raise ValueError(f"initial lengths of shape {np.shape(start[0])} do not broadcast to the target shape {shape}") from None

    columns = [x_M, z_M] if position_only else [x_M, z_M, beta]
    target = np.stack([np.reshape(column, n_poses) for column in columns], axis=-1)  # (n, m)
    scale = np.array([1.0, 1.0, weight])[: target.shape[1]]  # the angle weighted by a length
    lengths = np.stack([start_a, start_b], axis=-1).astype(float)
    step = _RELATIVE_STEP * L_d
    status, nit = np.ones(n_poses, dtype=int), np.zeros(n_poses, dtype=int)

    if previous is not None and np.all(previous.success):
        # Warm start from a previous solution: its pose and Jacobian at these lengths
        # are known, so the first step needs no new evaluation.
        old = np.shape(previous.L_a)
        base = _broadcast_poses(previous.forward, old, shape)
        pose_jacobian = np.broadcast_to(previous.jacobian, shape + (3, 2)).reshape(n_poses, 3, 2).copy()
        evaluation = _map_arrays(base, lambda value: np.broadcast_to(value, (_ROWS,) + value.shape), (n_poses,))
        nfev = 0
    else:
        forward_start = None if previous is None else _broadcast_poses(previous.forward, np.shape(previous.L_a), shape)
        evaluation = _stacked_evaluation(lengths, step, L_d, forward_start)
        nfev = 1
        failed_start = ~evaluation.success.all(axis=0)
        status[failed_start] = 2
        lengths[failed_start] = np.nan
        base = _map_arrays(evaluation, lambda value: value[0], (_ROWS, n_poses))  # the model at `lengths`
        pose_jacobian = _pose_jacobian(_poses(evaluation), step)
    poses = _poses(base)

    active = np.flatnonzero(status != 2)
    if active.size < n_poses:
        evaluation = _map_arrays(evaluation, lambda value: value[:, active], (_ROWS, n_poses))
    damping = np.zeros(active.size)
    for iteration in range(1, max_iter + 1):
        current = (poses[active, : scale.size] - target[active]) * scale
        jacobian = pose_jacobian[active, : scale.size] * scale[:, None]
        delta = _damped_gauss_newton_step(jacobian, current, damping)
        # Converged: a step below xtol, or one that would hardly reduce the squared error
        # (a target the model cannot reach exactly: the error is then at its minimum).
        squared_error = np.sum(current**2, axis=1)
        predicted = squared_error - np.sum((current + np.einsum("nmi,ni->nm", jacobian, delta)) ** 2, axis=1)
        converged = (np.abs(delta).max(axis=1) <= xtol) | (predicted <= ftol * squared_error)
        stalled = ~converged & ((damping > _DAMPING_LIMIT) | ~np.isfinite(delta).all(axis=1))
        status[active[converged]] = 0
        status[active[stalled]] = 3
        keep = ~(converged | stalled)
        if not keep.all():
            active, damping, delta, squared_error = active[keep], damping[keep], delta[keep], squared_error[keep]
            evaluation = _map_arrays(evaluation, lambda value: value[:, keep], (_ROWS, keep.size))
        if active.size == 0:
            break
        trial = lengths[active] + delta
        positive = (trial > 0).all(axis=1)
        trial[~positive] = lengths[active][~positive]  # refused below; keeps forward_kinematics' input valid
        nit[active] = iteration
        # One batched call: the trial lengths and their four neighbours, warm-started from the last call.
        evaluation = _stacked_evaluation(trial, step, L_d, evaluation)
        nfev += 1
        trial_poses = _poses(evaluation)
        trial_error = np.sum(((trial_poses[0, :, : scale.size] - target[active]) * scale) ** 2, axis=1)
        better = positive & evaluation.success.all(axis=0) & (trial_error < squared_error)
        # Accepted steps move on (and relax the damping); rejected ones raise it.
        accepted = active[better]
        lengths[accepted] = trial[better]
        poses[accepted] = trial_poses[0, better]
        pose_jacobian[accepted] = _pose_jacobian(trial_poses, step)[better]
        base = _replace_poses(base, evaluation, accepted, better)
        damping = np.where(better, damping / 10, np.maximum(_DAMPING_START, damping * 10))
        damping[damping < _DAMPING_START] = 0.0

    return _result(lengths, base, poses, pose_jacobian, target, scale, status, nit, nfev, shape)


def _damped_gauss_newton_step(jacobian, residual, damping):
    """Levenberg-Marquardt step -(J^T J + damping diag(J^T J))^-1 J^T r, per pose (2 x 2, explicitly).

    A singular system gives a non-finite step (reported as stalled), not an exception.
    """
    normal = np.einsum("nmi,nmj->nij", jacobian, jacobian)
    gradient = np.einsum("nmi,nm->ni", jacobian, residual)
    a = normal[:, 0, 0] * (1 + damping)
    d = normal[:, 1, 1] * (1 + damping)
    b = normal[:, 0, 1]
    with np.errstate(all="ignore"):
        determinant = a * d - b * b
        return -np.stack([d * gradient[:, 0] - b * gradient[:, 1], a * gradient[:, 1] - b * gradient[:, 0]], axis=1) / determinant[:, None]


def _replace_poses(base, evaluation, where, rows):
    """``base`` (n poses) with the poses ``where`` taken from row 0 of ``evaluation`` (its poses ``rows``)."""
    if where.size == 0:
        return base

    def replaced(old, new):
        old = np.array(old)
        old[where] = np.asarray(new)[0][rows]
        return old

    n_poses = base.beta.shape[0]
    changes = {}
    for field in dataclasses.fields(base):
        value, new = getattr(base, field.name), getattr(evaluation, field.name)
        if _pose_arrays(value, (n_poses,)) and _pose_arrays(new, (_ROWS, rows.size)):
            if isinstance(value, tuple):
                changes[field.name] = tuple(replaced(old, item) for old, item in zip(value, new))
            else:
                changes[field.name] = replaced(value, new)
        elif value is None and _pose_arrays(new, (_ROWS, rows.size)) and where.size == n_poses:
            changes[field.name] = tuple(np.asarray(item)[0][rows] for item in new)  # every pose replaced
        elif isinstance(value, tuple) or isinstance(new, tuple):
            changes[field.name] = None  # warm-start data that no longer matches: start without it
    return dataclasses.replace(base, **changes)


def _result(lengths, base, poses, pose_jacobian, target, scale, status, nit, nfev, shape):
    """Assemble the NumericalIKResult in the target's shape."""
    error = np.full(poses.shape, np.nan)
    error[:, : scale.size] = poses[:, : scale.size] - target
    residual = np.sqrt(np.sum((error[:, : scale.size] * scale) ** 2, axis=1))
    success = status == 0
    message = batch_message(status, NUMERICAL_IK_STATUS)
    shaped = lambda value: unwrap(value.reshape(shape + value.shape[1:]))  # noqa: E731
    return NumericalIKResult(
        L_a=shaped(lengths[:, 0]),
        L_b=shaped(lengths[:, 1]),
        success=shaped(success),
        status=shaped(status),
        message=message,
        x_M=shaped(poses[:, 0]),
        z_M=shaped(poses[:, 1]),
        beta=shaped(poses[:, 2]),
        pose_error=shaped(error),
        residual=shaped(residual),
        nit=shaped(nit),
        nfev=nfev,
        jacobian=shaped(pose_jacobian),
        forward=_map_arrays(base, lambda value: value.reshape(shape + value.shape[1:])[()], (lengths.shape[0],)),
    )
