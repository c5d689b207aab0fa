"""A CSV file as a grid: its header, and where each data row's cells are, without reading them as numbers.

The rows are those Python's :mod:`csv` reader gives (``strict=True``, the default dialect),
blank rows left out (an empty line, or one whose cells are all white space), each with the
number of its first physical line. A file without lone carriage returns, fields longer than
:func:`csv.field_size_limit` and quotes other than around a whole cell (``"x_M"``) is split
with numpy, all rows at once (:class:`Spans`); any other file is read by :mod:`csv` itself
(:class:`Records`, several times slower). Both give the same grid; a test holds them equal.
"""

from __future__ import annotations

import csv
import io

import numpy as np

from .numbers import padded, separated

__all__ = ["read_grid", "Spans", "Records"]

_NEWLINE, _RETURN, _COMMA, _QUOTE = (ord(c) for c in "\n\r,\"")
#: Bytes that make a row non-blank: ASCII, neither a comma nor white space that str.strip removes.
_SOLID = np.ones(256, dtype=bool)
_SOLID[list(b", \t\x0b\x0c\x1c\x1d\x1e\x1f")] = False
_SOLID[0x80:] = False  # non-ASCII: possibly white space (U+00A0, U+3000 ...), decided by str.strip


def _decode(path, raw):
    """The file's text (UTF-8, an optional byte-order mark); ValueError naming the line of a bad byte."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = raw[: error.start].count(b"\n") + 1
        raise ValueError(f"{path}: line {line}: not UTF-8 text (byte {raw[error.start]:#04x} at offset "
                         f"{error.start}); save the file as UTF-8") from None


def read_grid(path, raw):
    """The grid of the file ``path`` whose bytes are ``raw``: a :class:`Spans` or a :class:`Records`.

    Raises
    ------
    ValueError
        For bytes that are not UTF-8 and for text the csv reader refuses, naming the file and the line.
    """
    body = raw[3:] if raw.startswith(b"\xef\xbb\xbf") else raw
    text = None if body.isascii() else _decode(path, raw)  # ASCII is UTF-8
    crlf = b"\r" in body
    if not (crlf and body.count(b"\r") != body.count(b"\r\n")):  # no lone carriage return
        buffer = np.frombuffer(body, dtype=np.uint8)
        buffer = _unquoted(buffer) if b'"' in body else buffer
        if buffer is not None:
            grid = Spans(buffer, crlf)
            if grid.longest_line < csv.field_size_limit():
                return grid
    return Records(path, _decode(path, raw) if text is None else text)


def _unquoted(buffer):
    """The bytes without their quotes if each pair of quotes encloses a whole cell without separators; else None.

    So ``"x_M","z_M"`` (a header as R's write.csv writes it) is read as ``x_M,z_M``, as csv reads it;
    any other use of quotes (a quoted comma or line break, a doubled quote) is left to csv.
    """
    quotes = np.flatnonzero(buffer == _QUOTE)
    if len(quotes) % 2:
        return None
    opening, closing = quotes[0::2], quotes[1::2]
    before = buffer[np.maximum(opening - 1, 0)]
    after = buffer[np.minimum(closing + 1, len(buffer) - 1)]
    whole = (((before == _COMMA) | (before == _NEWLINE) | (opening == 0))
             & ((after == _COMMA) | (after == _NEWLINE) | (after == _RETURN) | (closing == len(buffer) - 1)))
    separators = np.flatnonzero((buffer == _COMMA) | (buffer == _NEWLINE) | (buffer == _RETURN))
    if not whole.all() or (np.searchsorted(separators, closing) != np.searchsorted(separators, opening)).any():
        return None
    keep = np.ones(len(buffer), dtype=bool)
    keep[quotes] = False
    return buffer[keep]


class Spans:
    """The grid of a file without quotes, found with numpy: each cell a span of the file's bytes.

    Attributes
    ----------
    header_line : int
        The physical line of the header (the first non-blank line); 0 if the file has none.
    header : list of str
        The header's cells, stripped of white space.
    lines : numpy.ndarray of int
        The physical line of each data row.
    counts : numpy.ndarray of int
        The number of cells of each data row.
    """

    def __init__(self, buffer, crlf):
        self.buffer = buffer
        self.padded = padded(buffer)  # as numbers.read_cells reads it: a line break after the last byte
        # Every comma and line break, in file order; a line ends at its line break (or at the end of the file).
        self.separators = np.flatnonzero((buffer == _COMMA) | (buffer == _NEWLINE))
        breaks = np.flatnonzero(buffer[self.separators] == _NEWLINE)
        if len(buffer) and buffer[-1] != _NEWLINE:
            self.separators = np.append(self.separators, len(buffer))
            breaks = np.append(breaks, len(self.separators) - 1)
        ends = self.separators[breaks]
        starts = np.concatenate([[0], ends[:-1] + 1])[: len(ends)].astype(np.int64)  # (no line in an empty file)
        first = np.concatenate([[0], breaks[:-1] + 1])[: len(ends)].astype(np.int64)  # each line's first separator
        if crlf:
            ends = ends - ((ends > starts) & (buffer[np.maximum(ends - 1, 0)] == _RETURN))
        self.longest_line = int((ends - starts).max(initial=0))
        blank = self._blank(starts, ends)
        rows = np.flatnonzero(~blank) if blank.any() else slice(0, len(starts))
        lines = np.arange(len(starts))[rows]
        self.header_line = int(lines[0]) + 1 if lines.size else 0
        if lines.size:
            header = bytes(buffer[starts[lines[0]]:ends[lines[0]]]).decode("utf-8")
            self.header = [cell.strip() for cell in header.split(",")]
        else:
            self.header = []
        rows = lines[1:] if blank.any() else slice(1, len(starts))  # the data rows: the non-blank lines after it
        self.lines = lines[1:] + 1
        self.starts, self.ends, self.first = starts[rows], ends[rows], first[rows]
        self.counts = breaks[rows] - self.first + 1
        self._separators = {}

    def _blank(self, starts, ends):
        """True for each line without a cell that holds anything but white space."""
        buffer = self.buffer
        blank = ends == starts
        maybe = np.flatnonzero(~blank & ~_SOLID[buffer[np.minimum(starts, len(buffer) - 1)]])
        if maybe.size:  # lines that do not start with a solid byte: look for one in their first bytes
            window = starts[maybe, None] + np.arange(16)
            found = (_SOLID[buffer[np.minimum(window, len(buffer) - 1)]] & (window < ends[maybe, None])).any(axis=1)
            for line in maybe[~found]:  # the rest (long white space, non-ASCII characters) as str.strip sees it
                cells = bytes(buffer[starts[line]:ends[line]]).decode("utf-8").split(",")
                blank[line] = not any(cell.strip() for cell in cells)
        return blank

    def cells(self, position, n_rows):
        """(buffer, starts, ends) of the cells in column ``position`` of the first ``n_rows`` data rows.

        Those rows must have the header's number of cells. The buffer is the file's bytes as
        :func:`flexpanel.data.numbers.read_cells` reads them (each cell followed by a separator).
        """
        last = len(self.header) - 1
        starts = self.starts[:n_rows] if position == 0 else self._separator(position - 1, n_rows) + 1
        ends = self.ends[:n_rows] if position == last else self._separator(position, n_rows)
        return self.padded, starts, ends

    def _separator(self, k, n_rows):
        """Where the k-th comma of each of the first ``n_rows`` rows is (each comma found once per file)."""
        found = self._separators.get(k)
        if found is None or len(found) < n_rows:
            found = self._separators[k] = self.separators[self.first[:n_rows] + k]
        return found[:n_rows]

    def text(self, position, row):
        """The cell in column ``position`` of data row ``row`` (0-based), stripped of white space."""
        _, starts, ends = self.cells(position, row + 1)
        return bytes(self.buffer[starts[row]:ends[row]]).decode("utf-8").strip()


class Records:
    """The grid of any file, read by :mod:`csv` (quoted cells, cells holding commas or line breaks).

    Has the attributes of :class:`Spans`.
    """

    def __init__(self, path, text):
        reader = csv.reader(io.StringIO(text, newline=""), strict=True)
        records, line = [], 1
        while True:
            try:
                cells = next(reader)
            except StopIteration:
                break
            except csv.Error as error:
                raise ValueError(f"{path}: line {reader.line_num}: cannot be read as CSV ({error})") from None
            if cells and any(cell.strip() for cell in cells):
                records.append((line, [cell.strip() for cell in cells]))
            line = reader.line_num + 1
        self.header_line, self.header = records[0] if records else (0, [])
        self.rows = [cells for _, cells in records[1:]]
        self.lines = np.array([line for line, _ in records[1:]], dtype=np.int64)
        self.counts = np.array([len(cells) for cells in self.rows], dtype=np.int64)

    def cells(self, position, n_rows):
        """As :meth:`Spans.cells`: the cells (stripped) laid out in a buffer of their own (numbers.separated)."""
        return separated([cells[position] for cells in self.rows[:n_rows]])

    def text(self, position, row):
        """As :meth:`Spans.text`."""
        return self.rows[row][position]
