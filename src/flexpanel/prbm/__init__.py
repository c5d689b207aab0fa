"""Section 3 of the paper: the 2R pseudo-rigid-body model of Figure 3 and its mobility count (Eq 11).

- :mod:`.mobility`: the Grübler-Kutzbach count (:func:`flexpanel.mobility`), the Figure 3
  model as data, textbook checks.

``flexpanel.prbm.mobility`` is the module; the function is ``flexpanel.mobility`` (or
``flexpanel.prbm.mobility.mobility``).

May import: :mod:`flexpanel._checks`.
"""

from . import mobility

__all__ = ["mobility"]
