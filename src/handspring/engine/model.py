"""The compiled, immutable Model: sizes plus flat arrays (MuJoCo's ``mjModel``).

Built once by :func:`handspring.spec.compile_model` from a :class:`ModelSpec`;
the kernels read it and never write it. Field names are
``<object>_<attribute>``; ``_adr``/``_num`` pairs address variable-length slices.

Kinematic structure
-------------------
Every *frame* is attached to a parent frame (or the world, index -1) by a
one-coordinate joint, so frame k owns generalised coordinate k. A revolute
joint rotates about the joint origin, a prismatic one slides along an axis; a
planar joint is compiled into two massless prismatic frames and a revolute
frame. Frames are stored parents-first. Frame k's pose (world angle θ_k and
origin p_k) follows from its parent p::

    θ_k = θ_p + frame_angle0[k] + (q_k if revolute)
    p_k = p_p + R(θ_p) · (frame_offset[k] + (q_k · frame_axis[k] if prismatic))

A frame with mass is a rigid body: ``frame_mass`` (kg), ``frame_com`` (m, in
the frame), ``frame_inertia`` (kg·m² about the CoM, normal to the plane).

Coordinates are free (integrated) or prescribed by a driver:
``driver_type`` -1 free, 0 constant, 1 piecewise polynomial of time,
2 piecewise polynomial of another prescribed coordinate (evaluated after it,
see ``driver_order``).

Units: SI throughout, angles in radians, world frame x forward, y up.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

JOINT_REVOLUTE = 0
JOINT_PRISMATIC = 1

DRIVER_FREE = -1
DRIVER_CONSTANT = 0
DRIVER_TIME = 1
DRIVER_COORDINATE = 2

CONTACT_LAW_LINEAR_DISPLACEMENT_DAMPED = 0  # R_n = -K d - D v |d|  (Jackson et al.)
CONTACT_LAW_LINEAR = 1  # R_n = -K d - D v  (a unilateral linear spring-damper, e.g. a mat layer)
CONTACT_LAWS = {"displacement-damped": CONTACT_LAW_LINEAR_DISPLACEMENT_DAMPED, "linear": CONTACT_LAW_LINEAR}

FRICTION_TWO_STATE = 1
FRICTION_PSEUDO_COULOMB = 2

# friction states (one per friction element, part of the mode vector)
FRICTION_STATE_FLIGHT = 0  # no contact point of the element is active
FRICTION_STATE_SLIDE = 1   # kinetic friction (pseudo-Coulomb: |v_t| >= v_lim)
FRICTION_STATE_STICK = 2   # two-state: tangential coordinate locked
FRICTION_STATE_VISCOUS = 3  # pseudo-Coulomb: |v_t| < v_lim, R_t = -b v

SPRING_COORDINATE = 0  # generalised spring-damper on one coordinate
SPRING_LIMIT = 1  # double-exponential end stop on one coordinate (forces.joint_limits)


# column indices of the packed per-object tables (one row per object)
# frame_i
# (FRAME_GROUP: the first frame of the planar-joint group the frame is in, or -1; engine.joint_groups)
FRAME_PARENT, FRAME_JOINT, FRAME_FREE_INDEX, FRAME_BODY, FRAME_GROUP, FRAME_FUSED, FRAME_INTEGRATED = range(7)
FRAME_SUBTREE = 7  # row z < n_fused, columns FRAME_SUBTREE + FUSED_*: fused subtree z (engine.fused)
FRAME_COLUMNS = FRAME_SUBTREE + 5
# frame_f
(FRAME_OFFSET_X, FRAME_OFFSET_Y, FRAME_ANGLE0, FRAME_AXIS_X, FRAME_AXIS_Y, FRAME_MASS,
 FRAME_COM_X, FRAME_COM_Y, FRAME_INERTIA, FRAME_DRIVER_VALUE, FRAME_BODY_MASS, FRAME_BODY_COM_X,
 FRAME_BODY_COM_Y, FRAME_BODY_INERTIA) = range(14)
# driver_i
DRIVER_TYPE, DRIVER_SOURCE, DRIVER_BREAK_ADR, DRIVER_COEF_ADR, DRIVER_NUM = range(5)
# spring_i / spring_f
SPRING_KIND, SPRING_COORD = 0, 1
SPRING_REST, SPRING_K1, SPRING_K2, SPRING_C1, SPRING_C2, SPRING_K3 = range(6)  # SPRING_COORDINATE rows
LIMIT_OFFSET, LIMIT_SIGN, LIMIT_K1, LIMIT_K2, LIMIT_K3, LIMIT_K4, LIMIT_LOWER, LIMIT_UPPER = range(8)  # SPRING_LIMIT rows
SPRING_COLUMNS = 8
# point_spring_i / point_spring_f
PSPRING_FRAME_A, PSPRING_FRAME_B = 0, 1
PSPRING_AX, PSPRING_AY, PSPRING_BX, PSPRING_BY, PSPRING_K, PSPRING_C, PSPRING_REST = range(7)
# actuator_i / actuator_f (a pair of torque generators on one coordinate)
ACTUATOR_COORD, ACTUATOR_KIND, ACTUATOR_AUX_ADR, ACTUATOR_LINE_FRAMES = 0, 1, 2, 3
ACTUATOR_TORQUE_GENERATORS = 0  # generators act directly on the joint (no internal state)
ACTUATOR_SERIES_ELASTIC = 1  # each generator in series with an elastic component (2 contractile-angle states)
ACT_ANGLE_OFFSET, ACT_SIGN, ACT_MULTIPLIER = 0, 1, 2
ACT_EXTENSOR, ACT_FLEXOR = 3, 14  # first columns of the two 11-column torque-generator rows (TG_COLUMNS)
ACT_EXTENSOR_ACTIVATION, ACT_FLEXOR_ACTIVATION = 25, 29  # first columns of the 4-column activation profiles
ACT_SEC_STIFFNESS = 33  # extensor, flexor series elastic stiffness (N·m/rad, one generator)
ACT_PLATEAU = 35  # extensor ω_peak (°/s), F(ω_peak), plateau slope (N·m per °/s), then the flexor's three
PLATEAU_PEAK, PLATEAU_F_PEAK, PLATEAU_SLOPE, PLATEAU_COLUMNS = 0, 1, 2, 3  # (actuators.series_elastic)
ACT_OMEGA_FLOOR = 41  # extensor, flexor fastest lengthening of the contractile element (°/s, negative)
# a generator pulling along a line between two body points (a lumped muscle) instead of acting
# as a couple: actuator_i columns ACTUATOR_LINE_FRAMES.. hold the frames of the extensor's ends A,
# B and the flexor's (-1: no line), actuator_f columns ACT_LINE_POINTS.. their points (x, y each)
ACT_LINE_POINTS = 43
ACTUATOR_F_COLUMNS = 51
ACTUATOR_I_COLUMNS = 7
# contact_i / contact_f
CONTACT_LAW, CONTACT_FRAME, CONTACT_SURFACE_FRAME = 0, 1, 2
(CONTACT_POINT_X, CONTACT_POINT_Y, CONTACT_ORIGIN_X, CONTACT_ORIGIN_Y, CONTACT_TANGENT_X,
 CONTACT_TANGENT_Y, CONTACT_STIFFNESS, CONTACT_DAMPING, CONTACT_MAX_PENETRATION) = range(9)
# friction_i / friction_f
FRICTION_KIND, FRICTION_CONTACT_ADR, FRICTION_CONTACT_NUM, FRICTION_REF_CONTACT, FRICTION_LOCK_COORD = range(5)
FRICTION_MU_S, FRICTION_MU_K, FRICTION_V0, FRICTION_B, FRICTION_VLIM, FRICTION_VISCOUS_CAP = range(6)
# a fused subtree's row (frame_i columns FRAME_SUBTREE + these; engine.fused)
FUSED_ATTACH, FUSED_ROOT, FUSED_BREAK_ADR, FUSED_COEF_ADR, FUSED_PIECES = range(5)
FUSED_FUNCTIONS = 9  # tabulated functions of time per subtree (engine.fused)


class Model(NamedTuple):
    """Flat-array model: per-object tables with named columns (constants above).

    The tables are packed into few arrays on purpose: numba's compile time
    grows with the number of arrays a compiled function receives. Every model,
    with fused subtrees or without, has this one type, so each kernel compiles
    once for all of them.
    Rows: nf frames (= coordinates), ns springs, nc contacts, nr friction
    elements.
    """

    n_frame: int
    n_free: int
    n_contact: int
    n_friction: int
    n_spring: int
    n_point_spring: int
    n_actuator: int
    n_aux: int  # first-order states after [q_free, q̇_free] (contractile angles of series elastic actuators)
    n_integrated: int  # frames outside every fused subtree (all of a model without any; engine.fused)
    n_fused: int  # prescribed subtrees integrated as one body (engine.fused)
    gravity: np.ndarray  # (2,) m/s², world frame

    frame_i: np.ndarray  # (nf, 12) int: parent (-1 world), joint type JOINT_*, free column (-1 prescribed),
    #                       body of the articulated-body solve (k itself, or for a frame welded to its
    #                       parent the body it is welded into, -1 the world; engine.welds), planar group;
    #                       the fused subtree holding frame k (-1 none); in rows 0..n_integrated-1 the
    #                       frames outside every fused subtree, ascending; in rows 0..n_fused-1 the
    #                       subtrees' FUSED_* rows (engine.fused). Packed here, not in arrays of their
    #                       own: three arrays fewer per kernel call make a vault contact 7-19 % faster
    frame_f: np.ndarray  # (nf, 14): joint offset (m, parent frame) x, y; angle0 (rad);
    #                       prismatic axis x, y (parent frame); mass (kg); CoM x, y (m, own frame);
    #                       inertia (kg·m² about the CoM); driver constant value; the body's mass,
    #                       CoM x, y and inertia with every frame welded into it (own frame; zero
    #                       for a welded frame; engine.welds)
    free_coord: np.ndarray  # (nfree,) int, coordinate of each free column
    frame_ancestors: np.ndarray  # (nf, max depth) int: frames from the root down to k (k last), -1 padded;
    #                              only their coordinates move frame k (Jacobian sparsity)
    frame_depth: np.ndarray  # (nf,) int: number of valid entries in frame_ancestors[k]

    driver_i: np.ndarray  # (nf, 5) int: DRIVER_* type, source coordinate, break adr, coef adr, pieces
    driver_order: np.ndarray  # (n_prescribed,) int, evaluation order
    pp_breaks: np.ndarray  # breaks of all driver polynomials
    pp_coefs: np.ndarray  # (pieces, 6) ascending-power coefficients

    spring_i: np.ndarray  # (ns, 2) int: kind SPRING_*, coordinate
    spring_f: np.ndarray  # (ns, 8) by kind: coordinate springs rest, k1 (-k1·δ), k2 (-k2·δ|δ|), c1 (-c1·q̇),
    #                       c2 (-c2·q̇|δ|), k3 (-k3·δ³), 0, 0; limits LIMIT_* (forces.joint_limits)

    point_spring_i: np.ndarray  # (np, 2) int: frame of end A, frame of end B (-1 world)
    point_spring_f: np.ndarray  # (np, 7): A x, y (m, frame A); B x, y (m, frame B); k (N/m);
    #                               c (N·s/m); rest length (m)

    actuator_i: np.ndarray  # (na, 7) int: coordinate, kind ACTUATOR_*, first auxiliary state (-1 none),
    #                          frames of the extensor's and the flexor's line ends A, B (-1: a couple)
    actuator_f: np.ndarray  # (na, 51): joint angle offset (deg) and sign (θ = offset + sign·q in degrees),
    #                          multiplier (e.g. 2 for both legs), extensor and flexor torque-generator
    #                          rows (11 each, see actuators.torque_generator), extensor and flexor
    #                          activation profiles (4 each, see actuators.activation); series elastic
    #                          only: SEC stiffnesses, eccentric plateaus and lengthening floors; the
    #                          line ends' points (m, x and y in their frames; ACT_LINE_POINTS)

    contact_i: np.ndarray  # (nc, 3) int: law CONTACT_LAW_*, frame of the point, frame of the surface (-1 world)
    contact_f: np.ndarray  # (nc, 9): point x, y (m, own frame); surface origin x, y and unit tangent
    #                         x, y (surface frame; normal = tangent turned +90°); K (N/m);
    #                         D (N·s/m², times v·|d|); maximum penetration (m)

    friction_i: np.ndarray  # (nr, 5) int: FRICTION_* kind, first contact, number of contacts,
    #                          reference contact, locked coordinate (two-state)
    friction_f: np.ndarray  # (nr, 6): μ_s, μ_k (pseudo-Coulomb: μ), v0 (m/s), b (kg/s), v_lim (m/s),
    #                          viscous cap (1: pseudo-Coulomb |R_t| <= μ R_n in the viscous regime)


def fused_rows(model: Model) -> np.ndarray:
    """(n_fused, 5) int: the fused subtrees' FUSED_* rows (engine.fused)."""
    return model.frame_i[: model.n_fused, FRAME_SUBTREE:]


def state_size(model: Model) -> int:
    """Length of the continuous state y = [q_free, q̇_free, auxiliary states]."""
    return 2 * model.n_free + model.n_aux


def mode_size(model: Model) -> int:
    """Length of the integer mode vector: contact flags, friction states, directions."""
    return model.n_contact + 2 * model.n_friction
