"""load_table1: the transcription is read as printed, and bad files are refused by name."""

import numpy as np
import pytest

from flexpanel import load_table1
from flexpanel.data import DATA_DIR, repo_path

TABLE1 = DATA_DIR / "table1.csv"


def write_variant(tmp_path, edit):
    """Copy data/table1.csv with its lines changed by ``edit`` (a function on the list)."""
    lines = TABLE1.read_text().splitlines()
    target = tmp_path / "table1_bad.csv"
    target.write_text("\n".join(edit(lines)) + "\n")
    return target


def replace_cell(lines, row, column, value):
    header = lines[0].split(",")
    cells = lines[row].split(",")
    cells[header.index(column)] = value
    return lines[:row] + [",".join(cells)] + lines[row + 1:]


def test_table1_as_printed():
    t1 = load_table1()
    assert len(t1) == 15
    assert list(t1.columns) == ["series", "L_b", "L_a", "x_M", "z_M", "beta_deg", "ratio_mm_per_deg"]
    assert (t1.dtypes == np.float64).all()
    # Spot checks against the printed table (first row, last row).
    assert t1.iloc[0][["L_b", "L_a", "x_M", "z_M", "beta_deg"]].tolist() == [150, 200, 174.06, -120.79, 13.38]
    assert t1.iloc[-1][["L_b", "L_a", "ratio_mm_per_deg"]].tolist() == [350, 400, 3.509]
    # Five series of 5, 4, 3, 2, 1 poses; every pose has L_a > L_b (Table 1 bends one way).
    assert t1.groupby("series").size().tolist() == [5, 4, 3, 2, 1]
    assert (t1.L_a > t1.L_b).all()
    assert t1.attrs["decimals"] == {
        "series": 0, "L_b": 0, "L_a": 0, "x_M": 2, "z_M": 2, "beta_deg": 2, "ratio_mm_per_deg": 3,
    }


def test_default_path_is_data_table1():
    assert load_table1().equals(load_table1(TABLE1))


@pytest.mark.parametrize(
    "edit, expected",
    [
        pytest.param(
            lambda ls: [ls[0].replace(",z_M", ",zM")] + ls[1:],
            r"missing column\(s\) \['z_M'\]",
            id="missing-column",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 4, "x_M", "21O.10"),
            r"row 4 \(line 5\), column 'x_M': '21O.10' is not a number",
            id="non-numeric",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 7, "beta_deg", ""),
            r"row 7 \(line 8\), column 'beta_deg': '' is not a number",
            id="empty-cell",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 2, "z_M", "nan"),
            r"row 2 \(line 3\), column 'z_M': 'nan' is not finite",
            id="nan",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 9, "beta_deg", "inf"),
            r"row 9 \(line 10\), column 'beta_deg': 'inf' is not finite",
            id="inf",
        ),
        pytest.param(
            lambda ls: ls + [ls[3]],
            r"row 16 \(line 17\), columns \['L_a', 'L_b'\]: .* duplicates row 3",
            id="duplicate-pose",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 5, "L_b", "0"),
            r"row 5 \(line 6\), column 'L_b': '0' must be positive",
            id="zero-length",
        ),
        pytest.param(
            lambda ls: replace_cell(ls, 11, "L_a", "-300"),
            r"row 11 \(line 12\), column 'L_a': '-300' must be positive",
            id="negative-length",
        ),
        pytest.param(lambda ls: ls[:1], r"no data rows", id="header-only"),
        pytest.param(lambda ls: [ls[0]] + [line + ",1" for line in ls[1:]],
                     r"line 2 \(row 1\) has 8 cells, the header has 7", id="one-cell-more-per-row"),
        pytest.param(lambda ls: ls[:5] + [ls[5].rsplit(",", 1)[0]] + ls[6:],
                     r"line 6 \(row 5\) has 6 cells, the header has 7", id="one-cell-less"),
        pytest.param(lambda ls: [ls[0].replace("x_M", "z_M")] + ls[1:],
                     r"line 1: column name\(s\) \['z_M'\] appear more than once", id="duplicated-column-name"),
        pytest.param(lambda ls: ls[:3] + ["", "  "] + ls[3:6] + [replace_cell(ls, 6, "x_M", "x")[6]] + ls[7:],
                     r"row 6 \(line 9\), column 'x_M'", id="line-numbers-after-blank-lines"),
        pytest.param(lambda ls: replace_cell(ls, 3, "z_M", "-1e-400"),
                     r"row 3 \(line 4\), column 'z_M': '-1e-400' underflows to 0", id="underflow"),
        pytest.param(lambda ls: replace_cell(ls, 4, "series", "1.5"),
                     r"row 4 \(line 5\), column 'series': '1.5' is not an integer", id="non-integer-series"),
        pytest.param(lambda ls: [ls[0]] + [ls[1].replace("174.06", '"174.06')] + ls[2:],
                     r"cannot be read as CSV", id="tokenizer-error"),
        pytest.param(lambda ls: [], r"the file is empty", id="empty-file"),
    ],
)
def test_bad_table1_is_refused_by_name(tmp_path, edit, expected):
    bad = write_variant(tmp_path, edit)
    with pytest.raises(ValueError, match=expected) as info:
        load_table1(bad)
    assert str(bad) in str(info.value)  # the message names the file


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        load_table1(tmp_path / "absent.csv")


def test_a_file_that_is_not_utf8_is_named_with_its_line(tmp_path):
    bad = tmp_path / "latin1.csv"
    bad.write_bytes(TABLE1.read_bytes().replace(b"series", b"s\xe9ries", 1))
    with pytest.raises(ValueError, match=r"latin1.csv: line 1: not UTF-8 text"):
        load_table1(bad)


def test_zero_is_not_underflow(tmp_path):
    ok = write_variant(tmp_path, lambda ls: replace_cell(ls, 3, "z_M", "-0.000e0"))
    assert load_table1(ok).z_M.iloc[2] == 0.0


def test_a_relative_path_is_read_from_the_working_directory(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)  # as from notebooks/: data/table1.csv is not below the working directory
    assert len(load_table1(repo_path("data/table1.csv"))) == 15
    with pytest.raises(ValueError, match="data/table1.csv: no such file"):
        load_table1("data/table1.csv")  # not looked up from the repository's root
    with pytest.raises(ValueError, match="data/absent.csv: no such file"):
        load_table1("data/absent.csv")
