"""Tables 1-6 as printed, recomputed from the measured poses (Section 4).

Table 1's last column is the ratio (L_a - L_b)/beta of each measured pose. Tables 2-6
(one per L_b, i.e. one per Table 1 series) print, in metres, the platform midpoint,
the backbone length L_m of Eqs 13-17, the mean panel length (L_a + L_b)/2 of Eq 19 and
their difference e_L. This module recomputes every printed cell from Table 1 (the
only place where millimetres become metres), sets the two side by side and says where
each printed cell comes from (:func:`classify_cells`).

The number of printed cells of Tables 2-6 is 90 (15 rows x 6 columns, the column
Delta L included): this project counts every printed number, and every count of
differing or misprinted cells is out of these 90.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from scipy.optimize import brentq

from .._checks import choice, positive_scalar, real_scalar
from ..data import differs_from_printed, half_unit, pose_arrays
from .arc import backbone_arc, platform_points
from .printed import backbone_length_eq18_printed, centre_offset_eq12, centre_offset_eq13, radius_eq14_corrected, \
    radius_eq14_printed

__all__ = ["table1_ratio_check", "TABLES2_6_VALUES", "recompute_tables2_6", "check_tables2_6", "tables2_6_results",
           "theta_vs_beta", "classify_cells", "SOURCE_TABLE1", "SOURCE_OWN_INPUTS", "SOURCE_FOLLOWS", "SOURCE_MISPRINT",
           "SOURCES", "CANDIDATE_INPUTS", "L_m_reproducing_interval", "arc_forms_by_pose", "platform_points_table",
           "misprint_evidence", "OWN_INPUT_COLUMNS", "MM_PER_M"]

#: The printed value columns of Tables 2-6 (all in metres).
TABLES2_6_VALUES = ("delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")
#: Millimetres per metre, the one conversion of the tables printed in metres.
MM_PER_M = 1000.0

#: Where a printed cell of Tables 2-6 comes from (column ``source`` of :func:`classify_cells`): it rounds from
#: Table 1's millimetres;
SOURCE_TABLE1 = "Table 1"
#: it rounds only from the table's own printed, rounded inputs (the arc through the row's printed X_m, Z_m, or the
#: printed L_m minus the printed mean), and those inputs are not misprints;
SOURCE_OWN_INPUTS = "own printed inputs"
#: it is computed from a misprinted cell of its row (or from a cell that is itself such a consequence);
SOURCE_FOLLOWS = "follows from a misprint"
#: it is reproducible from neither.
SOURCE_MISPRINT = "misprint"
SOURCES = (SOURCE_TABLE1, SOURCE_OWN_INPUTS, SOURCE_FOLLOWS, SOURCE_MISPRINT)

#: (printed column, candidate of :func:`check_tables2_6`) -> the printed cells of the same row that the candidate
#: is computed from (``mean_length``'s candidate also uses the caption's L_b).
CANDIDATE_INPUTS = {
    ("L_m", "from_printed_xz"): ("X_m", "Z_m"),
    ("mean_length", "from_printed_cells"): ("delta_L",),
    ("e_L", "from_printed_xz"): ("X_m", "Z_m", "mean_length"),
    ("e_L", "from_printed_cells"): ("L_m", "mean_length"),
}


#: The printed columns of Tables 2-6 that have candidates computed from the table's own printed cells.
OWN_INPUT_COLUMNS = ("L_m", "mean_length", "e_L")


def table1_ratio_check(table1):
    """Table 1's ratio column (L_a - L_b)/beta, recomputed from the measured values (``figures/table1.csv``).

    Parameters
    ----------
    table1 : pandas.DataFrame
        As returned by :func:`flexpanel.load_table1`.

    Returns
    -------
    pandas.DataFrame
        Per pose: ``series``, ``L_b``, ``L_a``, ``x_M``, ``z_M`` (mm), ``beta_deg``,
        ``delta_L`` (mm), ``ratio_printed`` and ``ratio_recomputed`` (mm/deg), their
        ``difference``, ``ratio_low``/``ratio_high`` (the range of the ratio when beta
        is anywhere within its printed rounding, +/- 0.005 deg), ``differs`` (the
        printed ratio is not the recomputed one rounded to its printed precision) and
        ``beyond_beta_rounding`` (the printed ratio lies outside even the range that
        beta's rounding allows: an error in the table rather than a rounding effect).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> check = table1_ratio_check(load_table1())
    >>> check.loc[check.differs, ["L_b", "L_a", "ratio_printed"]].values.tolist()
    [[200.0, 300.0, 3.56], [250.0, 400.0, 3.67]]
    >>> row = check[check.beyond_beta_rounding].iloc[0]
    >>> print(f"{row.beta_deg:.2f} {row.beta_from_ratio:.3f} {row.beta_reproducing_ratio:.2f}")
    28.06 28.090 28.09
    """
    decimals = table1.attrs["decimals"]
    delta_L = table1.L_a - table1.L_b
    beta = table1.beta_deg
    beta_step = half_unit(decimals["beta_deg"])
    ratio = delta_L / beta
    printed = table1.ratio_mm_per_deg
    low, high = delta_L / (beta + beta_step), delta_L / (beta - beta_step)
    ratio_step = half_unit(decimals["ratio_mm_per_deg"])
    out = pd.DataFrame({
        "series": table1.series.astype(int), "L_b": table1.L_b, "L_a": table1.L_a,
        "x_M": table1.x_M, "z_M": table1.z_M, "beta_deg": beta, "delta_L": delta_L,
        "ratio_printed": printed, "ratio_recomputed": ratio, "difference": printed - ratio,
        "ratio_low": low, "ratio_high": high,
    })
    out["differs"] = differs_from_printed(printed, ratio, decimals["ratio_mm_per_deg"])
    out["beyond_beta_rounding"] = (printed + ratio_step < low) | (printed - ratio_step > high)
    out["beta_from_ratio"] = delta_L / printed
    places = decimals["beta_deg"]
    candidates = np.round(out["beta_from_ratio"].to_numpy(float), places)
    step = 10.0 ** -places
    best = np.full(len(out), np.nan)
    side = np.where(out["beta_from_ratio"].to_numpy(float) >= candidates, 1.0, -1.0)
    for offset in (0.0, 1.0, -1.0):  # the rounded beta, then its nearer neighbour, then the farther one
        beta_try = candidates + offset * side * step
        ok = ~differs_from_printed(printed, delta_L / beta_try, decimals["ratio_mm_per_deg"]) & np.isnan(best)
        best[ok] = beta_try[ok]
    out["beta_reproducing_ratio"] = best
    return out


def recompute_tables2_6(table1, *, L_d):
    """Every cell of Tables 2-6 recomputed from Table 1, in metres.

    Parameters
    ----------
    table1 : pandas.DataFrame
        As returned by :func:`flexpanel.load_table1` (mm).
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        One row per Table 1 pose, in Table 1's order (which is that of Tables 2-6):
        ``table`` (series + 1), ``L_b``, ``L_a``, ``delta_L``, ``X_m``, ``Z_m``,
        ``L_m`` (backbone arc, Eqs 13-17), ``mean_length`` and ``e_L = L_m - mean_length``,
        all in metres, unrounded.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> row = recompute_tables2_6(load_table1(), L_d=210.0).iloc[0]
    >>> print(f"{row.L_m:.4f} {row.mean_length:.4f} {row.e_L:+.5f}")
    0.1750 0.1750 +0.00001
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    arc = backbone_arc(table1["x_M"].to_numpy(), table1["z_M"].to_numpy(), L_d)
    mm = pd.DataFrame(
        {
            "table": table1["series"] + 1,
            "L_b": table1["L_b"],
            "L_a": table1["L_a"],
            "delta_L": table1["L_a"] - table1["L_b"],
            "X_m": table1["x_M"],
            "Z_m": table1["z_M"],
            "L_m": arc.L_m,
            "mean_length": (table1["L_a"] + table1["L_b"]) / 2,  # Eq 19's right-hand side
        }
    )
    metres = mm.assign(**{c: mm[c] / MM_PER_M for c in mm.columns if c != "table"})
    metres["e_L"] = metres["L_m"] - metres["mean_length"]
    return metres.reset_index(drop=True)


def check_tables2_6(printed, recomputed, *, L_d):
    """Each printed cell beside its recomputation, and what the printed L_m and e_L follow from.

    Parameters
    ----------
    printed : pandas.DataFrame
        From :func:`load_tables2_6`.
    recomputed : pandas.DataFrame
        From :func:`recompute_tables2_6` (same rows, same order).
    L_d : float, keyword-only
        Panel separation (mm), for L_m from the printed X_m, Z_m.

    Returns
    -------
    pandas.DataFrame
        Long format, one row per printed cell: ``table``, ``delta_L``, ``column``,
        ``printed``, ``recomputed``, ``decimals`` (of that cell) and ``differs``
        (the recomputation does not round to the printed value). For L_m and e_L,
        the candidate sources a printed value may have come from instead, each with
        a ``matches_...`` flag (the printed cell is the candidate at its printed
        precision):

        ``from_printed_xz``
            L_m: the arc through the table's own *printed* (X_m, Z_m), i.e. from
            the rounded metres; e_L: that unrounded L_m minus the printed (L_a + L_b)/2.
        ``from_printed_cells``
            e_L: the printed L_m minus the printed (L_a + L_b)/2; (L_a + L_b)/2: the
            caption's L_b plus half the printed Delta L.

        :func:`classify_cells` turns these into the source of each printed cell.

    Examples
    --------
    >>> from flexpanel.data import load_table1, load_tables2_6
    >>> check = check_tables2_6(load_tables2_6(), recompute_tables2_6(load_table1(), L_d=210.0), L_d=210.0)
    >>> bad = check[check.differs & (check.column == "mean_length")]
    >>> print(bad[["table", "delta_L", "printed", "recomputed"]].to_string(index=False))
     table  delta_L  printed  recomputed
       2.0     0.25   0.2725       0.275
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    if len(printed) != len(recomputed) or not (
        (printed["table"].to_numpy() == recomputed["table"].to_numpy()).all()
        and differs_from_printed(printed["delta_L"], recomputed["delta_L"], 2).sum() == 0
    ):
        raise ValueError("printed and recomputed Tables 2-6 do not list the same poses in the same order")
    arc_printed = backbone_arc(printed["X_m"].to_numpy() * MM_PER_M, printed["Z_m"].to_numpy() * MM_PER_M, L_d)
    L_m_printed_xz = arc_printed.L_m / MM_PER_M
    candidates = {
        "L_m": {"from_printed_xz": L_m_printed_xz},
        "mean_length": {"from_printed_cells": (printed["L_b"] + printed["delta_L"] / 2).to_numpy()},
        "e_L": {
            "from_printed_xz": L_m_printed_xz - printed["mean_length"].to_numpy(),
            "from_printed_cells": (printed["L_m"] - printed["mean_length"]).to_numpy(),
        },
    }
    rows = []
    for column in TABLES2_6_VALUES:
        decimals = printed.attrs["cell_decimals"][column]
        block = pd.DataFrame(
            {
                "table": printed["table"],
                "delta_L": printed["delta_L"],
                "column": column,
                "printed": printed[column],
                "recomputed": recomputed[column],
                "decimals": decimals,
                "differs": differs_from_printed(printed[column], recomputed[column], decimals),
            }
        )
        for name, values in candidates.get(column, {}).items():
            block[name] = values
            block[f"matches_{name.removeprefix('from_')}"] = ~differs_from_printed(printed[column], values, decimals)
        rows.append(block)
    return pd.concat(rows, ignore_index=True)


def classify_cells(check):
    """Where each printed cell of Tables 2-6 comes from: Table 1, its own printed inputs, a misprint, or neither.

    Every printed cell gets one of :data:`SOURCES`:

    :data:`SOURCE_TABLE1`
        it rounds from Table 1's millimetres (``differs`` is False);
    :data:`SOURCE_OWN_INPUTS`
        it does not, but one of its candidates of :func:`check_tables2_6` (the arc
        through the row's printed X_m, Z_m; the printed L_m minus the printed mean; the
        caption's L_b plus half the printed Delta L) reproduces it, and the printed
        cells that candidate is computed from (:data:`CANDIDATE_INPUTS`) are not
        themselves misprints or their consequences;
    :data:`SOURCE_FOLLOWS`
        a candidate reproduces it, but only one computed from a misprinted cell of its
        row (or from a cell that follows from one);
    :data:`SOURCE_MISPRINT`
        nothing reproduces it.

    Parameters
    ----------
    check : pandas.DataFrame
        :func:`check_tables2_6`.

    Returns
    -------
    pandas.DataFrame
        ``check`` with three more columns: ``source``, ``source_candidate`` (the
        candidate that reproduces the cell, e.g. ``from_printed_xz``; empty for
        Table 1 and misprints) and ``follows_from`` (for :data:`SOURCE_FOLLOWS`, the
        row's printed columns it was computed from that are not sound, comma-separated).

    Examples
    --------
    >>> from flexpanel.data import load_table1, load_tables2_6
    >>> check = check_tables2_6(load_tables2_6(), recompute_tables2_6(load_table1(), L_d=210.0), L_d=210.0)
    >>> cells = classify_cells(check)
    >>> cells["source"].value_counts().reindex(SOURCES).tolist()
    [70, 5, 6, 9]
    >>> row = cells[(cells.table == 2) & np.isclose(cells.delta_L, 0.20) & (cells.column == "L_m")].iloc[0]
    >>> print(row.source, "|", row.source_candidate, "|", row.follows_from)
    follows from a misprint | from_printed_xz | X_m
    """
    out = check.copy()
    out["source"] = ""
    out["source_candidate"] = ""
    out["follows_from"] = ""
    key = list(zip(out["table"].to_numpy(), np.round(out["delta_L"].to_numpy(float), 6)))
    sources = {}  # (table, delta_L, column) -> source, filled in TABLES2_6_VALUES order (inputs first)
    columns = list(TABLES2_6_VALUES)
    for (column, _), inputs in CANDIDATE_INPUTS.items():
        if any(columns.index(c) >= columns.index(column) for c in inputs):
            raise AssertionError(f"candidate inputs of {column} must come before it in TABLES2_6_VALUES")
    sound = (SOURCE_TABLE1, SOURCE_OWN_INPUTS)
    for column in columns:
        for i in np.flatnonzero(out["column"].to_numpy() == column):
            row = out.iloc[i]
            table, delta_L = key[i]
            source, candidate, follows = SOURCE_TABLE1, "", ""
            if bool(row["differs"]):
                source = SOURCE_MISPRINT
                matching = [(name, inputs) for (c, name), inputs in CANDIDATE_INPUTS.items()
                            if c == column and _flag(row.get(f"matches_{name.removeprefix('from_')}"))]
                for name, inputs in matching:
                    unsound = [c for c in inputs if sources[(table, delta_L, c)] not in sound]
                    if not unsound:
                        source, candidate, follows = SOURCE_OWN_INPUTS, name, ""
                        break
                    if source == SOURCE_MISPRINT:
                        source, candidate, follows = SOURCE_FOLLOWS, name, ", ".join(unsound)
            sources[(table, delta_L, column)] = source
            out.iloc[i, out.columns.get_loc("source")] = source
            out.iloc[i, out.columns.get_loc("source_candidate")] = candidate
            out.iloc[i, out.columns.get_loc("follows_from")] = follows
    return out


def _flag(value):
    """True for a true boolean cell (numpy or Python), False for False, NaN or a missing cell."""
    return isinstance(value, (bool, np.bool_)) and bool(value)


def L_m_reproducing_interval(x_M, z_M, L_m_printed, decimals, *, L_d, vary):
    """The interval of one input (x_M, z_M or L_d, mm) over which the arc's L_m rounds to a printed L_m.

    The other two inputs are held at the values given. Used to ask what a printed L_m
    was computed from: e.g. Table 2's L_m 0.2513 (Delta L = 0.20) needs x_M in
    [219.99, 220.10] mm with the printed Z_m, which holds Table 2's X_m 0.2201 and
    not Table 1's 219.17 mm.

    Parameters
    ----------
    x_M, z_M : float
        Platform midpoint (mm).
    L_m_printed : float
        The printed L_m (metres, as Tables 2-6 print it).
    decimals : int
        Its printed decimals.
    L_d : float, keyword-only
        Panel separation (mm).
    vary : {"x_M", "z_M", "L_d"}, keyword-only
        The input to vary.

    Returns
    -------
    (low, high) : tuple of float
        mm; NaN, NaN if no value within 5 % of the given one reproduces the printed L_m.

    Examples
    --------
    >>> low, high = L_m_reproducing_interval(220.1, -208.7, 0.2513, 4, L_d=210.0, vary="x_M")
    >>> print(f"[{low:.2f}, {high:.2f}] mm")
    [219.99, 220.10] mm
    """
    choice("vary", vary, ("x_M", "z_M", "L_d"))
    inputs = {"x_M": real_scalar("x_M", x_M), "z_M": real_scalar("z_M", z_M), "L_d": positive_scalar("L_d", L_d, "mm")}
    target = MM_PER_M * real_scalar("L_m_printed", L_m_printed)
    half = MM_PER_M * half_unit(decimals)
    start = inputs[vary]

    def length(value):
        args = dict(inputs, **{vary: value})
        return float(backbone_arc(args["x_M"], args["z_M"], args["L_d"]).L_m)

    span = 0.05 * abs(start)
    grid = np.linspace(start - span, start + span, 401)
    inside = []
    for value in grid:
        try:
            inside.append(abs(length(value) - target) <= half)
        except ValueError:  # no arc reaches the point
            inside.append(False)
    inside = np.array(inside)
    if not inside.any():
        return np.nan, np.nan
    first, last = np.flatnonzero(inside)[[0, -1]]

    def edge(a, b):  # the boundary between a point inside (a) and one outside (b)
        sign = np.sign(length(a) - target)
        level = target + sign * half
        return brentq(lambda v: length(v) - level, a, b, xtol=1e-12)

    low = edge(grid[first], grid[first - 1]) if first > 0 else grid[0]
    high = edge(grid[last], grid[last + 1]) if last < len(grid) - 1 else grid[-1]
    return float(min(low, high)), float(max(low, high))


def arc_forms_by_pose(table1, *, L_d):
    """Eqs 12-14 and Eq 18 as printed, pose by pose: the two centre conventions and the unit dependence of Eq 18.

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1` (mm).
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        Per pose: ``L_a``, ``L_b``; ``z_o_eq12`` (z_o solved from Eq 12 as printed,
        mm), ``z_o_eq13`` (Eq 13 as printed), ``eq12_residual_of_eq13`` (Eq 12's two
        sides, (L_d/2 - z_o)^2 - x_M^2 - (z_M + z_o)^2, at Eq 13's z_o, mm^2: zero
        only if the two equations agree), ``r_eq14_printed_eq13`` and
        ``r_eq14_printed_eq12`` (Eq 14 as printed with each z_o, mm),
        ``r_corrected`` (-(z_o + L_d/2) with Eq 13's z_o, the radius, mm),
        ``L_m_eq18_printed_mm`` and ``L_m_eq18_printed_m`` (Eq 18 character for
        character, its arctan numerator "2 x_M z_M + L_d" included, evaluated with x_M,
        z_M, L_d in mm and in m, both results in m: a dimensionally sound form gives
        the same length in either unit).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> first = arc_forms_by_pose(load_table1(), L_d=210.0).iloc[0]
    >>> print(f"{first.z_o_eq13:.2f} {first.z_o_eq12:.2f} {first.eq12_residual_of_eq13:.1f}")
    -1072.26 1072.26 -67724.2
    >>> print(f"{first.L_m_eq18_printed_mm:.4f} {first.L_m_eq18_printed_m:.4f}")
    1.1160 -1.6408
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    poses = pose_arrays(table1)
    x, z = poses.x_M, poses.z_M
    z12, z13 = centre_offset_eq12(x, z, L_d), centre_offset_eq13(x, z, L_d)
    return pd.DataFrame({
        "L_a": table1["L_a"].to_numpy(float), "L_b": table1["L_b"].to_numpy(float),
        "z_o_eq12": z12, "z_o_eq13": z13,
        "eq12_residual_of_eq13": (L_d / 2 - z13) ** 2 - x**2 - (z + z13) ** 2,
        "r_eq14_printed_eq13": radius_eq14_printed(z13, L_d), "r_eq14_printed_eq12": radius_eq14_printed(z12, L_d),
        "r_corrected": radius_eq14_corrected(z13, L_d),
        "L_m_eq18_printed_mm": backbone_length_eq18_printed(x, z, L_d) / MM_PER_M,
        "L_m_eq18_printed_m": backbone_length_eq18_printed(x / MM_PER_M, z / MM_PER_M, L_d / MM_PER_M),
    })


def theta_vs_beta(table1, *, L_d):
    """The backbone arc's end angle theta (Eq 16) beside the measured tip angle beta, per Table 1 pose.

    Returns
    -------
    pandas.DataFrame
        ``series``, ``L_b``, ``L_a``, ``theta_deg``, ``beta_deg``, ``beta_minus_theta_deg``,
        ``beta_over_theta``.

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> angles = theta_vs_beta(load_table1(), L_d=210.0)
    >>> print(f"{angles.beta_minus_theta_deg.min():.2f} to {angles.beta_minus_theta_deg.max():.2f} deg")
    0.37 to 4.61 deg
    """
    poses = pose_arrays(table1)
    theta_deg = np.degrees(backbone_arc(poses.x_M, poses.z_M, positive_scalar("L_d", L_d, "mm")).theta)
    beta_deg = table1["beta_deg"].to_numpy(float)
    return pd.DataFrame({
        "series": table1["series"].astype(int), "L_b": table1["L_b"], "L_a": table1["L_a"],
        "theta_deg": theta_deg, "beta_deg": beta_deg, "beta_minus_theta_deg": beta_deg - theta_deg,
        "beta_over_theta": beta_deg / theta_deg,
    })


def tables2_6_results(table1, printed, *, L_d):
    """Tables 2-6, each printed cell beside its recomputation from Table 1 and its source, one frame per table.

    The cells are recomputed (:func:`recompute_tables2_6`), set beside the printed ones
    (:func:`check_tables2_6`) and classified (:func:`classify_cells`); the arc's end angle
    theta is set beside the measured beta (:func:`theta_vs_beta`).

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1` (mm).
    printed : pandas.DataFrame
        :func:`flexpanel.data.load_tables2_6`, in Table 1's order.
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    dict of str to pandas.DataFrame
        ``"table2"`` ... ``"table6"`` (``figures/table2.csv`` ... ``table6.csv``):
        ``delta_L_m`` (the printed Delta L) and, for each
        printed column c of :data:`TABLES2_6_VALUES` but Delta L, ``c_printed``,
        ``c_recomputed`` (metres, unrounded) and ``c_differs``; for Delta L
        ``delta_L_recomputed`` and ``delta_L_differs``; for every printed column c
        (Delta L included, so that the 90 printed cells are all there) ``c_source``
        (one of :data:`SOURCES`); the candidate sources ``L_m_from_printed_xz``,
        ``e_L_from_printed_xz``, ``e_L_from_printed_cells`` and
        ``mean_length_from_printed_cells`` (metres, unrounded; see :func:`check_tables2_6`);
        for each column c of :data:`OWN_INPUT_COLUMNS`, ``c_rounds_from_own_inputs``
        (one of its candidates reproduces the printed cell at its printed precision,
        whatever Table 1 gives); then ``theta_deg`` and ``beta_deg``.

    Examples
    --------
    >>> from flexpanel.data import load_table1, load_tables2_6
    >>> frames = tables2_6_results(load_table1(), load_tables2_6(), L_d=210.0)
    >>> frames["table4"].loc[1, ["Z_m_source", "L_m_source", "e_L_source"]].tolist()  # Delta L = 0.10
    ['misprint', 'Table 1', 'misprint']
    """
    check = check_tables2_6(printed, recompute_tables2_6(table1, L_d=L_d), L_d=L_d)
    angles = theta_vs_beta(table1, L_d=L_d)
    cells = classify_cells(check)
    by_column = {column: cells[cells["column"] == column].reset_index(drop=True) for column in TABLES2_6_VALUES}
    candidates = [("L_m", "from_printed_xz"), ("e_L", "from_printed_xz"), ("e_L", "from_printed_cells"),
                  ("mean_length", "from_printed_cells")]
    table_of_pose = angles["series"].to_numpy() + 1
    results = {}
    for number in range(2, 7):
        block = {column: frame[frame["table"] == number] for column, frame in by_column.items()}
        delta_L = block["delta_L"]
        out = pd.DataFrame({"delta_L_m": delta_L["printed"].to_numpy(dtype=float)})
        out["delta_L_recomputed"] = delta_L["recomputed"].to_numpy(dtype=float)
        out["delta_L_differs"] = delta_L["differs"].to_numpy(dtype=bool)
        out["delta_L_source"] = delta_L["source"].to_numpy(dtype=object)
        for column in TABLES2_6_VALUES[1:]:
            out[f"{column}_printed"] = block[column]["printed"].to_numpy(dtype=float)
            out[f"{column}_recomputed"] = block[column]["recomputed"].to_numpy(dtype=float)
            out[f"{column}_differs"] = block[column]["differs"].to_numpy(dtype=bool)
            out[f"{column}_source"] = block[column]["source"].to_numpy(dtype=object)
        for column, candidate in candidates:
            out[f"{column}_{candidate}"] = block[column][candidate].to_numpy(dtype=float)
        for column in OWN_INPUT_COLUMNS:
            flags = [block[column][f"matches_{name.removeprefix('from_')}"].to_numpy(dtype=bool)
                     for (c, name) in CANDIDATE_INPUTS if c == column]
            out[f"{column}_rounds_from_own_inputs"] = np.logical_or.reduce(flags)
        rows = table_of_pose == number
        out["theta_deg"] = angles["theta_deg"].to_numpy()[rows]
        out["beta_deg"] = angles["beta_deg"].to_numpy()[rows]
        results[f"table{number}"] = out
    return results


def platform_points_table(table1, *, L_d):
    """The platform's end points A and B of each measured pose (``figures/platform_points.csv``).

    :func:`flexpanel.backbone.arc.platform_points` on Table 1: Eqs 9-10 inverted with
    |AB| = L_d, the points the tracker measured.

    Returns
    -------
    pandas.DataFrame
        ``L_a``, ``L_b``; ``x_A``, ``z_A``, ``x_B``, ``z_B`` (mm).

    Examples
    --------
    >>> from flexpanel import load_table1
    >>> first = platform_points_table(load_table1(), L_d=210.0).iloc[0]
    >>> print(f"A = ({first.x_A:.2f}, {first.z_A:.2f}), B = ({first.x_B:.2f}, {first.z_B:.2f}) mm")
    A = (198.36, -18.64), B = (149.76, -222.94) mm
    """
    poses = pose_arrays(table1)
    (x_A, z_A), (x_B, z_B) = platform_points(poses.x_M, poses.z_M, poses.beta, positive_scalar("L_d", L_d, "mm"))
    return pd.DataFrame({"L_a": poses.L_a, "L_b": poses.L_b, "x_A": x_A, "z_A": z_A, "x_B": x_B, "z_B": z_B})


#: The coordinate of Table 1 that a printed X_m or Z_m stands for.
_COORDINATE = {"X_m": "x_M", "Z_m": "z_M"}


def _one_digit_apart(here, above):
    """True if two printed numbers (as text) have one length and differ in exactly one character."""
    return len(here) == len(above) and sum(a != b for a, b in zip(here, above)) == 1


def misprint_evidence(table1, printed, *, L_d):
    """What each misprinted cell of Tables 2-6 could have come from (``figures/tables2_6_misprints.csv``).

    For every cell of :func:`tables2_6_results` that :func:`classify_cells` calls
    :data:`SOURCE_MISPRINT`: for a
    printed X_m or Z_m, the interval of that coordinate over which the arc through it
    (the row's other coordinate as printed) rounds to the row's printed L_m, beside the
    interval the printed cell itself stands for, and whether the cell is Table 1's value
    truncated instead of rounded; for a printed L_m, the interval of L_d over which the
    arc through Table 1's point rounds to it; for every cell, the cell above it in the
    same table where the two differ in one digit, and the other tables that print the
    same value at the same row. Parameters as :func:`tables2_6_results`.

    Returns
    -------
    pandas.DataFrame
        One row per misprinted cell: ``table``, ``delta_L_m``, ``column``; ``vary``
        (``x_M``, ``z_M`` or ``L_d``; empty for the other columns), ``low_mm``,
        ``high_mm`` (the interval of :func:`L_m_reproducing_interval`), ``cell_low_mm``,
        ``cell_high_mm`` (what a printed X_m or Z_m stands for), ``truncated``;
        ``one_digit_from_row_above`` (the printed cell of the row above in the same
        table differs from it in exactly one digit) and ``same_in_tables`` (the other
        tables whose cell at the same row position prints the same text,
        comma-separated; empty if none).

    Examples
    --------
    >>> from flexpanel.data import load_table1, load_tables2_6
    >>> evidence = misprint_evidence(load_table1(), load_tables2_6(), L_d=210.0)
    >>> row = evidence[evidence.column == "X_m"].iloc[0]
    >>> print(f"Table {row.table}: [{row.low_mm:.2f}, {row.high_mm:.2f}] mm; one digit from the row above: "
    ...       f"{row.one_digit_from_row_above}")
    Table 2: [219.99, 220.10] mm; one digit from the row above: True
    """
    L_d = positive_scalar("L_d", L_d, "mm")
    tables = tables2_6_results(table1, printed, L_d=L_d)
    frame = pd.concat([tables[f"table{n}"].assign(table=n) for n in range(2, 7)], ignore_index=True)
    printed = printed.reset_index(drop=True)
    text = {column: [f"{printed[column].iloc[i]:.{places}f}" for i, places in
                     enumerate(printed.attrs["cell_decimals"][column])] for column in TABLES2_6_VALUES}
    position = printed.groupby("table").cumcount().to_numpy()
    rows = []
    for i, row in frame.iterrows():
        for column in TABLES2_6_VALUES:
            if row[f"{column}_source"] != SOURCE_MISPRINT:
                continue
            vary, low, high, cell_low, cell_high, truncated = "", np.nan, np.nan, np.nan, np.nan, False
            places = printed.attrs["cell_decimals"]["L_m"][i]
            if column == "L_m":  # which L_d would give the printed L_m from Table 1's point
                vary = "L_d"
                low, high = L_m_reproducing_interval(MM_PER_M * row.X_m_recomputed, MM_PER_M * row.Z_m_recomputed,
                                                     row.L_m_printed, places, L_d=L_d, vary=vary)
            elif column in _COORDINATE:  # which value of this coordinate, the other as printed
                vary = _COORDINATE[column]
                low, high = L_m_reproducing_interval(MM_PER_M * row.X_m_printed, MM_PER_M * row.Z_m_printed,
                                                     row.L_m_printed, places, L_d=L_d, vary=vary)
                cell_places = printed.attrs["cell_decimals"][column][i]
                centre, half = MM_PER_M * row[f"{column}_printed"], MM_PER_M * half_unit(cell_places)
                cell_low, cell_high = centre - half, centre + half
                scaled = row[f"{column}_recomputed"] * 10**cell_places
                truncated = bool(np.isclose(np.trunc(scaled) / 10**cell_places, row[f"{column}_printed"])
                                 and not np.isclose(np.round(scaled), np.trunc(scaled)))
            above = i > 0 and printed.table.iloc[i - 1] == printed.table.iloc[i]
            one_digit = bool(above and _one_digit_apart(text[column][i], text[column][i - 1]))
            same = [int(printed.table.iloc[j]) for j in range(len(printed))
                    if printed.table.iloc[j] != printed.table.iloc[i] and position[j] == position[i]
                    and text[column][j] == text[column][i]]
            rows.append({"table": int(row.table), "delta_L_m": float(row.delta_L_m), "column": column, "vary": vary,
                         "low_mm": low, "high_mm": high, "cell_low_mm": cell_low, "cell_high_mm": cell_high,
                         "truncated": truncated, "one_digit_from_row_above": one_digit,
                         "same_in_tables": ", ".join(str(n) for n in same)})
    columns = ["table", "delta_L_m", "column", "vary", "low_mm", "high_mm", "cell_low_mm", "cell_high_mm", "truncated",
               "one_digit_from_row_above", "same_in_tables"]
    return pd.DataFrame(rows, columns=columns)
