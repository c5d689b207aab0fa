"""Execute notebooks in place, a fresh kernel each, reproducibly, some at a time in parallel.

Used by ``make reproduce``. Each notebook runs with its own folder as working directory
(as nbval does), cell timing is not recorded, streams are coalesced, and the file is only
rewritten when execution succeeded, so a failing notebook keeps its stored outputs.

    python tools/run_notebooks.py [--jobs N] [--first NB] [--last NB] NB [...]

(each option may be repeated).

Scheduling: up to ``--jobs`` notebooks run at once, in the order given, except that the
``--first`` ones start first (give the longest ones). ``--last`` notebooks read every other
notebook's results (the overview): they run alone, after all the others, in the order given.
No other notebook reads another's results.

Output: one line per notebook as it finishes (seconds, name), then a summary: the
notebooks run, the wall time, and which files of ``notebooks/`` and ``figures/`` now differ
from the last commit (what ``git status`` shows), with what to do about them. Exit status 1
if a notebook failed, with its name and error.

Kernels are started with CurveZMQ transport encryption when pyzmq supports it (the kernel
manager's ``transport_encryption = "auto"``; the ipykernel spec declares support), so that
ipykernel does not print its "Kernel is running over TCP without encryption" notice.
"""

from __future__ import annotations

import argparse
import asyncio
import re
import subprocess
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

import nbformat
import zmq
from jupyter_client.manager import AsyncKernelManager
from nbclient import NotebookClient
from traitlets.config import Config

KERNEL_NAME = "python3"
ANSI = re.compile(r"\x1b\[[0-9;]*m")  # colours of IPython's tracebacks


@dataclass
class Result:
    path: Path
    seconds: float
    error: str | None = None  # None: success
    rewritten: bool = False
    skipped: bool = False  # not run, because a notebook whose results it reads failed (the --last ones)


def kernel_config() -> Config:
    """Kernel manager settings: encrypted sockets (CurveZMQ) where pyzmq and jupyter_client can."""
    config = Config()
    if "transport_encryption" in AsyncKernelManager.class_trait_names() and zmq.has("curve"):
        config.KernelManager.transport_encryption = "auto"  # the ipykernel spec declares "curve"
    return config


async def execute(path: Path) -> Result:
    """Run one notebook in a fresh kernel; rewrite it only when it succeeded and changed."""
    start = time.perf_counter()
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(
        nb,
        config=kernel_config(),  # the client creates (and so shuts down) its kernel manager
        timeout=1800,
        kernel_name=KERNEL_NAME,
        record_timing=False,
        coalesce_streams=True,  # one stream output per cell, however the kernel chunked it
        resources={"metadata": {"path": str(path.parent)}},
    )
    try:
        await client.async_execute()
    except Exception as error:  # a cell raised, a timeout, a dead kernel: report, keep the file
        return Result(path, time.perf_counter() - start, error=_describe(error))
    text = nbformat.writes(nb) + "\n"
    rewritten = path.read_text() != text
    if rewritten:
        path.write_text(text)
    return Result(path, time.perf_counter() - start, rewritten=rewritten)


def _describe(error: BaseException) -> str:
    text = str(error).strip()
    # nbclient's CellExecutionError carries the cell and the traceback; others: say what.
    if type(error).__name__ != "CellExecutionError":
        text = "".join(traceback.format_exception_only(type(error), error)).strip()
    return text


def plan(paths, first, last):
    """Order the notebooks: return (the others, --first ones first; the last).

    The options are scheduling hints: those naming notebooks that are not run are left out
    (``make notebook NB=...`` runs one notebook with the Makefile's options).
    """
    rest = [p for p in paths if str(p) not in last]
    rest.sort(key=lambda p: str(p) not in first)  # stable: --first ones first, the rest in order
    return rest, [p for p in paths if str(p) in last]


async def run_all(rest, last, jobs, report) -> list[Result]:
    slots = asyncio.Semaphore(jobs)

    async def one(path):
        async with slots:
            result = await execute(path)
        report(result)
        return result

    order = list(await asyncio.gather(*(one(p) for p in rest)))  # started in order, jobs at a time
    for path in last:
        if any(r.error for r in order):
            result = Result(path, 0.0, error="not run: it reads every other notebook's results, and one failed",
                            skipped=True)
        else:
            result = await execute(path)
        report(result)
        order.append(result)
    return order


def changed_paths(folders):
    """The paths under ``folders`` that differ from the last commit (``git status --porcelain``), or None outside git."""
    try:
        done = subprocess.run(["git", "status", "--porcelain", "--", *map(str, folders)], capture_output=True,
                              text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return [line for line in done.stdout.splitlines() if line.strip()]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--jobs", "-j", type=int, default=2, help="notebooks at once (default 2)")
    parser.add_argument("--first", action="append", default=[], help="start this notebook first")
    parser.add_argument("--last", action="append", default=[], help="run this notebook after all others")
    parser.add_argument("--figures", type=Path, default=Path("figures"), help="folder to compare (default figures/)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be at least 1")
    rest, last = plan(args.notebooks, args.first, args.last)

    width = max(len(str(p)) for p in args.notebooks)

    def report(result):
        if result.error is None:
            note = "" if result.rewritten else "  (unchanged)"
            print(f"{result.seconds:6.1f} s  {str(result.path):<{width}}{note}", flush=True)
        elif result.skipped:
            print(f"     -    {str(result.path):<{width}}  {result.error}", flush=True)
        else:
            print(f"{result.seconds:6.1f} s  {str(result.path):<{width}}  FAILED", flush=True)

    print(f"executing {len(args.notebooks)} notebooks, {args.jobs} at a time", flush=True)
    start = time.perf_counter()
    results = asyncio.run(run_all(rest, last, args.jobs, report))
    wall = time.perf_counter() - start

    ran = [r for r in results if not r.skipped]
    failed = [r for r in ran if r.error is not None]
    skipped = [r for r in results if r.skipped]
    print(f"-- {len(ran)} of {len(results)} notebooks run in {wall:.1f} s wall time "
          f"(sum of notebook times {sum(r.seconds for r in ran):.1f} s); "
          f"{sum(r.rewritten for r in results)} notebook files rewritten")
    changed = changed_paths([args.figures, *sorted({p.parent for p in args.notebooks})])
    if changed is None:
        print("-- not a git work tree: nothing to compare with")
    elif not changed:
        print("-- notebooks and figures: the same as the last commit (git status is clean there)")
    else:
        print(f"-- {len(changed)} paths differ from the last commit (git status --porcelain):")
        print("\n".join(f"   {line}" for line in changed[:40]) + ("\n   ..." if len(changed) > 40 else ""))
        print("-- if you changed the code or the notebooks: read the diff (git diff) and commit these files with your "
              "change. If you changed nothing, this machine computes the stored outputs differently: restore them with "
              "`git checkout -- notebooks figures` and report it (README, 'On your machine').")
    if failed:
        for r in failed:
            error = r.error if sys.stderr.isatty() else ANSI.sub("", r.error)
            print(f"\n== {r.path} failed:\n{error}", file=sys.stderr)
        names = ", ".join(str(r.path) for r in failed)
        not_run = f"; not run: {', '.join(str(r.path) for r in skipped)}" if skipped else ""
        sys.exit(f"\nrun_notebooks.py: {len(failed)} notebook(s) failed: {names} (their stored outputs are kept)"
                 f"{not_run}")


if __name__ == "__main__":
    main()
