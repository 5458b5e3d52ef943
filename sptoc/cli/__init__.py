"""The ``sptoc`` command: a thin layer over the Python API.

Each subcommand lives in its own module here (``sptoc/cli/<name>.py``) with ``add_arguments``
and ``run``; this package is the one place that reaches ``derivations`` and ``verify``, and it
imports them lazily inside the subcommand. Exit codes: the table :data:`sptoc.errors.EXIT_CODES`
(0 ok, 1 a check failed or a module of the suite does not import: :class:`~sptoc.errors.
BrokenModule`, at start or in ``derive``; 2 bad usage or input, 3 a solve failed or is not
certified, 4 a run that could not finish for a cause outside its input, 130 interrupted),
printed in ``sptoc --help``. Every error is one line on stderr, never a traceback. Options are
checked when they are parsed (ranges: :mod:`sptoc.limits`; output paths:
:mod:`sptoc.cli.outputs`), so bad input fails before any work starts.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from sptoc.errors import BrokenModule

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
    from sptoc.errors import exit_codes_text

    parser = _Parser(
        prog="sptoc",
        description="Derive, simulate and verify the SPTOC heading controller of the WL-3 AUV "
        "paper.",
        epilog="Angles on the command line are in degrees, speeds in knots (1852/3600 m/s) or "
        f"m/s as named. {exit_codes_text()} Run 'sptoc COMMAND --help' for a command's options.",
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
    from concurrent.futures.process import BrokenProcessPool

    from sptoc import errors
    from sptoc.cli.interrupt import guarded

    try:
        commands = _commands()
    except BrokenModule as exc:
        print(f"sptoc: error: {exc}", file=sys.stderr)
        return errors.CHECK_FAILED
    try:
        args = _parser(commands).parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already printed
        return int(exc.code or 0)
    try:
        with guarded():
            code = args._run(args)
    except errors.InputError as exc:
        print(f"sptoc {args.command}: error: {exc}", file=sys.stderr)
        return errors.BAD_INPUT
    except errors.BrokenModule as exc:
        print(f"sptoc {args.command}: error: {exc}", file=sys.stderr)
        return errors.CHECK_FAILED
    except errors.SolverFailed as exc:
        print(f"sptoc {args.command}: error: {exc}", file=sys.stderr)
        return errors.SOLVE_FAILED
    except BrokenPipeError:
        return errors.OK
    except (errors.RunAborted, BrokenProcessPool, OSError) as exc:
        print(f"sptoc {args.command}: could not finish: {_cause(exc)}", file=sys.stderr)
        return errors.ABORTED
    except KeyboardInterrupt:
        print(f"sptoc {args.command}: interrupted", file=sys.stderr)
        return errors.INTERRUPTED
    return int(code or 0)


def _cause(exc: BaseException) -> str:
    """One line on why a run could not finish: an OSError's file and the system's words, a lost
    worker process, or a :class:`~sptoc.errors.RunAborted`'s message."""
    from concurrent.futures.process import BrokenProcessPool

    if isinstance(exc, OSError) and exc.strerror:
        where = f"{exc.filename}: " if exc.filename else ""
        return f"{where}{exc.strerror}; the old outputs are kept: free the cause and run again"
    if isinstance(exc, BrokenProcessPool):
        return f"a worker process was lost ({exc}); run again"
    return str(exc) or type(exc).__name__


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
