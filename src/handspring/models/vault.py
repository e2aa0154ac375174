"""Vault table contact (Jackson, Hiley & Yeadon): build, initialise, simulate.

A simulation starts at the trial's initial time, just before the hands touch
the table, and ends at take-off, the final loss of contact: the last of the
three hand points leaves the surface and none returns before all three are
``SimulationOptions.takeoff_clearance`` (10 mm) clear of it; a flight that
ends on the table again is a bounce (``VaultResult.bounces``). The four
recorded joint angles drive the model; the hand's planar motion, the
knuckle, the shoulder spring and the table are free.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from handspring.apparatus.vault_table import TABLE_COORDINATE, add_vault_table
from handspring.common.errors import InputError, SimulationError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import CT_GAP, FR_ANGLE, FR_OMEGA, make_data
from handspring.engine.kinematics import group_momentum
from handspring.engine.model import (
    FRICTION_STATE_FLIGHT,
    FRICTION_STATE_SLIDE,
    FRICTION_STATE_STICK,
    FRICTION_STATE_VISCOUS,
)
from handspring.engine.ppoly import ppoly_eval3
from handspring.integrate.simulate import Histories, SimulationOptions, evaluate, run
from handspring.models.end_stops import both_legs_end_stop
from handspring.models.stick_figure import stick_columns
from handspring.models.vault_gymnast import (
    CONTACT_POINTS,
    GYMNAST_BODIES,
    JOINT_OFFSETS,
    add_gymnast,
    prescribe_dependent,
)
from handspring.models.vault_parameters import VaultParameters
from handspring.spec import (
    ModelSpec,
    PseudoCoulombFriction,
    TimeFunction,
    TorqueActuator,
    TwoStateFriction,
    compile_model,
)

FRICTION_NAME = "hand_friction"
DRIVEN_JOINTS = ("wrist", "shoulder", "hip", "knee")


def wrap_angle(angle: float) -> float:
    """Angle (rad) wrapped to (-π, π]."""
    return math.pi - (math.pi - angle) % (2.0 * math.pi)


@dataclass
class VaultSetup:
    """A compiled vault model for one trial and parameter set."""

    model: object
    index: object
    params: VaultParameters
    trial: object
    gymnast_frames: np.ndarray
    y0: np.ndarray
    mode0: np.ndarray


DEFAULT_SMOOTHING_DEG = 0.3  # joint-angle noise SD assumed by the quintic smoothing spline


@dataclass(frozen=True)
class TorqueDrive:
    """Drive one joint by torque generators instead of the recorded angle.

    ``extensor``/``flexor``: rows (10 values, or 11 with the angle form) of
    :func:`handspring.actuators.torque_generator.parameter_row` (the joint
    angle in the trial convention, degrees; positive ω extending);
    activations (A_i, T_i, A_u, T_u) with times on the trial's clock (s);
    ``multiplier`` 2 when a row describes one limb of a bilateral segment;
    ``reversed_angle``: the rows' joint angle is 360° minus the trial's (the
    vault's shoulder and hip against Table A3's; extension then decreases the trial's angle);
    ``end_stop``: one leg's passive end-stop coefficients (k1..k4, lower, upper; a
    :class:`~handspring.models.landing_parameters.JointLimit`) in the joint's vault tree
    coordinate (rad), doubled for both legs, or None (no end stop).
    """

    extensor: tuple
    flexor: tuple
    extensor_activation: tuple
    flexor_activation: tuple
    multiplier: float = 1.0
    reversed_angle: bool = False
    end_stop: object | None = None


@dataclass(frozen=True)
class SkinCompliance:
    """Tangential skin shear between contact patch and palm (truth model only)."""

    stiffness: float = 1.0e5  # N/m
    damping: float = 150.0  # N·s/m
    patch_mass: float = 0.05  # kg


def build_spec(trial, params: VaultParameters, noise_sd=None, skin: SkinCompliance | None = None,
               torque_driven: dict | None = None) -> ModelSpec:
    """ModelSpec of the table, the gymnast and the hand friction for ``trial``.

    ``noise_sd`` (rad) smooths the joint angles (None interpolates them).
    ``torque_driven`` maps any of wrist, shoulder, hip, knee to a
    :class:`TorqueDrive`: that joint becomes free, moved by its torque
    generators; the others follow the trial. Trunk flexion and the GH
    displacement then follow the *recorded* hip and shoulder angles.
    """
    torque_driven = torque_driven or {}
    unknown = set(torque_driven) - set(DRIVEN_JOINTS)
    if unknown:
        raise InputError("<python>", "torque_driven", f"unknown joints {sorted(unknown)}; choose from {DRIVEN_JOINTS}")
    spec = ModelSpec(gravity=(0.0, -9.81), source=f"vault model ({params.friction})")
    if trial.table.pivot is not None:
        params = params.model_copy(update={"table": params.table.model_copy(update={"pivot": tuple(trial.table.pivot)})})
    body, origin = add_vault_table(spec, params.table)
    add_gymnast(spec, params.gymnast, body, origin, params.contact, params.knuckle, params.shoulder, skin)
    recorded = {}
    for joint, (b, c) in trial.joint_splines(noise_sd).items():
        c = np.array(c, copy=True)
        c[:, 0] += JOINT_OFFSETS[joint]
        if joint in torque_driven:
            recorded[joint] = (np.asarray(trial.time), np.array([ppoly_eval3(b, c, float(t))[0] for t in trial.time]))
            spec.add(*torque_elements(joint, torque_driven[joint]))
        else:
            spec.prescribe(joint, TimeFunction(b, c))
    prescribe_dependent(spec, params.gymnast, recorded)
    if params.friction == "two-state":
        f = params.two_state
        spec.add(TwoStateFriction(FRICTION_NAME, CONTACT_POINTS, lock="hand_x", mu_s=f.mu_s, mu_k=f.mu_k, v0=f.v0))
    else:
        f = params.pseudo_coulomb
        spec.add(PseudoCoulombFriction(FRICTION_NAME, CONTACT_POINTS, reference="knuckle", mu=f.mu, b=f.b, v_lim=f.v_lim,
                                        viscous_cap=f.viscous_cap))
    return spec


def torque_elements(joint: str, drive: TorqueDrive) -> list:
    """The spec elements of ``drive`` on the vault tree coordinate ``joint``: its
    :class:`TorqueActuator` and, if it has one, its end stop (both legs)."""
    elements = [torque_actuator(joint, drive)]
    if drive.end_stop is not None:
        elements.append(both_legs_end_stop(joint, drive.end_stop))
    return elements


def torque_actuator(joint: str, drive: TorqueDrive) -> TorqueActuator:
    """The :class:`TorqueActuator` of ``drive`` on the vault tree coordinate ``joint``."""
    # trial angle (deg) = degrees(q) - degrees(offset); reversed: 360° minus it
    trial_offset = -math.degrees(JOINT_OFFSETS[joint])
    offset, sign = (360.0 - trial_offset, -1.0) if drive.reversed_angle else (trial_offset, 1.0)
    return TorqueActuator(f"{joint}_torque", joint, tuple(drive.extensor), tuple(drive.flexor),
                          tuple(drive.extensor_activation), tuple(drive.flexor_activation),
                          angle_offset_deg=offset, sign=sign, multiplier=drive.multiplier)


def setup_vault(trial, params: VaultParameters, smoothing_deg: float | None = DEFAULT_SMOOTHING_DEG,
                skin: SkinCompliance | None = None, torque_driven: dict | None = None) -> VaultSetup:
    """Compile the model for ``trial`` and map the trial's initial conditions
    (CoM position and velocity, trunk angle and angular velocity) to the state.

    ``smoothing_deg``: joint-angle noise SD (degrees) for the quintic
    smoothing splines; None interpolates the samples exactly.
    """
    noise_sd = None if smoothing_deg is None else math.radians(smoothing_deg)
    model, index = compile_model(build_spec(trial, params, noise_sd, skin, torque_driven))
    frames = np.array([index.frames[b] for b in GYMNAST_BODIES], np.int64)
    splines = trial.joint_splines(noise_sd)
    joints0 = {}
    for joint in torque_driven or {}:
        q, qd, _ = ppoly_eval3(*splines[joint], trial.initial.time)
        joints0[joint] = (q + JOINT_OFFSETS[joint], qd)
    y0 = initial_state(model, index, frames, trial, joints0)
    mode0 = np.zeros(model.n_contact + 2 * model.n_friction, np.int64)
    mode0[model.n_contact + model.n_friction :] = 1
    return VaultSetup(model, index, params, trial, frames, y0, mode0)


def kinematics_at(model, data, t, y):
    """Positions, velocities and Jacobians of every frame, and the contact kinematics, at (t, y)."""
    if forward_kinematics(model, data, t, y) != 0:
        raise InputError("trial", "initial.time", f"{t} s is outside the joint-angle data")


def initial_state(model, index, frames, trial, joints0: dict | None = None) -> np.ndarray:
    """State y0 that reproduces the trial's initial CoM and trunk motion.

    Table, knuckle and shoulder spring start at rest at their rest values;
    torque-driven joints start at ``joints0[joint] = (q, q̇)`` (the recorded
    values); the hand's position, orientation and their rates are solved for
    (:func:`solve_trunk_angle`, :func:`solve_com`).
    """
    ini = trial.initial
    n = model.n_free
    col = {name: index.free_column(name) for name in index.free}
    data = make_data(model)
    y = np.zeros(2 * n)
    for joint, (q, qd) in (joints0 or {}).items():
        y[col[joint]] = q
        y[n + col[joint]] = qd
    solve_trunk_angle(model, index, data, ini.time, y, ini.trunk_angle, ini.trunk_angular_velocity)
    solve_com(model, index, frames, data, ini.time, y, ini.com_position, ini.com_velocity)
    kinematics_at(model, data, ini.time, y)
    gaps = data.contact[:, CT_GAP]
    if np.any(gaps <= 0):
        bad = index.contacts[int(np.argmin(gaps))]
        raise InputError(f"trial {trial.name}", "initial", f"the {bad} is already on or in the table surface "
                         f"(gap {gaps.min() * 1000:.2f} mm); start the trial just before contact")
    return y


def pose_state(model, index, frames, t: float, trunk_angle: float, com_position,
               shoulder_displacement: float = 0.0) -> np.ndarray:
    """Position-level state at time ``t`` (s): the prescribed joints at their
    driven values, table and knuckle at rest (0), the shoulder spring at
    ``shoulder_displacement`` (m, default its rest length), the hand turned so
    that the trunk's headward axis is at ``trunk_angle`` (rad, θ_OR) and moved
    so that the gymnast's CoM is at ``com_position`` (m, world). Every rate is
    0. The position part of :func:`initial_state`; the recorded vault pose
    (:mod:`handspring.trials.recorded_pose`)."""
    data = make_data(model)
    y = np.zeros(2 * model.n_free)
    y[index.free_column("shoulder_displacement")] = shoulder_displacement
    solve_trunk_angle(model, index, data, t, y, trunk_angle)
    solve_com(model, index, frames, data, t, y, com_position)
    return y


def solve_trunk_angle(model, index, data, t, y, trunk_angle, trunk_rate=None) -> None:
    """Set hand_angle (and, given ``trunk_rate`` rad/s, its rate) in ``y`` so that the upper
    trunk's headward axis has world angle ``trunk_angle`` (rad) at time ``t``."""
    n, col = model.n_free, index.free_column("hand_angle")
    trunk = index.frames["upper_trunk"]
    kinematics_at(model, data, t, y)
    # trunk world angle = hand_angle + (prescribed rotations); headward axis = frame angle + π
    y[col] = trunk_angle - (data.frame[trunk, FR_ANGLE] + math.pi)
    if trunk_rate is not None:
        y[n + col] = trunk_rate - data.frame[trunk, FR_OMEGA]


def solve_com(model, index, frames, data, t, y, com_position, com_velocity=None) -> None:
    """Set hand_x, hand_y (and, given ``com_velocity`` m/s, their rates) in ``y`` so that the
    gymnast's CoM is at ``com_position`` (m, world) at time ``t``; the table at rest."""
    n = model.n_free
    cx, cy = index.free_column("hand_x"), index.free_column("hand_y")
    kinematics_at(model, data, t, y)
    x, yy, vx, vy, _, _ = group_momentum(model, data, frames)
    # the hand slides translate the whole gymnast: shift position and velocity
    y[cx] = com_position[0] - x
    y[cy] = com_position[1] - yy
    if com_velocity is not None:
        y[n + cx] = com_velocity[0] - vx
        y[n + cy] = com_velocity[1] - vy


@dataclass
class VaultResult:
    """One simulated table contact (SI units, radians)."""

    trial_name: str
    trial_origin: str
    friction: str
    touchdown_time: float
    takeoff: dict
    contact_time: float
    phases: list
    switches: list
    bounces: list  # flights that ended on the table again: {"start", "end", "duration"} (s)
    n_steps: int
    n_rhs: int
    wall_time_s: float
    histories: Histories
    index: object = field(repr=False)
    integrator: dict = field(default_factory=dict)  # Trajectory.integrator(): method and tolerances
    model: object = field(default=None, repr=False)  # the compiled model (for the stick figure)
    takeoff_sample: Histories | None = field(default=None, repr=False)  # the histories' one row at take-off

    @functools.cached_property
    def stick(self) -> tuple:
        """(columns, segments) of the stick figure (:mod:`handspring.models.stick_figure`), built
        on first use: a score never needs it."""
        return stick_columns(self.model, self.index, self.histories, GYMNAST_BODIES)

    def summary(self) -> dict:
        """The JSON-ready summary (``handspring simulate vault --json``)."""
        return {
            "trial": self.trial_name, "data_origin": self.trial_origin, "friction": self.friction,
            "takeoff": self.takeoff, "touchdown_time": self.touchdown_time, "contact_time": self.contact_time,
            "phases": self.phases, "bounces": self.bounces, "switches": self.switches, "n_steps": self.n_steps, "n_rhs": self.n_rhs,
            "wall_time_s": self.wall_time_s, "integrator": self.integrator,
        }


def simulate_vault(trial, params: VaultParameters, options: SimulationOptions | None = None,
                   setup: VaultSetup | None = None, outputs: str = "loads") -> VaultResult:
    """Simulate one table contact of ``trial`` with ``params``.

    ``outputs``: what the histories hold (:func:`handspring.integrate.simulate.evaluate`):
    ``"loads"`` everything; ``"dynamics"`` no joint reactions or required
    joint torques (NaN); ``"kinematics"`` no accelerations or forces either,
    all a score uses (the match objective). The take-off state is the same."""
    setup = setup or setup_vault(trial, params)
    options = options or SimulationOptions()
    t0 = trial.initial.time
    t_end = float(trial.time[-1])
    traj = run(setup.model, setup.y0, setup.mode0, t0, t_end, options, index=setup.index)
    if not traj.terminated:
        raise SimulationError(traj.t_final, f"trial {trial.name} ends at {t_end:.4f} s before take-off; "
                              "the trial's joint angles must cover the whole contact")
    samples = evaluate(setup.model, np.append(traj.t, traj.t_final), np.vstack([traj.y, traj.y_final]),
                       np.vstack([traj.mode, traj.mode_final]), setup.gymnast_frames, outputs)  # + take-off
    return _result(setup, traj, samples.rows(slice(0, -1)), samples.rows(slice(-1, None)))


def _result(setup, traj, hist, final) -> VaultResult:
    """``hist``: the histories at the output samples; ``final``: the one sample at take-off."""
    model, index = setup.model, setup.index
    trunk = index.frames["upper_trunk"]
    switches = [_named_switch(s, index) for s in traj.switches]
    touchdown = next(s["time"] for s in switches if s["kind"] == "contact_onset")
    takeoff = {
        "time": traj.t_final,
        "com_position": final.com[0, :2].tolist(),
        "com_velocity": final.com[0, 2:].tolist(),
        "trunk_angle": wrap_angle(float(final.frame_angle[0, trunk] + math.pi)),
        "trunk_angular_velocity": float(final.frame_omega[0, trunk]),
        "table_angle": float(final.q[0, index.coord(TABLE_COORDINATE)]),
        "table_angular_velocity": float(final.qd[0, index.coord(TABLE_COORDINATE)]),
        "angular_momentum": float(final.angular_momentum[0]),
    }
    return VaultResult(
        trial_name=setup.trial.name, trial_origin=setup.trial.origin, friction=setup.params.friction,
        touchdown_time=touchdown, takeoff=takeoff, contact_time=traj.t_final - touchdown,
        phases=friction_phases(traj, switches), switches=switches, bounces=bounces(switches),
        n_steps=traj.n_steps, n_rhs=traj.n_rhs,
        wall_time_s=traj.wall_time_s, histories=hist, index=index, integrator=traj.integrator(),
        model=model, takeoff_sample=final,
    )


STATE_LABEL = {FRICTION_STATE_FLIGHT: "flight", FRICTION_STATE_SLIDE: "slide", FRICTION_STATE_STICK: "stick",
               FRICTION_STATE_VISCOUS: "slide"}  # pseudo-Coulomb's viscous regime creeps: reported as sliding


def _named_switch(s: dict, index) -> dict:
    out = {"time": s["time"], "kind": s["kind"]}
    if s["kind"].startswith("contact") or s["kind"] in ("takeoff", "bounce"):
        out["contact"] = index.contacts[s["index"]]
        if s["kind"] == "bounce":
            out["duration"] = s["value"]  # s in flight before this contact touched down again
        elif s["kind"] == "takeoff":
            out["clear_after"] = s["value"]  # s from the take-off until every point was clear
    else:
        out["friction"] = index.frictions[s["index"]]
        out["from"] = STATE_LABEL.get(s["old"], str(s["old"]))
        out["to"] = STATE_LABEL.get(s["new"], str(s["new"]))
        out["value"] = s["value"]
    return out


def bounces(switches) -> list:
    """The flights that ended on the table again: start, end and duration (s) of each."""
    return [{"start": s["time"] - s["duration"], "end": s["time"], "duration": s["duration"]}
            for s in switches if s["kind"] == "bounce"]


def friction_phases(traj, switches) -> list:
    """Flight/slide/stick phases of the hand friction, split at slide reversals.

    Pseudo-Coulomb's viscous regime counts as sliding (the hand creeps). Phases of zero
    length (the hands' switch to flight at the take-off itself) are left out.
    """
    phases = [{"state": "flight", "t_start": float(traj.t[0]) if traj.t.size else traj.t_final}]
    for s in switches:
        if "friction" not in s:
            continue
        new = s["to"]
        if new == phases[-1]["state"] and s["kind"] != "slide_reversal":
            continue
        phases[-1]["t_end"] = s["time"]
        phases.append({"state": new, "t_start": s["time"]})
    phases[-1]["t_end"] = traj.t_final
    return [p for p in phases if p["t_end"] > p["t_start"]] or phases[-1:]
