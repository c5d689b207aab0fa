"""The k estimators of Eq 20 at the edges of double precision: a result out of range is refused, never inf."""

import pytest

from flexpanel.backbone.k import fit_k, k_mean_ratio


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
