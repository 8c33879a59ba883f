"""Paper 000, the pedal wave on flat ground: joint angles and forward travel.

Paper 000's six-link snake with series elastic actuators in the vertical
plane, pedal wave gait (A_p = pi/4, omega = pi rad/s) under motor-side PD
control on the spring-damper ground: the joint angles over the run and the
CoM's forward travel (paper 000: 2.18 cm/s simulated). 6 s (1 s with --quick).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/paper000_pedal_wave.py
"""
import matplotlib.pyplot as plt

import snakesim
from _common import EXPERIMENTS, arguments

args = arguments(__doc__)
duration = 1.0 if args.quick else 6.0
sc = snakesim.load(EXPERIMENTS / "paper000_flat.yaml", set={"run.duration": duration})
res = snakesim.run(sc)
traj = res.trajectory
t = traj["time_s"]
fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
for j in range(1, sc.links):
    a1.plot(t, traj[f"phi_{j}_rad"], label=f"joint {j}")
a1.set_ylabel("joint angle (rad)")
a1.legend(ncol=5, fontsize=8)
a2.plot(t, 100.0 * (traj["com_x_m"] - traj["com_x_m"][0]))
a2.set_ylabel("CoM forward travel (cm)")
a2.set_xlabel("time (s)")
v = 100.0 * res.metrics["forward_velocity_m_per_s"]
fig.suptitle(f"Paper 000: pedal wave on flat ground, {v:.3g} cm/s (paper: 2.18 cm/s simulated)")
fig.tight_layout()
path = f"{args.out}/paper000_pedal_wave.png"
fig.savefig(path, dpi=120)
print(f"wrote {path}")
