"""A round-off perturbation of the paper's data, for testing that results do not depend on the last bits.

Another machine computes the same results with other last bits (its SIMD paths, libm and
BLAS kernels). Setting the environment variable ``FLEXPANEL_ULPS`` to a whole number N
moves every measured value the data loaders return (Table 1's and Tables 2-6's measured
columns, and the paper's parameters such as L_d) by a seeded pseudo-random whole number of
units in the last place, 1 to N either way: a difference of the size another machine makes,
reproducible from run to run. The keys (series, commanded lengths, table numbers) are not
moved: they are exact by construction.

``make test-machines`` runs the notebooks with ``FLEXPANEL_ULPS=4`` and checks that every
stored output and every figure file stays the same. Results computed with the variable set
are for that test only: :func:`flexpanel.report.save_result` refuses to write them into the
repository's ``figures/``, nor do :func:`flexpanel.viz.savefig` and the GIF writer (:func:`output_folder`).

>>> import numpy as np
>>> values = np.array([174.06, -120.79])
>>> moved = perturbed(values, "example", ulps=4)
>>> bool(np.all(np.abs(moved - values) <= 4 * np.spacing(np.abs(values)))), bool(np.array_equal(perturbed(values, "example", ulps=0), values))
(True, True)
"""

from __future__ import annotations

import os
import zlib
from pathlib import Path

import numpy as np

from .paths import FIGURES_DIR, REPO_FIGURES_DIR

__all__ = ["ENVIRONMENT", "ulps", "perturbed", "output_folder"]

#: The environment variable that sets the perturbation (a whole number of ulps; unset or 0: none).
ENVIRONMENT = "FLEXPANEL_ULPS"


def ulps():
    """The perturbation asked for by ``FLEXPANEL_ULPS`` (0 when unset); ValueError naming the variable otherwise."""
    text = os.environ.get(ENVIRONMENT, "").strip()
    if not text:
        return 0
    if not text.isascii() or not text.isdigit():
        raise ValueError(f"{ENVIRONMENT}={text!r}: must be a whole number of units in the last place (e.g. 4)")
    return int(text)


def perturbed(values, stream, ulps=None):
    """``values`` moved by a seeded whole number of ulps, 1 to ``ulps`` either way; unchanged when ulps is 0.

    Parameters
    ----------
    values : array_like of float
    stream : str
        Names the values (e.g. ``"table1.csv:x_M"``): the seed, so that each column moves
        differently and every run moves it the same way.
    ulps : int, optional
        Default: :func:`ulps` (the environment variable).
    """
    n = globals()["ulps"]() if ulps is None else int(ulps)
    values = np.asarray(values, dtype=float)
    if n == 0:
        return values
    rng = np.random.default_rng(zlib.crc32(stream.encode()))
    steps = rng.integers(1, n + 1, size=values.shape) * rng.choice([-1, 1], size=values.shape)  # never 0
    return values + steps * np.spacing(np.abs(values))


def output_folder(folder=None):
    """The folder results and figures are written to: ``folder``, by default :data:`~flexpanel.data.paths.FIGURES_DIR`.

    Raises
    ------
    ValueError
        When the data carry the perturbation and the folder is the repository's ``figures/``.
    """
    folder = Path(FIGURES_DIR if folder is None else folder)
    if ulps() and folder.resolve() == REPO_FIGURES_DIR.resolve():
        raise ValueError(f"{ENVIRONMENT}={ulps()}: results of perturbed data are for the machine test only; not "
                         f"written into {REPO_FIGURES_DIR} (set FLEXPANEL_FIGURES_DIR to another folder)")
    return folder
