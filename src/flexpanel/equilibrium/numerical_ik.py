"""Numerical inverse kinematics: the panel lengths whose equilibrium pose best matches a target.

The closed form of Eqs 18-22 (:func:`flexpanel.inverse_kinematics`) rests on two
approximations (Eqs 19 and 20). This module inverts the forward model itself
(:func:`flexpanel.forward_kinematics`, Eqs 1-10 as an equilibrium, with its geometry
options): it finds (L_a, L_b) such that the model's platform pose matches the target,
by least squares,

    minimise  (x_FK - x_M)^2 + (z_FK - z_M)^2 + w^2 (beta_FK - beta)^2,

with the angle weighted by a length w (default L_d/2, see below), or, fitting the
position only, (x_FK, z_FK) = (x_M, z_M): two equations in two unknowns, the tip
angle then being whatever the model gives there.

Why w = L_d/2: the platform's end points are A, B = M +- (L_d/2)(sin beta, cos beta)
(Eqs 9-10), so (|dA|^2 + |dB|^2)/2 = |dM|^2 + (L_d/2)^2 (2 sin(dbeta/2))^2. With
w = L_d/2 the objective is, to first order in the angle error, the mean squared
error of the two points an optical tracker measures (the paper's experiment).

Method: Levenberg-Marquardt (Gauss-Newton while its steps succeed) with the exact
Jacobian of the model, iterated on the forward model's collocation unknowns and the
lengths together. Write u for the forward model's unknowns (the panels' nodal angles,
beta and the force), R(u, lam) = 0 for its equations at the elastic lengths lam, and
h(u, lam) for the pose. At an iterate (u, lam), one evaluation of R and its Jacobian
gives, with the forward model's block elimination (:func:`flexpanel.equilibrium.forward.linear_solve`):

- the Newton step at fixed lengths, du_0 = -R_u^-1 R;
- the derivatives of the equilibrium with respect to the lengths, du/dlam = -R_u^-1 R_lam
  (the implicit-function theorem; at a solution, exactly those of the model);
- so the linearised pose at lam + dlam, h~ + J dlam, with h~ = h + h_u du_0 (the pose
  after the Newton correction) and J = h_lam + h_u du/dlam (the pose Jacobian).

The Levenberg-Marquardt step dlam minimises |S (h~ + J dlam - target)|^2 + damping
(S = diag(1, 1, w)), and u moves by du_0 + du/dlam dlam: one Newton step of the
forward model and one Gauss-Newton step of the lengths together, for the price of one
forward Newton iteration. A trial is accepted when its own h~ is closer to the target
(h~ is the equilibrium pose at the trial lengths to second order); rejected trials
raise the damping. At convergence R = 0 and J is the model's exact Jacobian, so the
fixed point is the least-squares solution of the model itself (for a target the model
reaches, its lengths).

Starts: the closed form (with k = L_d, the constant-curvature model's own k), where
Newton's method on the forward model at those lengths first runs until its step is
below 1e-3 (in the quadratic basin; the lengths then join the iteration), or a previous
solution (a trajectory's previous pose), whose pose, Jacobian and du/dlam give the first
step without any new evaluation (a first-order predictor). Along a trajectory sampled
every millimetre a pose then costs two evaluations, from the closed form about five.
A converged pose whose last step was not tiny is evaluated once more, so that its
Jacobian is the solution's (implicit-function theorem at the converged state).

Two implementations of the same iteration: a batch of targets is solved together (in
chunks of 1024 poses, with the forward model's batched block elimination), each pose
with its own damping and convergence test; one target given as numbers takes a lean
path (:func:`_solve_one`, on :class:`flexpanel.forward._DenseModel`: one dense 41 x 41
LAPACK solve per evaluation and the 2 x 2 algebra in Python floats), because numpy's
cost per call, not arithmetic, dominates a single pose. Both give the same results
(tests/test_numerical_ik_exact.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from . import forward as fk
from .._checks import SCALE_RANGE, count, flag, positive_array, positive_scalar, real_array, unwrap
from .._checks import within_scale
from ..backbone.arc import backbone_arc
from ..backbone.ik import inverse_kinematics
from .collocation import chebyshev_grid
from .forward import DEFAULT_NODES, ForwardResult, batch_message
from .geometry import Geometry, as_geometry, resolved_geometry, single_numbers
from .reliability import FOLD_TABLE, PARTNER_BAND, REACH_TOL, fold_partner_start

__all__ = ["NumericalIKResult", "inverse_kinematics_numerical", "NUMERICAL_IK_STATUS"]

#: Meaning of ``NumericalIKResult.status``.
NUMERICAL_IK_STATUS = {
    0: "converged",
    1: "not converged: maximum number of iterations reached",
    2: "failed: the forward model does not converge at the starting lengths",
    3: "not converged: no step reduces the pose error (damping exhausted)",
    4: "not reached: converged, but the pose misses the target by more than reach_tol (see residual)",
    5: "not physical: the pose at the solution is in contact or unstable (see forward.status)",
    6: "not on the primary branch: the solution is another equilibrium than forward_kinematics gives there",
}
#: Lengths closer than this (units of L_d) are the same solution, not a second one.
_SAME_SOLUTION = 1e-3
# The fold table's range of lambda_s and its smallest theta_f (theta_f rises with lambda_s):
# below PARTNER_BAND times it, inside the range, with det > 0, no partner is possible.
_FOLD_LOW, _FOLD_HIGH, _FOLD_MIN = float(FOLD_TABLE[0, 0]), float(FOLD_TABLE[-1, 0]), float(FOLD_TABLE[0, 1])
_FOLD_ROWS = [(math.log(row[0]), row[1]) for row in FOLD_TABLE.tolist()]

# Levenberg-Marquardt damping: none while steps succeed (Gauss-Newton), raised
# tenfold from this value after each rejected step, and a failure beyond the limit.
_DAMPING_START = 1e-3
_DAMPING_LIMIT = 1e10
# The equilibrium state counts as converged (error estimate, dimensionless: radians and
# units of L_d) below this, as in forward_kinematics.
_STATE_TOL = 1e-12
# Phase 1 of a cold start ends when the forward model's Newton step is below this
# (dimensionless): in the quadratic basin, the error is then about its square.
_SWITCH = 1e-3
# ... and fails (status 2) when it runs away or has not got there after this many iterations.
_START_ITERATIONS = 30
# A converged pose whose last step exceeded this (dimensionless; or xtol / L_d if that is
# coarser) is evaluated once more, so that its Jacobian is that of the solution: the
# Jacobian returned is evaluated within this distance of it (relative error about 1e-8 of each row's largest entry, measured;
# forward_kinematics(jacobian=True) at the returned lengths gives it to round-off).
_REFRESH = 3e-9
# Steps at round-off level end the iteration whatever the estimates say.
_FLOOR = 1e-14
# A trial no worse than its base within round-off (relative, and absolute for a target the model reaches)
# is accepted. So is a trial whose equilibrium is far more converged than its base's (a Newton step below
# _RELAX times the base's) and whose merit exceeds the base's by less than the base's Newton step (relative):
# the base's merit is the linear prediction h + h_u du_0, exact only to O(|du_0|^2) in the pose, and near the
# minimum no trial beats a prediction from a state still a Newton step away. Rejecting those kept the base, and
# its Newton step, until the damping ran out (a start at the solution itself then failed with status 3).
_TIE = 1e-12
_TIE_FLOOR = 1e-24
_RELAX = 0.1
# A length step is limited to this (units of L_d), and no step shortens an elastic
# part by more than half: a crude trust region for far starts.
_MAX_LENGTH_STEP = 0.25
_CHUNK = 1024


@dataclass(frozen=True)
class NumericalIKResult:
    """The panel lengths for each target pose (see :func:`inverse_kinematics_numerical`).

    Arrays have the broadcast shape of the target (numpy scalars for a single pose).

    Attributes
    ----------
    L_a, L_b : ndarray
        Panel lengths, mm (clamps included, as ``forward_kinematics`` takes them): the
        solution, or the last accepted iterate where ``success`` is False (nan if the
        forward model failed at the start).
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
        Iterations per pose: evaluations of the model's equations with their Jacobian
        (each one Newton iteration of the forward model), those of the start's forward
        solve included.
    nfev : int
        Batched evaluations of the model's equations with their Jacobian made (over all
        chunks of a large batch; the start's forward solve included).
    jacobian : ndarray, shape (..., 3, 2)
        d(x_M, z_M, beta)/d(L_a, L_b) of the model at (L_a, L_b) (mm/mm and rad/mm), by
        the implicit-function theorem at the last evaluation, which lies within
        max(3e-9 L_d, xtol) of the solution (about 1e-8 relative; the central differences before were
        ~1e-9-1e-8): ``forward_kinematics(L_a, L_b, ..., jacobian=True)`` gives it to round-off.
    forward : ForwardResult
        The forward model at (L_a, L_b), for warm-starting the next call (its
        ``jacobian`` is this ``jacobian``; its ``geometry_jacobian`` is None: call
        forward_kinematics with ``jacobian=True`` for that).
    angle_weight : float
        w, mm/rad (nan when fitting the position only).
    geometry : Geometry
        The geometry used, its platform width as a number (:meth:`flexpanel.Geometry.resolved`).
    reached : ndarray of bool
        The pose residual is at most ``reach_tol`` (mm): the model reaches the target.
        Separate from convergence: a full-pose target (three numbers for two lengths, a
        measured pose) is generally not reached but its least-squares fit converges
        (``success`` True); a position-only target that is not reached has status 4.
    position_det : ndarray
        det d(x_M, z_M)/d(L_a, L_b) at the solution (dimensionless, from ``jacobian``).
        It changes sign on the fold of the position map |theta| = theta_f(lambda_s)
        (:data:`flexpanel.equilibrium.reliability.FOLD_TABLE`); beyond the fold (det < 0)
        the same pose is reached by a second length pair on the near side.
    ambiguous : ndarray of bool
        The length pair is not unique: a second solution was found (``partner``), or the
        solution lies beyond the fold (det < 0, at a reached target).
    partner : ndarray, shape (..., 2)
        (L_a, L_b) of the second solution, mm, nan where none was found. Searched (one
        more IK run from the solution reflected across the fold, see
        :func:`flexpanel.equilibrium.reliability.fold_partner_start`) where one is
        possible: det < 0, |theta| > 0.6 theta_f, or lambda_s outside the fold table;
        never in the paper's range (|theta| <= 0.41 theta_f there, every two-solution
        target of [50, 800]^2 mm had |theta| >= 0.71 theta_f on the near side). A
        partner counts if it converges with a residual within ``reach_tol`` of the
        solution's and lengths at least 1e-3 L_d away.
    reach_tol : float
        The tolerance of ``reached``, mm.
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
    angle_weight: float = float("nan")
    geometry: Geometry | None = None
    reached: np.ndarray | None = None
    position_det: np.ndarray | None = None
    ambiguous: np.ndarray | None = None
    partner: np.ndarray | None = None
    reach_tol: float = REACH_TOL


def _closed_form_start(x_M, z_M, beta, position_only, k, L_d, base, tip):
    """Starting lengths from the closed form (Eqs 18-22), applied to the elastic parts.

    The clamps shift the pose by (c_0 + c_1 cos beta, -c_1 sin beta) (see
    :mod:`flexpanel.forward`): the closed form is applied to the target minus that
    shift, and the clamps added back to its lengths.
    """
    target = (x_M, z_M, beta)
    try:
        if position_only:
            beta = backbone_arc(x_M - base, z_M, L_d).theta
        if base or tip:
            x_M = x_M - base - tip * np.cos(beta)
            z_M = z_M + tip * np.sin(beta)
        L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    except ValueError:
        x_M, z_M, beta = target
        # x_M beyond the base clamp (Eq 15's x_M > 0) is still required, and a tip angle within a turn.
        if np.any(np.asarray(x_M) - base <= 0) or not (position_only or np.all(np.abs(beta) <= 2 * np.pi)):
            raise
        return _extended_start(x_M, z_M, beta, position_only, k, L_d, base, tip)
    return L_a + (base + tip), L_b + (base + tip)


def _extended_start(x_M, z_M, beta, position_only, k, L_d, base, tip):
    """Starting lengths where the closed form refuses the target: Eqs 18-22 beyond Eq 15's range.

    The closed form's backbone arc from M' = (c_0, -L_d/2), tangent to X, through M turns
    by 2 atan(q), q = |z_M + L_d/2| / x (x the midpoint's distance from the rollers beyond
    the base clamp); Eq 15 restricts it to q <= 1 (a quarter turn), but the arc and its
    length L_m = x (1 + q^2) atan(q) / q exist for every q, and the strongly bent targets
    beyond (beta > 90 degrees) are poses of the model too. Eqs 20-22 then give the
    lengths, with |k beta / 2| held below 0.9 L_m so that both stay positive. For a start only.
    """
    x_M, z_M, beta = np.broadcast_arrays(*(np.asarray(value, dtype=float) for value in (x_M, z_M, beta)))
    x_arc = x_M - base
    offset = z_M + L_d / 2
    q = np.abs(offset) / x_arc
    if position_only:
        beta = -2.0 * np.arctan2(offset, x_arc)
    with np.errstate(all="ignore"):
        L_m = np.where(q > 0, x_arc * (1 + q * q) * np.arctan(q) / q, x_arc)
    half = np.clip(k * beta / 2, -0.9 * L_m, 0.9 * L_m)
    clamps = base + tip
    L_a, L_b = L_m + half + clamps, L_m - half + clamps
    return (L_a[()], L_b[()]) if L_a.ndim == 0 else (L_a, L_b)


def inverse_kinematics_numerical(
    x_M, z_M, beta, *, L_d, geometry=None, initial=None, k=None, angle_weight=None, xtol=1e-9, ftol=1e-14, max_iter=30,
    n_nodes=DEFAULT_NODES, reach_tol=REACH_TOL, partner_search=True,
):
    """Panel lengths (L_a, L_b) whose forward-model pose best matches a target pose.

    Least squares of :func:`flexpanel.forward_kinematics`'s platform pose (Eqs 1-10)
    against the target, by Levenberg-Marquardt with the model's exact Jacobian
    (module docstring): for a full pose, minimise dx^2 + dz^2 + (w dbeta)^2 with
    w = ``angle_weight``; with ``beta=None``, solve x_FK = x_M, z_FK = z_M (two
    equations, two unknowns).

    Parameters
    ----------
    x_M, z_M : float or array_like
        Target platform midpoint (mm). Broadcast with beta.
    beta : float, array_like or None
        Target tip angle (rad), or None to fit the position only (the tip angle then
        follows from the model: the ``beta`` of the result).
    L_d : float, keyword-only
        Panel separation (mm), > 0.
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`, single numbers); default the
        paper's robot. The lengths returned include the clamps.
    initial : NumericalIKResult or (L_a, L_b), optional
        Start here. A previous result (a trajectory's previous pose) also lends its
        pose, Jacobian and equilibrium state, so that the first step needs no new
        evaluation (a result with failed poses, or one for another geometry, only
        lends its lengths and warm-starts the forward model; one whose lengths are nan
        cannot be a start). Default: the closed form, :func:`flexpanel.inverse_kinematics`
        with ``k`` (applied to the elastic parts); for the position only, with beta the
        end angle of the backbone arc through (x_M, z_M).
    k : float, optional
        Eq 20's k (mm/rad) for the closed-form start; default L_d (the
        constant-curvature model's k, see :func:`flexpanel.constant_curvature_pose`).
    angle_weight : float, optional
        w (mm/rad), > 0; default L_d/2, which makes the objective the mean squared
        error of the platform's end points A and B, to first order.
    xtol : float
        Converged when the error of the lengths left after the last step, estimated
        from the observed rate of convergence, is below this (mm) and the equilibrium
        has converged as in forward_kinematics...
    ftol : float
        ... or when the next step would reduce the squared pose error by less than this
        fraction (a target the model cannot reach exactly: the error is at its minimum).
    max_iter : int
        Iterations at most after the start (each one evaluation of the model's
        equations and their Jacobian for every pose still iterating).
    n_nodes : int
        Collocation nodes per panel of the forward model.
    reach_tol : float
        ``reached`` is residual <= reach_tol (mm), default 1e-6 mm: the forward model is
        accurate to ~1e-10 mm in the paper's range and xtol is 1e-9 mm, so a target the
        model reaches is met to < 1e-8 mm.
    partner_search : bool
        Look for a second length pair where one is possible (beyond or near the fold of
        the position map; never in the paper's range): ``ambiguous`` and ``partner``.

    Returns
    -------
    NumericalIKResult
        ``L_a``, ``L_b`` (mm), ``success``, ``status``, ``message``, the reached pose
        ``x_M``, ``z_M``, ``beta``, ``pose_error``, ``residual`` (mm), ``nit``,
        ``nfev``, ``jacobian``, ``forward``, ``reached``, ``position_det``,
        ``ambiguous`` and ``partner``.

    Raises
    ------
    ValueError
        Naming the input: non-finite targets; L_d, k, angle_weight, xtol, ftol or
        reach_tol not a positive number; max_iter not a positive integer, starting
        lengths <= 0 (or not longer than the clamps), or, for the closed-form start, x_M
        not beyond the base clamp or a target tip angle of more than a turn (see
        :func:`flexpanel.inverse_kinematics`).
    TypeError
        For a ``geometry`` that is not a :class:`flexpanel.Geometry` of single numbers.

    Notes
    -----
    ``success`` (status 0) means: converged, the target reached for a position-only
    target (for a full pose, the least-squares fit converged: see ``reached``), and the
    solution's pose on the primary branch and physical (:func:`flexpanel.forward_kinematics`).
    Inside the forward model's verified region (the paper's range) that is established by
    its verification; beyond it the forward model is solved at the solution's lengths,
    and the solution must be its pose (else status 6) and contact-free and stable (else
    status 5; ``forward`` then carries that pose's checks). A pose whose iteration fails
    has ``success`` False and a nonzero ``status``; the other poses of a batch are
    unaffected. The lengths are exact for the model to the forward model's own accuracy
    (about 1e-10 mm) plus ``xtol``.

    Starts: a cold start beyond the verified region (|theta| > theta_v, e.g. starting
    lengths with |L_a - L_b| > 2 L_d) starts from the forward model's primary branch
    there, which it reaches by continuation (a constant-curvature start fails or lands on
    another equilibrium there). Where the closed form refuses a target because it is beyond
    the arc's reach, |z_M + L_d/2| > x_M (Eq 15's range; tip angles beyond a quarter
    turn), or because a length comes out <= 0, the start is Eqs 18-22 on the arc beyond
    that range, with |k beta / 2| held below 0.9 L_m.

    Uniqueness: the position map (L_a, L_b) -> (x_M, z_M) folds on |theta| =
    theta_f(lambda_s) (det d(x_M, z_M)/dL = 0; rank 1 even for the full pose, so the
    tip angle does not resolve it). Beyond the fold a second length pair reaches the same
    pose; ``position_det`` gives the side, ``partner`` the other pair where found. For a
    whole range of lengths, :func:`flexpanel.equilibrium.reliability.range_is_unique`
    tells whether it is free of the fold (the paper's box [150, 400]^2 mm is).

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

    With another geometry (clamps of 10 mm at both ends, a stiffer panel B):

    >>> from flexpanel import Geometry
    >>> geometry = Geometry(base_clamp=10.0, platform_clamp=10.0, stiffness_ratio=1.2)
    >>> pose = forward_kinematics(300.0, 200.0, L_d=210.0, geometry=geometry)
    >>> back = inverse_kinematics_numerical(pose.x_M, pose.z_M, pose.beta, L_d=210.0, geometry=geometry)
    >>> print(f"L_a = {back.L_a:.6f} mm, L_b = {back.L_b:.6f} mm")
    L_a = 300.000000 mm, L_b = 200.000000 mm
    """
    if not (type(reach_tol) is float and 0.0 < reach_tol < math.inf):
        reach_tol = positive_scalar("reach_tol", reach_tol, "mm")
    if partner_search is not True:
        flag("partner_search", partner_search)
    geometry = as_geometry(geometry)
    options = dict(L_d=L_d, geometry=geometry, k=k, angle_weight=angle_weight, xtol=xtol, ftol=ftol,
                   max_iter=max_iter, n_nodes=n_nodes)
    result = _fast_path(x_M, z_M, beta, L_d, geometry, initial, k, angle_weight, xtol, ftol, max_iter, n_nodes)
    if result is None:
        result = _general(x_M, z_M, beta, initial=initial, **options)
    return _assess(result, x_M, z_M, beta, options, reach_tol, partner_search)


def _general(x_M, z_M, beta, *, L_d, geometry, initial, k, angle_weight, xtol, ftol, max_iter, n_nodes):
    """The general (batched) path of :func:`inverse_kinematics_numerical`, which also checks every input."""
    x_M = real_array("x_M", x_M)
    z_M = real_array("z_M", z_M)
    position_only = beta is None
    beta = np.zeros(()) if position_only else real_array("beta", beta)
    L_d = positive_scalar("L_d", L_d)
    for name, value in (("x_M", x_M), ("z_M", z_M)):
        within_scale(name, value, L_d, "L_d", low=0.0)
    resolved = resolved_geometry(geometry, L_d)
    width, base, tip, ratio = geometry = single_numbers(geometry, L_d)
    k = L_d if k is None else positive_scalar("k", k)
    weight = L_d / 2 if angle_weight is None else positive_scalar("angle_weight", angle_weight)
    xtol, ftol = positive_scalar("xtol", xtol), positive_scalar("ftol", ftol)
    count("max_iter", max_iter, 1)
    grid = chebyshev_grid(n_nodes)
    if x_M.shape == z_M.shape == beta.shape:
        shape = x_M.shape
    else:
        x_M, z_M, beta = np.broadcast_arrays(x_M, z_M, beta)
        shape = x_M.shape
    n_poses = int(np.prod(shape, dtype=int))

    previous = initial if isinstance(initial, NumericalIKResult) else None
    if initial is None:
        start = _closed_form_start(x_M, z_M, beta, position_only, k, L_d, base, tip)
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
    clamps = base + tip
    if clamps:
        for name, value in (("initial L_a", start_a), ("initial L_b", start_b)):
            if np.any(value <= clamps):
                raise ValueError(f"{name} must be longer than base_clamp + platform_clamp = {clamps!r}; "
                                 f"got {name} = {float(value[value <= clamps][0])!r}")

    # Everything below is dimensionless, in units of L_d (forces in units of EI_A / L_d^2).
    m = 2 if position_only else 3
    target = np.empty((n_poses, m))
    target[:, 0], target[:, 1] = np.reshape(x_M, n_poses), np.reshape(z_M, n_poses)
    target[:, :2] /= L_d
    if not position_only:
        target[:, 2] = np.reshape(beta, n_poses)
    scale = np.array([1.0, 1.0, weight / L_d])[:m]
    lam = np.empty((n_poses, 2))
    lam[:, 0], lam[:, 1] = start_a, start_b
    lam -= clamps
    lam /= L_d
    geo = np.empty((n_poses, 3))
    geo[:, 0], geo[:, 1], geo[:, 2] = width / L_d, 1.0, ratio
    offsets = (base / L_d, tip / L_d)
    L_d_batch = np.full(n_poses, L_d)
    geometry_batch = np.empty((n_poses, 4))
    geometry_batch[:] = geometry

    warm = previous is not None and np.all(previous.success) and _same_model(previous, geometry, L_d, grid)
    if warm:
        # A previous solution: its state, pose, Jacobian and du/dlam at these lengths.
        old = np.shape(previous.L_a)
        try:
            base_point = _warm_base(previous, old, shape, lam, L_d)
        except ValueError:
            raise ValueError(f"initial of shape {old} does not broadcast to the target shape {shape}") from None
    else:
        forward_start = None if previous is None else previous.forward
        try:
            phi, globals_, cold, _ = fk.initial_state(lam, L_d_batch, geo, geometry_batch, grid, forward_start, shape,
                                                      with_unusable=True)
        except ValueError:
            raise ValueError(f"initial of shape {np.shape(previous.L_a)} does not broadcast to the target shape "
                             f"{shape}") from None
        _primary_start(phi, globals_, cold, lam, start_a, start_b, L_d, geometry, geo, grid)
        base_point = None

    out = _Solution(n_poses, grid.n_nodes)
    nfev = 0
    for begin in range(0, n_poses, _CHUNK):
        part = slice(begin, begin + _CHUNK)
        if warm:
            chunk_base = {key: value[part] for key, value in base_point.items()}
            chunk_phi = chunk_globals = None
        else:
            chunk_base, chunk_phi, chunk_globals = None, phi[part], globals_[part]
        nfev += _solve_chunk(
            out, part, lam[part], geo[part], offsets, target[part], scale, grid, chunk_base, chunk_phi,
            chunk_globals, xtol / L_d, ftol, max_iter,
        )
    if previous is None:
        out.primary[:] = True
    elif previous.forward.primary is not None:
        out.primary[:] = fk.as_batch(np.asarray(previous.forward.primary, dtype=bool), shape, 0)
    return _result(out, L_d_batch, geo, geometry_batch, offsets, target, scale, grid, shape, nfev,
                   weight if not position_only else float("nan"), resolved)


def _primary_start(phi, globals_, cold, lam, start_a, start_b, L_d, geometry, geo, grid):
    """Cold starts beyond the verified region start from the primary branch (forward_kinematics there).

    A constant-curvature start there may lead the forward model to another equilibrium (or
    to none). ``phi`` and ``globals_`` are replaced in place where the forward model converges.
    """
    if not cold.any():
        return
    rows = np.flatnonzero(cold)
    limit = fk.verified_limit(lam[rows], geo[rows], grid.n_nodes)
    rows = rows[~(np.abs(lam[rows, 0] - lam[rows, 1]) <= limit)]
    if rows.size == 0:
        return
    primary = fk.forward_kinematics(start_a[rows], start_b[rows], L_d=L_d, geometry=Geometry(*geometry),
                                    n_nodes=grid.n_nodes)
    ok = np.asarray(primary.converged)
    rows = rows[ok]
    phi[rows] = np.asarray(primary.phi_nodes)[ok]
    globals_[rows, 0] = -phi[rows, 0, -1]
    globals_[rows, 1:] = np.asarray(primary.force)[ok] * L_d**2


def _assess(result, x_M, z_M, beta, options, reach_tol, partner_search):
    """``reached``, the branch and physics of solutions beyond the verified region, and uniqueness.

    Inside the verified region of :func:`flexpanel.forward_kinematics` (the paper's range) a
    converged solution is on the primary branch, contact-free and stable by the
    verification; beyond it the forward model is solved at the solution's lengths and
    must give the same state (else status 6) and a physical pose (else status 5). A
    position-only target that is not reached gets status 4. Then the partner search
    (see :class:`NumericalIKResult`).
    """
    position_only = beta is None
    L_d = float(options["L_d"])
    width, base, tip, ratio = result.geometry.values(L_d)
    clamps = base + tip
    n_nodes = options["n_nodes"]
    if np.ndim(result.L_a) == 0:
        # One pose: the common case decided in floats (inside the region, no partner possible).
        status, residual = int(result.status), float(result.residual)
        reached = residual <= reach_tol
        J = result.jacobian
        det = float(J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0])
        if status == 0:
            lam_a, lam_b = (float(result.L_a) - clamps) / L_d, (float(result.L_b) - clamps) / L_d
            theta, short = abs(lam_a - lam_b), min(lam_a, lam_b)
            inside = theta <= fk.verified_limit_one(lam_a, lam_b, width / L_d, ratio, n_nodes)
            unit = min(width / L_d, 1.0)                        # the fold table in units of min(w, L_d)
            theta, short = theta / unit, short / unit
            no_partner = det > 0 and _FOLD_LOW <= short <= _FOLD_HIGH and (
                theta <= PARTNER_BAND * _FOLD_MIN or theta <= PARTNER_BAND * _fold_theta_one(short))
            if not inside or not (no_partner or not partner_search or (position_only and not reached)):
                return _assess_arrays(result, x_M, z_M, beta, options, reach_tol, partner_search)
            if position_only and not reached:
                status = 4
        return replace(result, status=np.int64(status), success=np.bool_(status == 0),
                       message=NUMERICAL_IK_STATUS[status], reached=np.bool_(reached), position_det=np.float64(det),
                       ambiguous=np.bool_(status == 0 and reached and det < 0), partner=np.full(2, np.nan),
                       reach_tol=reach_tol)
    return _assess_arrays(result, x_M, z_M, beta, options, reach_tol, partner_search)


def _fold_theta_one(lam_short):
    """:func:`flexpanel.equilibrium.reliability.position_fold_theta` for one lambda_s in the table's range (floats)."""
    log_short = math.log(lam_short)
    for (x0, y0), (x1, y1) in zip(_FOLD_ROWS, _FOLD_ROWS[1:]):
        if log_short <= x1:
            return y0 + (y1 - y0) * (log_short - x0) / (x1 - x0)
    return _FOLD_ROWS[-1][1]


def _assess_arrays(result, x_M, z_M, beta, options, reach_tol, partner_search):
    """:func:`_assess` for any shape (flattened)."""
    position_only = beta is None
    L_d = float(options["L_d"])
    width, base, tip, ratio = result.geometry.values(L_d)
    clamps = base + tip
    shape = np.shape(result.L_a)
    n_poses = int(np.prod(shape, dtype=int))
    lengths = np.stack([np.reshape(result.L_a, n_poses), np.reshape(result.L_b, n_poses)], axis=1)
    status = np.array(np.reshape(result.status, n_poses))
    residual = np.reshape(result.residual, n_poses)
    J = np.reshape(result.jacobian, (n_poses, 3, 2))
    with np.errstate(invalid="ignore"):
        reached = residual <= reach_tol
    det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    lam = (lengths - clamps) / L_d
    geo = np.empty((n_poses, 3))
    geo[:] = (width / L_d, 1.0, ratio)
    converged = status == 0
    forward = result.forward
    with np.errstate(invalid="ignore"):
        outside = converged & ~(np.abs(lam[:, 0] - lam[:, 1]) <= fk.verified_limit(lam, geo, options["n_nodes"]))
    if outside.any():
        rows = np.flatnonzero(outside)
        primary = fk.forward_kinematics(lengths[rows, 0], lengths[rows, 1], L_d=L_d, geometry=result.geometry,
                                        n_nodes=options["n_nodes"])
        phi = np.reshape(forward.phi_nodes, (n_poses, 2, -1))[rows]
        with np.errstate(invalid="ignore"):
            same = primary.converged & (np.abs(primary.phi_nodes - phi).max(axis=(1, 2)) < 1e-6)
        status[rows[~same]] = 6
        status[rows[same & (primary.status != 0)]] = 5
        forward = _with_checks(forward, rows, primary, same, n_poses)
    if position_only:
        status[(status == 0) & ~reached] = 4
    partner = np.full((n_poses, 2), np.nan)
    if partner_search:
        unit = min(width / L_d, 1.0)                            # the fold table in units of min(w, L_d)
        search, start = fold_partner_start(lam / unit, det)
        start = start * unit
        rows = np.flatnonzero((status == 0) & search)
        if rows.size:
            targets = [np.reshape(np.broadcast_to(np.asarray(value, dtype=float), shape), n_poses)[rows]
                       for value in ((x_M, z_M) if position_only else (x_M, z_M, beta))]
            if shape == ():
                targets = [float(value[0]) for value in targets]
                starts = (float(start[rows[0], 0] * L_d + clamps), float(start[rows[0], 1] * L_d + clamps))
            else:
                starts = (start[rows, 0] * L_d + clamps, start[rows, 1] * L_d + clamps)
            other = inverse_kinematics_numerical(targets[0], targets[1], None if position_only else targets[2],
                                                 initial=starts, reach_tol=reach_tol, partner_search=False, **options)
            found = np.stack([np.ravel(other.L_a), np.ravel(other.L_b)], axis=1)
            with np.errstate(invalid="ignore"):
                good = ((np.ravel(other.status) == 0)
                        & (np.abs(found - lengths[rows]).max(axis=1) > _SAME_SOLUTION * L_d)
                        & (np.ravel(other.residual) <= residual[rows] + reach_tol))
            partner[rows[good]] = found[good]
    success = status == 0
    ambiguous = success & (np.isfinite(partner).all(axis=1) | (reached & (det < 0)))

    def shaped(value):
        return unwrap(value.reshape(shape + value.shape[1:]))

    return replace(result, status=shaped(status), success=shaped(success),
                   message=batch_message(status, NUMERICAL_IK_STATUS), reached=shaped(reached),
                   position_det=shaped(det), ambiguous=shaped(ambiguous), partner=shaped(partner), forward=forward,
                   reach_tol=reach_tol)


def _with_checks(forward, rows, primary, same, n_poses):
    """The IK's ForwardResult with the checks of ``primary`` (forward_kinematics at the solution) at ``rows``."""
    shape = np.shape(forward.x_M)
    changes = {}
    for name in ("status", "success", "self_contact", "panel_contact", "platform_contact", "stable", "stability_index",
                 "checked", "continuation_steps", "primary"):
        values = np.array(np.reshape(getattr(forward, name), n_poses))
        values[rows] = np.asarray(getattr(primary, name))
        changes[name] = values
    changes["status"][rows[~same]] = 9                          # another equilibrium than the primary branch's
    changes["success"][rows[~same]] = False
    changes["primary"][rows[~same]] = False
    changes["message"] = batch_message(changes["status"], fk.STATUS_MESSAGES)
    return replace(forward, **{key: (value if key == "message" else unwrap(value.reshape(shape)))
                               for key, value in changes.items()})


def _is_number(value):
    """A Python (or numpy) float or int that is not a bool."""
    return isinstance(value, (float, int)) and not isinstance(value, bool)


def _fast_path(x_M, z_M, beta, L_d, geometry, initial, k, angle_weight, xtol, ftol, max_iter, n_nodes):
    """One target given as numbers with valid options: the lean single-pose path; else None.

    Anything it does not take (arrays, a bad value, an initial result of another shape
    or geometry, or with failed poses) goes the general way, which also raises the errors.
    """
    position_only = beta is None
    numbers = (x_M, z_M, L_d, xtol, ftol) + (() if position_only else (beta,))
    if not all(_is_number(value) for value in numbers) or geometry.shape != ():
        return None
    optional = tuple(value for value in (k, angle_weight) if value is not None)
    if not all(_is_number(value) for value in optional):
        return None
    try:
        x_M, z_M, L_d, xtol, ftol = (float(value) for value in numbers[:5])
        beta = 0.0 if position_only else float(beta)
        width, base, tip, ratio = geometry.values(L_d)
        k = L_d if k is None else float(k)
        weight = L_d / 2 if angle_weight is None else float(angle_weight)
    except OverflowError:  # an int beyond float range: the general path refuses it by name
        return None
    low, high = SCALE_RANGE
    if not (max(abs(x_M), abs(z_M)) <= high * L_d and low * L_d <= width <= high * L_d
            and max(base, tip) <= high * L_d):
        return None
    if not (math.isfinite(x_M) and math.isfinite(z_M) and math.isfinite(beta)
            and all(0 < value < math.inf for value in (L_d, k, weight, xtol, ftol))):
        return None
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        return None
    if isinstance(n_nodes, bool) or not isinstance(n_nodes, (int, np.integer)) or n_nodes < 3:
        return None
    grid = chebyshev_grid(n_nodes)
    resolved = resolved_geometry(geometry, L_d)
    geometry = (width, base, tip, ratio)
    clamps = base + tip
    if isinstance(initial, NumericalIKResult):
        if np.shape(initial.L_a) != () or not initial.success or not _same_model(initial, geometry, L_d, grid):
            return None
    elif initial is not None:
        if not (isinstance(initial, (tuple, list)) and len(initial) == 2 and all(_is_number(v) for v in initial)):
            return None
        initial = (float(initial[0]), float(initial[1]))
        if not all(clamps < value < math.inf for value in initial):
            return None
    try:
        solution, nit = _single(x_M, z_M, beta, position_only, L_d, geometry, weight, k, initial, xtol, ftol,
                                max_iter, grid)
    except ValueError:
        return None                                             # the closed form refuses: raise the general way
    started = not isinstance(initial, NumericalIKResult) or bool(initial.forward.primary)
    return _single_result(solution, nit, fk.dense_model(grid), x_M, z_M, beta, position_only, L_d, geometry, weight,
                          started, resolved)


def _same_model(previous, geometry, L_d, grid):
    """Whether a previous result was solved for the same L_d, geometry and number of nodes."""
    continuation = previous.forward.continuation
    if continuation is None or len(continuation) != 5:
        return False
    if np.ndim(continuation[0]) == 0:                          # one pose: without array reductions
        return (np.shape(previous.forward.phi_nodes)[-1] == grid.n_nodes and float(continuation[0]) == L_d
                and tuple(continuation[4].tolist()) == tuple(geometry))
    return (
        np.shape(previous.forward.phi_nodes)[-1] == grid.n_nodes
        and np.all(np.asarray(continuation[0]) == L_d)
        and np.all(np.asarray(continuation[4]) == np.asarray(geometry))
    )


def _warm_base(previous, old, shape, lam, L_d):
    """The base point of the iteration from a previous solution (flattened to the target's poses).

    Its state and lengths, its pose (dimensionless) as the Newton-corrected pose h~, its
    Jacobian and du/dlam, and a zero Newton step: the first step needs no evaluation.
    """
    forward = previous.forward
    continuation = forward.continuation

    def flat(value, trailing):
        return fk.as_batch(np.asarray(value, dtype=float), shape, trailing)

    phi = flat(forward.phi_nodes, 2).copy()
    globals_ = np.empty((lam.shape[0], 3))
    globals_[:, 0] = -phi[:, 0, -1]                            # the state's beta (the tips' -phi)
    globals_[:, 1:] = flat(forward.force, 1) * L_d**2
    lam[:] = flat(continuation[1], 1)                         # the elastic lengths solved for, exactly
    pose = np.empty((lam.shape[0], 3))
    pose[:, 0], pose[:, 1], pose[:, 2] = flat(forward.x_M, 0) / L_d, flat(forward.z_M, 0) / L_d, flat(forward.beta, 0)
    jacobian = flat(previous.jacobian, 2).copy()
    jacobian[:, 2] *= L_d                                      # d beta / d lam
    return {
        "phi": phi, "globals": globals_, "pose": pose, "jacobian": jacobian,
        "tangent_phi": flat(continuation[2], 3), "tangent_globals": flat(continuation[3], 2),
    }


class _Solution:
    """Per-pose outputs of the chunks: lengths, state, linearisation, status and iterations."""

    def __init__(self, n_poses, n_nodes):
        self.lam = np.full((n_poses, 2), np.nan)
        self.phi = np.full((n_poses, 2, n_nodes), np.nan)
        self.globals = np.full((n_poses, 3), np.nan)
        self.jacobian = np.full((n_poses, 3, 2), np.nan)
        self.tangent_phi = np.full((n_poses, 2, n_nodes, 2), np.nan)
        self.tangent_globals = np.full((n_poses, 3, 2), np.nan)
        self.status = np.ones(n_poses, dtype=int)
        self.nit = np.zeros(n_poses, dtype=int)
        self.settle = np.zeros(n_poses, dtype=bool)            # state left at a non-converged iterate
        self.primary = np.zeros(n_poses, dtype=bool)           # the iteration started on the primary branch


def _linearise(phi, globals_, lam, geo, offsets, grid):
    """One evaluation: the Newton step at fixed lengths, du/dlam, the corrected pose h~ and J = dh/dlam.

    Returns (d_phi (M, 2, n) over all nodes, d_globals (M, 3), tangent_phi (M, 2, n, 2),
    tangent_globals (M, 3, 2), corrected pose (M, 3), J (M, 3, 2)), dimensionless.
    The pose is h = (x_M, z_M) / L_d and beta, with x_M = (x_A + x_B)/2 + c_0 + c_1 cos(beta)
    and z_M = (z_A + z_B)/2 - c_1 sin(beta) from the elastic tips (see
    :mod:`flexpanel.forward`); its derivatives are taken along the Newton step (for h~)
    and along du/dlam (for J), as in :func:`flexpanel.forward._pose_sensitivity`.
    """
    equations = fk.collocation_equations(phi, globals_, lam, geo, grid, with_jacobian=True, n_params=2)
    step_interior, d_globals, tangent_phi, tangent_globals = fk.linear_solve(equations, lam, geo, 2)
    n_poses = phi.shape[0]
    # The Newton step as a third "direction" beside the two lengths.
    directions = np.empty(tangent_phi.shape[:3] + (3,))
    directions[..., 1:] = tangent_phi
    directions[:, :, 0, 0] = 0.0
    directions[:, :, 1:-1, 0] = step_interior
    directions[:, :, -1, 0] = -d_globals[:, None, 0]
    sin, cos = np.sin(phi), np.cos(phi)
    weighted = 0.5 * lam[..., None] * grid.weights
    sin_w, cos_w = weighted * sin, weighted * cos
    base, tip = offsets
    beta = globals_[:, 0]
    pose = np.empty((n_poses, 3))
    pose[:, 0] = cos_w.sum(axis=(1, 2)) + base
    pose[:, 1] = sin_w.sum(axis=(1, 2)) - 0.5
    pose[:, 2] = beta
    change = np.empty((n_poses, 3, 3))
    change[:, 0] = -np.einsum("mpn,mpnk->mk", sin_w, directions)
    change[:, 1] = np.einsum("mpn,mpnk->mk", cos_w, directions)
    change[:, 0, 1:] += 0.5 * (cos @ grid.weights)
    change[:, 1, 1:] += 0.5 * (sin @ grid.weights)
    change[:, 2, 0] = d_globals[:, 0]
    change[:, 2, 1:] = tangent_globals[:, 0]
    if tip:
        pose[:, 0] += tip * np.cos(beta)
        pose[:, 1] -= tip * np.sin(beta)
        change[:, 0] -= (tip * np.sin(beta))[:, None] * change[:, 2]
        change[:, 1] -= (tip * np.cos(beta))[:, None] * change[:, 2]
    corrected = pose + change[..., 0]
    d_phi = directions[..., 0]
    return d_phi, d_globals, tangent_phi, tangent_globals, corrected, change[..., 1:]


def _lm_step(jacobian, residual, damping):
    """Levenberg-Marquardt step -(J^T J + damping diag(J^T J))^-1 J^T r, per pose (2 x 2, explicitly).

    Returns the step (M, 2) and the reduction of |r|^2 the linear model predicts. A
    singular system gives a non-finite step (reported as stalled), not an exception.
    """
    normal = np.einsum("nmi,nmj->nij", jacobian, jacobian)
    gradient = np.einsum("nmi,nm->ni", jacobian, residual)
    a = normal[:, 0, 0] * (1 + damping)
    d = normal[:, 1, 1] * (1 + damping)
    b = normal[:, 0, 1]
    with np.errstate(all="ignore"):
        determinant = a * d - b * b
        step = np.empty(gradient.shape)
        step[:, 0] = (b * gradient[:, 1] - d * gradient[:, 0]) / determinant
        step[:, 1] = (b * gradient[:, 0] - a * gradient[:, 1]) / determinant
        predicted = np.sum(residual**2, axis=1) - np.sum((residual + np.einsum("nmi,ni->nm", jacobian, step)) ** 2,
                                                         axis=1)
    return step, predicted


# Per-pose arrays of the iteration, compacted together as poses finish.
_BASE_KEYS = ("phi", "globals", "lam", "d_phi", "d_globals", "tangent_phi", "tangent_globals", "pose", "jacobian")


def _converged(size_state, size_length, previous_step, predicted, squared_error, length_tol, ftol):
    """The convergence test on a proposed step (arrays; :func:`_solve_one` applies it to floats); see :func:`_solve_chunk`.

    The equilibrium: the joint step is a Newton step of R(u, lam) = 0, so R is
    O(size^2) after it: the error left is C size^2 with C = 1 (about 0.5 for this
    problem, as in forward_kinematics). The lengths: Gauss-Newton converges linearly for
    a target the model does not reach, so their error left is estimated as size x rate,
    the rate from the last two steps (conservative where the convergence is quadratic);
    without a contracting history (a first step, or rate > 1/2) the step itself must be
    below the tolerance. Or the step would hardly reduce the squared pose error (ftol).
    Steps at round-off level always end the iteration.
    """
    size = np.maximum(size_state, size_length)
    with np.errstate(all="ignore"):
        rate = size / previous_step
    left_length = np.where(rate <= 0.5, size_length * rate, size_length)
    return (size <= _FLOOR) | (
        (size * size <= _STATE_TOL) & ((left_length <= length_tol) | (predicted <= ftol * squared_error))
    )


def _solve_chunk(out, part, lam, geo, offsets, target, scale, grid, base_point, phi, globals_, length_tol, ftol,
                 max_iter):
    """Solve one chunk of poses; write the results into ``out`` at ``part``. Returns the evaluations made.

    Each pose goes through two phases:

    1. (cold starts) Newton's method on the forward model at the starting lengths, from
       ``phi``, ``globals_``, until its Newton step is below 1e-3 (in the quadratic basin;
       status 2 if it runs away or does not get there in 30 iterations);
    2. the joint iteration (module docstring): at a base point (the last evaluation of
       phase 1, or ``base_point``, a previous solution's state and linearisation for a
       warm start), a Levenberg-Marquardt step in the lengths with the Newton step of
       the state; the trial it gives is evaluated, and becomes the base if its corrected
       pose is closer to the target (else the damping rises), until :func:`_converged`.
       ``max_iter`` trials at most (status 1), damping beyond 1e10 status 3.
    """
    n_poses = lam.shape[0]
    index = np.arange(n_poses)
    where = np.arange(part.start, part.start + n_poses)
    status, nit = out.status[part], out.nit[part]
    nfev = 0
    m = target.shape[1]
    damping = np.zeros(n_poses)
    previous_step = np.full(n_poses, np.inf)
    trials = np.zeros(n_poses, dtype=int)
    if base_point is None:
        state = None
        free = np.zeros(n_poses, dtype=bool)                   # phase 2 (the lengths move)
        merit = np.full(n_poses, np.inf)
        trial = (phi.copy(), globals_.copy(), lam.copy())
    else:
        state = dict(base_point)
        state["lam"] = lam
        state["d_phi"] = np.zeros_like(state["phi"])
        state["d_globals"] = np.zeros_like(state["globals"])
        free = np.ones(n_poses, dtype=bool)
        merit = np.sum(((state["pose"][:, :m] - target) * scale) ** 2, axis=1)
        trial = None
    while True:
        if trial is not None:
            t_phi, t_globals, t_lam = trial
            linear = _linearise(t_phi, t_globals, t_lam, geo, offsets, grid)
            nfev += 1
            nit[index] += 1
            new = dict(zip(_BASE_KEYS, (t_phi, t_globals, t_lam) + linear))
            with np.errstate(all="ignore"):
                t_merit = np.sum(((linear[4][:, :m] - target) * scale) ** 2, axis=1)
                finite = np.isfinite(t_merit) & np.isfinite(linear[3]).all(axis=(1, 2))
                newton_step = np.maximum(np.abs(linear[0]).max(axis=(1, 2)), np.abs(linear[1]).max(axis=1))
                finite &= np.maximum(newton_step, np.abs(t_globals).max(axis=1)) < fk.RUNAWAY
            if state is None:
                state = {key: value.copy() for key, value in new.items()}
            # Phase 1: Newton at the starting lengths until in the quadratic basin.
            starting = ~free
            switch = starting & finite & (newton_step <= _SWITCH)
            failed = starting & ~switch & (~finite | (nit[index] >= _START_ITERATIONS))
            # Phase 2: accept a better trial; a phase-1 pose always moves to its new point.
            base_newton = np.maximum(np.abs(state["d_phi"]).max(axis=(1, 2)), np.abs(state["d_globals"]).max(axis=1))
            closer = (t_merit <= merit * (1 + _TIE) + _TIE_FLOOR) | (
                (newton_step < _RELAX * base_newton) & (t_merit <= merit * (1 + base_newton)))
            better = (free & finite & closer) | starting
            if better.all():
                state = new
            elif better.any():
                for key in _BASE_KEYS:
                    state[key][better] = new[key][better]
            merit = np.where(better, t_merit, merit)
            damping = np.where(free, np.where(better, damping / 10, np.maximum(_DAMPING_START, damping * 10)), damping)
            damping[damping < _DAMPING_START] = 0.0
            previous_step = np.where(better & free, previous_step, np.inf)
            trials += free
            free |= switch
            status[index[failed]] = 2
        else:
            failed = np.zeros(index.size, dtype=bool)
        # The step from the base point: Newton at fixed lengths plus the length step.
        with np.errstate(all="ignore"):
            residual = (state["pose"][:, :m] - target) * scale
            step, predicted = _lm_step(state["jacobian"][:, :m] * scale[:, None], residual, damping)
            step[~free] = 0.0
            limit = np.minimum(_MAX_LENGTH_STEP, 0.5 * state["lam"])
            shrink = np.minimum(1.0, (limit / np.abs(step)).min(axis=1))
            step *= shrink[:, None]
            step_phi = state["d_phi"] + (state["tangent_phi"] @ step[:, None, :, None])[..., 0]
            step_globals = state["d_globals"] + (state["tangent_globals"] @ step[:, :, None])[..., 0]
            size_state = np.maximum(np.abs(step_phi).max(axis=(1, 2)), np.abs(step_globals).max(axis=1))
            size_length = np.abs(step).max(axis=1)
            converged = free & _converged(size_state, size_length, previous_step, predicted,
                                          np.sum(residual**2, axis=1), length_tol, ftol)
            stalled = free & ~converged & ((damping > _DAMPING_LIMIT) | ~np.isfinite(size_state + size_length))
        stalled |= free & ~converged & (trials >= max_iter)      # out of iterations: status 1 below
        finished = converged | stalled | failed
        if finished.any():
            done = np.flatnonzero(finished & ~failed)
            rows = index[done]
            good = converged[done]
            # Converged poses take their last (tiny) step; the others stay at the base point.
            phi_final = state["phi"][done].copy()
            globals_final = state["globals"][done].copy()
            lam_final = state["lam"][done].copy()
            phi_final[good] += step_phi[done][good]
            globals_final[good] += step_globals[done][good]
            lam_final[good] += step[done][good]
            targets = where[rows]
            out.phi[targets], out.globals[targets], out.lam[targets] = phi_final, globals_final, lam_final
            out.jacobian[targets] = state["jacobian"][done]
            out.tangent_phi[targets] = state["tangent_phi"][done]
            out.tangent_globals[targets] = state["tangent_globals"][done]
            # Where the last step was not tiny, the derivatives of its base point are not
            # those of the solution: one more evaluation there (the implicit-function theorem
            # at the converged state; its own Newton step is at round-off and not applied).
            stale = good & (np.maximum(size_state, size_length)[done] > max(_REFRESH, length_tol))
            if stale.any():
                linear = _linearise(phi_final[stale], globals_final[stale], lam_final[stale], geo[done][stale],
                                    offsets, grid)
                nfev += 1
                nit[rows[stale]] += 1
                fresh = targets[stale]
                out.tangent_phi[fresh], out.tangent_globals[fresh], out.jacobian[fresh] = linear[2], linear[3], linear[5]
            code = np.where(good, 0, np.where(damping[done] > _DAMPING_LIMIT, 3, 1))
            code[~good & ~np.isfinite(size_state[done] + size_length[done])] = 3
            status[rows] = code
            out.settle[targets[~good]] = True
            keep = ~finished
            if not keep.any():
                break
            index, geo, target, free, trials = index[keep], geo[keep], target[keep], free[keep], trials[keep]
            state = {key: value[keep] for key, value in state.items()}
            damping, merit = damping[keep], merit[keep]
            previous_step = np.maximum(size_state, size_length)[keep]
            step, step_phi, step_globals = step[keep], step_phi[keep], step_globals[keep]
        else:
            previous_step = np.where(free, np.maximum(size_state, size_length), previous_step)
        # The next trial: the base point plus the step (phase 1: the Newton step alone).
        t_phi = state["phi"] + step_phi
        t_phi[..., 0] = 0.0
        t_phi[..., -1] = -(state["globals"][:, :1] + step_globals[:, :1])
        trial = (t_phi, state["globals"] + step_globals, state["lam"] + step)
    return nfev


def _solve_one(model, target, scale, lam_a, lam_b, omega, kappa, base, tip, warm, u, length_tol, ftol, max_iter):
    """One target by the same iteration as :func:`_solve_chunk`, on the dense single-pose model.

    ``model`` is the :class:`flexpanel.forward._DenseModel` of the grid; ``target`` and
    ``scale`` are lists (2 or 3 floats, dimensionless), the lengths and the clamps are in
    units of L_d. A warm start passes ``warm`` = (u, lam_a, lam_b, pose, J, du/dlam) of
    a previous solution; a cold one the starting state ``u``. Returns (status, nit, u,
    lam_a, lam_b, J, du/dlam) at the end (J and du/dlam from the last accepted point;
    u and the lengths with the converged pose's last step, or the last accepted point).
    """
    m = len(target)
    damping, previous_step, trials, nit = 0.0, math.inf, 0, 0
    if warm is not None:
        u, lam_a, lam_b, pose, jacobian, tangent = warm
        d_state = None                                           # no Newton step at a solution
        free = True
        merit = sum(((pose[i] - target[i]) * scale[i]) ** 2 for i in range(m))
        trial = None
    else:
        free, merit, trial = False, math.inf, (u, lam_a, lam_b)
    while True:
        if trial is not None:
            t_u, t_a, t_b = trial
            t_step, t_tangent, t_pose, t_jacobian = model.linearise(t_u, t_a, t_b, omega, kappa, base, tip)
            nit += 1
            t_merit = sum(((t_pose[i] - target[i]) * scale[i]) ** 2 for i in range(m))
            newton_step = float(np.abs(t_step).max())
            finite = (math.isfinite(t_merit + float(t_tangent.sum())) and newton_step < fk.RUNAWAY
                      and float(np.abs(t_u[-3:]).max()) < fk.RUNAWAY)
            if not free:
                # Phase 1: Newton at the starting lengths until in the quadratic basin.
                u, lam_a, lam_b, d_state, tangent, pose, jacobian = t_u, t_a, t_b, t_step, t_tangent, t_pose, t_jacobian
                if finite and newton_step <= _SWITCH:
                    free, merit = True, t_merit
                elif not finite or nit >= _START_ITERATIONS:
                    return 2, nit, None, None, None, None, None
                else:
                    trial = (u + d_state, lam_a, lam_b)
                    continue
            else:
                trials += 1
                base_newton = 0.0 if d_state is None else float(np.abs(d_state).max())
                if finite and (t_merit <= merit * (1 + _TIE) + _TIE_FLOOR
                               or (newton_step < _RELAX * base_newton and t_merit <= merit * (1 + base_newton))):
                    u, lam_a, lam_b, d_state, tangent, pose, jacobian = (t_u, t_a, t_b, t_step, t_tangent, t_pose,
                                                                          t_jacobian)
                    merit = t_merit
                    damping = damping / 10 if damping / 10 >= _DAMPING_START else 0.0
                else:
                    damping = max(_DAMPING_START, damping * 10)
                    previous_step = math.inf
        # The Levenberg-Marquardt step (2 x 2, in floats) and the joint step of the state.
        r = [(pose[i] - target[i]) * scale[i] for i in range(m)]
        A = [(jacobian[i][0] * scale[i], jacobian[i][1] * scale[i]) for i in range(m)]
        n00 = sum(a[0] * a[0] for a in A)
        n11 = sum(a[1] * a[1] for a in A)
        n01 = sum(a[0] * a[1] for a in A)
        g0 = sum(a[0] * ri for a, ri in zip(A, r))
        g1 = sum(a[1] * ri for a, ri in zip(A, r))
        a, d = n00 * (1 + damping), n11 * (1 + damping)
        determinant = a * d - n01 * n01
        if determinant == 0 or not math.isfinite(determinant):
            s0 = s1 = math.nan
        else:
            s0 = (n01 * g1 - d * g0) / determinant
            s1 = (n01 * g0 - a * g1) / determinant
        shrink = 1.0
        for value, length in ((s0, lam_a), (s1, lam_b)):
            limit = min(_MAX_LENGTH_STEP, 0.5 * length)
            if abs(value) > limit:
                shrink = min(shrink, limit / abs(value))
        s0, s1 = s0 * shrink, s1 * shrink
        squared_error = sum(ri * ri for ri in r)
        predicted = squared_error - sum((ri + ai[0] * s0 + ai[1] * s1) ** 2 for ri, ai in zip(r, A))
        step_state = tangent @ (s0, s1)
        if d_state is not None:
            step_state += d_state
        size_state = float(np.abs(step_state).max())
        size_length = max(abs(s0), abs(s1))
        size = max(size_state, size_length)
        rate = size / previous_step
        left_length = size_length * rate if rate <= 0.5 else size_length
        if size <= _FLOOR or (size * size <= _STATE_TOL
                              and (left_length <= length_tol or predicted <= ftol * squared_error)):
            u, lam_a, lam_b = u + step_state, lam_a + s0, lam_b + s1
            if size > max(_REFRESH, length_tol):                # the derivatives at the solution itself
                _, tangent, _, jacobian = model.linearise(u, lam_a, lam_b, omega, kappa, base, tip)
                nit += 1
            return 0, nit, u, lam_a, lam_b, jacobian, tangent
        if not math.isfinite(size) or damping > _DAMPING_LIMIT:
            return 3, nit, u, lam_a, lam_b, jacobian, tangent
        if trials >= max_iter:
            return 1, nit, u, lam_a, lam_b, jacobian, tangent
        previous_step = size
        trial = (u + step_state, lam_a + s0, lam_b + s1)


def _single(x_M, z_M, beta, position_only, L_d, geometry, weight, k, initial, xtol, ftol, max_iter, grid):
    """One target (Python floats) on the lean path: :func:`_solve_one`, results built directly."""
    width, base, tip, ratio = geometry
    clamps = base + tip
    model = fk.dense_model(grid)
    target = [x_M / L_d, z_M / L_d] if position_only else [x_M / L_d, z_M / L_d, beta]
    scale = [1.0, 1.0] if position_only else [1.0, 1.0, weight / L_d]
    omega = width / L_d
    warm = None
    if isinstance(initial, NumericalIKResult):
        forward = initial.forward
        continuation = forward.continuation
        lam_a, lam_b = (float(value) for value in continuation[1])
        phi = np.asarray(forward.phi_nodes)
        force_x, force_z = (float(value) * L_d**2 for value in forward.force)
        u = model.state(phi, -float(phi[0, -1]), force_x, force_z)
        pose = [float(forward.x_M) / L_d, float(forward.z_M) / L_d, float(forward.beta)]
        jacobian = np.asarray(initial.jacobian).tolist()
        jacobian[2] = [jacobian[2][0] * L_d, jacobian[2][1] * L_d]
        tangent = np.concatenate((np.asarray(continuation[2])[:, 1:-1].reshape(-1, 2), continuation[3]))
        warm = (u, lam_a, lam_b, pose, jacobian, tangent)
        start = None
    else:
        if initial is None:
            start = _closed_form_start_scalar(x_M, z_M, beta, position_only, k, L_d, base, tip)
        else:
            start = initial
        lam_a, lam_b = (start[0] - clamps) / L_d, (start[1] - clamps) / L_d
        theta = lam_a - lam_b
        u = None
        if abs(theta) > fk.verified_limit_one(lam_a, lam_b, omega, ratio, grid.n_nodes):
            # Beyond the verified region a cold start may lead to another equilibrium (or none):
            # start from the primary branch there.
            primary = fk.forward_kinematics(float(start[0]), float(start[1]), L_d=L_d,
                                            geometry=resolved_geometry(Geometry(*geometry), L_d), n_nodes=grid.n_nodes)
            if primary.converged:
                phi = np.asarray(primary.phi_nodes)
                u = model.state(phi, -float(phi[0, -1]), *(np.asarray(primary.force) * L_d**2).tolist())
        if u is None:
            couple = -theta * (1.0 / lam_a + ratio / lam_b) / omega
            m = model.m
            u = np.empty(model.size)
            u[:m] = -theta * grid.nodes[1:-1]
            u[m:2 * m] = u[:m]
            u[2 * m:] = (theta, couple * math.cos(theta), -couple * math.sin(theta))
    status, nit, u, lam_a, lam_b, jacobian, tangent = _solve_one(
        model, target, scale, lam_a, lam_b, omega, ratio, base / L_d, tip / L_d, warm, u, xtol / L_d, ftol, max_iter
    )
    if status == 2:
        return None, nit
    if status != 0:
        # Stopped short: the forward model solved at the last accepted lengths.
        phi = model.angles(u)[None].copy()
        globals_ = u[None, 2 * model.m:].copy()
        geo = np.array([[omega, 1.0, ratio]])
        fk.newton(phi, globals_, np.array([[lam_a, lam_b]]), geo, grid, _STATE_TOL, 30)
        u = model.state(phi[0], *globals_[0])
    return (status, nit, u, lam_a, lam_b, jacobian, tangent), nit


def _closed_form_start_scalar(x_M, z_M, beta, position_only, k, L_d, base, tip):
    """:func:`_closed_form_start` for Python floats (the array path where it would refuse)."""
    if position_only:
        x_arc = x_M - base
        offset = z_M + L_d / 2
        if not (x_arc > 0 and abs(offset) <= x_arc):
            return _closed_form_start(x_M, z_M, beta, position_only, k, L_d, base, tip)
        beta = 2.0 * math.atan2(-offset, x_arc) + 0.0
    if base or tip:
        x_M, z_M = x_M - base - tip * math.cos(beta), z_M + tip * math.sin(beta)
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    return float(L_a) + base + tip, float(L_b) + base + tip


def _single_result(solution, nit, model, x_M, z_M, beta, position_only, L_d, geometry, weight, started_primary,
                   resolved):
    """The NumericalIKResult (and its ForwardResult) of :func:`_single`, built from floats."""
    width, base, tip, ratio = geometry
    grid = model.grid
    nan = math.nan
    if solution is None:                                        # the forward model failed at the start
        status = 2
        phi = np.full((2, model.n), nan)
        lam_a = lam_b = force_x = force_z = residual = nan
        tangent = np.full((model.size, 2), nan)
        jacobian = [[nan, nan]] * 3
        forward_ok = False
        x_A = z_A = x_B = z_B = slope_a = slope_b = nan
    else:
        status, nit, u, lam_a, lam_b, jacobian, tangent = solution
        omega = width / L_d
        residual, phi, cosines, sines, (slope_a, slope_b) = model.residual(u, lam_a, lam_b, omega, ratio, details=True)
        end = float(u[2 * model.m])
        shift_x, shift_z = base + tip * math.cos(end), -tip * math.sin(end)
        x_A, z_A = L_d * lam_a * cosines[0] + shift_x, L_d * lam_a * sines[0] + shift_z
        x_B, z_B = L_d * lam_b * cosines[1] + shift_x, L_d * (lam_b * sines[1] - 1.0) + shift_z
        force_x, force_z = float(u[-2]), float(u[-1])
        limit = max(fk.RESIDUAL_LIMIT, fk.ROUNDOFF_FACTOR * np.abs(grid.D2).max())
        forward_ok = residual <= limit
    if not forward_ok:
        jacobian = [[nan, nan]] * 3
    f = np.float64
    forward_status = 0 if forward_ok else (2 if status == 2 else 3)
    reached_x, reached_z = (x_A + x_B) / 2, (z_A + z_B) / 2
    reached_beta = math.atan2(x_A - x_B, z_A - z_B) if forward_ok else nan
    if not forward_ok:
        reached_x = reached_z = nan
    jacobian_mm = np.array(jacobian, dtype=float)
    jacobian_mm[2] /= L_d
    tangent_phi = np.zeros((2, model.n, 2))
    tangent_phi[:, 1:-1] = tangent[:2 * model.m].reshape(2, model.m, 2)
    tangent_phi[:, -1] = -tangent[2 * model.m]
    if not forward_ok:
        tangent_phi[:] = nan
    lam = np.array([lam_a, lam_b])
    length = lam * L_d
    forward = ForwardResult(
        x_M=f(reached_x), z_M=f(reached_z), beta=f(reached_beta), success=np.bool_(forward_ok),
        status=np.int64(forward_status), message=fk.STATUS_MESSAGES[forward_status],
        residual=f(residual), nit=np.int64(nit),
        force=np.array([force_x, force_z]) / L_d**2 if forward_ok else np.full(2, nan),
        moment_A=f(slope_a / length[0] if forward_ok else nan), moment_B=f(slope_b / length[1] if forward_ok else nan),
        A=np.array([x_A, z_A]) if forward_ok else np.full(2, nan), B=np.array([x_B, z_B]) if forward_ok else np.full(2, nan),
        shape_A=None, shape_B=None, phi_nodes=phi if forward_ok else np.full((2, model.n), nan),
        continuation=(np.array(L_d), lam, tangent_phi, tangent[2 * model.m:] if forward_ok else np.full((3, 2), nan),
                      np.array(geometry, dtype=float)),
        jacobian=jacobian_mm, converged=np.bool_(forward_ok), self_contact=np.False_, panel_contact=np.False_,
        platform_contact=np.False_, stable=np.bool_(forward_ok), stability_index=np.int64(0 if forward_ok else -1),
        checked=np.False_, continuation_steps=np.int64(0), primary=np.bool_(forward_ok and started_primary),
    )
    lengths = (nan, nan) if status == 2 else (L_d * lam_a + base + tip, L_d * lam_b + base + tip)
    error = np.array([reached_x - x_M, reached_z - z_M, nan if position_only else reached_beta - beta])
    weighted = error[0] ** 2 + error[1] ** 2 + (0.0 if position_only else (weight * error[2]) ** 2)
    return NumericalIKResult(
        L_a=f(lengths[0]), L_b=f(lengths[1]), success=np.bool_(status == 0), status=np.int64(status),
        message=NUMERICAL_IK_STATUS[status], x_M=f(reached_x), z_M=f(reached_z), beta=f(reached_beta),
        pose_error=error, residual=f(math.sqrt(weighted)), nit=np.int64(nit), nfev=nit, jacobian=jacobian_mm,
        forward=forward, angle_weight=nan if position_only else weight, geometry=resolved,
    )


def _result(out, L_d, geo, geometry, offsets, target, scale, grid, shape, nfev, weight, resolved):
    """Assemble the NumericalIKResult in the target's shape (and the ForwardResult at its lengths)."""
    phi, globals_, lam = out.phi, out.globals, out.lam
    started = out.status != 2
    settle = out.settle & started
    if settle.any():
        # Poses that stopped short: the forward model solved at their last accepted lengths.
        rows = np.flatnonzero(settle)
        sub_phi, sub_globals = phi[rows], globals_[rows]
        fk.newton(sub_phi, sub_globals, lam[rows], geo[rows], grid, _STATE_TOL, 30)
        phi[rows], globals_[rows] = sub_phi, sub_globals
    with np.errstate(all="ignore"):
        F, G = fk.collocation_equations(phi, globals_, lam, geo, grid, with_jacobian=False)
        residual = np.maximum(np.abs(F).max(axis=(1, 2)), np.abs(G).max(axis=1))
    limit = max(fk.RESIDUAL_LIMIT, fk.ROUNDOFF_FACTOR * np.abs(grid.D2).max())
    forward_ok = started & (residual <= limit)
    forward_status = np.where(forward_ok, 0, np.where(started, 3, 2))
    residual = np.where(np.isfinite(residual), residual, np.nan)
    false = np.zeros(lam.shape[0], dtype=bool)
    checks = (false, false, false, forward_ok, np.where(forward_ok, 0, -1), false, np.zeros(lam.shape[0], dtype=int),
              forward_ok & out.primary)
    forward = fk.forward_result(phi, globals_, lam, L_d, geometry, grid, forward_ok, forward_status, residual, out.nit,
                                shape, False, checks=checks)
    jacobian = out.jacobian.copy()
    jacobian[:, 2] /= L_d[:, None]                             # d beta / d L (rad/mm)
    jacobian[~forward_ok] = np.nan
    continuation = fk.continuation_data(L_d, lam, out.tangent_phi, out.tangent_globals, geometry, forward_ok, shape)
    forward = replace(forward, continuation=continuation, jacobian=fk.shaped(jacobian, shape))

    status = out.status
    lengths = lam * L_d[:, None] + (offsets[0] + offsets[1]) * L_d[:, None]
    lengths[~started] = np.nan
    poses = np.empty((lam.shape[0], 3))
    poses[:, 0] = np.reshape(forward.x_M, -1)
    poses[:, 1] = np.reshape(forward.z_M, -1)
    poses[:, 2] = np.reshape(forward.beta, -1)
    m = target.shape[1]
    error = np.full(poses.shape, np.nan)
    error[:, :2] = poses[:, :2] - target[:, :2] * L_d[:, None]
    if m == 3:
        error[:, 2] = poses[:, 2] - target[:, 2]
    mm_scale = np.array([1.0, 1.0, weight])[:m]
    residual_mm = np.sqrt(np.sum((error[:, :m] * mm_scale) ** 2, axis=1))
    success = status == 0
    message = batch_message(status, NUMERICAL_IK_STATUS)

    def shaped(value):
        return unwrap(value.reshape(shape + value.shape[1:]))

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
        residual=shaped(residual_mm),
        nit=shaped(out.nit),
        nfev=nfev,
        jacobian=shaped(jacobian),
        forward=forward,
        angle_weight=weight,
        geometry=resolved,
    )
