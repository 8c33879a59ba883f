"""Paper 004, Fig. 4 (creeping locomotion on two grounds): body shapes.

Simulation one of paper 004 (20 links, serpenoid with alpha_0 = 60 deg,
trapezoidal s-profile) in case one (mu_t 0.001) and case two (mu_t 0.2):
the chain drawn every second of the run (8 s; 1 s with --quick) and the path
of its centre of mass.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/paper004_creeping.py
"""
import matplotlib.pyplot as plt
import numpy as np

import snakesim
from _common import EXPERIMENTS, arguments, link_polygon

args = arguments(__doc__)
duration = 1.0 if args.quick else 8.0
fig, axes = plt.subplots(1, 2, figsize=(9, 6), sharey=True)
for ax, case in zip(axes, ("case1", "case2")):
    sc = snakesim.load(EXPERIMENTS / f"paper004_{case}.yaml", set={"run.duration": duration})
    res = snakesim.run(sc)
    model = snakesim.System(sc).model
    traj = res.trajectory
    t = traj["time_s"]
    step = max(1, int(round(len(t) / (duration + 1))))
    for row in range(0, len(t), step):
        x, y = link_polygon(model, traj, row)
        ax.plot(x, y, color=plt.cm.viridis(row / len(t)), lw=1.5)
    ax.plot(traj["com_x_m"], traj["com_y_m"], "k--", lw=1, label="centre of mass")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_title(f"{case}: {sc.description.split(':')[1].split(',')[0].strip()}, "
                 f"{res.metrics['forward_distance_m']:.3g} m forward in {duration:g} s")
    ax.legend(loc="upper left")
axes[0].set_ylabel("y (m)")
fig.suptitle("Paper 004 Fig. 4: creeping locomotion on two grounds")
fig.tight_layout()
path = f"{args.out}/paper004_fig4_creeping.png"
fig.savefig(path, dpi=120)
print(f"wrote {path}")
