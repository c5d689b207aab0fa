"""Tables 1-6 as printed, recomputed from the measured poses (Section 4).

Table 1's last column is the ratio (L_a - L_b)/beta of each measured pose. Tables 2-6
(one per L_b, i.e. one per Table 1 series) print, in metres, the platform midpoint,
the backbone length L_m of Eqs 13-17, the mean panel length (L_a + L_b)/2 of Eq 19 and
their difference e_L. This module recomputes every printed cell from Table 1 (the
only place where millimetres become metres) and sets the two side by side.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .._checks import positive_scalar
from ..data import differs_from_printed, half_unit, pose_arrays
from .arc import backbone_arc

__all__ = ["table1_ratio_check", "TABLES2_6_VALUES", "recompute_tables2_6", "check_tables2_6", "tables2_6_results",
           "theta_vs_beta"]

#: The printed value columns of Tables 2-6 (all in metres).
TABLES2_6_VALUES = ("delta_L", "X_m", "Z_m", "L_m", "mean_length", "e_L")
MM_PER_M = 1000.0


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
            e_L only: the printed L_m minus the printed (L_a + L_b)/2.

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


def tables2_6_results(check, angles):
    """Tables 2-6, each printed cell beside its recomputation, one frame per table (``figures/table2.csv`` ...).

    Parameters
    ----------
    check : pandas.DataFrame
        :func:`check_tables2_6`.
    angles : pandas.DataFrame
        :func:`theta_vs_beta`, in Table 1's order (that of Tables 2-6).

    Returns
    -------
    dict of str to pandas.DataFrame
        ``"table2"`` ... ``"table6"``: ``delta_L_m`` and, for each printed column c of
        :data:`TABLES2_6_VALUES` but ΔL, ``c_printed``, ``c_recomputed`` (metres,
        unrounded) and ``c_differs``; then ``theta_deg`` and ``beta_deg``.
    """
    wide = check.pivot_table(index=["table", "delta_L"], columns="column",
                             values=["printed", "recomputed", "differs"], aggfunc="first", sort=False)
    table_of_pose = angles["series"].to_numpy() + 1
    results = {}
    for number in range(2, 7):
        block = wide.loc[float(number)]
        out = pd.DataFrame({"delta_L_m": block.index.to_numpy()})
        for column in TABLES2_6_VALUES[1:]:
            out[f"{column}_printed"] = block[("printed", column)].to_numpy(dtype=float)
            out[f"{column}_recomputed"] = block[("recomputed", column)].to_numpy(dtype=float)
            out[f"{column}_differs"] = block[("differs", column)].to_numpy(dtype=bool)
        rows = table_of_pose == number
        out["theta_deg"] = angles["theta_deg"].to_numpy()[rows]
        out["beta_deg"] = angles["beta_deg"].to_numpy()[rows]
        results[f"table{number}"] = out
    return results
