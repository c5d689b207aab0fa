"""The figures: symbols set as mathtext, every legend line visible, byte-identical files.

Each figure of the notebooks is drawn by a function of :mod:`flexpanel.viz`; here each is drawn
from the package's results (on small grids where the notebooks use large ones) and checked for
what a reader sees: no symbol written in plain text, and no line of a legend lying hidden under
another line of the same axes.
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

import flexpanel  # noqa: E402
from flexpanel import PAPER_L_D, calibrate_k, forward_kinematics, ik_error_grid  # noqa: E402
from flexpanel.backbone.arc import backbone_arc, platform_points  # noqa: E402
from flexpanel.backbone.ik import ik_errors, max_error_vs_k  # noqa: E402
from flexpanel.backbone.k import K_GEOMETRY, K_THROUGH_ORIGIN, k_estimates  # noqa: E402
from flexpanel.backbone.tables import theta_vs_beta  # noqa: E402
from flexpanel.data import pose_arrays  # noqa: E402
from flexpanel.paper_fk.model import tip_slope_sweep  # noqa: E402
from flexpanel.studies.morphing import PATH_END, PATH_START, straight_midpoint_path  # noqa: E402
from flexpanel.studies.workspace import table1_hull_vertices  # noqa: E402
from flexpanel.viz import SERIES_COLORS, savefig, use_style  # noqa: E402
from flexpanel.viz import (backbone, figure5, figure6, forward, maps, model_ik, morphing,  # noqa: E402
                           paper_model, prbm, robot)
from flexpanel.viz.animation import morphing_animation, save_gif  # noqa: E402
from flexpanel.viz.style import SYMBOLS, axis_label, plain_symbols  # noqa: E402

TABLE1 = flexpanel.load_table1()
K = calibrate_k(TABLE1)


def hidden_lines(fig, share=0.5):
    """Pairs of lines of one axes, one of them in the legend, of which one hides the other along most of its length.

    Two lines coincide where their points lie within half a percent of the axes' ranges of
    each other. Both show if the one drawn later is much thinner (the earlier shows beside
    it), or if they differ in colour and the later one is broken (dashed, dotted) or thinner
    (the earlier shows through it).
    """
    hidden = []
    for ax in fig.axes:
        labelled = {h.get_label() for h in ax.get_legend().legend_handles} if ax.get_legend() else set()
        lines = [line for line in ax.get_lines() if len(line.get_xdata()) > 1]
        scale = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim())])
        for i, low in enumerate(lines):
            for high in lines[i + 1:]:
                if not {low.get_label(), high.get_label()} & labelled:
                    continue
                points = np.column_stack([low.get_xdata(), low.get_ydata()]).astype(float)
                other = np.column_stack([high.get_xdata(), high.get_ydata()]).astype(float)
                near = [np.min(np.max(np.abs(other - p) / scale, axis=1)) < 0.005 for p in points]
                if np.mean(near) <= share:
                    continue
                differ = matplotlib.colors.to_rgba(low.get_color()) != matplotlib.colors.to_rgba(high.get_color())
                through = high.get_linestyle() not in ("-", "solid") or high.get_linewidth() < low.get_linewidth()
                beside = 1.5 * high.get_linewidth() <= low.get_linewidth()
                if not (beside or (differ and through)):
                    hidden.append((low.get_label(), high.get_label()))
    return hidden


def text_boxes(ax, pad=0.0):
    """The texts of one axes as (text, corners, unit vectors along and across) of their rotated boxes, in pixels,
    ``pad`` pixels wider on every side."""
    renderer = ax.figure.canvas.get_renderer()
    boxes = []
    for text in ax.texts:
        rotation = text.get_rotation()
        text.set_rotation(0.0)
        width, height = text.get_window_extent(renderer).size + 2 * pad
        text.set_rotation(rotation)
        centre = text.get_window_extent(renderer).get_points().mean(axis=0)
        turn = np.radians(rotation)
        axes = np.array([[np.cos(turn), np.sin(turn)], [-np.sin(turn), np.cos(turn)]])  # along, across
        corners = centre + np.array([[sx * width / 2, sy * height / 2] for sx in (-1, 1) for sy in (-1, 1)]) @ axes
        boxes.append((text.get_text(), corners, axes))
    return boxes


def overlapping_texts(ax, pad=3.0):
    """Pairs of texts of one axes (contour labels, annotations) whose rotated boxes, ``pad`` pixels wider on every
    side, overlap: texts that touch or nearly do."""
    boxes = text_boxes(ax, pad)
    found = []
    for i, (name, corners, axes) in enumerate(boxes):
        for other, other_corners, other_axes in boxes[i + 1:]:
            apart = any(max(corners @ u) < min(other_corners @ u) or max(other_corners @ u) < min(corners @ u)
                        for u in np.r_[axes, other_axes])  # a separating axis: the boxes do not meet
            if not apart:
                found.append((name, other))
    return found


def texts_covering(ax, points, radius):
    """The texts of one axes whose rotated boxes come within ``radius`` pixels of one of ``points`` (data)."""
    pixels = ax.transData.transform(np.asarray(points, dtype=float))
    found = []
    for name, corners, axes in text_boxes(ax, radius):
        centre = corners.mean(axis=0)
        half = np.abs((corners - centre) @ axes.T).max(axis=0)  # half length and half height
        if np.any(np.all(np.abs((pixels - centre) @ axes.T) <= half, axis=1)):
            found.append(name)
    return found


def test_overlapping_texts_finds_overlaps():
    fig, ax = plt.subplots()
    ax.text(0.5, 0.5, "0.25 %", rotation=45, ha="center", va="center")
    ax.text(0.52, 0.5, "0.5 %", rotation=45, ha="center", va="center")  # across the first: overlaps
    ax.text(0.2, 0.2, "1 %", rotation=45, ha="center", va="center")
    ax.text(0.26, 0.16, "2 %", rotation=45, ha="center", va="center")  # beside it, the boxes' corners apart
    assert overlapping_texts(ax) == [("0.25 %", "0.5 %")]
    fig.canvas.draw()
    assert texts_covering(ax, [[0.2, 0.2], [0.9, 0.9]], radius=2.0) == ["1 %"]


def check(fig):
    assert plain_symbols(fig) == []
    assert hidden_lines(fig) == []
    plt.close(fig)


@pytest.fixture(autouse=True)
def house_style():
    use_style()
    yield
    plt.close("all")


def test_symbols_and_axis_labels():
    assert axis_label("L_a", "mm") == "$L_a$ (mm)"
    assert SYMBOLS["beta"] == r"$\beta$" and SYMBOLS["delta_L"] == r"$\Delta L$"
    fig, ax = plt.subplots()
    ax.plot([0, 1], label="L_b = 150 mm")
    ax.legend()
    ax.set_xlabel("ΔL (mm)")
    ax.set_title(f"{SYMBOLS['k']} = 210 mm/rad")
    assert sorted(plain_symbols(fig)) == ["L_b = 150 mm", "ΔL (mm)"]


def test_hidden_lines_finds_coinciding_lines():
    x = np.linspace(0, 1, 20)
    for (style_1, color_1, style_2, color_2), hidden in [
            (("--", "C0", "-", "C1"), True),  # a solid line over a dashed one
            (("-", "k", "--", "k"), True),  # black dashes on a black line (Figure 5 as drawn before)
            (("-", "k", "--", "C1"), False)]:  # coloured dashes on a black line
        fig, ax = plt.subplots()
        ax.plot(x, x, style_1, color=color_1, lw=1.2, label="first")
        ax.plot(x, x * 1.001, style_2, color=color_2, lw=1.2, label="second")
        ax.legend()
        assert hidden_lines(fig) == ([("first", "second")] if hidden else [])


def test_figure5_shows_both_lines():
    estimates = k_estimates(TABLE1, L_d=PAPER_L_D).set_index("estimate")["k_mm_per_rad"]
    fig = figure5.figure5(TABLE1, k=estimates[K_THROUGH_ORIGIN], k_geometry=estimates[K_GEOMETRY], colors=SERIES_COLORS)
    upper, lower = fig.axes
    fit, geometry = lower.get_lines()[-2:]
    assert np.ptp(fit.get_ydata()) == 0 and np.ptp(geometry.get_ydata()) > 0.05  # separated in the lower panel (deg)
    assert [line.get_linestyle() for line in upper.get_lines()[-2:]] == ["-", "--"]
    texts = [t.get_text() for t in upper.get_legend().get_texts()]  # each k in mm/rad and in mm/deg
    assert "$L_d$ per radian = 210.0 mm/rad" in texts[1] and "3.665 mm/deg" in texts[1]
    assert "mm/rad" in texts[0] and "mm/deg" in texts[0]
    check(fig)


def test_backbone_figures():
    x_M, z_M = TABLE1["x_M"].to_numpy(), TABLE1["z_M"].to_numpy()
    measured = platform_points(x_M, z_M, np.radians(TABLE1["beta_deg"].to_numpy()), PAPER_L_D)
    fig = backbone.figure4a(TABLE1, backbone_arc(x_M, z_M, PAPER_L_D), measured, L_d=PAPER_L_D, colors=SERIES_COLORS)
    assert len(fig.axes) == 1 + TABLE1["series"].nunique()
    assert any("(midpoint of CD)" in text.get_text() for text in fig.legends[0].get_texts())  # M' defined
    check(fig)
    fig = backbone.theta_vs_beta(theta_vs_beta(TABLE1, L_d=PAPER_L_D), colors=SERIES_COLORS)
    assert fig._suptitle is not None
    check(fig)


def test_figure6_figures():
    errors = ik_errors(TABLE1, k=K, L_d=PAPER_L_D)
    fig = figure6.figure6(errors, limit=2.0, k=K, L_d=PAPER_L_D, colors=SERIES_COLORS)
    note = fig.legends[0].get_title().get_text()  # the error defined, the pose left out named with its errors
    assert note.startswith("length error = 100 ($L_{IK} - L$)/$L$") and "$L_d$ = 210 mm" in note
    single = errors[errors.L_b == 350.0].iloc[0]
    assert (f"not drawn: the single pose of $L_b$ = 350 mm ($L_a$ = 400 mm), errors {single.error_L_a_pct:+.2f} %"
            in note)
    assert {ax.get_ylabel() for ax in fig.axes} == {figure6.ERROR_LABEL, ""}
    check(fig)
    k_grid = np.linspace(195.0, 226.0, 32)
    marked = k_estimates(TABLE1, L_d=PAPER_L_D).set_index("estimate")["k_mm_per_rad"]
    check(figure6.error_vs_k(k_grid, max_error_vs_k(TABLE1, k_grid, L_d=PAPER_L_D), marked,
                             max_error_vs_k(TABLE1, marked.to_numpy(), L_d=PAPER_L_D), k_loo=errors["k_loo"],
                             limit=2.0, colors=SERIES_COLORS))
    bands = errors[["series", "L_b", "L_a"]].assign(
        error_a_pct=errors.error_L_a_pct, low_a_pct=errors.error_L_a_pct - 0.1, high_a_pct=errors.error_L_a_pct + 0.1,
        error_b_pct=errors.error_L_b_pct, low_b_pct=errors.error_L_b_pct - 0.1, high_b_pct=errors.error_L_b_pct + 0.1)
    samples = np.random.default_rng(1).normal(1.6, 0.05, 50)
    fig = figure6.figure6_noise(bands, samples, samples + 0.01, limit=2.0, sigma_mm=0.25, n_samples=50, L_d=PAPER_L_D,
                                colors=SERIES_COLORS)
    assert fig.legends[0].get_title().get_text() == figure6.error_definition(PAPER_L_D)
    check(fig)


def test_workspace_maps_label_every_contour():
    lines = np.linspace(150.0, 400.0, 21)
    grid = ik_error_grid(lines, lines, k=K, L_d=PAPER_L_D)
    L_a, L_b = pose_arrays(TABLE1)[:2]
    fig = maps.workspace_maps(grid, (L_a, L_b), table1_hull_vertices(TABLE1), limit=2.0)
    assert fig._suptitle.get_text().count("\n") == 0  # one line: the line styles are in the legend
    labels = [t.get_text() for ax in fig.axes for t in ax.texts]  # in %, as the legend says
    assert {"1", "0.5", "0.25", "\u22121", "\u22120.5", "\u22120.25"} <= set(labels)
    assert all(t.get_fontsize() >= 9 for ax in fig.axes for t in ax.texts)
    fig.canvas.draw()
    assert [pair for ax in fig.axes for pair in overlapping_texts(ax, pad=4.0)] == []  # apart, with a gap
    markers = np.r_[np.column_stack([L_a, L_b]), np.column_stack([L_b, L_a])]  # Table 1 and its mirror image
    assert [name for ax in fig.axes[:3] for name in texts_covering(ax, markers, radius=3.0)] == []
    legend = [text.get_text() for text in fig.legends[0].get_texts()]  # the contours as drawn: black, and white
    assert [line.get_color() for line in fig.legends[0].get_lines()[-2:]] == ["k", "w"]
    assert legend[-2:] == ["contours of the errors, labelled (%):\n±0.25, ±0.5, ±1 (solid: ±2)",
                           "contours of the larger |error|, labelled (%):\n0.25, 0.5, 1 (solid: 2)"]
    assert fig.legends[0].get_title().get_text().startswith("length error = 100 ($L_{IK} - L$)/$L$")
    check(fig)


def test_model_ik_panels_titles_on_one_line_and_a_key():
    methods = ["simplified", "idealised", "pose_fit", "ik_fit"]
    rng = np.random.default_rng(3)
    per_pose = pd.DataFrame({f"{key}_{panel}_pct": rng.normal(0.0, 1.0, len(TABLE1))
                             for key in methods for panel in "ab"})
    titles = {key: f"method {key},\ntwo lines" for key in methods}
    fig = model_ik.methods_side_by_side(TABLE1, per_pose, methods, L_d=PAPER_L_D, limit=2.0, titles=titles)
    panels = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    assert [ax.get_title() for ax in panels] == [f"method {key}, two lines" for key in methods]
    assert all(ax.title.get_fontsize() >= 10 for ax in panels)
    worst = [f"max |error| {np.abs(per_pose[[f'{key}_a_pct', f'{key}_b_pct']].to_numpy()).max():.2f} %"
             for key in methods]
    assert [ax.texts[0].get_text() for ax in panels] == worst
    key, = [ax.get_legend() for ax in fig.axes if ax.get_legend()]  # the key: five series, two panels, the bound
    assert len(key.get_texts()) == 8 and key.get_title().get_text().startswith("length error = 100")
    assert fig._suptitle.get_text() == "Each IK's length errors on the 15 measured poses of Table 1"
    check(fig)


def test_reachable_maps_label_the_lines_and_leave_the_poses_uncovered():
    from flexpanel.studies.reachable import reachable_surface

    lines = np.linspace(150.0, 400.0, 11)
    surface = reachable_surface(lines, lines, L_d=PAPER_L_D)
    fig = maps.reachable_maps(surface, TABLE1, np.linspace(-1.0, 4.0, len(TABLE1)), every=5)
    left, right = fig.axes[0], fig.axes[2]  # (their colour bars between)
    labels = [text.get_text() for text in left.texts]
    assert labels == [f"{SYMBOLS[name]} = {value:g}" for value in (150, 275, 400) for name in ("L_b", "L_a")]
    assert left.get_legend() is None and len(fig.legends) == 1  # below the maps, over no pose
    edges = [line for line in left.get_lines() if line.get_label().startswith("edge")]
    assert len(edges) == 1 and np.size(edges[0].get_xdata()) == 4 * len(lines)
    assert "a surface in" in fig._suptitle.get_text()
    check(fig)


def test_forward_model_figures():
    poses = pose_arrays(TABLE1)
    convergence = pd.DataFrame({"pose_error_mm": [1e-1, 1e-5, 1e-11], "cantilever_error_mm": [2e-1, 2e-5, 3e-11]},
                               index=[5, 13, 21])
    check(forward.convergence_figure(convergence, default_nodes=21, alpha=5.0))
    sweep = pd.DataFrame({"position_rms_mm": [5.7, 2.6, 7.4], "beta_rms_deg": [0.56, 0.55, 0.53]},
                         index=[0.0, 20.0, 40.0])
    fig = forward.residual_causes_figure(sweep, sweep.set_axis([200.0, 210.0, 220.0]), L_d=PAPER_L_D)
    assert fig._suptitle is not None
    check(fig)
    model = forward_kinematics(poses.L_a, poses.L_b, L_d=PAPER_L_D, shapes=True)
    measured = platform_points(poses.x_M, poses.z_M, poses.beta, PAPER_L_D)
    check(robot.shapes_by_series(model, TABLE1, measured, L_d=PAPER_L_D, colors=SERIES_COLORS))


def test_geometry_sketch_draws_beta_as_an_arc_and_the_x_axis_under_the_clamp():
    geometry = flexpanel.Geometry(platform_width=250.0, base_clamp=40.0, platform_clamp=30.0, stiffness_ratio=1.5)
    pose = forward_kinematics([400.0], [250.0], L_d=PAPER_L_D, shapes=True, geometry=geometry)
    fig, ax = plt.subplots()
    robot.geometry_sketch(ax, pose, 0, geometry, L_d=PAPER_L_D)
    arc, = [patch for patch in ax.patches if isinstance(patch, matplotlib.patches.Arc)]
    assert arc.theta2 == 90.0 and arc.theta2 - arc.theta1 == pytest.approx(np.degrees(pose.beta[0]), abs=1e-3)
    assert r"$\beta$" in [text.get_text() for text in ax.texts]
    clamp = max(ax.get_lines(), key=lambda line: line.get_linewidth())
    x_axis, = [text for text in ax.texts if getattr(text, "arrow_patch", None) and text.xy[1] == 0 < text.xy[0]]
    assert x_axis.get_zorder() < clamp.get_zorder() and x_axis.xy[0] > geometry.base_clamp
    check(fig)


def test_paper_model_figures():
    forces = np.geomspace(1e-8, 6e-5, 8)
    sweeps = [((a, b), forces, *tip_slope_sweep(a, b, forces, L_d=PAPER_L_D))
              for a, b in ((200.0, 150.0), (400.0, 300.0))]
    fig = paper_model.tip_slope_figure(sweeps, L_d=PAPER_L_D)
    moments = [line.get_ydata() for line in fig.axes[1].get_lines()[:2]]
    assert moments[0][0] == pytest.approx(moments[1][0], rel=1e-3)  # the two coincide as F -> 0 ...
    check(fig)  # ... and both show
    comparison = pd.DataFrame({"L_a": [200.0, 300.0], "L_b": [150.0, 150.0]})
    for quantity, unit in (("dpos", "mm"), ("dbeta", "deg")):
        for left, right, _, _ in paper_model.COMPARISONS:
            comparison[f"{quantity}_{left}_{right}_{unit}"] = [1.0, 2.0]
    fig = paper_model.paper_vs_equilibrium_figure(comparison, [True, False])
    assert fig._suptitle is not None  # a title that says what the bars compare
    check(fig)
    fig = prbm.figure3()
    assert all(words in fig.axes[0].get_title() for words in ("links", "lower pairs", "mobility"))  # n, P_L, D_f
    check(fig)


def test_morphing_figures(tmp_path):
    path, line, s = straight_midpoint_path(PATH_START, PATH_END, 4, k=K, L_d=PAPER_L_D)
    check(morphing.morphing_profiles(path, line, s, k=K))
    check(morphing.morphing_still(path, line, L_d=PAPER_L_D, frames=3))
    animation, fig = morphing_animation(path, line, PAPER_L_D)
    save_gif(animation, "morphing", fps=4, dpi=30, folder=tmp_path)  # leaves the last frame drawn
    assert plain_symbols(fig) == []


def test_realtime_chart_says_what_it_shows_and_names_the_targets():
    from flexpanel.data.recorded import BENCHMARK_TARGETS, REAL_TIME_BUDGETS, read_recorded
    from flexpanel.viz.timing import timing_chart

    fig = timing_chart(read_recorded(), budgets=REAL_TIME_BUDGETS, targets=BENCHMARK_TARGETS)
    ax, = fig.axes
    what, when = ax.get_title().split("\n")
    assert what.startswith("Wall time per pose") and when.startswith("recorded ")
    assert ax.get_xlabel() == "median wall time per pose (s)"
    assert "this benchmark's target (per pose)" in [text.get_text() for text in ax.get_legend().get_texts()]
    check(fig)


def test_savefig_writes_identical_bytes(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], label=SYMBOLS["L_a"])
    ax.legend()
    first = [p.read_bytes() for p in savefig(fig, "check", folder=tmp_path)]
    second = [p.read_bytes() for p in savefig(fig, "check", folder=tmp_path)]
    assert first == second and len(first) == 2
