# %% [markdown]
# # A closed-loop simulation with a plot
#
# SPTOC on the WL-3 model (3) at 3 V: the paper's Fig. 14 case (30 deg step at t = 100 s, sea
# disturbance from 150 s). `simulate` returns a `Result` with the sampled arrays (SI units) and
# its metrics. Run: `python examples/02_simulate_and_plot.py [OUT.png]`.

# %%
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from sptoc.scenarios import get_scenario
from sptoc.simulation import simulate

out = sys.argv[1] if len(sys.argv) > 1 else "sptoc_example_sptoc_3v.png"

# %% The named scenario, with its sweep dropped (one run), on the compiled path.
scenario = get_scenario("sptoc-3v").with_(sweep=())
res = simulate(scenario, path="fast")
m = res.metrics()
print(
    f"{scenario.name}: adjusting time {m['adjusting_time_s']:.3f} s, "
    f"overshoot {m['overshoot_deg']:.3f} deg, {res.t.size} samples"
)

# %% Heading and rudder around the step.
window = (res.t >= 95) & (res.t <= 125)
fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
ax1.plot(res.t[window], np.degrees(res.psi_d[window]), "k--", label="target")
ax1.plot(res.t[window], np.degrees(res.psi[window]), label="SPTOC")
ax1.set_ylabel("heading (deg)")
ax1.legend()
ax2.plot(res.t[window], np.degrees(res.delta[window]))
ax2.set_ylabel("rudder (deg)")
ax2.set_xlabel("t (s)")
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"wrote {out}")
