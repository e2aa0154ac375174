"""The multi-layer landing mat (landing paper Table A6; MODELS.md §2).

Topology **(choice)**, documented in docs/models/landing.md::

    force plate (world)
      └─ layer 3 (mass m3)   vertical slide, spring-damper k3, c3 to the plate
           └─ layer 2 (m2)   horizontal and vertical slides on layer 3:
                             vertical k2, c2 to layer 3; horizontal kh, ch
                             (to layer 3, which passes it to the plate)
    layer 1: the foot–mat interface, unilateral spring-dampers between the
             foot's contact points and layer 2's top surface (added by the
             model that stands on the mat, see :func:`interface_contacts`).

Coordinates are displacements (m) from the mat's static equilibrium under
its own weight, so an unloaded mat starts at rest at zero. The model's
ground reaction force is the force on the plate minus that static weight (a
tared plate): VGRF = -k3·y3 - c3·ẏ3, HGRF = -kh·x2 - ch·ẋ2 (N, world axes,
upward and +x positive).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from handspring.spec.elements import Body, CoordinateSpring, ModelSpec, PointContact, Prismatic, Vec2

SURFACE_BODY = "mat_layer2"  # the layer the feet press on; its frame origin lies on the top surface
LAYER3_Y, LAYER2_X, LAYER2_Y = "mat_layer3_y", "mat_layer2_x", "mat_layer2_y"


@dataclass(frozen=True)
class MatLayers:
    """Table A6 values (SI): masses (kg), stiffness (N/m), damping (N·s/m)."""

    interface_stiffness: float
    interface_damping: float
    layer2_mass: float
    layer2_vertical_stiffness: float
    layer2_vertical_damping: float
    layer2_horizontal_stiffness: float
    layer2_horizontal_damping: float
    layer3_mass: float
    layer3_stiffness: float
    layer3_damping: float

    @classmethod
    def from_parameters(cls, mat) -> MatLayers:
        """From :class:`handspring.models.landing_parameters.MatParameters`."""
        return cls(
            mat.layer1.vertical_stiffness, mat.layer1.vertical_damping,
            mat.layer2.mass, mat.layer2.vertical_stiffness, mat.layer2.vertical_damping,
            mat.layer2.horizontal_stiffness or 0.0, mat.layer2.horizontal_damping or 0.0,
            mat.layer3.mass, mat.layer3.vertical_stiffness, mat.layer3.vertical_damping,
        )


def add_landing_mat(spec: ModelSpec, mat: MatLayers, at: Vec2 = (0.0, 0.0)) -> str:
    """Add layers 2 and 3 with their springs to ``spec`` (top surface at ``at``
    at rest); returns the name of the surface body for the interface contacts."""
    g = -spec.gravity[1]
    spec.add(
        Body("mat_layer3", mass=mat.layer3_mass),
        Prismatic(LAYER3_Y, "world", "mat_layer3", axis=(0.0, 1.0), at=at),
        Body("mat_layer2_slide"),
        Prismatic(LAYER2_X, "mat_layer3", "mat_layer2_slide", axis=(1.0, 0.0)),
        Body(SURFACE_BODY, mass=mat.layer2_mass),
        Prismatic(LAYER2_Y, "mat_layer2_slide", SURFACE_BODY, axis=(0.0, 1.0)),
        # rest lengths put the static equilibrium under the mat's own weight at q = 0
        CoordinateSpring("mat_layer3_support", LAYER3_Y, rest=(mat.layer2_mass + mat.layer3_mass) * g / mat.layer3_stiffness,
                         k1=mat.layer3_stiffness, c1=mat.layer3_damping),
        CoordinateSpring("mat_layer2_vertical", LAYER2_Y, rest=mat.layer2_mass * g / mat.layer2_vertical_stiffness,
                         k1=mat.layer2_vertical_stiffness, c1=mat.layer2_vertical_damping),
        CoordinateSpring("mat_layer2_horizontal", LAYER2_X, k1=mat.layer2_horizontal_stiffness,
                         c1=mat.layer2_horizontal_damping),
    )
    return SURFACE_BODY


def interface_contacts(mat: MatLayers, points: dict[str, tuple[str, Vec2]], max_penetration: float = 0.15):
    """Layer 1: one unilateral linear spring-damper per contact point.

    ``points`` maps a contact name to (body, point in that body's frame).
    **(choice)** Table A6's layer-1 stiffness and damping are shared equally
    between the points, so all points in contact together give the table's
    values.
    """
    n = len(points)
    return [
        PointContact(name, body, point, SURFACE_BODY, stiffness=mat.interface_stiffness / n,
                     damping=mat.interface_damping / n, law="linear", max_penetration=max_penetration)
        for name, (body, point) in points.items()
    ]


def plate_forces(mat: MatLayers, q_layer3, qd_layer3, q_layer2_x, qd_layer2_x) -> tuple[np.ndarray, np.ndarray]:
    """(vertical, horizontal) force of the plate on the mat, tared (N, world axes)."""
    vertical = -mat.layer3_stiffness * np.asarray(q_layer3) - mat.layer3_damping * np.asarray(qd_layer3)
    horizontal = (-mat.layer2_horizontal_stiffness * np.asarray(q_layer2_x)
                  - mat.layer2_horizontal_damping * np.asarray(qd_layer2_x))
    return vertical, horizontal
