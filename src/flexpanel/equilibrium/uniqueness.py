"""Where the numerical IK is not unique: the fold of the position map on the primary branch.

The position map (L_a, L_b) -> (x_M, z_M) of :func:`flexpanel.forward_kinematics` on the
primary branch folds at |theta| = theta_f(lambda_s) (det d(x_M, z_M)/d(L_a, L_b) = 0), with
theta = (l_a - l_b) / L_d and lambda_s = min(l_a, l_b) / L_d on the elastic lengths; beyond
it, a second length pair reaches the same pose (the same tip angle too: the fold has rank 1
even for the full pose). The table was computed for w = L_d and equal stiffnesses (clamps
cancel); the numerical IK applies it in units of min(w, L_d) for other widths, unverified
(det < 0 at a solution is exact for every geometry). How it was computed: docs/verification.md.

Public: :func:`range_is_unique`, :data:`FOLD_TABLE`, :data:`PARTNER_BAND`, :data:`REACH_TOL`.
Internal API (for :mod:`.numerical_ik`): :func:`position_fold_theta`, :func:`fold_partner_start`.
"""

from __future__ import annotations

import numpy as np

from .._checks import positive_array, positive_scalar
from .geometry import single_numbers

__all__ = ["FOLD_TABLE", "PARTNER_BAND", "REACH_TOL", "position_fold_theta", "fold_partner_start",
           "range_is_unique"]

#: The fold of the position map on the primary branch (21 nodes, platform width L_d):
#: rows (lambda_s, theta_f), det d(x_M, z_M)/d(L_a, L_b) = 0 at |l_a - l_b| = theta_f L_d.
FOLD_TABLE = np.array([
    (0.05, 1.1920), (0.075, 1.3571), (0.1, 1.4876), (0.15, 1.6932), (0.2, 1.8570),
    (0.3, 2.1197), (0.5, 2.5248), (0.75, 2.9400), (1.0, 3.3163), (1.5, 4.0341),
    (2.0, 4.7491), (2.5, 5.4763), (3.0, 6.2182), (3.8, 7.4336),
])
FOLD_TABLE.setflags(write=False)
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
