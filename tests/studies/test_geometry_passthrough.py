"""The studies built on the forward model accept its geometry and pass it on unchanged."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, inverse_kinematics_numerical, load_table1
from flexpanel.studies import error_sources, morphing, reachable, realtime, validation

TABLE1 = load_table1()
GEOMETRY = Geometry(platform_width=219.3, base_clamp=5.0)


def test_error_sources_use_the_given_geometry():
    default = error_sources.ik_error_sources(TABLE1, k=210.41, L_d=PAPER_L_D)
    calibrated = error_sources.ik_error_sources(TABLE1, k=210.41, L_d=PAPER_L_D, geometry=GEOMETRY)
    model = forward_kinematics(TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float), L_d=PAPER_L_D, geometry=GEOMETRY)
    np.testing.assert_allclose(calibrated["model_dx_mm"], model.x_M - TABLE1.x_M, atol=1e-9)
    assert not np.allclose(calibrated["model_dx_mm"], default["model_dx_mm"])
    # the IK's own errors against the measurements do not involve the model
    np.testing.assert_array_equal(calibrated["ik_vs_measured_a_pct"], default["ik_vs_measured_a_pct"])


def test_validation_realtime_reachable_and_morphing_pass_it_on():
    fk = validation.fk_vs_table1(TABLE1, L_d=PAPER_L_D, geometry=GEOMETRY)
    model = forward_kinematics(TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float), L_d=PAPER_L_D, geometry=GEOMETRY)
    np.testing.assert_allclose(fk["fk_x_M"], model.x_M, atol=1e-9)
    _, _, grid = realtime.model_grid(L_d=PAPER_L_D, step=125.0, geometry=GEOMETRY)
    lengths = np.meshgrid([150.0, 275.0, 400.0], [150.0, 275.0, 400.0], indexing="ij")
    np.testing.assert_allclose(grid.x_M, forward_kinematics(*lengths, L_d=PAPER_L_D, geometry=GEOMETRY).x_M)
    gaps = realtime.closed_form_vs_numerical(TABLE1.x_M[:2], TABLE1.z_M[:2], np.radians(TABLE1.beta_deg[:2]),
                                             k=210.41, L_d=PAPER_L_D, geometry=GEOMETRY)
    ik = inverse_kinematics_numerical(TABLE1.x_M[:2].to_numpy(), TABLE1.z_M[:2].to_numpy(),
                                      np.radians(TABLE1.beta_deg[:2].to_numpy()), L_d=PAPER_L_D, geometry=GEOMETRY)
    np.testing.assert_allclose(gaps["L_a_numerical"], ik.L_a, atol=1e-9)
    surface = reachable.reachable_surface([250.0, 300.0], [200.0], L_d=PAPER_L_D, geometry=GEOMETRY)
    assert surface is not None
    path = morphing.track_path(np.array([250.0, 260.0]), np.array([200.0, 205.0]), k=210.41, L_d=PAPER_L_D,
                               geometry=GEOMETRY)
    assert path is not None


def test_an_unknown_geometry_option_is_refused_by_name():
    with pytest.raises(TypeError, match="roller_gap"):
        error_sources.ik_error_sources(TABLE1, k=210.41, L_d=PAPER_L_D, roller_gap=3.0)
    with pytest.raises(TypeError, match="roller_gap"):
        error_sources.ik_error_sources(TABLE1, k=210.41, L_d=PAPER_L_D, geometry=Geometry(roller_gap=3.0))
    with pytest.raises(TypeError, match="geometry must be a flexpanel.Geometry"):
        error_sources.ik_error_sources(TABLE1, k=210.41, L_d=PAPER_L_D, geometry={"platform_width": 219.3})
