"""The IK's error on Table 1, split into its sources (the model as the go-between).

For each commanded pair (L_a, L_b) of Table 1 there are three poses: the measured
one, the forward model's (:func:`flexpanel.forward_kinematics`, Eqs 1-10) and, for
the IK, the lengths it returns for either pose. The error of Figure 6 (IK applied to
the measured pose) splits exactly into

    IK(measured) - L = [IK(model pose) - L] + [IK(measured) - IK(model pose)]:

the IK's own approximation error (Eqs 19-20 against the model) and the model's
error against the measurement, carried through the IK.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd

from .._checks import positive_scalar
from ..backbone.ik import ik_percent_errors, inverse_kinematics
from ..backbone.k import calibrate_k
from ..data.tables import POSE_COLUMNS, checked_pose_columns
from ..equilibrium.forward import forward_kinematics
from ..equilibrium.geometry import as_geometry

__all__ = ["ik_error_sources"]


def ik_error_sources(table1, *, L_d, k=None, geometry=None):
    """Per Table 1 pose: IK vs measurement, IK vs model, and model vs measurement (``figures/ik_error_sources.csv``).

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1` (columns ``series`` and those of a pose table, checked by
        :func:`flexpanel.data.tables.checked_pose_columns`); no row gives an empty table
        (given ``k``: a k fitted to no pose is refused).
    L_d : float, keyword-only
        Panel separation (mm), > 0.
    k : float, optional
        Eq 20's constant (mm/rad), > 0; default :func:`flexpanel.calibrate_k` of ``table1``.

    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    pandas.DataFrame
        One row per pose, in Table 1's order: ``series``, ``L_b``, ``L_a``;
        (i) ``ik_vs_measured_a_pct``, ``ik_vs_measured_b_pct``: Figure 6's errors,
        :func:`flexpanel.backbone.ik.ik_percent_errors` on the measured pose;
        (ii) ``ik_vs_model_a_pct``, ``ik_vs_model_b_pct``: the same for the forward
        model's pose of the commanded lengths;
        (iii) ``model_dx_mm``, ``model_dz_mm``, ``model_position_mm`` (distance of the
        midpoints), ``model_dbeta_deg``: model minus measured pose; and
        ``model_through_ik_a_pct``, ``model_through_ik_b_pct``:
        100 (IK(measured) - IK(model)) / L, so that (i) = (ii) + these, exactly.

    Raises
    ------
    TypeError, ValueError
        Before any solve, for a bad table (naming the column and the row), k or L_d; then
        if a forward solve fails, or as :func:`flexpanel.inverse_kinematics`.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> sources = ik_error_sources(load_table1(), k=210.41, L_d=210.0)
    >>> row = sources.iloc[4]  # L_a = 400, L_b = 150 mm
    >>> print(f"{row.ik_vs_measured_a_pct:+.2f} = {row.ik_vs_model_a_pct:+.2f} + {row.model_through_ik_a_pct:+.2f} %")
    -1.60 = -2.02 + +0.42 %
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    table = checked_pose_columns(table1, ("series",) + POSE_COLUMNS, name="table1", L_d=L_d)
    L_a, L_b, x_M, z_M, beta = (*(table[c] for c in ("L_a", "L_b", "x_M", "z_M")), np.radians(table["beta_deg"]))
    k = calibrate_k(table1) if k is None else positive_scalar("k", k, "mm/rad")
    model = _model_poses(L_a, L_b, L_d, as_geometry(geometry))
    measured_a, measured_b = ik_percent_errors(x_M, z_M, beta, L_a, L_b, k=k, L_d=L_d)
    model_a, model_b = ik_percent_errors(model.x_M, model.z_M, model.beta, L_a, L_b, k=k, L_d=L_d)
    ik_measured = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    ik_model = inverse_kinematics(model.x_M, model.z_M, model.beta, k=k, L_d=L_d)
    return pd.DataFrame({
        "series": table["series"].astype(int),
        "L_b": L_b,
        "L_a": L_a,
        "ik_vs_measured_a_pct": measured_a,
        "ik_vs_measured_b_pct": measured_b,
        "ik_vs_model_a_pct": model_a,
        "ik_vs_model_b_pct": model_b,
        "model_dx_mm": model.x_M - x_M,
        "model_dz_mm": model.z_M - z_M,
        "model_position_mm": np.hypot(model.x_M - x_M, model.z_M - z_M),
        "model_dbeta_deg": np.degrees(model.beta - beta),
        "model_through_ik_a_pct": 100 * (ik_measured[0] - ik_model[0]) / L_a,
        "model_through_ik_b_pct": 100 * (ik_measured[1] - ik_model[1]) / L_b,
    })


def _model_poses(L_a, L_b, L_d, geometry):
    """The forward model at the commanded lengths (x_M, z_M, beta as ``.x_M`` ...); no pose, no solve."""
    if not L_a.size:
        return SimpleNamespace(x_M=L_a, z_M=L_a, beta=L_a)
    model = forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)
    if not np.all(model.success):
        raise ValueError(f"forward_kinematics failed for Table 1 inputs: {model.message}")
    return model
