"""Figures at a stated precision: data that differ in their last bits give the same files."""

import io

import matplotlib
import numpy as np
import pytest

from flexpanel.viz.precision import at_stated_precision, log10_values
from flexpanel.viz.style import _METADATA

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def draw(relative, round_first=True):
    """PNG and PDF bytes of a figure with every kind of artist, its data scaled by (1 + relative)."""
    grow = 1 + relative
    fig, (ax, other) = plt.subplots(1, 2)
    ax.plot(np.array([1.0, 2.0]) * grow, np.array([3.0, 4.1]) * grow)
    ax.scatter([1.3 * grow], [2.1 * grow], c=[0.3 * grow], cmap="viridis")
    ax.fill_between(np.array([1.0, 2.0]) * grow, np.array([0.0, 1.0]) * grow)
    ax.errorbar([1.1 * grow], [1.2 * grow], yerr=[0.1 * grow])
    ax.bar([1.5 * grow], [2.0 * grow], width=0.2)
    ax.text(1.1 * grow, 1.2 * grow, "a")
    ax.annotate("b", (1.0 * grow, 2.0 * grow), xytext=(1.5 * grow, 2.5 * grow), arrowprops={})
    ax.axvline(1.01 * grow)
    z = np.add.outer(np.arange(6.0), np.arange(6.0) ** 1.5) / 7 * grow
    contours = other.contour(z, levels=4)
    other.clabel(contours)
    image = other.imshow(z, extent=(0, 3, 0, 3), alpha=0.5)
    fig.colorbar(image)
    fig.tight_layout()  # a layout computed once, from the unrounded limits
    if round_first:
        at_stated_precision(fig)
    files = {}
    for fmt in ("png", "pdf"):
        buffer = io.BytesIO()
        fig.savefig(buffer, format=fmt, metadata=_METADATA[fmt])
        files[fmt] = buffer.getvalue()
    plt.close(fig)
    return files


RELATIVE = (3e-15, -7e-14, 3e-13, 5e-13, -1e-12, 2e-11)  # differences of the size another machine's last bits make


def test_last_bits_do_not_change_a_byte():
    reference = draw(0.0)
    assert all(draw(relative) == reference for relative in RELATIVE)


def test_without_the_rounding_they_do():
    # The test above could fail: the same figures, saved without rounding, differ.
    reference = draw(0.0, round_first=False)["png"]
    assert any(draw(relative, round_first=False)["png"] != reference for relative in RELATIVE)


def test_a_real_difference_still_shows():
    assert draw(0.0)["png"] != draw(1e-3)["png"]


def test_log10_values_floor_and_step():
    assert log10_values([1e-3, 2e-12], floor=1e-9).tolist() == [-3.0, -9.0]
    assert log10_values([3.1e-5 * (1 + 1e-12)], step=0.02).tolist() == log10_values([3.1e-5], step=0.02).tolist()
    with np.errstate(divide="ignore"):
        assert np.isneginf(log10_values([0.0]))[0]


@pytest.mark.parametrize("scale", ["log", "symlog"])
def test_a_logarithmic_axis_is_left_alone(scale):
    fig, ax = plt.subplots()
    line, = ax.plot([1.0, 10.0], [1.0 + 1e-13, 100.0])
    ax.set_yscale(scale)
    at_stated_precision(fig)
    assert line.get_ydata()[0] == 1.0 + 1e-13
    plt.close(fig)
