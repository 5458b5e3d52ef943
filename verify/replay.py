"""The simulator's plant driven open loop with an optimum's command: :func:`simulator_replay`."""

from __future__ import annotations

import math

import numpy as np

from sptoc.verify.optimum import Optimum


def simulator_replay(opt: Optimum, scenario) -> float:
    """The largest deviation of the simulator's plant (``sptoc.runsetup.build``'s ServoPlant,
    its generated ``servo_rate``/``servo_lag`` and its RK4, ``sptoc.sampling.rk4``) driven open
    loop with the optimum's command from the optimum's states at its nodes, over the counted
    phases, each state over its largest magnitude (the heading as psi_e).

    The command is held over each interval of the optimum's grid, as the simulator holds it
    over a sample: the rudder model's ``replay_command`` (the command itself where the optimum
    holds it; on a ramp of a rate-limited lag the bound +-delta_max of its side, approached by
    the simulator's saturated servo at exactly R). Each interval takes enough RK4 steps to
    resolve the lag (``HeadingModel.lag_step``).

    Raises
    ------
    InputError
        The optimum's rudder has no servo lag (checked before any work).
    """
    from sptoc.ops import FLOAT
    from sptoc.runsetup import build
    from sptoc.sampling import rk4

    model, traj = opt.model, opt.refined
    model.steering.check_replay()
    su = build(scenario.with_(sweep=()))
    plant = su.plant
    counted = np.array([traj.phases[p].counted for p in traj.phase_of])
    end = int(np.flatnonzero(counted)[-1]) + 1
    commanded = model.commanded(traj.phases, traj.phase_of)
    x = list(plant.initial_state(su.psi0, su.r0))
    names = plant.state_names
    worst = 0.0
    scale = np.maximum(np.max(np.abs(traj.x), axis=1), 1e-9)
    for k in range(end):
        command = model.steering.replay_command(model, float(traj.u[k]), bool(commanded[k]))
        held = plant.hold_at(FLOAT, x, command, 0.0)
        steps = max(1, math.ceil(traj.h[k] / model.lag_step))
        for _ in range(steps):
            x = list(rk4(FLOAT, plant.f, x, held, traj.h[k] / steps))
        for i, name in enumerate(model.state_names):
            if i == model.heading:
                got = model.psi_e(traj.x[:, k + 1])
                sim = (su.psi0 + su.step) - x[plant.HEADING]
            else:
                got, sim = traj.x[i, k + 1], x[names.index(name)]
            worst = max(worst, abs(sim - got) / scale[i])
    return worst
