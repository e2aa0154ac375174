"""Frames welded to their parent: one body in the articulated-body solve.

A coordinate prescribed as a constant (``DRIVER_CONSTANT``) fixes its frame to
its parent: the landing gymnast's mid-bone splits (the proximal half of the
shank and of the thigh, kept as frames so that the joint reactions give the
bending moments there) and the wobbling masses' fixed orientation. Such a
frame moves with its parent, so the articulated-body solve
(:mod:`handspring.engine.articulated`) can treat the two as one rigid body:
the welded frame's mass, CoM and inertia are merged into the body's, once, at
compile time (``FRAME_BODY_*`` columns), and the solve skips the welded
frame, adding only the point forces that act on it to the body's bias. The
spatial acceleration of a welded frame is its body's, so its children articulate
onto the body directly. Everything else (kinematics, the explicit equations,
joint reactions, outputs) still sees every frame with its own mass.

A chain of welds belongs to the first ancestor that is not welded; a frame
welded to the world has no body (-1): it cannot move, and the forces on it go
to the world. Frames of fused subtrees (:mod:`handspring.engine.fused`) are
left alone: the solve skips them, and their tables already hold their mass.
"""

from __future__ import annotations

import math

import numpy as np

from handspring.engine.model import (
    DRIVER_CONSTANT,
    DRIVER_TYPE,
    FRAME_ANGLE0,
    FRAME_AXIS_X,
    FRAME_AXIS_Y,
    FRAME_BODY,
    FRAME_BODY_COM_X,
    FRAME_BODY_COM_Y,
    FRAME_BODY_INERTIA,
    FRAME_BODY_MASS,
    FRAME_COM_X,
    FRAME_COM_Y,
    FRAME_DRIVER_VALUE,
    FRAME_INERTIA,
    FRAME_JOINT,
    FRAME_MASS,
    FRAME_OFFSET_X,
    FRAME_OFFSET_Y,
    FRAME_PARENT,
    JOINT_PRISMATIC,
)


def _rotate(angle: float, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


OWN_COLUMNS = [FRAME_MASS, FRAME_COM_X, FRAME_COM_Y, FRAME_INERTIA]
BODY_COLUMNS = [FRAME_BODY_MASS, FRAME_BODY_COM_X, FRAME_BODY_COM_Y, FRAME_BODY_INERTIA]


def _rigid_union(f, pose, members) -> tuple[float, float, float, float]:
    """Mass (kg), CoM x, y (m) and inertia about that CoM (kg·m²) of the frames ``members``
    as one body, each frame placed by its ``pose`` (angle, origin x, y) in the body's frame."""
    m = f[members, FRAME_MASS]
    c = np.array([_rotate(pose[k, 0], f[k, FRAME_COM_X], f[k, FRAME_COM_Y]) for k in members]) + pose[members, 1:]
    total = float(m.sum())
    com = m @ c / total if total > 0.0 else np.zeros(2)
    inertia = float(f[members, FRAME_INERTIA].sum() + m @ ((c - com) ** 2).sum(axis=1))
    return total, float(com[0]), float(com[1]), inertia


def merge_welded_frames(model, skip=None):
    """``model`` with its ``FRAME_BODY`` and ``FRAME_BODY_*`` columns set: every frame
    whose coordinate is a constant (and that is not in ``skip``, a boolean mask of frames
    to leave alone, e.g. those of fused subtrees) merged into the body it is welded to.

    The body's mass properties are those of the rigid union: total mass, CoM and
    inertia about that CoM (kg, m in the body's frame, kg·m²)."""
    nf = model.n_frame
    parent = model.frame_i[:, FRAME_PARENT]
    f = model.frame_f
    skip = np.zeros(nf, bool) if skip is None else np.asarray(skip, bool)
    body = np.arange(nf, dtype=np.int64)
    pose = np.zeros((nf, 3))  # each frame's angle (rad) and origin x, y (m) in its body's frame
    for k in range(nf):  # parents first
        p = parent[k]
        if skip[k] or model.driver_i[k, DRIVER_TYPE] != DRIVER_CONSTANT:
            continue
        body[k] = body[p] if p >= 0 else -1
        if body[k] < 0:
            continue
        q = f[k, FRAME_DRIVER_VALUE]
        ox, oy, angle = f[k, FRAME_OFFSET_X], f[k, FRAME_OFFSET_Y], f[k, FRAME_ANGLE0]
        if model.frame_i[k, FRAME_JOINT] == JOINT_PRISMATIC:
            ox += q * f[k, FRAME_AXIS_X]
            oy += q * f[k, FRAME_AXIS_Y]
        else:
            angle += q
        rx, ry = _rotate(pose[p, 0], ox, oy)
        pose[k] = (pose[p, 0] + angle, pose[p, 1] + rx, pose[p, 2] + ry)
    frame_i = model.frame_i.copy()
    frame_i[:, FRAME_BODY] = body
    frame_f = f.copy()
    frame_f[:, BODY_COLUMNS] = f[:, OWN_COLUMNS]  # a body without welds: its own entries, exactly
    welded = np.flatnonzero(body != np.arange(nf))
    frame_f[welded[:, None], BODY_COLUMNS] = 0.0
    for b in np.unique(body[welded][body[welded] >= 0]):
        frame_f[b, BODY_COLUMNS] = _rigid_union(f, pose, np.flatnonzero(body == b))
    return model._replace(frame_i=frame_i, frame_f=frame_f)
