"""Shared test models of the integrator tests."""

from __future__ import annotations

import pytest

from handspring.spec import Body, CoordinateSpring, ModelSpec, Prismatic, compile_model


@pytest.fixture(scope="session")
def mass_spring():
    """Builder of an undamped mass-spring along x without gravity: ``mass_spring(mass, omega)``
    returns the compiled model (one free coordinate x, ω = √(k/m) in rad/s)."""

    def build(mass: float, omega: float):
        spec = ModelSpec(gravity=(0.0, 0.0), source="<mass-spring>")
        spec.add(Body("mass", mass=mass, inertia=0.1), Prismatic("x", "world", "mass", axis=(1.0, 0.0)),
                 CoordinateSpring("spring", "x", k1=mass * omega**2))
        model, index = compile_model(spec)
        assert index.free == ("x",)
        return model

    return build
