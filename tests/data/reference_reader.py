"""A reference for read_table: the same rules as a plain loop over rows and cells (csv module, one cell at a time).

This is how read_table worked before its checks ran over whole columns at once, with the
strict number rule of :func:`flexpanel.data.numbers.cell_problem`; the tests hold the two
equal (the same frame and attributes, or the same message).
"""

import csv
import io
from pathlib import Path

import pandas as pd

from flexpanel.data.numbers import cell_problem
from flexpanel.data.precision import decimals


def reference_read_table(path, columns, *, key=(), positive=(), integer=()):
    """read_table(path, columns, ...) for names given as tuples, on a UTF-8 file that exists."""
    path = Path(path)
    text = path.read_bytes().decode("utf-8-sig")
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
    if not records:
        raise ValueError(f"{path}: the file is empty (no header, no data rows)")
    header_line, header = records[0]
    repeated = sorted({name for name in header if header.count(name) > 1})
    if repeated:
        raise ValueError(f"{path}: line {header_line}: column name(s) {repeated} appear more than once")
    missing = [c for c in columns if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; found {header}")
    rows = records[1:]
    if not rows:
        raise ValueError(f"{path}: no data rows below the header")
    values = {column: [] for column in columns}
    printed = {column: [] for column in columns}
    for row, (line, cells) in enumerate(rows, start=1):
        if len(cells) != len(header):
            raise ValueError(f"{path}: line {line} (row {row}) has {len(cells)} cells, the header has "
                             f"{len(header)}; every row must have exactly the header's cells")
        for column in columns:
            cell = cells[header.index(column)]
            problem = cell_problem(cell, column in integer, column in positive)
            if problem is not None:
                raise ValueError(f"{path}: row {row} (line {line}), column '{column}': {cell!r} {problem}")
            values[column].append(float(cell))
            printed[column].append(decimals(cell))
    table = pd.DataFrame(values, columns=list(columns), dtype="float64")
    seen = {}
    for row, combination in enumerate(zip(*(table[c] for c in key)), start=1):
        if combination in seen:
            raise ValueError(f"{path}: row {row} (line {rows[row - 1][0]}), columns {list(key)}: "
                             f"{dict(zip(key, combination))} duplicates row {seen[combination]}")
        seen[combination] = row
    table.attrs["decimals"] = {c: max(printed[c]) for c in columns}
    table.attrs["cell_decimals"] = printed
    table.attrs["source"] = str(path)
    return table
