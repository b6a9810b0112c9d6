# %% [markdown]
# # flexring from Python: a quick start
#
# Run as a script (`python examples/python/quickstart.py`) or cell by cell in Jupyter or
# VS Code. All quantities are SI. Plots appear when matplotlib is installed.

# %%
import numpy as np

import flexring

params = flexring.Params.preset("int1")  # the strain-gauge tire of the paper, 1 bar
print(params)

# %% The ring's response at 1000 N and 30 km/h
model = flexring.Model(params, speed_kmh=30.0)  # the converged modes (674 for int1)
r = model.simulate(1000.0)
print(r)
print("peak strain on the inner liner:", r.strain.max())

# %% What a strain gauge records over two revolutions at 10 kHz, with noise
s = flexring.signal(params, "strain", fz_n=1000.0, speed_kmh=30.0, sample_rate_hz=10_000.0,
                    revolutions=2.0, noise=2e-5, seed=1)
print("contact length from the signal:", s["features"]["contact_length_m"], "m;",
      "model:", s["summary"]["contact_length_m"], "m")

# %% Fit EI, k_w and k_v back from that record
record = {"t_s": s["t_s"], "strain": s["strain"], "fz_n": 1000.0, "speed_kmh": 30.0}
start = flexring.Params(preset="int1", ei=0.04, k_w=4e5, k_v=1.2e5)
report = flexring.fit([record], ["ei", "k_w", "k_v"], start)  # the same modes as the signal
for key, value in report["values"].items():
    print(f"{key} = {value:.4g} ± {report['std_errors'][key]:.2g}")

# %% Plots, if matplotlib is there
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots(2, 1, figsize=(8, 6))
    ax[0].plot(np.degrees(r.phi_rad), r.strain * 1e6)
    ax[0].set_xlabel("phi [deg]")
    ax[0].set_ylabel("strain [µm/m]")
    ax[1].plot(s["t_s"] * 1e3, s["strain"] * 1e6, lw=0.6)
    ax[1].set_xlabel("t [ms]")
    ax[1].set_ylabel("recorded strain [µm/m]")
    fig.tight_layout()
    fig.savefig("quickstart.png", dpi=100)
    print("wrote quickstart.png")
