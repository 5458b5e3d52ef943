"""Heat maps of the certified gap map (:class:`sptoc.verify.gapmap.GapMap`).

One figure per controller: step (deg) across, propeller voltage (V) up, each cell coloured by
the controller's 2 % adjusting time over the certified optimum of the cell, its ratio written in
it. Every controller's figure uses the same colour scale (:func:`scale`: from 1, the optimum,
to the largest ratio of the map, at most :data:`CAP`), so the figures compare cell by cell. A
cell without a ratio is hatched, one hatch per reason (the reasons in the legend: the optimum
not solved or not certified, the controller never keeping the band). Drawn with
:mod:`sptoc.reproduction.drawing` (no pyplot; PNG and SVG).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from sptoc.reproduction import drawing as D

HATCHES = ("///", "xxx", "...", "\\\\\\", "ooo", "+++")
CMAP = "viridis"


#: the top of the colour scale: a ratio beyond it takes the top colour (its number says how far)
CAP = 2.0


def scale(m) -> Normalize:
    """The colour scale shared by every controller's figure: ratio 1 to the map's largest, at
    most :data:`CAP` (a few cells far out would flatten every other one).

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map.

    Returns
    -------
    matplotlib.colors.Normalize
        From 1 to min(:data:`CAP`, the largest ratio, at least 1.01).
    """
    ratios = [c.ratio for c in m.cells if c.ratio is not None]
    return Normalize(1.0, min(CAP, max(ratios + [1.01])))


def kind(reason: str) -> str:
    """The legend's text for a reason: its first clause, without a closing parenthesis (the
    cell's own run length).

    Parameters
    ----------
    reason : str
        A cell's reason for having no number.

    Returns
    -------
    str
        The legend's label.
    """
    return re.sub(r" \([^)]*\)$", "", reason.split(";")[0])


def figure(m, controller: str, norm: Normalize) -> Figure:
    """The heat map of ``controller`` on the map ``m`` (see the module docstring).

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map.
    controller : str
        One of its controllers.
    norm : matplotlib.colors.Normalize
        The shared colour scale (:func:`scale`).

    Returns
    -------
    matplotlib.figure.Figure
        Steps across, volts up, each cell's ratio written in it; cells without a number
        hatched by their reason.
    """
    steps, volts = list(m.steps_deg), list(m.volts)
    cells = {(c.step_deg, c.volt): c for c in m.cells if c.controller == controller}
    size = (max(5.0, 1.0 + 0.62 * len(steps)), max(3.0, 1.6 + 0.5 * len(volts)))
    fig = Figure(figsize=size, layout="constrained")
    ax = fig.subplots()
    grid = np.full((len(volts), len(steps)), np.nan)
    for (s, v), c in cells.items():
        if c.ratio is not None:
            grid[volts.index(v), steps.index(s)] = c.ratio
    image = ax.imshow(grid, origin="lower", aspect="auto", cmap=CMAP, norm=norm)
    hatch_of: dict[str, str] = {}
    cmap = image.get_cmap()
    for (s, v), c in cells.items():
        i, j = volts.index(v), steps.index(s)
        if c.ratio is None:
            label = kind(c.reason or "no number")
            hatch = hatch_of.setdefault(label, HATCHES[len(hatch_of) % len(HATCHES)])
            ax.add_patch(
                Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch=hatch, lw=0, color="0.4")
            )
            continue
        dark = sum(cmap(norm(c.ratio))[:3]) < 1.5
        ax.text(
            j,
            i,
            f"{c.ratio:.2f}",
            ha="center",
            va="center",
            fontsize=7,
            color="white" if dark else "black",
        )
    ax.set_xticks(range(len(steps)), [f"{s:g}" for s in steps])
    ax.set_yticks(range(len(volts)), [f"{v:g}" for v in volts])
    ax.set_xlabel("heading step (deg)")
    ax.set_ylabel("propeller voltage (V)")
    ax.grid(False)
    ax.set_title(f"{controller} on {m.plant}: 2 % adjusting time / certified optimum", loc="left")
    extend = "max" if any(c.ratio and c.ratio > norm.vmax for c in m.cells) else "neither"
    fig.colorbar(image, ax=ax, label="time / optimum", shrink=0.9, extend=extend)
    if hatch_of:
        handles = [
            Patch(facecolor="white", edgecolor="0.4", hatch=h, label=label)
            for label, h in hatch_of.items()
        ]
        ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.18),
            fontsize=7,
            frameon=False,
            title="no number:",
            title_fontsize=7,
        )
    return fig


def stem(controller: str) -> str:
    """The heat map's file name without extension.

    Parameters
    ----------
    controller : str
        The controller.

    Returns
    -------
    str
        ``gapmap-<controller>``, every character of a plug-in's spec that is not a letter, a
        digit, ``-`` or ``_`` (a path's ``/``, the ``:``) as ``_``.
    """
    return "gapmap-" + re.sub(r"[^A-Za-z0-9_-]", "_", controller)


def write(m, out_dir: Path, controllers=None) -> list[Path]:
    """Every controller's heat map (``gapmap-<controller>.png`` and ``.svg``) in ``out_dir``.

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map.
    out_dir : Path
        The folder.
    controllers : sequence of str, optional
        The controllers drawn (default: the map's).

    Returns
    -------
    list of Path
        The files written.
    """
    norm = scale(m)
    paths = []
    with D.styled():
        for ctrl in controllers or m.controllers:
            paths += D.save(figure(m, ctrl, norm), out_dir, stem(ctrl))
    return paths
