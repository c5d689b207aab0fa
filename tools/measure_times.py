"""Measure the README's command times on a fresh clone, record them, and rewrite the README's block.

    python3 tools/measure_times.py [--repeats 3] [--csv benchmarks/results_commands.csv] [--readme README.md]
    python3 tools/measure_times.py --render-only [--csv ...] --readme README.md

Clones the current checkout (its committed HEAD: uncommitted changes are not measured) into a
temporary folder and there times, as wall time:

- the first ``make test``, which builds ``.venv`` (pip fetches the pinned packages; the part
  spent on ``.venv`` is read from the time its stamp file was written);
- ``make test`` again and ``make reproduce``, ``--repeats`` times each (medians; each
  ``make reproduce`` must leave ``git status`` clean), and ``make html``;
- the machine-speed reference: the plain scipy shooting solve of ``benchmarks/bench_forward.py``
  (``shooting(300, 200)``, line (d) of ``make bench``), median of 5 calls, before and after.

It writes one row per quantity to the CSV (with the machine: CPU model, cores, load, Python,
commit, date) and, with ``--readme``, replaces what stands between the lines
``<!-- times:start -->`` and ``<!-- times:end -->`` of that file with a paragraph made from the
CSV. Only the standard library is needed to run it; the clone builds its own ``.venv``.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- times:start -->", "<!-- times:end -->"
COLUMNS = ("quantity", "description", "seconds", "runs", "date", "machine", "cpus", "load", "python", "commit")

SHOOTING = """
import sys, time, statistics
sys.path.insert(0, "benchmarks")
from timing import shooting
shooting(300.0, 200.0)
wall, cpu = [], []
for _ in range(5):
    t, c = time.perf_counter(), time.process_time()
    shooting(300.0, 200.0)
    wall.append(time.perf_counter() - t); cpu.append(time.process_time() - c)
print(statistics.median(wall), statistics.median(cpu))
"""


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return ""


def timed(command, cwd, log) -> float:
    """Wall time of ``command`` (a list) run in ``cwd``; its output appended to ``log``; fails loudly."""
    log.write(f"\n$ {' '.join(command)}\n")
    log.flush()
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"measure_times.py: `{' '.join(command)}` failed (status {done.returncode}); see {log.name}")
    return seconds


def output_since(log, position) -> str:
    log.flush()
    with open(log.name, encoding="utf-8", errors="replace") as f:
        f.seek(position)
        return f.read()


def measure(repeats: int, source: Path, keep: bool) -> list[dict]:
    workdir = Path(tempfile.mkdtemp(prefix="measure_times_"))
    clone = workdir / "clone"
    log = open(workdir / "commands.log", "w", encoding="utf-8")
    print(f"cloning {source} into {clone} (log: {log.name})", flush=True)
    subprocess.run(["git", "clone", "--quiet", str(source), str(clone)], check=True)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=clone, check=True,
                            capture_output=True, text=True).stdout.strip()
    make = os.environ.get("MAKE", "make")
    rows = []

    def row(quantity, description, runs, digits=1):
        median, each = f"{statistics.median(runs):.{digits}f}", [f"{r:.{digits}f}" for r in runs]
        rows.append({"quantity": quantity, "description": description, "seconds": median, "runs": ";".join(each)})
        print(f"{description}: {median} s (runs: {', '.join(each)})", flush=True)

    def shooting():
        done = subprocess.run([str(clone / ".venv" / "bin" / "python"), "-c", SHOOTING], cwd=clone,
                              capture_output=True, text=True, check=True)
        return [float(x) for x in done.stdout.split()]

    load_start = load()
    start = time.time()
    first = timed([make, "test"], clone, log)
    venv = (clone / ".venv" / ".installed").stat().st_mtime - start
    row("first_make_test", "first make test on a fresh clone, building .venv", [first])
    row("venv_build", "of which building .venv (pip install of environment.txt)", [venv])
    reference = [shooting()]
    tests = [timed([make, "test"], clone, log) for _ in range(repeats)]
    row("make_test", "make test, .venv built", tests)
    reproduce, per_notebook = [], {}
    for _ in range(repeats):
        position = log.tell()
        reproduce.append(timed([make, "reproduce"], clone, log))
        for seconds, name in re.findall(r"^\s*([\d.]+) s  (\S+\.ipynb)", output_since(log, position), re.M):
            per_notebook.setdefault(name, []).append(float(seconds))
        status = subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True).stdout
        if status.strip():
            raise SystemExit(f"measure_times.py: make reproduce changed the clone:\n{status}")
    row("make_reproduce", "make reproduce (git status clean after each run)", reproduce)
    for name, runs in sorted(per_notebook.items()):
        row(f"notebook:{Path(name).name}", f"{name} within make reproduce", runs)
    row("make_html", "make html", [timed([make, "html"], clone, log) for _ in range(repeats)])
    reference.append(shooting())
    row("shooting_wall", "machine-speed reference: scipy shooting of benchmarks/bench_forward.py, one pose, "
        "median of 5 calls, wall (before and after the commands)", [r[0] for r in reference], digits=4)
    row("shooting_cpu", "the same, CPU time", [r[1] for r in reference], digits=4)

    common = {
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": cpu_model(), "cpus": str(os.cpu_count()), "load": f"{load_start} / {load()}",
        "python": platform.python_version(), "commit": commit,
    }
    log.close()
    if keep:
        print(f"kept {clone}", flush=True)
    else:
        shutil.rmtree(clone, ignore_errors=True)
    return [{**r, **common} for r in rows]


def write_csv(path: Path, rows) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def read_csv(path: Path) -> dict[str, dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return {r["quantity"]: r for r in csv.DictReader(f)}


def duration(seconds: float) -> str:
    """About how long, for prose.

    >>> duration(8.4), duration(65), duration(134.6), duration(120.2)
    ('8 s', '1 min 5 s', '2 min 15 s', '2 min')
    """
    seconds = round(seconds)
    if seconds < 60:
        return f"{seconds} s"
    minutes, rest = divmod(seconds, 60)
    return f"{minutes} min {rest} s" if rest else f"{minutes} min"


def render(rows: dict[str, dict]) -> str:
    """The README's paragraph, from the CSV's rows."""
    s = {q: float(r["seconds"]) for q, r in rows.items()}
    some = next(iter(rows.values()))
    notebooks = {q.split(":", 1)[1]: v for q, v in s.items() if q.startswith("notebook:")}
    longest = max(notebooks, key=notebooks.get) if notebooks else None
    runs = len(rows["make_test"]["runs"].split(";"))
    reference = rows["shooting_wall"]
    text = (
        f"Measured by `tools/measure_times.py` on a fresh clone (wall time, {some['date'][:10]}, commit "
        f"{some['commit']}; {some['machine']}, {some['cpus']} cores; load average "
        f"{load_span(some['load'])}; medians of {runs} runs): "
        f"the first `make test` takes about {duration(s['first_make_test'])}, of which about "
        f"{duration(s['venv_build'])} build `.venv` (pip downloads the pinned packages from PyPI, so the first run "
        f"needs the network); after that `make test` takes about {duration(s['make_test'])} and `make reproduce` "
        f"about {duration(s['make_reproduce'])}"
    )
    if longest:
        text += (f" (two notebooks at a time; `{longest}`, the longest, about {duration(notebooks[longest])}"
                 f" of it)")
    text += (
        f". `make html` takes about {duration(s['make_html'])}. For the machine's speed: on the same run the plain "
        f"scipy-shooting yardstick of `make bench` (`benchmarks/timing.py`) took "
        f"{float(reference['seconds']):.3f} s (wall; {float(rows['shooting_cpu']['seconds']):.3f} s CPU; before and "
        f"after the commands {', '.join(f'{float(r):.3f}' for r in reference['runs'].split(';'))} s). The figures are in "
        f"`benchmarks/results_commands.csv`."
    )
    return "\n".join(wrap(text, 115))


def load_span(load: str) -> str:
    """The 1-minute load averages at the start and the end, from the CSV's "start / end" field.

    >>> load_span("2.61 2.70 2.50 / 3.10 2.90 2.70")
    '2.61 at the start, 3.10 at the end'
    """
    parts = [p.split() for p in load.split("/")]
    if len(parts) != 2 or not all(parts):
        return "not recorded"
    return f"{parts[0][0]} at the start, {parts[1][0]} at the end"


def wrap(text: str, width: int) -> list[str]:
    lines, line = [], ""
    for word in text.split(" "):
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}" if line else word
    return lines + [line] if line else lines


def rewrite(readme: Path, block: str) -> bool:
    """Replace what stands between the markers; True if the file changed."""
    text = readme.read_text(encoding="utf-8")
    pattern = re.compile(re.escape(START) + r"\n.*?" + re.escape(END), re.S)
    if len(pattern.findall(text)) != 1:
        raise SystemExit(f"measure_times.py: {readme} needs exactly one block {START} ... {END} (each on a line)")
    new = pattern.sub(lambda _: f"{START}\n{block}\n{END}", text)
    if new != text:
        readme.write_text(new, encoding="utf-8")
    return new != text


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs of make test, reproduce, html (default 3)")
    parser.add_argument("--csv", type=Path, default=ROOT / "benchmarks" / "results_commands.csv")
    parser.add_argument("--readme", type=Path, help="rewrite the times block of this file")
    parser.add_argument("--render-only", action="store_true", help="measure nothing: the block from the CSV")
    parser.add_argument("--source", type=Path, default=ROOT, help="the repository to clone (default: this one)")
    parser.add_argument("--keep", action="store_true", help="keep the clone")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    if not args.render_only:
        write_csv(args.csv, measure(args.repeats, args.source, args.keep))
        print(f"wrote {args.csv}", flush=True)
    block = render(read_csv(args.csv))
    if args.readme:
        changed = rewrite(args.readme, block)
        print(f"{args.readme}: times block {'rewritten' if changed else 'already up to date'}")
    else:
        print(f"{START}\n{block}\n{END}")


if __name__ == "__main__":
    main()
