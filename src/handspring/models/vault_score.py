"""Score a simulated table contact against a vault trial (vault paper eq. 6, Table 3).

P1–P4 compare the take-off state, S1–S5 the contact phase
(:mod:`handspring.scoring` defines each component). Histories are compared
at the trial's samples where the trial measured them (its NaN marks an
unmeasured instant), the simulation linearly interpolated; after the
simulated take-off the simulation holds its take-off value.
"""

from __future__ import annotations

import numpy as np

from handspring.errors import InputError
from handspring.models.vault_output import fingertip_tangential
from handspring.scoring import (
    angle_difference_deg,
    mean_percent_difference,
    percent_difference,
    rms_difference_percent_of_max,
    vault_score,
)

COMPONENTS = ("P1", "P2", "P3", "P4", "S1", "S2", "S3", "S4", "S5")


def vault_components(result, trial) -> dict:
    """{P1..P4, S1..S5 (% or °), P, S, overall} of ``result`` (VaultResult) against ``trial``."""
    m = trial.measured
    need = ("contact_time", "takeoff_com_velocity", "takeoff_trunk_angle", "takeoff_trunk_angular_velocity",
            "max_depression", "max_fingertip_displacement")
    missing = [k for k in need if m is None or getattr(m, k) is None]
    if missing or not {"shoulder_displacement", "table_angle"} <= set(trial.measured_histories):
        raise InputError(trial.name, "measured", "the vault score needs the measured take-off state, contact time, "
                         "depressions, fingertip displacement and the shoulder-displacement and table-angle "
                         f"histories; missing: {', '.join(missing) or 'histories'}")
    tk = result.takeoff
    h, idx = result.histories, result.index
    c = {
        "P1": angle_difference_deg(tk["trunk_angle"], m.takeoff_trunk_angle, name="P1"),
        "P2": percent_difference(tk["trunk_angular_velocity"], m.takeoff_trunk_angular_velocity, name="P2"),
        "P3": percent_difference(tk["com_velocity"][0], m.takeoff_com_velocity[0], name="P3"),
        "P4": percent_difference(tk["com_velocity"][1], m.takeoff_com_velocity[1], name="P4"),
    }
    t = np.asarray(trial.time)
    for key, coord in (("S1", "shoulder_displacement"), ("S2", "table_angle")):
        sim = np.interp(t, h.t, h.q[:, idx.coord(coord)])
        c[key] = rms_difference_percent_of_max(sim, trial.measured_histories[coord], name=key)
    points = [idx.contacts.index(p) for p in ("fingertip", "knuckle", "palm_base")]
    depression = np.maximum(-h.gap[:, points], 0.0).max(axis=0)
    c["S3"] = mean_percent_difference(depression, m.max_depression, name="S3")
    c["S4"] = percent_difference(float(np.max(np.abs(fingertip_tangential(result)))), m.max_fingertip_displacement,
                                 name="S4")
    c["S5"] = percent_difference(result.contact_time, m.contact_time, name="S5")
    p, s, overall = vault_score([c[k] for k in COMPONENTS[:4]], [c[k] for k in COMPONENTS[4:]])
    return {**{k: float(v) for k, v in c.items()}, "P": p, "S": s, "overall": overall}
