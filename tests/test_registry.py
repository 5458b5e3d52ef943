"""sptoc.registry: the one list of plant and controller names, read by every user.

The entries are (module, class) names loaded on first use, so every entry point knows the same
controllers from a fresh interpreter, whatever it imported before, and nothing registers itself
by being imported.
"""

import subprocess
import sys

import pytest

from sptoc.controllers import Controller
from sptoc.errors import InputError
from sptoc.plants import Plant
from sptoc.registry import ALL_CONTROLLERS, CONTROLLERS, PEERS, PLANTS, TRIALS, lookup, title
from sptoc.scenarios import SCENARIOS, Scenario
from sptoc.verify import gap

#: the controllers the suite has: the paper's four, SYTOC beyond it (the compiled path), RATETOC
#: on trial (the compiled path, not in the default loops) and the NMPC peer (the reference path);
#: the order is that of --list and of every "choose one of"
NAMES = ["toc", "rtoc", "mc-adrc", "sptoc", "sytoc", "ratetoc", "nmpc"]


def test_users_read_the_registry():
    # the scenario check and the gap table know exactly the registered names
    for name in PLANTS:
        Scenario(plant=name, controller="toc").check()
    for name in ALL_CONTROLLERS:
        Scenario(controller=name).check()
    assert gap.PLANTS == tuple(PLANTS) and gap.CONTROLLERS == tuple(CONTROLLERS)
    assert {sc.plant for sc in SCENARIOS.values()} <= set(PLANTS)
    # each a one-line description, for `sptoc simulate --list`
    for entry in (*PLANTS.values(), *ALL_CONTROLLERS.values()):
        assert entry.description and "\n" not in entry.description


def test_every_entry_names_its_class():
    """Each (module, class) entry loads a class of the entry's name; the compiled-path
    controllers (and those on trial) are traceable and of the simulation layer, the peers are
    neither."""
    assert list(ALL_CONTROLLERS) == NAMES and set(PEERS) == {"nmpc"}
    for name, entry in PLANTS.items():
        assert issubclass(entry.cls, Plant) and entry.cls.name == name
    for name, entry in ALL_CONTROLLERS.items():
        assert issubclass(entry.cls, Controller) and entry.cls.name == name
        assert entry.cls.traceable == (name not in PEERS)
    for entry in (*PLANTS.values(), *CONTROLLERS.values(), *TRIALS.values()):
        assert not entry.module.startswith(("sptoc.verify", "sptoc.reproduction", "sptoc.cli"))


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(InputError, match="unknown controller 'pid'; choose one of: toc, rtoc"):
        lookup(CONTROLLERS, "controller", "pid")
    with pytest.raises(InputError, match="unknown plant 'tanker'; choose one of: nomoto, wl3"):
        Scenario(plant="tanker").check()


def test_the_reports_name_the_controllers_by_the_papers_acronyms():
    assert [title(c) for c in CONTROLLERS] == ["TOC", "RTOC", "MC-ADRC", "SPTOC", "SYTOC"]
    assert title("nmpc") == "NMPC"


def _fresh(*args: str, code: str | None = None) -> subprocess.CompletedProcess:
    """``sptoc ARGS`` (or the Python ``code``) in a fresh interpreter."""
    cli = "import sys; from sptoc.cli import main; sys.exit(main(sys.argv[1:]))"
    cmd = [sys.executable, "-c", code or cli, *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def _choices(stderr: str) -> list[str]:
    (line,) = stderr.splitlines()
    return line.split("choose one of: ")[1].split(", ")


@pytest.mark.slow
def test_every_entry_point_knows_the_same_controllers_from_a_fresh_interpreter(tmp_path):
    """`sptoc simulate --list`, the gap map's --controllers, the Monte-Carlo study's spec and
    `sptoc export` each name the same set, each in a fresh interpreter that imported nothing of
    the NMPC before; the export refuses the peer by name (it has no step to trace)."""
    listing = _fresh("simulate", "--list")
    assert listing.returncode == 0, listing.stderr
    rows = listing.stdout.split("controllers (--controller):\n")[1].split("scenarios")[0]
    assert [r.split()[0] for r in rows.splitlines()] == NAMES

    spec = tmp_path / "mc.toml"
    spec.write_text('scenario = "sptoc-3v"\nn = 1\n[grid]\ncontroller = ["bogus"]\n')
    for args in (
        ("simulate", "--controller", "bogus"),
        ("verify", "--map", "--controllers", "bogus", "--out", str(tmp_path / "map")),
        ("sweep", "--spec", str(spec), "--report", "--out", str(tmp_path / "mc")),
        ("export", "--controller", "bogus", "--lang", "c", "--out", str(tmp_path / "c")),
    ):
        proc = _fresh(*args)
        assert proc.returncode == 2 and _choices(proc.stderr) == NAMES, (args, proc.stderr)
    proc = _fresh("export", "--controller", "nmpc", "--lang", "c", "--out", str(tmp_path / "c"))
    assert proc.returncode == 2 and "reference path only" in proc.stderr
    assert _choices(proc.stderr) == NAMES[:-1]
    assert not [p for p in tmp_path.iterdir() if p.is_dir()], "no entry point started work"

    # the Python API: a scenario names the peer and builds it, nmpc loaded on that first use
    code = (
        "import sys; from sptoc.runsetup import build; from sptoc.scenarios import Scenario\n"
        "before = 'sptoc.verify.nmpc' in sys.modules\n"
        "su = build(Scenario(controller='nmpc', duration=1.0))\n"
        "print(before, type(su.controller).__module__, type(su.controller).__name__)"
    )
    proc = _fresh(code=code)
    assert proc.stdout.split() == ["False", "sptoc.verify.nmpc", "NMPC"], proc.stderr


def test_listing_imports_no_controller_and_no_casadi():
    """`sptoc simulate --list` reads the names only: no controller module, no simulation, no
    CasADi (the NMPC peer and the compiled path are imported on first use, not to list)."""
    code = (
        "import sys; from sptoc.cli import main; main(['simulate', '--list'])\n"
        "print(*[m in sys.modules for m in "
        "('sptoc.controllers', 'sptoc.verify.nmpc', 'sptoc.simulation', 'casadi')])"
    )
    proc = _fresh(code=code)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1].split() == ["False"] * 4
