"""Errors that mean "the input was wrong": the CLI turns them into one line and exit code 2."""


class InputError(ValueError):
    """Bad user input (vehicle file, scenario, option value); the message says how to fix it."""


class SolverFailed(RuntimeError):
    """An optimisation did not converge; carries the solver's status, never a number."""

    def __init__(self, status: str, message: str = ""):
        self.status = status
        super().__init__(message or f"the solver did not converge (status: {status})")
