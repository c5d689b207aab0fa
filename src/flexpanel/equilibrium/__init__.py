"""Section 2 of the paper solved as an equilibrium: two elastica panels and a rigid platform.

- :mod:`.collocation`: the Chebyshev-Lobatto grid (differentiation, quadrature);
- :mod:`.elastica`: one panel's collocation equations (Eq 1 with a general end force)
  and the exact solutions that test them (Bisshopp-Drucker, the pure-moment arc);
- :mod:`.geometry`: the robot's geometry beyond the paper's, one :class:`~.geometry.Geometry` value,
  and the inputs of the models checked and flattened to a batch;
- :mod:`.solver`: the solver core, written once over a batch axis: the collocation equations
  (Eqs 1 and 10), their Newton step by block elimination, the implicit-function derivatives
  and the pose's;
- :mod:`.forward`: the forward kinematics (Eqs 1-10 as one boundary-value problem);
- :mod:`.branches`: which equilibrium is the physical pose: the primary branch's verified
  region, continuation beyond it;
- :mod:`.contact`, :mod:`.stability`: the checks that a converged pose is physical (their public
  functions :func:`.contact.contact` and :func:`.stability.stability` take a ForwardResult's arrays);
- :mod:`.levenberg_marquardt`, :mod:`.numerical_ik`: the forward model inverted by least squares;
- :mod:`.uniqueness`: where the inverse kinematics is not unique (the fold of the position map);
- :mod:`.terms`: the measurement's terms beside the geometry (the tracker's frame, the actuators' zero
  offsets, the tracked point): the pose the tracker sees, and the IK's target, with their derivatives;
- :mod:`.calibration`: the robot's geometry and the measurement's terms fitted to measured poses.

Each module lists its internal API (the names other modules of the room use) in its
docstring and ``__all__``. Public inputs are checked once, at the public functions; inside
the room the models are called on checked arrays. How the rules of the branches, the
contact and the uniqueness were verified: docs/verification.md.

May import: :mod:`flexpanel._checks`, :mod:`flexpanel.data` (the measured poses' columns, for the calibration),
:mod:`flexpanel.backbone` (the closed-form start of the numerical IK).
"""

from .calibration import CalibrationResult, calibrate
from .forward import ForwardResult, forward_kinematics
from .geometry import Geometry
from .numerical_ik import NumericalIKResult, inverse_kinematics_numerical

__all__ = ["Geometry", "forward_kinematics", "ForwardResult", "inverse_kinematics_numerical", "NumericalIKResult",
           "calibrate", "CalibrationResult"]
