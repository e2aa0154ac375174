"""Shared small models for the engine physics tests.

Every model here is a hand-checkable mechanism built through the public
builder (:mod:`handspring.spec`), so the tests exercise the whole path
spec → compile → compiled forward pass → hybrid integrator.

The "block" is a point mass on a straight surface: world → ``bx`` (prismatic
along the surface, free, the friction lock coordinate) → massless frame
``slider`` → ``by`` (prismatic along the surface normal, free) → ``block``.
Its contact point is the block's origin (= its CoM), so the friction force
exerts no moment and the normal and tangential motions decouple exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from handspring.integrate import simulate
from handspring.spec import (
    Body,
    ModelSpec,
    PointContact,
    PointSpring,
    Prismatic,
    PseudoCoulombFriction,
    TimeFunction,
    TwoStateFriction,
    compile_model,
)

G = 9.81  # m/s²
CONTACT_K = 1e7  # N/m, stiff ground
CONTACT_D = 1e3  # N·s/m², R_n = -K d - D v |d|: little bounce (unused at equilibrium)

# Tight integrator settings: the analytic checks below go far beyond 1e-6.
TIGHT = simulate.SimulationOptions(rtol=1e-10, atol=1e-12, tolerance_time_scale=1.0, stop_at_takeoff=False)


@dataclass
class Block:
    """A compiled block model plus the numbers a test needs."""

    model: object
    index: object
    mass: float
    g: float  # gravity magnitude (m/s²)
    alpha: float  # incline angle (rad), downhill is -bx
    normal_force: float  # N = m g cos α (N)
    d0: float  # equilibrium penetration -N/K (m)

    def y0(self, x=0.0, v=0.0):
        """State at the equilibrium penetration with tangential position x, velocity v."""
        return np.array([x, self.d0, v, 0.0])


def build_block(mass=1.0, alpha=0.0, tilt="gravity", friction="two_state", mu_s=0.6, mu_k=0.4, v0=1e-4,
                b=1e3, v_lim=1e-2, spring_k=None, drive_speed=None, t_end=10.0) -> Block:
    """Block on a surface inclined by ``alpha``.

    tilt="gravity": level surface, gravity (-g sin α, -g cos α).
    tilt="surface": gravity (0, -g), surface tangent (cos α, sin α) and the
    block's prismatic axes rotated with it (``bx`` along, ``by`` normal).
    Optional: a PointSpring of stiffness ``spring_k`` from the block to a
    massless ``driver`` moved along the surface at ``drive_speed`` (m/s).
    """
    if tilt == "gravity":
        gravity = (-G * math.sin(alpha), -G * math.cos(alpha))
        axis, angle0, tangent = (1.0, 0.0), 0.0, (1.0, 0.0)
    else:
        gravity = (0.0, -G)
        axis, angle0, tangent = (math.cos(alpha), math.sin(alpha)), alpha, (math.cos(alpha), math.sin(alpha))
    normal_force = mass * G * math.cos(alpha)
    d0 = -normal_force / CONTACT_K
    spec = ModelSpec(gravity=gravity, source="<block>")
    spec.add(
        Body("slider"), Body("block", mass=mass, inertia=0.1),
        Prismatic("bx", "world", "slider", axis=axis, angle0=angle0),
        Prismatic("by", "slider", "block", axis=(0.0, 1.0)),
        PointContact("c", "block", (0.0, 0.0), "world", surface_tangent=tangent,
                     stiffness=CONTACT_K, damping=CONTACT_D),
    )
    if friction == "two_state":
        spec.add(TwoStateFriction("f", ("c",), lock="bx", mu_s=mu_s, mu_k=mu_k, v0=v0))
    else:
        spec.add(PseudoCoulombFriction("f", ("c",), reference="c", mu=mu_s, b=b, v_lim=v_lim))
    if spring_k is not None:
        # driver slides along the world x axis (level surface only); the spring's far
        # end sits at the block's equilibrium height so the spring stays horizontal
        spec.add(Body("driver"), Prismatic("drive", "world", "driver", axis=(1.0, 0.0)),
                 PointSpring("s", "block", (0.0, 0.0), "driver", (0.0, d0), stiffness=spring_k))
        coefs = np.array([[0.0, drive_speed, 0.0, 0.0, 0.0, 0.0]])  # q = V t
        spec.prescribe("drive", TimeFunction(np.array([0.0, t_end]), coefs))
    model, index = compile_model(spec)
    assert index.free == ("bx", "by")
    return Block(model, index, mass, G, alpha, normal_force, d0)


@pytest.fixture(scope="session")
def block_factory():
    """``build_block`` as a fixture (models are cheap to compile; kernels are cached)."""
    return build_block



@pytest.fixture(scope="session")
def tight():
    """Integrator options for analytic comparisons (rtol 1e-10, atol 1e-12 on every component, no
    take-off stop)."""
    return TIGHT
