"""The number rule of a cell: read_cells (a state machine over many cells) agrees with cell_problem (one cell)."""

import struct

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from flexpanel.data.numbers import WIDTH, cell_problem, read_cells, separated
from flexpanel.data.precision import decimals
from malformed import ALPHABET, cells

SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])

def same_float(a, b):
    return struct.pack("<d", a) == struct.pack("<d", b)


def check(texts, integer, positive):
    values, places, bad = read_cells(*separated(texts), integer=integer, positive=positive)
    for text, value, place, flagged in zip(texts, values, places, bad):
        stripped = text.strip()
        problem = cell_problem(stripped, integer, positive)
        assert flagged == (problem is not None), (text, problem)
        if problem is None:
            assert same_float(value, float(stripped)), (text, value)
            assert place == decimals(stripped), text


@SETTINGS
@given(texts=st.lists(cells, min_size=1, max_size=40), integer=st.booleans(), positive=st.booleans())
@example(texts=["174.06", " -120.79 ", "1_200", "\u0661\u0662", "\uff11", "+.5", "5.", "1e5", "1E-05"], integer=False,
         positive=False)
@example(texts=["3", "-3", "+3", " 3 ", "3.0", "1_0", "\uff13"], integer=True, positive=False)
def test_the_state_machine_reads_every_cell_as_the_rule_for_one_cell(texts, integer, positive):
    check(texts, integer, positive)


@SETTINGS
@given(texts=st.lists(st.text(ALPHABET + ",\n\r\"", max_size=WIDTH + 8), min_size=1, max_size=20))
def test_any_text_is_read_as_the_rule_says(texts):
    check([text.strip() for text in texts], False, False)  # as csv gives them: stripped, separators possible


@pytest.mark.parametrize("text", ["0." + "0" * 60 + "1", "1" * 60, " " * 45 + "12.5", "1e" + "0" * 50 + "3"])
def test_cells_longer_than_the_machine_reads_are_read_one_by_one(text):
    check([text, "1.5"], False, False)


def test_many_cells_in_blocks():
    rng = np.random.default_rng(1)
    texts = [f"{value:.{places}f}" for value, places in zip(rng.normal(0, 300, 100_000), rng.integers(0, 6, 100_000))]
    texts[77_777] = "7_7"
    values, places, bad = read_cells(*separated(texts))
    assert np.flatnonzero(bad).tolist() == [77_777]
    good = np.delete(np.arange(len(texts)), 77_777)
    assert values[good].tolist() == [float(texts[i]) for i in good]
    assert places[good].tolist() == [decimals(texts[i]) for i in good]


@SETTINGS
@given(mantissa=st.integers(10**14, 10**20), point=st.integers(0, 20), exponent=st.integers(-30, 30),
       sign=st.sampled_from(["", "-"]))
def test_long_mantissas_and_large_powers_are_rounded_as_float_rounds_them(mantissa, point, exponent, sign):
    text = str(mantissa)
    point = min(point, len(text))
    check([f"{sign}{text[:point]}.{text[point:]}", f"{sign}{text[:point]}.{text[point:]}e{exponent}"], False, False)


def test_positive_and_integer_columns():
    texts = ["1", "0", "-0", "-1", "0.0", "1.0", "+2", "1e0"]
    for integer in (False, True):
        for positive in (False, True):
            check(texts, integer, positive)
    assert read_cells(*separated(texts), positive=True)[2].tolist() == [False, True, True, True, True, False,
                                                                      False, False]
