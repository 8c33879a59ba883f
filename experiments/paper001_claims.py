#!/usr/bin/python3
"""Paper 001's Propositions 2-4 read off the sweeps of experiments/paper001_run_all.sh.

Usage: paper001_claims.py OUTDIR     (OUTDIR as given to paper001_run_all.sh)

Prints one markdown table per model (complex; control-oriented under each l
reading; robot-like case) with one row per (N, gait) case:
  v/omega drift   max/min - 1 of v/omega over the omega sweep (eq 24 speed)
  v(omega) rises  strictly over the whole omega sweep
  alpha peak      the alpha of the largest speed of the alpha sweep
  v rises to      the largest alpha up to which the speed rises strictly
  delta peak      the delta of the largest speed (interior: not an end of the grid)
  not run         grid points snakesim refuses (the body starts inside itself),
                  left out of the claims
  P(alpha) rises to, P falls to, P(omega) rises: the same for the power, with
                  both metrics: eq 28 over whole cycles (average_power_cycles_W)
                  / over the last whole cycle (power_last_cycle_W)
docs/water.md quotes these tables.
"""
import csv, math, os, sys

MODELS = [("complex", "complex model"),
          ("control_oriented_half_length", "control-oriented model, l = link_length / 2"),
          ("control_oriented_link_length", "control-oriented model, l = link_length"),
          ("robot", "robot-like case (n = 9)")]
V, P_CYCLES, P_LAST = "average_speed_m_per_s", "average_power_cycles_W", "power_last_cycle_W"


def deg(x):
    return round(math.degrees(x))


def cases(path, x, refused):
    """{(N, gait): [(x, row), ...] sorted by x}, the completed runs; a case
    that did not run (snakesim refuses a body that starts inside itself) is
    added to refused[(N, gait)] as 'NAME DEG' and left out of the claims."""
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (int(r.get("robot.links", 9)), r["gait.pattern"])
            out.setdefault(key, [])
            if r["completed"] != "1":
                refused.setdefault(key, []).append(f"{x.split('.')[-1]} {deg(float(r[x]))}")
                continue
            out[key].append((float(r[x]), r))
    return {k: sorted(v, key=lambda p: p[0]) for k, v in out.items()}


def risesTo(pts, col):
    """The largest x up to which col rises strictly from the first point."""
    last = pts[0][0]
    for (_, a), (x, b) in zip(pts, pts[1:]):
        if not float(b[col]) > float(a[col]):
            break
        last = x
    return last


def fallsTo(pts, col):
    """The largest x up to which col falls strictly from the first point."""
    last = pts[0][0]
    for (_, a), (x, b) in zip(pts, pts[1:]):
        if not float(b[col]) < float(a[col]):
            break
        last = x
    return last


def peak(pts, col):
    return max(pts, key=lambda p: float(p[1][col]))[0]


def both(f, pts, end):
    """f for both power metrics, as 'whole / last' (degrees; 'all' when it holds to the grid's end)."""
    def one(col):
        x = f(pts, col)
        return "all" if x == end else f"{deg(x)}"
    return f"{one(P_CYCLES)} / {one(P_LAST)}"


def main(argv):
    if len(argv) != 1:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    out = argv[0]
    for name, title in MODELS:
        paths = {p: os.path.join(out, f"{name}_{p}", "results.csv") for p in ("alpha", "omega", "delta")}
        missing = [p for p in paths.values() if not os.path.exists(p)]
        if missing:
            print(f"{missing[0]}: missing (run experiments/paper001_run_all.sh first)", file=sys.stderr)
            return 2
        refused = {}
        al, om, de = cases(paths["alpha"], "gait.alpha", refused), cases(paths["omega"], "gait.omega", refused), \
            cases(paths["delta"], "gait.delta", refused)
        print(f"\n{title} (angles in deg; power as whole cycles / last cycle)\n")
        print("| N | gait | v/omega drift | v(omega) rises | alpha peak | v rises to alpha | delta peak | "
              "P rises to alpha | P falls to delta | P(omega) rises | not run (starts inside itself) |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for key in sorted(al):
            n, gait = key
            a, o, d = al[key], om[key], de[key]
            ratio = [float(r[V]) / x for x, r in o]
            drift = 100 * (max(ratio) / min(ratio) - 1)
            v_om = "yes" if risesTo(o, V) == o[-1][0] else f"to {deg(risesTo(o, V))}"
            dp = peak(d, V)
            interior = "interior" if d[0][0] < dp < d[-1][0] else "end"
            p_om = "yes" if all(risesTo(o, c) == o[-1][0] for c in (P_CYCLES, P_LAST)) else \
                f"to {both(risesTo, o, o[-1][0])}"
            print(f"| {n} | {gait} | {drift:.1f} % | {v_om} | {deg(peak(a, V))} | "
                  f"{'all' if risesTo(a, V) == a[-1][0] else deg(risesTo(a, V))} | {deg(dp)} ({interior}) | "
                  f"{both(risesTo, a, a[-1][0])} | {both(fallsTo, d, d[-1][0])} | {p_om} | "
                  f"{', '.join(refused.get(key, [])) or '-'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
