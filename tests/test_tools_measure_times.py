"""tools/measure_times.py: the README's times block is made from the CSV and rewritten between its markers only."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("measure_times", ROOT / "tools" / "measure_times.py")
measure_times = importlib.util.module_from_spec(spec)
spec.loader.exec_module(measure_times)

COMMON = {"date": "2026-12-15 09:00 UTC", "machine": "Some CPU @ 2.0GHz", "cpus": "2", "load": "1.00 0.90 0.80 / 1.20 1.00 0.90",
          "python": "3.11.2", "commit": "abc1234"}
ROWS = [
    ("first_make_test", "first make test", "125.4", "125.4"),
    ("venv_build", "of which .venv", "47.0", "47.0"),
    ("make_test", "make test", "61.2", "60.0;61.2;65.0"),
    ("make_reproduce", "make reproduce", "49.6", "49.6;48.0;51.0"),
    ("notebook:05b_paper_model_and_mobility.ipynb", "05b", "30.2", "30.2;29.0;31.0"),
    ("notebook:01_table1.ipynb", "01", "1.6", "1.6;1.5;1.7"),
    ("make_html", "make html", "4.1", "4.1;4.0;4.3"),
    ("shooting_wall", "shooting", "0.074", "0.073;0.075"),
    ("shooting_cpu", "shooting cpu", "0.073", "0.072;0.074"),
]


@pytest.fixture
def csv_file(tmp_path):
    path = tmp_path / "results_commands.csv"
    measure_times.write_csv(path, [{"quantity": q, "description": d, "seconds": s, "runs": r, **COMMON}
                                   for q, d, s, r in ROWS])
    return path


def test_block_is_made_from_the_csv(csv_file):
    block = measure_times.render(measure_times.read_csv(csv_file))
    text = " ".join(block.split())
    assert "the first `make test` takes about 2 min 5 s, of which about 47 s build `.venv`" in text
    assert "`make test` takes about 1 min 1 s and `make reproduce` about 50 s" in text
    assert "`05b_paper_model_and_mobility.ipynb`, the longest, about 30 s" in text
    assert "Some CPU @ 2.0GHz, 2 cores" in text and "commit abc1234" in text and "medians of 3 runs" in text
    assert "took 0.074 s (wall; 0.073 s CPU; before and after the commands 0.073, 0.075 s)" in text
    assert "load average 1.00 at the start, 1.20 at the end" in text
    assert max(len(line) for line in block.splitlines()) <= 115


def test_rewrite_touches_only_the_block_of_a_copy(csv_file, tmp_path):
    copy = tmp_path / "README.md"
    original = (ROOT / "README.md").read_text(encoding="utf-8")
    before, after = "# Title\n\n## Time\n", "\n## Next section\nkept as it is\n"
    copy.write_text(f"{before}{measure_times.START}\nold, typed times\n{measure_times.END}{after}", encoding="utf-8")
    block = measure_times.render(measure_times.read_csv(csv_file))
    assert measure_times.rewrite(copy, block)
    assert copy.read_text(encoding="utf-8") == f"{before}{measure_times.START}\n{block}\n{measure_times.END}{after}"
    assert not measure_times.rewrite(copy, block)  # a second time: nothing to change
    assert (ROOT / "README.md").read_text(encoding="utf-8") == original


def test_rewrite_needs_exactly_one_block(tmp_path):
    copy = tmp_path / "README.md"
    copy.write_text("no markers here\n", encoding="utf-8")
    with pytest.raises(SystemExit, match="needs exactly one block"):
        measure_times.rewrite(copy, "text")


def test_command_line_renders_from_the_csv_into_a_copy(csv_file, tmp_path):
    copy = tmp_path / "README.md"
    copy.write_text(f"x\n{measure_times.START}\n{measure_times.END}\ny\n", encoding="utf-8")
    measure_times.main(["--render-only", "--csv", str(csv_file), "--readme", str(copy)])
    assert "`make reproduce` about 50 s" in " ".join(copy.read_text(encoding="utf-8").split())


def test_durations_read_as_prose():
    assert [measure_times.duration(s) for s in (8.4, 59.6, 65, 134.6, 120.2)] == \
        ["8 s", "1 min", "1 min 5 s", "2 min 15 s", "2 min"]
