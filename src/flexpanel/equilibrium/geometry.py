"""The robot's geometry beyond the paper's (Section 2, Figure 2): one value, validated once.

The paper's robot has its panels leave the rollers C and D horizontally, clamped there and to
the rigid platform AB, with |AB| = |CD| = L_d and two panels of equal stiffness. The
equilibrium model (:func:`flexpanel.forward_kinematics`) admits four more parameters, which
a calibration fits to measured poses (:func:`flexpanel.calibrate`); they travel together as
one :class:`Geometry`. L_d stays a keyword of its own wherever it is a model parameter.

Internal API (for the modules of :mod:`flexpanel.equilibrium`):

- :func:`as_geometry`: a function's ``geometry`` argument (None: the idealised robot) checked to be a Geometry;
- :func:`resolved_geometry`: :meth:`Geometry.resolved`, cached (a controller resolves the same one each call);
- :func:`check_scale`: the geometry against the scales a model in units of L_d is solved for;
- :func:`single_numbers`: the four values as floats, for the functions that take one geometry;
- :func:`model_inputs`: panel lengths, L_d and a geometry checked and flattened to the model's batch.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from .._checks import SCALE_RANGE, broadcast_shape, nonnegative_array, positive_array, within_scale

__all__ = ["Geometry", "GEOMETRY_PARAMETERS", "IDEALISED", "L_D_RANGE", "as_geometry", "resolved_geometry",
           "check_scale", "check_L_d", "single_numbers", "model_inputs", "ModelInputs"]

#: The names of the geometry parameters, in the order of ``ForwardResult.geometry_jacobian``'s last axis.
GEOMETRY_PARAMETERS = ("platform_width", "base_clamp", "platform_clamp", "stiffness_ratio")
#: The roller separations (mm) a model is solved for: with lengths within 1e3 L_d, the outputs in mm, the
#: moments per unit EI (1/mm) and the force per unit EI (1/mm^2, ~ 1 / L_d^2) stay finite and nonzero;
#: near the ends of the float range they overflow to inf or underflow to 0.
L_D_RANGE = (1e-100, 1e100)
#: The stiffness ratios a model is solved for (the equations scale panel B's load by 1 / kappa).
RATIO_RANGE = (1e-6, 1e6)


@dataclass(frozen=True, eq=False)
class Geometry:
    """The robot's geometry: platform width, clamps at both ends of the panels, stiffness ratio.

    The defaults are the paper's robot (the idealised geometry): a platform as wide as the
    rollers' separation, no clamps, panels of equal stiffness. Each value is a number or an
    array; arrays broadcast with the panel lengths in :func:`flexpanel.forward_kinematics`
    (the numerical IK and the calibration take single numbers).

    Attributes
    ----------
    platform_width : float, array_like or None
        w = |AB|, the distance between the panels' clamp points A and B on the platform,
        mm, > 0. None (the default) means L_d, the distance C-D between the rollers, of
        whichever model the geometry is used with (:meth:`resolved` puts the number in).
        The closure of Eq 10 reads A - B = w (sin beta, cos beta).
    base_clamp : float or array_like
        c_0, a straight rigid length of each panel at its rollers, along +X from C or D,
        mm, >= 0 (default 0).
    platform_clamp : float or array_like
        c_1, a straight rigid length of each panel at the platform, along its end tangent
        (angle -beta) and ending at A or B, mm, >= 0 (default 0). L_a and L_b are measured
        as the paper measures them, from the rollers to A and B, so each panel's elastic
        part has length l = L - c_0 - c_1 (> 0). Both panels carry the same clamps, so the
        clamps cancel in A - B and the pose is that of the elastic problem shifted by
        (c_0 + c_1 cos beta, -c_1 sin beta).
    stiffness_ratio : float or array_like
        kappa = EI_B / EI_A, > 0 (default 1; within [1e-6, 1e6]). Panel B's elastica
        (Eq 1) reads phi'' = -(p_x sin(phi) - p_z cos(phi)) / kappa with p per unit EI_A,
        and the platform's moment balance phi_A'(l_a) + kappa phi_B'(l_b) + (A - B) x p = 0
        (EI_A itself still cancels).

    Raises
    ------
    TypeError
        For a value that is not a real number or array (bool, str, None for a clamp ...).
    ValueError
        For a value that is not finite or out of its range, naming the parameter, the
        first offending index and its value.

    Examples
    --------
    >>> Geometry()
    Geometry(platform_width=None, base_clamp=0.0, platform_clamp=0.0, stiffness_ratio=1.0)
    >>> Geometry(platform_width=219.3, base_clamp=5.0).resolved(210.0) == Geometry(219.3, 5.0)
    True
    >>> Geometry().resolved(210.0).platform_width
    210.0
    >>> Geometry(base_clamp=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: base_clamp must be >= 0 (mm); got base_clamp = -1.0
    """

    platform_width: float | np.ndarray | None = None
    base_clamp: float | np.ndarray = 0.0
    platform_clamp: float | np.ndarray = 0.0
    stiffness_ratio: float | np.ndarray = 1.0

    def __post_init__(self):
        width = self.platform_width
        checked = {
            "platform_width": None if width is None else positive_array("platform_width", width, "mm"),
            "base_clamp": nonnegative_array("base_clamp", self.base_clamp, "mm"),
            "platform_clamp": nonnegative_array("platform_clamp", self.platform_clamp, "mm"),
            "stiffness_ratio": positive_array("stiffness_ratio", self.stiffness_ratio),
        }
        within_scale("stiffness_ratio", checked["stiffness_ratio"], 1.0, "1", low=RATIO_RANGE[0], high=RATIO_RANGE[1])
        for name, value in checked.items():
            if value is not None:
                if value.ndim == 0:
                    value = float(value)
                else:
                    value = value.copy()
                    value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_shape", broadcast_shape(**{name: value for name, value in checked.items()
                                                               if value is not None}))

    @property
    def shape(self):
        """The shape the four values broadcast to (``()`` for single numbers)."""
        return self._shape

    def values(self, L_d):
        """The four values in the order of :data:`GEOMETRY_PARAMETERS`, the platform width resolved to ``L_d``."""
        width = L_d if self.platform_width is None else self.platform_width
        return width, self.base_clamp, self.platform_clamp, self.stiffness_ratio

    def resolved(self, L_d):
        """This geometry with its platform width as a number (``L_d`` where it is None)."""
        return self if self.platform_width is not None else dataclasses.replace(self, platform_width=L_d)

    def as_dict(self):
        """The four values by name (for tables)."""
        return {name: getattr(self, name) for name in GEOMETRY_PARAMETERS}

    def __eq__(self, other):
        if not isinstance(other, Geometry):
            return NotImplemented
        return all(np.array_equal(getattr(self, name), getattr(other, name)) if getattr(self, name) is not None
                   else getattr(other, name) is None for name in GEOMETRY_PARAMETERS)

    def __hash__(self):
        return hash(tuple(value if value is None or isinstance(value, float) else (value.shape, value.tobytes())
                          for value in self.as_dict().values()))


#: The paper's robot: platform width L_d, no clamps, equal panels (the default of every model function).
IDEALISED = Geometry()


def as_geometry(geometry):
    """A ``geometry`` argument: a :class:`Geometry` as it is, None as :data:`IDEALISED`; TypeError otherwise."""
    if geometry is None:
        return IDEALISED
    if not isinstance(geometry, Geometry):
        raise TypeError(f"geometry must be a flexpanel.Geometry (e.g. Geometry(base_clamp=5.0)) or None; got "
                        f"{type(geometry).__name__}")
    return geometry


@lru_cache(maxsize=64)
def resolved_geometry(geometry, L_d):
    """:meth:`Geometry.resolved` of a geometry of single numbers, cached (a controller resolves the same one each call)."""
    return geometry.resolved(L_d)


def check_scale(geometry, L_d):
    """ValueError unless the platform width and the clamps are within the scales of a model in units of ``L_d``."""
    if geometry.platform_width is not None:
        within_scale("platform_width", geometry.platform_width, L_d, "L_d")
    for name in ("base_clamp", "platform_clamp"):
        within_scale(name, getattr(geometry, name), L_d, "L_d", low=0.0)


def single_numbers(geometry, L_d):
    """(platform_width, base_clamp, platform_clamp, stiffness_ratio) as floats; TypeError naming an array value."""
    values = as_geometry(geometry).values(L_d)
    if all(type(value) is float for value in values):
        return values
    for name, value in zip(GEOMETRY_PARAMETERS, values):
        if np.size(value) != 1:
            raise TypeError(f"{name} must be a single number; got an array of shape {np.shape(value)}")
    return tuple(float(np.reshape(value, -1)[0]) for value in values)


class ModelInputs(NamedTuple):
    """A batch of M poses in the model's units (:func:`model_inputs`; the layout of :mod:`.solver`)."""

    shape: tuple        #: the broadcast shape of the inputs (M = its size)
    L_d: np.ndarray     #: (M,) mm
    lam: np.ndarray     #: (M, 2) elastic lengths (L - c_0 - c_1) / L_d
    geo: np.ndarray     #: (M, 3) (w / L_d, 1, kappa)
    geometry: np.ndarray    #: (M, 4) (w, c_0, c_1, kappa), mm and the ratio


def check_L_d(L_d):
    """ValueError naming L_d unless every entry is within :data:`L_D_RANGE` (mm).

    >>> check_L_d(1e308)
    Traceback (most recent call last):
    ...
    ValueError: L_d = 1e+308 mm is outside [1e-100, 1e+100] mm, where the model's outputs (force per unit EI in 1/mm^2) are representable
    """
    if not np.all((np.asarray(L_d) >= L_D_RANGE[0]) & (np.asarray(L_d) <= L_D_RANGE[1])):
        bad = np.ravel(L_d)[~((np.ravel(L_d) >= L_D_RANGE[0]) & (np.ravel(L_d) <= L_D_RANGE[1]))][0]
        raise ValueError(f"L_d = {float(bad):g} mm is outside [{L_D_RANGE[0]:g}, {L_D_RANGE[1]:g}] mm, where the "
                         "model's outputs (force per unit EI in 1/mm^2) are representable")


def model_inputs(L_a, L_b, L_d, geometry, names=("L_a", "L_b")):
    """Panel lengths (clamps included) and L_d checked, the geometry checked against L_d; flattened to a batch.

    The lengths must be real, finite and positive, within the scales of a model in units
    of L_d (:data:`flexpanel._checks.SCALE_RANGE`), L_d within :data:`L_D_RANGE`, and longer than the clamps (each
    panel's elastic part L - c_0 - c_1 > 0); everything broadcasts together. A ValueError
    or TypeError names the failing input (``names`` for the two lengths). Single numbers
    take a short way through the same checks. Returns :class:`ModelInputs`.
    """
    if (isinstance(L_a, float) and isinstance(L_b, float) and isinstance(L_d, float) and geometry.shape == ()
            and L_D_RANGE[0] <= L_d <= L_D_RANGE[1]):
        L_a, L_b, L_d = float(L_a), float(L_b), float(L_d)
        width, base, tip, ratio = geometry.values(L_d)
        low, high = SCALE_RANGE[0] * L_d, SCALE_RANGE[1] * L_d
        elastic_a, elastic_b = L_a - (base + tip), L_b - (base + tip)
        if (low <= L_a <= high and low <= L_b <= high and low <= width <= high and base <= high and tip <= high
                and elastic_a > 0.0 and elastic_b > 0.0):
            return ModelInputs((), np.array([L_d]), np.array([[elastic_a / L_d, elastic_b / L_d]]),
                               np.array([[width / L_d, 1.0, ratio]]), np.array([[width, base, tip, ratio]]))
    L_a, L_b = positive_array(names[0], L_a, "mm"), positive_array(names[1], L_b, "mm")
    L_d = positive_array("L_d", L_d, "mm")
    check_L_d(L_d)
    width, base, tip, ratio = (np.asarray(value, dtype=float) for value in geometry.values(L_d))
    for name, value in zip(names, (L_a, L_b)):
        within_scale(name, value, L_d, "L_d")
    check_scale(geometry, L_d)
    clamps = base + tip
    if np.any(clamps):
        _check_elastic_parts(dict(zip(names, (L_a, L_b))), clamps)
    shape = broadcast_shape(**{names[0]: L_a, names[1]: L_b}, L_d=L_d, platform_width=width, base_clamp=base,
                            platform_clamp=tip, stiffness_ratio=ratio)
    size = math.prod(shape)
    L_d = np.broadcast_to(L_d, shape).reshape(size)
    batch = np.empty((size, 4))
    for column, value in enumerate((width, base, tip, ratio)):
        batch[:, column] = np.broadcast_to(value, shape).reshape(size)
    lam = np.empty((size, 2))
    lam[:, 0] = np.broadcast_to(L_a, shape).reshape(size)
    lam[:, 1] = np.broadcast_to(L_b, shape).reshape(size)
    if np.any(clamps):
        lam -= (batch[:, 1] + batch[:, 2])[:, None]
    lam /= L_d[:, None]
    geo = np.empty((size, 3))
    geo[:, 0] = batch[:, 0] / L_d
    geo[:, 1] = 1.0
    geo[:, 2] = batch[:, 3]
    return ModelInputs(shape, L_d, lam, geo, batch)


def _check_elastic_parts(lengths, clamps):
    """Refuse panel lengths that leave no elastic part: L - base_clamp - platform_clamp must be > 0."""
    for name, length in lengths.items():
        bad = ~(length - clamps > 0)
        if bad.any():
            first = tuple(np.argwhere(bad)[0]) if bad.ndim else ()
            L = np.broadcast_to(length, bad.shape)[first]
            c = np.broadcast_to(clamps, bad.shape)[first]
            raise ValueError(
                f"{name} must be longer than base_clamp + platform_clamp (the elastic part, {name} - base_clamp - "
                f"platform_clamp, must have a positive length), got {name} = {float(L)!r} with "
                f"base_clamp + platform_clamp = {float(c)!r}"
            )
