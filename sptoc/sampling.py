"""One sample of the sampled-data closed loop, written once for both simulation paths.

The reference loop (:func:`sptoc.reference.run_reference`) calls these functions on floats
(:data:`sptoc.ops.FLOAT`); the compiled path (:mod:`sptoc.fastpath`) calls the very same
functions on CasADi SX symbols and rolls the result out with ``mapaccum``. Nothing here branches
in Python on a signal value (``ops.if_else`` does), so both paths have one semantics.

At sample k (t_k = k Ts):

- :func:`schedule`: the setpoint psi_d = psi0 before the step sample k_step, psi_target from it;
  psi_s0 (35) latched as the measured heading at k_step; the disturbance dist_r from k_dist on;
- :func:`sample`: the controller's step on the exact measurements (heading, surge, yaw rate),
  the optional rudder rate limit (the held rudder moves at most ``rate_step`` per sample), the
  saturation to +-delta_max (generated ``scaling.sat``), then ``substeps`` classical RK4 steps of
  the plant over [t_k, t_k+1) with the rudder and the disturbance held (``plant.hold`` forms
  the plant's inputs once per sample, ``plant.f`` is evaluated by RK4).
"""

from __future__ import annotations

from sptoc.laws import scaling


def schedule(ops, k, k_step, k_dist, psi0, psi_target, psi_meas, psi_s0_prev, dist_on):
    """(psi_d, psi_s0, dist) at sample ``k``: the setpoint, its latched start heading (35), the
    disturbance. ``k_dist`` beyond the run means no disturbance."""
    psi_d = ops.if_else(k >= k_step, psi_target, psi0)
    psi_s0 = ops.if_else(k == k_step, psi_meas, psi_s0_prev)
    dist = ops.if_else(k >= k_dist, dist_on, 0.0)
    return psi_d, psi_s0, dist


def rk4(ops, f, x, held, h):
    """One classical RK4 step of x' = f(ops, x, held) with the plant's inputs ``held``."""
    hh = 0.5 * h
    k1 = f(ops, x, held)
    k2 = f(ops, [a + hh * b for a, b in zip(x, k1, strict=True)], held)
    k3 = f(ops, [a + hh * b for a, b in zip(x, k2, strict=True)], held)
    k4 = f(ops, [a + h * b for a, b in zip(x, k3, strict=True)], held)
    h6 = h / 6.0
    return tuple(
        [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4, strict=True)
        ]
    )


def sample(ops, plant, controller, x, cs, rudder, t, psi_d, psi_s0, dist, rate_step, h, substeps):
    """One sample: ``(x_next, cs_next, delta, signals)``.

    ``x`` the plant state at t_k, ``cs`` the controller's state, ``rudder`` the rudder of the
    previous sample (the rate limit's reference), ``rate_step`` the largest rudder change per
    sample (rad; None: no limit), ``h`` = Ts / substeps. ``delta`` is the rudder applied over
    [t_k, t_k+1) and ``signals`` the controller's signals at t_k.
    """
    cs, d, sig = controller.step(
        ops, cs, t, x[plant.HEADING], plant.surge(x), psi_d, psi_s0, x[plant.RATE]
    )
    if rate_step is not None:
        d = rudder + scaling.sat(ops, d - rudder, rate_step)
    d = scaling.sat(ops, d, plant.delta_max)
    held, f = plant.hold(ops, d, dist), plant.f
    for _ in range(substeps):
        x = rk4(ops, f, x, held, h)
    return x, cs, d, sig
