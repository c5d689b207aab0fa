"""Shape morphing along a path: the closed-form IK as a controller, the forward model as the robot.

A tip trajectory is given as poses the robot can reach: the forward model's poses
(:func:`flexpanel.forward_kinematics`, Eqs 1-10) for a sequence of exact lengths.
The simplified IK (Eqs 18-22, :func:`flexpanel.inverse_kinematics`) turns each
target pose into actuator lengths, as a real-time controller would; the forward
model then says where those lengths really put the platform, and the difference
from the target is the tracking error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import pandas as pd

from .._checks import count, positive_array, real_array
from ..backbone.ik import inverse_kinematics
from ..backbone.k import calibrate_k
from ..equilibrium.forward import ForwardResult, forward_kinematics
from ..equilibrium.numerical_ik import inverse_kinematics_numerical

__all__ = ["TrackedPath", "track_path", "line_points", "straight_midpoint_path", "morphing_table", "PATH_START",
           "PATH_END", "PATH_POINTS"]

#: Notebook 08's path: the model's midpoints for these lengths (L_a, L_b) in mm, one bent toward +Z, one toward -Z
#: (between Table 1's two largest bends), and the number of points on the line between them.
PATH_START = (180.0, 360.0)
PATH_END = (400.0, 190.0)
PATH_POINTS = 40


@dataclass(frozen=True)
class TrackedPath:
    """A path tracked by the closed-form IK (arrays along the path, shape (n,)).

    Attributes
    ----------
    exact_L_a, exact_L_b : ndarray
        The lengths that produce the target poses, mm.
    target_x_M, target_z_M, target_beta : ndarray
        Target poses (mm, mm, rad): the forward model at the exact lengths.
    ik_L_a, ik_L_b : ndarray
        Closed-form IK lengths for the targets, mm: the actuator length profiles.
    reached : ForwardResult
        The forward model at the IK lengths (with panel shapes if requested).
    position_error : ndarray
        Distance between reached and target midpoints, mm.
    beta_error : ndarray
        Reached minus target tip angle, rad.
    """

    exact_L_a: np.ndarray
    exact_L_b: np.ndarray
    target_x_M: np.ndarray
    target_z_M: np.ndarray
    target_beta: np.ndarray
    ik_L_a: np.ndarray
    ik_L_b: np.ndarray
    reached: ForwardResult
    position_error: np.ndarray
    beta_error: np.ndarray


def line_points(start, end, n_points):
    """``n_points`` equally spaced points from ``start`` to ``end`` (both included).

    Parameters
    ----------
    start, end : (float, float)
        End points (x, z), mm.
    n_points : int
        At least 2.

    Returns
    -------
    x, z : ndarray, shape (n_points,)

    Examples
    --------
    >>> x, z = line_points((200.0, -60.0), (300.0, -160.0), 3)
    >>> print(x.tolist(), z.tolist())
    [200.0, 250.0, 300.0] [-60.0, -110.0, -160.0]
    """
    start, end = real_array("start", start), real_array("end", end)
    if start.shape != (2,) or end.shape != (2,):
        raise ValueError(f"start and end must be points (x, z); got shapes {start.shape} and {end.shape}")
    count("n_points", n_points, 2)
    t = np.linspace(0.0, 1.0, n_points)
    return start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1])


def track_path(exact_L_a, exact_L_b, *, k, L_d, shapes=False, geometry=None):
    """Target poses from exact lengths, closed-form IK lengths for them, and the poses those reach.

    Parameters
    ----------
    exact_L_a, exact_L_b : array_like, 1-d
        Lengths (mm) whose forward-model poses are the trajectory (e.g. from a
        numerical IK of the forward model).
    k : float, keyword-only
        Eq 20's constant (mm/rad) used by the controller.
    L_d : float, keyword-only
        Panel separation (mm).
    shapes : bool or int
        Passed to :func:`flexpanel.forward_kinematics` for the reached poses (for
        drawing the panels).

    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    TrackedPath

    Raises
    ------
    ValueError
        For lengths that are not 1-d positive arrays of one size, or if a forward
        solve fails (a path outside the model's reach).

    Examples
    --------
    >>> path = track_path([250.0, 300.0], [250.0, 200.0], k=210.41, L_d=210.0)
    >>> print(", ".join(f"{e:.3f} mm" for e in path.position_error))
    0.000 mm, 0.062 mm
    """
    exact_L_a, exact_L_b = positive_array("exact_L_a", exact_L_a, "mm"), positive_array("exact_L_b", exact_L_b, "mm")
    if exact_L_a.ndim != 1 or exact_L_a.shape != exact_L_b.shape:
        raise ValueError(f"exact_L_a and exact_L_b must be 1-d of one length; got shapes {exact_L_a.shape} and {exact_L_b.shape}")
    target = forward_kinematics(exact_L_a, exact_L_b, L_d=L_d, geometry=geometry)
    if not target.success.all():
        raise ValueError(f"forward_kinematics failed on the exact lengths: {target.message}")
    ik_L_a, ik_L_b = inverse_kinematics(target.x_M, target.z_M, target.beta, k=k, L_d=L_d)  # Eqs 18-22
    reached = forward_kinematics(ik_L_a, ik_L_b, L_d=L_d, shapes=shapes, geometry=geometry)
    if not reached.success.all():
        raise ValueError(f"forward_kinematics failed on the IK lengths: {reached.message}")
    return TrackedPath(
        exact_L_a=exact_L_a, exact_L_b=exact_L_b,
        target_x_M=target.x_M, target_z_M=target.z_M, target_beta=target.beta,
        ik_L_a=ik_L_a, ik_L_b=ik_L_b, reached=reached,
        position_error=np.hypot(reached.x_M - target.x_M, reached.z_M - target.z_M),
        beta_error=reached.beta - target.beta,
    )


def straight_midpoint_path(start_lengths, end_lengths, n_points, *, k, L_d, shapes=True, geometry=None):
    """A straight line of the midpoint between the model's poses at two pairs of lengths, tracked by the closed form.

    The line's ends are the forward model's midpoints for ``start_lengths`` and
    ``end_lengths`` (both reachable); ``n_points`` equally spaced points lie on it, ends
    included. The position-only numerical IK gives the exact lengths of each point
    (the tip angle then follows from the model), and :func:`track_path` tracks them.

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    path : TrackedPath
    line : (ndarray, ndarray)
        The points of the line (x, z), mm.
    s : ndarray
        Distance of each point along the line from its start, mm.

    Raises
    ------
    ValueError
        If the numerical IK fails at a point of the line.
    """
    ends = [positive_array(name, value, "mm") for name, value in (("start_lengths", start_lengths),
                                                                  ("end_lengths", end_lengths))]
    for name, value in zip(("start_lengths", "end_lengths"), ends):
        if value.shape != (2,):
            raise ValueError(f"{name} must be two lengths (L_a, L_b) in mm; got shape {value.shape}")
    count("n_points", n_points, 2)
    ends = forward_kinematics(*np.transpose(ends), L_d=L_d, geometry=geometry)
    line_x, line_z = line_points((ends.x_M[0], ends.z_M[0]), (ends.x_M[1], ends.z_M[1]), n_points)
    solved = inverse_kinematics_numerical(line_x, line_z, None, L_d=L_d, geometry=geometry)
    if not np.all(solved.success):
        raise ValueError(f"the numerical IK failed on the line: {solved.message}")
    path = track_path(solved.L_a, solved.L_b, k=k, L_d=L_d, shapes=shapes)
    return path, (line_x, line_z), np.hypot(line_x - line_x[0], line_z - line_z[0])


def morphing_table(table1, *, L_d):
    """Notebook 08's path, tracked by the closed form, per point (``figures/morphing_path.csv``).

    The path is :func:`straight_midpoint_path` from :data:`PATH_START` to :data:`PATH_END`
    in :data:`PATH_POINTS` points, with k fitted to ``table1`` (:func:`flexpanel.calibrate_k`).

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        Columns ``s_mm``, ``target_x_M``, ``target_z_M``, ``target_beta_deg``, ``exact_L_a``,
        ``exact_L_b``, ``ik_L_a``, ``ik_L_b``, ``reached_x_M``, ``reached_z_M``,
        ``reached_beta_deg``, ``position_error_mm``, ``beta_error_deg`` (mm and degrees).
    """
    path, _, s = straight_midpoint_path(PATH_START, PATH_END, PATH_POINTS, k=calibrate_k(table1), L_d=L_d,
                                        shapes=False)
    return pd.DataFrame({
        "s_mm": s, "target_x_M": path.target_x_M, "target_z_M": path.target_z_M,
        "target_beta_deg": np.degrees(path.target_beta),
        "exact_L_a": path.exact_L_a, "exact_L_b": path.exact_L_b, "ik_L_a": path.ik_L_a, "ik_L_b": path.ik_L_b,
        "reached_x_M": path.reached.x_M, "reached_z_M": path.reached.z_M,
        "reached_beta_deg": np.degrees(path.reached.beta),
        "position_error_mm": path.position_error, "beta_error_deg": np.degrees(path.beta_error),
    })
