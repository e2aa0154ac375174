#!/usr/bin/env python
"""Time one vault contact or landing with two revisions of handspring, in turns, each in its own process.

A change to the compiled kernels cannot be timed against its predecessor inside one
process, and on a shared machine two runs minutes apart differ by more than the change.
This script runs the baseline's and the current checkout's `simulate.run` in alternating
child processes. Each child warms up, then calls `run` ``--calls`` times. The script
reports each process's fastest call (a process's median moves with the machine's phases;
its fastest call much less) and, per revision, the median and the range over the turns.
It also checks that both revisions took the same steps and RHS evaluations to the same
take-off time.

The baseline is another checkout (its compiled kernels are cached apart, by their source
hash), e.g.::

    git worktree add /tmp/base HEAD~1
    python benchmarks/bench_revisions.py --baseline /tmp/base --turns 8 --trial demo:vault-L1 --trial landing:forward:3
    git worktree remove /tmp/base

``--trial landing:VAULT:MODEL`` times a 100 ms landing (Table A7's touchdown, Table A8's
activations, the landing's default options) instead of a vault contact.

The first turn of a fresh baseline compiles its kernels (two to three minutes).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

CHILD = r"""
import json, sys, time
from handspring.integrate.simulate import SimulationOptions, run
from handspring.models.vault import setup_vault
from handspring.models.vault_parameters import default_parameters
from handspring.trials.vault_trial import load_vault_trial, resolve_trial
trial_name, friction, calls = sys.argv[1], sys.argv[2], int(sys.argv[3])
if trial_name.startswith("landing:"):  # landing:VAULT:MODEL, 100 ms from Table A7 with Table A8
    from handspring.models.landing import landing_options, setup_landing
    from handspring.models.landing_parameters import default_landing_parameters
    _, vault, number = trial_name.split(":")
    setup = setup_landing(default_landing_parameters(), vault, int(number))
    args = (setup.model, setup.y0, setup.mode0, 0.0, 0.1, landing_options())
else:
    trial = load_vault_trial(resolve_trial(trial_name))
    setup = setup_vault(trial, default_parameters(friction))
    args = (setup.model, setup.y0, setup.mode0, trial.initial.time, float(trial.time[-1]), SimulationOptions())
r = run(*args, index=setup.index)
times = []
for _ in range(calls):
    start = time.perf_counter()
    r = run(*args, index=setup.index)
    times.append(time.perf_counter() - start)
print(json.dumps({"times": times, "n_steps": r.n_steps, "n_rhs": r.n_rhs, "t_final": r.t_final}))
"""


def package_parent(baseline: Path) -> Path | None:
    """The directory that holds the baseline's ``handspring`` package: a checkout's ``src``, or
    ``baseline`` itself if the package is directly in it (an installed copy's site-packages)."""
    for parent in (baseline / "src", baseline):
        if (parent / "handspring" / "__init__.py").is_file():
            return parent
    return None


def child_run(package_dir: Path | None, trial: str, friction: str, calls: int) -> dict:
    """One child process importing handspring from ``package_dir`` (None: as this process
    would); its timings and counts."""
    env = dict(os.environ)
    if package_dir is not None:  # the kernel cache is keyed by the kernels' source (engine.jit): no clash
        env["PYTHONPATH"] = str(package_dir)
    out = subprocess.run([sys.executable, "-c", CHILD, trial, friction, str(calls)], env=env, check=True,
                         capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--baseline", type=Path, required=True,
                        help="checkout of the baseline revision (or a directory holding its handspring package)")
    parser.add_argument("--trial", action="append", help="demo:NAME, a trial file or landing:VAULT:MODEL (repeatable)")
    parser.add_argument("--friction", default="two-state", choices=("two-state", "pseudo-coulomb"))
    parser.add_argument("--turns", type=int, default=5)
    parser.add_argument("--calls", type=int, default=300, help="timed calls of run per process")
    parser.add_argument("--json", type=Path, help="write every figure to this file")
    a = parser.parse_args(argv)
    baseline = package_parent(a.baseline)
    if baseline is None:
        parser.error(f"--baseline {a.baseline}: no handspring package in it or in its src/")
    trials = a.trial or ["demo:vault-L1"]
    fastest = {(t, rev): [] for t in trials for rev in ("baseline", "current")}
    counts = {}
    for turn in range(a.turns):
        for rev, package_dir in (("baseline", baseline), ("current", None)):
            for t in trials:
                r = child_run(package_dir, t, a.friction, a.calls)
                fastest[t, rev].append(min(r["times"]) * 1e3)
                counts[t, rev] = (r["n_steps"], r["n_rhs"], r["t_final"])
        print(f"turn {turn + 1}/{a.turns} done", file=sys.stderr)
    results = []
    for t in trials:
        base, cur = np.median(fastest[t, "baseline"]), np.median(fastest[t, "current"])
        same = counts[t, "baseline"] == counts[t, "current"]
        results.append(dict(trial=t, friction=a.friction, baseline_ms=fastest[t, "baseline"],
                            current_ms=fastest[t, "current"], baseline_median_ms=base, current_median_ms=cur,
                            change=cur / base - 1.0, same_steps_rhs_takeoff=same))
        print(f"{t} {a.friction}: fastest of {a.calls} calls, median over {a.turns} turns: baseline {base:.3f} ms "
              f"({min(fastest[t, 'baseline']):.3f}-{max(fastest[t, 'baseline']):.3f}), current {cur:.3f} ms "
              f"({min(fastest[t, 'current']):.3f}-{max(fastest[t, 'current']):.3f}), {100 * (cur / base - 1):+.1f} %; "
              f"steps, RHS and take-off time {'the same' if same else 'DIFFER: ' + str(counts[t, 'baseline']) + ' vs ' + str(counts[t, 'current'])}")
    if a.json:
        a.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
