#!/usr/bin/python3
"""Paper 003 (pneumatic muscle snake, Fig. 27): the experiment and the
sensitivity to every value the paper leaves out, from `snakesim run`.

Usage: paper003_analysis.py SNAKESIM OUTDIR [--jobs N]

Runs experiments/paper003_locomotion.yaml as given and with one key changed
per case (--set), reads each trajectory.csv and writes
  OUTDIR/paper003_table.md     the table of docs/muscle.md and README.md
  OUTDIR/paper003_summary.json the same numbers, machine readable.
Metrics (docs/muscle.md, "The experiment"):
  forward   CoM displacement along the initial tail-to-head axis (x) in 36 s
  W_R       mean absolute muscle joint power, muscle_work_abs_J / T
  eta       paper 003 eq 39, (sum m_i) g v / W_R
  eta_paper eq 39 as the paper evaluates it: W_R = sum_i mean|tau_i| mean|phi_i'|
  1.556 v   the paper's own eta at our speed (0.27 kg, 5 x 0.15 N m x 2.27 rad/s)
"""
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "paper003_locomotion.yaml")
TABLE_SCENARIO = os.path.join(HERE, "paper003_valve_table.yaml")
TOTAL_MASS_KG = 0.27   # paper 003 sec. 6.2.3; the experiment files' 6 x 0.045 kg
GRAVITY = 9.81         # environment.gravity of the experiment files
JOINTS = 5
PAPER_TORQUE_NM = 0.15  # paper 003, the numbers behind eta = 1.556 v (eq 39)
PAPER_RATE_RAD_S = 2.27
ROD_INERTIA = 0.045 * 0.07 ** 2 / 12.0  # robot.link_inertia: rod, kg m^2

# (label, scenario, overrides, what the case varies)
CASES = [
    ("default", SCENARIO, [], "the experiment as given"),
    ("valve_table", TABLE_SCENARIO, [], "the same wave as a table of states on a T/6 grid (paper Fig. 10)"),
    ("step_1e-4", SCENARIO, ["integrator.dt=1e-4"], "integrator step"),
    ("step_5e-4", SCENARIO, ["integrator.dt=5e-4"], "integrator step"),
    ("mu_t_0.15", SCENARIO, ["environment.ground.mu_t=0.15"], "friction along the links (not in the paper)"),
    ("mu_t_0.45", SCENARIO, ["environment.ground.mu_t=0.45"], "friction along the links"),
    ("mu_n_0.3", SCENARIO, ["environment.ground.mu_n=0.3"], "friction across the links (not in the paper)"),
    ("mu_n_0.75", SCENARIO, ["environment.ground.mu_n=0.75"], "friction across the links"),
    ("mu_n_1.0", SCENARIO, ["environment.ground.mu_n=1.0"], "friction across the links"),
    ("isotropic_0.5", SCENARIO, ["environment.ground.mu_t=0.5"], "no anisotropy"),
    ("wheel_like_0.1_1.0", SCENARIO, ["environment.ground.mu_t=0.1", "environment.ground.mu_n=1.0"],
     "strong anisotropy (wheels or scales)"),
    ("v_c_5e-3", SCENARIO, ["environment.ground.v_threshold=5e-3"], "Coulomb regularisation speed"),
    ("time_constant_0.033", SCENARIO, ["robot.actuators.time_constant=0.033"], "'0.1 s' read as 3 tau"),
    ("time_constant_0.2", SCENARIO, ["robot.actuators.time_constant=0.2"], "slower valves"),
    ("period_0.6", SCENARIO, ["robot.actuators.valves.period=0.6"], "valve period (not in the paper)"),
    ("period_1.5", SCENARIO, ["robot.actuators.valves.period=1.5"], "valve period"),
    ("head_to_tail", SCENARIO, ["robot.actuators.valves.direction=head_to_tail"], "wave direction (paper sec. 4.3)"),
    ("delta_45deg", SCENARIO, [f"robot.actuators.valves.delta={math.pi / 4!r}"], "phase lag (not in the paper)"),
    ("delta_90deg", SCENARIO, [f"robot.actuators.valves.delta={math.pi / 2!r}"], "phase lag"),
    ("link_length_0.08", SCENARIO, ["robot.link_length=0.08"], "link length (not in the paper)"),
    ("link_inertia_x2", SCENARIO, [f"robot.link_inertia={2 * ROD_INERTIA!r}"], "link inertia (not in the paper)"),
    ("stop_stiffness_10", SCENARIO, ["robot.actuators.stop_stiffness=10"], "end-stop stiffness (not in the paper)"),
    ("stop_stiffness_40", SCENARIO, ["robot.actuators.stop_stiffness=40"], "end-stop stiffness"),
    ("stop_damping_0.01", SCENARIO, ["robot.actuators.stop_damping=0.01"], "end-stop damping (not in the paper)"),
]


def run_case(exe, out, case):
    label, scenario, sets, _ = case
    d = os.path.join(out, "cases", label)
    cmd = [exe, "run", scenario, "--out", d]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, "trajectory.csv"), newline="") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    col = {n: i for i, n in enumerate(head)}
    first, last = data[0], data[-1]
    T = last[col["time_s"]] - first[col["time_s"]]
    forward = last[col["com_x_m"]] - first[col["com_x_m"]]
    lateral = last[col["com_y_m"]] - first[col["com_y_m"]]
    v = forward / T
    W_R = last[col["muscle_work_abs_J"]] / T
    W_R_paper = mean_tau = mean_rate = 0.0
    for j in range(1, JOINTS + 1):
        st = sum(abs(r[col[f"muscle_torque_{j}_Nm"]]) for r in data) / len(data)
        sw = sum(abs(r[col[f"phi_dot_{j}_rad_per_s"]]) for r in data) / len(data)
        W_R_paper += st * sw
        mean_tau += st / JOINTS
        mean_rate += sw / JOINTS
    Mg = TOTAL_MASS_KG * GRAVITY
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    return {
        "case": label, "sets": sets, "completed": summary.get("completed", True),
        "forward_mm": 1e3 * forward, "lateral_mm": 1e3 * lateral, "W_R_W": W_R,
        "mean_abs_torque_Nm": mean_tau, "mean_abs_rate_rad_s": mean_rate,
        "eta_eq39": Mg * v / W_R,  # paper 003 eq 39
        "eta_eq39_paper_form": Mg * v / W_R_paper,
        "eta_paper_coefficient": Mg / (JOINTS * PAPER_TORQUE_NM * PAPER_RATE_RAD_S) * v,
    }


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: paper003_analysis.py SNAKESIM OUTDIR [--jobs N]")
    exe, out = sys.argv[1], sys.argv[2]
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else (os.cpu_count() or 1)
    os.makedirs(out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(lambda c: run_case(exe, out, c), CASES))
    lines = [
        "| case | changed | forward mm in 36 s | lateral mm | mean power W | mean abs tau N m | mean abs rate rad/s "
        "| eta (eq 39, power) | eta (eq 39, paper's product form) | 1.556 v |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c, r in zip(CASES, results):
        changed = ", ".join(f"`{s}`" for s in c[2]) or c[3]
        lines.append(f"| {r['case']} | {changed} | {r['forward_mm']:.1f} | {r['lateral_mm']:.1f} | {r['W_R_W']:.4f} | "
                     f"{r['mean_abs_torque_Nm']:.4f} | {r['mean_abs_rate_rad_s']:.3f} | {r['eta_eq39']:.5f} | "
                     f"{r['eta_eq39_paper_form']:.5f} | {r['eta_paper_coefficient']:.5f} |")
    with open(os.path.join(out, "paper003_table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "paper003_summary.json"), "w") as f:
        json.dump({"paper": {"forward_mm_in_36_s": 100, "eta": "1.556 v (eq 39 with 0.27 kg, 0.15 N m, 2.27 rad/s)"},
                   "cases": results}, f, indent=2)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
