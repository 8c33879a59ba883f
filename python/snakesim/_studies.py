"""snakesim.taguchi, snakesim.search and snakesim.optimise: the studies of
`snakesim taguchi|search|optimise` (docs/studies.md) from Python.

Each runs the library's study (runTaguchi, runGoldenSectionSearch,
runOptimisation: include/snakesim/studies/) with the GIL released, in the
folder `out` (a temporary one, removed afterwards, when out is None), and
returns its tables as read back from the files the study wrote there: the
same bytes as the CLI's, so the arrays equal the CLI's tables bit for bit
(numbers are written as shortest round-trip text). Bad input raises
snakesim.InputError (a ValueError) with the CLI's message, before anything
runs.
"""
import csv
import json
import os
import re
import tempfile

import numpy as np

from . import _snakesim, _yaml

_INT = re.compile(r"^[+-]?\d+$")


def _column(name, values):
    """One CSV column as a NumPy array: bool for `completed`, int64 when every
    field is an integer, float64 when every field is a number (nan, inf
    included), else an object array of str."""
    if name == "completed" and all(v in ("0", "1") for v in values):
        return np.array([v == "1" for v in values], dtype=np.bool_)
    if values and all(_INT.match(v) for v in values):
        return np.array([int(v) for v in values], dtype=np.int64)
    try:
        return np.array([float(v) for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=object)


def read_table(path):
    """read_table(path) -> dict column -> 1-D array, for a CSV a study wrote
    (runs.csv, design.csv, anova.csv, main_effects.csv, results.csv), in the
    file's column order; every array has shape (rows,)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: _column(name, [r[i] for r in body]) for i, name in enumerate(header)}


class StudyTables(dict):
    """What snakesim.taguchi, search and optimise return: a dict of table name
    -> dict column -> 1-D NumPy array (the CSV files of the study folder, e.g.
    "runs"), and of JSON file name -> dict (e.g. "optimum", "search"),
    "best_yaml" -> the best case as scenario text (search, optimise), and
    "status" -> what the study reports (evaluations, best index, ...).
    .folder is the study folder when `out` was given (None otherwise);
    .to_pandas(name) makes a pandas.DataFrame of one table."""

    folder = None

    def to_pandas(self, name="runs"):
        """to_pandas(name="runs") -> pandas.DataFrame of table `name`.

        Needs pandas (Debian python3-pandas); raises ImportError naming it otherwise."""
        try:
            import pandas
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("to_pandas() needs pandas (Debian: apt-get install python3-pandas)") from e
        if name not in self or not isinstance(self[name], dict) or name in ("status",):
            raise KeyError(f"{name}: not a table of this study (tables: {', '.join(self.tables())})")
        return pandas.DataFrame(self[name])

    def tables(self):
        """Names of the tables (the CSV files)."""
        return [k for k, v in self.items() if isinstance(v, dict) and v and all(isinstance(a, np.ndarray) for a in v.values())]


def _path(scenario):
    if isinstance(scenario, _snakesim.Scenario):
        raise TypeError("scenario: the studies take a scenario file path (as the CLI does); "
                        "for a Scenario object write scenario.to_yaml() to a file first")
    if not isinstance(scenario, (str, os.PathLike)):
        raise TypeError(f"scenario: expected a file path (str or os.PathLike), got {type(scenario).__name__}")
    return os.fspath(scenario)


def _mode(resume, force):
    if resume and force:
        raise ValueError("resume and force: give at most one (as --resume and --force)")
    return "resume" if resume else "force" if force else "fresh"


def _set(set):
    if set is None:
        return {}
    if not isinstance(set, dict):
        raise TypeError(f"set: expected a dict of dotted key -> value, e.g. {{'gait.alpha': 0.5}}, got {type(set).__name__}")
    return set


def _collect(folder, tables, jsons, status):
    out = StudyTables()
    for name in tables:
        p = os.path.join(folder, name + ".csv")
        if os.path.exists(p):
            out[name] = read_table(p)
    for name in jsons:
        p = os.path.join(folder, name + ".json")
        if os.path.exists(p):
            with open(p) as f:
                out[name] = json.load(f)
    p = os.path.join(folder, "best.yaml")
    if os.path.exists(p):
        with open(p) as f:
            out["best_yaml"] = f.read()
    out["status"] = dict(status)
    return out


_FINISHED = re.compile(r"(\d+) of (\d+) cases finished")


def _interrupted_in_temporary(e, folder, tables, jsons):
    """The KeyboardInterrupt of a study that ran in a temporary folder: the
    message of the study without the folder's path (it is removed), with the
    tables of the finished cases on .tables."""
    m = _FINISHED.search(str(e))
    done = f"{m.group(1)} of {m.group(2)} cases finished" if m else "stopped"
    err = KeyboardInterrupt(f"interrupted (Ctrl-C): {done}, in a temporary folder that is now removed (their tables "
                            f"are on this exception's .tables); give out=FOLDER to keep a study that resume=True "
                            f"can finish")
    err.tables = _collect(folder, tables, jsons, {}) if os.path.isdir(folder) else StudyTables()
    return err


def _in_folder(out, call, tables, jsons, check=None):
    """Runs call(folder) in `out` or a temporary folder; returns the tables
    read back. check(result, folder_kept), if given, may raise for a study
    that ran but failed (the tables read back are on result)."""
    if out is not None:
        folder = os.fspath(out)
        status = call(folder)
        res = _collect(folder, tables, jsons, status)
        res.folder = folder
        if check:
            check(res, True)
        return res
    with tempfile.TemporaryDirectory(prefix="snakesim-study-") as tmp:
        folder = os.path.join(tmp, "study")
        try:
            status = call(folder)
        except KeyboardInterrupt as e:
            # the message names the folder, removed on the way out: say so instead
            raise _interrupted_in_temporary(e, folder, tables, jsons) from None
        res = _collect(folder, tables, jsons, status)
        if check:
            check(res, False)
        return res


def _levels_text(key, levels):
    if isinstance(levels, str):
        return f"{key}={levels}"
    try:
        items = list(levels)
    except TypeError:
        raise TypeError(f"factors: {key}: expected a list of levels or a string 'v1,v2,...', "
                        f"got {type(levels).__name__}") from None
    return f"{key}=[" + ", ".join(_yaml.value_text(v) for v in items) + "]"


def taguchi(scenario, factors, response, goal="smaller", target=None, array=None, set=None, jobs=0,
            out=None, resume=False, force=False, pool=None):
    """taguchi(scenario, factors, response, goal="smaller", target=None, array=None, set=None, jobs=0,
            out=None, resume=False, force=False, pool=None) -> StudyTables

    A Taguchi study as `snakesim taguchi` runs it (paper 002 sec. III;
    docs/studies.md): the factors on the columns of an orthogonal array, one
    simulation per distinct parameter set (a row of the array that repeats
    an earlier row's set reuses its case; on `jobs` threads, 0 = all cores;
    the tables do not depend on jobs), S/N ratios (dB), main effects, ANOVA
    of the S/N and of the response over the distinct cases, the
    additive-model optimum and its confirmation run.

    scenario: a scenario file path. factors: {dotted key: levels} in the
    order they take the array's columns, levels a list (2 to 4 values, e.g.
    [0.3, 0.5, 0.7]) or the --factor text "0.3,0.5,0.7". response: a metric
    name of summary.json (SI unit in the name, e.g.
    "energy_per_distance_J_per_m"). goal: "smaller", "larger" or "nominal"
    (the-better / the-best; nominal needs target, in the response's unit).
    array: force one ("L4", "L8", "L8(4^1 2^4)", "L9", "L16", "L16(4^5)",
    "L16(4^k 2^m)", "L18", "L27", "L32"); None = the smallest that holds the
    factors. set: {key: value} applied to every run. out: the study folder
    (kept; None = a temporary one); resume/force: as --resume/--force for a
    used folder. pool: factor keys pooled into the ANOVA error (as --pool;
    Taguchi pooling), e.g. ["gait.alpha"].

    Returns StudyTables with "design", "runs", "main_effects", "anova"
    (dicts column -> array (rows,), as design.csv, runs.csv,
    main_effects.csv, anova.csv; anova "f" and "p" are float64, NaN where
    there is none: error and total lines, pooled factors, and every factor
    when the error has 0 DF), "optimum" (optimum.json) and "status"
    ({"analysed", "analysis_note", "completed", "failed", "resumed", "runs",
    "cases", "confirmation_completed", "confirmation_failure"}; cases: the
    distinct parameter sets simulated). When a run did not
    complete there is no analysis: status["analysed"] is False and the note
    says why (the CLI exits 3 then).
    """
    path = _path(scenario)
    if not isinstance(factors, dict) or not factors:
        raise TypeError("factors: expected a non-empty dict of dotted key -> list of levels")
    texts = [_levels_text(k, v) for k, v in factors.items()]
    if not isinstance(jobs, int) or isinstance(jobs, bool):
        raise TypeError(f"jobs: expected an int >= 0 (0 = all cores), got {type(jobs).__name__}")
    target = None if target is None else float(target)
    mode = _mode(resume, force)
    if pool is None:
        pool = []
    elif isinstance(pool, str) or not all(isinstance(k, str) for k in pool):
        raise TypeError("pool: expected a list of factor keys (str), e.g. ['gait.alpha']")
    res = _in_folder(out, lambda d: _snakesim._taguchi(path, texts, str(response), str(goal), target, array or "",
                                                       _set(set), jobs, d, mode, list(pool)),
                     ["design", "runs", "main_effects", "anova"], ["optimum"])
    # F and p as numbers (NaN where there is none), whatever the other rows hold
    if "anova" in res:
        for k in ("f", "p"):
            res["anova"][k] = np.asarray(res["anova"][k], dtype=np.float64)
    return res


def _direction(maximise, minimise):
    for name, v in (("maximise", maximise), ("minimise", minimise)):
        if v is not None and not isinstance(v, str):
            raise TypeError(f"{name}: expected a metric name (str), got {type(v).__name__}")
    return maximise or "", minimise or ""


def search(scenario, key, bracket, maximise=None, minimise=None, tol=1e-3, set=None, out=None, resume=False,
           force=False):
    """search(scenario, key, bracket, maximise=None, minimise=None, tol=1e-3, set=None, out=None,
           resume=False, force=False) -> StudyTables

    Golden-section search on one scalar scenario key, as `snakesim search`
    runs it (docs/studies.md; paper 004's search of the winding angle): the
    metric `maximise` or `minimise` (give one; a summary.json metric name)
    over key in bracket = (a, b) (the key's unit), until the bracket is
    narrower than tol (same unit). Deterministic: the same evaluations every
    time.

    Returns StudyTables with "runs" (runs.csv: one row per evaluation,
    numbered from 1, the key's value, completed, every metric, failure),
    "search" (search.json), "best_yaml" (best.yaml: the best case as a
    runnable scenario) and "status" ({"evaluations", "best" (0-based row of
    the best case, -1 if none completed), "resumed", "failed" (evaluations
    that did not complete), "bracketed", "stop_reason"}). A bracket whose
    interior points do not beat both ends raises InputError naming
    --bracket, as the CLI does (exit 2 there); its .tables holds the
    StudyTables of the evaluations made (the runs.csv of `out`, which stays,
    or of the temporary folder, which is removed). A key the schema reads as
    an integer (robot.links) raises InputError before anything runs: the
    search picks fractional points.
    """
    path = _path(scenario)
    try:
        lo, hi = (float(x) for x in bracket)
    except (TypeError, ValueError):
        raise TypeError(f"bracket: expected two numbers (a, b), got {bracket!r}") from None
    mx, mn = _direction(maximise, minimise)
    mode = _mode(resume, force)

    def bracketed(res, kept):
        # the CLI's message (exit 2 there), naming runs.csv only where it stays
        if res["status"]["bracketed"]:
            return
        n = res["status"]["evaluations"]
        where = (f"the {n} evaluations are in {os.path.join(res.folder, 'runs.csv')}" if kept else
                 f"the {n} evaluations are in this exception's .tables['runs']")
        err = _snakesim._input_error(
            "--bracket", 0, "",
            f"{_snakesim._format_number(lo)},{_snakesim._format_number(hi)} does not bracket an interior "
            f"{'maximum' if mx else 'minimum'} of {mx or mn}: neither interior point beats both ends ({where}); "
            f"widen or move the bracket")
        err.tables = res
        raise err

    return _in_folder(out, lambda d: _snakesim._search(path, str(key), lo, hi, float(tol), mx, mn, _set(set), d, mode),
                      ["runs"], ["search"], check=bracketed)


def optimise(scenario, keys, maximise=None, minimise=None, method="bobyqa", constraints=None, budget=100, seed=1,
             set=None, out=None, resume=False, force=False):
    """optimise(scenario, keys, maximise=None, minimise=None, method="bobyqa", constraints=None, budget=100,
             seed=1, set=None, out=None, resume=False, force=False) -> StudyTables

    Derivative-free optimisation over scenario keys with NLopt, as
    `snakesim optimise` runs it (docs/studies.md). keys: {dotted key:
    (lower, upper)} bounds in the key's unit (or the --key text
    "lower:upper"). maximise / minimise: the metric (give one). method:
    "bobyqa", "neldermead", "cobyla", "crs2" or "isres". constraints: list
    of "metric<=value" / "metric>=value" (cobyla, isres). budget: evaluations
    at most. seed: for crs2 and isres (the same seed gives the same
    sequence).

    Returns StudyTables with "runs" (runs.csv: one row per evaluation, the
    keys' values, completed, every metric, failure), "optimise"
    (optimise.json), "best_yaml" (best.yaml) and "status" ({"evaluations",
    "best", "resumed", "failed", "stop_reason"}). Integer keys raise
    InputError before anything runs, as for search.
    """
    path = _path(scenario)
    if not isinstance(keys, dict) or not keys:
        raise TypeError("keys: expected a non-empty dict of dotted key -> (lower, upper)")
    texts = []
    for k, b in keys.items():
        if isinstance(b, str):
            texts.append(f"{k}={b}")
            continue
        try:
            lo, hi = (float(x) for x in b)
        except (TypeError, ValueError):
            raise TypeError(f"keys: {k}: expected (lower, upper), got {b!r}") from None
        texts.append(f"{k}={_yaml.value_text(lo)}:{_yaml.value_text(hi)}")
    if constraints is None:
        constraints = []
    if isinstance(constraints, str) or not all(isinstance(c, str) for c in constraints):
        raise TypeError("constraints: expected a list of 'metric<=value' / 'metric>=value' strings")
    for name, v in (("budget", budget), ("seed", seed)):
        if not isinstance(v, int) or isinstance(v, bool):
            raise TypeError(f"{name}: expected an int, got {type(v).__name__}")
    if seed < 0:
        raise ValueError(f"seed: expected an int >= 0, got {seed}")
    mx, mn = _direction(maximise, minimise)
    mode = _mode(resume, force)
    return _in_folder(out, lambda d: _snakesim._optimise(path, texts, str(method), list(constraints), budget, seed, mx,
                                                         mn, _set(set), d, mode),
                      ["runs"], ["optimise"])
