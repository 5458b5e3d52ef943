"""Check a controller against the protocol before any study runs it: SPEC is a shipped name
('sptoc simulate --list'), FILE.py:Class, module:Class or an installed plug-in's name.

On the WL-3 design (K0, T0 of (38) at u0, Ts = 1 ms) over a grid of 9 headings x 5 yaw rates
(the target at 0): the class subclasses sptoc.Controller and builds from a Design; its state
keeps the shape of initial_state (len(state_names)); the step is pure (the same outputs twice
from the same state); it returns one signal per signal_names and a finite rudder within
delta_max; if it is ops-generic (traceable = True) its step on CasADi symbols gives the same
numbers (to 1e-9 rad); and what a step costs on floats (microseconds). Each violation is one
line naming the method and what to change, exit 1; none: a short summary, exit 0. JSON keys:
controller, violations, points, ops_generic, max_symbolic_diff, step_us, ok. A spec that cannot
be loaded (no file, a module that does not import, no such class) exits 2.
"""

from __future__ import annotations

import sys

from sptoc.cli.common import add_json_arg


def add_arguments(p):
    p.add_argument("spec", metavar="SPEC", help="the controller: NAME, FILE.py:Class, module:Class")
    add_json_arg(p)


def run(args) -> int:
    from sptoc import plugins, protocol
    from sptoc.cli.common import write_json
    from sptoc.registry import ALL_CONTROLLERS

    entry = ALL_CONTROLLERS.get(args.spec)
    if entry is not None:
        cls = entry.cls
    else:
        cls = plugins.import_class(plugins.resolve(args.spec, ALL_CONTROLLERS))
    res = protocol.check(cls)
    res = {"controller": args.spec, **res, "ok": not res["violations"]}
    write_json(res, args.json)
    tag = f"sptoc check-controller: {args.spec}"
    for line in res["violations"]:
        print(f"{tag}: {line}", file=sys.stderr)
    if res["violations"]:
        return 1
    traced = (
        f"ops-generic (CasADi within {res['max_symbolic_diff']:.2g} rad of floats)"
        if res["ops_generic"]
        else "reference path only (traceable = False)"
    )
    print(
        f"{tag}: follows the protocol on {res['points']} states; {traced}; "
        f"{res['step_us']:.1f} us per step on floats",
        file=sys.stderr,
    )
    return 0
