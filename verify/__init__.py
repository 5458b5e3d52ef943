"""Verification: the true minimum-time heading change by CasADi/IPOPT, its Pontryagin
certificate, and the optimality gap of the paper's controllers.

- :mod:`verify.model`: a plant posed for the OCP (CasADi dynamics from the generated laws or
  from the very ``Plant.rhs`` the controllers are simulated on).
- :mod:`verify.phases`: the transcription (a chain of phases, multiple shooting, RK4) and its
  IPOPT solve.
- :mod:`verify.ocp`: the direct method on a uniform grid, free final time, both metrics.
- :mod:`verify.multiphase`: the bang-bang refinement with the switch times as unknowns.
- :mod:`verify.adjusting`: the closed-form cross-checks on the Nomoto plant.
- :mod:`verify.certificate`: costates, switching function, Hamiltonian, switches.
- :mod:`verify.optimum`: the one call that does all of it, and the convergence study in N.
- :mod:`verify.gap`: each controller's time over the optimum of the same metric;
  :mod:`verify.suite`: what ``sptoc verify`` runs; :mod:`verify.plots`: the optimum beside the
  controllers.

Imports ``sptoc`` (plants, laws, simulation); never imported by ``sptoc`` at module level.
"""
