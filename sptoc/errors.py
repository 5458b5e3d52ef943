"""The errors a command can end with, and the one table of exit codes that tells them apart.

- :class:`InputError`: the input was wrong (exit :data:`BAD_INPUT`, 2);
- :class:`SolverFailed`: an optimisation did not converge (exit :data:`SOLVE_FAILED`, 3; an
  optimum solved but not certified by its certificate exits 3 too);
- :class:`RunAborted`: the run could not finish for a cause outside its input: a worker process
  lost, a write refused by the disk (exit :data:`ABORTED`, 4; the CLI gives an ``OSError`` and a
  broken process pool this code as well);
- :class:`BrokenModule`: a module of the suite does not import (exit :data:`CHECK_FAILED`, 1:
  the installation, not the input, is wrong).

:data:`EXIT_CODES` is the table the CLI prints in ``sptoc --help`` (:func:`exit_codes_text`).
"""

import traceback
from pathlib import Path

#: The command did what it was asked and every check held.
OK = 0
#: A check of the result failed (a controller faster than a certified optimum, a claim refuted).
CHECK_FAILED = 1
#: Bad usage or bad input (an option, a vehicle file, a spec, an output folder in use).
BAD_INPUT = 2
#: An optimisation did not converge, or its optimum is not certified.
SOLVE_FAILED = 3
#: The run could not finish for a cause outside its input: a disk full or unwritable, a worker
#: process lost (killed, out of memory).
ABORTED = 4
#: Interrupted (Ctrl-C, SIGINT); the outputs of the command are left as they were.
INTERRUPTED = 130

#: exit code -> what it means (``sptoc --help`` and docs/commands.md print this table).
EXIT_CODES = {
    OK: "ok",
    CHECK_FAILED: "a check failed (or a module of the suite does not import)",
    BAD_INPUT: "bad usage or input (including an output folder another sptoc is writing)",
    SOLVE_FAILED: "an optimisation did not converge, or its optimum is not certified",
    ABORTED: "the run could not finish for a cause outside its input (disk full, a worker lost)",
    INTERRUPTED: "interrupted (Ctrl-C); the old outputs are kept",
}


def exit_codes_text() -> str:
    """:data:`EXIT_CODES` as one sentence: ``Exit codes: 0 ok, 1 a check failed, ...``."""
    return "Exit codes: " + "; ".join(f"{code} {text}" for code, text in EXIT_CODES.items()) + "."


class InputError(ValueError):
    """Bad user input (vehicle file, scenario, option value); the message says how to fix it."""


class SolverFailed(RuntimeError):
    """An optimisation did not converge; carries the solver's status, never a number."""

    def __init__(self, status: str, message: str = ""):
        self.status = status
        super().__init__(message or f"the solver did not converge (status: {status})")


class BrokenModule(ImportError):
    """A module of the suite that a loader must import fails to (a syntax error, a bad import,
    any error in its code): the derivations' loader (:func:`sptoc.derivations.build.sections`)
    and the CLI's command loader raise it naming the module, never skip the module. The message
    is one line: the module, the error, and the last line of the module's own code it reached."""

    def __init__(self, module: str, cause: BaseException):
        # the frames below the loader's own (the first), without the import machinery's
        frames = [
            f
            for f in traceback.extract_tb(cause.__traceback__)[1:]
            if not f.filename.startswith("<frozen") and "importlib" not in Path(f.filename).parts
        ]
        where = f" (at {frames[-1].filename}:{frames[-1].lineno})" if frames else ""
        text = " ".join(str(cause).split())
        super().__init__(
            f"module {module} does not import: {type(cause).__name__}: {text}{where}", name=module
        )


class RunAborted(RuntimeError):
    """The run could not finish for a cause outside its input (a worker process lost); the
    message says what was lost and how to go on."""
