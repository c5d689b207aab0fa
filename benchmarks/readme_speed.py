"""Rewrite the README's speed tables from the recorded results (run by `make bench-record`).

The block between ``<!-- speed:start -->`` and ``<!-- speed:end -->`` in README.md is
:func:`speed_markdown` of ``benchmarks/results_forward.csv`` and ``benchmarks/results_ik.csv``
(read by :func:`flexpanel.data.recorded.read_recorded`); nothing in it is typed by hand
(tests/benchmarks checks that the README shows what the files hold).

Usage: python benchmarks/readme_speed.py
"""

import re
import sys

import pandas as pd

from flexpanel.data.recorded import read_recorded
from timing import BENCHMARKS_DIR

README = BENCHMARKS_DIR.parent / "README.md"
FILES = ("results_forward.csv", "results_ik.csv")
START, END = "<!-- speed:start -->", "<!-- speed:end -->"


def _value(row):
    """A recorded median in its unit, for reading: poses/s with thousands separators, times to three digits."""
    value, unit = float(row["wall"]), row["unit"]
    if unit == "poses/s":
        return f"{value:,.0f} poses/s"
    return f"{value:.3g} {'µs' if unit == 'us' else unit}"


def speed_markdown(*recorded):
    """The README's speed tables, rendered from recorded results files (no number typed by hand).

    Parameters
    ----------
    *recorded : pandas.DataFrame
        :func:`flexpanel.data.recorded.read_recorded` of each results file
        (``benchmarks/results_forward.csv``, ``benchmarks/results_ik.csv``), in the order to show them.

    Returns
    -------
    str
        Markdown: the machine and date of each file, one table of its timings (median
        wall time, the multiple of one cold forward solve timed in the same run, model
        evaluations per pose, this benchmark's target, met), its accuracy rows (unit mm)
        as a list.
    """
    parts = []
    for table in recorded:
        where = table.iloc[0]
        parts.append(f"Recorded {where['date']} on {where['machine']} ({where['cpus']} CPUs; Python "
                     f"{where['python']}, NumPy {where['numpy']}):")
        lines = ["| measurement | median (wall) | × one forward solve | evaluations per pose | target | met |",
                 "|---|---|---|---|---|---|"]
        timed = table[table["seconds_per_pose"].notna()]
        for _, row in timed.iterrows():
            ratio = "" if pd.isna(row["forward_solves"]) else f"{row['forward_solves']:.3g}"
            evaluations = "" if pd.isna(row["evaluations"]) else f"{row['evaluations']:.3g}"
            target = row["target"].replace("<=", "≤").replace(">=", "≥").replace(" us", " µs")
            description = row["description"].replace("|", "\\|")  # a bar inside a cell would end it
            lines.append(f"| {description} | {_value(row)} | {ratio} | {evaluations} | {target} | {row['met']} |")
        parts.append("\n".join(lines))
        accuracy = table[table["seconds_per_pose"].isna()]
        if len(accuracy):
            parts.append("\n".join(f"- {row['description']}: {float(row['wall']):.2g} {row['unit']}"
                                   for _, row in accuracy.iterrows()))
    return "\n\n".join(parts)


def rendered():
    """The block's body, from the recorded files."""
    return speed_markdown(*(read_recorded(BENCHMARKS_DIR / name) for name in FILES))


def _find(text):
    found = re.search(re.escape(START) + r"\n(.*?)\n?" + re.escape(END), text, flags=re.S)
    if found is None:
        raise ValueError(f"{README}: no block between {START} and {END}")
    return found


def block(text):
    """The body between the markers of ``text`` (ValueError naming README.md if they are missing)."""
    return _find(text).group(1)


def main():
    text = README.read_text(encoding="utf-8")
    found = _find(text)
    old, new = found.group(1), rendered()
    README.write_text(text[:found.start()] + f"{START}\n{new}\n{END}" + text[found.end():], encoding="utf-8")
    print(f"README.md: speed tables {'unchanged' if old == new else 'rewritten'} from "
          f"{', '.join('benchmarks/' + name for name in FILES)}")


if __name__ == "__main__":
    sys.exit(main())
