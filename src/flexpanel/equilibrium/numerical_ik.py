"""Numerical inverse kinematics: the panel lengths whose equilibrium pose best matches a target.

The closed form of Eqs 18-22 (:func:`flexpanel.inverse_kinematics`) rests on two
approximations (Eqs 19 and 20). This module inverts the forward model itself
(:func:`flexpanel.forward_kinematics`, Eqs 1-10 as an equilibrium, with its geometry): it
finds (L_a, L_b) such that the model's platform pose matches the target, by least squares,

    minimise  (x_FK - x_M)^2 + (z_FK - z_M)^2 + w^2 (beta_FK - beta)^2,

with the angle weighted by a length w (default L_d/2, see below), or, fitting the position
only, (x_FK, z_FK) = (x_M, z_M): two equations in two unknowns, the tip angle then being
whatever the model gives there.

Why w = L_d/2: the platform's end points are A, B = M +- (L_d/2)(sin beta, cos beta)
(Eqs 9-10), so (|dA|^2 + |dB|^2)/2 = |dM|^2 + (L_d/2)^2 (2 sin(dbeta/2))^2. With w = L_d/2
the objective is, to first order in the angle error, the mean squared error of the two
points an optical tracker measures (the paper's experiment).

Method: Levenberg-Marquardt with the model's exact Jacobian, iterated on the forward
model's collocation unknowns and the lengths together (:mod:`.levenberg_marquardt`): at the
fixed point the equations hold and the lengths are the least-squares solution of the model
itself. Starts: the closed form (with k = L_d, the constant-curvature model's own k; the
forward model's Newton steps at those lengths first run until in their quadratic basin), or
a previous solution (a trajectory's previous pose), whose pose, Jacobian and du/dlam give
the first step without any new evaluation. Along a trajectory sampled every millimetre a
pose then costs two evaluations, from the closed form about five. The inputs are checked
once, at :func:`inverse_kinematics_numerical`; inside, the forward model is called on its
checked arrays (:func:`flexpanel.equilibrium.forward.solve`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._checks import count, flag, positive_array, positive_scalar, real_array, refuse_where, unwrap, within_scale
from ..backbone.ik import inverse_kinematics
from . import forward as fk
from .branches import verified_limit
from .collocation import chebyshev_grid
from .forward import DEFAULT_NODES, ForwardResult, batch_message
from .geometry import Geometry, ModelInputs, as_geometry, check_L_d, resolved_geometry, single_numbers
from .levenberg_marquardt import STATE_TOL, solve_lengths
from .solver import newton, residual_limit, residuals, state_parts
from .uniqueness import REACH_TOL, far_partner_excluded, fold_partner_start, partner_rays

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
        (:data:`flexpanel.equilibrium.uniqueness.FOLD_TABLE`); beyond the fold (det < 0)
        the same pose is reached by a second length pair on the near side.
    ambiguous : ndarray of object (True, False or None)
        True: the length pair is not unique (a second solution was found, ``partner``, or
        the solution lies beyond the fold, det < 0, at a reached target); False: unique,
        decided by having looked (the far-side table, or the forward model along the ray of
        the solution's shorter length); None: not decided (``uniqueness`` says why).
    partner : ndarray, shape (..., 2)
        (L_a, L_b) of the second solution, mm, nan where none was found. Beyond the fold
        (det < 0) searched from the solution reflected across it
        (:func:`flexpanel.equilibrium.uniqueness.fold_partner_start`), then along the ray;
        on the near side wherever :data:`flexpanel.equilibrium.uniqueness.FAR_SIDE_TABLE` does
        not rule a partner out: along the ray of the solution's shorter length, where the far
        side's tip angle comes back down to the solution's
        (:func:`flexpanel.equilibrium.uniqueness.partner_rays`). A partner may lie far outside
        the solution's own lengths: Table 1's (400, 150) mm has one near (2035, 150) mm. A partner
        counts if it converges with a residual within ``reach_tol`` of the solution's and
        lengths at least 1e-3 L_d away.
    uniqueness : ndarray of str
        Why ``ambiguous`` is what it is: a key of :data:`UNIQUENESS`.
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
    uniqueness: np.ndarray | None = None
    reach_tol: float = REACH_TOL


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
        Look for a second length pair where one is possible (on the other side of the fold of
        the position map): ``ambiguous``, ``partner`` and ``uniqueness``. Where the far-side
        table rules a partner out (the paper's range but for its most bent poses) this costs
        nothing; a search along the ray costs 32 forward solves, continued out to the far
        side's end (tens of milliseconds per pose; a batch of 1,000 poses in the paper's range
        spends most of its time there).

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
        Naming the input, before any solve: non-finite targets; L_d, k, angle_weight, xtol,
        ftol or reach_tol not a positive number; L_d outside [1e-100, 1e100] mm
        (:data:`flexpanel.equilibrium.geometry.L_D_RANGE`); angle_weight / L_d outside [1e-3, 1e3];
        max_iter not a positive integer, starting
        lengths <= 0 (or not longer than the clamps), or, for the closed-form start, x_M
        not beyond the base clamp or a target tip angle of more than a turn (see
        :func:`flexpanel.inverse_kinematics`).
    TypeError
        For a ``geometry`` that is not a :class:`flexpanel.Geometry` of single numbers, or
        an array (even of one entry) for L_d, k, angle_weight, xtol, ftol or reach_tol.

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
    whole range of lengths, :func:`flexpanel.equilibrium.uniqueness.range_is_unique`
    tells whether it is free of the fold (the paper's box [150, 400]^2 mm is: a partner of
    one of its poses, where there is one, has a far longer panel).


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

    Two length pairs for one pose, on either side of the fold: from the pose of
    (891.303, 55.082) mm the IK finds the near-side pair and names the other.

    >>> near = forward_kinematics(891.303, 55.082, L_d=210.0)
    >>> other = inverse_kinematics_numerical(near.x_M, near.z_M, near.beta, L_d=210.0)
    >>> print(f"{other.L_a:.3f} {other.L_b:.3f}", other.ambiguous, np.round(other.partner, 3), other.uniqueness)
    306.154 55.064 True [891.303  55.082] found
    """
    geometry = as_geometry(geometry)
    problem = _problem(x_M, z_M, beta, L_d, geometry, initial, k, angle_weight, xtol, ftol, max_iter, n_nodes,
                       reach_tol, partner_search)
    return _solve(problem)


@dataclass(frozen=True)
class _Problem:
    """The checked inputs of :func:`inverse_kinematics_numerical`, targets flattened to (M,)."""

    shape: tuple
    x_M: np.ndarray
    z_M: np.ndarray
    beta: np.ndarray | None          # None: the position only
    L_d: float
    geometry: tuple                  # (w, c_0, c_1, kappa), mm and the ratio
    resolved: Geometry
    weight: float
    xtol: float
    ftol: float
    max_iter: int
    grid: object
    reach_tol: float
    partner_search: bool
    previous: NumericalIKResult | None
    start: tuple                     # (L_a, L_b) starting lengths (M,), mm


def _problem(x_M, z_M, beta, L_d, geometry, initial, k, angle_weight, xtol, ftol, max_iter, n_nodes, reach_tol,
             partner_search):
    """Check every input of :func:`inverse_kinematics_numerical` (naming the one at fault) and find the start."""
    for name, value in (("L_d", L_d), ("k", k), ("angle_weight", angle_weight), ("xtol", xtol), ("ftol", ftol),
                        ("reach_tol", reach_tol)):
        if np.ndim(value) != 0:                              # before any work: the solve needs single numbers
            raise TypeError(f"{name} must be a single number; got an array of shape {np.shape(value)}")
    reach_tol = positive_scalar("reach_tol", reach_tol, "mm")
    flag("partner_search", partner_search)
    x_M, z_M = real_array("x_M", x_M), real_array("z_M", z_M)
    position_only = beta is None
    beta = np.zeros(()) if position_only else real_array("beta", beta)
    L_d = positive_scalar("L_d", L_d)
    check_L_d(L_d)
    for name, value in (("x_M", x_M), ("z_M", z_M)):
        within_scale(name, value, L_d, "L_d", low=0.0)
    numbers = single_numbers(geometry, L_d)
    k = L_d if k is None else positive_scalar("k", k)
    weight = L_d / 2 if angle_weight is None else positive_scalar("angle_weight", angle_weight)
    # The weighted angle error enters squared, in units of L_d: beyond these scales it overflows.
    within_scale("angle_weight", weight, L_d, "L_d")
    xtol, ftol = positive_scalar("xtol", xtol), positive_scalar("ftol", ftol)
    max_iter = count("max_iter", max_iter, 1)
    grid = chebyshev_grid(n_nodes)
    x_M, z_M, beta = np.broadcast_arrays(x_M, z_M, beta)
    shape = x_M.shape
    n_poses = x_M.size
    x_M, z_M, beta = (np.reshape(value, n_poses) for value in (x_M, z_M, beta))
    previous = initial if isinstance(initial, NumericalIKResult) else None
    base, tip = numbers[1], numbers[2]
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
        start_a, start_b = (np.broadcast_to(value, shape if initial is not None else (n_poses,)).reshape(n_poses)
                            for value in (start_a, start_b))
    except ValueError:
        raise ValueError(f"initial lengths of shape {np.shape(start[0])} do not broadcast to the target shape {shape}") from None
    clamps = base + tip
    if clamps:
        for name, value in (("initial L_a", start_a), ("initial L_b", start_b)):
            if np.any(value <= clamps):
                raise ValueError(f"{name} must be longer than base_clamp + platform_clamp = {clamps!r}; "
                                 f"got {name} = {float(value[value <= clamps][0])!r}")
    return _Problem(shape, x_M, z_M, None if position_only else beta, L_d, numbers, resolved_geometry(geometry, L_d),
                    float("nan") if position_only else weight, xtol, ftol, max_iter, grid, reach_tol,
                    bool(partner_search), previous, (start_a, start_b))


def _closed_form_start(x_M, z_M, beta, position_only, k, L_d, base, tip):
    """Starting lengths (M,) from the closed form (Eqs 18-22), applied to the elastic parts.

    The clamps shift the pose by (c_0 + c_1 cos beta, -c_1 sin beta) (see :mod:`.forward`):
    the closed form is applied to the target minus that shift, and the clamps added back to
    its lengths; for the position only, beta is the end angle of the backbone arc through
    the midpoint (Eq 16, theta = 2 atan(q)). Where the closed form refuses a pose (beyond
    Eq 15's range, or a length <= 0) the start is :func:`_extended_start`. ValueError for a
    midpoint not beyond the base clamp, or a refused target tip angle of more than a turn.
    """
    x_arc, offset = x_M - base, z_M + L_d / 2
    refuse_where(f"x_M must be > {base:g} (mm, beyond the base clamp)", ~(x_arc > 0), x_M=x_M)
    if position_only:
        beta = 2.0 * np.arctan2(-offset, x_arc) + 0.0                                  # Eq 16
    x_elastic, z_elastic = x_M - base - tip * np.cos(beta), z_M + tip * np.sin(beta)
    with np.errstate(all="ignore"):
        q = np.abs(z_elastic + L_d / 2) / x_elastic                                    # Eq 16 in chord form
        L_m = x_elastic * (1 + q * q) * np.where(q != 0, np.arctan(q) / q, 1.0)         # Eqs 17-18
        half = (k / 2) * beta                                                          # Eq 20, halved
        L_a, L_b = L_m + half, L_m - half                                              # Eqs 21-22
    accepted = (x_elastic > 0) & (q <= 1) & (L_a > 0) & (L_b > 0) & (np.maximum(L_a, L_b) < math.inf)
    if not accepted.all():
        refused = ~accepted & (np.abs(beta) > 2 * np.pi)
        if refused.any() and not position_only:
            inverse_kinematics(x_elastic[refused], z_elastic[refused], beta[refused], k=k, L_d=L_d)   # names it
        extended_a, extended_b = _extended_start(x_M, z_M, beta, position_only, k, L_d, base, tip)
        L_a, L_b = np.where(accepted, L_a + (base + tip), extended_a), np.where(accepted, L_b + (base + tip),
                                                                                   extended_b)
        return L_a, L_b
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
    x_arc = x_M - base
    offset = z_M + L_d / 2
    q = np.abs(offset) / x_arc
    if position_only:
        beta = -2.0 * np.arctan2(offset, x_arc)
    with np.errstate(all="ignore"):
        L_m = np.where(q > 0, x_arc * (1 + q * q) * np.arctan(q) / q, x_arc)
    half = np.clip(k * beta / 2, -0.9 * L_m, 0.9 * L_m)
    clamps = base + tip
    return L_m + half + clamps, L_m - half + clamps


def _solve(problem):
    """The numerical IK on a checked :class:`_Problem`: start, joint iteration, result, assessment."""
    L_d, grid, n_poses = problem.L_d, problem.grid, problem.x_M.size
    width, base, tip, ratio = problem.geometry
    position_only = problem.beta is None
    m = 2 if position_only else 3
    # Everything below is dimensionless, in units of L_d (forces in units of EI_A / L_d^2).
    target = np.empty((n_poses, m))
    target[:, 0], target[:, 1] = problem.x_M / L_d, problem.z_M / L_d
    if not position_only:
        target[:, 2] = problem.beta
    scale = np.array([1.0, 1.0, problem.weight / L_d])[:m]
    lam = np.empty((n_poses, 2))
    lam[:, 0], lam[:, 1] = problem.start
    lam -= base + tip
    lam /= L_d
    geometry = np.empty((n_poses, 4))
    geometry[:] = problem.geometry
    inputs = ModelInputs((n_poses,), np.full(n_poses, L_d), lam, np.column_stack([geometry[:, 0] / L_d,
                         np.ones(n_poses), geometry[:, 3]]), geometry)
    clamps = geometry[:, 1:3] / L_d
    previous = problem.previous
    warm = previous is not None and np.all(previous.success) and _same_model(previous, problem.geometry, L_d, grid)
    if warm:
        # A previous solution: its state, pose, Jacobian and du/dlam at these lengths.
        old = np.shape(previous.L_a)
        try:
            base_point = _warm_base(previous, old, problem.shape, lam, L_d)
        except ValueError:
            raise ValueError(f"initial of shape {old} does not broadcast to the target shape {problem.shape}") from None
        out = solve_lengths(lam, inputs.geo, clamps, target, scale, grid, problem.xtol / L_d, problem.ftol,
                            problem.max_iter, base_point=base_point)
    else:
        try:
            state, cold, _ = fk.initial_state(inputs._replace(shape=problem.shape), grid,
                                              None if previous is None else previous.forward)
            phi, globals_ = state_parts(state)
        except ValueError:
            raise ValueError(f"initial of shape {np.shape(previous.L_a)} does not broadcast to the target shape "
                             f"{problem.shape}") from None
        _primary_start(phi, globals_, cold, inputs, grid)
        out = solve_lengths(lam, inputs.geo, clamps, target, scale, grid, problem.xtol / L_d, problem.ftol,
                            problem.max_iter, phi=phi, globals_=globals_)
    primary = np.ones(n_poses, dtype=bool) if previous is None else np.zeros(n_poses, dtype=bool)
    if previous is not None and previous.forward.primary is not None:
        primary[:] = fk.as_batch(np.asarray(previous.forward.primary, dtype=bool), problem.shape, 0)
    result = _result(out, primary, inputs, target, grid, problem)
    return _assess(result, problem)


def _primary_start(phi, globals_, cold, inputs, grid):
    """Cold starts beyond the verified region start from the primary branch (the forward model there).

    A constant-curvature start there may lead the forward model to another equilibrium (or
    to none). ``phi`` and ``globals_`` are replaced in place where the forward model converges.
    """
    if not cold.any():
        return
    rows = np.flatnonzero(cold)
    rows = rows[~(np.abs(inputs.lam[rows, 0] - inputs.lam[rows, 1]) <= verified_limit(inputs.lam[rows],
                                                                                      inputs.geo[rows]))]
    if rows.size == 0:
        return
    sub = ModelInputs((rows.size,), *(value[rows] for value in inputs[1:]))
    primary = fk.solve(sub, grid)
    ok = primary.converged
    rows = rows[ok]
    phi[rows] = primary.phi_nodes[ok]
    globals_[rows, 0] = -phi[rows, 0, -1]
    globals_[rows, 1:] = primary.force[ok] * sub.L_d[ok, None] ** 2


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
    Jacobian and du/dlam (in the layout of a state, :mod:`.solver`); its Newton step is zero:
    the first step needs no evaluation.
    """
    forward = previous.forward
    continuation = forward.continuation

    def flat(value, trailing):
        return fk.as_batch(np.asarray(value, dtype=float), shape, trailing)

    phi = flat(forward.phi_nodes, 2)
    n_poses, n = lam.shape[0], phi.shape[-1]
    state = np.empty((n_poses, 2 * n + 3))
    angles, globals_ = state_parts(state)
    angles[...] = phi
    globals_[:, 0] = -phi[:, 0, -1]                            # the state's beta (the tips' -phi)
    np.multiply(flat(forward.force, 1), L_d**2, out=globals_[:, 1:])
    lam[:] = flat(continuation[1], 1)                         # the elastic lengths solved for, exactly
    pose = np.empty((n_poses, 3))
    pose[:, 0], pose[:, 1], pose[:, 2] = flat(forward.x_M, 0), flat(forward.z_M, 0), flat(forward.beta, 0)
    pose[:, :2] /= L_d
    jacobian = flat(previous.jacobian, 2).copy()
    jacobian[:, 2] *= L_d                                      # d beta / d lam
    directions = np.empty((n_poses, 2, 2 * n + 3))
    angles, globals_ = state_parts(directions)
    angles[...] = flat(continuation[2], 3).transpose(0, 3, 1, 2)
    globals_[...] = flat(continuation[3], 2).swapaxes(1, 2)
    return {"state": state, "pose": pose, "jacobian": jacobian, "directions": directions}


def _result(out, primary, inputs, target, grid, problem):
    """Assemble the NumericalIKResult in the target's shape (and the ForwardResult at its lengths)."""
    shape, L_d, geometry, weight = problem.shape, inputs.L_d, inputs.geometry, problem.weight
    phi, globals_, lam, geo = out.phi, out.globals, out.lam, inputs.geo
    started = out.status != 2
    settle = out.settle & started
    if settle.any():
        # Poses that stopped short: the forward model solved at their last accepted lengths.
        rows = np.flatnonzero(settle)
        sub_phi, sub_globals = phi[rows], globals_[rows]
        newton(sub_phi, sub_globals, lam[rows], geo[rows], grid, STATE_TOL, 30)
        phi[rows], globals_[rows] = sub_phi, sub_globals
    residual, sums = residuals(phi, globals_, lam, geo, grid, with_sums=True)
    forward_ok = started & (residual <= residual_limit(grid))
    forward_status = np.where(forward_ok, 0, np.where(started, 3, 2))
    false = np.zeros(lam.shape[0], dtype=bool)
    checks = (false, false, false, forward_ok, np.where(forward_ok, 0, -1), false, np.zeros(lam.shape[0], dtype=int),
              forward_ok & primary)
    jacobian = out.jacobian.copy()
    jacobian[:, 2] /= L_d[:, None]                             # d beta / d L (rad/mm)
    jacobian[~forward_ok] = np.nan
    continuation = fk.continuation_data(L_d, lam, out.tangent_phi, out.tangent_globals, geometry, forward_ok, shape)
    forward = fk.forward_result(phi, globals_, lam, L_d, geometry, grid, forward_ok, forward_status, residual, out.nit,
                                shape, False, checks=checks,
                                extra={"continuation": continuation, "jacobian": fk.shaped(jacobian, shape)}, sums=sums)

    status = out.status
    lengths = lam * L_d[:, None] + (geometry[:, 1] + geometry[:, 2])[:, None]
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
        nfev=out.nfev,
        jacobian=shaped(jacobian),
        forward=forward,
        angle_weight=weight,
        geometry=problem.resolved,
    )


def _assess(result, problem):
    """``reached``, the branch and physics of solutions beyond the verified region, and uniqueness.

    Inside the verified region of :func:`flexpanel.forward_kinematics` (the paper's range) a
    converged solution is on the primary branch, contact-free and stable by the
    verification; beyond it the forward model is solved at the solution's lengths and must
    give the same state (else status 6) and a physical pose (else status 5). A
    position-only target that is not reached gets status 4. Then the partner search (see
    :class:`NumericalIKResult`).
    """
    position_only, reach_tol = problem.beta is None, problem.reach_tol
    L_d = problem.L_d
    width, base, tip, ratio = problem.geometry
    clamps = base + tip
    shape = np.shape(result.L_a)
    n_poses = math.prod(shape)
    lengths = np.empty((n_poses, 2))
    lengths[:, 0], lengths[:, 1] = np.reshape(result.L_a, n_poses), np.reshape(result.L_b, n_poses)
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
        outside = converged & ~(np.abs(lam[:, 0] - lam[:, 1]) <= verified_limit(lam, geo))
    if outside.any():
        rows = np.flatnonzero(outside)
        geometry = np.empty((rows.size, 4))
        geometry[:] = problem.geometry
        primary = fk.solve(ModelInputs((rows.size,), np.full(rows.size, L_d), lam[rows], geo[rows], geometry),
                           problem.grid)
        phi = np.reshape(forward.phi_nodes, (n_poses, 2, -1))[rows]
        with np.errstate(invalid="ignore"):
            same = primary.converged & (np.abs(primary.phi_nodes - phi).max(axis=(1, 2)) < 1e-6)
        status[rows[~same]] = 6
        status[rows[same & (primary.status != 0)]] = 5
        forward = _with_checks(forward, rows, primary, same, n_poses)
    if position_only:
        status[(status == 0) & ~reached] = 4
    ambiguous, partner, uniqueness = _uniqueness(problem, status == 0, lam, det, reached, residual, lengths,
                                                 np.reshape(forward.beta, n_poses))
    success = status == 0

    def shaped(value):
        return unwrap(value.reshape(shape + value.shape[1:]))

    return replace(result, status=shaped(status), success=shaped(success),
                   message=batch_message(status, NUMERICAL_IK_STATUS), reached=shaped(reached),
                   position_det=shaped(det), ambiguous=shaped(ambiguous), partner=shaped(partner),
                   uniqueness=shaped(uniqueness), forward=forward, reach_tol=reach_tol)


#: What ``uniqueness`` says of a pose (see :class:`NumericalIKResult`).
UNIQUENESS = {
    "found": "not unique: a second length pair reaches the pose (partner)",
    "beyond": "not unique: beyond the fold (det < 0), a near-side pair reaches the pose",
    "table": "unique: the far side of the fold ends in self-contact before its tip angle comes down to this "
             "pose's (FAR_SIDE_TABLE)",
    "ended": "unique: along the ray of this shorter length the far side ends (not physical) before its tip angle "
             "comes down to this pose's",
    "open": "not decided: the far side is physical up to |theta| = RAY_THETA_CAP, or the other side has a pose "
            "that is not physical",
    "missed": "not decided: the IK from the other side's pose of this tip angle converged to no second solution",
    "geometry": "not decided: the fold and far-side tables are for w = L_d and equal stiffnesses, and the fold "
                "table in units of min(w, L_d) puts the solution far from the fold",
    "failed": "not decided: no solution",
    "off": "not decided: not searched (partner_search=False)",
}


def _uniqueness(problem, converged, lam, det, reached, residual, lengths, beta):
    """``ambiguous`` (True, False or None per pose), ``partner`` (M, 2) and ``uniqueness`` (keys of :data:`UNIQUENESS`).

    Beyond the fold (det < 0) the partner is searched from the solution reflected across the
    fold (:func:`.uniqueness.fold_partner_start`), then along the ray of its shorter length; on
    the near side :func:`.uniqueness.far_partner_excluded` decides from the far-side table where it
    applies, and :func:`.uniqueness.partner_rays` looks along the ray elsewhere (for other
    geometries only where the scaled fold table puts the solution near or beyond the fold).
    """
    n_poses = lam.shape[0]
    L_d = problem.L_d
    width, base, tip, ratio = problem.geometry
    partner = np.full((n_poses, 2), np.nan)
    key = np.full(n_poses, "failed" if problem.partner_search else "off", dtype=object)
    if problem.partner_search and converged.any():
        unit = min(width / L_d, 1.0)                            # the fold table in units of min(w, L_d)
        beyond = converged & (det < 0)
        table = width == L_d and ratio == 1.0
        hint, reflected = (fold_partner_start(lam / unit, det) if beyond.any() or not table
                           else (np.zeros(n_poses, dtype=bool), None))
        rows = np.flatnonzero(beyond)
        if rows.size:
            partner[rows] = _partners(problem, rows, reflected[rows] * unit, lengths, residual)
        near = converged & ~beyond
        excluded = near & far_partner_excluded(lam, beta, np.full(n_poses, table))
        key[excluded] = "table"
        key[near & ~excluded & ~hint & (not table)] = "geometry"
        ray = np.flatnonzero((beyond & ~np.isfinite(partner[:, 0])) | (near & ~excluded & (hint | table)))
        if ray.size:
            geometry = np.tile(np.asarray(problem.geometry, dtype=float), (ray.size, 1))
            starts, code = partner_rays(lam[ray], beta[ray], det[ray], L_d, geometry, problem.grid,
                                        np.full(ray.size, table))
            key[ray] = np.where(code == 1, "ended", np.where(code == 2, "open", "missed"))
            started = ray[code == 0]
            partner[started] = _partners(problem, started, starts[code == 0], lengths, residual)
        key[beyond & ~np.isfinite(partner[:, 0]) & reached] = "beyond"
        key[converged & np.isfinite(partner[:, 0])] = "found"
    ambiguous = np.full(n_poses, None, dtype=object)
    ambiguous[np.isin(key, ("found", "beyond"))] = True
    ambiguous[np.isin(key, ("table", "ended"))] = False
    return ambiguous, partner, key.astype(str)


def _partners(problem, rows, start, lengths, residual):
    """The IK of the targets ``rows`` from ``start`` (elastic lengths in units of L_d): (K, 2) partners, nan where none.

    A partner converges, lies at least 1e-3 L_d from the solution, and has a residual within
    ``reach_tol`` of the solution's.
    """
    found = np.full((rows.size, 2), np.nan)
    if rows.size == 0:
        return found
    clamps = problem.geometry[1] + problem.geometry[2]
    starts = (start[:, 0] * problem.L_d + clamps, start[:, 1] * problem.L_d + clamps)
    other = _solve(replace(problem, shape=(rows.size,), x_M=problem.x_M[rows], z_M=problem.z_M[rows],
                           beta=None if problem.beta is None else problem.beta[rows], partner_search=False,
                           previous=None, start=starts))
    pairs = np.stack([np.ravel(other.L_a), np.ravel(other.L_b)], axis=1)
    with np.errstate(invalid="ignore"):
        good = ((np.ravel(other.status) == 0) & (np.abs(pairs - lengths[rows]).max(axis=1) > _SAME_SOLUTION * problem.L_d)
                & (np.ravel(other.residual) <= residual[rows] + problem.reach_tol))
    found[good] = pairs[good]
    return found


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
