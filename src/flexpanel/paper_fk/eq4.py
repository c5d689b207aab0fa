"""Eq 4 of the paper solved by SQP (Section 2.2): the pose of its x-force model, as printed and completed.

Eq 4 minimises the square of the platform's moment balance subject to the two length
integrals (Eqs 2 and 3) and |AB| = L_d, with the end points from Eqs 5-8 in the reading of
:mod:`.model` (:func:`flexpanel.paper_fk.model.eq4_state`). As printed it has five unknowns
against three constraints and a zero objective: a one-parameter family of solutions
(:func:`flexpanel.paper_fk.printed.eq4_family`); completed with the rigid platform's
theta_1 = theta_2 it is square (:data:`VARIANTS`). SLSQP stops where its start and the
machine's last bits lead it; a solved completed problem is then polished by Newton's method
to round-off, so that its pose is the same on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.optimize import minimize

from .._checks import choice, count, positive_scalar, real_array, within_scale
from ..formatting import power
from .model import eq4_state, moment_balance, platform_pose

__all__ = ["VARIANTS", "PaperModelResult", "sqp_start", "START_FORCE_SCALES", "paper_forward_kinematics",
           "printed_multistart", "spread_on_constraints", "paper_model_table"]


#: Variants of Eq 4. "printed": unknowns (F, theta_1, theta_2, lambda_1, lambda_2), the printed
#: objective (M_2 - M_1 - F L_d cos beta)^2 and the three printed constraints; the end slopes are
#: free, so four equations hold five unknowns (underdetermined). "completed": the derived moment
#: balance (M_1 + M_2 - F L_d cos beta) and the tip-slope condition of the rigid platform in the
#: form theta_1 = theta_2 (both ends clamped to one body): four equations, four unknowns. The
#: full condition, theta_1 = theta_2 = |beta| (ends perpendicular to AB), would make it five
#: equations besides the moment balance: see :func:`tip_slope_closure`.
VARIANTS = ("printed", "completed")


@dataclass
class PaperModelResult:
    """Solution of Eq 4 for one pair of panel lengths (mm, rad, per unit EI)."""

    L_a: float
    L_b: float
    L_d: float
    variant: str
    x_M: float  # NaN unless success
    z_M: float  # NaN unless success
    beta: float  # NaN unless success
    success: bool
    message: str  # the verdict (whether the constraints and the balance are met to _SOLVED)
    diagnosis: str  # where the best start stopped, and SLSQP's message: depends on the last bits
    f: float  # F_x / EI, 1/mm^2
    theta_1: float  # end slope of panel 1 (tension, inside), rad
    theta_2: float  # end slope of panel 2 (compression, outside), rad
    lambda_1: float
    lambda_2: float
    A: np.ndarray = field(repr=False)  # end points where SLSQP stopped (also on failure), mm
    B: np.ndarray = field(repr=False)
    moment_residual: float  # derived balance M_1 + M_2 - F L_d cos beta, per EI (1/mm)
    constraint_residual: float  # largest |equality constraint| (mm or rad)
    perpendicularity: float  # |beta| - mean end slope (rad): 0 when the ends are normal to AB
    nit: int
    starts_tried: int  # how many SLSQP starts were run (see START_FORCE_SCALES): depends on the last bits


def sqp_start(L_a, L_b, *, L_d):
    """The default SLSQP start for Eq 4, from the constant-curvature picture.

    Both panels bent by the common angle |L_a - L_b|/L_d, F from the moment balance of
    those arcs, the arc curvature put at the tension panel's base and at the
    compression panel's tip (so that both lambdas lie in their domains).

    Returns
    -------
    ndarray, shape (5,)
        The paper's unknowns (F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2).

    Examples
    --------
    >>> print(" ".join(f"{v:.4f}" for v in sqp_start(300.0, 200.0, L_d=210.0)))
    0.9376 0.4762 0.4762 1.1333 -0.8295
    """
    return _start(min(L_a, L_b), max(L_a, L_b), L_d)


def _start(L_in, L_out, L_d):
    theta = min(abs(L_out - L_in) / L_d, 1.5)
    k_in, k_out = theta / L_in, theta / L_out  # arc curvatures
    f = (k_in + k_out) / (L_d * np.cos(theta))  # the x-force couple balancing both end moments
    # The tension panel's curvature grows along it and the compression panel's shrinks, so
    # the arc curvature is put at the tension panel's base and the compression panel's tip:
    # both lambdas are then inside their domains (lambda_1 >= 1, lambda_2 + cos theta >= 0).
    return np.array([f * L_d**2, theta, theta, 1 + k_in**2 / (2 * f), k_out**2 / (2 * f) - np.cos(theta)])


#: Eq 4 counts as solved when its constraints (mm, rad) and L_d times its moment balance per EI are met
#: to this, far above where SLSQP and Newton's polish end (round-off).
_SOLVED = 1e-6

#: Factors applied to the start's force when the constant-curvature start fails (in this order).
START_FORCE_SCALES = (1.0, 0.5, 2.0, 0.3, 3.0)


def _scaled_start(base, scale):
    """The start with F scaled, keeping the base curvature of panel 1 and tip curvature of panel 2."""
    p, th1, th2, lam1, lam2 = base
    return np.array([p * scale, th1, th2, 1 + (lam1 - 1) / scale, (lam2 + np.cos(th2)) / scale - np.cos(th2)])


def _to_base_curvatures(v):
    """(p, th1, th2, lam1, lam2) -> (p, th1, th2, a1, a2), a_i = base curvature times L_d.

    From the first integrals at s = 0: lambda_1 = 1 + a_1^2/(2p), lambda_2 = -1 + a_2^2/(2p),
    so any a_i >= 0 keeps lambda_1 >= 1 and lambda_2 >= -1: SQP can then not leave the
    domain of Eqs 2–8, which it does with the lambdas as variables.
    """
    p, th1, th2, lam1, lam2 = v
    return np.array([p, th1, th2, np.sqrt(2 * p * max(lam1 - 1, 0.0)), np.sqrt(2 * p * max(lam2 + 1, 0.0))])


def _to_lambdas(u):
    p, th1, th2, a1, a2 = u
    return np.array([p, th1, th2, 1 + a1**2 / (2 * p), -1 + a2**2 / (2 * p)])


def paper_forward_kinematics(L_a, L_b, *, L_d, variant="completed", x0=None, tol=1e-12, maxiter=100):
    """Pose of the platform from the paper's formulation, Eq 4 solved by SLSQP (Eqs 2–10).

    Unknowns ``(F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2)``; equality constraints:
    the two lengths (Eqs 2 and 3) and ``|AB| = L_d`` (from Eqs 5–8), plus those of the
    variant (see :data:`VARIANTS`); objective: the square of the moment balance
    (:func:`moment_balance`, times L_d to make it dimensionless). Panel 1 is the shorter
    panel (tension, inside of the bend), panel 2 the longer; the bend goes toward -Z with
    beta > 0 when L_a > L_b (Table 1), toward +Z with beta < 0 when L_a < L_b.

    Parameters
    ----------
    L_a, L_b : float
        Panel lengths (mm), finite, positive and different (equal lengths give the
        straight pose, where the elliptic forms degenerate: F = 0, lambda infinite).
    L_d : float, keyword-only
        Distance C–D = |AB| (mm).
    variant : {"completed", "printed"}
    x0 : array_like of 5 floats, optional
        Start ``(F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2)``; default from the
        constant-curvature picture.
    tol, maxiter : passed to ``scipy.optimize.minimize(method="SLSQP")``.

    Returns
    -------
    PaperModelResult
        ``success`` when a start meets the constraints and the moment balance to 1e-6
        (then, for the completed variant, Newton's steps locate the root to round-off);
        ``message`` says which was not met otherwise, ``diagnosis`` where the best start
        stopped (that, and how many starts were tried, depend on the machine's last bits).

    Raises
    ------
    ValueError
        For non-finite or non-positive lengths, L_a == L_b, or an unknown variant.

    Examples
    --------
    >>> r = paper_forward_kinematics(200.0, 150.0, L_d=210.0)
    >>> print(r.success, f"{r.x_M:.2f} {r.z_M:.2f} {np.degrees(r.beta):.2f}")
    True 173.85 -122.35 13.65
    """
    L_a, L_b = positive_scalar("L_a", L_a, "mm"), positive_scalar("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    within_scale("L_a", L_a, L_d, "L_d")
    within_scale("L_b", L_b, L_d, "L_d")
    if L_a == L_b:
        raise ValueError(f"L_a = L_b = {L_a!r}: the straight pose, where Eqs 2–8 degenerate (F = 0)")
    choice("variant", variant, VARIANTS)
    positive_scalar("tol", tol)
    count("maxiter", maxiter, 1)
    side = -1 if L_a > L_b else 1  # direction of the bend along Z
    L_in, L_out = min(L_a, L_b), max(L_a, L_b)

    evaluated = {}  # SLSQP asks for the objective and the constraints at the same points: evaluate each once

    def pieces(u):
        key = u.tobytes()
        if key not in evaluated:
            if len(evaluated) > 64:
                evaluated.clear()
            v = _to_lambdas(u)
            p, th1, th2, lam1, lam2 = v
            f = p / L_d**2
            A, B, beta, k1, k2, *lengths = eq4_state(f, th1, th2, lam1, lam2, L_d, side)  # NaN: SLSQP's penalty below
            evaluated[key] = (v, f, A, B, beta, k1, k2, lengths)
        return evaluated[key]

    form = "printed" if variant == "printed" else "derived"

    def objective(u):
        v, f, A, B, beta, k1, k2, _ = pieces(u)
        value = (L_d * moment_balance(k1, k2, f, L_d, beta, form)) ** 2  # Eq 4, objective
        return float(value) if np.isfinite(value) else 1e6

    def equalities(u):
        v, f, A, B, beta, k1, k2, (length_1, length_2) = pieces(u)
        p, th1, th2, lam1, lam2 = v
        eq = [
            (length_1 - L_in) / L_d,  # Eq 4, first constraint
            (length_2 - L_out) / L_d,  # Eq 4, second constraint
            (np.hypot(*(A - B)) - L_d) / L_d,  # Eq 4, third constraint
        ]
        if variant == "completed":
            eq += [th1 - th2]  # both ends clamped to the rigid platform
        eq = np.array(eq, dtype=float)
        return np.where(np.isfinite(eq), eq, 1e3)

    # Variables: F L_d^2/EI, the end slopes, and the base curvatures (times L_d) that stand
    # for the lambdas (see _to_base_curvatures); lambda_1 > 1 strictly keeps Eq 2 finite.
    bounds = [(1e-8, 1e4), (0.0, np.pi / 2), (0.0, np.pi / 2), (1e-9, 1e3), (1e-9, 1e3)]
    constraints = [
        {"type": "eq", "fun": equalities},
        # No inflection inside the compression panel: lambda_2 + cos theta_2 >= 0 (Eq 6's domain).
        {"type": "ineq", "fun": lambda u: np.array([_to_lambdas(u)[4] + np.cos(u[2])])},
    ]
    if x0 is None:
        # The constant-curvature start, then the same with F scaled: SLSQP also stops at
        # constrained minima where the moment balance is not met (e.g. F -> 0).
        base = _start(L_in, L_out, L_d)
        starts = [_scaled_start(base, scale) for scale in START_FORCE_SCALES]
    else:
        start = real_array("x0", x0)
        if start.shape != (5,):
            raise ValueError(f"x0 must be 5 numbers (F L_d^2/EI, theta_1, theta_2, lambda_1, lambda_2); got shape {start.shape}")
        starts = [start]

    best = None
    for tried, start in enumerate(starts, start=1):
        sol = minimize(objective, _to_base_curvatures(start), method="SLSQP", bounds=bounds,
                       constraints=constraints, options={"ftol": tol, "maxiter": maxiter})
        v, f, A, B, beta, k1, k2, _ = pieces(sol.x)
        eq = equalities(sol.x)
        violation = float(np.max(np.abs(eq * np.r_[[L_d] * 3, np.ones(eq.size - 3)])))  # mm, rad
        balance = float(moment_balance(k1, k2, f, L_d, beta, form))
        feasible = np.isfinite(violation) and violation < _SOLVED
        balanced = np.isfinite(balance) and abs(balance) * L_d < _SOLVED
        diagnosis = _diagnosis(sol.message, v, violation, balance * L_d, feasible, balanced)
        score = (not (feasible and balanced), not feasible, abs(balance) if np.isfinite(balance) else np.inf)
        if best is None or score < best[0]:
            best = (score, sol, v, f, A, B, beta, k1, k2, violation, diagnosis, tried)
        if feasible and balanced:
            break
    score, sol, v, f, A, B, beta, k1, k2, violation, diagnosis, tried = best
    success = not score[0]
    if success:
        message = f"Eq 4 solved: constraints and moment balance met to {power(_SOLVED)}"
    elif score[1]:
        message = f"no start meets Eq 4's constraints to {power(_SOLVED)} mm"
    else:
        message = f"no start meets the moment balance to {power(_SOLVED)} (L_d times its residual per EI)"
    if success and variant == "completed":
        # Square: four equalities and the balance in five unknowns. SLSQP stops where the last bits
        # decide; Newton's steps from there find the root to round-off, the same on every machine.
        def square(u):
            v, f, A, B, beta, k1, k2, _ = pieces(u)
            return np.r_[equalities(u), L_d * moment_balance(k1, k2, f, L_d, beta, form)]

        polished = _newton_polish(square, sol.x)
        v, f, A, B, beta, k1, k2, _ = pieces(polished)
        eq = equalities(polished)
        violation = float(np.max(np.abs(eq * np.r_[[L_d] * 3, np.ones(eq.size - 3)])))
    x_M, z_M, beta = platform_pose(A, B)
    mean_slope = 0.5 * (v[1] + v[2])
    perpendicularity = float(abs(beta) - mean_slope)
    moment_residual = float(moment_balance(k1, k2, f, L_d, beta, "derived"))
    if not success:  # no pose is reported for a failure; A, B and the unknowns say where SLSQP stopped
        x_M = z_M = beta = np.nan
    return PaperModelResult(
        L_a=L_a, L_b=L_b, L_d=L_d, variant=variant,
        x_M=float(x_M), z_M=float(z_M), beta=float(beta),
        success=success, message=message, diagnosis=diagnosis,
        f=float(f), theta_1=float(v[1]), theta_2=float(v[2]), lambda_1=float(v[3]), lambda_2=float(v[4]),
        A=A, B=B,
        moment_residual=moment_residual,
        constraint_residual=violation,
        perpendicularity=perpendicularity,
        nit=int(sol.nit),
        starts_tried=tried,
    )


def _diagnosis(message, v, violation, balance, feasible, balanced):
    """Where a start stopped, in words (SLSQP's ``message`` first): it depends on the machine's last bits."""
    if not feasible:
        return f"{message}; equality constraints violated by {violation:.3g}"
    if balanced:
        return str(message)
    if v[4] + np.cos(v[2]) < 1e-4:
        why = (f"panel 2's end curvature is zero (lambda_2 + cos theta_2 = {v[4] + np.cos(v[2]):.1e}): "
               "a balance needs an inflection in panel 2, outside Eqs 3 and 6")
    elif v[0] < 1e-3:
        why = f"F -> 0 (F L_d^2/EI = {v[0]:.1e}): the constant-curvature limit, where nothing balances the end moments"
    else:
        why = "a constrained minimum of the residual"
    return f"{message}, but the moment balance is not met: L_d*|residual| = {abs(balance):.3g}; {why}"


#: Newton steps of :func:`_newton_polish`, and the relative step of its central differences.
_NEWTON_STEPS, _DIFFERENCE_STEP = 12, 1e-6


def _newton_polish(residual, u):
    """Newton's method on a square system from ``u``, with a central-difference Jacobian; the best point it visits.

    Each step solves the linearised system; it ends when a step no longer reduces the
    largest |residual| (round-off reached) or after :data:`_NEWTON_STEPS` steps. The root
    is then located to round-off whatever the Jacobian's small error (which only slows the
    convergence), so that machines that differ in their last bits agree on it.
    """
    u = np.array(u, dtype=float)
    r = residual(u)
    best, best_norm = u, float(np.max(np.abs(r)))
    for _ in range(_NEWTON_STEPS):
        h = _DIFFERENCE_STEP * np.maximum(np.abs(u), 1e-3)
        jacobian = np.column_stack([(residual(u + h[k] * e) - residual(u - h[k] * e)) / (2 * h[k])
                                    for k, e in enumerate(np.eye(u.size))])
        try:
            u = u - np.linalg.solve(jacobian, r)
        except np.linalg.LinAlgError:
            break
        r = residual(u)
        norm = float(np.max(np.abs(r)))
        if not np.isfinite(norm) or norm >= best_norm:
            break
        best, best_norm = u, norm
    return best


def printed_multistart(L_a, L_b, *, L_d, rng, n_starts=10):
    """Eq 4 as printed (variant "printed") from seeded random starts around the constant-curvature guess.

    Each start scales the force by exp(U(-1, 1)) and both end slopes by U(0.3, 1.5).

    Parameters
    ----------
    L_a, L_b, L_d : float
        Lengths (mm).
    rng : numpy.random.Generator
        The only source of randomness.
    n_starts : int

    Returns
    -------
    pandas.DataFrame
        One row per start: ``start``, ``success``, where SLSQP stopped (``x_M``, ``z_M``,
        ``beta_deg`` from the end points, also when it failed), ``theta_1_deg``,
        ``theta_2_deg``, ``F_Ld2_per_EI``, ``constraints_mm`` (largest equality
        violation) and ``solved`` (the verdict). The problem has a family of solutions
        (:func:`flexpanel.paper_fk.printed.eq4_family`), so where each start stops, and how
        many meet the printed objective, depend on the machine's last bits: report what is
        robust about them (:func:`spread_on_constraints`).
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator (numpy.random.default_rng(seed)); got {rng!r}")
    count("n_starts", n_starts, 1)
    base = sqp_start(L_a, L_b, L_d=L_d)
    runs = []
    for k in range(n_starts):
        start = base.copy()
        start[0] *= np.exp(rng.uniform(-1, 1))  # F L_d^2/EI
        start[1:3] *= rng.uniform(0.3, 1.5, 2)  # both end slopes
        r = paper_forward_kinematics(L_a, L_b, L_d=L_d, variant="printed", x0=start)
        x_M, z_M, beta = platform_pose(r.A, r.B)  # where SLSQP stopped, also when it failed
        runs.append({"start": k, "success": r.success, "x_M": float(x_M), "z_M": float(z_M),
                     "beta_deg": float(np.degrees(beta)), "theta_1_deg": np.degrees(r.theta_1),
                     "theta_2_deg": np.degrees(r.theta_2), "F_Ld2_per_EI": r.f * L_d**2,
                     "constraints_mm": r.constraint_residual, "solved": r.message})
    return pd.DataFrame(runs)


def spread_on_constraints(runs, tolerance=_SOLVED):
    """How far apart the starts of :func:`printed_multistart` that end on Eq 4's constraints stop: the span of x_M (mm).

    Where each start stops depends on the machine's last bits, but that they stop far apart
    (tens of millimetres at Table 1's inputs) does not: compare the span with a stated
    distance, far from it, to say so.

    >>> import pandas as pd
    >>> spread_on_constraints(pd.DataFrame({"x_M": [200.0, 240.0, 260.0], "constraints_mm": [0.0, 0.0, 5.0]}))
    40.0
    """
    feasible = runs[runs["constraints_mm"] < tolerance]
    return float(feasible["x_M"].max() - feasible["x_M"].min()) if len(feasible) else 0.0


def paper_model_table(poses, *, L_d):
    """The completed Eq 4 for each commanded pair of lengths of ``poses`` (Table 1's inputs).

    Returns
    -------
    (table, runs) : (pandas.DataFrame, list of PaperModelResult)
        ``L_a``, ``L_b``, ``success``, ``x_M``, ``z_M``, ``beta_deg``, ``theta_L_deg``,
        ``perp_defect_deg`` (|beta| - end slope: the angle between the platform and the
        panel ends' normal that this completion gives up), ``F_Ld2_per_EI``,
        ``lambda_1``, ``lambda_2``, all NaN where no start solves Eq 4 (where SLSQP stopped
        there depends on the machine's last bits); and the results themselves.
    """
    runs = [paper_forward_kinematics(a, b, L_d=L_d) for a, b in zip(poses["L_a"], poses["L_b"])]

    def solved(values):
        return [value if r.success else np.nan for value, r in zip(values, runs)]

    table = pd.DataFrame({
        "L_a": poses["L_a"].to_numpy(), "L_b": poses["L_b"].to_numpy(),
        "success": [r.success for r in runs],
        "x_M": [r.x_M for r in runs], "z_M": [r.z_M for r in runs],
        "beta_deg": [np.degrees(r.beta) for r in runs],
        "theta_L_deg": solved(np.degrees(r.theta_1) for r in runs),
        "perp_defect_deg": solved(np.degrees(r.perpendicularity) for r in runs),
        "F_Ld2_per_EI": solved(r.f * L_d**2 for r in runs),
        "lambda_1": solved(r.lambda_1 for r in runs), "lambda_2": solved(r.lambda_2 for r in runs),
    })
    return table, runs
