"""Passive end stops of the gymnast's leg joints as model elements, both legs in one.

The coefficients are one leg's (Anderson & Pandy 1999; the landing parameters'
``joint_limits``); the planar models move both legs with one coordinate, so the
torques are doubled. Used by the landing model, and by torque-driven hips and
knees on the table and in the air.
"""

from __future__ import annotations

from handspring.spec import CoordinateLimit


def both_legs_end_stop(coordinate: str, c, sign: float = 1.0, offset: float = 0.0) -> CoordinateLimit:
    """The end stop of one leg's coefficients ``c`` (k1..k4, lower, upper) on a coordinate that
    moves both legs (the torques doubled), its angle a = sign·q + offset (rad)."""
    return CoordinateLimit(f"{coordinate}_limit", coordinate, k1=2.0 * c.k1, k2=c.k2, k3=2.0 * c.k3, k4=c.k4,
                           lower=c.lower, upper=c.upper, sign=sign, offset=offset)
