"""Which equilibrium is the physical pose: the primary branch, its verified region, continuation beyond it.

The equations of :mod:`.solver` have more than one solution for the same lengths once the
panels differ much in length, and Newton's method from the constant-curvature start
converges to whichever attracts it. The physical pose is on the **primary branch**: the
equilibrium connected to the pose of equal elastic lengths by continuous changes of the
lengths (for a platform width w != L_d: to the straight pose through the width at equal
lengths first). A cold solve lands on it inside the verified region
|theta| <= theta_v(lambda_s), with theta = (l_a - l_b) / U and lambda_s = min(l_a, l_b) / U
on the elastic lengths, U = min(w, L_d) (:func:`verified_theta`, :func:`verified_limit`);
beyond it the forward model reaches it by continuation in the longer length from the
boundary of that region (:func:`continue_lengths`). How the region was verified:
docs/verification.md.

Internal API (for :mod:`.forward` and :mod:`.numerical_ik`): :func:`verified_limit`,
:func:`verified_nodes`, :func:`continue_lengths`, :data:`CONTINUATION_STEP`.
"""

from __future__ import annotations

import numpy as np

from .solver import newton, residual_limit, residuals

__all__ = [
    "VERIFIED_THETA", "VERIFIED_THETA_STIFFNESS", "VERIFIED_WIDTH", "VERIFIED_STIFFNESS", "VERIFIED_NODES",
    "MIN_BRIDGE", "CONTINUATION_STEP", "MAX_HALVINGS", "verified_theta", "verified_limit", "verified_nodes",
    "min_bridge", "continue_lengths",
]

#: Where a cold solve (constant-curvature start) is verified to land on the primary branch:
#: |l_a - l_b| / U <= theta_v for lambda_s = min(l_a, l_b) / U in [low, high], as rows
#: (low, high, theta_v); the first row that contains lambda_s applies, else theta_v = 0
#: (continuation from equal lengths).
VERIFIED_THETA = ((0.1, 10.0, 2.0), (0.02, 20.0, 0.9))
#: The same with a stiffness ratio kappa = EI_B / EI_A != 1 (a softer longer panel leaves the
#: primary branch earlier: theta* = 0.74 at lambda_s = 0.02 and 1.94 at lambda_s = 10 for kappa = 1/2).
VERIFIED_THETA_STIFFNESS = ((0.2, 5.0, 1.8), (0.05, 20.0, 0.8))
#: Platform widths w / L_d and stiffness ratios for which the region rule was verified (outside: theta_v = 0).
VERIFIED_WIDTH = (0.5, 2.0)
VERIFIED_STIFFNESS = (0.5, 2.0)
#: Node counts at which the region of cold solves was verified (outside them every pose is checked).
VERIFIED_NODES = (15, 31)
#: With a platform width w != L_d, cold solves are verified only for panels long enough to bridge
#: the difference: lambda_s >= max(a |w / L_d - 1|^(1/2), b |w / L_d - 1|^(1/3)) with (a, b) = MIN_BRIDGE
#: (below, the pose of equal lengths folds in the width, at |w / L_d - 1| = 0.0085, 0.065, 0.2, 0.61
#: for lambda_s = 0.1, 0.2, 0.3, 0.5).
MIN_BRIDGE = (0.8, 0.6)
#: Largest change of the longer elastic length per continuation step, units of min(w, L_d).
CONTINUATION_STEP = 0.5
#: A continuation step that fails is retried with half the step, at most this many times.
MAX_HALVINGS = 3


def verified_theta(lam_short, omega=1.0, kappa=1.0):
    """theta_v for the shorter elastic length lambda_s (both in units of U), 0 where nothing is verified.

    ``omega`` = w / L_d (the platform width) and ``kappa`` = EI_B / EI_A: outside
    :data:`VERIFIED_WIDTH` and :data:`VERIFIED_STIFFNESS` nothing is verified (theta_v = 0:
    continuation from equal lengths); with kappa != 1 the table is
    :data:`VERIFIED_THETA_STIFFNESS`. The unit U is min(w, L_d) (:func:`verified_limit` applies it).

    >>> verified_theta(np.array([0.01, 0.05, 1.0, 15.0]))
    array([0. , 0.9, 2. , 0.9])
    """
    lam_short, omega, kappa = (np.asarray(a, dtype=float) for a in (lam_short, omega, kappa))
    shape = np.broadcast_shapes(lam_short.shape, omega.shape, kappa.shape)
    return _verified_theta(*(np.broadcast_to(a, shape).reshape(-1) for a in (lam_short, omega, kappa))).reshape(shape)


def _table_steps(table):
    """A table of rows (low, high, theta) as a step function: edges and values for :func:`numpy.searchsorted`.

    The first row that contains lambda_s (low <= lambda_s <= high) applies, else 0: each closed
    interval is made half-open at the next float above ``high``.
    """
    edges = np.unique([edge for low, high, _ in table for edge in (low, np.nextafter(high, np.inf))])
    values = np.zeros(edges.size + 1)
    for i in range(1, edges.size):
        inside = [theta for low, high, theta in table if low <= edges[i - 1] <= high]
        values[i] = inside[0] if inside else 0.0
    return edges, values


_STEPS = {True: _table_steps(VERIFIED_THETA), False: _table_steps(VERIFIED_THETA_STIFFNESS)}


def _verified_theta(lam_short, omega, kappa):
    """:func:`verified_theta` on flat arrays of one shape: a step function of lambda_s per table (nan: 0)."""
    equal = kappa == 1.0
    theta = None
    for table in (True, False):
        use = equal if table else ~equal
        if use.any():
            edges, values = _STEPS[table]
            found = values[np.searchsorted(edges, lam_short, side="right")]
            theta = found if theta is None else np.where(use, found, theta)
    ranges = np.empty((lam_short.size, 2))
    ranges[:, 0], ranges[:, 1] = omega / VERIFIED_WIDTH[0], kappa / VERIFIED_STIFFNESS[0]
    # Both tested ranges are [0.5, 2]: omega / 0.5 and kappa / 0.5 in [1, 4].
    outside = ~((ranges >= 1.0) & (ranges <= 4.0)).all(axis=1)
    if outside.any():
        theta = np.where(outside, 0.0, theta)
    return theta


def min_bridge(omega):
    """The shortest elastic length (units of L_d) for which cold solves are verified at platform width omega L_d."""
    gap = np.abs(np.asarray(omega, dtype=float) - 1.0)
    return np.where(gap > 0, np.maximum(MIN_BRIDGE[0] * np.sqrt(gap), MIN_BRIDGE[1] * np.cbrt(gap)), 0.0)


def verified_limit(lam, geo):
    """theta_v L_d per pose (units of L_d): the largest |l_a - l_b| / L_d verified for a cold solve, (M,).

    The rule of :func:`verified_theta` in units of U = min(w, L_d), for the shorter elastic
    length lambda_s / U, with the stiffness ratio (``geo`` (M, 3) = (omega, 1, kappa)); with a
    platform width other than L_d only for panels long enough to bridge it
    (lambda_s >= :func:`min_bridge` (omega)).
    """
    lam_short = np.minimum(lam[:, 0], lam[:, 1])
    if (geo[:, ::2] == 1.0).all():                           # w = L_d, equal stiffnesses: the first table
        edges, values = _STEPS[True]
        return values[np.searchsorted(edges, lam_short, side="right")]
    omega = geo[:, 0]
    if (omega == 1.0).all():
        return _verified_theta(lam_short, omega, geo[:, 2])
    unit = np.minimum(omega, 1.0)
    theta = _verified_theta(lam_short / unit, omega, geo[:, 2]) * unit
    return np.where(lam_short >= min_bridge(omega), theta, 0.0)


def verified_nodes(n_nodes):
    """Whether the region rule was verified at this number of nodes (15 to 31; else every pose is checked)."""
    return VERIFIED_NODES[0] <= n_nodes <= VERIFIED_NODES[1]


def continue_lengths(phi, globals_, lam_start, lam_end, geo, grid, tol, max_iter, step=CONTINUATION_STEP):
    """Continuation of converged states from ``lam_start`` to ``lam_end`` (M, 2), all poses of the batch together.

    Equal steps of at most ``step`` x min(w, L_d) in the changing length, each a
    warm-started Newton solve from the previous state (with the first-order predictor where
    the step is at most L_d / 4 and the derivative is known, as a warm start of
    :func:`flexpanel.forward_kinematics` does). A pose whose step fails retries with half the
    step, at most :data:`MAX_HALVINGS` times, and then gets status 4. ``phi`` and ``globals_``
    are updated in place. Returns status (M,), Newton iterations (M,), solves spent (M,) and
    the derivatives (d phi, d globals) of the last accepted step (nan where none).
    """
    n_poses = lam_start.shape[0]
    span = lam_end - lam_start
    unit = np.minimum(geo[:, 0], 1.0)
    distance = np.abs(span).max(axis=1)
    increment = 1.0 / np.maximum(np.ceil(distance / (step * unit) - 1e-9), 1.0)
    done = np.zeros(n_poses)
    halvings = np.zeros(n_poses, dtype=int)
    alive = np.ones(n_poses, dtype=bool)
    current = lam_start.copy()
    steps, nit = np.zeros(n_poses, dtype=int), np.zeros(n_poses, dtype=int)
    tangent_phi = np.full(phi.shape + (2,), np.nan)
    tangent_globals = np.full((n_poses, 3, 2), np.nan)
    limit = residual_limit(grid)
    while True:
        active = np.flatnonzero(alive & (done < 1 - 1e-12))
        if active.size == 0:
            break
        target = np.minimum(done[active] + increment[active], 1.0)
        lam = lam_start[active] + target[:, None] * span[active]
        trial_phi, trial_globals = phi[active], globals_[active]
        change = lam - current[active]
        predict = (np.abs(change).max(axis=1) <= 0.25) & np.isfinite(tangent_globals[active]).all(axis=(1, 2))
        if predict.any():
            chosen = active[predict]
            trial_phi[predict] += (tangent_phi[chosen] @ change[predict, None, :, None])[..., 0]
            trial_globals[predict] += (tangent_globals[chosen] @ change[predict, :, None])[..., 0]
            trial_phi[..., 0] = 0.0
            trial_phi[..., -1] = -trial_globals[:, :1]
        sub = (np.empty(trial_phi.shape + (2,)), np.empty((active.size, 3, 2)))
        code, iterations = newton(trial_phi, trial_globals, lam, geo[active], grid, tol, max_iter, sub)
        ok = (code == 0) & (residuals(trial_phi, trial_globals, lam, geo[active], grid) <= limit)
        steps[active] += 1
        nit[active] += iterations
        accepted = active[ok]
        phi[accepted], globals_[accepted] = trial_phi[ok], trial_globals[ok]
        tangent_phi[accepted], tangent_globals[accepted] = sub[0][ok], sub[1][ok]
        current[accepted] = lam[ok]
        done[accepted] = target[ok]
        failed = active[~ok]
        halvings[failed] += 1
        increment[failed] /= 2
        alive[failed[halvings[failed] > MAX_HALVINGS]] = False
    return np.where(alive, 0, 4), nit, steps, (tangent_phi, tangent_globals)
