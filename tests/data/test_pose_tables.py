"""checked_pose_columns / checked_poses: a table of poses checked once, before any model sees it."""

import numpy as np
import pandas as pd
import pytest

from flexpanel import load_table1
from flexpanel.data.tables import POSE_COLUMNS, Poses, checked_pose_columns, checked_poses

TABLE1 = load_table1()


@pytest.mark.parametrize("poses, error, message", [
    (TABLE1.to_numpy(), TypeError, r"poses must be a pandas DataFrame .*; got ndarray"),
    (TABLE1.to_dict("list"), TypeError, r"poses must be a pandas DataFrame .*; got dict"),
    (None, TypeError, r"poses must be a pandas DataFrame .*; got NoneType"),
    (TABLE1.drop(columns="z_M"), ValueError, r"poses has no column 'z_M'"),
    (TABLE1.astype({"x_M": str}), TypeError, r"poses column 'x_M' holds str values, not numbers \(first: '174.06'\)"),
    (TABLE1.assign(beta_deg=TABLE1.beta_deg > 0), TypeError, r"poses column 'beta_deg' holds bool values"),
    (pd.concat([TABLE1, TABLE1[["x_M"]]], axis=1), ValueError, r"poses has more than one column named \['x_M'\]"),
    (TABLE1.assign(L_a=TABLE1.L_a.where(TABLE1.index != 3, 0.0)), ValueError,
     r"poses column 'L_a', row 3 \(by position\): 0.0 is not positive"),
    (TABLE1.assign(z_M=TABLE1.z_M.where(TABLE1.index != 5, -np.inf)), ValueError,
     r"poses column 'z_M', row 5 \(by position\): -inf is not finite"),
])
def test_a_bad_pose_table_is_refused_by_name(poses, error, message):
    with pytest.raises(error, match=message):
        checked_poses(poses, L_d=210.0)


def test_an_empty_table_gives_empty_arrays_unless_rows_are_needed():
    empty = checked_poses(TABLE1.iloc[:0], L_d=210.0)
    assert isinstance(empty, Poses) and all(column.shape == (0,) for column in empty)
    with pytest.raises(ValueError, match="poses has no row: a fit needs poses"):
        checked_poses(TABLE1.iloc[:0], needs="a fit needs poses")


def test_the_scale_is_judged_against_L_d_by_each_length_column():
    checked_poses(TABLE1.assign(x_M=0.0), L_d=210.0)  # a column of zeros has no scale to judge
    checked_poses(TABLE1.assign(**{c: TABLE1[c] / 1000 for c in POSE_COLUMNS[:4]}), L_d=0.21)  # all in metres
    with pytest.raises(ValueError, match=r"poses column 'z_M': its largest \|value\| is .* = 0.00\d+ L_d"):
        checked_poses(TABLE1.assign(z_M=TABLE1.z_M / 1000), L_d=210.0)
    with pytest.raises(ValueError, match=r"L_d must be > 0 \(mm\); got L_d = -210.0"):
        checked_poses(TABLE1, L_d=-210.0)


def test_only_the_columns_asked_for_are_needed_and_rows_are_taken_by_position():
    arrays = checked_pose_columns(TABLE1[["L_a", "beta_deg"]].set_axis(list("abcdefghijklmno")), ("L_a", "beta_deg"),
                                  name="table1")
    np.testing.assert_array_equal(arrays["beta_deg"], TABLE1.beta_deg.to_numpy())
    with pytest.raises(ValueError, match="table1 has no column 'L_b'"):
        checked_pose_columns(TABLE1[["L_a"]], ("L_a", "L_b"), name="table1")
