"""Controller plug-ins (sptoc/plugins.py, sptoc/protocol.py, ``sptoc check-controller``): a real
package, tests/plugin_pkg, "installed" for a subprocess by a ``*.dist-info`` folder with an
entry point of the group ``sptoc.controllers`` beside it on PYTHONPATH (importlib.metadata finds
a distribution on sys.path; nothing is installed into the venv).

The expected numbers come from the shipped controllers themselves: ``MySPTOC`` is SPTOC's class
under another name, so its run must be SPTOC's to the last digit (the same arithmetic traced
into the same program)."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent / "plugin_pkg"
ENTRY_POINTS = {
    "plugin_pkg": "demo = plugin_pkg.heading:BrakingPD\n"
    "float-only = plugin_pkg.heading:FloatOnly\n"
    "sptoc = plugin_pkg.heading:MySPTOC\n",
    "broken_pkg": "broken = plugin_pkg.broken:Whatever\n",
}


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """A folder holding plugin_pkg and two distributions: plugin_pkg (demo, float-only and one
    named like the shipped sptoc) and broken_pkg (an entry point whose module fails)."""
    root = tmp_path_factory.mktemp("site")
    shutil.copytree(PKG, root / "plugin_pkg", ignore=shutil.ignore_patterns("__pycache__"))
    for dist, eps in ENTRY_POINTS.items():
        info = root / f"{dist}-0.1.dist-info"
        info.mkdir()
        (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
        (info / "entry_points.txt").write_text(f"[sptoc.controllers]\n{eps}")
    return root


def sptoc(site: Path | None, *args: str, cwd=None) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    if site is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", "")])
    code = "import sys; from sptoc.cli import main; sys.exit(main(sys.argv[1:]))"
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
        cwd=cwd,
    )


def metrics(path: Path) -> dict:
    """A run's JSON without its timing and the controller's names (a spec, a class name)."""
    doc = json.loads(path.read_text())
    doc.pop("elapsed_s", None)
    doc["inputs"].pop("controller")
    doc["plant_parameters"].pop("controller")
    return doc


def test_the_installed_plugins_are_listed_beside_the_shipped_ones(site):
    res = sptoc(site, "simulate", "--list")
    assert res.returncode == 0, res.stderr
    rows = res.stdout.split("plug-ins (")[1].split("scenarios")[0].splitlines()[1:]
    rows = {r.split()[0]: r for r in rows}
    assert "plug-in (entry point of plugin_pkg): plugin_pkg.heading:BrakingPD" in rows["demo"]
    assert "refused: named like a shipped controller" in rows["sptoc"]
    assert "plugin_pkg.broken:Whatever" in rows["broken"]  # listed: nothing imported


def test_a_plugin_named_like_a_shipped_controller_does_not_replace_it(site, tmp_path):
    runs = {}
    for where, path in ((site, "with"), (None, "without")):
        out = tmp_path / f"{path}.json"
        res = sptoc(
            where, "simulate", "--controller", "sptoc", "--duration", "3", "--json", str(out)
        )
        assert res.returncode == 0, res.stderr
        runs[path] = metrics(out)
    assert runs["with"] == runs["without"]


@pytest.mark.slow
def test_the_same_arithmetic_as_a_plugin_gives_the_shipped_numbers(tmp_path):
    """MySPTOC from a file spec and from a module spec: SPTOC's numbers, on both paths."""
    for path in ("fast", "reference"):
        docs = []
        for spec in ("sptoc", f"{PKG / 'heading.py'}:MySPTOC"):
            out = tmp_path / "run.json"
            args = ("simulate", "--controller", spec, "--duration", "3", "--path", path)
            res = sptoc(None, *args, "--json", str(out))
            assert res.returncode == 0, res.stderr
            docs.append(metrics(out))
        assert docs[0] == docs[1], path


@pytest.mark.slow
def test_an_entry_point_plugin_runs_in_a_gap_map_on_two_workers(site, tmp_path):
    out = tmp_path / "map"
    args = ("verify", "--map", "--controllers", "demo,sptoc", "--steps", "30", "--volts", "3")
    res = sptoc(site, *args, "--jobs", "2", "--out", str(out))
    assert res.returncode == 0, res.stderr
    cells = json.loads((out / "map.json").read_text())["cells"]
    assert [c["controller"] for c in cells] == ["demo", "sptoc"]
    assert all(c["ratio"] is not None and c["ratio"] >= 1.0 - 1e-3 for c in cells)
    assert (out / "gapmap-demo.png").stat().st_size > 0


def test_a_plugin_that_is_not_ops_generic_runs_on_the_reference_path_said_once(site, tmp_path):
    out = tmp_path / "run.json"
    args = ("simulate", "--controller", "float-only", "--duration", "3", "--path", "fast")
    res = sptoc(site, *args, "--json", str(out))
    assert res.returncode == 0, res.stderr
    said = [line for line in res.stderr.splitlines() if "not ops-generic" in line]
    assert len(said) == 1 and "reference path" in said[0] and "slower" in said[0]
    assert "Warning" not in res.stderr


@pytest.mark.parametrize(
    "spec, cause",
    [
        ("no/such/file.py:X", "no file 'no/such/file.py'"),
        ("no_such_module:X", "no_such_module does not import: ModuleNotFoundError"),
        ("plugin_pkg.heading:Nope", "no class 'Nope' in plugin_pkg.heading"),
        ("plugin_pkg.heading:NotAController", "does not subclass sptoc.Controller"),
        ("plugin_pkg.heading:Raises", "step raises ZeroDivisionError(by design) on floats"),
        ("plugin_pkg.heading:Nan", "step returns the rudder = nan, not a finite number"),
        ("plugin_pkg.heading:GrowingState", "step changes the state's shape"),
        ("broken", "plugin_pkg.broken does not import: ImportError(plugin_pkg.broken is broken"),
        ("nothing-installed", "unknown controller 'nothing-installed'"),
    ],
)
def test_a_bad_plugin_is_one_line_and_exit_2_before_any_run(site, spec, cause):
    for args in (
        ("simulate", "--controller", spec),
        ("bench", "--controllers", spec),
    ):
        res = sptoc(site, *args)
        assert res.returncode == 2, (args, res.stderr)
        (line,) = res.stderr.splitlines()
        assert cause in line and "Traceback" not in res.stderr, line


def test_a_broken_distribution_does_not_break_commands_that_do_not_use_it(site):
    res = sptoc(site, "simulate", "--controller", "toc", "--duration", "1")
    assert res.returncode == 0, res.stderr


@pytest.mark.parametrize(
    "spec, method",
    [
        ("plugin_pkg.heading:TooMuchRudder", "beyond delta_max"),
        ("plugin_pkg.heading:Impure", "step is not pure"),
        ("plugin_pkg.heading:FloatOnly", "step on CasADi symbols raises"),
        ("plugin_pkg.heading:Nan", "step returns the rudder = nan"),
    ],
)
def test_check_controller_names_each_violation_and_exits_1(site, spec, method):
    res = sptoc(site, "check-controller", spec)
    assert res.returncode == 1, res.stderr
    (line,) = res.stderr.splitlines()
    assert line.startswith(f"sptoc check-controller: {spec}: ") and method in line


def test_check_controller_passes_a_good_plugin_with_a_summary(site, tmp_path):
    out = tmp_path / "check.json"
    res = sptoc(site, "check-controller", "demo", "--json", str(out))
    assert res.returncode == 0, res.stderr
    doc = json.loads(out.read_text())
    assert doc["ok"] and doc["violations"] == [] and doc["points"] == 45  # 9 headings x 5 rates
    assert doc["ops_generic"] and doc["max_symbolic_diff"] == 0.0 and doc["step_us"] > 0
    assert "follows the protocol on 45 states" in res.stderr


def test_import_sptoc_imports_nothing_of_the_api_until_it_is_used():
    code = (
        "import sys, sptoc; print(sorted(m for m in sys.modules if m.startswith('sptoc')));"
        "sptoc.Controller; print('sptoc.controllers' in sys.modules)"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.stdout.split("\n")[:2] == ["['sptoc']", "True"], res.stderr


def test_every_public_name_resolves_and_says_its_contract():
    import sptoc

    for name in sptoc.__all__[1:]:
        value = getattr(sptoc, name)
        assert name in dir(sptoc) and (value.__doc__ or "").strip(), name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        sptoc.nope  # noqa: B018


@pytest.mark.slow
def test_bench_times_a_plugin_beside_sptoc(tmp_path):
    out = tmp_path / "bench.json"
    spec = f"{PKG / 'heading.py'}:MySPTOC"
    args = ("bench", "--controllers", spec, "--steps", "20000", "--repeats", "1")
    res = sptoc(None, *args, "--json", str(out))
    assert res.returncode == 0, res.stderr
    rows = json.loads(out.read_text())["rows"]
    assert list(rows) == ["sptoc", spec] and rows[spec]["fast_steps_per_s"] > 0
