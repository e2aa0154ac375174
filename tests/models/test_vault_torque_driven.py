"""Any vault joint can be torque-driven instead of angle-driven (the coming
torque-driven vault): the joint becomes free, moved by extensor/flexor torque
generators; everything else follows the trial."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from handspring.actuators.torque_generator import TG_PARAMETERS, max_voluntary_torque
from handspring.common.errors import InputError
from handspring.engine.kinematics import group_momentum
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault import TorqueDrive, build_spec, setup_vault, simulate_vault
from handspring.models.vault_gymnast import JOINT_OFFSETS, dependent_tables
from handspring.models.vault_parameters import default_parameters
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

STRENGTH = default_landing_parameters()  # subject-specific strength of the landing paper, as a stand-in


def drive(joint, level=0.3):
    return TorqueDrive(extensor=tuple(STRENGTH.torque_generator_row(joint, "extensor")),
                       flexor=tuple(STRENGTH.torque_generator_row(joint, "flexor")),
                       extensor_activation=(level, 0.0, level, 0.1), flexor_activation=(level, 0.0, level, 0.1),
                       multiplier=2.0)


@pytest.fixture(scope="module")
def trial():
    return load_vault_trial(resolve_trial("demo:vault-L2"))


@pytest.fixture(scope="module")
def knee_driven(trial):
    params = default_parameters("two-state")
    return setup_vault(trial, params, torque_driven={"knee": drive("knee")}), params


def test_torque_driven_joint_is_free_and_starts_at_the_recorded_angle(trial, knee_driven):
    """The knee becomes a free coordinate, starting at the trial's knee angle and
    rate; the CoM and trunk initial conditions are still reproduced."""
    setup, _ = knee_driven
    assert "knee" in setup.index.free
    splines = trial.joint_splines(math.radians(0.3))
    from handspring.engine.ppoly import ppoly_eval3

    q, qd, _ = ppoly_eval3(*splines["knee"], trial.initial.time)
    n = setup.model.n_free
    col = setup.index.free_column("knee")
    assert setup.y0[col] == pytest.approx(q + JOINT_OFFSETS["knee"], abs=1e-12)
    assert setup.y0[n + col] == pytest.approx(qd, abs=1e-12)
    from handspring.engine.data import make_data
    from handspring.models.vault import kinematics_at

    data = make_data(setup.model)
    kinematics_at(setup.model, data, trial.initial.time, setup.y0)
    x, y, vx, vy, _, _ = group_momentum(setup.model, data, setup.gymnast_frames)
    assert [x, y, vx, vy] == pytest.approx([*trial.initial.com_position, *trial.initial.com_velocity], abs=1e-9)


def test_torque_driven_contact_runs_and_the_actuator_moves_the_knee(trial, knee_driven):
    """The contact simulates to take-off; the knee's generalised force balance
    holds with the actuator torque 2·(a_e T_e - a_f T_f) (free-coordinate
    residual ~0), and the knee no longer follows the recorded angle exactly."""
    setup, params = knee_driven
    result = simulate_vault(trial, params, setup=setup)
    assert 0.05 < result.contact_time < 0.4
    h = result.histories
    k = setup.index.coord("knee")
    theta = np.degrees(h.q[:, k]) + 180.0
    omega = np.degrees(h.qd[:, k])
    row_e = np.array(drive("knee").extensor)
    row_f = np.array(drive("knee").flexor)
    torque = 2 * 0.3 * np.array([max_voluntary_torque(a, w, row_e) - max_voluntary_torque(a, -w, row_f)
                                 for a, w in zip(theta, omega, strict=True)])
    assert np.abs(h.tau[:, k]).max() < 1e-6 * max(1.0, np.abs(torque).max())
    recorded = np.interp(h.t, trial.time, trial.joint_angles["knee"]) + JOINT_OFFSETS["knee"]
    assert np.abs(h.q[:, k] - recorded).max() > math.radians(0.5)


def test_trunk_flexion_follows_the_recorded_hip_when_the_hip_is_torque_driven(trial):
    """With the hip free, trunk flexion is f(recorded hip angle(t)), not f of the
    simulated hip."""
    params = default_parameters("two-state")
    spec = build_spec(trial, params, torque_driven={"hip": drive("hip")})
    from handspring.engine.ppoly import ppoly_eval3
    from handspring.spec import TimeFunction

    driver = spec.drivers["trunk_flexion"]
    assert isinstance(driver, TimeFunction)
    _, b, c = dependent_tables(spec, params.gymnast)["trunk_flexion"]
    for t in (0.02, 0.1, 0.2):
        hip = np.interp(t, trial.time, trial.joint_angles["hip"]) + JOINT_OFFSETS["hip"]
        assert ppoly_eval3(driver.breaks, driver.coefs, t)[0] == pytest.approx(ppoly_eval3(b, c, hip)[0], abs=2e-4)


def test_unknown_joint_is_refused(trial):
    """Only the four recorded joints can be torque-driven."""
    with pytest.raises(InputError, match="elbow"):
        build_spec(trial, default_parameters("two-state"), torque_driven={"elbow": drive("knee")})


def test_a_torque_driven_hip_is_held_by_its_end_stop(trial):
    """Hip extensors and flexors held at 0.3 throw the legs back over the hips on the table:
    without an end stop the hip hyperextends about 80° (a < -75°, a = the vault tree
    coordinate, Anderson & Pandy's hip angle); with the landing parameters' stop (lower
    -40°, both legs: τ = 2·k3·exp(k4·(a - lower))) the hyperextension stays below 60°,
    where the stop's torque exceeds what both hip flexors can give (2 × 0.3 × T_max)."""
    from handspring.models.vault_technique import constant_technique, torque_drives

    params = default_parameters("two-state")
    stopped = torque_drives(constant_technique(["hip"], trial.initial.time), STRENGTH)["hip"]
    limit = STRENGTH.joint_limits.hip
    assert stopped.end_stop == limit
    lowest = {}
    for name, drive in (("stopped", stopped), ("free", dataclasses.replace(stopped, end_stop=None))):
        setup = setup_vault(trial, params, torque_driven={"hip": drive})
        result = simulate_vault(trial, params, setup=setup)
        lowest[name] = float(result.histories.q[:, setup.index.coord("hip")].min())
    assert lowest["free"] < math.radians(-75.0)
    assert limit.lower - math.radians(20.0) < lowest["stopped"] < limit.lower
    stop_torque = 2.0 * limit.k3 * math.exp(limit.k4 * (lowest["stopped"] - limit.lower))
    t_max = STRENGTH.torque_generator_row("hip", "flexor")[TG_PARAMETERS.index("Tmax")]
    assert stop_torque > 2.0 * 0.3 * t_max
