"""The certified gap map in the reproduction: SPTOC's and MC-ADRC's maps, SYTOC's beside SPTOC's.

:func:`section` takes a map (:class:`sptoc.verify.gapmap.GapMap`): by default a coarse one
solved in this run (:func:`coarse_map`: the steps :data:`COARSE_STEPS_DEG` at the paper's
voltages, the paper's controllers of the map and SYTOC), or the full map of a folder that
``sptoc verify --map --out DIR`` wrote (``sptoc reproduce --map DIR``, :func:`read_map`: the
full map takes minutes, too long for every reproduction). Its heat maps are drawn by
:mod:`sptoc.reproduction.mapfigure` on one colour scale.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

from sptoc.errors import InputError
from sptoc.reproduction import mapfigure
from sptoc.reproduction.records import GapMapSection
from sptoc.scenarios import CASES

#: the paper's controllers shown, and the one beyond the paper shown beside SPTOC's
PAPER_CONTROLLERS = ("sptoc", "mc-adrc")
BEYOND_PAPER = ("sytoc",)
#: the coarse map's steps (deg), at the paper's voltages: small, paper-size and large turns
COARSE_STEPS_DEG = (5.0, 15.0, 30.0, 90.0, 150.0)


def controllers() -> tuple[str, ...]:
    """The controllers the section shows.

    Returns
    -------
    tuple of str
        The paper's (:data:`PAPER_CONTROLLERS`), then those beyond it (:data:`BEYOND_PAPER`).
    """
    return PAPER_CONTROLLERS + BEYOND_PAPER


def coarse_map(jobs: int = 1):
    """The coarse WL-3 map of :func:`controllers`, solved here on ``jobs`` processes.

    Parameters
    ----------
    jobs : int
        Processes of the executor (:func:`sptoc.executor.open_executor`).

    Returns
    -------
    sptoc.verify.gapmap.GapMap
        Steps :data:`COARSE_STEPS_DEG` x the paper's volts, each cell's optimum certified or
        its reason.
    """
    from sptoc.executor import open_executor
    from sptoc.verify.gapmap import gap_map

    with open_executor(jobs) as ex:
        return gap_map("wl3", controllers(), COARSE_STEPS_DEG, CASES.volts, ex)


def read_map(folder: Path):
    """The map in ``folder/map.json`` (written by ``sptoc verify --map``), checked: a WL-3 map
    with :func:`controllers`.

    Parameters
    ----------
    folder : Path
        The folder given with ``--map``.

    Returns
    -------
    sptoc.verify.gapmap.GapMap
        The map as written.

    Raises
    ------
    InputError
        No ``map.json``, one that is not a gap map, or a map of another plant or without every
        controller of :func:`controllers` (the message names the folder and the fix).
    """
    from sptoc.verify.gapmap import GapMap

    path = Path(folder) / "map.json"
    fix = "write it with 'sptoc verify --map --out DIR'"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        m = GapMap.from_json(doc)
    except FileNotFoundError:
        raise InputError(f"--map {folder}: no map.json there; {fix}") from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(f"--map {folder}: map.json is not a gap map ({exc}); {fix}") from None
    missing = [c for c in controllers() if c not in m.controllers]
    if m.plant != "wl3" or missing:
        raise InputError(
            f"--map {folder}: a WL-3 map of {', '.join(controllers())} is needed (it is a "
            f"{m.plant} map of {', '.join(m.controllers)}); {fix}"
        )
    return m


def section(m, source: str, out_dir: Path) -> GapMapSection:
    """The section of the map ``m`` (its heat maps written into ``out_dir``).

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map (coarse or full).
    source : str
        Where it comes from, as the report says it.
    out_dir : Path
        The reproduction's folder (the heat maps, PNG and SVG).

    Returns
    -------
    GapMapSection
        The cells of :func:`controllers`, each one's ratio range, worst cell and cells without
        a number, the count of certified optima, the figures' names and the map's wall time.
    """
    shown = controllers()
    files = mapfigure.write(m, Path(out_dir), shown)
    cells = [c for c in m.cells if c.controller in shown]

    def worst(ctrl):
        rated = [c for c in cells if c.controller == ctrl and c.ratio is not None]
        return asdict(max(rated, key=lambda c: c.ratio)) if rated else None

    def span(ctrl):
        r = m.ratio_range(ctrl)
        return None if r is None else list(r)

    return GapMapSection(
        source=source,
        plant=m.plant,
        steps_deg=list(m.steps_deg),
        volts=list(m.volts),
        controllers=list(PAPER_CONTROLLERS),
        beyond_paper=list(BEYOND_PAPER),
        certified=sum(o.certified for o in m.optima),
        cells_total=len(m.optima),
        ratio_range={c: span(c) for c in shown},
        worst={c: worst(c) for c in shown},
        no_number={c: sum(x.ratio is None for x in cells if x.controller == c) for c in shown},
        cells=[asdict(c) for c in cells],
        figures=[p.name for p in files],
        wall_s=m.wall_s,
    )


def markdown(s: GapMapSection) -> list[str]:
    """The report's lines of the section.

    Parameters
    ----------
    s : GapMapSection
        The section.

    Returns
    -------
    list of str
        Markdown lines: the heading, each controller's ratio range and worst cell, the heat
        maps' PNGs; the last line empty.
    """

    def line(ctrl):
        r, w = s.ratio_range[ctrl], s.worst[ctrl]
        if r is None:
            return f"- {ctrl}: no cell with a ratio"
        blank = s.no_number[ctrl]
        return (
            f"- {ctrl}: {r[0]:.3f}x to {r[1]:.3f}x the optimum (worst: {w['step_deg']:g} deg at "
            f"{w['volt']:g} V)"
            + (f"; {blank} cells without a number (never keeps the band)" if blank else "")
        )

    steps = ", ".join(f"{x:g}" for x in s.steps_deg)
    volts = ", ".join(f"{x:g}" for x in s.volts)
    out = [
        "## The certified gap map",
        "",
        f"Each controller's 2 % adjusting time over the certified minimum on the same {s.plant} "
        f"plant, steps {steps} deg x {volts} V ({s.source}; {s.certified} of {s.cells_total} "
        "optima certified; `sptoc verify --map` for the full map).",
        "",
    ]
    out += [line(c) for c in s.controllers]
    out += ["", "Beyond the paper, beside SPTOC's:", ""] + [line(c) for c in s.beyond_paper]
    out += [""] + [f"![{f}]({f})" for f in s.figures if f.endswith(".png")]
    return out + [""]
