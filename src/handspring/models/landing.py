"""Gymnastics landing (Mills, Pain & Yeadon): build, initialise, simulate.

A simulation covers the first 100 ms after touchdown on the multi-layer mat
(:mod:`handspring.apparatus.landing_mat`) of the wobbling-mass gymnast
(:mod:`handspring.models.landing_gymnast`), driven by one of three actuation
models (MODELS.md §2):

* Model 1: torque generators at ankle, knee, hip and shoulder;
* Model 2: each generator in series with a rotational elastic component;
* Model 3: lumped linear muscles (linear SEC at a constant moment arm) at
  ankle, knee and hip; the shoulder keeps Model 2's generator (choice).

Elbow and MP are passive damped springs about their touchdown angles
(choice). Touchdown is Table A7; activations start from Table A8.

The model gymnast always faces +x. In the backward-rotating vault he lands
facing against the direction of travel, so that vault is simulated with the
horizontal velocity along -x; every reported horizontal quantity (HGRF) is
turned back to "positive in the direction of travel", as the paper plots it.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from handspring.actuators.lumped_muscle import rotational_stiffness
from handspring.apparatus.landing_mat import (
    LAYER2_X,
    LAYER3_Y,
    MatLayers,
    add_landing_mat,
    interface_contacts,
    plate_forces,
)
from handspring.common.errors import InputError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import ACTD_TORQUE, CT_GAP, CT_VT, make_data
from handspring.engine.kinematics import group_momentum
from handspring.engine.model import FRICTION_STATE_SLIDE, mode_size, state_size
from handspring.forces.joint_actuators import static_contractile_angles
from handspring.integrate.simulate import Histories, SimulationOptions, evaluate, run
from handspring.models.end_stops import both_legs_end_stop
from handspring.models.landing_gymnast import (
    ANGLE_MAP,
    CONTACT_POINTS,
    DEG,
    GYMNAST_BODIES,
    ROOT,
    WELDS,
    LandingGeometry,
    add_gymnast,
    joint_angle_deg,
    joint_coordinate,
    segment_directions,
)
from handspring.models.landing_parameters import GENERATOR_JOINTS, SIDES, LandingParameters, _vault
from handspring.models.stick_figure import stick_columns
from handspring.spec import (
    CoordinateLimit,
    CoordinateSpring,
    ModelSpec,
    MuscleLine,
    PseudoCoulombFriction,
    TorqueActuator,
    TwoStateFriction,
    compile_model,
)

MODELS = (1, 2, 3)
SKELETON = tuple(b for b in GYMNAST_BODIES if not b.endswith("_wobble"))
DURATION = 0.100  # s simulated after touchdown (paper)
FRICTION_NAME = "foot_friction"
MUSCLE_JOINTS = ("ankle", "knee", "hip")  # Model 3's lumped muscles; the shoulder keeps its generator
TOUCHDOWN_PENETRATION = 1e-9  # m: the first point starts just in contact (an active contact needs gap <= 0)


@dataclass(frozen=True)
class FootFriction:
    """Tangential foot–mat interface **(choice)**; the paper does not describe it.

    Two-state Coulomb friction with the MP joint as reference point, as the
    vault model's hand: the paper's gymnast's feet did not move in the
    direction of travel after impact, which a sticking foot reproduces.
    ``kind`` "pseudo-coulomb" uses μ_k, ``b`` and ``v_lim`` instead.
    """

    kind: str = "two-state"
    mu_s: float = 1.0
    mu_k: float = 0.9
    v0: float = 0.01  # m/s
    b: float = 2000.0  # kg/s (pseudo-Coulomb)
    v_lim: float = 0.05  # m/s (pseudo-Coulomb)


def _check_model(model: int) -> int:
    if model not in MODELS:
        raise InputError("<landing>", "model", f"must be 1, 2 or 3, got {model!r}")
    return int(model)


def travel_sign(vault: str) -> float:
    """+1 when the gymnast lands facing the direction of travel (forward vault), -1 (backward)."""
    return 1.0 if _vault(vault) == "forward" else -1.0


# --------------------------------------------------------------------------- activations


def default_activations(params: LandingParameters, vault: str) -> np.ndarray:
    """(4 joints, 2 sides, 4) activation parameters (A_i, T_i, A_u, T_u) from Table A8."""
    return np.array([[params.activation_profile(vault, j, s) for s in SIDES] for j in GENERATOR_JOINTS], float)


def check_activations(acts, params: LandingParameters, source: str = "<activations>") -> np.ndarray:
    """Validate an activation array against its shape and the paper's bounds."""
    a = np.asarray(acts, float)
    if a.shape != (len(GENERATOR_JOINTS), len(SIDES), 4):
        raise InputError(source, "activations", f"expected shape (4, 2, 4) (joint, side, A_i/T_i/A_u/T_u), got {a.shape}")
    bounds = {"extensor": params.activation.extensor_bounds, "flexor": params.activation.flexor_bounds}
    for i, joint in enumerate(GENERATOR_JOINTS):
        for k, side in enumerate(SIDES):
            a_i, t_i, a_u, t_u = a[i, k]
            lo, hi = bounds[side]
            field_name = f"{joint}.{side}"
            if not np.all(np.isfinite(a[i, k])):
                raise InputError(source, field_name, "values must be finite")
            for name, level in (("initial", a_i), ("final", a_u)):
                if not lo - 1e-12 <= level <= hi + 1e-12:
                    raise InputError(source, f"{field_name}.{name}", f"{level} outside the bounds [{lo}, {hi}]")
            if t_i < 0 or t_u < t_i:
                raise InputError(source, f"{field_name}.ramp_end_s", f"the ramp must start at or after 0 s and end "
                                 f"after it starts (T_i = {t_i}, T_u = {t_u})")
    return a


# --------------------------------------------------------------------------- building


# (choice) Model Three's lumped muscles pull along lines parallel to the long axis of the segment
# on the trunk side of their joint (shank for the ankle, thigh for the knee, trunk for the hip),
# at their moment arm from the joint, on the extensor or the flexor side: from that segment's far
# bone end (the trunk: MUSCLE_TRUNK_ORIGIN above the hip) to the foot-side segment at the joint,
# laid out at the vault's touchdown joint angle. A muscle whose line crosses a mid-bone cut
# (the ankle muscles mid-shank, the knee muscles mid-thigh) bends that bone.
MUSCLE_TRUNK_ORIGIN = 0.20  # m above the hip along the trunk (the iliac crest and sacrum)
MUSCLE_ORIGIN_BODY = {"ankle": "shank_proximal", "knee": "thigh_proximal", "hip": "trunk"}
MUSCLE_INSERTION_BODY = {"ankle": "upper_foot", "knee": "shank_proximal", "hip": "thigh_proximal"}


def muscle_lines(params: LandingParameters, joint: str, touchdown_deg: float) -> tuple[MuscleLine, MuscleLine]:
    """(extensor, flexor) lines of ``joint``'s lumped muscles; a tension on the extensor side
    extends the joint. ``touchdown_deg``: the joint angle at which the lines run parallel to
    the trunk-side segment."""
    s = params.segments
    origin_x = {"ankle": s.shank.length / 2, "knee": s.thigh.length / 2, "hip": MUSCLE_TRUNK_ORIGIN}[joint]
    centre = {"ankle": (s.upper_foot.length, 0.0), "knee": (s.shank.length / 2, 0.0),
              "hip": (s.thigh.length / 2, 0.0)}[joint]  # the joint in the insertion body's frame
    angle = joint_coordinate(joint, touchdown_deg)  # the trunk-side frame's angle relative to the insertion body
    act_sign = ANGLE_MAP[joint][1]
    lines = []
    for side, side_sign in zip(SIDES, (act_sign, -act_sign)):
        r = side_sign * params.moment_arm(joint, side)  # y offset in the trunk-side segment's frame
        at = (centre[0] - r * math.sin(angle), centre[1] + r * math.cos(angle))
        lines.append(MuscleLine(MUSCLE_ORIGIN_BODY[joint], (origin_x, r), MUSCLE_INSERTION_BODY[joint], at))
    return tuple(lines)


def _actuator(params: LandingParameters, joint: str, model: int, acts, touchdown_deg: float) -> TorqueActuator:
    i = GENERATOR_JOINTS.index(joint)
    offset, sign = ANGLE_MAP[joint]
    sec, lines = None, None
    if model == 2 or (model == 3 and joint not in MUSCLE_JOINTS):
        sec = tuple(params.series_elastic(joint, s).rotational_stiffness for s in SIDES)
    elif model == 3:
        sec = tuple(rotational_stiffness(params.series_elastic(joint, s).linear_stiffness,
                                         params.moment_arm(joint, s)) for s in SIDES)
        lines = muscle_lines(params, joint, touchdown_deg)
    return TorqueActuator(
        joint, joint, tuple(params.torque_generator_row(joint, "extensor")),
        tuple(params.torque_generator_row(joint, "flexor")), tuple(acts[i, 0]), tuple(acts[i, 1]),
        angle_offset_deg=offset, sign=sign, multiplier=params.strength.multiplier, series_elastic=sec, lines=lines,
    )


# Each end stop's angle a (rad) = sign · (joint angle θ - origin) in the convention of its
# coefficients (Anderson & Pandy 1999; LandingParameters.joint_limits): knee 0 straight and
# flexion negative, hip and ankle flexion (dorsiflexion) positive from 180° and 90°.
LIMIT_ANGLES = {"knee": (1.0, 180.0), "hip": (-1.0, 180.0), "ankle": (-1.0, 90.0)}


def joint_limits(params: LandingParameters) -> list[CoordinateLimit]:
    """The passive end stops of knee, hip and ankle on the model's coordinates, both legs.

    θ = offset + s_q · q (:data:`ANGLE_MAP`, degrees) and a = s_a · (θ - origin) give
    a = s_a · s_q · q + s_a · (offset - origin)."""
    out = []
    for joint, (s_a, origin) in LIMIT_ANGLES.items():
        offset, s_q = ANGLE_MAP[joint]
        out.append(both_legs_end_stop(joint, getattr(params.joint_limits, joint), sign=s_a * s_q,
                                      offset=s_a * (offset - origin) * DEG))
    return out


def build_spec(params: LandingParameters, vault: str, model: int = 1, activations=None,
               geometry: LandingGeometry = LandingGeometry(), friction: FootFriction = FootFriction(),
               wobble_rotation: dict | None = None) -> ModelSpec:
    """The complete landing ModelSpec (mat, gymnast, actuators, passive joints, foot contact)."""
    model = _check_model(model)
    acts = check_activations(default_activations(params, vault) if activations is None else activations, params)
    ic = params.initial(vault)
    spec = ModelSpec(source=f"landing model {model} ({_vault(vault)})")
    mat = MatLayers.from_parameters(params.mat)
    surface = add_landing_mat(spec, mat)
    points = add_gymnast(spec, params, surface, geometry, wobble_rotation)
    spec.add(*interface_contacts(mat, points))
    for joint in GENERATOR_JOINTS:
        spec.add(_actuator(params, joint, model, acts, getattr(ic, f"{joint}_deg")))
    for joint, angle in (("elbow", ic.elbow_deg), ("mp", ic.mp_deg)):
        p = getattr(params.passive, joint)
        spec.add(CoordinateSpring(f"{joint}_passive", joint, rest=joint_coordinate(joint, angle), k1=p.stiffness,
                                  c1=p.damping))
    spec.add(*joint_limits(params))
    if friction.kind == "two-state":
        spec.add(TwoStateFriction(FRICTION_NAME, CONTACT_POINTS, f"{ROOT}_x", friction.mu_s, friction.mu_k, friction.v0))
    elif friction.kind == "pseudo-coulomb":
        spec.add(PseudoCoulombFriction(FRICTION_NAME, CONTACT_POINTS, "mp_point", friction.mu_k, friction.b,
                                       friction.v_lim))
    else:
        raise InputError("<landing>", "friction.kind", f"must be 'two-state' or 'pseudo-coulomb', got {friction.kind!r}")
    return spec


@dataclass
class LandingSetup:
    """A compiled landing ready to integrate."""

    model_number: int
    vault: str
    model: object
    index: object
    params: LandingParameters
    activations: np.ndarray
    mat: MatLayers
    gymnast_frames: np.ndarray
    y0: np.ndarray
    mode0: np.ndarray


def setup_landing(params: LandingParameters, vault: str = "backward", model: int = 1, activations=None,
                  geometry: LandingGeometry = LandingGeometry(), friction: FootFriction = FootFriction(),
                  wobble_rotation: dict | None = None) -> LandingSetup:
    """Compile the landing model and its touchdown state (Table A7)."""
    model_number = _check_model(model)
    acts = check_activations(default_activations(params, vault) if activations is None else activations, params)
    compiled, index = compile_model(build_spec(params, vault, model_number, acts, geometry, friction, wobble_rotation))
    frames = np.array([index.frames[b] for b in GYMNAST_BODIES], np.int64)
    y0, mode0 = touchdown_state(compiled, index, frames, params, vault)
    return LandingSetup(model_number, _vault(vault), compiled, index, params, acts,
                        MatLayers.from_parameters(params.mat), frames, y0, mode0)


def touchdown_state(model, index, frames, params: LandingParameters, vault: str):
    """(y0, mode0) at touchdown: Table A7 posture and joint rates, the CoM velocity
    of the vault, the trunk angular velocity ``trunk_deg_s`` (the somersault rotation
    left at touchdown, which A7 does not give), the lowest foot point just touching
    the mat at rest, contractile states in equilibrium with their generators."""
    ic = params.initial(vault)
    d = travel_sign(vault)
    phi = segment_directions(ic, lean_deg=-ic.trunk_deg)
    n = model.n_free
    col = {name: index.free_column(name) for name in index.free}
    y = np.zeros(state_size(model))
    angles = {"ankle": ic.ankle_deg, "knee": ic.knee_deg, "hip": ic.hip_deg, "shoulder": ic.shoulder_deg,
              "elbow": ic.elbow_deg, "mp": ic.mp_deg}
    rates = {"ankle": ic.ankle_deg_s, "knee": ic.knee_deg_s, "hip": ic.hip_deg_s, "shoulder": ic.shoulder_deg_s}
    for joint, angle in angles.items():
        y[col[joint]] = joint_coordinate(joint, angle)
        y[n + col[joint]] = ANGLE_MAP[joint][1] * rates.get(joint, 0.0) * DEG
    y[col[f"{ROOT}_angle"]] = (phi["foot"] + 180.0) * DEG
    # trunk ω = root ω + ankle, knee and hip coordinate rates (frames chain foot → trunk)
    trunk_rate = ic.trunk_deg_s * DEG
    y[n + col[f"{ROOT}_angle"]] = trunk_rate - (y[n + col["ankle"]] + y[n + col["knee"]] + y[n + col["hip"]])
    data = make_data(model)
    landing_kinematics(model, data, y)
    _, _, vx, vy, _, _ = group_momentum(model, data, frames)
    y[n + col[f"{ROOT}_x"]] = d * ic.horizontal_velocity - vx
    y[n + col[f"{ROOT}_y"]] = -ic.vertical_velocity - vy
    landing_kinematics(model, data, y)
    gaps = data.contact[:, CT_GAP].copy()
    first = int(np.argmin(gaps))
    y[col[f"{ROOT}_y"]] -= gaps[first] + TOUCHDOWN_PENETRATION
    landing_kinematics(model, data, y)
    mode0 = np.zeros(mode_size(model), np.int64)
    mode0[first] = 1
    nc, nr = model.n_contact, model.n_friction
    mode0[nc:nc + nr] = FRICTION_STATE_SLIDE
    vt = data.contact[first, CT_VT]
    mode0[nc + nr:] = 1 if vt >= 0 else -1
    y[2 * n:] = initial_contractile_angles(model, y)
    return y, mode0


def landing_kinematics(model, data, y):
    """Positions, velocities and Jacobians of every frame, and the contact kinematics, at state
    ``y`` (drivers at t = 0: the landing model's only driven coordinates are the constant bone
    welds, so no driver can be out of range)."""
    forward_kinematics(model, data, 0.0, y)


def initial_contractile_angles(model, y, t0: float = 0.0) -> np.ndarray:
    """Contractile angles (rad, joint-angle measure) at which every series elastic
    component carries its generator's torque with the contractile element moving
    at the joint's angular velocity (no SEC stretch rate at touchdown); one compiled
    call (:func:`handspring.forces.joint_actuators.static_contractile_angles`)."""
    aux = np.zeros(model.n_aux)
    static_contractile_angles(model, np.ascontiguousarray(y, float), float(t0), aux)
    return aux


# --------------------------------------------------------------------------- results


@dataclass
class LandingResult:
    """One simulated landing (SI units; joint angles in degrees in ``angles``)."""

    model_number: int
    vault: str
    t: np.ndarray  # s from touchdown
    vgrf: np.ndarray  # N, force plate, upward positive
    hgrf: np.ndarray  # N, force plate, positive in the direction of travel
    angles: dict  # joint -> degrees (180 straight); "trunk": degrees from vertical, positive leaning back
    # Loads are per limb (one leg, one arm): the model's links are both sides together, so each
    # is half the model's total (LIMBS); thresholds of tissue are per bone.
    jrf: dict  # joint -> (n,) resultant joint reaction force per limb, N (Model 3: bone-on-bone at ankle, knee, hip)
    bending_moment: dict  # "thigh"/"shank" -> (n,) mid-bone bending moment per bone, N·m (sign: docs/models/landing.md)
    joint_torque: dict  # joint -> (n,) net torque per limb, N·m, positive extending
    n_steps: int
    n_rhs: int
    wall_time_s: float
    switches: list
    histories: Histories = field(repr=False)
    index: object = field(default=None, repr=False)
    data_origin: str = "simulated (model only; no recorded data)"
    comparison: dict | None = None  # score against a trial (scoring.landing), when one was given
    injury_risk: dict | None = None  # peak loads against injury thresholds (scoring.injury), when assessed
    model: object = field(default=None, repr=False)  # the compiled model (for the stick figure)
    integrator: dict = field(default_factory=dict)  # Trajectory.integrator(): method and tolerances

    @functools.cached_property
    def stick(self) -> tuple:
        """(columns, segments) of the stick figure (:mod:`handspring.models.stick_figure`), built
        on first use: a score never needs it."""
        return stick_columns(self.model, self.index, self.histories, SKELETON)

    def summary(self) -> dict:
        """JSON-ready peaks (``handspring simulate landing --json``)."""
        def peak(x):
            return float(np.max(np.abs(x))) if len(x) else 0.0

        return {
            "model": self.model_number, "vault": self.vault, "duration_s": float(self.t[-1]) if self.t.size else 0.0,
            "peak_vgrf": peak(self.vgrf), "peak_hgrf": peak(self.hgrf),
            "loads": LOADS_LABEL,
            "peak_jrf_per_limb": {j: peak(self.jrf[j]) for j in ("ankle", "knee", "hip", "shoulder")},
            "peak_bending_moment_per_limb": {b: peak(self.bending_moment[b]) for b in ("thigh", "shank")},
            "peak_joint_torque_per_limb": {j: peak(v) for j, v in self.joint_torque.items()},
            "jrf_kind": "bone-on-bone (muscle forces included)" if self.model_number == 3 else "net joint reaction",
            "n_steps": self.n_steps, "n_rhs": self.n_rhs, "wall_time_s": self.wall_time_s,
            "integrator": self.integrator, "switches": self.switches, "data_origin": self.data_origin,
            **({"comparison": self.comparison} if self.comparison else {}),
            **({"injury_risk": self.injury_risk} if self.injury_risk else {}),
        }


LIMBS = 2  # each of the model's links is both legs (or arms) together
LOADS_LABEL = ("per limb: joint reaction forces, joint torques and bending moments of one leg (arm), half the "
               "model's both-sides links; the plate forces are for both feet")
LANDING_RTOL, LANDING_ATOL = 1e-5, 1e-7


def landing_options(rtol: float | None = None, atol: float | None = None, **kw) -> SimulationOptions:
    """Integrator options for a landing: the whole 100 ms (no take-off stop).

    Default tolerances rtol 1e-5, atol 1e-7 (the velocities atol / 10 ms,
    ``SimulationOptions.tolerance_time_scale``): measured against rtol 1e-10 on
    the forward vault, peak VGRF within 1e-4 and joint reaction forces within
    3e-4 of their peaks, joint angles within 5e-4° (docs/performance.md); every
    peak of the six landings lies within 3.2e-5 of the one-atol (τ = 1 s) run's.
    """
    options = SimulationOptions(rtol=LANDING_RTOL if rtol is None else rtol, atol=LANDING_ATOL if atol is None else atol,
                                stop_at_takeoff=False, **kw)
    options.validate()
    return options


def simulate_landing(params: LandingParameters, vault: str = "backward", model: int = 1, activations=None,
                     options: SimulationOptions | None = None, setup: LandingSetup | None = None,
                     duration: float = DURATION, outputs: str = "loads") -> LandingResult:
    """Simulate the first ``duration`` seconds (default 100 ms) after touchdown.

    ``outputs`` (:func:`handspring.integrate.simulate.evaluate`): ``"loads"``
    everything; ``"kinematics"`` is all a score uses (GRFs from the mat
    layers' motion, angles): joint reactions, bending moments and joint
    torques are then NaN (the match objective)."""
    setup = setup or setup_landing(params, vault, model, activations)
    options = options or landing_options()
    if options.stop_at_takeoff:
        options = SimulationOptions(**{**options.__dict__, "stop_at_takeoff": False})
    traj = run(setup.model, setup.y0, setup.mode0, 0.0, duration, options, index=setup.index,
               t_out=np.linspace(0.0, duration, int(round(duration / options.output_dt)) + 1))
    hist = evaluate(setup.model, traj.t, traj.y, traj.mode, setup.gymnast_frames, outputs)
    return landing_result(setup, traj, hist, loads=outputs == "loads")


JRF_JOINTS = ("ankle", "knee", "hip", "shoulder")


def _joint_reaction_force(setup: LandingSetup, hist: Histories, joint: str) -> np.ndarray:
    """Resultant joint reaction force (N, the model's both sides) at ``joint``. In Model 3 the
    lumped muscles pull on the bones (:func:`muscle_lines`), so at ankle, knee and hip the
    reaction is the bone-on-bone force."""
    reaction = hist.reactions[:, setup.index.coord(joint), :2]
    return np.hypot(reaction[:, 0], reaction[:, 1])


def landing_result(setup: LandingSetup, traj, hist: Histories, loads: bool = True) -> LandingResult:
    """The landing's named results from the histories. ``loads``: the histories hold the joint
    reactions (output level "loads"); otherwise the joint reaction forces are NaN, without
    deriving them from the NaN reactions (which cost a match evaluation 0.1-0.2 ms)."""
    index, mat = setup.index, setup.mat
    d = travel_sign(setup.vault)
    c = index.coord
    vgrf, hgrf = plate_forces(mat, hist.q[:, c(LAYER3_Y)], hist.qd[:, c(LAYER3_Y)], hist.q[:, c(LAYER2_X)],
                              hist.qd[:, c(LAYER2_X)])
    angles = {j: joint_angle_deg(j, hist.q[:, c(j)]) for j in ANGLE_MAP}
    angles["trunk"] = np.degrees(hist.frame_angle[:, index.frames["trunk"]]) - 90.0
    if loads:
        jrf = {joint: _joint_reaction_force(setup, hist, joint) / LIMBS for joint in JRF_JOINTS}
    else:
        jrf = {joint: np.full(hist.t.size, np.nan) for joint in JRF_JOINTS}
    bending = {bone: hist.reactions[:, c(weld), 2] / LIMBS for bone, weld in WELDS.items()}
    torque = {j: hist.actuator[:, i, ACTD_TORQUE] / LIMBS for i, j in enumerate(index.actuators)}
    switches = [dict(s, contact=index.contacts[s["index"]]) if s["kind"].startswith("contact") else dict(s)
                for s in traj.switches]
    return LandingResult(
        model_number=setup.model_number, vault=setup.vault, t=traj.t, vgrf=vgrf, hgrf=d * hgrf, angles=angles,
        jrf=jrf, bending_moment=bending, joint_torque=torque,
        n_steps=traj.n_steps, n_rhs=traj.n_rhs, wall_time_s=traj.wall_time_s, switches=switches, histories=hist,
        index=index, model=setup.model, integrator=traj.integrator(),
    )
