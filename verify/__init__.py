"""Verification: the true minimum-time heading change by CasADi/IPOPT, its Pontryagin
certificate, the optimality gap of the paper's controllers and the studies built on them.

The optimum of one heading change:

- :mod:`sptoc.verify.model`: :class:`~sptoc.verify.model.HeadingModel`, a plant posed for the
  OCP (CasADi dynamics from the generated laws or from the very ``Plant.rhs`` the controllers
  are simulated on) and its builders; :mod:`sptoc.verify.ops`: the CasADi ops it evaluates
  plants with (the rudder clip removed, |.| smoothed).
- :mod:`sptoc.verify.rudders`: the rudder models, one object each (ideal, rate-limited, the
  simulator's servo lag with or without its rate limit), asked by everything below for what
  differs between rudders.
- :mod:`sptoc.verify.scenario`: a scenario's heading change as a model (the plant its
  simulation builds, its rudder rate limit and servo lag).
- :mod:`sptoc.verify.phases`: the transcription (a chain of phases, multiple shooting, RK4) and
  its IPOPT solve.
- :mod:`sptoc.verify.guesses`: the initial guesses (bang-bang, and its ramped trapezoid).
- :mod:`sptoc.verify.ocp`: the direct method on a uniform grid, free final time, three metrics.
- :mod:`sptoc.verify.multiphase`: the bang-bang refinement with the switch times as unknowns.
- :mod:`sptoc.verify.certificate`: costates, switching function, Hamiltonian, switches.
- :mod:`sptoc.verify.adjusting`: the closed-form cross-checks on the Nomoto plant.
- :mod:`sptoc.verify.optimum`: :func:`~sptoc.verify.optimum.solve_optimum`, all of it in one
  call; :mod:`sptoc.verify.studies`: its convergence in N, in the rudder rate and in the lag;
  :mod:`sptoc.verify.replay`: the simulator's plant driven open loop with an optimum's command.

On them:

- :mod:`sptoc.verify.gap`: each controller's time over the optimum of the same metric;
  :mod:`sptoc.verify.suite`: what ``sptoc verify`` runs; :mod:`sptoc.verify.plots`: the optimum
  beside the controllers.
- :mod:`sptoc.verify.gapmap`: the certified gap map over voltages and steps (``sptoc verify
  --map``).
- :mod:`sptoc.verify.montecarlo`: the Monte-Carlo robustness study, each run's time over the
  certified optimum of its heading change (``sptoc sweep --spec montecarlo --report``).
- :mod:`sptoc.verify.nmpc`: the minimum-time NMPC peer (the adjusting-time OCP re-solved
  online, a registered controller).
- :mod:`sptoc.verify.design`: ``sptoc design``, one vehicle from its coefficients to its
  controllers' gap to the optimum.

Imports ``sptoc`` (plants, laws, simulation); never imported by ``sptoc`` at module level.
"""
