# %% [markdown]
# # The true time optimum with its certificate
#
# The minimum-time 30 deg heading change (CasADi + IPOPT: a direct method, then a refinement
# with the switch times as unknowns), first on the Nomoto plant (4), where a closed form
# exists, then on the WL-3 model (3) at 3 V with the paper's metric, the 2 % adjusting time.
# Each optimum carries a Pontryagin certificate: costates against (11), the switching function
# against the rudder (12), the Hamiltonian constant and zero. Run:
# `python examples/03_optimum_with_certificate.py`.

# %%
from sptoc.scenarios import Scenario
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario

for plant, metric in (("nomoto", "rest"), ("wl3", "adjusting")):
    scenario = Scenario(plant=plant, step_deg=30.0, volt=3.0)
    opt = solve_optimum(model_from_scenario(scenario), metric)
    cf = "" if opt.closed_form is None else f" (closed form {opt.closed_form[1]:.6f} s)"
    print(
        f"{plant}, {metric}: t = {opt.tf:.6f} s{cf}, switches at "
        f"{', '.join(f'{t:.3f}' for t in opt.switch_times)} s, certified: {opt.ok}"
    )
    for name, check in opt.certificate.items():
        print(f"    {name}: {check.value:.2e} (tolerance {check.tolerance:.1e}) {check.ok}")
