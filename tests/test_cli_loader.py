"""The CLI's command loader: every command of ``sptoc.cli.COMMANDS`` imports, or the CLI stops
at start with one line naming the module (exit 1); no command is dropped in silence."""

import subprocess
import sys

import pytest

import sptoc.cli
from sptoc.cli import COMMANDS, main


@pytest.mark.parametrize(
    "source, error",
    [
        (None, "ModuleNotFoundError: No module named 'sptoc.cli.broken'"),  # a typo in COMMANDS
        ("import sys\nfrom sptoc.no_such_module import x\n", "broken.py:2)"),
        ("def add_arguments(p):\n    pass\nrun = (\n", "SyntaxError: '(' was never closed"),
    ],
)
def test_a_command_module_that_does_not_import_stops_the_cli(
    monkeypatch, tmp_path, capsys, source, error
):
    if source is not None:  # a module of the package, from a folder added to its path
        (tmp_path / "broken.py").write_text(source)
        monkeypatch.setattr(sptoc.cli, "__path__", [*sptoc.cli.__path__, str(tmp_path)])
    monkeypatch.setitem(COMMANDS, "broken", "a command whose module does not import")
    # any command, even one that does not need the broken module: the CLI is checked whole
    assert main(["simulate", "--list"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    (line,) = captured.err.splitlines()
    assert line.startswith("sptoc: error: module sptoc.cli.broken does not import: ")
    assert error in line


def test_every_command_module_imports_in_a_fresh_interpreter():
    """The bundled commands all load (the loader raises on the first that does not)."""
    code = "from sptoc.cli import _commands; print(*_commands())"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == list(COMMANDS)
