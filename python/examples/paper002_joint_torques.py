"""Paper 002, Fig. 6 (joint torques for different joints) from the demo.

The 16-link serpentine snake on anisotropic Coulomb ground (Taguchi row 1)
follows the serpenoid under computed torque; the figure plots the torques of
joints 1, 5, 9 and 13 over one gait period (8 s; 1 s with --quick).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/paper002_joint_torques.py
"""
import matplotlib.pyplot as plt

import snakesim
from _common import EXPERIMENTS, arguments

args = arguments(__doc__)
duration = 1.0 if args.quick else 8.0
sc = snakesim.load(EXPERIMENTS / "demo_serpentine_002.yaml", set={"run.duration": duration})
res = snakesim.run(sc)
t = res.trajectory["time_s"]
fig, ax = plt.subplots(figsize=(7, 4))
for j in (1, 5, 9, 13):
    ax.plot(t, res.trajectory[f"tau_{j}_Nm"], label=f"joint {j}")
ax.set_xlabel("time (s)")
ax.set_ylabel("joint torque (N m)")
ax.set_title("Paper 002 Fig. 6: joint torques, Coulomb friction (Taguchi row 1)")
ax.legend()
fig.tight_layout()
path = f"{args.out}/paper002_fig6_joint_torques.png"
fig.savefig(path, dpi=120)
print(f"wrote {path} ({res.metrics['energy_per_distance_J_per_m']:.4g} J/m over {duration:g} s)")
