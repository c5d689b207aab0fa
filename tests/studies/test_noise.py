"""The Monte Carlo of tracker noise and rounding: seeded, reproducible, and the right size."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, load_table1
from flexpanel.backbone.ik import ik_percent_errors
from flexpanel.studies.noise import (noise_bands, noise_level_sweep, noise_summary, noise_table, rounding_montecarlo,
                                    tracker_noise_montecarlo)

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


@pytest.mark.parametrize("sigma, error, message", [
    (1e6, ValueError, r"sigma = 1000000.0 mm is too large for these poses: Eq 10 takes z_A - z_B > 0, and its "
                      r"smallest value here, 83.54 mm, .* so sigma <= 11.81 mm"),
    (12.0, ValueError, r"sigma = 12.0 mm is too large"),
    (np.inf, ValueError, r"sigma must be finite"),
    (np.nan, ValueError, r"sigma must be finite"),
    (-0.25, ValueError, r"sigma must be >= 0 \(mm\); got sigma = -0.25"),
    ("0.25", TypeError, r"sigma must be a real number"),
    ([0.25, 0.5], TypeError, r"sigma must be a single number"),
])
def test_sigma_is_checked_by_name_before_any_sample(sigma, error, message):
    # Far too large a noise used to surface as an IK error about a perturbed x_M the caller never gave.
    with pytest.raises(error, match=message):
        run(1, n=10, sigma=sigma)


def test_no_noise_gives_the_nominal_errors_and_the_largest_sigma_runs():
    still = run(1, n=5, sigma=0.0)  # the end points and back (Eqs 9-10): equal to round-off
    np.testing.assert_allclose(still.error_a, np.broadcast_to(still.nominal_a, still.error_a.shape), rtol=0, atol=1e-9)
    assert run(1, n=50, sigma=11.8).max_error.shape == (50,)


@pytest.mark.parametrize("table, error, message", [
    (TABLE1.to_numpy(), TypeError, r"table1 must be a pandas DataFrame"),
    (TABLE1.iloc[:0], ValueError, r"table1 has no row"),
    (TABLE1.assign(x_M=TABLE1.x_M / 1000), ValueError, r"table1 column 'x_M': its largest \|value\|"),
    (TABLE1.assign(beta_deg=TABLE1.beta_deg.where(TABLE1.index != 4, np.nan)), ValueError,
     r"table1 column 'beta_deg', row 4 \(by position\): nan is not finite"),
])
def test_a_bad_table_is_named_before_any_sample(table, error, message):
    with pytest.raises(error, match=message):
        tracker_noise_montecarlo(table, rng=np.random.default_rng(1), n_samples=10, L_d=PAPER_L_D)
    with pytest.raises(error, match=message):
        rounding_montecarlo(table, rng=np.random.default_rng(1), n_samples=10, L_d=PAPER_L_D)


def test_the_rounding_run_needs_the_printed_decimals():
    bare = TABLE1.copy()
    bare.attrs = {}
    with pytest.raises(ValueError, match=r"table1.attrs\['decimals'\] must give the printed decimals"):
        rounding_montecarlo(bare, rng=np.random.default_rng(1), n_samples=10, L_d=PAPER_L_D)


def test_the_tables_of_runs_check_their_arguments():
    one = run(1, n=10)
    with pytest.raises(TypeError, match="run must be a PerturbedErrors"):
        noise_bands({"k": 1}, TABLE1)
    with pytest.raises(ValueError, match="quantiles must be two numbers"):
        noise_bands(one, TABLE1, quantiles=(2.5,))
    with pytest.raises(ValueError, match="table1 has 3 poses and run 15"):
        noise_bands(one, TABLE1.iloc[:3])
    with pytest.raises(TypeError, match=r"runs\['a'\] must be a PerturbedErrors"):
        noise_summary({"a": None}, sigma=0.25, seed=1, limit=2.0)
    with pytest.raises(ValueError, match="limit must be > 0"):
        noise_summary({"a": one}, sigma=0.25, seed=1, limit=0.0)
    with pytest.raises(ValueError, match=r"levels must be finite"):
        noise_level_sweep(TABLE1, [0.25, np.nan], seed=1, n_samples=10, L_d=PAPER_L_D, limit=2.0)
    bands = noise_bands(one, TABLE1)
    with pytest.raises(ValueError, match="bands has 15 rows and rounding_bands 3"):
        noise_table(bands, bands.iloc[:3])
