"""A torque generator in series with an elastic component (landing Models Two and Three).

The contractile element (CE) is massless, so the torque in the series elastic
component (SEC) equals the CE torque at every instant::

    T_sec = k·δ = a(t)·T_angle(θ_ce)·F̃(ω_ce)      (δ >= 0: an SEC only pulls)

with F(ω) = torque_velocity(ω)·differential_activation(ω) (see
:mod:`handspring.actuators.torque_generator`). The CE angle θ_ce is a state;
its rate follows by solving that equation for the CE shortening velocity
ω_ce, which needs F to decrease strictly with ω. For the published
parameters it does not: the differential-activation sigmoid makes a local
maximum F_peak at ω_peak (slightly eccentric), then a dip, then a slow rise
towards a_min·T_max. Solved as published, the CE velocity jumps between
branches and the simulation chatters (measured: 12 700 steps, 24 000
rejected, for one 100 ms landing).

**(choice)** eccentric plateau: below ω_peak the solver uses
F̃(ω) = max(F(ω), F_peak + s·(ω_peak - ω)), the published function or a line
rising from the peak with slope s, whichever is larger; F̃ = F elsewhere.
F̃ is continuous and strictly decreasing. s = 0.1 × the eccentric slope at
ω = 0 (k times the concentric slope T0·(ω_max + ω_c)/(ω_max·ω_c)). The CE
lengthening speed is clamped at ω_floor = -ω_max. Both are documented in
docs/models/landing.md. Units as the generator's: θ in degrees, ω in °/s,
torque in N·m.
"""

from __future__ import annotations

import functools

import numpy as np

from handspring.actuators.torque_generator import (
    TG_AMIN,
    TG_K,
    TG_M,
    TG_TMAX,
    TG_W1,
    TG_WC,
    TG_WMAX,
    differential_activation,
    torque_angle,
    torque_velocity,
)
from handspring.engine.jit import kernel

NO_BRANCH = -1.0e30  # ω_peak = NO_BRANCH: F decreases monotonically above ω_floor


@kernel(inline=True)
def velocity_factor(omega, p):
    """F(ω) and dF/dω (N·m and N·m per °/s) at ω (°/s)."""
    t0 = p[0]
    tc = t0 * p[TG_WC] / p[TG_WMAX]
    if omega >= 0.0:
        c = tc * (p[TG_WMAX] + p[TG_WC])
        den = p[TG_WC] + omega
        tv, dtv = c / den - tc, -c / (den * den)
    else:
        we = (p[TG_TMAX] - t0) * p[TG_WMAX] * p[TG_WC] / (p[TG_K] * t0 * (p[TG_WMAX] + p[TG_WC]))
        e = -(p[TG_TMAX] - t0) * we
        den = we - omega
        tv, dtv = e / den + p[TG_TMAX], e / (den * den)
    ex = np.exp(-(omega - p[TG_W1]) / p[TG_M])
    s = p[TG_AMIN] + (1.0 - p[TG_AMIN]) / (1.0 + ex)
    ds = (1.0 - p[TG_AMIN]) * ex / (p[TG_M] * (1.0 + ex) * (1.0 + ex))
    return tv * s, dtv * s + tv * ds


@kernel(inline=True)
def stable_velocity_factor(omega, p, omega_peak, f_peak, slope):
    """F̃(ω) and dF̃/dω (see the module docstring)."""
    f, df = velocity_factor(omega, p)
    if omega >= omega_peak:
        return f, df
    line = f_peak + slope * (omega_peak - omega)
    if line > f:
        return line, -slope
    return f, df


@kernel
def stable_torque(theta, omega, p, omega_peak, slope):
    """Maximum torque T_angle(θ)·F̃(ω) (N·m) the SEC solver works with, θ in °, ω in °/s."""
    f_peak = velocity_factor(omega_peak, p)[0] if omega_peak > NO_BRANCH else 0.0
    return torque_angle(theta, p) * stable_velocity_factor(omega, p, omega_peak, f_peak, slope)[0]


@kernel
def contractile_velocity(torque, activation, theta_ce, p, omega_peak, slope, omega_floor, guess):
    """CE shortening velocity (°/s) at which the generator (row p, activation
    a, CE angle θ_ce in degrees) delivers ``torque`` (N·m, >= 0).

    ``omega_peak`` and ``slope`` come from :func:`plateau`. ``guess`` (°/s)
    only seeds Newton's method; the answer does not depend on it.
    """
    f_peak = velocity_factor(omega_peak, p)[0] if omega_peak > NO_BRANCH else 0.0
    return contractile_velocity_at(torque, activation, theta_ce, p, omega_peak, f_peak, slope, omega_floor, guess,
                                   0.0, 0.0)[0]


@kernel
def contractile_velocity_at(torque, activation, theta_ce, p, omega_peak, f_peak, slope, omega_floor, guess,
                            guess_f, guess_df):
    """:func:`contractile_velocity` with F(ω_peak) given (the engine stores it: it is
    constant per generator, and this runs for every generator in every RHS), and
    with what the previous solve learnt: F̃ = ``guess_f`` and dF̃/dω = ``guess_df``
    at ω = ``guess`` (``guess_df`` = 0: unknown, F̃ is evaluated there).

    F̃ depends on ω alone, so the previous solve's ratio *is* F̃ at its answer,
    and the first Newton step needs no evaluation: one F̃ fewer per solve. That
    step cannot end the search (only a step from a freshly evaluated F̃ does),
    so the remembered value's small residual never accumulates from call to call.

    Returns (ω, F̃, dF̃/dω) for the next call: the ratio solved for and the last
    slope evaluated, or F̃ and its slope evaluated at ω when ω is the bracket's
    lower end (the lengthening floor, or the plateau line's exact root), or
    slope 0 (nothing known) for ω_max when there is no torque. The search is
    :func:`solve_start`, then :func:`newton_step` and an evaluation of F̃ in turn.
    """
    done, ratio, lo, hi, w, f, df, fresh = solve_start(torque, activation, theta_ce, p, omega_peak, f_peak, slope,
                                                       omega_floor, guess, guess_f, guess_df)
    step = step_old = hi - lo
    floor_checked = False
    for _ in range(SOLVE_ITERATIONS):
        if done:
            return w, f, df
        done, w, f, df, lo, hi, step, step_old, floor_checked = newton_step(
            ratio, lo, hi, w, f, df, fresh, step, step_old, floor_checked, p, omega_peak, f_peak, slope)
        if not done:
            f, df = stable_velocity_factor(w, p, omega_peak, f_peak, slope)
            fresh = True
    return (w, f, df) if done else (w, 0.0, 0.0)


@kernel
def contractile_velocity_pair(torque_e, activation_e, theta_e, p_e, peak_e, f_peak_e, slope_e, floor_e, guess_e,
                              guess_f_e, guess_df_e, torque_f, activation_f, theta_f, p_f, peak_f, f_peak_f,
                              slope_f, floor_f, guess_f, guess_f_f, guess_df_f):
    """Two independent :func:`contractile_velocity_at` solves (an actuator's extensor and
    flexor: arguments ``_e`` and ``_f`` in its order) taken step for step side by side.

    Each search is a chain of dependent divisions and exponentials, and one solve after
    the other, the second waits for the first; side by side, the processor overlaps the two
    chains (the four actuators of a Model 3 landing: 771 -> 674 ns per right-hand side).
    Each solve takes exactly the steps it takes alone, so the answers are the same to the
    bit. Returns (ω, F̃, dF̃/dω) of the first, then of the second."""
    done_e, ratio_e, lo_e, hi_e, w_e, f_e, df_e, fresh_e = solve_start(
        torque_e, activation_e, theta_e, p_e, peak_e, f_peak_e, slope_e, floor_e, guess_e, guess_f_e, guess_df_e)
    done_f, ratio_f, lo_f, hi_f, w_f, f_f, df_f, fresh_f = solve_start(
        torque_f, activation_f, theta_f, p_f, peak_f, f_peak_f, slope_f, floor_f, guess_f, guess_f_f, guess_df_f)
    step_e = step_old_e = hi_e - lo_e
    step_f = step_old_f = hi_f - lo_f
    checked_e = checked_f = False
    for _ in range(SOLVE_ITERATIONS):
        if done_e and done_f:
            break
        if not done_e:
            done_e, w_e, f_e, df_e, lo_e, hi_e, step_e, step_old_e, checked_e = newton_step(
                ratio_e, lo_e, hi_e, w_e, f_e, df_e, fresh_e, step_e, step_old_e, checked_e, p_e, peak_e, f_peak_e,
                slope_e)
        if not done_f:
            done_f, w_f, f_f, df_f, lo_f, hi_f, step_f, step_old_f, checked_f = newton_step(
                ratio_f, lo_f, hi_f, w_f, f_f, df_f, fresh_f, step_f, step_old_f, checked_f, p_f, peak_f, f_peak_f,
                slope_f)
        if not done_e:
            f_e, df_e = stable_velocity_factor(w_e, p_e, peak_e, f_peak_e, slope_e)
            fresh_e = True
        if not done_f:
            f_f, df_f = stable_velocity_factor(w_f, p_f, peak_f, f_peak_f, slope_f)
            fresh_f = True
    if not done_e:
        f_e = df_e = 0.0
    if not done_f:
        f_f = df_f = 0.0
    return w_e, f_e, df_e, w_f, f_f, df_f


NEWTON_STEP_TOL = 1e-5  # per (1 + |ω|): after a Newton step this small the error is of order its square
BISECTION_STEP_TOL = 1e-12  # per (1 + |ω|)
SOLVE_ITERATIONS = 200  # Newton or bisection steps per solve before it gives up (returns slope 0)


@kernel(inline=True)
def solve_start(torque, activation, theta_ce, p, omega_peak, f_peak, slope, omega_floor, guess, guess_f, guess_df):
    """Set up the search of :func:`contractile_velocity_at` (same arguments).

    Returns (done, ratio, lo, hi, ω, F̃, dF̃/dω, fresh): ``done`` with the answer in (ω, F̃,
    dF̃/dω) when there is no torque or no capacity; else the torque ratio to solve
    F̃(ω) = ratio for, the bracket [lo, hi] and the first iterate with F̃ and its slope
    there, remembered (``fresh`` False) or evaluated (True)."""
    w_max = p[TG_WMAX]
    if torque <= 0.0:
        return True, 0.0, 0.0, 0.0, w_max, 0.0, 0.0, False
    capacity = activation * torque_angle(theta_ce, p)
    if capacity <= 1e-300:
        return True, 0.0, 0.0, 0.0, omega_floor, 0.0, 0.0, False
    ratio = torque / capacity
    lo, hi = omega_floor, w_max
    if omega_peak > NO_BRANCH:
        if ratio <= f_peak:
            lo = omega_peak
        else:
            hi = omega_peak
            lo = max(omega_floor, omega_peak - (ratio - f_peak) / slope)
    if guess_df < 0.0 and lo <= guess <= hi:
        return False, ratio, lo, hi, guess, guess_f, guess_df, False
    w = guess if lo <= guess <= hi else 0.5 * (lo + hi)  # also replaces a NaN left by a failed trial step
    f, df = stable_velocity_factor(w, p, omega_peak, f_peak, slope)
    return False, ratio, lo, hi, w, f, df, True


@kernel(inline=True)
def newton_step(ratio, lo, hi, w, f, df, fresh, step, step_old, floor_checked, p, omega_peak, f_peak, slope):
    """One step of the search for the root of F̃(ω) = ratio in [lo, hi] from ω = w, where
    (F̃, dF̃/dω) = (f, df) (``fresh``: evaluated at w, not remembered from the previous
    solve); ``step``, ``step_old``: the last two steps; ``floor_checked``: F̃(lo) > ratio
    is known. Returns (done, ω, F̃, dF̃/dω, lo, hi, step, step_old, floor_checked): the
    answer as :func:`contractile_velocity_at` returns it when ``done``, else the next
    iterate, at which F̃ is to be evaluated.

    Numerical Recipes' ``rtsafe``: a Newton step when it stays inside the
    bracket and at least halves the step before last, else bisection. F̃ has
    kinks (ω = 0, where the slope jumps by k, and ω_peak) on which plain
    Newton can cycle. A Newton step below 1e-5·(1 + |ω|) from a fresh F̃ that
    crosses no kink ends the search: F̃ is smooth there, so the error left is
    of order (curvature / slope)·step², below 1e-9·(1 + |ω|) for the published rows.

    F̃(hi) <= ratio always (hi is ω_max or ω_peak); F̃(lo) is evaluated only
    when the iteration heads below lo: F̃ decreases strictly, so a root found
    inside the bracket proves F̃(lo) > ratio, and a floor case always
    drives the iterates down to lo (the answer is then lo)."""
    g = f - ratio
    if g == 0.0:
        return True, w, ratio, df, lo, hi, step, step_old, floor_checked
    if g > 0.0:
        lo = w
        floor_checked = True  # F̃(lo) > ratio now holds
    else:
        hi = w
    outside = ((w - hi) * df - g) * ((w - lo) * df - g) > 0.0
    bisect = df >= 0.0 or outside or abs(2.0 * g) > abs(step_old * df)
    if bisect and not floor_checked:
        f_lo, df_lo = stable_velocity_factor(lo, p, omega_peak, f_peak, slope)
        if f_lo <= ratio:
            return True, lo, f_lo, df_lo, lo, hi, step, step_old, floor_checked
        floor_checked = True
    step_old = step
    if bisect:
        step = 0.5 * (hi - lo)
        w = lo + step
    else:
        step = g / df
        w_next = w - step
        if fresh and abs(step) <= NEWTON_STEP_TOL * (1.0 + abs(w_next)) and (w_next > 0.0) == (w > 0.0) \
                and (w_next > omega_peak) == (w > omega_peak):
            return True, w_next, ratio, df, lo, hi, step, step_old, floor_checked
        w = w_next
    if abs(step) <= BISECTION_STEP_TOL * (1.0 + abs(w)):
        return True, w, ratio, df, lo, hi, step, step_old, floor_checked
    return False, w, f, df, lo, hi, step, step_old, floor_checked


def velocity_factor_array(omega, p) -> np.ndarray:
    """F(ω) over an array of ω (°/s); for tests and plots."""
    return np.array([torque_velocity(w, p) * differential_activation(w, p) for w in np.ravel(omega)])


PLATEAU_SLOPE_FRACTION = 0.1  # s as a fraction of the eccentric slope at ω = 0 (choice)


def plateau(p, omega_floor: float) -> tuple[float, float]:
    """(ω_peak, s) of generator row p: the highest ω above ω_floor where F has a
    local maximum (NO_BRANCH if F decreases monotonically on [ω_floor, ω_max]),
    located to 1e-9 °/s, and the plateau slope s (N·m per °/s).

    Computed once per distinct row (models are rebuilt often during a fit).
    """
    return _plateau(tuple(float(v) for v in p), float(omega_floor))


@functools.lru_cache(maxsize=256)
def _plateau(row: tuple, omega_floor: float) -> tuple[float, float]:
    from scipy.optimize import brentq

    p = np.asarray(row, float)
    concentric_slope = p[0] * (p[TG_WMAX] + p[TG_WC]) / (p[TG_WMAX] * p[TG_WC])
    slope = PLATEAU_SLOPE_FRACTION * p[TG_K] * concentric_slope
    grid = np.linspace(omega_floor, p[TG_WMAX], 20001)
    rising = np.array([velocity_factor(w, p)[1] for w in grid]) > 0.0
    if not rising.any():
        return NO_BRANCH, slope
    last = np.flatnonzero(rising)[-1]
    peak = brentq(lambda w: velocity_factor(w, p)[1], grid[last], grid[last + 1], xtol=1e-9)
    return float(peak), float(slope)
