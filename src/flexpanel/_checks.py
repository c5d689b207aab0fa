"""Every input check of the package, in one place.

Each public function checks its arguments here before it computes anything, so that
the same mistake gets the same message everywhere. The rules:

- Numbers must be real: ``int``, ``float``, numpy integer and floating scalars, or
  arrays (and nested sequences) of them. ``bool``, strings, ``None``, complex numbers
  and masked arrays are refused with :class:`TypeError` (a mask would otherwise be
  silently dropped; fill or compress the array first).
- Values must be finite (and positive, non-negative or in range where asked): a bad
  value is a :class:`ValueError` that names the parameter, the first offending index
  and its value.
- Counts are integers (``int`` or numpy integers, not ``bool`` and not ``float``).
- Names (of columns) are strings, each given once; a single string is one name, never a sequence of characters.
  A file path is a ``str`` or an :class:`os.PathLike` of one (not ``bytes``, not a number).
- Arrays that must broadcast together are broadcast here, and a failure names every
  parameter with its shape.
- A result that overflows (an infinite or nan value computed from finite inputs) is
  refused by :func:`finite_result`, never returned.

Every check returns the converted value, so that a caller writes
``x_M = real_array("x_M", x_M)`` and continues with a float array.
"""

from __future__ import annotations

import functools
import inspect
import math
import numbers
import os
from collections.abc import Iterable, Mapping, Set
from pathlib import Path

import numpy as np

__all__ = [
    "typed_array",
    "real_array",
    "positive_array",
    "nonnegative_array",
    "real_scalar",
    "positive_scalar",
    "count",
    "flag",
    "choice",
    "broadcast",
    "broadcast_shape",
    "finite_result",
    "refuse_where",
    "one_dimensional",
    "within_scale",
    "SCALE_RANGE",
    "nan_outside_domain",
    "unwrap",
    "names",
    "file_path",
]


def _describe(value):
    """A short text for a value in an error message (arrays by shape and dtype)."""
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _refuse_type(name, value, what="a real number or an array of real numbers"):
    raise TypeError(f"{name} must be {what}; got {_describe(value)}")


def _as_float_array(name, value):
    """``value`` as a float64 array, refusing every non-real type with TypeError."""
    if value is None or isinstance(value, (bool, np.bool_, str, bytes)):
        _refuse_type(name, value)
    if isinstance(value, np.ma.MaskedArray):
        _refuse_type(name, value, "an unmasked array (fill or compress the masked array first)")
    if isinstance(value, (complex, np.complexfloating)):
        _refuse_type(name, value)
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):  # ragged sequences
        _refuse_type(name, value)
    kind = array.dtype.kind
    if kind in "iuf":
        return array.astype(float, copy=False)
    if kind == "O":
        # Objects: each element must itself be a real number (not bool, str, None, complex).
        flat = array.ravel()
        for element in flat:
            if isinstance(element, (bool, np.bool_)) or not isinstance(element, numbers.Real):
                _refuse_type(name, value)
        try:
            return array.astype(float)
        except (TypeError, ValueError, OverflowError):
            _refuse_type(name, value)
    _refuse_type(name, value)  # bool, complex, string, datetime ... arrays


def _first_bad(name, array, bad):
    """The parameter, index and value of the first True entry of ``bad``, as text."""
    if array.ndim == 0:
        return f"{name} = {float(array)!r}"
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    where = ", ".join(str(i) for i in index)
    return f"{name}[{where}] = {float(array[index])!r}"


def typed_array(name, value):
    """``value`` as a float array if it is of a real type (TypeError otherwise); its values are not checked.

    For hot paths that check values cheaply on the way (a reduction of the results) and
    call :func:`real_array` and friends only to name a failure.
    """
    return _as_float_array(name, value)


def real_array(name, value):
    """``value`` as a float array of finite real numbers (a 0-d array for a scalar).

    >>> real_array("x_M", [1, 2.5]).tolist()
    [1.0, 2.5]
    >>> real_array("x_M", "174.06")
    Traceback (most recent call last):
    ...
    TypeError: x_M must be a real number or an array of real numbers; got '174.06'
    >>> real_array("z_M", [0.0, float("nan")])
    Traceback (most recent call last):
    ...
    ValueError: z_M must be finite; got z_M[1] = nan
    """
    if type(value) is float and -math.inf < value < math.inf:     # the common single number, without array checks
        return np.asarray(value)
    array = _as_float_array(name, value)
    # min and max are finite exactly when every entry is (nan propagates): two passes, no temporaries.
    if array.size and not (np.isfinite(array.min()) and np.isfinite(array.max())):
        raise ValueError(f"{name} must be finite; got {_first_bad(name, array, ~np.isfinite(array))}")
    return array


def positive_array(name, value, unit=""):
    """As :func:`real_array`, and every entry must be > 0.

    >>> positive_array("L_a", [200.0, -1.0], "mm")
    Traceback (most recent call last):
    ...
    ValueError: L_a must be > 0 (mm); got L_a[1] = -1.0
    """
    if type(value) is float and 0.0 < value < math.inf:
        return np.asarray(value)
    array = real_array(name, value)
    if array.size and not array.min() > 0:
        units = f" ({unit})" if unit else ""
        raise ValueError(f"{name} must be > 0{units}; got {_first_bad(name, array, ~(array > 0))}")
    return array


def nonnegative_array(name, value, unit=""):
    """As :func:`real_array`, and every entry must be >= 0."""
    if type(value) is float and 0.0 <= value < math.inf:
        return np.asarray(value)
    array = real_array(name, value)
    bad = ~(array >= 0)
    if bad.any():
        units = f" ({unit})" if unit else ""
        raise ValueError(f"{name} must be >= 0{units}; got {_first_bad(name, array, bad)}")
    return array


def real_scalar(name, value):
    """A single finite real number, as a Python float (arrays of one element included).

    >>> real_scalar("k", [210.0, 211.0])
    Traceback (most recent call last):
    ...
    TypeError: k must be a single number; got an array of shape (2,)
    """
    if type(value) is float and -math.inf < value < math.inf:
        return value
    array = real_array(name, value)
    if array.size != 1:
        raise TypeError(f"{name} must be a single number; got an array of shape {array.shape}")
    return float(array.reshape(-1)[0])


def positive_scalar(name, value, unit=""):
    """As :func:`real_scalar`, and > 0."""
    if type(value) is float and 0.0 < value < math.inf:
        return value
    number = real_scalar(name, value)
    if not number > 0:
        units = f" ({unit})" if unit else ""
        raise ValueError(f"{name} must be > 0{units}; got {name} = {number!r}")
    return number


def count(name, value, minimum=0):
    """An integer count >= ``minimum`` (``int`` or a numpy integer; not bool, not float).

    >>> count("n_links", 5)
    5
    >>> count("n_links", -1.0)
    Traceback (most recent call last):
    ...
    TypeError: n_links must be an integer; got -1.0
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        _refuse_type(name, value, "an integer")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {name} = {int(value)!r}")
    return int(value)


def flag(name, value):
    """A bool (numpy bool included).

    >>> flag("refit_k", 1)
    Traceback (most recent call last):
    ...
    TypeError: refit_k must be True or False; got 1
    """
    if not isinstance(value, (bool, np.bool_)):
        _refuse_type(name, value, "True or False")
    return bool(value)


def choice(name, value, choices):
    """One of ``choices`` (compared with ==), else ValueError listing them."""
    if not isinstance(value, str) and any(isinstance(c, str) for c in choices):
        _refuse_type(name, value, f"one of {list(choices)}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {list(choices)}; got {value!r}")
    return value


def broadcast(**arrays):
    """Broadcast the named arrays together; ValueError naming each parameter and its shape.

    >>> a, b = broadcast(L_a=np.ones(3), L_b=np.ones(1))
    >>> a.shape, b.shape
    ((3,), (3,))
    >>> broadcast(L_a=np.ones(3), L_b=np.ones(2))
    Traceback (most recent call last):
    ...
    ValueError: L_a and L_b do not broadcast together: shapes L_a (3,), L_b (2,)
    """
    try:
        return np.broadcast_arrays(*arrays.values())
    except ValueError:
        _broadcast_error(arrays)


def refuse_where(problem, bad, **inputs):
    """ValueError ``problem`` naming the inputs at the first True entry of ``bad`` (a no-op if none is).

    >>> refuse_where("L_m underflows to 0", np.array([False, True]), x_M=np.array([1.0, 2.0]), L_d=210.0)
    Traceback (most recent call last):
    ...
    ValueError: L_m underflows to 0 for x_M = 2.0, L_d = 210.0
    """
    bad = np.asarray(bad)
    if not bad.any():
        return
    index = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
    values = ", ".join(f"{key} = {float(np.broadcast_to(np.asarray(value, dtype=float), bad.shape)[index])!r}"
                       for key, value in inputs.items())
    raise ValueError(f"{problem} for {values}")


def broadcast_shape(**arrays):
    """The shape the named arrays broadcast to; ValueError naming each parameter and its shape."""
    try:
        return np.broadcast_shapes(*(np.shape(value) for value in arrays.values()))
    except ValueError:
        _broadcast_error(arrays)


def _broadcast_error(arrays):
    names = list(arrays)
    shapes = ", ".join(f"{name} {np.shape(value)}" for name, value in arrays.items())
    joined = ", ".join(names[:-1]) + f" and {names[-1]}"
    raise ValueError(f"{joined} do not broadcast together: shapes {shapes}") from None


def finite_result(what, array, **inputs):
    """``array`` unchanged if every entry is finite, else ValueError naming the inputs there.

    For results that can overflow although the inputs are finite (very large or very
    small numbers): the message gives the first failing entry's inputs.

    >>> finite_result("L_m", np.array([1.0, np.inf]), x_M=np.array([1.0, 1e308]))
    Traceback (most recent call last):
    ...
    ValueError: L_m is not finite (overflow) for x_M = 1e+308
    """
    array = np.asarray(array)
    refuse_where(f"{what} is not finite (overflow)", ~np.isfinite(array), **inputs)
    return array


def one_dimensional(name, array, minimum=1):
    """``array`` (already checked) must be 1-d with at least ``minimum`` entries."""
    if array.ndim != 1 or array.size < minimum:
        raise ValueError(f"{name} must be 1-d with at least {minimum} value(s); got shape {array.shape}")
    return array


def unwrap(array):
    """A 0-d result as a numpy scalar, anything else unchanged (results keep the input's shape)."""
    return array[()] if np.ndim(array) == 0 else array


#: The scales a dimensionless model is solved for: a length between 1e-3 and 1e3 times the reference.
SCALE_RANGE = (1e-3, 1e3)


def within_scale(name, value, reference, reference_name, *, low=SCALE_RANGE[0], high=SCALE_RANGE[1]):
    """ValueError unless low <= |value| / reference <= high everywhere (``low=0`` for quantities that may vanish).

    The models are solved in units of a reference length (L_d); far outside these
    scales the arithmetic overflows or underflows long before the mechanics means
    anything, so such inputs are refused by name rather than solved into nan.

    >>> within_scale("L_a", 3e6, 210.0, "L_d")
    Traceback (most recent call last):
    ...
    ValueError: L_a / L_d = 14285.714285714286 is outside [0.001, 1000.0], the scales this model is solved for
    """
    if np.ndim(value) == 0 and np.ndim(reference) == 0 and float(reference) > 0:   # single numbers: in floats
        if low <= abs(float(value)) / float(reference) <= high:
            return
    with np.errstate(all="ignore"):
        ratio = np.abs(np.asarray(value, dtype=float)) / np.asarray(reference, dtype=float)
    bad = ~((ratio >= low) & (ratio <= high))
    if bad.any():
        first = float(np.ravel(np.broadcast_to(ratio, bad.shape)[bad])[0])
        raise ValueError(f"{name} / {reference_name} = {first!r} is outside [{low}, {high}], the scales this model is "
                         "solved for")


def nan_outside_domain(domain, arrays):
    """Decorator: check the array arguments named ``arrays`` and raise where the function's result is NaN.

    For closed forms that are NaN outside their domain (an elliptic integral past its
    modulus, a square root of a negative number). The decorated function refuses
    non-real arguments (TypeError) and non-finite ones (ValueError), and raises
    ValueError, naming the arguments at the first NaN (or infinity) of the result, where
    the inputs lie outside ``domain`` (a text for the message). The function as written,
    NaN and all, stays available as ``.unchecked``, for solvers that use NaN as a penalty.
    """
    def decorate(function):
        signature = inspect.signature(function)

        @functools.wraps(function)
        def checked(*args, **kwargs):
            bound = signature.bind(*args, **kwargs)
            bound.apply_defaults()
            values = {name: real_array(name, bound.arguments[name]) for name in arrays}
            with np.errstate(all="ignore"):  # an overflow shows as a non-finite result, refused below
                result = function(**{**bound.arguments, **values})
            for part in (result if isinstance(result, tuple) else (result,)):
                refuse_where(f"{function.__name__} is undefined here (its domain: {domain})", ~np.isfinite(part),
                             **values)
            return result

        checked.unchecked = function
        return checked

    return decorate


def names(name, value, *, within=None, within_name=None):
    """Column names as a tuple of distinct strings, in the order given; a single string is one name.

    ``within``: the names that may be used (those of the argument called ``within_name``).

    >>> names("key", "L_a")
    ('L_a',)
    >>> names("columns", ["L_a", "L_a"])
    Traceback (most recent call last):
    ...
    ValueError: columns names 'L_a' more than once; got ['L_a', 'L_a']
    >>> names("key", "x_M", within=("L_a", "L_b"), within_name="columns")
    Traceback (most recent call last):
    ...
    ValueError: key names 'x_M', which is not in columns ['L_a', 'L_b']
    """
    unordered = isinstance(value, (Mapping, Set))
    if value is None or isinstance(value, (bytes, bytearray)) or unordered or not isinstance(value, Iterable):
        _refuse_type(name, value, "a column name or a sequence of column names")
    found = (value,) if isinstance(value, str) else tuple(value)
    for element in found:
        if not isinstance(element, str):
            raise TypeError(f"{name} must hold column names (str); got {_describe(element)} in {_describe(found)}")
    for element in found:
        if found.count(element) > 1:
            raise ValueError(f"{name} names {element!r} more than once; got {list(found)}")
    if within is not None:
        for element in found:
            if element not in within:
                raise ValueError(f"{name} names {element!r}, which is not in {within_name} {list(within)}")
    return found


def file_path(name, value):
    """``value`` as a :class:`pathlib.Path`: a non-empty ``str`` or an :class:`os.PathLike` of one.

    >>> file_path("path", b"data/table1.csv")
    Traceback (most recent call last):
    ...
    TypeError: path must be a file path (str or os.PathLike); got b'data/table1.csv'
    """
    text = os.fspath(value) if isinstance(value, (str, os.PathLike)) else None
    if not isinstance(text, str):
        _refuse_type(name, value, "a file path (str or os.PathLike)")
    if not text:
        raise ValueError(f"{name} must not be empty")
    return Path(text)
