"""studies.k_model: the k of Eq 20 in the equilibrium model, its limits, symmetries and the result table."""

import numpy as np
import pandas as pd
import pytest

from flexpanel import PAPER_L_D, Geometry, calibrate_k, forward_kinematics, load_table1
from flexpanel.backbone.k import fit_k
from flexpanel.report.results import labelled_row, read_result, save_result
from flexpanel.studies import k_model
from flexpanel.studies.k_model import fit_k_growth, k_over_workspace, k_vs_stiffness_ratio, model_k, small_bend_k

L_D = PAPER_L_D
TABLE1 = load_table1()
L_A, L_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)
LENGTHS = np.array([150.0, 275.0, 400.0])


@pytest.mark.parametrize("geometry", [Geometry(), Geometry(stiffness_ratio=2.0),
                                      Geometry(base_clamp=20.0, platform_clamp=10.0)])
def test_small_bends_tend_to_L_d_when_the_platform_is_as_wide_as_the_rollers(geometry):
    # ΔL = L_d β to first order whenever |AB| = |CD|: the platform's tilt is all the length difference.
    np.testing.assert_allclose(small_bend_k(LENGTHS, L_d=L_D, geometry=geometry), L_D, rtol=1e-9)
    gaps = [np.abs(model_k(LENGTHS + d / 2, LENGTHS - d / 2, L_d=L_D, geometry=geometry) - L_D).max()
            for d in (8.0, 4.0, 2.0)]
    assert gaps[0] > gaps[1] > gaps[2] > 0
    assert gaps[1] / gaps[2] == pytest.approx(4.0, rel=0.05)  # k - L_d ~ beta^2


def test_a_platform_narrower_than_the_rollers_moves_the_small_bend_limit_off_L_d():
    limit = small_bend_k(LENGTHS, L_d=L_D, geometry=Geometry(platform_width=200.0))
    assert np.all((limit > 200.0) & (limit < L_D - 1.0))


def test_model_k_at_equal_lengths_is_the_limit_of_its_neighbours():
    nearby = model_k(LENGTHS + 1e-3, LENGTHS - 1e-3, L_d=L_D, geometry=Geometry(stiffness_ratio=0.5))
    np.testing.assert_allclose(model_k(LENGTHS, LENGTHS, L_d=L_D, geometry=Geometry(stiffness_ratio=0.5)), nearby,
                               rtol=1e-8)


def test_exchanging_the_panels_flips_beta_and_delta_L_and_keeps_k():
    curves = k_over_workspace(TABLE1.L_b.unique(), L_max=L_A.max(), L_d=L_D, n_points=11)
    up, down = (curves[curves.direction == sign].reset_index(drop=True) for sign in (1, -1))
    np.testing.assert_array_equal(up[["L_a", "L_b"]].to_numpy(), down[["L_b", "L_a"]].to_numpy())
    np.testing.assert_allclose(down.delta_L, -up.delta_L, atol=0)
    np.testing.assert_allclose(down.beta_deg, -up.beta_deg, atol=1e-9)
    np.testing.assert_allclose(down.k_mm_per_rad, up.k_mm_per_rad, rtol=1e-10)
    assert (up.beta_deg[up.delta_L > 0] > 0).all()
    np.testing.assert_allclose(model_k(L_B, L_A, L_d=L_D), model_k(L_A, L_B, L_d=L_D), rtol=1e-10)


def test_k_grows_with_the_bend():
    curves = k_over_workspace(TABLE1.L_b.unique(), L_max=L_A.max(), L_d=L_D, n_points=11, both_directions=False)
    for _, line in curves.groupby("L_short"):
        assert np.all(np.diff(line.beta_deg) > 0) and np.all(np.diff(line.k_mm_per_rad) > 0)
    at = k_model.model_k_at_poses(TABLE1, L_d=L_D)
    for _, series in at.groupby("series"):
        assert np.all(np.diff(series.model_k_mm_per_rad) > 0)
    assert at.model_k_mm_per_rad.max() - at.model_k_mm_per_rad.min() > 5.0  # not a constant at Table 1's inputs


def test_stiffness_ratio_one_is_the_default_model():
    np.testing.assert_array_equal(model_k(L_A, L_B, L_d=L_D, geometry=Geometry(stiffness_ratio=1.0)),
                                  model_k(L_A, L_B, L_d=L_D))
    one = k_vs_stiffness_ratio([1.0], 150.0, L_max=400.0, L_d=L_D, n_points=6)
    default = k_over_workspace(150.0, L_max=400.0, L_d=L_D, n_points=6)
    pd.testing.assert_frame_equal(one.drop(columns="stiffness_ratio"), default)


def test_inverting_the_stiffness_ratio_and_exchanging_the_panels_keeps_k():
    for ratio in (0.5, 2.0, 3.0):
        np.testing.assert_allclose(model_k(L_B, L_A, L_d=L_D, geometry=Geometry(stiffness_ratio=1 / ratio)),
                                   model_k(L_A, L_B, L_d=L_D, geometry=Geometry(stiffness_ratio=ratio)), rtol=1e-9)
    curves = k_vs_stiffness_ratio([0.5, 2.0], 150.0, L_max=400.0, L_d=L_D, n_points=6).set_index(
        ["stiffness_ratio", "direction"])
    np.testing.assert_allclose(curves.loc[(0.5, -1), "k_mm_per_rad"], curves.loc[(2.0, 1), "k_mm_per_rad"], rtol=1e-9)


def test_a_stiffer_shorter_panel_raises_k_at_large_bends_only():
    # At (400, 150) panel B is the shorter one; making it stiffer raises k, making it softer lowers it.
    ratios = np.array([0.25, 0.5, 1.0, 2.0, 4.0])
    large = model_k(400.0, 150.0, L_d=L_D, geometry=Geometry(stiffness_ratio=ratios))
    assert np.all(np.diff(large) > 0) and large[-1] - large[0] > 10.0
    small = model_k(151.0, 150.0, L_d=L_D, geometry=Geometry(stiffness_ratio=ratios))
    np.testing.assert_allclose(small, L_D, rtol=1e-5)


def test_the_model_fit_is_fit_k_on_the_model_poses():
    beta = forward_kinematics(L_A, L_B, L_d=L_D).beta
    assert k_model.model_k_fit(TABLE1, L_d=L_D) == pytest.approx(fit_k(L_A - L_B, beta), rel=1e-13)
    assert k_model.model_k_fit(TABLE1, L_d=L_D) > calibrate_k(TABLE1)


def test_by_series_is_k_by_series_with_the_model_beside_it():
    rows = k_model.model_k_by_series(TABLE1, L_d=L_D)
    assert rows["poses"].sum() == len(TABLE1)
    first = TABLE1[TABLE1.series == 1]
    beta = forward_kinematics(first.L_a.to_numpy(float), first.L_b.to_numpy(float), L_d=L_D).beta
    assert rows.loc[0, "model_k_mm_per_rad"] == pytest.approx(fit_k(first.L_a - first.L_b, beta), rel=1e-13)
    assert np.all(rows.std_error_mm_per_rad > 0) and np.all(np.diff(rows.std_error_mm_per_rad) > 0)  # smaller bends


def test_the_growth_fit_recovers_k0_and_k2_and_their_errors():
    beta = np.linspace(0.2, 1.2, 9)
    exact = fit_k_growth((205.0 + 7.0 * beta**2) * beta, beta)
    assert (exact.k0, exact.k2) == pytest.approx((205.0, 7.0), rel=1e-12)
    assert exact.k0_std_error < 1e-9 and exact.residual_sd < 1e-9
    rng = np.random.default_rng(3)
    fits = [fit_k_growth((205.0 + 7.0 * beta**2) * beta + rng.normal(0.0, 1.0, beta.size), beta) for _ in range(400)]
    k2 = np.array([fit.k2 for fit in fits])
    # the stated standard error is the scatter of the estimate over repeated noise
    assert np.std(k2) == pytest.approx(np.mean([fit.k2_std_error for fit in fits]), rel=0.15)
    assert abs(np.mean(k2) - 7.0) < 3 * np.std(k2) / np.sqrt(k2.size)


def test_the_growth_fit_of_a_constant_k_has_no_growth():
    beta = np.linspace(0.2, 1.2, 9)
    fit = fit_k_growth(L_D * beta, beta)
    assert fit.k0 == pytest.approx(L_D, rel=1e-12) and abs(fit.k2) < 1e-9


@pytest.fixture(scope="module")
def table():
    return k_model.k_model_table(TABLE1, L_d=L_D)


def test_the_table_rows_are_the_functions_values(table):
    def row(label):
        return labelled_row(table, "estimate", label, result="k_model")

    assert row(k_model.K_DATA).k_mm_per_rad == pytest.approx(calibrate_k(TABLE1), rel=1e-13)
    assert row(k_model.K_DATA).minus_data_in_se == 0.0
    assert row(k_model.K_CONSTANT_CURVATURE).k_mm_per_rad == pytest.approx(L_D, rel=1e-12)
    assert row(k_model.K_SMALL_BEND).k_mm_per_rad == pytest.approx(L_D, rel=1e-9)
    assert row(k_model.K_MODEL_FIT).k_mm_per_rad == pytest.approx(k_model.model_k_fit(TABLE1, L_d=L_D), rel=1e-13)
    k = model_k(L_A, L_B, L_d=L_D)
    smallest, largest = row(k_model.K_MODEL_SMALLEST), row(k_model.K_MODEL_LARGEST)
    assert smallest.k_mm_per_rad == k.min() and largest.k_mm_per_rad == k.max()
    assert (largest.L_a, largest.L_b) == (400.0, 150.0) and (smallest.L_a, smallest.L_b) == (200.0, 150.0)
    for ratio, label in k_model.K_STIFFNESS.items():
        expected = model_k(400.0, 150.0, L_d=L_D, geometry=Geometry(stiffness_ratio=ratio))
        assert row(label).k_mm_per_rad == pytest.approx(expected, rel=1e-12)
    assert row(k_model.K_STIFFNESS[1.0]).k_mm_per_rad == largest.k_mm_per_rad
    data_growth = fit_k_growth(L_A - L_B, np.radians(TABLE1.beta_deg.to_numpy()))
    model_growth = fit_k_growth(L_A - L_B, forward_kinematics(L_A, L_B, L_d=L_D).beta)
    for label, fit in ((k_model.K_DATA_GROWTH, data_growth), (k_model.K_MODEL_GROWTH, model_growth)):
        assert (row(label).k_mm_per_rad, row(label).k2_mm_per_rad3) == pytest.approx((fit.k0, fit.k2), rel=1e-12)
    assert row(k_model.K_DATA_GROWTH).k2_std_error_mm_per_rad3 == pytest.approx(data_growth.k2_std_error, rel=1e-12)
    assert table["estimate"].is_unique


def test_stored_table_is_a_fresh_one(table, tmp_path):
    stored = read_result("k_model")
    pd.testing.assert_frame_equal(stored, read_result("k_model", save_result(table, "k_model", tmp_path).parent),
                                  check_exact=False, rtol=1e-9)


def test_bad_inputs_are_refused_by_name():
    with pytest.raises(ValueError, match=r"L_a must be > 0 \(mm\)"):
        model_k(-1.0, 150.0, L_d=L_D)
    with pytest.raises(ValueError, match="L_d must be > 0"):
        model_k(200.0, 150.0, L_d=0.0)
    with pytest.raises(TypeError, match=r"L_b must be a real number"):
        model_k(200.0, "150", L_d=L_D)
    with pytest.raises(TypeError, match="geometry must be a flexpanel.Geometry"):
        model_k(200.0, 150.0, L_d=L_D, geometry={"platform_widht": 200.0})
    with pytest.raises(TypeError, match="platform_widht"):
        model_k(200.0, 150.0, L_d=L_D, platform_widht=200.0)
    with pytest.raises(ValueError, match="stiffness_ratio"):
        model_k(200.0, 150.0, L_d=L_D, geometry=Geometry(stiffness_ratio=-1.0))
    with pytest.raises(ValueError, match=r"no physical pose .* for L_a = 3000.0, L_b = 100.0"):
        model_k(3000.0, 100.0, L_d=L_D)  # the panel would cross itself
    with pytest.raises(ValueError, match="tilted"):
        model_k(250.0, 250.0, L_d=L_D, geometry=Geometry(stiffness_ratio=2.0, platform_width=200.0))
    with pytest.raises(ValueError, match="L_short must be < L_max for L_short = 400.0"):
        k_over_workspace([150.0, 400.0], L_max=400.0, L_d=L_D)
    with pytest.raises(ValueError, match="n_points must be an integer >= 2"):
        k_over_workspace(150.0, L_max=400.0, L_d=L_D, n_points=1)
    with pytest.raises(TypeError, match="platform_width must be a single number"):
        k_over_workspace(150.0, L_max=400.0, L_d=L_D, geometry=Geometry(platform_width=[200.0, 210.0]))
    with pytest.raises(TypeError, match="stiffness_ratio is varied by this function"):
        k_vs_stiffness_ratio([0.5], 150.0, L_max=400.0, L_d=L_D, geometry=Geometry(stiffness_ratio=2.0))
    with pytest.raises(ValueError, match="ratios must be > 0"):
        k_vs_stiffness_ratio([0.0, 1.0], 150.0, L_max=400.0, L_d=L_D)
    with pytest.raises(TypeError, match="stiffness_ratio is varied by this function"):
        k_model.k_model_table(TABLE1, L_d=L_D, geometry=Geometry(stiffness_ratio=2.0))
    with pytest.raises(ValueError, match="beta needs at least two distinct non-zero magnitudes"):
        fit_k_growth([50.0, -50.0, 0.0], [0.25, -0.25, 0.0])
    with pytest.raises(ValueError, match="delta_L must be 1-d with at least 3"):
        fit_k_growth([50.0, 100.0], [0.25, 0.5])
    with pytest.raises(ValueError, match="one length"):
        fit_k_growth([50.0, 100.0, 150.0], [0.25, 0.5, 0.7, 0.9])
    with pytest.raises(ValueError, match="poses has no column 'beta_deg'"):  # named, not a bare KeyError
        k_model.model_k_fit(TABLE1.drop(columns="beta_deg"), L_d=L_D)
    with pytest.raises(ValueError, match=r"poses column 'x_M': its largest \|value\|"):
        k_model.model_k_at_poses(TABLE1.assign(x_M=TABLE1.x_M / 1000), L_d=L_D)
    with pytest.raises(TypeError, match="poses must be a pandas DataFrame"):
        k_model.k_model_table(TABLE1.to_numpy(), L_d=L_D)
