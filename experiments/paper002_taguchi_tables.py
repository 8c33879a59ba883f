#!/usr/bin/python3
"""Markdown tables of snakesim's paper 002 Taguchi study beside the paper's.

Reads OUT/{coulomb,viscous}/{anova.csv, design.csv, main_effects.csv,
optimum.json} as written by experiments/paper002_taguchi.sh and prints the
tables; with --docs FILE it also replaces the block between the markers
"<!-- paper002-tables:begin -->" and "<!-- paper002-tables:end -->" in FILE.
The paper's numbers are typed from its Tables 2-7 (paper 002); snakesim's
come from the files.
"""
import csv
import json
import math
import os
import sys

FACTORS = ["gait.K_n", "robot.link_length", "robot.link_mass", "gait.alpha"]
SYMBOL = {"gait.K_n": "K_n", "robot.link_length": "l", "robot.link_mass": "m", "gait.alpha": "alpha"}
MASSES = [0.10, 0.12, 0.14, 0.16]

# paper 002 Tables 4-5: DF, SS, F per source
PAPER_ANOVA = {
    "coulomb": {"K_n": (1, 2387.84, 8282.32), "l": (3, 110.58, 127.85), "m": (3, 27.21, 31.46),
                "alpha": (3, 98.25, 113.59), "error": (18, 5.19, None), "total": (31, 2629.43, None)},
    "viscous": {"K_n": (1, 2723.25, 26086.36), "l": (3, 107.90, 344.53), "m": (3, 39.08, 124.79),
                "alpha": (3, 556.32, 1776.35), "error": (18, 2.19, None), "total": (31, 3428.74, None)},
}
# paper 002 Tables 2-3: the printed rows (energy per distance J/m, S/N dB)
PAPER_ROWS = {
    "coulomb": {1: (5.44, -14.71), 2: (6.15, -15.78), 3: (7.44, -17.43), 4: (10.96, -20.79),
                29: (24.06, -27.62), 30: (42.47, -32.56), 31: (25.17, -28.02), 32: (27.62, -28.82)},
    "viscous": {1: (2.7557, -8.8047), 2: (4.8252, -13.6703), 3: (8.1872, -18.2627), 4: (13.4639, -22.5834),
                29: (29.6463, -29.4394), 30: (56.5999, -35.0563), 31: (15.2302, -23.6541), 32: (29.1857, -29.3034)},
}
# paper 002 Tables 6-7 and sec. III: optimum levels, start / predicted / confirmed
PAPER_OPTIMUM = {
    "coulomb": {"levels": "K_n 1, l 0.14, m 0.1, alpha 0.5", "start": (5.4443, -14.7189),
                "predicted": (2.7259, -8.71014), "confirmed": (2.5817, -8.2381)},
    "viscous": {"levels": "K_n 1, l 0.14, m 0.1, alpha 0.4", "start": (2.7557, -8.80463),
                "predicted": (1.7132, -4.67616), "confirmed": (1.5710, -3.92352)},
}


def g(x, digits=4):
    if x is None or x == "":
        return ""
    x = float(x)
    if math.isnan(x):
        return "n/a"
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e6):
        return f"{x:.2e}"
    return f"{x:.{digits}g}"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def study(out, friction):
    d = os.path.join(out, friction)
    anova = [r for r in read_csv(os.path.join(d, "anova.csv")) if r["analysis"] == "sn"]
    design = {int(r["run"]): r for r in read_csv(os.path.join(d, "design.csv"))}
    effects = read_csv(os.path.join(d, "main_effects.csv"))
    with open(os.path.join(d, "optimum.json")) as f:
        opt = json.load(f)
    return anova, design, effects, opt


def tables(out, friction):
    anova, design, effects, opt = study(out, friction)
    lines = [f"#### {friction.capitalize()} friction ({'paper002_' + friction + '.yaml'})", ""]
    # ANOVA beside Table 4/5
    pa = PAPER_ANOVA[friction]
    table_no = 4 if friction == "coulomb" else 5
    lines += [f"ANOVA of the S/N ratio (snakesim | paper 002 Table {table_no}):", "",
              "| source | DF | SS | F | p | % | paper DF | paper SS | paper F |", "|---|---|---|---|---|---|---|---|---|"]
    for r in anova:
        name = SYMBOL.get(r["source"], r["source"])
        p = pa.get(name, (None, None, None))
        # anova.csv writes nan where there is no F or p: blank on the error and total lines, n/a on a factor's
        f, pv = ("", "") if r["source"] in ("error", "total") else (g(r["f"]), g(r["p"], 2))
        lines.append(f"| {name} | {r['df']} | {g(r['ss'])} | {f} | {pv} | {g(r['contribution_percent'], 3)} "
                     f"| {p[0] if p[0] is not None else ''} | {g(p[1]) if p[1] is not None else ''} | {g(p[2]) if p[2] else ''} |")
    lines += ["", f"Error: {opt['anova_error']['sn']}.", ""]
    # printed rows
    pr = PAPER_ROWS[friction]
    resp = opt["response"]
    lines += [f"The rows paper 002 prints (Table {2 if friction == 'coulomb' else 3}):", "",
              "| run | K_n | l (m) | m (kg) | alpha (rad) | E/d (J/m) | S/N (dB) | paper E/d | paper S/N |",
              "|---|---|---|---|---|---|---|---|---|"]
    for run, (e, sn) in pr.items():
        r = design[run]
        lines.append(f"| {run} | {r['gait.K_n']} | {r['robot.link_length']} | {r['robot.link_mass']} | {r['gait.alpha']} "
                     f"| {g(r[resp])} | {g(r['sn_dB'])} | {e} | {sn} |")
    # main effects and the mass shift
    lines += ["", "Mean S/N per level (dB; paper 002 Figs. 8-9 are lost from the text):", "",
              "| factor | level 1 | level 2 | level 3 | level 4 | delta | rank |", "|---|---|---|---|---|---|---|"]
    by_factor = {}
    for e in effects:
        by_factor.setdefault(e["factor"], []).append(e)
    for fct in FACTORS:
        rows = by_factor[fct]
        cells = [f"{r['value']}: {g(r['mean_sn_dB'])}" for r in rows] + [""] * (4 - len(rows))
        lines.append(f"| {SYMBOL[fct]} | " + " | ".join(cells) + f" | {g(rows[0]['delta_sn_dB'])} | {rows[0]['rank']} |")
    m_rows = by_factor["robot.link_mass"]
    shift = [float(r["mean_sn_dB"]) - float(m_rows[0]["mean_sn_dB"]) for r in m_rows]
    scale = [-20 * math.log10(m / MASSES[0]) for m in MASSES]
    mean_scale = sum(scale) / 4
    ss_scale = 8 * sum((s - mean_scale) ** 2 for s in scale)
    ss_m = next(float(r["ss"]) for r in anova if r["source"] == "robot.link_mass")
    lines += ["", "Mass: S/N of level k minus level 1 against the pure scaling -20 log10(m/0.1): "
              + ", ".join(f"{g(a)} / {g(b)}" for a, b in zip(shift[1:], scale[1:]))
              + f" dB; SS_m {g(ss_m)} against {g(ss_scale)} from the scaling alone"
              + " (the rest is the l x alpha interaction that the L32 layout aliases with the m column).", ""]
    # optimum
    po = PAPER_OPTIMUM[friction]
    levels = ", ".join(f"{SYMBOL[k]} {g(v['value'])}" for k, v in opt["optimum"].items())
    pred = opt["predicted"]
    conf = opt["confirmed"]
    base = opt["baseline_run_1"]
    imp = opt.get("improvement", {})
    lines += [f"Optimum (snakesim | paper 002 Table {6 if friction == 'coulomb' else 7}):", "",
              "| | snakesim | paper 002 |", "|---|---|---|",
              f"| levels | {levels} | {po['levels']} |",
              f"| run 1 E/d, S/N | {g(base['response'])} J/m, {g(base['sn_dB'])} dB | {po['start'][0]} J/m, {po['start'][1]} dB |",
              f"| predicted (additive model) | {g(pred['response_from_sn'])} J/m, {g(pred['sn_dB'])} dB | {po['predicted'][0]} J/m, {po['predicted'][1]} dB |",
              f"| confirmation run | {g(conf['response'])} J/m, {g(conf['sn_dB'])} dB | {po['confirmed'][0]} J/m, {po['confirmed'][1]} dB |",
              f"| improvement on run 1 | {g(-imp.get('response_percent', float('nan')), 3)} %, {g(imp.get('sn_dB', float('nan')))} dB "
              f"| {100 * (1 - po['confirmed'][0] / po['start'][0]):.1f} %, {po['confirmed'][1] - po['start'][1]:.2f} dB |", ""]
    return lines


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit("usage: paper002_taguchi_tables.py OUT [--docs FILE]")
    out = args[0]
    lines = ["<!-- generated by experiments/paper002_taguchi.sh from " + out + "; do not edit by hand -->", ""]
    for friction in ("coulomb", "viscous"):
        lines += tables(out, friction)
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if len(args) == 3 and args[1] == "--docs":
        begin, end = "<!-- paper002-tables:begin -->", "<!-- paper002-tables:end -->"
        with open(args[2]) as f:
            doc = f.read()
        i, j = doc.index(begin) + len(begin), doc.index(end)
        with open(args[2], "w") as f:
            f.write(doc[:i] + "\n" + text + doc[j:])


if __name__ == "__main__":
    main()
