"""The studies' public functions name a bad argument before any model runs."""

import numpy as np
import pytest

from flexpanel import PAPER_L_D, load_table1
from flexpanel.studies import morphing, reachable, realtime, validation, workspace

TABLE1 = load_table1()
METRES = TABLE1.assign(z_M=TABLE1.z_M / 1000)


@pytest.mark.parametrize("call, error, message", [
    (lambda: workspace.table1_hull_vertices(TABLE1.iloc[:0]), ValueError, "table1 has no row"),
    (lambda: workspace.table1_hull_vertices(TABLE1.to_dict()), TypeError, "table1 must be a pandas DataFrame"),
    (lambda: workspace.table1_hull(np.ones(3), np.ones(2), TABLE1), ValueError, "L_a and L_b do not broadcast"),
    (lambda: workspace.table1_hull("300", 200.0, TABLE1), TypeError, "L_a must be a real number"),
    (lambda: reachable.off_surface(METRES, L_d=PAPER_L_D), ValueError, r"poses column 'z_M': its largest"),
    (lambda: reachable.ik_requests(TABLE1, TABLE1.iloc[:0], k=210.0, L_d=PAPER_L_D), ValueError,
     "off has no column 'fit_position_mm'"),
    (lambda: reachable.ik_requests(TABLE1, TABLE1, k="210", L_d=PAPER_L_D), TypeError, "k must be a real number"),
    (lambda: morphing.straight_midpoint_path((250.0,), (300.0, 200.0), 5, k=210.0, L_d=PAPER_L_D), ValueError,
     r"start_lengths must be two lengths \(L_a, L_b\)"),
    (lambda: morphing.straight_midpoint_path((250.0, -200.0), (300.0, 200.0), 5, k=210.0, L_d=PAPER_L_D),
     ValueError, r"start_lengths must be > 0 \(mm\)"),
    (lambda: morphing.straight_midpoint_path((250.0, 200.0), (300.0, 200.0), 1.5, k=210.0, L_d=PAPER_L_D),
     TypeError, "n_points must be an integer"),
    (lambda: validation.cantilever_checks([1.0, np.nan]), ValueError, "alphas must be finite"),
    (lambda: validation.cantilever_checks([1.0], n_nodes=10.0), TypeError, "n_nodes must be an integer"),
    (lambda: validation.end_moment_checks("0.01"), TypeError, "curvatures must be a real number"),
    (lambda: validation.symmetry_checks([200.0, 250.0], [150.0, -1.0], L_d=PAPER_L_D), ValueError,
     r"L_b must be > 0 \(mm\)"),
    (lambda: validation.convergence_study(250.0, 200.0, L_d=PAPER_L_D, node_counts=(5, 7.5)), TypeError,
     "node_counts must be an integer"),
    (lambda: validation.fk_vs_table1(TABLE1.drop(columns="x_M"), L_d=PAPER_L_D), ValueError,
     "poses has no column 'x_M'"),
    (lambda: validation.residual_what_if(TABLE1, L_d=PAPER_L_D, widths=[210.0, 0.0]), ValueError,
     r"widths must be > 0 \(mm\)"),
    (lambda: validation.residual_what_if(TABLE1.iloc[:0], L_d=PAPER_L_D), ValueError, "poses has no row"),
    (lambda: realtime.sample_poses(2.0, L_d=PAPER_L_D), TypeError, "n must be an integer"),
    (lambda: realtime.sample_poses(2, L_d=PAPER_L_D, seed="6"), TypeError, "seed must be an integer"),
    (lambda: realtime.solve_path([220.0, 221.0], [-140.0], None, L_d=PAPER_L_D), ValueError,
     r"z_M must have the shape of x_M \(2,\)"),
    (lambda: realtime.solve_path([220.0, np.inf], [-140.0, -141.0], None, L_d=PAPER_L_D), ValueError,
     "x_M must be finite"),
    (lambda: realtime.timing_reading(TABLE1), TypeError, "recorded must be a DataFrame with a column 'quantity'"),
    (lambda: realtime.timing_reading(None, budgets={"1 kHz": -0.001}), ValueError, r"budgets\['1 kHz'\] must be > 0"),
])
def test_a_bad_argument_is_named_before_any_model_runs(call, error, message):
    with pytest.raises(error, match=message):
        call()
