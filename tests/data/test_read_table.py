"""read_table: strict number syntax, arguments refused before any work, paths read as given."""

import os

import pytest

import flexpanel.data as data
from flexpanel.data import DATA_DIR, read_table

TABLE1 = DATA_DIR / "table1.csv"
POSES = ["L_a", "L_b", "x_M", "z_M", "beta_deg"]


def table1_with(tmp_path, row, column, text):
    """data/table1.csv with one cell (data row ``row``, 1-based) replaced by ``text``."""
    lines = TABLE1.read_text(encoding="utf-8").splitlines()
    cells = lines[row].split(",")
    cells[lines[0].split(",").index(column)] = text
    lines[row] = ",".join(cells)
    target = tmp_path / "table1_variant.csv"
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return target


# ---------------------------------------------------------------------------------------------------------------
# Strict number syntax: what Python's float() and int() accept beyond plain ASCII numbers is refused by name.

@pytest.mark.parametrize(
    "column, text, problem",
    [
        pytest.param("x_M", "1_200", "is not a number", id="underscore"),
        pytest.param("x_M", "1_7_4.06", "is not a number", id="underscores"),
        pytest.param("x_M", "\u0661\u0667\u0664.\u0660\u0666", "is not a number", id="arabic-indic-digits"),
        pytest.param("L_a", "\uff12\uff10\uff10", "is not a number", id="full-width-digits"),
        pytest.param("series", "\uff11", "is not an integer", id="full-width-digit-in-integer-column"),
        pytest.param("series", "\u0661", "is not an integer", id="arabic-indic-digit-in-integer-column"),
        pytest.param("series", "1_0", "is not an integer", id="underscore-in-integer-column"),
        pytest.param("beta_deg", "\u0967\u0969.\u0969\u096e", "is not a number", id="devanagari-digits"),
    ],
)
def test_only_ascii_numbers_without_separators_are_read(tmp_path, column, text, problem):
    bad = table1_with(tmp_path, 4, column, text)
    with pytest.raises(ValueError) as info:
        read_table(bad, ["series", *POSES], integer=("series",))
    message = str(info.value)
    assert message.startswith(f"{bad}: row 4 (line 5), column '{column}': {text!r} {problem}"), message


@pytest.mark.parametrize("text, value", [(" 174.06 ", 174.06), ("+174.06", 174.06), ("1.7406e2", 174.06),
                                         ("17406E-2", 174.06), (".5", 0.5), ("5.", 5.0), ("-0", -0.0),
                                         ("\u00a0174.06\u3000", 174.06)])
def test_plain_numbers_are_read_as_python_reads_them(tmp_path, text, value):
    table = read_table(table1_with(tmp_path, 2, "x_M", text), POSES)
    assert table.x_M.iloc[1] == value and str(table.x_M.iloc[1]) == str(value)


def test_the_first_offending_cell_is_named_in_row_then_column_order(tmp_path):
    lines = TABLE1.read_text(encoding="utf-8").splitlines()
    header = lines[0].split(",")
    bad = tmp_path / "several.csv"

    def save(row=None, column=None, text=None):
        if row is not None:
            cells = lines[row].split(",")
            cells[header.index(column)] = text
            lines[row] = ",".join(cells)
        bad.write_text("\n".join(lines) + "\n", encoding="utf-8")

    lines[12] = lines[12] + ",1"  # a row with one cell too many, after the bad cells
    lines.append(lines[3])        # a duplicated pose, at the end
    save(9, "x_M", "x")           # a later row
    save(6, "z_M", "z")
    save(6, "beta_deg", "b")      # row 6: beta_deg is named before z_M in the columns asked for
    columns = ["L_a", "L_b", "beta_deg", "z_M", "x_M"]
    with pytest.raises(ValueError, match=r"row 6 \(line 7\), column 'beta_deg': 'b' is not a number"):
        read_table(bad, columns)
    save(6, "beta_deg", "13.38")
    with pytest.raises(ValueError, match=r"row 6 \(line 7\), column 'z_M': 'z' is not a number"):
        read_table(bad, columns)
    save(6, "z_M", "-120.0")
    with pytest.raises(ValueError, match=r"row 9 \(line 10\), column 'x_M': 'x' is not a number"):
        read_table(bad, columns)
    save(9, "x_M", "200.0")
    with pytest.raises(ValueError, match=r"line 13 \(row 12\) has 8 cells, the header has 7"):
        read_table(bad, columns)
    lines[12] = lines[12].rsplit(",", 1)[0]
    save()
    with pytest.raises(ValueError, match=r"row 16 \(line 17\), columns \['L_a', 'L_b'\]: .* duplicates row 3"):
        read_table(bad, columns, key=("L_a", "L_b"))


def test_a_bad_cell_is_named_in_a_long_file(tmp_path):
    rows = [f"{i},{150 + i % 250},{1000 + i}.25,-1{i % 97}.5" for i in range(100_000)]
    rows[87_654] = "87654,154,88654.25,-1_2.5"
    path = tmp_path / "long.csv"
    path.write_text("id,L_b,L_a,z_M\n" + "\n".join(rows) + "\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"row 87655 \(line 87656\), column 'z_M': '-1_2.5' is not a number"):
        read_table(path, ["id", "L_a", "z_M"], key="id", integer="id")
    rows[87_654] = "87654,154,88654.25,-12.5"
    path.write_text("id,L_b,L_a,z_M\n" + "\n".join(rows) + "\n", encoding="utf-8")
    table = read_table(path, ["id", "L_a", "z_M"], key="id", integer="id")
    assert len(table) == 100_000 and table.z_M.iloc[87_654] == -12.5 and table.attrs["decimals"]["L_a"] == 2


# ---------------------------------------------------------------------------------------------------------------
# Arguments: refused by name before the file is read.

@pytest.mark.parametrize(
    "arguments, error, expected",
    [
        pytest.param(dict(columns=["L_a", "L_a"]), ValueError, r"columns names 'L_a' more than once",
                     id="repeated-column"),
        pytest.param(dict(columns=["L_a", "L_b"], key=("L_a", "x_M")), ValueError,
                     r"key names 'x_M', which is not in columns \['L_a', 'L_b'\]", id="key-outside-columns"),
        pytest.param(dict(columns=["L_a", "L_b"], positive=("z_M",)), ValueError,
                     r"positive names 'z_M', which is not in columns", id="positive-outside-columns"),
        pytest.param(dict(columns=["L_a", "L_b"], integer=("series",)), ValueError,
                     r"integer names 'series', which is not in columns", id="integer-outside-columns"),
        pytest.param(dict(columns=["L_a", "L_b"], key="x_M"), ValueError,
                     r"key names 'x_M', which is not in columns", id="a-single-name-outside-columns"),
        pytest.param(dict(columns=None), TypeError, r"columns must be a column name or a sequence of column names; "
                     r"got None", id="columns-none"),
        pytest.param(dict(columns=[]), ValueError, r"columns must name at least one column", id="no-columns"),
        pytest.param(dict(columns=["L_a", 3]), TypeError, r"columns must hold column names \(str\); got 3",
                     id="a-name-not-a-string"),
        pytest.param(dict(columns={"L_a", "L_b"}), TypeError, r"columns must be a column name or a sequence",
                     id="an-unordered-set"),
        pytest.param(dict(columns=["L_a"], key=b"L_a"), TypeError, r"key must be a column name or a sequence",
                     id="key-bytes"),
        pytest.param(dict(columns=["L_a", "L_b"], key=("L_b", "L_b")), ValueError, r"key names 'L_b' more than once",
                     id="repeated-key"),
    ],
)
def test_bad_arguments_are_refused_by_name_before_the_file_is_read(arguments, error, expected):
    with pytest.raises(error, match=expected):
        read_table("no/such/file.csv", **arguments)  # the arguments are refused before the path is looked at


def test_repeated_columns_do_not_return_repeated_rows():
    with pytest.raises(ValueError, match=r"columns names 'L_a' more than once"):
        read_table(TABLE1, ["L_a", "L_a"])


def test_a_single_name_is_one_name():
    one = read_table(TABLE1, "L_a")
    assert list(one.columns) == ["L_a"] and len(one) == 15
    assert read_table(TABLE1, POSES, key="beta_deg", positive="L_a", integer="L_b").equals(read_table(TABLE1, POSES))
    with pytest.raises(ValueError, match=r"row 6 \(line 7\), columns \['L_a'\]: \{'L_a': 250.0\} duplicates row 2"):
        read_table(TABLE1, POSES, key="L_a")  # a one-column key, not the characters 'L', '_', 'a'


@pytest.mark.parametrize("path, expected", [(b"data/table1.csv", r"path must be a file path \(str or os.PathLike\); "
                                             r"got b'data/table1.csv'"),
                                            (3, r"path must be a file path \(str or os.PathLike\); got 3"),
                                            (None, r"path must be a file path \(str or os.PathLike\); got None")])
def test_a_path_that_is_not_a_path_is_refused_by_type(path, expected):
    with pytest.raises(TypeError, match=expected):
        read_table(path, POSES)


def test_a_file_name_the_system_cannot_look_up_is_refused_by_name(tmp_path):
    name = "t" * 300 + ".csv"
    with pytest.raises(ValueError, match=rf"{name}: cannot be read \(File name too long\)"):
        read_table(tmp_path / name, POSES)
    with pytest.raises(ValueError, match=r"path must not be empty"):
        read_table("", POSES)
    with pytest.raises(ValueError, match=r"cannot be read \(Is a directory\)"):
        read_table(tmp_path, POSES)
    with pytest.raises(ValueError, match=r"'table\\x001.csv': cannot be read \(embedded null byte\)"):
        read_table("table\x001.csv", POSES)


def test_a_long_column_name_is_named_as_missing():
    with pytest.raises(ValueError, match=r"missing column\(s\) \['" + "c" * 300 + r"'\]"):
        read_table(TABLE1, ["c" * 300])


# ---------------------------------------------------------------------------------------------------------------
# Paths: a relative path is read from the working directory only; repo_path names the repository's own files.

def test_a_relative_path_is_read_from_the_working_directory_only(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=r"^data/table1.csv: no such file"):
        read_table("data/table1.csv", POSES)  # the repository's file is not read in its place
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "table1.csv").write_text("L_a,L_b,x_M,z_M,beta_deg\n1,2,3,4,5\n", encoding="utf-8")
    assert read_table("data/table1.csv", POSES).L_a.tolist() == [1.0]  # the user's own file


def test_repo_path_names_the_repositorys_files_from_any_folder(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    path = data.repo_path("data/table1.csv")
    assert path == TABLE1 and path.is_absolute() and len(read_table(path, POSES)) == 15
    assert data.repo_path(os.path.join("data", "tables2_6.csv")) == DATA_DIR / "tables2_6.csv"
    with pytest.raises(ValueError, match=r"data/table7.csv: no such file or folder in the repository \("):
        data.repo_path("data/table7.csv")
    with pytest.raises(ValueError, match=r"repo_path takes a path relative to the repository's root; got '/"):
        data.repo_path(TABLE1)
    with pytest.raises(ValueError, match=r"repo_path takes a path inside the repository; got '../data/table1.csv'"):
        data.repo_path("../data/table1.csv")
    with pytest.raises(TypeError, match=r"relative must be a file path"):
        data.repo_path(b"data/table1.csv")


def test_no_reader_falls_back_to_the_repository():
    import flexpanel.data
    import flexpanel.data.paths

    assert not hasattr(flexpanel.data, "find") and not hasattr(flexpanel.data.paths, "find")
