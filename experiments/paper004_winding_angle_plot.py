#!/usr/bin/python3
"""Collects OUT/Kn*_mut*_mun*/search.json into OUT/optimal_alpha.csv and
plots the optimal alpha_0 against mu_t (one line per K_n, mu_n = 0.8) into
OUT/optimal_alpha.png; prints the table as markdown."""
import glob
import json
import math
import os
import re
import sys

out = sys.argv[1]
rows = []
for path in sorted(glob.glob(os.path.join(out, "Kn*_mut*_mun*", "search.json"))):
    m = re.search(r"Kn(\d+)_mut([0-9.]+)_mun([0-9.]+)", path)
    with open(path) as f:
        s = json.load(f)
    best = s.get("best") or {}
    alpha = best.get("values", {}).get("gait.alpha", float("nan"))
    rows.append((int(m.group(1)), float(m.group(2)), float(m.group(3)), alpha,
                 best.get("locomotive_efficiency", float("nan")), s["evaluations"], s["bracketed"]))
rows.sort()
with open(os.path.join(out, "optimal_alpha.csv"), "w") as f:
    f.write("K_n,mu_t,mu_n,alpha_0_rad,alpha_0_deg,locomotive_efficiency,evaluations,bracketed\n")
    for kn, mut, mun, a, j, n, b in rows:
        f.write(f"{kn},{mut},{mun},{a!r},{math.degrees(a)!r},{j!r},{n},{int(b)}\n")
print("| K_n | mu_t | mu_n | optimal alpha_0 (deg) | J | evaluations |")
print("|---|---|---|---|---|---|")
for kn, mut, mun, a, j, n, b in rows:
    print(f"| {kn} | {mut:g} | {mun:g} | {math.degrees(a):.1f}{'' if b else ' (not bracketed)'} | {j:.4g} | {n} |")
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, ax = plt.subplots(figsize=(5, 3.5))
for kn in sorted({r[0] for r in rows}):
    pts = [(r[1], math.degrees(r[3])) for r in rows if r[0] == kn and r[2] == 0.8]
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"K_n = {kn}")
ax.set_xlabel("mu_t")
ax.set_ylabel("optimal alpha_0 (deg)")
ax.set_title("paper 004 Fig. 9 (a): mu_n = 0.8")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "optimal_alpha.png"), dpi=120)
