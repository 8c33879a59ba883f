#!/usr/bin/env python3
"""Paper 000 experiments: runs snakesim and compares with the paper's numbers.

Usage: paper000_analysis.py SNAKESIM OUTDIR [--sensitivity] [--sweep]
Writes OUTDIR/paper000_summary.json (numbers), OUTDIR/*.csv (figures), and,
with --sensitivity, OUTDIR/sensitivity.csv and a markdown table on stdout.
"""
import csv, json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER = {"flat_speed_cm_s": 2.18, "friction_speed_change_pct": 13.7, "friction_neg_peak_change_pct": 16.3,
         "stair_kc_gain_pct": 24.8, "stair_speed_kc10_1_cm_s": 2.13}


def run(exe, scenario, out, sets=()):
    cmd = [exe, "run", os.path.join(HERE, scenario), "--out", out]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "trajectory.csv"))))
    return summary, rows


def negPeak(rows, col="spring_tau_5_Nm", t0=4.0, period=2.0):
    """Mean over whole gait cycles after t0 of the cycle minimum of the head-joint spring torque."""
    cycles = {}
    for r in rows:
        t = float(r["time_s"])
        if t < t0:
            continue
        k = int((t - t0) // period)
        cycles[k] = min(cycles.get(k, 1e9), float(r[col]))
    full = [v for k, v in cycles.items() if k < max(cycles)]  # drop the last partial cycle
    return sum(full) / len(full)


def headline(exe, out, sets=()):
    """The headline numbers for one parameter set."""
    jobs = {"flat": ("paper000_flat.yaml", []), "flat040": ("paper000_flat_mu040.yaml", []),
            "stair0": ("paper000_stair.yaml", ["controller.k_c=0"]),
            "stair10": ("paper000_stair.yaml", ["controller.k_c=10.1"])}
    with ThreadPoolExecutor(max_workers=2) as ex:
        fut = {k: ex.submit(run, exe, sc, os.path.join(out, k), list(sets) + extra) for k, (sc, extra) in jobs.items()}
        res = {k: f.result() for k, f in fut.items()}
    v = {k: res[k][0]["metrics"]["forward_velocity_m_per_s"] * 100 for k in res}
    n82, n40 = negPeak(res["flat"][1]), negPeak(res["flat040"][1])
    # a stair run that does not get over the stair has no climbing speed (summary.json: climbed, stuck_time_s)
    m = {k: res[k][0]["metrics"] for k in ("stair0", "stair10")}
    sp = {k: None if m[k]["climbing_speed_m_per_s"] is None else 100 * m[k]["climbing_speed_m_per_s"] for k in m}
    return {
        "flat_speed_cm_s": v["flat"],
        "flat_speed_mu040_cm_s": v["flat040"],
        "friction_speed_change_pct": 100 * (v["flat"] / v["flat040"] - 1),
        "head_spring_neg_peak_mu082_Nm": n82,
        "head_spring_neg_peak_mu040_Nm": n40,
        "friction_neg_peak_change_pct": 100 * (abs(n40) / abs(n82) - 1),
        "stair_speed_kc0_cm_s": sp["stair0"],
        "stair_speed_kc10_1_cm_s": sp["stair10"],
        "stair_kc_gain_pct": None if None in sp.values() else 100 * (sp["stair10"] / sp["stair0"] - 1),
        "stair_climbed_kc0": m["stair0"]["climbed"],
        "stair_climbed_kc10_1": m["stair10"]["climbed"],
        "stair_stuck_time_kc0_s": m["stair0"]["stuck_time_s"],
        "stair_stuck_time_kc10_1_s": m["stair10"]["stuck_time_s"],
    }


def main():
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    result = {"paper": PAPER}
    result["snakesim"] = headline(exe, os.path.join(out, "baseline"))
    # the same with exact (capsule) contact, radius 1 cm
    result["snakesim_exact_contact_r1cm"] = headline(
        exe, os.path.join(out, "exact"), ["environment.terrain.contact.mode=exact", "environment.terrain.contact.radius=0.01"])
    if "--sweep" in sys.argv:
        sw = os.path.join(out, "kc_sweep")
        subprocess.run([exe, "sweep", os.path.join(HERE, "paper000_stair.yaml"), "--grid", "controller.k_c=0:15:0.1",
                        "--out", sw], check=True, stdout=subprocess.DEVNULL)
        rows = list(csv.DictReader(open(os.path.join(sw, "results.csv"))))
        with open(os.path.join(out, "fig9_kc_vs_speed.csv"), "w") as f:
            f.write("k_c,climbed,stuck_time_s,mean_forward_speed_m_per_s,climbing_speed_m_per_s\n")
            for r in rows:
                f.write(f"{r['controller.k_c']},{r['climbed']},{r['stuck_time_s']},{r['forward_velocity_m_per_s']},"
                        f"{r['climbing_speed_m_per_s']}\n")
        # only runs that got over the stair have a climbing speed; the best is among them
        climbers = [r for r in rows if r["climbed"] == "1"]
        best = max(climbers, key=lambda r: float(r["climbing_speed_m_per_s"])) if climbers else None
        result["kc_sweep"] = {"runs": len(rows), "climbed": len(climbers),
                              "best_k_c": None if best is None else float(best["controller.k_c"]),
                              "best_speed_cm_s": None if best is None else 100 * float(best["climbing_speed_m_per_s"]),
                              "paper_best_k_c": 10.1}
        # golden-section search on k_c for the climbing speed (runs that do not climb score worst)
        se = os.path.join(out, "kc_search")
        subprocess.run([exe, "search", os.path.join(HERE, "paper000_stair.yaml"), "--key", "controller.k_c",
                        "--bracket", "0,15", "--maximise", "climbing_speed_m_per_s", "--tol", "0.2", "--out", se],
                       check=True, stdout=subprocess.DEVNULL)
        result["kc_search"] = json.load(open(os.path.join(se, "search.json"))).get("best")
    if "--sensitivity" in sys.argv:
        # values the paper leaves out, halved and doubled
        base = {"robot.link_inertia": 0.1 * 0.07 ** 2 / 12, "robot.actuators.rotor_inertia": 2.5e-7,
                "robot.actuators.stiffness": 5.0, "environment.terrain.contact.v_reg": 0.002}
        cases = []
        for key, v in base.items():
            for f in (0.5, 2.0):
                cases.append((key, f, [f"{key}={v * f}"]))
        sens = []
        for key, f, sets in cases:
            h = headline(exe, os.path.join(out, "sens", f"{key}_{f}"), sets)
            sens.append({"key": key, "factor": f, **h})
        # the flat-ground friction (0.82) halved and doubled: flat speed only
        for f in (0.5, 2.0):
            s, _ = run(exe, "paper000_flat.yaml", os.path.join(out, "sens", f"mu_{f}"), [f"environment.terrain.contact.mu={0.82 * f}"])
            sens.append({"key": "environment.terrain.contact.mu (flat)", "factor": f,
                         "flat_speed_cm_s": s["metrics"]["forward_velocity_m_per_s"] * 100})
        result["sensitivity"] = sens
        cols = ["flat_speed_cm_s", "friction_speed_change_pct", "friction_neg_peak_change_pct",
                "stair_speed_kc0_cm_s", "stair_speed_kc10_1_cm_s", "stair_kc_gain_pct"]
        b = result["snakesim"]
        print("| value | factor | " + " | ".join(cols) + " |")
        print("|---|---|" + "---|" * len(cols))
        print("| baseline | 1 | " + " | ".join("-" if b[c] is None else f"{b[c]:.3g}" for c in cols) + " |")
        for s in sens:
            print(f"| {s['key']} | {s['factor']} | " + " | ".join(f"{s[c]:.3g}" if s.get(c) is not None else "-" for c in cols) + " |")
    json.dump(result, open(os.path.join(out, "paper000_summary.json"), "w"), indent=2)
    print(json.dumps({k: v for k, v in result.items() if k != "sensitivity"}, indent=2))


if __name__ == "__main__":
    main()
