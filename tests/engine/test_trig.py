"""The inline sine/cosine of the frame kinematics (engine/trig.py) against NumPy's (the C library)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from handspring.engine.jit import kernel
from handspring.engine.trig import REDUCTION_LIMIT, sin_cos


@kernel
def _fill(x, s, c):
    for i in range(x.shape[0]):
        s[i], c[i] = sin_cos(x[i])


def _many(x):
    """sin_cos over an array, compiled with the kernels' own options (FMA contraction included)."""
    s, c = np.empty_like(x), np.empty_like(x)
    _fill(x, s, c)
    return s, c


def _ulps(a, b):
    return np.abs(a - b) / np.spacing(np.maximum(np.abs(b), np.finfo(float).tiny))


@pytest.mark.parametrize("scale", [1.0, 10.0, 1e3, REDUCTION_LIMIT])
def test_within_two_ulp_of_the_c_library(scale):
    """Random angles in [-scale, scale] rad: sin and cos within 2 ulp of NumPy's, and never
    more than 2.3e-16 off in absolute terms (the error a kinematics chain sees)."""
    x = np.random.default_rng(int(scale)).uniform(-scale, scale, 200_000)
    s, c = _many(x)
    for got, want in ((s, np.sin(x)), (c, np.cos(x))):
        assert np.abs(got - want).max() <= 2.3e-16
        big = np.abs(want) > 1e-3  # relative error is meaningless next to a zero of the function
        assert _ulps(got[big], want[big]).max() <= 2.0


def test_exact_where_the_kinematics_needs_it():
    """sin 0 = 0 and cos 0 = 1 exactly (frames at rest keep exact rotations), the quadrant
    signs at ±π/2, ±π, and a fall-back to the C library beyond the reduction limit and for NaN."""
    s, c = _many(np.array([0.0, -0.0]))
    assert list(s) == [0.0, 0.0] and list(c) == [1.0, 1.0]
    for x, (s_want, c_want) in ((math.pi / 2, (1.0, 0.0)), (-math.pi / 2, (-1.0, 0.0)),
                                (math.pi, (0.0, -1.0)), (-math.pi, (0.0, -1.0))):
        (s,), (c,) = _many(np.array([x]))
        assert abs(s - s_want) <= 2.3e-16 and abs(c - c_want) <= 2.3e-16
    big = np.array([3.0 * REDUCTION_LIMIT, -1e12])
    s, c = _many(big)
    np.testing.assert_array_equal(s, np.sin(big))
    np.testing.assert_array_equal(c, np.cos(big))
    s, c = _many(np.array([np.nan]))
    assert np.isnan(s[0]) and np.isnan(c[0])
