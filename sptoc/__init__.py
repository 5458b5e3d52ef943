"""sptoc: the SPTOC heading-control paper, derived, simulated and verified.

Layers (see README.md and docs/architecture.md):

- ``derivations/`` (SymPy) re-derives every equation of Sections II-III and writes the
  generated, ops-generic laws in :mod:`sptoc.laws`.
- ``sptoc`` (NumPy/SciPy) holds the vehicle data, plants, controllers, simulator and metrics.
- ``verify/`` (CasADi) solves the true minimum-time problem and certifies it.
- ``sptoc.reproduction`` regenerates Section IV (runs, optima, the register's re-runs, the
  report, the README block and the figures) on top of them.

Internally every angle is in radians and every speed in m/s; the CLI and the reports speak
degrees and knots, converted in :mod:`sptoc.units` only.
"""

__version__ = "0.1.0"

#: The public API: name -> (module, attribute), imported on first use (``import sptoc`` stays
#: cheap: docs/api.md). Whatever is not named here is internal.
_API = {
    # the controller protocol and the backends the laws run on
    "Controller": ("sptoc.controllers", "Controller"),
    "Design": ("sptoc.controllers", "Design"),
    "ops": ("sptoc.ops", None),
    "check_controller": ("sptoc.protocol", "check"),
    # runs
    "Scenario": ("sptoc.scenarios", "Scenario"),
    "SCENARIOS": ("sptoc.scenarios", "SCENARIOS"),
    "get_scenario": ("sptoc.scenarios", "get_scenario"),
    "load_vehicle": ("sptoc.vehicle", "load_vehicle"),
    "simulate": ("sptoc.simulation", "simulate"),
    "simulate_runs": ("sptoc.simulation", "simulate_runs"),
    # the true optimum and the studies
    "model_from_scenario": ("sptoc.verify.scenario", "model_from_scenario"),
    "solve_optimum": ("sptoc.verify.optimum", "solve_optimum"),
    "gap_map": ("sptoc.verify.gapmap", "gap_map"),
    "gap_map_figures": ("sptoc.reproduction.mapfigure", "write"),
    "SweepSpec": ("sptoc.sweep", "SweepSpec"),
    "spec_from_toml": ("sptoc.sweep", "spec_from_toml"),
    "run_sweep": ("sptoc.sweep", "run_sweep"),
    "open_executor": ("sptoc.executor", "open_executor"),
}

__all__ = ["__version__", *_API]


def __getattr__(name: str):
    """A public name of :data:`_API`, imported on first use (AttributeError for any other)."""
    import importlib

    try:
        module, attr = _API[name]
    except KeyError:
        raise AttributeError(f"module 'sptoc' has no attribute {name!r}") from None
    value = importlib.import_module(module)
    value = value if attr is None else getattr(value, attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_API})
