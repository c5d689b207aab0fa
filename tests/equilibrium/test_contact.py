"""Contact: shapes that cross themselves, each other or the platform are no success; the fast tests are exact.

Cases from the research on the forward model's reliability (L_d = 210 mm, 21 nodes). The
cheap exact tests of :func:`flexpanel.equilibrium.contact.contact_flags` are compared with
the plain test of every pair of segments (:func:`references.segments_cross`).
"""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics
from flexpanel.equilibrium import contact
from flexpanel.equilibrium.collocation import chebyshev_grid
from references import segments_cross

L_D = PAPER_L_D


def test_self_contact_on_the_primary_branch():
    """The longer panel's loop closes into a figure-8 at L_long ~ 1050 mm for L_short = 20 mm."""
    r = forward_kinematics([1000.0, 4000.0], [20.0, 20.0], L_d=L_D)
    np.testing.assert_array_equal(r.self_contact, [False, True])
    np.testing.assert_array_equal(r.status, [0, 5])
    assert r.converged.all() and r.stable.all() and np.isfinite(r.x_M).all()      # stable, kept, not physical
    assert not r.panel_contact.any() and not r.platform_contact.any()
    assert "1 self-contact" in r.message


@pytest.mark.parametrize("L_a, L_b, flags", [
    (1290.0, 320.0, (False, True, False)),
    (1420.0, 465.0, (False, True, False)),
    (1175.0, 195.0, (False, False, True)),
    (1200.0, 210.0, (False, True, True)),
    (705.0, 25.0, (True, False, True)),
])
def test_contact_classes_on_cold_solutions(L_a, L_b, flags):
    r = forward_kinematics(L_a, L_b, L_d=L_D, branch="nearest")
    assert (bool(r.self_contact), bool(r.panel_contact), bool(r.platform_contact)) == flags
    assert r.status == (5 if flags[0] else 6 if flags[1] else 7) and not r.success


def test_contact_fast_paths_agree_with_the_plain_segment_test():
    """The cheap exact tests decide most poses; on the others and on all, the plain O(n^2) test of
    every pair of segments gives the same classes (with clamps and another platform width too)."""
    rng = np.random.default_rng(5)
    a = np.r_[rng.uniform(300, 2500, 120), 1290.0, 1200.0, 1175.0, 705.0, 1420.0, 2025.0, 1140.0]
    b = np.r_[rng.uniform(20, 500, 120), 320.0, 210.0, 195.0, 25.0, 465.0, 185.0, 130.0]
    totals = np.zeros(3, int)
    for geometry in (Geometry(), Geometry(base_clamp=15.0, platform_clamp=25.0, platform_width=160.0)):
        clamps = geometry.base_clamp + geometry.platform_clamp
        cold = forward_kinematics(a + clamps, b + clamps, L_d=L_D, branch="nearest", geometry=geometry)
        primary = forward_kinematics(a + clamps, b + clamps, L_d=L_D, geometry=geometry)
        phi = np.concatenate([cold.phi_nodes[cold.converged], primary.phi_nodes[primary.converged]])
        la = np.concatenate([(a + clamps)[cold.converged], (a + clamps)[primary.converged]])
        lb = np.concatenate([(b + clamps)[cold.converged], (b + clamps)[primary.converged]])
        c = contact.contact(phi, la, lb, L_d=L_D, geometry=geometry)
        pts = c["polylines"]
        n = pts.shape[2] - 1
        adjacent = np.abs(np.arange(n)[:, None] - np.arange(n)[None, :]) <= 1
        plain_self = np.zeros(len(phi), bool)
        for p in range(2):
            plain_self |= segments_cross(pts[:, p, :-1], pts[:, p, 1:], pts[:, p, :-1], pts[:, p, 1:],
                                                     exclude=adjacent)
        plain_panels = segments_cross(pts[:, 0, :-1], pts[:, 0, 1:], pts[:, 1, :-1], pts[:, 1, 1:])
        seg = np.stack([pts[:, 0, -1], pts[:, 1, -1]], axis=1)
        plain_platform = np.zeros(len(phi), bool)
        for p in range(2):
            plain_platform |= segments_cross(pts[:, p, :-2], pts[:, p, 1:-1], seg[:, :1], seg[:, 1:])
        np.testing.assert_array_equal(c["self"], plain_self)
        np.testing.assert_array_equal(c["panels"], plain_panels)
        np.testing.assert_array_equal(c["platform"], plain_platform)
        totals += [plain_self.sum(), plain_panels.sum(), plain_platform.sum()]
        # the clamps are straight: the polyline's ends are at the rollers and at A, B
        np.testing.assert_allclose(pts[:, 0, 0], [[0.0, 0.0]] * len(phi), atol=1e-12)
    assert (totals > 0).all()


def test_synthetic_shapes():
    grid_nodes = chebyshev_grid(21).nodes
    phi = np.zeros((2, 2, 21))
    phi[0, 0] = -1.6 * 2 * np.pi * grid_nodes                 # more than a full turn: crosses itself
    phi[1, 0] = -0.9 * np.pi * grid_nodes                     # turns less than pi: cannot
    c = contact.contact(phi, 300.0, 200.0, L_d=L_D)
    np.testing.assert_array_equal(c["self"], [True, False])
