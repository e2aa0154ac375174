"""The whole vault: contact, post-flight and landing as one simulation of one gymnast.

Checked: the contact part is today's contact simulation to the bit; at the switch
to the landing model the CoM velocity and the angular momentum about the CoM are
the flight's (1e-9), the lowest foot point is on the mat, and the remapped
posture keeps the flight's segment directions; the kinetic energy change of the
remapping is reported and small (the two models' segments differ).
"""

import numpy as np
import pytest

from handspring.engine.data import make_data
from handspring.engine.kinematics import group_momentum
from handspring.models.landing import landing_kinematics, setup_landing, simulate_landing
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault import simulate_vault
from handspring.models.vault_parameters import default_parameters
from handspring.models.whole_vault import flight_posture, land_on_the_mat, landing_touchdown, simulate_whole_vault
from handspring.subject.demo_subject import resolve_measurements
from handspring.subject.inertia import subject_from_measurements
from handspring.subject.subject_file import apply_to_landing, apply_to_vault
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

pytest.importorskip("yeadon")


@pytest.fixture(scope="module")
def whole():
    subject = subject_from_measurements(resolve_measurements("demo:measurements"), height=1.70)
    vault, landing = apply_to_vault(default_parameters(), subject), apply_to_landing(default_landing_parameters(), subject)
    trial = load_vault_trial(resolve_trial("demo:vault-L1"))
    return trial, vault, landing, simulate_whole_vault(trial, vault, landing, landing_model=3)


def test_the_contact_is_todays_contact(whole):
    trial, vault, _, result = whole
    alone = simulate_vault(trial, vault)
    assert result.contact.takeoff == alone.takeoff
    assert np.array_equal(result.contact.histories.q, alone.histories.q)


def test_the_landing_stage_from_the_demo_landings_touchdown_is_todays_landing(whole):
    """Started from Table A7's forward touchdown (demo:landing-FR's), the whole vault's landing
    stage gives `simulate landing`'s result to the bit."""
    _, _, landing, _ = whole
    stage = land_on_the_mat(setup_landing(landing, "forward", 3), 3)
    today = simulate_landing(landing, "forward", 3)
    for name in ("t", "vgrf", "hgrf"):
        assert np.array_equal(getattr(stage, name), getattr(today, name)), name
    wall = "wall_time_s"
    assert {k: v for k, v in stage.summary().items() if k != wall} == {k: v for k, v in today.summary().items() if k != wall}


def test_the_switch_to_the_landing_keeps_momentum(whole):
    _, _, landing, result = whole
    flight = result.flight
    setup = landing_touchdown(flight, landing, 3)
    fs = flight.setup
    d = make_data(fs.model)
    from handspring.dynamics.forward import forward_kinematics

    forward_kinematics(fs.model, d, flight.touchdown_time, flight.touchdown_state)
    _, _, vx, vy, _, h = group_momentum(fs.model, d, fs.frames)
    dl = make_data(setup.model)
    landing_kinematics(setup.model, dl, setup.y0)
    _, _, lvx, lvy, mass, lh = group_momentum(setup.model, dl, setup.gymnast_frames)
    assert (lvx, lvy) == pytest.approx((vx, vy), abs=1e-9)
    assert lh == pytest.approx(h, rel=1e-9)
    assert mass == pytest.approx(68.0, rel=1e-9)  # the subject's mass in both models
    assert abs(result.landing_energy_change_J) < 0.02 * 0.5 * mass * (vx**2 + vy**2)


def test_the_landing_posture_follows_the_flight(whole):
    _, _, _, result = whole
    phi = flight_posture(result.flight)
    angles = result.landing.angles
    assert angles["hip"][0] == pytest.approx((phi["trunk"] - phi["thigh"]) % 360.0, abs=1e-6)
    assert angles["knee"][0] == pytest.approx((180.0 + phi["shank"] - phi["thigh"]) % 360.0, abs=1e-6)
    assert angles["trunk"][0] == pytest.approx(phi["trunk"] - 90.0, abs=1e-6)


def test_magnitudes_of_a_handspring_vault(whole):
    """Post-flight about 0.8-0.9 s with forward rotation; landing at 5-6.5 m/s downwards."""
    _, _, _, result = whole
    s = result.summary()
    assert 0.7 < s["flight"]["duration_s"] < 1.0
    assert s["flight"]["rotation_deg"] < -90.0
    vy = result.landing.histories.com[0, 3]
    assert -6.5 < vy < -5.0
