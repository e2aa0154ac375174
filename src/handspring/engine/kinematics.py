"""Drivers and frame kinematics (the *position* and *velocity* stages).

Planar identities used throughout: perp(v) = (-v_y, v_x) is v rotated by +90°,
so the velocity of a point at world offset r from a frame origin is
v_origin + ω·perp(r) and its acceleration a_origin + α·perp(r) - ω²·r.
Angular Jacobians are constant (0/1) in the plane, so angular accelerations
have no velocity-product terms. Generalised forces come from the unit twists
of the coordinates (``FR_TWIST_*``): a wrench (n_O, f) about the world origin
does work s_jᵀ(n_O, f) per unit rate of coordinate j, so no frame Jacobian is
ever formed.
"""

from __future__ import annotations

from handspring.engine.data import (
    CR_COLUMNS,
    CR_HX,
    CR_HY,
    CR_INERTIA,
    CR_MASS,
    FR_ALPHA,
    FR_ANGLE,
    FR_AX,
    FR_AY,
    FR_COS,
    FR_FX,
    FR_FY,
    FR_MZ,
    FR_OMEGA,
    FR_SIN,
    FR_TWIST_VX,
    FR_TWIST_VY,
    FR_TWIST_W,
    FR_VX,
    FR_VY,
    FR_X,
    FR_Y,
    GEN_BIAS,
    GEN_Q,
    GEN_QD,
    GEN_QDD,
    GEN_QFRC_GRAVITY,
)
from handspring.engine.fused import fused_frame, fused_update, integrated_count, integrated_frame
from handspring.engine.jit import kernel
from handspring.engine.model import (
    DRIVER_BREAK_ADR,
    DRIVER_COEF_ADR,
    DRIVER_CONSTANT,
    DRIVER_COORDINATE,
    DRIVER_NUM,
    DRIVER_SOURCE,
    DRIVER_TIME,
    DRIVER_TYPE,
    FRAME_ANGLE0,
    FRAME_AXIS_X,
    FRAME_AXIS_Y,
    FRAME_COM_X,
    FRAME_COM_Y,
    FRAME_DRIVER_VALUE,
    FRAME_INERTIA,
    FRAME_JOINT,
    FRAME_MASS,
    FRAME_OFFSET_X,
    FRAME_OFFSET_Y,
    FRAME_PARENT,
    JOINT_PRISMATIC,
)
from handspring.engine.ppoly import ppoly_eval3
from handspring.engine.trig import sin_cos

STATUS_OK = 0
STATUS_DRIVER_RANGE = 1  # a time-driven coordinate was asked outside its data
DRIVER_RANGE_TOL = 1e-9  # s


@kernel(inline=True)
def evaluate_drivers(model, data, t, fused):
    """Set q, q̇, q̈ of every prescribed coordinate at time t (s); with ``fused``, a model's
    fused subtrees (:mod:`handspring.engine.fused`) read their tables instead.

    Returns a status code; ``data.status[1]`` names the coordinate on failure.
    """
    gen = data.gen
    if fused:
        root = fused_update(model, data, t)
        if root >= 0:
            data.status[1] = root
            return STATUS_DRIVER_RANGE
    for i in range(model.driver_order.shape[0]):
        k = model.driver_order[i]
        if fused and fused_frame(model, k):
            continue
        drv = model.driver_i[k]
        kind = drv[DRIVER_TYPE]
        if kind == DRIVER_CONSTANT:
            gen[GEN_Q, k] = model.frame_f[k, FRAME_DRIVER_VALUE]
            gen[GEN_QD, k] = 0.0
            gen[GEN_QDD, k] = 0.0
            continue
        b0 = drv[DRIVER_BREAK_ADR]
        c0 = drv[DRIVER_COEF_ADR]
        n = drv[DRIVER_NUM]
        breaks = model.pp_breaks[b0 : b0 + n + 1]
        coefs = model.pp_coefs[c0 : c0 + n]
        if kind == DRIVER_TIME:
            if t < breaks[0] - DRIVER_RANGE_TOL or t > breaks[n] + DRIVER_RANGE_TOL:
                data.status[1] = k
                return STATUS_DRIVER_RANGE
            v, d1, d2 = ppoly_eval3(breaks, coefs, t)
            gen[GEN_Q, k] = v
            gen[GEN_QD, k] = d1
            gen[GEN_QDD, k] = d2
        elif kind == DRIVER_COORDINATE:
            s = drv[DRIVER_SOURCE]
            v, d1, d2 = ppoly_eval3(breaks, coefs, gen[GEN_Q, s])
            sd = gen[GEN_QD, s]
            gen[GEN_Q, k] = v
            gen[GEN_QD, k] = d1 * sd
            gen[GEN_QDD, k] = d2 * sd * sd + d1 * gen[GEN_QDD, s]
    return STATUS_OK


@kernel(inline=True)
def frame_kinematics(model, data, ncol, fused):
    """World pose, velocity and known-acceleration part of every frame (with ``fused``: but
    those of fused subtrees), and the unit twist of every coordinate with a column
    (``FR_TWIST_*``).

    Columns follow ``data.colmap``; accelerations of coordinates without a
    column (prescribed ones during integration) are folded into α/a together
    with the velocity-product terms. Generalised forces follow from the
    twists (:func:`apply_point_force`, :func:`mass_matrix_and_bias`).
    """
    fr = data.frame
    n = integrated_count(model) if fused else model.n_frame
    for i in range(n):
        k = integrated_frame(model, i) if fused else i
        p = model.frame_i[k, FRAME_PARENT]
        if p < 0:
            ang_p = 0.0
            c_p = 1.0
            s_p = 0.0
            px = py = om_p = vx_p = vy_p = al_p = ax_p = ay_p = 0.0
        else:
            ang_p = fr[p, FR_ANGLE]
            c_p = fr[p, FR_COS]
            s_p = fr[p, FR_SIN]
            px = fr[p, FR_X]
            py = fr[p, FR_Y]
            om_p = fr[p, FR_OMEGA]
            vx_p = fr[p, FR_VX]
            vy_p = fr[p, FR_VY]
            al_p = fr[p, FR_ALPHA]
            ax_p = fr[p, FR_AX]
            ay_p = fr[p, FR_AY]
        q = data.gen[GEN_Q, k]
        qd = data.gen[GEN_QD, k]
        col = data.colmap[k]
        qdd_known = data.gen[GEN_QDD, k] if col < 0 else 0.0
        prismatic = model.frame_i[k, FRAME_JOINT] == JOINT_PRISMATIC
        lx = model.frame_f[k, FRAME_OFFSET_X]
        ly = model.frame_f[k, FRAME_OFFSET_Y]
        ux = 0.0  # prismatic axis in world (zero for revolute)
        uy = 0.0
        if prismatic:
            axl = model.frame_f[k, FRAME_AXIS_X]
            ayl = model.frame_f[k, FRAME_AXIS_Y]
            lx += q * axl
            ly += q * ayl
            ux = c_p * axl - s_p * ayl
            uy = s_p * axl + c_p * ayl
        dx = c_p * lx - s_p * ly
        dy = s_p * lx + c_p * ly
        ang = ang_p + model.frame_f[k, FRAME_ANGLE0]
        om = om_p
        al = al_p
        if not prismatic:
            ang += q
            om += qd
            al += qdd_known
        fr[k, FR_ANGLE] = ang
        if ang == ang_p:
            fr[k, FR_COS] = c_p
            fr[k, FR_SIN] = s_p
        else:
            s_k, c_k = sin_cos(ang)
            fr[k, FR_COS] = c_k
            fr[k, FR_SIN] = s_k
        fr[k, FR_X] = px + dx
        fr[k, FR_Y] = py + dy
        fr[k, FR_OMEGA] = om
        fr[k, FR_ALPHA] = al
        # v = v_p + ω_p perp(d) + q̇ u
        fr[k, FR_VX] = vx_p - om_p * dy + qd * ux
        fr[k, FR_VY] = vy_p + om_p * dx + qd * uy
        # a = a_p + α_p perp(d) - ω_p² d + 2 ω_p q̇ perp(u) + q̈ u
        fr[k, FR_AX] = ax_p - al_p * dy - om_p * om_p * dx - 2.0 * om_p * qd * uy + qdd_known * ux
        fr[k, FR_AY] = ay_p + al_p * dx - om_p * om_p * dy + 2.0 * om_p * qd * ux + qdd_known * uy
        if 0 <= col < ncol:  # unit twist about the world origin: (1, y, -x) revolute, (0, u) prismatic
            if prismatic:
                fr[k, FR_TWIST_W] = 0.0
                fr[k, FR_TWIST_VX] = ux
                fr[k, FR_TWIST_VY] = uy
            else:
                fr[k, FR_TWIST_W] = 1.0
                fr[k, FR_TWIST_VX] = py + dy
                fr[k, FR_TWIST_VY] = -(px + dx)


@kernel(inline=True)
def point_world(data, frame, sx, sy):
    """World position (x, y) and world offset (rx, ry) from the frame origin of
    the point (sx, sy) given in frame coordinates (m)."""
    c = data.frame[frame, FR_COS]
    s = data.frame[frame, FR_SIN]
    rx = c * sx - s * sy
    ry = s * sx + c * sy
    return data.frame[frame, FR_X] + rx, data.frame[frame, FR_Y] + ry, rx, ry


@kernel(inline=True)
def point_velocity(data, frame, rx, ry):
    """World velocity of the point at world offset (rx, ry) from the frame origin."""
    om = data.frame[frame, FR_OMEGA]
    return data.frame[frame, FR_VX] - om * ry, data.frame[frame, FR_VY] + om * rx


@kernel(inline=True)
def point_acceleration(data, frame, rx, ry):
    """World acceleration of the point at world offset (rx, ry) from the frame
    origin, from the frame's known accelerations (those without a column,
    plus velocity products)."""
    fr = data.frame
    om = fr[frame, FR_OMEGA]
    al = fr[frame, FR_ALPHA]
    return fr[frame, FR_AX] - al * ry - om * om * rx, fr[frame, FR_AY] + al * rx - om * om * ry


@kernel(inline=True)
def apply_point_force(model, data, frame, rx, ry, fx, fy, ncol, qfrc, project):
    """Add a world force (fx, fy) (N) at the point at world offset (rx, ry) from
    the origin of ``frame`` (-1: world, no-op) to the frame's external wrench (the
    articulated-body solve and the joint reactions read it) and, if ``project``,
    J_pointᵀ F to ``qfrc`` over the first ``ncol`` columns (the explicit equations)."""
    if frame < 0:
        return
    moment = rx * fy - ry * fx
    fr = data.frame
    fr[frame, FR_FX] += fx
    fr[frame, FR_FY] += fy
    fr[frame, FR_MZ] += moment
    if not project:
        return
    moment_o = (fr[frame, FR_X] + rx) * fy - (fr[frame, FR_Y] + ry) * fx  # about the world origin
    for a in range(model.frame_depth[frame]):
        anc = model.frame_ancestors[frame, a]
        j = data.colmap[anc]
        if 0 <= j < ncol:
            qfrc[j] += fr[anc, FR_TWIST_W] * moment_o + fr[anc, FR_TWIST_VX] * fx + fr[anc, FR_TWIST_VY] * fy


@kernel
def mass_matrix_and_bias(model, data, ncol):
    """Generalised mass matrix, bias and gravity force over the columns.

    M by the composite-rigid-body algorithm in world coordinates about the
    origin: with I_k the spatial inertia of the subtree rooted at frame k and
    s_j the unit twist of coordinate j, M_jk = s_jᵀ I_k s_k for j an ancestor
    of k (or k itself), every other entry 0. h and Q_g project, body by body
    over the ancestors' twists, the wrench of the body's inertial force at the
    known acceleration and of its weight.
    """
    gx = model.gravity[0]
    gy = model.gravity[1]
    mass = data.mats[0]
    bias = data.gen[GEN_BIAS]
    qg = data.gen[GEN_QFRC_GRAVITY]
    for i in range(ncol):
        bias[i] = 0.0
        qg[i] = 0.0
        for j in range(ncol):
            mass[i, j] = 0.0
    fr = data.frame
    cr = data.crba
    nf = model.n_frame
    for k in range(nf):
        for c in range(CR_COLUMNS):
            cr[k, c] = 0.0
    for k in range(nf - 1, -1, -1):  # children before parents: composite inertias
        m = model.frame_f[k, FRAME_MASS]
        inertia = model.frame_f[k, FRAME_INERTIA]
        if m != 0.0 or inertia != 0.0:
            cx, cy, rx, ry = point_world(data, k, model.frame_f[k, FRAME_COM_X], model.frame_f[k, FRAME_COM_Y])
            cr[k, CR_MASS] += m
            cr[k, CR_HX] += m * cx
            cr[k, CR_HY] += m * cy
            cr[k, CR_INERTIA] += inertia + m * (cx * cx + cy * cy)
            _body_bias(model, data, k, m, inertia, cx, cy, rx, ry, ncol, gx, gy, bias, qg)
        p = model.frame_i[k, FRAME_PARENT]
        if p >= 0:
            for c in range(CR_COLUMNS):
                cr[p, c] += cr[k, c]
    for k in range(nf):
        col = data.colmap[k]
        if not (0 <= col < ncol):
            continue
        w = fr[k, FR_TWIST_W]
        vx = fr[k, FR_TWIST_VX]
        vy = fr[k, FR_TWIST_VY]
        mk = cr[k, CR_MASS]
        hx = cr[k, CR_HX]
        hy = cr[k, CR_HY]
        # wrench of the composite body under the unit twist: angular about O, linear
        fz = cr[k, CR_INERTIA] * w + hx * vy - hy * vx
        fx = mk * vx - w * hy
        fy = mk * vy + w * hx
        for a in range(model.frame_depth[k]):
            j = model.frame_ancestors[k, a]
            cj = data.colmap[j]
            if 0 <= cj < ncol:
                v = fr[j, FR_TWIST_W] * fz + fr[j, FR_TWIST_VX] * fx + fr[j, FR_TWIST_VY] * fy
                mass[col, cj] = v
                mass[cj, col] = v


@kernel(inline=True)
def _body_bias(model, data, k, m, inertia, cx, cy, rx, ry, ncol, gx, gy, bias, qg):
    """Add body k's bias and gravity terms over its ancestors' columns: the
    twists applied to the wrenches about the origin of m·a_c,known (with
    I·α_known) and of m·g, both acting at the CoM (cx, cy)."""
    fr = data.frame
    acx, acy = point_acceleration(data, k, rx, ry)
    fx = m * acx
    fy = m * acy
    mz = inertia * fr[k, FR_ALPHA] + cx * fy - cy * fx
    wx = m * gx
    wy = m * gy
    wz = cx * wy - cy * wx
    for a in range(model.frame_depth[k]):
        anc = model.frame_ancestors[k, a]
        i = data.colmap[anc]
        if 0 <= i < ncol:
            w = fr[anc, FR_TWIST_W]
            vx = fr[anc, FR_TWIST_VX]
            vy = fr[anc, FR_TWIST_VY]
            bias[i] += w * mz + vx * fx + vy * fy
            qg[i] += w * wz + vx * wx + vy * wy


@kernel
def group_momentum(model, data, frames):
    """CoM position and velocity of the bodies in ``frames`` and their angular
    momentum about that CoM (kg·m²/s, counter-clockwise positive).

    Returns (x, y, vx, vy, mass, angular_momentum).
    """
    mt = x = y = vx = vy = 0.0
    for i in range(frames.shape[0]):
        k = frames[i]
        m = model.frame_f[k, FRAME_MASS]
        px, py, rx, ry = point_world(data, k, model.frame_f[k, FRAME_COM_X], model.frame_f[k, FRAME_COM_Y])
        ux, uy = point_velocity(data, k, rx, ry)
        mt += m
        x += m * px
        y += m * py
        vx += m * ux
        vy += m * uy
    if mt == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    x /= mt
    y /= mt
    vx /= mt
    vy /= mt
    h = 0.0
    for i in range(frames.shape[0]):
        k = frames[i]
        m = model.frame_f[k, FRAME_MASS]
        px, py, rx, ry = point_world(data, k, model.frame_f[k, FRAME_COM_X], model.frame_f[k, FRAME_COM_Y])
        ux, uy = point_velocity(data, k, rx, ry)
        h += m * ((px - x) * (uy - vy) - (py - y) * (ux - vx)) + model.frame_f[k, FRAME_INERTIA] * data.frame[k, FR_OMEGA]
    return x, y, vx, vy, mt, h
