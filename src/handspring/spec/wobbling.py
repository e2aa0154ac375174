"""A wobbling mass: soft tissue that translates relative to its bone.

The wobbling body is attached to its host (the bone) by a planar joint at
its rest position; it translates along and across the host's axes and, by
default, rotates with the host (its rotation coordinate is held at 0, so its
generalised force is the coupling moment). Each translation is held by a
nonlinear spring-damper F = -k·u³ - c·u̇ (Table A4 of the landing paper;
k in N/m³, c in N·s/m). Set ``rotation_stiffness`` to let it rotate
individually on a torsional spring instead (used by the demonstration
"truth" model).
"""

from __future__ import annotations

from dataclasses import dataclass

from handspring.spec.elements import Body, Constant, CoordinateSpring, ModelSpec, Planar, Vec2


@dataclass(frozen=True)
class WobblingMass:
    """Parameters of one wobbling mass (SI).

    ``at``: rest position of its CoM in the host body's frame (m);
    ``mass`` (kg) and ``inertia`` (kg·m², about its CoM); ``stiffness``
    k (N/m³) and ``damping`` c (N·s/m) of each translational coupling.
    """

    name: str
    host: str
    at: Vec2
    mass: float
    inertia: float
    stiffness: float
    damping: float
    rotation_stiffness: float | None = None  # N·m/rad; None = rotates with the host
    rotation_damping: float = 0.0  # N·m·s/rad


def add_wobbling_mass(spec: ModelSpec, w: WobblingMass) -> tuple[str, str, str]:
    """Add the body, its planar joint and couplings to ``spec``.

    Returns the coordinate names (along, across, rotation): ``<name>_x``,
    ``<name>_y`` (m, host axes) and ``<name>_angle`` (rad).
    """
    spec.add(Body(w.name, mass=w.mass, inertia=w.inertia), Planar(w.name, w.host, w.name, at=w.at))
    along, across, rotation = f"{w.name}_x", f"{w.name}_y", f"{w.name}_angle"
    for coord in (along, across):
        spec.add(CoordinateSpring(f"{coord}_coupling", coord, k3=w.stiffness, c1=w.damping))
    if w.rotation_stiffness is None:
        spec.prescribe(rotation, Constant(0.0))
    else:
        spec.add(CoordinateSpring(f"{rotation}_coupling", rotation, k1=w.rotation_stiffness, c1=w.rotation_damping))
    return along, across, rotation
