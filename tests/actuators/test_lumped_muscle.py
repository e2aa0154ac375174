"""The lumped linear muscle of the landing's Model Three
(:mod:`handspring.actuators.lumped_muscle`): equivalent rotational SEC
stiffness k·d², muscle tension T/d and the bone-on-bone force
reaction + tension·axis. Expected values are worked by hand from Table A5
(linear stiffness in N/m, moment arm = midpoint of the published range)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from handspring.actuators.lumped_muscle import bone_on_bone, muscle_force, rotational_stiffness
from handspring.models.landing_parameters import default_landing_parameters

PARAMS = default_landing_parameters()

# Table A5: (linear stiffness N/m, moment-arm range mm) -> k d² with d the midpoint
TABLE_A5 = [
    # joint, side, k (N/m), d (m), k d² (N·m/rad)
    ("ankle", "extensor", 3511942.0, 0.0425, 6343.4452375),  # 3511942 × 0.0425² (= 110.7 N·m/°)
    ("ankle", "flexor", 76695.0, 0.042, 135.28998),  # 76695 × 0.042²
    ("knee", "extensor", 382154.0, 0.0395, 596.2557785),  # 382154 × 0.0395² (= 10.41 N·m/°)
    ("knee", "flexor", 530909.0, 0.029, 446.494469),  # 530909 × 0.029²
    ("hip", "extensor", 1017000.0, 0.0495, 2491.90425),  # 1017000 × 0.0495²
    ("hip", "flexor", 776699.0, 0.0205, 326.40775475),  # 776699 × 0.0205²
]


@pytest.mark.parametrize("joint, side, k, d, expected", TABLE_A5, ids=[f"{j}-{s}" for j, s, *_ in TABLE_A5])
def test_rotational_stiffness_is_k_d_squared(joint, side, k, d, expected):
    """A length change d·δ per joint rotation δ stretches the linear SEC by
    d·δ and its force k·d·δ acts at arm d: rotational stiffness k·d²
    (N·m/rad), the hand-multiplied Table A5 numbers (the parameters file
    gives the same k and midpoint d)."""
    assert PARAMS.series_elastic(joint, side).linear_stiffness == k
    assert PARAMS.moment_arm(joint, side) == pytest.approx(d, rel=1e-14)
    assert rotational_stiffness(k, d) == pytest.approx(expected, rel=1e-13)


def test_rotational_stiffness_scales_with_the_square_of_the_arm():
    """Doubling the arm quadruples the stiffness; doubling k doubles it."""
    base = rotational_stiffness(382154.0, 0.0395)
    assert rotational_stiffness(382154.0, 0.079) == pytest.approx(4 * base, rel=1e-14)
    assert rotational_stiffness(764308.0, 0.0395) == pytest.approx(2 * base, rel=1e-14)


@pytest.mark.parametrize("k, d", [(0.0, 0.04), (-1.0e5, 0.04), (1.0e5, 0.0), (1.0e5, -0.02), (0.0, 0.0)])
def test_rotational_stiffness_refuses_non_positive_inputs(k, d):
    """A stiffness or a moment arm that is zero or negative is not a muscle: ValueError."""
    with pytest.raises(ValueError, match="positive"):
        rotational_stiffness(k, d)


def test_muscle_force_is_torque_over_arm():
    """F = T/d: 100 N·m at 0.04 m needs 2500 N; arrays are divided elementwise
    (0, 50, 242.2 N·m at the knee extensor's 39.5 mm: 0, 1265.82, 6131.65 N)."""
    assert muscle_force(100.0, 0.04) == pytest.approx(2500.0, rel=1e-15)
    got = muscle_force(np.array([0.0, 50.0, 242.2]), 0.0395)
    np.testing.assert_allclose(got, [0.0, 50.0 / 0.0395, 242.2 / 0.0395], rtol=1e-15)
    assert got[1] == pytest.approx(1265.8228, rel=1e-7)
    assert got[2] == pytest.approx(6131.6456, rel=1e-7)


def test_muscle_force_and_stiffness_are_consistent():
    """The SEC torque for a joint-angle stretch δ, k·d²·δ, is d times the
    linear SEC force k·(d·δ): muscle_force(k d² δ, d) = k d δ (N)."""
    k, d, delta = 530909.0, 0.029, math.radians(3.0)
    torque = rotational_stiffness(k, d) * delta
    assert muscle_force(torque, d) == pytest.approx(k * d * delta, rel=1e-14)


def test_bone_on_bone_compressive_reaction_grows():
    """Thigh vertical above the knee, axis (0, 1) pointing away from the
    joint. A compressive joint reaction pushes the thigh away from the knee:
    (0, 800) N. The knee muscles (2500 N) pull the thigh towards the knee with
    -2500·axis, so the bones must carry (0, 800 + 2500) = (0, 3300) N: the
    compressive force grows in magnitude, never shrinks."""
    got = bone_on_bone(np.array([0.0, 800.0]), np.array(2500.0), np.array([0.0, 1.0]))
    np.testing.assert_allclose(got, [0.0, 3300.0], rtol=1e-15)
    assert np.linalg.norm(got) > 800.0


def test_bone_on_bone_tilted_segment_by_hand():
    """Segment at 120° from the world x axis, axis (cos 120°, sin 120°) =
    (-0.5, 0.8660254); reaction (150, -400) N, tension 1000 N:
    bone-on-bone = (150 - 500, -400 + 866.0254) = (-350, 466.0254) N."""
    axis = np.array([math.cos(math.radians(120.0)), math.sin(math.radians(120.0))])
    got = bone_on_bone(np.array([150.0, -400.0]), np.array(1000.0), axis)
    np.testing.assert_allclose(got, [-350.0, 466.0254038], rtol=1e-9)


def test_bone_on_bone_batches_and_zero_tension():
    """Time histories: reactions (n, 2), tensions (n,), axes (n, 2), row by row
    reaction + tension·axis; zero tension leaves the reaction unchanged; a
    tensile reaction (pulling the segment towards the joint, -axis) smaller
    than the muscle tension turns into a compressive bone-on-bone force."""
    reactions = np.array([[0.0, 800.0], [10.0, -300.0], [-200.0, 50.0]])
    tensions = np.array([2500.0, 2500.0, 0.0])
    axes = np.array([[0.0, 1.0], [0.0, 1.0], [0.6, 0.8]])
    got = bone_on_bone(reactions, tensions, axes)
    expected = np.array([[0.0, 3300.0], [10.0, 2200.0], [-200.0, 50.0]])
    np.testing.assert_allclose(got, expected, rtol=1e-15)
    assert got.shape == (3, 2)
    assert reactions[1] @ axes[1] < 0.0 < got[1] @ axes[1]  # tensile reaction -> compressive bone force
