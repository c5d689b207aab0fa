"""Rewrite the README's speed tables from the recorded results (run by `make bench-record`).

The block between ``<!-- speed:start -->`` and ``<!-- speed:end -->`` in README.md is
:func:`flexpanel.report.recorded.speed_markdown` of ``benchmarks/results_forward.csv`` and
``benchmarks/results_ik.csv``; nothing in it is typed by hand (tests/benchmarks checks that
the README shows what the files hold).

Usage: python benchmarks/readme_speed.py
"""

import re
import sys

from flexpanel.report.recorded import read_recorded, speed_markdown
from timing import BENCHMARKS_DIR

README = BENCHMARKS_DIR.parent / "README.md"
FILES = ("results_forward.csv", "results_ik.csv")
START, END = "<!-- speed:start -->", "<!-- speed:end -->"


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
