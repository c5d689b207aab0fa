"""The simplified inverse kinematics (Section 4, Eqs 18-22) and its errors on measured poses (Figure 6).

Two approximations carry the method. Eq 19: the virtual backbone length equals the
mean panel length, L_m = (L_a + L_b)/2. Eq 20: the panel length difference is
proportional to the tip angle, L_a - L_b = k beta. Given a pose (x_M, z_M, beta),
L_m comes from the backbone arc through the position (Eqs 13-18) and then

    L_a = L_m + k beta / 2   (Eq 21),    L_b = L_m - k beta / 2   (Eq 22).

Numbering: the paper's summary of the method ("Equation (19) is first used to
determine L_m, and then Equation (22) and Equation (23)") and the sentence "From
Equations (20) and (21), we can now solve" are each one off: L_m from the pose is
Eq 18, the relations are Eqs 19-20 and the solution is Eqs 21-22, as numbered in
the displayed equations. This module uses the displayed numbers.

:func:`closed_form_k_beta` is the same closed form with k growing with the bend,
k(beta) = k0 + k2 beta^2 (:func:`flexpanel.backbone.k.fit_k_beta`), as the
equilibrium model shows it (notebooks 03 and 09).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd

from .._checks import (broadcast_shape, finite_result, positive_array, positive_scalar, real_array, refuse_where,
                       typed_array, unwrap)
from ..data import pose_arrays
from .arc import arc_length_from_tangent, backbone_arc, half_angle_tangent
from .k import calibrate_k, fit_k, leave_one_out_k

__all__ = ["inverse_kinematics", "closed_form_k_beta", "OutsideCalibration", "ik_percent_errors", "ik_error_parts",
           "ik_errors", "leave_one_out_errors", "max_error_vs_k"]


class OutsideCalibration(UserWarning):
    """The closed form was asked for lengths outside those of the poses its k was fitted on (``fitted_on``)."""


def inverse_kinematics(x_M, z_M, beta, *, k, L_d, fitted_on=None):
    """Panel lengths (L_a, L_b) for a platform pose, by the simplified method (Eqs 18-22).

    L_m is the length of the virtual backbone arc from M'(0, -L_d/2) to M(x_M, z_M)
    (Eqs 13-18, :func:`flexpanel.backbone.arc.arc_length`), taken as (L_a + L_b)/2
    (Eq 19); L_a - L_b = k beta (Eq 20); hence L_a = L_m + k beta/2 (Eq 21) and
    L_b = L_m - k beta/2 (Eq 22).

    The pose has three numbers and the robot two inputs: position fixes L_m and beta
    fixes L_a - L_b, independently. A pose the robot cannot reach still gets an
    answer; nothing checks that (x_M, z_M) and beta are consistent.

    Parameters
    ----------
    x_M, z_M : float or array_like
        Platform midpoint (mm).
    beta : float or array_like
        Tip angle (rad); negative bends toward +Z (the mirror case, L_a < L_b).
    k : float, keyword-only
        Eq 20's constant (mm/rad), > 0.
    L_d : float or array_like, keyword-only
        Panel separation (mm), > 0.
    fitted_on : pandas.DataFrame, optional
        The poses k was fitted on (columns ``L_a``, ``L_b``): a warning
        :class:`OutsideCalibration` says when a length returned lies outside the lengths
        they cover (the closed form extrapolates there, and its Eq 20 is only as good as the
        fit; notebook 06 maps its error over the workspace). Without it nothing is checked.

    Returns
    -------
    (L_a, L_b) : tuple of numpy scalars or ndarrays (mm)

    Raises
    ------
    TypeError
        For an input that is not a real number or array (k: not a single number).
    ValueError
        Naming the input: non-finite values, k <= 0, x_M <= 0, L_d <= 0, a point out
        of the arc's reach (|z_M + L_d/2| > x_M, Eq 15's range), a pose for which a
        panel length comes out <= 0, or a result that overflows.

    Notes
    -----
    Made for real-time use (``benchmarks/bench_ik.py``, notebook 07). Python floats and
    ints take a path through :mod:`math`, other input goes through numpy in
    cache-sized chunks; both evaluate the same three formulas and agree to a few
    units in the last place. A scalar input that fails a check is handed to the array
    path, which raises.

    Examples
    --------
    Table 1, L_a = 200 mm, L_b = 150 mm, with k = 210 mm/rad:

    >>> L_a, L_b = inverse_kinematics(174.06, -120.79, np.radians(13.38), k=210.0, L_d=210.0)
    >>> print(f"L_a = {L_a:.2f} mm, L_b = {L_b:.2f} mm")
    L_a = 199.53 mm, L_b = 150.49 mm

    The straight pose gives L_a = L_b = x_M:

    >>> L_a, L_b = inverse_kinematics(250.0, -105.0, 0.0, k=210.0, L_d=210.0)
    >>> print(f"{L_a:.6f} {L_b:.6f}")
    250.000000 250.000000

    A pose whose lengths lie outside those k was fitted on is answered, with a warning:

    >>> import warnings
    >>> from flexpanel import load_table1
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     L_a, L_b = inverse_kinematics(520.0, -105.0, 0.0, k=210.0, L_d=210.0, fitted_on=load_table1())
    >>> print(caught[0].message)
    1 of 1 poses need lengths outside the 150 to 400 mm of the poses k was fitted on (up to 520 mm)
    """
    if fitted_on is None and (type(x_M) in _SCALAR_TYPES and type(z_M) in _SCALAR_TYPES
                              and type(beta) in _SCALAR_TYPES and type(k) in _SCALAR_TYPES
                              and type(L_d) in _SCALAR_TYPES):
        lengths = _inverse_kinematics_scalar(x_M, z_M, beta, k, L_d)
        if lengths is not None:
            return lengths
    lengths = _inverse_kinematics_array(x_M, z_M, beta, k, L_d)
    if fitted_on is not None:
        _warn_outside(lengths, fitted_on)
    return lengths


def closed_form_k_beta(x_M, z_M, beta, *, k0, k2, L_d):
    """Eqs 18-22 with k(beta) = k0 + k2 beta^2 in Eq 20: the simplified IK plus one cubic term.

    L_a - L_b = (k0 + k2 beta^2) beta, so the lengths are those of
    :func:`inverse_kinematics` with k = k0, moved apart by k2 beta^3 / 2 each
    (its fast path for Python floats is kept: a few float operations more).
    :func:`flexpanel.backbone.k.fit_k_beta` fits k0 and k2.

    >>> a, b = closed_form_k_beta(174.06, -120.79, 0.2335, k0=209.7, k2=2.8, L_d=210.0)
    >>> print(f"{a:.2f} {b:.2f}")
    199.51 150.51
    """
    L_a, L_b = inverse_kinematics(x_M, z_M, beta, k=k0, L_d=L_d)  # Eqs 18-22 with k0; raises on bad input
    cubic = k2 * beta**3 / 2  # the rest of Eq 20 with k(beta), halved
    return L_a + cubic, L_b - cubic


def _warn_outside(lengths, fitted_on):
    """Warn :class:`OutsideCalibration` when a length lies outside those of ``fitted_on``'s poses."""
    covered = np.r_[np.asarray(fitted_on["L_a"], dtype=float), np.asarray(fitted_on["L_b"], dtype=float)]
    low, high = float(covered.min()), float(covered.max())
    L_a, L_b = (np.atleast_1d(value) for value in lengths)
    outside = (L_a < low) | (L_a > high) | (L_b < low) | (L_b > high)
    if outside.any():
        beyond = np.r_[L_a[outside], L_b[outside]]
        far = beyond[np.argmax(np.maximum(low - beyond, beyond - high))]
        warnings.warn(f"{int(outside.sum())} of {outside.size} poses need lengths outside the {low:g} to {high:g} mm "
                      f"of the poses k was fitted on (up to {far:.0f} mm)", OutsideCalibration, stacklevel=3)


#: Types that take the scalar path (bool, a subclass of int, is not among them).
_SCALAR_TYPES = frozenset({float, int, np.float64})


def _inverse_kinematics_scalar(x_M, z_M, beta, k, L_d):
    """Eqs 18-22 for one pose, with :mod:`math`; None when a check fails (the array path then raises)."""
    try:
        x_M, z_M, beta, k, L_d = float(x_M), float(z_M), float(beta), float(k), float(L_d)
    except OverflowError:
        return None
    if not (0.0 < x_M < math.inf and 0.0 < k < math.inf and 0.0 < L_d < math.inf
            and abs(z_M) < math.inf and abs(beta) < math.inf and abs(z_M + L_d / 2) <= x_M):
        return None
    q = abs(z_M + L_d / 2) / x_M  # tan(theta/2): Eq 16 in chord form
    L_m = x_M * (1 + q * q) * (math.atan(q) / q if q != 0.0 else 1.0)  # Eqs 17-18; Eq 19: (L_a + L_b)/2
    half_difference = (k / 2) * beta  # Eq 20, halved: k beta / 2
    L_a = L_m + half_difference  # Eq 21
    L_b = L_m - half_difference  # Eq 22
    if not (0.0 < L_a < math.inf and 0.0 < L_b < math.inf):
        return None
    return np.float64(L_a), np.float64(L_b)


#: Poses per chunk of the array path, so that a chunk's temporaries stay in the CPU's
#: cache and below the allocator's threshold for mapping fresh memory (measured on the
#: development machine, 10^6 poses: one pass over whole arrays is about 40 % slower).
_CHUNK = 8192


def _inverse_kinematics_array(x_M, z_M, beta, k, L_d):
    """Eqs 18-22 for arrays of any broadcastable shapes, chunk by chunk; raises on bad input.

    The values are checked on the way, by reductions of each chunk (within the arc's
    reach, finite positive lengths: a non-finite or non-positive x_M, z_M or beta always
    shows there); only a failure runs the full checks, which name the input.
    """
    x_M, z_M, beta = typed_array("x_M", x_M), typed_array("z_M", z_M), typed_array("beta", beta)
    k = positive_scalar("k", k, "mm/rad")
    L_d = positive_array("L_d", L_d, "mm")
    shape = broadcast_shape(x_M=x_M, z_M=z_M, beta=beta, L_d=L_d)
    L_a, L_b = np.empty(shape), np.empty(shape)
    flat = [_flat(value, shape) for value in (x_M, z_M, beta, L_d)] + [L_a.reshape(-1), L_b.reshape(-1)]
    checked = True  # every chunk within the arc's reach, with positive finite lengths
    for start in range(0, L_a.size, _CHUNK):
        x, z, b, d, a_out, b_out = (value if np.ndim(value) == 0 else value[start:start + _CHUNK] for value in flat)
        with np.errstate(all="ignore"):  # bad values are found by the check below, and named after it
            q = half_angle_tangent(x, z, d)  # Eq 16 in chord form
            L_m = arc_length_from_tangent(x, q)  # Eqs 17-18; Eq 19 reads it as (L_a + L_b)/2
            half_difference = (k / 2) * b  # Eq 20, halved: k beta / 2
            np.add(L_m, half_difference, out=a_out)  # Eq 21: L_a = L_m + k beta / 2
            np.subtract(L_m, half_difference, out=b_out)  # Eq 22: L_b = L_m - k beta / 2
        checked = checked and _in_range(q, a_out, b_out)
    if not checked:
        _name_the_failure(x_M, z_M, beta, k, L_d, L_a, L_b)
    return unwrap(L_a), unwrap(L_b)


def _name_the_failure(x_M, z_M, beta, k, L_d, L_a, L_b):
    """Raise the ValueError that names the first bad input (the chunk checks found one)."""
    x_M, z_M, beta = positive_array("x_M", x_M, "mm"), real_array("z_M", z_M), real_array("beta", beta)
    refuse_where("the point is out of the backbone arc's reach (|z_M + L_d/2| > x_M): outside Eq 15's range",
                 np.abs(z_M + L_d / 2) > x_M, x_M=x_M, z_M=z_M, L_d=L_d)
    for name, length in (("L_a", L_a), ("L_b", L_b)):
        finite_result(name, length, x_M=x_M, z_M=z_M, beta=beta)
        refuse_where(f"{name} <= 0: the tip angle is too large for this position (k = {k!r} mm/rad)",
                     length <= 0, x_M=x_M, z_M=z_M, beta=beta)
    raise AssertionError("a chunk failed its check but no input is at fault")  # cannot happen


def _in_range(q, L_a, L_b):
    """Whether a chunk is within the arc's reach (q <= 1) with finite positive lengths (reductions only)."""
    return bool(np.max(q) <= 1 and min(L_a.min(), L_b.min()) > 0 and max(L_a.max(), L_b.max()) < math.inf)


def _flat(value, shape):
    """A single value as a float; an array broadcast to ``shape`` and flattened (a view when it has that shape)."""
    if value.size == 1:
        return float(value.reshape(-1)[0])
    return (value if value.shape == shape else np.broadcast_to(value, shape)).reshape(-1)


def ik_percent_errors(x_M, z_M, beta, L_a, L_b, *, k, L_d):
    """Percent errors of the inverse kinematics against known panel lengths (the paper's Figure 6).

    Parameters
    ----------
    x_M, z_M, beta : array_like
        Measured poses (mm, mm, rad).
    L_a, L_b : array_like
        The panel lengths that produced them (mm), > 0.
    k, L_d : float, keyword-only
        As for :func:`inverse_kinematics`.

    Returns
    -------
    (error_a, error_b) : tuple of float or ndarray
        100 (L_IK - L) / L for each panel, signed, in percent.

    Examples
    --------
    >>> e_a, e_b = ik_percent_errors(174.06, -120.79, np.radians(13.38), 200.0, 150.0, k=210.0, L_d=210.0)
    >>> print(f"{e_a:+.2f} %, {e_b:+.2f} %")
    -0.23 %, +0.33 %
    """
    L_a, L_b = positive_array("L_a", L_a, "mm"), positive_array("L_b", L_b, "mm")
    ik_a, ik_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        errors = 100 * (ik_a - L_a) / L_a, 100 * (ik_b - L_b) / L_b
    for name, error in zip(("error_a", "error_b"), errors):
        finite_result(name, error, L_a=L_a, L_b=L_b)
    return unwrap(errors[0]), unwrap(errors[1])


def ik_error_parts(x_M, z_M, beta, L_a, L_b, *, k, L_d):
    """The IK's error in mm, split into the two approximations: Eq 19's and half of Eq 20's.

    By Eqs 19-22, IK(L_a) - L_a = e_L + h and IK(L_b) - L_b = e_L - h, with

        e_L = L_m - (L_a + L_b)/2     (Eq 19's error, the e_L of Tables 2-6),
        h   = (k beta - (L_a - L_b))/2 (half the residual of Eq 20).

    Returns
    -------
    (e_L, half_residual) : tuple of ndarray, mm

    Examples
    --------
    >>> e_L, h = ik_error_parts(219.87, -239.81, np.radians(66.56), 400.0, 150.0, k=210.41, L_d=210.0)
    >>> print(f"e_L = {e_L:+.2f} mm, half residual = {h:+.2f} mm")
    e_L = -3.61 mm, half residual = -2.78 mm
    """
    L_a, L_b = positive_array("L_a", L_a, "mm"), positive_array("L_b", L_b, "mm")
    beta = real_array("beta", beta)
    k = positive_scalar("k", k, "mm/rad")
    L_m = backbone_arc(x_M, z_M, L_d).L_m
    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        e_L = L_m - (L_a + L_b) / 2  # Eq 19's error
        half_residual = (k * beta - (L_a - L_b)) / 2  # Eq 20's, halved
    finite_result("e_L", e_L, L_a=L_a, L_b=L_b)
    finite_result("the half residual of Eq 20", half_residual, beta=beta, L_a=L_a, L_b=L_b)
    return unwrap(e_L), unwrap(half_residual)


def leave_one_out_errors(poses, *, L_d):
    """Figure 6's errors with k fitted without the pose it predicts (:func:`flexpanel.backbone.k.leave_one_out_k`).

    Returns
    -------
    (k_loo, error_a, error_b) : tuple of ndarray
        Per pose: the k of the other poses (mm/rad) and the percent errors with it.
    """
    p = pose_arrays(poses)
    k_loo = leave_one_out_k(p.L_a - p.L_b, p.beta)
    error_a, error_b = np.empty_like(k_loo), np.empty_like(k_loo)
    for i, k_i in enumerate(k_loo):
        error_a[i], error_b[i] = ik_percent_errors(p.x_M[i], p.z_M[i], p.beta[i], p.L_a[i], p.L_b[i], k=k_i, L_d=L_d)
    return k_loo, error_a, error_b


def ik_errors(poses, *, L_d, k=None):
    """Figure 6 recomputed, pose by pose (``figures/ik_errors.csv``).

    Parameters
    ----------
    poses : pandas.DataFrame
        Measured poses, as :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
        Panel separation (mm).
    k : float, optional
        Eq 20's k (mm/rad); default :func:`flexpanel.calibrate_k` of the poses, fitted to
        all of them as in the paper's validation.

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b``, ``L_a``, ``L_a/L_d``; the IK's ``L_a_IK``, ``L_b_IK`` (mm);
        the two parts of the error, ``e_L_mm`` and ``half_Eq20_residual_mm``
        (:func:`ik_error_parts`); ``error_L_a_pct``, ``error_L_b_pct`` (Figure 6);
        ``k_loo`` and ``error_L_a_loo_pct``, ``error_L_b_loo_pct`` (leave-one-out k);
        ``error_L_a_theta_pct``, ``error_L_b_theta_pct`` (the arc's end angle theta in
        place of the measured beta, same k).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> table = ik_errors(load_table1(), k=210.41, L_d=210.0)
    >>> print(f"{table.error_L_a_pct.abs().max():.2f} %, leave-one-out {table.error_L_a_loo_pct.abs().max():.2f} %")
    1.60 %, leave-one-out 1.81 %
    """
    p = pose_arrays(poses)
    k = calibrate_k(poses) if k is None else k
    ik_a, ik_b = inverse_kinematics(p.x_M, p.z_M, p.beta, k=k, L_d=L_d)
    e_L, half_residual = ik_error_parts(p.x_M, p.z_M, p.beta, p.L_a, p.L_b, k=k, L_d=L_d)
    theta = backbone_arc(p.x_M, p.z_M, L_d).theta
    k_loo, loo_a, loo_b = leave_one_out_errors(poses, L_d=L_d)
    theta_a, theta_b = ik_percent_errors(p.x_M, p.z_M, theta, p.L_a, p.L_b, k=k, L_d=L_d)
    return pd.DataFrame({
        "series": poses["series"].astype(int).to_numpy(), "L_b": p.L_b, "L_a": p.L_a, "L_a/L_d": p.L_a / L_d,
        "L_a_IK": ik_a, "L_b_IK": ik_b, "e_L_mm": e_L, "half_Eq20_residual_mm": half_residual,
        "error_L_a_pct": 100 * (ik_a - p.L_a) / p.L_a, "error_L_b_pct": 100 * (ik_b - p.L_b) / p.L_b,
        "k_loo": k_loo, "error_L_a_loo_pct": loo_a, "error_L_b_loo_pct": loo_b,
        "error_L_a_theta_pct": theta_a, "error_L_b_theta_pct": theta_b,
    })


def max_error_vs_k(poses, k_values, *, L_d):
    """The largest |percent error| over both panels and all poses, for each k of ``k_values``.

    >>> from flexpanel import load_table1
    >>> print(" ".join(f"{e:.2f}" for e in max_error_vs_k(load_table1(), [207.0, 210.41, 215.0], L_d=210.0)))
    2.09 1.60 2.33
    """
    p = pose_arrays(poses)
    k_values = np.atleast_1d(positive_array("k_values", k_values, "mm/rad"))
    return np.array([np.max(np.abs(np.r_[ik_percent_errors(p.x_M, p.z_M, p.beta, p.L_a, p.L_b, k=k, L_d=L_d)]))
                     for k in k_values])
