"""The hybrid loop's last step: a run that reaches t_end ends exactly there.

A point mass at rest with no force on it: f = 0, so the first step is
SciPy's 1e-6 s, the error estimate is zero, every step grows tenfold
(1e-6, 1e-5, ... s) and the last one is cut to reach t_end. For about one
pair (t, t_end) in forty, t + (t_end - t) falls an ulp short of t_end in
floating point; the loop must then stop at t_end, not attempt a "step" of
that rounding remainder, which is below the minimum step and was reported as
a step-size collapse (first seen in the uphill block of
tests/engine/test_friction_analytic.py). The pairs below are such cases
(found by replaying the loop's additions in Python); two ordinary ones check
the common path.
"""

from __future__ import annotations

import numpy as np
import pytest

from handspring.integrate import simulate
from handspring.spec import Body, ModelSpec, Prismatic, compile_model


@pytest.fixture(scope="module")
def resting_point():
    spec = ModelSpec(gravity=(0.0, 0.0), source="<point>")
    spec.add(Body("slider"), Body("point", mass=2.0, inertia=0.01),
             Prismatic("x", "world", "slider", axis=(1.0, 0.0)),
             Prismatic("y", "slider", "point", axis=(0.0, 1.0)))
    model, index = compile_model(spec)
    assert index.free == ("x", "y")
    return model, index


def _replay(t0, t_end):
    """The loop's time additions (h from 1e-6, ×10 per step, cut at t_end):
    (whether the sum falls short of t_end, number of steps)."""
    t, h, steps = t0, 1e-6, 0
    while t_end - t > 1e-12:
        h = min(h, t_end - t)
        t += h
        h *= 10.0
        steps += 1
    return t != t_end, steps


@pytest.mark.parametrize("t0, t_end, short", [(0.032, 0.4753, True), (0.03, 0.4157, True), (0.0222, 0.8678, True),
                                              (0.0, 0.5, False), (0.01, 0.7, False)])
def test_run_ends_exactly_at_t_end(resting_point, t0, t_end, short):
    falls_short, steps = _replay(t0, t_end)
    assert falls_short == short  # the case is what it claims to be
    model, index = resting_point
    options = simulate.SimulationOptions(rtol=1e-6, atol=1e-8, stop_at_takeoff=False)
    y0 = np.array([0.3, -0.2, 0.0, 0.0])
    tr = simulate.run(model, y0, np.zeros(0, np.int64), t0, t_end, options, index=index)
    assert tr.t_final == t_end
    assert tr.n_steps == steps
    np.testing.assert_array_equal(tr.y_final, y0)
