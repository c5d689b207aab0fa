"""Eqs 12-18 exactly as printed, to test which of them reproduce Tables 2-6.

These are *not* the model (that is :func:`flexpanel.backbone_arc`); they exist so
that notebook 02 can show, number by number, what each printed form gives. Each
function implements one printed equation literally, including its sign, and is
valid for the Table 1 side (bending toward -Z) only.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "centre_offset_eq12",
    "centre_offset_eq13",
    "radius_eq14_printed",
    "radius_eq14_corrected",
    "end_angle_eq16",
    "backbone_length_eq18_printed",
]


def centre_offset_eq12(x_M, z_M, L_d):
    """z_o solved from Eq 12 as printed, (L_d/2 - z_o)^2 = x_M^2 + (z_M + z_o)^2.

    That circle has its centre at (0, -z_o), so this z_o is minus that of Eq 13.

    >>> print(f"{centre_offset_eq12(174.06, -120.79, 210.0):.2f}")
    1072.26
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return (L_d**2 / 4 - x_M**2 - z_M**2) / (2 * z_M + L_d)


def centre_offset_eq13(x_M, z_M, L_d):
    """Eq 13 as printed, z_o = (x_M^2 + z_M^2 - L_d^2/4) / (2 z_M + L_d): the centre's Z.

    >>> print(f"{centre_offset_eq13(174.06, -120.79, 210.0):.2f}")
    -1072.26
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return (x_M**2 + z_M**2 - L_d**2 / 4) / (2 * z_M + L_d)


def radius_eq14_printed(z_o, L_d):
    """Eq 14 as printed, r = -(z_o - L_d/2).

    >>> print(f"{radius_eq14_printed(-1072.26, 210.0):.2f}")
    1177.26
    """
    return -(np.asarray(z_o, float) - L_d / 2)


def radius_eq14_corrected(z_o, L_d):
    """Eq 14 with the sign of L_d/2 corrected, r = -(z_o + L_d/2), for a centre (0, z_o) below M'.

    >>> print(f"{radius_eq14_corrected(-1072.26, 210.0):.2f}")
    967.26
    """
    return -(np.asarray(z_o, float) + L_d / 2)


def end_angle_eq16(x_M, z_M, z_o):
    """Eq 16 as printed, theta = arctan(x_M / (z_M - z_o)).

    >>> print(f"{np.degrees(end_angle_eq16(174.06, -120.79, -1072.26)):.2f}")
    10.37
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    return np.arctan(x_M / (z_M - np.asarray(z_o, float)))


def backbone_length_eq18_printed(x_M, z_M, L_d):
    """Eq 18 character for character, arctan numerator "2 x_M z_M + L_d" included.

    >>> print(f"{backbone_length_eq18_printed(174.06, -120.79, 210.0):.1f}")
    1116.0
    """
    x_M, z_M = np.asarray(x_M, float), np.asarray(z_M, float)
    factor = L_d / 2 - (x_M**2 + z_M**2 - L_d**2 / 4) / (2 * z_M + L_d)
    return factor * np.arctan((2 * x_M * z_M + L_d) / (z_M * (z_M + L_d) - x_M**2 + L_d**2 / 4))
