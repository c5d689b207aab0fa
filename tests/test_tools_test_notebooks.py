"""tools/test_notebooks.py (make test): strict nbval elsewhere, then the files written compared with figures/."""

import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from test_notebooks import compare_folders  # noqa: E402

TOOL = ROOT / "tools" / "test_notebooks.py"


def test_compare_folders_names_every_difference(tmp_path):
    written, stored = tmp_path / "written", tmp_path / "figures"
    for folder in (written, stored):
        folder.mkdir()
        (folder / "same.png").write_bytes(b"\x89PNG same")
    (written / "new.csv").write_text("a\n1\n")
    (stored / "old.pdf").write_bytes(b"%PDF")
    (written / "table.csv").write_text("x\n1.000001\n")
    (stored / "table.csv").write_text("x\n1.000002\n")
    problems = compare_folders(written, stored)
    assert problems[0] == "new.csv: written by the notebooks, not in figures/"
    assert problems[1] == "old.pdf: in figures/, not written by the notebooks"
    assert problems[2].startswith("table.csv: differs") and "-1.000002" in problems[2] and "+1.000001" in problems[2]
    assert len(problems) == 3


def notebook(path, source, output):
    """A notebook of one cell that writes FLEXPANEL_FIGURES_DIR/out.txt, stored executed with ``output``."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    cell = nbformat.v4.new_code_cell(source, execution_count=1)
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=output)]
    nb.cells = [cell]
    nbformat.write(nb, path)
    return path


WRITE = ("import os, pathlib; folder = pathlib.Path(os.environ['FLEXPANEL_FIGURES_DIR']); folder.mkdir(exist_ok=True); "
         "(folder / 'out.txt').write_text(os.environ.get('SETTING', 'plain')); print('wrote')")


@pytest.mark.parametrize("setting, stored, passes", [(None, "plain", True), ("other", "plain", False),
                                                      ("other", "other", True)])
def test_runs_elsewhere_compares_and_leaves_the_folder_alone(tmp_path, setting, stored, passes):
    folder = tmp_path / "nb"
    folder.mkdir()
    book = notebook(folder / "a.ipynb", WRITE, "wrote\n")
    figures = tmp_path / "figures"
    figures.mkdir()
    (figures / "out.txt").write_text(stored)
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    done = subprocess.run([sys.executable, str(TOOL), "--jobs", "1", "--figures", str(figures),
                           *(["--env", f"SETTING={setting}"] if setting else []), str(book)],
                          capture_output=True, text=True, timeout=300)
    assert (done.returncode == 0) == passes, done.stdout + done.stderr
    assert ("every file reproduced byte for byte" in done.stdout) == passes
    if not passes:
        assert "out.txt: differs" in done.stdout
    after = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert after == before  # nothing written where the notebooks and figures live


def test_a_failing_cell_fails_the_run(tmp_path):
    folder = tmp_path / "nb"
    folder.mkdir()
    book = notebook(folder / "a.ipynb", WRITE.replace("print('wrote')", "print('changed')"), "wrote\n")
    figures = tmp_path / "figures"
    figures.mkdir()
    (figures / "out.txt").write_text("plain")
    done = subprocess.run([sys.executable, str(TOOL), "--jobs", "1", "--figures", str(figures), str(book)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 1
    assert "nbval FAILED" in done.stdout
