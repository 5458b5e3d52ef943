"""The ``sptoc`` command: a thin layer over the Python API.

Each subcommand lives in its own module here (``sptoc/cli/<name>.py``) with ``add_arguments``
and ``run``; this package is the one place that reaches ``derivations`` and ``verify``, and it
imports them lazily inside the subcommand. Exit codes: 0 ok, 1 a check failed (also: a module of
the suite does not import, :class:`sptoc.errors.BrokenModule`: a command module at start, a
derivation module in ``derive``), 2 bad usage or bad input (including an optimisation that did
not converge: its status is printed), 130 interrupted (Ctrl-C). Every error is one line on
stderr, never a traceback. Options are checked when they are parsed (ranges:
:mod:`sptoc.limits`; output paths: :mod:`sptoc.cli.outputs`), so bad input fails before any
work starts.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from sptoc.errors import BrokenModule, InputError, SolverFailed

#: subcommand -> one-line help. Each has a module sptoc/cli/<name>.py (``-`` as ``_``).
COMMANDS = {
    "derive": "re-derive the paper's equations, write the generated laws and docs/derivations.md",
    "nomoto": "Nomoto K and T of a vehicle at a speed, from (38) and the sway-yaw linearisation",
    "vehicles": "the bundled vehicle library: conventions, Nomoto parameters, coefficient sources",
    "simulate": "simulate one closed-loop run (a named paper scenario or plant/controller options)",
    "optimum": "solve the true minimum-time heading change (CasADi/IPOPT) with its PMP certificate",
    "sweep": "many runs over a grid or random draws of scenario fields (local pool or Dask)",
    "verify": "optimality gap of every controller against the optimum, with pass/fail checks",
    "reproduce": "regenerate the paper's figures and tables beside the paper's numbers",
    "bench": "steps per second of the reference and the compiled closed-loop paths",
    "design": "design every controller for a vehicle and measure its gap to the optimum",
    "export": "write a controller's sample step as C99 source for the vehicle's computer",
    "check-controller": "check a controller (a plug-in or a shipped one) against the protocol",
}


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (the option and what is wrong), exit 2, and negative
    numbers in every notation (``--psi0 -1e300``, ``--step -inf``) taken as values."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE
        )

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _parser(commands: dict) -> argparse.ArgumentParser:
    parser = _Parser(
        prog="sptoc",
        description="Derive, simulate and verify the SPTOC heading controller of the WL-3 AUV "
        "paper.",
        epilog="Angles on the command line are in degrees, speeds in knots (1852/3600 m/s) or "
        "m/s as named. Exit codes: 0 ok, 1 a check failed, 2 bad usage or input, 130 "
        "interrupted. Run 'sptoc COMMAND --help' for a command's options.",
    )
    parser.add_argument(
        "--version", action="version", version=f"sptoc {__import__('sptoc').__version__}"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, mod in commands.items():
        p = sub.add_parser(
            name,
            help=COMMANDS[name],
            description=(mod.__doc__ or COMMANDS[name]).strip(),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def _commands() -> dict:
    """The module of every command of :data:`COMMANDS`, by name (BrokenModule naming the first
    that does not import: a command is never dropped from the CLI)."""
    out = {}
    for name in COMMANDS:
        module = f"sptoc.cli.{name.replace('-', '_')}"
        try:
            out[name] = importlib.import_module(module)
        except Exception as exc:  # any error of the module's code, reported as one line
            raise BrokenModule(module, exc) from exc
    return out


def main(argv: list[str] | None = None) -> int:
    try:
        return _main(argv)
    except KeyboardInterrupt:  # before the command's own handler is in place (or after it)
        print("sptoc: interrupted", file=sys.stderr)
        return 130


def _main(argv: list[str] | None) -> int:
    from sptoc.cli.interrupt import guarded

    try:
        commands = _commands()
    except BrokenModule as exc:
        print(f"sptoc: error: {exc}", file=sys.stderr)
        return 1
    try:
        args = _parser(commands).parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already printed
        return int(exc.code or 0)
    try:
        with guarded():
            code = args._run(args)
    except (InputError, SolverFailed) as exc:
        print(f"sptoc {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenModule as exc:
        print(f"sptoc {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print(f"sptoc {args.command}: interrupted", file=sys.stderr)
        return 130
    return int(code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
