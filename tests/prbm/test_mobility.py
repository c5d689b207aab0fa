"""Tests of the Grübler–Kutzbach count (Eq 11) and of the Figure 3 model as data."""

import numpy as np
import pytest

from flexpanel.prbm.mobility import (
    FIGURE3_PRBM,
    GROUND,
    Pair,
    count_links_and_pairs,
    mechanism_mobility,
    mobility,
    mobility_table,
    single_loop,
)


def chain(kinds, closed=True):
    """A single loop (flexpanel's single_loop) or an open chain of pairs with the given kinds, from the ground."""
    if closed:
        return single_loop(kinds)
    bodies = [GROUND] + [f"link {i}" for i in range(1, len(kinds) + 1)]
    return [Pair(str(i), k, bodies[i], bodies[i + 1]) for i, k in enumerate(kinds)]


@pytest.mark.parametrize(
    "name, pairs, expected",
    [
        ("four-bar linkage", chain("RRRR"), 1),
        ("slider-crank", chain("RRRP"), 1),
        ("five-bar linkage", chain("RRRRR"), 2),
        ("three-bar truss (a structure)", chain("RRR"), 0),
        ("open 2R arm", chain("RR", closed=False), 2),
        ("the paper's Figure 3 model", FIGURE3_PRBM, 3),
    ],
)
def test_textbook_mechanisms(name, pairs, expected):
    assert mechanism_mobility(pairs) == expected, name


def test_counts_against_known_textbook_numbers():
    # Known (n, P_L, P_H) -> D_f, worked independently of the data form.
    assert mobility(3, 4) == 1  # four-bar
    assert mobility(4, 5) == 2  # five-bar
    assert mobility(2, 3) == 0  # triangle
    assert mobility(5, 7) == 1  # Watt / Stephenson six-bar
    assert mobility(2, 2, 1) == 1  # cam and pivoted follower
    assert mobility(3, 5) == -1  # overconstrained: a preloaded structure


def test_figure3_counts_match_the_paper_text():
    counts = count_links_and_pairs(FIGURE3_PRBM)
    assert counts["n_links"] == 5 and counts["n_lower_pairs"] == 6 and counts["n_higher_pairs"] == 0
    kinds = {p.name: p.kind for p in FIGURE3_PRBM}
    # Paper: "two planar prismatic pairs (pair a and pair f) and four revolute pairs (pair b to pair e)".
    assert kinds == {"a": "P", "b": "R", "c": "R", "d": "R", "e": "R", "f": "P"}
    # Each panel is a PRR chain from the ground to the platform (part 3).
    assert [p.body_2 for p in FIGURE3_PRBM[:3]] == ["part 1", "part 2", "part 3"]
    assert [p.body_1 for p in FIGURE3_PRBM[3:]] == ["part 3", "part 4", "part 5"]


def test_numpy_integers_accepted():
    assert mobility(np.int64(5), 6, np.int64(0)) == 3


@pytest.mark.parametrize("args, name", [((-1, 2), "n_links"), ((3, -4), "n_lower_pairs"), ((3, 4, -1), "n_higher_pairs")])
def test_negative_counts_raise(args, name):
    with pytest.raises(ValueError, match=name):
        mobility(*args)


@pytest.mark.parametrize(
    "args, name",
    [((5.0, 6), "n_links"), ((-1.0, 6), "n_links"), ((2.5, 1), "n_links"), ((3, "4"), "n_lower_pairs"),
     ((True, 1), "n_links"), ((3, 4, float("nan")), "n_higher_pairs"), ((None, 4), "n_links")],
)
def test_counts_that_are_not_integers_raise(args, name):
    with pytest.raises(TypeError, match=f"{name} must be an integer"):
        mobility(*args)


def test_bad_models_raise():
    with pytest.raises(ValueError, match="kind"):
        count_links_and_pairs([Pair("a", "Q", GROUND, "x")])
    with pytest.raises(ValueError, match="itself"):
        count_links_and_pairs([Pair("a", "R", "x", "x"), Pair("b", "R", GROUND, "x")])
    with pytest.raises(ValueError, match="repeated"):
        count_links_and_pairs([Pair("a", "R", GROUND, "x"), Pair("a", "R", "x", "y")])
    with pytest.raises(ValueError, match="not connected"):
        count_links_and_pairs([Pair("a", "R", GROUND, "x"), Pair("b", "R", "y", "z")])
    with pytest.raises(ValueError, match="ground"):
        count_links_and_pairs([Pair("a", "R", "x", "y")])
    with pytest.raises(ValueError, match="empty"):
        count_links_and_pairs([])


def test_mobility_table_counts_from_the_data():
    table = mobility_table().set_index("mechanism")
    assert table.loc["Figure 3 model (PRRRRP)", ["n_links", "n_lower_pairs", "D_f"]].tolist() == [5, 6, 3]
    assert table.loc["four-bar linkage (RRRR)", "D_f"] == 1 and table.loc["triangle: a structure (RRR)", "D_f"] == 0
