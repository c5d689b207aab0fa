"""Numbers the paper states: its parameters (``data/parameters.csv``) and the values of its claims (``data/claims.csv``).

Nothing is read at import: each function reads its file when called (the parameters
once, then from a cache).
"""

from __future__ import annotations

from functools import lru_cache

import pandas as pd

from .numbers import cell_problem
from .paths import DATA_DIR
from .perturbation import perturbed
from .tables import read_text_table

__all__ = ["paper_parameter", "paper_count", "paper_value", "claims", "claim_criteria", "errata_templates",
           "errata_phrases", "ERRATA_TEMPLATE_COLUMNS"]

#: The columns of ``data/errata.csv``: the template's id, then one template per column of the errata table.
ERRATA_TEMPLATE_COLUMNS = ("id", "severity", "where", "printed", "consistent", "evidence", "decidable", "notebook")

_TO_MM = {"m": 1000.0, "mm": 1.0}


@lru_cache(maxsize=None)
def paper_parameter(name):
    """A length stated in the paper, from ``data/parameters.csv``, in mm.

    >>> paper_parameter("L_d")  # "L_d = 0.21 m" (Section 5)
    210.0

    Raises
    ------
    ValueError
        If the parameter is not in the file or its unit is not a length.
    """
    path, table = _parameters(name)
    unit = table.loc[name, "unit"]
    if unit not in _TO_MM:
        raise ValueError(f"{path}: parameter {name!r} has unit {unit!r}, not one of {list(_TO_MM)}")
    return float(perturbed(_number(path, name, table.loc[name, "value"]) * _TO_MM[unit], f"parameters.csv:{name}"))


def _parameters(name):
    """(path, ``data/parameters.csv`` indexed by name, every cell as text); ValueError for an unknown ``name``."""
    path = DATA_DIR / "parameters.csv"
    table = read_text_table(path, columns=["name", "value", "unit"]).set_index("name")
    if not isinstance(name, str) or name not in table.index:
        raise ValueError(f"{path}: no parameter {name!r}; known: {list(table.index)}")
    return path, table


def _number(path, name, text, integer=False):
    """A parameter's value by the rule of :func:`flexpanel.read_table` (ASCII digits, finite); ValueError naming it."""
    problem = cell_problem(text.strip(), integer=integer)
    if problem:
        raise ValueError(f"{path}: parameter {name!r}, column 'value': {text!r} {problem}")
    return float(text)


def paper_count(name):
    """A count stated in the paper, from ``data/parameters.csv`` (unit ``count``), as an int.

    >>> paper_count("panel_materials")  # both panels carbon fibre (Section 2)
    1

    Raises
    ------
    ValueError
        If the parameter is not in the file or is not a count.
    """
    path, table = _parameters(name)
    if table.loc[name, "unit"] != "count":
        raise ValueError(f"{path}: parameter {name!r} has unit {table.loc[name, 'unit']!r}, not 'count'")
    return int(_number(path, name, table.loc[name, "value"], integer=True))


def claim_criteria():
    """This project's criterion for each claim (``data/claim_criteria.csv``), indexed by ``id``.

    Columns ``short`` (a label), ``criterion`` (the rule, in words), ``threshold`` (float,
    nan where the row is an extension without a bound of its own) and ``unit``.

    Raises
    ------
    ValueError
        Naming the file, the line, the row and the cell, for a threshold that is not a number
        written with the ASCII digits (the rule of :func:`flexpanel.read_table`).
    """
    return read_text_table(DATA_DIR / "claim_criteria.csv", columns=["id", "short", "criterion", "unit"],
                           numeric=["threshold"], key="id", row_name="claim").set_index("id")


def claims():
    """The paper's claims (``data/claims.csv``), indexed by ``id``, every column as text."""
    return pd.read_csv(DATA_DIR / "claims.csv", dtype=str, keep_default_na=False).set_index("id")


def paper_value(claim_id):
    """The number the paper states for one of its claims (``data/claims.csv``), as a float.

    >>> paper_value("ik_under_2pct")  # "less than 2% error", in percent
    2.0

    Raises
    ------
    ValueError
        If the claim is unknown or the paper states no number for it.
    """
    table = claims()
    path = DATA_DIR / "claims.csv"
    if claim_id not in table.index:
        raise ValueError(f"{path}: no claim {claim_id!r}; known: {list(table.index)}")
    text = table.loc[claim_id, "paper_value"]
    if cell_problem(text.strip()):
        raise ValueError(f"{path}: claim {claim_id!r} has no numeric paper_value ({text!r})")
    return float(text)


def errata_templates():
    """This project's wording of each erratum (``data/errata.csv``), in the order of the errata, every column as text.

    One row per template, indexed by ``id``: columns ``severity``, ``where``,
    ``printed``, ``consistent``, ``evidence``, ``decidable`` and ``notebook``, each a
    template whose placeholders ``{{name}}`` (or ``{{name:format}}``) and conditions
    ``[[flag|text]]`` (``[[!flag|text]]``) :mod:`flexpanel.report.templates` fills from
    the results.

    Raises
    ------
    ValueError
        Naming the file and what is wrong: a missing column, a repeated or empty id.
    """
    path = DATA_DIR / "errata.csv"
    table = pd.read_csv(path, dtype=str, keep_default_na=False)
    missing = [column for column in ERRATA_TEMPLATE_COLUMNS if column not in table.columns]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}")
    repeated = table["id"][table["id"].duplicated() | (table["id"] == "")].tolist()
    if repeated:
        raise ValueError(f"{path}: empty or repeated id(s) {repeated}")
    return table.set_index("id")[list(ERRATA_TEMPLATE_COLUMNS[1:])]


def errata_phrases():
    """The phrases that the errata's templates repeat per item (``data/errata_phrases.csv``): id -> template."""
    path = DATA_DIR / "errata_phrases.csv"
    table = pd.read_csv(path, dtype=str, keep_default_na=False)
    repeated = table["id"][table["id"].duplicated()].tolist()
    if repeated:
        raise ValueError(f"{path}: repeated id(s) {repeated}")
    return dict(zip(table["id"], table["text"]))
