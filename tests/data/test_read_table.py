"""read_table: paths read as given."""

import os

import pytest

import flexpanel.data as data
from flexpanel.data import DATA_DIR, read_table

TABLE1 = DATA_DIR / "table1.csv"
POSES = ["L_a", "L_b", "x_M", "z_M", "beta_deg"]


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
