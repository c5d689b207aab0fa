"""pytest plugin: strict nbval on several pytest-xdist workers, without two notebooks racing on a file.

Used by ``make test``::

    python -m pytest -p tools.nbval_xdist -n 2 --dist loadgroup \\
        --nbval-after notebooks/06_ik_workspace.ipynb=notebooks/04_figure6_ik_error.ipynb ... --nbval ...

Each cell of a notebook is a test item, and nbval runs a notebook's cells in one kernel, so
a notebook must stay on one worker (what ``--dist loadfile`` does; plain ``-n 2`` scatters the
cells and fails). A notebook that reads another's result files (``--nbval-after NB=DEP``)
must moreover not run while DEP rewrites them: this plugin puts every item into an
``xdist_group`` named after its notebook, the same group for NB and DEP, and orders the
items so that DEP's come before NB's; ``--dist loadgroup`` then sends a group to one worker,
which runs it in that order. Without ``--nbval-after`` this is ``--dist loadfile``.
"""

from __future__ import annotations

from pathlib import Path

import pytest


def pytest_addoption(parser):
    parser.addoption(
        "--nbval-after", action="append", default=[], metavar="NB=DEP",
        help="run notebook NB on the same xdist worker as DEP, after it (NB reads DEP's result files)",
    )


def _pairs(config):
    pairs = []
    for item in config.getoption("nbval_after"):
        name, sep, deps = item.partition("=")
        if not sep or not name or not deps:
            raise pytest.UsageError(f"--nbval-after expects NB=DEP[,DEP...]; got {item!r}")
        pairs += [(Path(name).resolve(), Path(dep).resolve()) for dep in deps.split(",") if dep]
    return pairs


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    pairs = _pairs(config)
    parent = {}

    def find(path):
        parent.setdefault(path, path)
        while parent[path] != path:
            parent[path] = parent[parent[path]]
            path = parent[path]
        return path

    for name, dep in pairs:
        parent[find(name)] = find(dep)

    deps = {}
    for name, dep in pairs:
        deps.setdefault(name, set()).add(dep)

    def rank(path, seen=()):
        if path in seen:
            raise pytest.UsageError(f"--nbval-after: a cycle through {path}")
        return max((rank(d, (*seen, path)) + 1 for d in deps.get(path, ())), default=0)

    root = config.rootpath
    for item in items:
        group = find(Path(item.path).resolve())
        try:
            label = group.relative_to(root)
        except ValueError:
            label = group
        item.add_marker(pytest.mark.xdist_group(str(label)))
    # Stable: the notebooks that others read first, in their given order; their readers after them.
    items.sort(key=lambda item: rank(Path(item.path).resolve()))
