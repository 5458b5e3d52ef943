# %% [markdown]
# # The optimum in milliseconds: switching-time solves along a chain of steps
#
# Once the arc sequence of the optimum is known (here: from the previous step's certified
# optimum), the optimum is the root of the end conditions in the arc durations
# (`sptoc.verify.structured`): no direct solve on a uniform grid. WL-3 at 3 V, rest-to-rest,
# steps 10 ... 60 deg, the ideal rudder and a 10 deg/s rudder; each chain starts from the
# direct method's optimum at its first step. Printed per chain: the median over the chain's
# structured solves of the NLP's time (build and solve; wall, and CPU of a repeat), of the
# whole solve with the certificate (wall and CPU), and the largest relative difference in t_f
# against the direct method at the same step. Run: `python examples/06_structured_solves.py`
# (steps in deg as arguments for a shorter chain: the tests run `... 10 20 30`).

# %%
import statistics
import sys
import time

from sptoc.scenarios import Scenario
from sptoc.verify import structured
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario

STEPS = tuple(map(float, sys.argv[1:])) or (10.0, 20.0, 30.0, 40.0, 50.0, 60.0)

for rate in (None, 10.0):
    models = [
        model_from_scenario(Scenario(plant="wl3", step_deg=s, volt=3.0, rudder_rate_max_deg_s=rate))
        for s in STEPS
    ]
    prev = solve_optimum(models[0], "rest")
    nlp, nlp_cpu, total, cpu, worst = [], [], [], [], 0.0
    for model in models[1:]:
        structure = structured.from_optimum(model, "rest", prev)
        c0 = time.process_time()
        opt = structured.solve_structured(model, "rest", structure)
        cpu.append(time.process_time() - c0)
        c0 = time.process_time()
        structured.shoot(model, structure)  # the NLP alone, once more, for its CPU time
        nlp_cpu.append(time.process_time() - c0)
        nlp.append(opt.refined.build_s + opt.refined.solve_s)
        total.append(opt.elapsed_s)
        direct = solve_optimum(model, "rest")
        worst = max(worst, abs(opt.tf - direct.tf) / direct.tf)
        prev = opt
    rudder = "ideal rudder" if rate is None else f"{rate:g} deg/s rudder"
    print(
        f"WL-3 3 V rest, {rudder}, {len(nlp)} structured solves: median NLP "
        f"{1e3 * statistics.median(nlp):.1f} ms wall / {1e3 * statistics.median(nlp_cpu):.1f} ms "
        f"CPU (build and solve), with the certificate "
        f"{1e3 * statistics.median(total):.0f} ms wall / {1e3 * statistics.median(cpu):.0f} ms "
        f"CPU; largest |t_f - direct| / direct {worst:.1e}"
    )
