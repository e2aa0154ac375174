"""The technique objective: torque-driven contact joints in the whole vault, the angle
conventions of their generators, the held-landing criterion, and the score's order
(feasible < infeasible < failed)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from handspring.actuators.torque_generator import max_voluntary_torque
from handspring.common.errors import InputError
from handspring.engine.data import ACTD_EXTENSOR, ACTD_FLEXOR
from handspring.models.flight import LandingPreparation, simulate_flight
from handspring.models.vault import setup_vault, simulate_vault
from handspring.models.vault_gymnast import JOINT_OFFSETS
from handspring.models.vault_technique import constant_technique, parse_technique, technique_toml, torque_drives
from handspring.models.whole_vault import _wrap, flight_posture, simulate_whole_vault
from handspring.technique.objective import (
    FAILED_SCORE,
    INFEASIBLE_SCORE,
    TRUNK_TOUCHDOWN_DEG,
    extrapolated_com,
    parse_limits,
    preparation_from,
    technique_from,
    technique_vector,
)
from handspring.technique.optimise import technique_objective

pytest.importorskip("yeadon")


@pytest.fixture(scope="module")
def goal():
    return technique_objective("demo:vault-L1", ["hip"], flight=True)[0]


@pytest.fixture(scope="module")
def recorded(goal):
    trial, _ = goal.prepare()
    return simulate_whole_vault(trial, goal.vault_params, goal.landing_params, goal.landing_model)


def test_shoulder_and_hip_angles_are_table_a3s_measured_on_the_other_side(goal):
    """Table A3's (landing) joint angles are measured from the world directions of the
    segments (hip = trunk - thigh, shoulder = arm - trunk + 180); at a take-off the vault
    trial's shoulder and hip angles are 360° minus these (within 0.5°: trunk flexion and
    the glenohumeral slide sit between the segment lines), its knee equals them."""
    trial, _ = goal.prepare()
    contact = simulate_vault(trial, goal.vault_params)
    flight = simulate_flight(contact, goal.vault_params, preparation=None)
    phi = flight_posture(flight)
    landing = {"shoulder": _wrap(phi["arm"] - phi["trunk"] + 180.0, 0.0), "hip": _wrap(phi["trunk"] - phi["thigh"], 0.0),
               "knee": _wrap(180.0 + phi["shank"] - phi["thigh"], 0.0)}
    h, index = flight.histories, flight.setup.index
    vault = {j: math.degrees(h.q[-1, index.coord(j)] - JOINT_OFFSETS[j]) for j in landing}
    assert landing["shoulder"] == pytest.approx(360.0 - vault["shoulder"], abs=0.5)
    assert landing["hip"] == pytest.approx(360.0 - vault["hip"], abs=0.5)
    assert landing["knee"] == pytest.approx(vault["knee"], abs=1e-6)


def test_hip_generators_see_the_landing_convention_angle(goal):
    """With the hip torque-driven, each generator's torque at every sample is its activation
    times Table A3's maximum torque at θ = 360° - the trial's hip angle and at its own
    shortening velocity, +θ̇ = -(trial hip rate) for the extensor (reversed convention)."""
    trial, _ = goal.prepare()
    acts = {"hip": np.array([[0.6, 0.0, 0.6, 0.1], [0.2, 0.0, 0.2, 0.1]])}
    setup = setup_vault(trial, goal.vault_params, torque_driven=torque_drives(acts, goal.landing_params))
    result = simulate_vault(trial, goal.vault_params, setup=setup)
    h, k = result.histories, setup.index.coord("hip")
    theta = 360.0 - np.degrees(h.q[:, k] - JOINT_OFFSETS["hip"])
    rate = -np.degrees(h.qd[:, k])
    ext, flex = (np.array(goal.landing_params.torque_generator_row("hip", side)) for side in ("extensor", "flexor"))
    want_e = [0.6 * max_voluntary_torque(a, w, ext) for a, w in zip(theta, rate, strict=True)]
    want_f = [0.2 * max_voluntary_torque(a, -w, flex) for a, w in zip(theta, rate, strict=True)]
    assert h.actuator[:, 0, ACTD_EXTENSOR] == pytest.approx(want_e, rel=1e-9, abs=1e-9)
    assert h.actuator[:, 0, ACTD_FLEXOR] == pytest.approx(want_f, rel=1e-9, abs=1e-9)


def test_patched_activations_equal_a_rebuilt_model(goal):
    """A vector only rewrites the actuator table's activation columns: the whole vault equals
    the one from a model built with that technique, to the bit."""
    x = technique_vector(goal.space, {"hip": np.array([[0.3, 0.05, 0.5, 0.12], [0.9, 0.02, 0.7, 0.15]])})
    trial, patched = goal.contact_setup(x)
    built = setup_vault(trial, goal.vault_params,
                        torque_driven=torque_drives(technique_from(goal.space, x), goal.landing_params))
    assert np.array_equal(patched.model.actuator_f, built.model.actuator_f)
    a = goal.simulate(x)
    b = simulate_whole_vault(trial, goal.vault_params, goal.landing_params, goal.landing_model, contact_setup=built,
                             preparation=preparation_from(goal.space, x))
    assert a.flight.rotation_deg == b.flight.rotation_deg
    assert np.array_equal(a.landing.vgrf, b.landing.vgrf)


def test_vector_and_file_round_trip(goal):
    """technique → vector → technique, and the TOML file (with the flight table) back, exactly."""
    technique = constant_technique(["hip"], 0.0, (0.25, 0.75))
    x = technique_vector(goal.space, technique)
    assert np.array_equal(technique_from(goal.space, x)["hip"], technique["hip"])
    prep = LandingPreparation(150.0, 120.0, 0.3, 0.8)
    parsed, flight = parse_technique(__import__("tomllib").loads(technique_toml(technique, prep)), "t.toml")
    assert np.array_equal(parsed["hip"], technique["hip"]) and flight == prep


def test_preparation_is_repaired_to_a_real_step(goal):
    """End before start is swapped; a step shorter than 5 % of the flight is widened."""
    names = list(goal.space.names)
    x = goal.space.start.copy()
    x[names.index("flight.start")], x[names.index("flight.end")] = 0.8, 0.4
    prep = preparation_from(goal.space, x)
    assert (prep.start, prep.end) == (0.4, 0.8)
    x[names.index("flight.start")], x[names.index("flight.end")] = 0.99, 0.99
    prep = preparation_from(goal.space, x)
    assert prep.end == 1.0 and prep.start == pytest.approx(0.95)


def test_extrapolated_com_is_hofs(recorded):
    """XCoM = x + vₓ/√(g/l), l the CoM height above the mean foot point, at the landing's end."""
    h = recorded.landing.histories
    height = h.com[-1, 1] - h.contact_xy[-1, :, 1].mean()
    xcom, back, front = extrapolated_com(recorded.landing)
    assert xcom == pytest.approx(h.com[-1, 0] + h.com[-1, 2] / math.sqrt(9.81 / height), abs=1e-12)
    assert back < front and front - back == pytest.approx(np.ptp(h.contact_xy[-1, :, 0]))


def test_the_recorded_vault_lands_held_and_an_over_rotated_one_does_not(goal, recorded):
    """demo:vault-L1's angle-driven whole vault is a held landing (XCoM within 5 cm of the
    feet, trunk 29° back at touchdown, Table A7: 19.6°); the constant technique with the
    hip extensors nearly off (0.1) and the flexors at 0.6 rotates about 65° more and
    breaks both criteria."""
    held = goal.assess(recorded)
    assert held["feasible"], held["violations"]
    assert held["trunk_touchdown_deg"] == pytest.approx(TRUNK_TOUCHDOWN_DEG, abs=15.0)
    over = goal.components(technique_vector(goal.space, constant_technique(["hip"], 0.0, (0.1, 0.6))))
    assert over["rotation"] > held["rotation"] + 50.0
    assert not over["feasible"] and {"balance", "trunk"} <= set(over["violations"])
    assert INFEASIBLE_SCORE < over["score"] < FAILED_SCORE


def test_load_limits_make_a_vault_infeasible_by_its_relative_excess(goal, recorded):
    """A limit below a peak load scores INFEASIBLE_SCORE + load/limit - 1; a feasible vault
    scores minus its objective."""
    held = goal.assess(recorded)
    assert held["score"] == -held["rotation"]
    limit = held["loads"]["knee_jrf"] / 2
    strict = dataclasses.replace(goal, limits={"knee_jrf": limit})
    c = strict.assess(recorded)
    assert not c["feasible"] and c["violations"] == {"knee_jrf": pytest.approx(1.0)}
    assert c["score"] == pytest.approx(INFEASIBLE_SCORE + 1.0)


def test_limit_strings_are_checked():
    assert parse_limits(["knee_jrf=8000", "thigh_bending = 400"]) == {"knee_jrf": 8000.0, "thigh_bending": 400.0}
    for bad, word in (("elbow_jrf=3", "NAME=VALUE"), ("knee_jrf", "NAME=VALUE"), ("knee_jrf=lots", "not a number"),
                      ("knee_jrf=-1", "positive")):
        with pytest.raises(InputError, match=word):
            parse_limits([bad])


def test_bad_technique_files_name_the_field():
    good = {"initial": 0.2, "ramp_start_s": 0.0, "final": 0.5, "ramp_end_s": 0.1}
    for doc, field in (({"wrist": {"extensor": good, "flexor": good}}, "wrist"),
                       ({"hip": {"extensor": {**good, "final": 1.5}, "flexor": good}}, "hip.extensor.final"),
                       ({"hip": {"extensor": {**good, "ramp_end_s": -1.0}, "flexor": good}}, "hip.extensor.ramp_end_s"),
                       ({"hip": {"extensor": good}}, "hip"),
                       ({"hip": {"extensor": good, "flexor": good},
                         "flight": {"hip_deg": 150, "knee_deg": 140, "start": 0.9, "end": 0.5}}, "flight.end")):
        with pytest.raises(InputError, match=field.replace(".", r"\.")):
            parse_technique(doc, "t.toml")


def test_landing_activations_join_the_search_at_table_a8():
    """With the landing's 32 activations in the space (prefix landing.), the start holds Table
    A8's forward profiles and a vector's whole vault lands with its own activations."""
    from handspring.models.landing import default_activations

    goal = technique_objective("demo:vault-L1", ["hip"], landing=True)[0]
    landing_names = [n for n in goal.space.names if n.startswith("landing.")]
    assert len(landing_names) == 32 and len(goal.space.names) == 40
    table_a8 = default_activations(goal.landing_params, "forward")
    assert np.array_equal(goal.landing_activations(goal.space.start), table_a8)
    x = technique_vector(goal.space, constant_technique(["hip"], 0.0, (0.3, 0.9)))
    x[goal.space.names.index("landing.knee.extensor.final")] = 0.8
    acts = goal.landing_activations(x)
    assert acts[1, 0, 2] == 0.8  # knee (second joint), extensor, A_u
    trial, setup = goal.contact_setup(x)
    direct = simulate_whole_vault(trial, goal.vault_params, goal.landing_params, 3, acts, contact_setup=setup)
    assert np.array_equal(goal.simulate(x).landing.vgrf, direct.landing.vgrf)


def test_the_three_objectives_of_a_forward_vault(recorded):
    """A handspring travels and rotates forwards: positive forward rotation (the flight's
    rotation_deg, + backwards, negated), the CoM's peak above the mat, and its forward travel
    from take-off to touchdown (with the flight's horizontal velocity times its duration)."""
    from handspring.technique.objective import measures

    m = measures(recorded)
    flight = recorded.flight
    assert m["rotation"] == -flight.rotation_deg and m["rotation"] > 90.0
    assert m["height"] == flight.peak_com_height_m
    vx = recorded.contact.takeoff["com_velocity"][0]
    assert m["distance"] == pytest.approx(vx * flight.duration_s, rel=1e-6)
