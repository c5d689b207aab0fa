"""Presentation only: the house style of the figures, drawings of the robot and of Figure 3, animations.

- :mod:`.style`: :func:`use_style`, :func:`savefig` (byte-identical files), :func:`html_table`;
- :mod:`.robot`: the panels and the platform of a forward-model pose;
- :mod:`.kplot`: Eq 20's k against the bend (model, constant curvature, data) and the stiffness ratio;
- :mod:`.prbm`: the pseudo-rigid-body model of Figure 3, drawn from its data;
- :mod:`.animation`: GIF files that are byte-identical from run to run.

May import: :mod:`flexpanel.data` (the figures folder), :mod:`flexpanel.prbm` (the model drawn),
:mod:`flexpanel.backbone` (the arcs drawn).
"""

from .style import SERIES_COLORS, close, html_table, savefig, use_style

__all__ = ["use_style", "savefig", "close", "html_table", "SERIES_COLORS"]
