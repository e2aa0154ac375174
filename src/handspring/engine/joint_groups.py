"""Planar joints solved as one three-coordinate joint in the articulated-body solve.

A planar joint compiles into three frames (:mod:`handspring.engine.model`):
two massless prismatic frames a, b = a + 1 and a revolute frame c = a + 2
that carries the body. Taken one coordinate at a time, the articulated-body
solve projects c's subtree across c, then b, then a, and a's parent receives
an articulated inertia that is zero (three independent twists leave no
direction in which the subtree resists the parent) and the joint forces as a
wrench. Taken as one joint with the twist matrix S = [s_a s_b s_c] (3 × 3,
invertible) that is exact and direct:

* pass in: the parent receives no inertia and the wrench w = S⁻ᵀ τ, with
  τ the applied generalised forces of the three coordinates;
* pass out: the subtree's spatial acceleration is a_c = I_c⁻¹ (w − p_c)
  (I_c, p_c its articulated inertia and bias), whatever the parent does, and
  the coordinates' accelerations follow from S q̈ = a_c − a_parent.

So the parent's side and the subtree's side do not wait for each other:
the vault's table and gymnast, which touch only through the contact forces,
are solved side by side instead of in one chain of dependent steps. While a
coordinate of the group is locked (stiction) the group is solved one
coordinate at a time (the parent then does feel the subtree).

Conditions for a group, checked at compile time: the three frames are
consecutive, joined in a chain, all free, a and b prismatic with
non-parallel axes and c revolute; a and b carry no mass, no welded frame, no
fused subtree and no point force, and each has one child.
"""

from __future__ import annotations

import numpy as np

from handspring.engine.model import (
    CONTACT_FRAME,
    CONTACT_SURFACE_FRAME,
    FRAME_AXIS_X,
    FRAME_AXIS_Y,
    FRAME_BODY,
    FRAME_BODY_INERTIA,
    FRAME_BODY_MASS,
    FRAME_FREE_INDEX,
    FRAME_GROUP,
    FRAME_JOINT,
    FRAME_PARENT,
    FUSED_ATTACH,
    JOINT_PRISMATIC,
    JOINT_REVOLUTE,
    PSPRING_FRAME_A,
    PSPRING_FRAME_B,
    fused_rows,
)


def _forced_frames(model) -> set[int]:
    """Frames on which a point force acts (contact points and surfaces, point springs)."""
    frames = set()
    for row in model.contact_i:
        frames.update((int(row[CONTACT_FRAME]), int(row[CONTACT_SURFACE_FRAME])))
    for row in model.point_spring_i:
        frames.update((int(row[PSPRING_FRAME_A]), int(row[PSPRING_FRAME_B])))
    return frames


def _is_group(model, a: int, children: list[list[int]], forced: set[int], attached: set[int], fused) -> bool:
    fi, ff = model.frame_i, model.frame_f
    if a + 2 >= model.n_frame:
        return False
    b, c = a + 1, a + 2
    if (fi[a, FRAME_JOINT], fi[b, FRAME_JOINT], fi[c, FRAME_JOINT]) != (JOINT_PRISMATIC, JOINT_PRISMATIC,
                                                                          JOINT_REVOLUTE):
        return False
    if fi[b, FRAME_PARENT] != a or fi[c, FRAME_PARENT] != b or children[a] != [b] or children[b] != [c]:
        return False
    frames = (a, b, c)
    if any(fi[k, FRAME_FREE_INDEX] < 0 or fi[k, FRAME_BODY] != k or fused[k] for k in frames):
        return False
    for k in (a, b):
        welded_in = any(fi[j, FRAME_BODY] == k and j != k for j in range(model.n_frame))
        if ff[k, FRAME_BODY_MASS] != 0.0 or ff[k, FRAME_BODY_INERTIA] != 0.0 or welded_in or k in forced \
                or k in attached:
            return False
    cross = ff[a, FRAME_AXIS_X] * ff[b, FRAME_AXIS_Y] - ff[a, FRAME_AXIS_Y] * ff[b, FRAME_AXIS_X]
    return abs(cross) > 1e-9


def mark_planar_groups(model, fused_frames=None):
    """The model with ``FRAME_GROUP`` set to a for the three frames of every planar-joint group
    rooted at frame a (module docstring), -1 elsewhere. ``fused_frames``: a boolean per frame,
    True for frames of fused subtrees (never grouped)."""
    n = model.n_frame
    fused = np.zeros(n, bool) if fused_frames is None else np.asarray(fused_frames, bool)
    children = [[] for _ in range(n)]
    for k in range(n):
        p = int(model.frame_i[k, FRAME_PARENT])
        if p >= 0:
            children[p].append(k)
    attached = {int(z[FUSED_ATTACH]) for z in fused_rows(model)}
    forced = _forced_frames(model)
    frame_i = model.frame_i.copy()
    frame_i[:, FRAME_GROUP] = -1
    a = 0
    while a < n:
        if _is_group(model, a, children, forced, attached, fused):
            frame_i[a : a + 3, FRAME_GROUP] = a
            a += 3
        else:
            a += 1
    return model._replace(frame_i=frame_i)
