"""Point-on-moving-line normal contact.

A contact point P fixed in one frame meets a straight surface line fixed in
another (the vault table). With n the surface normal (the tangent rotated by
+90°, pointing out of the surface), the signed distance d = (P - O)·n is
negative in penetration, v = d/dt d its rate (relative to the moving surface)
and v_t the tangential relative velocity. The normal force on the point
(Jackson, Hiley & Yeadon, eq. 3), clamped so the surface never pulls::

    R_n = max(0, -K·d - D·v·|d|)   while the contact is active, else 0

(law "displacement-damped"), or R_n = max(0, -K·d - D·v) (law "linear", a
unilateral linear spring-damper such as a landing-mat layer, whose force
jumps to -D·v at impact)
acts along +n on the point and along -n on the surface body. Whether a
contact is active is part of the hybrid mode (switched by the gap events), so
the force law is smooth within every integration segment.
"""

from __future__ import annotations

from handspring.engine.data import (
    CT_FN,
    CT_GAP,
    CT_S,
    CT_TX,
    CT_TY,
    CT_VN,
    CT_VT,
    CT_X,
    CT_Y,
    FR_COS,
    FR_SIN,
    FR_X,
    FR_Y,
    GEN_QFRC_CONTACT,
)
from handspring.engine.jit import kernel
from handspring.engine.kinematics import apply_point_force, point_velocity, point_world
from handspring.engine.model import (
    CONTACT_DAMPING,
    CONTACT_FRAME,
    CONTACT_LAW,
    CONTACT_LAW_LINEAR,
    CONTACT_ORIGIN_X,
    CONTACT_ORIGIN_Y,
    CONTACT_POINT_X,
    CONTACT_POINT_Y,
    CONTACT_STIFFNESS,
    CONTACT_SURFACE_FRAME,
    CONTACT_TANGENT_X,
    CONTACT_TANGENT_Y,
)


@kernel(inline=True)
def surface_axes(model, data, i):
    """World tangent (tx, ty) and a world point (ox, oy) of contact i's surface."""
    f = model.contact_i[i, CONTACT_SURFACE_FRAME]
    cf = model.contact_f[i]
    lx = cf[CONTACT_TANGENT_X]
    ly = cf[CONTACT_TANGENT_Y]
    if f < 0:
        return lx, ly, cf[CONTACT_ORIGIN_X], cf[CONTACT_ORIGIN_Y]
    c = data.frame[f, FR_COS]
    s = data.frame[f, FR_SIN]
    ox, oy, _, _ = point_world(data, f, cf[CONTACT_ORIGIN_X], cf[CONTACT_ORIGIN_Y])
    return c * lx - s * ly, s * lx + c * ly, ox, oy


@kernel
def contact_kinematics(model, data):
    """Gap, normal and tangential relative velocity of every contact point."""
    ct = data.contact
    for i in range(model.n_contact):
        fa = model.contact_i[i, CONTACT_FRAME]
        px, py, rx, ry = point_world(data, fa, model.contact_f[i, CONTACT_POINT_X], model.contact_f[i, CONTACT_POINT_Y])
        vx, vy = point_velocity(data, fa, rx, ry)
        tx, ty, ox, oy = surface_axes(model, data, i)
        fb = model.contact_i[i, CONTACT_SURFACE_FRAME]
        if fb >= 0:
            ux, uy = point_velocity(data, fb, px - data.frame[fb, FR_X], py - data.frame[fb, FR_Y])
            vx -= ux
            vy -= uy
        nx = -ty
        ny = tx
        ct[i, CT_GAP] = (px - ox) * nx + (py - oy) * ny
        ct[i, CT_S] = (px - ox) * tx + (py - oy) * ty
        ct[i, CT_VN] = vx * nx + vy * ny
        ct[i, CT_VT] = vx * tx + vy * ty
        ct[i, CT_X] = px
        ct[i, CT_Y] = py
        ct[i, CT_TX] = tx
        ct[i, CT_TY] = ty


@kernel(inline=True)
def normal_force(model, data, i):
    """R_n of contact i (N, >= 0) assuming it is active.

    The law holds whatever the sign of d: an active contact is one whose gap
    event has fired, located to within the event tolerance of d = 0. For the
    linear law the force jumps at impact (to -D·v), and it must already have
    jumped at the located onset, which may sit a nanometre short of the
    surface: the first stage after the switch is then f(t0+) and the step
    goes on smoothly, instead of being rejected over and over on an error
    that shrinks only in proportion to h."""
    d = data.contact[i, CT_GAP]
    damping = model.contact_f[i, CONTACT_DAMPING] * data.contact[i, CT_VN]
    if model.contact_i[i, CONTACT_LAW] != CONTACT_LAW_LINEAR:
        damping *= abs(d)
    fn = -model.contact_f[i, CONTACT_STIFFNESS] * d - damping
    return fn if fn > 0.0 else 0.0


@kernel
def apply_contact_force(model, data, i, fx, fy, ncol, qfrc, project):
    """Apply a world force (fx, fy) on contact i's point and its reaction on the
    surface body (:func:`handspring.engine.kinematics.apply_point_force`)."""
    px = data.contact[i, CT_X]
    py = data.contact[i, CT_Y]
    fa = model.contact_i[i, CONTACT_FRAME]
    apply_point_force(model, data, fa, px - data.frame[fa, FR_X], py - data.frame[fa, FR_Y], fx, fy, ncol, qfrc,
                      project)
    fb = model.contact_i[i, CONTACT_SURFACE_FRAME]
    if fb >= 0:
        apply_point_force(model, data, fb, px - data.frame[fb, FR_X], py - data.frame[fb, FR_Y], -fx, -fy, ncol, qfrc,
                          project)


@kernel
def contact_forces(model, data, mode, ncol, project):
    """Normal forces of the active contacts into R_n, the frames' external wrenches and
    (``project``) the contact force row."""
    out = data.gen[GEN_QFRC_CONTACT]
    for j in range(ncol):
        out[j] = 0.0
    for i in range(model.n_contact):
        fn = normal_force(model, data, i) if mode[i] == 1 else 0.0
        data.contact[i, CT_FN] = fn
        if fn > 0.0:
            apply_contact_force(model, data, i, -data.contact[i, CT_TY] * fn, data.contact[i, CT_TX] * fn, ncol, out,
                                project)
