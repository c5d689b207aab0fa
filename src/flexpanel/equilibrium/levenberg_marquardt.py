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

from .solver import RUNAWAY, chunks, linearise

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
# Per-pose arrays of the iteration, compacted together as poses finish (newton: the size of the Newton step).
_BASE_KEYS = ("phi", "globals", "lam", "d_phi", "d_globals", "tangent_phi", "tangent_globals", "pose", "jacobian",
              "newton")


class Solution:
    """Per-pose outputs of :func:`solve_lengths`: lengths, state, linearisation, status and iterations.

    ``status``: 0 converged, 1 out of iterations, 2 the forward model failed at the start,
    3 no step reduces the pose error; ``settle``: the state was left at a non-converged
    iterate (the caller solves the forward model there); ``nfev``: batched evaluations.
    """

    def __init__(self, n_poses, n_nodes):
        self.lam = np.full((n_poses, 2), np.nan)
        self.phi = np.full((n_poses, 2, n_nodes), np.nan)
        self.globals = np.full((n_poses, 3), np.nan)
        self.jacobian = np.full((n_poses, 3, 2), np.nan)
        self.tangent_phi = np.full((n_poses, 2, n_nodes, 2), np.nan)
        self.tangent_globals = np.full((n_poses, 3, 2), np.nan)
        self.status = np.ones(n_poses, dtype=int)
        self.nit = np.zeros(n_poses, dtype=int)
        self.settle = np.zeros(n_poses, dtype=bool)
        self.nfev = 0


def lm_step(jacobian, residual, damping):
    """Levenberg–Marquardt step -(J^T J + damping diag(J^T J))^-1 J^T r, per pose (2 x 2, explicitly).

    ``jacobian`` (M, m, 2) and ``residual`` (M, m) are scaled (the weights applied),
    ``damping`` (M,). Returns the step (M, 2) and the reduction of |r|^2 the linear model
    predicts. A singular system gives a non-finite step (reported as stalled), not an exception.
    """
    transposed = jacobian.transpose(0, 2, 1)
    normal = transposed @ jacobian                              # J^T J (M, 2, 2)
    gradient = (transposed @ residual[..., None])[..., 0]       # J^T r (M, 2)
    a = normal[:, 0, 0] * (1 + damping)
    d = normal[:, 1, 1] * (1 + damping)
    b = normal[:, 0, 1]
    with np.errstate(all="ignore"):
        determinant = a * d - b * b
        step = np.empty(gradient.shape)
        step[:, 0] = (b * gradient[:, 1] - d * gradient[:, 0]) / determinant
        step[:, 1] = (b * gradient[:, 0] - a * gradient[:, 1]) / determinant
        after = residual + (jacobian @ step[..., None])[..., 0]
        predicted = _add(residual * residual, axis=1) - _add(after * after, axis=1)
    return step, predicted


# numpy's reductions called directly: the ndarray methods add a Python layer, which a batch of one feels.
_add, _max = np.add.reduce, np.maximum.reduce
_all = np.logical_and.reduce


def _largest(a, b):
    """max |a|, |b| per pose over all other axes (a (M, ...), b (M, k))."""
    return np.maximum(_max(np.abs(a).reshape(a.shape[0], -1), axis=1), _max(np.abs(b), axis=1))


def _converged(size_state, size_length, previous_step, predicted, squared_error, length_tol, ftol):
    """The convergence test on a proposed step.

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
    size = np.maximum(size_state, size_length)
    with np.errstate(all="ignore"):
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
    a previous solution's state and linearisation by name (phi, globals, pose, jacobian,
    tangent_phi, tangent_globals), whose lengths are ``lam``.
    """
    out = Solution(lam.shape[0], grid.n_nodes)
    for part in chunks(lam.shape[0]):
        if base_point is not None:
            start = {key: value[part] for key, value in base_point.items()}
        else:
            start = {"phi": phi[part], "globals": globals_[part]}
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
    it = _Iteration(n_poses, np.arange(part.start, part.start + n_poses), geo, clamps, target, scale)
    status, nit = out.status[part], out.nit[part]
    nfev = 0
    if warm:
        it.state = dict(start, lam=lam, d_phi=np.zeros_like(start["phi"]), d_globals=np.zeros_like(start["globals"]),
                        newton=np.zeros(n_poses))
        it.free[:] = True
        error = (it.state["pose"][:, :it.m] - target) * scale
        it.merit = _add(error * error, axis=1)
        trial = None
    else:
        trial = (start["phi"].copy(), start["globals"].copy(), lam.copy())
    with np.errstate(all="ignore"):
        while True:
            failed = np.zeros(it.index.size, dtype=bool)
            if trial is not None:
                nfev += 1
                nit[it.index] += 1
                failed = it.evaluate(trial, grid, nit[it.index])
                status[it.index[failed]] = 2
            proposal = it.propose(length_tol, ftol, max_iter)
            finished = proposal["converged"] | proposal["stalled"] | failed
            if finished.any():
                nfev += it.finish(out, finished & ~failed, proposal, grid, length_tol, status, nit)
                if not it.keep(~finished, proposal):
                    break
            else:
                it.previous_step = np.where(it.free, proposal["size_length"], it.previous_step)
            trial = it.trial(proposal)
    return nfev


class _Iteration:
    """The per-pose state of :func:`_solve_chunk` (base point, merit, damping, phase), compacted as poses finish."""

    def __init__(self, n_poses, where, geo, clamps, target, scale):
        self.index = np.arange(n_poses)
        self.where = where
        self.geo, self.clamps, self.target, self.scale = geo, clamps, target, scale
        self.m = target.shape[1]
        self.damping = np.zeros(n_poses)
        self.previous_step = np.full(n_poses, np.inf)
        self.trials = np.zeros(n_poses, dtype=int)
        self.free = np.zeros(n_poses, dtype=bool)               # phase 2 (the lengths move)
        self.merit = np.full(n_poses, np.inf)
        self.state = None

    def evaluate(self, trial, grid, nit):
        """Evaluate a trial; phase 1 moves to it, phase 2 accepts it if closer. Returns the poses that failed.

        ``nit`` (the iterating poses') evaluations so far, this one included.
        """
        t_phi, t_globals, t_lam = trial
        linear = linearise(t_phi, t_globals, t_lam, self.geo, self.clamps, grid)
        newton_step = _largest(linear[0], linear[1])
        new = dict(zip(_BASE_KEYS, (t_phi, t_globals, t_lam) + linear + (newton_step,)))
        error = (linear[4][:, :self.m] - self.target) * self.scale
        t_merit = _add(error * error, axis=1)
        finite = np.isfinite(t_merit + _add(linear[3].reshape(linear[3].shape[0], -1), axis=1))
        finite &= np.maximum(newton_step, _max(np.abs(t_globals), axis=1)) < RUNAWAY
        if self.state is None:
            self.state = {key: value.copy() for key, value in new.items()}
        # Phase 1: Newton at the starting lengths until in the quadratic basin.
        starting = ~self.free
        switch = starting & finite & (newton_step <= _SWITCH)
        failed = starting & ~switch & (~finite | (nit >= _START_ITERATIONS))
        # Phase 2: accept a better trial; a phase-1 pose always moves to its new point.
        state = self.state
        base_newton = state["newton"]
        closer = (t_merit <= self.merit * (1 + _TIE) + _TIE_FLOOR) | (
            (newton_step < _RELAX * base_newton) & (t_merit <= self.merit * (1 + base_newton)))
        better = (self.free & finite & closer) | starting
        if better.all():
            self.state = new
        elif better.any():
            for key in _BASE_KEYS:
                state[key][better] = new[key][better]
        self.merit = np.where(better, t_merit, self.merit)
        self.damping = np.where(self.free, np.where(better, self.damping / 10,
                                                    np.maximum(_DAMPING_START, self.damping * 10)), self.damping)
        self.damping[self.damping < _DAMPING_START] = 0.0
        self.previous_step = np.where(better & self.free, self.previous_step, np.inf)
        self.trials += self.free
        self.free |= switch
        return failed

    def propose(self, length_tol, ftol, max_iter):
        """The step from the base point: Newton at fixed lengths plus the Levenberg–Marquardt step of the lengths."""
        state, m = self.state, self.m
        residual = (state["pose"][:, :m] - self.target) * self.scale
        step, predicted = lm_step(state["jacobian"][:, :m] * self.scale[:, None], residual, self.damping)
        step[~self.free] = 0.0
        limit = np.minimum(_MAX_LENGTH_STEP, 0.5 * state["lam"])
        shrink = np.minimum(1.0, np.minimum.reduce(limit / np.abs(step), axis=1))
        step *= shrink[:, None]
        step_phi = state["d_phi"] + (state["tangent_phi"] @ step[:, None, :, None])[..., 0]
        step_globals = state["d_globals"] + (state["tangent_globals"] @ step[:, :, None])[..., 0]
        size_state = _largest(step_phi, step_globals)
        size_length = _max(np.abs(step), axis=1)
        converged = self.free & _converged(size_state, size_length, self.previous_step, predicted,
                                           _add(residual * residual, axis=1), length_tol, ftol)
        stalled = self.free & ~converged & ((self.damping > _DAMPING_LIMIT) | ~np.isfinite(size_state + size_length))
        stalled |= self.free & ~converged & (self.trials >= max_iter)       # out of iterations: status 1
        return dict(step=step, step_phi=step_phi, step_globals=step_globals, size_state=size_state,
                    size_length=size_length, size=np.maximum(size_state, size_length), converged=converged,
                    stalled=stalled)

    def finish(self, out, done_mask, proposal, grid, length_tol, status, nit):
        """Write the finished poses into ``out``; converged ones take their last step. Returns evaluations made."""
        done = np.flatnonzero(done_mask)
        rows = self.index[done]
        good = proposal["converged"][done]
        state = self.state
        phi_final, globals_final = state["phi"][done].copy(), state["globals"][done].copy()
        lam_final = state["lam"][done].copy()
        phi_final[good] += proposal["step_phi"][done][good]
        globals_final[good] += proposal["step_globals"][done][good]
        lam_final[good] += proposal["step"][done][good]
        targets = self.where[rows]
        out.phi[targets], out.globals[targets], out.lam[targets] = phi_final, globals_final, lam_final
        out.jacobian[targets] = state["jacobian"][done]
        out.tangent_phi[targets] = state["tangent_phi"][done]
        out.tangent_globals[targets] = state["tangent_globals"][done]
        # Where the last step was not tiny, the derivatives of its base point are not those of the
        # solution: one more evaluation there (the implicit-function theorem at the converged state;
        # its own Newton step is at round-off and not applied).
        stale = good & (proposal["size"][done] > max(_REFRESH, length_tol))
        evaluations = 0
        if stale.any():
            linear = linearise(phi_final[stale], globals_final[stale], lam_final[stale], self.geo[done][stale],
                               self.clamps[done][stale], grid)
            evaluations = 1
            nit[rows[stale]] += 1
            fresh = targets[stale]
            out.tangent_phi[fresh], out.tangent_globals[fresh], out.jacobian[fresh] = linear[2], linear[3], linear[5]
        code = np.where(good, 0, np.where(self.damping[done] > _DAMPING_LIMIT, 3, 1))
        code[~good & ~np.isfinite(proposal["size_state"][done] + proposal["size_length"][done])] = 3
        status[rows] = code
        out.settle[targets[~good]] = True
        return evaluations

    def keep(self, keep, proposal):
        """Compact to the poses still iterating (``keep``); False when none is left."""
        if not keep.any():
            return False
        self.index, self.geo, self.clamps = self.index[keep], self.geo[keep], self.clamps[keep]
        self.target, self.free, self.trials = self.target[keep], self.free[keep], self.trials[keep]
        self.state = {key: value[keep] for key, value in self.state.items()}
        self.damping, self.merit = self.damping[keep], self.merit[keep]
        self.previous_step = proposal["size_length"][keep]
        for key in ("step", "step_phi", "step_globals"):
            proposal[key] = proposal[key][keep]
        return True

    def trial(self, proposal):
        """The next trial: the base point plus the step (phase 1: the Newton step alone)."""
        state = self.state
        t_phi = state["phi"] + proposal["step_phi"]
        t_phi[..., 0] = 0.0
        t_phi[..., -1] = -(state["globals"][:, :1] + proposal["step_globals"][:, :1])
        return t_phi, state["globals"] + proposal["step_globals"], state["lam"] + proposal["step"]
