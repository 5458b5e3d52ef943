"""``sptoc reproduce``: Section IV of the paper regenerated beside the paper's numbers.

One call runs every simulation the paper's figures and tables need (:mod:`.runs`), the optimum
of each Table 8 case (:mod:`.optima`, on ``sptoc.verify``), Table 8 under every alternative of
the assumptions register (:mod:`.variants`), a real rudder beyond the paper (:mod:`.rudder`:
the degradation table over rudder rate limits and sensor noise, the claims under noise; beside
it, under its own key ``real_rudder_lag``, the optimum with the servo lag), the gap map and the
section beyond the paper (:mod:`.gapmap`, :mod:`.beyond`, :mod:`.montecarlo`), and writes the
figures, ``report.md`` and ``results.json``. Every number in the report comes from this run:
nothing is pasted. The paper's own numbers (``sptoc/paper.toml``) are shown beside, never used
to tune.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

from sptoc import readings as RD
from sptoc.reproduction import beyond, figures, markdown, rudder
from sptoc.reproduction.claims import claims
from sptoc.reproduction.collect import collect
from sptoc.reproduction.records import Report
from sptoc.reproduction.runs import paper_runs, run_many, table8_runs
from sptoc.reproduction.variants import reading_alternatives, vehicle_alternatives


class Progress:
    """One line per finished piece of work on stderr: '[ 3/40  12.1 s] what'."""

    def __init__(self, total: int, stream=sys.stderr, quiet=False):
        self.total, self.done, self.stream, self.quiet = total, 0, stream, quiet
        self.t0 = time.perf_counter()

    def __call__(self, what: str):
        self.done += 1
        if not self.quiet:
            print(
                f"[{self.done:3d}/{self.total}  {time.perf_counter() - self.t0:6.1f} s] {what}",
                file=self.stream,
                flush=True,
            )


def reproduce(
    out_dir: Path,
    optimum: bool = True,
    jobs: int = 1,
    path: str = "fast",
    quiet: bool = False,
    sensitivity: bool = True,
    real_rudder: bool = True,
    gap_map: Path | None = None,
    beyond_paper: bool = True,
    montecarlo: Path | None = None,
) -> Report:
    """Run everything and write the figures, report.md and results.json into ``out_dir``;
    ``optimum``: solve the optimal-control problems (``sptoc.verify``), ``sensitivity``: re-run
    Table 8 under every alternative of the register, ``real_rudder``: the section on a real
    rudder (:mod:`.rudder`); ``gap_map``: the folder of a full gap map (``sptoc verify --map``)
    to show instead of the coarse one solved with the optima; ``beyond_paper``: the section
    beyond the paper on that map (:mod:`.beyond`: SYTOC beside SPTOC on the targets, the
    model-error corners, the NMPC peer) and the Monte-Carlo study (:mod:`.montecarlo`: the
    full study in the folder ``montecarlo``, or a reduced one solved in the run).

    Parameters
    ----------
    out_dir : Path
        The folder the figures, ``report.md`` and ``results.json`` are written into.
    optimum : bool
        Solve the optimal-control problems.
    jobs : int
        Worker processes for the simulations and the optima.
    path : str
        Simulation path (``"fast"`` or ``"reference"``).
    quiet : bool
        No progress lines on stderr.
    sensitivity : bool
        Re-run Table 8 under every alternative of the register.
    real_rudder : bool
        The section on a real rudder (and, with ``optimum``, its lagged optimum).
    gap_map : Path, optional
        A folder with ``map.json`` (``sptoc verify --map --out``) shown instead of the coarse
        map.
    beyond_paper : bool
        The section beyond the paper and the Monte-Carlo study.
    montecarlo : Path, optional
        A folder with ``montecarlo.json`` (``sptoc sweep --spec montecarlo --report --out``)
        shown instead of the reduced study.

    Returns
    -------
    Report
        Every number of the run; ``results.json`` is :func:`~.records.to_json` of it.

    Raises
    ------
    SolverFailed
        An optimum that does not converge (never a number in its place).
    """
    from sptoc.derivations import build
    from sptoc.nomoto import nomoto_params
    from sptoc.vehicle import load_vehicle

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    vehicle = load_vehicle("wl3")
    runs = paper_runs()
    alt_readings = reading_alternatives() if sensitivity else []
    alt_vehicles = vehicle_alternatives(vehicle) if sensitivity else []
    n_optima = 8 if optimum else 0
    n_sens = 6 * (len(alt_readings) + len(alt_vehicles))
    n_rudder = rudder.work(optimum) + (1 if optimum else 0) if real_rudder else 0
    with_map = optimum or gap_map is not None
    beyond_paper = beyond_paper and with_map
    n_beyond = beyond.work() + 1 if beyond_paper else 0
    prog = Progress(len(runs) + n_sens + n_optima + n_rudder + 2 + with_map + n_beyond, quiet=quiet)

    results = run_many(runs, jobs, path, prog)
    opt = None
    if optimum:
        from sptoc.reproduction.optima import optima

        opt = optima(prog, jobs=jobs)

    sens_runs = {}
    for a in alt_readings:
        sens_runs |= table8_runs(a.readings, window_only=True, alternative=a.alternative)
    for a in alt_vehicles:
        sens_runs |= table8_runs(vehicle=a.vehicle, window_only=True, alternative=a.key)
    sens = run_many(sens_runs, jobs, path, prog)

    inputs = figures.Inputs(results, opt, vehicle, RD.PAPER)
    drawn = figures.draw(inputs, out_dir)
    prog("figures")
    real = rudder.real_rudder(out_dir, prog, jobs, path, optimum) if real_rudder else None
    lagged = None
    if real_rudder and optimum:
        lagged = rudder.lag_optimum(real)
        prog("optimum wl3 3 V adjusting, rudder 30 deg/s lagged 0.05 s")
    map_section = None
    if with_map:
        from sptoc.reproduction import gapmap as G

        if gap_map is None:
            m, source = G.coarse_map(jobs), "a coarse map solved in this run"
        else:
            m, source = G.read_map(gap_map), "the full map given with --map"
        map_section = G.section(m, source, out_dir)
        prog("gap map")
    past = None
    if beyond_paper:
        from sptoc.reproduction import montecarlo as MC

        study = MC.summary(out_dir, montecarlo, jobs, prog)
        past = replace(beyond.beyond_paper(m, source, prog), montecarlo=study)
    rep = collect(
        results=results,
        optima=opt,
        sensitivity=sens,
        vehicle=vehicle,
        vehicle_alternatives=alt_vehicles,
        nomoto=nomoto_params(vehicle, vehicle.u0),
        derivations=build.record(),
        claims=claims(results),
        figures=drawn,
        real_rudder=real,
        real_rudder_lag=lagged,
        gap_map=map_section,
        beyond_paper=past,
    )
    markdown.write(rep, out_dir)
    prog("report.md and results.json")
    return rep
