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
import pandas as pd

from .._checks import one_dimensional, positive_array, positive_scalar
from ..backbone.ik import inverse_kinematics
from ..data.tables import checked_pose_columns, checked_poses
from ..equilibrium.forward import forward_kinematics
from ..equilibrium.numerical_ik import inverse_kinematics_numerical

__all__ = ["reachable_surface", "off_surface", "ik_requests"]


def reachable_surface(lengths_a, lengths_b, *, L_d, geometry=None):
    """The equilibrium poses over a grid of panel lengths (one batched forward solve).

    Parameters
    ----------
    lengths_a, lengths_b : 1-D array_like
        Grid values of L_a and L_b (mm).
    L_d : float
        Distance C–D (mm).

    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    dict of 2-D ndarrays, shape (len(lengths_a), len(lengths_b))
        ``L_a``, ``L_b``, ``x_M``, ``z_M`` (mm), ``beta`` (rad), ``success``; index
        [i, j] is L_a = lengths_a[i], L_b = lengths_b[j].

    Examples
    --------
    >>> s = reachable_surface([150.0, 200.0], [150.0, 200.0], L_d=210.0)
    >>> print(s["x_M"].shape, bool(s["success"].all()), f"{np.degrees(s['beta'][1, 0]):.2f}")
    (2, 2) True 13.64
    """
    lines = [one_dimensional(name, positive_array(name, v, "mm"))
             for name, v in (("lengths_a", lengths_a), ("lengths_b", lengths_b))]
    L_a, L_b = np.meshgrid(*lines, indexing="ij")
    r = forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)
    return {"L_a": L_a, "L_b": L_b, "x_M": r.x_M, "z_M": r.z_M, "beta": r.beta, "success": r.success}


def off_surface(poses, *, L_d, geometry=None):
    """How far each measured pose lies off the reachable surface, along beta.

    The position-only numerical IK finds the lengths whose equilibrium puts the midpoint
    at the measured (x_M, z_M); the model's tip angle there is the surface's beta.

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    (table, fit) : (pandas.DataFrame, NumericalIKResult)
        ``L_a``, ``L_b`` (commanded), ``L_a_fit``, ``L_b_fit`` (mm), ``beta_meas_deg``,
        ``beta_surface_deg``, ``fit_ok``, ``beta_off_surface_deg`` (measured minus
        surface), ``fit_position_mm`` (the fit's remaining position error) and
        ``lengths_moved_mm`` (distance of the fitted from the commanded lengths); and
        the numerical IK's result.
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    p = checked_poses(poses, L_d=L_d)
    fit = inverse_kinematics_numerical(p.x_M, p.z_M, None, L_d=L_d, geometry=geometry)
    table = pd.DataFrame({
        "L_a": p.L_a, "L_b": p.L_b, "L_a_fit": fit.L_a, "L_b_fit": fit.L_b,
        "beta_meas_deg": poses["beta_deg"].to_numpy(float), "beta_surface_deg": np.degrees(fit.beta), "fit_ok": fit.success,
    })
    table["beta_off_surface_deg"] = table.beta_meas_deg - table.beta_surface_deg
    table["fit_position_mm"] = np.hypot(fit.pose_error[..., 0], fit.pose_error[..., 1])
    table["lengths_moved_mm"] = np.hypot(fit.L_a - p.L_a, fit.L_b - p.L_b)
    return table, fit


def ik_requests(poses, off, *, k, L_d, geometry=None):
    """Two inverse kinematics handed the measured poses as requests, judged by the equilibrium model.

    The paper's simplified IK (Eqs 18-22, with ``k``) and the model's position-only IK
    (``off``, from :func:`off_surface`); each pair of lengths is driven through the
    forward model and the pose it reaches is compared with the request.

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    pandas.DataFrame
        ``L_a``, ``L_b``, ``paper_IK_dpos_mm``, ``paper_IK_dbeta_deg``,
        ``position_IK_dpos_mm``, ``position_IK_dbeta_deg`` (reached minus requested),
        ``reached_ok`` (the forward model converged at the paper IK's lengths).
    """
    L_d, k = positive_scalar("L_d", L_d, "mm"), positive_scalar("k", k, "mm/rad")
    p = checked_poses(poses, L_d=L_d)
    checked_pose_columns(off, ("fit_position_mm", "beta_off_surface_deg"), name="off")
    if len(off) != p.L_a.size:
        raise ValueError(f"off has {len(off)} rows and poses {p.L_a.size}: off must be off_surface(poses)")
    L_a_ik, L_b_ik = inverse_kinematics(p.x_M, p.z_M, p.beta, k=k, L_d=L_d)
    reached = forward_kinematics(L_a_ik, L_b_ik, L_d=L_d, geometry=geometry)
    return pd.DataFrame({
        "L_a": p.L_a, "L_b": p.L_b,
        "paper_IK_dpos_mm": np.hypot(reached.x_M - p.x_M, reached.z_M - p.z_M),
        "paper_IK_dbeta_deg": np.degrees(reached.beta - p.beta),
        "position_IK_dpos_mm": off["fit_position_mm"].to_numpy(),
        "position_IK_dbeta_deg": -off["beta_off_surface_deg"].to_numpy(),
        "reached_ok": reached.success,
    })
