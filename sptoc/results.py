"""A simulation's result: the sampled arrays, their metrics, and export to JSON, CSV and NPZ.

Arrays are SI (rad, rad/s, m/s) and sampled at the controller's instants ``t_k = k Ts``,
k = 0..n: ``psi``, ``r``, ``u`` are the plant's state at t_k, ``delta`` the rudder applied over
[t_k, t_k+1) (clipped to +-delta_max), ``psi_d`` the target, ``signals`` the controller's
internal signals at t_k (the estimates it used for that sample's rudder, the fuzzy weights).

The JSON and CSV exports speak degrees (the report boundary, converted by :mod:`sptoc.units`);
NPZ keeps SI. A metric that is undefined in the run is ``None`` (JSON null) with its reason under
``undefined``; never NaN.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from sptoc import metrics as M
from sptoc.scenarios import Scenario
from sptoc.units import deg

if TYPE_CHECKING:
    from sptoc.runsetup import Setup

#: The sampled rows of every run, before the controller's signals (the compiled path's log).
ROWS = ("psi", "r", "delta", "u", "psi_d")

#: The metrics of :meth:`Result.metrics`, in order.
METRIC_KEYS = (
    "adjusting_time_s",
    "overshoot_deg",
    "first_reversal_s",
    "first_reversal_psi_e_deg",
    "first_reversal_r_deg_s",
    "settle_to_rest_s",
    "rudder_effort",
    "rudder_reversals",
    "disturbance_peak_deg",
)
#: Units of the controllers' signals: (CSV/JSON suffix, SI -> report conversion).
SIGNAL_UNITS = {
    "r_hat": ("deg_s", deg),
    "f_hat": ("deg_s2", deg),
    "w_pd": ("", None),
    "w_rt": ("", None),
    "v_hat": ("m_s", None),
    "d_hat": ("deg_s2", deg),
    "phase": ("", None),
    "braking_distance": ("deg", deg),
    "t_a_plan": ("s", None),
    "solve_s": ("s", None),
}


@dataclass
class Result:
    scenario: Scenario
    t: np.ndarray
    psi: np.ndarray
    r: np.ndarray
    delta: np.ndarray
    u: np.ndarray
    psi_d: np.ndarray
    signals: dict[str, np.ndarray]
    #: the plant's parameters (Plant.describe()) and the controller's name
    plant: dict = field(default_factory=dict)
    #: the setpoint change (rad, wrapped to (-pi, pi])
    step: float = 0.0
    #: sample index of the setpoint change and the end (exclusive) of the step-response window
    k_step: int = 0
    k_end: int = 0
    #: sample index of the disturbance's onset (None: no disturbance in the run)
    k_dist: int | None = None
    path: str = "reference"
    elapsed_s: float = 0.0

    @classmethod
    def from_setup(
        cls,
        setup: Setup,
        rows: Mapping[str, np.ndarray],
        signals: Mapping[str, np.ndarray],
        path: str,
        elapsed_s: float,
    ) -> Result:
        """The Result of a run of ``setup`` on either path: its :data:`ROWS` and the
        controller's ``signals`` at t_k = k Ts, k = 0..n.

        Parameters
        ----------
        setup : Setup
            The run that was simulated.
        rows : mapping of str to numpy.ndarray
            Each of :data:`ROWS` (SI units), n + 1 samples.
        signals : mapping of str to numpy.ndarray
            The controller's logged signals, n + 1 samples each.
        path : str
            The path that ran it (``"reference"`` or ``"fast"``).
        elapsed_s : float
            Its wall time (s).

        Returns
        -------
        Result
            The one record both paths return.
        """
        return cls(
            scenario=setup.scenario,
            t=np.arange(setup.n + 1) * setup.ts,
            **{name: rows[name] for name in ROWS},
            signals=dict(signals),
            plant=dict(setup.plant.describe(), controller=setup.controller.name),
            step=setup.step,
            k_step=setup.k_step,
            k_end=setup.k_end,
            k_dist=setup.k_dist,
            path=path,
            elapsed_s=elapsed_s,
        )

    def diverged_at(self) -> float | None:
        """The first instant (s) at which the heading, yaw rate or rudder is not finite (the
        run diverged), or None.

        Returns
        -------
        float or None
            The first such sample's time, None when every sample is finite.
        """
        bad = ~(np.isfinite(self.psi) & np.isfinite(self.r) & np.isfinite(self.delta))
        return float(self.t[int(np.argmax(bad))]) if bad.any() else None

    def metrics(self) -> dict:
        """The run's metrics, keyed as in the JSON (degrees), with ``undefined`` reasons; every
        metric undefined, with the reason, when the run diverged.

        Returns
        -------
        dict
            :data:`METRIC_KEYS` (each a float, an int or None) and ``undefined`` (metric ->
            why it is None), measured on the step-response window from the setpoint change.
        """
        t_bad = self.diverged_at()
        if t_bad is not None:
            why = f"the run diverged: its state is not finite from t = {t_bad:g} s"
            return {**{k: None for k in METRIC_KEYS}, "undefined": dict.fromkeys(METRIC_KEYS, why)}
        w = slice(self.k_step, self.k_end)
        t, r, d = self.t[w], self.r[w], self.delta[w]
        err = M.heading_error(self.psi[w], self.psi_d[w])
        step = self.step
        band = M.BAND * abs(step)
        t_step = float(self.t[self.k_step])
        t_end = float(self.t[self.k_end - 1])
        why = {}
        adj = M.adjusting_time(t, err, band, t_step)
        if adj is None:
            why["adjusting_time_s"] = (
                f"|psi - psi_d| is above 2 % of the step at the end of "
                f"the step window (t = {t_end:g} s): no settling in the run"
            )
        rev_t, rev_k = M.first_reversal(t, d, t_step)
        if rev_t is None:
            why["first_reversal_s"] = "the rudder never changes sign after the step"
        rest = M.settle_to_rest(t, err, r, band, t_step)
        if rest is None:
            why["settle_to_rest_s"] = (
                f"heading or yaw rate outside its 2 % band at the end of "
                f"the step window (t = {t_end:g} s)"
            )
        out = {
            "adjusting_time_s": adj,
            "overshoot_deg": deg(M.overshoot(err, np.sign(step))),
            "first_reversal_s": rev_t,
            "first_reversal_psi_e_deg": None if rev_k is None else float(-deg(err[rev_k])),
            "first_reversal_r_deg_s": None if rev_k is None else float(deg(r[rev_k])),
            "settle_to_rest_s": rest,
            "rudder_effort": deg(M.rudder_effort(d, float(self.scenario.ts))),
            "rudder_reversals": M.rudder_reversals(d),
            "disturbance_peak_deg": None,
        }
        if rev_k is None:
            for key in ("first_reversal_psi_e_deg", "first_reversal_r_deg_s"):
                why[key] = why["first_reversal_s"]
        if self.k_dist is not None:
            after = M.heading_error(self.psi[self.k_dist :], self.psi_d[self.k_dist :])
            out["disturbance_peak_deg"] = deg(M.disturbance_peak(after))
        else:
            why["disturbance_peak_deg"] = "no disturbance in the run"
        out["undefined"] = why
        return out

    def to_json_dict(self) -> dict:
        """Metrics (top level), the run's inputs and the plant's parameters."""
        return {
            "scenario": self.scenario.name,
            "label": self.scenario.label,
            **self.metrics(),
            "units": {"rudder_effort": "deg s"},
            "inputs": self.scenario.to_dict(),
            "plant_parameters": self.plant,
            "path": self.path,
            "n_samples": int(self.t.size),
            "elapsed_s": self.elapsed_s,
        }

    def columns(self) -> dict[str, np.ndarray]:
        """Report columns (degrees), name -> array, in CSV order.

        Returns
        -------
        dict of str to numpy.ndarray
            ``t_s``, ``psi_deg``, ``psi_d_deg``, ``r_deg_s``, ``delta_deg``, ``u_m_s``, then each
            controller signal with its unit's suffix (:data:`SIGNAL_UNITS`).
        """
        cols = {
            "t_s": self.t,
            "psi_deg": deg(self.psi),
            "psi_d_deg": deg(self.psi_d),
            "r_deg_s": deg(self.r),
            "delta_deg": deg(self.delta),
            "u_m_s": self.u,
        }
        for name, arr in self.signals.items():
            suffix, conv = SIGNAL_UNITS.get(name, ("", None))
            cols[f"{name}_{suffix}" if suffix else name] = conv(arr) if conv else arr
        return cols

    def to_csv(self, path) -> None:
        """Write :meth:`columns` as CSV (a header line, ``%.10g`` values).

        Parameters
        ----------
        path : str or Path
            The file; its folder is created when missing.
        """
        cols = self.columns()
        data = np.column_stack(list(cols.values()))
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")

    def to_npz(self, path) -> None:
        """Write the SI arrays plus the JSON summary under ``meta`` as a compressed NPZ.

        Parameters
        ----------
        path : str or Path
            The file; its folder is created when missing.
        """
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(
            path,
            t=self.t,
            psi=self.psi,
            r=self.r,
            delta=self.delta,
            u=self.u,
            psi_d=self.psi_d,
            **{f"signal_{k}": v for k, v in self.signals.items()},
            meta=np.array(json.dumps(self.to_json_dict(), allow_nan=False)),
        )
