"""Event detection over an accepted step and root location on the dense output.

Roots are found with the Illinois variant of regula falsi (superlinear,
bracketing, never leaves the step), to an absolute time tolerance that
defaults to 1e-12 s.
"""

from __future__ import annotations

from handspring.engine.forward import forward_kinematics, rhs_outlined
from handspring.engine.jit import kernel
from handspring.engine.modes import event_values
from handspring.integrate.steppers import dense_eval


@kernel
def event_at(method, model, data, t, y_old, y_end, K, h, theta, mode, e, ytmp, ftmp, g):
    """g_e at t + θh on the dense output of the step. A contact event (e < n_contact: the
    signed gap) needs the kinematic stages only; a friction event one RHS evaluation."""
    dense_eval(method, y_old, y_end, K, h, theta, ytmp)
    if e < model.n_contact:
        forward_kinematics(model, data, t + theta * h, ytmp)
    else:
        rhs_outlined(model, data, t + theta * h, ytmp, mode, ftmp)
    event_values(model, data, mode, g)
    return g[e]


@kernel
def locate_root(method, model, data, t, y_old, y_end, K, h, mode, e, g_a, g_b, t_tol, ytmp, ftmp, g, counters):
    """θ in (0, 1] where event e crosses zero, given g(0) = g_a > 0 >= g(1) = g_b."""
    a = 0.0
    b = 1.0
    fa = g_a
    fb = g_b
    if fb == 0.0:
        return 1.0
    side = 0
    tol = t_tol / h
    for _ in range(200):
        if b - a <= tol:
            break
        c = (a * fb - b * fa) / (fb - fa)
        if not (a < c < b):
            c = 0.5 * (a + b)
        fc = event_at(method, model, data, t, y_old, y_end, K, h, c, mode, e, ytmp, ftmp, g)
        if e >= model.n_contact:
            counters[2] += 1  # a right-hand side (a contact event's kinematics are not counted)
        counters[3] += 1
        if fc > 0.0:
            a = c
            fa = fc
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            b = c
            fb = fc
            if side == -1:
                fa *= 0.5
            side = -1
            if fc == 0.0:
                break
    return b
