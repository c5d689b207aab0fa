"""The numerical IK's iteration: Levenberg–Marquardt on the lengths, joined with Newton's method on the state.

Write u for the forward model's unknowns (the panels' nodal angles, beta and the force),
R(u, lam) = 0 for its equations at the elastic lengths lam and h(u, lam) for the pose
(:mod:`.solver`). At an iterate (u, lam), one evaluation of R and its Jacobian
(:func:`.solver.linearise`) gives the Newton step at fixed lengths du_0 = -R_u^-1 R, the
derivatives du/dlam = -R_u^-1 R_lam, the pose after the Newton correction h~ = h + h_u du_0
and the pose Jacobian J = h_lam + h_u du/dlam. The Levenberg–Marquardt step dlam minimises
|S (h~ + J dlam - target)|^2 + damping (:func:`lm_step`, S the weights of the pose's
components), and u moves by du_0 + du/dlam dlam: one Newton step of the forward model and one
Gauss–Newton step of the lengths together, for the price of one forward Newton iteration. A
trial is accepted when its own h~ is closer to the target; rejected trials raise the damping.
At convergence R = 0 and J is the model's exact Jacobian, so the fixed point is the
least-squares solution of the model itself (for a target the model reaches, its lengths).

Written once over a batch axis (each pose with its own damping and convergence test; a
single target is a batch of one). The 2 x 2 damped normal equations are solved explicitly;
tests/equilibrium/test_levenberg_marquardt.py compares :func:`lm_step` with
:func:`numpy.linalg.lstsq` and the whole iteration with :func:`scipy.optimize.least_squares`.

Internal API (for :mod:`.numerical_ik`): :func:`solve_lengths`, :class:`Solution`, :func:`lm_step`.
"""

from __future__ import annotations

import numpy as np

from .solver import (RUNAWAY, as_state, chunks, linearise_state, runaway_size, runaway_weights, state_parts,
                     tangents_of)

__all__ = ["solve_lengths", "Solution", "lm_step", "STATE_TOL"]

# Levenberg-Marquardt damping: none while steps succeed (Gauss-Newton), raised
# tenfold from this value after each rejected step, and a failure beyond the limit.
_DAMPING_START = 1e-3
_DAMPING_LIMIT = 1e10
#: The equilibrium state counts as converged (error estimate, dimensionless: radians and
#: units of L_d) below this, as in forward_kinematics.
STATE_TOL = 1e-12
# Phase 1 of a cold start ends when the forward model's Newton step is below this
# (dimensionless): in the quadratic basin, the error is then about its square.
_SWITCH = 1e-3
# ... and fails (status 2) when it runs away or has not got there after this many iterations.
_START_ITERATIONS = 30
# A converged pose whose last step exceeded this (dimensionless; or xtol / L_d if that is
# coarser) is evaluated once more, so that its Jacobian is that of the solution (docs/verification.md).
_REFRESH = 3e-9
# Steps at round-off level end the iteration whatever the estimates say.
_FLOOR = 1e-14
# A trial no worse than its base within round-off (relative, and absolute for a target the model reaches)
# is accepted; so is a trial whose equilibrium is far more converged than its base's (a Newton step below
# _RELAX times the base's) and whose merit exceeds the base's by less than the base's Newton step (relative):
# the base's merit is a linear prediction, exact only to O(|du_0|^2) (docs/verification.md).
_TIE = 1e-12
_TIE_FLOOR = 1e-24
_RELAX = 0.1
# A length step is limited to this (units of L_d), and no step shortens an elastic
# part by more than half: a crude trust region for far starts.
_MAX_LENGTH_STEP = 0.25
# A base point: its state, lengths, directions (the Newton step, du/dlam), the pose's linearisation (h~, J),
# [r | J] weighted, and the size of its Newton step; compacted together as poses finish.
_BASE_KEYS = ("state", "lam", "directions", "pose", "weighted", "newton")


class Solution:
    """Per-pose outputs of :func:`solve_lengths`: lengths, state, linearisation, status and iterations.

    ``state`` (M, 2 n + 3) as in :mod:`.solver` (``phi`` and ``globals`` are views of it),
    ``directions`` (M, 2, 2 n + 3) du/dlam in the same layout (``tangent_phi`` and
    ``tangent_globals`` views of it), ``jacobian`` (M, 3, 2) the pose's. ``status``: 0
    converged, 1 out of iterations, 2 the forward model failed at the start, 3 no step reduces
    the pose error; ``settle``: the state was left at a non-converged iterate (the caller solves
    the forward model there); ``nfev``: batched evaluations.
    """

    def __init__(self, n_poses, n_nodes):
        size = 2 * n_nodes + 3
        self.lam = np.full((n_poses, 2), np.nan)
        self.state = np.full((n_poses, size), np.nan)
        self.directions = np.full((n_poses, 2, size), np.nan)
        self.jacobian = np.full((n_poses, 3, 2), np.nan)
        self.status = np.ones(n_poses, dtype=int)
        self.nit = np.zeros(n_poses, dtype=int)
        self.settle = np.zeros(n_poses, dtype=bool)
        self.nfev = 0
        self.phi, self.globals = state_parts(self.state)
        self.tangent_phi, self.tangent_globals = tangents_of(self.directions)


def lm_step(weighted, damping):
    """Levenberg–Marquardt step -(J^T J + damping diag(J^T J))^-1 J^T r, per pose (2 x 2, explicitly).

    ``weighted`` (M, m, 3) is [r | J] with the weights applied, ``damping`` (M,). Returns the
    step (M, 2), the reduction of |r|^2 the linear model predicts, and |r|^2. One product
    [r | J]^T [r | J] gives |r|^2, J^T r and J^T J together. A singular system gives a
    non-finite step (reported as stalled), not an exception.
    """
    normal = weighted.swapaxes(1, 2) @ weighted                 # [[r.r, r.J], [J.r, J^T J]] (M, 3, 3)
    flat = normal.reshape(-1, 9)
    squared, gradient = flat[:, 0], flat[:, 3:7:3]              # |r|^2 and J^T r (M, 2)
    damped = flat[:, 4::4] * (1 + damping)[:, None]             # (a, d): the damped diagonal of J^T J
    b = flat[:, 5:6]
    with np.errstate(all="ignore"):
        determinant = damped[:, :1] * damped[:, 1:] - b * b
        # (b g_1 - d g_0, b g_0 - a g_1) / (a d - b^2)
        step = (b * gradient[:, ::-1] - damped[:, ::-1] * gradient) / determinant
        after = weighted[..., 0] + (weighted[..., 1:] @ step[..., None])[..., 0]
        predicted = squared - _add(after * after, axis=1)
    return step, predicted, squared


# numpy's reductions called directly: the ndarray methods add a Python layer, which a batch of one feels.
_add, _max = np.add.reduce, np.maximum.reduce


def _converged(size, size_length, previous_step, predicted, squared_error, length_tol, ftol):
    """The convergence test on a proposed step (``size`` the larger of the state's and the lengths').

    The equilibrium: the joint step is a Newton step of R(u, lam) = 0, so R is O(size^2)
    after it: the error left is C size^2 with C = 1 (about 0.5 for this problem, as in
    forward_kinematics). The lengths: Gauss–Newton converges linearly for a target the model
    does not reach, so their error left is estimated as size x rate, the rate from the last
    two length steps (conservative where the convergence is quadratic; a rate from the joint
    steps, whose state part converges quadratically, underestimates it by orders of
    magnitude, and the lengths then stop 1e-9 mm short); without a contracting
    history (a first step, or rate > 1/2) the step itself must be below the tolerance. Or
    the step would hardly reduce the squared pose error (ftol). Steps at round-off level
    always end the iteration.
    """
    rate = size_length / previous_step
    left_length = np.where(rate <= 0.5, size_length * rate, size_length)
    return (size <= _FLOOR) | (
        (size * size <= STATE_TOL) & ((left_length <= length_tol) | (predicted <= ftol * squared_error))
    )


def solve_lengths(lam, geo, clamps, target, scale, grid, length_tol, ftol, max_iter, phi=None, globals_=None,
                  base_point=None):
    """The joint iteration for a batch of targets, in chunks of :data:`.solver.CHUNK` poses; a :class:`Solution`.

    Everything dimensionless (units of L_d): ``lam`` (M, 2) the starting elastic lengths,
    ``geo`` (M, 3) and ``clamps`` (M, 2) as in :mod:`.solver`, ``target`` (M, m) the pose
    (x_M / L_d, z_M / L_d[, beta]) and ``scale`` (m,) the weights of its components.
    A cold start passes the starting state (``phi``, ``globals_``); a warm one ``base_point``,
    a previous solution's state (M, 2 n + 3), pose (M, 3), Jacobian (M, 3, 2) and du/dlam in the
    layout of a state (M, 2, 2 n + 3) by name (state, pose, jacobian, directions), whose lengths are ``lam``.
    """
    out = Solution(lam.shape[0], grid.n_nodes)
    with np.errstate(all="ignore"):
        for part in chunks(lam.shape[0]):
            if base_point is not None:
                start = {key: value[part] for key, value in base_point.items()}
            else:
                start = {"state": as_state(phi[part], globals_[part])}
            out.nfev += _solve_chunk(out, part, lam[part], geo[part], clamps[part], target[part], scale, grid,
                                     base_point is not None, start, length_tol, ftol, max_iter)
    return out


def _solve_chunk(out, part, lam, geo, clamps, target, scale, grid, warm, start, length_tol, ftol, max_iter):
    """Solve one chunk of poses; write the results into ``out`` at ``part``. Returns the evaluations made.

    Each pose goes through two phases:

    1. (cold starts) Newton's method on the forward model at the starting lengths, from
       the starting state, until its Newton step is below 1e-3 (in the quadratic basin;
       status 2 if it runs away or does not get there in 30 iterations);
    2. the joint iteration (module docstring): at a base point (the last evaluation of
       phase 1, or a previous solution's state and linearisation for a warm start), a
       Levenberg–Marquardt step in the lengths with the Newton step of the state; the trial
       it gives is evaluated, and becomes the base if its corrected pose is closer to the
       target (else the damping rises), until :func:`_converged`. ``max_iter`` trials at
       most (status 1), damping beyond 1e10 status 3.
    """
    n_poses = lam.shape[0]
    it = _Iteration(n_poses, np.arange(part.start, part.start + n_poses), geo, clamps, target, scale,
                    start["state"].shape[1])
    status, nit = out.status[part], out.nit[part]
    nfev = 0
    if warm:
        it.start(start, lam)
        trial = None
    else:
        trial = (start["state"], lam.copy())
    while True:
        failed = None
        if trial is not None:
            nfev += 1
            nit[it.index] += 1
            failed = it.evaluate(trial, grid, nit[it.index])
            status[it.index[failed]] = 2
        proposal = it.propose(length_tol, ftol, max_iter)
        finished = proposal["converged"] | proposal["stalled"]
        if failed is not None:
            finished |= failed
        if finished.any():
            nfev += it.finish(out, finished if failed is None else finished & ~failed, proposal, grid, length_tol,
                              status, nit)
            if not it.keep(~finished, proposal):
                break
        else:
            it.previous_step = np.where(it.free, proposal["size_length"], it.previous_step)
        trial = it.trial(proposal)
    return nfev


class _Iteration:
    """The per-pose state of :func:`_solve_chunk` (base point, merit, damping, phase), compacted as poses finish."""

    def __init__(self, n_poses, where, geo, clamps, target, scale, size):
        self.index = np.arange(n_poses)
        self.where = where
        self.geo, self.clamps = geo, clamps
        self.weights = runaway_weights(geo, size)              # of the runaway test (None: all 1)
        self.m = target.shape[1]
        # The target as the first column of [h~ | J] (the pose's linearisation), and the weights of its rows.
        self.target = np.zeros((n_poses, self.m, 3))
        self.target[..., 0] = target
        self.scale = np.asarray(scale, dtype=float)[:, None]
        self.damping = np.zeros(n_poses)
        self.previous_step = np.full(n_poses, np.inf)
        self.trials = np.zeros(n_poses, dtype=int)
        self.free = np.zeros(n_poses, dtype=bool)               # phase 2 (the lengths move)
        self.merit = np.full(n_poses, np.inf)
        self.base = None

    def start(self, start, lam):
        """A warm start: a previous solution is the base point (no Newton step at a solution)."""
        n_poses, size = start["state"].shape
        directions = np.zeros((n_poses, 3, size))
        directions[:, 1:] = start["directions"]
        pose = np.empty((n_poses, 3, 3))
        pose[..., 0] = start["pose"]
        pose[..., 1:] = start["jacobian"]
        weighted = (pose[:, :self.m] - self.target) * self.scale
        self.base = [start["state"], lam, directions, pose, weighted, np.zeros(n_poses)]
        self.free[:] = True
        self.merit = _add(weighted[..., 0] * weighted[..., 0], axis=1)

    def evaluate(self, trial, grid, nit):
        """Evaluate a trial; phase 1 moves to it, phase 2 accepts it if closer. Returns the poses that failed.

        ``nit`` (the iterating poses') evaluations so far, this one included.
        """
        t_state, t_lam = trial
        directions, pose = linearise_state(t_state, t_lam, self.geo, self.clamps, grid)
        n_poses, size = t_state.shape
        newton_step = _max(np.abs(directions[:, 0]), axis=1)
        weighted = (pose[:, :self.m] - self.target) * self.scale
        t_merit = _add(weighted[..., 0] * weighted[..., 0], axis=1)
        tangent_globals = directions[:, 1:, size - 3:].reshape(n_poses, 6)
        finite = np.isfinite(t_merit + _add(tangent_globals, axis=1))
        finite &= runaway_size(directions[:, 0], t_state, self.weights, newton_step) < RUNAWAY
        new = [t_state, t_lam, directions, pose, weighted, newton_step]
        if self.base is None:
            self.base = new                                     # a cold start's first point (phase 1: taken)
        # Phase 1: Newton at the starting lengths until in the quadratic basin.
        starting = ~self.free
        switch = starting & finite & (newton_step <= _SWITCH)
        failed = starting & ~switch & (~finite | (nit >= _START_ITERATIONS))
        # Phase 2: accept a better trial; a phase-1 pose always moves to its new point.
        base_newton = self.base[5]
        closer = (t_merit <= self.merit * (1 + _TIE) + _TIE_FLOOR) | (
            (newton_step < _RELAX * base_newton) & (t_merit <= self.merit * (1 + base_newton)))
        better = (self.free & finite & closer) | starting
        if better.all():
            self.base = new
            self.merit = t_merit
            self.damping = np.where(self.free, self.damping / 10, self.damping)
            self.previous_step = np.where(self.free, self.previous_step, np.inf)
        else:
            if better.any():
                for value, update in zip(self.base, new):
                    value[better] = update[better]
            self.merit = np.where(better, t_merit, self.merit)
            self.damping = np.where(self.free, np.where(better, self.damping / 10,
                                                        np.maximum(_DAMPING_START, self.damping * 10)), self.damping)
            self.previous_step = np.where(better & self.free, self.previous_step, np.inf)
        self.damping[self.damping < _DAMPING_START] = 0.0
        self.trials += self.free
        self.free |= switch
        return failed

    def propose(self, length_tol, ftol, max_iter):
        """The step from the base point: Newton at fixed lengths plus the Levenberg–Marquardt step of the lengths."""
        state, lam, directions, pose, weighted, _ = self.base
        step, predicted, _ = lm_step(weighted, self.damping)
        limit = np.minimum(_MAX_LENGTH_STEP, 0.5 * lam)
        shrink = np.minimum(1.0, np.minimum.reduce(limit / np.abs(step), axis=1))
        step = np.where(self.free[:, None], step * shrink[:, None], 0.0)
        combination = np.empty((step.shape[0], 1, 3))
        combination[:, 0, 0] = 1.0
        combination[:, 0, 1:] = step
        step_state = (combination @ directions)[:, 0]
        size_length = _max(np.abs(step), axis=1)
        size = np.maximum(_max(np.abs(step_state), axis=1), size_length)
        converged = self.free & _converged(size, size_length, self.previous_step, predicted, self.merit, length_tol,
                                           ftol)
        stalled = self.free & ~converged & ((self.damping > _DAMPING_LIMIT) | ~np.isfinite(size)
                                            | (self.trials >= max_iter))    # out of iterations: status 1
        return dict(step=step, step_state=step_state, size_length=size_length, size=size, converged=converged,
                    stalled=stalled)

    def finish(self, out, done_mask, proposal, grid, length_tol, status, nit):
        """Write the finished poses into ``out``; converged ones take their last step. Returns evaluations made."""
        done = slice(None) if done_mask.all() else np.flatnonzero(done_mask)
        rows = self.index[done]
        good = proposal["converged"][done]
        state, lam, directions, pose = self.base[:4]
        final_state, final_lam = state[done] + np.where(good[:, None], proposal["step_state"][done], 0.0), \
            lam[done] + np.where(good[:, None], proposal["step"][done], 0.0)
        targets = self.where[rows]
        out.state[targets], out.lam[targets] = final_state, final_lam
        out.jacobian[targets] = pose[done, :, 1:]
        out.directions[targets] = directions[done, 1:]
        # Where the last step was not tiny, the derivatives of its base point are not those of the
        # solution: one more evaluation there (the implicit-function theorem at the converged state;
        # its own Newton step is at round-off and not applied).
        stale = good & (proposal["size"][done] > max(_REFRESH, length_tol))
        evaluations = 0
        if stale.any():
            fresh_directions, fresh_pose = linearise_state(final_state[stale], final_lam[stale],
                                                           self.geo[done][stale], self.clamps[done][stale], grid)
            evaluations = 1
            nit[rows[stale]] += 1
            fresh = targets[stale]
            out.directions[fresh], out.jacobian[fresh] = fresh_directions[:, 1:], fresh_pose[..., 1:]
        code = np.where(good, 0, np.where(self.damping[done] > _DAMPING_LIMIT, 3, 1))
        code[~good & ~np.isfinite(proposal["size"][done])] = 3
        status[rows] = code
        out.settle[targets[~good]] = True
        return evaluations

    def keep(self, keep, proposal):
        """Compact to the poses still iterating (``keep``); False when none is left."""
        if not keep.any():
            return False
        self.index, self.geo, self.clamps = self.index[keep], self.geo[keep], self.clamps[keep]
        self.weights = None if self.weights is None else self.weights[keep]
        self.target, self.free, self.trials = self.target[keep], self.free[keep], self.trials[keep]
        self.base = [value[keep] for value in self.base]
        self.damping, self.merit = self.damping[keep], self.merit[keep]
        self.previous_step = proposal["size_length"][keep]
        for key in ("step", "step_state"):
            proposal[key] = proposal[key][keep]
        return True

    def trial(self, proposal):
        """The next trial: the base point plus the step (phase 1: the Newton step alone)."""
        state = self.base[0] + proposal["step_state"]
        angles, globals_ = state_parts(state)
        angles[..., 0] = 0.0
        angles[..., -1] = -globals_[:, :1]
        return state, self.base[1] + proposal["step"]
