"""read_table over generated files agrees with a plain row-by-row reader: the same frame and attributes, or message."""

import csv
import io
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexpanel.data import read_table

from reference_reader import reference_read_table
from malformed import cells as odd_cells

NAMES = ["a", "b", "c", "d"]
plain_cells = st.one_of(st.integers(-500, 500).map(str), st.integers(1, 9).map(str),
                        st.floats(-1e3, 1e3, allow_nan=False).map(lambda x: f"{x:.3f}"))
padding = st.sampled_from(["", "", "", " ", "\t", "\u00a0"])


@st.composite
def files(draw):
    """(bytes of a CSV file, the read_table arguments) with now and then a defect of any kind read_table names."""
    header = draw(st.lists(st.sampled_from(NAMES), min_size=1, max_size=4, unique=draw(st.integers(0, 9)) > 0))
    n_rows = draw(st.integers(0, 8))
    rows = []
    for _ in range(n_rows):
        count = len(header) + (draw(st.sampled_from([-1, 1])) if draw(st.integers(0, 19)) == 0 else 0)
        row = [draw(padding) + draw(plain_cells if draw(st.integers(0, 7)) else odd_cells) + draw(padding)
               for _ in range(max(count, 1))]
        rows.append(row)
    if rows and draw(st.booleans()):  # a repeated row: a duplicated key, if the key is asked for
        rows.append(list(draw(st.sampled_from(rows))))
    out = io.StringIO(newline="")
    terminator = draw(st.sampled_from(["\n", "\n", "\r\n", "\r"]))
    quoting = draw(st.sampled_from([csv.QUOTE_MINIMAL, csv.QUOTE_MINIMAL, csv.QUOTE_ALL]))
    writer = csv.writer(out, lineterminator=terminator, quoting=quoting)
    lines = [header] + rows
    for index in range(len(lines)):
        if draw(st.integers(0, 9)) == 0:
            out.write(draw(st.sampled_from(["", "  ", ",,", " , ", "\u3000"])) + terminator)  # a blank line
        writer.writerow(lines[index])
    text = out.getvalue()
    if draw(st.booleans()):
        text = text[: -len(terminator)]  # no line break after the last row
    raw = (b"\xef\xbb\xbf" if draw(st.integers(0, 9)) == 0 else b"") + text.encode("utf-8")
    columns = tuple(draw(st.lists(st.sampled_from(NAMES[:3]), min_size=1, max_size=3, unique=True)))
    chosen = st.lists(st.sampled_from(columns), max_size=len(columns), unique=True).map(tuple)
    return raw, columns, dict(key=draw(chosen), positive=draw(chosen), integer=draw(chosen))


def outcome(read, path, columns, options):
    try:
        return read(path, columns, **options), None
    except ValueError as error:
        return None, str(error)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(case=files())
def test_read_table_reads_any_file_as_the_plain_reader_does(case):
    raw, columns, options = case
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "generated.csv"
        path.write_bytes(raw)
        expected, expected_error = outcome(reference_read_table, path, columns, options)
        got, got_error = outcome(read_table, path, columns, options)
    assert got_error == expected_error
    if expected is not None:
        pd.testing.assert_frame_equal(got, expected, check_exact=True)
        assert (got.to_numpy().view(np.int64) == expected.to_numpy().view(np.int64)).all()  # signed zeros too
        assert got.attrs == expected.attrs
