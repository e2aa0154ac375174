"""Compile the kernels ahead of their first use, and know whether that has been done.

numba compiles each kernel on its first call (minutes on 2 cores from an empty
cache, docs/performance.md) and keeps the result in the kernel cache
(:func:`handspring.engine.jit.kernel_cache_dir`, one directory per kernel
source). Every model has one type (:mod:`handspring.engine.model`), so the
integrator and the output pass, nearly all of the compile, are shared by every
model *family*: the vault contact, the vault match's batch of contacts, the
landing and the post-flight; the first family compiles them, each family adds
only its own small kernels. Warming a family runs one small simulation of it,
which compiles (or loads) every kernel that family's commands call, and leaves
a marker file in the cache directory, so a later process knows without
compiling. ``handspring warm-up`` warms every family (for cluster images and
CI); a command that finds its family cold says so at once
(:func:`handspring.cli.options.warm_kernels`).
"""

from __future__ import annotations

import time
from pathlib import Path

from handspring.engine.jit import kernel_cache_dir

FAMILIES = ("vault", "vault-batch", "landing", "flight")
MARKER = "warm-{}"
# s, 2 cores, empty cache (a cold `simulate vault` as a whole process, bench_compile.py;
# docs/performance.md): the shared kernels, then each family's own
SHARED_SECONDS = 150
OWN_SECONDS = {"vault": 1, "vault-batch": 11, "landing": 3, "flight": 1}


def typical_seconds(families) -> float:
    """About how long compiling ``families`` takes (s), on 2 cores."""
    shared = 0 if any(is_warm(f) for f in FAMILIES) else SHARED_SECONDS
    return shared + sum(OWN_SECONDS[f] for f in families)


def _marker(family: str) -> Path:
    return kernel_cache_dir() / MARKER.format(family)


def is_warm(family: str) -> bool:
    """Whether ``family``'s kernels are in the cache (its marker exists)."""
    return _marker(family).is_file()


def cold(families) -> list[str]:
    """The families of ``families`` whose kernels still need compiling."""
    return [f for f in families if not is_warm(f)]


def _simulate(family: str) -> None:
    from handspring.models.landing import simulate_landing
    from handspring.models.landing_parameters import default_landing_parameters
    from handspring.models.vault import simulate_vault
    from handspring.models.vault_parameters import default_parameters
    from handspring.trials.vault_trial import load_vault_trial, resolve_trial

    if family == "landing":
        simulate_landing(default_landing_parameters(), "forward", 3)
        return
    if family == "vault-batch":
        from handspring.matching.vault_match import vault_objective

        vault_objective(("demo:vault-L1",), "two-state")[0].warm_up()
        return
    params = default_parameters("two-state")
    contact = simulate_vault(load_vault_trial(resolve_trial("demo:vault-L1")), params)
    if family == "flight":
        from handspring.models.flight import LandingPreparation, simulate_flight

        simulate_flight(contact, params, preparation=LandingPreparation())


def warm_up(families=FAMILIES) -> dict[str, float]:
    """Compile (or load) the kernels of ``families``; {family: seconds it took}."""
    taken = {}
    for family in families:
        if family not in FAMILIES:
            raise ValueError(f"unknown kernel family {family!r}; expected one of {FAMILIES}")
        start = time.perf_counter()
        _simulate(family)
        taken[family] = time.perf_counter() - start
        marker = _marker(family)
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.write_text(f"{taken[family]:.1f} s\n")
    return taken
