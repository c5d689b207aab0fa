"""Section 2.2 of the paper: its own forward model, an axial force only, elliptic integrals and SQP (Eqs 1-8, Eq 4).

- :mod:`.model`: Eqs 2, 3 and 5-8 re-derived from Eq 1 in a self-consistent reading, the
  moment balance, and the tip-slope closure of the full rigid-platform condition;
- :mod:`.eq4`: Eq 4 solved by SLSQP as printed and completed (:func:`paper_forward_kinematics`);
- :mod:`.printed`: the printed forms, literally, and their check against quadrature.

May import: :mod:`flexpanel._checks`.
"""

from .eq4 import paper_forward_kinematics

__all__ = ["paper_forward_kinematics"]
