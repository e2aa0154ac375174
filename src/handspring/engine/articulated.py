"""Accelerations by the articulated-body algorithm (Featherstone, *Rigid Body
Dynamics Algorithms*, 2008, ch. 7), planar, O(frames).

Solves M q̈ = τ - h + Q_gravity over the free columns without forming M:
one pass from the leaves to the root builds each subtree's articulated
inertia and bias wrench, one pass from the root out gives the accelerations.
On a tree of 20 coordinates this costs a third of forming M (composite
rigid bodies) and factorising it.

Spatial quantities are planar, in world coordinates about the world origin O:
a twist (ω, v_x, v_y) is the angular velocity and the velocity of the body
point at O; a wrench (n, f_x, f_y) the moment about O and the force. The unit
twist s of a coordinate is (1, y, -x) for a revolute joint at (x, y) and
(0, u_x, u_y) for a prismatic joint along the world axis u.

The velocity-product and prescribed-acceleration terms need no spatial cross
products here: frame kinematics already gives every frame's acceleration with
the free q̈ set to zero (α⁰, a⁰ of ``data.frame``), so each body's bias wrench
is the one that produces that acceleration against gravity, and the free q̈
add s·q̈ along the tree. A column with a known acceleration (prescribed, or
locked by sticking friction, q̈ = 0) is rigid in the inward pass; for a
locked column the pass out also gives the generalised force that holds it.
A frame welded to its parent (a constant coordinate) is part of its parent's
body (:mod:`handspring.engine.welds`): the passes skip it. A planar joint's
three frames are solved as one three-coordinate joint unless stiction locks
one of them (:mod:`handspring.engine.joint_groups`).
"""

from __future__ import annotations

from handspring.engine.data import (
    AB_AW,
    AB_AX,
    AB_AY,
    AB_D,
    AB_I00,
    AB_I01,
    AB_I02,
    AB_I11,
    AB_I12,
    AB_I22,
    AB_PX,
    AB_PY,
    AB_PZ,
    AB_TAU,
    AB_UW,
    AB_UX,
    AB_UY,
    FR_ALPHA,
    FR_FX,
    FR_FY,
    FR_MZ,
    FR_TWIST_VX,
    FR_TWIST_VY,
    FR_TWIST_W,
    FR_X,
    FR_Y,
    FRI_HOLD,
)
from handspring.engine.fused import fused_add_bodies, integrated_count, integrated_frame
from handspring.engine.jit import kernel
from handspring.engine.kinematics import point_acceleration, point_world
from handspring.engine.model import (
    FRAME_BODY,
    FRAME_BODY_COM_X,
    FRAME_BODY_COM_Y,
    FRAME_BODY_INERTIA,
    FRAME_BODY_MASS,
    FRAME_FREE_INDEX,
    FRAME_GROUP,
    FRAME_PARENT,
    FRICTION_LOCK_COORD,
    FRICTION_STATE_STICK,
)

STATUS_SINGULAR = 2  # an articulated inertia with sᵀ I s <= 0: a massless subtree on a free coordinate


@kernel(inline=True)
def unit_twist(data, k):
    """(ω, v_x, v_y) of frame k's coordinate at unit rate, about the world origin."""
    return data.frame[k, FR_TWIST_W], data.frame[k, FR_TWIST_VX], data.frame[k, FR_TWIST_VY]


@kernel(inline=True)
def _body_inertia(model, data, k, with_bias):
    """Set frame k's rows of ``data.aba`` to its own body (with the frames welded into it,
    :mod:`handspring.engine.welds`): spatial inertia about O and (``with_bias``) the wrench
    that gives it the known acceleration against gravity and its external point forces
    (``FR_FX``, ``FR_FY``, ``FR_MZ``)."""
    ab = data.aba
    for c in range(AB_I00, AB_PY + 1):
        ab[k, c] = 0.0
    if with_bias:
        fr = data.frame
        fx = fr[k, FR_FX]
        fy = fr[k, FR_FY]
        ab[k, AB_PZ] = -(fr[k, FR_MZ] + fr[k, FR_X] * fy - fr[k, FR_Y] * fx)  # moment about O
        ab[k, AB_PX] = -fx
        ab[k, AB_PY] = -fy
    m = model.frame_f[k, FRAME_BODY_MASS]
    ic = model.frame_f[k, FRAME_BODY_INERTIA]
    if m == 0.0 and ic == 0.0:
        return
    cx, cy, rx, ry = point_world(data, k, model.frame_f[k, FRAME_BODY_COM_X], model.frame_f[k, FRAME_BODY_COM_Y])
    ab[k, AB_I00] = ic + m * (cx * cx + cy * cy)
    ab[k, AB_I01] = -m * cy
    ab[k, AB_I02] = m * cx
    ab[k, AB_I11] = m
    ab[k, AB_I22] = m
    if with_bias:
        acx, acy = point_acceleration(data, k, rx, ry)
        fx = m * (acx - model.gravity[0])
        fy = m * (acy - model.gravity[1])
        ab[k, AB_PZ] += ic * data.frame[k, FR_ALPHA] + cx * fy - cy * fx
        ab[k, AB_PX] += fx
        ab[k, AB_PY] += fy


@kernel(inline=True)
def _add_point_forces(data, k, b):
    """Add welded frame k's external point forces to the bias wrench of its body b."""
    ab = data.aba
    fr = data.frame
    fx = fr[k, FR_FX]
    fy = fr[k, FR_FY]
    ab[b, AB_PZ] -= fr[k, FR_MZ] + fr[k, FR_X] * fy - fr[k, FR_Y] * fx
    ab[b, AB_PX] -= fx
    ab[b, AB_PY] -= fy


@kernel(inline=True)
def _project(ab, k, w, vx, vy, tau):
    """Articulate frame k's subtree across its free coordinate (twist s, force τ):
    store U = I s, D = sᵀU, u = τ - sᵀp, then I -= U Uᵀ/D and p += U u/D.
    Returns False if D <= 0."""
    uw = ab[k, AB_I00] * w + ab[k, AB_I01] * vx + ab[k, AB_I02] * vy
    ux = ab[k, AB_I01] * w + ab[k, AB_I11] * vx + ab[k, AB_I12] * vy
    uy = ab[k, AB_I02] * w + ab[k, AB_I12] * vx + ab[k, AB_I22] * vy
    d = w * uw + vx * ux + vy * uy
    if d <= 0.0:  # a diverged trial stage (rejected by the integrator); NaN passes to its error test
        return False
    u = tau - (w * ab[k, AB_PZ] + vx * ab[k, AB_PX] + vy * ab[k, AB_PY])
    ab[k, AB_UW] = uw
    ab[k, AB_UX] = ux
    ab[k, AB_UY] = uy
    ab[k, AB_D] = d
    ab[k, AB_TAU] = u
    inv = 1.0 / d
    ab[k, AB_I00] -= uw * uw * inv
    ab[k, AB_I01] -= uw * ux * inv
    ab[k, AB_I02] -= uw * uy * inv
    ab[k, AB_I11] -= ux * ux * inv
    ab[k, AB_I12] -= ux * uy * inv
    ab[k, AB_I22] -= uy * uy * inv
    g = u * inv
    ab[k, AB_PZ] += uw * g
    ab[k, AB_PX] += ux * g
    ab[k, AB_PY] += uy * g
    return True


@kernel(inline=True)
def _add_to_parent(ab, k, p):
    for c in range(AB_I00, AB_PY + 1):
        ab[p, c] += ab[k, c]


@kernel(inline=True)
def _group_active(model, data, k):
    """First frame of the planar-joint group frame k is in, if none of its coordinates is
    locked (:mod:`handspring.engine.joint_groups`), else -1."""
    g = model.frame_i[k, FRAME_GROUP]
    if g < 0 or data.lock[g] >= 0 or data.lock[g + 1] >= 0 or data.lock[g + 2] >= 0:
        return -1
    return g


@kernel(inline=True)
def _group_wrench(model, data, tau, g):
    """w = S⁻ᵀ τ of group g (the wrench its joint forces put on the parent): s_aᵀw = τ_a,
    s_bᵀw = τ_b with the prismatic twists (0, u), then s_cᵀw = τ_c gives the moment."""
    fr = data.frame
    ta = tau[model.frame_i[g, FRAME_FREE_INDEX]]
    tb = tau[model.frame_i[g + 1, FRAME_FREE_INDEX]]
    tc = tau[model.frame_i[g + 2, FRAME_FREE_INDEX]]
    ux, uy = fr[g, FR_TWIST_VX], fr[g, FR_TWIST_VY]
    vx, vy = fr[g + 1, FR_TWIST_VX], fr[g + 1, FR_TWIST_VY]
    det = ux * vy - uy * vx
    wx = (ta * vy - uy * tb) / det
    wy = (ux * tb - ta * vx) / det
    c = g + 2
    wz = (tc - fr[c, FR_TWIST_VX] * wx - fr[c, FR_TWIST_VY] * wy) / fr[c, FR_TWIST_W]
    return wz, wx, wy


@kernel(inline=True)
def _group_accelerations(model, data, g, aw, ax, ay, qdd):
    """Pass out through group g whose parent moves with (aw, ax, ay): the subtree's spatial
    acceleration I⁻¹ (w − p) (I, p: frame c's articulated inertia and bias; w = S⁻ᵀτ, which the
    pass in left in frame g's bias columns), the coordinates' q̈ from S q̈ = a_c − a_parent,
    and the three frames' accelerations in ``data.aba``."""
    ab = data.aba
    fr = data.frame
    c = g + 2
    rz = ab[g, AB_PZ] - ab[c, AB_PZ]  # w (stored by the pass in) - p
    rx = ab[g, AB_PX] - ab[c, AB_PX]
    ry = ab[g, AB_PY] - ab[c, AB_PY]
    i00, i01, i02 = ab[c, AB_I00], ab[c, AB_I01], ab[c, AB_I02]
    i11, i12, i22 = ab[c, AB_I11], ab[c, AB_I12], ab[c, AB_I22]
    c00 = i11 * i22 - i12 * i12  # cofactors of the symmetric inertia
    c01 = i02 * i12 - i01 * i22
    c02 = i01 * i12 - i02 * i11
    c11 = i00 * i22 - i02 * i02
    c12 = i01 * i02 - i00 * i12
    c22 = i00 * i11 - i01 * i01
    inv_det = 1.0 / (i00 * c00 + i01 * c01 + i02 * c02)
    dz = (c00 * rz + c01 * rx + c02 * ry) * inv_det - aw
    dx = (c01 * rz + c11 * rx + c12 * ry) * inv_det - ax
    dy = (c02 * rz + c12 * rx + c22 * ry) * inv_det - ay
    qc = dz / fr[c, FR_TWIST_W]
    ex = dx - fr[c, FR_TWIST_VX] * qc
    ey = dy - fr[c, FR_TWIST_VY] * qc
    ux, uy = fr[g, FR_TWIST_VX], fr[g, FR_TWIST_VY]
    vx, vy = fr[g + 1, FR_TWIST_VX], fr[g + 1, FR_TWIST_VY]
    det = ux * vy - uy * vx
    qa = (ex * vy - vx * ey) / det
    qb = (ux * ey - uy * ex) / det
    qdd[model.frame_i[g, FRAME_FREE_INDEX]] = qa
    qdd[model.frame_i[g + 1, FRAME_FREE_INDEX]] = qb
    qdd[model.frame_i[c, FRAME_FREE_INDEX]] = qc
    ax += ux * qa
    ay += uy * qa
    ab[g, AB_AW] = aw
    ab[g, AB_AX] = ax
    ab[g, AB_AY] = ay
    ax += vx * qb
    ay += vy * qb
    ab[g + 1, AB_AW] = aw
    ab[g + 1, AB_AX] = ax
    ab[g + 1, AB_AY] = ay
    ab[c, AB_AW] = aw + fr[c, FR_TWIST_W] * qc
    ab[c, AB_AX] = ax + fr[c, FR_TWIST_VX] * qc
    ab[c, AB_AY] = ay + fr[c, FR_TWIST_VY] * qc


@kernel(inline=True)
def mark_locked(model, data, mode):
    """``data.lock[k]``: the friction element of ``mode`` whose stiction locks
    frame k's coordinate, or -1 (one pass over the elements, not one per frame)."""
    for k in range(model.n_frame):
        data.lock[k] = -1
    for r in range(model.n_friction):
        if mode[model.n_contact + r] == FRICTION_STATE_STICK:
            data.lock[model.friction_i[r, FRICTION_LOCK_COORD]] = r


# Inlined: as a call, LLVM kept it out of line in the fused vault's forward pass, and passing
# the Model and Data arrays cost ~0.1 µs of a 0.79 µs RHS (vault contact 3.97 -> 3.47 ms).
@kernel(inline=True)
def articulated_solve(model, data, tau, mode, with_bias, qdd):
    """Free-column accelerations of M q̈ = τ + Q_ext - h + Q_g (``with_bias``) or M q̈ = τ.

    ``tau`` (n_free,): applied generalised forces over the free columns; Q_ext: the
    frames' external wrenches from the force stage (point forces that
    ``collect_forces(..., project=False)`` left out of τ).
    Columns locked by sticking friction elements of ``mode`` are held at
    q̈ = 0 and their holding force (M q̈ + h - Q_g)_l - τ_l goes to
    ``data.friction[r, FRI_HOLD]``. Writes ``qdd`` (n_free,). Returns 0 or
    STATUS_SINGULAR. Needs frame kinematics over the free columns. A fused subtree
    (:mod:`handspring.engine.fused`) enters as one body of its attachment frame; the passes
    visit only the frames outside the fused subtrees.
    """
    ab = data.aba
    ni = integrated_count(model)
    mark_locked(model, data, mode)
    for i in range(ni):
        k = integrated_frame(model, i)
        if model.frame_i[k, FRAME_BODY] == k:
            _body_inertia(model, data, k, with_bias)
    fused_add_bodies(model, data, with_bias)
    for i in range(ni - 1, -1, -1):
        k = integrated_frame(model, i)
        b = model.frame_i[k, FRAME_BODY]
        if b != k:  # welded: its mass is in its body's; only its point forces are left to add
            if with_bias and b >= 0:
                _add_point_forces(data, k, b)
            continue
        g = _group_active(model, data, k)
        if g >= 0:  # a planar joint solved whole: its parent feels only the joint forces' wrench
            if k == g:
                wz, wx, wy = _group_wrench(model, data, tau, g)
                ab[g, AB_PZ] = wz  # kept for the pass out (the massless frame's own bias is unused)
                ab[g, AB_PX] = wx
                ab[g, AB_PY] = wy
                p = model.frame_i[g, FRAME_PARENT]
                pb = model.frame_i[p, FRAME_BODY] if p >= 0 else -1
                if pb >= 0:
                    ab[pb, AB_PZ] += wz
                    ab[pb, AB_PX] += wx
                    ab[pb, AB_PY] += wy
            continue
        col = data.colmap[k]
        if col >= 0 and data.lock[k] < 0:
            w, vx, vy = unit_twist(data, k)
            if not _project(ab, k, w, vx, vy, tau[col]):
                return STATUS_SINGULAR
        p = model.frame_i[k, FRAME_PARENT]
        if p >= 0:
            pb = model.frame_i[p, FRAME_BODY]
            if pb >= 0:
                _add_to_parent(ab, k, pb)
    for i in range(ni):
        k = integrated_frame(model, i)
        if model.frame_i[k, FRAME_BODY] != k:
            continue
        p = model.frame_i[k, FRAME_PARENT]
        pb = model.frame_i[p, FRAME_BODY] if p >= 0 else -1
        aw = ab[pb, AB_AW] if pb >= 0 else 0.0
        ax = ab[pb, AB_AX] if pb >= 0 else 0.0
        ay = ab[pb, AB_AY] if pb >= 0 else 0.0
        g = _group_active(model, data, k)
        if g >= 0:
            if k == g:
                _group_accelerations(model, data, g, aw, ax, ay, qdd)
            continue
        col = data.colmap[k]
        if col >= 0:
            w, vx, vy = unit_twist(data, k)
            r = data.lock[k]
            if r < 0:
                a = (ab[k, AB_TAU] - (ab[k, AB_UW] * aw + ab[k, AB_UX] * ax + ab[k, AB_UY] * ay)) / ab[k, AB_D]
                qdd[col] = a
                aw += w * a
                ax += vx * a
                ay += vy * a
            else:
                qdd[col] = 0.0
                data.friction[r, FRI_HOLD] = _held_force(ab, k, w, vx, vy, aw, ax, ay) - tau[col]
        ab[k, AB_AW] = aw
        ab[k, AB_AX] = ax
        ab[k, AB_AY] = ay
    return 0


@kernel(inline=True)
def _held_force(ab, k, w, vx, vy, aw, ax, ay):
    """sᵀ (I a + p) of a rigid (unprojected) subtree k moving with acceleration a."""
    fz = ab[k, AB_I00] * aw + ab[k, AB_I01] * ax + ab[k, AB_I02] * ay + ab[k, AB_PZ]
    fx = ab[k, AB_I01] * aw + ab[k, AB_I11] * ax + ab[k, AB_I12] * ay + ab[k, AB_PX]
    fy = ab[k, AB_I02] * aw + ab[k, AB_I12] * ax + ab[k, AB_I22] * ay + ab[k, AB_PY]
    return w * fz + vx * fx + vy * fy


