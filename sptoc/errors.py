"""Errors that mean "the input was wrong": the CLI turns them into one line and exit code 2;
and the one that means "the suite itself is broken" (:class:`BrokenModule`, exit code 1)."""

import traceback
from pathlib import Path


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
