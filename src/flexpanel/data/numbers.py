"""How a table's cell is read as a number: one rule, stated for one cell and applied to a whole column at once.

A cell holds a number written with the ASCII digits 0-9: an optional sign, digits with at
most one decimal point, an optional exponent (``-12.5``, ``.5``, ``5.``, ``1.25e-3``),
with white space around it allowed. Nothing else is read: no digit separators (``1_200``)
and no other digits (Arabic-Indic, full-width ...), both of which Python's ``float`` and
``int`` accept; ``nan`` and ``inf`` are refused as not finite.

- :func:`cell_problem` is the rule for one cell, in plain Python (regular expressions and
  ``float``); it also words what is wrong with a bad cell.
- :func:`read_cells` applies the same rule to many cells at once: a small state machine run
  over the cells' bytes, two characters per step for every cell together, that also
  accumulates each cell's digits, so that a mantissa below 2**53 with a power of ten of at
  most 22 is converted exactly as ``float`` does (one correctly rounded product or quotient
  of two exact doubles, Clinger's fast path); other numbers go through ``float`` itself.
  Tests hold the two functions equal over generated cells.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .precision import decimals

__all__ = ["cell_problem", "read_cells", "separated", "padded", "SEPARATORS", "WIDTH"]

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


# ---------------------------------------------------------------------------------------------------------------
# The state machine of _NUMBER (and _INTEGER), surrounding white space included.

# Character classes: one per digit, so that a step of the machine also knows the digit's value. END is a separator
# (a comma or a line break), which ends a cell; HIGH a byte of a non-ASCII character, whose cell is read by
# cell_problem itself (str.strip removes non-ASCII white space too).
END, SPACE, PLUS, MINUS, POINT, EXPONENT, OTHER, HIGH, DIGIT = range(9)  # DIGIT + d for the digit d
_N_CLASSES = DIGIT + 10
_DIGITS = range(DIGIT, DIGIT + 10)
SEPARATORS = b",\n\r"
_CLASS = np.full(256, OTHER, dtype=np.uint16)
_CLASS[list(b" \t\x0b\x0c\x1c\x1d\x1e\x1f")] = SPACE  # with \n and \r: the ASCII characters str.strip removes
_CLASS[list(SEPARATORS)] = END
_CLASS[ord("+")], _CLASS[ord("-")], _CLASS[ord(".")] = PLUS, MINUS, POINT
_CLASS[list(b"eE")] = EXPONENT
_CLASS[list(b"0123456789")] = _DIGITS
_CLASS[0x80:] = HIGH

# States: before the number, after its sign, in its integer digits, after a point without digits before it,
# after a point that follows digits, in the fraction, after the exponent's e, after its sign, in its digits,
# in the white space after an integer, after a number without exponent, after an exponent; rejected; read by
# cell_problem. Each has a copy, + ENDED, for a cell whose end has been read: it stays there, whatever follows
# (the next cells).
(START, SIGNED, DIGITS, BARE_POINT, POINT_AFTER, FRACTION, EXP_MARK, EXP_SIGNED, EXP_DIGITS, TRAIL_INTEGER, TRAIL,
 TRAIL_EXPONENT, REJECTED, BY_HAND) = range(14)
ENDED = 14
_N_STATES = 2 * ENDED
_STEPS = {  # state -> {class: next state}, digits as DIGIT; any other step is to REJECTED
    START: {SPACE: START, PLUS: SIGNED, MINUS: SIGNED, DIGIT: DIGITS, POINT: BARE_POINT},
    SIGNED: {DIGIT: DIGITS, POINT: BARE_POINT},
    DIGITS: {DIGIT: DIGITS, POINT: POINT_AFTER, EXPONENT: EXP_MARK, SPACE: TRAIL_INTEGER},
    BARE_POINT: {DIGIT: FRACTION},
    POINT_AFTER: {DIGIT: FRACTION, EXPONENT: EXP_MARK, SPACE: TRAIL},
    FRACTION: {DIGIT: FRACTION, EXPONENT: EXP_MARK, SPACE: TRAIL},
    EXP_MARK: {PLUS: EXP_SIGNED, MINUS: EXP_SIGNED, DIGIT: EXP_DIGITS},
    EXP_SIGNED: {DIGIT: EXP_DIGITS},
    EXP_DIGITS: {DIGIT: EXP_DIGITS, SPACE: TRAIL_EXPONENT},
    TRAIL_INTEGER: {SPACE: TRAIL_INTEGER},
    TRAIL: {SPACE: TRAIL},
    TRAIL_EXPONENT: {SPACE: TRAIL_EXPONENT},
}
_INTEGER_ENDS = (DIGITS, TRAIL_INTEGER)
_NUMBER_ENDS = (DIGITS, POINT_AFTER, FRACTION, EXP_DIGITS, TRAIL_INTEGER, TRAIL, TRAIL_EXPONENT)
_EXPONENT_ENDS = (EXP_DIGITS, TRAIL_EXPONENT)

# What one step (a state, a character's class) does: the next state, and what it does to the number: mantissa =
# mantissa * scale + add (a digit d of the mantissa: * 10 + d; anything else: * 1 + 0), the same for the exponent,
# one more decimal for a digit of the fraction, and the minus signs of the number and of its exponent.
_NEXT = np.full((_N_STATES, _N_CLASSES), REJECTED, dtype=np.int64)
_SCALE, _ADD, _EXP_SCALE, _EXP_ADD = (np.full(_NEXT.shape, value) for value in (1.0, 0.0, 1.0, 0.0))
_DECIMAL = np.zeros(_NEXT.shape, dtype=np.int8)
_NEGATIVE, _NEGATIVE_EXPONENT = np.zeros(_NEXT.shape, dtype=bool), np.zeros(_NEXT.shape, dtype=bool)
_NEXT[:ENDED, HIGH] = BY_HAND
for _state, _steps in _STEPS.items():
    for _class, _next in _steps.items():
        _NEXT[_state, _DIGITS if _class == DIGIT else _class] = _next
_NEXT[:ENDED, END] = np.arange(ENDED) + ENDED
_NEXT[ENDED:, :] = np.arange(ENDED, _N_STATES)[:, None]
_NEXT[BY_HAND, :] = BY_HAND + ENDED
_MANTISSA_STATES = [START, SIGNED, DIGITS, BARE_POINT, POINT_AFTER, FRACTION]
_SCALE[np.ix_(_MANTISSA_STATES, _DIGITS)] = 10.0
_ADD[np.ix_(_MANTISSA_STATES, _DIGITS)] = np.arange(10.0)
_DECIMAL[np.ix_([BARE_POINT, POINT_AFTER, FRACTION], _DIGITS)] = 1
_EXP_SCALE[np.ix_([EXP_MARK, EXP_SIGNED, EXP_DIGITS], _DIGITS)] = 10.0
_EXP_ADD[np.ix_([EXP_MARK, EXP_SIGNED, EXP_DIGITS], _DIGITS)] = np.arange(10.0)
_NEGATIVE[START, MINUS] = _NEGATIVE_EXPONENT[EXP_MARK, MINUS] = True

# The machine run over the cells also remembers the signs seen, in its state: state + _N_STATES * signs (bit 0: a
# negative number, bit 1: a negative exponent), so that no step has to track them.
_SIGNED_STATES = 4 * _N_STATES
_STATE, _SIGNS = np.arange(_SIGNED_STATES) % _N_STATES, np.arange(_SIGNED_STATES) // _N_STATES
_SIGNED_NEXT = _NEXT[_STATE] + _N_STATES * (_SIGNS[:, None] | _NEGATIVE[_STATE] | 2 * _NEGATIVE_EXPONENT[_STATE])
# What the final (signed) state says about a cell, as bits of _FINAL.
GOOD_NUMBER, GOOD_INTEGER, WITH_EXPONENT, NEGATIVE, NEGATIVE_EXPONENT, READ_BY_HAND = (1 << bit for bit in range(6))
_FINAL_OF_STATE = (GOOD_NUMBER * np.isin(_STATE % ENDED, _NUMBER_ENDS)
                   | GOOD_INTEGER * np.isin(_STATE % ENDED, _INTEGER_ENDS)
                   | WITH_EXPONENT * np.isin(_STATE % ENDED, _EXPONENT_ENDS)
                   | NEGATIVE * (_SIGNS & 1 > 0) | NEGATIVE_EXPONENT * (_SIGNS & 2 > 0)
                   | READ_BY_HAND * (_STATE % ENDED == BY_HAND))

# It reads two characters per step: the one-step tables composed, indexed by state * _N_CLASSES**2 + pair, where
# pair = first class * _N_CLASSES + second class is looked up for both bytes at once (_PAIR).
_S, _C1, _C2 = np.ix_(range(_SIGNED_STATES), range(_N_CLASSES), range(_N_CLASSES))
_MID = _SIGNED_NEXT[_S, _C1]
_S, _MID2 = _S % _N_STATES, _MID % _N_STATES
# Per step, two lookups: the next state (times _N_CLASSES**2, ready to index with) in the low 16 bits and the
# decimals the step adds above them; and scale + 1j * add of the mantissa (of the exponent, in its own table).
_STEP = (_SIGNED_NEXT[_MID, _C2] * _N_CLASSES ** 2
         | (_DECIMAL[_S, _C1] + _DECIMAL[_MID2, _C2]).astype(np.int64) << 16).astype(np.uint32).ravel()
_MANTISSA_STEP = (_SCALE[_S, _C1] * _SCALE[_MID2, _C2]
                  + 1j * (_ADD[_S, _C1] * _SCALE[_MID2, _C2] + _ADD[_MID2, _C2])).ravel()
_EXPONENT_STEP = (_EXP_SCALE[_S, _C1] * _EXP_SCALE[_MID2, _C2]
                  + 1j * (_EXP_ADD[_S, _C1] * _EXP_SCALE[_MID2, _C2] + _EXP_ADD[_MID2, _C2])).ravel()
_FINAL = np.zeros(_SIGNED_STATES * _N_CLASSES ** 2, dtype=np.uint8)  # indexed by state * _N_CLASSES**2, as _STEP
_FINAL[::_N_CLASSES ** 2] = _FINAL_OF_STATE
_BYTES = np.arange(1 << 16)
_PAIR = (_CLASS[_BYTES & 0xFF] * _N_CLASSES + _CLASS[_BYTES >> 8]).astype(np.uint16)  # little-endian: 1st byte low
assert _STEP.size <= 1 << 16  # the next state fits in the low 16 bits of _STEP

#: Cells longer than this many bytes, and cells with non-ASCII characters, are read by cell_problem one by one.
WIDTH = 40
#: Cells run through the state machine together (a block that stays in the processor's cache).
BLOCK = 1 << 15
#: Clinger's fast path: an integer mantissa below 2**53 and a power of ten up to 1e22 are exact doubles, so that
#: their product or quotient, rounded once, is the correctly rounded value float() gives.
_EXACT_MANTISSA, _FAST_POWER = 2.0 ** 53, 22
_POWERS = np.array([10.0 ** p for p in range(_FAST_POWER + 1)])


def separated(texts):
    r"""(buffer, starts, ends) of cells laid end to end, each followed by a line break, as :func:`read_cells` reads.

    A separator inside a text (a quoted comma or line break) is laid out as the byte 0x7f: either
    way the cell is not a number.

    >>> buffer, starts, ends = separated(["1.5", "2,5"])
    >>> bytes(buffer[:8]), starts.tolist(), ends.tolist()
    (b'1.5\n2\x7f5\n', [0, 4], [3, 7])
    """
    encoded = [text.encode("utf-8").translate(_NO_SEPARATORS) for text in texts]
    lengths = np.array([len(cell) for cell in encoded], dtype=np.int64)
    ends = np.cumsum(lengths + 1) - 1
    return padded(np.frombuffer(b"\n".join(encoded) + b"\n", dtype=np.uint8)), ends - lengths, ends


_NO_SEPARATORS = bytes.maketrans(SEPARATORS, b"\x7f" * len(SEPARATORS))


def padded(buffer):
    """``buffer`` in an 8-byte aligned array followed by line breaks, as :func:`read_cells` reads it fastest."""
    words = np.full(len(buffer) // 8 + WIDTH // 8 + 3, int.from_bytes(b"\n" * 8, "little"), dtype="<u8")
    result = words.view(np.uint8)
    result[: len(buffer)] = buffer
    return result


def read_cells(buffer, starts, ends, *, integer=False, positive=False):
    """The cells ``buffer[starts[i]:ends[i]]`` (UTF-8 bytes) read by the rule of :func:`cell_problem`.

    Parameters
    ----------
    buffer : numpy.ndarray of uint8
        The bytes that hold the cells: each cell followed by a separator (a comma or a line
        break, :data:`SEPARATORS`) and holding none. Read fastest from :func:`padded`
        (else from a padded copy).
    starts, ends : numpy.ndarray of int
        Where each cell starts and ends in ``buffer`` (surrounding white space included).
    integer, positive : bool
        As for :func:`cell_problem`.

    Returns
    -------
    values : numpy.ndarray of float64
        ``float(text)`` of each good cell (meaningless where ``bad``).
    places : numpy.ndarray of int64
        Decimals printed in each good cell (:func:`flexpanel.data.precision.decimals`).
    bad : numpy.ndarray of bool
        True exactly where :func:`cell_problem` of the stripped cell is not None.

    Examples
    --------
    >>> values, places, bad = read_cells(*separated(["174.06", "1_200", " -1.5e2", "3"]))
    >>> values[~bad].tolist(), places[~bad].tolist(), bad.tolist()
    ([174.06, -150.0, 3.0], [2, 1, 0], [False, True, False, False])
    """
    n = len(starts)
    values, places, bad = np.empty(n), np.zeros(n, dtype=np.int64), np.zeros(n, dtype=bool)
    if not n:
        return values, places, bad
    if len(buffer) < 8 * (int(ends.max()) // 8 + WIDTH // 8 + 3) or buffer.ctypes.data % 8:
        buffer = padded(buffer)
    words = buffer[: len(buffer) // 8 * 8].view("<u8")
    for first in range(0, n, BLOCK):
        block = slice(first, min(first + BLOCK, n))
        values[block], places[block], bad[block] = _read_block(buffer, words, starts[block], ends[block], integer)
    if positive:
        bad |= ~(values > 0)
    return values, places, bad


def _pairs(words, starts, width):
    """The class pairs (_PAIR) of each cell's first ``width`` characters (even): (cells, width / 2)."""
    pairs = np.empty((len(starts), width // 2), dtype=np.uint16)
    word, shift = starts >> 3, (starts & 7).astype(np.uint64) * np.uint64(8)
    high_shift = np.uint64(63) - shift  # two shifts, never one by 64 bits
    low, high = np.empty(len(starts), dtype=np.uint64), np.empty(len(starts), dtype=np.uint64)
    for first in range(0, width, 8):  # eight characters at a time, from the two aligned words they lie across
        np.take(words, word + first // 8, out=low)
        np.take(words, word + first // 8 + 1, out=high)
        np.right_shift(low, shift, out=low)
        np.left_shift(high, np.uint64(1), out=high)
        np.left_shift(high, high_shift, out=high)
        np.bitwise_or(low, high, out=low)
        lanes = min(4, (width - first) // 2)
        np.take(_PAIR, low.astype("<u8", copy=False).view("<u2").reshape(-1, 4)[:, :lanes],
                out=pairs[:, first // 2: first // 2 + lanes])
    return pairs


def _run(pairs, exponents):
    """The machine over ``pairs``: what the final states say (_FINAL), mantissas, decimals, exponents."""
    n = len(pairs)
    index, step, added = np.zeros(n, dtype=np.uint32), np.zeros(n, dtype=np.uint32), np.empty(n, dtype=np.uint32)
    mantissa, exponent, places = np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.uint32)
    scale_add = np.empty(n, dtype=complex)
    for k in range(pairs.shape[1]):  # float accumulators: exact below 2**53, and never overflowing for WIDTH digits
        np.bitwise_and(step, 0xFFFF, out=index)
        index += pairs[:, k]
        np.take(_STEP, index, out=step)
        np.right_shift(step, 16, out=added)
        places += added
        np.take(_MANTISSA_STEP, index, out=scale_add)
        mantissa *= scale_add.real
        mantissa += scale_add.imag
        if exponents:
            np.take(_EXPONENT_STEP, index, out=scale_add)
            exponent *= scale_add.real
            exponent += scale_add.imag
    return np.take(_FINAL, step & 0xFFFF), mantissa, places, exponent


def _read_block(buffer, words, starts, ends, integer):
    """read_cells on one block of cells (``positive`` aside)."""
    length = ends - starts
    width = int(min(length.max(), WIDTH))
    pairs = _pairs(words, starts, width + width % 2)  # two characters per step
    final, mantissa, places, _ = _run(pairs, exponents=False)
    long = length > WIDTH
    good = (final & (GOOD_INTEGER if integer else GOOD_NUMBER) > 0) & ~long
    with_exponent = np.flatnonzero(good & (final & WITH_EXPONENT > 0))
    if with_exponent.size:  # the few cells with an exponent, run again to read it
        exponent = _run(pairs[with_exponent], exponents=True)[3]
        power = -places.astype(np.float64)
        power[with_exponent] += np.where(final[with_exponent] & NEGATIVE_EXPONENT, -exponent, exponent)
        fast = good & (mantissa < _EXACT_MANTISSA) & (np.abs(power) <= _FAST_POWER)
        ten_to = _POWERS[np.minimum(np.abs(power), _FAST_POWER).astype(np.intp)]
        values = np.where(power < 0, mantissa / ten_to, mantissa * ten_to)  # one rounding, never by 1 / 10**k
    else:
        fast = good & (mantissa < _EXACT_MANTISSA) & (places <= _FAST_POWER)
        values = mantissa / np.take(_POWERS, np.minimum(places, _FAST_POWER))
    np.negative(values, out=values, where=final & NEGATIVE > 0)
    bad = ~good
    slow = np.flatnonzero(good & ~fast)
    if slow.size:  # many digits or a large power of ten: float itself (numpy's bytes-to-float calls it)
        text = np.lib.stride_tricks.sliding_window_view(buffer, WIDTH)[starts[slow]]
        text = np.where(_CLASS[text] == SPACE, ord(" "), text)  # white space as float strips it
        text[np.arange(WIDTH) >= length[slow, None]] = 0
        values[slow] = text.view(f"S{WIDTH}").ravel().astype(np.float64)
        bad[slow] = ~np.isfinite(values[slow]) | ((mantissa[slow] > 0) & (values[slow] == 0.0))  # over-, underflow
    for cell in np.flatnonzero((final & READ_BY_HAND > 0) | long):
        text = bytes(buffer[starts[cell]:ends[cell]]).decode("utf-8").strip()
        bad[cell] = cell_problem(text, integer) is not None
        if not bad[cell]:
            values[cell], places[cell] = float(text), decimals(text)
    return values, places, bad
