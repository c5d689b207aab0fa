"""How a table's cell is read as a number: one rule, stated for one cell and applied to a whole column at once.

A cell holds a number written with the ASCII digits 0-9: an optional sign, digits with at
most one decimal point, an optional exponent (``-12.5``, ``.5``, ``5.``, ``1.25e-3``),
with white space around it allowed. Nothing else is read: no digit separators (``1_200``)
and no other digits (Arabic-Indic, full-width ...), both of which Python's ``float`` and
``int`` accept; ``nan`` and ``inf`` are refused as not finite.

:func:`cell_problem` is the rule for one cell, in plain Python (regular expressions and
``float``); it also words what is wrong with a bad cell.
"""

from __future__ import annotations

import math
import re

__all__ = ["cell_problem"]

_NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INTEGER = re.compile(r"[+-]?[0-9]+")
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
_NONZERO_MANTISSA = re.compile(r"[1-9]")
_PLAIN = " (write it with the ASCII digits 0-9, without '_')"


def _reads_as(kind, text):
    """True if Python's ``float`` or ``int`` (``kind``) reads ``text``."""
    try:
        kind(text)
    except ValueError:
        return False
    return True


def cell_problem(text, integer=False, positive=False):
    """What is wrong with one cell (stripped of surrounding white space), as the end of a sentence; None if nothing.

    Parameters
    ----------
    text : str
        The cell as written, without surrounding white space.
    integer : bool
        The cell must be written as an integer (``3``, not ``3.0``).
    positive : bool
        The value must be > 0.

    Examples
    --------
    >>> cell_problem("3.560") is None, cell_problem("1.5", integer=True)
    (True, 'is not an integer')
    >>> print(cell_problem("1_200"))
    is not a number (write it with the ASCII digits 0-9, without '_')
    >>> cell_problem("nan"), cell_problem("-1e-400"), cell_problem("0", positive=True)
    ('is not finite', 'underflows to 0 in double precision', 'must be positive')
    """
    if integer and not _INTEGER.fullmatch(text):
        return "is not an integer" + (_PLAIN if _reads_as(int, text) else "")
    if not _NUMBER.fullmatch(text):
        if _NOT_FINITE.fullmatch(text):
            return "is not finite"
        return "is not a number" + (_PLAIN if _reads_as(float, text) else "")
    number = float(text)
    if not math.isfinite(number):
        return "is not finite"
    if number == 0.0 and _NONZERO_MANTISSA.search(text.lower().split("e")[0]):
        return "underflows to 0 in double precision"
    if positive and not number > 0:
        return "must be positive"
    return None
