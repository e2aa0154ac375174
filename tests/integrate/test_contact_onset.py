"""A drop onto a unilateral linear spring-damper (a landing-mat layer's law).

A 1 kg point falls from 5 cm onto a contact with R_n = max(0, -K d - D v),
K = 61 080 N/m, D = 350 N·s/m (ζ = 0.71). From the impact the penetration
obeys m d̈ = -K d - D ḋ - m g with d(0) = 0, ḋ(0) = -sqrt(2 g h): a damped
oscillator about d_eq = -m g / K, in closed form, as long as the force stays
positive (it first reaches zero 10.1 ms after the impact, while the point
is still below the surface; the run ends before that kink). At impact the force jumps from 0 to D·|ḋ|
(tests/forces/test_contact.py checks that it has jumped at the located
onset already).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from handspring.integrate import simulate
from handspring.spec import Body, ModelSpec, PointContact, Prismatic, compile_model

G, M, K, D, H = 9.81, 1.0, 61080.0, 350.0, 0.05


def analytic_gap(tau, v_impact):
    """d(τ) and ḋ(τ) τ seconds after impact (underdamped closed form)."""
    wn = math.sqrt(K / M)
    zeta = D / (2.0 * math.sqrt(K * M))
    wd = wn * math.sqrt(1.0 - zeta * zeta)
    d_eq = -M * G / K
    a = -d_eq
    b = (-v_impact + zeta * wn * a) / wd
    e = np.exp(-zeta * wn * tau)
    c, s = np.cos(wd * tau), np.sin(wd * tau)
    d = d_eq + e * (a * c + b * s)
    v = e * (-zeta * wn * (a * c + b * s) + wd * (-a * s + b * c))
    return d, v


@pytest.fixture(scope="module")
def drop():
    spec = ModelSpec(gravity=(0.0, -G), source="<drop>")
    spec.add(Body("slider"), Body("foot", mass=M, inertia=0.01), Prismatic("x", "world", "slider"),
             Prismatic("y", "slider", "foot", axis=(0, 1)),
             PointContact("heel", "foot", (0, 0), "world", stiffness=K, damping=D, law="linear"))
    model, index = compile_model(spec)
    t_impact = math.sqrt(2.0 * H / G)
    options = simulate.SimulationOptions(rtol=1e-9, atol=1e-12, stop_at_takeoff=False, output_dt=1e-4)
    tr = simulate.run(model, np.array([0.0, H, 0.0, 0.0]), np.array([0]), 0.0, t_impact + 0.009, options,
                      index=index)
    return tr, index, t_impact


def test_drop_follows_the_damped_oscillator_from_the_impact(drop):
    tr, index, t_impact = drop
    assert [s["kind"] for s in tr.switches][:1] == ["contact_onset"]
    assert tr.switches[0]["time"] == pytest.approx(t_impact, abs=1e-11)
    v_impact = G * t_impact
    tau = tr.t - t_impact
    d, v = analytic_gap(tau, v_impact)
    pushing = tau > 0
    assert pushing.sum() > 80 and np.all(-K * d[pushing] - D * v[pushing] > 0)
    cy = index.free_column("y")
    np.testing.assert_allclose(tr.y[pushing, cy], d[pushing], rtol=0, atol=1e-9 * H)
    np.testing.assert_allclose(tr.y[pushing, 2 + cy], v[pushing], rtol=0, atol=1e-7 * v_impact)
