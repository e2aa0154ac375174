"""The bundled demonstration vault trials (handspring/data/trials).

MODELS.md §3: no recorded trials are published, so the demos are generated
and must say so; the generator is seeded, so regenerating them must give the
bundled files (numbers to 1e-9).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from same_numbers import assert_same_numbers

from handspring.trials.demo_vault import DEMOS, generate
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

NAMES = ("vault-L1", "vault-L2", "vault-L3")


def bundled(name: str) -> Path:
    return resolve_trial(f"demo:{name}")


def test_demo_set():
    """Exactly the three demos vault-L1..L3 are bundled and generated (besides the landing demos)."""
    assert tuple(DEMOS) == NAMES
    root = bundled(NAMES[0]).parent
    assert sorted(p.name for p in root.iterdir() if p.suffix in (".toml", ".csv") and p.name.startswith("vault-")) \
        == sorted(f"{n}{s}" for n in NAMES for s in (".toml", ".csv"))


@pytest.mark.parametrize("name", NAMES)
def test_trial_files_say_generated(name):
    """The TOML has origin = "generated" and a description containing the
    word GENERATED (upper case) and "not a recorded performance"; the CSV's
    first line is a comment saying the data are generated and not recorded;
    the loaded trial reports origin 'generated'."""
    toml_path = bundled(name)
    doc = tomllib.loads(toml_path.read_text())
    assert doc["trial"]["origin"] == "generated"
    assert "GENERATED" in doc["trial"]["description"]
    assert "not a recorded performance" in doc["trial"]["description"]
    csv_path = toml_path.parent / doc["kinematics"]["file"]
    assert csv_path.name == f"{name}.csv"
    first = csv_path.read_text().splitlines()[0]
    assert first.startswith("#"), first
    # the CSV note is lower case ("# generated demonstration data, ..."): word checked case-insensitively
    assert "generated" in first.lower() and "not a recorded" in first.lower(), first
    assert load_vault_trial(toml_path).origin == "generated"


def test_regeneration_reproduces_the_bundled_files(tmp_path):
    """``generate(tmp_path)`` (seed 20101, truth simulation + noise) rewrites
    all six files: the same text lines, and every number equal to 1e-9
    relative (:func:`same_numbers.assert_same_numbers`)."""
    written = generate(tmp_path)
    assert [p.name for p in written] == [f"{n}.toml" for n in NAMES]
    for name in NAMES:
        for suffix in (".toml", ".csv"):
            assert_same_numbers(tmp_path / f"{name}{suffix}", bundled(name).with_suffix(suffix))

# Elite handspring vaults (docs/demo-trials.md, "Demonstration vaults"): the table contact converts
# horizontal into vertical velocity, about 5 m/s forwards and 1 m/s upwards at touchdown to about
# 3.5-4 m/s forwards and 2.2-3.5 m/s upwards at take-off, in 0.17-0.23 s, the body rotating forwards
# (clockwise, negative) at 200-350 °/s.
ELITE = {"td_vx": (4.5, 5.5), "td_vy": (0.5, 1.5), "to_vx": (3.0, 4.2), "to_vy": (2.2, 3.5), "contact": (0.17, 0.23),
         "omega_deg_s": (-350.0, -200.0)}


@pytest.mark.parametrize("name", NAMES)
def test_demo_vaults_look_like_elite_handspring_contacts(name):
    """Touchdown and take-off of each trial (its 'measured' outcome) lie in the elite ranges; with
    the paper's Table 1 set the whole-body angular momentum at take-off is forward (negative) and
    the take-off rotation, held through a post-flight from the table top (1.35 m) to a landing
    CoM 1.05 m above the floor, turns the body more than the 180° from handstand to upright; the
    palm base lands first, the knuckle and the fingertip 2-10 ms later (not a flat three-point
    landing)."""
    import math

    from handspring.models.vault import simulate_vault
    from handspring.models.vault_parameters import default_parameters

    trial = load_vault_trial(bundled(name))
    m, ini = trial.measured, trial.initial
    checks = {"td_vx": ini.com_velocity[0], "td_vy": ini.com_velocity[1], "to_vx": m.takeoff_com_velocity[0],
              "to_vy": m.takeoff_com_velocity[1], "contact": m.contact_time,
              "omega_deg_s": math.degrees(m.takeoff_trunk_angular_velocity)}
    for key, value in checks.items():
        lo, hi = ELITE[key]
        assert lo <= value <= hi, (key, value)
    result = simulate_vault(trial, default_parameters("two-state"))
    onsets = {s["contact"]: s["time"] - result.touchdown_time for s in reversed(result.switches)
              if s["kind"] == "contact_onset"}
    assert onsets["palm_base"] == 0.0 and 0.002 <= onsets["knuckle"] < onsets["fingertip"] <= 0.010
    vy, height = result.takeoff["com_velocity"][1], result.takeoff["com_position"][1] + 1.35  # table top
    flight = (vy + math.sqrt(vy * vy + 2 * 9.81 * (height - 1.05))) / 9.81  # to a landing CoM 1.05 m up
    assert flight > 0.7 and result.takeoff["angular_momentum"] < -25.0  # kg·m²/s
    assert -math.degrees(result.takeoff["trunk_angular_velocity"]) * flight > 180.0


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("friction", ["two-state", "pseudo-coulomb"])
def test_published_parameter_sets_give_a_full_contact(name, friction):
    """The paper's Table 1 (two-state) and Table 2 (pseudo-Coulomb) sets give every demo trial a
    contact of at least 0.15 s within 15 % of the trial's, without a bounce, with the paper's
    phases: two-state slides, sticks and slides again before take-off; pseudo-Coulomb creeps (the
    viscous regime) and never sticks."""
    from handspring.models.vault import simulate_vault
    from handspring.models.vault_parameters import default_parameters

    trial = load_vault_trial(bundled(name))
    result = simulate_vault(trial, default_parameters(friction))
    assert result.contact_time >= 0.15
    assert abs(result.contact_time - trial.measured.contact_time) <= 0.15 * trial.measured.contact_time
    assert result.bounces == []
    states = [p["state"] for p in result.phases if p["state"] != "flight"]
    if friction == "two-state":
        first_stick = states.index("stick")
        assert states[0] == "slide" and "slide" in states[first_stick:] and states[-1] == "slide"
    else:
        assert "stick" not in states
        assert any(s["kind"] == "viscous_regime_on" for s in result.switches)
