"""The README's table of which notebook writes which file of figures/ is the truth: every file, once, by its writer."""

import json
import re
from pathlib import Path

from flexpanel.report.results import RESULTS

ROOT = Path(__file__).resolve().parents[1]
SAVED = re.compile(r"""(savefig|save_gif)\(\s*[\w.]+\s*,\s*["'](\w+)["']""")


def written_by_the_notebooks():
    """Notebook stem -> the figures/ files it writes: its result tables (RESULTS), and what its code saves by name."""
    writes = {nb.stem: set() for nb in sorted((ROOT / "notebooks").glob("*.ipynb"))}
    for name, spec in RESULTS.items():
        writes[spec.notebook].add(f"{name}.csv")
    for stem in writes:
        cells = json.loads((ROOT / "notebooks" / f"{stem}.ipynb").read_text())["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        for kind, name in SAVED.findall(code):
            writes[stem].update(f"{name}.{ext}" for ext in (("gif",) if kind == "save_gif" else ("png", "pdf")))
    return {stem: files for stem, files in writes.items() if files}


def listed_in_the_readme():
    text = (ROOT / "README.md").read_text()
    table = text[text.index("| notebook | writes into `figures/` |"):].split("\n\n")[0].splitlines()[2:]
    listed = {}
    for row in table:
        notebook, files = (cell.strip() for cell in row.strip("|").split("|"))
        names = set()
        for item in re.findall(r"`([^`]+)`", files):
            stem, extensions = item.rsplit(".", 1)
            names.update(f"{stem}.{ext}" for ext in extensions.split("/"))
        listed[notebook.strip("`").removesuffix(".ipynb")] = names
    return listed


def test_the_readme_lists_what_each_notebook_writes():
    assert listed_in_the_readme() == written_by_the_notebooks()


def test_every_stored_file_has_its_writer():
    stored = {p.name for p in (ROOT / "figures").iterdir() if p.is_file()}
    assert stored == set().union(*written_by_the_notebooks().values())
