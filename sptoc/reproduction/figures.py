"""The figure plan: which of the paper's figures the reproduction draws, from which runs.

:data:`PLAN` is data (frozen records, in the paper's order), read by :func:`draw`; the drawing
itself is :mod:`sptoc.reproduction.drawing`. A figure of runs names the paper's case (a named
scenario) whose runs it shows and how each run is named in the legend (from its
:class:`~sptoc.reproduction.records.RunKey`); its title is a template filled from the case's
scenario (``{sc.volt:g}``), so a caption's voltage is the run's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from sptoc.paper import paper
from sptoc.plants import nominal_nomoto
from sptoc.readings import Readings
from sptoc.reproduction import drawing as D
from sptoc.reproduction.records import DrawnFigure, Optima, RunKey
from sptoc.scenarios import SCENARIOS
from sptoc.units import deg
from sptoc.vehicle import Vehicle


@dataclass(frozen=True)
class Inputs:
    """What the figures are drawn from."""

    runs: dict  # RunKey -> Result, the paper's runs
    optima: Optima | None
    vehicle: Vehicle
    readings: Readings

    def case(self, scenario: str, legend: Callable[[RunKey], str]) -> dict:
        """The runs of one case, in run order, named by ``legend``.

        Parameters
        ----------
        scenario : str
            The case (the run keys' ``scenario``).
        legend : callable
            RunKey -> the run's name in the legend.

        Returns
        -------
        dict of str to Result
            Name -> run.
        """
        return {legend(k): r for k, r in self.runs.items() if k.scenario == scenario}

    def nomoto(self) -> tuple[float, float]:
        """K0, T0 of (38).

        Returns
        -------
        tuple of (float, float)
            K0 (1/s) and T0 (s) of the vehicle at u0.
        """
        return nominal_nomoto(self.vehicle)


# --- how a run is named in a legend -----------------------------------------------------------


def by_controller(k: RunKey) -> str:
    """A run's name in a legend: the controller.

    Parameters
    ----------
    k : RunKey
        The run's key.

    Returns
    -------
    str
        The name.
    """
    return k.controller


def by_volt(k: RunKey) -> str:
    """A run's name in a legend: the voltage, e.g. ``3 V``.

    Parameters
    ----------
    k : RunKey
        The run's key.

    Returns
    -------
    str
        The name.
    """
    return f"{k.volt:g} V"


def by_label(k: RunKey) -> str:
    """A run's name in a legend: the run's label.

    Parameters
    ----------
    k : RunKey
        The run's key.

    Returns
    -------
    str
        The name.
    """
    return k.label


def by_perturbation(k: RunKey) -> str:
    """A run's name in a legend: ``nominal``, or the b~ and T~ scales.

    Parameters
    ----------
    k : RunKey
        The run's key.

    Returns
    -------
    str
        The name.
    """
    return "nominal" if k.nominal else f"{k.b_scale:g} $b_0$, {k.T_scale:g} $T_0$"


# --- the figures ------------------------------------------------------------------------------


def _toc(inp: Inputs):
    (toc,) = inp.case("toc-nomoto", by_controller).values()
    return toc


def switching_curve(inp: Inputs):
    """Fig. 4 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    K0, T0 = inp.nomoto()
    toc = _toc(inp)
    m = toc.t >= toc.scenario.t_step
    traj = {"TOC run": (toc.psi_d[m] - toc.psi[m], toc.r[m])}
    return D.fig04_switching_curve(K0, T0, inp.vehicle.delta_max, traj)


def rtoc_regions(inp: Inputs):
    """Fig. 7 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    K0, T0 = inp.nomoto()
    scale = deg(1.0) if inp.readings.controller_units == "deg" else 1.0
    return D.fig07_rtoc_regions(K0 / T0, T0, inp.vehicle.delta_max, paper().table7.gamma, scale)


def phase_loci(inp: Inputs):
    """Fig. 8 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    return D.fig08_phase_loci(inp.case("sptoc-3v", by_controller))


def memberships(inp: Inputs):
    """Figs. 9-10 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    fz = paper().fuzzy
    return D.fig09_10_memberships(fz.psi_peaks, fz.r_peaks, inp.readings.outer_mf == "shoulder")


def toc_nomoto(inp: Inputs):
    """Fig. 11 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    K0, T0 = inp.nomoto()
    optimum = None if inp.optima is None else inp.optima.nomoto.trajectory
    return D.fig11_toc(_toc(inp), optimum, K0, T0, inp.vehicle.delta_max)


def mcadrc_perturbed(inp: Inputs):
    """Fig. 12 from the inputs.

    Parameters
    ----------
    inp : Inputs
        The runs, optima, vehicle and readings.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    return D.fig12_mcadrc_perturbed(inp.case("mcadrc-perturbed", by_perturbation))


@dataclass(frozen=True)
class Drawn:
    """A figure drawn by a function of the inputs."""

    stem: str
    draw: Callable[[Inputs], object]


@dataclass(frozen=True)
class HeadingRudder:
    """Figs. 13-17: heading and rudder of a case's runs (optionally yaw rate, fuzzy weights)."""

    stem: str
    title: str  # template, filled with the case's scenario as ``sc``
    case: str
    legend: Callable[[RunKey], str]
    weights: bool = False
    rate: bool = False

    def draw(self, inp: Inputs):
        """The figure of this case from the inputs.

        Parameters
        ----------
        inp : Inputs
            The runs, optima, vehicle and readings.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        title = self.title.format(sc=SCENARIOS[self.case])
        runs = inp.case(self.case, self.legend)
        return D.fig_heading_rudder(runs, title, weights=self.weights, rate=self.rate)


PLAN = (
    Drawn("fig04_switching_curve", switching_curve),
    Drawn("fig07_rtoc_regions", rtoc_regions),
    Drawn("fig08_phase_loci", phase_loci),
    Drawn("fig09_10_memberships", memberships),
    Drawn("fig11_toc_nomoto", toc_nomoto),
    Drawn("fig12_mcadrc_perturbed", mcadrc_perturbed),
    HeadingRudder(
        "fig13_mcadrc_selftuning",
        "Fig. 13  Self-tuning MC-ADRC ({sc.step_deg:g} deg step)",
        "mcadrc-selftuning",
        by_volt,
    ),
    HeadingRudder(
        "fig14_sptoc_3v",
        "Fig. 14  SPTOC and MC-ADRC ({sc.volt:g} V)",
        "sptoc-3v",
        by_controller,
        weights=True,
        rate=True,
    ),
    HeadingRudder(
        "fig15_sptoc_perturbed",
        "Fig. 15  SPTOC with parameter perturbation ({sc.volt:g} V)",
        "sptoc-perturbed",
        by_label,
    ),
    HeadingRudder(
        "fig16_sptoc_1v",
        "Fig. 16  SPTOC and MC-ADRC ({sc.volt:g} V)",
        "sptoc-1v",
        by_controller,
        weights=True,
    ),
    HeadingRudder(
        "fig17_sptoc_5v",
        "Fig. 17  SPTOC and MC-ADRC ({sc.volt:g} V)",
        "sptoc-5v",
        by_controller,
        weights=True,
    ),
)


def draw(inputs: Inputs, out_dir: Path, plan=PLAN) -> list[DrawnFigure]:
    """Draw and save every figure of ``plan`` (PNG + SVG) into ``out_dir``.

    Parameters
    ----------
    inputs : Inputs
        The runs, optima, vehicle and readings the figures show.
    out_dir : Path
        The folder.
    plan : sequence
        The figures (default :data:`PLAN`, every figure of the paper that shows data).

    Returns
    -------
    list of DrawnFigure
        Each figure's stem, files and panel description, in the plan's order.
    """
    out = []
    for spec in plan:
        with D.styled():
            fig = spec.draw(inputs)
            files = D.save(fig, Path(out_dir), spec.stem)
        out.append(DrawnFigure(spec.stem, files, D.describe(fig)))
    return out
