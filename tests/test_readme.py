"""The README's front page against the repository: its test command is exactly the one CI runs
(``.ci/run``), and every document it points to exists."""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
README = (REPO / "README.md").read_text()


def test_the_test_command_is_the_one_ci_runs():
    ci = (REPO / ".ci" / "run").read_text().splitlines()
    (command,) = [line for line in ci if "python -m pytest" in line]
    assert f"```sh\n{command}\n```" in README


def test_every_document_the_readme_names_exists():
    named = set(re.findall(r"`(docs/[\w./-]+\.(?:md|png))`", README))
    named |= set(re.findall(r"\]\((docs/[\w./-]+)\)", README))
    assert {"docs/commands.md", "docs/vehicles.md", "docs/performance.md"} <= named
    missing = sorted(n for n in named if not (REPO / n).is_file())
    assert not missing, f"README.md names documents that do not exist: {missing}"
