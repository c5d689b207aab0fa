"""The product speaks of the paper and the project only: no words of how the work was organised.

Every text a reader meets (README files, notebooks, the package's docstrings and comments, the benchmarks, the
tools, the data's notes) is searched for words that belong to the making of the project, not to its content.
"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PRODUCT = ["README.md", "data", "notebooks", "src", "benchmarks", "tools", "Makefile", ".ci"]
SUFFIXES = {".md", ".py", ".ipynb", ".csv", ".cfg", ".j2", ".json", ""}
#: Words of the development process (whole words, any case).
PROCESS_WORDS = re.compile(r"\b(issues?|audit(ed|or|s)?|reviewers?|the lead|who asked|helpers? session|ticket)\b",
                           re.IGNORECASE)


def product_files():
    for entry in PRODUCT:
        path = ROOT / entry
        candidates = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for file in candidates:
            skipped = any(part == "__pycache__" or part.endswith(".egg-info") for part in file.parts)
            if file.suffix in SUFFIXES and not skipped:
                yield file


def test_the_search_covers_the_product():
    files = {file.relative_to(ROOT).as_posix() for file in product_files()}
    assert "README.md" in files and "notebooks/00_overview.ipynb" in files
    assert "src/flexpanel/report/claims.py" in files and "benchmarks/bench_ik.py" in files


@pytest.mark.parametrize("file", list(product_files()), ids=lambda f: f.relative_to(ROOT).as_posix())
def test_no_process_words(file):
    text = file.read_text(encoding="utf-8", errors="replace")
    if "image/png" in text:  # notebooks: leave out embedded images
        text = re.sub(r'"image/png": "[^"]*"', "", text)
    found = [(text.count("\n", 0, m.start()) + 1, m.group(0)) for m in PROCESS_WORDS.finditer(text)]
    assert found == [], f"{file.relative_to(ROOT)}: process words at lines {found}"
