"""Regenerate Section IV of the paper: every figure that shows data (Figs. 4, 7-17, PNG + SVG),
Table 3 with the derived Nomoto parameters, Tables 6-7 as used, Table 8 beside the paper's
numbers and the minimum achievable adjusting time, and DIR/report.md with the errata and the
assumptions register (each alternative reading re-run and its effect on Table 8 measured).
DIR/results.json holds every number of the report. Progress goes to stderr."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from sptoc.cli import outputs
from sptoc.cli.common import ranged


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
    p.add_argument(
        "--readme",
        metavar="README.md",
        help="also rewrite the generated Table 8 block of this README with the run's numbers",
    )
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def run(args) -> int:
    from sptoc.derivations import build
    from sptoc.reproduce import reproduce

    optimum = None
    if not args.no_optimum:
        from sptoc.verify.reproduction import optima as optimum
    out = args.out
    with outputs.staged_dir(out) as staging:
        data = reproduce(
            staging,
            derivation_record=build.record(),
            optimum=optimum,
            jobs=args.jobs,
            path=args.path,
            quiet=args.quiet,
            sensitivity=not args.no_sensitivity,
        )
    if args.readme:
        from sptoc.report import update_readme

        update_readme(Path(args.readme), data)
        # the front-page figure: Fig. 14 as reproduced in this run
        import shutil

        shutil.copyfile(
            out / "fig14_sptoc_3v.png", Path(args.readme).parent / "docs" / "fig14_sptoc_3v.png"
        )
    bad = [c["claim"] for c in data["claims"] if not c["holds"]]
    print(
        f"sptoc reproduce: wrote {out}/report.md, {out}/results.json and "
        f"{len(data['figures'])} figure files",
        file=sys.stderr,
    )
    if bad:
        print(
            "sptoc reproduce: claims of the paper that this reproduction does not confirm: "
            + "; ".join(bad),
            file=sys.stderr,
        )
    return 0
