"""Prescribed subtrees integrated as one body.

A subtree whose every joint is prescribed (as functions of time, directly or
through other prescribed coordinates) and on which no force element acts
moves relative to its attachment frame P (the parent of the subtree's root)
as a function of time alone: the vault gymnast's upper trunk, lower trunk,
thighs and shanks hanging from the shoulder slide. The integration needs from
it only the wrench it exerts on P, which follows from nine functions of time
in P's frame (bodies i of the subtree, CoM ρ_i, mass m_i, inertia I_i,
angle φ_i relative to P)::

    Mc = Σ m_i ρ_i, its first and second derivatives  (6 functions)
    J  = Σ (I_i + m_i |ρ_i|²)       inertia about P's origin
    K  = Σ m_i ρ_i · ρ̇_i            (= J̇ / 2, its part from the bodies' motion)
    L  = Σ (m_i ρ_i × ρ̈_i + I_i φ̈_i) rate of the relative angular momentum about P

With u = R_P Mc and P's known motion (ω, α, origin acceleration a), the
subtree adds to P's articulated inertia the mass M, the first moment
M o_P + u and the inertia J + 2 o_P·u + M |o_P|² about the world origin, and
to its bias wrench (force and moment about P's origin)::

    F   = M (a - g) + α ⊥u - ω² u + 2 ω ⊥(R_P Mċ) + R_P Mc̈
    N_P = u × (a - g) + α J + 2 ω K + L

(⊥ turns a vector by +90°; the terms come from summing each body's
m_i (a_i - g) and I_i α_i with a_i written in P's frame.) The nine functions
are tabulated once per model (:mod:`handspring.dynamics.fusion`), so the
right-hand side reads nine polynomials instead of the subtree's drivers,
frame kinematics and articulated-body terms. The output pass (histories,
joint torques and reactions) runs on the full tree (:func:`plain_model`).

This module holds what the kernels need: the hooks the kinematics and the
articulated-body solve ask. The subtrees live in the Model's own tables
(frame_i's ``FRAME_FUSED``, ``FRAME_INTEGRATED`` and ``FRAME_SUBTREE`` columns,
``n_integrated``, ``n_fused``; none for a model without any), so every model has one type
and each kernel compiles once for all of them; a model without fused subtrees
pays a predicted branch per hook and two empty loops per right-hand side.
"""

from __future__ import annotations

import numpy as np

from handspring.engine.data import (
    AB_I00,
    AB_I01,
    AB_I02,
    AB_I11,
    AB_I22,
    AB_PX,
    AB_PY,
    AB_PZ,
    FR_ALPHA,
    FR_AX,
    FR_AY,
    FR_COS,
    FR_OMEGA,
    FR_SIN,
    FR_X,
    FR_Y,
)
from handspring.engine.jit import kernel
from handspring.engine.model import (
    FRAME_BODY,
    FRAME_FUSED,
    FRAME_INTEGRATED,
    FRAME_SUBTREE,
    FUSED_ATTACH,
    FUSED_BREAK_ADR,
    FUSED_COEF_ADR,
    FUSED_FUNCTIONS,
    FUSED_PIECES,
    FUSED_ROOT,
    Model,
)
from handspring.engine.ppoly import ppoly_find_interval

FZ_MCX, FZ_MCY, FZ_MCDX, FZ_MCDY, FZ_MCDDX, FZ_MCDDY, FZ_J, FZ_K, FZ_L = range(FUSED_FUNCTIONS)
FZ_MASS = FUSED_FUNCTIONS  # the last value: the subtree's total mass (kg)
TIME_TOL = 1e-9  # s, as the drivers' range check


def plain_model(model: Model) -> Model:
    """The model with every frame integrated (frame_i's fused columns reset), or ``model`` itself
    if it has no fused subtree."""
    if model.n_fused == 0:
        return model
    frame_i = model.frame_i.copy()
    frame_i[:, FRAME_FUSED] = -1
    frame_i[:, FRAME_INTEGRATED] = np.arange(model.n_frame)
    frame_i[:, FRAME_SUBTREE:] = -1
    return model._replace(frame_i=frame_i, n_integrated=model.n_frame, n_fused=0)


def has_fused_subtrees(model: Model) -> bool:
    """Whether any subtree of ``model`` is integrated as one body."""
    return model.n_fused > 0


def fused_frames(model: Model) -> np.ndarray:
    """(nf,) bool: the frames of the model's fused subtrees."""
    return model.frame_i[:, FRAME_FUSED] >= 0


# The hooks. They test first whether the model has fused subtrees at all, a branch the
# processor predicts, so a model without any (the landing) does not read the tables. The two
# loop hooks (integrated_count, integrated_frame) are ordinary kernels, not inlined at numba's
# IR level: so inlined, integrated_count makes the articulated-body solve ignore stiction
# locks (numba 0.68.1); as calls, LLVM inlines them just the same.


@kernel(inline=True)
def fused_frame(model, k):
    """Whether frame k belongs to a fused subtree."""
    return model.n_fused > 0 and model.frame_i[k, FRAME_FUSED] >= 0


@kernel
def integrated_count(model):
    """Number of frames the right-hand side computes: those outside the fused subtrees. Loop
    ``for i in range(integrated_count(model))`` with ``k = integrated_frame(model, i)``
    visits them in frame order, parents first."""
    return model.n_integrated


@kernel
def integrated_frame(model, position):
    """The frame at ``position`` among those outside the fused subtrees."""
    return model.frame_i[position, FRAME_INTEGRATED] if model.n_fused > 0 else position


@kernel(inline=True)
def fused_update(model, data, t):
    """Evaluate the subtrees' tables at t (s) into the rows z of ``data.mats[0]`` (scratch of
    the mass matrix, which the integration does not use). Returns the root frame of a
    subtree whose table does not cover t, else -1."""
    return _fused_values(model, data, t)


@kernel(inline=True)
def fused_add_bodies(model, data, with_bias):
    """Add each fused subtree to its attachment frame's rows of ``data.aba``."""
    _add_fused_bodies(model, data, with_bias)


@kernel(inline=True)
def _fused_values(model, data, t):
    values = data.mats[0]
    for z in range(model.n_fused):
        b0 = model.frame_i[z, FRAME_SUBTREE + FUSED_BREAK_ADR]
        n = model.frame_i[z, FRAME_SUBTREE + FUSED_PIECES]
        c0 = model.frame_i[z, FRAME_SUBTREE + FUSED_COEF_ADR]
        breaks = model.pp_breaks[b0 : b0 + n + 1]
        if t < breaks[0] - TIME_TOL or t > breaks[n] + TIME_TOL:
            return model.frame_i[z, FRAME_SUBTREE + FUSED_ROOT]
        i = ppoly_find_interval(breaks, t)
        dt = t - breaks[i]
        row = c0 + 1 + FUSED_FUNCTIONS * i
        for j in range(FUSED_FUNCTIONS):
            c = model.pp_coefs[row + j]
            values[z, j] = c[0] + dt * (c[1] + dt * (c[2] + dt * (c[3] + dt * (c[4] + dt * c[5]))))
        values[z, FZ_MASS] = model.pp_coefs[c0, 0]
    return -1


@kernel(inline=True)
def _add_fused_bodies(model, data, with_bias):
    """Each fused subtree's spatial inertia (and, ``with_bias``, the wrench that gives it its
    known motion against gravity) added to its attachment frame's body's rows of ``data.aba``
    (the frame itself unless it is welded to its parent, :mod:`handspring.engine.welds`)."""
    ab = data.aba
    fr = data.frame
    for z in range(model.n_fused):
        p = model.frame_i[z, FRAME_SUBTREE + FUSED_ATTACH]
        b = model.frame_i[p, FRAME_BODY]
        if b < 0:  # attached to a frame welded to the world: its wrench goes to the world
            continue
        f = data.mats[0, z]
        mass = f[FZ_MASS]
        c = fr[p, FR_COS]
        s = fr[p, FR_SIN]
        ox = fr[p, FR_X]
        oy = fr[p, FR_Y]
        ux = c * f[FZ_MCX] - s * f[FZ_MCY]
        uy = s * f[FZ_MCX] + c * f[FZ_MCY]
        ab[b, AB_I00] += f[FZ_J] + 2.0 * (ox * ux + oy * uy) + mass * (ox * ox + oy * oy)
        ab[b, AB_I01] -= mass * oy + uy
        ab[b, AB_I02] += mass * ox + ux
        ab[b, AB_I11] += mass
        ab[b, AB_I22] += mass
        if not with_bias:
            continue
        vx = c * f[FZ_MCDX] - s * f[FZ_MCDY]
        vy = s * f[FZ_MCDX] + c * f[FZ_MCDY]
        wx = c * f[FZ_MCDDX] - s * f[FZ_MCDDY]
        wy = s * f[FZ_MCDDX] + c * f[FZ_MCDDY]
        om = fr[p, FR_OMEGA]
        al = fr[p, FR_ALPHA]
        ex = fr[p, FR_AX] - model.gravity[0]
        ey = fr[p, FR_AY] - model.gravity[1]
        fx = mass * ex - al * uy - om * om * ux - 2.0 * om * vy + wx
        fy = mass * ey + al * ux - om * om * uy + 2.0 * om * vx + wy
        n_p = ux * ey - uy * ex + al * f[FZ_J] + 2.0 * om * f[FZ_K] + f[FZ_L]
        ab[b, AB_PZ] += n_p + ox * fy - oy * fx
        ab[b, AB_PX] += fx
        ab[b, AB_PY] += fy
