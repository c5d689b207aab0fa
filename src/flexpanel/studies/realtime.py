"""Real-time figures of the inverse kinematics: the accuracies that notebook 07 and ``make bench`` show.

The closed form is :func:`flexpanel.inverse_kinematics` (Eqs 18-22) with k fitted to
Table 1 (Eq 20, :func:`flexpanel.calibrate_k`); the numerical IK is
:func:`flexpanel.inverse_kinematics_numerical`, which inverts the forward model (Eqs
1-10) and is therefore exact for the model. Accuracies are deterministic; the timings
are measured by ``benchmarks/bench_ik.py``, recorded in ``benchmarks/results_ik.csv`` and
read, with the benchmarks' targets and the real-time budgets, by :mod:`flexpanel.data.recorded`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .._checks import count, one_dimensional, positive_scalar, real_array
from ..formatting import below
from ..backbone.arc import constant_curvature_pose
from ..backbone.ik import ik_error_parts, inverse_kinematics
from ..data.recorded import real_time_budgets
from ..equilibrium.forward import forward_kinematics
from ..equilibrium.numerical_ik import inverse_kinematics_numerical

__all__ = [
    "model_trajectory",
    "midpoint_line",
    "timing_reading",
    "PATH_XTOL",
    "EXACT_MM",
    "sample_poses",
    "model_grid",
    "model_path",
    "line_in_lengths",
    "solve_path",
    "closed_form_vs_numerical",
    "tip_angle_identity",
    "accuracy_by_bend",
    "path_accuracy",
]

#: A looser tolerance for trajectories (mm): along a finely sampled path, one
#: Gauss-Newton step from the previous solution already lands this close, so each pose
#: costs one forward_kinematics call instead of two.
PATH_XTOL = 1e-4
#: mm: the numerical IK counts as exact for the model when its lengths are this close to the true ones (a
#: stated tolerance, far above the round-off it reaches, so that the check reads the same on every machine).
EXACT_MM = 1e-9


def sample_poses(n, *, L_d, seed=6):
    """n constant-curvature poses of lengths uniform in [150, 400] mm (both bending directions), seeded.

    Returns
    -------
    x_M, z_M, beta : ndarray, shape (n,)
    """
    lengths = np.random.default_rng(count("seed", seed)).uniform(150.0, 400.0, size=(2, count("n", n)))
    return constant_curvature_pose(lengths[0], lengths[1], L_d=L_d)


def model_grid(*, L_d, step=10.0, geometry=None):
    """Poses of the forward model on a grid of lengths in [150, 400] mm (both bending directions).

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    L_a, L_b : ndarray, shape (m, m)
        The grid (mm), index [i, j] = (L_a[i], L_b[j]).
    forward : ForwardResult
        The model's poses there.
    """
    step = positive_scalar("step", step, "mm")
    lengths = np.arange(150.0, 400.0 + step / 2, step)
    L_a, L_b = np.meshgrid(lengths, lengths, indexing="ij")
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)


def line_in_lengths(L_a):
    """L_b on the benchmarks' straight line in lengths, through (250, 200) and (400, 250) mm.

    >>> float(line_in_lengths(310.0))
    220.0
    """
    return 200.0 + (np.asarray(L_a, dtype=float) - 250.0) / 3


def model_path(*, L_d, step=0.1, geometry=None):
    """Model poses along a straight path in (L_a, L_b), from (250, 200) to (300, 216.7) mm, ``step`` mm of L_a apart.

    A 1 kHz loop moving a panel at 100 mm/s advances 0.1 mm per cycle.

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    L_a, L_b : ndarray
        The lengths along the path (mm).
    forward : ForwardResult
        The model's poses there (targets for :func:`solve_path`).
    """
    L_a = np.arange(250.0, 300.0, positive_scalar("step", step, "mm"))
    L_b = line_in_lengths(L_a)
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)


def model_trajectory(*, L_d, step=1.0, geometry=None):
    """Model poses along a path in lengths, (250, 200) to (350, 233.3) mm, whose midpoint moves ``step`` mm per pose.

    The lengths move along a straight line; the path is resampled so that the target
    (x_M, z_M) advances by ``step`` from one pose to the next (a controller's target
    stream at 1 mm per cycle).

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    L_a, L_b : ndarray
        The lengths along the path (mm).
    forward : ForwardResult
        The model's poses there.
    """
    step = positive_scalar("step", step, "mm")
    L_a = np.linspace(250.0, 350.0, 2001)
    L_b = line_in_lengths(L_a)
    fine = forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)
    travelled = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(fine.x_M), np.diff(fine.z_M)))])
    at = np.arange(0.0, travelled[-1], step)
    L_a, L_b = np.interp(at, travelled, L_a), np.interp(at, travelled, L_b)
    return L_a, L_b, forward_kinematics(L_a, L_b, L_d=L_d, geometry=geometry)


def midpoint_line(n, *, step=1.0, start=(220.0, -140.0), direction=(0.8, -0.6)):
    """n targets (x_M, z_M) on a straight line, ``step`` mm apart (for the position-only IK), as lists of floats.

    >>> x, z = midpoint_line(3)
    >>> [round(v, 6) for v in x], [round(v, 6) for v in z]
    ([220.0, 220.8, 221.6], [-140.0, -140.6, -141.2])
    """
    n = count("n", n)
    unit = np.asarray(direction, float) / np.hypot(*direction)
    along = np.arange(n) * positive_scalar("step", step, "mm")
    return (start[0] + along * unit[0]).tolist(), (start[1] + along * unit[1]).tolist()


def solve_path(x_M, z_M, beta, *, L_d, xtol=1e-9, geometry=None):
    """The numerical IK pose after pose, each started from the previous solution (as a controller would).

    ``beta`` None fits the position only. Give Python floats (``.tolist()``) for a
    controller's cost: each pose is then one call with single numbers (a batch of one, whose
    input checks take their short way).

    Parameters
    ----------
    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    list of NumericalIKResult
    """
    shape = one_dimensional("x_M", real_array("x_M", x_M), 0).shape  # checked; the poses are passed on as given
    for name, value in (("z_M", z_M), ("beta", beta)):
        if value is not None and real_array(name, value).shape != shape:
            raise ValueError(f"{name} must have the shape of x_M {shape}; got {np.shape(value)}")
    results, previous = [], None
    for i, target in enumerate(zip(x_M, z_M)):
        angle = None if beta is None else beta[i]
        previous = inverse_kinematics_numerical(*target, angle, L_d=L_d, initial=previous, xtol=xtol, geometry=geometry)
        results.append(previous)
    return results


def closed_form_vs_numerical(x_M, z_M, beta, *, k, L_d, geometry=None):
    """Lengths from the closed form and from the numerical IK for each target pose, and their gaps.

    Parameters
    ----------
    x_M, z_M, beta : array_like, shape (n,)
        Target poses (mm, mm, rad).
    k : float
        Eq 20's k for the closed form (mm/rad).
    L_d : float
        Panel separation (mm).

    geometry : Geometry, optional
        The robot's geometry (:class:`flexpanel.Geometry`), passed on to the models;
        default: the idealised robot.

    Returns
    -------
    pandas.DataFrame
        One row per pose: the closed-form ``L_a_closed``, ``L_b_closed``; the
        numerical ``L_a_numerical``, ``L_b_numerical`` (least squares of the full
        pose, angle weighted by L_d/2); ``gap_a``, ``gap_b`` = closed - numerical
        (mm); ``residual`` (mm, the numerical IK's remaining pose error: zero when the
        model reaches the pose); ``success`` and ``nit`` of the numerical IK.
    """
    x_M, z_M, beta = (real_array(name, value) for name, value in (("x_M", x_M), ("z_M", z_M), ("beta", beta)))
    closed_a, closed_b = inverse_kinematics(x_M, z_M, beta, k=k, L_d=L_d)
    numerical = inverse_kinematics_numerical(x_M, z_M, beta, L_d=L_d, geometry=geometry)
    return pd.DataFrame({
        "L_a_closed": closed_a, "L_b_closed": closed_b,
        "L_a_numerical": numerical.L_a, "L_b_numerical": numerical.L_b,
        "gap_a": closed_a - numerical.L_a, "gap_b": closed_b - numerical.L_b,
        "residual": numerical.residual, "success": numerical.success, "nit": numerical.nit,
    })


def tip_angle_identity(forward, *, L_d):
    """How exactly the model's tip angle equals the backbone arc's end angle, beta = 2 atan2(-(z_M + L_d/2), x_M).

    Equivalently the chords C->A and D->B of the two panels are parallel.

    Returns
    -------
    dict
        ``max_angle_gap_rad`` (largest |beta - theta|), ``max_chord_sine`` (largest
        |sin| of the angle between the chords) and ``max_abs_beta_rad``.
    """
    arc_angle = 2 * np.arctan2(-(forward.z_M + L_d / 2), forward.x_M)
    chord_a = forward.A  # C = (0, 0)
    chord_b = forward.B - np.array([0.0, -L_d])  # D = (0, -L_d)
    sine = (chord_a[..., 0] * chord_b[..., 1] - chord_a[..., 1] * chord_b[..., 0]) / (
        np.linalg.norm(chord_a, axis=-1) * np.linalg.norm(chord_b, axis=-1))
    return {"max_angle_gap_rad": float(np.abs(forward.beta - arc_angle).max()),
            "max_chord_sine": float(np.abs(sine).max()), "max_abs_beta_rad": float(np.abs(forward.beta).max())}


#: Bins of |L_a - L_b| (mm) for :func:`accuracy_by_bend`.
BEND_BINS = (-1, 0, 50, 100, 150, 200, 250)
BEND_LABELS = ("0", "10-50", "60-100", "110-150", "160-200", "210-250")


def accuracy_by_bend(L_a, L_b, forward, on_grid, *, k, L_d):
    """The closed form's and the numerical IK's errors against the model's own lengths, by |L_a - L_b|.

    Parameters
    ----------
    L_a, L_b, forward
        :func:`model_grid`.
    on_grid : pandas.DataFrame
        :func:`closed_form_vs_numerical` on the grid's poses (flattened).

    Returns
    -------
    (table, errors) : (pandas.DataFrame, dict)
        Per bin: ``poses``, ``max |closed - true| mm``, ``max |Eq 19 part| mm``,
        ``max |Eq 20 part| mm``, ``max |numerical - true| mm``; and the per-pose arrays
        ``closed`` (larger of the two panels' |closed - true|), ``numerical``, ``error_a``
        and ``error_b`` (closed - true, mm).
    """
    true_a, true_b = L_a.ravel(), L_b.ravel()
    e_L, half = ik_error_parts(forward.x_M.ravel(), forward.z_M.ravel(), forward.beta.ravel(), true_a, true_b,
                               k=k, L_d=L_d)
    error_a, error_b = on_grid.L_a_closed - true_a, on_grid.L_b_closed - true_b
    closed = np.maximum(np.abs(error_a), np.abs(error_b)).to_numpy()
    numerical = np.maximum(np.abs(on_grid.L_a_numerical - true_a), np.abs(on_grid.L_b_numerical - true_b)).to_numpy()
    bins = pd.cut(np.abs(true_a - true_b), list(BEND_BINS), labels=list(BEND_LABELS))
    table = pd.DataFrame({"|L_a - L_b| mm": bins, "closed": closed, "eq19": np.abs(e_L), "eq20": np.abs(half),
                          "numerical": numerical}).groupby("|L_a - L_b| mm", observed=True).agg(
        poses=("closed", "size"), closed=("closed", "max"), eq19=("eq19", "max"), eq20=("eq20", "max"),
        numerical=("numerical", "max"))
    table = table.rename(columns={"closed": "max |closed - true| mm", "eq19": "max |Eq 19 part| mm",
                                  "eq20": "max |Eq 20 part| mm", "numerical": "max |numerical - true| mm"})
    return table, {"closed": closed, "numerical": numerical, "error_a": error_a.to_numpy(),
                   "error_b": error_b.to_numpy()}


def path_accuracy(L_a, L_b, forward, *, L_d, tolerances=(1e-9, PATH_XTOL)):
    """The numerical IK along a path of model poses, warm-started pose after pose, for each tolerance.

    Returns
    -------
    pandas.DataFrame
        Indexed by ``xtol mm``: ``poses``, ``all converged``, ``max |numerical - true| mm``
        (the largest length error, as a check against :data:`EXACT_MM`) and ``model
        evaluations per pose (after the first)``.
    """
    rows = []
    for xtol in tolerances:
        solved = solve_path(forward.x_M, forward.z_M, forward.beta, L_d=L_d, xtol=xtol)
        error = max(max(abs(r.L_a - a), abs(r.L_b - b)) for r, a, b in zip(solved, L_a, L_b))
        calls = pd.Series([r.nfev for r in solved[1:]]).value_counts().sort_index()
        rows.append({"xtol mm": f"{xtol:.0e}", "poses": len(solved), "all converged": all(r.success for r in solved),
                     "max |numerical - true| mm": below(error, EXACT_MM),
                     "model evaluations per pose (after the first)": ", ".join(f"{n}: {c}" for n, c in calls.items())})
    return pd.DataFrame(rows).set_index("xtol mm")


def timing_reading(recorded, *, budgets=None):
    """What the recorded timings say against the real-time budgets, as sentences formatted from the numbers.

    Parameters
    ----------
    recorded : pandas.DataFrame
        :func:`flexpanel.data.recorded.read_recorded` of ``benchmarks/results_ik.csv``.
    budgets : dict of str to float, optional
        Label -> one cycle of a control loop (s); the first is the fastest loop. Default:
        :func:`flexpanel.data.recorded.real_time_budgets`.

    Returns
    -------
    list of str
        The closed form's share of the fastest cycle; the exact IK's cold and warm costs
        per pose, in forward solves, model evaluations and shares of each budget; how
        much slower another machine would have to be for the cold exact IK to miss each
        budget (the margin, which is what carries over); the recording machine.
    """
    budgets = real_time_budgets() if budgets is None else budgets
    if not isinstance(budgets, dict) or not budgets:
        raise TypeError(f"budgets must be a non-empty dict of label -> seconds; got {budgets!r}")
    budgets = {label: positive_scalar(f"budgets[{label!r}]", seconds, "s") for label, seconds in budgets.items()}
    if not isinstance(recorded, pd.DataFrame) or "quantity" not in recorded.columns:
        raise TypeError("recorded must be a DataFrame with a column 'quantity' (flexpanel.data.recorded.read_recorded); "
                        f"got {type(recorded).__name__}")
    rows = recorded.set_index("quantity")
    per_pose = rows["seconds_per_pose"]
    (fast_label, fast), *others = budgets.items()

    def shares(seconds):
        return ", ".join(f"{seconds / budget:.2g} of a {label} cycle" for label, budget in budgets.items())

    lines = [f"closed form, one call: {per_pose['closed_form_single'] * 1e6:.2g} µs per pose, "
             f"{per_pose['closed_form_single'] / fast:.1e} of a {fast_label} cycle; in a batch "
             f"{1 / per_pose['closed_form_batch']:,.0f} poses/s"]
    for key, label in (("numerical_single", "exact numerical IK, cold from the closed form (Table 1 poses)"),
                       ("numerical_warm", "exact numerical IK, warm along a trajectory whose midpoint moves 1 mm per "
                                          "pose")):
        row = rows.loc[key]
        lines.append(f"{label}: {row['seconds_per_pose'] * 1e3:.2g} ms per pose = {row['forward_solves']:.2g} times one cold forward "
                     f"solve ({row['evaluations']:.2g} model evaluations); {shares(row['seconds_per_pose'])}")
    cold = per_pose["numerical_single"]
    lines.append("margin of the cold exact IK: a machine " + " and ".join(
        f"{budget / cold:.2g} times slower than the recording one to miss the {label} budget"
        for label, budget in budgets.items()))
    lines.append(f"closed form vs cold exact IK, one pose each: {cold / per_pose['closed_form_single']:,.0f}x")
    where = rows.iloc[0]
    lines.append(f"recorded {where['date']} on {where['machine']} ({where['cpus']} CPUs); the scipy-shooting "
                 f"yardstick took {per_pose['shooting_reference']:.3g} s there")
    return lines
