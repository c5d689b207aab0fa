"""The errata: each error of the paper, what is printed, what is consistent, the evidence, whether decidable.

The wording is data: one template per erratum in ``data/errata.csv`` (and the phrases it
repeats per item in ``data/errata_phrases.csv``), filled by :mod:`.templates` with the
numbers of the result tables that the notebooks wrote (:mod:`flexpanel.report.results`),
and with the paper's printed numbers read from ``data/`` at their printed decimals.
What fills each template is read by one function of :mod:`.errata_section4` (Table 1,
Eqs 12-18, Tables 2-6, Sections 4-5) or :mod:`.errata_section2` (Sections 1-2): nothing
is computed here or there; every number was computed by the study that built its
table. A template whose function finds nothing in the results gives no row.

``severity`` says what a careful reader would call it: an ``error`` (a wrong number,
formula, domain, count or statement) or a ``minor error`` (a wrong word, symbol or
reference on which nothing computed depends). Loose wording that is not wrong is not
listed.

``decidable`` says whether the paper's own numbers and text decide the erratum:
``"yes"``; :data:`AMBIGUOUS` where two printed numbers disagree and nothing else the
paper prints tells which of them is wrong; ``"not decidable: ..."`` where the text
cannot tell at all. Where it can be, it is computed from the results (Table 1's ratio
against β, the sources of the cells of Tables 2-6, the unit dependence of Eq 18).

Counts of cells of Tables 2-6 are out of the 90 printed cells (15 rows x 6 columns,
ΔL included): this project counts every printed number.

Claims of the paper that are not misprints (the end force along X_1 only, k "depending
on the material", "full pose control") are in the claims table
(:mod:`flexpanel.report.claims`), not here.
"""

from __future__ import annotations

import pandas as pd

from ..backbone.tables import SOURCE_MISPRINT
from ..data import errata_templates
from .errata_section2 import BUILDERS as SECTION2
from .errata_section4 import BUILDERS as SECTION4
from .evidence import long_cells
from .templates import fill

__all__ = ["errata_table", "errata_reading", "DECIDABLE_YES", "AMBIGUOUS", "NOT_DECIDABLE", "ERRATA_COLUMNS",
           "SEVERITIES", "BUILDERS"]

#: Values of the column ``decidable``.
DECIDABLE_YES = "yes"
AMBIGUOUS = "ambiguous: the paper's numbers cannot tell which of the two is wrong"
NOT_DECIDABLE = "not decidable"
#: Values of the column ``severity``.
SEVERITIES = ("error", "minor error")
#: The columns of :func:`errata_table`.
ERRATA_COLUMNS = ("where", "printed", "consistent", "evidence", "decidable", "severity", "notebook")
#: Template id of ``data/errata.csv`` -> the function that reads the values its template names.
BUILDERS = {**SECTION4, **SECTION2}
#: Values every template may name.
_COMMON = {"yes": DECIDABLE_YES, "ambiguous": AMBIGUOUS, "not_decidable": NOT_DECIDABLE}


def _instances(template_id, results):
    """The values of every erratum of one template (none, one or several)."""
    if template_id not in BUILDERS:
        raise ValueError(f"data/errata.csv: template {template_id!r} has no function reading its values; "
                         f"known: {sorted(BUILDERS)}")
    found = BUILDERS[template_id](results)
    return found if isinstance(found, list) else [] if found is None else [found]


def errata_table(results=None):
    """Every error found in the paper, with evidence read from the results, and whether it is decidable.

    Parameters
    ----------
    results : mapping of str to pandas.DataFrame, optional
        The result tables by name (:class:`flexpanel.report.results.Results`; default:
        those in ``figures/``).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`ERRATA_COLUMNS`: ``where``, ``printed`` (the paper's words or
        formula, and where it had to be re-read to be evaluated), ``consistent``,
        ``evidence`` (every number computed), ``decidable`` (:data:`DECIDABLE_YES`,
        :data:`AMBIGUOUS` or ``"not decidable: ..."``), ``severity`` (one of
        :data:`SEVERITIES`) and ``notebook``; one row per erratum, numbered from 1, in
        the order of ``data/errata.csv``. An erratum whose discrepancy the results do not
        show is not listed.
    """
    from .results import Results

    results = Results() if results is None else results
    templates = errata_templates()
    missing = sorted(set(BUILDERS) - set(templates.index))
    if missing:
        raise ValueError(f"data/errata.csv: no template for {missing}")
    rows = []
    for template_id, template in templates.iterrows():
        for values in _instances(template_id, results):
            values = {**_COMMON, **values}
            rows.append({column: fill(template[column], values, name=f"data/errata.csv, {template_id}, {column}")
                         for column in ERRATA_COLUMNS})
    table = pd.DataFrame(rows, columns=list(ERRATA_COLUMNS))
    bad = sorted(set(table["severity"]) - set(SEVERITIES))
    if bad:
        raise ValueError(f"data/errata.csv: severity {bad} is not one of {SEVERITIES}")
    table.index = pd.RangeIndex(1, len(table) + 1, name="erratum")
    return table


def errata_reading(errata, results=None):
    """The errata in a few sentences: how many, of which severity, how many decidable, and the misprinted cells.

    Parameters
    ----------
    errata : pandas.DataFrame
        :func:`errata_table`.
    results : Results, optional
        The result tables the errata were built from (default: ``figures/``), for the
        counts of misprinted cells.

    Returns
    -------
    list of str
    """
    from .results import Results

    results = Results() if results is None else results
    severity = errata["severity"].value_counts()
    decided = errata["decidable"].str.split(":").str[0].value_counts()
    table1 = results["table1"]
    cells = long_cells(results)
    misprinted = cells[cells["source"] == SOURCE_MISPRINT]
    return [
        f"{len(errata)} errata: " + ", ".join(f"{severity.get(s, 0)} {s}{'s' if severity.get(s, 0) != 1 else ''}"
                                              for s in SEVERITIES) + "; decidable from the paper's own numbers and "
        "text: " + ", ".join(f"{n} {label}" for label, n in decided.items()) + ".",
        f"Among them: {int(table1['beyond_beta_rounding'].sum())} of Table 1's {len(table1)} rows whose printed ratio "
        f"(L_a - L_b)/β does not follow from the row even within β's rounding, and {len(misprinted)} of the "
        f"{len(cells)} printed cells of Tables 2-6 that follow neither from Table 1 nor from their own printed inputs "
        f"(misprints, in {misprinted['table'].nunique()} tables).",
    ]
