"""Stick figures of a simulated gymnast: joint centres joined along the model tree.

Points: the origin of every skeleton body's frame (its joint nearer the
tree's root) and, for bodies with no skeleton child, an end point at twice
the CoM offset along the body (a schematic tip: fingertip, toe, head). Each
body is drawn from its nearest skeleton ancestor's origin to its own origin,
and leaves on to their end point. Positions are world coordinates (m); the
saved columns are ``stick_<point>_x_m`` / ``_y_m`` with the segments listed
in the file's metadata (``stick_segments``).
"""

from __future__ import annotations

import numpy as np

from handspring.engine.model import FRAME_COM_X, FRAME_COM_Y, FRAME_PARENT


def stick_columns(model, index, hist, skeleton) -> tuple[dict, list]:
    """({column: values}, [[point a, point b], ...]) for the bodies in ``skeleton``."""
    frame_of = {b: index.frames[b] for b in skeleton}
    body_of = {k: b for b, k in frame_of.items()}
    cols, segments = {}, []

    def add(name, xy):
        cols[f"stick_{name}_x_m"], cols[f"stick_{name}_y_m"] = xy[:, 0], xy[:, 1]

    children = set()
    for body, k in frame_of.items():
        add(body, hist.frame_xy[:, k])
        p = model.frame_i[k, FRAME_PARENT]
        while p >= 0 and p not in body_of:
            p = model.frame_i[p, FRAME_PARENT]
        if p >= 0:
            segments.append([body_of[p], body])
            children.add(body_of[p])
    for body, k in frame_of.items():
        if body in children:
            continue
        cx, cy = 2 * model.frame_f[k, FRAME_COM_X], 2 * model.frame_f[k, FRAME_COM_Y]
        ang = hist.frame_angle[:, k]
        end = hist.frame_xy[:, k] + np.stack([np.cos(ang) * cx - np.sin(ang) * cy,
                                              np.sin(ang) * cx + np.cos(ang) * cy], axis=1)
        add(f"{body}_end", end)
        segments.append([body, f"{body}_end"])
    return cols, segments


def points_at(cols: dict, name: str) -> np.ndarray:
    return np.stack([cols[f"stick_{name}_x_m"], cols[f"stick_{name}_y_m"]], axis=1)
