"""Plot of an optimum beside the controllers' trajectories on the same plant (matplotlib, Agg).

Four panels against the time from the setpoint change: heading error psi_e = psi_d - psi,
yaw rate r, rudder delta, and the phase plane (psi_e, r) with the time-optimal switching curve
l_T (15) of the plant's Nomoto (K, T) (the exact one on the Nomoto plant, the (38) model's on
WL-3) and, for the adjusting metric, the 2 % band.
"""

from __future__ import annotations

import numpy as np

from sptoc.units import deg
from sptoc.verify.gap import CONTROLLERS
from sptoc.verify.optimum import Optimum


def plot_optimum(
    opt: Optimum, scenario, path: str, controllers=CONTROLLERS, title: str | None = None
) -> None:
    """The figure of the module doc; ``title`` names the plant (default: the model's name)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sptoc import metrics as M
    from sptoc.laws.toc import switching_curve
    from sptoc.ops import NUMPY
    from sptoc.simulation import simulate

    model, tr = opt.model, opt.refined
    horizon = max(10.0, 1.5 * float(np.sum(tr.durations)))
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    (a_psi, a_r), (a_d, a_ph) = ax
    psi_e = deg(model.psi_e(tr.x))
    r = deg(tr.x[model.rate])
    rudder = deg(model.rudder_at_nodes(tr.x, tr.u))
    # the counted phases (the optimum) solid; the band phase of adjusting/settle (any rudder
    # that keeps the band until rest will do: not unique) thin and dashed
    k = int(np.sum([ph.intervals for ph in tr.phases if ph.counted]))
    parts = (
        (
            slice(0, k + 1),
            {
                "color": "k",
                "lw": 2.2,
                "zorder": 5,
                "label": f"optimum ({opt.metric}, {opt.tf:.3f} s)",
            },
        ),
        (
            slice(k, None),
            {
                "color": "k",
                "lw": 1.0,
                "ls": "--",
                "zorder": 5,
                "label": "optimum, phase 2: kept in the band (not unique)",
            },
        ),
    )
    for sl, style in parts:
        if tr.t[sl].size < 2:
            continue
        a_psi.plot(tr.t[sl], psi_e[sl], **style)
        a_r.plot(tr.t[sl], r[sl], **style)
        if model.rudder is None:
            a_d.step(tr.t[sl], rudder[sl], where="post", **style)
        else:
            a_d.plot(tr.t[sl], rudder[sl], **style)
        a_ph.plot(psi_e[sl], r[sl], **style)
    for ctrl in controllers:
        sc = scenario.with_(sweep=(), controller=ctrl, disturbance=False)
        res = simulate(sc.with_(duration=sc.t_step + horizon), path="fast")
        w = slice(res.k_step, res.k_end)
        t = res.t[w] - res.t[res.k_step]
        err = -deg(M.heading_error(res.psi[w], res.psi_d[w]))
        thin = {"lw": 0.9, "alpha": 0.85, "label": ctrl}
        a_psi.plot(t, err, **thin)
        a_r.plot(t, deg(res.r[w]), **thin)
        a_d.plot(t, deg(res.delta[w]), **thin)
        a_ph.plot(err, deg(res.r[w]), **thin)
    K, T = model.nomoto_KT
    rr = np.linspace(-1.2, 1.2, 400) * K * model.delta_max
    a_ph.plot(
        deg(switching_curve(NUMPY, rr, K, T, model.delta_max)),
        deg(rr),
        "--",
        color="grey",
        lw=1.0,
        label="switching curve $l_T$ (15)",
    )
    if opt.metric != "rest":
        for a in (a_psi, a_ph):
            (a.axhline if a is a_psi else a.axvline)(deg(model.band), color="grey", lw=0.6, ls=":")
            (a.axhline if a is a_psi else a.axvline)(-deg(model.band), color="grey", lw=0.6, ls=":")
    a_psi.set(
        xlabel="time from the step (s)", ylabel=r"heading error $\psi_e$ (deg)", xlim=(0, horizon)
    )
    a_r.set(xlabel="time from the step (s)", ylabel="yaw rate r (deg/s)", xlim=(0, horizon))
    a_d.set(xlabel="time from the step (s)", ylabel=r"rudder $\delta$ (deg)", xlim=(0, horizon))
    a_ph.set(xlabel=r"heading error $\psi_e$ (deg)", ylabel="yaw rate r (deg/s)")
    lim = 1.1 * max(abs(deg(model.step)), 1e-9)
    a_ph.set_xlim(-0.1 * lim, lim) if model.step > 0 else a_ph.set_xlim(-lim, 0.1 * lim)
    for a in ax.flat:
        a.grid(True, lw=0.3)
    a_psi.legend(fontsize=8)
    a_ph.legend(fontsize=7, loc="best")
    fig.suptitle(
        f"{title or model.plant}: {deg(model.step):g} deg step, optimum ({opt.metric}) and the "
        "controllers on the same plant"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
