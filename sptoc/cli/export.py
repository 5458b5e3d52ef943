"""Export a controller's sample step as C99 source: DIR/sptoc_<controller>.h and .c.

The controller is designed for the vehicle as 'sptoc simulate' designs it: Nomoto K0, T0 (38)
at the vehicle's cruising speed u0, its rudder limit, the sample time --ts, and with
--self-tuning the scheduling (29), (36) on the measured surge speed. The files hold a state
struct, a parameter struct with every number the step reads (designed values set by
sptoc_<c>_params_default), sptoc_<c>_init and sptoc_<c>_step (the rudder command in rad). They
are generated from the same laws as the Python controller (its step traced on CasADi symbols,
printed by CasADi's code generator), need only <math.h> (link with -lm), no malloc and no
globals, and compile warning-free with -std=c99 -Wall -Wextra -pedantic. No C compiler is
needed to export.

JSON keys: controller, vehicle, lang, files (paths written), prefix, equations, state, signals,
inputs, parameters (C field -> designed value)."""

from __future__ import annotations

import sys

from sptoc.cli import outputs
from sptoc.cli.common import add_json_arg, add_vehicle_arg, ranged, write_json


def add_arguments(p):
    p.add_argument(
        "--controller",
        required=True,
        metavar="NAME",
        help="the controller to export (sptoc simulate --list names them)",
    )
    add_vehicle_arg(p)
    p.add_argument("--lang", required=True, choices=("c",), help="the output language")
    p.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="folder for the files (created if its parent exists)",
    )
    p.add_argument(
        "--ts", type=ranged("ts"), default=1e-3, metavar="S", help="sample time (default 0.001 s)"
    )
    p.add_argument(
        "--self-tuning",
        action="store_true",
        help="schedule b~, T~, kp, kd (29) and r_max (36) on the measured surge speed",
    )
    add_json_arg(p)


def run(args) -> int:
    from sptoc.export import design_controller, export_c
    from sptoc.export.c import field_name, prefix_of
    from sptoc.export.step import INPUTS

    out = outputs.output_dir(args.out, "--out")
    controller, vehicle = design_controller(
        args.controller, args.vehicle, args.ts, args.self_tuning
    )
    ex = export_c(controller, vehicle)
    with outputs.staged_dir(out) as tmp:
        for name, text in ex.files.items():
            (tmp / name).write_text(text, encoding="utf-8")
    paths = [out / name for name in ex.files]
    tr = ex.traced
    write_json(
        {
            "controller": controller.name,
            "vehicle": vehicle.name,
            "lang": args.lang,
            "files": [str(p) for p in paths],
            "prefix": prefix_of(controller.name),
            "equations": tr.equations,
            "state": list(tr.state_names),
            "signals": list(tr.signal_names),
            "inputs": [n for n, _ in INPUTS],
            "parameters": {
                field_name(n): v for n, v in zip(tr.param_names, tr.param_values, strict=True)
            },
        },
        args.json,
    )
    print(
        f"sptoc export: {controller.name} for {vehicle.name}: " + ", ".join(str(p) for p in paths),
        file=sys.stderr,
    )
    return 0
