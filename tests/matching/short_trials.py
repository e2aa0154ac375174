"""Trial files for the matching tests."""

from __future__ import annotations

import numpy as np

from handspring.trials.vault_trial import load_vault_trial, resolve_trial, save_vault_trial


def short_vault_trial(path, seconds: float = 0.1):
    """demo:vault-L1 cut ``seconds`` after its start, before any take-off, saved to ``path``."""
    trial = load_vault_trial(resolve_trial("demo:vault-L1"))
    keep = np.asarray(trial.time) <= trial.initial.time + seconds
    short = trial.model_copy(update={
        "time": np.asarray(trial.time)[keep],
        "joint_angles": {k: np.asarray(v)[keep] for k, v in trial.joint_angles.items()},
        "measured_histories": {k: np.asarray(v)[keep] for k, v in trial.measured_histories.items()}})
    return save_vault_trial(short, path)
