"""The lumped linear muscle of the landing's Model Three.

A linear contractile actuator in series with a linear elastic component
(stiffness k, N/m) acting about a joint with a constant moment arm d (m).
With a constant arm, a change δ of joint angle changes the muscle–tendon
length by d·δ, so the muscle behaves about its joint as a rotational series
elastic actuator of stiffness k·d² (N·m/rad) whose contractile element
delivers the generator's torque: its force is F = T/d (N). The engine
therefore simulates it as :data:`handspring.engine.model.ACTUATOR_SERIES_ELASTIC`;
what differs from Model Two is the stiffness and the force the muscle adds to
the joint's bone-on-bone load, computed here.

**(choice)** line of action: every lumped muscle runs parallel to the long
axis of the segment on the trunk side of its joint (shank for the ankle,
thigh for the knee, trunk for the hip), so on that segment it pulls along
its axis towards the joint (docs/models/landing.md).
"""

from __future__ import annotations

import numpy as np


def rotational_stiffness(linear_stiffness: float, moment_arm: float) -> float:
    """Equivalent rotational SEC stiffness k·d² (N·m/rad) of a linear SEC k (N/m) at arm d (m)."""
    if linear_stiffness <= 0 or moment_arm <= 0:
        raise ValueError("linear stiffness and moment arm must be positive")
    return linear_stiffness * moment_arm * moment_arm


def muscle_force(torque, moment_arm: float):
    """Muscle tension (N) producing joint torque ``torque`` (N·m) at arm d (m)."""
    return np.asarray(torque) / moment_arm


def bone_on_bone(reaction_xy, tension, axis_xy):
    """Bone-on-bone force (N, world x, y) at a joint.

    ``reaction_xy`` (…, 2): the net force the joint transmits onto the
    segment on the trunk side (from inverse dynamics); ``tension`` (…,) the
    summed tension of the muscles crossing the joint (N); ``axis_xy`` (…, 2)
    the unit vector along that segment pointing away from the joint. The
    muscles pull the segment towards the joint with ``-tension·axis``; the
    bones carry the rest of the transmitted force: reaction + tension·axis.
    """
    return np.asarray(reaction_xy) + np.asarray(tension)[..., None] * np.asarray(axis_xy)
