"""Generate the bundled demonstration whole vault (GENERATED, NOT RECORDED).

``demo:whole-vault`` is one truth simulation of a handspring front vault from
the hands' touchdown on the table through the post-flight to 100 ms on the mat,
measured as a lab would (docs/demo-trials.md, "Demonstration whole vault"):

1. the demonstration gymnast (``demo:subject``) in both models, so mass and
   inertia agree;
2. table contact: demo:vault-L1's joint histories and touchdown
   (:mod:`handspring.trials.demo_vault`) on its truth model (two-state
   friction with the Table 1 parameters plus skin-shear compliance);
3. post-flight: from take-off each joint comes to rest within
   :data:`SETTLE_S` (a quintic from its take-off angle, rate and acceleration),
   holds, then moves to its landing posture (:data:`LANDING_POSTURE`: Table
   A7's forward-vault hip and knee, the arms raised forwards, the hand in line
   with the forearm) by a smooth step over :data:`PREPARATION` of the
   ballistic flight time, still flexing the hips and knees at the touchdown;
   the angular momentum about the CoM is conserved throughout;
4. landing: Model 3 with the truth landing of :mod:`handspring.trials.demo_landing`
   (its mat, moment arms, wobbling-mass rotation, foot friction and the
   forward-vault activations);
5. what a lab measures, with the noise of the demo vaults and landings: joint
   angles at 480 Hz from before touchdown to the end of the landing, the
   contact's measured histories and outcome, the recorded pose (trunk angle,
   CoM) through contact and flight, the flight time, the trunk's rotation in
   the air and the CoM velocity at the mat touchdown, and the landing's plate
   forces (1 000 Hz) and landing-model joint angles (250 Hz) as a landing
   trial (``whole-vault-landing/landing.toml``).

Run ``python -m handspring.trials.demo_whole_vault OUT_DIR`` to regenerate it
(seeded, reproducible).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from handspring.integrate.simulate import SimulationOptions
from handspring.models.flight import RecordedFlight, ballistic_flight_time, simulate_flight
from handspring.models.landing import simulate_landing
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault import SkinCompliance, setup_vault, simulate_vault
from handspring.models.vault_parameters import default_parameters
from handspring.models.whole_vault import LANDING_VAULT, landing_touchdown
from handspring.subject.demo_subject import DEMO_SUBJECT, resolve_subject
from handspring.subject.subject_file import apply_to_landing, apply_to_vault
from handspring.trials import demo_landing, demo_vault
from handspring.trials.demo_vault import LEAD_IN, NOISE, SAMPLE_RATE, TRUTH_OPTIONS, smooth_step
from handspring.trials.landing_trial import ANGLE_NAMES, LandingTrial, save_landing_trial
from handspring.trials.vault_trial import InitialState, MeasuredOutcome, VaultTrial, save_vault_trial

NAME = "whole-vault"
LANDING_DIR = "whole-vault-landing"  # the measured landing, beside the trial
CONTACT = demo_vault.DEMOS["vault-L1"]
SEED = 20261225
SETTLE_S = 0.12  # s after take-off in which each joint comes to rest
# vault-trial conventions (deg): hip 198 = Table A7's 162 (landing convention, 360 minus), knee 143;
# shoulder 215 raises the arms about 35° in front of the trunk line; the wrist straight
LANDING_POSTURE = {"wrist": 180.0, "shoulder": 215.0, "hip": 198.0, "knee": 143.0}
PREPARATION = (0.55, 1.1)  # fractions of the ballistic flight time: the landing posture's smooth step
AFTER_TOUCHDOWN_S = 0.15  # s of kinematics past the mat touchdown (the landing's 100 ms and spline margin)
FLIGHT_NOISE = {"time_s": 1.0 / SAMPLE_RATE, "rotation_deg": 1.0}


def _quintic_to_rest(t, t0: float, span: float, q0: float, v0: float, a0: float, q1: float) -> np.ndarray:
    """q0, rate v0, acceleration a0 at t0 to q1 at rest (zero rate and acceleration) at t0 + span."""
    T = span
    system = np.array([[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4], [6 * T, 12 * T**2, 20 * T**3]])
    rhs = np.array([q1 - (q0 + v0 * T + 0.5 * a0 * T * T), -(v0 + a0 * T), -a0])
    c3, c4, c5 = np.linalg.solve(system, rhs)
    s = np.clip(np.asarray(t) - t0, 0.0, T)
    return q0 + v0 * s + 0.5 * a0 * s * s + c3 * s**3 + c4 * s**4 + c5 * s**5


def whole_vault_angles(t: np.ndarray, t_free: float, flight_time: float) -> dict[str, np.ndarray]:
    """Noise-free joint angles (rad) at ``t`` (s): the contact's until ``t_free`` (s, the truth's
    take-off), then the flight's motion of the module docstring over ``flight_time`` (s)."""
    contact = demo_vault.joint_angles(CONTACT, t)
    h = 1e-5
    around = demo_vault.joint_angles(CONTACT, np.array([t_free - h, t_free, t_free + h]))
    start, end = (t_free + f * flight_time for f in PREPARATION)
    step = smooth_step((t - start) / (end - start))
    out = {}
    for joint, values in contact.items():
        qm, q0, qp = around[joint]
        v0, a0 = (qp - qm) / (2 * h), (qp - 2 * q0 + qm) / h**2
        rest = q0 + 0.5 * v0 * SETTLE_S
        flight = _quintic_to_rest(t, t_free, SETTLE_S, q0, v0, a0, rest)
        flight = flight + step * (math.radians(LANDING_POSTURE[joint]) - rest)
        out[joint] = np.where(t <= t_free, values, flight)
    return out


def _trial(t, angles, initial) -> VaultTrial:
    return VaultTrial(name=NAME, kind="whole-vault", origin="generated", initial=initial, time=t, joint_angles=angles)


def demo_gymnast():
    """(vault parameters, landing parameters) of the demonstration gymnast."""
    person = resolve_subject(DEMO_SUBJECT)
    return (apply_to_vault(default_parameters("two-state"), person),
            apply_to_landing(default_landing_parameters(), person))


def simulate_truth(vault_params, landing_params):
    """(noise-free trial, contact, flight, landing, landing setup) of the truth whole vault."""
    t = np.arange(-round(LEAD_IN * SAMPLE_RATE), round(demo_vault.DURATION * SAMPLE_RATE) + 1) / SAMPLE_RATE
    first = _trial(t, demo_vault.joint_angles(CONTACT, t), InitialState(
        time=0.0, com_position=(0.0, 1.0), com_velocity=(0.0, 0.0), trunk_angle=0.0, trunk_angular_velocity=0.0))
    initial = demo_vault.initial_at_touchdown(first, vault_params, CONTACT)
    first = first.model_copy(update={"initial": initial})
    takeoff = _truth_contact(first, vault_params).takeoff
    t_free, flight_time = float(takeoff["time"]), ballistic_flight_time(takeoff, vault_params)
    t_end = t_free + flight_time * PREPARATION[1] + AFTER_TOUCHDOWN_S
    t = np.arange(-round(LEAD_IN * SAMPLE_RATE), round(t_end * SAMPLE_RATE) + 1) / SAMPLE_RATE
    trial = _trial(t, whole_vault_angles(t, t_free, flight_time), initial)
    contact = _truth_contact(trial, vault_params)
    flight = simulate_flight(contact, vault_params, TRUTH_OPTIONS, preparation=RecordedFlight(trial, None))
    truth_landing = demo_landing.truth_parameters(landing_params)
    setup = landing_touchdown(flight, truth_landing, 3, demo_landing.truth_activations(truth_landing, LANDING_VAULT),
                              friction=demo_landing.TRUTH_FRICTION,
                              wobble_rotation=demo_landing.wobble_rotation_springs(truth_landing))
    options = SimulationOptions(rtol=1e-9, atol=1e-11, tolerance_time_scale=1.0, stop_at_takeoff=False,
                                output_dt=1.0 / demo_landing.FORCE_RATE)
    landing = simulate_landing(setup.params, LANDING_VAULT, 3, setup=setup, options=options)
    return trial, contact, flight, landing


def _truth_contact(trial, params):
    return simulate_vault(trial, params, TRUTH_OPTIONS,
                          setup=setup_vault(trial, params, smoothing_deg=None, skin=SkinCompliance()))


def _pose(contact, flight, t, rng) -> dict:
    """Trunk angle θ_OR (rad) and CoM position (m) from the initial instant to the mat touchdown."""
    hc, hf = contact.histories, flight.histories
    trunk_c = hc.frame_angle[:, contact.index.frames["upper_trunk"]] + math.pi
    trunk_f = hf.frame_angle[:, flight.setup.index.frames["upper_trunk"]] + math.pi
    times = np.concatenate([hc.t, hf.t])
    order = np.argsort(times, kind="stable")
    return demo_vault.pose_series(times[order], np.concatenate([trunk_c, trunk_f])[order],
                                  np.concatenate([hc.com, hf.com])[order], t, flight.touchdown_time, rng)


def _flight_outcome(flight, rng) -> dict:
    """Flight time (± one camera frame), the trunk's rotation in the air and the CoM velocity at the
    mat touchdown, as measured."""
    v = flight.histories.com[-1, 2:]
    return {"flight_time": flight.duration_s + FLIGHT_NOISE["time_s"] * rng.uniform(-1.0, 1.0),
            "flight_rotation": math.radians(flight.rotation_deg + rng.normal(0.0, FLIGHT_NOISE["rotation_deg"])),
            "landing_com_velocity": tuple(v + rng.normal(0.0, NOISE["velocity"], 2))}


def make_demo(rng) -> tuple[VaultTrial, LandingTrial]:
    """The measured whole-vault trial and its measured landing."""
    vault_params, landing_params = demo_gymnast()
    clean, contact, flight, landing = simulate_truth(vault_params, landing_params)
    t = np.asarray(clean.time)
    noisy = {j: v + rng.normal(0.0, math.radians(NOISE["angle_deg"]), v.size) for j, v in clean.joint_angles.items()}
    contact_part = demo_vault.measured_trial(NAME, contact, clean, rng)
    outcome = contact_part.measured.model_dump() | _flight_outcome(flight, rng)
    histories = {k: v for k, v in contact_part.measured_histories.items() if k in ("shoulder_displacement",
                 "table_angle", "fingertip_tangential")}
    trial = VaultTrial(
        name=NAME, kind="whole-vault", origin="generated",
        description=("demonstration handspring front vault, table contact to landing (generated): GENERATED by "
                     "handspring.trials.demo_whole_vault from one truth simulation (the demonstration gymnast; "
                     "two-state friction + skin shear on the table; the truth landing model on the mat) with "
                     "measurement noise; not a recorded performance"),
        initial=clean.initial, time=t, joint_angles=noisy,
        measured_histories={**histories, **_pose(contact, flight, t, rng)},
        measured=MeasuredOutcome(**outcome), landing_file=f"{LANDING_DIR}/landing.toml")
    measured = demo_landing.measured_landing(landing, _landing_base(landing), rng)
    measured = LandingTrial(**{**measured.__dict__, "name": f"{NAME}-landing", "description": (
        "the landing of demo:whole-vault on the mat (forward-rotating, 3.9 m/s forwards at touchdown): GENERATED "
        "by handspring.trials.demo_whole_vault from the truth landing model with measurement noise; its touchdown "
        "conditions are the whole vault's, not Table A7's; not a recorded performance")})
    return trial, measured


def _landing_base(landing) -> LandingTrial:
    """The sample times of a landing measurement: plates at 1 000 Hz, cameras at 250 Hz."""
    tk = np.arange(0.0, landing.t[-1] + 1e-9, 1.0 / demo_landing.KINEMATIC_RATE)
    return LandingTrial(name=f"{NAME}-landing", vault=LANDING_VAULT, origin="generated", description="",
                        force_time=np.asarray(landing.t), vgrf=np.zeros(landing.t.size),
                        hgrf=np.zeros(landing.t.size), kinematics_time=tk,
                        angles={a: np.zeros(tk.size) for a in ANGLE_NAMES})


def generate(out_dir: Path, overwrite: bool = True) -> list[Path]:
    """Write the whole-vault trial (TOML + CSV) and its landing (TOML + two CSV) into ``out_dir``."""
    trial, landing = make_demo(np.random.default_rng(SEED))
    (out_dir / LANDING_DIR).mkdir(parents=True, exist_ok=True)
    return [save_vault_trial(trial, out_dir / f"{NAME}.toml", overwrite=overwrite),
            save_landing_trial(landing, out_dir / LANDING_DIR / "landing.toml", overwrite=overwrite)]


if __name__ == "__main__":  # pragma: no cover - maintenance script
    for path in generate(Path(sys.argv[1] if len(sys.argv) > 1 else "src/handspring/data/trials")):
        print("wrote", path)
