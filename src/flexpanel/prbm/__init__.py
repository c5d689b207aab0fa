"""Section 3 of the paper: the 2R pseudo-rigid-body model of Figure 3 and its mobility count (Eq 11).

- :mod:`.mobility`: the Grübler-Kutzbach count, the Figure 3 model as data, textbook checks.

May import: :mod:`flexpanel._checks`.
"""

from .mobility import FIGURE3_PRBM, Pair, mechanism_mobility, mobility

__all__ = ["mobility", "mechanism_mobility", "FIGURE3_PRBM", "Pair"]
