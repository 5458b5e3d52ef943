"""`sptoc derive`: --check passes on the committed files and fails (exit 1, with a diff) after an
edit to a generated file; --json lists every equation the derivations must check, with its
verdict."""

import json
import shutil

import pytest

from sptoc.cli import main
from sptoc.derivations import build

#: the equations the derivations must check (every one of Sections II-III), by the paper's number
REQUIRED = {
    "1-2",
    "3",
    "4",
    "5",
    "6",
    "7",
    "38",
    "8",
    "9",
    "10",
    "11",
    "12",
    "13",
    "14",
    "15",
    "16",
    "17",
    "19",
    "20",
    "21",
    "22",
    "24",
    "26",
    "27",
    "28",
    "29",
    "30",
    "31",
    "32",
    "33",
    "35",
    "36",
    "37",
    "39",
}


@pytest.fixture
def cached_sections(sections):
    """The session's build (tests/conftest.py), as the list build.sections() returns."""
    return list(sections)


@pytest.fixture
def fast_build(monkeypatch, cached_sections):
    monkeypatch.setattr(build, "sections", lambda: cached_sections)


@pytest.mark.slow
def test_check_passes_on_the_committed_files(fast_build, capsys):
    assert main(["derive", "--check"]) == 0


@pytest.mark.slow
def test_check_fails_after_an_edit_to_a_generated_file(fast_build, monkeypatch, tmp_path, capsys):
    for rel in build.outputs():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(build.REPO / rel, tmp_path / rel)
    law = tmp_path / "sptoc/laws/toc.py"
    law.write_text(law.read_text().replace("return", "return  ", 1))
    monkeypatch.setattr(build, "REPO", tmp_path)
    assert main(["derive", "--check"]) == 1
    err = capsys.readouterr().err
    assert "committed/sptoc/laws/toc.py" in err and "stale" in err


@pytest.mark.slow
def test_regeneration_is_byte_stable(cached_sections):
    # the same derivations printed twice give the same bytes (cse order='canonical', repr floats)
    assert build.outputs(cached_sections) == build.outputs(cached_sections)
    assert build.check(build.outputs(cached_sections)) == ""


@pytest.mark.slow
def test_json_record_has_every_equation(fast_build, tmp_path):
    out = tmp_path / "derive.json"
    assert main(["derive", "--check", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    numbers = {e["equation"] for e in doc["equations"]}
    assert REQUIRED <= numbers, sorted(REQUIRED - numbers)
    for e in doc["equations"]:
        assert set(e) >= {"equation", "verdict", "printed", "derived", "note"}
        assert e["verdict"] in ("confirmed", "erratum", "ambiguous")
        assert e["printed"] and e["derived"] and e["note"]


@pytest.mark.parametrize(
    "name, source, error",
    [
        (
            "not_written",
            None,
            "ModuleNotFoundError: No module named 'sptoc.derivations.not_written'",
        ),
        ("broken", "import math\nimport sptoc.derivations.no_such_helper\n", "broken.py:2)"),
    ],
)
@pytest.mark.parametrize("check", [False, True])
def test_a_derivation_module_that_does_not_import_is_an_error(
    monkeypatch, tmp_path, capsys, name, source, error, check
):
    """A module of MODULES that is missing, or whose code fails (here: an import inside it, on
    its line 2), stops `derive` and `derive --check` with one line naming it, exit 1, before
    any section is built or any file written: no section is dropped."""
    import sptoc.derivations
    from sptoc.derivations import kinematics

    if source is not None:  # a module of the package, from a folder added to its path
        (tmp_path / f"{name}.py").write_text(source)
        monkeypatch.setattr(
            sptoc.derivations, "__path__", [*sptoc.derivations.__path__, str(tmp_path)]
        )
    monkeypatch.setattr(build, "MODULES", ("kinematics", name))  # after a module that imports
    monkeypatch.setattr(kinematics, "build", lambda: pytest.fail("built before the check"))
    monkeypatch.setattr(build, "write", lambda files: pytest.fail("wrote with a module missing"))
    assert main(["derive", *(["--check"] if check else [])]) == 1
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(
        f"sptoc derive: error: module sptoc.derivations.{name} does not import"
    )
    assert error in err[0]
