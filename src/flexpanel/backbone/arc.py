"""The virtual middle backbone as a circular arc (Section 4, Eqs 12-18).

The paper's quasi-rigid model replaces the two panels by one virtual backbone
midway between them: a circular arc that starts at M'(0, -L_d/2), tangent to the
X axis, and ends at the platform midpoint M(x_M, z_M).

Sign convention (used by every function here): the end angle ``theta`` is
positive when the arc bends toward -Z, which is the case of Table 1 (L_a > L_b,
z_M < -L_d/2, beta > 0). Bending toward +Z (L_a < L_b) is the mirror image: the
same arc length, ``theta`` negative.

The paper's Eqs 12-16 are written with a centre offset ``z_o`` whose sign
changes between equations; here ``z_o`` is always the Z coordinate of the centre
(Eq 13 as printed), and the radius is r = |z_o + L_d/2| (Eq 14 with its sign
corrected). Notebook 02 shows which combination of the printed forms reproduces
Tables 2-6.

Rather than Eqs 13-17, which divide by 2 z_M + L_d and are 0/0 at the straight
pose, the arc is computed from the chord: with w = z_M + L_d/2 and chord
c = hypot(x_M, w), the tangent-chord angle is theta/2, so

    theta = 2 atan2(-w, x_M),  L_m = c (theta/2) / sin(theta/2).

With q = |w| / x_M, tan(theta/2) = q and sin(theta/2) = q / sqrt(1 + q^2), so that

    L_m = x_M (1 + q^2) atan(q) / q,

which is exact at theta = 0 (q = 0: L_m = x_M), loses no accuracy near it (atan(q)/q
is computed to full relative precision however small q is), never overflows, and
costs one arctangent: the inverse kinematics' batches and single calls
(:mod:`flexpanel.backbone.ik`) use the same formula, :func:`arc_length`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import broadcast, finite_result, positive_array, real_array, refuse_where, unwrap

__all__ = [
    "arc_length",
    "half_angle_tangent",
    "arc_length_from_tangent",
    "BackboneArc",
    "backbone_arc",
    "backbone_length_eq18",
    "arc_pose",
    "constant_curvature_pose",
    "platform_points",
]


def arc_length(x_M, z_M, L_d):
    """Backbone length L_m of the arc from M'(0, -L_d/2) to M(x_M, z_M): Eqs 13-17 in chord form (= Eq 18).

    With q = |z_M + L_d/2| / x_M = tan(theta/2) (the tangent-chord angle is theta/2),

        L_m = x_M (1 + q^2) atan(q) / q,

    which is x_M at the straight pose (q = 0, atan(q)/q taken as exactly 1) and
    accurate to rounding for any q > 0, however small. No input checks: the callers
    (:func:`backbone_arc`, :func:`flexpanel.inverse_kinematics`) make them; arrays of
    any broadcastable shapes.

    >>> print(f"{arc_length(174.06, -120.79, 210.0):.2f}")
    175.01
    """
    return arc_length_from_tangent(x_M, half_angle_tangent(x_M, z_M, L_d))


def half_angle_tangent(x_M, z_M, L_d):
    """q = |z_M + L_d/2| / x_M = tan(|theta|/2): Eq 16 in chord form (the chord M'M is at theta/2 below X)."""
    return np.abs(z_M + L_d / 2) / x_M


def arc_length_from_tangent(x_M, q):
    """L_m = x_M (1 + q^2) atan(q)/q (Eq 17, L_m = r theta, in chord form), atan(q)/q = 1 at q = 0 exactly."""
    with np.errstate(invalid="ignore", divide="ignore"):
        half_angle_ratio = np.arctan(q) / q  # (theta/2) / tan(theta/2); 0/0 only at the straight pose
    if np.size(q) and np.min(q) == 0:
        half_angle_ratio = np.where(q == 0, 1.0, half_angle_ratio)
    return x_M * (1 + q * q) * half_angle_ratio


@dataclass(frozen=True)
class BackboneArc:
    """The virtual backbone arc of one or more poses (arrays of a common shape, mm and rad).

    Attributes
    ----------
    z_o : Z coordinate of the arc centre (Eq 13); the centre is (0, z_o).
        ``-inf`` at the straight pose (the limit from the Table 1 side).
    r : radius (Eq 14, sign corrected), ``inf`` at the straight pose.
    theta : signed end angle (Eq 16), positive when bending toward -Z; always finite.
    L_m : arc length (Eq 17); always finite, ``x_M`` at the straight pose.
    curvature : signed curvature theta / L_m = 1/r (1/mm); always finite, 0 when straight.
    """

    z_o: np.ndarray
    r: np.ndarray
    theta: np.ndarray
    L_m: np.ndarray
    curvature: np.ndarray


def backbone_arc(x_M, z_M, L_d):
    """The circular virtual backbone from M'(0, -L_d/2) to M(x_M, z_M) (Eqs 12-17).

    Parameters
    ----------
    x_M, z_M : float or array_like
        Platform midpoint (mm), Eq 9. Broadcast together.
    L_d : float or array_like
        Panel separation (mm), > 0.

    Returns
    -------
    BackboneArc
        ``z_o``, ``r``, ``theta``, ``L_m`` and ``curvature``, broadcast to a common
        shape (numpy scalars for scalar input).

    Raises
    ------
    ValueError
        Naming the input: a non-finite value, x_M <= 0, L_d <= 0, or a point that
        no arc tangent to X at M' reaches with |theta| <= pi/2 (Eq 15's range),
        i.e. |z_M + L_d/2| > x_M, or an arc so nearly straight that its radius
        overflows (only the exactly straight arc has r = inf, z_o = -inf).

    Notes
    -----
    Eq 12 as printed places the centre at (0, -z_o), Eq 13 at (0, z_o); Eqs 15-16
    need the latter. Eq 14 as printed, r = -(z_o - L_d/2), is r + L_d for a
    centre at z_o < -L_d/2; the radius is r = -(z_o + L_d/2) there. The chord form
    used here (module docstring) agrees with the corrected Eqs 13-17 and with
    :func:`backbone_length_eq18`, and has no singularity at the straight pose.

    Examples
    --------
    Table 1, L_a = 200 mm, L_b = 150 mm (Table 2 prints L_m = 0.1750 m):

    >>> arc = backbone_arc(174.06, -120.79, 210.0)
    >>> print(f"z_o = {arc.z_o:.2f}, r = {arc.r:.2f}, theta = {np.degrees(arc.theta):.2f} deg, L_m = {arc.L_m:.2f}")
    z_o = -1072.26, r = 967.26, theta = 10.37 deg, L_m = 175.01

    The straight pose and the mirror case:

    >>> print(f"{backbone_arc(180.0, -105.0, 210.0).L_m:.6f}")
    180.000000
    >>> up = backbone_arc(174.06, -210.0 + 120.79, 210.0)
    >>> print(f"{up.L_m:.2f}, {np.degrees(up.theta):.2f} deg")
    175.01, -10.37 deg
    """
    x_M = positive_array("x_M", x_M, "mm")
    z_M = real_array("z_M", z_M)
    L_d = positive_array("L_d", L_d, "mm")
    x_M, z_M, L_d = broadcast(x_M=x_M, z_M=z_M, L_d=L_d)

    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        offset = finite_result("z_M + L_d/2", z_M + L_d / 2, z_M=z_M, L_d=L_d)  # w: M's height above M'
        if np.any(np.abs(offset) > x_M):
            bad = np.flatnonzero(np.ravel(np.abs(offset) > x_M))[0]
            raise ValueError(
                f"z_M = {float(np.ravel(z_M)[bad])!r} with x_M = {float(np.ravel(x_M)[bad])!r}, "
                f"L_d = {float(np.ravel(L_d)[bad])!r}: "
                "the arc from M' would turn by more than pi/2 (|z_M + L_d/2| > x_M), outside Eq 15's range"
            )
        # The tangent-chord angle is half the arc's turning angle; "+ 0.0" turns -0.0 into 0.0.
        theta = 2.0 * np.arctan2(-offset, x_M) + 0.0
        L_m = finite_result("L_m", arc_length(x_M, z_M, L_d), x_M=x_M, z_M=z_M, L_d=L_d)  # Eq 17, chord form
        curvature = theta / L_m
        refuse_where("the curvature theta / L_m underflows to 0", (curvature == 0) & (theta != 0), x_M=x_M, z_M=z_M,
                     L_d=L_d)
        straight = curvature == 0
        safe = np.where(straight, 1.0, curvature)  # never divide by zero, so never warn
        r = np.where(straight, np.inf, 1.0 / np.abs(safe))  # Eq 14, sign corrected
        # Eq 13: the centre lies on the side the arc bends to; at infinity when straight.
        z_o = np.where(straight, -np.inf, -L_d / 2 - 1.0 / safe)
        refuse_where("the radius 1 / curvature of a bent arc overflows", ~straight & ~np.isfinite(r + z_o),
                     x_M=x_M, z_M=z_M, L_d=L_d)
    return BackboneArc(z_o=unwrap(z_o), r=unwrap(r), theta=unwrap(theta), L_m=unwrap(L_m), curvature=unwrap(curvature))


def backbone_length_eq18(x_M, z_M, L_d):
    """The backbone length L_m by the paper's single closed form, Eq 18, sign-corrected.

    As printed, Eq 18 reads (L_d/2 - z_o) * arctan((2 x_M z_M + L_d) / (...)) with z_o
    of Eq 13. The arctan numerator is x_M (2 z_M + L_d) (the printed one is not even
    dimensionally consistent), and the factor L_d/2 - z_o is Eq 14 as printed, which
    is r + L_d; the radius is -(z_o + L_d/2). With both corrections

        L_m = -(x_M^2 + (z_M + L_d/2)^2) / (2 z_M + L_d)
              * arctan(x_M (2 z_M + L_d) / ((z_M + L_d/2)^2 - x_M^2)),

    which holds for both bending directions (the two factors change sign together)
    while |theta| < pi/2. It is 0/0 at the straight pose; use :func:`backbone_arc`.

    Parameters
    ----------
    x_M, z_M, L_d : float or array_like
        Platform midpoint and panel separation (mm).

    Returns
    -------
    L_m : float or ndarray (mm)

    Raises
    ------
    ValueError
        For a non-finite value, x_M <= 0, L_d <= 0, the straight pose
        z_M = -L_d/2 (0/0), or |z_M + L_d/2| >= x_M (theta >= pi/2, where the
        arctan's principal branch no longer gives theta).

    Examples
    --------
    >>> print(f"{backbone_length_eq18(174.06, -120.79, 210.0):.2f}")
    175.01
    """
    x_M = positive_array("x_M", x_M, "mm")
    z_M = real_array("z_M", z_M)
    L_d = positive_array("L_d", L_d, "mm")
    x_M, z_M, L_d = broadcast(x_M=x_M, z_M=z_M, L_d=L_d)
    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        twice_offset = 2 * z_M + L_d
        if np.any(twice_offset == 0):
            raise ValueError(f"z_M = -L_d/2 = {float(np.ravel(z_M)[np.ravel(twice_offset == 0)][0])!r}: Eq 18 is 0/0 there")
        if np.any(np.abs(twice_offset) >= 2 * x_M):
            raise ValueError("|z_M + L_d/2| >= x_M: theta >= pi/2, outside Eq 18's arctan branch")
        radius_signed = -(x_M**2 + (z_M + L_d / 2) ** 2) / twice_offset
        theta_signed = np.arctan(x_M * twice_offset / ((z_M + L_d / 2) ** 2 - x_M**2))
        finite_result("Eq 18's L_m", radius_signed * theta_signed, x_M=x_M, z_M=z_M, L_d=L_d)
    return unwrap(radius_signed * theta_signed)


def arc_pose(L_m, theta, L_d):
    """End point of the backbone arc of length L_m and end angle theta from M'(0, -L_d/2).

    The inverse of :func:`backbone_arc`: the arc starts at M' tangent to X and turns
    by ``theta`` (positive toward -Z), so x_M = L_m sin(theta)/theta and
    z_M = -L_d/2 - L_m (1 - cos theta)/theta, both evaluated in a form that is
    exact at theta = 0.

    Parameters
    ----------
    L_m : float or array_like
        Arc length (mm), > 0.
    theta : float or array_like
        Signed end angle (rad), |theta| < pi (so that x_M > 0); backbone_arc
        inverts it for |theta| <= pi/2.
    L_d : float or array_like
        Panel separation (mm), > 0.

    Returns
    -------
    x_M, z_M : float or ndarray (mm)

    Raises
    ------
    ValueError
        Naming the input: non-finite values, L_m <= 0, L_d <= 0, |theta| >= pi.

    Examples
    --------
    >>> x_M, z_M = arc_pose(175.0, np.radians(10.0), 210.0)
    >>> print(f"{x_M:.3f}, {z_M:.3f}")
    174.113, -120.233
    >>> arc = backbone_arc(x_M, z_M, 210.0)
    >>> print(f"{arc.L_m:.9f}, {np.degrees(arc.theta):.9f}")
    175.000000000, 10.000000000
    """
    L_m = positive_array("L_m", L_m, "mm")
    theta = real_array("theta", theta)
    L_d = positive_array("L_d", L_d, "mm")
    if np.any(np.abs(theta) >= np.pi):
        raise ValueError(f"theta must satisfy |theta| < pi; got theta = {float(np.ravel(theta)[np.ravel(np.abs(theta) >= np.pi)][0])!r}")
    L_m, theta, L_d = broadcast(L_m=L_m, theta=theta, L_d=L_d)
    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        half = theta / 2
        chord_ratio = np.sinc(half / np.pi)  # sin(theta/2)/(theta/2) = chord / L_m
        x_M = L_m * chord_ratio * np.cos(half)
        # 1 - cos(theta) = 2 sin^2(theta/2): no cancellation for small theta.
        z_M = -L_d / 2 - L_m * chord_ratio * np.sin(half)
    for name, value in (("x_M", x_M), ("z_M", z_M)):
        finite_result(name, value, L_m=L_m, theta=theta, L_d=L_d)
    return unwrap(x_M), unwrap(z_M)


def constant_curvature_pose(L_a, L_b, *, L_d):
    """Platform pose of the constant-curvature model: two concentric arcs L_d apart.

    The panels are taken as concentric circular arcs of lengths L_a (top, starting
    at Z = 0) and L_b (bottom, at Z = -L_d), both tangent to X at the base. Then the
    backbone midway between them has length (L_a + L_b)/2 (Eq 19 holds exactly),
    the common turning angle is theta = (L_a - L_b)/L_d (Eq 20 with k = L_d), and
    the platform, normal to the arcs' ends, has tip angle beta = theta.

    Parameters
    ----------
    L_a, L_b : float or array_like
        Panel lengths (mm), > 0; L_a < L_b bends toward +Z (mirror case).
    L_d : float or array_like, keyword-only
        Panel separation (mm), > 0.

    Returns
    -------
    x_M, z_M, beta : float or ndarray
        Platform midpoint (mm) and tip angle (rad).

    Raises
    ------
    ValueError
        Naming the input: non-finite values, a non-positive length, or
        |L_a - L_b| / L_d >= pi.

    Examples
    --------
    >>> x_M, z_M, beta = constant_curvature_pose(200.0, 150.0, L_d=210.0)
    >>> print(f"{x_M:.2f}, {z_M:.2f}, {np.degrees(beta):.2f} deg")
    173.35, -125.74, 13.64 deg
    >>> x_M, z_M, beta = constant_curvature_pose(150.0, 200.0, L_d=210.0)
    >>> print(f"{x_M:.2f}, {z_M:.2f}, {np.degrees(beta):.2f} deg")
    173.35, -84.26, -13.64 deg
    """
    L_a = positive_array("L_a", L_a, "mm")
    L_b = positive_array("L_b", L_b, "mm")
    L_d = positive_array("L_d", L_d, "mm")
    with np.errstate(all="ignore"):  # an overflow shows as |theta| = inf, refused below
        theta = (L_a - L_b) / L_d
    if np.any(~(np.abs(theta) < np.pi)):
        raise ValueError(
            f"|L_a - L_b| / L_d must be < pi; got (L_a - L_b)/L_d = {float(np.ravel(theta)[np.ravel(~(np.abs(theta) < np.pi))][0])!r}"
        )
    x_M, z_M = arc_pose((L_a + L_b) / 2, theta, L_d)
    return x_M, z_M, unwrap(np.broadcast_to(theta, np.shape(x_M)).copy())


def platform_points(x_M, z_M, beta, L_d):
    """End points A (top panel) and B (bottom panel) of the platform, from its pose.

    Inverts Eqs 9-10: A and B lie L_d/2 either side of M along the platform, whose
    direction from B to A is (sin beta, cos beta) (beta = 0: A straight above B).

    Parameters
    ----------
    x_M, z_M : float or array_like
        Platform midpoint (mm).
    beta : float or array_like
        Tip angle (rad).
    L_d : float
        Platform width |AB| = panel separation (mm), > 0.

    Returns
    -------
    (x_A, z_A), (x_B, z_B) : tuples of float or ndarray (mm)

    Examples
    --------
    >>> (x_A, z_A), (x_B, z_B) = platform_points(200.0, -105.0, 0.0, 210.0)
    >>> print(f"A = ({x_A:.1f}, {z_A:.1f}), B = ({x_B:.1f}, {z_B:.1f})")
    A = (200.0, 0.0), B = (200.0, -210.0)
    """
    x_M, z_M, beta = real_array("x_M", x_M), real_array("z_M", z_M), real_array("beta", beta)
    half = positive_array("L_d", L_d, "mm") / 2
    with np.errstate(all="ignore"):  # an overflow of huge inputs is refused by name, below
        dx, dz = half * np.sin(beta), half * np.cos(beta)
        points = (x_M + dx, z_M + dz, x_M - dx, z_M - dz)
    for name, value in zip(("x_A", "z_A", "x_B", "z_B"), points):
        finite_result(name, value, x_M=x_M, z_M=z_M, beta=beta, L_d=L_d)
    return (unwrap(points[0]), unwrap(points[1])), (unwrap(points[2]), unwrap(points[3]))
