"""Paper 001, velocity against the gait frequency omega (its Figs. 4-9, Proposition 2).

Paper 001's control-oriented swimmer (N = 10, lateral undulation,
alpha 30 deg, delta 40 deg) swept over omega with snakesim.sweep: the
average forward velocity rises about linearly with omega. 20 s runs
(3 s and three frequencies with --quick).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/paper001_velocity_omega.py
"""
import matplotlib.pyplot as plt
import numpy as np

import snakesim
from _common import EXPERIMENTS, arguments

args = arguments(__doc__)
duration = 3.0 if args.quick else 20.0
omegas_deg = [60, 120, 180] if args.quick else [30, 60, 90, 120, 150, 180, 210]
table = snakesim.sweep(EXPERIMENTS / "paper001_control_oriented.yaml",
                       grid={"gait.omega": [np.deg2rad(w) for w in omegas_deg]},
                       set={"run.duration": duration})
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(omegas_deg, table["forward_velocity_m_per_s"], "o-")
ax.set_xlabel("omega (deg/s)")
ax.set_ylabel("forward velocity (m/s)")
ax.set_title("Paper 001: velocity vs omega, control-oriented model, N = 10")
ax.grid(True)
fig.tight_layout()
path = f"{args.out}/paper001_velocity_omega.png"
fig.savefig(path, dpi=120)
print(f"wrote {path}: " + ", ".join(f"{w} deg/s -> {v:.4g} m/s"
                                     for w, v in zip(omegas_deg, table["forward_velocity_m_per_s"])))
