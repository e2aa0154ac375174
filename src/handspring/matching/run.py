"""One matching run: optimiser + evaluator + journal + outputs in a directory.

Files written to ``out`` (every generation, atomically):

* ``journal.npz``: every scored vector (physical units) and its score, and the
  run's identity (optimiser, seed, sizes, objective); ``--resume`` replays it;
* ``history.csv``: generation, evaluations so far, best score so far, the
  generation's mean score, wall time;
* ``best.json``: the best vector by name with its score;
* whatever the objective's ``write_best(x, out)`` writes (the vault's
  ``best.toml`` parameter file, the landing's ``best_activations.toml``);
* at the end ``run.json``: options, seed, evaluator, evaluations, run time,
  versions and the trials' data origin.
"""

from __future__ import annotations

import json
import platform
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from handspring.errors import InputError
from handspring.matching.journal import Journal, atomic_write_text
from handspring.matching.optimizers import RUNNERS, check_optimizer
from handspring.matching.space import ParameterSpace


@dataclass
class MatchResult:
    x: np.ndarray  # best vector, physical units
    score: float
    n_evaluations: int
    n_replayed: int
    generations: int
    wall_time_s: float
    history: list = field(default_factory=list)
    out: Path | None = None


class _Progress:
    """A rich progress bar: generation, best and mean score, evaluations per second, ETA."""

    def __init__(self, total: int, enabled: bool, label: str):
        self.enabled = enabled
        if not enabled:
            return
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                            TextColumn("best {task.fields[best]:.3f}  mean {task.fields[mean]:.3f}  "
                                       "{task.fields[rate]:.0f} eval/s"), TimeRemainingColumn(), transient=False)
        self.bar.start()
        self.task = self.bar.add_task(label, total=total, best=float("nan"), mean=float("nan"), rate=0.0)

    def update(self, generation, best, mean, rate):
        if self.enabled:
            self.bar.update(self.task, completed=generation, best=best, mean=mean, rate=rate)

    def close(self):
        if self.enabled:
            self.bar.stop()


def run_match(objective, space: ParameterSpace, optimizer: str, evaluator, out: Path, *, seed: int = 0,
              generations: int = 200, population: int = 50, resume: bool = False, progress: bool = True,
              write_best=None, identity: dict | None = None, describe: dict | None = None) -> MatchResult:
    """Minimise ``objective`` over ``space``; see the module docstring for the files."""
    check_optimizer(optimizer)
    if generations < 1 or (optimizer != "nelder-mead" and population < 2):
        raise InputError("<command line>", "--generations/--population", "need at least 1 generation and a "
                         "population of at least 2")
    if optimizer == "cmaes" and space.size < 2:
        raise InputError("<command line>", "--optimizer", "cmaes needs at least 2 parameters (the cma library "
                         "does not do one dimension); use nelder-mead or ga")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    meta = {"optimizer": optimizer, "seed": int(seed), "generations": int(generations),
            "population": int(population), "parameters": list(space.names),
            "lower": space.lower.tolist(), "upper": space.upper.tolist(), **(identity or {})}
    journal = Journal.open(out, meta, space.size, resume)
    history: list = []
    best = {"x": None, "f": np.inf, "written": None}  # written: the best score the best files hold
    start_time = time.perf_counter()
    computed = {"n": 0}
    bar = _Progress(generations, progress, f"{optimizer} ({space.size} parameters)")

    def evaluate(U):
        X = space.from_unit(U)
        f, unknown = journal.lookup(X)
        journal.replayed += int((~unknown).sum())
        if unknown.any():
            f[unknown] = evaluator(X[unknown])
            journal.record(X[unknown], f[unknown])
            computed["n"] += int(unknown.sum())
        i = int(np.argmin(f))
        if f[i] < best["f"]:
            best["f"], best["x"] = float(f[i]), X[i].copy()
        return f

    def on_generation(generation, U, scores):
        wall = time.perf_counter() - start_time
        mean = float(np.mean(scores)) if len(scores) else float("nan")
        history.append({"generation": generation, "evaluations": len(journal), "best": best["f"], "mean": mean,
                        "wall_s": wall})
        journal.save()
        _write_checkpoint(out, history, space, best, write_best)
        bar.update(generation, best["f"], mean, computed["n"] / wall if wall > 0 else 0.0)

    try:
        RUNNERS[optimizer](evaluate, space.to_unit(space.start), int(seed), int(generations), int(population),
                           on_generation)
    finally:
        bar.close()
        journal.save()
    wall = time.perf_counter() - start_time
    result = MatchResult(best["x"], best["f"], len(journal), journal.replayed, len(history), wall, history, out)
    _write_checkpoint(out, history, space, best, write_best)
    run = {**meta, "evaluator": getattr(evaluator, "description", type(evaluator).__name__),
           "evaluations": result.n_evaluations, "replayed_from_checkpoint": result.n_replayed,
           "generations_run": result.generations, "best_score": result.score, "wall_time_s": wall,
           "evaluations_per_s": computed["n"] / wall if wall > 0 else None,
           "versions": _versions(), **(describe or {})}
    atomic_write_text(out / "run.json", json.dumps(run, indent=2, default=str))
    return result


def _write_checkpoint(out: Path, history, space, best, write_best) -> None:
    lines = ["generation,evaluations,best,mean,wall_s"] + [
        f"{h['generation']},{h['evaluations']},{h['best']!r},{h['mean']!r},{h['wall_s']:.4f}" for h in history]
    atomic_write_text(out / "history.csv", "\n".join(lines) + "\n")
    if best["x"] is not None and best["written"] != best["f"]:  # rewritten only when the best changed
        atomic_write_text(out / "best.json", json.dumps({"score": best["f"], "parameters": space.as_dict(best["x"])},
                                                        indent=2))
        if write_best is not None:
            write_best(best["x"], out)
        best["written"] = best["f"]


def _versions() -> dict:
    import numba
    import scipy

    import handspring

    return {"handspring": getattr(handspring, "__version__", "dev"), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__}
