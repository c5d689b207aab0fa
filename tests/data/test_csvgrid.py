"""The grid of a CSV file found with numpy (Spans) is the one the csv module gives (Records)."""

import csv
import io

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexpanel.data.csvgrid import Records, Spans, read_grid

cell_text = st.text(" \t\u00a0\u30000123456789.-eE_xa\u0661,\"\n\r", max_size=6)


def grids_agree(raw):
    """read_grid of ``raw`` has the header, rows, line numbers, cell counts and cells that csv gives."""
    grid = read_grid("generated.csv", raw)
    records = Records("generated.csv", raw.decode("utf-8-sig"))
    assert (grid.header_line, grid.header) == (records.header_line, records.header)
    assert grid.lines.tolist() == records.lines.tolist() and grid.counts.tolist() == records.counts.tolist()
    for row in np.flatnonzero(grid.counts == len(grid.header)):
        for position in range(len(grid.header)):
            assert grid.text(position, row) == records.text(position, row)
    return grid


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rows=st.lists(st.lists(cell_text, min_size=1, max_size=4), max_size=6),
       terminator=st.sampled_from(["\n", "\r\n", "\r"]), quoting=st.sampled_from([csv.QUOTE_MINIMAL, csv.QUOTE_ALL]),
       blank=st.sampled_from(["", " ", ",,", "\u3000,", "\t , "]), last_break=st.booleans())
def test_the_numpy_grid_is_the_csv_grid(rows, terminator, quoting, blank, last_break):
    out = io.StringIO(newline="")
    writer = csv.writer(out, lineterminator=terminator, quoting=quoting)
    for number, row in enumerate(rows):
        if number % 3 == 1:
            out.write(blank + terminator)
        writer.writerow(row)
    text = out.getvalue()
    text = text if last_break or not text else text[: -len(terminator)]
    grids_agree(text.encode("utf-8"))


@pytest.mark.parametrize("text, kind", [
    ("a,b\n1,2\n", Spans),
    ('"a","b"\r\n1,"2"\r\n', Spans),                # quotes around whole cells: still split with numpy
    ('"a","b"\n1,"2,5"\n', Records),                # a quoted comma
    ('"a","b"\n1,"2""5"\n', Records),               # a doubled quote
    ("a,b\r1,2\r", Records),                        # lone carriage returns
    ("\ufeffa,b\n\n , \n1,2", Spans),               # byte-order mark, blank lines, no final line break
    ("", Spans),                                    # no byte at all
])
def test_which_files_are_split_with_numpy(text, kind):
    assert type(grids_agree(text.encode("utf-8"))) is kind


def test_a_line_longer_than_csv_reads_is_left_to_csv():
    with pytest.raises(ValueError, match=r"line 2: cannot be read as CSV \(field larger than field limit"):
        read_grid("long.csv", b"a\n" + b"1" * (csv.field_size_limit() + 1) + b"\n")
