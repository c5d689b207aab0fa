"""Where the repository's folders are, found from the package's own location (nothing is read here but the environment)."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["REPO_ROOT", "DATA_DIR", "FIGURES_DIR", "REPO_FIGURES_DIR", "BENCHMARKS_DIR", "find"]

#: The repository root (the package is installed editable from ``src/``).
REPO_ROOT = Path(__file__).resolve().parents[3]
#: The transcribed tables of the paper (``data/``); notebooks only read it.
DATA_DIR = REPO_ROOT / "data"
#: Where the notebooks write every regenerated table and figure: the repository's ``figures/``, or
#: the folder named by the environment variable ``FLEXPANEL_FIGURES_DIR`` (``make test`` runs the
#: notebooks that way, in a temporary folder, and compares what they write with ``figures/``).
FIGURES_DIR = Path(os.environ.get("FLEXPANEL_FIGURES_DIR") or REPO_ROOT / "figures")
#: The repository's own ``figures/``, wherever :data:`FIGURES_DIR` points.
REPO_FIGURES_DIR = REPO_ROOT / "figures"
#: The benchmark scripts and their recorded medians (``benchmarks/``).
BENCHMARKS_DIR = REPO_ROOT / "benchmarks"


def find(path):
    """``path`` as given if it exists; a relative path missing there is looked up from the repository root.

    So ``"data/table1.csv"`` works from the repository root and from ``notebooks/``
    (where Jupyter kernels start). Returns the path as given when neither exists, so
    that the caller's error names what the user wrote.

    >>> find("data/table1.csv").is_file()
    True
    """
    path = Path(path)
    if path.exists() or path.is_absolute():
        return path
    candidate = REPO_ROOT / path
    return candidate if candidate.exists() else path
