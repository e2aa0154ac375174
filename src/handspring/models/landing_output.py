"""Named time histories of a landing simulation and their file formats.

Same conventions as :mod:`handspring.models.vault_output`: units in column
names, angles in degrees, CSV with ``#`` metadata lines or ``.npz``
(docs/output-format.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handspring.history_files import write_columns
from handspring.models.landing_gymnast import CONTACT_POINTS


def history_columns(result) -> dict[str, np.ndarray]:
    """All landing histories as named columns."""
    h, idx = result.histories, result.index
    cols = {"time_s": result.t, "vgrf_N": result.vgrf, "hgrf_N": result.hgrf}
    for name, angle in result.angles.items():
        cols[f"{name}_angle_deg"] = angle
    for joint, torque in result.joint_torque.items():
        cols[f"{joint}_torque_Nm"] = torque
    for joint, force in result.jrf.items():
        cols[f"{joint}_jrf_N"] = force
    for bone, moment in result.bending_moment.items():
        cols[f"{bone}_bending_moment_Nm"] = moment
    for i, name in enumerate(idx.contacts):
        if name in CONTACT_POINTS:
            cols[f"{name}_normal_force_N"] = h.fn[:, i]
            cols[f"{name}_tangential_force_N"] = h.ft[:, i]
    for k, name in enumerate(idx.coordinates):
        cols[f"q_{name}"] = h.q[:, k]
        cols[f"qd_{name}"] = h.qd[:, k]
    cols["com_x_m"], cols["com_y_m"] = h.com[:, 0], h.com[:, 1]
    cols["com_vx_m_s"], cols["com_vy_m_s"] = h.com[:, 2], h.com[:, 3]
    stick, segments = result.stick
    cols.update(stick)
    for i, name in enumerate(idx.contacts):
        cols[f"{name}_x_m"], cols[f"{name}_y_m"] = h.contact_xy[:, i, 0], h.contact_xy[:, i, 1]
    return cols


def _meta(result) -> dict:
    coordinates = {name: f"q_{name}" for name in result.index.coordinates}
    linear = [n for n in result.index.coordinates if n.endswith(("_x", "_y"))]  # slides (m); the rest rotate (rad)
    return {"kind": "landing", "model": result.model_number, "vault": result.vault, "data_origin": result.data_origin,
            "coordinates": coordinates, "coordinates_linear": linear,
            "jrf": "bone-on-bone at ankle, knee, hip" if result.model_number == 3 else "net joint reaction",
            "units": "SI; angles in degrees; q_/qd_ columns in the model's coordinates (m, rad)",
            "stick_segments": result.stick[1], "generated_by": "handspring simulate landing"}


def save_histories(result, path: str | Path, overwrite: bool = False) -> Path:
    """Write the histories as CSV (default) or NPZ (by suffix)."""
    return write_columns(path, history_columns(result), _meta(result), overwrite)
