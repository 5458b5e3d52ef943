"""Verification: the true minimum-time heading change by CasADi/IPOPT, its Pontryagin
certificate, and the optimality gap of the paper's controllers.

- :mod:`sptoc.verify.model`: a plant posed for the OCP (CasADi dynamics from the generated laws or
  from the very ``Plant.rhs`` the controllers are simulated on), with the ideal rudder as the
  control or a rate-limited rudder as a state (its rate the control).
- :mod:`sptoc.verify.phases`: the transcription (a chain of phases, multiple shooting, RK4) and its
  IPOPT solve.
- :mod:`sptoc.verify.ocp`: the direct method on a uniform grid, free final time, both metrics.
- :mod:`sptoc.verify.multiphase`: the bang-bang refinement with the switch times as unknowns.
- :mod:`sptoc.verify.adjusting`: the closed-form cross-checks on the Nomoto plant (with a
  rate-limited rudder, the closed-form-in-arcs shooting of its trapezoid).
- :mod:`sptoc.verify.certificate`: costates, switching function, Hamiltonian, switches.
- :mod:`sptoc.verify.optimum`: the one call that does all of it, and the convergence study in N.
- :mod:`sptoc.verify.gap`: each controller's time over the optimum of the same metric;
  :mod:`sptoc.verify.suite`: what ``sptoc verify`` runs; :mod:`sptoc.verify.plots`: the optimum
  beside the controllers.
- :mod:`sptoc.verify.montecarlo`: the Monte-Carlo robustness study, each run's time over the
  certified optimum of its heading change (``sptoc sweep --spec montecarlo --report``).

Imports ``sptoc`` (plants, laws, simulation); never imported by ``sptoc`` at module level.
"""
