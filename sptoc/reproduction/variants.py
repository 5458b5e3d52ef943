"""The alternatives the register measures: every single-field alternative reading of
:mod:`sptoc.readings`, and the vehicle file's assumptions with theirs.

The WL-3 file (``sptoc/vehicles/wl3.toml``) decides three things the paper leaves out: the water
density, the knot of "2 kn", and the propeller's speed at 1 V. Each alternative vehicle is the
parsed :class:`~sptoc.vehicle.Vehicle` with that one assumption replaced
(``dataclasses.replace``), handed to the scenarios as a record: nothing is written to disk.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from sptoc import readings as RD
from sptoc.paper import paper
from sptoc.reproduction.records import Alternative
from sptoc.units import KNOT_EXACT_M_S
from sptoc.vehicle import Vehicle

#: Fresh water (kg/m^3), the alternative to the file's sea water.
FRESH_WATER_KG_M3 = 1000.0


@dataclass(frozen=True)
class ReadingAlternative:
    """An alternative reading: its register entry and the readings it is run under."""

    alternative: Alternative
    readings: RD.Readings


@dataclass(frozen=True)
class VehicleAlternative:
    """An assumption of the vehicle file, its alternative, and the vehicle under it."""

    field: str
    paper: str
    chosen: str
    alternative: str
    vehicle: Vehicle

    @property
    def key(self) -> Alternative:
        return Alternative("vehicle", self.field, self.alternative)


def reading_alternatives(base: RD.Readings = RD.PAPER) -> list[ReadingAlternative]:
    """Every single-field alternative to ``base``, in the register's order.

    Parameters
    ----------
    base : Readings
        The readings the alternatives depart from (default the paper's).

    Returns
    -------
    list of ReadingAlternative
        One per field and other value (:func:`sptoc.readings.alternatives`).
    """
    return [
        ReadingAlternative(Alternative("readings", field, value), readings)
        for field, value, readings in RD.alternatives(base)
    ]


def _stated(v: Vehicle, **si: float) -> dict:
    """The vehicle's entries as stated (``Vehicle.entries``), with ``si`` restated: rho and u0
    have one unit each, the SI one, so the variant's record reads as its file would."""
    return {**v.entries, **{k: replace(v.entries[k], value=x) for k, x in si.items()}}


def fresh_water(v: Vehicle) -> Vehicle:
    """The vehicle in fresh water (:data:`FRESH_WATER_KG_M3`), the alternative to sea water.

    Parameters
    ----------
    v : Vehicle
        The parsed vehicle.

    Returns
    -------
    Vehicle
        ``v`` with ``rho`` replaced, in its coefficients and its stated entries.
    """
    rho = FRESH_WATER_KG_M3
    return replace(v, coeffs={**v.coeffs, "rho": rho}, entries=_stated(v, rho=rho))


def paper_knot(v: Vehicle) -> float:
    """The file's knot (m/s): its u0 is the paper's cruising speed "2 kn".

    Parameters
    ----------
    v : Vehicle
        The parsed vehicle.

    Returns
    -------
    float
        u0 / the paper's cruising knots (``paper.toml`` ``[cases] cruise_kn``).
    """
    return v.u0 / paper().cases.cruise_kn


def exact_knot(v: Vehicle) -> Vehicle:
    """u0 = 2 exact knots, and each propeller speed in exact knots: the file's speeds are in
    its knot (:func:`paper_knot`).

    Parameters
    ----------
    v : Vehicle
        The parsed vehicle.

    Returns
    -------
    Vehicle
        ``v`` with u0 and the propeller's speeds rescaled to the exact knot (1852/3600 m/s).
    """
    kn = paper_knot(v)
    speeds = tuple(s / kn * KNOT_EXACT_M_S for s in v.propeller.speed_m_s)
    u0 = paper().cases.cruise_kn * KNOT_EXACT_M_S
    return replace(
        v, u0=u0, propeller=replace(v.propeller, speed_m_s=speeds), entries=_stated(v, u0=u0)
    )


def power_law(v: Vehicle) -> tuple[float, float]:
    """(p, u(V0)): the power law u ~ V^p through the two stated points of the propeller table
    (its last two entries, 3 V and 5 V), and the speed it gives at the first entry (1 V).

    Parameters
    ----------
    v : Vehicle
        A vehicle with a three-entry propeller table.

    Returns
    -------
    tuple of (float, float)
        The exponent p and the speed (m/s) at the first voltage.
    """
    (v0, v1, v2), (_, s1, s2) = v.propeller.volts, v.propeller.speed_m_s
    p = math.log(s2 / s1) / math.log(v2 / v1)
    return p, s1 * (v0 / v1) ** p


def power_law_first_speed(v: Vehicle) -> Vehicle:
    """The vehicle whose propeller's first speed is the power law's (:func:`power_law`).

    Parameters
    ----------
    v : Vehicle
        A vehicle with a three-entry propeller table.

    Returns
    -------
    Vehicle
        ``v`` with the table's first speed replaced.
    """
    _, u = power_law(v)
    speeds = (u, *v.propeller.speed_m_s[1:])
    return replace(v, propeller=replace(v.propeller, speed_m_s=speeds))


def vehicle_alternatives(v: Vehicle) -> list[VehicleAlternative]:
    """The vehicle file's assumptions (see ``sptoc/vehicles/wl3.toml``) and their alternatives.

    Parameters
    ----------
    v : Vehicle
        The parsed vehicle (WL-3).

    Returns
    -------
    list of VehicleAlternative
        Each assumption's alternative as a vehicle built from ``v`` by ``dataclasses.replace``.
    """
    p, u1 = power_law(v)
    return [
        VehicleAlternative(
            "rho",
            "Water density not stated.",
            f"{v.rho:g} kg/m^3 (sea water)",
            f"{FRESH_WATER_KG_M3:g} kg/m^3 (fresh water)",
            fresh_water(v),
        ),
        VehicleAlternative(
            "knot",
            "'2 kn' cruising speed at 3 V.",
            f"2 kn = {v.u0:g} m/s (1 kn = {paper_knot(v):g} m/s)",
            f"the exact knot: 2 kn = {exact_knot(v).u0:.4f} m/s, and the "
            "propeller table in exact knots (1, 2, 4 kn)",
            exact_knot(v),
        ),
        VehicleAlternative(
            "propeller_1v",
            "Speed at 1 V not stated.",
            f"1 V -> 1 kn = {v.propeller.speed_m_s[0]:g} m/s (from Table 8's time ratios)",
            f"power law through the stated points, u ~ V^{p:.3f}: 1 V -> {u1:.3f} m/s",
            power_law_first_speed(v),
        ),
    ]
