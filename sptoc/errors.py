"""The errors a command can end with, and the one table of exit codes that tells them apart.

- :class:`InputError`: the input was wrong (exit :data:`BAD_INPUT`, 2);
- :class:`SolverFailed`: an optimisation did not converge (exit :data:`SOLVE_FAILED`, 3; an
  optimum solved but not certified by its certificate exits 3 too);
- :class:`RunAborted`: the run could not finish for a cause outside its input: a worker process
  lost, a write refused by the disk (exit :data:`ABORTED`, 4; the CLI gives an ``OSError`` and a
  broken process pool this code as well).

:data:`EXIT_CODES` is the table the CLI prints in ``sptoc --help`` (:func:`exit_codes_text`).
"""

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
    CHECK_FAILED: "a check failed",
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


class RunAborted(RuntimeError):
    """The run could not finish for a cause outside its input (a worker process lost); the
    message says what was lost and how to go on."""
