"""Execute notebooks in place, top to bottom in a fresh kernel each, reproducibly.

Used by ``make reproduce``. Each notebook runs with its own folder as working
directory (as nbval does), cell timing is not recorded, and the file is only
rewritten when execution succeeded, so a failing notebook keeps its stored outputs.

    python tools/run_notebooks.py notebooks/01_table1.ipynb [...]
"""

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient


def execute(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        timeout=1800,
        kernel_name="python3",
        record_timing=False,
        coalesce_streams=True,  # one stream output per cell, however the kernel chunked it
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()
    text = nbformat.writes(nb) + "\n"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def main(paths):
    if not paths:
        sys.exit("usage: run_notebooks.py NOTEBOOK.ipynb [...]")
    for name in paths:
        path = Path(name)
        print(f"executing {path}", flush=True)
        execute(path)


if __name__ == "__main__":
    main(sys.argv[1:])
