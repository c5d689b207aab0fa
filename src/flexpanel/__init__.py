"""flexpanel: models of the flexible panel continuum robot of Wang et al. (2023).

Wang, W.; Yu, X.; Zhao, Y.; Li, L.; Li, Y.; Tian, Y.; Xi, F. "A Simplified Method for
Inverse Kinematics of a Flexible Panel Continuum Robot for Real-Time Shape Morphing",
Machines 2023, 11, 104.

Lengths are in mm and angles in radians throughout; degrees appear only in tables
and plot labels, as the paper prints them.
"""

from .arc import arc_pose, backbone_arc, constant_curvature_pose
from .data import PAPER_L_D, load_table1
from .forward import ForwardResult, forward_kinematics
from .ik import fit_k, inverse_kinematics
from .mobility import mobility
from .numerical_ik import NumericalIKResult, inverse_kinematics_numerical
from .paper_model import paper_forward_kinematics
from .error_sources import ik_error_sources
from .noise import tracker_noise_montecarlo
from .morphing import track_path
from .workspace import ik_error_grid

__all__ = ["PAPER_L_D", "load_table1", "backbone_arc", "arc_pose", "constant_curvature_pose",
           "fit_k", "inverse_kinematics", "forward_kinematics", "ForwardResult", "mobility", "paper_forward_kinematics",
           "inverse_kinematics_numerical", "NumericalIKResult",
           "ik_error_grid", "ik_error_sources", "tracker_noise_montecarlo", "track_path"]
__version__ = "0.1.0"
