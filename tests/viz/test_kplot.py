"""viz.kplot: the figure of Eq 20's k draws every curve it is given and names each in a legend."""

import matplotlib
import matplotlib.legend

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from flexpanel import PAPER_L_D, calibrate_k, load_table1  # noqa: E402
from flexpanel.backbone.k import k_standard_error  # noqa: E402
from flexpanel.studies import k_model  # noqa: E402
from flexpanel.viz.kplot import k_model_figure  # noqa: E402
from flexpanel.viz.style import plain_symbols  # noqa: E402

TABLE1 = load_table1()


def test_every_curve_is_drawn_and_named():
    curves = k_model.k_over_workspace(np.sort(TABLE1.L_b.unique()), L_max=400.0, L_d=PAPER_L_D, n_points=6)
    stiffness = k_model.k_vs_stiffness_ratio((0.5, 1.0, 2.0), 150.0, L_max=400.0, L_d=PAPER_L_D, n_points=6)
    data_fit = (calibrate_k(TABLE1), k_standard_error(TABLE1.L_a - TABLE1.L_b, np.radians(TABLE1.beta_deg)))
    growth = k_model.fit_k_growth(TABLE1.L_a - TABLE1.L_b, np.radians(TABLE1.beta_deg))
    fig = k_model_figure(curves, k_model.model_k_at_poses(TABLE1, L_d=PAPER_L_D),
                         k_model.model_k_by_series(TABLE1, L_d=PAPER_L_D), stiffness, L_d=PAPER_L_D, data_fit=data_fit,
                         data_growth=(growth.k0, growth.k2))
    left, right = fig.axes
    labels = [[text.get_text() for text in ax.get_legend().get_texts()] for ax in (left, right)]
    assert [label.split(" (")[0].split(" ±")[0] for label in labels[0]] == [  # six styles, in one column
        "model", "data: each pose", "data: fit per series", "data: fit over all poses", r"data: fit $k_0 + k_2\beta^2$",
        "constant curvature: $k = L_d$"]
    assert "a one-pose series has one" in labels[0][2]  # what the error bar of a one-pose series is
    key, = [artist for artist in left.artists if isinstance(artist, matplotlib.legend.Legend)]  # colours: one row
    assert [text.get_text() for text in key.get_texts()] == ["150", "200", "250", "300", "350"]
    assert key.get_title().get_text() == "colour: the series' $L_b$ (mm)"
    dots = [line for line in left.get_lines() if line.get_marker() == "o" and line.get_linestyle() == "None"]
    assert len(dots) == 5 and all(line.get_zorder() > 2 for line in dots)  # over the diamonds (zorder 2)
    assert labels[1] == ["model, $EI_B/EI_A$ = 0.5", "model, $EI_B/EI_A$ = 1", "model, $EI_B/EI_A$ = 2",
                         "constant curvature: $k = L_d$"]
    # five model curves, five series of points and the L_d line on the left; three curves and L_d on the right
    assert len([line for line in left.get_lines() if len(line.get_xdata()) == 6]) == 5
    assert len(right.get_lines()) == 4
    assert plain_symbols(fig) == [] and "Eq 20's $k$" in fig._suptitle.get_text()
    low, high = left.get_ylim()
    assert low <= stiffness.k_mm_per_rad.min() and high >= stiffness.k_mm_per_rad.max()
    plt.close(fig)
