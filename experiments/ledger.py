#!/usr/bin/python3
"""The reproduction ledger: every headline number of the five papers beside snakesim's.

Usage:
  ledger.py run SNAKESIM OUTDIR [--quick] [--jobs N] [--test-bin DIR] [--reuse] [--only 000,003]
      runs the paper experiments (in parallel, with progress) and writes
      OUTDIR/ledger.csv and OUTDIR/reproduction.md; --reuse keeps the runs
      already under OUTDIR/runs (a failed run is always rerun); --only runs
      and writes the rows of the papers named (a partial ledger: for
      development, never for the committed one)
  ledger.py markdown LEDGER.csv OUT.md
      writes the markdown page from a ledger
  ledger.py check LEDGER.csv PAGE.md
      exit 1 when PAGE.md is not what `markdown` makes of LEDGER.csv

The tolerances are fixed in TOLERANCES below, before any result is read;
`status` is decided from them alone. --quick uses coarse grids and short runs
(for tests of the script, never for the committed ledger).
"""
import csv, io, json, math, os, subprocess, sys, time
from concurrent.futures import ThreadPoolExecutor, as_completed

HERE = os.path.dirname(os.path.abspath(__file__))
COLUMNS = ["paper", "figure_or_table", "quantity", "unit", "paper_value", "snakesim_value", "reading", "tolerance",
           "status"]
STATUSES = ("reproduced", "trend_reproduced", "differs", "not_applicable")

# ---- tolerances, set before looking at any result ----------------------------
# kind rel: |s - p| <= tol |p|; abs: |s - p| <= tol; sign: same sign as the paper
# (the trend; only for effects, changes and gains, where the sign is the
# trend); digits: equal to the paper's printed digits (half a unit of its
# last digit; paper value given as text); all: every case holds; bool: equal; equal: the same value (a
# design level; 1e-9 relative); info: the paper prints no
# number to compare (not_applicable, the value is shown). A rel/abs row that misses its
# tolerance but has the paper's sign (trend_sign) is trend_reproduced.
TOLERANCES = {
    "000_flat_speed": ("rel", 0.10, False),
    "000_friction_speed": ("rel", 0.25, True),
    "000_friction_torque": ("rel", 0.25, True),
    "000_stair_climbed": ("bool", None, False),
    "000_stair_speed": ("rel", 0.10, False),
    "000_kc_gain": ("rel", 0.25, True),
    "000_best_kc": ("abs", 1.0, False),
    "000_sweep_climbed": ("info", None, False),
    "000_spread_climbed": ("all", None, False),
    "000_spread_speed": ("rel", 0.10, False),
    "000_spread_gain": ("rel", 0.25, True),
    "000_spread_best_kc": ("abs", 1.0, False),
    "000_spread_sd": ("info", None, False),
    "001_coefficient": ("digits", None, False),
    "001_prop": ("all", None, False),
    "002_energy": ("rel", 0.10, False),
    "002_taguchi_level": ("equal", None, False),
    "002_taguchi_gain": ("rel", 0.25, True),
    "002_taguchi_dominant": ("bool", None, False),
    "003_distance": ("rel", 0.25, False),
    "003_torque": ("rel", 0.25, False),
    "003_rate": ("rel", 0.25, False),
    "003_eta_coefficient": ("rel", 0.25, False),
    "003_eta": ("info", None, False),
    "004_creep": ("sign", None, False),
    "004_slip": ("info", None, False),
    "004_optimum_trend": ("all", None, False),
    "004_optimum_values": ("info", None, False),
    # a creeping body does not cross itself (paper 004 shows none); snakesim's
    # summary.json self_intersecting flag (metrics/self_intersection.hpp)
    "004_self_intersection": ("bool", None, False),
}


def tolText(key):
    kind, tol, trend = TOLERANCES[key]
    if kind == "rel":
        return f"{tol * 100:g} % of the paper" + ("; sign for the trend" if trend else "")
    if kind == "abs":
        return f"+-{tol:g}"
    if kind == "digits":
        return "the printed digits"
    if kind == "equal":
        return "the same level"
    return {"info": "none (the paper prints curves only)", "bool": "equal", "all": "every case holds (most: trend)", "sign": "same sign (trend only)"}[kind]


def decide(key, paper, value):
    """Status of one row from its tolerance (TOLERANCES) alone."""
    kind, tol, trend = TOLERANCES[key]
    if value is None:
        return "not_applicable"
    if kind == "info":
        return "not_applicable"
    if kind == "bool":
        return "reproduced" if bool(paper) == bool(value) else "differs"
    if kind == "equal":
        return "reproduced" if abs(value - paper) <= 1e-9 * max(abs(paper), 1.0) else "differs"
    if kind == "all":
        held, total = value[0], value[1]
        return "reproduced" if held == total else ("trend_reproduced" if 2 * held > total else "differs")
    if kind == "sign":
        return "trend_reproduced" if value > 0 else "differs"
    if kind == "digits":
        mant = paper.lower().split("e")[0]
        exp = int(paper.lower().split("e")[1]) if "e" in paper.lower() else 0
        decimals = len(mant.split(".")[1]) if "." in mant else 0
        return "reproduced" if abs(value - float(paper)) <= 0.5 * 10.0 ** (exp - decimals) else "differs"
    err = abs(value - paper) / (abs(paper) if kind == "rel" else 1.0)
    if err <= tol:
        return "reproduced"
    if trend and value * paper > 0:
        return "trend_reproduced"
    return "differs"


# ---- the readings: which one the ledger prefers, and why ----------------------
READINGS = [
    ("000 link length", "`robot.link_length` 0.07 / 0.14 m",
     "0.14 m: the paper's kinematics write l_i = 2l, and H holds 2l and l with l = 0.07 m, so its links were "
     "0.14 m long if the authors put 0.07 m into H; the flat-ground speed agrees only with 0.14 m (rows below)"),
    ("000 contact face and friction point", "`environment.terrain.contact.face: nearest | entry`, "
     "`environment.terrain.contact.friction_at: contact_point | com`",
     "none preferred, all four run: sec. 2.3 gives each face its own frame (entry) and says friction acts on each "
     "link's centre of mass, while eq 30 takes the contact point's slip and Fig. 5 draws the forces at p_k"),
    ("001 control-oriented l", "`environment.water.l_reading: half_length | link_length`",
     "link_length: Table 2 defines l of the control-oriented model as the length of a link (Table 1's l is the "
     "complex model's half length)"),
    ("002 eq 14", "metrics `energy_per_distance_J_per_m` (absolute joint power), `_printed_` (sum tau_i omega_i, "
     "signed link rates), `_net_` (net joint work)",
     "absolute joint power: the printed form is signed and can be negative, which an energy cannot; net work "
     "hides the braking the actuators do"),
    ("004 static friction axis", "`environment.ground.f_static_t/l_t` or `f_static_n/l_n` (coulomb_static)",
     "normal: the text's subscripts and Simulation Three's grouping put the 5 N static force on the normal axis; "
     "the experiment files keep the tangential reading and the ledger runs both"),
    ("004 serpenoid phase", "`gait.phase_reference: paper002 | paper004`",
     "paper004 for paper 004's runs: its eq 8 integrates the curvature mid-link to mid-link (no -K_n pi / n)"),
]


def row(paper, fig, quantity, unit, paper_value, value, reading, key, fmt="{:.4g}", note=""):
    status = decide(key, paper_value, value) if value is not None else "not_applicable"
    def show(v):
        if v is None:
            return note or "n/a"
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, tuple):
            # (held, total[, the cases that fail]): the failing cases named, so the row is per case
            fails = f"; fails: {', '.join(v[2])}" if len(v) > 2 and v[2] else ""
            partial = f"; holds on the points run: {', '.join(v[3])}" if len(v) > 3 and v[3] else ""
            return f"{v[0]} of {v[1]} cases{fails}{partial}"
        if isinstance(v, str):
            return v
        return fmt.format(v)
    return {"paper": paper, "figure_or_table": fig, "quantity": quantity, "unit": unit,
            "paper_value": show(paper_value), "snakesim_value": show(value), "reading": reading,
            "tolerance": tolText(key), "status": status}


# ---- running snakesim ----------------------------------------------------------
class Runner:
    def __init__(self, exe, out, jobs, reuse=False, only=()):
        self.exe, self.out, self.jobs, self.reuse, self.only = exe, out, jobs, reuse, set(only)
        self.tasks = {}
        self.failed = {}

    def wanted(self, name):
        """Task names start with p<paper>_ (p000_flat_0.07): --only keeps those papers."""
        return not self.only or name[1:4] in self.only

    def run(self, name, scenario, sets=()):
        if not self.wanted(name):
            return
        self.tasks[name] = ["run", os.path.join(HERE, scenario), "--out", os.path.join(self.out, name)] + \
                           [x for s in sets for x in ("--set", s)]

    def sweep(self, name, scenario, grids, sets=()):
        if not self.wanted(name):
            return
        # --force: the ledger owns its runs folder (a rerun without --reuse replaces the sweep)
        self.tasks[name] = ["sweep", os.path.join(HERE, scenario), "--out", os.path.join(self.out, name), "--force"] + \
                           [x for g in grids for x in ("--grid", g)] + [x for s in sets for x in ("--set", s)]

    def taguchi(self, name, scenario, factors, response, goal, sets=(), array=None):
        """A Taguchi study (snakesim taguchi): one thread, since the ledger runs tasks side by side;
        array forces one (--array), None = the smallest that holds the factors."""
        if not self.wanted(name):
            return
        self.tasks[name] = ["taguchi", os.path.join(HERE, scenario), "--out", os.path.join(self.out, name),
                            "--response", response, "--goal", goal, "--jobs", "1", "--force"] + \
                           (["--array", array] if array else []) + \
                           [x for f in factors for x in ("--factor", f)] + [x for s in sets for x in ("--set", s)]

    def search(self, name, scenario, key, bracket, tol, maximise, sets=()):
        """A golden-section search (snakesim search); exit 2 with search.json bracketed false is a result."""
        if not self.wanted(name):
            return
        self.tasks[name] = ["search", os.path.join(HERE, scenario), "--out", os.path.join(self.out, name),
                            "--key", key, "--bracket", bracket, "--tol", str(tol), "--maximise", maximise, "--force"] + \
                           [x for s in sets for x in ("--set", s)]
    def searchArgs(self, name, scenario, args, sets=()):
        """A search (snakesim search) with its own options, as a list."""
        if not self.wanted(name):
            return
        # --force: the ledger owns its runs folder (a rerun without --reuse replaces the search)
        self.tasks[name] = ["search", os.path.join(HERE, scenario), "--out", os.path.join(self.out, name), "--force"] + \
                           list(args) + [x for s in sets for x in ("--set", s)]

    def execute(self):
        start = time.time()
        done, failed = 0, {}
        def one(name):
            t0 = time.time()
            folder = os.path.join(self.out, name)
            if self.reuse and any(os.path.exists(os.path.join(folder, f))
                                  for f in ("summary.json", "results.csv", "optimum.json", "search.json")):
                return name, 0, [], 0.0
            r = subprocess.run([self.exe] + self.tasks[name], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True)
            rc = r.returncode
            if rc == 2 and self.tasks[name][0] == "search" and os.path.exists(os.path.join(folder, "search.json")):
                rc = 0 if json.load(open(os.path.join(folder, "search.json"))).get("bracketed") is False else rc
            # a sweep whose cases did not all run (exit 3) is a result: results.csv says which and why
            # (its completed and failure columns), and the readers leave those cases out by name
            if rc == 3 and self.tasks[name][0] == "sweep" and os.path.exists(os.path.join(folder, "results.csv")):
                rc = 0
            return name, rc, r.stderr.strip().splitlines()[-1:] , time.time() - t0
        with ThreadPoolExecutor(max_workers=self.jobs) as ex:
            for f in as_completed([ex.submit(one, n) for n in self.tasks]):
                name, rc, err, dt = f.result()
                done += 1
                if rc != 0:
                    failed[name] = err[0] if err else f"exit {rc}"
                print(f"[{done}/{len(self.tasks)}] {name}: {'ok' if rc == 0 else 'FAILED ' + failed[name]} "
                      f"({dt:.1f} s; {time.time() - start:.0f} s in all)", flush=True)
        self.failed = failed

    def summary(self, name):
        if name in self.failed or name not in self.tasks:
            return None
        return json.load(open(os.path.join(self.out, name, "summary.json")))

    def metric(self, name, key):
        s = self.summary(name)
        return None if s is None or not s.get("completed", True) else s["metrics"][key]

    def searched(self, name):
        if name in self.failed or name not in self.tasks:
            return None
        return json.load(open(os.path.join(self.out, name, "search.json")))

    def trajectory(self, name):
        return list(csv.DictReader(open(os.path.join(self.out, name, "trajectory.csv"))))

    def results(self, name, table="results.csv"):
        if name in self.failed or name not in self.tasks:
            return None
        return list(csv.DictReader(open(os.path.join(self.out, name, table))))

    def study(self, name, file):
        """A JSON file of a study folder (optimum.json, search.json); None when the task failed."""
        if name in self.failed or name not in self.tasks or not os.path.exists(os.path.join(self.out, name, file)):
            return None
        return json.load(open(os.path.join(self.out, name, file)))


def negPeak(rows, col, t0=4.0, period=2.0):
    """Mean over whole gait cycles after t0 of the cycle minimum of a column (paper 000 head spring torque)."""
    cycles = {}
    for r in rows:
        t = float(r["time_s"])
        if t >= t0:
            k = int((t - t0) // period)
            cycles[k] = min(cycles.get(k, 1e9), float(r[col]))
    full = [v for k, v in cycles.items() if k < max(cycles)]
    return sum(full) / len(full)


# ---- the experiments ------------------------------------------------------------
LINK_LENGTHS = (0.07, 0.14)
# the ledger's stated limits for paper 004's torque wave (the paper gives none): 60 and 30 deg, symmetric,
# the stop's default stiffness 100 N m/rad and damping 1 N m s/rad (0.8 N m holds a joint 0.008 rad past)
TORQUE_WAVE_LIMITS_DEG = (60, 30)
# paper 000 sec. 4.2: the stair's front face 5 cm ahead of the head tip at t = 0, for each link length
# (paper000_stair.yaml: 6 links, straight at initial.pose [0, 0, 0], so the head tip is at 6 L)
P000_LINKS = 6
P000_STAIR_AHEAD_M = 0.05


def stairX0(L):
    """The stair's front face x0 (m) for link length L: 5 cm ahead of the head tip."""
    return round(P000_LINKS * L + P000_STAIR_AHEAD_M, 6)


def stairSpread(L, offsets):
    """The spread's stair positions: x0 +- the offsets (m)."""
    return "[" + ",".join(f"{round(stairX0(L) + d, 6):g}" for d in offsets) + "]"


# paper 000 contact readings (sec. 2.3): the face that measures the depth, where friction acts
P000_CONTACT = {"nearest_point": [],
                "entry_point": ["environment.terrain.contact.face=entry"],
                "nearest_com": ["environment.terrain.contact.friction_at=com"],
                "entry_com": ["environment.terrain.contact.face=entry", "environment.terrain.contact.friction_at=com"]}
P000_CONTACT_TEXT = {"nearest_point": "nearest face, friction at the contact point",
                     "entry_point": "entry face, friction at the contact point",
                     "nearest_com": "nearest face, friction at the link CoM",
                     "entry_com": "entry face, friction at the link CoM"}
# the k_c sweep's spread: 3 stair positions (paper: 5 cm ahead of the head, +-2 cm) x 3 starting phases
# (0, 1/3, 2/3 of a cycle), on a coarse k_c grid that holds the paper's 0 and 10.1
P000_SPREAD_GRIDS = ["controller.k_c=[0,2.5,5,7.5,10.1,12.5,15]",
                     "gait.phase=[0,2.0943951023931953,4.1887902047863905]"]
P000_SPREAD_OFFSETS = (-0.02, 0.0, 0.02)
P000_SPREAD_QUICK = ["controller.k_c=[0,10.1]", "gait.phase=[0,3.14159]"]
P000_SPREAD_OFFSETS_QUICK = (-0.02, 0.02)
P001_GRIDS = {"alpha": "gait.alpha=0.0872664626:1.0471975512:0.0872664626",
              "omega": "gait.omega=0.5235987756:3.6651914292:0.5235987756",
              "delta": "gait.delta=0.1745329252:1.5707963268:0.1745329252"}
P001_QUICK = {"alpha": "gait.alpha=[0.0872664626,0.1745329252,0.2617993878]",
              "omega": "gait.omega=[0.5235987756,1.5707963268]",
              "delta": "gait.delta=[0.1745329252,0.5235987756,1.5707963268]"}
P001_MODELS = {"complex": ("paper001_complex.yaml", []),
               "co_half": ("paper001_control_oriented.yaml", ["environment.water.l_reading=half_length"]),
               "co_link": ("paper001_control_oriented.yaml", ["environment.water.l_reading=link_length"]),
               "robot": ("paper001_robot.yaml", [])}
P001_MODEL_TEXT = {"complex": ("complex model", "-"), "co_half": ("control-oriented model", "l = link_length / 2"),
                   "co_link": ("control-oriented model", "l = link_length"), "robot": ("robot-like case", "-")}
P004_AXES = {"tangential": ["environment.ground.f_static_n=0", "environment.ground.l_n=0"],
             "normal": ["environment.ground.f_static_t=0", "environment.ground.l_t=0",
                        "environment.ground.f_static_n=5", "environment.ground.l_n=1.0e-5"]}
# paper 002 sec. III: its Taguchi study (experiments/paper002_taguchi.sh's factors), Tables 6-7 and the text
P002_FACTORS = ["gait.K_n=1,2", "robot.link_length=0.08,0.10,0.12,0.14", "robot.link_mass=0.10,0.12,0.14,0.16",
                "gait.alpha=0.4,0.5,0.6,0.7"]
P002_FACTOR_TEXT = (("gait.K_n", "K_n", ""), ("robot.link_length", "l", "m"), ("robot.link_mass", "m", "kg"),
                    ("gait.alpha", "alpha", "rad"))
P002_OPTIMUM = {"coulomb": {"gait.K_n": 1, "robot.link_length": 0.14, "robot.link_mass": 0.10, "gait.alpha": 0.5},
                "viscous": {"gait.K_n": 1, "robot.link_length": 0.14, "robot.link_mass": 0.10, "gait.alpha": 0.4}}
P002_GAIN_PERCENT = {"coulomb": 52.0, "viscous": 38.0}
# paper 004 Fig. 9: golden-section searches for the winding angle (experiments/paper004_winding_angle.sh's
# environment and bracket, a coarser tolerance and mu_t grid)
P004_WIND_BRACKET = "0.174533,1.570796"  # 10 ... 90 deg
P004_WIND_KN = (1, 2, 3)
P004_WIND_MU_T = (0, 0.1, 0.2, 0.3)
P004_WIND_MU_T_QUICK = (0, 0.3)
P004_WIND_MU_N = (0.6, 0.8, 1.0)  # at K_n 1, mu_t 0.1
P004_WIND_TOL_RAD = 0.02
P004_WIND_TOL_QUICK_RAD = 0.1
P004_WIND_SETS = ["environment.ground.f_static_n=5", "environment.ground.l_n=0", "environment.ground.f_static_t=0",
                  "environment.ground.l_t=0"]


def windName(kn, mut, mun):
    return f"p004_wind_Kn{kn}_mut{mut}_mun{mun}"


def plan(r, quick):
    r.quick = quick
    short = ["run.duration=6"] if quick else []
    for L in LINK_LENGTHS:
        ll = [f"robot.link_length={L}"]
        # the stair 5 cm ahead of the head at this link length (paper 000 sec. 4.2)
        ls = ll + [f"environment.terrain.stair.x0={stairX0(L):g}"]
        for mode, cs in P000_CONTACT.items():
            tag = "" if mode == "nearest_point" else "_" + mode
            r.run(f"p000_flat_{L}{tag}", "paper000_flat.yaml", ll + cs + short)
            r.run(f"p000_flat040_{L}{tag}", "paper000_flat_mu040.yaml", ll + cs + short)
            r.run(f"p000_stair0_{L}{tag}", "paper000_stair.yaml", ls + cs + ["controller.k_c=0"] + short)
            r.run(f"p000_stair10_{L}{tag}", "paper000_stair.yaml", ls + cs + ["controller.k_c=10.1"] + short)
        r.sweep(f"p000_kc_{L}", "paper000_stair.yaml", ["controller.k_c=0:15:1.5" if quick else "controller.k_c=0:15:0.1"],
                ls + short)
        spread = (P000_SPREAD_QUICK if quick else P000_SPREAD_GRIDS) + [
            "environment.terrain.stair.x0=" + stairSpread(L, P000_SPREAD_OFFSETS_QUICK if quick else P000_SPREAD_OFFSETS)]
        r.sweep(f"p000_kcspread_{L}", "paper000_stair.yaml", spread, ll + short)
        # golden section on k_c for the best climbing speed (a run that does not climb has none: never the best)
        r.searchArgs(f"p000_search_{L}", "paper000_stair.yaml",
                 ["--key", "controller.k_c", "--bracket", "0,15", "--maximise", "climbing_speed_m_per_s",
                  "--tol", "2" if quick else "0.2"], ls + short)
    grids = P001_QUICK if quick else P001_GRIDS
    for m, (sc, sets) in P001_MODELS.items():
        shape = ["gait.pattern=[lateral_undulation,eel_like]"]
        if m != "robot":
            shape = ["robot.links=[5,10,20]"] + shape
        for p, g in grids.items():
            r.sweep(f"p001_{m}_{p}", sc, shape + [g], sets + (["run.duration=6"] if quick else []))
    for fr in ("coulomb", "viscous"):
        r.run(f"p002_{fr}", f"paper002_{fr}.yaml", ["run.duration=4"] if quick else [])
        # paper 002's own array, L32 (the smallest for its factors would be L16(4^4 2^3))
        r.taguchi(f"p002_taguchi_{fr}", f"paper002_{fr}.yaml", P002_FACTORS, "energy_per_distance_J_per_m", "smaller",
                  ["run.duration=4"] if quick else [], array="L32")
    r.run("p003_locomotion", "paper003_locomotion.yaml", ["run.duration=2"] if quick else [])
    for case in ("case1", "case2"):
        for axis, sets in P004_AXES.items():
            for phase in ("paper002", "paper004"):
                r.run(f"p004_{case}_{axis}_{phase}", f"paper004_{case}.yaml",
                      sets + [f"gait.phase_reference={phase}"] + (["run.duration=2"] if quick else []))
    tol = P004_WIND_TOL_QUICK_RAD if quick else P004_WIND_TOL_RAD
    cases = [(kn, mut, 0.8) for kn in P004_WIND_KN for mut in (P004_WIND_MU_T_QUICK if quick else P004_WIND_MU_T)]
    cases += [(1, 0.1, mun) for mun in P004_WIND_MU_N if (1, 0.1, mun) not in cases]
    for kn, mut, mun in cases:
        r.search(windName(kn, mut, mun), "paper004_case1.yaml", "gait.alpha", P004_WIND_BRACKET, tol,
                 "locomotive_efficiency", P004_WIND_SETS + [f"gait.K_n={kn}", f"environment.ground.mu_t={mut}",
                                                            f"environment.ground.mu_n={mun}"])
    r.run("p004_torque_wave", "paper004_torque_wave.yaml", ["run.duration=2"] if quick else [])
    # the same with joint limits (paper 004 gives none; the stop's default stiffness and damping)
    for deg in TORQUE_WAVE_LIMITS_DEG:
        r.run(f"p004_torque_wave_limit{deg}", "paper004_torque_wave.yaml",
              [f"robot.joint_limit={deg * 3.141592653589793 / 180!r}"] + (["run.duration=2"] if quick else []))


P001_LINEARITY_TOL = 0.10  # Prop 4 "almost linearly": max/min of v/omega over the omega grid <= 1.10 (docs/water.md)


def propositions(r, m):
    """Paper 001 Props 2-4 over (N, gait) cases of one model: (held, total) per claim.

    The same claims, grids and tolerance as tests/environment/proposition_001_test.cpp. Prop 3 rows take
    power_last_cycle_W (eq 28 over the last whole gait cycle: eq 28 is written for one complete cycle, and the
    last one of the 30 s run is the steady state Prop 4 converges to; average_power_cycles_W also holds the
    start-up cycles)."""
    class Cases(dict):
        """case -> [(x, y), ...] of one sweep; .notrun: case -> the grid points of that sweep snakesim did not run
        (it refuses a body that starts inside itself), left out of the claim and named in the row"""
        notrun = None
    def cases(name, x, y):
        rows = r.results(name)
        if rows is None:
            return None
        by = Cases()
        by.notrun = {}
        for row_ in rows:
            n = row_.get("robot.links", "")
            k = (f"N {n} " if n else "") + row_["gait.pattern"]
            by.setdefault(k, [])
            if row_["completed"] != "1":
                why = "starts inside itself" if "inside itself" in row_.get("failure", "") else "did not complete"
                by.notrun.setdefault(k, []).append(f"{x.split('.')[-1]} {math.degrees(float(row_[x])):.0f} deg: {why}")
                continue
            by[k].append((float(row_[x]), float(row_[y])))
        for k in by:
            by[k].sort()
        return by
    def count(cs, test):
        if cs is None:
            return None
        named = lambda k: k + (f" (not run: {'; '.join(cs.notrun[k])})" if cs.notrun.get(k) else "")
        fails = [named(k) for k, c in cs.items() if not test(c)]
        # a case that holds on the points run, with some not run, is named too
        partial = [named(k) for k, c in cs.items() if test(c) and cs.notrun.get(k)]
        return (len(cs) - len(fails), len(cs), fails, partial)
    ys = lambda c: [y for _, y in c]
    rising = lambda c: all(b > a for a, b in zip(ys(c), ys(c)[1:]))
    falling = lambda c: all(b < a for a, b in zip(ys(c), ys(c)[1:]))
    def linear(c):
        k = [y / x for x, y in c]
        return max(k) <= (1 + P001_LINEARITY_TOL) * min(k)
    v, P = "average_speed_m_per_s", "power_last_cycle_W"
    return [
        ("Prop 2.1", "velocity rises with omega", count(cases(f"p001_{m}_omega", "gait.omega", v), rising)),
        ("Prop 4", "velocity almost linear in omega (v/omega within 10 %)",
         count(cases(f"p001_{m}_omega", "gait.omega", v), linear)),
        ("Prop 2.2", "velocity rises with alpha, 5-15 deg",
         count(cases(f"p001_{m}_alpha", "gait.alpha", v), lambda c: rising(c[:3]))),
        ("Prop 2.2", "velocity rises with alpha, 5-60 deg", count(cases(f"p001_{m}_alpha", "gait.alpha", v), rising)),
        ("Prop 2.4", "interior maximum of velocity in delta, 10-90 deg",
         count(cases(f"p001_{m}_delta", "gait.delta", v), lambda c: 0 < ys(c).index(max(ys(c))) < len(c) - 1)),
        ("Prop 3", "power (last cycle) rises with alpha", count(cases(f"p001_{m}_alpha", "gait.alpha", P), rising)),
        ("Prop 3", "power (last cycle) rises with omega", count(cases(f"p001_{m}_omega", "gait.omega", P), rising)),
        ("Prop 3", "power (last cycle) falls with delta, 10-90 deg",
         count(cases(f"p001_{m}_delta", "gait.delta", P), falling)),
    ]


def coefficients(test_bin):
    exe = os.path.join(test_bin, "hydrodynamics_test")
    if not os.path.exists(exe):
        return {}
    out = subprocess.run([exe, "--gtest_filter=Hydrodynamics.GeometryFormulasReproducePaper001Coefficients"],
                         capture_output=True, text=True).stdout
    return {w[1]: float(w[2]) for w in (line.split() for line in out.splitlines()) if w and w[0] == "ledger_coefficient"}


def p000ModeRows(r, L, mode):
    """Paper 000 flat speed, friction effect and stair under one contact reading (sec. 2.3) and link length."""
    out = []
    tag = "" if mode == "nearest_point" else "_" + mode
    rd = f"link_length {L} m; {P000_CONTACT_TEXT[mode]}"
    v = {k: r.metric(f"p000_{k}_{L}{tag}", "forward_velocity_m_per_s") for k in ("flat", "flat040")}
    cm = {k: (None if x is None else 100 * x) for k, x in v.items()}
    out.append(row("000", "sec. 4.1", "flat-ground speed, mu 0.82", "cm/s", 2.18, cm["flat"], rd, "000_flat_speed"))
    eff = None if None in (cm["flat"], cm["flat040"]) else 100 * (cm["flat"] / cm["flat040"] - 1)
    out.append(row("000", "sec. 4.1", "speed change, mu 0.40 -> 0.82", "%", 13.7, eff, rd, "000_friction_speed"))
    tq = None
    if None not in (v["flat"], v["flat040"]):
        n82 = negPeak(r.trajectory(f"p000_flat_{L}{tag}"), "spring_tau_5_Nm")
        n40 = negPeak(r.trajectory(f"p000_flat040_{L}{tag}"), "spring_tau_5_Nm")
        tq = 100 * (abs(n40) / abs(n82) - 1)
    out.append(row("000", "Fig. 6", "head spring torque peak change, mu 0.82 -> 0.40", "%", 16.3, tq, rd,
                   "000_friction_torque"))
    rd += f"; stair front face at x0 = {stairX0(L):g} m, 5 cm ahead of the head"
    st = {k: r.summary(f"p000_{k}_{L}{tag}") for k in ("stair0", "stair10")}
    m = {k: (None if x is None or not x.get("completed", True) else x["metrics"]) for k, x in st.items()}
    climbed = None if m["stair10"] is None else m["stair10"]["climbed"]
    out.append(row("000", "sec. 4.2", "stair climbed, k_c 10.1", "", True, climbed, rd, "000_stair_climbed"))
    def why(k):
        if m[k] is None:
            return "run failed"
        t = m[k]["stuck_time_s"]
        return "not climbed" + ("" if t is None else f" (stuck from t = {t:.3g} s)")
    sp = {k: (None if m[k] is None or m[k]["climbing_speed_m_per_s"] is None else 100 * m[k]["climbing_speed_m_per_s"])
          for k in m}
    out.append(row("000", "sec. 4.2", "mean speed over the stair run, k_c 10.1", "cm/s", 2.13, sp["stair10"], rd,
                   "000_stair_speed", note=why("stair10")))
    gain = None if None in (sp["stair0"], sp["stair10"]) else 100 * (sp["stair10"] / sp["stair0"] - 1)
    note = "; ".join(f"k_c {'0' if k == 'stair0' else '10.1'} {why(k)}" for k in m if sp[k] is None)
    out.append(row("000", "Fig. 9", "speed gain of k_c 10.1 over k_c 0", "%", 24.8, gain, rd, "000_kc_gain",
                   note=note))
    return out


def p000SpreadRows(r, L):
    """The k_c sweep over 3 stair positions x 3 starting phases: mean and spread (nearest face, contact point)."""
    out = []
    rd = (f"link_length {L} m; {P000_CONTACT_TEXT['nearest_point']}; mean over stair x0 in {stairSpread(L, P000_SPREAD_OFFSETS)} m "
          "x starting phase in {0, 1/3, 2/3} cycle")
    rows_ = r.results(f"p000_kcspread_{L}")
    by = {}
    for x in rows_ or []:
        by.setdefault(float(x["controller.k_c"]), {})[(x["environment.terrain.stair.x0"], x["gait.phase"])] = \
            float(x["climbing_speed_m_per_s"]) if x.get("climbed") == "1" else None
    def stats(vals):
        vals = [v for v in vals if v is not None]
        if not vals:
            return None, None
        mean = sum(vals) / len(vals)
        return mean, (sum((v - mean) ** 2 for v in vals) / (len(vals) - 1)) ** 0.5 if len(vals) > 1 else 0.0
    k10 = by.get(10.1)
    held = None if k10 is None else (sum(1 for v in k10.values() if v is not None), len(k10))
    out.append(row("000", "sec. 4.2", "stair climbed at k_c 10.1, every stair position and phase", "cases", "holds",
                   held, rd, "000_spread_climbed"))
    mean, sd = stats(list(k10.values())) if k10 else (None, None)
    out.append(row("000", "sec. 4.2", "mean climbing speed at k_c 10.1 (climbing cases)", "cm/s", 2.13,
                   None if mean is None else 100 * mean, rd, "000_spread_speed", note="no case climbed"))
    out.append(row("000", "sec. 4.2", "standard deviation of that speed over the cases", "cm/s", "none printed",
                   None if sd is None else 100 * sd, rd, "000_spread_sd", note="no case climbed"))
    gains = []
    if k10 and 0.0 in by:
        for case, v10 in k10.items():
            v0 = by[0.0].get(case)
            if v10 is not None and v0 is not None:
                gains.append(100 * (v10 / v0 - 1))
    gmean, gsd = stats(gains)
    out.append(row("000", "Fig. 9", "mean gain of k_c 10.1 over k_c 0 (cases where both climbed)", "%", 24.8, gmean,
                   rd, "000_spread_gain", note="no case where both climbed"))
    out.append(row("000", "Fig. 9", "standard deviation of that gain over the cases", "%", "none printed", gsd, rd,
                   "000_spread_sd", note="no case where both climbed"))
    # the mean curve: a case that does not climb counts as speed 0 over the stair
    curve = {k: sum(v or 0.0 for v in c.values()) / len(c) for k, c in by.items()}
    best = max(curve, key=curve.get) if curve and max(curve.values()) > 0 else None
    out.append(row("000", "Fig. 9", "best k_c of the mean curve (a case not climbing counts 0)", "", 10.1, best, rd,
                   "000_spread_best_kc", note="no case climbed"))
    return out


def rows(r, test_bin):
    out = []
    # paper 000
    for L in LINK_LENGTHS:
        for mode in P000_CONTACT:
            out += p000ModeRows(r, L, mode)
        rd = (f"link_length {L} m; {P000_CONTACT_TEXT['nearest_point']}; stair front face at x0 = {stairX0(L):g} m, "
              "5 cm ahead of the head")
        sw = r.results(f"p000_kc_{L}")
        climbers = None if sw is None else [x for x in sw if x.get("climbed") == "1"]
        best = None
        if climbers:
            best = float(max(climbers, key=lambda x: float(x["climbing_speed_m_per_s"]))["controller.k_c"])
        out.append(row("000", "Fig. 9", "best k_c of the sweep 0..15 (climbing runs only)", "", 10.1, best, rd,
                       "000_best_kc", note="no k_c climbed"))
        out.append(row("000", "Fig. 9", "runs of the 151-point sweep that climbed the stair", "runs", "all",
                       None if sw is None else f"{len(climbers)} of {len(sw)}", rd, "000_sweep_climbed"))
        se = r.searched(f"p000_search_{L}")
        sb = None if se is None or not se.get("best") else se["best"]["values"]["controller.k_c"]
        why = r.failed.get(f"p000_search_{L}", "no evaluated k_c climbed").split(": error: ")[-1].split(" (the ")[0]
        out.append(row("000", "Fig. 9", "best k_c by golden-section search on climbing speed", "", 10.1, sb, rd,
                       "000_best_kc", note=why))
        out += p000SpreadRows(r, L)
    # paper 001
    co = coefficients(test_bin)
    printed = {"c_t": "0.2639", "c_n": "4.2", "mu_n": "0.3957", "lambda1": "2.2988e-7", "lambda2": "4.3103e-4"}
    for k, p in printed.items():
        out.append(row("001", "Table 1", f"{k} from ref. [2]'s geometry formulas", "SI", p, co.get(k),
                       "l = link_length / 2 (0.07 m)", "001_coefficient", fmt="{:.6g}", note="hydrodynamics_test not built"))
    for m in P001_MODELS:
        model, reading = P001_MODEL_TEXT[m]
        for fig, claim, held in propositions(r, m):
            out.append(row("001", fig, f"{model}: {claim}", "cases (N, gait)", "holds", held, reading, "001_prop"))
    # paper 002: eq 14, three readings
    paper002 = {"coulomb": 5.44, "viscous": 2.7557}
    for fr, p in paper002.items():
        for key, reading in (("energy_per_distance_J_per_m", "absolute joint power (preferred)"),
                             ("energy_per_distance_printed_J_per_m", "as printed: sum tau_i omega_i, signed"),
                             ("energy_per_distance_net_J_per_m", "net joint work")):
            out.append(row("002", f"Table {2 if fr == 'coulomb' else 3}, row 1",
                           f"energy per distance, {fr} friction", "J/m", p, r.metric(f"p002_{fr}", key), reading,
                           "002_energy"))
    # paper 002: the Taguchi study's optimum (Tables 4-7 and the text)
    for fr in ("coulomb", "viscous"):
        n = f"p002_taguchi_{fr}"
        o = r.study(n, "optimum.json")
        anova = r.results(n, "anova.csv")
        rd = (f"L32(2^1 4^9), {'4 s runs (--quick)' if getattr(r, 'quick', False) else '16 s runs'}, curve speed "
              f"s' 0.16 m/s (paper002_{fr}.yaml; the paper gives none)")
        opt_table, anova_table = ("Table 6", "Table 4") if fr == "coulomb" else ("Table 7", "Table 5")
        for key, label, unit in P002_FACTOR_TEXT:
            v = None if o is None else float(o["optimum"][key]["value"])
            out.append(row("002", opt_table, f"Taguchi optimum: level of {label}, {fr} friction", unit,
                           P002_OPTIMUM[fr][key], v, rd, "002_taguchi_level"))
        gain = None if o is None or "improvement" not in o else -o["improvement"]["response_percent"]
        text = "; its Table 7 gives 43 %" if fr == "viscous" else ""
        out.append(row("002", "sec. III text", f"energy per distance the confirmed optimum saves on run 1, {fr} "
                       f"(paper's text{text})", "%", P002_GAIN_PERCENT[fr], gain, rd, "002_taguchi_gain"))
        dominant = None
        if anova is not None:
            sn = [x for x in anova if x["analysis"] == "sn" and x["source"] not in ("error", "total")]
            dominant = max(sn, key=lambda x: float(x["ss"]))["source"] == "gait.K_n"
        out.append(row("002", anova_table, f"K_n dominant (largest SS in the ANOVA of the S/N), {fr}", "", True,
                       dominant, rd, "002_taguchi_dominant"))
    # paper 003: Fig. 27's distance, and eq 39's efficiency with the mean torque and joint rate behind it
    p3, sc3 = "p003_locomotion", "experiments/paper003_locomotion.yaml"
    d3 = r.metric(p3, "com_displacement_m")
    out.append(row("003", "Fig. 27", "distance in 36 s", "mm", 100.0, None if d3 is None else 1000 * d3,
                   f"{sc3}: CoM displacement (the snake moves tail first)", "003_distance"))
    tau3 = rate3 = eta3 = coef3 = None
    if d3 is not None:
        traj = r.trajectory(p3)
        joints = sorted(int(c.split("_")[2]) for c in traj[0] if c.startswith("muscle_torque_"))
        # means over joints and output rows of |tau_i| (eq 38, both muscles) and |phi_i'|
        tau3 = sum(abs(float(x[f"muscle_torque_{j}_Nm"])) for x in traj for j in joints) / (len(traj) * len(joints))
        rate3 = sum(abs(float(x[f"phi_dot_{j}_rad_per_s"])) for x in traj for j in joints) / (len(traj) * len(joints))
        s3 = r.summary(p3)
        Mg = s3["model"]["total_mass_kg"] * s3["model"]["gravity_m_per_s2"]
        W_R = r.metric(p3, "average_power_W")  # mean of sum_i |tau_i phi_i'|: the muscles' power
        if W_R:
            coef3 = Mg / W_R
            eta3 = Mg * r.metric(p3, "average_speed_m_per_s") / W_R
    out.append(row("003", "sec. 6.2.3", "mean joint torque |tau_i| (eq 38)", "N m", 0.15, tau3,
                   f"{sc3}: mean over joints and 100 Hz rows", "003_torque"))
    out.append(row("003", "sec. 6.2.3", "mean joint rate |phi_i'|", "rad/s", 2.27, rate3,
                   f"{sc3}: mean over joints and 100 Hz rows", "003_rate"))
    out.append(row("003", "eq 39", "power efficiency over speed, eta / v = (sum m_i) g / W_R", "s/m", 1.556, coef3,
                   "W_R = average_power_W, the muscles' mean absolute joint power (paper: 5 x 0.15 N m x 2.27 rad/s)",
                   "003_eta_coefficient"))
    out.append(row("003", "eq 39", "power efficiency eta at snakesim's speed", "-", "1.556 v", eta3,
                   "eta = (sum m_i) g v / W_R, v = average_speed_m_per_s", "003_eta"))
    # the paper gives eta as a function of v, not a number: shown, not compared (the row above compares eta / v)
    out[-1]["tolerance"] = "none (the paper gives eta = 1.556 v, compared as eta / v above)"
    # paper 004
    for case in ("case1", "case2"):
        for axis in P004_AXES:
            for phase in ("paper002", "paper004"):
                n = f"p004_{case}_{axis}_{phase}"
                rd = f"static force {axis}; phase {phase}"
                out.append(row("004", f"simulation one, {case.replace('case', 'case ')}", "forward distance in 8 s",
                               "m", "creeps forward", r.metric(n, "forward_distance_m"), rd, "004_creep"))
                out.append(row("004", f"simulation one, {case.replace('case', 'case ')}",
                               "normal slip distance per link", "m", "curve only", r.metric(n, "normal_slip_distance_m"),
                               rd, "004_slip"))
    out += windingRows(r)
    for name, reading in [("p004_torque_wave", "no joint limits")] + [
            (f"p004_torque_wave_limit{deg}", f"joint limit +-{deg} deg") for deg in TORQUE_WAVE_LIMITS_DEG]:
        d = r.metric(name, "forward_distance_m")
        out.append(row("004", "simulation two", "torque wave: forward distance in 10 s", "m", "creeps forward", d,
                       reading, "004_creep"))
        if d is None:
            continue
        traj = r.trajectory(name)
        cols = [c for c in traj[0] if c.startswith("phi_") and c.endswith("_rad") and not c.startswith("phi_ref")]
        turn = max(abs(float(x[c])) for x in traj for c in cols) * 180 / 3.141592653589793
        heading = max(abs(float(x["base_heading_rad"])) for x in traj) if "base_heading_rad" in traj[0] else None
        creeps = d > 0 and turn < 180
        out.append({"paper": "004", "figure_or_table": "simulation two", "quantity": "torque wave: largest joint angle",
                    "unit": "deg", "paper_value": "creeping (joints bounded)", "snakesim_value": f"{turn:.4g}",
                    "reading": reading, "tolerance": "below 180 deg and forward distance > 0",
                    "status": "trend_reproduced" if creeps else "differs"})
        if heading is not None:
            out.append(row("004", "simulation two", "torque wave: largest heading of link 1", "rad", "curve only",
                           heading, reading, "004_slip"))
        if "joint_limit_energy_J" in traj[0]:
            out.append(row("004", "simulation two", "torque wave: energy the joint stops took", "J", "no stops in the paper",
                           r.metric(name, "joint_limit_energy_J"), reading, "004_slip"))
        crossed = r.metric(name, "self_intersecting")
        out.append(row("004", "simulation two", "torque wave: body crosses itself (two non-adjacent links)", "",
                       False, None if crossed is None else bool(crossed), reading, "004_self_intersection"))
        out.append(row("004", "simulation two", "torque wave: time the body is crossed", "s", "none shown",
                       r.metric(name, "self_intersection_time_s"), reading, "004_slip"))
    return out


def windingRows(r):
    """Paper 004 Fig. 9: the optimal winding angle's trends over the golden-section searches that ran."""
    opt, unbracketed, tol = {}, [], None
    for name in r.tasks:
        if not name.startswith("p004_wind_"):
            continue
        sj = r.study(name, "search.json")
        if sj is None or sj.get("best") is None:
            continue
        kn, mut, mun = (float(x) for x in name[len("p004_wind_Kn"):].replace("_mut", " ").replace("_mun", " ").split())
        opt[(int(kn), mut, mun)] = sj["best"]["values"]["gait.alpha"] * 180 / 3.141592653589793
        tol = sj.get("tol", tol)
        if sj.get("bracketed") is False:
            unbracketed.append(f"K_n {int(kn)} mu_t {mut:g} mu_n {mun:g}")
    # the mu_t grid: the values searched for every K_n at mu_n 0.8
    mu_t = sorted(set.intersection(*[{k[1] for k in opt if k[0] == kn and k[2] == 0.8} for kn in P004_WIND_KN]))
    mu_n = sorted({k[2] for k in opt if k[0] == 1 and k[1] == 0.1})
    rd = (f"golden-section on alpha_0 in 10-90 deg, tol {tol} rad; paper004_case1.yaml, mu_n 0.8, f_s,n 5 N; "
          f"mu_t {', '.join(f'{x:g}' for x in mu_t)}; "
          + (f"not bracketed (optimum at the bracket end): {'; '.join(unbracketed)}" if unbracketed else "all bracketed"))
    def seq(kn):
        v = [opt.get((kn, m, 0.8)) for m in mu_t]
        return None if None in v or len(v) < 2 else v
    def count(cases):
        cases = [c for c in cases if c is not None]
        return (sum(1 for c in cases if c), len(cases)) if cases else None
    rising = lambda ys: all(b > a for a, b in zip(ys, ys[1:]))
    falling = lambda ys: all(b < a for a, b in zip(ys, ys[1:]))
    by_kn = {kn: seq(kn) for kn in P004_WIND_KN}
    at = lambda kn, m: opt.get((kn, m, 0.8))
    cols = [[at(kn, m) for kn in P004_WIND_KN] for m in mu_t]
    cols = [c if None not in c else None for c in cols]
    out = [
        row("004", "Fig. 9", "optimal alpha_0 rises with mu_t (one case per K_n)", "cases", "holds",
            count([None if s is None else rising(s) for s in by_kn.values()]), rd, "004_optimum_trend"),
        row("004", "Fig. 9", "optimal alpha_0 falls with mu_n (K_n 1, mu_t 0.1, mu_n "
            f"{', '.join(f'{x:g}' for x in mu_n)})", "cases", "holds",
            count([None if len(mu_n) < 2 else falling([opt[(1, 0.1, x)] for x in mu_n])]), rd, "004_optimum_trend"),
        row("004", "Fig. 9", "larger K_n gives a smaller optimal alpha_0 (K_n 1 > 2 > 3, one case per mu_t)", "cases",
            "holds", count([None if c is None else (c[0] > c[1] > c[2]) for c in cols]), rd, "004_optimum_trend"),
        row("004", "Fig. 9", "K_n >= 2 changes little: |alpha(3) - alpha(2)| < |alpha(2) - alpha(1)| / 2 "
            "(one case per mu_t)", "cases", "holds",
            count([None if c is None else abs(c[2] - c[1]) < 0.5 * abs(c[1] - c[0]) for c in cols]), rd,
            "004_optimum_trend"),
    ]
    for kn, s in by_kn.items():
        text = None if s is None else ", ".join(f"{v:.1f}" for v in s)
        out.append(row("004", "Fig. 9", f"optimal alpha_0 at mu_t {', '.join(f'{x:g}' for x in mu_t)}, K_n {kn}", "deg",
                       "curve only (the figure is lost from the text)", text, rd, "004_optimum_values"))
    return out


# ---- the markdown page -----------------------------------------------------------
def cell(text):
    """A markdown table cell: a | inside it is escaped."""
    return text.replace("|", "\\|")


def markdown(ledger_rows):
    b = io.StringIO()
    b.write("# Reproduction ledger\n\n")
    b.write("Generated by `experiments/ledger.py markdown docs/reproduction_ledger.csv docs/reproduction.md` from the\n"
            "ledger that `experiments/reproduce.sh` writes (out/reproduction/ledger.csv, committed as\n"
            "docs/reproduction_ledger.csv). Do not edit by hand: the ctest `reproduction_ledger_docs` fails when this\n"
            "page and the committed ledger disagree. Tolerances are fixed in `TOLERANCES` of experiments/ledger.py\n"
            "before the results are read; the status follows from them alone.\n\n")
    counts = {s: sum(1 for x in ledger_rows if x["status"] == s) for s in STATUSES}
    b.write("| status | rows |\n|---|---|\n" + "".join(f"| {s} | {counts[s]} |\n" for s in STATUSES) + "\n")
    b.write("## Readings\n\nWhere a paper can be read two ways, the choice is a scenario key and the ledger runs "
            "both.\n\n| reading | key | preferred, and why |\n|---|---|---|\n")
    for name, key, why in READINGS:
        b.write(f"| {cell(name)} | {cell(key)} | {cell(why)} |\n")
    for paper in sorted({x["paper"] for x in ledger_rows}):
        b.write(f"\n## Paper {paper}\n\n| figure or table | quantity | unit | paper | snakesim | reading | tolerance "
                "| status |\n|---|---|---|---|---|---|---|---|\n")
        for x in ledger_rows:
            if x["paper"] == paper:
                b.write("| " + " | ".join(cell(x[c]) for c in COLUMNS[1:]) + " |\n")
    return b.getvalue()


def readLedger(path):
    with open(path, newline="") as f:
        got = list(csv.DictReader(f))
    for i, x in enumerate(got, start=2):
        if list(x) != COLUMNS:
            sys.exit(f"{path}:{i}: columns: expected {','.join(COLUMNS)}")
        if x["status"] not in STATUSES:
            sys.exit(f"{path}:{i}: status: '{x['status']}' is not one of {', '.join(STATUSES)}")
    return got


def main(argv):
    if len(argv) >= 3 and argv[0] == "markdown":
        text = markdown(readLedger(argv[1]))
        open(argv[2], "w").write(text)
        return 0
    if len(argv) >= 3 and argv[0] == "check":
        want = markdown(readLedger(argv[1]))
        have = open(argv[2]).read() if os.path.exists(argv[2]) else ""
        if want != have:
            print(f"{argv[2]}: does not match {argv[1]}; regenerate with: experiments/ledger.py markdown "
                  f"{argv[1]} {argv[2]}")
            return 1
        return 0
    if len(argv) >= 3 and argv[0] == "run":
        exe, out = argv[1], argv[2]
        quick = "--quick" in argv
        jobs = int(argv[argv.index("--jobs") + 1]) if "--jobs" in argv else 2
        test_bin = argv[argv.index("--test-bin") + 1] if "--test-bin" in argv else os.path.dirname(exe)
        os.makedirs(out, exist_ok=True)
        only = argv[argv.index("--only") + 1].split(",") if "--only" in argv else []
        r = Runner(exe, os.path.join(out, "runs"), jobs, reuse="--reuse" in argv, only=only)
        plan(r, quick)
        r.execute()
        # a task that failed is not a row: the ledger stops, and nothing is written (reproduce.sh leaves
        # docs/ untouched)
        if r.failed:
            for name, why in sorted(r.failed.items()):
                print(f"ledger: {name} failed: {why}", file=sys.stderr)
            print(f"ledger: {len(r.failed)} task(s) failed; nothing written", file=sys.stderr)
            return 1
        got = [x for x in rows(r, test_bin) if not only or x["paper"] in only]
        tmp = os.path.join(out, "ledger.csv.tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
            w.writeheader()
            w.writerows(got)
        os.replace(tmp, os.path.join(out, "ledger.csv"))
        open(os.path.join(out, "reproduction.md"), "w").write(markdown(got))
        print(f"ledger: {os.path.join(out, 'ledger.csv')} ({len(got)} rows)")
        return 0
    print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
