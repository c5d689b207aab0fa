"""The equilibrium forward model checked: exact solutions, symmetries, convergence, and Table 1 (notebook 05).

- :func:`cantilever_checks` and :func:`end_moment_checks`: the collocation of one panel
  against Bisshopp and Drucker's elliptic-integral cantilever and the pure-moment arc;
- :func:`symmetry_checks`: the straight pose and the mirror image;
- :func:`convergence_study`: the pose's error against the number of collocation nodes;
- :func:`fk_vs_table1`: the 15 measured poses against the model and the constant-curvature model;
- :func:`residual_what_if`: two simple causes of the remaining error, swept (not fitted).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .._checks import (broadcast, count, nonnegative_array, one_dimensional, positive_array, positive_scalar,
                       real_array)
from ..backbone.arc import constant_curvature_pose
from ..data.tables import checked_poses
from ..equilibrium.elastica import cantilever_tip_load_exact, end_moment_arc, solve_cantilever
from ..equilibrium.forward import DEFAULT_NODES, forward_kinematics

__all__ = ["cantilever_checks", "end_moment_checks", "symmetry_checks", "convergence_study",
           "fk_vs_table1", "fk_summary", "residual_what_if", "curvature_ratios"]


def cantilever_checks(alphas=(0.5, 1.0, 2.0, 5.0), *, length=300.0, n_nodes=DEFAULT_NODES + 12):
    """Collocation against Bisshopp-Drucker: a cantilever under a vertical tip dead load, alpha = P L^2 / EI.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``alpha = PL²/EI``: the exact ``tip slope (deg)``, ``x_tip / L``,
        ``δ / L`` and the collocation's ``tip error (mm)`` (distance of the tips) and
        ``slope error (rad)`` (collocation minus exact).
    """
    alphas = one_dimensional("alphas", np.atleast_1d(positive_array("alphas", alphas)))
    length, n_nodes = positive_scalar("length", length, "mm"), count("n_nodes", n_nodes, 2)
    rows = []
    for alpha in alphas.tolist():
        tip_slope, x_ratio, deflection = cantilever_tip_load_exact(alpha)
        beam = solve_cantilever(length, force=(0.0, -alpha / length**2), n_nodes=n_nodes)
        rows.append({
            "alpha = PL²/EI": alpha, "tip slope (deg)": np.degrees(tip_slope), "x_tip / L": x_ratio,
            "δ / L": deflection,
            "tip error (mm)": float(np.hypot(beam.x_tip - length * x_ratio, -beam.z_tip - length * deflection)),
            "slope error (rad)": float(-beam.tip_angle - tip_slope),
        })
    return pd.DataFrame(rows).set_index("alpha = PL²/EI")


def end_moment_checks(curvatures=(-0.01, 0.002, 0.006), *, length=300.0, n_nodes=DEFAULT_NODES):
    """Largest tip error (mm) of the collocation against the exact arc of a pure end moment, over ``curvatures``."""
    curvatures = one_dimensional("curvatures", np.atleast_1d(real_array("curvatures", curvatures)))
    length, n_nodes = positive_scalar("length", length, "mm"), count("n_nodes", n_nodes, 2)
    errors = []
    for curvature in curvatures.tolist():
        beam = solve_cantilever(length, moment=curvature, n_nodes=n_nodes)
        exact = end_moment_arc(length, curvature)
        errors.append(np.abs(np.array([beam.x_tip, beam.z_tip]) - exact[:2]).max())
    return float(max(errors))


def symmetry_checks(L_a, L_b, *, L_d, straight=(150.0, 250.0, 400.0)):
    """The straight pose (equal lengths) and the mirror image (panels exchanged), as largest errors.

    Returns
    -------
    dict
        ``straight_x`` (x_M - L), ``straight_z`` (z_M + L_d/2), ``straight_beta`` for the
        ``straight`` lengths; ``mirror_x``, ``mirror_z`` (z_M + L_d + mirrored z_M),
        ``mirror_beta`` for the pairs (L_a, L_b) against (L_b, L_a): mm and rad.
    """
    straight = positive_array("straight", straight, "mm")
    L_a, L_b = broadcast(L_a=positive_array("L_a", L_a, "mm"), L_b=positive_array("L_b", L_b, "mm"))
    L_d = positive_scalar("L_d", L_d, "mm")
    flat = forward_kinematics(straight, straight, L_d=L_d)
    forward = forward_kinematics(L_a, L_b, L_d=L_d)
    mirrored = forward_kinematics(L_b, L_a, L_d=L_d)
    return {
        "straight_x": float(np.abs(flat.x_M - straight).max()), "straight_z": float(np.abs(flat.z_M + L_d / 2).max()),
        "straight_beta": float(np.abs(flat.beta).max()),
        "mirror_x": float(np.abs(mirrored.x_M - forward.x_M).max()),
        "mirror_z": float(np.abs(mirrored.z_M + L_d + forward.z_M).max()),
        "mirror_beta": float(np.abs(mirrored.beta + forward.beta).max()),
    }


def convergence_study(L_a, L_b, *, L_d, node_counts=tuple(range(5, 34, 2)), reference_nodes=41, alpha=5.0,
                      length=300.0):
    """Error against the number of collocation nodes per panel.

    Returns
    -------
    pandas.DataFrame
        Per node count: ``pose_error_mm`` (largest midpoint distance over the inputs from
        a ``reference_nodes`` solution) and ``cantilever_error_mm`` (tip of the
        cantilever with load ``alpha`` against Bisshopp-Drucker).
    """
    L_a, L_b = broadcast(L_a=positive_array("L_a", L_a, "mm"), L_b=positive_array("L_b", L_b, "mm"))
    L_d, alpha, length = (positive_scalar(name, value) for name, value in (("L_d", L_d), ("alpha", alpha),
                                                                            ("length", length)))
    node_counts = [count("node_counts", n, 2) for n in np.atleast_1d(np.asarray(node_counts, dtype=object))]
    reference = forward_kinematics(L_a, L_b, L_d=L_d, n_nodes=count("reference_nodes", reference_nodes, 2))
    _, x_ratio, deflection = cantilever_tip_load_exact(alpha)
    rows = []
    for n in node_counts:
        r = forward_kinematics(L_a, L_b, L_d=L_d, n_nodes=int(n))
        beam = solve_cantilever(length, force=(0.0, -alpha / length**2), n_nodes=int(n))
        rows.append({"nodes": int(n),
                     "pose_error_mm": float(np.max(np.hypot(r.x_M - reference.x_M, r.z_M - reference.z_M))),
                     "cantilever_error_mm": float(np.hypot(beam.x_tip - length * x_ratio,
                                                           -beam.z_tip - length * deflection))})
    return pd.DataFrame(rows).set_index("nodes")


def curvature_ratios(forward):
    """Smallest over largest |curvature| along each panel of the model's shapes: 1 for a circular arc.

    The curvature dphi/ds is taken by second-order finite differences of the shape's
    tangent angle at its points (uniform in arc length, both ends included; a clamp is
    straight, so a panel with clamps has a ratio of 0), to about 1e-4 of the largest
    curvature with the default 101 points.

    Parameters
    ----------
    forward : ForwardResult
        :func:`flexpanel.forward_kinematics` with ``shapes``, for a batch of poses.

    Returns
    -------
    (ratio_A, ratio_B) : ndarray, shape (n,)

    Examples
    --------
    >>> r = forward_kinematics(np.array([400.0, 200.0]), np.array([150.0, 150.0]), L_d=210.0, shapes=True)
    >>> for name, ratio in zip("AB", curvature_ratios(r)):
    ...     print(name, " ".join(f"{value:.3f}" for value in ratio))
    A 0.165 0.935
    B 0.874 0.964
    """
    ratios = []
    for shape in (forward.shape_A, forward.shape_B):
        s, phi = np.atleast_2d(shape.s), np.atleast_2d(shape.phi)
        curvature = np.abs([np.gradient(angle, length, edge_order=2) for angle, length in zip(phi, s)])
        ratios.append(curvature.min(axis=1) / curvature.max(axis=1))
    return tuple(ratios)


def fk_vs_table1(poses, *, L_d, geometry=None):
    """The 15 measured poses against the equilibrium model and the constant-curvature model (``figures/fk_vs_table1.csv``).

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b``, ``L_a``, the measured ``x_M``, ``z_M``, ``beta_deg``; the
        model's ``fk_x_M``, ``fk_z_M``, ``fk_beta_deg``, ``fk_position_error`` (mm,
        distance of the midpoints), ``fk_beta_error_deg`` (model minus measured); the same
        ``cc_*`` for the constant-curvature model; ``fk_minus_cc_position`` (mm); the
        model's ``fk_curvature_ratio_A`` and ``fk_curvature_ratio_B``
        (:func:`curvature_ratios`: 1 where the panel is a circular arc).
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    p = checked_poses(poses, L_d=L_d)
    forward = forward_kinematics(p.L_a, p.L_b, L_d=L_d, shapes=True, geometry=geometry)
    ratio_A, ratio_B = curvature_ratios(forward)
    cc_x, cc_z, cc_beta = constant_curvature_pose(p.L_a, p.L_b, L_d=L_d)
    beta_deg = np.degrees(p.beta)
    return pd.DataFrame({
        "series": poses["series"].astype(int).to_numpy(), "L_b": p.L_b, "L_a": p.L_a,
        "x_M": p.x_M, "z_M": p.z_M, "beta_deg": poses["beta_deg"].to_numpy(float),
        "fk_x_M": forward.x_M, "fk_z_M": forward.z_M, "fk_beta_deg": np.degrees(forward.beta),
        "fk_position_error": np.hypot(forward.x_M - p.x_M, forward.z_M - p.z_M),
        "fk_beta_error_deg": np.degrees(forward.beta) - beta_deg,
        "cc_x_M": cc_x, "cc_z_M": cc_z, "cc_beta_deg": np.degrees(cc_beta),
        "cc_position_error": np.hypot(cc_x - p.x_M, cc_z - p.z_M),
        "cc_beta_error_deg": np.degrees(cc_beta) - beta_deg,
        "fk_minus_cc_position": np.hypot(forward.x_M - cc_x, forward.z_M - cc_z),
        "fk_curvature_ratio_A": ratio_A, "fk_curvature_ratio_B": ratio_B,
    })


def fk_summary(comparison, prefix):
    """Mean, rms and max of the position and tip-angle errors of one model in :func:`fk_vs_table1` (``"fk"`` or ``"cc"``)."""
    position, angle = comparison[f"{prefix}_position_error"], comparison[f"{prefix}_beta_error_deg"]
    return {"position_mean_mm": float(position.mean()), "position_rms_mm": float(np.sqrt((position**2).mean())),
            "position_max_mm": float(position.max()), "beta_mean_deg": float(angle.mean()),
            "beta_rms_deg": float(np.sqrt((angle**2).mean())), "beta_max_abs_deg": float(angle.abs().max())}


def residual_what_if(poses, *, L_d, straight_lengths=np.arange(0.0, 40.1, 2.5), widths=np.arange(200.0, 220.1, 1.0)):
    """Two simple causes of the model's remaining error on Table 1, swept over plausible ranges (not fitted).

    - a straight length c at the rollers (the rollers' depth): the pose is (c, 0) plus the
      model's pose for lengths L - c;
    - an effective platform width L_d' (the attachment width), used as the model's L_d.

    Returns
    -------
    (by_straight, by_width) : pandas.DataFrame
        Indexed by ``straight_length_mm`` and ``width_mm``: ``position_rms_mm``,
        ``beta_rms_deg``, ``beta_mean_deg`` over the poses.
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    p = checked_poses(poses, L_d=L_d, needs="the what-if's rms errors are over poses")
    straight_lengths = one_dimensional("straight_lengths", np.atleast_1d(nonnegative_array("straight_lengths",
                                                                                           straight_lengths, "mm")))
    widths = one_dimensional("widths", np.atleast_1d(positive_array("widths", widths, "mm")))

    def errors(straight_length, width):
        r = forward_kinematics(p.L_a - straight_length, p.L_b - straight_length, L_d=width)
        position = np.hypot(r.x_M + straight_length - p.x_M, r.z_M - p.z_M)
        angle = np.degrees(r.beta - p.beta)
        return {"position_rms_mm": float(np.sqrt(np.mean(position**2))),
                "beta_rms_deg": float(np.sqrt(np.mean(angle**2))), "beta_mean_deg": float(np.mean(angle))}

    by_straight = pd.DataFrame([errors(c, L_d) for c in straight_lengths],
                               index=pd.Index(np.asarray(straight_lengths, float), name="straight_length_mm"))
    by_width = pd.DataFrame([errors(0.0, w) for w in widths], index=pd.Index(np.asarray(widths, float), name="width_mm"))
    return by_straight, by_width
