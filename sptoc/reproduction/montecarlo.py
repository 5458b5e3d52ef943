"""The Monte-Carlo study (:mod:`sptoc.verify.montecarlo`) as a folder: its JSON and its figures.

:func:`montecarlo_section` runs the study (the bundled spec ``montecarlo``, or a reduced one)
on an executor and returns a :class:`MonteCarloSection`: the typed record and the figures it
drew (:func:`draw`): the CDF of the ratio per controller (``montecarlo_cdf``) and the ratio
against the model error (``montecarlo_model_error``), PNG and SVG each. ``sptoc sweep --spec
montecarlo --report --out DIR`` writes the same, with ``DIR/montecarlo.json``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sptoc.reproduction import drawing
from sptoc.verify.montecarlo import MonteCarlo, montecarlo, montecarlo_spec

#: file stems of the figures
FIGURES = ("montecarlo_cdf", "montecarlo_model_error")


@dataclass(frozen=True)
class MonteCarloSection:
    record: MonteCarlo
    figures: tuple[Path, ...]


def draw(mc: MonteCarlo, out_dir: Path) -> tuple[Path, ...]:
    """The study's figures in ``out_dir`` (PNG and SVG each)."""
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
    unless given) on ``executor`` (default: this process), and its figures in ``out_dir``."""
    mc = montecarlo(montecarlo_spec(n, seed, controllers), executor, progress=progress)
    return MonteCarloSection(mc, draw(mc, out_dir))


__all__ = ["FIGURES", "MonteCarloSection", "draw", "montecarlo_section"]
