"""The paper's data: the transcribed tables (``data/``), its parameters and claims, and printed precision.

- :mod:`.tables`: :func:`read_table` (any transcribed table, every cell checked),
  :func:`load_table1`, :func:`load_tables2_6`, :func:`pose_arrays`;
- :mod:`.paper`: :func:`paper_parameter` (``PAPER_L_D`` is ``paper_parameter("L_d")``)
  and :func:`paper_value` (the numbers of the paper's claims);
- :mod:`.precision`: how many decimals a printed number has and whether a
  recomputation rounds to it;
- :mod:`.paths`: the repository's folders, found from the package's location, and
  :func:`repo_path` (``repo_path("data/table1.csv")``), the repository's own files from any folder;
- :mod:`.numbers` and :mod:`.csvgrid`: how :func:`read_table` reads a cell as a number and finds
  the cells of a file;
- :mod:`.recorded`: the benchmarks' recorded medians (``benchmarks/results_*.csv``), their targets
  (``benchmarks/targets.csv``) and the real-time budgets (``data/realtime_budgets.csv``): the one
  reader of the timings;
- :mod:`.perturbation`: the data moved by a few ulps, for the machine test (``FLEXPANEL_ULPS``).

May import: :mod:`flexpanel._checks` only.
"""

from .paper import claim_criteria, claims, errata_phrases, errata_templates, paper_count, paper_parameter, paper_value
from .paths import BENCHMARKS_DIR, DATA_DIR, FIGURES_DIR, REPO_ROOT, repo_path
from .precision import decimals, differs_from_printed, half_unit
from .tables import Poses, load_table1, load_tables2_6, pose_arrays, read_table

__all__ = ["PAPER_L_D", "DATA_DIR", "FIGURES_DIR", "BENCHMARKS_DIR", "REPO_ROOT", "repo_path", "read_table",
           "load_table1", "load_tables2_6", "Poses", "pose_arrays", "paper_parameter", "paper_value", "claims",
           "claim_criteria", "paper_count", "errata_templates", "errata_phrases",
           "decimals", "half_unit", "differs_from_printed"]


def __getattr__(name):
    # PAPER_L_D (mm) is read from data/parameters.csv when first asked for, not at import.
    if name == "PAPER_L_D":
        return paper_parameter("L_d")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
