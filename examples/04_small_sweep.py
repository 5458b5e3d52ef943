# %% [markdown]
# # A small sweep: SPTOC and MC-ADRC over the step
#
# `sptoc.sweep.run_sweep` runs a base scenario over a grid of its fields (here the controller and
# the step) and returns one row per run: its varied inputs and its metrics. The runs are short
# (the step at 1 s, 20 s in all, Ts = 2 ms) so that the example takes a few seconds; `--jobs` or
# `open_executor(scheduler=...)` spread a larger sweep over processes or a Dask cluster.
# Run: `python examples/04_small_sweep.py [OUT.csv]`.

# %%
import sys
from pathlib import Path

from sptoc.executor import open_executor
from sptoc.scenarios import get_scenario
from sptoc.sweep import SweepSpec, run_sweep, to_csv

out = sys.argv[1] if len(sys.argv) > 1 else "sptoc_example_sweep.csv"

# %% The base: the Fig. 14 case shortened, without the disturbance.
base = get_scenario("sptoc-3v").with_(
    sweep=(), t_step=1.0, duration=20.0, ts=0.002, disturbance=False
)
spec = SweepSpec(base, grid=(("controller", ("sptoc", "mc-adrc")), ("step_deg", (5.0, 15.0, 30.0))))

# %% Run it on a local pool of two processes (jobs=1 runs in this process).
with open_executor(jobs=2) as ex:
    rows = run_sweep(spec, ex)
for r in rows:
    adj = r["adjusting_time_s"]
    adj = "never settles" if adj is None else f"{adj:6.3f} s"
    print(
        f"{r['controller']:8s} step {r['step_deg']:5.1f} deg: adjusting time {adj}, "
        f"overshoot {r['overshoot_deg']:.3f} deg"
    )

# %% The same rows as CSV (what `sptoc sweep --out DIR` writes as DIR/runs.csv).
Path(out).write_text(to_csv(rows), encoding="utf-8")
print(f"wrote {out}")
