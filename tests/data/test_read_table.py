"""read_table: arguments refused before any work, paths read as given."""

import os

import pytest

import flexpanel.data as data
from flexpanel.data import DATA_DIR, read_table

TABLE1 = DATA_DIR / "table1.csv"
POSES = ["L_a", "L_b", "x_M", "z_M", "beta_deg"]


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
