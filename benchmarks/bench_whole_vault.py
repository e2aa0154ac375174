#!/usr/bin/env python
"""Wall-clock cost of one whole vault (table contact, post-flight, landing), phase by phase.

The demonstration gymnast (``demo:subject``) on ``--trial`` (default
demo:vault-L1, two-state friction), landing ``--landing-model`` (default 3)
with Table A8's forward activations. Each phase is integrated from its
prepared model and start state (models built once, as an optimiser would):

* the compiled hybrid integrator (``simulate.run``), and
* the SciPy reference backend (``scipy_backend.run_scipy``, DOP853 and RK45:
  the same compiled RHS, events and switches, SciPy's steps),

side by side in ``--repeat`` rounds after a warm-up; medians, ratios, steps and
RHS per phase, their sum, and ``simulate_whole_vault`` end to end (which
builds the flight and landing models on every call). ``--stiffness``: the
landing's largest Jacobian eigenvalue at a few instants, DP5's stable step
for it, and the state whose own (diagonal) entry is closest to it.

Usage::

    python benchmarks/bench_whole_vault.py [--repeat 10] [--trial demo:vault-L1] [--landing-model 3] [--stiffness]
        [--json F]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

try:  # run from a checkout without installing
    import handspring  # noqa: F401
except ImportError:  # pragma: no cover
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from handspring.integrate.scipy_backend import run_scipy
from handspring.integrate.simulate import SimulationOptions, run
from handspring.models.flight import EVENT_MARGIN_S, LandingPreparation, _pieces, simulate_flight
from handspring.models.landing import DURATION, landing_options
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault import setup_vault, simulate_vault
from handspring.models.vault_parameters import default_parameters
from handspring.models.whole_vault import landing_touchdown, simulate_whole_vault
from handspring.subject.demo_subject import resolve_subject
from handspring.subject.subject_file import apply_to_landing, apply_to_vault
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

BACKENDS = ("compiled", "DOP853", "RK45")
STIFFNESS_TIMES = (0.002, 0.02, 0.04, 0.06, 0.08, 0.098)  # s after the mat touchdown


def _runner(backend: str):
    if backend == "compiled":
        return run
    return lambda *a, **k: run_scipy(*a, method=backend, **k)


def phases(trial_name: str, landing_model: int):
    """Prepared (model, y0, mode0, t0, t_end, options, index) of the three phases."""
    subject = resolve_subject("demo:subject")
    vault = apply_to_vault(default_parameters("two-state"), subject)
    landing = apply_to_landing(default_landing_parameters(), subject)
    trial = load_vault_trial(resolve_trial(trial_name))
    vs = setup_vault(trial, vault)
    contact = simulate_vault(trial, vault, setup=vs)
    flight = simulate_flight(contact, vault, outputs=None, preparation=LandingPreparation())
    ls = landing_touchdown(flight, landing, landing_model)
    fs = flight.setup
    lo = landing_options()
    lo = SimulationOptions(**{**lo.__dict__, "stop_at_takeoff": False})
    return {
        "contact": [(vs.model, vs.y0, vs.mode0, trial.initial.time, float(trial.time[-1]), SimulationOptions(),
                     vs.index)],
        "flight": [(fs.model, None, fs.mode0, a, b, SimulationOptions(), fs.index)
                   for a, b in _pieces(fs, flight.touchdown_time - EVENT_MARGIN_S)],
        "landing": [(ls.model, ls.y0, ls.mode0, 0.0, DURATION, lo, ls.index)],
        "_flight_y0": fs.y0, "_args": (trial, vault, landing, landing_model),
    }


def time_phase(pieces, y0, backend: str) -> tuple[float, int, int]:
    """(seconds, steps, RHS) of one phase with ``backend``; flight pieces chain their states."""
    runner = _runner(backend)
    steps = rhs = 0
    start = time.perf_counter()
    y = y0
    for model, piece_y0, mode0, t0, t_end, options, index in pieces:
        traj = runner(model, piece_y0 if piece_y0 is not None else y, mode0, t0, t_end, options, index=index,
                      t_out=np.array([t_end]))
        y = traj.y_final
        steps += traj.n_steps
        rhs += traj.n_rhs
    return time.perf_counter() - start, steps, rhs


def landing_stiffness(prepared) -> list[dict]:
    """The landing's largest eigenvalue (1/s) at :data:`STIFFNESS_TIMES` and its nearest diagonal state."""
    from bench_landing import jacobian  # the sibling script (its directory is on sys.path)

    from handspring.engine.data import make_data

    model, y0, mode0, t0, t_end, options, index = prepared["landing"][0]
    traj = run(model, y0, mode0, t0, t_end, options, index=index, t_out=np.array(STIFFNESS_TIMES))
    names = [f"q {c}" for c in index.free] + [f"qd {c}" for c in index.free] + list(index.aux)
    data = make_data(model)
    rows = []
    for t, y, mode in zip(traj.t, traj.y, traj.mode):
        jac = jacobian(model, data, float(t), y.copy(), mode.copy())
        w = np.linalg.eigvals(jac)
        top = complex(w[int(np.argmax(np.abs(w)))])
        diagonal = int(np.argmin(np.abs(np.diag(jac) - top.real)))
        rows.append({"t_s": float(t), "abs": abs(top), "dp5_stable_step_ms": 1e3 * 3.3 / abs(top),
                     "nearest_diagonal": names[diagonal], "diagonal": float(jac[diagonal, diagonal])})
        print(f"landing t={t:.3f} s |lambda|={abs(top):8.0f} 1/s  DP5 h <= {rows[-1]['dp5_stable_step_ms']:.3f} ms"
              f"  diagonal {names[diagonal]} = {jac[diagonal, diagonal]:.0f}")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=10)
    ap.add_argument("--trial", default="demo:vault-L1")
    ap.add_argument("--landing-model", type=int, default=3)
    ap.add_argument("--stiffness", action="store_true")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    prepared = phases(args.trial, args.landing_model)
    stiffness = landing_stiffness(prepared) if args.stiffness else None
    names = ("contact", "flight", "landing")
    times = {(p, b): [] for p in names for b in BACKENDS}
    counts = {}
    for round_ in range(args.repeat + 1):  # round 0 warms up
        for p in names:
            for b in BACKENDS:
                wall, steps, rhs = time_phase(prepared[p], prepared["_flight_y0"], b)
                if round_:
                    times[p, b].append(wall)
                counts[p, b] = (steps, rhs)
    end_to_end = []
    for _ in range(max(3, args.repeat // 2) + 1):
        start = time.perf_counter()
        simulate_whole_vault(*prepared["_args"], outputs="kinematics")
        end_to_end.append(time.perf_counter() - start)
    rows = []
    print(f"{args.trial}, demo:subject, landing Model {args.landing_model}; median of {args.repeat} rounds")
    print(f"{'phase':<9}{'backend':<10}{'ms':>9}{'ratio':>8}{'steps':>7}{'RHS':>7}")
    for p in (*names, "total"):
        base = None
        for b in BACKENDS:
            ms = 1e3 * (float(np.median(times[p, b])) if p != "total" else
                        sum(float(np.median(times[q, b])) for q in names))
            steps, rhs = counts[p, b] if p != "total" else tuple(sum(counts[q, b][i] for q in names) for i in (0, 1))
            base = base or ms
            rows.append({"phase": p, "backend": b, "median_ms": ms, "ratio": ms / base, "steps": steps, "rhs": rhs})
            print(f"{p:<9}{b:<10}{ms:9.3f}{ms / base:8.2f}{steps:7d}{rhs:7d}")
    e2e = 1e3 * float(np.median(end_to_end[1:]))
    print(f"simulate_whole_vault end to end (building the flight and landing models): {e2e:.1f} ms")
    if args.json:
        args.json.write_text(json.dumps({"trial": args.trial, "landing_model": args.landing_model, "rows": rows,
                                         "end_to_end_ms": e2e, "landing_stiffness": stiffness}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
