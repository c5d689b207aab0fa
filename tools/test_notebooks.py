"""Strict nbval of the notebooks run elsewhere, then every figure file they wrote compared with figures/, byte for byte.

Used by ``make test`` and ``make test-machines``. Nothing in the work tree is written:

1. the notebooks are copied into a temporary folder, and run there by strict nbval
   (``pytest --nbval``, stored outputs compared; only memory addresses and kernel paths
   sanitised, ``tools/nbval_sanitize.cfg``), ``--jobs`` notebooks at a time, the ``--last``
   ones (the overview, which reads the others' result tables) alone afterwards;
2. the package writes their tables and figures into the temporary folder's ``figures/``
   (the environment variable ``FLEXPANEL_FIGURES_DIR``);
3. that folder is compared with the repository's ``figures/``: the same files, the same bytes.
   A file that differs is named, with the first differing line of a CSV.

``--env NAME=VALUE`` (repeatable) runs it all in a changed numerical environment, as another
machine would compute (``make test-machines``): e.g. ``OPENBLAS_NUM_THREADS=1``,
``GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA``, ``FLEXPANEL_ULPS=4`` (:mod:`flexpanel.data.perturbation`).
Every step runs even when an earlier one fails; the exit status is 1 if any failed.

    python tools/test_notebooks.py [--jobs N] [--env NAME=VALUE ...] [--last NB ...] [--keep DIR] NB [...]
"""

from __future__ import annotations

import argparse
import difflib
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SANITIZE = ROOT / "tools" / "nbval_sanitize.cfg"


def nbval(notebooks, *, jobs, env, rootdir):
    """Strict nbval of ``notebooks`` (paths in the temporary folder); True when every cell passed."""
    if not notebooks:
        return True
    command = [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-c", str(ROOT / "pyproject.toml"),
               "--rootdir", str(rootdir), "--nbval", "--nbval-current-env", "--nbval-sanitize-with", str(SANITIZE)]
    if jobs > 1 and len(notebooks) > 1:
        command += ["-n", str(min(jobs, len(notebooks))), "--dist", "loadfile"]  # a notebook's cells on one worker
    return subprocess.run([*command, *map(str, notebooks)], env=env, cwd=rootdir).returncode == 0


def compare_folders(written, stored):
    """Lines that say which files differ between the folder the notebooks wrote and ``figures/``; [] if none."""
    written_names = {p.relative_to(written).as_posix() for p in written.rglob("*") if p.is_file()}
    stored_names = {p.relative_to(stored).as_posix() for p in stored.rglob("*") if p.is_file()}
    problems = [f"{name}: written by the notebooks, not in {stored.name}/" for name in sorted(written_names - stored_names)]
    problems += [f"{name}: in {stored.name}/, not written by the notebooks" for name in sorted(stored_names - written_names)]
    for name in sorted(written_names & stored_names):
        new, old = (written / name).read_bytes(), (stored / name).read_bytes()
        if new == old:
            continue
        problem = f"{name}: differs ({len(old)} bytes stored, {len(new)} written)"
        if name.endswith(".csv"):
            diff = [line for line in difflib.unified_diff(old.decode().splitlines(), new.decode().splitlines(),
                                                          "stored", "written", n=0, lineterm="")
                    if line[:1] in "+-" and not line.startswith(("---", "+++"))]
            problem += "".join(f"\n      {line}" for line in diff[:4])
        problems.append(problem)
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--jobs", "-j", type=int, default=2, help="notebooks at once (default 2)")
    parser.add_argument("--last", action="append", default=[], type=Path,
                        help="run this notebook alone, after the others (it reads their result tables)")
    parser.add_argument("--env", action="append", default=[], metavar="NAME=VALUE",
                        help="a numerical setting to run under (repeatable)")
    parser.add_argument("--figures", type=Path, default=ROOT / "figures", help="the stored figures (default figures/)")
    parser.add_argument("--keep", type=Path, help="run in this folder (created) and keep it, instead of a temporary one")
    args = parser.parse_args(argv)

    settings = dict(item.split("=", 1) for item in args.env)
    label = " ".join(args.env) or "this machine's settings"
    work = Path(tempfile.mkdtemp(prefix="flexpanel-notebooks-")) if args.keep is None else args.keep.resolve()
    (work / "notebooks").mkdir(parents=True, exist_ok=True)
    copies = {}
    for path in args.notebooks:
        copies[path.resolve()] = shutil.copy2(path, work / "notebooks" / path.name)
    last = {p.resolve() for p in args.last}
    env = {**os.environ, **settings, "FLEXPANEL_FIGURES_DIR": str(work / "figures")}

    print(f"== notebooks under {label}: strict nbval in {work}", flush=True)
    start = time.perf_counter()
    passed = nbval([copies[p] for p in copies if p not in last], jobs=args.jobs, env=env, rootdir=work)
    for path in (p for p in copies if p in last):
        passed = nbval([copies[path]], jobs=1, env=env, rootdir=work) and passed
    problems = compare_folders(work / "figures", args.figures.resolve())
    seconds = time.perf_counter() - start
    if problems:
        print(f"== figures/ under {label}: {len(problems)} file(s) not reproduced byte for byte:")
        print("\n".join(f"   {line}" for line in problems))
    else:
        print(f"== figures/ under {label}: every file reproduced byte for byte")
    print(f"== notebooks under {label}: nbval {'passed' if passed else 'FAILED'}, "
          f"figures {'the same' if not problems else 'DIFFER'} ({seconds:.0f} s)", flush=True)
    if args.keep is None:
        shutil.rmtree(work, ignore_errors=True)
    return 0 if passed and not problems else 1


if __name__ == "__main__":
    sys.exit(main())
