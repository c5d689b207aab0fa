"""The simplified inverse kinematics (Section 4, Eqs 19-22) and its constant k (Eq 20).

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

k is in length per radian (mm/rad); the paper's Table 1 ratio column is mm/deg.
"""

from __future__ import annotations

import math

import numpy as np

from .arc import _arc_length, _finite, _out, _positive, backbone_arc

__all__ = [
    "fit_k",
    "k_standard_error",
    "k_mean_ratio",
    "fit_k_with_intercept",
    "fit_k_reversed",
    "leave_one_out_k",
    "inverse_kinematics",
    "ik_percent_errors",
]


def _pairs(delta_L, beta, minimum):
    """delta_L and beta as 1-d float arrays of one length >= ``minimum``, not all beta zero."""
    delta_L = np.atleast_1d(_finite("delta_L", delta_L))
    beta = np.atleast_1d(_finite("beta", beta))
    if delta_L.ndim != 1 or beta.shape != delta_L.shape:
        raise ValueError(f"delta_L and beta must be 1-d of one length; got shapes {delta_L.shape} and {beta.shape}")
    if delta_L.size < minimum:
        raise ValueError(f"at least {minimum} (delta_L, beta) pairs are needed; got {delta_L.size}")
    if not np.any(beta):
        raise ValueError("beta is zero everywhere: k is undetermined")
    return delta_L, beta


def fit_k(delta_L, beta):
    """k of Eq 20, L_a - L_b = k beta, by least squares through the origin.

    Eq 20 has no intercept, so k minimises sum (delta_L - k beta)^2:
    k = sum(beta delta_L) / sum(beta^2).

    Parameters
    ----------
    delta_L : array_like
        Panel length differences L_a - L_b (mm).
    beta : array_like
        Tip angles (rad), same length.

    Returns
    -------
    float
        k in mm/rad (multiply by pi/180 for the paper's mm/deg).

    Raises
    ------
    ValueError
        For non-finite values, mismatched shapes, no pair, or beta all zero.

    Examples
    --------
    >>> print(f"{fit_k([50.0, 100.0], np.radians([13.38, 27.55])):.2f} mm/rad")
    209.14 mm/rad
    """
    delta_L, beta = _pairs(delta_L, beta, 1)
    return float(np.dot(beta, delta_L) / np.dot(beta, beta))


def k_standard_error(delta_L, beta):
    """Standard error of :func:`fit_k`: s / sqrt(sum beta^2), s^2 = RSS / (n - 1).

    Needs at least two pairs. Same units as k (mm/rad).

    Examples
    --------
    >>> print(f"{k_standard_error([50.0, 100.0, 150.0], [0.25, 0.5, 0.75]):.3f}")
    0.000
    """
    delta_L, beta = _pairs(delta_L, beta, 2)
    k = fit_k(delta_L, beta)
    residual_variance = np.sum((delta_L - k * beta) ** 2) / (delta_L.size - 1)
    return float(np.sqrt(residual_variance / np.dot(beta, beta)))


def k_mean_ratio(delta_L, beta):
    """The mean of the per-pose ratios delta_L / beta (what averaging Table 1's last column gives).

    Every beta must be non-zero.

    Examples
    --------
    >>> print(f"{k_mean_ratio([50.0, 100.0], [0.25, 0.4]):.2f}")
    225.00
    """
    delta_L, beta = _pairs(delta_L, beta, 1)
    if np.any(beta == 0):
        raise ValueError("k_mean_ratio needs every beta non-zero; got beta = 0.0")
    return float(np.mean(delta_L / beta))


def fit_k_with_intercept(delta_L, beta):
    """Least squares delta_L = k beta + c, the line a reader would fit without Eq 20's constraint.

    Returns
    -------
    (k, c) : tuple of float
        Slope (mm/rad) and intercept (mm).

    Examples
    --------
    >>> k, c = fit_k_with_intercept([60.0, 110.0, 160.0], [0.25, 0.5, 0.75])
    >>> print(f"{k:.1f} mm/rad, {c:.1f} mm")
    200.0 mm/rad, 10.0 mm
    """
    delta_L, beta = _pairs(delta_L, beta, 2)
    if np.ptp(beta) == 0:
        raise ValueError("fit_k_with_intercept needs at least two distinct beta values")
    beta_mean, delta_mean = beta.mean(), delta_L.mean()
    slope = np.dot(beta - beta_mean, delta_L - delta_mean) / np.dot(beta - beta_mean, beta - beta_mean)
    return float(slope), float(delta_mean - slope * beta_mean)


def fit_k_reversed(delta_L, beta):
    """k from least squares of beta on delta_L through the origin (Figure 5's axes: beta = delta_L / k).

    Minimises sum (beta - delta_L / k)^2, so k = sum(delta_L^2) / sum(delta_L beta).

    Examples
    --------
    >>> print(f"{fit_k_reversed([50.0, 100.0], [0.25, 0.5]):.1f}")
    200.0
    """
    delta_L, beta = _pairs(delta_L, beta, 1)
    cross = np.dot(delta_L, beta)
    if cross == 0:
        raise ValueError("sum(delta_L * beta) is zero: the reversed fit is undetermined")
    return float(np.dot(delta_L, delta_L) / cross)


def leave_one_out_k(delta_L, beta):
    """For each pair i, :func:`fit_k` on all the other pairs (k not fitted to the pose it predicts).

    Returns
    -------
    ndarray
        One k (mm/rad) per pair.

    Examples
    --------
    >>> print(", ".join(f"{k:.1f}" for k in leave_one_out_k([50.0, 100.0, 160.0], [0.25, 0.5, 0.75])))
    209.2, 212.0, 200.0
    """
    delta_L, beta = _pairs(delta_L, beta, 2)
    keep = ~np.eye(delta_L.size, dtype=bool)
    return np.array([fit_k(delta_L[row], beta[row]) for row in keep])


def inverse_kinematics(x_M, z_M, beta, *, k, L_d):
    """Panel lengths (L_a, L_b) for a platform pose, by the simplified method (Eqs 18-22).

    L_m is the length of the virtual backbone arc from M'(0, -L_d/2) to M(x_M, z_M)
    (Eqs 13-18, :func:`flexpanel.backbone_arc`), taken as (L_a + L_b)/2 (Eq 19);
    L_a - L_b = k beta (Eq 20); hence L_a = L_m + k beta/2 (Eq 21) and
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
    L_d : float, keyword-only
        Panel separation (mm), > 0.

    Returns
    -------
    (L_a, L_b) : tuple of float or ndarray (mm)

    Raises
    ------
    ValueError
        Naming the input: non-finite values, k <= 0, the errors of
        :func:`flexpanel.backbone_arc` (x_M <= 0, L_d <= 0, a point out of reach), or
        a pose for which a panel length comes out <= 0.

    Notes
    -----
    Made for real-time use (benchmarks/bench_ik.py, notebook 07). Python floats and
    ints (numpy.float64 included) take a path through :mod:`math` (no arrays); other
    input, arrays included, goes through numpy, large arrays in
    cache-sized chunks with preallocated buffers. Both evaluate the same chord form
    of Eq 17, L_m = x_M (1 + q^2) atan(q)/q with q = |z_M + L_d/2| / x_M (see
    :mod:`flexpanel.arc`), and agree to a few units in the last place (``math.atan``
    and ``numpy.arctan`` may round differently). The checks are the same on both
    paths: a scalar input that fails one is handed to the array path, which raises.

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
    """
    if all(isinstance(value, _SCALAR_TYPES) for value in (x_M, z_M, beta, k, L_d)):
        lengths = _inverse_kinematics_scalar(x_M, z_M, beta, k, L_d)
        if lengths is not None:
            return lengths
    return _inverse_kinematics_array(x_M, z_M, beta, k, L_d)


#: Inputs that take the scalar path (np.float64 is a float; bool an int).
_SCALAR_TYPES = (float, int)
#: Poses per chunk of the array path, so that the working arrays of a chunk stay in
#: the CPU's cache. Measured by hand on the development machine (10^6 poses): chunks of
#: 8192-65536 alike within the noise, 2048 slower (Python overhead per chunk), no
#: chunking (each operation one pass over 8 MB arrays) about half as fast.
_CHUNK = 16384


def _inverse_kinematics_scalar(x_M, z_M, beta, k, L_d):
    """Eqs 17-22 for one pose with :mod:`math`; None if any check fails (the caller then raises)."""
    try:
        x_M, z_M, beta, k, L_d = float(x_M), float(z_M), float(beta), float(k), float(L_d)
    except OverflowError:  # an int beyond float range: the array path reports it
        return None
    if not (0.0 < x_M < math.inf and 0.0 < k < math.inf and 0.0 < L_d < math.inf
            and math.isfinite(z_M) and math.isfinite(beta)):
        return None
    height = abs(z_M + L_d / 2)  # |w|, M's height above the start point M'
    if height > x_M:  # beyond Eq 15's range
        return None
    q = height / x_M
    # The same operations, in the same order, as flexpanel.arc._arc_length.
    ratio = math.atan(q) / q if q != 0.0 else 1.0
    L_m = (q * q + 1.0) * ratio * x_M  # Eq 17 in chord form; Eq 19 reads it as (L_a + L_b)/2
    half_difference = beta * (k / 2)  # Eq 20, halved (k/2 is exact, so this is k beta / 2)
    L_a = L_m + half_difference  # Eq 21
    L_b = L_m - half_difference  # Eq 22
    if L_a <= 0.0 or L_b <= 0.0:
        return None
    return np.float64(L_a), np.float64(L_b)


def _inverse_kinematics_array(x_M, z_M, beta, k, L_d):
    """Eqs 17-22 for arrays (any broadcastable shapes), chunk by chunk; raises on bad input."""
    beta = _finite("beta", beta)
    k = float(_positive("k", k))
    x_M = _positive("x_M", x_M)
    z_M = _finite("z_M", z_M)
    L_d = _positive("L_d", L_d)
    # The same broadcasting (and broadcasting errors) as backbone_arc, then with beta.
    position_shape = np.broadcast_arrays(x_M, z_M, L_d)[0].shape
    shape = np.broadcast_arrays(np.empty(position_shape, dtype=bool), beta)[0].shape
    x_M, z_M, beta, L_d = (_flat_or_scalar(value, shape) for value in (x_M, z_M, beta, L_d))
    L_a, L_b = np.empty(shape), np.empty(shape)
    flat_a, flat_b = L_a.reshape(-1), L_b.reshape(-1)

    n_poses = flat_a.size
    size = min(n_poses, _CHUNK)
    q, L_m, work = np.empty(size), np.empty(size), np.empty(size)
    nonzero = np.empty(size, dtype=bool)
    half_k = k / 2  # beta * (k/2) is exactly k beta / 2 (Eq 20, halved)
    largest_q, shortest = 0.0, math.inf
    for start in range(0, n_poses, _CHUNK):
        stop = min(start + _CHUNK, n_poses)
        part = slice(start, stop)
        q_c, L_m_c, work_c, nonzero_c = (buffer[: stop - start] for buffer in (q, L_m, work, nonzero))
        x_c, z_c, beta_c, L_d_c = (value if np.ndim(value) == 0 else value[part] for value in (x_M, z_M, beta, L_d))
        if np.ndim(L_d_c) == 0:
            np.add(z_c, L_d_c * 0.5, out=q_c)  # w = z_M + L_d/2 (halving is exact)
        else:
            np.multiply(L_d_c, 0.5, out=q_c)
            np.add(z_c, q_c, out=q_c)
        np.abs(q_c, out=q_c)
        np.divide(q_c, x_c, out=q_c)  # q = |w| / x_M = tan(theta/2)
        largest_q = max(largest_q, q_c.max())
        _arc_length(x_c, q_c, out=L_m_c, work=work_c, nonzero=nonzero_c)  # Eq 17; Eq 19
        np.multiply(beta_c, half_k, out=work_c)  # Eq 20, halved
        np.add(L_m_c, work_c, out=flat_a[part])  # Eq 21
        np.subtract(L_m_c, work_c, out=flat_b[part])  # Eq 22
        shortest = min(shortest, flat_a[part].min(), flat_b[part].min())
    if largest_q >= 1.0:
        # Necessary, not sufficient, for |w| > x_M (q = 1 is the quarter circle, allowed):
        # backbone_arc makes the exact check and raises with the first pose out of reach.
        backbone_arc(_shaped(x_M, shape), _shaped(z_M, shape), _shaped(L_d, shape))
    if shortest <= 0.0:
        _check_panel_lengths(L_a, L_b, np.broadcast_to(_shaped(beta, shape), shape), k)
    return _out(L_a), _out(L_b)


def _flat_or_scalar(value, shape):
    """A float for a single value, else the values broadcast to ``shape``, flattened (a view when possible)."""
    if value.size == 1:
        return float(value.reshape(-1)[0])
    return np.broadcast_to(value, shape).reshape(-1)


def _shaped(value, shape):
    """Undo :func:`_flat_or_scalar` (for the error paths only)."""
    return value if np.ndim(value) == 0 else value.reshape(shape)


def _check_panel_lengths(L_a, L_b, beta, k):
    """ValueError naming the first panel length <= 0 (a tip angle too large for the position)."""
    for name, length in (("L_a", L_a), ("L_b", L_b)):
        if np.any(length <= 0):
            where = np.flatnonzero(np.ravel(length <= 0))[0]
            raise ValueError(
                f"{name} = {float(np.ravel(length)[where]):.6g} mm <= 0 for beta = "
                f"{float(np.ravel(beta)[where])!r} rad with k = {k!r}: the tip angle is too large for this position"
            )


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
    L_a, L_b = _positive("L_a", L_a), _positive("L_b", L_b)
    ik_a, ik_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    return _out(100 * (ik_a - L_a) / L_a), _out(100 * (ik_b - L_b) / L_b)
