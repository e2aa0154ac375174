"""Fused subtrees tabulated: the nine functions of time a prescribed subtree exerts on its parent.

:mod:`handspring.engine.fused` states which subtrees can be integrated as one
body and the nine functions (FZ_* columns) its kernels read. Here they are
computed once per model from the exact kinematics of the full tree, as
polynomials of degree 5 per piece (fitted through six Chebyshev nodes), the
pieces split until every function matches at seven check points to
``FUSION_TOL`` of its largest magnitude (or of ``SCALE_FLOOR`` times the
largest of the nine, if that is more) or until halving no longer reduces a
piece's error (``STALLED``: rounding noise), at most ``MAX_PIECES`` pieces;
:func:`fuse_prescribed_subtrees`
fills a Model's fused-subtree tables.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict

import numpy as np

from handspring.common.errors import InputError
from handspring.dynamics.forward import forward_kinematics
from handspring.engine.data import (
    FR_ALPHA,
    FR_AX,
    FR_AY,
    FR_COS,
    FR_OMEGA,
    FR_SIN,
    FR_VX,
    FR_VY,
    FR_X,
    FR_Y,
    make_data,
)
from handspring.engine.fused import (
    FZ_J,
    FZ_K,
    FZ_L,
    FZ_MCDDX,
    FZ_MCDDY,
    FZ_MCDX,
    FZ_MCDY,
    FZ_MCX,
    FZ_MCY,
    plain_model,
)
from handspring.engine.model import (
    DRIVER_BREAK_ADR,
    DRIVER_COORDINATE,
    DRIVER_FREE,
    DRIVER_NUM,
    DRIVER_SOURCE,
    DRIVER_TIME,
    DRIVER_TYPE,
    FRAME_COM_X,
    FRAME_COM_Y,
    FRAME_FUSED,
    FRAME_INERTIA,
    FRAME_INTEGRATED,
    FRAME_MASS,
    FRAME_PARENT,
    FRAME_SUBTREE,
    FRICTION_LOCK_COORD,
    FUSED_FUNCTIONS,
    Model,
    state_size,
)

FUSION_TOL = 1e-11  # per function, relative to its largest magnitude over the trial
MIN_PIECE = 1e-9  # s: a piece this short is kept whatever its error (a kink of a table's slope)
# a function's tolerance scale is at least this fraction of the largest of the nine (a function
# that is zero throughout, as Mċ of a subtree that does not move, has no scale of its own)
SCALE_FLOOR = 1e-3
# a piece whose error fell by less than this factor from its parent's is at its rounding noise
# (the world accelerations a function is computed from carry about 3e-12 kg·m/s² of it beside
# Mc = 31 kg·m, and no splitting reduces it): kept. A smooth function's error falls about 64-fold
# per halving, one with a kink's about 2-fold.
STALLED = 1.25
MAX_PIECES = 200_000  # a tabulation that needs more is refused, not left to exhaust the memory
_CHEBYSHEV = 0.5 + 0.5 * np.cos(np.pi * (2 * np.arange(6) + 1) / 12)[::-1]  # nodes in [0, 1]
_CHECKS = np.concatenate([[0.0], 0.5 * (_CHEBYSHEV[1:] + _CHEBYSHEV[:-1]), [1.0]])
_NODES = np.concatenate([_CHEBYSHEV, _CHECKS])  # the 13 samples of a piece, fit nodes first
_FIT_MATRIX = np.linalg.inv(np.vander(_CHEBYSHEV, 6, increasing=True))  # samples -> scaled coefficients
_CHECK_VANDER = np.vander(_CHECKS, 6, increasing=True)


def fusable_subtrees(model: Model) -> list[list[int]]:
    """The maximal subtrees (frame lists, root first) that can be integrated as one body:
    at least two frames, every coordinate prescribed, a time driver among them or their
    sources, no contact, spring, point spring, actuator or friction lock on them, no
    coordinate outside prescribed as a function of one inside, and a parent frame."""
    nf = model.n_frame
    parent = model.frame_i[:, FRAME_PARENT]
    children = [[] for _ in range(nf)]
    for k in range(nf):
        if parent[k] >= 0:
            children[parent[k]].append(k)
    blocked = set(model.contact_i[:, 1].tolist()) | set(model.contact_i[:, 2].tolist())
    blocked |= set(model.point_spring_i.ravel().tolist()) | set(model.spring_i[:, 1].tolist())
    blocked |= set(model.actuator_i[:, 0].tolist()) | set(model.friction_i[:, FRICTION_LOCK_COORD].tolist())
    kind = model.driver_i[:, DRIVER_TYPE]
    source = model.driver_i[:, DRIVER_SOURCE]

    def subtree(k):
        out, stack = [], [k]
        while stack:
            j = stack.pop()
            out.append(j)
            stack.extend(reversed(children[j]))
        return sorted(out)

    def ok(frames):
        inside = set(frames)
        if len(frames) < 2 or inside & blocked or any(kind[j] == DRIVER_FREE for j in frames):
            return False
        if any(kind[j] == DRIVER_COORDINATE and source[j] in inside for j in range(nf) if j not in inside):
            return False
        if not any(kind[j] == DRIVER_TIME for j in _time_sources(model, frames)):
            return False
        return sum(model.frame_f[j, FRAME_MASS] for j in frames) > 0.0

    found, taken = [], set()
    for k in range(nf):  # parents come before children: the first qualifying root is the largest subtree
        if parent[k] < 0 or k in taken:
            continue
        frames = subtree(k)
        if ok(frames):
            found.append(frames)
            taken |= set(frames)
    return found


def _time_sources(model: Model, frames) -> list[int]:
    """The time-driven coordinates the prescribed coordinates ``frames`` depend on."""
    out, stack, seen = [], list(frames), set()
    while stack:
        j = stack.pop()
        if j in seen:
            continue
        seen.add(j)
        kind = model.driver_i[j, DRIVER_TYPE]
        if kind == DRIVER_TIME:
            out.append(j)
        elif kind == DRIVER_COORDINATE:
            stack.append(int(model.driver_i[j, DRIVER_SOURCE]))
    return out


def _knots(model: Model, frames) -> np.ndarray:
    """Breaks of the time drivers behind ``frames`` within their common range."""
    lo, hi, breaks = -np.inf, np.inf, []
    for j in _time_sources(model, frames):
        b0, n = model.driver_i[j, DRIVER_BREAK_ADR], model.driver_i[j, DRIVER_NUM]
        b = model.pp_breaks[b0 : b0 + n + 1]
        lo, hi = max(lo, b[0]), min(hi, b[-1])
        breaks.append(b)
    knots = np.unique(np.concatenate(breaks))
    return np.unique(np.concatenate([[lo, hi], knots[(knots > lo) & (knots < hi)]]))


def composite_samples(model: Model, frames, attach: int, times) -> np.ndarray:
    """The nine functions (FZ_* columns) of the subtree ``frames`` hanging from ``attach``
    at ``times`` (s), from the exact kinematics of the full tree (free coordinates at zero:
    the subtree's motion relative to ``attach`` does not depend on them)."""
    model = plain_model(model)
    data = make_data(model)
    y = np.zeros(state_size(model))
    rows = np.array([attach, *frames])
    snap = np.empty((len(times), rows.size, data.frame.shape[1]))
    for i, t in enumerate(times):
        status = forward_kinematics(model, data, float(t), y)
        if status != 0:
            raise ValueError(f"kinematics failed at t = {t} s (status {status})")
        snap[i] = data.frame[rows]
    return _composite(model, frames, snap)


def _composite(model: Model, frames, snap) -> np.ndarray:
    """FZ_* columns from frame snapshots (samples, 1 + len(frames), FR columns), row 0 the attachment."""
    p = snap[:, 0]
    cp, sp = p[:, FR_COS, None], p[:, FR_SIN, None]
    op = np.stack([p[:, FR_X], p[:, FR_Y]], -1)[:, None]
    vp = np.stack([p[:, FR_VX], p[:, FR_VY]], -1)[:, None]
    ap = np.stack([p[:, FR_AX], p[:, FR_AY]], -1)[:, None]
    om_p, al_p = p[:, FR_OMEGA, None], p[:, FR_ALPHA, None]
    b = snap[:, 1:]
    mass = model.frame_f[frames, FRAME_MASS]
    inertia = model.frame_f[frames, FRAME_INERTIA]
    com = model.frame_f[frames][:, [FRAME_COM_X, FRAME_COM_Y]]
    c, s, om, al = b[..., FR_COS], b[..., FR_SIN], b[..., FR_OMEGA], b[..., FR_ALPHA]
    rc = np.stack([c * com[:, 0] - s * com[:, 1], s * com[:, 0] + c * com[:, 1]], -1)  # world CoM offsets

    def perp(v):
        return np.stack([-v[..., 1], v[..., 0]], -1)

    r = np.stack([b[..., FR_X], b[..., FR_Y]], -1) + rc
    v = np.stack([b[..., FR_VX], b[..., FR_VY]], -1) + om[..., None] * perp(rc)
    a = np.stack([b[..., FR_AX], b[..., FR_AY]], -1) + al[..., None] * perp(rc) - (om * om)[..., None] * rc
    d = r - op

    def to_p(w):  # world vector into P's axes
        return np.stack([cp * w[..., 0] + sp * w[..., 1], -sp * w[..., 0] + cp * w[..., 1]], -1)

    rho = to_p(d)
    rho_d = to_p(v - vp - om_p[..., None] * perp(d))
    rel_v = np.stack([cp * rho_d[..., 0] - sp * rho_d[..., 1], sp * rho_d[..., 0] + cp * rho_d[..., 1]], -1)
    rho_dd = to_p(a - ap - al_p[..., None] * perp(d) + (om_p * om_p)[..., None] * d - 2.0 * om_p[..., None] * perp(rel_v))
    phi_dd = al - al_p
    m = mass[None, :, None]
    out = np.empty((snap.shape[0], FUSED_FUNCTIONS))
    out[:, [FZ_MCX, FZ_MCY]] = (m * rho).sum(1)
    out[:, [FZ_MCDX, FZ_MCDY]] = (m * rho_d).sum(1)
    out[:, [FZ_MCDDX, FZ_MCDDY]] = (m * rho_dd).sum(1)
    out[:, FZ_J] = (inertia + mass * (rho * rho).sum(-1)).sum(1)
    out[:, FZ_K] = (mass * (rho * rho_d).sum(-1)).sum(1)
    out[:, FZ_L] = (mass * (rho[..., 0] * rho_dd[..., 1] - rho[..., 1] * rho_dd[..., 0]) + inertia * phi_dd).sum(1)
    return out


def _fit(values, widths):
    """Coefficients (pieces, 9, 6), ascending powers of t - start, through each piece's six
    Chebyshev samples ``values`` (pieces, 6, 9); also the fits at the seven check points."""
    scaled = np.einsum("ij,pjf->pif", _FIT_MATRIX, values)  # powers of (t - start) / width
    fitted = np.einsum("ij,pjf->pif", _CHECK_VANDER, scaled)
    coefs = scaled / widths[:, None, None] ** np.arange(6)[None, :, None]
    return coefs.transpose(0, 2, 1), fitted


def tabulate(model: Model, frames, attach: int) -> tuple[np.ndarray, np.ndarray]:
    """(breaks, coefs (pieces, 9, 6)) of the subtree's functions over its drivers' range."""
    knots = _knots(model, frames)
    pending = np.stack([knots[:-1], knots[1:]], -1)
    parent_error = np.full(len(pending), np.inf)  # each pending piece's parent's worst error / tolerance
    done, scale = [], None
    while pending.size:
        a, widths = pending[:, 0], pending[:, 1] - pending[:, 0]
        times = (a[:, None] + widths[:, None] * _NODES[None, :]).ravel()
        samples = composite_samples(model, frames, attach, times).reshape(len(pending), 13, FUSED_FUNCTIONS)
        if scale is None:
            largest = np.abs(samples).reshape(-1, FUSED_FUNCTIONS).max(0)
            scale = np.maximum(largest, SCALE_FLOOR * largest.max()) + 1e-300
        coefs, fitted = _fit(samples[:, :6], widths)
        error = (np.abs(fitted - samples[:, 6:]) / (FUSION_TOL * scale)).max(axis=(1, 2))
        ok = (error <= 1.0) | (widths <= MIN_PIECE) | (error * STALLED > parent_error)
        done += list(zip(pending[ok, 0], pending[ok, 1], coefs[ok]))
        split = pending[~ok]
        if len(done) + 2 * len(split) > MAX_PIECES:
            raise InputError("<model>", "prescribed subtree", f"the motion of frames {list(frames)} needs more than "
                             f"{MAX_PIECES} pieces to tabulate to {FUSION_TOL:g}: is a joint angle discontinuous?")
        mid = split.mean(1)
        pending = np.concatenate([np.stack([split[:, 0], mid], -1), np.stack([mid, split[:, 1]], -1)])
        parent_error = np.tile(error[~ok], 2)
    done.sort(key=lambda piece: piece[0])
    breaks = np.array([piece[0] for piece in done] + [done[-1][1]])
    return breaks, np.array([piece[2] for piece in done])


# The fields the subtree's kinematics reads: models that differ only in their force elements
# (every parameter set of a vault match) share one table.
_KINEMATIC_FIELDS = ("frame_i", "frame_f", "free_coord", "frame_ancestors", "frame_depth", "driver_i",
                     "driver_order", "pp_breaks", "pp_coefs")
_TABLE_CACHE: OrderedDict = OrderedDict()
_TABLE_LOCK = threading.Lock()
TABLE_CACHE_SIZE = 64  # tables kept per process (a few hundred kB at most)


def _table_key(model: Model, frames, attach: int) -> bytes:
    digest = hashlib.sha1(np.asarray([attach, *frames], np.int64).tobytes())
    for name in _KINEMATIC_FIELDS:
        a = np.ascontiguousarray(getattr(model, name))
        digest.update(str((name, a.dtype.str, a.shape)).encode())
        digest.update(a.tobytes())
    return digest.digest()


def cached_tabulate(model: Model, frames, attach: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`tabulate`, remembered per process for the same kinematics (least recently used
    tables dropped beyond ``TABLE_CACHE_SIZE``; safe from several threads, as a Dask worker's).
    The arrays returned are read-only."""
    key = _table_key(model, frames, attach)
    with _TABLE_LOCK:
        table = _TABLE_CACHE.get(key)
        if table is not None:
            _TABLE_CACHE.move_to_end(key)
            return table
    table = tabulate(model, frames, attach)  # outside the lock: two threads may both compute it
    for a in table:
        a.flags.writeable = False
    with _TABLE_LOCK:
        _TABLE_CACHE[key] = table
        if len(_TABLE_CACHE) > TABLE_CACHE_SIZE:
            _TABLE_CACHE.popitem(last=False)
    return table


def fuse_prescribed_subtrees(model: Model):
    """``model`` with every fusable subtree (:func:`fusable_subtrees`) integrated as one body
    (frame_i's fused columns), or ``model`` itself if there is none."""
    subtrees = fusable_subtrees(model)
    if not subtrees:
        return model
    frame_fused = np.full(model.n_frame, -1, np.int64)
    rows, breaks_all, coefs_all = [], [model.pp_breaks], [model.pp_coefs]
    n_breaks, n_coefs = model.pp_breaks.size, model.pp_coefs.shape[0]
    for z, frames in enumerate(subtrees):
        attach = int(model.frame_i[frames[0], FRAME_PARENT])
        breaks, coefs = cached_tabulate(model, frames, attach)
        frame_fused[frames] = z
        rows.append((attach, frames[0], n_breaks, n_coefs, coefs.shape[0]))
        mass_row = np.zeros((1, 6))
        mass_row[0, 0] = model.frame_f[frames, FRAME_MASS].sum()
        block = np.concatenate([mass_row, coefs.reshape(-1, 6)])
        breaks_all.append(breaks)
        coefs_all.append(block)
        n_breaks += breaks.size
        n_coefs += block.shape[0]
    integrated = np.flatnonzero(frame_fused < 0)
    frame_i = model.frame_i.copy()
    frame_i[:, FRAME_FUSED] = frame_fused
    frame_i[:, FRAME_INTEGRATED] = -1
    frame_i[: integrated.size, FRAME_INTEGRATED] = integrated
    frame_i[: len(rows), FRAME_SUBTREE:] = rows
    return model._replace(pp_breaks=np.concatenate(breaks_all), pp_coefs=np.ascontiguousarray(np.concatenate(coefs_all)),
                          frame_i=frame_i, n_integrated=int(integrated.size), n_fused=len(rows))
