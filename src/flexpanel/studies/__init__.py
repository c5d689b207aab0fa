"""Analyses beyond the paper, built on its models (each module one study, one notebook or more).

- :mod:`.k_model`: the k of Eq 20 in the equilibrium model, against the bend and the stiffness ratio (notebook 03);
- :mod:`.validation`: the equilibrium model against exact solutions and Table 1 (notebook 05);
- :mod:`.paper_model`: the paper's x-force model against the equilibrium (notebook 05b);
- :mod:`.reachable`: the reachable poses as a surface; how far the measurements lie off it (05b);
- :mod:`.workspace`: the simplified IK over the whole workspace (notebook 06);
- :mod:`.error_sources`: Figure 6's errors split into the IK's own and the model's (06);
- :mod:`.noise`: Monte Carlo of tracker noise and of Table 1's rounding (06);
- :mod:`.realtime`: accuracies of the closed form against the numerical IK (notebook 07);
- :mod:`.morphing`: a path tracked with the closed-form IK (notebook 08);
- :mod:`.selection`: the stated rule that chooses which geometry parameters to fit, and the nested
  leave-one-out that repeats the choice (notebook 09);
- :mod:`.model_ik`: the exact model calibrated on Table 1 and inverted, against the simplified IK (notebook 09);
- :mod:`.boundary_terms`: terms at the panels' boundaries (roller tilt and compliance, weight, curvature at rest),
  screened with an independent shooting model (notebook 10);
- :mod:`.model_terms`: the measurement's terms chosen by the nested leave-one-out, what the poses can tell,
  and what is left (notebook 10).

Each result table of a study comes from one builder of its module, named in
:data:`flexpanel.report.results.RESULTS`; where the notebook also shows what the builder
computed on the way (a Monte Carlo's runs, a map's grid), the builder returns an object
that holds the tables beside it (:func:`.noise.noise_study`, :func:`.workspace.ik_workspace`,
:func:`.paper_model.paper_model_study`, :func:`.model_ik.model_ik_study`,
:func:`.model_terms.model_terms_study`).

May import: every model subpackage (:mod:`flexpanel.backbone`, :mod:`flexpanel.equilibrium`,
:mod:`flexpanel.paper_fk`, :mod:`flexpanel.prbm`), :mod:`flexpanel.data`, :mod:`flexpanel._checks`.
"""

from .error_sources import ik_error_sources
from .morphing import track_path
from .noise import tracker_noise_montecarlo
from .workspace import ik_error_grid

__all__ = ["ik_error_grid", "ik_error_sources", "tracker_noise_montecarlo", "track_path"]
