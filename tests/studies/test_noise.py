"""The Monte Carlo of tracker noise and rounding: seeded, reproducible, and the right size."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, load_table1
from flexpanel.backbone.ik import ik_percent_errors
from flexpanel.studies.noise import noise_bands, rounding_montecarlo, tracker_noise_montecarlo

TABLE1 = load_table1()


def run(seed, n=300, **options):
    return tracker_noise_montecarlo(TABLE1, rng=np.random.default_rng(seed), n_samples=n, L_d=PAPER_L_D, **options)


def test_reproducible_for_a_seed_and_different_for_another():
    first, again, other = run(7), run(7), run(8)
    assert np.array_equal(first.error_a, again.error_a) and np.array_equal(first.k, again.k)
    assert not np.allclose(first.error_a, other.error_a)
    assert np.array_equal(first.nominal_a, other.nominal_a)  # the unperturbed errors do not depend on it
    rounding = [rounding_montecarlo(TABLE1, rng=np.random.default_rng(s), n_samples=50, L_d=PAPER_L_D) for s in (3, 3, 4)]
    assert np.array_equal(rounding[0].error_b, rounding[1].error_b)
    assert not np.array_equal(rounding[0].error_b, rounding[2].error_b)


def test_bad_input_is_named():
    with pytest.raises(TypeError, match="rng"):
        tracker_noise_montecarlo(TABLE1, rng=7, n_samples=10, L_d=PAPER_L_D)
    with pytest.raises(TypeError, match="n_samples must be an integer"):
        run(1, n=10.0)
    with pytest.raises(TypeError, match="refit_k must be True or False"):
        run(1, refit_k="no")
    with pytest.raises(ValueError, match="n_samples"):
        run(1, n=0)
    with pytest.raises(ValueError, match="sigma"):
        run(1, sigma=-0.25)
    with pytest.raises(ValueError, match="quantiles"):
        noise_bands(run(1, n=10), TABLE1, quantiles=(97.5, 2.5))


def test_nominal_errors_are_figure6_and_tiny_noise_leaves_them():
    beta = np.radians(TABLE1.beta_deg)
    tiny = run(1, n=20, sigma=1e-9)
    k = float(np.dot(beta, TABLE1.L_a - TABLE1.L_b) / np.dot(beta, beta))
    e_a, e_b = ik_percent_errors(TABLE1.x_M, TABLE1.z_M, beta, TABLE1.L_a, TABLE1.L_b, k=k, L_d=PAPER_L_D)
    assert tiny.nominal_k == pytest.approx(k, rel=1e-14)
    assert np.allclose(tiny.nominal_a, e_a, atol=1e-12) and np.allclose(tiny.nominal_b, e_b, atol=1e-12)
    assert np.abs(tiny.error_a - e_a).max() < 1e-6 and np.abs(tiny.k - k).max() < 1e-6


def test_spread_matches_linear_error_propagation():
    # With k fixed, error_a of one pose is a smooth function of the four tracker coordinates;
    # its standard deviation is sigma times the norm of its gradient (delta method).
    sigma, pose = 0.25, 4
    samples = run(11, n=20000, sigma=sigma, refit_k=False)
    row = TABLE1.iloc[pose]
    beta = np.radians(row.beta_deg)
    half = PAPER_L_D / 2
    points = np.array([row.x_M + half * np.sin(beta), row.z_M + half * np.cos(beta),
                       row.x_M - half * np.sin(beta), row.z_M - half * np.cos(beta)])

    def error(p):
        x_M, z_M = (p[0] + p[2]) / 2, (p[1] + p[3]) / 2
        tip = np.arctan((p[0] - p[2]) / (p[1] - p[3]))
        return ik_percent_errors(x_M, z_M, tip, row.L_a, row.L_b, k=samples.nominal_k, L_d=PAPER_L_D)[0]

    step = 1e-4
    gradient = [(error(points + step * e) - error(points - step * e)) / (2 * step) for e in np.eye(4)]
    expected = sigma * np.linalg.norm(gradient)
    assert samples.error_a[:, pose].std() == pytest.approx(expected, rel=0.03)
    assert samples.error_a[:, pose].mean() == pytest.approx(samples.nominal_a[pose], abs=3 * expected / np.sqrt(20000) + 1e-3)


def test_bands_and_probability():
    samples = run(5, n=400)
    bands = noise_bands(samples, TABLE1)
    assert np.allclose(bands.low_a_pct, np.percentile(samples.error_a, 2.5, axis=0))
    assert np.all(bands.low_b_pct <= bands.median_b_pct) and np.all(bands.median_b_pct <= bands.high_b_pct)
    assert samples.probability_under(np.inf) == 1.0 and samples.probability_under(0.0) == 0.0
    assert samples.probability_under(1.65) == pytest.approx(np.mean(samples.max_error < 1.65))


def test_rounding_stays_within_its_bound():
    rounding = rounding_montecarlo(TABLE1, rng=np.random.default_rng(2), n_samples=500, L_d=PAPER_L_D, refit_k=False)
    # 0.005 mm and 0.005 deg move the lengths by at most a few hundredths of a mm: well under 0.02 %.
    assert np.abs(rounding.error_a - rounding.nominal_a).max() < 0.02
    assert np.abs(rounding.error_b - rounding.nominal_b).max() < 0.02
