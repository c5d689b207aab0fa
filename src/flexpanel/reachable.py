"""The statically reachable poses: a 2-D surface in (x_M, z_M, beta) (Section 3, what Eq 11 does not say).

Eq 11 counts 3 DOFs for the pseudo-rigid-body model of Figure 3, but only two of them are
actuated (L_a, L_b); the third coordinate is fixed by the elastic equilibrium. The poses
the robot can hold are therefore the image of the (L_a, L_b) plane under the forward model
(:func:`flexpanel.forward_kinematics`): a surface, not a volume. The lengths that put the
midpoint at a given position are found by the position-only mode of
:func:`flexpanel.inverse_kinematics_numerical` (``beta=None``).
"""

from __future__ import annotations

import numpy as np
from .forward import forward_kinematics

__all__ = ["reachable_surface"]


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
