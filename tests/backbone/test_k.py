"""The k estimators of Eq 20 at the edges of double precision: a result out of range is refused, never inf."""

import pytest

from flexpanel import load_table1
from flexpanel.backbone.k import calibrate_k, fit_k, k_mean_ratio


@pytest.mark.parametrize("delta_L, beta", [([50.0, 100.0], [1.7976931348623153e308, 1.0]),
                                            ([1e300, 1e300], [1e-300, 1.0])])
def test_a_mean_ratio_out_of_range_is_refused_by_name(delta_L, beta):
    # A scaled ratio overflows for betas 308 decades apart, or the mean does once scaled back (extreme inputs of the
    # property tests).
    with pytest.raises(ValueError, match="the mean ratio"):
        k_mean_ratio(delta_L, beta)


def test_ordinary_values_are_unchanged():
    assert k_mean_ratio([50.0, 100.0], [0.25, 0.4]) == pytest.approx(225.0)
    assert fit_k([50.0, 100.0], [0.25, 0.5]) == pytest.approx(200.0)


def test_a_beta_that_underflows_when_scaled_is_refused():
    # beta 323 decades below the largest one scales to 0: the ratio is refused, not a divide-by-zero warning
    with pytest.raises(ValueError, match="the mean ratio"):
        k_mean_ratio([50.0, 100.0], [5.67251933470834e278, 1.401298464324817e-45])


@pytest.mark.parametrize("edit, error, message", [
    (lambda t: t.to_numpy(), TypeError, r"poses must be a pandas DataFrame .*; got ndarray"),
    (lambda t: t.iloc[:0], ValueError, r"poses has no row: k of Eq 20 is fitted to one pose or more"),
    (lambda t: t.drop(columns="beta_deg"), ValueError, r"poses has no column 'beta_deg'"),
    (lambda t: t.assign(beta_deg=t.beta_deg.astype(str)), TypeError, r"poses column 'beta_deg' holds str values"),
    (lambda t: t.assign(L_b=t.L_b.where(t.index != 2, float("nan"))), ValueError,
     r"poses column 'L_b', row 2 \(by position\): nan is not finite"),
])
def test_calibrate_k_refuses_a_bad_pose_table_by_name(edit, error, message):
    with pytest.raises(error, match=message):
        calibrate_k(edit(load_table1()))
