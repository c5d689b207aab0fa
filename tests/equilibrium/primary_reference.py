"""A reference for the primary branch, independent of forward_kinematics' own continuation: fine steps.

The primary branch is the equilibrium connected to the pose of equal lengths by continuous
changes of the lengths. This module follows it with the public API only: from equal
elastic lengths (the shorter panel's), the longer panel grows in steps of at most
``step`` L_d (default 0.02, 25x finer than forward_kinematics' own steps), every pose of
a batch in lockstep, each step a warm start of the previous one (so with the model's
first-order predictor). With a platform width w != L_d the pose of equal lengths is first
continued in the width from w = L_d (the straight pose, exact) in steps of 0.01 L_d.
"""

import dataclasses

import numpy as np

from flexpanel import Geometry, forward_kinematics


def fine_continuation(L_a, L_b, *, L_d, geometry=None, step=0.02, width_step=0.01):
    """The primary branch at (L_a, L_b) (flat batch) by fine continuation; a ForwardResult.

    Raises AssertionError if a step does not converge (the reference must not fail where it is used).
    """
    geometry = Geometry() if geometry is None else geometry
    L_a, L_b = (np.ravel(np.asarray(v, dtype=float)) for v in np.broadcast_arrays(L_a, L_b))
    short = np.minimum(L_a, L_b)
    a_longer = L_a >= L_b
    width = geometry.platform_width
    result = forward_kinematics(short, short, L_d=L_d, geometry=dataclasses.replace(geometry, platform_width=None))
    assert result.converged.all(), result.message
    if width is not None and np.any(np.asarray(width) != L_d):
        n = int(np.ceil(np.max(np.abs(np.asarray(width) / L_d - 1)) / width_step))
        for t in np.linspace(0.0, 1.0, n + 1)[1:]:
            w = L_d + t * (np.asarray(width, dtype=float) - L_d)
            result = forward_kinematics(short, short, L_d=L_d, geometry=dataclasses.replace(geometry, platform_width=w),
                                        initial=result)
            assert result.converged.all(), result.message
    longer = np.maximum(L_a, L_b)
    n = max(int(np.ceil((longer - short).max() / (step * L_d))), 1)
    for t in np.linspace(0.0, 1.0, n + 1)[1:]:
        grown = short + t * (longer - short)
        result = forward_kinematics(np.where(a_longer, grown, short), np.where(a_longer, short, grown), L_d=L_d,
                                    geometry=geometry, initial=result)
        assert result.converged.all(), result.message
    return result
