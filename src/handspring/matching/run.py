"""One matching run: optimiser + evaluator + journal + outputs in a directory.

Files written to ``out`` (every generation, atomically; by a background
thread while the next generation is scored, one generation at a time):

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
    best_components: object = None  # the objective's score components of x, where the caller asked for them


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
    best = {"x": None, "f": np.inf}
    start_time = time.perf_counter()
    computed = {"n": 0}
    bar = _Progress(generations, progress, f"{optimizer} ({space.size} parameters)")
    checkpoints = _Checkpointer(out, journal, space, write_best)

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
        checkpoints.submit(history, best)
        bar.update(generation, best["f"], mean, computed["n"] / wall if wall > 0 else 0.0)

    try:
        RUNNERS[optimizer](evaluate, space.to_unit(space.start), int(seed), int(generations), int(population),
                           on_generation)
    finally:
        bar.close()
        checkpoints.close()
        journal.save()
    wall = time.perf_counter() - start_time
    result = MatchResult(best["x"], best["f"], len(journal), journal.replayed, len(history), wall, history, out)
    checkpoints.write(history, best)
    run = {**meta, "evaluator": getattr(evaluator, "description", type(evaluator).__name__),
           "evaluations": result.n_evaluations, "replayed_from_checkpoint": result.n_replayed,
           "generations_run": result.generations, "best_score": result.score, "wall_time_s": wall,
           "evaluations_per_s": computed["n"] / wall if wall > 0 else None,
           "versions": _versions(), **(describe or {})}
    atomic_write_text(out / "run.json", json.dumps(run, indent=2, default=str))
    return result


class _Checkpointer:
    """Writes a generation's checkpoint in a background thread while the next generation is
    scored (the workers would otherwise wait for it: about 5 ms per generation here).

    At most one write is in flight and each starts after the previous one finished, so the
    files always hold whole generations: each is replaced atomically, the journal first (a run
    killed between two files has a journal one generation ahead of its history, and resume
    goes by the journal). The best files are rewritten only when the best score changed. A
    failed write is raised at the next generation."""

    def __init__(self, out: Path, journal: Journal, space, write_best):
        from concurrent.futures import ThreadPoolExecutor

        self.out, self.journal, self.space, self.write_best = out, journal, space, write_best
        self._thread = ThreadPoolExecutor(1, thread_name_prefix="checkpoint")
        self._pending = None
        self._written = None  # the best score the best files hold

    def submit(self, history, best) -> None:
        self.wait()
        x, f = self.journal.x, self.journal.f  # a snapshot: record() replaces them, never edits them
        self._pending = self._thread.submit(self._write_all, x, f, list(history), dict(best))

    def wait(self) -> None:
        if self._pending is not None:
            pending, self._pending = self._pending, None
            pending.result()

    def close(self) -> None:
        try:
            self.wait()
        finally:
            self._thread.shutdown()

    def _write_all(self, x, f, history, best) -> None:
        self.journal.save(x, f)
        self.write(history, best)

    def write(self, history, best) -> None:
        """history.csv, and best.json plus the objective's best file if the best changed."""
        lines = ["generation,evaluations,best,mean,wall_s"] + [
            f"{h['generation']},{h['evaluations']},{h['best']!r},{h['mean']!r},{h['wall_s']:.4f}" for h in history]
        atomic_write_text(self.out / "history.csv", "\n".join(lines) + "\n")
        if best["x"] is None or best["f"] == self._written:
            return
        atomic_write_text(self.out / "best.json", json.dumps({"score": best["f"],
                                                              "parameters": self.space.as_dict(best["x"])}, indent=2))
        if self.write_best is not None:
            self.write_best(best["x"], self.out)
        self._written = best["f"]


def _versions() -> dict:
    import numba
    import scipy

    import handspring

    return {"handspring": getattr(handspring, "__version__", "dev"), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__}
