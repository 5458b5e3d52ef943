# %% [markdown]
# # Your own controller, checked and certified
#
# A heading law written from nothing against `sptoc.Controller`: a saturated PD that switches to
# full rudder while the heading error is larger than the braking distance r^2 / (2 b0 dmax)
# (what the yaw rate needs to stop at full opposite rudder, Nomoto b0 = K0/T0 (19)). Written with
# the `ops` backend, the same step runs on floats and compiled; `sptoc.check_controller` checks
# the protocol, and `sptoc.gap_map` puts it against the certified optimum on a few cells. The
# same class runs from the shell as `--controller examples/05_your_controller.py:BrakingPD`.
# Run: `python examples/05_your_controller.py [OUT_DIR]`.

# %%
import sys
from pathlib import Path

import sptoc


class BrakingPD(sptoc.Controller):
    name = "braking-pd"
    kp, kd = 4.0, 1.5  # rudder (rad) per rad of error, per rad/s of yaw rate

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        e = ops.atan2(ops.sin(psi_d - psi_meas), ops.cos(psi_d - psi_meas))
        dm = self.design.delta_max
        pd = ops.fmin(dm, ops.fmax(-dm, self.kp * e - self.kd * r_meas))
        braking = r_meas * r_meas / (2.0 * self.design.b0 * dm)
        return state, ops.if_else(ops.fabs(e) > braking, dm * ops.sign(e), pd), ()


# %% Check the protocol, then map the gap to the optimum (the spec, not the class, goes to the map).
if __name__ == "__main__":
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "sptoc_example_controller")
    report = sptoc.check_controller(BrakingPD)
    print(f"check: {report['violations'] or 'ok'}, {report['step_us']:.1f} us per step")
    spec = f"{Path(__file__).resolve()}:BrakingPD"
    m = sptoc.gap_map("wl3", (spec, "sptoc"), steps=(30.0, 90.0), volts=(3.0,))
    for c in m.cells:
        print(f"{c.controller[-9:]:>9s} {c.step_deg:4g} deg {c.volt:g} V: ratio {c.ratio:.4f}")
    out.mkdir(exist_ok=True)
    for path in sptoc.gap_map_figures(m, out, controllers=(spec,)):
        print(f"wrote {path}")
