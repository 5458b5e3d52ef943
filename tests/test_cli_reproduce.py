"""`sptoc reproduce --readme`: the target and its markers are checked before the run, and a run
without the optimum never writes a README (exit 2, one line naming the file and the reason).

Each refusal must come before any work: the output folder is never created.
"""

import pytest

from sptoc.cli import main
from sptoc.reproduction import readme

GOOD = f"# title\n\n{readme.BEGIN}\nold block\n{readme.END}\n"


def run(capsys, tmp_path, *argv):
    out = tmp_path / "out"
    code = main(["reproduce", "--out", str(out), "--quiet", *argv])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert {p.name for p in tmp_path.iterdir()} <= {"README.md", "docs"}  # before the run
    return code, err


@pytest.fixture
def target(tmp_path):
    (tmp_path / "docs").mkdir()
    path = tmp_path / "README.md"
    path.write_text(GOOD)
    return path


@pytest.mark.parametrize(
    "text,missing",
    [
        ("# no block at all\n", readme.BEGIN),
        (f"# only the start\n{readme.BEGIN}\n", readme.END),
        (f"{readme.END}\nthe end before the start\n{readme.BEGIN}\n", readme.END),
    ],
)
def test_a_missing_marker_is_refused_before_the_run(capsys, tmp_path, target, text, missing):
    target.write_text(text)
    code, err = run(capsys, tmp_path, "--readme", str(target))
    assert code == 2
    assert str(target) in err and repr(missing) in err and "missing" in err
    assert len(err.strip().splitlines()) == 1
    assert target.read_text() == text


def test_a_missing_readme_is_refused_before_the_run(capsys, tmp_path):
    code, err = run(capsys, tmp_path, "--readme", str(tmp_path / "nope.md"))
    assert code == 2 and "nope.md" in err and "no such file" in err


def test_stdout_is_refused_as_readme(capsys, tmp_path):
    code, err = run(capsys, tmp_path, "--readme", "-")
    assert code == 2 and "--readme -" in err


def test_a_readme_without_docs_beside_it_is_refused(capsys, tmp_path, target):
    (tmp_path / "docs").rmdir()
    code, err = run(capsys, tmp_path, "--readme", str(target))
    assert code == 2 and str(target) in err and readme.FIGURE in err


def test_no_optimum_with_readme_is_refused_up_front(capsys, tmp_path, target):
    code, err = run(capsys, tmp_path, "--no-optimum", "--no-sensitivity", "--readme", str(target))
    assert code == 2
    assert "--no-optimum" in err and "optimum" in err.split("--no-optimum", 1)[1]
    assert target.read_text() == GOOD


def test_a_good_target_passes_the_check(target):
    readme.check(target)  # no exception: the refusals above are about the target, not the check
