"""The result tables: what each ``figures/<name>.csv`` is, which notebook writes it and which function builds it.

Every result table comes from one documented package function, its builder
(:data:`RESULTS`): it takes what a caller cannot avoid choosing (the Table 1 frame, L_d,
a sample count) and returns the table, or, where it builds several or the notebook also
shows what it computed on the way, a dict or an object holding the table under a name
(``part``). The notebook that owns the table calls the builder, shows the table and saves
it with :func:`save_result`; :func:`flexpanel.report.compute.compute_results` calls the
same builders and takes the tables from what they return (:func:`result_tables`); the
report reads them back by name (:class:`Results`). Row labels that the report looks up
are named constants of the building modules (for example
:data:`flexpanel.backbone.k.K_THROUGH_ORIGIN`), and :func:`labelled_row` fails loudly,
naming the table and the label, when one is missing.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from pathlib import Path
from typing import NamedTuple

import pandas as pd

from ..backbone.k import K_GEOMETRY, K_THROUGH_ORIGIN
from ..data.paths import FIGURES_DIR
from ..data.perturbation import output_folder
from ..data.recorded import read_recorded
from ..formatting import no_negative_zero
from ..prbm.mobility import FIGURE3_LABEL

__all__ = ["RESULTS", "ResultTable", "builder_function", "result_tables", "stated_precision", "save_result",
           "read_result", "Results", "labelled_row", "ResultMissing", "k_fit_rows", "figure3_mobility",
           "tables2_6_frame"]


class ResultTable(NamedTuple):
    """What one ``figures/<name>.csv`` is: who writes it, what builds it, and the precision it is written at."""

    notebook: str
    #: The builder, ``module.function``.
    builder: str
    #: Decimals of every float column, in the column's unit (mm, deg, %, mm/rad ... or m in Tables 2-6).
    decimals: int = 6
    #: Columns written with other decimals than ``decimals``.
    columns: Mapping[str, int] = {}
    #: Where the table is in the builder's return value: None, the value itself; else its key (a dict of
    #: tables) or attribute (a study that also holds what the notebook shows on the way).
    part: str | None = None


#: Six decimals in the column's unit: 1e-6 mm, 1e-6 deg, 1e-6 % ... is far below what any result
#: here means (the tracker's noise is 0.25 mm) and far above the differences that another
#: machine's last bits make in them (below 1e-9 in every column, with the solvers converged to
#: round-off: ``make test-machines`` checks it), so that every machine writes the same bytes.
#: Tables 2-6 are in metres, so nine decimals there are the same 1e-6 mm.
IN_METRES = 9

_MODEL_IK = "flexpanel.studies.model_ik.model_ik_study"
_NOISE = "flexpanel.studies.noise.noise_study"
_MODEL_TERMS = "flexpanel.studies.model_terms.model_terms_study"

#: name -> :class:`ResultTable`.
RESULTS = {
    "table1": ResultTable("01_table1", "flexpanel.backbone.tables.table1_ratio_check"),
    **{f"table{n}": ResultTable("02_backbone_arc", "flexpanel.backbone.tables.tables2_6_results", IN_METRES,
                                {"theta_deg": 6, "beta_deg": 6}, part=f"table{n}") for n in range(2, 7)},
    "arc_printed_forms": ResultTable("02_backbone_arc", "flexpanel.backbone.printed.printed_forms",
                                     columns={"first_pose_L_m_m": IN_METRES}),
    "arc_forms_by_pose": ResultTable("02_backbone_arc", "flexpanel.backbone.tables.arc_forms_by_pose",
                                     columns={"L_m_eq18_printed_mm": IN_METRES, "L_m_eq18_printed_m": IN_METRES}),
    "platform_points": ResultTable("02_backbone_arc", "flexpanel.backbone.tables.platform_points_table"),
    "tables2_6_misprints": ResultTable("02_backbone_arc", "flexpanel.backbone.tables.misprint_evidence"),
    "k_estimates": ResultTable("03_figure5_k", "flexpanel.backbone.k.k_estimates"),
    "k_model": ResultTable("03_figure5_k", "flexpanel.studies.k_model.k_model_table"),
    "k_at_poses": ResultTable("03_figure5_k", "flexpanel.studies.k_model.model_k_at_poses"),
    "ik_errors": ResultTable("04_figure6_ik_error", "flexpanel.backbone.ik.ik_errors"),
    "fk_vs_table1": ResultTable("05_forward_kinematics", "flexpanel.studies.validation.fk_vs_table1"),
    "paper_printed_forms": ResultTable("05b_paper_model_and_mobility", "flexpanel.paper_fk.printed.printed_forms"),
    "paper_printed_form_verdicts": ResultTable("05b_paper_model_and_mobility",
                                               "flexpanel.paper_fk.printed.printed_form_verdicts"),
    "eq4_printed": ResultTable("05b_paper_model_and_mobility", "flexpanel.paper_fk.printed.eq4_printed_table"),
    "paper_model_vs_equilibrium": ResultTable("05b_paper_model_and_mobility",
                                              "flexpanel.studies.paper_model.paper_model_study", part="comparison"),
    "mobility": ResultTable("05b_paper_model_and_mobility", "flexpanel.prbm.mobility.mobility_table"),
    "ik_workspace_summary": ResultTable("06_ik_workspace", "flexpanel.studies.workspace.ik_workspace",
                                        part="summary"),
    "ik_error_sources": ResultTable("06_ik_workspace", "flexpanel.studies.error_sources.ik_error_sources"),
    "ik_noise_montecarlo": ResultTable("06_ik_workspace", _NOISE, part="per_pose"),
    "ik_noise_summary": ResultTable("06_ik_workspace", _NOISE, part="summary"),
    "morphing_path": ResultTable("08_shape_morphing", "flexpanel.studies.morphing.morphing_table"),
    "ik_model_vs_simplified": ResultTable("09_model_ik", _MODEL_IK, part="comparison"),
    "calibration": ResultTable("09_model_ik", _MODEL_IK, part="calibration"),
    "calibration_candidates": ResultTable("09_model_ik", _MODEL_IK, part="candidate_table"),
    "calibration_folds": ResultTable("09_model_ik", _MODEL_IK, part="folds"),
    "ik_paired_comparison": ResultTable("09_model_ik", _MODEL_IK, part="paired"),
    "model_terms_candidates": ResultTable("10_model_terms", _MODEL_TERMS, part="candidates"),
    # The shooting model's sensitivities and its screen's fits hold to the integration's tolerance (1e-12):
    # four decimals (mm, deg, correlations) are far above what its last bits change.
    "model_terms_sensitivity": ResultTable("10_model_terms", _MODEL_TERMS, 4, part="sensitivity"),
    "model_terms_pairs": ResultTable("10_model_terms", _MODEL_TERMS, 4, part="pairs"),
    "model_terms_singular": ResultTable("10_model_terms", _MODEL_TERMS, 4, {"relative": 6}, part="singular"),
    "model_terms_held_out": ResultTable("10_model_terms", _MODEL_TERMS, part="held_out"),
    "model_terms_summary": ResultTable("10_model_terms", _MODEL_TERMS, part="summary"),
    "model_terms_paired": ResultTable("10_model_terms", _MODEL_TERMS, part="paired"),
    "model_terms_screen": ResultTable("10_model_terms", _MODEL_TERMS, 4, part="screen"),
}


def builder_function(builder):
    """The function a :data:`RESULTS` builder string (``module.function``) names.

    >>> builder_function(RESULTS["k_estimates"].builder).__name__
    'k_estimates'
    """
    module, _, name = builder.rpartition(".")
    return getattr(importlib.import_module(module), name)


def _part(value, part, name):
    if part is None:
        table = value
    elif isinstance(value, Mapping):
        table = value[part]
    else:
        table = getattr(value, part)
    if not isinstance(table, pd.DataFrame):
        raise TypeError(f"{name}: the builder's {part or 'return value'} is a {type(table).__name__}, not a DataFrame")
    return table


def result_tables(returned):
    """Every result table of :data:`RESULTS`, taken from its builder's return value (its ``part``).

    Parameters
    ----------
    returned : mapping of function to object
        Each registered builder -> what it returned; exactly the builders of :data:`RESULTS`.

    Returns
    -------
    dict of str to pandas.DataFrame
        By name, in the order of :data:`RESULTS`; a named index is made a column, as
        :func:`save_result` writes it.

    Raises
    ------
    ValueError
        Naming a builder that builds no table of :data:`RESULTS`, or one that is missing.
    """
    given = {f"{function.__module__}.{function.__qualname__}": value for function, value in returned.items()}
    registered = {spec.builder for spec in RESULTS.values()}
    if set(given) != registered:
        raise ValueError(f"not the builders of RESULTS: {sorted(set(given) - registered)} build no result table; "
                         f"missing: {sorted(registered - set(given))}")
    tables = {name: _part(given[spec.builder], spec.part, name) for name, spec in RESULTS.items()}
    return {name: frame.reset_index() if frame.index.name is not None else frame for name, frame in tables.items()}


class ResultMissing(ValueError):
    """A result table, or a row of it, that the report needs is not there."""


def _known(name):
    if name not in RESULTS:
        raise ValueError(f"no result table {name!r}; known: {sorted(RESULTS)}")
    return RESULTS[name]


def stated_precision(frame, name):
    """``frame`` as :func:`save_result` writes it: every float column rounded to the decimals that
    :data:`RESULTS` states for the table, negative zeros made zero.

    >>> import pandas as pd
    >>> stated_precision(pd.DataFrame({"k_mm_per_rad": [210.408019672, -2.8e-14]}), "k_estimates").k_mm_per_rad.tolist()
    [210.40802, 0.0]
    """
    spec = _known(name)
    table = frame.reset_index() if frame.index.name is not None else frame.copy()
    unknown = sorted(set(spec.columns) - set(table.columns))
    if unknown:
        raise ValueError(f"{name}: RESULTS states the precision of columns it does not have: {unknown}")
    for column in table.columns:
        if table[column].dtype.kind == "f":
            table[column] = no_negative_zero(table[column].round(spec.columns.get(column, spec.decimals)))
    return table


def save_result(frame, name, folder=None):
    """Write a result table as ``<folder>/<name>.csv`` (default :data:`~flexpanel.data.paths.FIGURES_DIR`); returns the path.

    A named index (a table indexed by its labels) is written as a column. Every float column
    is written at the precision :data:`RESULTS` states for the table (:func:`stated_precision`),
    so that a rerun, and a rerun on another machine, rewrites identical bytes.

    Raises
    ------
    ValueError
        For an unknown table, or when the data carry the round-off perturbation of
        :mod:`flexpanel.data.perturbation` and ``folder`` is the repository's ``figures/``.
    """
    table = stated_precision(frame, name)
    folder = output_folder(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.csv"
    table.to_csv(path, index=False, float_format="%.15g", lineterminator="\n")  # rounded: the shortest exact text
    return path


def read_result(name, folder=None):
    """Read ``<folder>/<name>.csv`` (default ``figures/``), written by the notebook named in :data:`RESULTS`.

    Raises
    ------
    ResultMissing
        If the file is missing, naming the notebook that writes it.
    """
    notebook = _known(name).notebook
    path = Path(FIGURES_DIR if folder is None else folder) / f"{name}.csv"
    if not path.is_file():
        raise ResultMissing(f"{path} is missing: run notebooks/{notebook}.ipynb first (make reproduce)")
    return pd.read_csv(path)


class Results(Mapping):
    """The result tables by name, read lazily from a folder or given as frames (e.g. freshly computed), and the timings.

    The timings are not a result table: ``make bench-record`` records them in
    ``benchmarks/results_ik.csv``, and :attr:`timings` reads them there
    (:func:`flexpanel.data.recorded.read_recorded`) unless they are given.

    >>> results = Results()             # figures/
    >>> len(results["table1"])
    15
    >>> results.timings.set_index("quantity").loc["closed_form_single", "unit"]
    'us'
    """

    def __init__(self, folder=None, frames=None, timings=None):
        self.folder = folder
        self._frames = dict(frames or {})
        self._timings = timings

    @property
    def timings(self):
        """The IK benchmark's recorded medians (:func:`flexpanel.data.recorded.read_recorded`), or those given."""
        if self._timings is None:
            self._timings = read_recorded()
        return self._timings

    def __getitem__(self, name):
        if name not in self._frames:
            if self.folder is None and name not in RESULTS:
                raise KeyError(name)
            self._frames[name] = read_result(name, self.folder)
        return self._frames[name]

    def __iter__(self):
        return iter(RESULTS)

    def __len__(self):
        return len(RESULTS)


def labelled_row(frame, column, label, *, result):
    """The single row of ``frame`` whose ``column`` is ``label``; ResultMissing naming the table and the label if none is.

    >>> import pandas as pd
    >>> labelled_row(pd.DataFrame({"estimate": ["a"]}), "estimate", "b", result="k_estimates")
    Traceback (most recent call last):
    ...
    flexpanel.report.results.ResultMissing: k_estimates: no row with estimate = 'b' (rows: ['a']); was a label renamed?
    """
    if column not in frame.columns:
        raise ResultMissing(f"{result}: no column {column!r} (columns: {list(frame.columns)})")
    rows = frame[frame[column] == label]
    if len(rows) != 1:
        found = "no row" if rows.empty else f"{len(rows)} rows"
        raise ResultMissing(f"{result}: {found} with {column} = {label!r} (rows: {frame[column].tolist()}); "
                            "was a label renamed?")
    return rows.iloc[0]


def k_fit_rows(results):
    """Rows of figures/k_estimates.csv: the through-origin fit and the geometric k = L_d."""
    k = results["k_estimates"]
    fit = labelled_row(k, "estimate", K_THROUGH_ORIGIN, result="k_estimates")
    return k.set_index("estimate"), fit, labelled_row(k, "estimate", K_GEOMETRY, result="k_estimates")


def figure3_mobility(results):
    """figures/mobility.csv indexed by mechanism, and the row of the Figure 3 model."""
    mob = results["mobility"]
    return mob.set_index("mechanism"), labelled_row(mob, "mechanism", FIGURE3_LABEL, result="mobility")


def tables2_6_frame(results):
    return pd.concat(
        [results[f"table{n}"].assign(table=n) for n in range(2, 7)], ignore_index=True
    )
