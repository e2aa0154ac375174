"""Compile a :class:`ModelSpec` into the flat-array :class:`Model`.

Validation happens here, before any simulation: every problem raises
:class:`~handspring.common.errors.InputError` naming the spec's source, the element
and what is wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from handspring.common.errors import InputError
from handspring.dynamics.fusion import fuse_prescribed_subtrees
from handspring.engine import model as m
from handspring.engine.fused import fused_frames
from handspring.engine.joint_groups import mark_planar_groups
from handspring.engine.welds import merge_welded_frames
from handspring.spec.elements import (
    Body,
    Constant,
    CoordinateLimit,
    FunctionOf,
    ModelSpec,
    Planar,
    PointSpring,
    Prismatic,
    PseudoCoulombFriction,
    Revolute,
    TimeFunction,
    TorqueActuator,
    TwoStateFriction,
)


@dataclass(frozen=True)
class ModelIndex:
    """Names of the compiled model's parts, in compiled order."""

    coordinates: tuple[str, ...]
    frames: dict  # body (or internal frame) name -> frame index
    free: tuple[str, ...]
    contacts: tuple[str, ...]
    frictions: tuple[str, ...]
    springs: tuple[str, ...]
    point_springs: tuple[str, ...] = ()
    actuators: tuple[str, ...] = ()
    aux: tuple[str, ...] = ()  # auxiliary states after [q_free, q̇_free], e.g. "knee.extensor_ce"

    def coord(self, name: str) -> int:
        return self.coordinates.index(name)

    def free_column(self, name: str) -> int:
        return self.free.index(name)


@dataclass
class _Frame:
    coord: str
    parent: str
    kind: int
    offset: tuple
    angle0: float
    axis: tuple
    body: Body | None


def _check_finite(source, field, value, minimum=None):
    if type(value) is float:  # the common case, without numpy's per-call cost (a model checks thousands)
        if not math.isfinite(value):
            raise InputError(source, field, f"must be finite, got {value!r}")
        if minimum is not None and value < minimum:
            raise InputError(source, field, f"must be >= {minimum}, got {value!r}")
        return
    values = np.atleast_1d(np.asarray(value, dtype=float))
    if not np.all(np.isfinite(values)):
        raise InputError(source, field, f"must be finite, got {value!r}")
    if minimum is not None and np.any(values < minimum):
        raise InputError(source, field, f"must be >= {minimum}, got {value!r}")


def _unit(source, field, v):
    _check_finite(source, field, v)
    n = math.hypot(v[0], v[1])
    if n == 0.0:
        raise InputError(source, field, "axis must not be zero")
    return (v[0] / n, v[1] / n)


def _expand_joints(spec: ModelSpec) -> list[_Frame]:
    src = spec.source
    bodies = {}
    for b in spec.bodies:
        if b.name in bodies or b.name == "world":
            raise InputError(src, f"bodies.{b.name}", "duplicate or reserved body name")
        _check_finite(src, f"bodies.{b.name}.mass", b.mass, 0.0)
        _check_finite(src, f"bodies.{b.name}.inertia", b.inertia, 0.0)
        _check_finite(src, f"bodies.{b.name}.com", b.com)
        bodies[b.name] = b
    by_child = {}
    for j in spec.joints:
        if j.child not in bodies:
            raise InputError(src, f"joints.{j.name}.child", f"unknown body '{j.child}'")
        if j.parent != "world" and j.parent not in bodies:
            raise InputError(src, f"joints.{j.name}.parent", f"unknown body '{j.parent}'")
        if j.child in by_child:
            raise InputError(src, f"joints.{j.name}.child", f"body '{j.child}' already has a joint")
        _check_finite(src, f"joints.{j.name}.at", j.at)
        by_child[j.child] = j
    for name in bodies:
        if name not in by_child:
            raise InputError(src, f"bodies.{name}", "has no joint attaching it to a parent")
    frames: list[_Frame] = []
    placed = {"world"}
    pending = list(spec.joints)
    while pending:
        ready = [j for j in pending if j.parent in placed]
        if not ready:
            raise InputError(src, f"joints.{pending[0].name}", "joints form a loop (a tree is required)")
        for j in ready:
            frames.extend(_frames_of(src, j, bodies[j.child]))
            placed.add(j.child)
            pending.remove(j)
    return frames


def _frames_of(src, j, body) -> list[_Frame]:
    if isinstance(j, Revolute):
        return [_Frame(j.name, j.parent, m.JOINT_REVOLUTE, tuple(j.at), j.angle0, (1.0, 0.0), body)]
    if isinstance(j, Prismatic):
        axis = _unit(src, f"joints.{j.name}.axis", j.axis)
        return [_Frame(j.name, j.parent, m.JOINT_PRISMATIC, tuple(j.at), j.angle0, axis, body)]
    if isinstance(j, Planar):
        c, s = math.cos(j.angle0), math.sin(j.angle0)
        fx, fy = f"{j.name}_x", f"{j.name}_y"
        return [
            _Frame(fx, j.parent, m.JOINT_PRISMATIC, tuple(j.at), j.angle0, (c, s), None),
            _Frame(fy, f"@{fx}", m.JOINT_PRISMATIC, (0.0, 0.0), 0.0, (0.0, 1.0), None),
            _Frame(f"{j.name}_angle", f"@{fy}", m.JOINT_REVOLUTE, (0.0, 0.0), 0.0, (1.0, 0.0), body),
        ]
    raise InputError(src, f"joints.{getattr(j, 'name', '?')}", f"unknown joint type {type(j).__name__}")


def _driver_order(src, coords, drivers) -> list[int]:
    order: list[int] = []
    state: dict[str, int] = {}

    def visit(name, chain):
        if state.get(name) == 2:
            return
        if state.get(name) == 1:
            raise InputError(src, f"drivers.{name}", f"circular dependency {' -> '.join(chain)}")
        state[name] = 1
        d = drivers[name]
        if isinstance(d, FunctionOf):
            if d.source not in drivers:
                raise InputError(src, f"drivers.{name}.source", f"'{d.source}' must be a prescribed coordinate")
            visit(d.source, chain + [d.source])
        state[name] = 2
        order.append(coords.index(name))

    for name in drivers:
        visit(name, [name])
    return order


def _pack_drivers(src, coords, drivers, n):
    dtype = np.full(n, m.DRIVER_FREE, np.int64)
    value = np.zeros(n)
    source = np.full(n, -1, np.int64)
    badr = np.zeros(n, np.int64)
    cadr = np.zeros(n, np.int64)
    num = np.zeros(n, np.int64)
    breaks, coefs = [], []
    nb = nc = 0
    for name, d in drivers.items():
        if name not in coords:
            raise InputError(src, f"drivers.{name}", "unknown coordinate")
        k = coords.index(name)
        if isinstance(d, Constant):
            _check_finite(src, f"drivers.{name}.value", d.value)
            dtype[k] = m.DRIVER_CONSTANT
            value[k] = d.value
            continue
        b = np.asarray(d.breaks, float)
        c = np.asarray(d.coefs, float)
        if b.ndim != 1 or c.shape != (b.size - 1, 6) or b.size < 2:
            raise InputError(src, f"drivers.{name}", "breaks (n+1,) and coefs (n, 6) expected")
        if not (np.all(np.isfinite(b)) and np.all(np.isfinite(c))):
            raise InputError(src, f"drivers.{name}", "polynomial contains NaN or inf")
        if np.any(np.diff(b) <= 0):
            raise InputError(src, f"drivers.{name}", "breaks must increase strictly")
        dtype[k] = m.DRIVER_TIME if isinstance(d, TimeFunction) else m.DRIVER_COORDINATE
        if isinstance(d, FunctionOf):
            source[k] = coords.index(d.source)
        value[k] = c[0, 0]
        badr[k], cadr[k], num[k] = nb, nc, c.shape[0]
        breaks.append(b)
        coefs.append(c)
        nb += b.size
        nc += c.shape[0]
    order = np.array(_driver_order(src, coords, drivers), np.int64)
    pp_b = np.concatenate(breaks) if breaks else np.zeros(1)
    pp_c = np.concatenate(coefs) if coefs else np.zeros((1, 6))
    return dict(
        driver_i=np.stack([dtype, source, badr, cadr, num], axis=1).astype(np.int64),
        driver_value=value, driver_order=order, pp_breaks=pp_b, pp_coefs=pp_c,
    )


def compile_model(spec: ModelSpec, fuse: bool = True) -> tuple[m.Model, ModelIndex]:
    """Validate ``spec`` and return the compiled model and its name index.

    ``fuse``: integrate every subtree whose joints are all prescribed and on which no force
    element acts as one body read from tables of time (:mod:`handspring.engine.fused`: the
    same motion, each tabulated quantity within 1e-11, a cheaper right-hand side). ``False``
    keeps every frame in the integration."""
    src = spec.source
    _check_finite(src, "gravity", spec.gravity)
    frames = _expand_joints(spec)
    n = len(frames)
    names = [f.coord for f in frames]
    frame_of = {}
    for i, f in enumerate(frames):
        frame_of[f"@{f.coord}"] = i
        if f.body is not None:
            frame_of[f.body.name] = i
    parent = np.array([-1 if f.parent == "world" else frame_of[f.parent] for f in frames], np.int64)
    if len(set(names)) != n:
        raise InputError(src, "joints", "duplicate coordinate names")
    drv = _pack_drivers(src, names, spec.drivers, n)
    free = [k for k in range(n) if drv["driver_i"][k, m.DRIVER_TYPE] == m.DRIVER_FREE]
    free_index = np.full(n, -1, np.int64)
    free_index[free] = np.arange(len(free))
    springs = _pack_springs(src, spec, names)
    springs.update(_pack_point_springs(src, spec.point_springs, frame_of))
    prismatic = [f.kind == m.JOINT_PRISMATIC for f in frames]
    springs.update(_pack_actuators(src, spec.actuators, names, free_index, frame_of, prismatic))
    contacts, contact_names = _pack_contacts(src, spec, frame_of)
    frictions = _pack_frictions(src, spec, names, contact_names, frame_of, free_index, frames)
    bodies = [f.body or Body(f.coord) for f in frames]
    driver_value = drv.pop("driver_value")
    frame_f = np.array(
        [(*f.offset, f.angle0, *f.axis, b.mass, *b.com, b.inertia, v, b.mass, *b.com, b.inertia)
         for f, b, v in zip(frames, bodies, driver_value)],
        float,
    ).reshape(n, 14)
    frame_i = np.full((n, m.FRAME_COLUMNS), -1, np.int64)
    frame_i[:, m.FRAME_PARENT], frame_i[:, m.FRAME_JOINT], frame_i[:, m.FRAME_FREE_INDEX] = parent, [f.kind for f in frames], free_index
    frame_i[:, m.FRAME_BODY] = frame_i[:, m.FRAME_INTEGRATED] = np.arange(n)
    chains = []
    for k in range(n):
        chain = [k]
        while parent[chain[-1]] >= 0:
            chain.append(int(parent[chain[-1]]))
        chains.append(chain[::-1])
    depth = np.array([len(c) for c in chains], np.int64)
    ancestors = np.full((n, max(depth.max(initial=1), 1)), -1, np.int64)
    for k, chain in enumerate(chains):
        ancestors[k, : len(chain)] = chain
    model = m.Model(
        n_frame=n, n_free=len(free), n_contact=len(contact_names), n_friction=len(spec.frictions),
        n_spring=len(spec.springs), n_point_spring=len(spec.point_springs), n_actuator=len(spec.actuators),
        n_integrated=n, n_fused=0, gravity=np.array(spec.gravity, float),
        frame_i=np.ascontiguousarray(frame_i, np.int64), frame_f=frame_f,
        free_coord=np.array(free, np.int64), frame_ancestors=ancestors, frame_depth=depth, **drv, **springs, **contacts, **frictions,
    )
    if fuse:
        model = fuse_prescribed_subtrees(model)
    model = merge_welded_frames(model, skip=fused_frames(model))
    model = mark_planar_groups(model, fused_frames(model))
    index = ModelIndex(
        coordinates=tuple(names),
        frames={k: v for k, v in frame_of.items() if not k.startswith("@")},
        free=tuple(names[k] for k in free),
        contacts=tuple(contact_names),
        frictions=tuple(f.name for f in spec.frictions),
        springs=tuple(s.name for s in spec.springs),
        point_springs=tuple(s.name for s in spec.point_springs),
        actuators=tuple(a.name for a in spec.actuators),
        aux=tuple(f"{a.name}.{side}_ce" for a in spec.actuators if a.series_elastic is not None
                  for side in ("extensor", "flexor")),
    )
    return model, index


def _pack_springs(src, spec, names):
    rows_i, rows_f = [], []
    for s in spec.springs:
        if s.coordinate not in names:
            raise InputError(src, f"springs.{s.name}.coordinate", f"unknown coordinate '{s.coordinate}'")
        if isinstance(s, CoordinateLimit):
            rows_i.append((m.SPRING_LIMIT, names.index(s.coordinate)))
            rows_f.append(_limit_row(src, s))
            continue
        for attr in ("k1", "k2", "k3", "c1", "c2"):
            _check_finite(src, f"springs.{s.name}.{attr}", getattr(s, attr), 0.0)
        _check_finite(src, f"springs.{s.name}.rest", s.rest)
        rows_i.append((m.SPRING_COORDINATE, names.index(s.coordinate)))
        rows_f.append((s.rest, s.k1, s.k2, s.c1, s.c2, s.k3, 0.0, 0.0))
    return dict(spring_i=np.array(rows_i, np.int64).reshape(-1, 2),
                spring_f=np.ascontiguousarray(np.array(rows_f, float).reshape(-1, m.SPRING_COLUMNS)))


def _limit_row(src, s: CoordinateLimit) -> tuple:
    """The LIMIT_* columns of a CoordinateLimit, checked: each stop resists going past it."""
    field = f"springs.{s.name}"
    for attr in ("k1", "k2", "k3", "k4", "lower", "upper", "offset"):
        _check_finite(src, f"{field}.{attr}", getattr(s, attr))
    if s.sign not in (1.0, -1.0):
        raise InputError(src, f"{field}.sign", f"must be 1 or -1, got {s.sign!r}")
    if not s.lower < s.upper:
        raise InputError(src, f"{field}.lower", f"must lie below upper ({s.upper}), got {s.lower}")
    if s.k1 > 0 or s.k2 <= 0:
        raise InputError(src, f"{field}.k1", "the upper stop needs k1 <= 0 and k2 > 0 (a torque that pushes a back down)")
    if s.k3 < 0 or s.k4 >= 0:
        raise InputError(src, f"{field}.k3", "the lower stop needs k3 >= 0 and k4 < 0 (a torque that pushes a back up)")
    row = [0.0] * m.SPRING_COLUMNS
    for col, value in ((m.LIMIT_OFFSET, s.offset), (m.LIMIT_SIGN, s.sign), (m.LIMIT_K1, s.k1), (m.LIMIT_K2, s.k2),
                       (m.LIMIT_K3, s.k3), (m.LIMIT_K4, s.k4), (m.LIMIT_LOWER, s.lower), (m.LIMIT_UPPER, s.upper)):
        row[col] = value
    return tuple(row)


def _pack_point_springs(src, springs: list[PointSpring], frame_of):
    rows_i, rows_f = [], []
    for s in springs:
        field = f"point_springs.{s.name}"
        for end in ("body_a", "body_b"):
            body = getattr(s, end)
            if body != "world" and body not in frame_of:
                raise InputError(src, f"{field}.{end}", f"unknown body '{body}'")
        for attr in ("stiffness", "damping", "rest_length"):
            _check_finite(src, f"{field}.{attr}", getattr(s, attr), 0.0)
        _check_finite(src, f"{field}.point_a", s.point_a)
        _check_finite(src, f"{field}.point_b", s.point_b)
        rows_i.append(tuple(-1 if b == "world" else frame_of[b] for b in (s.body_a, s.body_b)))
        rows_f.append((*s.point_a, *s.point_b, s.stiffness, s.damping, s.rest_length))
    return dict(
        point_spring_i=np.array(rows_i, np.int64).reshape(-1, 2), point_spring_f=np.array(rows_f, float).reshape(-1, 7)
    )


def _pack_actuators(src, actuators: list[TorqueActuator], names, free_index, frame_of, prismatic):
    from handspring.actuators.torque_generator import validate_parameters

    rows_i, rows_f = [], []
    n_aux = 0
    for a in actuators:
        field = f"actuators.{a.name}"
        if a.coordinate not in names:
            raise InputError(src, f"{field}.coordinate", f"unknown coordinate '{a.coordinate}'")
        k = names.index(a.coordinate)
        if free_index[k] < 0:
            raise InputError(src, f"{field}.coordinate", f"'{a.coordinate}' is prescribed; an actuator drives a free coordinate")
        if a.sign not in (1.0, -1.0):
            raise InputError(src, f"{field}.sign", f"must be +1 or -1, got {a.sign}")
        _check_finite(src, f"{field}.angle_offset_deg", a.angle_offset_deg)
        _check_finite(src, f"{field}.multiplier", a.multiplier, 0.0)
        ext = validate_parameters(a.extensor, src, f"{field}.extensor")
        flex = validate_parameters(a.flexor, src, f"{field}.flexor")
        acts = []
        for which in ("extensor_activation", "flexor_activation"):
            p = np.asarray(getattr(a, which), float)
            if p.shape != (4,) or not np.all(np.isfinite(p)):
                raise InputError(src, f"{field}.{which}", "expected 4 finite values (A_i, T_i, A_u, T_u)")
            if p[3] < p[1]:
                raise InputError(src, f"{field}.{which}", f"ramp ends (T_u = {p[3]}) before it starts (T_i = {p[1]})")
            if not (0 <= p[0] <= 1 and 0 <= p[2] <= 1):
                raise InputError(src, f"{field}.{which}", "activation levels must lie in [0, 1]")
            acts.append(p)
        kind, aux_adr, sec = m.ACTUATOR_TORQUE_GENERATORS, -1, np.zeros(m.ACT_LINE_POINTS - m.ACT_SEC_STIFFNESS)
        if a.series_elastic is not None:
            kind, aux_adr, n_aux = m.ACTUATOR_SERIES_ELASTIC, n_aux, n_aux + 2
            sec = _series_elastic_columns(src, f"{field}.series_elastic", a.series_elastic, ext, flex)
        frames, points = _muscle_lines(src, field, a.lines, frame_of)
        if max(frames) >= 0 and prismatic[k]:
            raise InputError(src, f"{field}.lines", f"'{a.coordinate}' is prismatic; a muscle line needs a revolute joint")
        rows_i.append((k, kind, aux_adr, *frames))
        rows_f.append(np.concatenate([[a.angle_offset_deg, a.sign, a.multiplier], ext, flex, acts[0], acts[1], sec,
                                      points]))
    return dict(
        actuator_i=np.array(rows_i, np.int64).reshape(-1, m.ACTUATOR_I_COLUMNS),
        actuator_f=np.array(rows_f, float).reshape(-1, m.ACTUATOR_F_COLUMNS),
        n_aux=n_aux,
    )


def _muscle_lines(src, field, lines, frame_of) -> tuple[list, list]:
    """Frames (LINE_* order; -1 none) and points of an actuator's (extensor, flexor) lines."""
    lines = (None, None) if lines is None else tuple(lines)
    if len(lines) != 2:
        raise InputError(src, f"{field}.lines", "expected (extensor, flexor), each a MuscleLine or None")
    frames, points = [], []
    for side, line in zip(("extensor", "flexor"), lines):
        if line is None:
            frames += [-1, -1]
            points += [0.0] * 4
            continue
        for end in ("a", "b"):
            body = getattr(line, f"body_{end}")
            if body not in frame_of or body == "world":
                raise InputError(src, f"{field}.lines.{side}.body_{end}", f"unknown body '{body}'")
            point = getattr(line, f"point_{end}")
            _check_finite(src, f"{field}.lines.{side}.point_{end}", point)
            frames.append(frame_of[body])
            points += [float(point[0]), float(point[1])]
        if frames[-1] == frames[-2]:
            raise InputError(src, f"{field}.lines.{side}", "both ends on one body: the line would act on nothing")
    return frames, points


def _series_elastic_columns(src, field, stiffness, ext, flex):
    """SEC stiffnesses, eccentric plateaus and lengthening floors (ACT_SEC_STIFFNESS onwards)."""
    from handspring.actuators.series_elastic import plateau
    from handspring.actuators.torque_generator import TG_WMAX

    k = np.asarray(stiffness, float)
    if k.shape != (2,) or not np.all(np.isfinite(k)) or np.any(k <= 0):
        raise InputError(src, field, f"expected two positive stiffnesses (extensor, flexor) in N·m/rad, got {stiffness!r}")
    floors = (-ext[TG_WMAX], -flex[TG_WMAX])  # (choice) see actuators.series_elastic
    from handspring.actuators.series_elastic import NO_BRANCH, velocity_factor

    def columns(row, floor):  # ω_peak, F(ω_peak), slope: see ACT_PLATEAU
        peak, slope = plateau(row, floor)
        return peak, (velocity_factor(peak, row)[0] if peak > NO_BRANCH else 0.0), slope

    return np.array([k[0], k[1], *columns(ext, floors[0]), *columns(flex, floors[1]), *floors])



def _pack_contacts(src, spec, frame_of):
    by_name = {}
    for c in spec.contacts:
        if c.name in by_name:
            raise InputError(src, f"contacts.{c.name}", "duplicate contact name")
        by_name[c.name] = c
    order = []
    for f in spec.frictions:
        for name in f.contacts:
            if name not in by_name:
                raise InputError(src, f"frictions.{f.name}.contacts", f"unknown contact '{name}'")
            if name in order:
                raise InputError(src, f"frictions.{f.name}.contacts", f"contact '{name}' is already in a friction element")
            order.append(name)
    order += [c.name for c in spec.contacts if c.name not in order]
    cs = [by_name[k] for k in order]
    for c in cs:
        if c.body not in frame_of:
            raise InputError(src, f"contacts.{c.name}.body", f"unknown body '{c.body}'")
        if c.surface_body != "world" and c.surface_body not in frame_of:
            raise InputError(src, f"contacts.{c.name}.surface_body", f"unknown body '{c.surface_body}'")
        for attr in ("stiffness", "damping"):
            _check_finite(src, f"contacts.{c.name}.{attr}", getattr(c, attr), 0.0)
        _check_finite(src, f"contacts.{c.name}.max_penetration", c.max_penetration, 0.0)
        _check_finite(src, f"contacts.{c.name}.point", c.point)
        _check_finite(src, f"contacts.{c.name}.surface_origin", c.surface_origin)
    for c in cs:
        if c.law not in m.CONTACT_LAWS:
            raise InputError(src, f"contacts.{c.name}.law", f"must be one of {tuple(m.CONTACT_LAWS)}, got {c.law!r}")
    ci = [
        (m.CONTACT_LAWS[c.law], frame_of[c.body], -1 if c.surface_body == "world" else frame_of[c.surface_body])
        for c in cs
    ]
    cf = [
        (*c.point, *c.surface_origin, *_unit(src, f"contacts.{c.name}.surface_tangent", c.surface_tangent),
         c.stiffness, c.damping, c.max_penetration)
        for c in cs
    ]
    return dict(
        contact_i=np.array(ci, np.int64).reshape(-1, 3), contact_f=np.array(cf, float).reshape(-1, 9)
    ), order


def _pack_frictions(src, spec, names, contact_names, frame_of, free_index, frames):
    rows = []
    adr = 0
    for f in spec.frictions:
        field = f"frictions.{f.name}"
        if not f.contacts:
            raise InputError(src, f"{field}.contacts", "needs at least one contact")
        if isinstance(f, TwoStateFriction):
            for attr in ("mu_s", "mu_k", "v0"):
                _check_finite(src, f"{field}.{attr}", getattr(f, attr), 0.0)
            if f.mu_k > f.mu_s:
                raise InputError(src, f"{field}.mu_k", f"kinetic coefficient {f.mu_k} exceeds static {f.mu_s}")
            if f.lock not in names:
                raise InputError(src, f"{field}.lock", f"unknown coordinate '{f.lock}'")
            lock = names.index(f.lock)
            if free_index[lock] < 0 or frames[lock].kind != m.JOINT_PRISMATIC:
                raise InputError(src, f"{field}.lock", f"'{f.lock}' must be a free prismatic coordinate")
            rows.append((m.FRICTION_TWO_STATE, adr, len(f.contacts), adr, lock, f.mu_s, f.mu_k, f.v0, 0.0, 0.0, 0.0))
        elif isinstance(f, PseudoCoulombFriction):
            for attr in ("mu", "b", "v_lim"):
                _check_finite(src, f"{field}.{attr}", getattr(f, attr), 0.0)
            if f.reference not in f.contacts:
                raise InputError(src, f"{field}.reference", f"'{f.reference}' is not one of its contacts")
            ref = contact_names.index(f.reference)
            rows.append((m.FRICTION_PSEUDO_COULOMB, adr, len(f.contacts), ref, -1, f.mu, f.mu, 0.0, f.b, f.v_lim, float(f.viscous_cap)))
        else:
            raise InputError(src, field, f"unknown friction type {type(f).__name__}")
        adr += len(f.contacts)
    a = np.array(rows, float).reshape(-1, 11)
    return dict(
        friction_i=np.ascontiguousarray(a[:, :5].astype(np.int64)), friction_f=np.ascontiguousarray(a[:, 5:])
    )
