"""Section 2 of the paper solved as an equilibrium: two elastica panels and a rigid platform.

- :mod:`.collocation`: the Chebyshev-Lobatto grid (differentiation, quadrature);
- :mod:`.elastica`: one panel's collocation equations (Eq 1 with a general end force)
  and the exact solutions that test them (Bisshopp-Drucker, the pure-moment arc);
- :mod:`.geometry`: the robot's geometry beyond the paper's, one :class:`~.geometry.Geometry` value;
- :mod:`.forward`: the forward kinematics (Eqs 1-10 as one boundary-value problem);
- :mod:`.numerical_ik`: the forward model inverted by least squares;
- :mod:`.reliability`: which equilibrium is the physical pose (the primary branch's
  verified region, contact, stability) and where the inverse kinematics is not unique;
- :mod:`.calibration`: the robot's geometry fitted to measured poses.

May import: :mod:`flexpanel._checks`, :mod:`flexpanel.data` (the measured poses' columns, for the calibration),
:mod:`flexpanel.backbone` (the closed-form start of the numerical IK).
"""

from .calibration import CalibrationResult, calibrate
from .forward import ForwardResult, forward_kinematics
from .geometry import Geometry
from .numerical_ik import NumericalIKResult, inverse_kinematics_numerical

__all__ = ["Geometry", "forward_kinematics", "ForwardResult", "inverse_kinematics_numerical", "NumericalIKResult",
           "calibrate", "CalibrationResult"]
