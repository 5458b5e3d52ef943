"""sptoc.registry: the one list of plant and controller names, read by every user."""

import pytest

from sptoc.errors import InputError
from sptoc.registry import CONTROLLERS, PLANTS, lookup, title
from sptoc.scenarios import SCENARIOS, Scenario
from sptoc.verify import gap


def test_users_read_the_registry():
    # the scenario check and the gap table know exactly the registered names
    for name in PLANTS:
        Scenario(plant=name, controller="toc").check()
    for name in CONTROLLERS:
        Scenario(controller=name).check()
    assert gap.PLANTS == tuple(PLANTS) and gap.CONTROLLERS == tuple(CONTROLLERS)
    assert {sc.plant for sc in SCENARIOS.values()} <= set(PLANTS)
    # each a one-line description, for `sptoc simulate --list`
    for entry in (*PLANTS.values(), *CONTROLLERS.values()):
        assert entry.description and "\n" not in entry.description


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(InputError, match="unknown controller 'pid'; choose one of: toc, rtoc"):
        lookup(CONTROLLERS, "controller", "pid")
    with pytest.raises(InputError, match="unknown plant 'tanker'; choose one of: nomoto, wl3"):
        Scenario(plant="tanker").check()


def test_the_reports_name_the_controllers_by_the_papers_acronyms():
    import sptoc.verify.nmpc  # noqa: F401  (registers the NMPC peer)

    assert [title(c) for c in CONTROLLERS] == ["TOC", "RTOC", "MC-ADRC", "SPTOC", "SYTOC"]
    assert title("nmpc") == "NMPC"
