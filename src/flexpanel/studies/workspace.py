"""The simplified IK over the whole workspace, with the forward model as ground truth.

The paper checks its IK (Eqs 18-22) on the fifteen measured poses of Table 1 only.
Here the equilibrium model of Section 2 (:func:`flexpanel.forward_kinematics`,
Eqs 1-10) plays the robot: for each pair of commanded lengths (L_a, L_b) it gives
the pose (x_M, z_M, beta) the lengths produce, the IK is applied to that pose, and
the lengths it returns are compared with the commanded ones. The only error left is
then the IK's own (Eqs 19 and 20 as approximations of the model), free of
measurement noise. :func:`ik_workspace` is notebook 06's map and its summary
(``figures/ik_workspace_summary.csv``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd

from .._checks import broadcast, one_dimensional, positive_array, positive_scalar, real_array
from ..backbone.ik import ik_error_parts, inverse_kinematics
from ..backbone.k import calibrate_k
from ..data import paper_value
from ..data.tables import checked_pose_columns
from ..equilibrium.forward import forward_kinematics
from .k_model import model_k_fit

__all__ = ["IKOnModel", "ik_on_model", "ik_error_grid", "with_k", "table1_hull", "table1_hull_vertices",
           "ik_workspace_summary", "ik_workspace", "IKWorkspace", "REGION_WHOLE", "REGION_TABLE1",
           "REGION_MIRRORED", "REGION_WHOLE_MODEL_K", "GRID_LINES"]

#: The grid lines of notebook 06's map (mm): L_a and L_b each on 101 values from 150 to 400 mm, 2.5 mm apart.
GRID_LINES = np.linspace(150.0, 400.0, 101)

#: Row labels of :func:`ik_workspace_summary` (``figures/ik_workspace_summary.csv``), read by the report.
REGION_WHOLE = "whole grid"
REGION_TABLE1 = "Table 1 range"
REGION_MIRRORED = "Table 1 range, mirrored"
#: The whole grid again, with the k that the model itself gives (:func:`flexpanel.studies.k_model.model_k_fit`).
REGION_WHOLE_MODEL_K = "whole grid, the model's own k"


@dataclass(frozen=True)
class IKOnModel:
    """The IK applied to forward-model poses (arrays of the broadcast input shape).

    Attributes
    ----------
    L_a, L_b : ndarray
        Commanded panel lengths, mm.
    x_M, z_M, beta : ndarray
        The forward model's pose for them (mm, mm, rad): the IK's input.
    success : ndarray of bool
        Whether the forward model converged (where not, the IK columns are nan).
    ik_L_a, ik_L_b : ndarray
        The lengths the simplified IK returns for that pose, mm.
    error_a, error_b : ndarray
        100 (L_IK - L) / L, percent, signed (as Figure 6).
    e_L, half_residual : ndarray
        The two parts of the IK's error in mm (:func:`flexpanel.backbone.ik.ik_error_parts`):
        ik_L_a - L_a = e_L + half_residual, ik_L_b - L_b = e_L - half_residual.
    k, L_d : float
        The k (mm/rad) and L_d (mm) used.
    """

    L_a: np.ndarray
    L_b: np.ndarray
    x_M: np.ndarray
    z_M: np.ndarray
    beta: np.ndarray
    success: np.ndarray
    ik_L_a: np.ndarray
    ik_L_b: np.ndarray
    error_a: np.ndarray
    error_b: np.ndarray
    e_L: np.ndarray
    half_residual: np.ndarray
    k: float
    L_d: float

    def to_frame(self):
        """One row per pose (flattened), columns named as the array attributes."""
        names = ("L_a", "L_b", "x_M", "z_M", "beta", "success", "ik_L_a", "ik_L_b", "error_a", "error_b", "e_L",
                 "half_residual")
        return pd.DataFrame({name: np.ravel(getattr(self, name)) for name in names})


def ik_on_model(L_a, L_b, *, k, L_d, **forward_options):
    """The simplified IK (Eqs 18-22) applied to the poses of the forward model (Eqs 1-10).

    All poses are solved in one batched :func:`flexpanel.forward_kinematics` call;
    the IK is then applied to the poses that converged.

    Parameters
    ----------
    L_a, L_b : float or array_like
        Commanded panel lengths (mm), > 0; broadcast together.
    k : float, keyword-only
        Eq 20's constant (mm/rad), > 0 (the one fitted to Table 1 in the notebooks).
    L_d : float, keyword-only
        Panel separation (mm), > 0.
    **forward_options
        Passed to :func:`flexpanel.forward_kinematics` (``n_nodes``, ``tol``, ...).

    Returns
    -------
    IKOnModel

    Raises
    ------
    ValueError
        Naming the input, for a non-finite or non-positive length, k or L_d.

    Examples
    --------
    Equal lengths give the straight pose, which the IK inverts exactly:

    >>> r = ik_on_model([250.0, 250.0], [250.0, 200.0], k=210.41, L_d=210.0)
    >>> print(", ".join(f"{e:+.3f} %" for e in np.r_[r.error_a, r.error_b]))
    +0.000 %, +0.014 %, +0.000 %, -0.021 %
    """
    L_a, L_b = broadcast(L_a=positive_array("L_a", L_a, "mm"), L_b=positive_array("L_b", L_b, "mm"))
    k, L_d = positive_scalar("k", k, "mm/rad"), positive_scalar("L_d", L_d, "mm")
    pose = forward_kinematics(L_a, L_b, L_d=L_d, **forward_options)
    success = np.asarray(pose.success)
    ik = {name: np.full(L_a.shape, np.nan) for name in ("L_a", "L_b", "e_L", "half")}
    if success.any():
        ok = success if L_a.ndim else ()
        model_pose = (np.asarray(pose.x_M)[ok], np.asarray(pose.z_M)[ok], np.asarray(pose.beta)[ok])
        ik["L_a"][ok], ik["L_b"][ok] = inverse_kinematics(*model_pose, k=k, L_d=L_d)
        ik["e_L"][ok], ik["half"][ok] = ik_error_parts(*model_pose, L_a[ok], L_b[ok], k=k, L_d=L_d)
    return IKOnModel(
        L_a=L_a, L_b=L_b, x_M=np.asarray(pose.x_M), z_M=np.asarray(pose.z_M), beta=np.asarray(pose.beta),
        success=success, ik_L_a=ik["L_a"], ik_L_b=ik["L_b"],
        error_a=100 * (ik["L_a"] - L_a) / L_a, error_b=100 * (ik["L_b"] - L_b) / L_b,
        e_L=ik["e_L"], half_residual=ik["half"], k=k, L_d=L_d,
    )


def ik_error_grid(L_a_values, L_b_values, *, k, L_d, **forward_options):
    """:func:`ik_on_model` on the full grid L_a_values x L_b_values (one batch).

    Parameters
    ----------
    L_a_values, L_b_values : array_like, 1-d
        Grid lines (mm), > 0. Both bending directions are covered when the ranges
        overlap (L_a < L_b bends toward +Z).
    k, L_d, **forward_options
        As for :func:`ik_on_model`.

    Returns
    -------
    IKOnModel
        Arrays of shape (len(L_a_values), len(L_b_values)): index [i, j] is
        L_a = L_a_values[i], L_b = L_b_values[j].

    Raises
    ------
    ValueError
        For grid lines that are not 1-d with at least one value, or as :func:`ik_on_model`.

    Examples
    --------
    >>> grid = ik_error_grid([200.0, 300.0, 400.0], [200.0, 300.0, 400.0], k=210.41, L_d=210.0)
    >>> print(grid.error_a.shape, bool(grid.success.all()))
    (3, 3) True
    >>> print(f"{grid.error_a[2, 0]:+.2f} % and, mirrored, {grid.error_b[0, 2]:+.2f} %")
    -0.77 % and, mirrored, -0.77 %
    """
    lines = []
    for name, values in (("L_a_values", L_a_values), ("L_b_values", L_b_values)):
        lines.append(one_dimensional(name, real_array(name, values)))
    L_a, L_b = np.meshgrid(*lines, indexing="ij")
    return ik_on_model(L_a, L_b, k=k, L_d=L_d, **forward_options)


def with_k(grid, k):
    """The same poses of the forward model, inverted by the simplified IK with another k (no forward solve).

    Examples
    --------
    >>> grid = ik_error_grid([400.0], [150.0], k=210.41, L_d=210.0)
    >>> print(f"{grid.error_a[0, 0]:+.2f} % with k = 210.41, {with_k(grid, 213.27).error_a[0, 0]:+.2f} % with 213.27")
    -2.02 % with k = 210.41, -1.61 % with 213.27
    """
    k = positive_scalar("k", k, "mm/rad")
    ok = np.asarray(grid.success)
    ik = {name: np.full(np.shape(grid.L_a), np.nan) for name in ("L_a", "L_b", "e_L", "half")}
    if ok.any():
        pose = (grid.x_M[ok], grid.z_M[ok], grid.beta[ok])
        ik["L_a"][ok], ik["L_b"][ok] = inverse_kinematics(*pose, k=k, L_d=grid.L_d)
        ik["e_L"][ok], ik["half"][ok] = ik_error_parts(*pose, grid.L_a[ok], grid.L_b[ok], k=k, L_d=grid.L_d)
    return IKOnModel(
        L_a=grid.L_a, L_b=grid.L_b, x_M=grid.x_M, z_M=grid.z_M, beta=grid.beta, success=grid.success,
        ik_L_a=ik["L_a"], ik_L_b=ik["L_b"], error_a=100 * (ik["L_a"] - grid.L_a) / grid.L_a,
        error_b=100 * (ik["L_b"] - grid.L_b) / grid.L_b, e_L=ik["e_L"], half_residual=ik["half"], k=k, L_d=grid.L_d,
    )


def table1_hull(L_a, L_b, table1):
    """True where (L_a, L_b) lies in the convex hull of Table 1's commanded lengths.

    Table 1 samples 150 <= L_b < L_a <= 400 mm with L_a - L_b >= 50 mm: the triangle
    with vertices (L_a, L_b) = (200, 150), (400, 150), (400, 350). The hull is
    computed from the table, not assumed: a point is inside when it is on the inner
    side of every edge of the hull (a small allowance for round-off).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> table_hull = table1_hull(np.array([300.0, 300.0, 200.0]), np.array([200.0, 290.0, 150.0]), load_table1())
    >>> table_hull.tolist()
    [True, False, True]
    """
    hull = table1_hull_vertices(table1)
    L_a, L_b = broadcast(L_a=real_array("L_a", L_a), L_b=real_array("L_b", L_b))
    inside = np.ones(L_a.shape, dtype=bool)
    for start, end in zip(hull, np.roll(hull, -1, axis=0)):
        edge = end - start
        cross = edge[0] * (L_b - start[1]) - edge[1] * (L_a - start[0])
        inside &= cross >= -1e-9 * np.hypot(*edge)  # counter-clockwise hull: inside on the left
    return inside


def table1_hull_vertices(table1):
    """Vertices (L_a, L_b) of the convex hull of Table 1's commanded lengths, counter-clockwise.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> print(table1_hull_vertices(load_table1()).tolist())
    [[200.0, 150.0], [400.0, 150.0], [400.0, 350.0]]
    """
    lengths = checked_pose_columns(table1, ("L_a", "L_b"), name="table1", needs="a hull needs commanded lengths")
    return _convex_hull(np.column_stack([lengths["L_a"], lengths["L_b"]]))


def _convex_hull(points):
    """Vertices of the convex hull, counter-clockwise (Andrew's monotone chain)."""
    ordered = sorted(map(tuple, np.unique(points, axis=0)))

    def half(sequence):
        chain = []
        for p in sequence:
            while len(chain) >= 2 and (
                (chain[-1][0] - chain[-2][0]) * (p[1] - chain[-2][1])
                - (chain[-1][1] - chain[-2][1]) * (p[0] - chain[-2][0])
            ) <= 0:
                chain.pop()
            chain.append(p)
        return chain

    lower, upper = half(ordered), half(reversed(ordered))
    return np.array(lower[:-1] + upper[:-1])


def ik_workspace_summary(grid, table1, *, limit, model_k=None):
    """Summary of an :func:`ik_error_grid`: maximum errors per panel and the area under ``limit``.

    Parameters
    ----------
    grid : IKOnModel
        From :func:`ik_error_grid` on a uniform grid (the area fractions count grid
        points, so they are area fractions only for uniform grid lines).
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1`, for the Table 1 range (:func:`table1_hull`).
    limit : float
        The percent bound (the paper's 2 %).
    model_k : float, optional
        A second k (mm/rad), the one the model itself gives at Table 1's inputs: adds
        the whole grid inverted with it (:func:`with_k`), labelled
        :data:`REGION_WHOLE_MODEL_K`.

    Returns
    -------
    pandas.DataFrame
        One row per region ("whole grid", "Table 1 range" and its mirror image
        "Table 1 range, mirrored"; then the whole grid with ``model_k``), columns:
        ``k_mm_per_rad`` (the IK's k), ``points``, ``max_abs_error_a_pct``,
        ``max_abs_error_b_pct``, ``max_abs_error_pct`` (both panels),
        ``fraction_both_under`` (share of points where both |errors| < limit), and the
        largest parts of the error, ``max_abs_e_L_mm`` (Eq 19) and
        ``max_abs_half_Eq20_residual_mm``. Region labels: :data:`REGION_WHOLE`,
        :data:`REGION_TABLE1`, :data:`REGION_MIRRORED`.

    Raises
    ------
    ValueError
        If a forward solve failed (``grid.success`` not all True) or limit <= 0.
    """
    if not np.all(grid.success):
        raise ValueError(f"grid has {int(np.size(grid.success) - np.sum(grid.success))} failed forward solves")
    limit = positive_scalar("limit", limit, "%")
    hull = table1_hull(grid.L_a, grid.L_b, table1)
    mirrored = table1_hull(grid.L_b, grid.L_a, table1)
    whole = np.ones(hull.shape, bool)
    regions = [(REGION_WHOLE, whole, grid), (REGION_TABLE1, hull, grid), (REGION_MIRRORED, mirrored, grid)]
    if model_k is not None:
        regions.append((REGION_WHOLE_MODEL_K, whole, with_k(grid, model_k)))
    rows = []
    for region, mask, grid in regions:
        a, b = np.abs(grid.error_a[mask]), np.abs(grid.error_b[mask])
        rows.append({
            "region": region,
            "k_mm_per_rad": float(grid.k),
            "points": int(mask.sum()),
            "max_abs_error_a_pct": float(a.max()),
            "max_abs_error_b_pct": float(b.max()),
            "max_abs_error_pct": float(max(a.max(), b.max())),
            "fraction_both_under": float(np.mean((a < limit) & (b < limit))),
            "max_abs_e_L_mm": float(np.abs(grid.e_L[mask]).max()),
            "max_abs_half_Eq20_residual_mm": float(np.abs(grid.half_residual[mask]).max()),
        })
    return pd.DataFrame(rows).set_index("region")


class IKWorkspace(NamedTuple):
    """Notebook 06's map of the simplified IK over the workspace (:func:`ik_workspace`).

    Attributes
    ----------
    grid : IKOnModel
        :func:`ik_error_grid` with k fitted to Table 1 (:func:`flexpanel.calibrate_k`).
    model_k : float
        The k the model itself gives at Table 1's inputs (:func:`flexpanel.studies.k_model.model_k_fit`), mm/rad.
    summary : pandas.DataFrame
        :func:`ik_workspace_summary` of the grid against the paper's bound, with ``model_k``
        (``figures/ik_workspace_summary.csv``).
    """

    grid: IKOnModel
    model_k: float
    summary: pd.DataFrame


def ik_workspace(table1, *, L_d, grid_lines=GRID_LINES):
    """The simplified IK, with k fitted to ``table1``, over a grid of the model's poses, and its summary.

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1`: k is fitted to it, and its range marks a region.
    L_d : float, keyword-only
        Panel separation (mm).
    grid_lines : array_like, optional
        The lengths of the grid, both panels (mm); default :data:`GRID_LINES`.

    Returns
    -------
    IKWorkspace
    """
    grid = ik_error_grid(grid_lines, grid_lines, k=calibrate_k(table1), L_d=L_d)
    model_k = model_k_fit(table1, L_d=L_d)
    return IKWorkspace(grid, model_k, ik_workspace_summary(grid, table1, limit=paper_value("ik_under_2pct"),
                                                           model_k=model_k))
