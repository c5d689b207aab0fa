"""Section 4 of the paper: the virtual backbone arc, Tables 1-6, the constant k and the closed-form IK.

- :mod:`.arc`: the virtual middle backbone as a circular arc (Eqs 12-18, in chord
  form), its inverse, the constant-curvature pose and the platform's end points;
- :mod:`.printed`: Eqs 12-18 exactly as printed, to show which of them reproduce the tables;
- :mod:`.tables`: Table 1's ratio column and Tables 2-6, recomputed cell by cell;
- :mod:`.k`: the constant k of Eq 20 and its estimators, and k(beta) = k0 + k2 beta^2 fitted;
- :mod:`.ik`: the simplified inverse kinematics (Eqs 19-22), with a constant k or with k(beta), and its
  errors (Figure 6).

May import: :mod:`flexpanel._checks`, :mod:`flexpanel.data`.
"""

from .arc import arc_pose, backbone_arc, constant_curvature_pose, platform_points
from .ik import ik_percent_errors, inverse_kinematics
from .k import calibrate_k, fit_k

__all__ = ["backbone_arc", "arc_pose", "constant_curvature_pose", "platform_points", "fit_k", "calibrate_k",
           "inverse_kinematics", "ik_percent_errors"]
