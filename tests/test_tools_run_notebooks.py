"""tools/run_notebooks.py (make reproduce): parallel, ordered, in place, and a failure keeps the stored outputs."""

import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
RUNNER = ROOT / "tools" / "run_notebooks.py"


def notebook(path, *sources):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [nbformat.v4.new_code_cell(source) for source in sources]
    nbformat.write(nb, path)
    return path


def run(folder, *args):
    return subprocess.run([sys.executable, str(RUNNER), *map(str, args)], cwd=folder,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture
def books(tmp_path):
    # a and b write result files into figures/ (their folder's parent, as the notebooks do) and record when
    # they ran; c reads a's result; the summary reads all of them.
    (tmp_path / "figures").mkdir()
    folder = tmp_path / "nb"
    folder.mkdir()

    def log(name):
        return f"import time; open('../order.txt', 'a').write('{name} %.3f\\n' % time.time())"

    return {
        "a": notebook(folder / "a.ipynb", log("a"), "time.sleep(1.0)",
                      "open('../figures/a.csv', 'w').write('x\\n1\\n')", log("a")),
        "b": notebook(folder / "b.ipynb", log("b"), "open('../figures/b.csv', 'w').write('x\\n2\\n')",
                      "print('b', flush=True); print('done')", "time.sleep(0.5)", log("b")),
        "c": notebook(folder / "c.ipynb", "print(open('../figures/a.csv').read().split()[-1])", log("c")),
        "summary": notebook(folder / "summary.ipynb", "import os; print(sorted(os.listdir('../figures')))",
                            log("summary")),
    }


def spans(tmp_path):
    times = {}
    for line in (tmp_path / "order.txt").read_text().split("\n"):
        if line:
            name, stamp = line.split()
            times.setdefault(name, []).append(float(stamp))
    return {name: (min(t), max(t)) for name, t in times.items()}


def test_two_at_a_time_in_order_with_outputs_and_summary(books, tmp_path):
    (tmp_path / "figures" / "a.csv").write_text("x\n1\n")  # as a and b write them, for c and the summary
    done = run(tmp_path, "--jobs", "2", "--first", books["b"], "--last", books["summary"], books["a"], books["b"],
               books["c"], books["summary"])
    assert done.returncode == 0, done.stdout + done.stderr
    ran = spans(tmp_path)
    assert ran["a"][0] < ran["b"][1] and ran["b"][0] < ran["a"][1]  # a and b ran at the same time
    assert ran["summary"][0] > max(end for name, (_, end) in ran.items() if name != "summary")
    assert "without encryption" not in done.stderr  # the kernels talk over CurveZMQ-encrypted sockets
    assert "WARNING" not in done.stderr  # nor any other notice (a kernel left running would say so)
    lines = done.stdout.splitlines()
    assert sum(str(books[n]) in line and " s " in line for n in books for line in lines) == 4
    assert "4 of 4 notebooks run" in done.stdout
    assert "not a git work tree" in done.stdout  # nothing to compare with
    nb = nbformat.read(books["c"], as_version=4)
    assert nb.cells[0].outputs[0]["text"] == "1\n"
    assert all("execution" not in cell.metadata for cell in nb.cells)  # record_timing=False
    b = nbformat.read(books["b"], as_version=4)
    assert [o["text"] for o in b.cells[2].outputs] == ["b\ndone\n"]  # coalesced streams


def test_a_failing_notebook_keeps_its_outputs_and_fails_the_command(books, tmp_path):
    # c, stored with an output, now raises: its file must stay as it was.
    nb = nbformat.read(books["c"], as_version=4)
    nb.cells[0].source = "raise RuntimeError('stale result')"
    nb.cells[0].outputs = [nbformat.v4.new_output("stream", name="stdout", text="1\n")]
    nb.cells[0].execution_count = 1
    nbformat.write(nb, books["c"])
    stored = books["c"].read_text()
    broken = notebook(tmp_path / "nb" / "broken.ipynb", "1 / 0")
    done = run(tmp_path, "--last", books["summary"], broken, books["c"], books["summary"])
    assert done.returncode != 0
    assert books["c"].read_text() == stored
    assert "2 notebook(s) failed" in done.stderr and "not run: " in done.stderr
    assert "broken.ipynb" in done.stderr and "ZeroDivisionError" in done.stderr
    assert "c.ipynb" in done.stderr and "RuntimeError: stale result" in done.stderr
    assert "not run" in done.stdout  # the summary reads every result: not run after a failure
    assert "WARNING" not in done.stderr  # no notice from the kernels (encryption, orphaned kernels)


def test_the_summary_compares_with_the_last_commit(books, tmp_path):
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t", "-C", str(tmp_path)]
    subprocess.run([*git, "init", "-q"], check=True)
    (tmp_path / "figures" / "a.csv").write_text("x\n1\n")
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "stored"], check=True)
    done = run(tmp_path, books["a"], books["b"])  # a rewrites a.csv as committed; b writes a new b.csv
    assert done.returncode == 0, done.stdout + done.stderr
    assert "differ from the last commit" in done.stdout and "?? figures/b.csv" in done.stdout
    assert "figures/a.csv" not in done.stdout  # the same bytes as committed: not listed
    assert "git checkout -- notebooks figures" in done.stdout  # what to do with a dirty tree
    subprocess.run([*git, "add", "-A"], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "all"], check=True)
    again = run(tmp_path, books["a"], books["b"])
    assert "the same as the last commit" in again.stdout
