"""Vault trial files (handspring.trials.vault_trial).

Checks: a valid file loads with degrees converted to radians and blanks in
optional columns kept as NaN; save -> load reproduces every float bit for bit
(including radians that no double of degrees maps to exactly) and saving again
gives the same text; the writer refuses to overwrite and marks generated
data; joint splines come back in radians; each corruption of the TOML or the
CSV raises an InputError whose message names the file, the field and the
problem; resolve_trial finds files and lists demo names when one is unknown.
"""

import math

import numpy as np
import pytest

from handspring.common.errors import InputError
from handspring.engine.ppoly import ppoly_eval3
from handspring.trials.vault_trial import (
    JOINTS,
    VaultTrial,
    deg_to_rad,
    load_vault_trial,
    resolve_trial,
    save_vault_trial,
)

TOML = """\
[trial]
name = "L1"
kind = "vault"
origin = "generated"
description = "test trial"

[initial]
time = 0.0
com_position = [-0.45, 1.05]
com_velocity = [5.2, -1.1]
trunk_angle = -60.0
trunk_angular_velocity = -300.0

[table]
pivot = [0.1, -0.35]

[kinematics]
file = "L1.csv"

[measured]
contact_time = 0.2
takeoff_com_velocity = [4.1, 3.0]
takeoff_trunk_angle = 80.0
takeoff_trunk_angular_velocity = -450.0
max_depression = [0.012, 0.015, 0.010]
max_fingertip_displacement = 0.03
"""

# line 1 comment, line 2 header, data rows on lines 3..14 (times -0.02 .. 0.2)
_ROWS = [
    f"{t:.2f},{150 + 100 * t:.3f},{200 - 50 * t:.3f},{100 + 300 * t**2:.3f},{170 - 10 * t:.3f},"
    + (f"{-0.01 * t:.5f},{2 * t:.4f}" if 0.0 <= t <= 0.15 else ",")
    for t in np.arange(-0.02, 0.205, 0.02)
]
CSV = "\n".join(["# generated demonstration data", "time_s,shoulder_deg,wrist_deg,hip_deg,"
                 "knee_deg,shoulder_displacement_m,table_angle_deg"] + _ROWS) + "\n"


def write(tmp_path, toml=TOML, csv=CSV):
    (tmp_path / "L1.toml").write_text(toml)
    (tmp_path / "L1.csv").write_text(csv)
    return tmp_path / "L1.toml"


def test_load_valid_trial_converts_to_si_radians(tmp_path):
    trial = load_vault_trial(write(tmp_path))
    assert (trial.name, trial.kind, trial.origin) == ("L1", "vault", "generated")
    assert trial.initial.trunk_angle == pytest.approx(math.radians(-60.0), rel=1e-15)
    assert trial.initial.trunk_angular_velocity == pytest.approx(math.radians(-300.0), rel=1e-15)
    assert trial.measured.takeoff_trunk_angle == pytest.approx(math.radians(80.0), rel=1e-15)
    np.testing.assert_array_equal(trial.initial.com_velocity, [5.2, -1.1])
    np.testing.assert_array_equal(trial.table.pivot, [0.1, -0.35])
    assert trial.time.size == 12 and set(trial.joint_angles) == set(JOINTS)
    np.testing.assert_allclose(trial.joint_angles["shoulder"][1], math.radians(150.0), rtol=1e-15)
    table = trial.measured_histories["table_angle"]
    assert np.isnan(table[0]) and table[2] == pytest.approx(math.radians(0.04), rel=1e-15)
    assert not trial.time.flags.writeable  # frozen data


def test_degree_conversion_is_correctly_rounded():
    """deg_to_rad is the nearest double to value*pi/180 (np.deg2rad may be 1 ulp off)."""
    from fractions import Fraction
    pi = Fraction("3.14159265358979323846264338327950288419716939937510582097494459")
    for text in ["34.5", "-60", "0.1", "179.999", "1e-7"]:
        exact = Fraction(text) * pi / 180
        got = deg_to_rad(text)
        assert abs(Fraction(got) - exact) <= abs(Fraction(np.nextafter(got, 2 * got)) - exact)


def _random_trial(origin="generated"):
    """A trial whose radians are arbitrary doubles, not images of decimal degrees."""
    rng = np.random.default_rng(11)
    t = np.cumsum(rng.uniform(0.001, 0.01, 40)) - 0.05
    hist = rng.normal(size=t.size)
    hist[:5] = np.nan
    return VaultTrial(
        name="R1", origin=origin, description='quotes " and \\ and\nnew line',
        initial=dict(time=float(t[10]), com_position=rng.normal(size=2),
                     com_velocity=rng.normal(size=2), trunk_angle=rng.normal(),
                     trunk_angular_velocity=rng.normal() * 5),
        table=dict(pivot=rng.normal(size=2)), time=t,
        joint_angles={j: rng.normal(size=t.size) for j in JOINTS},
        measured_histories={"shoulder_displacement": hist * 0.01, "table_angle": hist * 0.02,
                            "fingertip_tangential": hist * 0.03},
        measured=dict(contact_time=0.21, takeoff_com_velocity=rng.normal(size=2),
                      takeoff_trunk_angle=rng.normal(), max_depression=rng.uniform(size=3)))


def test_round_trip_is_bit_exact(tmp_path):
    trial = _random_trial()
    save_vault_trial(trial, tmp_path / "R1.toml")
    back = load_vault_trial(tmp_path / "R1.toml")
    assert back == trial
    for j in JOINTS:  # explicit, independent of VaultTrial.__eq__
        assert back.joint_angles[j].tobytes() == trial.joint_angles[j].tobytes()
    assert back.initial.trunk_angle.hex() == trial.initial.trunk_angle.hex()
    assert back.measured.takeoff_trunk_angle.hex() == trial.measured.takeoff_trunk_angle.hex()
    assert back.measured.takeoff_trunk_angular_velocity is None
    # a second save writes the same text
    (tmp_path / "again").mkdir()
    save_vault_trial(back, tmp_path / "again" / "R1.toml")
    for name in ("R1.toml", "R1.csv"):
        assert (tmp_path / "again" / name).read_text() == (tmp_path / name).read_text()


def test_file_round_trip_keeps_values(tmp_path):
    trial = load_vault_trial(write(tmp_path))
    (tmp_path / "out").mkdir()
    save_vault_trial(trial, tmp_path / "out" / "copy.toml")
    assert load_vault_trial(tmp_path / "out" / "copy.toml") == trial
    assert "trunk_angle = -60.0  # deg" in (tmp_path / "out" / "copy.toml").read_text()


def test_save_refuses_to_overwrite(tmp_path):
    trial = _random_trial()
    save_vault_trial(trial, tmp_path / "R1.toml")
    with pytest.raises(FileExistsError, match="overwrite=True"):
        save_vault_trial(trial, tmp_path / "R1.toml")
    (tmp_path / "R1.toml").unlink()  # the CSV alone also blocks
    with pytest.raises(FileExistsError, match="R1.csv"):
        save_vault_trial(trial, tmp_path / "R1.toml")
    save_vault_trial(trial, tmp_path / "R1.toml", overwrite=True)


@pytest.mark.parametrize("origin, marked", [("generated", True), ("recorded", False)])
def test_generated_data_is_marked(tmp_path, origin, marked):
    save_vault_trial(_random_trial(origin), tmp_path / "R1.toml")
    for name in ("R1.csv", "R1.toml"):
        first = (tmp_path / name).read_text().splitlines()[0]
        assert first.startswith("# generated demonstration data") == marked


def test_joint_splines_are_in_radians(tmp_path):
    trial = load_vault_trial(write(tmp_path))
    splines = trial.joint_splines()
    assert set(splines) == set(JOINTS)
    value, rate, _ = ppoly_eval3(*splines["shoulder"], 0.05)  # shoulder = 150 + 100 t deg
    assert value == pytest.approx(math.radians(155.0), rel=1e-9)
    assert rate == pytest.approx(math.radians(100.0), rel=1e-6)
    smooth = trial.joint_splines(noise_sd={"hip": 1e-3})
    assert ppoly_eval3(*smooth["hip"], 0.1)[0] == pytest.approx(math.radians(103.0), abs=2e-3)


def _sub(old, new):
    def edit(toml, csv):
        source = toml if old in toml else csv
        assert old in source, old
        changed = source.replace(old, new, 1)
        return (changed, csv) if source is toml else (toml, changed)
    return edit


def _drop_column(name):
    def edit(toml, csv):
        lines = csv.splitlines()
        cols = lines[1].split(",")
        k = cols.index(name)
        out = lines[:1] + [",".join(c for i, c in enumerate(line.split(",")) if i != k)
                           for line in lines[1:]]
        return toml, "\n".join(out) + "\n"
    return edit


def _keep_rows(n):
    def edit(toml, csv):
        return toml, "\n".join(csv.splitlines()[: 2 + n]) + "\n"
    return edit


_ROW4 = _ROWS[3].split(",")  # data row on line 6
CORRUPTIONS = {
    "missing field": (_sub("com_velocity = [5.2, -1.1]\n", ""),
                      "L1.toml", "initial.com_velocity", "missing"),
    "wrong length": (_sub("com_velocity = [5.2, -1.1]", "com_velocity = [5.2]"),
                     "L1.toml", "initial.com_velocity", "length"),
    "wrong type": (_sub("com_velocity = [5.2, -1.1]", 'com_velocity = "fast"'),
                   "L1.toml", "initial.com_velocity", "type"),
    "nan angle": (_sub("trunk_angle = -60.0", "trunk_angle = nan"),
                  "L1.toml", "initial.trunk_angle", "finite"),
    "unknown origin": (_sub('origin = "generated"', 'origin = "simulated"'),
                       "L1.toml", "trial.origin", "origin"),
    "unknown field": (_sub("pivot = [", "pivto = ["), "L1.toml", "table.pivto", "unknown"),
    "missing csv": (_sub('file = "L1.csv"', 'file = "L9.csv"'),
                    "L1.toml", "kinematics.file", "not found"),
    "negative contact time": (_sub("contact_time = 0.2", "contact_time = -0.2"),
                              "L1.toml", "measured.contact_time", "negative"),
    "negative depression": (_sub("[0.012, 0.015, 0.010]", "[0.012, -0.015, 0.010]"),
                            "L1.toml", "measured.max_depression", "negative"),
    "initial time outside": (_sub("time = 0.0", "time = 0.5"),
                             "L1.toml", "initial.time", "outside"),
    "bad toml": (_sub("[initial]", "[initial"), "L1.toml", "file", "invalid TOML"),
    "time not monotonic": (_sub(_ROWS[4].split(",")[0] + ",", "0.01,"),
                           "L1.csv", "column time_s, line 7", "increasing"),
    "missing column": (_drop_column("knee_deg"), "L1.csv", "knee_deg", "missing"),
    "unknown column": (_sub("knee_deg", "elbow_deg"), "L1.csv", "elbow_deg", "unknown"),
    "wrong unit": (_sub("hip_deg", "hip_rad"), "L1.csv", "hip_rad", "expected 'hip_deg'"),
    "nan in required": (_sub(_ROWS[3], ",".join(_ROW4[:3] + ["nan"] + _ROW4[4:])),
                        "L1.csv", "column hip_deg, line 6", "finite"),
    "blank in required": (_sub(_ROWS[3], ",".join(_ROW4[:3] + [""] + _ROW4[4:])),
                          "L1.csv", "column hip_deg, line 6", "missing value"),
    "too few samples": (_keep_rows(5), "L1.csv", "column time_s", "too few"),
    "short row": (_sub(_ROWS[3], ",".join(_ROW4[:-1])), "L1.csv", "line 6", "number of values"),
    "unknown kind": (_sub('kind = "vault"', 'kind = "vaults"'), "L1.toml", "trial.kind", "whole-vault"),
    "zero flight time": (_sub("contact_time = 0.2", "contact_time = 0.2\nflight_time = 0.0"),
                         "L1.toml", "measured.flight_time", "zero"),
    "landing without file": (_sub("[measured]", "[landing]\n\n[measured]"), "L1.toml", "landing.file", "missing"),
}


def test_a_whole_vault_trial_round_trips(tmp_path):
    """kind, the flight's measurements (rotation in degrees in the file) and the landing file
    reference are read and written back unchanged."""
    toml = TOML.replace('kind = "vault"', 'kind = "whole-vault"').replace(
        "max_fingertip_displacement = 0.03", "max_fingertip_displacement = 0.03\nflight_time = 0.8\n"
        "flight_rotation = -150.0\nlanding_com_velocity = [3.9, -5.3]\n\n[landing]\nfile = \"L1-landing/landing.toml\"")
    trial = load_vault_trial(write(tmp_path, toml))
    assert trial.kind == "whole-vault" and trial.landing_file == "L1-landing/landing.toml"
    assert trial.measured.flight_rotation == pytest.approx(math.radians(-150.0), rel=1e-15)
    (tmp_path / "again").mkdir()
    again = load_vault_trial(save_vault_trial(trial, tmp_path / "again" / "L1.toml"))
    assert again == trial and again.landing_file == trial.landing_file


@pytest.mark.parametrize("case", CORRUPTIONS, ids=list(CORRUPTIONS))
def test_corrupt_input_names_file_field_and_problem(tmp_path, case):
    edit, filename, field, word = CORRUPTIONS[case]
    toml, csv = edit(TOML, CSV)
    with pytest.raises(InputError) as info:
        load_vault_trial(write(tmp_path, toml, csv))
    msg = str(info.value)
    assert filename in msg and field in msg and word in msg, msg
    assert info.value.source.endswith(filename)


def test_python_built_trial_is_validated():
    trial = _random_trial()
    kwargs = dict(name="X", origin="recorded", initial=trial.initial, time=trial.time[::-1],
                  joint_angles=trial.joint_angles)
    with pytest.raises(InputError, match="<python>: field 'time.*increasing"):
        VaultTrial(**kwargs)
    with pytest.raises(InputError, match="joint_angles.*missing"):
        VaultTrial(**{**kwargs, "time": trial.time, "joint_angles": {"hip": trial.time}})


def test_resolve_trial(tmp_path):
    path = write(tmp_path)
    assert resolve_trial(str(path)) == path
    with pytest.raises(InputError, match="no such trial file"):
        resolve_trial(str(tmp_path / "absent.toml"))
    with pytest.raises(InputError, match="demo:no_such_trial.*available"):
        resolve_trial("demo:no_such_trial")


def test_empty_measured_section_round_trips(tmp_path):
    trial = _random_trial()
    bare = trial.model_copy(update={"measured": trial.measured.model_copy(update={
        k: None for k in type(trial.measured).model_fields})})
    save_vault_trial(bare, tmp_path / "R1.toml")
    back = load_vault_trial(tmp_path / "R1.toml")
    assert back.measured is not None and back == bare
