"""The technique of a torque-driven table contact: the activation profiles of the joints
that torque generators move instead of the recorded angles.

A technique file (TOML) holds one table per generator of each torque-driven joint,
times on the trial's clock (s)::

    [hip.extensor]
    initial = 0.3         # A_i (0..1)
    ramp_start_s = 0.02   # T_i
    final = 0.9           # A_u
    ramp_end_s = 0.12     # T_u

joined by the quintic of :mod:`handspring.actuators.activation`, and optionally the
flight's landing preparation (:class:`~handspring.models.flight.LandingPreparation`)::

    [flight]
    hip_deg = 162.0       # landing convention, 180 straight
    knee_deg = 143.0
    start = 0.5           # fractions of the ballistic flight time
    end = 0.9

Strength: the landing parameters' Table A3 rows (or a subject's own,
``--subject``), one limb each, doubled for both arms or legs
(``strength.multiplier``); hips and knees also get the landing parameters'
passive end stops. The wrist has no row in Table A3, so it stays angle-driven.

Angle conventions: Table A3's joint angles are the landing model's (180°
straight, extension increasing the angle). The vault trial's knee and shoulder
angles are measured the same way; its hip angle is measured on the other side
(360° minus the landing convention's), so the hip's generators see
360° - θ_hip and extend the hip by decreasing the trial's angle
(:class:`~handspring.models.vault.TorqueDrive` ``reversed_angle``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handspring.common.errors import InputError
from handspring.common.toml_input import read_toml
from handspring.models.flight import LandingPreparation
from handspring.models.landing_parameters import SIDES, LandingParameters
from handspring.models.vault import TorqueDrive

TECHNIQUE_JOINTS = ("shoulder", "hip", "knee")
REVERSED_JOINTS = ("shoulder", "hip")  # the trial's angle is 360° minus Table A3's
END_STOP_JOINTS = ("hip", "knee")  # the landing parameters' end stops (Anderson & Pandy 1999)
KEYS = ("initial", "ramp_start_s", "final", "ramp_end_s")
FLIGHT = "flight"
FLIGHT_KEYS = ("hip_deg", "knee_deg", "start", "end")
DEFAULT_LEVELS = (0.3, 0.3)  # (choice) extensor and flexor activation held through the contact


def check_joints(joints, source: str = "<command line>", field: str = "--joints") -> tuple[str, ...]:
    """The joints, validated: each one of :data:`TECHNIQUE_JOINTS`, none twice, at least one."""
    joints = tuple(joints)
    if not joints:
        raise InputError(source, field, f"name at least one joint of {', '.join(TECHNIQUE_JOINTS)}")
    for joint in joints:
        if joint not in TECHNIQUE_JOINTS:
            hint = " (Table A3 has no wrist torque generator)" if joint == "wrist" else ""
            raise InputError(source, field, f"unknown joint {joint!r}{hint}; choose from {', '.join(TECHNIQUE_JOINTS)}")
    if len(set(joints)) != len(joints):
        raise InputError(source, field, f"a joint is named twice: {', '.join(joints)}")
    return joints


def constant_technique(joints, t_start: float, levels=DEFAULT_LEVELS) -> dict[str, np.ndarray]:
    """{joint: (2, 4) activations}: extensor and flexor held at ``levels`` from ``t_start`` (s) on."""
    extensor, flexor = levels
    rows = np.array([[extensor, t_start, extensor, t_start + 0.1], [flexor, t_start, flexor, t_start + 0.1]])
    return {joint: rows.copy() for joint in check_joints(joints)}


def parse_technique(doc: dict, source: str) -> tuple[dict[str, np.ndarray], LandingPreparation | None]:
    """({joint: (2, 4) activations}, the flight's preparation or None) from a parsed technique
    document; each problem names its field."""
    doc = dict(doc)
    flight = doc.pop(FLIGHT, None)
    check_joints(list(doc), source, "(tables)")
    out = {}
    for joint, table in doc.items():
        if not isinstance(table, dict) or set(table) != set(SIDES):
            raise InputError(source, joint, "needs an extensor and a flexor table, nothing else")
        acts = np.zeros((len(SIDES), len(KEYS)))
        for k, side in enumerate(SIDES):
            entry, field = table[side], f"{joint}.{side}"
            if not isinstance(entry, dict) or set(entry) != set(KEYS):
                raise InputError(source, field, f"needs exactly the keys {', '.join(KEYS)}")
            for j, key in enumerate(KEYS):
                v = entry[key]
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    raise InputError(source, f"{field}.{key}", f"must be a number, got {v!r}")
                acts[k, j] = float(v)
            for key in ("initial", "final"):
                if not 0.0 <= entry[key] <= 1.0:
                    raise InputError(source, f"{field}.{key}", f"an activation lies in [0, 1], got {entry[key]}")
            if entry["ramp_end_s"] < entry["ramp_start_s"]:
                raise InputError(source, f"{field}.ramp_end_s", "ends before ramp_start_s")
        out[joint] = acts
    return out, None if flight is None else _parse_preparation(flight, source)


def _parse_preparation(table, source: str) -> LandingPreparation:
    if not isinstance(table, dict) or set(table) != set(FLIGHT_KEYS):
        raise InputError(source, FLIGHT, f"needs exactly the keys {', '.join(FLIGHT_KEYS)}")
    for key in FLIGHT_KEYS:
        if isinstance(table[key], bool) or not isinstance(table[key], (int, float)):
            raise InputError(source, f"{FLIGHT}.{key}", f"must be a number, got {table[key]!r}")
    if not 0.0 <= table["start"] < table["end"] <= 1.0:
        raise InputError(source, f"{FLIGHT}.end", "need 0 <= start < end <= 1 (fractions of the flight time)")
    return LandingPreparation(**{key: float(table[key]) for key in FLIGHT_KEYS})


def load_technique(path: str | Path) -> tuple[dict[str, np.ndarray], LandingPreparation | None]:
    """Read and validate a technique file."""
    return parse_technique(read_toml(path), str(path))


def technique_toml(technique: dict, preparation: LandingPreparation | None = None, comment: str = "") -> str:
    """The TOML text of a technique (and the flight's preparation) in the file format above."""
    lines = ["# handspring vault technique: A_i, T_i (s), A_u, T_u (s) per generator, times on the trial's clock"]
    lines += [f"# {line}" for line in comment.splitlines() if comment]
    for joint, acts in technique.items():
        for k, side in enumerate(SIDES):
            lines.append(f"\n[{joint}.{side}]")
            lines += [f"{key} = {float(acts[k, j])!r}" for j, key in enumerate(KEYS)]
    if preparation is not None:
        lines.append(f"\n[{FLIGHT}]")
        lines += [f"{key} = {float(getattr(preparation, key))!r}" for key in FLIGHT_KEYS]
    return "\n".join(lines) + "\n"


def torque_drives(technique: dict, strength: LandingParameters) -> dict[str, TorqueDrive]:
    """The :class:`TorqueDrive` of each joint of ``technique`` with ``strength``'s Table A3 rows
    and, for hip and knee, its passive end stops (``strength.joint_limits``: the vault tree
    coordinates of hip and knee are those stops' angles; the shoulder has none)."""
    return {joint: TorqueDrive(extensor=tuple(strength.torque_generator_row(joint, "extensor")),
                               flexor=tuple(strength.torque_generator_row(joint, "flexor")),
                               extensor_activation=tuple(map(float, acts[0])),
                               flexor_activation=tuple(map(float, acts[1])),
                               multiplier=float(strength.strength.multiplier),
                               reversed_angle=joint in REVERSED_JOINTS,
                               end_stop=getattr(strength.joint_limits, joint) if joint in END_STOP_JOINTS else None)
            for joint, acts in technique.items()}
