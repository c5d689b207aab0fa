"""Where the numerical IK is not unique: the fold of the position map on the primary branch.

The position map (L_a, L_b) -> (x_M, z_M) of :func:`flexpanel.forward_kinematics` on the
primary branch folds at |theta| = theta_f(lambda_s) (det d(x_M, z_M)/d(L_a, L_b) = 0), with
theta = (l_a - l_b) / L_d and lambda_s = min(l_a, l_b) / L_d on the elastic lengths; beyond
it, a second length pair reaches the same pose (the same tip angle too: the fold has rank 1
even for the full pose). Along a ray of fixed lambda_s the tip angle |beta| rises on the near
side to its maximum at the fold and falls on the far side until the far side ends in
self-contact (:data:`FAR_SIDE_TABLE`): a partner lies where the other side's |beta| comes back
to the solution's, and a near-side solution whose |beta| is below the far side's last one has
none. The tables were computed for w = L_d and equal stiffnesses (clamps cancel); for other
geometries the numerical IK searches along the ray where the fold table, applied in units of
min(w, L_d) (unverified), puts a solution near or beyond the fold, and leaves the question
open elsewhere (det < 0 at a solution is exact for every geometry). How they were computed:
docs/verification.md.

Public: :func:`range_is_unique`, :data:`FOLD_TABLE`, :data:`FAR_SIDE_TABLE`, :data:`PARTNER_BAND`,
:data:`REACH_TOL`.
Internal API (for :mod:`.numerical_ik`): :func:`position_fold_theta`, :func:`fold_partner_start`,
:func:`far_partner_excluded`, :func:`partner_rays`.
"""

from __future__ import annotations

import numpy as np

from .._checks import positive_array, positive_scalar
from . import forward as fk
from .geometry import ModelInputs, single_numbers

__all__ = ["FOLD_TABLE", "FAR_SIDE_TABLE", "PARTNER_BAND", "REACH_TOL", "RAY_THETA_CAP", "position_fold_theta",
           "fold_partner_start", "far_partner_excluded", "partner_rays", "range_is_unique"]

#: The fold of the position map on the primary branch (21 nodes, platform width L_d):
#: rows (lambda_s, theta_f), det d(x_M, z_M)/d(L_a, L_b) = 0 at |l_a - l_b| = theta_f L_d.
FOLD_TABLE = np.array([
    (0.05, 1.1920), (0.075, 1.3571), (0.1, 1.4876), (0.15, 1.6932), (0.2, 1.8570),
    (0.3, 2.1197), (0.5, 2.5248), (0.75, 2.9400), (1.0, 3.3163), (1.5, 4.0341),
    (2.0, 4.7491), (2.5, 5.4763), (3.0, 6.2182), (3.8, 7.4336),
])
FOLD_TABLE.setflags(write=False)
#: The far side of the fold at fixed lambda_s (21 nodes, w = L_d, equal stiffnesses): rows (lambda_s,
#: theta_end, beta_end). Beyond the fold |beta| falls monotonically to the last physical pose at
#: |theta| = theta_end, after which the longer panel touches itself (status 5) and no pose up to
#: theta_f + 200 is physical again; beta_end is |beta| of the first pose in self-contact (a lower bound).
FAR_SIDE_TABLE = np.array([
    (0.05, 3.6863, 0.4245), (0.075, 4.3934, 0.4785), (0.1, 4.9999, 0.5193), (0.15, 6.0375, 0.5805),
    (0.2, 6.9457, 0.6255), (0.3, 8.5486, 0.6905), (0.5, 11.3444, 0.7713), (0.75, 14.4790, 0.8324),
    (1.0, 17.4317, 0.8723), (1.5, 23.0143, 0.9241), (2.0, 28.4313, 0.9553), (2.5, 33.7386, 0.9769),
    (3.0, 38.9908, 0.9925), (3.8, 47.3260, 1.0103),
])
FAR_SIDE_TABLE.setflags(write=False)
#: A partner's shorter length differs from the solution's by under 0.1 % in the tests; the far-side
#: table is read at the row at or below (1 - this) lambda_s, where beta_end is lower (it rises with lambda_s).
_SHORT_SLACK = 0.01
#: The ray search looks this far in |theta| (beyond the longest far side of FAR_SIDE_TABLE).
RAY_THETA_CAP = 64.0
#: Samples along a ray.
_RAY_SAMPLES = 32
#: A solution with det > 0 and |theta| > PARTNER_BAND theta_f may have a partner beyond the
#: fold (in [50, 800] mm^2 every partner of a det > 0 solution had |theta| >= 0.71 theta_f).
PARTNER_BAND = 0.6
#: An IK target counts as reached when the pose residual is at most this (mm): the forward
#: model is accurate to ~1e-10 mm in the paper's range and the IK's xtol is 1e-9 mm.
REACH_TOL = 1e-6


def position_fold_theta(lam_short):
    """theta_f(lambda_s): |l_a - l_b| / L_d of the position fold, interpolated in :data:`FOLD_TABLE` (nan outside it).

    >>> print(f"{float(position_fold_theta(1.0)):.4f}", bool(np.isnan(position_fold_theta(0.01))))
    3.3163 True
    """
    lam_short = np.asarray(lam_short, dtype=float)
    inside = (lam_short >= FOLD_TABLE[0, 0]) & (lam_short <= FOLD_TABLE[-1, 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.interp(np.log(lam_short), np.log(FOLD_TABLE[:, 0]), FOLD_TABLE[:, 1])
    return np.where(inside, value, np.nan)


def fold_partner_start(lam, det, band=PARTNER_BAND):
    """Where a second IK solution may exist, and where to look for it (elastic lengths in units of L_d).

    ``lam`` (M, 2) is the solution, ``det`` (M,) det d(x_M, z_M)/d(L_a, L_b) there. A
    partner is possible where det < 0 (beyond the fold: the same pose is reached on the near
    side too, in every tested case), where |theta| > band theta_f, or where lambda_s is
    outside :data:`FOLD_TABLE`. The start is the solution reflected across the fold along
    the longer length, l_long' = l_short + (2 theta_f - |theta|) L_d (the IK converged from
    there to the partner in 4-5 steps in the tests), or for lambda_s outside the table the
    longer length moved by a quarter of L_d away from the solution's side.

    Returns (search (M,) bool, start (M, 2)).
    """
    short = lam.min(axis=1)
    theta = np.abs(lam[:, 0] - lam[:, 1])
    fold = position_fold_theta(short)
    known = np.isfinite(fold)
    search = (det < 0) | ~known | (theta > band * np.where(known, fold, 0.0))
    reflected = np.where(known, 2 * np.where(known, fold, 0.0) - theta, theta + np.where(det < 0, -0.25, 0.25))
    longer = short + np.maximum(reflected, 0.0)
    a_longer = lam[:, 0] >= lam[:, 1]
    start = np.stack([np.where(a_longer, longer, short), np.where(a_longer, short, longer)], axis=1)
    return search, start


def range_is_unique(L_a_range, L_b_range, *, L_d, geometry=None, band=PARTNER_BAND):
    """Whether position-only IK is unique on the primary branch for lengths in a box (the fold table's geometry).

    The fold |theta| = theta_f(lambda_s) rises with lambda_s, so over a box
    [a0, a1] x [b0, b1] the largest |theta| / theta_f is at a corner (a1, b0) or (a0, b1).
    The box is free of the fold and of its partner band if |theta| <= band theta_f at both
    corners (every two-solution target of [50, 800]^2 mm had |theta| >= 0.71 theta_f on the
    near side). False when a corner is outside the fold table (not verified). Of the
    ``geometry`` (:class:`flexpanel.Geometry`) only the clamps enter: the table is that of
    platform width L_d and equal stiffnesses.

    >>> range_is_unique((150.0, 400.0), (150.0, 400.0), L_d=210.0)       # the paper's range
    True
    >>> range_is_unique((50.0, 800.0), (50.0, 800.0), L_d=210.0)
    False
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    (a0, a1), (b0, b1) = (positive_array("L_a_range", L_a_range, "mm"), positive_array("L_b_range", L_b_range, "mm"))
    _, base, tip, _ = single_numbers(geometry, L_d)
    clamps = base + tip
    corners = (np.array([[a1, b0], [a0, b1]], dtype=float) - clamps) / L_d
    theta = np.abs(corners[:, 0] - corners[:, 1])
    fold = position_fold_theta(corners.min(axis=1))
    return bool(np.all(np.isfinite(fold)) and np.all(theta <= band * fold))


def far_partner_excluded(lam, beta, table_geometry):
    """Where :data:`FAR_SIDE_TABLE` rules out a partner beyond the fold for a near-side solution, (M,) bool.

    ``lam`` (M, 2) the elastic lengths in units of L_d, ``beta`` (M,) the solution's tip angle,
    ``table_geometry`` (M,) bool: w = L_d and equal stiffnesses (the table's). The far side's |beta|
    falls from the fold's maximum to beta_end, so a solution with a smaller |beta| has no partner
    there; the row used is the one at or below 0.99 lambda_s (beta_end rises with lambda_s). False
    where the table does not cover lambda_s.

    >>> print(far_partner_excluded(np.array([[1.43, 0.95], [4.0, 0.26]]), np.array([0.3, 1.15]), np.ones(2, bool)))
    [ True False]
    """
    short = lam.min(axis=1) * (1 - _SHORT_SLACK)
    row = np.searchsorted(FAR_SIDE_TABLE[:, 0], short, side="right") - 1
    covered = table_geometry & (row >= 0) & (lam.min(axis=1) <= FAR_SIDE_TABLE[-1, 0])
    beta_end = FAR_SIDE_TABLE[np.maximum(row, 0), 2]
    return covered & (np.abs(beta) < beta_end)


def partner_rays(lam, beta, det, L_d, geometry, grid, table_geometry=None):
    """Starts for a partner along the ray of fixed shorter length, on the other side of the fold.

    For each solution (``lam`` (M, 2) elastic lengths in units of L_d, ``beta`` (M,), ``det`` (M,)
    the sign of its side, ``L_d`` mm, ``geometry`` (M, 4) as in :class:`.geometry.ModelInputs`), the
    forward model on :data:`_RAY_SAMPLES` poses of the same shorter length: beyond the solution out to
    |theta| = :data:`RAY_THETA_CAP` for det > 0 (where ``table_geometry`` (M,) bool says the tables apply,
    from the fold to just beyond the far side's end in :data:`FAR_SIDE_TABLE`, read at the row at or above
    1.01 lambda_s), between it and equal lengths for det < 0. Where the
    other side's |beta| comes back down to the solution's, the start interpolates the lengths there.

    Returns (start (M, 2) in units of L_d, nan where none; code (M,): 0 a start, 1 no partner (the
    far side ends, not physical, with |beta| above the solution's up to the first pose past its end),
    2 not decided
    (physical up to the cap, or a near-side pose not physical)).
    """
    n_poses = lam.shape[0]
    short = lam.min(axis=1)
    theta = np.abs(lam[:, 0] - lam[:, 1])
    far = det > 0
    begin, cap = theta.copy(), np.full(n_poses, RAY_THETA_CAP)
    if table_geometry is not None:
        row = np.searchsorted(FAR_SIDE_TABLE[:, 0], short * (1 + _SHORT_SLACK))
        known = far & table_geometry & (row < FAR_SIDE_TABLE.shape[0]) & (short >= FAR_SIDE_TABLE[0, 0])
        cap[known] = 1.05 * FAR_SIDE_TABLE[row[known], 1]
        fold = position_fold_theta(short[known])
        begin[known] = np.maximum(theta[known], 0.9 * np.where(np.isfinite(fold), fold, 0.0))
    fraction = np.geomspace(0.02 / RAY_THETA_CAP, 1.0, _RAY_SAMPLES)
    thetas = np.where(far[:, None], begin[:, None] + (cap - begin)[:, None] * fraction,
                      theta[:, None] * (1.0 - 0.999 * fraction))
    ray = (short, theta, lam[:, 0] >= lam[:, 1], np.abs(beta), far, L_d, geometry, grid)
    start, code, gap = _walk(ray, thetas)
    # Where the far side's end falls between two samples with the crossing maybe in between: that gap, finer.
    again = np.flatnonzero((code == 2) & np.isfinite(gap[:, 0]))
    if again.size:
        finer = gap[again, :1] + (gap[again, 1:] - gap[again, :1]) * np.linspace(0.0, 1.0, _RAY_SAMPLES)
        start[again], code[again], _ = _walk(tuple(part[again] if np.ndim(part) else part for part in ray), finer)
    return start, code


def _walk(ray, thetas):
    """:func:`partner_rays` on the samples ``thetas`` (M, K) of each ray; also the gap (M, 2) where its far side ends
    (the last physical |theta| and the next, nan where the end is decided or not in the samples)."""
    short, theta, a_longer, target, far, L_d, geometry, grid = ray
    n_poses, n_samples = thetas.shape
    a_longer = a_longer[:, None]
    longer = short[:, None] + np.maximum(thetas, 0.0)
    samples = np.stack([np.where(a_longer, longer, short[:, None]), np.where(a_longer, short[:, None], longer)], -1)
    rows = np.repeat(np.arange(n_poses), n_samples)
    geo = np.column_stack([geometry[:, 0] / L_d, np.ones(n_poses), geometry[:, 3]])
    solved = fk.solve(ModelInputs((rows.size,), np.full(rows.size, L_d), samples.reshape(-1, 2), geo[rows],
                                  geometry[rows]), grid)
    physical = np.logical_and.accumulate(np.reshape(solved.success, thetas.shape), axis=1)
    tip = np.abs(np.reshape(solved.beta, thetas.shape))
    crossing = physical & (tip < target[:, None])
    found = crossing.any(axis=1)
    first = np.argmax(crossing, axis=1)
    index = np.arange(n_poses)
    before = np.maximum(first - 1, 0)
    theta_before = np.where(first > 0, thetas[index, before], theta)
    tip_before = np.where(first > 0, tip[index, before], target)
    with np.errstate(divide="ignore", invalid="ignore"):
        weight = np.clip((tip_before - target) / (tip_before - tip[index, first]), 0.0, 1.0)
    at = theta_before + weight * (thetas[index, first] - theta_before)
    start = np.stack([np.where(a_longer[:, 0], short + at, short), np.where(a_longer[:, 0], short, short + at)], -1)
    start[~found] = np.nan
    # Decided only where the first pose past the end (converged, its value kept) still has the larger |beta|:
    # |beta| falls along the far side, so no pose before it comes down to the solution's.
    past = np.argmin(physical, axis=1)
    converged = np.reshape(solved.converged, thetas.shape)[index, past]
    gone = far & ~physical[:, -1] & ~found
    ended = gone & converged & (tip[index, past] >= target)
    gap = np.full((n_poses, 2), np.nan)
    open_gap = gone & ~ended & (past > 0)
    gap[open_gap, 0], gap[open_gap, 1] = thetas[index, past - 1][open_gap], thetas[index, past][open_gap]
    return start, np.where(found, 0, np.where(ended, 1, 2)), gap
