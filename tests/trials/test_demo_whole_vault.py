"""The bundled demonstration whole vault (demo:whole-vault, GENERATED): one truth simulation of
a handspring front vault from the table to the mat, measured with noise.

Checked: the files say they are generated; regenerating them gives the bundled numbers;
the measured flight equals the truth's within the stated noise; and the vault looks like
an elite handspring front vault (docs/demo-trials.md, "Demonstration whole vault"):
take-off about 3.5-4 m/s forwards and 2.2-3.5 m/s upwards (Takei 1990, 1991; King,
Yeadon & Kerwin 1999), a post-flight of 0.7-1.0 s rotating forwards through 120-200°,
mat touchdown at 4.5-6.5 m/s downwards (the landing paper's Table A7: 5.2 and 6.4 m/s),
the trunk within 30° of Table A7's forward-vault 19.6° and the hips and knees flexed,
peak mid-thigh bending within the landing paper's Model Three range (260-363 N·m) ± 20 %.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from same_numbers import assert_same_numbers

from handspring.trials.demo_whole_vault import LANDING_DIR, NAME, demo_gymnast, generate, simulate_truth
from handspring.trials.landing_trial import load_landing_trial
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

pytest.importorskip("yeadon")


@pytest.fixture(scope="module")
def bundled():
    path = resolve_trial(f"demo:{NAME}")
    return path, load_vault_trial(path), load_landing_trial(path.parent / LANDING_DIR / "landing.toml")


@pytest.fixture(scope="module")
def truth():
    return simulate_truth(*demo_gymnast())


def test_the_files_say_generated(bundled):
    path, trial, landing = bundled
    for toml in (path, path.parent / LANDING_DIR / "landing.toml"):
        doc = tomllib.loads(toml.read_text())
        assert doc["trial"]["origin"] == "generated"
        assert "GENERATED" in doc["trial"]["description"] and "not a recorded performance" in doc["trial"]["description"]
    for csv in (path.with_suffix(".csv"), *(path.parent / LANDING_DIR).glob("*.csv")):
        assert "not a recorded" in csv.read_text().splitlines()[0].lower(), csv
    assert trial.kind == "whole-vault" and trial.origin == landing.origin == "generated"


def test_regeneration_reproduces_the_bundled_files(tmp_path, bundled):
    path = bundled[0]
    written = generate(tmp_path)
    assert [p.relative_to(tmp_path).as_posix() for p in written] == [f"{NAME}.toml", f"{LANDING_DIR}/landing.toml"]
    for name in (f"{NAME}.toml", f"{NAME}.csv", *(f"{LANDING_DIR}/landing{s}" for s in (".toml", "-forces.csv",
                                                                                       "-kinematics.csv"))):
        assert_same_numbers(tmp_path / name, path.parent / name)


def test_the_measurements_are_the_truths_within_their_noise(bundled, truth):
    _, trial, landing = bundled
    _, contact, flight, truth_landing = truth
    m = trial.measured
    assert abs(m.flight_time - flight.duration_s) <= 1.0 / 480.0 + 1e-12  # ± one camera frame
    assert math.degrees(m.flight_rotation) == pytest.approx(flight.rotation_deg, abs=4.0)  # SD 1°
    assert np.asarray(m.landing_com_velocity) == pytest.approx(flight.histories.com[-1, 2:], abs=0.12)  # SD 0.03
    assert np.asarray(m.takeoff_com_velocity) == pytest.approx(contact.takeoff["com_velocity"], abs=0.12)
    peak = truth_landing.vgrf.max()
    assert landing.vgrf.max() == pytest.approx(peak, abs=40.0)  # SD 10 N
    # the kinematics run through the landing: the flight's joints follow them to the mat
    assert trial.time[-1] > flight.touchdown_time + 0.1


def test_an_elite_handspring_front_vault(truth):
    _, contact, flight, landing = truth
    vx, vy = contact.takeoff["com_velocity"]
    assert 3.5 < vx < 4.2 and 2.2 < vy < 3.5
    assert 0.7 < flight.duration_s < 1.0
    assert -200.0 < flight.rotation_deg < -120.0  # forwards (clockwise with travel along +x)
    lvx, lvy = landing.histories.com[0, 2:]
    assert 4.5 < -lvy < 6.5 and lvx == pytest.approx(vx, rel=1e-6)  # the parabola keeps vx (rtol 1e-6)
    angles = {a: v[0] for a, v in landing.angles.items()}
    assert abs(angles["trunk"] - 19.6) < 30.0
    assert 140.0 < angles["hip"] < 175.0 and 130.0 < angles["knee"] < 160.0
    thigh = landing.summary()["peak_bending_moment_per_limb"]["thigh"]
    assert 0.8 * 260.0 < thigh < 1.2 * 363.0
