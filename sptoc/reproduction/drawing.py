"""The paper's figures that show data (Figs. 4, 7-17), drawn from this suite's own numbers.

Every function takes results computed elsewhere (simulation results, optimum trajectories,
controller parameters) and returns a matplotlib Figure; :func:`save` writes PNG (150 dpi) and
SVG. Curves come from the generated laws (switching curves, memberships), never from formulas
typed here. Panels are labelled (a), (b), ... as in the paper's captions, with units on every
axis; angles are shown in degrees.

No global state: figures are :class:`matplotlib.figure.Figure` objects (no pyplot, no backend
chosen at import), and :data:`STYLE` applies only inside :func:`styled`, around the drawing and
the saving of a figure.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from sptoc import ops as O
from sptoc.reproduction.records import FigureDescription, Panel
from sptoc.units import deg

DPI = 150
COLORS = {
    "sptoc": "#c0392b",
    "mc-adrc": "#2471a3",
    "toc": "#117a65",
    "rtoc": "#7d3c98",
    "optimum": "#e67e22",
    "reference": "#7f8c8d",
    "sytoc": "#b7950b",
}
#: The figures' matplotlib settings (applied by :func:`styled`, never to the process).
STYLE = {
    "figure.dpi": DPI,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "font.size": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 8,
    "svg.hashsalt": "sptoc",
    "svg.fonttype": "none",
}

#: Samples drawn per line at most: a 1 ms run has 200 000, which would make every SVG slow to
#: write and to open.
MAX_POINTS = 4000


@contextmanager
def styled():
    """:data:`STYLE` for the figures drawn and saved inside the block.

    Returns
    -------
    contextlib.AbstractContextManager
        A block inside which matplotlib's rc parameters are :data:`STYLE`.
    """
    with mpl.rc_context(STYLE):
        yield


def _line(ax, x, y, *args, **kw):
    """``ax.plot`` of a sampled signal, thinned to :data:`MAX_POINTS` by keeping the minimum and
    the maximum of each bin (spikes and chattering stay visible; nothing is interpolated)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = y.size
    if n > MAX_POINTS:
        bins = MAX_POINTS // 2
        edges = np.linspace(0, n, bins + 1).astype(int)
        idx = []
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            seg = y[a:b]
            idx += sorted({a + int(np.argmin(seg)), a + int(np.argmax(seg))})
        idx = np.asarray(idx)
        x, y = x[idx], y[idx]
    return ax.plot(x, y, *args, **kw)


def describe(fig) -> FigureDescription:
    """What a figure shows, for results.json (and the tests): each visible panel's title and
    axis labels.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A drawn figure.

    Returns
    -------
    FigureDescription
        Its suptitle and each visible panel's title and axis labels.
    """
    return FigureDescription(
        title=fig.get_suptitle(),
        panels=[
            Panel(ax.get_title(loc="left") or ax.get_title(), ax.get_xlabel(), ax.get_ylabel())
            for ax in fig.axes
            if ax.get_visible()
        ],
    )


def save(fig, out_dir: Path, stem: str) -> list[Path]:
    """Write ``stem.png`` (150 dpi) and ``stem.svg`` (call it inside :func:`styled`); returns
    the paths.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    out_dir : Path
        The folder.
    stem : str
        The files' name without extension.

    Returns
    -------
    list of Path
        The PNG and the SVG written.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / f"{stem}.png", out_dir / f"{stem}.svg"]
    fig.savefig(paths[0], dpi=DPI, bbox_inches="tight", metadata={"Software": None})
    fig.savefig(paths[1], bbox_inches="tight", metadata={"Date": None, "Creator": None})
    return paths


def _grid(n: int, title: str, ncols: int = 2, size=(9.0, 2.6)):
    nrows = (n + ncols - 1) // ncols
    fig = Figure(figsize=(size[0], size[1] * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    fig.suptitle(title, fontsize=10)
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def _label(ax, i: int, text: str):
    ax.set_title(f"({'abcdefgh'[i]}) {text}", loc="left")


def _window(result, before=5.0, after=None):
    """Time window around the setpoint change (the paper's plots centre on it)."""
    sc = result.scenario
    t0 = max(0.0, sc.t_step - before)
    t1 = sc.duration if after is None else min(sc.duration, sc.t_step + after)
    return t0, t1


def _plot_runs(ax, runs, key, label_fmt, scale=deg, window=None):
    for name, res in runs.items():
        y = (
            scale(getattr(res, key))
            if key in ("psi", "r", "delta", "psi_d")
            else scale(res.signals[key])
        )
        _line(ax, res.t, y, label=label_fmt(name), color=COLORS.get(name), lw=1.2)
    if window:
        ax.set_xlim(*window)
    ax.set_xlabel("time t (s)")


def _heading_panel(ax, runs, window, i=0):
    first = next(iter(runs.values()))
    _line(ax, first.t, deg(first.psi_d), "k--", lw=0.9, label="desired $\\psi_d$")
    target, band = deg(first.psi_d[-1]), 0.02 * abs(deg(first.step))
    ax.axhspan(target - band, target + band, color="#abebc6", alpha=0.5, lw=0, label="2 % band")
    _plot_runs(ax, runs, "psi", str, window=window)
    ax.set_ylabel("heading $\\psi$ (deg)")
    _label(ax, i, "Heading angle response")
    ax.legend(loc="lower left", bbox_to_anchor=(0.06, 0.02))
    _band_inset(ax, runs, target, band)


def _band_inset(ax, runs, target, band):
    """A zoom on the entry into the 2 % band, where the controllers differ (and the metric is)."""
    first = next(iter(runs.values()))
    t_step = first.scenario.t_step
    times = [r.metrics()["adjusting_time_s"] for r in runs.values()]
    times = [t for t in times if t is not None]
    if not times:
        return
    t0, t1 = t_step + 0.6 * min(times), t_step + 1.3 * max(times)
    ins = ax.inset_axes([0.5, 0.1, 0.47, 0.5])
    ins.axhspan(target - band, target + band, color="#abebc6", alpha=0.5, lw=0)
    for name, res in runs.items():
        m = (res.t >= t0) & (res.t <= t1)
        _line(ins, res.t[m], deg(res.psi[m]), color=COLORS.get(name), lw=1.2)
    ins.axhline(target, color="k", ls="--", lw=0.8)
    ins.set_xlim(t0, t1)
    ins.set_ylim(target - 6 * band, target + 2 * band)
    ins.tick_params(labelsize=7)
    ins.xaxis.set_major_locator(MaxNLocator(4))
    ins.set_title("entry into the 2 % band", fontsize=7)


def _rudder_panel(ax, runs, window, i=1):
    _plot_runs(ax, runs, "delta", str, window=window)
    ax.set_ylabel("rudder $\\delta$ (deg)")
    _label(ax, i, "Output of control signal")
    ax.legend()


# --- Figures from the laws ---------------------------------------------------------------


def fig04_switching_curve(K, T, delta_max, trajectories=()):
    """Fig. 4: the time-optimal switching curve l_T = l1 + l2 (15) and the regions S+ / S-.

    Parameters
    ----------
    K, T : float
        Nomoto gain (1/s) and time constant (s) of (38).
    delta_max : float
        Rudder limit (rad).
    trajectories : mapping, optional
        Legend -> (psi_e, r) arrays (rad, rad/s) drawn on the phase plane.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    from sptoc.laws import toc

    a = K * delta_max
    r = np.linspace(-0.98 * a, 0.98 * a, 801)
    psi = toc.switching_curve(O.NUMPY, r, K, T, delta_max)
    fig, (ax,) = _grid(
        1, "Fig. 4  Switching curve of time-optimal control", ncols=1, size=(6.0, 4.2)
    )
    ax.plot(
        deg(psi[r <= 0]),
        deg(r[r <= 0]),
        color=COLORS["toc"],
        lw=2,
        label="$l_1$ ($\\delta=+\\delta_{max}$)",
    )
    ax.plot(
        deg(psi[r >= 0]),
        deg(r[r >= 0]),
        color=COLORS["rtoc"],
        lw=2,
        label="$l_2$ ($\\delta=-\\delta_{max}$)",
    )
    span = 3.0 * max(
        abs(deg(psi)).max(), 1.0
    )  # a few times the curve's extent: both regions visible
    ax.fill_betweenx(
        deg(r),
        deg(psi),
        span * 1.2,
        color="#f5b7b1",
        alpha=0.35,
        label="$S^+$: $\\delta=+\\delta_{max}$",
    )
    ax.fill_betweenx(
        deg(r),
        -span * 1.2,
        deg(psi),
        color="#aed6f1",
        alpha=0.35,
        label="$S^-$: $\\delta=-\\delta_{max}$",
    )
    for name, (pe, rr) in dict(trajectories).items():
        _line(ax, deg(pe), deg(rr), color=COLORS.get(name, "k"), lw=1, ls="--", label=name)
    ax.set_xlim(-span * 1.2, span * 1.2)
    ax.set_xlabel("heading error $\\psi_e = x_1$ (deg)")
    ax.set_ylabel("yaw rate $r = x_2$ (deg/s)")
    ax.legend(loc="upper left")
    return fig


def fig07_rtoc_regions(b, T, delta_max, gamma, unit_scale=1.0):
    """Fig. 7: RTOC regions S+, S-, U of (32) around the shifted switching curve f_s (31).

    ``unit_scale`` converts radians to the controller's unit (1 for rad, 180/pi for deg): the
    slab is |gamma (f_s(r) + psi_e)| <= 1 in that unit.

    Parameters
    ----------
    b : float
        b0 = K0/T0 (1/s^2).
    T : float
        T0 (s).
    delta_max : float
        Rudder limit (rad).
    gamma : float
        Table 7's gamma.
    unit_scale : float
        Radians to the controller's unit.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    from sptoc.laws import rtoc

    a = b * T * delta_max
    r = np.linspace(-0.98 * a, 0.98 * a, 801)
    r = r[np.abs(r) > 1e-6 * a]
    fs = rtoc.f_s(O.NUMPY, r * unit_scale, b, T, delta_max * unit_scale, gamma) / unit_scale
    width = 1.0 / (gamma * unit_scale)
    fig, (ax,) = _grid(1, "Fig. 7  Operating regions of RTOC", ncols=1, size=(6.0, 4.2))
    for side in (r < 0, r > 0):
        ax.plot(deg(-fs[side]), deg(r[side]), color="k", lw=1.5)
        ax.fill_betweenx(
            deg(r[side]), deg(-fs[side] - width), deg(-fs[side] + width), color="#f9e79f", alpha=0.8
        )
    ax.plot([], [], color="k", label="$\\psi_e = -f_s(r)$")
    ax.fill_between([], [], color="#f9e79f", label="unsaturated region $U$")
    ax.text(0.75, 0.2, "$S^+$", transform=ax.transAxes, fontsize=12)
    ax.text(0.2, 0.8, "$S^-$", transform=ax.transAxes, fontsize=12)
    ax.set_xlabel("heading error $\\psi_e$ (deg)")
    ax.set_ylabel("yaw rate $r$ (deg/s)")
    ax.legend(loc="upper left")
    return fig


def fig09_10_memberships(peaks_psi, peaks_r, shoulder: bool):
    """Figs. 9-10: input membership functions of psi_e and r^, and the output singletons.

    Parameters
    ----------
    peaks_psi, peaks_r : tuple of float
        The membership peaks (X1, X2) of psi_e and r^ (Sec. III-C).
    shoulder : bool
        The outer memberships as shoulders (else triangles).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    from sptoc.laws import fuzzy

    x = np.linspace(-1, 1, 801)
    fig, axes = _grid(3, "Figs. 9-10  Fuzzy membership functions", ncols=3, size=(11.0, 3.0))
    names = ("NB", "NS", "Z", "PS", "PB")
    for i, (ax, (p1, p2), var) in enumerate(
        zip(axes, (peaks_psi, peaks_r), ("\\psi_e/\\psi_{e0}", "\\hat r/r_{max}"), strict=False)
    ):
        mus = fuzzy.memberships(O.NUMPY, x, p1, p2, 1.0 if shoulder else 0.0)
        for name, mu in zip(names, mus, strict=True):
            ax.plot(x, np.broadcast_to(mu, x.shape), lw=1.4, label=name)
        ax.set_xlabel(f"${var}$ (normalised, -)")
        ax.set_ylabel("membership degree (-)")
        _label(ax, i, f"Input ${var.split('/')[0]}$")
        ax.legend(ncol=5, loc="lower center", bbox_to_anchor=(0.5, 1.08), frameon=False)
    ax = axes[2]
    for name, c in (("Z", 0.0), ("S", 0.5), ("B", 1.0)):
        ax.stem([c], [1.0], basefmt=" ", label=name)
        ax.annotate(name, (c, 1.03), ha="center")
    ax.set_xlim(-0.1, 1.1)
    ax.set_ylim(0, 1.15)
    ax.set_xlabel("strength coefficient $\\omega_{PD}$, $\\omega_{RT}$ (-)")
    ax.set_ylabel("membership degree (-)")
    _label(ax, 2, "Output singletons (Fig. 10)")
    return fig


# --- Figures from simulations -----------------------------------------------------------


def fig08_phase_loci(runs, psi_pd=None):
    """Fig. 8: phase loci (psi_e, r) of ADRC and PTOC with the PD region |psi_e| <= psi_PD.

    Parameters
    ----------
    runs : dict of str to Result
        Legend -> run.
    psi_pd : float, optional
        The PD region's half-width (rad).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig, (ax,) = _grid(1, "Fig. 8  Phase loci of MC-ADRC and SPTOC", ncols=1, size=(6.0, 4.2))
    for name, res in runs.items():
        m = res.t >= res.scenario.t_step
        _line(
            ax,
            deg(res.psi_d[m] - res.psi[m]),
            deg(res.r[m]),
            color=COLORS.get(name),
            lw=1.3,
            label=name,
        )
    if psi_pd:
        ax.axvspan(-deg(psi_pd), deg(psi_pd), color="#d5f5e3", alpha=0.6, label="PD control region")
    ax.set_xlabel("heading error $\\psi_e$ (deg)")
    ax.set_ylabel("yaw rate $r$ (deg/s)")
    ax.legend()
    return fig


def fig11_toc(result, optimum=None, K=None, T=None, delta_max=None):
    """Fig. 11: TOC on the Nomoto model: heading, yaw rate, rudder, phase locus (+ the optimum,
    a :class:`~sptoc.reproduction.records.Trajectory`).

    Parameters
    ----------
    result : Result
        The TOC run on the Nomoto model.
    optimum : Trajectory, optional
        The optimum's trajectory.
    K, T, delta_max : float, optional
        Nomoto K (1/s), T (s) and the rudder limit (rad) for the switching curve.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig, axes = _grid(4, "Fig. 11  TOC on the first-order Nomoto model")
    window = _window(result, before=2.0, after=10.0)
    runs = {"toc": result}
    _heading_panel(axes[0], runs, window)
    _plot_runs(axes[1], runs, "r", str, window=window)
    axes[1].set_ylabel("yaw rate $r$ (deg/s)")
    _label(axes[1], 1, "Angular velocity response")
    _plot_runs(axes[2], runs, "delta", str, window=window)
    axes[2].set_ylabel("rudder $\\delta$ (deg)")
    _label(axes[2], 2, "Output of control signal")
    ax = axes[3]
    m = result.t >= result.scenario.t_step
    _line(
        ax,
        deg(result.psi_d[m] - result.psi[m]),
        deg(result.r[m]),
        color=COLORS["toc"],
        lw=1.4,
        label="TOC",
    )
    if K is not None:
        from sptoc.laws import toc

        a = K * delta_max
        r = np.linspace(-0.99 * a, 0.99 * a, 401)
        ax.plot(
            deg(toc.switching_curve(O.NUMPY, r, K, T, delta_max)),
            deg(r),
            "k:",
            lw=1,
            label="switching curve $l_T$",
        )
    if optimum is not None:
        t0 = result.scenario.t_step
        for i, key in ((0, "psi"), (1, "r"), (2, "delta")):
            _line(
                axes[i],
                t0 + optimum.t,
                deg(getattr(optimum, key)) + (deg(result.psi[0]) if key == "psi" else 0.0),
                color=COLORS["optimum"],
                lw=0.9,
                ls="--",
                label="optimum (OCP)",
            )
            axes[i].legend()
        ax.plot(
            deg(optimum.psi_e),
            deg(optimum.r),
            color=COLORS["optimum"],
            lw=0.9,
            ls="--",
            label="optimum (OCP)",
        )
    ax.set_xlabel("heading error $\\psi_e$ (deg)")
    ax.set_ylabel("yaw rate $r$ (deg/s)")
    _label(ax, 3, "Phase locus")
    ax.legend()
    return fig


def fig12_mcadrc_perturbed(runs):
    """Fig. 12: MC-ADRC with +-30 % perturbation: heading, rudder, r vs r^, disturbance estimate.

    Parameters
    ----------
    runs : dict of str to Result
        Legend -> run (nominal and perturbed).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig, axes = _grid(4, "Fig. 12  MC-ADRC with parameter perturbation (3 V)")
    nominal = runs.get("nominal", next(iter(runs.values())))
    window = (nominal.scenario.t_step - 5.0, nominal.scenario.duration)
    colors = ("#2471a3", "#e67e22", "#27ae60")
    first = next(iter(runs.values()))
    _line(axes[0], first.t, deg(first.psi_d), "k--", lw=0.9, label="desired")
    for (name, res), c in zip(runs.items(), colors, strict=True):
        _line(axes[0], res.t, deg(res.psi), color=c, lw=1.2, label=name)
        _line(axes[1], res.t, deg(res.delta), color=c, lw=1.0, label=name)
        _line(axes[3], res.t, deg(res.signals["f_hat"]), color=c, lw=1.0, label=name)
    _line(axes[2], nominal.t, deg(nominal.r), color="k", lw=1.4, label="actual $r$")
    _line(
        axes[2],
        nominal.t,
        deg(nominal.signals["r_hat"]),
        color="#e74c3c",
        lw=1.0,
        ls="--",
        label="estimated $\\hat r$",
    )
    ylabels = (
        "heading $\\psi$ (deg)",
        "rudder $\\delta$ (deg)",
        "yaw rate (deg/s)",
        "$\\hat f$ (deg/s$^2$)",
    )
    titles = (
        "Heading angle response",
        "Output of control signal",
        "Actual and estimated angular velocity ($\\tilde b=b_0$, $\\tilde T=T_0$)",
        "Estimate of total disturbances",
    )
    for i, ax in enumerate(axes):
        ax.set_xlim(*window)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel(ylabels[i])
        _label(ax, i, titles[i])
        ax.legend()
    return fig


def fig_heading_rudder(runs, title, weights=False, rate=False):
    """Figs. 13-17: heading and rudder of several runs; optionally yaw rate and fuzzy weights.

    Parameters
    ----------
    runs : dict of str to Result
        Legend -> run.
    title : str
        The figure's title.
    weights : bool
        Add the fuzzy strength coefficients' panel.
    rate : bool
        Add the yaw rate's panel.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    n = 2 + int(rate) + int(weights)
    fig, axes = _grid(n, title)
    first = next(iter(runs.values()))
    window = _window(first)
    _heading_panel(axes[0], runs, window)
    _rudder_panel(axes[1], runs, window)
    i = 2
    if rate:
        _plot_runs(axes[i], runs, "r", str, window=window)
        axes[i].set_ylabel("yaw rate $r$ (deg/s)")
        _label(axes[i], i, "Angular velocity response")
        axes[i].legend()
        i += 1
    if weights:
        for name, res in runs.items():
            if "w_pd" in res.signals:
                _line(
                    axes[i], res.t, res.signals["w_pd"], lw=1.2, label=f"$\\omega_{{PD}}$ ({name})"
                )
                _line(
                    axes[i],
                    res.t,
                    res.signals["w_rt"],
                    lw=1.2,
                    ls="--",
                    label=f"$\\omega_{{RT}}$ ({name})",
                )
        axes[i].set_xlim(first.scenario.t_step - 2.0, first.scenario.t_step + 25.0)
        axes[i].set_xlabel("time t (s)")
        axes[i].set_ylabel("strength coefficient (-)")
        _label(axes[i], i, "Strength coefficients of controllers")
        axes[i].legend()
    return fig


#: How long after the step the real-rudder figures show (s): the slowest optimum (2.5 deg/s)
#: takes about 15 s.
REAL_RUDDER_WINDOW_S = 30.0


def fig_real_rudder(rows, title):
    """A real rudder: one row per rudder rate limit, heading (left) and rudder (right) of the
    rate-limited optimum (black, dashed) beside each controller's run; time from the step.
    ``rows``: (title, optimum Trajectory or None, {controller: Result}).

    Parameters
    ----------
    rows : list of tuple
        (title, optimum Trajectory or None, {controller: Result}) per rate limit.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig = Figure(figsize=(9.0, 2.2 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), 2, squeeze=False, sharex=True)
    fig.suptitle(title, fontsize=10)
    for i, (name, optimum, runs) in enumerate(rows):
        head, rud = axes[i]
        for controller, res in runs.items():
            t = res.t - res.scenario.t_step
            keep = (t >= -1.0) & (t <= REAL_RUDDER_WINDOW_S)
            color = COLORS.get(controller)
            _line(head, t[keep], deg(res.psi[keep]), color=color, lw=1.0, label=controller)
            _line(
                rud, t[keep], deg(res.delta[keep]), color=color, lw=0.7, alpha=0.8, label=controller
            )
        if optimum is not None:
            kw = {"color": "k", "ls": "--", "lw": 1.4, "label": "optimum"}
            head.plot(optimum.t, deg(optimum.psi), **kw)
            rud.plot(optimum.t, deg(optimum.delta), **kw)
        head.set_title(f"({'abcdefghij'[2 * i]}) heading, {name}", loc="left")
        rud.set_title(f"({'abcdefghij'[2 * i + 1]}) rudder, {name}", loc="left")
        head.set_ylabel("heading $\\psi$ (deg)")
        rud.set_ylabel("rudder $\\delta$ (deg)")
        head.set_xlim(-1.0, REAL_RUDDER_WINDOW_S)
    for ax in axes[-1]:
        ax.set_xlabel("time after the step (s)")
    axes[0][1].legend(ncol=3, fontsize=7, loc="upper right")
    return fig


def _color(controller: str):
    return COLORS.get(controller)


def _log_ratio_axis(axis, set_scale) -> None:
    """A log axis of ratios near 1, its ticks as plain numbers (1.1, not 1.1 x 10^0)."""
    from matplotlib.ticker import FormatStrFormatter

    set_scale("log")
    axis.set_major_formatter(FormatStrFormatter("%g"))
    axis.set_minor_formatter(FormatStrFormatter("%g"))


def fig_montecarlo_cdf(mc):
    """The Monte-Carlo study (:class:`sptoc.verify.montecarlo.MonteCarlo`): the empirical CDF
    of each controller's adjusting time over the optimum, on one axes (runs that settle; the
    failure rate in the legend).

    Parameters
    ----------
    mc : MonteCarlo
        The study.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    ax = fig.subplots()
    for st in mc.stats:
        x = np.sort(
            [r.ratio for r in mc.runs if r.controller == st.controller and r.ratio is not None]
        )
        y = np.arange(1, x.size + 1) / st.runs
        ax.step(
            x,
            y,
            where="post",
            color=_color(st.controller),
            label=f"{st.controller} ({100 * st.failure_rate:.1f} % fail)",
        )
    ax.axvline(1.0, color=COLORS["optimum"], lw=0.8, ls="--", label="optimum")
    _log_ratio_axis(ax.xaxis, ax.set_xscale)
    ax.set_xlabel("adjusting time / optimum of the same step (log)")
    ax.set_ylabel("fraction of runs")
    ax.set_ylim(0.0, 1.0)
    ax.legend(loc="lower right")
    fig.suptitle(
        f"Monte-Carlo: {len(mc.runs) // max(len(mc.stats), 1):,} draws per controller "
        "(b~, T~ +-30 %, step 5-90 deg)",
        fontsize=10,
    )
    return fig


def fig_montecarlo_model_error(mc):
    """The ratio to the optimum against the controller's model error, one panel per scale
    (b~ / b0 and T~ / T0), every controller; failed runs at the top as crosses.

    Parameters
    ----------
    mc : MonteCarlo
        The study.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state; save it with :func:`save`).
    """
    fig, (ax_b, ax_t) = _grid(2, "Monte-Carlo: adjusting time / optimum against the model error")
    top = max((r.ratio for r in mc.runs if r.ratio is not None), default=1.0) * 1.2
    for ax, name, text in ((ax_b, "b_scale", "b~ / b0"), (ax_t, "T_scale", "T~ / T0")):
        for st in mc.stats:
            runs = [r for r in mc.runs if r.controller == st.controller]
            ok = [r for r in runs if r.ratio is not None]
            bad = [r for r in runs if r.ratio is None]
            ax.scatter(
                [getattr(r, name) for r in ok],
                [r.ratio for r in ok],
                s=2,
                color=_color(st.controller),
                label=st.controller,
                alpha=0.5,
            )
            if bad:
                ax.scatter(
                    [getattr(r, name) for r in bad],
                    [top] * len(bad),
                    s=8,
                    marker="x",
                    color=_color(st.controller),
                )
        ax.axhline(1.0, color=COLORS["optimum"], lw=0.8, ls="--")
        _log_ratio_axis(ax.yaxis, ax.set_yscale)
        ax.set_xlabel(f"{text} (controller's model over the nominal plant)")
        ax.set_ylabel("adjusting time / optimum (log)")
    _label(ax_b, 0, "against b~ / b0")
    _label(ax_t, 1, "against T~ / T0 (crosses at the top: no ratio)")
    ax_b.legend(loc="upper left", markerscale=4)
    return fig
