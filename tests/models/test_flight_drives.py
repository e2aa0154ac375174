"""What moves the joints in the air: a whole-vault trial's own angles (RecordedFlight) or
torque generators (FlightTorques).

Physics checked (demo:whole-vault, the demonstration gymnast):
* following the trial, the joints move on across the take-off without a jump in angle
  or rate; the CoM stays on its parabola and the angular momentum about it constant to
  the integrator's tolerance while the joints move, and the joints' motion turns the
  trunk through a different angle than locked joints do (a planar chain's "cat twist");
* a trial whose kinematics end before the feet reach the mat is refused, naming it;
* torque-driven joints in the air: internal torques leave the angular momentum and the
  parabola as they were, and the joint moves;
* the end stops' angle is the vault's tree coordinate (hip and knee, both conventions);
* at the switch to the landing model the flight's joint rates carry over: the knee's
  relative rate (shank minus thigh) is the same in both models.
"""

import math

import numpy as np
import pytest

from handspring.common.errors import InputError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import FR_OMEGA, make_data
from handspring.integrate.simulate import SimulationOptions
from handspring.models.flight import FlightTorques, RecordedFlight, simulate_flight
from handspring.models.landing import ANGLE_MAP, LIMIT_ANGLES, landing_kinematics
from handspring.models.vault import setup_vault, simulate_vault
from handspring.models.vault_gymnast import JOINT_OFFSETS
from handspring.models.vault_technique import REVERSED_JOINTS, constant_technique, torque_drives
from handspring.models.whole_vault import flight_posture_rates, landing_touchdown
from handspring.trials.demo_whole_vault import demo_gymnast
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

pytest.importorskip("yeadon")
TOL = 10 * SimulationOptions().rtol


@pytest.fixture(scope="module")
def gymnast():
    return demo_gymnast()


@pytest.fixture(scope="module")
def trial():
    return load_vault_trial(resolve_trial("demo:whole-vault"))


@pytest.fixture(scope="module")
def recorded(gymnast, trial):
    vault, _ = gymnast
    contact = simulate_vault(trial, vault)
    return contact, simulate_flight(contact, vault, preparation=RecordedFlight(trial)), simulate_flight(contact, vault)


def _momentum_and_parabola_hold(flight, takeoff):
    h = flight.histories
    t = h.t - h.t[0]
    assert np.max(np.abs(h.angular_momentum - takeoff["angular_momentum"])) < TOL * abs(takeoff["angular_momentum"])
    assert np.max(np.abs(h.com[:, 2] - takeoff["com_velocity"][0])) < TOL * abs(takeoff["com_velocity"][0])
    assert np.max(np.abs(h.com[:, 3] - (takeoff["com_velocity"][1] - 9.81 * t))) < TOL * 9.81


def test_recorded_joints_move_on_across_the_take_off(recorded):
    contact, flight, _ = recorded
    at_takeoff = contact.takeoff_sample
    for joint in ("wrist", "shoulder", "hip", "knee"):
        c, f = contact.index.coord(joint), flight.setup.index.coord(joint)
        assert flight.histories.q[0, f] == pytest.approx(at_takeoff.q[0, c], abs=1e-12)
        assert flight.histories.qd[0, f] == pytest.approx(at_takeoff.qd[0, c], abs=1e-9)
    knee = flight.setup.index.coord("knee")
    assert np.ptp(flight.histories.q[:, knee]) > math.radians(20.0)  # the knees flex to land


def test_moving_joints_keep_momentum_and_turn_the_trunk(recorded):
    """The trunk's course differs from the locked flight's by degrees, the momentum being the same."""
    contact, flight, locked = recorded
    _momentum_and_parabola_hold(flight, contact.takeoff)
    n = min(flight.histories.t.size, locked.histories.t.size) - 1  # the last sample is each touchdown
    assert np.array_equal(flight.histories.t[:n], locked.histories.t[:n])
    trunk = flight.setup.index.frames["upper_trunk"]
    turned = flight.histories.frame_angle[:n, trunk] - locked.histories.frame_angle[:n, trunk]
    assert np.max(np.abs(np.degrees(turned))) > 5.0


def test_kinematics_that_end_in_the_air_are_refused(gymnast, trial):
    vault, _ = gymnast
    short = trial.model_copy(update={"time": trial.time[:300], "joint_angles": {
        j: v[:300] for j, v in trial.joint_angles.items()}, "measured_histories": {}})
    contact = simulate_vault(short, vault)
    with pytest.raises(InputError, match="before any foot reaches the mat") as info:
        simulate_flight(contact, vault, preparation=RecordedFlight(short))
    assert info.value.field == "kinematics" and "whole-vault" in str(info.value.source)


def test_torque_driven_joints_in_the_air_keep_momentum(gymnast, trial):
    vault, strength = gymnast
    drives = torque_drives(constant_technique(["knee"], trial.initial.time), strength)
    contact = simulate_vault(trial, vault, setup=setup_vault(trial, vault, torque_driven=drives))
    flight = simulate_flight(contact, vault, torques=FlightTorques(drives))
    _momentum_and_parabola_hold(flight, contact.takeoff)
    knee = flight.setup.index.coord("knee")
    assert flight.histories.qd[0, knee] == pytest.approx(contact.takeoff_sample.qd[0, contact.index.coord("knee")])
    assert np.ptp(flight.histories.q[:, knee]) > math.radians(5.0)


@pytest.mark.parametrize("joint", ["hip", "knee"])
def test_the_end_stop_angle_is_the_tree_coordinate(joint):
    """Vault tree q = θ_trial - 180°; θ_landing = 360° - θ_trial for the hip (Table A3's side),
    θ_trial for the knee; the landing model's end-stop angle a = s·(θ_landing - origin)."""
    sign, origin = LIMIT_ANGLES[joint]
    for q in np.radians([-60.0, -10.0, 0.0, 25.0, 90.0]):
        theta_trial = math.degrees(q - JOINT_OFFSETS[joint])
        theta_landing = 360.0 - theta_trial if joint in REVERSED_JOINTS else theta_trial
        assert math.radians(sign * (theta_landing - origin)) == pytest.approx(q, abs=1e-12)
    assert ANGLE_MAP[joint]  # the landing model names the joint


def test_the_landing_takes_the_flights_joint_rates(gymnast, recorded):
    _, landing_params = gymnast
    _, flight, _ = recorded
    rates = flight_posture_rates(flight)
    assert abs(rates["shank"] - rates["thigh"]) > 5.0  # the knees are still flexing at touchdown
    setup = landing_touchdown(flight, landing_params, 3)
    data = make_data(setup.model)
    landing_kinematics(setup.model, data, setup.y0)
    omega = {b: math.degrees(data.frame[setup.index.frames[f"{b}_proximal"], FR_OMEGA]) for b in ("thigh", "shank")}
    s = flight.setup
    fd = make_data(s.model)
    forward_kinematics(s.model, fd, flight.touchdown_time, flight.touchdown_state)
    flight_omega = {b: math.degrees(fd.frame[s.index.frames[b], FR_OMEGA]) for b in ("thighs", "shanks")}
    assert omega["shank"] - omega["thigh"] == pytest.approx(flight_omega["shanks"] - flight_omega["thighs"], abs=1e-4)
