"""The mobility count of Section 3: the planar Grübler–Kutzbach criterion (Eq 11).

The paper replaces each sliding flexible panel by a PRR chain (the 2R pseudo-rigid-body
model: a prismatic pair for the actuator's sliding, one revolute pair for the bending
deflection and one for the bending curvature) and counts the degrees of freedom of the
resulting closed chain, Figure 3. Here that model is data (:data:`FIGURE3_PRBM`): its
pairs, their kinds and the two bodies each one joins; the numbers n and P_L of Eq 11 are
counted from it, not typed in.
"""

from __future__ import annotations

from typing import NamedTuple

import pandas as pd

from .._checks import count

__all__ = ["mobility", "Pair", "FIGURE3_PRBM", "GROUND", "count_links_and_pairs", "mechanism_mobility", "single_loop",
           "TEXTBOOK_MECHANISMS", "FIGURE3_LABEL", "mobility_table"]

#: Name of the fixed body (frame, rollers and actuator housings) in the models below.
GROUND = "ground"

#: Pair kinds: lower pairs (surface contact, one relative DOF in the plane) and the
#: higher pair (point or line contact, two relative DOFs in the plane).
LOWER_PAIRS = {"R": "revolute", "P": "prismatic"}
HIGHER_PAIRS = {"H": "higher pair (cam, gear tooth, rolling contact)"}


def mobility(n_links, n_lower_pairs, n_higher_pairs=0):
    """Degrees of freedom of a planar mechanism, D_f = 3n - 2 P_L - P_H (Eq 11).

    Each moving rigid body in the plane has 3 DOFs; each lower pair (revolute R or
    prismatic P) removes 2 of them and each higher pair removes 1. The paper's Eq 11 is
    this count without higher pairs.

    Parameters
    ----------
    n_links : int
        Number of MOVING links (the fixed frame is not counted; the paper's n = 5).
    n_lower_pairs : int
        Number of lower pairs P_L (revolute or prismatic joints).
    n_higher_pairs : int, optional
        Number of higher pairs P_H.

    Returns
    -------
    int
        D_f. It can be negative (a preloaded, statically indeterminate structure); it
        ignores special geometry (parallel links, redundant constraints), as the
        criterion always does.

    Raises
    ------
    TypeError
        If a count is not an integer (``int`` or a numpy integer; ``5.0`` and ``True``
        are refused).
    ValueError
        If a count is negative.

    Examples
    --------
    >>> mobility(5, 6)        # the paper's Eq 11: n = 5, P_L = 6
    3
    >>> mobility(3, 4)        # four-bar linkage
    1
    >>> mobility(2, 2, 1)     # cam with a pivoted follower
    1
    """
    n = count("n_links", n_links)
    p_lower = count("n_lower_pairs", n_lower_pairs)
    p_higher = count("n_higher_pairs", n_higher_pairs)
    return 3 * n - 2 * p_lower - p_higher


class Pair(NamedTuple):
    """One kinematic pair of a planar mechanism: its name, kind and the two bodies it joins."""

    name: str
    kind: str  # "R", "P" (lower) or "H" (higher)
    body_1: str
    body_2: str
    meaning: str = ""


#: The 2R pseudo-rigid-body model of Figure 3 (Section 3): five rigid parts and six lower
#: pairs. Each panel is a PRR chain: the P pair is its sliding through the rollers,
#: driven by its linear actuator (pairs a and f), the first R pair its bending deflection
#: and the second R pair its bending curvature (pairs b to e). Part 3 is the moving
#: platform, which closes the loop between the two chains.
FIGURE3_PRBM = (
    Pair("a", "P", GROUND, "part 1", "top panel A slides through its rollers (actuator A)"),
    Pair("b", "R", "part 1", "part 2", "bending deflection of panel A"),
    Pair("c", "R", "part 2", "part 3", "bending curvature of panel A, at the platform"),
    Pair("d", "R", "part 3", "part 4", "bending curvature of panel B, at the platform"),
    Pair("e", "R", "part 4", "part 5", "bending deflection of panel B"),
    Pair("f", "P", "part 5", GROUND, "bottom panel B slides through its rollers (actuator B)"),
)


def count_links_and_pairs(pairs, ground=GROUND):
    """Count the moving links and the lower and higher pairs of a mechanism given as data.

    Parameters
    ----------
    pairs : sequence of Pair
        Every kinematic pair, naming the two bodies it joins.
    ground : str, optional
        Name of the fixed body, which is not counted as a link.

    Returns
    -------
    dict
        ``n_links`` (moving bodies), ``n_lower_pairs``, ``n_higher_pairs`` and
        ``links`` (the moving bodies' names, sorted).

    Raises
    ------
    ValueError
        For an unknown pair kind, a pair joining a body to itself, a repeated pair name,
        no ground, or a mechanism whose bodies are not all connected to the ground.

    Examples
    --------
    >>> counts = count_links_and_pairs(FIGURE3_PRBM)
    >>> counts["n_links"], counts["n_lower_pairs"], counts["n_higher_pairs"]
    (5, 6, 0)
    """
    pairs = tuple(pairs)
    if not pairs:
        raise ValueError("pairs must not be empty")
    names = [p.name for p in pairs]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"pairs: repeated pair name(s) {repeated}")
    neighbours = {}
    for p in pairs:
        if p.kind not in LOWER_PAIRS and p.kind not in HIGHER_PAIRS:
            raise ValueError(f"pair {p.name!r}: kind {p.kind!r} is not one of R, P, H")
        if p.body_1 == p.body_2:
            raise ValueError(f"pair {p.name!r} joins body {p.body_1!r} to itself")
        neighbours.setdefault(p.body_1, set()).add(p.body_2)
        neighbours.setdefault(p.body_2, set()).add(p.body_1)
    if ground not in neighbours:
        raise ValueError(f"ground {ground!r} is joined by no pair")
    # Grübler's count assumes one mechanism: every body must hang on the ground.
    reached, todo = {ground}, [ground]
    while todo:
        for other in neighbours[todo.pop()] - reached:
            reached.add(other)
            todo.append(other)
    loose = sorted(set(neighbours) - reached)
    if loose:
        raise ValueError(f"bodies {loose} are not connected to the ground {ground!r}")
    links = sorted(set(neighbours) - {ground})
    return {
        "n_links": len(links),
        "n_lower_pairs": sum(p.kind in LOWER_PAIRS for p in pairs),
        "n_higher_pairs": sum(p.kind in HIGHER_PAIRS for p in pairs),
        "links": links,
    }


def mechanism_mobility(pairs, ground=GROUND):
    """D_f (Eq 11) of a mechanism given as a list of pairs, counted from the data.

    Examples
    --------
    >>> mechanism_mobility(FIGURE3_PRBM)      # the paper's D_f = 3
    3
    >>> four_bar = [Pair("1", "R", "ground", "crank"), Pair("2", "R", "crank", "coupler"),
    ...             Pair("3", "R", "coupler", "rocker"), Pair("4", "R", "rocker", "ground")]
    >>> mechanism_mobility(four_bar)
    1
    """
    counts = count_links_and_pairs(pairs, ground)
    return mobility(counts["n_links"], counts["n_lower_pairs"], counts["n_higher_pairs"])


def single_loop(kinds):
    """A single closed loop of pairs of the given kinds ("R", "P"), from the ground back to the ground.

    >>> mechanism_mobility(single_loop("RRRR"))   # a four-bar linkage
    1
    """
    bodies = [GROUND] + [f"link {i}" for i in range(1, len(kinds))] + [GROUND]
    return [Pair(str(i), kind, bodies[i], bodies[i + 1]) for i, kind in enumerate(kinds)]


#: Row label of the paper's model in :func:`mobility_table` (read by the report).
FIGURE3_LABEL = "Figure 3 model (PRRRRP)"
#: Textbook mechanisms whose mobility is known, each a single loop of pairs.
TEXTBOOK_MECHANISMS = {"four-bar linkage (RRRR)": "RRRR", "slider-crank (RRRP)": "RRRP",
                       "five-bar linkage (RRRRR)": "RRRRR", "triangle: a structure (RRR)": "RRR"}


def mobility_table():
    """Eq 11 counted on textbook mechanisms and on the Figure 3 model (``figures/mobility.csv``).

    Returns
    -------
    pandas.DataFrame
        ``mechanism`` (the Figure 3 row is labelled :data:`FIGURE3_LABEL`), ``n_links``,
        ``n_lower_pairs``, ``n_higher_pairs``, ``D_f``.

    Examples
    --------
    >>> int(mobility_table().set_index("mechanism").loc[FIGURE3_LABEL, "D_f"])
    3
    """
    mechanisms = {name: single_loop(kinds) for name, kinds in TEXTBOOK_MECHANISMS.items()}
    mechanisms[FIGURE3_LABEL] = list(FIGURE3_PRBM)
    rows = []
    for name, pairs in mechanisms.items():
        counts = count_links_and_pairs(pairs)
        rows.append({"mechanism": name, "n_links": counts["n_links"], "n_lower_pairs": counts["n_lower_pairs"],
                     "n_higher_pairs": counts["n_higher_pairs"], "D_f": mechanism_mobility(pairs)})
    return pd.DataFrame(rows)
