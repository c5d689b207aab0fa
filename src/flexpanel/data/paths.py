"""Where the repository's folders are, found from the package's own location (nothing is read here but the environment).

A relative path given to a reader of this package is read from the working directory, as
everywhere in Python. The repository's own files are named with :func:`repo_path`, which
works from any folder (a notebook's, a user's own).
"""

from __future__ import annotations

import os
from pathlib import Path

from .._checks import file_path

__all__ = ["REPO_ROOT", "DATA_DIR", "FIGURES_DIR", "REPO_FIGURES_DIR", "BENCHMARKS_DIR", "repo_path"]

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


def repo_path(relative):
    """The absolute path of one of the repository's own files (or folders), from its path below the root.

    Parameters
    ----------
    relative : str or path-like
        A path relative to the repository's root, such as ``"data/table1.csv"``.

    Returns
    -------
    pathlib.Path
        ``REPO_ROOT / relative``, which exists.

    Raises
    ------
    TypeError
        If ``relative`` is not a str or path-like.
    ValueError
        If it is absolute, leads out of the repository (``..``), or names nothing there.

    Examples
    --------
    >>> from flexpanel.data import read_table
    >>> len(read_table(repo_path("data/table1.csv"), ["L_a", "L_b"]))
    15
    >>> repo_path("data/table7.csv")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: data/table7.csv: no such file or folder in the repository (...)
    """
    path = file_path("relative", relative)
    if path.is_absolute():
        raise ValueError(f"repo_path takes a path relative to the repository's root; got {str(path)!r}")
    if ".." in path.parts:
        raise ValueError(f"repo_path takes a path inside the repository; got {str(path)!r}")
    found = REPO_ROOT / path
    if not found.exists():
        raise ValueError(f"{path}: no such file or folder in the repository ({REPO_ROOT})")
    return found
