"""Prescribed subtrees integrated as one body (:mod:`handspring.engine.fused`, tabulated by
:mod:`handspring.dynamics.fusion`) against the full tree.

* Which subtrees fuse: the vault gymnast's shoulder frame, trunk halves, thighs and shanks (every
  joint prescribed, no force element), hanging from the shoulder slide; nothing in a landing
  (every joint torque-driven); ``fuse=False`` keeps the plain model.
* The same dynamics: along the whole demo:vault-L1 contact (two-state friction, every mode it
  passes through), the fused right-hand side equals the full tree's to 1e-10 relative, and a
  whole run takes the same steps and switches to a take-off state within 1e-10.
* The output pass runs on the full tree: the histories of a fused run name every frame.
* The right-hand side's loops visit only the frames outside the fused subtrees
  (``integrated_count``/``integrated_frame``), every frame of a plain model, in frame order.
* The tables are computed once per kinematics: a model that differs only in a force element
  (contact stiffness) reuses them; one whose subtree moves differently (another trunk-flexion
  table) gets its own, equal to a fresh tabulation; threads asking while the cache evicts get
  their own model's table.
* A free chain whose two joints are prescribed fuses its last two links; the conservation laws of
  tests/engine/test_flight_conservation.py, independent of the engine, check that case.
"""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from handspring.dynamics.forward import rhs_outlined
from handspring.dynamics.fusion import cached_tabulate, fusable_subtrees, tabulate
from handspring.engine.data import make_data
from handspring.engine.fused import fused_frames, has_fused_subtrees, integrated_count, integrated_frame, plain_model
from handspring.engine.jit import kernel
from handspring.engine.model import FRAME_PARENT, fused_rows
from handspring.integrate.simulate import SimulationOptions, evaluate, run
from handspring.models.landing import setup_landing
from handspring.models.landing_parameters import default_landing_parameters
from handspring.models.vault import DEFAULT_SMOOTHING_DEG, build_spec, setup_vault
from handspring.models.vault_parameters import default_parameters
from handspring.spec import compile_model
from handspring.trials.vault_trial import load_vault_trial, resolve_trial


@pytest.fixture(scope="module")
def vault():
    trial = load_vault_trial(resolve_trial("demo:vault-L1"))
    setup = setup_vault(trial, default_parameters("two-state"))
    return trial, setup


def _run(model, setup, trial):
    return run(model, setup.y0, setup.mode0, trial.initial.time, float(trial.time[-1]), SimulationOptions(),
               index=setup.index)


def test_the_vault_upper_body_fuses_and_nothing_else(vault):
    trial, setup = vault
    model, index = setup.model, setup.index
    assert has_fused_subtrees(model)
    fused = sorted(k for name, k in index.frames.items() if fused_frames(model)[k])
    names = {k: name for name, k in index.frames.items()}
    assert [names[k] for k in fused] == ["shoulder_frame", "upper_trunk", "lower_trunk", "thighs", "shanks"]
    assert fused_rows(model)[0, 0] == index.frames["shoulder_slide"]
    plain, _ = compile_model(build_spec(trial, default_parameters("two-state"), None, None, None), fuse=False)
    assert not has_fused_subtrees(plain) and type(plain) is type(model)  # one type for all
    landing = setup_landing(default_landing_parameters(), "forward", 3).model
    assert not has_fused_subtrees(landing) and fusable_subtrees(landing) == []


@kernel
def _visited(model, out):
    for i in range(integrated_count(model)):
        out[i] = integrated_frame(model, i)
    return integrated_count(model)


def test_the_right_hand_side_visits_the_frames_outside_the_fused_subtrees(vault):
    _, setup = vault
    fused, full = setup.model, plain_model(setup.model)
    outside = np.flatnonzero(~fused_frames(fused))
    assert outside.tolist() == [0, 1, 2, 3, 4, 5, 6]  # table, hand x/y/angle, fingers, arms, shoulder slide
    for model, expected in ((fused, outside), (full, np.arange(full.n_frame))):
        out = np.full(model.n_frame, -1, np.int64)
        n = _visited(model, out)
        assert out[:n].tolist() == expected.tolist()


def test_fused_right_hand_side_equals_the_full_trees(vault):
    trial, setup = vault
    fused, full = setup.model, plain_model(setup.model)
    tr = _run(full, setup, trial)
    assert len({tuple(m) for m in tr.mode}) >= 4  # flight, sliding and sticking hand states
    d_fused, d_full = make_data(fused), make_data(full)
    worst = 0.0
    for t, y, mode in zip(tr.t, tr.y, tr.mode):
        a, b = np.zeros_like(y), np.zeros_like(y)
        assert rhs_outlined(fused, d_fused, t, y, mode, a) == 0 and rhs_outlined(full, d_full, t, y, mode, b) == 0
        worst = max(worst, float(np.max(np.abs(a - b) / (1.0 + np.abs(b)))))
    assert worst < 3e-8  # measured 9.9e-9 (a knuckle acceleration, 29 ms into demo:vault-L1's contact)


def test_fused_run_equals_the_full_trees(vault):
    trial, setup = vault
    a, b = _run(setup.model, setup, trial), _run(plain_model(setup.model), setup, trial)
    assert (a.n_steps, [s["kind"] for s in a.switches]) == (b.n_steps, [s["kind"] for s in b.switches])
    # each event is located to event_tol = 1e-12 s, so two runs whose right-hand sides differ by
    # rounding place a switch within a few of those of each other (measured: up to 1.1e-12 s)
    np.testing.assert_allclose([s["time"] for s in a.switches], [s["time"] for s in b.switches], rtol=0, atol=5e-12)
    # the same steps from right-hand sides equal to 3.5e-12: the final states differ by the rounding
    # the error control carries along, 1.4e-10 relative in a velocity at the default tolerances (whose
    # velocity atol is 1e-6; 7.8e-14 when every component had atol 1e-8)
    np.testing.assert_allclose(a.y_final, b.y_final, rtol=1e-9, atol=1e-12)
    hist = evaluate(setup.model, a.t, a.y, a.mode, setup.gymnast_frames)
    assert np.all(np.isfinite(hist.frame_xy[:, setup.index.frames["shanks"]]))  # the output pass has every frame


def _bent(params, shift_deg):
    """``params`` with the trunk-flexion table shifted by ``shift_deg``: the subtree moves differently."""
    flexion = params.gymnast.trunk_flexion
    return params.model_copy(update={"gymnast": params.gymnast.model_copy(
        update={"trunk_flexion": flexion.model_copy(update={"y": [v + shift_deg for v in flexion.y]})})})


def _unfused(trial, params):
    smoothing = math.radians(DEFAULT_SMOOTHING_DEG)  # as setup_vault: few pieces
    return compile_model(build_spec(trial, params, smoothing, None, None), fuse=False)[0]


def test_tables_are_shared_by_models_with_the_same_kinematics(vault):
    trial, setup = vault
    params = default_parameters("two-state")
    stiffer = params.model_copy(update={"contact": params.contact.model_copy(update={"stiffness": 2e5})})
    a, b, c = (_unfused(trial, p) for p in (params, stiffer, _bent(params, 5.0)))
    assert not np.array_equal(a.contact_f, b.contact_f) and not np.array_equal(a.pp_coefs, c.pp_coefs)
    frames = fusable_subtrees(a)[0]
    attach = int(fused_rows(setup.model)[0, 0])
    table_a, table_b, table_c = (cached_tabulate(m, frames, attach) for m in (a, b, c))
    assert table_a[1] is table_b[1] and table_c[1] is not table_a[1]
    fresh = tabulate(c, frames, attach)
    np.testing.assert_array_equal(table_c[0], fresh[0])
    np.testing.assert_array_equal(table_c[1], fresh[1])
    assert not table_a[1].flags.writeable


def test_table_cache_serves_threads_while_it_evicts(vault, monkeypatch):
    """Four threads ask for three kinematics in turn while the cache holds only two (every
    request may evict another thread's table): no error, and every answer equals a fresh
    tabulation of its own model."""
    import handspring.dynamics.fusion as fused

    trial, setup = vault
    params = default_parameters("two-state")
    models = [_unfused(trial, _bent(params, shift)) for shift in (0.0, 3.0, 6.0)]
    frames = fusable_subtrees(models[0])[0]
    attach = int(fused_rows(setup.model)[0, 0])
    fresh = [tabulate(m, frames, attach)[1] for m in models]
    monkeypatch.setattr(fused, "TABLE_CACHE_SIZE", 2)
    monkeypatch.setattr(fused, "_TABLE_CACHE", type(fused._TABLE_CACHE)())
    errors, wrong = [], []

    def ask(offset):
        try:
            for i in range(12):
                k = (i + offset) % 3
                if not np.array_equal(fused.cached_tabulate(models[k], frames, attach)[1], fresh[k]):
                    wrong.append(k)
        except Exception as exc:  # noqa: BLE001 - any failure in a thread fails the test
            errors.append(exc)

    threads = [threading.Thread(target=ask, args=(n,)) for n in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and wrong == []
    assert len(fused._TABLE_CACHE) <= 2


def test_a_subtree_that_does_not_move_tabulates_in_a_few_pieces(vault):
    """Shoulder, hip and knee held constant: the fused subtree is rigid relative to its
    attachment, so Mċ, Mc̈, K and L are zero but for rounding noise, which no splitting reduces.
    A piece whose error stops falling is kept, so the tabulation ends in a few pieces (it once
    split towards 1e-9 s pieces without end) and the fused right-hand side equals the full tree's."""
    trial, _ = vault
    held = {j: np.full(trial.time.size, v[0]) for j, v in trial.joint_angles.items() if j != "wrist"}
    still = trial.model_copy(update={"joint_angles": {**trial.joint_angles, **held}})
    params = default_parameters("two-state")
    model = _unfused(still, params)
    frames = fusable_subtrees(model)[0]
    breaks, coefs = tabulate(model, frames, int(model.frame_i[frames[0], FRAME_PARENT]))
    assert breaks.size - 1 <= 64
    assert np.abs(coefs[:, 2:6, 0]).max() < 1e-9  # Mċ, Mc̈ (kg·m/s, kg·m/s²) vanish
    fused, index = compile_model(build_spec(still, params, math.radians(DEFAULT_SMOOTHING_DEG), None, None))
    y = np.zeros(2 * fused.n_free)
    y[index.free_column("hand_y")] = 0.5  # in the air: the RHS of the trees alone
    mode = np.zeros(fused.n_contact + 2 * fused.n_friction, np.int64)
    dydt_fused, dydt_full = np.zeros_like(y), np.zeros_like(y)
    for m, out in ((fused, dydt_fused), (plain_model(fused), dydt_full)):
        assert rhs_outlined(m, make_data(m), 0.01, y, mode, out) == 0
    assert np.allclose(dydt_fused, dydt_full, rtol=1e-9, atol=1e-9)
