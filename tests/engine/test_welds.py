"""Frames welded to their parent, merged into one body of the articulated-body solve
(:mod:`handspring.engine.welds`).

* Which frames merge: constant coordinates, into the first ancestor that is not welded; a frame
  welded to the world has no body; the landing's mid-bone halves and wobbling-mass rotations.
* The merged body is the rigid union of its frames: its mass, world CoM and inertia about that
  CoM equal those summed from every frame's own mass at the frames' world poses (the frame
  kinematics, independent of the merge's own pose arithmetic), at random states.
* The accelerations are unchanged: on a chain with two welds in series (revolute at 0.7 rad,
  prismatic at 0.25 m), a free joint below them, a point spring on a welded frame and one on a
  frame welded to the world, the forward pass equals the explicit equations M q̈ = Q - h
  (composite rigid bodies, every frame with its own mass) to 1e-11 relative at random states;
  with a fused subtree hanging from a welded frame too.
* Along a whole Model 3 landing the right-hand side equals the unmerged model's to 1e-10 (measured
  2.7e-12: the merged sums round differently).
"""

from __future__ import annotations

import numpy as np
import pytest

from handspring.dynamics.forward import (
    forward_kinematics,
    forward_outlined,
    mass_matrix_and_forcing,
    projected_forces,
    rhs_outlined,
)
from handspring.engine.data import FR_COS, FR_SIN, FR_X, FR_Y, GEN_QDD, GEN_QFRC_TOTAL, make_data
from handspring.engine.fused import has_fused_subtrees, plain_model
from handspring.engine.model import (
    FRAME_BODY,
    FRAME_BODY_COM_X,
    FRAME_BODY_COM_Y,
    FRAME_BODY_INERTIA,
    FRAME_BODY_MASS,
    FRAME_COM_X,
    FRAME_COM_Y,
    FRAME_INERTIA,
    FRAME_MASS,
    fused_rows,
)
from handspring.integrate.simulate import run
from handspring.models.landing import landing_options, setup_landing
from handspring.models.landing_parameters import default_landing_parameters
from handspring.spec import (
    Body,
    Constant,
    ModelSpec,
    Planar,
    PointSpring,
    Prismatic,
    Revolute,
    TimeFunction,
    compile_model,
)


def unmerged(model):
    """``model`` with every frame its own body (what the solve did before welds merged)."""
    frame_i, frame_f = model.frame_i.copy(), model.frame_f.copy()
    frame_i[:, FRAME_BODY] = np.arange(model.n_frame)
    for own, body in ((FRAME_MASS, FRAME_BODY_MASS), (FRAME_COM_X, FRAME_BODY_COM_X),
                      (FRAME_COM_Y, FRAME_BODY_COM_Y), (FRAME_INERTIA, FRAME_BODY_INERTIA)):
        frame_f[:, body] = frame_f[:, own]
    return model._replace(frame_i=frame_i, frame_f=frame_f)


def _quintic(c):
    coefs = np.zeros((1, 6))
    coefs[0, : len(c)] = c
    return TimeFunction(np.array([0.0, 10.0]), coefs)


def welded_chain(fused_tail: bool = False):
    spec = ModelSpec(gravity=(0.0, -9.81), source="<welded chain>")
    spec.add(Body("a", 3.0, (0.2, 0.03), 0.15), Body("b", 1.5, (0.1, -0.05), 0.04),
             Body("c", 0.8, (0.05, 0.02), 0.01), Body("d", 2.0, (0.15, 0.0), 0.06),
             Body("e", 4.0, (0.1, 0.1), 0.2))
    spec.add(Planar("root", "world", "a"),
             Revolute("wa", "a", "b", at=(0.4, 0.0), angle0=0.3),
             Prismatic("wb", "b", "c", axis=(0.6, 0.8), at=(0.2, 0.1)),
             Revolute("j", "c", "d", at=(0.1, 0.0)),
             Revolute("fixed", "world", "e", at=(1.0, 2.0)))
    spec.prescribe("wa", Constant(0.7)).prescribe("wb", Constant(0.25)).prescribe("fixed", Constant(0.2))
    spec.add(PointSpring("on_weld", "c", (0.05, 0.1), "world", (0.5, 1.5), stiffness=200.0, damping=5.0,
                         rest_length=0.3),
             PointSpring("on_fixed", "e", (0.1, 0.0), "d", (0.2, 0.05), stiffness=150.0, damping=3.0,
                         rest_length=0.5))
    if fused_tail:  # two time-driven links hanging from the welded frame c: a fused subtree
        spec.add(Body("f", 1.0, (0.1, 0.0), 0.02), Body("g", 0.7, (0.08, 0.01), 0.01),
                 Revolute("jf", "c", "f", at=(0.0, 0.2)), Revolute("jg", "f", "g", at=(0.2, 0.0)))
        spec.prescribe("jf", _quintic([0.4, 1.0, -0.5])).prescribe("jg", _quintic([-0.3, 0.8, 0.2]))
    return compile_model(spec)


@pytest.fixture(scope="module")
def chain():
    return welded_chain()


def _random_states(model, seed, count=5):
    rng = np.random.default_rng(seed)
    n = model.n_free
    return [np.concatenate([rng.uniform(-1.0, 1.0, n), rng.uniform(-3.0, 3.0, n)]) for _ in range(count)]


def test_constant_coordinates_weld_into_the_first_unwelded_ancestor(chain):
    model, index = chain
    body = model.frame_i[:, FRAME_BODY]
    f = index.frames
    assert body[f["b"]] == f["a"] and body[f["c"]] == f["a"]
    assert body[f["e"]] == -1  # welded to the world
    for name in ("a", "d"):
        assert body[f[name]] == f[name]
    assert model.frame_f[f["b"], FRAME_BODY_MASS] == 0.0 and model.frame_f[f["a"], FRAME_BODY_MASS] == 5.3
    assert model.frame_f[f["d"], FRAME_BODY_MASS] == model.frame_f[f["d"], FRAME_MASS]  # copied as is

    landing = setup_landing(default_landing_parameters(), "backward", 3)
    lb, coords = landing.model.frame_i[:, FRAME_BODY], landing.index.coordinates
    welded = {coords[k]: coords[lb[k]] for k in range(landing.model.n_frame) if lb[k] != k}
    assert welded == {"shank_weld": "ankle", "thigh_weld": "knee", "shank_wobble_angle": "shank_wobble_y",
                      "thigh_wobble_angle": "thigh_wobble_y", "trunk_wobble_angle": "trunk_wobble_y"}


def test_merged_body_is_the_rigid_union_of_its_frames(chain):
    model, index = chain
    data = make_data(model)
    a = index.frames["a"]
    members = [index.frames[n] for n in ("a", "b", "c")]
    fr = data.frame

    def world(k, x, yy):  # the point (x, yy) of frame k, in the world, from the frame kinematics
        c, s = fr[k, FR_COS], fr[k, FR_SIN]
        return np.array([fr[k, FR_X] + c * x - s * yy, fr[k, FR_Y] + s * x + c * yy])

    for y in _random_states(model, 1):
        assert forward_kinematics(model, data, 0.0, y) == 0

        masses = np.array([model.frame_f[k, FRAME_MASS] for k in members])
        coms = np.array([world(k, model.frame_f[k, FRAME_COM_X], model.frame_f[k, FRAME_COM_Y]) for k in members])
        total = masses.sum()
        com = masses @ coms / total
        inertia = sum(model.frame_f[k, FRAME_INERTIA] for k in members) + float(
            masses @ ((coms - com) ** 2).sum(axis=1))
        assert model.frame_f[a, FRAME_BODY_MASS] == pytest.approx(total, rel=1e-15)
        np.testing.assert_allclose(world(a, model.frame_f[a, FRAME_BODY_COM_X], model.frame_f[a, FRAME_BODY_COM_Y]),
                                   com, rtol=0, atol=1e-14)
        assert model.frame_f[a, FRAME_BODY_INERTIA] == pytest.approx(inertia, rel=1e-13)


def _explicit_accelerations(model, y):
    """q̈ over the free columns from the forward pass, and from M q̈ = Q - h (composite rigid
    bodies, every frame with its own mass, a fused subtree's frames too)."""
    n = model.n_free
    mode = np.zeros(0, np.int64)
    data = make_data(model)
    assert forward_outlined(model, data, 0.0, y, mode) == 0
    qdd = np.array([data.gen[GEN_QDD, model.free_coord[j]] for j in range(n)])
    full = plain_model(model)
    data = make_data(full)
    assert forward_outlined(full, data, 0.0, y, mode) == 0
    projected_forces(full, data, 0.0, mode)
    mass_matrix_and_forcing(full, data, n)
    return qdd, np.linalg.solve(data.mats[0][:n, :n], data.gen[GEN_QFRC_TOTAL][:n])


@pytest.mark.parametrize("fused_tail", [False, True], ids=["welds", "fused subtree on a weld"])
def test_accelerations_equal_the_explicit_equations(fused_tail):
    model, index = welded_chain(fused_tail)
    assert has_fused_subtrees(model) == fused_tail
    if fused_tail:
        assert fused_rows(model)[0, 0] == index.frames["c"]  # attached to a welded frame
    for y in _random_states(model, 2):
        solved, explicit = _explicit_accelerations(model, y)
        np.testing.assert_allclose(solved, explicit, rtol=1e-11, atol=1e-11 * np.abs(explicit).max())
        f_merged, f_unmerged = np.zeros_like(y), np.zeros_like(y)
        mode = np.zeros(0, np.int64)
        assert rhs_outlined(model, make_data(model), 0.0, y, mode, f_merged) == 0
        other = unmerged(model)
        assert rhs_outlined(other, make_data(other), 0.0, y, mode, f_unmerged) == 0
        np.testing.assert_allclose(f_merged, f_unmerged, rtol=1e-12, atol=1e-12 * np.abs(f_unmerged).max())


def test_landing_right_hand_side_unchanged_along_a_landing():
    setup = setup_landing(default_landing_parameters(), "forward", 3)
    tr = run(setup.model, setup.y0, setup.mode0, 0.0, 0.1, landing_options(), index=setup.index)
    assert len({tuple(m) for m in tr.mode}) >= 2  # the mat's and the feet's contact modes change
    merged, plain = setup.model, unmerged(setup.model)
    worst = 0.0
    for t, y, mode in zip(tr.t, tr.y, tr.mode):
        a, b = np.zeros_like(y), np.zeros_like(y)
        # fresh buffers: no contractile-velocity seeds remembered from another state
        assert rhs_outlined(merged, make_data(merged), t, y, mode, a) == 0
        assert rhs_outlined(plain, make_data(plain), t, y, mode, b) == 0
        worst = max(worst, float(np.max(np.abs(a - b) / (1.0 + np.abs(b)))))
    assert worst < 1e-10  # measured: 2.7e-12 (the merged sums round differently)
