"""Paper 003, Fig. 19 (isometric muscle force against pressure at 60 mm).

The force-pressure-length model of paper 003 (eq 37 with its fitted
coefficients, eqs 35-36) at the isometric length of the experiment, 60 mm,
over 0-200 kPa, with the paper's measured end point (27.88 N at 200 kPa)
and the contracted lengths 55 and 50 mm for comparison. The model is
evaluated through snakesim.muscle_force (NumPy arrays broadcast). The
locomotion run of paper 003 (Fig. 27) is bench/muscle_bench.cpp: its
scenario keys are drafts (experiments/drafts/), not read by the scenario
reader yet.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/paper003_muscle_force.py
"""
import matplotlib.pyplot as plt
import numpy as np

import snakesim
from _common import arguments

args = arguments(__doc__)
pressure = np.linspace(0.0, 200e3, 21 if args.quick else 201)      # Pa
fig, ax = plt.subplots(figsize=(6, 4))
for length_mm in (60, 55, 50):
    force = snakesim.muscle_force(length_mm * 1e-3, pressure)
    ax.plot(pressure / 1e3, force, label=f"eq 37 at {length_mm} mm")
ax.plot([200], [27.88], "ks", label="measured, 60 mm (paper 003)")
ax.set_xlabel("pressure (kPa)")
ax.set_ylabel("muscle force (N)")
ax.set_title("Paper 003 Fig. 19: isometric force vs pressure")
ax.legend()
ax.grid(True)
fig.tight_layout()
path = f"{args.out}/paper003_fig19_muscle_force.png"
fig.savefig(path, dpi=120)
f60 = float(snakesim.muscle_force(0.060, 200e3))
print(f"wrote {path}: {f60:.4g} N at 60 mm and 200 kPa (paper: 27.88 N measured)")
