"""The planar 7-link wobbling-mass gymnast of the landing model, rooted at the foot.

Tree (each line: joint, coordinate):

    mat layer 2 ── upper_foot (planar: foot_x, foot_y, foot_angle; origin at the MP joint)
      upper_foot ── lower_foot        mp             free, passive spring (choice)
      upper_foot ── shank_distal      ankle          free, actuated
      shank_distal ── shank_proximal  shank_weld     held at 0: mid-shank bending moment
      shank_proximal ── thigh_distal  knee           free, actuated
      thigh_distal ── thigh_proximal  thigh_weld     held at 0: mid-thigh bending moment
      thigh_proximal ── trunk         hip            free, actuated
      trunk ── upper_arm              shoulder       free, actuated
      upper_arm ── lower_arm_hand     elbow          free, passive spring (choice)
    wobbling masses on trunk, thigh_proximal, shank_proximal (spec.wobbling)

Rooting at the foot makes foot stiction one locked coordinate (foot_x, the
MP joint's slide along the mat), as the hand is in the vault model. Every
link frame has its origin at the joint nearer the foot and its x axis along
the link away from it; the upper-foot axis points from the MP joint to the
ankle, the trunk's from the hip to the head.

Conventions (MODELS.md, Table A7), with the model gymnast facing +x, y up,
segment directions φ (world angles, degrees) taken anatomically (trunk hip →
head, thigh hip → knee, shank knee → ankle, foot ankle → MP, toes MP → toe,
upper arm shoulder → elbow, forearm elbow → hand); 180° is a straight joint
and each angle grows as the joint extends:

* hip θ_H = φ_trunk - φ_thigh;  knee θ_K = 180 + φ_shank - φ_thigh;
* ankle θ_A = φ_shank + 180 - φ_foot (grows in plantar flexion);
* MP θ_MP = φ_foot + 180 - φ_toes;  elbow θ_E = 180 - (φ_forearm - φ_arm);
* shoulder θ_S = φ_arm - φ_trunk + 180: 0 with the arm along the trunk
  pointing down, positive raising it in front **(choice)**, 180 overhead;
* trunk angle from the vertical, positive leaning back: φ_trunk = 90 + trunk
  angle **(choice)**: Table A7's -51.5° (backward vault) is then a 51.5°
  forward lean over the hips flexed to 130°, and its 19.6° (forward vault)
  a slight backward lean; the other sign would put the forward vault's feet
  almost vertical (foot 70° below horizontal) and its CoM 0.3 m ahead of
  the toes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from handspring.spec import Body, Constant, ModelSpec, Planar, Revolute
from handspring.spec.wobbling import WobblingMass, add_wobbling_mass

DEG = math.pi / 180.0
LINKS = ("trunk_head", "upper_arm", "lower_arm_hand", "thigh", "shank", "upper_foot", "lower_foot")
GYMNAST_BODIES = ("upper_foot", "lower_foot", "shank_distal", "shank_proximal", "thigh_distal", "thigh_proximal",
                  "trunk", "upper_arm", "lower_arm_hand", "trunk_wobble", "thigh_wobble", "shank_wobble")
JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow", "mp")
WELDS = {"thigh": "thigh_weld", "shank": "shank_weld"}
ROOT = "foot"
CONTACT_POINTS = ("heel", "mp_point", "toe")

# joint angle θ (deg) = offset + sign · q (deg) for each joint coordinate (see the module docstring)
ANGLE_MAP = {"ankle": (180.0, 1.0), "knee": (180.0, -1.0), "hip": (180.0, 1.0), "shoulder": (0.0, 1.0),
             "elbow": (180.0, -1.0), "mp": (180.0, -1.0)}


@dataclass(frozen=True)
class LandingGeometry:
    """Geometry the paper does not give (all **choices**, docs/models/landing.md).

    ``shoulder_fraction``: shoulder joint at this fraction of the trunk + head
    length from the hip (0.60: 0.52 m for the 0.871 m segment, de Leva's
    hip–shoulder proportion). ``heel``: heel contact point in the upper-foot
    frame as fractions of its length (along MP → ankle, and towards the sole):
    5 cm behind and 7 cm below the ankle for the 0.154 m foot.
    """

    shoulder_fraction: float = 0.60
    heel: tuple[float, float] = (1.19, 0.53)


def joint_coordinate(joint: str, angle_deg: float) -> float:
    """Coordinate (rad) of ``joint`` at joint angle θ (deg)."""
    offset, sign = ANGLE_MAP[joint]
    return sign * (angle_deg - offset) * DEG


def joint_angle_deg(joint: str, q):
    """Joint angle θ (deg) from the coordinate (rad); arrays allowed."""
    offset, sign = ANGLE_MAP[joint]
    return offset + sign * np.asarray(q) / DEG


def _split_bone(seg, proximal_at_foot_side: float):
    """Two equal halves of a bone (paper: two equal rigid parts).

    ``proximal_at_foot_side``: distance (m) of the bone's CoM from the joint
    nearer the foot. Each half has half the bone mass, its CoM a quarter
    length either side of the bone CoM, and the inertia that keeps the
    bone's total about its CoM (bone inertia = segment inertia × bone/total
    mass, **choice**).
    """
    length, mass = seg.length, seg.bone_mass
    inertia = seg.inertia * seg.bone_mass / seg.mass
    half_inertia = 0.5 * (inertia - mass * length * length / 16.0)
    if half_inertia <= 0:
        raise ValueError(f"bone inertia {inertia:.4g} kg·m² too small to split into equal halves")
    c = proximal_at_foot_side
    return (mass / 2, c - length / 4, half_inertia), (mass / 2, c + length / 4 - length / 2, half_inertia)


def add_gymnast(spec: ModelSpec, params, surface_body: str, geometry: LandingGeometry = LandingGeometry(),
                wobble_rotation: dict | None = None) -> dict:
    """Add the gymnast's links, joints and wobbling masses; returns contact points
    {name: (body, point)} for the foot–mat interface.

    ``wobble_rotation`` {segment: (k, c)} lets named wobbling masses rotate on
    a torsional spring (N·m/rad, N·m·s/rad) instead of with their bone.
    """
    s = params.segments
    uf, lf, sh, th, tr, ua, la = (s.upper_foot, s.lower_foot, s.shank, s.thigh, s.trunk_head, s.upper_arm,
                                  s.lower_arm_hand)
    # A1 CoM distances are from the proximal (anatomical) joint: ankle, MP, knee, hip, hip, shoulder, elbow
    spec.add(
        Body("upper_foot", mass=uf.mass, com=(uf.length - uf.com_distance, 0.0), inertia=uf.inertia),
        Planar(ROOT, surface_body, "upper_foot"),
        Body("lower_foot", mass=lf.mass, com=(lf.com_distance, 0.0), inertia=lf.inertia),
        Revolute("mp", "upper_foot", "lower_foot", angle0=math.pi),
    )
    shank_c = sh.length - sh.com_distance  # bone CoM from the ankle
    thigh_c = th.length - th.com_distance  # from the knee
    (m1, c1, i1), (m2, c2, i2) = _split_bone(sh, shank_c)
    (m3, c3, i3), (m4, c4, i4) = _split_bone(th, thigh_c)
    spec.add(
        Body("shank_distal", mass=m1, com=(c1, 0.0), inertia=i1),
        Revolute("ankle", "upper_foot", "shank_distal", at=(uf.length, 0.0)),
        Body("shank_proximal", mass=m2, com=(c2, 0.0), inertia=i2),
        Revolute(WELDS["shank"], "shank_distal", "shank_proximal", at=(sh.length / 2, 0.0)),
        Body("thigh_distal", mass=m3, com=(c3, 0.0), inertia=i3),
        Revolute("knee", "shank_proximal", "thigh_distal", at=(sh.length / 2, 0.0)),
        Body("thigh_proximal", mass=m4, com=(c4, 0.0), inertia=i4),
        Revolute(WELDS["thigh"], "thigh_distal", "thigh_proximal", at=(th.length / 2, 0.0)),
        Body("trunk", mass=tr.bone_mass, com=(tr.com_distance, 0.0), inertia=tr.inertia * tr.bone_mass / tr.mass),
        Revolute("hip", "thigh_proximal", "trunk", at=(th.length / 2, 0.0)),
        Body("upper_arm", mass=ua.mass, com=(ua.com_distance, 0.0), inertia=ua.inertia),
        Revolute("shoulder", "trunk", "upper_arm", at=(geometry.shoulder_fraction * tr.length, 0.0), angle0=math.pi),
        Body("lower_arm_hand", mass=la.mass, com=(la.com_distance, 0.0), inertia=la.inertia),
        Revolute("elbow", "upper_arm", "lower_arm_hand", at=(ua.length, 0.0)),
    )
    for weld in WELDS.values():
        spec.prescribe(weld, Constant(0.0))
    rot = wobble_rotation or {}
    hosts = {"trunk_head": ("trunk", tr.com_distance), "thigh": ("thigh_proximal", thigh_c - th.length / 2),
             "shank": ("shank_proximal", shank_c - sh.length / 2)}
    for seg_name, (host, x) in hosts.items():
        seg = getattr(s, seg_name)
        spring = getattr(params.wobbling, seg_name)
        k_rot, c_rot = rot.get(seg_name, (None, 0.0))
        add_wobbling_mass(spec, WobblingMass(
            f"{host.split('_')[0]}_wobble", host, (x, 0.0), seg.wobble_mass, seg.inertia * seg.wobble_mass / seg.mass,
            spring.stiffness, spring.damping, k_rot, c_rot))
    heel = (geometry.heel[0] * uf.length, geometry.heel[1] * uf.length)
    return {"heel": ("upper_foot", heel), "mp_point": ("upper_foot", (0.0, 0.0)),
            "toe": ("lower_foot", (lf.length, 0.0))}


def segment_directions(ic, lean_deg: float) -> dict:
    """World directions φ (deg) of every link from Table A7 angles and the forward lean
    (deg, = -trunk angle)."""
    trunk = 90.0 - lean_deg
    thigh = trunk - ic.hip_deg
    shank = thigh + ic.knee_deg - 180.0
    foot = shank + 180.0 - ic.ankle_deg
    toes = foot + 180.0 - ic.mp_deg
    arm = trunk - 180.0 + ic.shoulder_deg
    forearm = arm + 180.0 - ic.elbow_deg
    return dict(trunk=trunk, thigh=thigh, shank=shank, foot=foot, toes=toes, arm=arm, forearm=forearm)
