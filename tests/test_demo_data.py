"""The bundled demonstration vault trials (handspring/data/trials).

MODELS.md §3: no recorded trials are published, so the demos are generated
and must say so; the generator is seeded, so regenerating them must give the
bundled files byte for byte.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from handspring.trials.demo_vault import DEMOS, generate
from handspring.trials.vault_trial import load_vault_trial, resolve_trial

NAMES = ("vault-L1", "vault-L2", "vault-L3")


def bundled(name: str) -> Path:
    return resolve_trial(f"demo:{name}")


def test_demo_set():
    """Exactly the three demos vault-L1..L3 are bundled and generated (besides the landing demos)."""
    assert tuple(DEMOS) == NAMES
    root = bundled(NAMES[0]).parent
    assert sorted(p.name for p in root.iterdir() if p.suffix in (".toml", ".csv") and p.name.startswith("vault-")) \
        == sorted(f"{n}{s}" for n in NAMES for s in (".toml", ".csv"))


@pytest.mark.parametrize("name", NAMES)
def test_trial_files_say_generated(name):
    """The TOML has origin = "generated" and a description containing the
    word GENERATED (upper case) and "not a recorded performance"; the CSV's
    first line is a comment saying the data are generated and not recorded;
    the loaded trial reports origin 'generated'."""
    toml_path = bundled(name)
    doc = tomllib.loads(toml_path.read_text())
    assert doc["trial"]["origin"] == "generated"
    assert "GENERATED" in doc["trial"]["description"]
    assert "not a recorded performance" in doc["trial"]["description"]
    csv_path = toml_path.parent / doc["kinematics"]["file"]
    assert csv_path.name == f"{name}.csv"
    first = csv_path.read_text().splitlines()[0]
    assert first.startswith("#"), first
    # the CSV note is lower case ("# generated demonstration data, ..."): word checked case-insensitively
    assert "generated" in first.lower() and "not a recorded" in first.lower(), first
    assert load_vault_trial(toml_path).origin == "generated"


def test_regeneration_is_byte_identical(tmp_path):
    """``generate(tmp_path)`` (seed 20101, truth simulation + noise) rewrites
    all six files identically to the bundled ones, byte for byte."""
    written = generate(tmp_path)
    assert [p.name for p in written] == [f"{n}.toml" for n in NAMES]
    for name in NAMES:
        for suffix in (".toml", ".csv"):
            new = (tmp_path / f"{name}{suffix}").read_bytes()
            old = bundled(name).with_suffix(suffix).read_bytes()
            if new != old:
                a, b = new.decode().splitlines(), old.decode().splitlines()
                diff = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
                pytest.fail(f"{name}{suffix} differs from the bundled file first at line {diff + 1}:\n"
                            f"  regenerated: {a[diff] if diff < len(a) else '<EOF>'}\n"
                            f"  bundled:     {b[diff] if diff < len(b) else '<EOF>'}")
