"""The errata's wording: templates from ``data/`` filled with values read from the results.

The sentences of the errata are data (``data/errata.csv``, one template per erratum and
column, and ``data/errata_phrases.csv``, the phrases repeated per item inside them); the
report's code only reads the results and hands their numbers to :func:`fill` by name.

Two kinds of marks, chosen so that they never occur in the paper's notation (whose
subscripts are written in single braces, ``θ_{1,L_1}``):

- ``{{name}}`` or ``{{name:format}}``: the value ``name``, with a format specification
  of Python's mini-language (``{{x_M:.2f}}``); a float that rounds to zero is written
  without a minus sign;
- ``[[flag|text]]``: ``text`` where the value ``flag`` is true, nothing otherwise;
  ``[[!flag|text]]`` where it is false. The text may hold placeholders, not conditions.
"""

from __future__ import annotations

import re
from functools import lru_cache

import numpy as np

from ..data import errata_phrases

__all__ = ["fill", "phrase", "joined", "TemplateError"]

_PLACEHOLDER = re.compile(r"\{\{(\w+)(?::([^{}]*))?\}\}")
_CONDITION = re.compile(r"\[\[(!?)(\w+)\|(.*?)\]\]", re.S)


class TemplateError(KeyError):
    """A template names a value that was not given (the message names the template and the value)."""

    def __str__(self):
        return str(self.args[0])


def _formatted(value, spec):
    """``value`` formatted by ``spec``; a float that rounds to zero loses its minus sign (never ``-0.00``)."""
    if isinstance(value, (float, np.floating)):
        text = format(float(value), spec)
        if text.startswith("-") and not re.search(r"[1-9]", text):
            text = ("+" if "+" in spec else "") + text[1:]
        return text
    return format(value, spec)


def fill(template, values, *, name="template"):
    """``template`` with its conditions decided and its placeholders replaced from ``values``.

    Parameters
    ----------
    template : str
    values : mapping of str to object
    name : str
        What the template is, for the error message.

    Raises
    ------
    TemplateError
        For a placeholder or a condition whose value is not in ``values``.

    Examples
    --------
    >>> fill("x_M = {{x:.2f}} mm[[far|, far from {{y:+.1f}}]][[!far|, near]]", {"x": 174.064, "y": -0.04, "far": True})
    'x_M = 174.06 mm, far from +0.0'
    """
    def condition(match):
        negate, flag, text = match.groups()
        if flag not in values:
            raise TemplateError(f"{name}: no value {flag!r} for the condition [[{negate}{flag}|...]]")
        return text if bool(values[flag]) != bool(negate) else ""

    def placeholder(match):
        key, spec = match.group(1), match.group(2) or ""
        if key not in values:
            raise TemplateError(f"{name}: no value {key!r} for the placeholder {match.group(0)}")
        return _formatted(values[key], spec)

    return _PLACEHOLDER.sub(placeholder, _CONDITION.sub(condition, template))


@lru_cache(maxsize=1)
def _phrases():
    return errata_phrases()


def phrase(name, **values):
    """The phrase ``name`` of ``data/errata_phrases.csv``, filled from ``values`` (:func:`fill`)."""
    phrases = _phrases()
    if name not in phrases:
        raise TemplateError(f"data/errata_phrases.csv: no phrase {name!r}; known: {sorted(phrases)}")
    return fill(phrases[name], values, name=f"phrase {name!r}")


def joined(name, items, separator="; "):
    """The phrase ``name`` filled once per mapping of ``items``, joined by ``separator``."""
    return separator.join(phrase(name, **item) for item in items)
