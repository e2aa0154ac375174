"""One technique optimisation from the command line's options to ``best.toml``
(``handspring optimise vault``): the objective built and checked, the workers started,
the optimiser run with the match's checkpoint and resume (:func:`handspring.matching.run.run_match`).

Files in ``out`` beyond the match's (journal, history.csv, best.json):

* ``best.toml``: the best technique (:mod:`handspring.models.vault_technique` format),
  replayed by ``handspring simulate whole-vault --technique``; with ``landing``,
  ``best_landing_activations.toml`` (``--activations``);
* ``run.json``: the match's run record plus ``simulations_per_s``, ``objective``,
  ``best`` (its objective value, loads, balance, feasibility) and ``start``
  (the same for the start technique), ``limits`` and ``balance_margin_m``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from handspring.common.errors import InputError
from handspring.matching.evaluators import make_evaluator, start_workers
from handspring.matching.journal import atomic_write_text
from handspring.matching.run import MatchResult, run_match
from handspring.models.landing_activations import activations_toml
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault_parameters import FRICTION_KINDS, default_parameters
from handspring.models.vault_technique import check_joints, technique_toml
from handspring.models.whole_vault import simulate_whole_vault
from handspring.subject.demo_subject import resolve_subject
from handspring.subject.subject_file import apply_to_landing, apply_to_vault
from handspring.technique.objective import (
    BALANCE_MARGIN_M,
    VaultTechniqueObjective,
    best_constant_start,
    preparation_from,
    technique_from,
    technique_space,
)
from handspring.trials.vault_trial import load_vault_trial, resolve_trial


@dataclass
class TechniqueRun:
    objective: VaultTechniqueObjective
    result: MatchResult
    best: dict  # the objective's components at the best vector
    start: dict  # ... and at the start vector
    origin: str  # the trial's data origin


def technique_objective(trial: str, joints, objective: str = "rotation", limits: dict | None = None,
                        friction: str = "two-state", landing_model: int = 3, subject: str = "demo:subject",
                        balance_margin_m: float = BALANCE_MARGIN_M, flight: bool = False,
                        landing: bool = False) -> tuple[VaultTechniqueObjective, str]:
    """(objective, the trial's data origin); every input is checked here, before any simulation."""
    joints = check_joints(joints)
    if friction not in FRICTION_KINDS:
        raise InputError("<command line>", "--friction", f"must be one of {', '.join(FRICTION_KINDS)}, got {friction!r}")
    if not balance_margin_m > 0:
        raise InputError("<command line>", "--balance-margin", f"must be positive (m), got {balance_margin_m}")
    loaded = load_vault_trial(resolve_trial(trial))
    person = resolve_subject(subject)
    vault = apply_to_vault(default_parameters(friction), person)
    landing_params = apply_to_landing(default_landing_parameters(), person)
    space = technique_space(joints, loaded.initial.time, flight=flight, landing=landing_params if landing else None)
    return VaultTechniqueObjective(trial, space, vault, landing_params, objective, dict(limits or {}), landing_model,
                                   balance_margin_m), loaded.origin


def run_vault_optimisation(trial: str, joints, objective: str, limits: dict, evaluations: int, optimizer: str,
                           population: int, workers: int, scheduler: str | None, seed: int, out: Path,
                           resume: bool = False, friction: str = "two-state", landing_model: int = 3,
                           subject: str = "demo:subject", balance_margin_m: float = BALANCE_MARGIN_M,
                           progress: bool = True, flight: bool = False, landing: bool = False) -> TechniqueRun:
    """Optimise the contact technique of ``joints`` for ``objective`` over about ``evaluations``
    whole vaults (whole generations of ``population``); see the module docstring for the files."""
    if optimizer not in ("ga", "cmaes"):
        raise InputError("<command line>", "--optimizer", f"must be ga or cmaes, got {optimizer!r}")
    if evaluations < 2 * population:
        raise InputError("<command line>", "--evaluations", f"at least two generations of --population "
                         f"{population} ({2 * population}), got {evaluations}")
    goal, origin = technique_objective(trial, joints, objective, limits, friction, landing_model, subject,
                                       balance_margin_m, flight, landing)
    x0, start = best_constant_start(goal)
    if "error" in start:
        raise InputError(trial, "(trial)", "no constant-activation technique gives a whole vault that can be "
                         f"simulated, so there is nowhere to start: {start['error']}")
    goal = goal.with_start(x0)
    generations = math.ceil(evaluations / population)
    evaluator = make_evaluator(goal, workers, scheduler)
    try:
        start_workers(evaluator)
        identity = {"model": "whole-vault technique", "trial": trial, "objective": objective, "friction": friction,
                    "landing_model": landing_model, "subject": subject, "limits": dict(sorted(goal.limits.items())),
                    "balance_margin_m": balance_margin_m, "flight": flight, "landing": landing}

        def write_best(x, directory: Path):
            comment = f"optimised for {objective} on {trial} ({origin} data)"
            # the [flight] table always: the preparation the vaults were evaluated with, chosen or default
            atomic_write_text(directory / "best.toml", technique_toml(technique_from(goal.space, x),
                                                                      preparation_from(goal.space, x), comment=comment))
            acts = goal.landing_activations(x)
            if acts is not None:
                atomic_write_text(directory / "best_landing_activations.toml", activations_toml(acts, comment=comment))

        result = run_match(goal, goal.space, optimizer, evaluator, out, seed=seed, generations=generations,
                           population=population, resume=resume, progress=progress, write_best=write_best,
                           identity=identity, describe={"data_origin": [origin]})
        best = evaluator.components(result.x)
    finally:
        evaluator.close()
    _complete_run_record(Path(out), best, start)
    return TechniqueRun(goal, result, best, start, origin)


def _complete_run_record(out: Path, best: dict, start: dict) -> None:
    run = json.loads((out / "run.json").read_text())
    run.update(simulations_per_s=run["evaluations_per_s"], best=best, start=start, feasible=bool(best.get("feasible")))
    atomic_write_text(out / "run.json", json.dumps(run, indent=2, default=float))


def best_against_recorded(run: TechniqueRun):
    """(the best technique's whole vault, the trial's angle-driven whole vault) for the figure."""
    goal = run.objective
    trial, _ = goal.prepare()
    recorded = simulate_whole_vault(trial, goal.vault_params, goal.landing_params, goal.landing_model)
    return goal.simulate(run.result.x), recorded
