"""The statically reachable poses: a 2-D surface in (x_M, z_M, beta) (Section 3, what Eq 11 does not say).

Eq 11 counts 3 DOFs for the pseudo-rigid-body model of Figure 3, but only two of them are
actuated (L_a, L_b); the third coordinate is fixed by the elastic equilibrium. The poses
the robot can hold are therefore the image of the (L_a, L_b) plane under the forward model
(:func:`flexpanel.forward_kinematics`): a surface, not a volume.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from .forward import forward_kinematics

__all__ = ["reachable_surface", "lengths_for_position"]


def reachable_surface(lengths_a, lengths_b, *, L_d):
    """The equilibrium poses over a grid of panel lengths (one batched forward solve).

    Parameters
    ----------
    lengths_a, lengths_b : 1-D array_like
        Grid values of L_a and L_b (mm).
    L_d : float
        Distance C–D (mm).

    Returns
    -------
    dict of 2-D ndarrays, shape (len(lengths_b), len(lengths_a))
        ``L_a``, ``L_b``, ``x_M``, ``z_M`` (mm), ``beta`` (rad), ``success``.

    Examples
    --------
    >>> s = reachable_surface([150.0, 200.0], [150.0, 200.0], L_d=210.0)
    >>> print(s["x_M"].shape, bool(s["success"].all()), f"{np.degrees(s['beta'][0, 1]):.2f}")
    (2, 2) True 13.64
    """
    lengths_a, lengths_b = (np.asarray(v, dtype=float) for v in (lengths_a, lengths_b))
    for name, v in (("lengths_a", lengths_a), ("lengths_b", lengths_b)):
        if v.ndim != 1 or v.size == 0:
            raise ValueError(f"{name} must be a non-empty 1-D sequence, got shape {v.shape}")
    L_a, L_b = np.meshgrid(lengths_a, lengths_b)
    r = forward_kinematics(L_a, L_b, L_d=L_d)
    return {"L_a": L_a, "L_b": L_b, "x_M": r.x_M, "z_M": r.z_M, "beta": r.beta, "success": r.success}


def lengths_for_position(x_M, z_M, *, L_d, start):
    """The panel lengths whose equilibrium puts the platform midpoint at (x_M, z_M).

    Two equations, two unknowns: the position alone fixes (L_a, L_b), and with it the tip
    angle. The angle the model then gives, against a measured or requested one, is how
    far that pose lies off the reachable surface along beta.

    Parameters
    ----------
    x_M, z_M : float
        Target midpoint (mm).
    L_d : float
        Distance C–D (mm).
    start : (float, float)
        Starting lengths (L_a, L_b) in mm, e.g. the commanded ones.

    Returns
    -------
    dict
        ``L_a``, ``L_b`` (mm), ``beta`` (rad, the model's tip angle there),
        ``position_error`` (mm, left after the fit), ``success``, ``message``.

    Examples
    --------
    >>> target = forward_kinematics(300.0, 200.0, L_d=210.0)
    >>> fit = lengths_for_position(target.x_M, target.z_M, L_d=210.0, start=(280.0, 210.0))
    >>> print(f"{fit['L_a']:.4f} {fit['L_b']:.4f}", fit["position_error"] < 1e-9, fit["success"])
    300.0000 200.0000 True True
    """
    for name, value in (("x_M", x_M), ("z_M", z_M), ("L_d", L_d)):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    start = np.asarray(start, dtype=float)
    if start.shape != (2,) or not np.all(np.isfinite(start)) or np.any(start <= 0):
        raise ValueError(f"start must be two finite positive lengths, got {start!r}")

    def gap(lengths):
        r = forward_kinematics(lengths[0], lengths[1], L_d=L_d)
        if not r.success:
            return np.array([1e3, 1e3])
        return np.array([r.x_M - x_M, r.z_M - z_M], dtype=float)

    sol = least_squares(gap, start, bounds=([1.0, 1.0], [np.inf, np.inf]), x_scale=L_d,
                        xtol=1e-14, ftol=1e-14, gtol=1e-14)
    r = forward_kinematics(sol.x[0], sol.x[1], L_d=L_d)
    error = float(np.hypot(*gap(sol.x)))
    ok = bool(r.success and error < 1e-6)
    return {"L_a": float(sol.x[0]), "L_b": float(sol.x[1]), "beta": float(r.beta), "position_error": error,
            "success": ok, "message": sol.message if ok else f"{sol.message}; position missed by {error:.3g} mm"}
