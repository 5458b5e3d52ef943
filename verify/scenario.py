"""A scenario's heading change posed for the OCP: :func:`model_from_scenario`."""

from __future__ import annotations

import numpy as np

from sptoc.units import deg, rad
from sptoc.verify.model import HeadingModel, lagged, nomoto_model, plant_model, rate_limited


def model_from_scenario(scenario) -> HeadingModel:
    """The OCP of a scenario's heading change, on the very plant its simulation builds; with
    the scenario's rudder rate limit (``rudder_rate_max_deg_s``) the rudder is a state
    (:func:`sptoc.verify.model.rate_limited`), with its servo lag (``servo_lag_s``) the rudder
    follows the command (:func:`sptoc.verify.model.lagged`, rate-limited or not). The servo is
    checked as the simulator checks it (``sptoc.actuator.check_servo``: InputError on a lag
    beyond 10 T or shorter than the integration step).

    Parameters
    ----------
    scenario : Scenario
        The run whose heading change is optimised (plant, vehicle, voltage, step, rudder).

    Returns
    -------
    HeadingModel
        The OCP's model for :func:`sptoc.verify.optimum.solve_optimum`.

    Raises
    ------
    InputError
        A scenario or a servo the simulation refuses.
    """
    sc = scenario.check()
    rate = sc.rudder_rate_max_deg_s
    lag = sc.servo_lag_s
    model = _ideal_rudder_model(scenario)
    if lag > 0.0:
        return lagged(model, lag, None if rate is None else rad(rate))
    return model if rate is None else rate_limited(model, rad(rate))


def _ideal_rudder_model(scenario) -> HeadingModel:
    from sptoc.actuator import check_servo
    from sptoc.runsetup import build

    su = build(scenario.with_(sweep=(), rudder_rate_max_deg_s=None, servo_lag_s=0.0))
    sc = scenario.check()
    rate = sc.rudder_rate_max_deg_s
    # the servo the simulator would accept (InputError otherwise: a lag beyond 10 T, or
    # shorter than the integration step)
    check_servo(su.plant, None if rate is None else rad(rate), sc.servo_lag_s, sc.ts / sc.substeps)
    plant = su.plant
    common = {
        "volt": float(scenario.volt),
        "speed_m_s": float(plant.speed),
        "delta_max_deg": deg(plant.delta_max),
        "readings": scenario.to_dict()["readings"],
    }
    if scenario.plant == "nomoto":
        return nomoto_model(
            plant.K,
            plant.T,
            plant.delta_max,
            su.step,
            r0=su.r0,
            params={"K": plant.K, "T": plant.T, **common},
        )
    x0 = np.asarray(plant.initial_state(su.psi0, su.r0), dtype=float)
    params = {
        "u0_m_s": float(plant.speed),
        "tau_u_N": float(plant.tau_u),
        "K_guess": plant.K,
        "T_guess": plant.T,
        **common,
    }
    return plant_model(plant, su.step, (plant.K, plant.T), params, x0=x0)
