"""The paper's x-force model (Section 2.2) against the equilibrium model and the measurements (notebook 05b).

The paper's Eq 1 loads each panel with an axial force F_x only; the equilibrium model
(:func:`flexpanel.forward_kinematics`) lets the force have the transverse component the
equilibrium needs. :func:`paper_model_vs_equilibrium` sets the two side by side on
Table 1's inputs, with the measured poses; :func:`paper_model_study` solves the x-force
model there and builds that table (``figures/paper_model_vs_equilibrium.csv``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pandas as pd

from ..data import pose_arrays
from ..equilibrium.forward import forward_kinematics
from ..paper_fk.eq4 import PaperModelResult, paper_model_table

__all__ = ["paper_model_vs_equilibrium", "paper_model_study", "PaperModelStudy", "PAIRS", "FORCE_RATIO_TOL"]

#: A stated tolerance (far above round-off) for F_z/F_x = -tan(beta/2), which the equilibrium model with the
#: platform as wide as the rollers are apart meets to round-off.
FORCE_RATIO_TOL = 1e-9

#: The three comparisons of :func:`paper_model_vs_equilibrium`: (left, right, description).
PAIRS = (("paper", "equil", "x-force model vs equilibrium"), ("paper", "meas", "x-force model vs measured"),
         ("equil", "meas", "equilibrium vs measured"))


def paper_model_vs_equilibrium(poses, paper, *, L_d):
    """Measured, x-force (completed Eq 4) and equilibrium poses for Table 1's inputs (``figures/paper_model_vs_equilibrium.csv``).

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    paper : pandas.DataFrame
        :func:`flexpanel.paper_fk.eq4.paper_model_table` for the same inputs.
    L_d : float, keyword-only

    Returns
    -------
    pandas.DataFrame
        ``L_a``, ``L_b``; ``x_M_meas``, ``z_M_meas``, ``beta_meas_deg``; ``x_M_paper`` ...
        (nan where the x-force model has no solution), ``perp_defect_paper_deg``,
        ``F_Ld2_per_EI_paper``; ``x_M_equil`` ..., ``px_Ld2_equil``, ``pz_Ld2_equil`` (the
        equilibrium's end force on panel A, times L_d^2/EI), ``Fz_over_Fx_equil`` (their
        ratio: zero for a force along X_1 only, as Eq 1 has it) and
        ``Fz_over_Fx_is_minus_tan_half_beta`` (the ratio is -tan(beta/2) of the
        equilibrium's beta within :data:`FORCE_RATIO_TOL`); and for each of :data:`PAIRS`
        ``dpos_<left>_<right>_mm`` and ``dbeta_<left>_<right>_deg``.
    """
    p = pose_arrays(poses)
    equilibrium = forward_kinematics(p.L_a, p.L_b, L_d=L_d)
    table = pd.DataFrame({
        "L_a": p.L_a, "L_b": p.L_b,
        "x_M_meas": p.x_M, "z_M_meas": p.z_M, "beta_meas_deg": poses["beta_deg"].to_numpy(float),
        "x_M_paper": paper.x_M.to_numpy(), "z_M_paper": paper.z_M.to_numpy(), "beta_paper_deg": paper.beta_deg.to_numpy(),
        "perp_defect_paper_deg": paper.perp_defect_deg.where(paper.success).to_numpy(),
        "F_Ld2_per_EI_paper": paper.F_Ld2_per_EI.where(paper.success).to_numpy(),
        "x_M_equil": equilibrium.x_M, "z_M_equil": equilibrium.z_M, "beta_equil_deg": np.degrees(equilibrium.beta),
        "px_Ld2_equil": equilibrium.force[:, 0] * L_d**2, "pz_Ld2_equil": equilibrium.force[:, 1] * L_d**2,
    })
    ratio = equilibrium.force[:, 1] / equilibrium.force[:, 0]
    table["Fz_over_Fx_equil"] = ratio
    table["Fz_over_Fx_is_minus_tan_half_beta"] = np.abs(ratio + np.tan(equilibrium.beta / 2)) < FORCE_RATIO_TOL
    for left, right, _ in PAIRS:
        table[f"dpos_{left}_{right}_mm"] = np.hypot(table[f"x_M_{left}"] - table[f"x_M_{right}"],
                                                    table[f"z_M_{left}"] - table[f"z_M_{right}"])
        table[f"dbeta_{left}_{right}_deg"] = table[f"beta_{left}_deg"] - table[f"beta_{right}_deg"]
    return table


class PaperModelStudy(NamedTuple):
    """Notebook 05b's x-force model on Table 1's inputs (:func:`paper_model_study`).

    Attributes
    ----------
    paper : pandas.DataFrame
        :func:`flexpanel.paper_fk.eq4.paper_model_table`: the completed Eq 4 per input.
    runs : list of PaperModelResult
        Its SLSQP results, one per input.
    comparison : pandas.DataFrame
        :func:`paper_model_vs_equilibrium` (``figures/paper_model_vs_equilibrium.csv``).
    """

    paper: pd.DataFrame
    runs: list[PaperModelResult]
    comparison: pd.DataFrame


def paper_model_study(poses, *, L_d):
    """The completed Eq 4 solved at the poses' commanded lengths and set beside the equilibrium and the measurements.

    Parameters
    ----------
    poses : pandas.DataFrame
        :func:`flexpanel.load_table1`.
    L_d : float, keyword-only

    Returns
    -------
    PaperModelStudy
    """
    paper, runs = paper_model_table(poses, L_d=L_d)
    return PaperModelStudy(paper, runs, paper_model_vs_equilibrium(poses, paper, L_d=L_d))
