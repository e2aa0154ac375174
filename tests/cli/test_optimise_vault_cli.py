"""`handspring optimise vault`: files of a run, resume, replay of the best technique with
`simulate whole-vault --technique`, an infeasible limit reported as such, bad input."""

import json
import tomllib

import pytest
from typer.testing import CliRunner

from handspring.cli.main import app

pytest.importorskip("yeadon")
runner = CliRunner()
SMALL = ["optimise", "vault", "--joints", "hip", "--evaluations", "48", "--population", "16", "--seed", "3",
         "--no-progress"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("optimise")
    res = runner.invoke(app, [*SMALL, "--out", str(out)])
    assert res.exit_code == 0, res.output
    return out, res.output


def test_a_run_writes_its_files_and_says_what_it_found(run_dir):
    out, output = run_dir
    for name in ("best.toml", "best.json", "history.csv", "journal.npz", "run.json", "technique.png"):
        assert (out / name).is_file(), name
    run = json.loads((out / "run.json").read_text())
    assert run["evaluations"] == 48 and run["simulations_per_s"] > 0 and run["wall_time_s"] > 0
    assert run["objective"] == "rotation" and run["data_origin"] == ["generated"]
    assert set(run["best"]["loads"]) >= {"knee_jrf", "thigh_bending", "vgrf"}
    assert run["best"]["score"] <= run["start"]["score"]  # the start is one of the population's members
    assert set(tomllib.loads((out / "best.toml").read_text())) == {"hip", "flight"}  # the default preparation
    assert "whole vaults" in output and "generated data" in output


def test_the_best_technique_replays_exactly(run_dir):
    """simulate whole-vault --technique best.toml gives the run's best rotation and loads to the bit."""
    out, _ = run_dir
    best = json.loads((out / "run.json").read_text())["best"]
    res = runner.invoke(app, ["simulate", "whole-vault", "--trial", "demo:vault-L1", "--technique", str(out / "best.toml"),
                              "--json"])
    assert res.exit_code == 0, res.output
    replay = json.loads(res.stdout)
    assert -replay["flight"]["rotation_deg"] == best["rotation"]
    assert replay["landing"]["peak_jrf_per_limb"]["knee"] == best["loads"]["knee_jrf"]


def test_resume_replays_the_journal(run_dir):
    """The same command with --resume scores nothing again and ends with the same best."""
    out, _ = run_dir
    before = json.loads((out / "best.json").read_text())
    res = runner.invoke(app, [*SMALL, "--out", str(out), "--resume"])
    assert res.exit_code == 0, res.output
    assert "(48 from the checkpoint)" in res.output
    assert json.loads((out / "best.json").read_text()) == before


def test_the_ga_runs_and_resumes_too(tmp_path):
    """--optimizer ga (the default is CMA-ES): 32 vaults, then --resume with 32 more replays the
    first 32 from the journal and keeps the best unless a later vault beats it."""
    ga = [*SMALL, "--optimizer", "ga", "--out", str(tmp_path)]
    res = runner.invoke(app, [*ga, "--evaluations", "32"])
    assert res.exit_code == 0, res.output
    first = json.loads((tmp_path / "best.json").read_text())
    res = runner.invoke(app, [*ga, "--evaluations", "64", "--resume"])
    assert res.exit_code == 0, res.output
    assert "(32 from the checkpoint)" in res.output
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["evaluations"] == 64 and run["best"]["score"] <= first["score"]


def test_a_limit_no_technique_meets_is_reported_infeasible(tmp_path):
    res = runner.invoke(app, [*SMALL, "--evaluations", "32", "--max-load", "vgrf=10", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "INFEASIBLE" in res.output and "vgrf" in res.output
    run = json.loads((tmp_path / "run.json").read_text())
    assert run["feasible"] is False and "vgrf" in run["best"]["violations"]


@pytest.mark.parametrize("args, word", [
    (["--joints", "wrist"], "wrist"), (["--evaluations", "10"], "--evaluations"),
    (["--optimizer", "nelder-mead"], "--optimizer"), (["--objective", "spin"], "--objective"),
    (["--max-load", "elbow=3"], "--max-load"), (["--balance-margin", "0"], "--balance-margin"),
    (["--friction", "sticky"], "--friction"), (["--landing-model", "5"], "--landing-model"),
])
def test_bad_options_are_refused(tmp_path, args, word):
    res = runner.invoke(app, [*SMALL, "--out", str(tmp_path), *args])
    assert res.exit_code == 2 and word in res.output, res.output


def test_technique_file_and_torque_driven_joints_must_agree(run_dir):
    out, _ = run_dir
    res = runner.invoke(app, ["simulate", "whole-vault", "--technique", str(out / "best.toml"), "--torque-driven",
                              "knee"])
    assert res.exit_code == 2 and "--torque-driven" in res.output
