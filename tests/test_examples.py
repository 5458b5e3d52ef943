"""The examples of the Python API (``examples/*.py``) run as a user runs them: as scripts, from
another folder, exit 0. What they print is checked by the tests of the modules they call; here
the contract is that the documented API calls still exist and work together."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.py"))
#: a benchmark example at reduced resolution (its full chain is the documented run)
ARGS = {"06_structured_solves.py": ("10", "20", "30")}


def test_there_are_examples():
    assert len(EXAMPLES) >= 3


@pytest.mark.slow
@pytest.mark.parametrize("script", EXAMPLES, ids=lambda p: p.name)
def test_example_runs(script, tmp_path):
    proc = subprocess.run(
        [sys.executable, str(script), *ARGS.get(script.name, ())],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr
    assert proc.stdout.strip(), "an example says what it computed"
    for line in proc.stdout.splitlines():
        if line.startswith("wrote "):
            assert (tmp_path / line.removeprefix("wrote ").strip()).stat().st_size > 0
