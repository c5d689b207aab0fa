"""Presentation only: the house style of the figures, and one function per figure of the notebooks.

- :mod:`.style`: :func:`use_style`, :func:`savefig` (byte-identical files), :func:`html_table`, and the
  symbols as mathtext (:data:`SYMBOLS`, :func:`axis_label`, :func:`series_label`; :func:`plain_symbols`
  finds a symbol a figure writes in plain text);
- :mod:`.precision`: every coordinate of a figure rounded to a millionth of its axis before it is saved,
  so that the files are the same on every machine;
- :mod:`.backbone`: Figure 4a and θ against β (notebook 02);
- :mod:`.figure5`: Figure 5 (notebook 03);
- :mod:`.figure6`: Figure 6, the maximum error against k (notebook 04), Figure 6 with noise bands (notebook 06);
- :mod:`.forward`: the forward model's convergence and residual what-ifs (notebook 05);
- :mod:`.paper_model`: the x-force model's tip-slope sweep and its poses (notebook 05b);
- :mod:`.prbm`: the pseudo-rigid-body model of Figure 3, drawn from its data (notebook 05b);
- :mod:`.maps`: maps over the lengths and over the reachable positions (notebooks 05b, 06);
- :mod:`.robot`: the panels and the platform of a forward-model pose, Figure 2 as an equilibrium (notebook 05);
- :mod:`.morphing`, :mod:`.animation`: a tracked path, its still and its GIF, byte-identical (notebook 08);
- :mod:`.timing`: recorded timings against real-time budgets (notebook 07);
- :mod:`.kplot`: Eq 20's k against the bend (model, constant curvature, data) and the stiffness ratio (notebook 03);
- :mod:`.model_ik`: every IK on Table 1 side by side, and the model's geometry drawn by :mod:`.robot` (notebook 09);
- :mod:`.model_terms`: the held-out residuals beside the tracker's noise, and each term's effect (notebook 10).

May import: :mod:`flexpanel.data` (the figures folder), :mod:`flexpanel.prbm` (the model drawn),
:mod:`flexpanel.backbone` (the arcs drawn, the names of the estimates of k).
"""

from .style import SERIES_COLORS, SYMBOLS, axis_label, close, html_table, savefig, series_label, use_style

__all__ = ["use_style", "savefig", "close", "html_table", "SERIES_COLORS", "SYMBOLS", "axis_label", "series_label"]
