"""Contact: whether a solved shape crosses itself, the other panel or the platform (the model has none).

The equilibrium model of :mod:`.solver` has no contact, so a solution whose panels cross
themselves, each other or the platform segment AB is not a physical pose. Each panel is
sampled as a polyline (:func:`polylines`) and a crossing is a proper intersection of two
segments. Cheap exact tests decide most poses (turning, separating axes, graphs over a
common direction, the platform line); the segment test, hierarchical, runs on the rest
(:func:`contact_flags`). tests/equilibrium/test_contact.py compares the classes with a
plain test of every pair of segments.

Public: :func:`contact` (physical units, the arrays of a ForwardResult), :data:`CONTACT_POINTS`.
Internal API (for :mod:`.forward`): :func:`contact_flags`, :func:`polylines`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .collocation import chebyshev_grid
from .solver import BASE_Z
from .stability import physical_state

__all__ = ["contact", "contact_flags", "polylines", "CONTACT_POINTS"]

#: Samples per panel's elastic part for the contact test (clamps added as straight segments).
CONTACT_POINTS = 129


@lru_cache(maxsize=16)
def _sampling(n_nodes, n_points):
    """Interpolation and cumulative-integral matrices at ``n_points`` uniform points (transposed, for phi @ M)."""
    grid = chebyshev_grid(n_nodes)
    sigma = np.linspace(0.0, 1.0, n_points)
    interpolation = np.ascontiguousarray(grid.interpolation(sigma).T)
    cumulative = np.ascontiguousarray(grid.cumulative(sigma).T)
    for a in (interpolation, cumulative):
        a.setflags(write=False)
    return interpolation, cumulative


def polylines(phi, lam, clamps, grid, n_points=CONTACT_POINTS):
    """Panel curves (M, 2, n_points + 2, 2) in units of L_d: the base clamp, the elastic part, the platform clamp.

    ``clamps`` (M, 2) = (c_0, c_1) / L_d. Point 0 is the roller (0, z_p), point 1 the start
    of the elastic part (c_0, z_p), points 1 .. n_points the elastic part sampled uniformly
    in arc length (exact integrals of the interpolant), the last point the panel's end on
    the platform, c_1 along the end tangent (cos beta, -sin beta). A zero clamp repeats a point.
    """
    cumulative = _sampling(grid.n_nodes, n_points)[1]
    M = phi.shape[0]
    out = np.empty((M, 2, n_points + 2, 2))
    base, tip = clamps[:, 0, None, None], clamps[:, 1, None, None]
    out[:, :, 1:-1, 0] = lam[..., None] * (np.cos(phi) @ cumulative) + base
    out[:, :, 1:-1, 1] = lam[..., None] * (np.sin(phi) @ cumulative) + BASE_Z[:, None]
    out[:, :, 0, 0] = 0.0
    out[:, :, 0, 1] = BASE_Z
    end = -phi[:, 0, -1]                                                 # beta
    out[:, :, -1, 0] = out[:, :, -2, 0] + tip[..., 0] * np.cos(end)[:, None]
    out[:, :, -1, 1] = out[:, :, -2, 1] - tip[..., 0] * np.sin(end)[:, None]
    return out


def _cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _polylines_cross(p, q, same=False, group=8):
    """Whether polyline p (M, I + 1, 2) properly crosses polyline q (M, J + 1, 2), per pose (M,) bool.

    Hierarchical: the segments are grouped in runs of ``group``; only pairs of runs whose
    bounding boxes overlap are tested segment by segment. With ``same`` (p is q: a
    self-crossing) adjacent segments are not tested.
    """
    def runs(points):
        seg0, seg1 = points[:, :-1], points[:, 1:]
        n = seg0.shape[1]
        pad = (-n) % group
        if pad:                                                  # zero-length segments never cross
            seg0 = np.concatenate([seg0, np.repeat(seg1[:, -1:], pad, axis=1)], axis=1)
            seg1 = np.concatenate([seg1, np.repeat(seg1[:, -1:], pad, axis=1)], axis=1)
        shape = (points.shape[0], -1, group, 2)
        seg0, seg1 = seg0.reshape(shape), seg1.reshape(shape)
        return seg0, seg1, np.minimum(seg0, seg1).min(axis=2), np.maximum(seg0, seg1).max(axis=2)

    p0, p1, plo, phi_ = runs(p)
    q0, q1, qlo, qhi = (p0, p1, plo, phi_) if same else runs(q)
    overlap = ((plo[:, :, None] <= qhi[:, None, :]) & (qlo[:, None, :] <= phi_[:, :, None])).all(axis=-1)
    if same:
        overlap &= np.triu(np.ones(overlap.shape[1:], bool))    # each pair of runs once
    m, gi, gj = np.nonzero(overlap)
    out = np.zeros(p.shape[0], bool)
    if m.size == 0:
        return out
    a0, a1, b0, b1 = p0[m, gi], p1[m, gi], q0[m, gj], q1[m, gj]  # (K, group, 2)
    dp = (a1 - a0)[:, :, None]
    dq = (b1 - b0)[:, None, :]
    o1 = _cross2(dp, b0[:, None] - a0[:, :, None])
    o2 = _cross2(dp, b1[:, None] - a0[:, :, None])
    o3 = _cross2(dq, a0[:, :, None] - b0[:, None])
    o4 = _cross2(dq, a1[:, :, None] - b0[:, None])
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)                          # (K, group, group)
    if same:
        i = gi[:, None, None] * group + np.arange(group)[None, :, None]
        j = gj[:, None, None] * group + np.arange(group)[None, None, :]
        hit &= np.abs(i - j) > 1
    out[np.unique(m[hit.any(axis=(1, 2))])] = True
    return out


_AXES = np.stack([np.cos(np.pi * np.arange(8) / 8), np.sin(np.pi * np.arange(8) / 8)])   # (2, 8)


def _separated(a, b):
    """Separating-axis test on 8 fixed directions, (M,) bool: True proves that point sets a and b are apart."""
    pa = a @ _AXES                                                # (M, I, 8)
    pb = b @ _AXES
    return ((pa.max(axis=1) < pb.min(axis=1)) | (pb.max(axis=1) < pa.min(axis=1))).any(axis=1)


def _graphs_apart(A_pts, B_pts, lo, hi, margin=0.05):
    """Exact no-crossing test for two polylines that are graphs over a common direction.

    If the tangent angles of both panels lie in an interval [lo, hi] shorter than
    pi - margin, both curves are strictly monotone along its mid direction u; they cross iff
    the difference of their heights (along the normal) changes sign on the common range,
    which for polylines is decided at the vertices of both. Returns (decided, crossing),
    (M,) bool each; undecided poses need the segment test.
    """
    decided = (hi - lo) < np.pi - margin
    crossing = np.zeros(A_pts.shape[0], bool)
    rows = np.flatnonzero(decided)
    if rows.size == 0:
        return decided, crossing
    alpha = 0.5 * (lo[rows] + hi[rows])
    u = np.stack([np.cos(alpha), np.sin(alpha)], axis=-1)[:, None, :]
    v = np.stack([-np.sin(alpha), np.cos(alpha)], axis=-1)[:, None, :]
    a, b = A_pts[rows], B_pts[rows]
    au, av = (a * u).sum(-1), (a * v).sum(-1)
    bu, bv = (b * u).sum(-1), (b * v).sum(-1)
    start = np.maximum(au[:, 0], bu[:, 0])[:, None]
    stop = np.minimum(au[:, -1], bu[:, -1])[:, None]
    hA = _interp_rows(au, av, bu)
    hB = _interp_rows(bu, bv, au)
    d1 = np.where((bu >= start) & (bu <= stop), hA - bv, np.nan)
    d2 = np.where((au >= start) & (au <= stop), av - hB, np.nan)
    d = np.concatenate([d1, d2], axis=1)
    with np.errstate(invalid="ignore"):
        crossing[rows] = (d > 0).any(axis=1) & (d < 0).any(axis=1)
    return decided, crossing


def _interp_rows(xs, ys, q):
    """Linear interpolation per row: xs (M, N) non-decreasing, ys (M, N), queries q (M, K).

    The queries are clipped to each row's range."""
    M, N = xs.shape
    lo, hi = xs[:, :1], xs[:, -1:]
    span = float(np.max(hi - lo)) + 1.0
    shift = (np.arange(M)[:, None] * 2.0 * span) - lo
    flat = (xs + shift).ravel()
    qq = np.clip(q, lo, hi) + shift
    j = np.searchsorted(flat, qq.ravel()).reshape(q.shape)
    base = (np.arange(M) * N)[:, None]
    j = np.clip(j, base + 1, base + N - 1)
    x0, x1 = flat[j - 1], flat[j]
    y0, y1 = ys.ravel()[j - 1], ys.ravel()[j]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(x1 > x0, (qq - x0) / (x1 - x0), 0.0)
    return y0 + t * (y1 - y0)


def _behind_platform(pts, tolerance=1e-9):
    """Both panels strictly behind the platform line AB but for their last two points, (M,) bool.

    The platform's outward normal is the panels' common end tangent e = (cos beta, -sin beta);
    if every other point p of both panels has (p - A) . e < 0, no panel meets the line AB.
    The last point is the panel's end on AB; the one before it is the end of the elastic
    part, c_1 behind AB (or the end itself, without a platform clamp).
    """
    tipA, tipB = pts[:, 0, -1], pts[:, 1, -1]
    d = tipA - tipB
    e = np.stack([d[:, 1], -d[:, 0]], axis=-1)                   # |A - B| (cos beta, -sin beta)
    reach = pts[:, :, :-2] @ e[:, None, :, None]                  # (M, 2, K, 1)
    reach = reach[..., 0] - (tipA * e).sum(axis=1)[:, None, None]
    return (reach < -tolerance * (e * e).sum(axis=1)[:, None, None]).all(axis=(1, 2))


def contact_flags(phi, lam, clamps, grid, n_points=CONTACT_POINTS, chunk=256):
    """Crossings of solved shapes, in the forward model's internal variables: see :func:`contact`.

    ``phi`` (M, 2, n), ``lam`` (M, 2) elastic lengths and ``clamps`` (M, 2) = (c_0, c_1),
    units of L_d. Returns (self, panels, platform) as (M,) bool arrays and the number of
    segment tests (pose x class) that ran.
    """
    M = phi.shape[0]
    if M > chunk:
        parts = [contact_flags(phi[i:i + chunk], lam[i:i + chunk], clamps[i:i + chunk], grid, n_points, chunk)
                 for i in range(0, M, chunk)]
        return tuple(np.concatenate([part[k] for part in parts]) for k in range(3)) + (sum(p[3] for p in parts),)
    finite = np.isfinite(phi).all(axis=(1, 2)) & np.isfinite(lam).all(axis=1)
    if not finite.all():
        phi = np.where(finite[:, None, None], phi, 0.0)
        lam = np.where(finite[:, None], lam, 1.0)
    pts = polylines(phi, lam, clamps, grid, n_points)
    A_pts, B_pts = pts[:, 0], pts[:, 1]
    samples = phi @ _sampling(grid.n_nodes, n_points)[0]             # (M, 2, n_points)
    lo = np.minimum(samples.min(axis=-1), phi.min(axis=-1))          # (M, 2): the tangents' range
    hi = np.maximum(samples.max(axis=-1), phi.max(axis=-1))
    selfc, panels, platform = (np.zeros(M, bool) for _ in range(3))
    full = 0

    def segment_test(rows, p, q, same, target):
        nonlocal full
        full += rows.size
        for begin in range(0, rows.size, chunk):
            r = rows[begin:begin + chunk]
            target[r] |= _polylines_cross(p[r], q[r], same=same)

    # A panel whose tangents lie in an open half-plane (turning < pi) is injective.
    for panel in range(2):
        rows = np.flatnonzero(hi[:, panel] - lo[:, panel] >= np.pi)
        if rows.size:
            segment_test(rows, pts[:, panel], pts[:, panel], True, selfc)
    rows = np.flatnonzero(~_separated(A_pts, B_pts))
    if rows.size:
        decided, crossing = _graphs_apart(A_pts[rows], B_pts[rows], lo[rows].min(axis=1), hi[rows].max(axis=1))
        panels[rows] |= decided & crossing
        segment_test(rows[~decided], A_pts, B_pts, False, panels)
    rows = np.flatnonzero(~_behind_platform(pts))
    if rows.size:
        seg = np.stack([A_pts[:, -1], B_pts[:, -1]], axis=1)        # the platform AB, (M, 2, 2)
        for panel in range(2):
            body = pts[:, panel, :-1]                                # without the end segment (it ends on AB)
            near = rows[~_separated(body[rows], seg[rows])]
            if near.size:
                segment_test(near, body, seg, False, platform)
    return selfc & finite, panels & finite, platform & finite, full


def contact(phi_nodes, L_a, L_b, *, L_d, geometry=None, n_points=CONTACT_POINTS):
    """Crossings of solved shapes (the model has no contact, so a crossing is not physical).

    Classes, each (...) bool, True where the shapes cross:

    - ``self``: a panel crosses itself;
    - ``panels``: panel A crosses panel B;
    - ``platform``: a panel crosses the platform segment AB other than at its own end.

    Each panel is a polyline: its base clamp, its elastic part sampled at ``n_points``
    points uniform in arc length (exact integrals of the interpolant) and its platform
    clamp. A crossing is a proper intersection of two segments (end points strictly on
    both sides), adjacent segments of a panel excluded; sampling can miss a crossing
    shallower than the chord error ~ (l / n_points)^2 curvature / 8.

    Cheap exact tests decide most poses in O(n_points); the segment test (hierarchical:
    runs of 8 segments, only pairs whose boxes overlap) runs only on the rest:

    - self: a panel whose tangents span less than pi (max phi - min phi) is injective;
    - panels: a separating-axis test on 8 directions; then, if the tangents of both panels
      span less than pi - 0.05, both are graphs over the mid direction and cross iff
      their height difference changes sign (decided at the vertices);
    - platform: every point strictly behind the platform line (its outward normal is the
      common end tangent (cos beta, -sin beta)); else a separating-axis test against AB.

    Parameters
    ----------
    phi_nodes : array_like, shape (..., 2, n_nodes)
        ``ForwardResult.phi_nodes``.
    L_a, L_b : float or array_like
        The panel lengths solved for, mm (clamps included).
    L_d : float
        mm, as for :func:`flexpanel.forward_kinematics`.
    geometry : Geometry, optional
        The geometry solved for (:class:`flexpanel.Geometry`, single numbers).
    n_points : int
        Samples per panel's elastic part.

    Returns
    -------
    dict with ``self``, ``panels``, ``platform`` and ``any``, (...) bool each,
    ``segment_tests`` (int): how many segment tests (pose x class) ran, and ``polylines``
    (..., 2 panels, n_points + 2, 2 = (x, z)), mm: the panels as sampled (point 0 the
    roller, point 1 the start of the elastic part, the last point the panel's end on the
    platform, A or B; a zero clamp repeats a point).
    """
    shape, phi, lam, _, clamps, _, grid = physical_state(phi_nodes, L_a, L_b, L_d, geometry)
    selfc, panels, platform, full = contact_flags(phi, lam, clamps, grid, n_points)
    out = {"self": selfc, "panels": panels, "platform": platform, "any": selfc | panels | platform}
    out = {key: (value.reshape(shape)[()] if not shape else value.reshape(shape)) for key, value in out.items()}
    out["segment_tests"] = full
    out["polylines"] = (L_d * polylines(phi, lam, clamps, grid, n_points)).reshape(shape + (2, n_points + 2, 2))
    return out
