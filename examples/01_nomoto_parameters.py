# %% [markdown]
# # Nomoto parameters of a vehicle
#
# The first-order Nomoto model T r' + r = K delta from the vehicle's coefficients, two ways:
# the paper's simplified yaw-only form (38), and the sway-yaw linearisation of model (3)
# (second order: K, T1, T2, T3, with T = T1 + T2 - T3).
# Run: `python examples/01_nomoto_parameters.py`.

# %%
from sptoc.nomoto import nomoto_params
from sptoc.vehicle import load_vehicle

wl3 = load_vehicle("wl3")  # the bundled WL-3 file; a path to your own TOML works too
print(f"{wl3.name}: cruising speed u0 = {wl3.u0} m/s, rudder limit {wl3.delta_max:.4f} rad")

# %% The Nomoto parameters at the cruising speed and at twice it.
for u in (wl3.u0, 2 * wl3.u0):
    p = nomoto_params(wl3, u)
    print(
        f"u = {u:.2f} m/s: (38) K0 = {p['K_simplified']:.4f} 1/s, T0 = {p['T_simplified']:.4f} s;"
        f" sway-yaw K = {p['K_sway_yaw']:.4f} 1/s, T1 = {p['T1']:.3f} s, T2 = {p['T2']:.3f} s,"
        f" T3 = {p['T3']:.3f} s"
    )

# %% [markdown]
# K grows and T shrinks in proportion to u (the speed scaling (6)): the heading dynamics of a
# faster vehicle are faster, which is what the self-tuning laws (29) and (36) rescale for.
