#!/usr/bin/python3
"""A drying path scripted from Python: a wet packing held at σ^cont = 10 kPa while the suction
is stepped up, S_w and p_cap recorded at each step and plotted against the suction.

    PYTHONPATH=build/python python/examples/drying_path.py [OUT.png] [--spheres N]

The packing is prepared dry first (the default scene's preparation, N spheres), then made wet;
the scene's suction schedule spans the suctions stepped through, so that its generated table
covers them.
"""
import argparse
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pendular  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("out", nargs="?", default="drying_path.png")
ap.add_argument("--spheres", type=int, default=500)
ap.add_argument("--steps", type=int, default=3000, help="steps at each suction")
a = ap.parse_args()
suctions = np.geomspace(5e3, 100e3, 8)  # Pa

work = tempfile.mkdtemp(prefix="drying-")
material = {"density": 20000.0, "normal_stiffness_per_diameter": 10e6, "stiffness_ratio": 0.5,
            "friction": 0.5}
dry = pendular.Simulation({
    "material": material,
    "sample": {"count": a.spheres, "diameter_min": 21e-6, "diameter_max": 25e-6, "seed": 1,
               "cloud_solid_fraction": 0.25},
    "output": {"series_every": 1000, "progress_seconds": 0},
    "stage": [{"type": "compress", "name": "prepare", "friction": 0.0, "pressure": 10e3,
               "max_strain_rate": 20.0, "unbalanced_force": 0.01},
              {"type": "save", "file": "dry.state"}]}, workdir=work)
dry.run()

wet = pendular.Simulation({
    "material": material,
    "sample": {"state": f"{work}/dry.state"},
    "capillary": {"suction": [[0.0, float(suctions[0])], [1.0, float(suctions[-1])]]},
    "output": {"series_every": 500, "progress_seconds": 0},
    "stage": [{"type": "compress", "name": "wet", "capillary": True, "stress": "contact",
               "pressure": 10e3, "max_strain_rate": 5.0, "max_steps": 10**9}]}, workdir=work)
rows = []
for uc in suctions:
    wet.set_suction(uc)
    wet.run(steps=a.steps)
    r = wet.series_row()
    rows.append((uc, r["saturation"], r["p_cap"], r["n_bridges"]))
    print(f"u_c = {uc / 1e3:6.1f} kPa: S_w = {100 * r['saturation']:.2f} %, "
          f"p_cap = {r['p_cap'] / 1e3:.2f} kPa, {int(r['n_bridges'])} bridges")
uc, sw, pcap, _ = np.array(rows).T
fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
ax[0].semilogx(uc / 1e3, 100 * sw, "o-")
ax[0].set_xlabel("u_c (kPa)")
ax[0].set_ylabel("S_w (%)")
ax[1].semilogx(uc / 1e3, pcap / 1e3, "o-")
ax[1].set_xlabel("u_c (kPa)")
ax[1].set_ylabel("p_cap (kPa)")
for x in ax:
    x.grid(alpha=0.3)
fig.suptitle(f"Drying path, {a.spheres} spheres at sigma_cont = 10 kPa")
fig.tight_layout()
fig.savefig(a.out, dpi=100)
print(f"figure: {a.out}")
