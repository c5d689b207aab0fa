"""Benchmark of flexpanel.data.read_table beside pandas.read_csv on the same file, run by `make bench` (prints only).

A generated file of Table 1's columns (``series``, the two lengths, the midpoint, beta and
the ratio, as the paper prints them: integers, 2 and 3 decimals), one million rows by
default, is read by ``pandas.read_csv`` (no checks) and by ``read_table`` with every check
Table 1 gets (integer series, positive lengths, the lengths as a unique key). Printed: the
median wall and CPU time of each over repeats and their ratio (the reader's target: at
most 5 times pandas). The file lives in a temporary folder, deleted at the end: nothing is
written into the repository.

Usage: python benchmarks/bench_read_table.py [--quick] [--rows N]   (--quick: 100,000 rows, one repeat)
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from flexpanel.data import read_table
from flexpanel.data.tables import TABLE1_COLUMNS
from timing import machine, median_time

#: The reader's target: at most this many times pandas.read_csv on the same file.
TARGET_RATIO = 5.0


def write_poses(path, n_rows, seed=0):
    """A CSV of ``n_rows`` poses in Table 1's columns and printed precision, every (L_a, L_b) pair distinct."""
    rng = np.random.default_rng(seed)
    rows = np.arange(n_rows)
    L_b = 150 + rows % 251
    table = pd.DataFrame({
        "series": 1 + rows % 5,
        "L_b": L_b,
        "L_a": L_b + 1 + rows // 251,
        "x_M": np.round(rng.uniform(150.0, 350.0, n_rows), 2),
        "z_M": np.round(rng.uniform(-300.0, -100.0, n_rows), 2),
        "beta_deg": np.round(rng.uniform(-45.0, 45.0, n_rows), 2),
        "ratio_mm_per_deg": np.round(rng.uniform(3.0, 4.0, n_rows), 3),
    })
    table.to_csv(path, index=False, float_format=None)
    return path


def read_checked(path):
    return read_table(path, TABLE1_COLUMNS, key=("L_a", "L_b"), positive=("L_a", "L_b"), integer=("series",))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="100,000 rows, one repeat")
    parser.add_argument("--rows", type=int, default=None, help="rows of the generated file (default 1,000,000)")
    args = parser.parse_args(argv)
    n_rows = args.rows or (100_000 if args.quick else 1_000_000)
    repeats = 1 if args.quick else 3
    where = machine()
    print(f"{where['date']}, {where['machine']}, {where['cpus']} CPUs, Python {where['python']}, "
          f"numpy {where['numpy']}, pandas {pd.__version__}")
    with tempfile.TemporaryDirectory() as folder:
        path = write_poses(Path(folder) / "poses.csv", n_rows)
        size = path.stat().st_size
        checked = read_checked(path)  # once before timing: the same values as pandas reads
        plain = pd.read_csv(path)
        assert len(checked) == n_rows and np.array_equal(checked.to_numpy(), plain[list(TABLE1_COLUMNS)].to_numpy())
        pandas_wall, pandas_cpu = median_time(lambda: pd.read_csv(path), repeats)
        reader_wall, reader_cpu = median_time(lambda: read_checked(path), repeats)
    ratio = reader_wall / pandas_wall
    print(f"{n_rows:,} rows, {size / 1e6:.1f} MB, median of {repeats}:")
    print(f"  pandas.read_csv   wall {pandas_wall:7.3f} s   cpu {pandas_cpu:7.3f} s")
    print(f"  read_table        wall {reader_wall:7.3f} s   cpu {reader_cpu:7.3f} s   "
          f"({reader_wall / n_rows * 1e6:.2f} us per row)")
    verdict = "met" if ratio <= TARGET_RATIO else "NOT met"
    print(f"  ratio read_table / pandas.read_csv: {ratio:.2f} (wall), {reader_cpu / pandas_cpu:.2f} (cpu); "
          f"target <= {TARGET_RATIO:g}: {verdict}")


if __name__ == "__main__":
    main()
