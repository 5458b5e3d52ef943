"""Regenerate Section IV of the paper: every figure that shows data (Figs. 4, 7-17, PNG + SVG),
Table 3 with the derived Nomoto parameters, Tables 6-7 as used, Table 8 beside the paper's
numbers and the minimum achievable adjusting time, and DIR/report.md with the errata and the
assumptions register (each alternative reading re-run and its effect on Table 8 measured).
DIR/results.json holds every number of the report. Progress goes to stderr. One reproduction at a
time writes DIR (a second exits 2 naming the first's pid)."""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from sptoc.cli import outputs
from sptoc.cli.common import ranged
from sptoc.errors import InputError


def add_arguments(p):
    outputs.add_dir_argument(
        p,
        "--out",
        "reproduction",
        "output folder (default: reproduction; created if its parent exists). The files appear "
        "in it only when the run is complete",
    )
    p.add_argument(
        "--jobs",
        type=ranged("jobs"),
        default=min(2, os.cpu_count() or 1),
        metavar="N",
        help="worker processes for the simulations (default: min(2, cores))",
    )
    p.add_argument(
        "--path",
        choices=("fast", "reference"),
        default="fast",
        help="simulation path: the compiled CasADi loop (default) or the reference Python loop",
    )
    p.add_argument(
        "--no-sensitivity",
        action="store_true",
        help="skip re-running Table 8 under every alternative reading (faster, less report)",
    )
    p.add_argument(
        "--no-optimum", action="store_true", help="skip the optimal-control problems (verify/)"
    )
    outputs.add_argument(
        p,
        "--readme",
        "markdown",
        "also rewrite the generated Table 8 block of this README with the run's numbers "
        "(checked before the run: the file, its two markers and docs/ beside it; needs the "
        "optimum)",
        metavar="README.md",
    )
    p.add_argument(
        "--map",
        metavar="DIR",
        help="show the full gap map of DIR/map.json ('sptoc verify --map --out DIR') instead of "
        "the coarse one solved in the run",
    )
    p.add_argument(
        "--montecarlo",
        metavar="DIR",
        help="show the full Monte-Carlo study of DIR/montecarlo.json ('sptoc sweep --spec "
        "montecarlo --report --out DIR') instead of the reduced one solved in the run",
    )
    p.add_argument(
        "--no-beyond",
        action="store_true",
        help="skip the section beyond the paper on the map (SYTOC beside SPTOC on the targets, "
        "the model-error corners, the NMPC peer's cells: about a minute)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def run(args) -> int:
    from sptoc import folderlock
    from sptoc.reproduction import readme
    from sptoc.reproduction.reproduce import reproduce

    if args.readme is not None:  # before the run: a bad target fails now, not after it
        if args.readme.stdout:
            raise InputError("--readme -: the README is read and rewritten; give its file name")
        if args.no_optimum:
            raise InputError(
                "--readme with --no-optimum: the README's block states the gap to the optimum; "
                "drop --no-optimum (or --readme)"
            )
        readme.check(args.readme.path)
    if args.map is not None:  # before the run, too
        from sptoc.reproduction.gapmap import read_map

        read_map(args.map)
    if args.montecarlo is not None:
        from sptoc.reproduction.montecarlo import read_study

        if args.no_beyond or (args.no_optimum and args.map is None):
            raise InputError(
                "--montecarlo with --no-beyond or --no-optimum: the study is shown in the "
                "section beyond the paper, on the gap map; drop those (or --montecarlo)"
            )
        read_study(args.montecarlo)
    out = args.out
    with folderlock.held(out, "--out", "reproduce"), outputs.staged_dir(out) as staging:
        rep = reproduce(
            staging,
            optimum=not args.no_optimum,
            jobs=args.jobs,
            path=args.path,
            quiet=args.quiet,
            sensitivity=not args.no_sensitivity,
            gap_map=None if args.map is None else Path(args.map),
            beyond_paper=not args.no_beyond,
            montecarlo=None if args.montecarlo is None else Path(args.montecarlo),
        )
    if args.readme is not None:
        text = args.readme.path.read_text(encoding="utf-8")
        outputs.write_text(args.readme, readme.rewrite(args.readme.path, text, rep))
        # the front-page figure: Fig. 14 as reproduced in this run
        with outputs.atomic(readme.figure_path(args.readme.path)) as tmp:
            shutil.copyfile(out / readme.FIGURE, tmp)
    bad = [c.claim for c in rep.claims if not c.holds]
    n_figures = (
        len(rep.figures)
        + (0 if rep.real_rudder is None else len(rep.real_rudder.figures))
        + (0 if rep.gap_map is None else len(rep.gap_map.figures))
        + (0 if rep.beyond_paper is None else len(rep.beyond_paper.montecarlo.figures))
    )
    print(
        f"sptoc reproduce: wrote {out}/report.md, {out}/results.json and {n_figures} figure files",
        file=sys.stderr,
    )
    if bad:
        print(
            "sptoc reproduce: claims of the paper that this reproduction does not confirm: "
            + "; ".join(bad),
            file=sys.stderr,
        )
    return 0
