"""Execute notebooks in place, a fresh kernel each, reproducibly, some at a time in parallel.

Used by ``make reproduce``. Each notebook runs with its own folder as working directory
(as nbval does), cell timing is not recorded, streams are coalesced, and the file is only
rewritten when execution succeeded, so a failing notebook keeps its stored outputs.

    python tools/run_notebooks.py [--jobs N] [--first NB] [--after NB=DEP[,DEP...]] [--last NB] NB [...]

(each option may be repeated; ``--after`` pairs for the same NB add up).

Scheduling: up to ``--jobs`` notebooks run at once, in the order given, except that the
``--first`` ones start first (give the longest ones) and a notebook starts only after the
notebooks it reads results from (``--after``) have finished. ``--last`` notebooks read
every other notebook's results: they run alone, after all the others, in the order given.

Output: one line per notebook as it finishes (seconds, name), then a summary: the
notebooks run, the wall time, the files of ``figures/`` whose content changed (hashes
before and after), and ``git status --porcelain``. Exit status 1 if a notebook failed,
with its name and error.

Kernels are started with CurveZMQ transport encryption when pyzmq supports it (the kernel
manager's ``transport_encryption = "auto"``; the ipykernel spec declares support), so that
ipykernel does not print its "Kernel is running over TCP without encryption" notice.
"""

from __future__ import annotations

import argparse
import asyncio
import hashlib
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
    skipped: bool = False  # not run, because a notebook whose results it reads failed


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


def hashes(folder: Path) -> dict[str, str]:
    if not folder.is_dir():
        return {}
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*")) if p.is_file()
    }


def git_status() -> str | None:
    try:
        done = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return done.stdout


def plan(paths, first, after, last):
    """Order the notebooks: return (the others, --first ones first; the dependencies among them; the last).

    The options are scheduling hints: those naming notebooks that are not run are left out
    (``make reproduce NOTEBOOKS=...`` runs a few notebooks with the Makefile's options).
    """
    known = {str(p) for p in paths}
    rest = [p for p in paths if str(p) not in last]
    rest.sort(key=lambda p: str(p) not in first)  # stable: --first ones first, the rest in order
    runs = {str(p) for p in rest}
    after = {n: [d for d in deps if d in runs] for n, deps in after.items() if n in runs}
    return rest, after, [p for p in paths if str(p) in last and str(p) in known]


async def run_all(rest, after, last, jobs, report) -> list[Result]:
    results: dict[str, Result] = {}
    done = {str(p): asyncio.Event() for p in rest}
    pending = list(rest)
    slots = asyncio.Semaphore(jobs)

    async def one(path):
        await slots.acquire()
        try:
            result = await execute(path)
        finally:
            slots.release()
        results[str(path)] = result
        report(result)
        done[str(path)].set()

    async def start_when_ready(path):
        deps = after.get(str(path), [])
        for dep in deps:
            await done[dep].wait()
        failed = [d for d in deps if results[d].error is not None]
        if failed:
            result = Result(path, 0.0, error=f"not run: it reads the results of {', '.join(failed)}, which failed",
                            skipped=True)
            results[str(path)] = result
            report(result)
            done[str(path)].set()
            return
        await one(path)

    # Start in order; a notebook waiting for its dependencies holds no slot, so later ones overtake it.
    await asyncio.gather(*(start_when_ready(p) for p in pending))
    order = [results[str(p)] for p in rest]
    for path in last:
        if any(r.error for r in order):
            result = Result(path, 0.0, error="not run: it reads every other notebook's results, and one failed",
                            skipped=True)
            report(result)
        else:
            result = await execute(path)
            report(result)
        order.append(result)
    return order


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--jobs", "-j", type=int, default=2, help="notebooks at once (default 2)")
    parser.add_argument("--first", action="append", default=[], help="start this notebook first")
    parser.add_argument("--after", action="append", default=[], metavar="NB=DEP[,DEP...]",
                        help="run NB only after DEP (NB reads DEP's results)")
    parser.add_argument("--last", action="append", default=[], help="run this notebook after all others")
    parser.add_argument("--figures", type=Path, default=Path("figures"), help="folder to compare (default figures/)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be at least 1")
    after = {}
    for item in args.after:
        name, _, deps = item.partition("=")
        after.setdefault(name, []).extend(d for d in deps.split(",") if d)
    rest, after, last = plan(args.notebooks, args.first, after, args.last)

    figures_before = hashes(args.figures)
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
    results = asyncio.run(run_all(rest, after, last, args.jobs, report))
    wall = time.perf_counter() - start

    figures_after = hashes(args.figures)
    changed = sorted(n for n in figures_after if figures_before.get(n) != figures_after[n])
    removed = sorted(set(figures_before) - set(figures_after))
    ran = [r for r in results if not r.skipped]
    failed = [r for r in ran if r.error is not None]
    skipped = [r for r in results if r.skipped]
    print(f"-- {len(ran)} of {len(results)} notebooks run in {wall:.1f} s wall time "
          f"(sum of notebook times {sum(r.seconds for r in ran):.1f} s); "
          f"{sum(r.rewritten for r in results)} notebook files rewritten")
    folder = f"{args.figures}/"
    if changed or removed:
        print(f"-- {folder} rewritten with new content: "
              + ", ".join(changed + [f"{n} (removed)" for n in removed]))
    else:
        print(f"-- {folder} no file's content changed ({len(figures_after)} files compared by hash)")
    status = git_status()
    if status is None:
        print("-- git status: not a git work tree")
    elif status.strip():
        lines = status.rstrip("\n").splitlines()
        print(f"-- git status --porcelain shows {len(lines)} changed paths:")
        print("\n".join(f"   {line}" for line in lines[:40]) + ("\n   ..." if len(lines) > 40 else ""))
    else:
        print("-- git status --porcelain: clean")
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
