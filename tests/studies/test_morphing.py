"""Tracking a path with the closed-form IK, and reproducible GIF files."""

import hashlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402

from flexpanel import PAPER_L_D, forward_kinematics, inverse_kinematics  # noqa: E402
from flexpanel.viz.animation import save_gif  # noqa: E402
from flexpanel.studies.morphing import line_points, track_path  # noqa: E402

K = 210.41


def test_line_points_are_equally_spaced_and_collinear():
    x, z = line_points((238.0, 2.0), (248.0, -237.0), 40)
    assert (x[0], z[0], x[-1], z[-1]) == (238.0, 2.0, 248.0, -237.0)
    steps = np.hypot(np.diff(x), np.diff(z))
    assert np.allclose(steps, steps[0], rtol=1e-12)
    cross = (x - x[0]) * (z[-1] - z[0]) - (z - z[0]) * (x[-1] - x[0])
    assert np.abs(cross).max() < 1e-9
    with pytest.raises(ValueError, match="n_points"):
        line_points((0.0, 0.0), (1.0, 1.0), 1)
    with pytest.raises(ValueError, match="start"):
        line_points((0.0, np.nan), (1.0, 1.0), 3)


def test_track_path_against_separate_calls():
    exact_a, exact_b = np.array([180.0, 260.0, 400.0]), np.array([360.0, 250.0, 190.0])
    path = track_path(exact_a, exact_b, k=K, L_d=PAPER_L_D, shapes=True)
    for i in range(3):
        target = forward_kinematics(exact_a[i], exact_b[i], L_d=PAPER_L_D)
        ik_a, ik_b = inverse_kinematics(target.x_M, target.z_M, target.beta, k=K, L_d=PAPER_L_D)
        assert path.ik_L_a[i] == pytest.approx(ik_a, abs=1e-9) and path.ik_L_b[i] == pytest.approx(ik_b, abs=1e-9)
        reached = forward_kinematics(ik_a, ik_b, L_d=PAPER_L_D)
        assert path.position_error[i] == pytest.approx(np.hypot(reached.x_M - target.x_M, reached.z_M - target.z_M), abs=1e-9)
        assert path.beta_error[i] == pytest.approx(reached.beta - target.beta, abs=1e-12)
    assert path.reached.shape_A.x.shape == (3, 101)
    # The straight pose is tracked exactly; a bent one is not.
    straight = track_path([250.0], [250.0], k=K, L_d=PAPER_L_D)
    assert straight.position_error[0] < 1e-9 and path.position_error[0] > 0.1
    with pytest.raises(ValueError, match="exact_L_b"):
        track_path([250.0], [-1.0], k=K, L_d=PAPER_L_D)
    with pytest.raises(ValueError, match="1-d"):
        track_path([250.0, 260.0], [250.0], k=K, L_d=PAPER_L_D)


def test_gif_is_byte_identical_on_rerun(tmp_path):
    def render(folder):
        fig, ax = plt.subplots(figsize=(2, 2))
        (line,) = ax.plot([], [])
        ax.set(xlim=(0, 1), ylim=(-1, 1))

        def frame(i):
            t = np.linspace(0, 1, 50)
            line.set_data(t, np.sin(2 * np.pi * (t + i / 5)))
            return (line,)

        written = save_gif(FuncAnimation(fig, frame, frames=5), "wave", fps=5, dpi=40, folder=folder)
        plt.close(fig)
        return hashlib.md5(written.read_bytes()).hexdigest(), written

    first, path = render(tmp_path / "a")
    second, _ = render(tmp_path / "b")
    assert first == second
    assert path.read_bytes()[:6] == b"GIF89a"
    with pytest.raises(ValueError, match="fps"):
        save_gif(None, "x", fps=0, folder=tmp_path)
