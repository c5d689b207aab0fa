"""Eqs 12-18 exactly as printed, to test which of them reproduce Tables 2-6.

These are *not* the model (that is :func:`flexpanel.backbone_arc`); they exist so
that notebook 02 can show, number by number, what each printed form gives. Each
function implements one printed equation literally, including its sign, and is
valid for the Table 1 side (bending toward -Z) only. :func:`printed_forms` sets every
combination of them against the printed L_m of Tables 2-6.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .._checks import nan_outside_domain, positive_scalar
from ..data import differs_from_printed
from .arc import backbone_arc, backbone_length_eq18

#: Row labels of :func:`printed_forms` (``figures/arc_printed_forms.csv``), read by the report.
FORM_EQ12 = "Eq 12 centre, Eq 14 as printed, Eq 16, Eq 17"
FORM_EQ13_PRINTED = "Eq 13 centre, Eq 14 as printed, Eq 16, Eq 17"
FORM_EQ13_CORRECTED = "Eq 13 centre, Eq 14 corrected, Eq 16, Eq 17"
FORM_EQ18_PRINTED = "Eq 18 as printed"
FORM_EQ18_NUMERATOR = "Eq 18, numerator x_M(2z_M + L_d), factor as printed"
FORM_EQ18_CORRECTED = "Eq 18 corrected (backbone_length_eq18)"
FORM_CHORD = "chord form (backbone_arc)"
#: The three forms that agree with each other (the consistent geometry).
CORRECTED_FORMS = (FORM_EQ13_CORRECTED, FORM_EQ18_CORRECTED, FORM_CHORD)

__all__ = [
    "printed_forms",
    "printed_form_lengths",
    "FORM_EQ12",
    "FORM_EQ13_PRINTED",
    "FORM_EQ13_CORRECTED",
    "FORM_EQ18_PRINTED",
    "FORM_EQ18_NUMERATOR",
    "FORM_EQ18_CORRECTED",
    "FORM_CHORD",
    "CORRECTED_FORMS",
    "centre_offset_eq12",
    "centre_offset_eq13",
    "radius_eq14_printed",
    "radius_eq14_corrected",
    "end_angle_eq16",
    "backbone_length_eq18_printed",
]


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("x_M", "z_M", "L_d"))
def centre_offset_eq12(x_M, z_M, L_d):
    """z_o solved from Eq 12 as printed, (L_d/2 - z_o)^2 = x_M^2 + (z_M + z_o)^2.

    That circle has its centre at (0, -z_o), so this z_o is minus that of Eq 13.

    >>> print(f"{centre_offset_eq12(174.06, -120.79, 210.0):.2f}")
    1072.26
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return (L_d**2 / 4 - x_M**2 - z_M**2) / (2 * z_M + L_d)


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("x_M", "z_M", "L_d"))
def centre_offset_eq13(x_M, z_M, L_d):
    """Eq 13 as printed, z_o = (x_M^2 + z_M^2 - L_d^2/4) / (2 z_M + L_d): the centre's Z.

    >>> print(f"{centre_offset_eq13(174.06, -120.79, 210.0):.2f}")
    -1072.26
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return (x_M**2 + z_M**2 - L_d**2 / 4) / (2 * z_M + L_d)


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("z_o", "L_d"))
def radius_eq14_printed(z_o, L_d):
    """Eq 14 as printed, r = -(z_o - L_d/2).

    >>> print(f"{radius_eq14_printed(-1072.26, 210.0):.2f}")
    1177.26
    """
    return -(np.asarray(z_o, float) - L_d / 2)


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("z_o", "L_d"))
def radius_eq14_corrected(z_o, L_d):
    """Eq 14 with the sign of L_d/2 corrected, r = -(z_o + L_d/2), for a centre (0, z_o) below M'.

    >>> print(f"{radius_eq14_corrected(-1072.26, 210.0):.2f}")
    967.26
    """
    return -(np.asarray(z_o, float) + L_d / 2)


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("x_M", "z_M", "z_o"))
def end_angle_eq16(x_M, z_M, z_o):
    """Eq 16 as printed, theta = arctan(x_M / (z_M - z_o)).

    >>> print(f"{np.degrees(end_angle_eq16(174.06, -120.79, -1072.26)):.2f}")
    10.37
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return np.arctan(x_M / (z_M - np.asarray(z_o, float)))


@nan_outside_domain("away from the straight pose, 2 z_M + L_d != 0", ("x_M", "z_M", "L_d"))
def backbone_length_eq18_printed(x_M, z_M, L_d):
    """Eq 18 character for character, arctan numerator "2 x_M z_M + L_d" included.

    >>> print(f"{backbone_length_eq18_printed(174.06, -120.79, 210.0):.1f}")
    1116.0
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    factor = L_d / 2 - (x_M**2 + z_M**2 - L_d**2 / 4) / (2 * z_M + L_d)
    return factor * np.arctan((2 * x_M * z_M + L_d) / (z_M * (z_M + L_d) - x_M**2 + L_d**2 / 4))


def printed_form_lengths(x_M, z_M, *, L_d):
    """L_m (mm) of every combination of the printed Eqs 12-18, keyed by the ``FORM_*`` labels."""
    L_d = positive_scalar("L_d", L_d, "mm")
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    z_o_12, z_o_13 = centre_offset_eq12(x_M, z_M, L_d), centre_offset_eq13(x_M, z_M, L_d)
    return {
        FORM_EQ12: radius_eq14_printed(z_o_12, L_d) * end_angle_eq16(x_M, z_M, z_o_12),
        FORM_EQ13_PRINTED: radius_eq14_printed(z_o_13, L_d) * end_angle_eq16(x_M, z_M, z_o_13),
        FORM_EQ13_CORRECTED: radius_eq14_corrected(z_o_13, L_d) * end_angle_eq16(x_M, z_M, z_o_13),
        FORM_EQ18_PRINTED: backbone_length_eq18_printed(x_M, z_M, L_d),
        FORM_EQ18_NUMERATOR: radius_eq14_printed(z_o_13, L_d)
        * np.arctan(x_M * (2 * z_M + L_d) / ((z_M + L_d / 2) ** 2 - x_M**2)),
        FORM_EQ18_CORRECTED: backbone_length_eq18(x_M, z_M, L_d),
        FORM_CHORD: backbone_arc(x_M, z_M, L_d).L_m,
    }


def printed_forms(table1, printed, *, L_d):
    """Which printed forms of Eqs 12-18 reproduce the printed L_m of Tables 2-6 (``figures/arc_printed_forms.csv``).

    Parameters
    ----------
    table1 : pandas.DataFrame
        :func:`flexpanel.load_table1` (the poses, mm).
    printed : pandas.DataFrame
        :func:`flexpanel.data.load_tables2_6` (metres), rows in Table 1's order.
    L_d : float, keyword-only
        Panel separation (mm).

    Returns
    -------
    pandas.DataFrame
        Indexed by ``form`` (the ``FORM_*`` labels): ``first_pose_L_m_m`` (the first
        pose's L_m, metres), ``reproduced`` (how many of the ``poses`` printed L_m the form
        gives at their printed precision) and ``max_abs_difference_mm``.

    Examples
    --------
    >>> from flexpanel.data import load_table1, load_tables2_6
    >>> forms = printed_forms(load_table1(), load_tables2_6(), L_d=210.0)
    >>> print(forms.loc[FORM_EQ13_CORRECTED, ["reproduced", "poses"]].tolist())
    [8, 15]
    """
    lengths = printed_form_lengths(table1["x_M"].to_numpy(), table1["z_M"].to_numpy(), L_d=L_d)
    printed_L_m = printed["L_m"].to_numpy()
    reproduced = {form: int((~differs_from_printed(printed_L_m, v / 1000, 4)).sum()) for form, v in lengths.items()}
    largest = {form: float(np.max(np.abs(v - 1000 * printed_L_m))) for form, v in lengths.items()}
    return pd.DataFrame(
        {
            "first_pose_L_m_m": [v[0] / 1000 for v in lengths.values()],
            "reproduced": list(reproduced.values()),
            "poses": [len(v) for v in lengths.values()],
            "max_abs_difference_mm": list(largest.values()),
        },
        index=pd.Index(list(lengths), name="form"),
    )
