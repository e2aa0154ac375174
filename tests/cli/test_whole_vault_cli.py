"""`handspring simulate whole-vault`: JSON blocks, one history file on one time base, figure."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from handspring.cli.main import app
from handspring.export.results import load_result

pytest.importorskip("yeadon")
runner = CliRunner()


def test_json_save_and_plot(tmp_path):
    save, plot = tmp_path / "w.csv", tmp_path / "w.png"
    res = runner.invoke(app, ["simulate", "whole-vault", "--json", "--save", str(save), "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert {"contact", "flight", "landing", "wall_time_s"} <= set(out)
    assert {"duration_s", "rotation_deg", "peak_com_height_m", "angular_momentum_kg_m2_s"} <= set(out["flight"])
    assert out["landing"]["model"] == 3 and "peak_jrf_per_limb" in out["landing"]
    assert "generated" in out["subject"]
    saved = load_result(save)
    cols = saved.columns
    assert saved.meta["kind"] == "whole-vault"
    assert set(np.unique(cols["phase"])) == {1.0, 2.0, 3.0}
    assert np.all(np.diff(cols["time_s"]) > 0)
    for name in ("com_x_m", "com_y_m", "com_vx_m_s", "com_vy_m_s", "angular_momentum_kg_m2_s"):
        assert np.all(np.isfinite(cols[name])), name
    flight = cols["phase"] == 2
    h = cols["angular_momentum_kg_m2_s"][flight]
    assert np.ptp(h) < 1e-4 * abs(h[0])  # constant in the air
    assert plot.stat().st_size > 20_000
    res = runner.invoke(app, ["plot", str(save), "--out", str(tmp_path / "p.png")])
    assert res.exit_code == 0, res.output


def test_bad_landing_model_and_subject(tmp_path):
    res = runner.invoke(app, ["simulate", "whole-vault", "--landing-model", "4"])
    assert res.exit_code == 2 and "--landing-model" in res.output
    res = runner.invoke(app, ["simulate", "whole-vault", "--subject", "demo:nobody"])
    assert res.exit_code == 2 and "demo:subject" in res.output


def test_the_demo_whole_vault_is_compared_with_its_measurements():
    """demo:whole-vault (the default) measured its flight and landing: the JSON puts the simulated
    beside the measured values and scores the landing against the measured one (landing eq. 1)."""
    res = runner.invoke(app, ["simulate", "whole-vault", "--json"])
    assert res.exit_code == 0, res.output
    c = json.loads(res.stdout)["comparison"]
    assert c["trial"] == "whole-vault" and c["trial_origin"] == "generated"
    for key in ("flight_time_s", "flight_rotation_deg", "landing_com_velocity_m_s"):
        assert {"simulated", "measured"} == set(c[key]), key
    # the fitted Table 1 contact model is not the truth: close, not equal
    assert c["flight_time_s"]["simulated"] == pytest.approx(c["flight_time_s"]["measured"], rel=0.15)
    assert c["landing"]["trial"] == "whole-vault-landing" and 0.0 < c["landing"]["score"] < 100.0


@pytest.mark.parametrize("flight", ["recorded", "preparation", "locked"])
def test_each_flight_drive_runs(flight):
    res = runner.invoke(app, ["simulate", "whole-vault", "--flight", flight, "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["flight"]["rotation_deg"] < -90.0  # forwards


def test_flight_drive_errors():
    res = runner.invoke(app, ["simulate", "whole-vault", "--trial", "demo:vault-L1", "--flight", "recorded"])
    assert res.exit_code == 2 and "before any foot reaches the mat" in res.output and "vault-L1" in res.output
    res = runner.invoke(app, ["simulate", "whole-vault", "--flight", "sideways"])
    assert res.exit_code == 2 and "--flight" in res.output
    res = runner.invoke(app, ["simulate", "whole-vault", "--flight-torque"])
    assert res.exit_code == 2 and "torque-driven joint" in res.output


def test_a_torque_driven_knee_stays_driven_in_the_air():
    res = runner.invoke(app, ["simulate", "whole-vault", "--torque-driven", "knee", "--flight-torque", "--json"])
    assert res.exit_code == 0, res.output
    locked = runner.invoke(app, ["simulate", "whole-vault", "--torque-driven", "knee", "--json"])
    assert json.loads(res.stdout)["flight"]["rotation_deg"] != json.loads(locked.stdout)["flight"]["rotation_deg"]
