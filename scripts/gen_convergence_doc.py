#!/usr/bin/python3
"""docs/convergence.md: per experiment file, whether its integrator setting is converged (issue 23 item 2).

For each experiments/*.yaml, at the file's own duration, four `snakesim convergence` studies:
  rk4  RK4 on dt = 1e-4, 5e-5, 2.5e-5, 1.25e-5 s: the reference is its finest rung (not itself
       checked: its error is the Richardson estimate the study reports)
  own  the file's own method from its own dt (or rtol), 3 rungs, every rung checked against the
       rk4 reference (--reference); left out when the file's setting is RK4 at 1e-4 s (rung 0 of rk4)
  dp   Dormand-Prince 5(4) on rtol = 1e-3 ... 1e-7 (atol keeps the file's atol/rtol ratio),
       every rung checked against the rk4 reference; its largest step is the output interval
  dp_cap  the same with integrator.dt_max = 1 ms: the energy and torque metrics are trapezoidal
       sums over the steps (src/metrics/metrics.cpp), so a step as long as the output interval
       (0.1 s at 10 Hz) is a quadrature error of its own; the cap tells it from error control
A study whose folder holds the same finished study (an earlier run) is read back (--resume), not
rerun; another study there is replaced (--force).
Each study's convergence.json is kept under docs/convergence/STEM/; the page is rendered from those
files alone, and names the sha256 of each file and of the experiment file it came from.

  gen_convergence_doc.py run BIN [STEM ...]   run the studies (all files, or the named ones), keep the
                                              JSON files, render the page
  gen_convergence_doc.py render               render the page from the kept JSON files
  gen_convergence_doc.py check [DOC]          exit 1 when the page (DOC: docs/convergence.md) is stale:
                                              not what the kept JSON files render to, an experiment file
                                              changed since its studies ran, or one without studies
  gen_convergence_doc.py selftest BIN TMP     the four studies of one file at 0.5 s, end to end:
                                              the rendered row against numbers recomputed here from
                                              the studies' convergence.csv
"""
import csv
import hashlib
import json
import math
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "convergence.md"
KEPT = ROOT / "docs" / "convergence"
TOL = 1e-4
RK4_DT = 1e-4
RK4_RUNGS = 4
OWN_RUNGS = 3
DP_RTOL = 1e-3
DP_RUNGS = 5
DP_CAP_S = 1e-3
SELFTEST_FILE = "demo_serpentine_002"
STUDIES = ("rk4", "own", "dp", "dp_cap")


def sha256(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def rel(path):
    """`path` relative to the repository root when it lies under it, else absolute."""
    p = pathlib.Path(path).resolve()
    try:
        return str(p.relative_to(ROOT))
    except ValueError:
        return str(p)


def convergence(binary, scenario, out, args):
    """One study; exit 0 (a rung passes) and 3 (none does) both leave convergence.json. The same
    study finished in `out` before is read back (--resume); another one there is replaced (--force)."""
    # paths relative to the repository where they lie in it, so that the kept JSON names no checkout
    binary = str(pathlib.Path(binary).resolve()) if "/" in str(binary) else str(binary)
    cmd = [binary, "convergence", rel(scenario), "--out", rel(out), "--tol", str(TOL)] + args
    run = None
    if (out / "study.json").exists():
        run = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, cwd=ROOT)
        if run.returncode == 2 and "holds another study" in run.stderr:
            run = None
    if run is None:
        run = subprocess.run(cmd + ["--force"], capture_output=True, text=True, cwd=ROOT)
    if run.returncode not in (0, 3) or not (out / "convergence.json").exists():
        sys.exit(f"gen_convergence_doc: {' '.join(cmd)} failed ({run.returncode}): {run.stderr.strip()}")
    return json.loads((out / "convergence.json").read_text())


def run_file(binary, scenario, work, extra=()):
    """The four studies of one experiment file into work/{rk4,own,dp,dp_cap}; returns their JSON."""
    extra = list(extra)
    studies = {}
    studies["rk4"] = convergence(binary, scenario, work / "rk4",
                                 extra + ["--set", "integrator.method=rk4", "--dt", f"{RK4_DT:g}",
                                          "--rungs", str(RK4_RUNGS)])
    ref = rel(work / "rk4")
    own = convergence(binary, scenario, work / "own", extra + ["--rungs", str(OWN_RUNGS), "--reference", ref])
    # the file's own setting is rung 0 of its own ladder; RK4 at 1e-4 s is rung 0 of rk4 already
    if not (own["method"] == "rk4" and math.isclose(own["rungs"][0]["setting"], RK4_DT, rel_tol=1e-12)):
        studies["own"] = own
    # (dt_max 0: the output interval, also for a file that caps its steps)
    studies["dp"] = convergence(binary, scenario, work / "dp",
                                extra + ["--set", "integrator.method=dormand_prince", "--set", "integrator.dt_max=0",
                                         "--rtol", f"{DP_RTOL:g}",
                                         "--rungs", str(DP_RUNGS), "--reference", ref])
    studies["dp_cap"] = convergence(binary, scenario, work / "dp_cap",
                                    extra + ["--set", "integrator.method=dormand_prince",
                                             "--set", f"integrator.dt_max={DP_CAP_S:g}", "--rtol", f"{DP_RTOL:g}",
                                             "--rungs", str(DP_RUNGS), "--reference", ref])
    return studies


def g3(v):
    return "n/a" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.3g}"


def ratio(a, b):
    return None if a is None or b is None or b <= 0 else a / b


def orders(study):
    """Observed orders of a study's metrics, 'lo to hi' (n/a where not defined)."""
    ps = [p for p in study["observed_order"].values() if p is not None]
    if not ps:
        return "n/a"
    lo, hi = min(ps), max(ps)
    return f"{lo:.2g}" if abs(hi - lo) < 0.05 else f"{lo:.2g} to {hi:.2g}"


def setting(study, rung):
    r = study["rungs"][rung]
    if study["ladder"] == "dt":
        return f"{study['method']} dt {r['setting']:g} s"
    return f"{study['method']} rtol {r['setting']:g}"


def adaptive(study, base):
    """The cheapest rung of an adaptive study within tol of the reference (or the closest one), its
    speed-ups over RK4 at 1e-4 s (`base`, rung 0 of rk4) and its order in rtol."""
    c = study["cheapest"]
    if c is not None:
        r = study["rungs"][c["rung"]]
        return {"setting": f"rtol {r['setting']:g}", "max_rel": r["max_relative_difference"],
                "speedup": ratio(base["cpu_time_s"], r["cpu_time_s"]),
                "eval_ratio": ratio(base["evaluations"], r["evaluations"]), "order": orders(study)}
    # none passes: the closest rung, to say how far it is
    done = [r for r in study["rungs"] if r["max_relative_difference"] is not None]
    best = min(done, key=lambda r: r["max_relative_difference"]) if done else None
    return {"setting": f"none (closest: rtol {best['setting']:g})" if best else "none (no rung completed)",
            "max_rel": best["max_relative_difference"] if best else None, "speedup": None, "eval_ratio": None,
            "order": orders(study)}


def row_of(stem, studies):
    """The numbers of one file's rows (dict), from the studies' JSON alone."""
    rk4 = studies["rk4"]
    base = rk4["rungs"][0]
    own_study = studies.get("own", rk4)
    own = own_study["rungs"][0]
    est = list(rk4["reference"]["error_estimate"].values())
    est_known = [e for e in est if e is not None]
    return {
        "file": stem,
        "duration_s": rk4["duration_s"],
        "own": setting(own_study, 0),
        "own_max_rel": own["max_relative_difference"],
        "own_passes": own["passes"],
        "own_speedup": ratio(base["cpu_time_s"], own["cpu_time_s"]),
        "reference": setting(rk4, len(rk4["rungs"]) - 1),
        "reference_error": max(est_known) if est and len(est_known) == len(est) else None,
        "rk4_max_rel": base["max_relative_difference"],
        "rk4_cheapest": f"{rk4['rungs'][rk4['cheapest']['rung']]['setting']:g}" if rk4["cheapest"] else "none",
        "rk4_order": orders(rk4),
        "dp": adaptive(studies["dp"], base),
        "dp_cap": adaptive(studies["dp_cap"], base),
    }


def metric_lines(stem, studies):
    """Per metric: the reference, RK4's order and estimated error, the DP ladders' differences."""
    rk4 = studies["rk4"]
    lines = []
    down = lambda st, m: ", ".join(g3(r["metrics"][m]["relative_difference"]) if m in r["metrics"] else "n/a"
                                   for r in studies[st]["rungs"])
    for m in rk4["metrics"]:
        lines.append(f"| `{m}` | {g3(rk4['reference']['values'][m])} | {g3(rk4['observed_order'][m])} | "
                     f"{g3(rk4['reference']['error_estimate'][m])} | "
                     f"{g3(rk4['rungs'][0]['metrics'][m]['relative_difference'])} | {down('dp', m)} | "
                     f"{g3(studies['dp']['observed_order'].get(m))} | {down('dp_cap', m)} | "
                     f"{g3(studies['dp_cap']['observed_order'].get(m))} |")
    failed = []
    for st in STUDIES:
        if st in studies:
            failed += [f"{setting(studies[st], k)}{' (dt_max 1 ms)' if st == 'dp_cap' else ''}: {r['failure']}"
                       for k, r in enumerate(studies[st]["rungs"]) if not r["completed"]]
    return lines, failed


BEGIN = "<!-- convergence: generated by `scripts/gen_convergence_doc.py`; do not edit -->"
END = "<!-- convergence: end -->"


def load_kept():
    """{stem: ({study: json}, source.json, folder)} of docs/convergence/."""
    kept = {}
    for d in sorted(p for p in KEPT.iterdir() if p.is_dir()) if KEPT.exists() else []:
        studies = {s: json.loads((d / f"{s}.json").read_text()) for s in STUDIES if (d / f"{s}.json").exists()}
        source = json.loads((d / "source.json").read_text())
        kept[d.name] = (studies, source, d)
    return kept


def render(kept):
    """The generated part of the page."""
    out = [BEGIN, "",
           f"Tolerance {TOL:g} relative on every metric. Speed-ups are ratios of CPU time (the thread CPU time "
           "of each rung, `cpu_time_s` in convergence.json, one rung at a time) to RK4 at 1e-4 s on the same "
           "machine in the same `run`; in brackets the ratio of right-hand-side evaluations (exact).", "",
           "### The files' own settings against RK4", "",
           "| file | s | own setting | max rel. diff | speed-up | RK4 reference (est. error) | "
           "RK4 1e-4 s: max rel. diff | RK4: cheapest dt within tol | RK4 order |",
           "|---|---|---|---|---|---|---|---|---|"]
    rows = [(stem, row_of(stem, studies)) for stem, (studies, _, _) in kept.items()]
    for stem, r in rows:
        own_ok = "" if r["own_passes"] else " (outside tol)"
        out.append(f"| {stem} | {r['duration_s']:g} | {r['own']} | {g3(r['own_max_rel'])}{own_ok} | "
                   f"{g3(r['own_speedup'])} | {r['reference']} ({g3(r['reference_error'])}) | "
                   f"{g3(r['rk4_max_rel'])} | {r['rk4_cheapest']} | {r['rk4_order']} |")
    out += ["", "### Dormand-Prince 5(4) against the same RK4 reference", "",
            "| file | DP: cheapest within tol | max rel. diff | speed-up (evals) | order in rtol | "
            "DP, dt_max 1 ms: cheapest within tol | max rel. diff | speed-up (evals) | order in rtol |",
            "|---|---|---|---|---|---|---|---|---|"]
    for stem, r in rows:
        cells = []
        for st in ("dp", "dp_cap"):
            a = r[st]
            speed = f"{g3(a['speedup'])} ({g3(a['eval_ratio'])})" if a["speedup"] is not None else "-"
            cells.append(f"{a['setting']} | {g3(a['max_rel'])} | {speed} | {a['order']}")
        out.append(f"| {stem} | {' | '.join(cells)} |")
    details = []
    for stem, (studies, source, folder) in kept.items():
        lines, failed = metric_lines(stem, studies)
        rtols = ", ".join(f"{x['setting']:g}" for x in studies["dp"]["rungs"])
        details += [f"### {stem}", "",
                    f"| metric | RK4 reference | RK4 order | reference error (est.) | RK4 1e-4 s rel. diff | "
                    f"DP rel. diff at rtol {rtols} | DP order | DP dt_max 1 ms rel. diff | DP dt_max 1 ms order |",
                    "|---|---|---|---|---|---|---|---|---|"] + lines + [""]
        if failed:
            details += ["Rungs that did not complete:", ""] + [f"- {f}" for f in failed] + [""]
        undefined = studies["rk4"]["metrics_undefined"]
        if undefined:
            details += [f"Left out (undefined for this scenario): {', '.join(undefined)}.", ""]
        files = ", ".join(f"`{s}.json` {sha256(folder / (s + '.json'))[:12]}" for s in studies)
        details += [f"From `experiments/{stem}.yaml` sha256 {source['experiment_sha256'][:12]}: {files}.", ""]
    out += ["", "## Per metric", ""] + details + [END]
    return "\n".join(out) + "\n"


def page(kept, doc=DOC):
    """The whole page: the hand-written part kept, the generated part (between the marker lines) replaced;
    None when the page has no marker lines."""
    text = doc.read_text()
    if BEGIN not in text or END not in text:
        return None
    a, b = text.index(BEGIN), text.index(END) + len(END) + 1
    return text[:a] + render(kept) + text[b:]


def write_page():
    text = page(load_kept())
    if text is None:
        sys.exit(f"gen_convergence_doc: {DOC} has no marker lines {BEGIN} ... {END}")
    DOC.write_text(text)


def cmd_run(binary, stems):
    files = sorted((ROOT / "experiments").glob("*.yaml"))
    if stems:
        files = [f for f in files if f.stem in stems]
    work = ROOT / "build" / "convergence_doc"
    for f in files:
        print(f"gen_convergence_doc: {f.name}", flush=True)
        studies = run_file(binary, f, work / f.stem)
        d = KEPT / f.stem
        if d.exists():
            shutil.rmtree(d)
        d.mkdir(parents=True)
        for s, j in studies.items():
            shutil.copy(work / f.stem / s / "convergence.json", d / f"{s}.json")
        (d / "source.json").write_text(json.dumps({"experiment": f"experiments/{f.name}",
                                                   "experiment_sha256": sha256(f)}, indent=2) + "\n")
    write_page()
    print(f"gen_convergence_doc: wrote {DOC}")


def cmd_check(doc=DOC):
    kept = load_kept()
    problems = []
    for f in sorted((ROOT / "experiments").glob("*.yaml")):
        if f.stem not in kept:
            problems.append(f"{f.name} has no studies under docs/convergence/ (run: gen_convergence_doc.py run BIN {f.stem})")
        elif kept[f.stem][1]["experiment_sha256"] != sha256(f):
            problems.append(f"{f.name} changed since its studies ran (run: gen_convergence_doc.py run BIN {f.stem})")
    for stem in kept:
        if not (ROOT / "experiments" / f"{stem}.yaml").exists():
            problems.append(f"docs/convergence/{stem} has no experiment file")
    expected = page(kept, doc)
    if expected is None:
        problems.append(f"{doc} has no generated part (the marker lines {BEGIN} ... {END})")
    elif doc.read_text() != expected:
        problems.append(f"{doc} is not what docs/convergence/ renders to (run: gen_convergence_doc.py render)")
    for p in problems:
        print(f"gen_convergence_doc: stale: {p}", file=sys.stderr)
    return 1 if problems else 0


def csv_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def cmd_selftest(binary, tmp):
    """The studies of one file at 0.5 s; the row's numbers recomputed from convergence.csv and runs.csv."""
    work = pathlib.Path(tmp) / "selftest"
    if work.exists():
        shutil.rmtree(work)
    scenario = ROOT / "experiments" / f"{SELFTEST_FILE}.yaml"
    studies = run_file(binary, scenario, work, ["--set", "run.duration=0.5"])
    row = row_of(SELFTEST_FILE, studies)
    bad = []
    # the reference: the finest RK4 rung's values in runs.csv
    runs = csv_rows(work / "rk4" / "runs.csv")
    metrics = studies["rk4"]["metrics"]
    ref = {m: float(runs[-1][m]) for m in metrics}
    if runs[-1]["integrator.dt"] != f"{RK4_DT / 2 ** (RK4_RUNGS - 1):g}":
        bad.append(f"finest rk4 rung is dt {runs[-1]['integrator.dt']}")

    def max_rel(study, rung):
        rows = [r for r in csv_rows(work / study / "convergence.csv") if int(r["rung"]) == rung]
        vals = {r["metric"]: float(r["value"]) for r in rows}
        return max(abs(vals[m] - ref[m]) / max(abs(ref[m]), 1e-9) for m in metrics), rows[0]

    # RK4 at 1e-4 against the reference
    got, _ = max_rel("rk4", 0)
    if not math.isclose(got, row["rk4_max_rel"], rel_tol=1e-9, abs_tol=1e-15):
        bad.append(f"rk4 1e-4 max rel diff {row['rk4_max_rel']} in the row, {got} from convergence.csv")
    # the Dormand-Prince verdicts: the cheapest rung and every finer one within tol, none before it
    for st in ("dp", "dp_cap"):
        n = len(studies[st]["rungs"])
        rels = [max_rel(st, k)[0] for k in range(n)]
        passing = [k for k in range(n) if all(rels[j] <= TOL for j in range(k, n))]
        expect = f"rtol {studies[st]['rungs'][passing[0]]['setting']:g}" if passing else "none"
        if row[st]["setting"].split(" (")[0] != expect:
            bad.append(f"{st} cheapest {row[st]['setting']} in the row, {expect} from convergence.csv")
        if passing:
            _, r0 = max_rel("rk4", 0)
            _, rc = max_rel(st, passing[0])
            speed = float(r0["cpu_time_s"]) / float(rc["cpu_time_s"])
            if not math.isclose(speed, row[st]["speedup"], rel_tol=1e-9):
                bad.append(f"{st} speed-up {row[st]['speedup']} in the row, {speed} from convergence.csv")
    # the file runs Dormand-Prince at rtol 1e-6: its own study is kept, and its rung 0 is the own setting,
    # checked against the reference as convergence.csv gives it
    own_setting = "dormand_prince rtol 1e-06"
    if "own" not in studies or row["own"] != own_setting:
        bad.append(f"own setting of {SELFTEST_FILE}: {row['own']}, own study {'present' if 'own' in studies else 'absent'}")
    else:
        got, _ = max_rel("own", 0)
        if not math.isclose(got, row["own_max_rel"], rel_tol=1e-9, abs_tol=1e-15):
            bad.append(f"own max rel diff {row['own_max_rel']} in the row, {got} from convergence.csv")
    # the page renders this row
    for s in studies:
        shutil.copy(work / s / "convergence.json", work / f"{s}.json")
    text = render({SELFTEST_FILE: (studies, {"experiment_sha256": sha256(scenario)}, work)})
    if f"| {SELFTEST_FILE} | 0.5 | {own_setting} |" not in text:
        bad.append("the rendered page has no row for it")
    for b in bad:
        print(f"gen_convergence_doc: selftest: {b}", file=sys.stderr)
    return 1 if bad else 0


def main(argv):
    if len(argv) >= 3 and argv[1] == "run":
        cmd_run(argv[2], argv[3:])
        return 0
    if argv[1:] == ["render"]:
        write_page()
        return 0
    if len(argv) in (2, 3) and argv[1] == "check":
        return cmd_check(pathlib.Path(argv[2]) if len(argv) == 3 else DOC)
    if len(argv) == 4 and argv[1] == "selftest":
        return cmd_selftest(argv[2], argv[3])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
