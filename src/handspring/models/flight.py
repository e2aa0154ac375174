"""The vault's post-flight: the gymnast free in the air from take-off to the mat.

The same seven segments as the table contact (:mod:`handspring.models.vault_gymnast`),
rooted at the palm by a planar joint to the ground instead of the table; no
contacts. The joints the contact prescribes (wrist, shoulder, hip, knee, and
with them trunk flexion and the glenohumeral slide) keep their take-off
values, or hips and knees move to a landing posture by a smooth step
(:class:`LandingPreparation`), or all four go on following the trial's own
angles (:class:`RecordedFlight`, a whole-vault trial). Torque-driven contact
joints hold their take-off angles or stay driven by their generators
(:class:`FlightTorques`). The two springs (knuckle, shoulder displacement) are
locked: their free vibration in the air would set the explicit integrator's
step (about 2 000 steps for 0.9 s) for no effect on the flight; the energy
they hold at take-off (a few joules) is left out.

The switch from the table conserves momentum: the flight state takes the
take-off configuration and joint rates (zero for held joints), and the root's
velocities are solved so that the CoM velocity and the angular momentum about
the CoM equal the take-off's (an instant lock is an internal impulse, which
leaves both unchanged). In the air the CoM then follows its parabola and the
angular momentum about it is constant (tested).

Heights: the vault model's y = 0 is the table top; the mat top lies
``TABLE_ABOVE_MAT`` = 1.15 m below it (FIG Apparatus Norms: vaulting table
1.35 m high for men; landing mats 0.20 m thick). Mat touchdown is the first
time the lowest foot point reaches the mat: the feet are pointed in the
vault model (the shank line ends at the ankle joint centre), so the foot's
sole is taken ``ANKLE_HEIGHT`` × stature below the ankle (0.039 H, the ankle
height of Winter 2009, Biomechanics and Motor Control of Human Movement,
Fig. 4.1), as for a foot flattened to land.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from handspring.common.errors import InputError, SimulationError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import FR_ANGLE, FR_SIN, FR_Y, make_data
from handspring.engine.kinematics import group_momentum
from handspring.engine.model import mode_size, state_size
from handspring.integrate.simulate import Histories, SimulationOptions, evaluate, run
from handspring.models.vault import DEFAULT_SMOOTHING_DEG, torque_elements
from handspring.models.vault_gymnast import (
    GYMNAST_BODIES,
    JOINT_OFFSETS,
    add_gymnast,
    dependent_tables,
    segment_geometry,
)
from handspring.spec import (
    Constant,
    FunctionOf,
    ModelSpec,
    PointContact,
    TimeFunction,
    compile_model,
)

TABLE_ABOVE_MAT = 1.15  # m: table top 1.35 m above the floor, mat 0.20 m thick (FIG)
ANKLE_HEIGHT = 0.039  # × stature: the sole below the ankle joint centre (Winter 2009)
LOCKED = ("knuckle", "wrist", "shoulder_displacement", "shoulder", "hip", "knee")  # trunk flexion, GH follow
DEPENDENT = ("trunk_flexion", "gh_headward")  # functions of the hip and shoulder angles
ROOT = "hand"
MAX_FLIGHT_S = 3.0  # s: no vault's flight lasts longer
LANDING_COM_HEIGHT = 0.50  # × stature: the CoM at touchdown with hips and knees slightly flexed
TOUCHDOWN = "sole"  # the force-free contact whose onset marks the touchdown
UNBOUNDED = 1e3  # m: the touchdown contact never stops the run for penetration
EVENT_MARGIN_S = 1e-9  # s: the second pass ends this short of the touchdown event


@dataclass
class FlightSetup:
    model: object
    index: object
    frames: np.ndarray  # the gymnast's frames (momentum group)
    y0: np.ndarray
    mode0: np.ndarray
    t0: float
    sole_below_ankle: float  # m
    shank_length: float  # m, knee to ankle joint centre
    params: object = field(repr=False, default=None)  # the vault parameters (the gymnast)
    breaks: tuple = ()  # s: where the prescribed joint motion's smooth steps start and end
    data_end: float = math.inf  # s: the last sample of the trial kinematics the joints follow
    trial_name: str = ""  # the trial whose kinematics the joints follow, if any
    max_step_s: float = math.inf  # s: the step limit those kinematics need (their sample interval)
    geometry: dict = field(default_factory=dict, repr=False)  # segment_geometry of the gymnast


@dataclass
class FlightResult:
    """The flight from take-off to mat touchdown (SI units, radians; y = 0 the table top)."""

    takeoff_time: float
    touchdown_time: float
    duration_s: float
    rotation_deg: float  # trunk rotation from take-off to touchdown (+ counter-clockwise)
    peak_com_height_m: float  # above the mat
    angular_momentum: float  # kg·m²/s about the CoM (constant in the air)
    touchdown_state: np.ndarray
    histories: Histories = field(repr=False)
    setup: FlightSetup = field(repr=False)

    def summary(self) -> dict:
        return {"duration_s": self.duration_s, "rotation_deg": self.rotation_deg,
                "peak_com_height_m": self.peak_com_height_m, "angular_momentum_kg_m2_s": self.angular_momentum,
                "takeoff_time": self.takeoff_time, "touchdown_time": self.touchdown_time}


@dataclass(frozen=True)
class LandingPreparation:
    """Hips and knees moved in the air towards a landing posture (angles in the landing
    model's convention, degrees: 180 straight, smaller flexed), by a smooth step
    10τ³ - 15τ⁴ + 6τ⁵ (zero rate and acceleration at both ends) between the fractions
    ``start`` and ``end`` of the ballistic flight time. Default: Table A7's forward-vault
    touchdown hip and knee (162°, 143°) from half to nine tenths of the flight (choice:
    gymnasts land a handspring with the hips and knees slightly flexed)."""

    hip_deg: float = 162.0
    knee_deg: float = 143.0
    start: float = 0.5
    end: float = 0.9


def _smooth_step(q0: float, q1: float, t0: float, t1: float, t_far: float) -> TimeFunction:
    """q0 until t0, the smooth step to q1 at t1, q1 until ``t_far`` (a two-piece quintic)."""
    dq, span = q1 - q0, t1 - t0
    coefs = np.zeros((3, 6))
    coefs[0, 0] = q0
    coefs[1, :] = [q0, 0.0, 0.0, 10 * dq / span**3, -15 * dq / span**4, 6 * dq / span**5]
    coefs[2, 0] = q1
    return TimeFunction(np.array([t0 - 1.0, t0, t1, t_far]), coefs)


@dataclass(frozen=True)
class RecordedFlight:
    """The angle-driven joints (wrist, shoulder, hip, knee) go on following ``trial``'s joint
    angles after take-off, with the contact's smoothing spline (``smoothing_deg``, degrees;
    None interpolates), so they move on smoothly across the take-off. The trial's
    kinematics must then run through the mat touchdown (a whole-vault trial)."""

    trial: object
    smoothing_deg: float | None = DEFAULT_SMOOTHING_DEG


@dataclass(frozen=True)
class FlightTorques:
    """Torque-driven contact joints kept driven by their generators in the air: ``drives``
    {joint: :class:`~handspring.models.vault.TorqueDrive`} (the contact's, activations on the
    trial's clock, the final levels held after their ramps, and each drive's end stop)."""

    drives: dict


def ballistic_flight_time(takeoff: dict, params) -> float:
    """Time (s) for the CoM to fall from take-off to ``LANDING_COM_HEIGHT`` × stature above the mat."""
    y0, vy = takeoff["com_position"][1] + TABLE_ABOVE_MAT, takeoff["com_velocity"][1]
    drop = y0 - LANDING_COM_HEIGHT * params.gymnast.height
    return (vy + math.sqrt(max(vy * vy + 2 * 9.81 * drop, 0.0))) / 9.81


def preparation_breaks(preparation: LandingPreparation, takeoff_time: float, flight_time: float) -> tuple:
    """(start, end) times (s) of the preparation's smooth step."""
    return tuple(takeoff_time + f * flight_time for f in (preparation.start, preparation.end))


def joint_motions(held: dict[str, float], drive=None, takeoff_time: float = 0.0,
                  flight_time: float = 1.0) -> dict[str, object]:
    """{coordinate: Constant | TimeFunction} of the flight's prescribed joints (vault tree
    coordinates, rad or m): the ``held`` take-off values (:data:`LOCKED`), hips and knees
    stepped by a :class:`LandingPreparation` over the expected ``flight_time`` (s) from
    ``takeoff_time``, or the trial's angles (:class:`RecordedFlight`)."""
    motions = {joint: Constant(held[joint]) for joint in LOCKED}
    if isinstance(drive, LandingPreparation):
        t0, t1 = preparation_breaks(drive, takeoff_time, flight_time)
        far = takeoff_time + MAX_FLIGHT_S + 1.0
        # vault tree coordinates: knee q = θ_K - 180°, hip q = 180° - θ_H (landing convention)
        targets = {"knee": math.radians(drive.knee_deg - 180.0), "hip": math.radians(180.0 - drive.hip_deg)}
        for joint, target in targets.items():
            motions[joint] = _smooth_step(held[joint], target, t0, t1, far)
    elif isinstance(drive, RecordedFlight):
        noise = None if drive.smoothing_deg is None else math.radians(drive.smoothing_deg)
        for joint, (b, c) in drive.trial.joint_splines(noise).items():
            c = np.array(c, copy=True)
            c[:, 0] += JOINT_OFFSETS[joint]
            motions[joint] = TimeFunction(b, c)
    elif drive is not None:
        raise InputError("<python>", "preparation", f"expected LandingPreparation, RecordedFlight or None, got {drive!r}")
    return motions


def build_flight_spec(params, motions: dict, held: dict[str, float], torques: FlightTorques | None = None) -> ModelSpec:
    """The gymnast of ``params`` rooted at the ground, its joints moved by ``motions``
    (:func:`joint_motions`) or, those of ``torques``, by torque generators between passive
    end stops, and a force-free contact of the ankle with the line ``sole_below_ankle`` above
    the mat, whose onset is the touchdown. Trunk flexion and the GH slide follow the hip and
    shoulder, or keep their ``held`` take-off values where those joints are torque-driven."""
    spec = ModelSpec(gravity=(0.0, -9.81), source="vault post-flight")
    geo = add_gymnast(spec, params.gymnast, "world", (0.0, 0.0), None, params.knuckle, params.shoulder)
    sole = ANKLE_HEIGHT * params.gymnast.height
    spec.add(PointContact(TOUCHDOWN, "shanks", (geo["segments"]["shanks"].length, 0.0), "world",
                          surface_origin=(0.0, sole - TABLE_ABOVE_MAT), max_penetration=UNBOUNDED))
    driven = dict(torques.drives) if torques else {}
    for joint, motion in motions.items():
        if joint not in driven:
            spec.prescribe(joint, motion)
    for joint, drive in driven.items():
        spec.add(*torque_elements(joint, drive))
    for dependent, (joint, b, c) in dependent_tables(spec, params.gymnast).items():
        spec.prescribe(dependent, Constant(held[dependent]) if joint in driven else FunctionOf(joint, b, c))
    return spec


def _set_root_velocity(model, index, frames, t: float, y, target) -> None:
    """Root rates in ``y`` such that (CoM vx, vy, angular momentum) = ``target`` at time ``t``
    (s; the prescribed joints move with it) by a linear solve."""
    n = model.n_free
    cols = [n + index.free_column(f"{ROOT}_{c}") for c in ("x", "y", "angle")]
    data = make_data(model)

    def momentum(v):
        y[cols] = v
        forward_kinematics(model, data, t, y)
        _, _, vx, vy, _, h = group_momentum(model, data, frames)
        return np.array([vx, vy, h])

    base = momentum(np.zeros(3))
    jac = np.column_stack([momentum(e) - base for e in np.eye(3)])
    y[cols] = np.linalg.solve(jac, np.asarray(target, float) - base)


def setup_flight(vault_result, params, preparation=None, torques: FlightTorques | None = None) -> FlightSetup:
    """The flight model and its state at take-off, from a simulated table contact: the joints
    locked, hips and knees moving by a :class:`LandingPreparation`, or the angle-driven joints
    following the trial (:class:`RecordedFlight`); ``torques``' joints driven by their generators
    from their take-off angles and rates."""
    final, vindex = vault_result.takeoff_sample, vault_result.index
    if final is None:
        raise InputError("<python>", "vault_result", "has no take-off sample (simulate_vault sets it)")
    held = {name: float(final.q[0, vindex.coord(name)]) for name in (*LOCKED, *DEPENDENT)}
    takeoff = vault_result.takeoff
    t0, flight_time = float(takeoff["time"]), ballistic_flight_time(takeoff, params)
    spec = build_flight_spec(params, joint_motions(held, preparation, t0, flight_time), held, torques)
    breaks = preparation_breaks(preparation, t0, flight_time) if isinstance(preparation, LandingPreparation) else ()
    model, index = compile_model(spec)
    frames = np.array([index.frames[b] for b in GYMNAST_BODIES], np.int64)
    y = np.zeros(state_size(model))
    palm = vindex.frames["palms"]
    pose = {"x": final.frame_xy[0, palm, 0], "y": final.frame_xy[0, palm, 1], "angle": final.frame_angle[0, palm]}
    for c, value in pose.items():
        y[index.free_column(f"{ROOT}_{c}")] = value
    for joint in torques.drives if torques else ():
        y[index.free_column(joint)] = final.q[0, vindex.coord(joint)]
        y[model.n_free + index.free_column(joint)] = final.qd[0, vindex.coord(joint)]
    _set_root_velocity(model, index, frames, t0, y, [*takeoff["com_velocity"], takeoff["angular_momentum"]])
    geometry = segment_geometry(params.gymnast)
    setup = FlightSetup(model, index, frames, y, np.zeros(mode_size(model), np.int64), t0,
                        ANKLE_HEIGHT * params.gymnast.height, geometry["segments"]["shanks"].length, params, breaks,
                        geometry=geometry)
    if isinstance(preparation, RecordedFlight):
        time_s = np.asarray(preparation.trial.time)
        setup.data_end, setup.trial_name = float(time_s[-1]), preparation.trial.name
        setup.max_step_s = float(np.min(np.diff(time_s)))
    return setup


def _sole_height(setup: FlightSetup, data, y, t) -> float:
    """Height (m) above the mat of the lowest sole point at state ``y``: the ankle at the shank
    line's end, the sole ``sole_below_ankle`` under it."""
    forward_kinematics(setup.model, data, t, y)
    f = data.frame[setup.index.frames["shanks"]]
    ankle_y = f[FR_Y] + f[FR_SIN] * setup.shank_length
    return ankle_y - setup.sole_below_ankle + TABLE_ABOVE_MAT


def simulate_flight(vault_result, params, options: SimulationOptions | None = None,
                    outputs: str | None = "kinematics", sample_s: float = 1e-3,
                    preparation: LandingPreparation | RecordedFlight | None = None,
                    torques: FlightTorques | None = None) -> FlightResult:
    """Integrate the flight from take-off to the first sole contact with the mat.

    The run restarts at the ends of the joints' smooth steps (``setup.breaks``), where the
    prescribed motion's third derivative jumps: stepping across them the error estimate
    misses the jump (angular momentum off by 3e-4 at rtol 1e-6, against 4e-9 restarted).
    Following a trial's angles, no step is longer than its sample interval: each knot of
    the quintic spline is a jump in the fifth derivative, which a longer step's error
    estimate misses too (angular momentum off by 7e-5, against 2e-8 with the limit).
    A first pass finds the touchdown event (the contact's onset, located to 1e-12 s); a
    second integrates to it with samples every ``sample_s`` (s) for the histories
    (``outputs``: an :func:`evaluate` level, None for none), ending ``EVENT_MARGIN_S``
    short of the event, where the sole is nanometres above the mat."""
    setup = setup_flight(vault_result, params, preparation, torques)
    model, t0 = setup.model, setup.t0
    options = options or SimulationOptions()
    if setup.max_step_s < options.h_max:
        options = replace(options, h_max=setup.max_step_s)
    if _sole_height(setup, make_data(model), setup.y0, t0) <= 0.0:
        raise InputError("<python>", "takeoff", "the feet are at or below the mat at take-off")
    t_touch = _touchdown_time(setup, options)
    t_end = t_touch - EVENT_MARGIN_S
    t_out = np.append(np.arange(t0, t_end, sample_s), t_end) if outputs else np.array([t_end])
    times, states, y_final = _integrate(setup, t_end, options, t_out)
    hist = None
    if outputs:
        hist = evaluate(model, times, states, np.zeros((times.size, setup.mode0.size), np.int64), setup.frames,
                        outputs)
    return _flight_result(setup, y_final, t_touch, hist)


def _pieces(setup, t_end: float) -> list[tuple[float, float]]:
    """(start, end) of the integration pieces from take-off to ``t_end``, split at the breaks."""
    cuts = [setup.t0, *(b for b in setup.breaks if setup.t0 < b < t_end), t_end]
    return list(zip(cuts[:-1], cuts[1:]))


def _touchdown_time(setup, options) -> float:
    y, last = setup.y0, min(setup.t0 + MAX_FLIGHT_S, setup.data_end)
    for start, end in _pieces(setup, last):
        traj = run(setup.model, y, setup.mode0, start, end, options, index=setup.index, t_out=np.array([end]))
        onsets = [s["time"] for s in traj.switches if s["kind"] == "contact_onset"]
        if onsets:
            return float(onsets[0])
        y = traj.y_final
    if last < setup.t0 + MAX_FLIGHT_S:
        raise InputError(f"trial {setup.trial_name}", "kinematics",
                         f"the joint angles end at {last:.3f} s, {last - setup.t0:.3f} s after take-off, before any "
                         "foot reaches the mat; the flight follows them, so they must run through the mat touchdown "
                         "(or let the hips and knees follow the landing preparation instead)")
    raise SimulationError(setup.t0 + MAX_FLIGHT_S, f"no foot reached the mat within {MAX_FLIGHT_S} s of flight")


def _integrate(setup, t_end: float, options, t_out):
    """(sample times, states, final state) of the flight to ``t_end``, piece by piece."""
    y, times, states = setup.y0, [], []
    for start, end in _pieces(setup, t_end):
        inside = t_out[(t_out >= start) & (t_out < end)] if end < t_end else t_out[t_out >= start]
        traj = run(setup.model, y, setup.mode0, start, end, options, index=setup.index,
                   t_out=inside if inside.size else np.array([end]))
        if inside.size:
            times.append(traj.t)
            states.append(traj.y)
        y = traj.y_final
    return np.concatenate(times), np.vstack(states), y


def _flight_result(setup, y_final, t_touch, hist) -> FlightResult:
    """The summary figures: trunk rotation between take-off and touchdown, the peak of the CoM's
    parabola above the mat, the angular momentum."""
    data = make_data(setup.model)
    trunk = setup.index.frames["upper_trunk"]
    forward_kinematics(setup.model, data, setup.t0, setup.y0)
    angle0 = float(data.frame[trunk, FR_ANGLE])
    _, com_y, _, vy, _, h0 = group_momentum(setup.model, data, setup.frames)
    forward_kinematics(setup.model, data, t_touch, y_final)
    rotation = math.degrees(float(data.frame[trunk, FR_ANGLE]) - angle0)
    peak = com_y + max(vy, 0.0) ** 2 / (2 * 9.81) + TABLE_ABOVE_MAT
    return FlightResult(setup.t0, t_touch, t_touch - setup.t0, rotation, peak, h0, y_final.copy(), hist, setup)
