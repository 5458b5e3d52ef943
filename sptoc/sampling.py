"""One sample of the sampled-data closed loop, written once for both simulation paths.

The reference loop (:func:`sptoc.reference.run_reference`) calls these functions on floats
(:data:`sptoc.ops.FLOAT`); the compiled path (:mod:`sptoc.fastpath`) calls the very same
functions on CasADi SX symbols and rolls the result out (compiled C, or the VM's ``mapaccum``).
Nothing here branches in Python on a signal value (``ops.if_else`` does), so both paths have one
semantics.

At sample k (t_k = k Ts):

- :func:`schedule`: the setpoint psi_d = psi0 before the step sample k_step, psi_target from it;
  psi_s0 (35) latched as the measured heading at k_step; the disturbance dist_r from k_dist on;
- :func:`measure`: what the sensors read (heading, surge, yaw rate; :mod:`sptoc.sensors`): the
  plant's state itself, or with the sample's noise added, the heading quantised, and delayed
  through a buffer of the last ``delay`` readings;
- :func:`sample`: the controller's step on the measurements, the saturation of its command to
  +-delta_max (generated ``scaling.sat``), then ``substeps`` classical RK4 steps of the plant
  over [t_k, t_k+1) with the command and the disturbance held (``plant.hold_at`` forms the
  plant's inputs once per sample, ``plant.f`` is evaluated by :func:`sptoc.integrator.rk4`).
  A plant with a rudder servo (:class:`sptoc.actuator.ServoPlant`) moves its rudder state
  towards the command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from sptoc.integrator import rk4
from sptoc.laws import scaling
from sptoc.laws.rudder_rate import quantise

if TYPE_CHECKING:
    from sptoc.runsetup import Setup


def schedule(ops, k, k_step, k_dist, psi0, psi_target, psi_meas, psi_s0_prev, dist_on):
    """(psi_d, psi_s0, dist) at sample ``k``: the setpoint, its latched start heading (35), the
    disturbance. ``k_dist`` beyond the run means no disturbance."""
    psi_d = ops.if_else(k >= k_step, psi_target, psi0)
    psi_s0 = ops.if_else(k == k_step, psi_meas, psi_s0_prev)
    dist = ops.if_else(k >= k_dist, dist_on, 0.0)
    return psi_d, psi_s0, dist


def measure(ops, plant, x, noise, resolution, buffer):
    """``((psi_m, u_m, r_m), buffer_next)``: the measurements the controller sees at t_k.

    ``noise`` (heading, yaw rate) of this sample or None (exact), ``resolution`` the heading's
    quantum or None (exact), ``buffer`` the readings of the last ``delay`` samples, oldest
    first, three numbers each (empty: no delay).
    """
    psi, u, r = x[plant.HEADING], plant.surge(x), x[plant.RATE]
    if noise is not None:
        psi, r = psi + noise[0], r + noise[1]
    if resolution is not None:
        psi = quantise(ops, psi, resolution)
    if not buffer:
        return (psi, u, r), buffer
    return tuple(buffer[:3]), (*buffer[3:], psi, u, r)


def sample(ops, plant, controller, x, cs, meas, t, psi_d, psi_s0, dist, h, substeps):
    """One sample: ``(x_next, cs_next, delta, signals)``.

    ``x`` the plant state at t_k, ``cs`` the controller's state, ``meas`` the measurements of
    :func:`measure`, ``h`` = Ts / substeps. ``delta`` is the rudder angle over [t_k, t_k+1)
    (the clipped command; with a servo, the rudder state at t_k) and ``signals`` the
    controller's signals at t_k.
    """
    psi_m, u_m, r_m = meas
    cs, d, sig = controller.step(ops, cs, t, psi_m, u_m, psi_d, psi_s0, r_m)
    d = scaling.sat(ops, d, plant.delta_max)
    held, f = plant.hold_at(ops, x, d, dist), plant.f
    rudder = plant.rudder_angle(x, d)
    for _ in range(substeps):
        x = rk4(ops, f, x, held, h)
    return x, cs, rudder, sig


def delay_buffer(su: Setup, x0) -> tuple:
    """The sensors' delay buffer at the start of a run (for both paths): the exact reading of
    the initial state ``x0``, ``delay`` times (empty without a delay)."""
    first = (x0[su.plant.HEADING], su.plant.surge(x0), x0[su.plant.RATE])
    return tuple(float(v) for v in first) * su.sensors.delay
