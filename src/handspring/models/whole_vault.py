"""One simulation of a whole vault: table contact, post-flight, landing on the mat.

The contact is the vault model (:mod:`handspring.models.vault`), the flight the
same gymnast free in the air (:mod:`handspring.models.flight`), the landing
one of the three landing models (:mod:`handspring.models.landing`). Both
gymnasts come from one subject (:mod:`handspring.subject.subject_file`), so
mass and inertia agree.

The switch to the landing model at mat touchdown (``landing_touchdown``):

* posture: the landing links take the world directions of the vault
  gymnast's: trunk + head along mid-hip → vertex, thigh hip → knee, shank
  knee → ankle, upper arm and forearm along the straight arm; the vault
  model's feet are pointed and its hands part of the arm, so the ankle, MP
  and elbow take Table A7's forward-vault touchdown angles (choice);
* joint rates: the flight's (zero when its joints are locked or at rest after their smooth
  steps): hip, knee and shoulder rates from the rates of those directions (central
  differences), the ankle's zero;
* CoM velocity: the flight's;
* angular momentum about the CoM: the flight's, by the trunk's angular
  velocity (a linear solve);
* the lowest foot point touches the mat (the landing model's touchdown); its
  CoM then lies ``landing_com_offset_m`` above the flight's (the two feet
  differ: about 1-2 cm).

The kinetic energy is not conserved by the remapping (the two models'
segments differ: wobbling masses, the two-part foot); the change is
reported (``landing_energy_change_J``).
"""

from __future__ import annotations

import math
import time
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from handspring.common.errors import SimulationError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import FR_COS, FR_OMEGA, FR_SIN, FR_X, FR_Y, make_data
from handspring.engine.kinematics import group_momentum, point_velocity, point_world
from handspring.engine.model import FRAME_COM_X, FRAME_COM_Y, FRAME_INERTIA, FRAME_MASS
from handspring.integrate.simulate import SimulationOptions
from handspring.models.flight import (
    TABLE_ABOVE_MAT,
    FlightResult,
    FlightTorques,
    LandingPreparation,
    RecordedFlight,
    simulate_flight,
)
from handspring.models.landing import landing_kinematics, setup_landing, simulate_landing, touchdown_state
from handspring.models.landing_parameters import LandingParameters
from handspring.models.vault import simulate_vault

LANDING_VAULT = "forward"  # a handspring front vault lands facing the direction of travel


@dataclass
class WholeVaultResult:
    contact: object  # VaultResult
    flight: FlightResult
    landing: object  # LandingResult
    landing_energy_change_J: float
    landing_com_offset_m: float  # the landing model's CoM height at touchdown minus the flight's
    wall_time_s: float
    subject: str = ""  # the subject's name and data origin (both models' segments)
    comparison: dict | None = None  # simulated against the trial's measured flight and landing, if it has them

    def summary(self) -> dict:
        contact = self.contact.summary()
        keep = ("takeoff", "touchdown_time", "contact_time", "phases", "bounces")
        out = {"contact": {k: contact[k] for k in keep if k in contact}, "flight": self.flight.summary(),
               "landing": {k: v for k, v in self.landing.summary().items() if k != "switches"},
               "landing_energy_change_J": self.landing_energy_change_J,
               "landing_com_offset_m": self.landing_com_offset_m, "wall_time_s": self.wall_time_s,
               "data_origin": contact.get("data_origin"), "subject": self.subject}
        if self.comparison is not None:
            out["comparison"] = self.comparison
        return out


def _direction_deg(a, b) -> float:
    return math.degrees(math.atan2(b[1] - a[1], b[0] - a[0]))


def _wrap(angle_deg: float, low: float = -180.0) -> float:
    return (angle_deg - low) % 360.0 + low


def posture_at(setup, t: float, y) -> dict[str, float]:
    """World directions (deg) of the vault gymnast's trunk, thigh, shank and arm in the flight
    model ``setup`` at (t, y)."""
    data = make_data(setup.model)
    forward_kinematics(setup.model, data, t, y)

    def origin(body):
        f = data.frame[setup.index.frames[body]]
        return np.array([f[FR_X], f[FR_Y]])

    def along(body, distance):
        f = data.frame[setup.index.frames[body]]
        return origin(body) + distance * np.array([f[FR_COS], f[FR_SIN]])

    geo = setup.geometry
    seg = geo["segments"]
    hip, knee = origin("thighs"), origin("shanks")
    ankle = along("shanks", seg["shanks"].length)
    # upper-trunk frame: origin at the shoulder level on the trunk line, x towards the hips
    vertex = along("upper_trunk", -geo["shoulder_from_vertex"])
    wrist, shoulder = origin("arms"), along("arms", seg["arms"].length)
    return {"trunk": _direction_deg(hip, vertex), "thigh": _direction_deg(hip, knee),
            "shank": _direction_deg(knee, ankle), "arm": _direction_deg(shoulder, wrist)}


def flight_posture(flight: FlightResult) -> dict[str, float]:
    """World directions (deg) of the vault gymnast's trunk, thigh, shank and arm at mat touchdown."""
    return posture_at(flight.setup, flight.touchdown_time, flight.touchdown_state)


def flight_posture_rates(flight: FlightResult, step_s: float = 1e-6) -> dict[str, float]:
    """Rates (deg/s) of :func:`flight_posture`'s directions at mat touchdown: central differences
    over ± ``step_s`` (s), the free coordinates moved by their rates, the prescribed ones by
    their time functions (error ~ step² × the third derivative: below 1e-6 deg/s)."""
    s, y = flight.setup, flight.touchdown_state
    n = s.model.n_free

    def shifted(dt):
        z = y.copy()
        z[:n] += dt * y[n:2 * n]
        return posture_at(s, flight.touchdown_time + dt, z)

    ahead, behind = shifted(step_s), shifted(-step_s)
    return {k: _wrap(ahead[k] - behind[k]) / (2.0 * step_s) for k in ahead}


def landing_touchdown(flight: FlightResult, params: LandingParameters, model: int = 3, activations=None,
                      **setup_options):
    """The landing setup whose touchdown state (``y0``, ``mode0``, and ``params``' forward-vault
    initial conditions) continues ``flight``: the mapping of the module docstring.
    ``setup_options``: :func:`~handspring.models.landing.setup_landing`'s ``friction``,
    ``geometry``, ``wobble_rotation``."""
    phi, rate = flight_posture(flight), flight_posture_rates(flight)
    a7 = params.initial(LANDING_VAULT)
    s = flight.setup
    data = make_data(s.model)
    forward_kinematics(s.model, data, flight.touchdown_time, flight.touchdown_state)
    _, _, vx, vy, _, h = group_momentum(s.model, data, s.frames)
    ic = a7.model_copy(update={
        "trunk_deg": _wrap(phi["trunk"] - 90.0), "hip_deg": _wrap(phi["trunk"] - phi["thigh"], 0.0),
        "knee_deg": _wrap(180.0 + phi["shank"] - phi["thigh"], 0.0), "shoulder_deg": _wrap(phi["arm"] - phi["trunk"] + 180.0),
        "horizontal_velocity": vx, "vertical_velocity": -vy,
        "shoulder_deg_s": rate["arm"] - rate["trunk"], "hip_deg_s": rate["trunk"] - rate["thigh"],
        "knee_deg_s": rate["shank"] - rate["thigh"], "ankle_deg_s": 0.0, "trunk_deg_s": 0.0})
    setup = setup_landing(_with_initial(params, ic), LANDING_VAULT, model, activations, **setup_options)

    def momentum(trunk_deg_s):
        p = _with_initial(params, ic.model_copy(update={"trunk_deg_s": trunk_deg_s}))
        y, mode = touchdown_state(setup.model, setup.index, setup.gymnast_frames, p, LANDING_VAULT)
        d = make_data(setup.model)
        landing_kinematics(setup.model, d, y)
        return group_momentum(setup.model, d, setup.gymnast_frames)[5], y, mode

    h0, _, _ = momentum(0.0)
    h1, _, _ = momentum(100.0)
    trunk_rate = 100.0 * (h - h0) / (h1 - h0)
    _, y0, mode0 = momentum(trunk_rate)
    setup.y0, setup.mode0 = y0, mode0
    setup.params = _with_initial(params, ic.model_copy(update={"trunk_deg_s": trunk_rate}))
    return setup


def _with_initial(params: LandingParameters, ic) -> LandingParameters:
    conditions = params.initial_conditions.model_copy(update={LANDING_VAULT: ic})
    return params.model_copy(update={"initial_conditions": conditions})


def kinetic_energy(model, data, frames) -> float:
    """Kinetic energy (J) of the bodies in ``frames`` (after forward kinematics): ½ m v_com² + ½ I ω²."""
    energy = 0.0
    for k in frames:
        row = model.frame_f[k]
        _, _, rx, ry = point_world(data, k, row[FRAME_COM_X], row[FRAME_COM_Y])
        ux, uy = point_velocity(data, k, rx, ry)
        energy += 0.5 * row[FRAME_MASS] * (ux * ux + uy * uy) + 0.5 * row[FRAME_INERTIA] * data.frame[k, FR_OMEGA] ** 2
    return float(energy)


def _com_height(model, frames, t, y) -> float:
    data = make_data(model)
    forward_kinematics(model, data, t, y)
    return float(group_momentum(model, data, frames)[1])


def _energy(model, frames, t, y) -> float:
    data = make_data(model)
    forward_kinematics(model, data, t, y)
    return kinetic_energy(model, data, frames)


def land_on_the_mat(setup, landing_model: int, outputs: str = "loads"):
    """The whole vault's landing stage: ``landing_model``'s forward landing from ``setup``'s
    touchdown state, with the landing's default options (as ``simulate landing``)."""
    return simulate_landing(setup.params, LANDING_VAULT, landing_model, setup=setup, outputs=outputs)


@contextmanager
def _phase(name: str):
    """Name the phase in a simulation error: the landing's clock restarts at 0 at mat touchdown."""
    try:
        yield
    except SimulationError as exc:
        raise SimulationError(exc.time, f"{exc.reason} (in the {name}"
                              + (", its clock starting at the mat touchdown)" if name == "landing" else ")")) from None


def simulate_whole_vault(trial, vault_params, landing_params: LandingParameters, landing_model: int = 3,
                         activations=None, contact_options: SimulationOptions | None = None,
                         outputs: str = "loads",
                         preparation: LandingPreparation | RecordedFlight | None = LandingPreparation(),
                         contact_setup=None, torques: FlightTorques | None = None,
                         landing_setup_options: dict | None = None) -> WholeVaultResult:
    """Table contact of ``trial``, post-flight and ``landing_model``'s first 100 ms on the mat.

    In the air the angle-driven joints follow ``preparation`` (hips and knees moved by a
    :class:`LandingPreparation`, the trial's own angles by :class:`RecordedFlight`, None keeps
    them locked); ``torques`` keeps torque-driven contact joints driven in the air.
    ``contact_setup``: a compiled contact model to use (e.g. torque-driven joints,
    :func:`handspring.models.vault.setup_vault`) instead of the angle-driven one;
    ``landing_setup_options``: :func:`landing_touchdown`'s."""
    start = time.perf_counter()
    with _phase("table contact"):
        contact = simulate_vault(trial, vault_params, contact_options, setup=contact_setup)
    with _phase("flight"):
        flight = simulate_flight(contact, vault_params, preparation=preparation, torques=torques)
    with _phase("landing"):
        setup = landing_touchdown(flight, landing_params, landing_model, activations, **(landing_setup_options or {}))
        landing = land_on_the_mat(setup, landing_model, outputs)
    fs = flight.setup
    change = (_energy(setup.model, setup.gymnast_frames, 0.0, setup.y0)
              - _energy(fs.model, fs.frames, flight.touchdown_time, flight.touchdown_state))
    offset = _com_height(setup.model, setup.gymnast_frames, 0.0, setup.y0) - (
        _com_height(fs.model, fs.frames, flight.touchdown_time, flight.touchdown_state) + TABLE_ABOVE_MAT)
    return WholeVaultResult(contact, flight, landing, change, offset, time.perf_counter() - start)
