"""What the tracker sees of the model's pose: the measurement's frame, the actuators' zeros and the tracked point.

The equilibrium model gives the platform's pose in the robot's own frame, at the panel
lengths it is given. A measured pose differs from it for reasons that are not the panels'
mechanics, each written down here as a term whose zero is today's model:

- **frame registration** (``frame_x``, ``frame_z`` in mm, ``frame_angle`` in rad): the
  tracker's frame is the robot's turned by ``frame_angle`` (counter-clockwise in the x-z
  plane) and moved by (``frame_x``, ``frame_z``). A point p of the robot is measured at
  R p + t, and the platform's tilt beta (from the z axis to B->A, clockwise) at
  beta - frame_angle.
- **actuator zero offsets** (``offset_a``, ``offset_b``, mm): each panel's length is the
  commanded one plus its actuator's offset (the zero of its scale). A common offset is
  not the base clamp: a clamp is a straight length at the rollers, which also moves the
  pose along x.
- **tracked-point offsets** (``marker_normal``, ``marker_along``, mm): the point the
  tracker reports as the midpoint M lies ``marker_normal`` along the platform's normal
  (the panels' end direction, (cos beta, -sin beta)) and ``marker_along`` along AB
  ((sin beta, cos beta)) from the midpoint of the clamps: markers mounted on the platform,
  not at the panels' ends.

None of them changes the elastica: they act on the model's inputs and outputs, so the
forward model's exact Jacobians carry over by the chain rule (:func:`observed`), and the
exact IK inverts them around the model's (:func:`model_target`). Their plausible ranges
are data (``data/geometry_ranges.csv``).

Internal API (for :mod:`.calibration`): :data:`TERM_PARAMETERS`, :class:`Terms`,
:func:`observed`, :func:`model_target`.
"""

from __future__ import annotations

from dataclasses import astuple, dataclass, fields

import numpy as np

from .._checks import real_scalar

__all__ = ["TERM_PARAMETERS", "Terms", "NO_TERMS", "observed", "model_target"]

#: The names of the terms, in the order of :func:`observed`'s term Jacobian.
TERM_PARAMETERS = ("frame_x", "frame_z", "frame_angle", "offset_a", "offset_b", "marker_normal", "marker_along")


@dataclass(frozen=True)
class Terms:
    """The measurement's terms around the equilibrium model (see the module); all zero: the model as it is.

    >>> Terms(frame_angle=0.01).as_dict()["frame_angle"], Terms().is_zero
    (0.01, True)
    """

    frame_x: float = 0.0
    frame_z: float = 0.0
    frame_angle: float = 0.0
    offset_a: float = 0.0
    offset_b: float = 0.0
    marker_normal: float = 0.0
    marker_along: float = 0.0

    def __post_init__(self):
        for field in fields(self):
            object.__setattr__(self, field.name, real_scalar(field.name, getattr(self, field.name)))

    def as_dict(self):
        return {field.name: getattr(self, field.name) for field in fields(self)}

    @property
    def is_zero(self):
        return not any(astuple(self))


#: The terms of the model as it is.
NO_TERMS = Terms()


def _rotation(angle):
    return np.cos(angle), np.sin(angle)


def observed(x_M, z_M, beta, terms, jacobian=None):
    """The pose the tracker sees of a model pose, and (with ``jacobian``) its derivatives.

    Parameters
    ----------
    x_M, z_M, beta : ndarray, shape (n,)
        The model's pose in the robot's frame (mm, mm, rad).
    terms : Terms
    jacobian : (ndarray, ndarray), optional
        The model's d(x_M, z_M, beta)/d(L_a, L_b), shape (n, 3, 2), and
        d(pose)/d(geometry), shape (n, 3, 4).

    Returns
    -------
    pose : ndarray, shape (n, 3)
        The observed (x_M, z_M, beta).
    derivatives : (ndarray, ndarray, ndarray) or None
        d(observed)/d(commanded lengths) (n, 3, 2), d(observed)/d(geometry) (n, 3, 4) and
        d(observed)/d(terms) (n, 3, 7), in the order of :data:`TERM_PARAMETERS`.

    >>> pose, _ = observed(np.array([300.0]), np.array([-105.0]), np.array([0.0]), Terms(marker_normal=2.0))
    >>> pose.round(6).tolist()
    [[302.0, -105.0, 0.0]]
    """
    c, s = _rotation(terms.frame_angle)
    h, u = terms.marker_normal, terms.marker_along
    cos_b, sin_b = np.cos(beta), np.sin(beta)
    x_m = x_M + h * cos_b + u * sin_b
    z_m = z_M - h * sin_b + u * cos_b
    pose = np.stack([c * x_m - s * z_m + terms.frame_x, s * x_m + c * z_m + terms.frame_z,
                     beta - terms.frame_angle], axis=-1)
    if jacobian is None:
        return pose, None
    d_lengths, d_geometry = jacobian
    a, b = -h * sin_b + u * cos_b, -h * cos_b - u * sin_b  # d(x_m, z_m)/d(beta)
    transform = np.zeros(beta.shape + (3, 3))
    transform[..., 0, 0], transform[..., 0, 1], transform[..., 0, 2] = c, -s, c * a - s * b
    transform[..., 1, 0], transform[..., 1, 1], transform[..., 1, 2] = s, c, s * a + c * b
    transform[..., 2, 2] = 1.0
    d_lengths = transform @ d_lengths
    d_terms = np.zeros(beta.shape + (3, len(TERM_PARAMETERS)))
    d_terms[..., 0, 0] = 1.0                                                        # frame_x
    d_terms[..., 1, 1] = 1.0                                                        # frame_z
    d_terms[..., 0, 2], d_terms[..., 1, 2] = -(pose[..., 1] - terms.frame_z), pose[..., 0] - terms.frame_x
    d_terms[..., 2, 2] = -1.0                                                       # frame_angle
    d_terms[..., :, 3], d_terms[..., :, 4] = d_lengths[..., :, 0], d_lengths[..., :, 1]  # the offsets add to L
    relative_c, relative_s = np.cos(beta - terms.frame_angle), np.sin(beta - terms.frame_angle)
    d_terms[..., 0, 5], d_terms[..., 1, 5] = relative_c, -relative_s                # marker_normal
    d_terms[..., 0, 6], d_terms[..., 1, 6] = relative_s, relative_c                 # marker_along
    return pose, (d_lengths, transform @ d_geometry, d_terms)


def model_target(x_M, z_M, beta, terms):
    """A measured pose taken back into the model's frame (the target of the exact IK), and its derivatives.

    Returns
    -------
    target : ndarray, shape (n, 3)
        The model pose whose observation (:func:`observed`) is the measured one.
    d_target : ndarray, shape (n, 3, 7)
        Its derivatives with respect to the terms (the offsets act on the lengths, not
        on the target: zero columns).

    >>> target, _ = model_target(np.array([302.0]), np.array([-105.0]), np.array([0.0]), Terms(marker_normal=2.0))
    >>> target.round(6).tolist()
    [[300.0, -105.0, 0.0]]
    """
    c, s = _rotation(terms.frame_angle)
    h, u = terms.marker_normal, terms.marker_along
    model_beta = beta + terms.frame_angle
    dx, dz = x_M - terms.frame_x, z_M - terms.frame_z
    x_m, z_m = c * dx + s * dz, -s * dx + c * dz
    cos_b, sin_b = np.cos(model_beta), np.sin(model_beta)
    target = np.stack([x_m - h * cos_b - u * sin_b, z_m + h * sin_b - u * cos_b, model_beta], axis=-1)
    d_target = np.zeros(np.shape(model_beta) + (3, len(TERM_PARAMETERS)))
    d_target[..., 0, 0], d_target[..., 1, 0] = -c, s                                # frame_x
    d_target[..., 0, 1], d_target[..., 1, 1] = -s, -c                               # frame_z
    d_target[..., 0, 2] = z_m + h * sin_b - u * cos_b                               # frame_angle
    d_target[..., 1, 2] = -x_m + h * cos_b + u * sin_b
    d_target[..., 2, 2] = 1.0
    d_target[..., 0, 5], d_target[..., 1, 5] = -cos_b, sin_b                        # marker_normal
    d_target[..., 0, 6], d_target[..., 1, 6] = -sin_b, -cos_b                       # marker_along
    return target, d_target
