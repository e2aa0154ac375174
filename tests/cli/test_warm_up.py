"""Kernel warm-up: a cold family is announced at once on stderr and compiled, a warm one is silent.

The real compile (minutes) is not repeated here: the markers live in a temporary
directory standing in for the kernel cache, and warming loads the kernels the suite
has already compiled."""

import json

import pytest
from typer.testing import CliRunner

import handspring.cli.warm_up as wu
from handspring.cli.main import app

runner = CliRunner()


@pytest.fixture
def empty_cache(tmp_path, monkeypatch):
    monkeypatch.setattr(wu, "kernel_cache_dir", lambda: tmp_path)
    return tmp_path


def test_markers_record_warm_families(empty_cache):
    assert wu.cold(wu.FAMILIES) == list(wu.FAMILIES)
    taken = wu.warm_up(("landing",))
    assert set(taken) == {"landing"} and (empty_cache / "warm-landing").is_file()
    assert wu.cold(wu.FAMILIES) == ["vault", "vault-batch", "flight"]
    with pytest.raises(ValueError, match="unknown kernel family"):
        wu.warm_up(("table",))


def test_a_cold_command_says_so_at_once_and_keeps_stdout_clean(empty_cache):
    res = runner.invoke(app, ["simulate", "vault", "--json"], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert "compiling handspring's kernels for this machine" in res.stderr
    assert json.loads(res.stdout)["friction"] == "two-state"
    again = runner.invoke(app, ["simulate", "vault", "--json"])
    assert "compiling" not in again.stderr


def test_warm_up_command_warms_every_family(empty_cache):
    res = runner.invoke(app, ["warm-up"])
    assert res.exit_code == 0, res.output
    assert wu.cold(wu.FAMILIES) == []
    assert "kernels warm" in res.stdout


def test_the_estimate_counts_the_shared_kernels_once(monkeypatch):
    """Every model has one type: from an empty cache the first family compiles the shared
    integrator and output pass (about 150 s), each family adds only its own kernels (1-11 s)."""
    monkeypatch.setattr(wu, "is_warm", lambda family: False)
    assert wu.typical_seconds(["vault"]) == 150 + 1
    assert wu.typical_seconds(wu.FAMILIES) == 150 + 1 + 11 + 3 + 1
    monkeypatch.setattr(wu, "is_warm", lambda family: family == "vault")
    assert wu.typical_seconds(["landing"]) == 3
