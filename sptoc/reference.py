"""The reference simulation path: the readable per-sample loop on floats (sptoc.ops.FLOAT).

At each sample t_k = k Ts of a :class:`~sptoc.runsetup.Setup` (k = 0..n):

1. the setpoint: psi_d = psi0 before the step sample k_step, psi0 + step from it; psi_s0 (35)
   is the measured heading at the sample where psi_d changes;
2. the controller's ``step`` with the measured heading, surge speed and yaw rate (exact as in
   the paper, or through the run's sensors: noise drawn up front, quantisation, delay);
3. the plant integrated over [t_k, t_k+1) by ``substeps`` classical RK4 steps with the rudder
   command and the disturbance held (with a servo the rudder is a state of the plant).

Each sample is :func:`sptoc.sampling.measure`, :func:`sptoc.sampling.schedule` and
:func:`sptoc.sampling.sample`, the very functions the compiled path (:mod:`sptoc.fastpath`)
traces: one semantics for both paths.
"""

from __future__ import annotations

import time

import numpy as np

from sptoc import ops as O
from sptoc.results import Result
from sptoc.runsetup import Setup
from sptoc.sampling import delay_buffer, measure, sample, schedule


def run_reference(su: Setup, progress=None) -> Result:
    """Run a Setup sample by sample (see the module doc).

    The last sample's plant step is computed and dropped (the run ends at t_n).

    Parameters
    ----------
    su : Setup
        The checked run (:func:`sptoc.runsetup.build`).
    progress : callable, optional
        Called with the fraction done (0..1).

    Returns
    -------
    Result
        The run at t_k = k Ts, k = 0..n, with ``path="reference"``.
    """
    start = time.perf_counter()
    F = O.FLOAT
    plant, ctrl = su.plant, su.controller
    H, R, surge = plant.HEADING, plant.RATE, plant.surge
    n, ts, h, subs = su.n, su.ts, su.ts / su.substeps, su.substeps
    k_step, k_dist = su.k_step, (su.n + 1 if su.k_dist is None else su.k_dist)
    psi0, psi_target, dist_on = su.psi0, su.psi_target, su.dist_r
    x = plant.initial_state(su.psi0, su.r0)
    cs = ctrl.initial_state(su.psi0)
    psi_s0 = su.psi0
    noise = su.noise()
    noise = None if noise is None else noise.tolist()  # floats, as the loop's state
    resolution = su.sensors.quantisation if su.sensors.quantisation > 0.0 else None
    buffer = delay_buffer(su, x)
    X, D, PD, S = [], [], [], []
    every = max(1, n // 100)
    for k in range(n + 1):
        meas, buffer = measure(F, plant, x, None if noise is None else noise[k], resolution, buffer)
        psi_d, psi_s0, dist = schedule(
            F, k, k_step, k_dist, psi0, psi_target, meas[0], psi_s0, dist_on
        )
        X.append(x)
        x, cs, d, sig = sample(F, plant, ctrl, x, cs, meas, k * ts, psi_d, psi_s0, dist, h, subs)
        D.append(d)
        PD.append(psi_d)
        S.append(sig)
        if progress is not None and k % every == 0:
            progress(k / n)
    Xa = np.asarray(X, dtype=float)
    Sa = np.asarray(S, dtype=float).reshape(len(S), len(ctrl.signal_names))
    rows = {
        "psi": Xa[:, H],
        "r": Xa[:, R],
        "delta": np.asarray(D),
        "u": np.asarray([surge(xk) for xk in X], dtype=float),
        "psi_d": np.asarray(PD),
    }
    signals = {name: Sa[:, i] for i, name in enumerate(ctrl.signal_names)}
    return Result.from_setup(su, rows, signals, "reference", time.perf_counter() - start)
