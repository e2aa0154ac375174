"""Generate the bundled demonstration vault trials (GENERATED, NOT RECORDED).

The papers publish no recorded data, so ``demo:vault-L1`` … ``L3`` are made
here (MODELS.md §3):

1. smooth joint-angle histories for a handspring contact (shoulder, wrist,
   hip, knee; θ - 180° conventions of :mod:`handspring.models.vault_gymnast`),
   different for each trial: the arms rotate over the hands (the wrist angle
   falls from about 150° to about 100°), the shoulder angle closes by about
   10° and opens again, the hips extend from a slight arch, and the palm's
   push-off lifts the hand at the end;
2. an elite handspring touchdown (docs/demo-trials.md, "Demonstration vaults"):
   CoM velocity about 5 m/s forwards and 1 m/s upwards, the body rotating
   forwards at 265-285 °/s, the palm tilted 3-4° fingers up, its base 2 mm
   above the table, so the palm base lands first and the knuckle and the
   fingertip follow 2-7 ms later. The joint histories were chosen (by a
   search on the truth model, not repeated here) so that the truth leaves
   the table as elite handspring vaults do: about 3.5-3.8 m/s forwards and
   2.2-2.5 m/s upwards, rotating forwards at 250-300 °/s after 0.19-0.21 s
   of contact;
3. a *truth* simulation richer than either friction implementation:
   two-state Coulomb friction with the Table 1 parameters **plus a
   tangential skin-shear compliance** between contact patch and palm
   (:class:`~handspring.models.vault.SkinCompliance`), so no fitted model
   equals the truth;
4. what a lab measures, with noise added: joint angles (SD 0.3°) at 480 Hz,
   shoulder displacement (SD 2 mm), table angle (SD 0.05°), fingertip
   tangential displacement (SD 1 mm), take-off velocities (SD 0.03 m/s),
   trunk angle (SD 0.3°) and angular velocity (SD 3°/s), contact time
   (± one 480 Hz frame), maximum depressions (SD 0.3 mm);
5. the recorded whole-body pose from the initial instant to take-off, for
   drawing the recorded figure (``handspring animate --vs``): trunk angle
   θ_OR (SD 0.3°) and CoM position (SD 3 mm). Its noise comes from a
   separate generator (seed ``[SEED, 1]``), so adding it left every other
   number of the files unchanged.

Run ``python -m handspring.trials.demo_vault OUT_DIR`` to regenerate them;
the seed is fixed so the files are reproducible.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handspring.engine.data import CT_GAP, FR_ANGLE, make_data
from handspring.engine.kinematics import group_momentum
from handspring.integrate.simulate import SimulationOptions
from handspring.models.vault import (
    GYMNAST_BODIES,
    SkinCompliance,
    build_spec,
    kinematics_at,
    setup_vault,
    simulate_vault,
    wrap_angle,
)
from handspring.models.vault_parameters import default_parameters
from handspring.spec import compile_model
from handspring.trials.vault_trial import InitialState, MeasuredOutcome, VaultTrial, save_vault_trial

SAMPLE_RATE = 480.0  # Hz, the paper's Vicon rate
DURATION = 0.5  # s of kinematics from the initial instant
LEAD_IN = 0.05  # s of kinematics before it, so spline end effects stay outside the simulation
SEED = 20101
POSE_SEED = [SEED, 1]  # the pose columns' own generator: the shared one's draws stay as they were
TRUTH_OPTIONS = SimulationOptions(tolerance_time_scale=1.0)  # atol 1e-8 on every state, as the bundled files


@dataclass(frozen=True)
class DemoKinematics:
    """One generated handspring contact.

    Joint angles (deg) at t (s): wrist w0 + w1·t + w2·t² plus the palm's push-off, ``push``
    degrees joined smoothly over PUSH_DURATION from ``push_start`` (s); shoulder and hip
    quadratics (value, rate, quadratic term); knee constant. Touchdown: the CoM velocity
    (m/s), the trunk's angular velocity (deg/s, negative forwards) and the hand's tilt (deg,
    positive fingers up: the palm base touches first)."""

    wrist: tuple[float, float, float]
    push: tuple[float, float]  # degrees, start (s)
    shoulder: tuple[float, float, float]
    hip: tuple[float, float, float]
    knee: float
    com_velocity: tuple[float, float]
    trunk_angular_velocity: float
    hand_tilt: float
    description: str


PUSH_DURATION = 0.06  # s over which the palm's push-off adds to the wrist angle
GAP = 0.002  # m: the lowest hand point above the table at the initial instant
DEMOS = {
    "vault-L1": DemoKinematics((155.0, -53.3, -1300.0), (0.6, 0.075), (156.2, -198.7, 1048.8), (187.8, -284.5, 1409.1),
                               178.0, (5.2, 1.2), -263.4, 2.7, "demonstration handspring contact 1 (generated)"),
    "vault-L2": DemoKinematics((141.0, -91.4, -754.4), (34.6, 0.099), (176.2, -225.9, 866.3), (188.0, -298.3, 1187.3),
                               178.0, (4.8, 0.9), -282.8, 3.0, "demonstration handspring contact 2 (generated)"),
    "vault-L3": DemoKinematics((153.5, 21.9, -1235.0), (-4.6, 0.024), (157.1, -246.1, 1194.1), (184.5, -292.8, 1319.5),
                               178.0, (5.0, 1.05), -289.8, 4.0, "demonstration handspring contact 3 (generated)"),
}
NOISE = {"angle_deg": 0.3, "shoulder_m": 0.002, "table_deg": 0.05, "fingertip_m": 0.001,
         "velocity": 0.03, "trunk_deg": 0.3, "trunk_rate_deg": 3.0, "depression_m": 0.0003, "com_m": 0.003}


def smooth_step(u):
    """0 to 1 over u in [0, 1] with zero first and second derivatives at both ends (quintic)."""
    u = np.clip(u, 0.0, 1.0)
    return u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)


def joint_angles(k: DemoKinematics, t: np.ndarray) -> dict:
    """Noise-free joint angles (rad) at times t (s)."""
    def quadratic(c):
        return c[0] + c[1] * t + c[2] * t * t

    push = k.push[0] * smooth_step((t - k.push[1]) / PUSH_DURATION)
    deg = {"wrist": quadratic(k.wrist) + push, "shoulder": quadratic(k.shoulder), "hip": quadratic(k.hip),
           "knee": k.knee + 0.0 * t}
    return {j: np.radians(v) for j, v in deg.items()}


def initial_at_touchdown(trial: VaultTrial, params, k: DemoKinematics) -> InitialState:
    """The initial instant of demo ``k``: the hand tilted ``k.hand_tilt`` fingers up, its lowest
    point GAP above the table (the CoM position and trunk angle follow from the joint angles),
    the CoM velocity and trunk angular velocity as ``k`` gives them."""
    model, index = compile_model(build_spec(trial, params))
    y = np.zeros(2 * model.n_free)
    y[index.free_column("hand_angle")] = math.radians(k.hand_tilt)
    data = make_data(model)
    kinematics_at(model, data, trial.initial.time, y)
    y[index.free_column("hand_y")] = GAP - data.contact[:, CT_GAP].min()
    kinematics_at(model, data, trial.initial.time, y)
    frames = np.array([index.frames[b] for b in GYMNAST_BODIES], np.int64)
    x, yy, _, _, _, _ = group_momentum(model, data, frames)
    trunk = index.frames["upper_trunk"]
    return InitialState(time=trial.initial.time, com_position=(x, yy), com_velocity=k.com_velocity,
                        trunk_angle=wrap_angle(float(data.frame[trunk, FR_ANGLE] + math.pi)),
                        trunk_angular_velocity=math.radians(k.trunk_angular_velocity))


def make_demo_trial(name: str, k: DemoKinematics, rng: np.random.Generator,
                    pose_rng: np.random.Generator | None = None) -> VaultTrial:
    """Simulate the truth model for one demo and return the 'measured' trial.

    ``rng`` draws the noise of the joint angles, measured histories and
    outcome; ``pose_rng`` (None: noise-free) that of the recorded pose."""
    params = default_parameters("two-state")
    t = np.arange(-round(LEAD_IN * SAMPLE_RATE), round(DURATION * SAMPLE_RATE) + 1) / SAMPLE_RATE
    clean = joint_angles(k, t)
    placeholder = InitialState(time=0.0, com_position=(0.0, 1.0), com_velocity=(0.0, 0.0), trunk_angle=0.0,
                               trunk_angular_velocity=0.0)
    trial = VaultTrial(name=name, origin="generated", initial=placeholder, time=t, joint_angles=clean)
    trial = trial.model_copy(update={"initial": initial_at_touchdown(trial, params, k)})
    truth = simulate_vault(trial, params, TRUTH_OPTIONS,
                           setup=setup_vault(trial, params, smoothing_deg=None, skin=SkinCompliance()))
    noisy = {j: v + rng.normal(0.0, math.radians(NOISE["angle_deg"]), v.size) for j, v in clean.items()}
    pose = _pose_histories(truth, t, NoNoise() if pose_rng is None else pose_rng)
    return VaultTrial(
        name=name, origin="generated",
        description=f"{k.description}: GENERATED by handspring.trials.demo_vault from a truth model "
                    "(two-state friction + skin shear compliance) with measurement noise; not a recorded performance",
        initial=trial.initial, time=t, joint_angles=noisy,
        measured_histories={**_measured_histories(truth, t, rng), **pose},
        measured=_measured_outcome(truth, rng),
    )


class NoNoise:
    """Stands in for a numpy Generator where a trial must be noise-free (normal → 0, uniform → 0)."""

    def normal(self, loc=0.0, scale=1.0, size=None):
        return np.zeros(size) + loc if size is not None else float(loc)

    def uniform(self, low=0.0, high=1.0, size=None):
        return np.zeros(size) if size is not None else 0.0


def measured_trial(name: str, truth, base: VaultTrial, rng=None) -> VaultTrial:
    """The trial a lab would record of ``truth`` (a VaultResult of ``base``'s initial
    state and joint angles): measured histories and outcome, with the demo noise
    drawn from ``rng``, or none if ``rng`` is None (identifiability tests)."""
    rng = rng or NoNoise()
    t = np.asarray(base.time)
    histories = _measured_histories(truth, t, rng)
    outcome = _measured_outcome(truth, rng)
    return VaultTrial(name=name, origin="generated", description=f"{name}: GENERATED by simulation, noise-free"
                      if isinstance(rng, NoNoise) else f"{name}: GENERATED by simulation with noise",
                      initial=base.initial, time=t, joint_angles=base.joint_angles,
                      measured_histories={**histories, **_pose_histories(truth, t, rng)}, measured=outcome)


def _measured_histories(truth, t, rng) -> dict:
    h = truth.histories
    idx = truth.index
    inside = (t >= truth.touchdown_time) & (t <= truth.takeoff["time"])
    fingertip = idx.contacts.index("fingertip")
    s_tip = h.s[:, fingertip] - np.interp(truth.touchdown_time, h.t, h.s[:, fingertip])
    series = {
        "shoulder_displacement": (h.q[:, idx.coord("shoulder_displacement")], NOISE["shoulder_m"]),
        "table_angle": (h.q[:, idx.coord("table_angle")], math.radians(NOISE["table_deg"])),
        "fingertip_tangential": (s_tip, NOISE["fingertip_m"]),
    }
    out = {}
    for key, (values, sd) in series.items():
        v = np.interp(t, h.t, values) + rng.normal(0.0, sd, t.size)
        out[key] = np.where(inside, v, np.nan)
    return out


def _pose_histories(truth, t, rng) -> dict:
    """The recorded pose: trunk angle θ_OR (rad) and CoM position (m) at the samples ``t``
    (s) from the truth's initial instant to its take-off (NaN elsewhere), with noise."""
    h = truth.histories
    return pose_series(h.t, h.frame_angle[:, truth.index.frames["upper_trunk"]] + math.pi, h.com, t,
                       truth.takeoff["time"], rng)


def pose_series(times, trunk, com, t, t_end: float, rng) -> dict:
    """The recorded pose of a simulation sampled at ``times`` (s): its trunk angle θ_OR (rad,
    unwrapped, starting in (-π, π]) and CoM (``com[:, :2]``, m), at the samples ``t`` (s) from
    ``times[0]`` to ``t_end`` (NaN elsewhere), with the demos' noise drawn from ``rng``."""
    inside = (t >= times[0]) & (t <= t_end)
    trunk = np.unwrap(trunk)
    trunk += wrap_angle(float(trunk[0])) - trunk[0]
    series = {"trunk_angle": (trunk, math.radians(NOISE["trunk_deg"])),
              "com_x": (com[:, 0], NOISE["com_m"]), "com_y": (com[:, 1], NOISE["com_m"])}
    return {key: np.where(inside, np.interp(t, times, v) + rng.normal(0.0, sd, t.size), np.nan)
            for key, (v, sd) in series.items()}


def _measured_outcome(truth, rng) -> MeasuredOutcome:
    h = truth.histories
    tk = truth.takeoff
    tip = truth.index.contacts.index("fingertip")
    s_tip = h.s[:, tip] - np.interp(truth.touchdown_time, h.t, h.s[:, tip])
    frame = 1.0 / SAMPLE_RATE
    return MeasuredOutcome(
        contact_time=truth.contact_time + frame * rng.uniform(-1.0, 1.0),
        takeoff_com_velocity=tuple(np.array(tk["com_velocity"]) + rng.normal(0, NOISE["velocity"], 2)),
        takeoff_trunk_angle=tk["trunk_angle"] + rng.normal(0, math.radians(NOISE["trunk_deg"])),
        takeoff_trunk_angular_velocity=tk["trunk_angular_velocity"] + rng.normal(0, math.radians(NOISE["trunk_rate_deg"])),
        max_depression=tuple(np.maximum(np.max(-h.gap, axis=0) + rng.normal(0, NOISE["depression_m"], 3), 0.0)),
        max_fingertip_displacement=float(np.max(np.abs(s_tip)) + abs(rng.normal(0, NOISE["fingertip_m"]))),
    )


def generate(out_dir: Path, overwrite: bool = True) -> list[Path]:
    """Write every demo trial (TOML + CSV) into ``out_dir``."""
    rng, pose_rng = np.random.default_rng(SEED), np.random.default_rng(POSE_SEED)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [save_vault_trial(make_demo_trial(name, k, rng, pose_rng), out_dir / f"{name}.toml", overwrite=overwrite)
            for name, k in DEMOS.items()]


if __name__ == "__main__":  # pragma: no cover - maintenance script
    for path in generate(Path(sys.argv[1] if len(sys.argv) > 1 else "src/handspring/data/trials")):
        print("wrote", path)
