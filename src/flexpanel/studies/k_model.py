"""The k of Eq 20 in the equilibrium model: ΔL/β against the bend and the panels' stiffness ratio (notebook 03).

Eq 20 (Section 4) reads L_a - L_b = ΔL = k β, "k the constant coefficient depending on
the material of the two panels". Fitted to Table 1 (:func:`flexpanel.backbone.k.fit_k`),
k is close to L_d, the value of the constant-curvature model
(:func:`flexpanel.constant_curvature_pose`: two arcs L_d apart, ΔL = L_d β exactly).

The equilibrium model of Section 2 (:func:`flexpanel.forward_kinematics`: two elastica
panels clamped to a rigid platform, Eqs 1-10) gives ΔL/β at any pair of lengths, so it
says whether k is a constant and what it depends on:

- :func:`small_bend_k`: the limit of ΔL/β at L_a = L_b, from the exact sensitivities;
- :func:`model_k`: ΔL/β of the model, elementwise;
- :func:`k_over_workspace`: ΔL/β against β along lines of constant shorter panel;
- :func:`k_vs_stiffness_ratio`: the same for panels of unequal stiffness EI_B / EI_A;
- :func:`model_k_at_poses`, :func:`model_k_fit`, :func:`model_k_by_series`: the model at
  Table 1's commanded lengths, set against the measured poses;
- :func:`fit_k_growth`: Eq 20 with a k that grows with the bend, k0 + k2 beta^2, with
  standard errors (for the data and the model alike);
- :func:`k_model_table`: the result table (``figures/k_model.csv``), rows labelled by
  the ``K_*`` constants below.

EI itself cancels from the model's equations; only the ratio EI_B / EI_A and the rest of
the geometry (:class:`flexpanel.Geometry`: platform width, clamps) enter. k is in mm/rad.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .._checks import (broadcast_shape, count, flag, one_dimensional, positive_array, positive_scalar, real_array,
                       refuse_where, unwrap)
from ..backbone.arc import constant_curvature_pose
from ..backbone.k import MM_PER_RAD_TO_MM_PER_DEG, fit_k, fit_k_beta, k_by_series, k_standard_error
from ..data.tables import checked_poses
from ..equilibrium.forward import forward_kinematics
from ..equilibrium.geometry import IDEALISED, Geometry, as_geometry

__all__ = [
    "small_bend_k", "model_k", "k_over_workspace", "k_vs_stiffness_ratio", "model_k_at_poses", "model_k_fit",
    "model_k_by_series", "fit_k_growth", "KGrowth", "k_model_table", "STIFFNESS_RATIOS", "K_DATA",
    "K_CONSTANT_CURVATURE", "K_SMALL_BEND", "K_MODEL_SMALLEST", "K_MODEL_LARGEST", "K_MODEL_FIT", "K_DATA_GROWTH",
    "K_MODEL_GROWTH", "K_STIFFNESS", "STRAIGHT_BETA",
]

#: Stiffness ratios EI_B / EI_A of :func:`k_model_table`: equal panels, and one panel twice as stiff (either one).
STIFFNESS_RATIOS = (0.5, 1.0, 2.0)

#: Row labels of :func:`k_model_table` (``figures/k_model.csv``, column ``estimate``), read by the report.
K_DATA = "data: fit through the origin (Table 1)"
K_CONSTANT_CURVATURE = "constant curvature: fit at Table 1's inputs"
K_SMALL_BEND = "model: small-bend limit at Table 1's shortest length"
K_MODEL_SMALLEST = "model: smallest ΔL/β at Table 1's inputs"
K_MODEL_LARGEST = "model: largest ΔL/β at Table 1's inputs"
K_MODEL_FIT = "model: fit through the origin at Table 1's inputs"
K_DATA_GROWTH = "data: k0 of ΔL = (k0 + k2 β²) β (Table 1)"
K_MODEL_GROWTH = "model: k0 of ΔL = (k0 + k2 β²) β at Table 1's inputs"


def _stiffness_label(ratio):
    return f"model: EI_B/EI_A = {ratio:g} at Table 1's largest ΔL"


#: One row per ratio of :data:`STIFFNESS_RATIOS`, at the Table 1 pose of the largest ΔL.
K_STIFFNESS = {ratio: _stiffness_label(ratio) for ratio in STIFFNESS_RATIOS}

#: |β| (rad) below which an equal-length pose counts as straight (the solver's tolerance is 1e-12).
STRAIGHT_BETA = 1e-10


def _geometry(geometry, *, varied=()):
    """The ``geometry`` argument as a Geometry; TypeError if it sets a parameter this function varies."""
    geometry = as_geometry(geometry)
    for name in varied:
        if not np.array_equal(getattr(geometry, name), getattr(IDEALISED, name)):
            raise TypeError(f"{name} is varied by this function and cannot be given in the geometry; got "
                            f"{name} = {getattr(geometry, name)!r}")
    return geometry


def _solve(L_a, L_b, L_d, geometry, *, jacobian=False):
    """The forward model at (L_a, L_b); ValueError naming the first pose that is not a physical one (status != 0)."""
    pose = forward_kinematics(L_a, L_b, L_d=L_d, jacobian=jacobian, geometry=geometry)
    refuse_where("the forward model has no physical pose (see forward_kinematics' status)", ~np.asarray(pose.success),
                 L_a=L_a, L_b=L_b)
    return pose


def _commanded(poses, L_d):
    """The poses' columns (:class:`flexpanel.data.Poses`), L_d checked, and their commanded L_a, L_b checked."""
    L_d = positive_scalar("L_d", L_d, "mm")
    p = checked_poses(poses, L_d=L_d)
    return p, L_d, p.L_a, p.L_b


def _slope(L, L_d, geometry):
    """dΔL/dβ at L_a = L_b = L along L_a + L_b = const: 2 / (dβ/dL_a - dβ/dL_b), and β there."""
    pose = _solve(L, L, L_d, geometry, jacobian=True)
    dbeta = pose.jacobian[..., 2, 0] - pose.jacobian[..., 2, 1]
    return 2.0 / dbeta, np.asarray(pose.beta)


# ---- ΔL / β of the model (Eq 20 with the pose of Eqs 1-10) ----------------------------------------------

def small_bend_k(L, *, L_d, geometry=None):
    """The small-bend limit of the model's ΔL/β at L_a = L_b = L: the slope dΔL/dβ there (Eq 20).

    Along L_a = L + δ/2, L_b = L - δ/2 the limit of δ / β(δ) at δ = 0 is
    2 / (∂β/∂L_a - ∂β/∂L_b), with the model's exact sensitivities
    (``forward_kinematics(..., jacobian=True)``). It is the limit of ΔL/β when the
    equal-length pose is straight (β = 0), which it is unless the panels differ in
    stiffness and the platform width differs from L_d.

    Parameters
    ----------
    L : float or array_like
        The common panel length, mm, > 0.
    L_d : float, keyword-only
        Roller separation C-D, mm.
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`); default the paper's robot.

    Returns
    -------
    float or ndarray
        mm/rad, shape of ``L`` broadcast with the geometry.

    Examples
    --------
    With the platform as wide as the rollers' separation the limit is L_d, for panels
    of any stiffness ratio:

    >>> from flexpanel import Geometry
    >>> stiffer_b = Geometry(stiffness_ratio=2.0)
    >>> print(" ".join(f"{k:.6f}" for k in small_bend_k([150.0, 400.0], L_d=210.0, geometry=stiffer_b)))
    210.000000 210.000000
    """
    L = positive_array("L", L, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    return unwrap(np.asarray(_slope(L, L_d, _geometry(geometry))[0]))


def _model_ratio(L_a, L_b, L_d, geometry):
    """β (rad) and ΔL/β (mm/rad) of the model, broadcast; the small-bend limit where L_a = L_b."""
    shape = broadcast_shape(L_a=L_a, L_b=L_b, **{name: value for name, value in geometry.as_dict().items()
                                                 if value is not None})
    L_a, L_b = np.broadcast_to(L_a, shape), np.broadcast_to(L_b, shape)
    beta = np.array(_solve(L_a, L_b, L_d, geometry).beta, dtype=float, ndmin=1).reshape(shape)
    delta_L = L_a - L_b
    equal = delta_L == 0
    k = np.empty(shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        k[~equal] = delta_L[~equal] / beta[~equal]  # Eq 20 read as k = ΔL / β
    refuse_where("the model's β is 0 at ΔL != 0 (ΔL/β is infinite)", ~equal & (beta == 0), L_a=L_a, L_b=L_b)
    if equal.any():
        local = Geometry(**{name: value if value is None else np.broadcast_to(value, shape)[equal]
                            for name, value in geometry.as_dict().items()})
        slope, beta_equal = _slope(L_a[equal], L_d, local)
        refuse_where("ΔL/β has no limit at L_a = L_b: the equal-length pose is tilted (beta != 0; unequal "
                     "stiffnesses with platform_width != L_d), so Eq 20 needs an intercept",
                     np.abs(beta_equal) > STRAIGHT_BETA, L_a=L_a[equal], L_b=L_b[equal])
        k[equal] = slope
    return beta, k


def model_k(L_a, L_b, *, L_d, geometry=None):
    """ΔL/β of the equilibrium model: the k of Eq 20 that each pair of lengths implies.

    Parameters
    ----------
    L_a, L_b : float or array_like
        Panel lengths, mm, > 0; broadcast together (and with any array geometry).
        Where L_a = L_b the ratio is 0/0 and :func:`small_bend_k` is returned.
    L_d : float, keyword-only
        Roller separation C-D, mm.
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`, its values numbers or arrays
        broadcast with the lengths); default the paper's robot (equal panels, no clamps,
        platform width L_d).

    Returns
    -------
    float or ndarray
        (L_a - L_b) / β, mm/rad.

    Raises
    ------
    TypeError
        For a ``geometry`` that is not a :class:`flexpanel.Geometry`.
    ValueError
        Naming the input: a length or parameter out of its range, a pose that does
        not converge, or L_a = L_b where the equal-length pose is tilted.

    Examples
    --------
    Table 1's first and largest bends, and the straight pose:

    >>> print(" ".join(f"{k:.2f}" for k in model_k([200.0, 400.0, 275.0], [150.0, 150.0, 275.0], L_d=210.0)))
    210.05 217.50 210.00

    Exchanging the panels mirrors the pose: β and ΔL change sign, k does not.

    >>> print(f"{model_k(150.0, 400.0, L_d=210.0):.2f}")
    217.50
    """
    L_a, L_b = positive_array("L_a", L_a, "mm"), positive_array("L_b", L_b, "mm")
    L_d = positive_scalar("L_d", L_d, "mm")
    return unwrap(_model_ratio(L_a, L_b, L_d, _geometry(geometry))[1])


# ---- ΔL / β over the workspace and against the stiffness ratio -----------------------------------------------

def _sweep(L_short, L_max, n_points, both_directions):
    """Lines of constant shorter panel: (L_short, direction, L_a, L_b) columns, the longer panel up to L_max."""
    L_short = np.atleast_1d(positive_array("L_short", L_short, "mm"))
    if L_short.ndim != 1:
        raise ValueError(f"L_short must be a number or 1-d; got shape {L_short.shape}")
    L_max = positive_scalar("L_max", L_max, "mm")
    refuse_where("L_short must be < L_max", L_short >= L_max, L_short=L_short, L_max=L_max)
    n_points = count("n_points", n_points, 2)
    directions = (1, -1) if flag("both_directions", both_directions) else (1,)
    short, direction, longer = [], [], []
    for value in L_short:
        for sign in directions:
            short.append(np.full(n_points, value))
            direction.append(np.full(n_points, sign))
            longer.append(np.linspace(value, L_max, n_points))
    short, direction, longer = (np.concatenate(part) for part in (short, direction, longer))
    return short, direction, np.where(direction > 0, longer, short), np.where(direction > 0, short, longer)


def _curve_frame(short, direction, L_a, L_b, beta, k):
    return pd.DataFrame({"L_short": short, "direction": direction.astype(int), "L_a": L_a, "L_b": L_b,
                         "delta_L": L_a - L_b, "beta_deg": np.degrees(beta), "k_mm_per_rad": k})


def k_over_workspace(L_short, *, L_max, L_d, n_points=26, both_directions=True, geometry=None):
    """The model's ΔL/β against β along lines of constant shorter panel, up to the longest length (one batch).

    For each value s of ``L_short`` the longer panel runs from s to ``L_max``: with
    direction +1 panel A is the longer (L_b = s, as Table 1's series, β > 0), with
    direction -1 panel B (L_a = s, the mirror image, β < 0). For equal panels the two
    directions give the same k; with ``stiffness_ratio`` != 1 they differ.

    Parameters
    ----------
    L_short : float or array_like, 1-d
        The shorter panel's length per line, mm (Table 1's series: its L_b values).
    L_max : float, keyword-only
        The longer panel's largest length, mm (Table 1's longest, 400 mm).
    L_d : float, keyword-only
        Roller separation, mm.
    n_points : int
        Lengths per line (the first is L_a = L_b: the small-bend limit).
    both_directions : bool
        Also the mirror images (direction -1).
    geometry : Geometry, optional
        As :func:`model_k`, single numbers (one geometry per sweep).

    Returns
    -------
    pandas.DataFrame
        One row per pose: ``L_short``, ``direction``, ``L_a``, ``L_b``, ``delta_L`` (mm),
        ``beta_deg``, ``k_mm_per_rad`` (ΔL/β).

    Examples
    --------
    >>> curves = k_over_workspace([150.0, 350.0], L_max=400.0, L_d=210.0, n_points=6)
    >>> for (short, direction), line in curves.groupby(["L_short", "direction"]):
    ...     print(f"L_short {short:.0f}, direction {direction:+d}: beta up to {line.beta_deg.abs().max():.2f} deg, "
    ...           f"k from {line.k_mm_per_rad.iloc[0]:.2f} to {line.k_mm_per_rad.iloc[-1]:.2f} mm/rad")
    L_short 150, direction -1: beta up to 65.86 deg, k from 210.00 to 217.50 mm/rad
    L_short 150, direction +1: beta up to 65.86 deg, k from 210.00 to 217.50 mm/rad
    L_short 350, direction -1: beta up to 13.63 deg, k from 210.00 to 210.22 mm/rad
    L_short 350, direction +1: beta up to 13.63 deg, k from 210.00 to 210.22 mm/rad
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    geometry = _geometry(geometry)
    for name, value in geometry.as_dict().items():
        if np.ndim(value):
            raise TypeError(f"{name} must be a single number here (one geometry per sweep)")
    short, direction, L_a, L_b = _sweep(L_short, L_max, n_points, both_directions)
    return _curve_frame(short, direction, L_a, L_b, *_model_ratio(L_a, L_b, L_d, geometry))


def k_vs_stiffness_ratio(ratios, L_short, *, L_max, L_d, n_points=26, geometry=None):
    """:func:`k_over_workspace` (both directions) for each stiffness ratio EI_B / EI_A, in one batch.

    Exchanging the panels and inverting the ratio is the mirror image: (L_a, L_b, r)
    and (L_b, L_a, 1/r) give the same k, so direction -1 with r is direction +1 with 1/r.

    Parameters
    ----------
    ratios : array_like, 1-d
        EI_B / EI_A values, > 0.
    L_short, L_max, L_d, n_points
        As :func:`k_over_workspace`.
    geometry : Geometry, optional
        The platform width and the clamps (:class:`flexpanel.Geometry`; its stiffness
        ratio must be the default, 1: the ratios are varied here).

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`k_over_workspace` after a first column ``stiffness_ratio``.

    Examples
    --------
    >>> curves = k_vs_stiffness_ratio([0.5, 2.0], 150.0, L_max=400.0, L_d=210.0, n_points=2)
    >>> bent = curves[curves.delta_L != 0][["stiffness_ratio", "direction", "k_mm_per_rad"]]
    >>> print(bent.round(2).to_string(index=False))
     stiffness_ratio  direction  k_mm_per_rad
                 0.5          1        214.61
                 0.5         -1        224.68
                 2.0          1        224.68
                 2.0         -1        214.61
    """
    ratios = np.atleast_1d(positive_array("ratios", ratios))
    if ratios.ndim != 1:
        raise ValueError(f"ratios must be a number or 1-d; got shape {ratios.shape}")
    L_d = positive_scalar("L_d", L_d, "mm")
    geometry = _geometry(geometry, varied=("stiffness_ratio",))
    short, direction, L_a, L_b = _sweep(L_short, L_max, n_points, True)
    ratio = np.repeat(ratios, short.size)
    short, direction, L_a, L_b = (np.tile(part, ratios.size) for part in (short, direction, L_a, L_b))
    beta, k = _model_ratio(L_a, L_b, L_d, dataclasses.replace(geometry, stiffness_ratio=ratio))
    return pd.concat([pd.DataFrame({"stiffness_ratio": ratio}), _curve_frame(short, direction, L_a, L_b, beta, k)],
                     axis=1)


# ---- the model at Table 1's commanded lengths -------------------------------------------------------------

def model_k_at_poses(poses, *, L_d, geometry=None):
    """The measured ΔL/β of each pose next to the model's at the same commanded lengths.

    Parameters
    ----------
    poses : pandas.DataFrame
        ``series``, ``L_a``, ``L_b`` (mm) and ``beta_deg``, as :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    geometry : Geometry, optional
        As :func:`model_k`.

    Returns
    -------
    pandas.DataFrame
        Per pose: ``series``, ``L_b``, ``L_a``, ``delta_L`` (mm), the measured
        ``beta_deg`` and ``ratio_mm_per_rad`` (ΔL/β), the model's ``model_beta_deg`` and
        ``model_k_mm_per_rad``, and ``ratio_minus_model_mm_per_rad``.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> at = model_k_at_poses(load_table1(), L_d=210.0)
    >>> print(f"{at.model_k_mm_per_rad.min():.2f} to {at.model_k_mm_per_rad.max():.2f} mm/rad")
    210.05 to 217.50 mm/rad
    """
    p, L_d, L_a, L_b = _commanded(poses, L_d)
    beta, k = _model_ratio(L_a, L_b, L_d, _geometry(geometry))
    delta_L = L_a - L_b
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(p.beta != 0, delta_L / p.beta, np.nan)
    return pd.DataFrame({
        "series": poses["series"].astype(int).to_numpy(), "L_b": L_b, "L_a": L_a, "delta_L": delta_L,
        "beta_deg": poses["beta_deg"].to_numpy(float), "ratio_mm_per_rad": ratio,
        "model_beta_deg": np.degrees(beta), "model_k_mm_per_rad": k, "ratio_minus_model_mm_per_rad": ratio - k,
    })


def model_k_fit(poses, *, L_d, geometry=None):
    """The model's k of Eq 20 fitted through the origin at the poses' commanded lengths (as fit_k on the data).

    :func:`flexpanel.fit_k` on the model's (ΔL, β) at the poses' (L_a, L_b): the k a
    reader would fit if the robot were the model, measured at Table 1's inputs.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> print(f"{model_k_fit(load_table1(), L_d=210.0):.2f} mm/rad")
    213.27 mm/rad
    """
    _, L_d, L_a, L_b = _commanded(poses, L_d)
    beta, _ = _model_ratio(L_a, L_b, L_d, _geometry(geometry))
    return fit_k(L_a - L_b, beta)


def model_k_by_series(poses, *, L_d, geometry=None):
    """:func:`flexpanel.backbone.k.k_by_series` of the data next to the model's fit per series.

    The standard error of a series' k uses the residual scatter of all poses about
    the all-pose fit (pooled, so that a series of one pose has one too):
    s / sqrt(sum of the series' beta^2), s^2 = RSS / (n - 1).

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b``, ``poses``, the data's ``k_mm_per_rad`` and
        ``std_error_mm_per_rad``, ``beta_weighted_deg`` (sum beta^3 / sum beta^2, the
        tip angle a through-origin fit weights most), the model's
        ``model_k_mm_per_rad`` and ``data_minus_model_in_se``.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> rows = model_k_by_series(load_table1(), L_d=210.0)
    >>> for row in rows.itertuples():
    ...     print(f"L_b = {row.L_b:.0f}: data {row.k_mm_per_rad:.2f} +- {row.std_error_mm_per_rad:.2f}, "
    ...           f"model {row.model_k_mm_per_rad:.2f} mm/rad")
    L_b = 150: data 212.77 +- 1.26, model 214.46 mm/rad
    L_b = 200: data 208.19 +- 1.67, model 212.54 mm/rad
    L_b = 250: data 208.80 +- 2.45, model 211.42 mm/rad
    L_b = 300: data 205.50 +- 4.03, model 210.70 mm/rad
    L_b = 350: data 201.04 +- 8.82, model 210.22 mm/rad
    """
    p, L_d, L_a, L_b = _commanded(poses, L_d)
    delta_L = L_a - L_b
    pooled = k_standard_error(delta_L, p.beta) * np.sqrt(np.dot(p.beta, p.beta))  # s of the all-pose fit
    model_beta, _ = _model_ratio(L_a, L_b, L_d, _geometry(geometry))
    rows = k_by_series(poses)
    series = poses["series"].astype(int).to_numpy()
    weight, beta_weighted, model = [], [], []
    for number in rows["series"]:
        member = series == number
        beta = p.beta[member]
        weight.append(np.sqrt(np.dot(beta, beta)))
        beta_weighted.append(np.degrees(np.sum(beta**3) / np.dot(beta, beta)))
        model.append(fit_k(delta_L[member], model_beta[member]))
    rows["std_error_mm_per_rad"] = pooled / np.array(weight)
    rows["beta_weighted_deg"] = beta_weighted
    rows["model_k_mm_per_rad"] = model
    rows["data_minus_model_in_se"] = (rows["k_mm_per_rad"] - rows["model_k_mm_per_rad"]) / rows["std_error_mm_per_rad"]
    return rows


# ---- Eq 20 with a k that grows with the bend ---------------------------------------------------------------

@dataclass(frozen=True)
class KGrowth:
    """ΔL = (k0 + k2 β²) β fitted by least squares (:func:`fit_k_growth`).

    Attributes
    ----------
    k0, k0_std_error : float
        The small-bend k and its standard error, mm/rad.
    k2, k2_std_error : float
        The growth of k with β², and its standard error, mm/rad³.
    residual_sd : float
        sqrt(RSS / (n - 2)), mm.
    """

    k0: float
    k0_std_error: float
    k2: float
    k2_std_error: float
    residual_sd: float


def fit_k_growth(delta_L, beta):
    """Eq 20 with k(β) = k0 + k2 β²: ΔL = k0 β + k2 β³ by least squares, with standard errors.

    The values are :func:`flexpanel.backbone.k.fit_k_beta`'s; the standard errors
    are those of ordinary least squares, s² (XᵀX)⁻¹ with X = [β, β³] and
    s² = RSS / (n - 2). A k2 many standard errors from 0 says that ΔL/β changes with the
    bend; Eq 20's constant k is k2 = 0.

    Parameters
    ----------
    delta_L : array_like, 1-d
        L_a - L_b, mm.
    beta : array_like, 1-d
        Tip angles, rad, the same length (at least three, of at least two distinct |β| > 0).

    Returns
    -------
    KGrowth

    Examples
    --------
    >>> beta = np.array([0.25, 0.5, 0.75, 1.0])
    >>> fit = fit_k_growth((205.0 + 7.0 * beta**2) * beta + np.array([0.5, -0.5, 0.5, -0.5]), beta)
    >>> print(f"k0 = {fit.k0:.2f} ± {fit.k0_std_error:.2f} mm/rad, "
    ...       f"k2 = {fit.k2:.2f} ± {fit.k2_std_error:.2f} mm/rad^3")
    k0 = 205.54 ± 1.23 mm/rad, k2 = 6.08 ± 1.54 mm/rad^3
    """
    delta_L = one_dimensional("delta_L", np.atleast_1d(real_array("delta_L", delta_L)), 3)
    beta = one_dimensional("beta", np.atleast_1d(real_array("beta", beta)), 3)
    if beta.shape != delta_L.shape:
        raise ValueError(f"delta_L and beta must have one length; got {delta_L.size} and {beta.size}")
    if np.unique(np.abs(beta[beta != 0])).size < 2:
        raise ValueError("beta needs at least two distinct non-zero magnitudes: k0 and k2 are undetermined")
    k0, k2 = fit_k_beta(delta_L, beta)
    design = np.column_stack([beta, beta**3])
    residual = delta_L - design @ np.array([k0, k2])
    variance = float(residual @ residual) / (delta_L.size - 2)
    k0_se, k2_se = np.sqrt(np.diag(variance * np.linalg.inv(design.T @ design)))
    return KGrowth(k0, float(k0_se), k2, float(k2_se), float(np.sqrt(variance)))


# ---- the result table ------------------------------------------------------------------------------------

def k_model_table(poses, *, L_d, stiffness_ratios=STIFFNESS_RATIOS, geometry=None):
    """The data's k, the constant-curvature k and the model's k at Table 1's inputs (``figures/k_model.csv``).

    Parameters
    ----------
    poses : pandas.DataFrame
        As :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
        Roller separation, mm.
    stiffness_ratios : sequence of float
        EI_B / EI_A of the stiffness rows (default :data:`STIFFNESS_RATIOS`), each
        labelled by :data:`K_STIFFNESS` (or the same text for another ratio).
    geometry : Geometry, optional
        The platform width and the clamps for every model row (its stiffness ratio
        must be the default, 1: the rows set their own).

    Returns
    -------
    pandas.DataFrame
        One row per estimate, labelled in ``estimate`` by :data:`K_DATA`,
        :data:`K_CONSTANT_CURVATURE`, :data:`K_SMALL_BEND`, :data:`K_MODEL_SMALLEST`,
        :data:`K_MODEL_LARGEST`, :data:`K_MODEL_FIT`, :data:`K_DATA_GROWTH`,
        :data:`K_MODEL_GROWTH` and the :data:`K_STIFFNESS` labels;
        columns ``L_a``, ``L_b`` (mm, the pose of a single-pose row, else nan),
        ``stiffness_ratio`` (nan for the data and the constant-curvature rows),
        ``beta_deg`` (the model's β at that pose), ``k_mm_per_rad``, ``k_mm_per_deg``,
        ``minus_L_d_mm_per_rad``, ``minus_data_in_se`` (k minus the data's fit through
        the origin, in standard errors of that fit), ``std_error_mm_per_rad`` (of the
        data's rows), and for the rows of :func:`fit_k_growth` (whose k is k0)
        ``k2_mm_per_rad3`` and, for the data, ``k2_std_error_mm_per_rad3``;
        ``residual_sd_mm`` for the data's two fits.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> table = k_model_table(load_table1(), L_d=210.0).set_index("estimate")
    >>> for label, k in table["k_mm_per_rad"].items():
    ...     print(f"{label:<53} {k:.2f}")
    data: fit through the origin (Table 1)                210.41
    constant curvature: fit at Table 1's inputs           210.00
    model: small-bend limit at Table 1's shortest length  210.00
    model: smallest ΔL/β at Table 1's inputs              210.05
    model: largest ΔL/β at Table 1's inputs               217.50
    model: fit through the origin at Table 1's inputs     213.27
    data: k0 of ΔL = (k0 + k2 β²) β (Table 1)             205.00
    model: k0 of ΔL = (k0 + k2 β²) β at Table 1's inputs  208.69
    model: EI_B/EI_A = 0.5 at Table 1's largest ΔL        214.61
    model: EI_B/EI_A = 1 at Table 1's largest ΔL          217.50
    model: EI_B/EI_A = 2 at Table 1's largest ΔL          224.68
    """
    p, L_d, L_a, L_b = _commanded(poses, L_d)
    geometry = _geometry(geometry, varied=("stiffness_ratio",))
    ratios = np.atleast_1d(positive_array("stiffness_ratios", stiffness_ratios))
    delta_L = L_a - L_b
    k_data, k_se = fit_k(delta_L, p.beta), k_standard_error(delta_L, p.beta)
    beta, k = _model_ratio(L_a, L_b, L_d, geometry)
    _, _, beta_cc = constant_curvature_pose(L_a, L_b, L_d=L_d)
    nan = np.nan
    rows = [(K_DATA, nan, nan, nan, nan, k_data), (K_CONSTANT_CURVATURE, nan, nan, nan, nan, fit_k(delta_L, beta_cc))]
    shortest = float(min(L_a.min(), L_b.min()))
    rows.append((K_SMALL_BEND, shortest, shortest, 1.0, 0.0, float(_slope(shortest, L_d, geometry)[0])))
    for label, i in ((K_MODEL_SMALLEST, int(np.argmin(k))), (K_MODEL_LARGEST, int(np.argmax(k)))):
        rows.append((label, L_a[i], L_b[i], 1.0, np.degrees(beta[i]), k[i]))
    rows.append((K_MODEL_FIT, nan, nan, 1.0, nan, fit_k(delta_L, beta)))
    growth = {K_DATA_GROWTH: fit_k_growth(delta_L, p.beta), K_MODEL_GROWTH: fit_k_growth(delta_L, beta)}
    rows += [(label, nan, nan, nan if label == K_DATA_GROWTH else 1.0, nan, fit.k0) for label, fit in growth.items()]
    largest = int(np.argmax(np.abs(delta_L)))
    beta_r, k_r = _model_ratio(np.full(ratios.size, L_a[largest]), np.full(ratios.size, L_b[largest]), L_d,
                               dataclasses.replace(geometry, stiffness_ratio=ratios))
    for ratio, beta_i, k_i in zip(ratios, beta_r, k_r):
        rows.append((_stiffness_label(float(ratio)),
                     L_a[largest], L_b[largest], float(ratio), np.degrees(beta_i), k_i))
    table = pd.DataFrame(rows, columns=["estimate", "L_a", "L_b", "stiffness_ratio", "beta_deg", "k_mm_per_rad"])
    table["k_mm_per_deg"] = table["k_mm_per_rad"] * MM_PER_RAD_TO_MM_PER_DEG
    table["minus_L_d_mm_per_rad"] = table["k_mm_per_rad"] - L_d
    table["minus_data_in_se"] = (table["k_mm_per_rad"] - k_data) / k_se
    data_growth = growth[K_DATA_GROWTH]
    constant_sd = float(np.sqrt(np.sum((delta_L - k_data * p.beta) ** 2) / (delta_L.size - 1)))
    table["std_error_mm_per_rad"] = table["estimate"].map({K_DATA: k_se, K_DATA_GROWTH: data_growth.k0_std_error})
    table["k2_mm_per_rad3"] = table["estimate"].map({label: fit.k2 for label, fit in growth.items()})
    table["k2_std_error_mm_per_rad3"] = table["estimate"].map({K_DATA_GROWTH: data_growth.k2_std_error})
    table["residual_sd_mm"] = table["estimate"].map({K_DATA: constant_sd, K_DATA_GROWTH: data_growth.residual_sd})
    return table
