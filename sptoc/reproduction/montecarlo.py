"""The Monte-Carlo study (:mod:`sptoc.verify.montecarlo`) as a folder: its JSON and its figures.

:func:`montecarlo_section` runs the study (the bundled spec ``montecarlo``, or a reduced one)
on an executor and returns a :class:`MonteCarloSection`: the typed record and the figures it
drew (:func:`draw`): the CDF of the ratio per controller (``montecarlo_cdf``) and the ratio
against the model error (``montecarlo_model_error``), PNG and SVG each. ``sptoc sweep --spec
montecarlo --report --out DIR`` writes the same, with ``DIR/montecarlo.json``.

``sptoc reproduce`` shows the study in its section beyond the paper (:func:`summary`): a
reduced one solved in the run (:data:`REDUCED_DRAWS` draws of the bundled spec, SPTOC and
SYTOC: the optima of its distinct steps are most of its minute), or the full study of
``reproduce --montecarlo DIR`` (:func:`read_study`: DIR/montecarlo.json, nothing solved again).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from sptoc.errors import InputError
from sptoc.reproduction import drawing
from sptoc.reproduction.records import MonteCarloSummary
from sptoc.verify.montecarlo import MonteCarlo, montecarlo, montecarlo_spec

#: file stems of the figures
FIGURES = ("montecarlo_cdf", "montecarlo_model_error")
#: draws per controller of the reduced study ``reproduce`` solves (the spec's seed), and its
#: controllers: the paper's and the one beyond it
REDUCED_DRAWS = 60
REDUCED_CONTROLLERS = ("sptoc", "sytoc")


@dataclass(frozen=True)
class MonteCarloSection:
    record: MonteCarlo
    figures: tuple[Path, ...]


def draw(mc: MonteCarlo, out_dir: Path) -> tuple[Path, ...]:
    """The study's figures in ``out_dir`` (PNG and SVG each).

    Parameters
    ----------
    mc : MonteCarlo
        The study.
    out_dir : Path
        The folder.

    Returns
    -------
    tuple of Path
        The files written, those of :data:`FIGURES` in order.
    """
    paths: list[Path] = []
    with drawing.styled():
        for stem, fig in zip(
            FIGURES,
            (drawing.fig_montecarlo_cdf(mc), drawing.fig_montecarlo_model_error(mc)),
            strict=True,
        ):
            paths += drawing.save(fig, Path(out_dir), stem)
    return tuple(paths)


def montecarlo_section(
    out_dir: Path,
    n: int | None = None,
    seed: int | None = None,
    controllers=None,
    executor=None,
    progress=None,
) -> MonteCarloSection:
    """The study of the bundled spec (``n`` draws, ``seed``, ``controllers``: the spec's
    unless given) on ``executor`` (default: this process), and its figures in ``out_dir``.

    Parameters
    ----------
    out_dir : Path
        The folder of the figures.
    n, seed : int, optional
        Draws and seed (the spec's when None).
    controllers : sequence of str, optional
        The controllers (the spec's when None).
    executor : optional
        An executor of :mod:`sptoc.executor`.
    progress : callable, optional
        Passed to :func:`sptoc.verify.montecarlo.montecarlo`.

    Returns
    -------
    MonteCarloSection
        The study's record and its figures' paths.
    """
    mc = montecarlo(montecarlo_spec(n, seed, controllers), executor, progress=progress)
    return MonteCarloSection(mc, draw(mc, out_dir))


def read_study(folder: Path) -> MonteCarlo:
    """The study in ``folder/montecarlo.json`` (``sptoc sweep --spec montecarlo --report --out
    DIR``), checked.

    Parameters
    ----------
    folder : Path
        The folder given with ``--montecarlo``.

    Returns
    -------
    MonteCarlo
        The study as written.

    Raises
    ------
    InputError
        No ``montecarlo.json``, one that is not a study, or a study without runs (the message
        names the folder and the fix).
    """
    path = Path(folder) / "montecarlo.json"
    fix = "write it with 'sptoc sweep --spec montecarlo --report --out DIR'"
    try:
        mc = MonteCarlo.from_json(json.loads(path.read_text(encoding="utf-8")))
    except FileNotFoundError:
        raise InputError(f"--montecarlo {folder}: no montecarlo.json there; {fix}") from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(
            f"--montecarlo {folder}: montecarlo.json is not a Monte-Carlo study ({exc}); {fix}"
        ) from None
    if not mc.runs:
        raise InputError(f"--montecarlo {folder}: the study has no runs; {fix}")
    return mc


def summary(out_dir: Path, study: Path | None, jobs: int = 1, progress=None):
    """The section's record: the study of ``study`` (a folder, see :func:`read_study`) or the
    reduced one solved now on ``jobs`` processes; its figures drawn into ``out_dir``.

    Parameters
    ----------
    out_dir : Path
        The reproduction's folder.
    study : Path or None
        The full study's folder; None for the reduced study (:data:`REDUCED_DRAWS` draws of
        :data:`REDUCED_CONTROLLERS`).
    jobs : int
        Processes for the reduced study.
    progress : callable, optional
        Called once, when the study is done.

    Returns
    -------
    MonteCarloSummary
        Source, draws, seed, number of optima, the statistics per controller, the failed
        checks and the figures' names.
    """
    from sptoc.executor import open_executor

    if study is not None:
        mc, source = read_study(study), "the full study given with --montecarlo"
        figures = draw(mc, out_dir)
    else:
        with open_executor(jobs) as ex:
            sec = montecarlo_section(
                out_dir, REDUCED_DRAWS, controllers=REDUCED_CONTROLLERS, executor=ex
            )
        mc, figures = sec.record, sec.figures
        source = f"a reduced study solved in this run, {REDUCED_DRAWS} draws per controller"
    if progress is not None:
        progress("Monte-Carlo study")
    draws = max(s.runs for s in mc.stats)
    return MonteCarloSummary(
        source=source,
        draws=draws,
        seed=int(mc.spec["seed"]),
        optima=len(mc.optima),
        stats=list(mc.stats),
        failures=list(mc.failures),
        figures=[p.name for p in figures],
    )


__all__ = [
    "FIGURES",
    "REDUCED_CONTROLLERS",
    "REDUCED_DRAWS",
    "MonteCarloSection",
    "draw",
    "montecarlo_section",
    "read_study",
    "summary",
]
