"""flexpanel: models of the flexible panel continuum robot of Wang et al. (2023).

Wang, W.; Yu, X.; Zhao, Y.; Li, L.; Li, Y.; Tian, Y.; Xi, F. "A Simplified Method for
Inverse Kinematics of a Flexible Panel Continuum Robot for Real-Time Shape Morphing",
Machines 2023, 11, 104, doi:10.3390/machines11010104.

The package is arranged as the paper is (each subpackage says which section it is):

- :mod:`flexpanel.data`: the paper's tables and parameters, read from ``data/``, and the recorded timings;
- :mod:`flexpanel.backbone`: Section 4, the virtual backbone arc, k and the closed-form IK;
- :mod:`flexpanel.paper_fk`: Section 2.2, the paper's own forward model (elliptic integrals, SQP);
- :mod:`flexpanel.equilibrium`: Section 2 solved as an equilibrium, its numerical IK;
- :mod:`flexpanel.prbm`: Section 3, the pseudo-rigid-body model and its mobility count;
- :mod:`flexpanel.studies`: analyses beyond the paper (workspace, noise, real time, morphing ...);
- :mod:`flexpanel.report`: the claims table and the errata, from the result tables;
- :mod:`flexpanel.viz`: house style, drawings and animations (presentation only);
- :mod:`flexpanel.formatting`: numbers as text at the precision their computation guarantees
  (``"below 1e-9 mm"``), for the notebooks and the report.

Conventions: lengths in mm and angles in radians in every function (degrees only in
tables and plot labels, as the paper prints them); L_d is a required keyword wherever it
is a model parameter (``PAPER_L_D`` is the paper's value, 210 mm, to pass explicitly);
grids of panel lengths are indexed ``[i, j]`` = (L_a[i], L_b[j]) everywhere.
"""

from .backbone.arc import arc_pose, backbone_arc, constant_curvature_pose
from .backbone.ik import OutsideCalibration, inverse_kinematics
from .backbone.k import calibrate_k, fit_k
from .data.tables import load_table1, read_table
from .equilibrium.calibration import CalibrationResult, calibrate
from .equilibrium.forward import ForwardResult, forward_kinematics
from .equilibrium.geometry import Geometry
from .equilibrium.numerical_ik import NumericalIKResult, inverse_kinematics_numerical
from .paper_fk.eq4 import paper_forward_kinematics
from .prbm.mobility import mobility
from .studies.error_sources import ik_error_sources
from .studies.morphing import track_path
from .studies.noise import tracker_noise_montecarlo
from .studies.workspace import ik_error_grid

__all__ = ["PAPER_L_D", "load_table1", "read_table", "backbone_arc", "arc_pose", "constant_curvature_pose",
           "fit_k", "calibrate_k", "inverse_kinematics", "forward_kinematics", "ForwardResult", "Geometry", "mobility",
           "paper_forward_kinematics", "inverse_kinematics_numerical", "NumericalIKResult", "calibrate", "CalibrationResult",
           "ik_error_grid", "ik_error_sources", "tracker_noise_montecarlo", "track_path"]
__version__ = "0.1.0"


def __getattr__(name):
    # The paper's L_d (mm), read from data/parameters.csv when first asked for, not at import.
    if name == "PAPER_L_D":
        from .data.paper import paper_parameter

        return paper_parameter("L_d")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
