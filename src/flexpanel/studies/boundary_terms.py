"""Terms at the panels' boundaries, screened: a tilt or a compliance at the rollers, and weight.

The equilibrium model (:mod:`flexpanel.equilibrium`) holds each panel at angle 0 where it
leaves its rollers and loads the platform only through the panels. Three effects a reader
might suspect change those boundary conditions, and so the surface of poses the robot can
reach, not only what the tracker sees of it:

- **roller tilt** (``tilt_a``, ``tilt_b``, rad): the panel leaves its rollers at this angle
  to the x axis (theta(0) = tilt; positive towards +z), a mounting error of the rollers;
- **roller compliance** (``compliance_a``, ``compliance_b``, mm): a torsional spring where
  the panel leaves its rollers, theta(0) = c theta'(0), c = EI / k_spring: positive for a
  spring that gives way to the panel's moment, 0 for rigid rollers (a negative c turns
  the panel against its moment, as a longer straight clamp would);
- **weight in the bending plane** (``load_x``, ``load_z``: a force on the platform at its
  midpoint M; ``panel_load_x``, ``panel_load_z``: a force per length along the panels'
  elastic parts; both per unit EI_A, 1/mm^2 and 1/mm^3): the paper's model is "without
  gravity" (Figure 2) and it states neither the robot's orientation nor its panels'
  stiffness or mass, so each load's direction and size are free.
- **natural curvature** (``curvature_a``, ``curvature_b``, 1/mm): a panel curved at rest,
  moment EI (theta' - kappa_0). With both ends' angles held, it leaves the elastica's
  equation unchanged and enters only the platform's moment balance, as a couple
  EI_A kappa_A + EI_B kappa_B on the platform: its sensitivities are computed, but it is not
  a group of :func:`screen` (its effect over its plausible range is in notebook 10's
  sensitivities).

They need boundary conditions the solver does not have, so before building them into it
this module asks whether the measured poses want them at all, with a second, independent
model of the same equilibrium: each panel's elastica integrated from its rollers
(:func:`scipy.integrate.solve_ivp`, DOP853) with its variational equations, and Newton's
method on the platform's closure and balance (Eqs 9-10 and the moment balance), started
from the equilibrium model's solution. With every boundary term zero it is the
equilibrium model (:func:`equilibrium_check`, to the integration's tolerance), and its
sensitivities to every parameter, the geometry's, the measurement's terms
(:mod:`flexpanel.equilibrium.terms`) and the boundary terms, are exact (the variational
equations and the implicit-function theorem; checked against central differences in the
tests). :func:`screen` refits a calibrated model with each group of boundary terms added
(Gauss-Newton with these sensitivities), once free and once within the group's plausible
range.

A screen, not a score: it uses all the poses, and its fits are not repeated without each
pose.

Public API: :data:`BOUNDARY_TERMS`, :data:`BOUNDARY_UNITS`, :data:`GROUPS`, :data:`ALL_PARAMETERS`,
:func:`shooting_poses`, :func:`equilibrium_check`, :func:`screen`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

from ..data import pose_arrays
from ..equilibrium.calibration import PARAMETERS, geometry_ranges, pose_errors
from ..equilibrium.geometry import GEOMETRY_PARAMETERS, Geometry
from ..equilibrium.terms import NO_TERMS, TERM_PARAMETERS, Terms, observed

__all__ = ["BOUNDARY_TERMS", "BOUNDARY_UNITS", "GROUPS", "ALL_PARAMETERS", "shooting_poses", "equilibrium_check", "screen"]

#: The boundary terms, in the order of :func:`shooting_poses`' sensitivities (after :data:`PARAMETERS`).
BOUNDARY_TERMS = ("tilt_a", "tilt_b", "compliance_a", "compliance_b", "load_x", "load_z", "panel_load_x",
                  "panel_load_z", "curvature_a", "curvature_b")
#: Their units (the loads per unit EI_A).
BOUNDARY_UNITS = {"tilt_a": "rad", "tilt_b": "rad", "compliance_a": "mm", "compliance_b": "mm", "load_x": "1/mm^2",
                  "load_z": "1/mm^2", "panel_load_x": "1/mm^3", "panel_load_z": "1/mm^3", "curvature_a": "1/mm",
                  "curvature_b": "1/mm"}
#: The groups screened (natural curvature is not: see above), each added to the calibrated model on its own.
GROUPS = {"roller tilt": ("tilt_a", "tilt_b"), "roller compliance": ("compliance_a", "compliance_b"),
          "platform weight": ("load_x", "load_z"), "panel weight": ("panel_load_x", "panel_load_z")}
#: Every parameter of the shooting model: the calibration's and the boundary terms.
ALL_PARAMETERS = PARAMETERS + BOUNDARY_TERMS

#: The integration's relative and absolute tolerances (mm, rad), Newton's step tolerance (mm) and iterations.
_RTOL, _ATOL, _NEWTON_TOL, _NEWTON_ITERATIONS = 1e-12, 1e-12, 1e-10, 20
#: Columns of a panel's sensitivities: start angle, start moment, tip force, load per length, stiffness, natural
#: curvature, length (the last not in the variational equations).
_THETA0, _M0, _PX, _PZ, _QX, _QZ, _EI, _K0, _LENGTH = range(9)
_VARIATIONAL = _LENGTH
#: The values of :func:`_equations`: the geometry's four, the two lengths, the boundary terms.
_VALUES = 6 + len(BOUNDARY_TERMS)


def _rhs(length, stiffness, force, load, curvature):
    """The elastica and its variational equations for k panels at once, along sigma = s / l in [0, 1].

    theta' = m / EI + k0, m' = N_x sin(theta) - N_z cos(theta), N(s) = P + q (l - s): the force
    of the outer part of the panel on the inner (per unit EI_A); m the bending moment, k0 the
    panel's natural curvature. The state of a panel is (theta, m, x, z) and its (4, 8)
    sensitivities to (theta0, m0, P_x, P_z, q_x, q_z, EI, k0); all arguments are arrays over
    the panels ((k,) or (k, 2)).
    """
    k = length.shape[0]

    def derivative(s, y):
        """d(state)/ds at arc length s (k,) for states y (k, 36)."""
        theta, m = y[:, 0], y[:, 1]
        sin, cos = np.sin(theta), np.cos(theta)
        rest = length - s
        n_x, n_z = force[:, 0] + load[:, 0] * rest, force[:, 1] + load[:, 1] * rest
        d = y[:, 4:].reshape(k, 4, _VARIATIONAL)
        out = np.empty_like(y)
        out[:, 0], out[:, 1], out[:, 2], out[:, 3] = m / stiffness + curvature, n_x * sin - n_z * cos, cos, sin
        variation = np.zeros((k, 4, _VARIATIONAL))
        variation[:, 0] = d[:, 1] / stiffness[:, None]
        variation[:, 1] = (n_x * cos + n_z * sin)[:, None] * d[:, 0]
        variation[:, 2], variation[:, 3] = -sin[:, None] * d[:, 0], cos[:, None] * d[:, 0]
        variation[:, 0, _EI] -= m / stiffness**2
        variation[:, 0, _K0] += 1.0
        variation[:, 1, _PX] += sin
        variation[:, 1, _PZ] -= cos
        variation[:, 1, _QX] += rest * sin
        variation[:, 1, _QZ] -= rest * cos
        out[:, 4:] = variation.reshape(k, -1)
        return out

    def rhs(sigma, flat):
        y = flat.reshape(k, -1)
        return (length[:, None] * derivative(sigma * length, y)).ravel()

    return rhs, derivative


def _panels(theta0, moment0, base_z, clamp, force, load, length, stiffness, curvature):
    """k panels' end states (k, 4) = (theta, m, x, z) and sensitivities (k, 4, 9) to (theta0, m0, P, q, EI, k0, l).

    Each elastic part starts at the end of a straight base clamp ``clamp`` leaving (0,
    base_z) at angle theta0; the clamp's own sensitivity is added by the caller.
    """
    k = length.shape[0]
    rhs, derivative = _rhs(length, stiffness, force, load, curvature)
    y0 = np.zeros((k, 4 + 4 * _VARIATIONAL))
    y0[:, 0], y0[:, 1] = theta0, moment0
    y0[:, 2], y0[:, 3] = clamp * np.cos(theta0), base_z + clamp * np.sin(theta0)
    d0 = np.zeros((k, 4, _VARIATIONAL))
    d0[:, 0, _THETA0], d0[:, 1, _M0] = 1.0, 1.0
    d0[:, 2, _THETA0], d0[:, 3, _THETA0] = -clamp * np.sin(theta0), clamp * np.cos(theta0)
    y0[:, 4:] = d0.reshape(k, -1)
    solution = solve_ivp(rhs, (0.0, 1.0), y0.ravel(), method="DOP853", rtol=_RTOL, atol=_ATOL)
    if not solution.success:
        raise RuntimeError(f"the panels' integration failed: {solution.message}")
    end = solution.y[:, -1].reshape(k, -1)
    d = np.zeros((k, 4, _VARIATIONAL + 1))
    d[:, :, :_VARIATIONAL] = end[:, 4:].reshape(k, 4, _VARIATIONAL)
    # a longer elastic part: the state moves on by the equations at its end, and N = P + q (l - s) by q
    d[:, :, _LENGTH] = (derivative(length, end)[:, :4] + d[:, :, _PX] * load[:, :1] + d[:, :, _PZ] * load[:, 1:])
    return end[:, :4], d


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _equations(u, values, L_d):
    """Closure and balance of n poses: residuals (n, 5), d/du (n, 5, 5), d/d(values) (n, 5, 16); the poses and theirs.

    ``u`` (n, 5) = (m_A(0), m_B(0), beta, P_x, P_z) (P: the platform's force on panel A; on B
    it is the platform load minus P); ``values`` (n, 16) = (platform_width, base_clamp,
    platform_clamp, stiffness_ratio, L_a, L_b, and the boundary terms).
    """
    n = u.shape[0]
    width, base, tip, ratio = values[:, 0], values[:, 1], values[:, 2], values[:, 3]
    load, panel_load = values[:, 10:12], values[:, 12:14]
    moment0, beta, force = u[:, 0:2], u[:, 2], u[:, 3:5]
    stiffness = np.stack([np.ones(n), ratio], axis=1)                           # (n, 2 panels)
    theta0 = values[:, 6:8] + values[:, 8:10] * moment0 / stiffness
    forces = np.stack([force, load - force], axis=1)                            # the platform's balance
    base_z = np.broadcast_to([0.0, -L_d], (n, 2))
    ends, d = _panels(theta0.T.ravel(), moment0.T.ravel(), base_z.T.ravel(), np.tile(base, 2),
                      forces.transpose(1, 0, 2).reshape(-1, 2), np.tile(panel_load, (2, 1)),
                      (values[:, 4:6] - (base + tip)[:, None]).T.ravel(), stiffness.T.ravel(),
                      values[:, 14:16].T.ravel())
    ends, d = ends.reshape(2, n, 4), d.reshape(2, n, 4, _VARIATIONAL + 1)
    to_u, to_v = [], []
    for i in range(2):  # chain rule from each panel's inputs (theta0, m0, P, q, EI, k0, l) to u and the values
        du, dv = np.zeros((n, _VARIATIONAL + 1, 5)), np.zeros((n, _VARIATIONAL + 1, _VALUES))
        du[:, _THETA0, i] = values[:, 8 + i] / stiffness[:, i]
        du[:, _M0, i] = 1.0
        du[:, _PX, 3], du[:, _PZ, 4] = (1.0, 1.0) if i == 0 else (-1.0, -1.0)
        dv[:, _THETA0, 6 + i] = 1.0                                             # tilt
        dv[:, _THETA0, 8 + i] = moment0[:, i] / stiffness[:, i]                 # compliance
        if i == 1:
            dv[:, _PX, 10], dv[:, _PZ, 11] = 1.0, 1.0                           # the platform load acts on B's share
            dv[:, _EI, 3] = 1.0
            dv[:, _THETA0, 3] = -values[:, 9] * moment0[:, 1] / ratio**2
        dv[:, _QX, 12], dv[:, _QZ, 13], dv[:, _K0, 14 + i] = 1.0, 1.0, 1.0
        dv[:, _LENGTH, 1], dv[:, _LENGTH, 2], dv[:, _LENGTH, 4 + i] = -1.0, -1.0, 1.0
        d_values = d[i] @ dv
        d_values[:, 2, 1] += np.cos(theta0[:, i])    # the base clamp moves the elastic part's start
        d_values[:, 3, 1] += np.sin(theta0[:, i])
        to_u.append(d[i] @ du)
        to_v.append(d_values)
    a, b = ends
    sin, cos = np.sin(beta), np.cos(beta)
    tangent = np.stack([cos, -sin], axis=-1)
    gap = a[:, 2:] - b[:, 2:]
    q = 2 * force - load
    residual = np.stack([a[:, 0] + beta, b[:, 0] + beta, gap[:, 0] - width * sin, gap[:, 1] - width * cos,
                         -a[:, 1] - b[:, 1] - 0.5 * _cross(gap, q) + tip * _cross(tangent, load)], axis=-1)
    r_a, r_b = np.zeros((n, 5, 4)), np.zeros((n, 5, 4))  # d residual / d (theta, m, x, z) of A's and B's ends
    r_a[:, 0, 0], r_b[:, 1, 0] = 1.0, 1.0
    r_a[:, 2, 2], r_b[:, 2, 2], r_a[:, 3, 3], r_b[:, 3, 3] = 1.0, -1.0, 1.0, -1.0
    r_a[:, 4, 1], r_b[:, 4, 1] = -1.0, -1.0
    r_a[:, 4, 2], r_a[:, 4, 3], r_b[:, 4, 2], r_b[:, 4, 3] = -0.5 * q[:, 1], 0.5 * q[:, 0], 0.5 * q[:, 1], -0.5 * q[:, 0]
    explicit_u, explicit_v = np.zeros((n, 5, 5)), np.zeros((n, 5, _VALUES))
    explicit_u[:, 0, 2], explicit_u[:, 1, 2] = 1.0, 1.0
    explicit_u[:, 2, 2], explicit_u[:, 3, 2] = -width * cos, width * sin
    explicit_u[:, 4, 2] = tip * (-sin * load[:, 1] + cos * load[:, 0])
    explicit_u[:, 4, 3], explicit_u[:, 4, 4] = gap[:, 1], -gap[:, 0]
    explicit_v[:, 2, 0], explicit_v[:, 3, 0] = -sin, -cos
    explicit_v[:, 4, 2] = _cross(tangent, load)
    explicit_v[:, 4, 10], explicit_v[:, 4, 11] = -0.5 * gap[:, 1] + tip * sin, 0.5 * gap[:, 0] + tip * cos
    d_u = r_a @ to_u[0] + r_b @ to_u[1] + explicit_u
    d_v = r_a @ to_v[0] + r_b @ to_v[1] + explicit_v
    pose = np.stack([(a[:, 2] + b[:, 2]) / 2 + tip * cos, (a[:, 3] + b[:, 3]) / 2 - tip * sin, beta], axis=-1)
    pose_u, pose_v = np.zeros((n, 3, 5)), np.zeros((n, 3, _VALUES))
    pose_u[:, :2] = 0.5 * (to_u[0] + to_u[1])[:, 2:4]     # the midpoint of the elastic ends, then the clamp
    pose_v[:, :2] = 0.5 * (to_v[0] + to_v[1])[:, 2:4]
    pose_u[:, 0, 2] -= tip * sin
    pose_u[:, 1, 2] -= tip * cos
    pose_u[:, 2, 2] = 1.0
    pose_v[:, 0, 2] += cos
    pose_v[:, 1, 2] -= sin
    return residual, d_u, d_v, pose, pose_u, pose_v


def _solve(values, L_d, start):
    """Newton on u for n poses together; returns u (n, 5), the poses (n, 3) and d(pose)/d(values) (n, 3, 16)."""
    u = np.array(start, dtype=float)
    scale = np.array([L_d, L_d, 1.0, L_d**2, L_d**2])
    for _ in range(_NEWTON_ITERATIONS):
        residual, d_u, _, _, _, _ = _equations(u, values, L_d)
        step = np.linalg.solve(d_u, -residual[..., None])[..., 0]
        u = u + step
        if np.max(np.abs(step * scale)) < _NEWTON_TOL:
            break
    else:
        raise RuntimeError(f"Newton did not converge for the poses with values {values[0]}")
    _, d_u, d_v, pose, pose_u, pose_v = _equations(u, values, L_d)
    return u, pose, pose_v - pose_u @ np.linalg.solve(d_u, d_v)


def _start(forward, geometry, L_d):
    """Newton's start from the equilibrium model's solution: (m_A(0), m_B(0), beta, P_x, P_z) per pose."""
    width, base, tip, ratio = geometry.values(L_d)
    beta, force = np.asarray(forward.beta, dtype=float), np.asarray(forward.force, dtype=float)
    end_offset = tip * np.stack([np.cos(beta), -np.sin(beta)], axis=-1)
    a_end, b_end = forward.A - end_offset, forward.B - end_offset
    m_a = forward.moment_A + _cross(a_end - np.array([base, 0.0]), force)
    m_b = ratio * forward.moment_B + _cross(b_end - np.array([base, -L_d]), -force)
    return np.stack([m_a, m_b, beta, force[:, 0], force[:, 1]], axis=-1)


def _split(parameters, L_d):
    """Geometry, Terms and the boundary values of a dict over :data:`ALL_PARAMETERS` (missing: nominal)."""
    geometry = Geometry(**{name: parameters[name] for name in GEOMETRY_PARAMETERS if name in parameters})
    terms = Terms(**{name: parameters[name] for name in TERM_PARAMETERS if name in parameters})
    boundary = np.array([parameters.get(name, 0.0) for name in BOUNDARY_TERMS], dtype=float)
    return geometry.resolved(L_d), terms, boundary


def shooting_poses(poses, parameters, *, L_d, starts=None):
    """The shooting model's poses at each pose's commanded lengths, as the tracker sees them, and their sensitivities.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1` (or rows of it): the commanded lengths.
    parameters : dict
        Values by name among :data:`ALL_PARAMETERS` (the geometry's, the measurement's
        terms, the boundary terms); missing ones are nominal (the idealised robot, zero).
    L_d : float, keyword-only
    starts : ndarray (n, 5), optional
        Newton's starting states (default: from the equilibrium model's solution with the
        boundary terms zero).

    Returns
    -------
    (pose, sensitivity, states) : (ndarray (n, 3), ndarray (n, 3, 21), ndarray (n, 5))
        The observed (x_M, z_M, beta), d(observed pose)/d(:data:`ALL_PARAMETERS`) and the
        solved states (starts for a next call nearby).

    >>> from flexpanel import load_table1
    >>> pose, sensitivity, _ = shooting_poses(load_table1().iloc[:1], {"tilt_a": 0.01}, L_d=210.0)
    >>> sensitivity.shape
    (1, 3, 21)
    """
    geometry, terms, boundary = _split(parameters, L_d)
    p = pose_arrays(poses)
    if starts is None:
        _, forward = pose_errors(poses, geometry, L_d=L_d, terms=terms)
        starts = _start(forward, geometry, L_d)
    values = np.tile(np.concatenate([geometry.values(L_d), [0.0, 0.0], boundary]).astype(float), (len(p.L_a), 1))
    values[:, 4], values[:, 5] = p.L_a + terms.offset_a, p.L_b + terms.offset_b
    states, model, sensitivity = _solve(values, L_d, starts)
    d_lengths, d_geometry, d_boundary = sensitivity[:, :, 4:6], sensitivity[:, :, 0:4], sensitivity[:, :, 6:]
    seen, (_, seen_geometry, seen_terms) = observed(model[:, 0], model[:, 1], model[:, 2], terms,
                                                    (d_lengths, np.concatenate([d_geometry, d_boundary], axis=-1)))
    full = np.concatenate([seen_geometry[:, :, :4], seen_terms, seen_geometry[:, :, 4:]], axis=-1)
    return seen, full, states


def equilibrium_check(poses, parameters, *, L_d):
    """Largest |shooting model - equilibrium model| over the poses, boundary terms zero: (mm in position, rad in beta)."""
    geometry, terms, boundary = _split(parameters, L_d)
    if np.any(boundary):
        raise ValueError(f"equilibrium_check compares the models without boundary terms; got {parameters}")
    shooting, _, _ = shooting_poses(poses, parameters, L_d=L_d)
    errors, _ = pose_errors(poses, geometry, L_d=L_d, terms=terms)
    p = pose_arrays(poses)
    difference = np.abs(shooting - (errors + np.stack([p.x_M, p.z_M, p.beta], axis=-1)))
    return float(difference[:, :2].max()), float(difference[:, 2].max())


def screen(result, poses, *, L_d, groups=GROUPS, angle_weight=None):
    """Each group of boundary terms added to a calibrated model and refitted with it: free, and within its range.

    Parameters
    ----------
    result : flexpanel.equilibrium.calibration.CalibrationResult
        A fit with ``objective="pose"``; its fitted parameters are refitted with each group.
    poses : pandas.DataFrame
        The poses it was fitted to (all of them: the screen is in-sample).
    L_d : float, keyword-only
    groups : dict
        Name -> tuple of :data:`BOUNDARY_TERMS`.
    angle_weight : float, optional
        The fit's weight of beta (mm/rad; :func:`flexpanel.calibrate`'s default L_d / 2).

    Returns
    -------
    pandas.DataFrame
        One row per group, fit (``bounds``: "free" or "plausible range"; the calibrated model
        itself first, group "none") and term: ``group``, ``bounds``, ``term``, ``unit``,
        ``value``, ``clustered_se`` (clustered by pose), ``max_correlation`` (largest
        |correlation| with the fit's other parameters), ``low``, ``high`` (the plausible
        range, NaN where none is known), ``on_bound``, and the fit's ``position_rms_mm``,
        ``beta_rms_deg`` over the poses.
    """
    angle_weight = L_d / 2 if angle_weight is None else float(angle_weight)
    weights = np.array([1.0, 1.0, angle_weight])
    p = pose_arrays(poses)
    measured = np.stack([p.x_M, p.z_M, p.beta], axis=-1)
    ranges = geometry_ranges()
    fitted = tuple(result.fitted)
    base = {name: result.parameters[name] for name in PARAMETERS}
    pose, _, states = shooting_poses(poses, base, L_d=L_d)
    rows = [{"group": "none", "bounds": "", "term": "", "unit": "", "value": np.nan, "clustered_se": np.nan,
             "max_correlation": np.nan, "low": np.nan, "high": np.nan, "on_bound": False,
             **_sizes((pose - measured) * weights, angle_weight)}]
    for group, names in groups.items():
        free = [name for name in fitted] + list(names)
        columns = [ALL_PARAMETERS.index(name) for name in free]
        cache = {"states": states}

        def evaluate(x):
            key = tuple(x)
            if cache.get("key") != key:
                parameters = {**base, **dict(zip(free, x))}
                pose, sensitivity, cache["states"] = shooting_poses(poses, parameters, L_d=L_d,
                                                                    starts=cache["states"])
                cache.update(key=key, residual=(pose - measured) * weights,
                             jacobian=sensitivity[:, :, columns] * weights[None, :, None])
            return cache["residual"], cache["jacobian"]

        start = np.array([base[name] for name in fitted] + [0.0] * len(names))
        scale = np.array([_TYPICAL[name] for name in free])
        for bounds in ("free", "plausible range"):
            low = np.full(len(free), -np.inf)
            high = np.full(len(free), np.inf)
            if bounds == "plausible range":
                if not all(name in ranges.index for name in names):
                    continue
                low[len(fitted):] = ranges.loc[list(names), "low"].to_numpy(float)
                high[len(fitted):] = ranges.loc[list(names), "high"].to_numpy(float)
            solution = least_squares(lambda x: evaluate(x)[0].ravel(), np.clip(start, low, high),
                                     jac=lambda x: evaluate(x)[1].reshape(-1, len(free)), bounds=(low, high),
                                     x_scale=scale, xtol=1e-12, ftol=1e-12, gtol=1e-12, method="trf")
            residual, jacobian = evaluate(solution.x)
            spread, correlation = _clustered(residual, jacobian)
            for k, name in enumerate(names):
                column = len(fitted) + k
                value = float(solution.x[column])
                on_bound = bool(np.isfinite(low[column]) and (value - low[column] <= 1e-6 * scale[column]
                                                              or high[column] - value <= 1e-6 * scale[column]))
                rows.append({"group": group, "bounds": bounds, "term": name, "unit": BOUNDARY_UNITS[name],
                             "value": value, "clustered_se": float(spread[column]),
                             "max_correlation": float(np.delete(np.abs(correlation[column]), column).max()),
                             "low": float(ranges.loc[name, "low"]) if name in ranges.index else np.nan,
                             "high": float(ranges.loc[name, "high"]) if name in ranges.index else np.nan,
                             "on_bound": on_bound, **_sizes(residual, angle_weight)})
    return pd.DataFrame(rows)


#: Typical sizes of the screened fits' parameters (their scales).
_TYPICAL = {"platform_width": 10.0, "base_clamp": 10.0, "platform_clamp": 10.0, "stiffness_ratio": 0.1,
            "frame_x": 1.0, "frame_z": 1.0, "frame_angle": 0.01, "offset_a": 1.0, "offset_b": 1.0,
            "marker_normal": 1.0, "marker_along": 1.0, "tilt_a": 0.01, "tilt_b": 0.01, "compliance_a": 1.0,
            "compliance_b": 1.0, "load_x": 1e-6, "load_z": 1e-6, "panel_load_x": 1e-9, "panel_load_z": 1e-9,
            "curvature_a": 1e-5, "curvature_b": 1e-5}


def _clustered(residual, jacobian):
    """Standard errors clustered by pose and the correlation, as :func:`flexpanel.calibrate` computes them."""
    flat = jacobian.reshape(-1, jacobian.shape[-1])
    inverse = np.linalg.inv(flat.T @ flat)
    scores = np.einsum("nmp,nm->np", jacobian, residual)
    n = residual.shape[0]
    covariance = inverse @ (scores.T @ scores * n / (n - 1)) @ inverse
    spread = np.sqrt(np.diag(covariance))
    return spread, covariance / np.outer(spread, spread)


def _sizes(weighted, angle_weight):
    return {"position_rms_mm": float(np.sqrt(np.mean(weighted[:, 0] ** 2 + weighted[:, 1] ** 2))),
            "beta_rms_deg": float(np.degrees(np.sqrt(np.mean((weighted[:, 2] / angle_weight) ** 2))))}
