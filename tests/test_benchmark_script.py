"""The benchmark script runs end to end (no timing is asserted: machines are shared)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import handspring

ROOT = Path(__file__).resolve().parents[1]


def test_benchmark_runs_and_backends_agree(tmp_path):
    """`benchmarks/bench_vault.py --repeat 2 --json` writes results for every
    backend, and all backends report the same contact time to 1e-6 s."""
    out = tmp_path / "bench.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_vault.py"), "--repeat", "2", "--json", str(out)],
                   check=True, capture_output=True, text=True, timeout=600)
    data = json.loads(out.read_text())
    results = data["results"]
    rows = results if isinstance(results, list) else list(results.values())
    assert len(rows) >= 4
    two_state = [r for r in rows if "two-state" in json.dumps(r)]
    contact = [r["contact_time_s"] for r in two_state]
    assert len(contact) >= 3 and max(contact) - min(contact) < 1e-6, two_state


def test_landing_benchmark_runs_and_is_accurate(tmp_path):
    """`benchmarks/bench_landing.py --quick --repeat 1 --json` writes one row per case with
    compiled and SciPy timings, and the compiled peaks agree with an rtol 1e-10 run to 1e-3."""
    out = tmp_path / "bench.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_landing.py"), "--quick", "--repeat", "1",
                    "--json", str(out)], check=True, capture_output=True, text=True, timeout=900)
    cases = json.loads(out.read_text())["cases"]
    assert [(c["vault"], c["model"]) for c in cases] == [("forward", 1), ("forward", 3)]
    for c in cases:
        assert c["compiled_ms"] > 0 and c["scipy_DOP853_ms"] > 0 and c["scipy_RK45_ms"] > 0
        assert c["peak_error_vs_rtol1e-10"] < 1e-3


def test_benchmark_times_given_parameter_files(tmp_path):
    """``--params-pseudo-coulomb FILE`` times that parameter set (recorded in the JSON), and a
    file of the other friction model is refused before anything runs, naming the file."""
    from handspring.models.vault_parameters import default_parameters, save_parameters

    script = str(ROOT / "benchmarks" / "bench_vault.py")
    pc = default_parameters("pseudo-coulomb")
    stiffer = save_parameters(pc.model_copy(update={"contact": pc.contact.model_copy(
        update={"stiffness": 2.0 * pc.contact.stiffness})}), tmp_path / "pc.toml")
    out = tmp_path / "bench.json"
    subprocess.run([sys.executable, script, "--repeat", "1", "--params-pseudo-coulomb", str(stiffer), "--json",
                    str(out)], check=True, capture_output=True, text=True, timeout=600)
    data = json.loads(out.read_text())
    assert data["parameters"] == {"two-state": "defaults", "pseudo-coulomb": str(stiffer)}
    wrong = save_parameters(default_parameters("two-state"), tmp_path / "ts.toml")
    res = subprocess.run([sys.executable, script, "--params-pseudo-coulomb", str(wrong)], capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 2 and "ts.toml holds two-state parameters, not pseudo-coulomb" in res.stderr


def test_revisions_benchmark_compares_a_checkout_with_itself(tmp_path):
    """`benchmarks/bench_revisions.py` with the installed package as its own baseline (its compiled
    kernels already cached): one turn of three calls per revision, and both take the same steps
    and RHS to the same take-off."""
    out = tmp_path / "revisions.json"
    installed = Path(handspring.__file__).resolve().parents[1]
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_revisions.py"), "--baseline", str(installed),
                    "--turns", "1", "--calls", "3", "--json", str(out)], check=True, capture_output=True, text=True,
                   timeout=900)
    (row,) = json.loads(out.read_text())
    assert row["trial"] == "demo:vault-L1" and row["same_steps_rhs_takeoff"]
    assert len(row["baseline_ms"]) == len(row["current_ms"]) == 1 and row["current_ms"][0] > 0


def test_whole_vault_benchmark_runs(tmp_path):
    """`benchmarks/bench_whole_vault.py --repeat 1 --stiffness --json`: a row per phase and backend
    and the total; RK45 is the compiled integrator's Dormand-Prince pair, so their contact and
    flight steps agree within 2 %. The landing's stiffest mode (|λ| > 5 000 1/s, DP5's step
    below 0.7 ms) is a shoulder contractile element's own rate: its diagonal Jacobian entry
    within 1 % of the eigenvalue."""
    out = tmp_path / "bench.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_whole_vault.py"), "--repeat", "1",
                    "--stiffness", "--json", str(out)], check=True, capture_output=True, text=True, timeout=900)
    data = json.loads(out.read_text())
    rows = {(r["phase"], r["backend"]): r for r in data["rows"]}
    assert set(rows) == {(p, b) for p in ("contact", "flight", "landing", "total") for b in ("compiled", "DOP853", "RK45")}
    for phase in ("contact", "flight"):
        compiled, rk45 = rows[phase, "compiled"]["steps"], rows[phase, "RK45"]["steps"]
        assert abs(compiled - rk45) <= 0.02 * compiled + 1
    assert data["end_to_end_ms"] > 0
    for row in data["landing_stiffness"]:
        assert row["abs"] > 5000.0 and row["dp5_stable_step_ms"] < 0.7
        assert row["nearest_diagonal"].startswith("shoulder.") and row["nearest_diagonal"].endswith("_ce")
        assert abs(abs(row["diagonal"]) - row["abs"]) < 0.01 * row["abs"]


def test_startup_benchmark_times_the_commands_and_the_stages(tmp_path):
    """`benchmarks/bench_startup.py --turns 1 --json` times --help and simulate vault --json as
    processes and the six stages of the latter; the stages account for the work of one run."""
    out = tmp_path / "startup.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_startup.py"), "--turns", "1", "--json", str(out)],
                   check=True, capture_output=True, text=True, timeout=600)
    data = json.loads(out.read_text())
    assert set(data["commands"]) == {"current: --help", "current: simulate vault --json"}
    assert len(data["stages_s"]) == 6 and all(v >= 0 for v in data["stages_s"].values())
