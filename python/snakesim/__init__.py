"""snakesim: simulator for planar snake robots, from Python (docs/python.md).

Scenarios and runs::

    import snakesim
    sc = snakesim.load("experiments/demo_serpentine_002.yaml", set={"run.duration": 2})
    res = snakesim.run(sc)
    res.trajectory["com_x_m"]            # 1-D float64 array (rows,), m
    res.metrics["forward_velocity_m_per_s"]

The engine for your own loops: System(scenario), system.model,
system.initial_data(), forward_kinematics, aba, rnea, crba, system.forward,
step. Studies: sweep(path, grid={...}), convergence(path), taguchi(path, factors={...},
response=...), search(path, key, bracket, maximise=...), optimise(path,
keys={...}, minimise=...). Scenario keys: keys().
Units are SI throughout (m, s, kg, rad, N, N m, W, J).
"""
import os as _os
import re as _re

from . import _yaml
from ._snakesim import (  # noqa: F401  (the compiled part)
    Data,
    InputError,
    Model,
    Result,
    Scenario,
    System,
    __version__,
    aba,
    center_of_mass,
    crba,
    forward_kinematics,
    kinetic_energy,
    muscle_force,
    rnea,
    step,
)
from . import _snakesim
from ._studies import StudyTables, optimise, read_table, search, taguchi  # noqa: F401
from ._convergence import convergence  # noqa: F401

__all__ = [
    "InputError", "Scenario", "Result", "System", "Model", "Data",
    "load", "scenario_from_dict", "run", "sweep", "taguchi", "search", "optimise", "convergence", "StudyTables", "read_table", "keys",
    "forward_kinematics", "aba", "rnea", "crba", "step", "kinetic_energy", "center_of_mass", "muscle_force",
    "__version__",
]


def _set_dict(set, name="set"):
    if set is None:
        return {}
    if not isinstance(set, dict):
        raise TypeError(f"{name}: expected a dict of dotted key -> value, e.g. {{'gait.alpha': 0.5}}, "
                        f"got {type(set).__name__}")
    return set


def load(path, set=None):
    """load(path, set=None) -> Scenario

    Reads and validates a scenario file (YAML, docs/scenario_format.md).
    set: {dotted key: value} overrides applied as `--set key=value` is by the
    CLI (values: numbers, bools, strings, lists; e.g. {"gait.alpha": 0.5,
    "run.duration": 2}). Raises snakesim.InputError (a ValueError) with
    .file, .line, .key and the CLI's message "FILE:LINE: KEY: what" on bad
    input. Nothing runs.
    """
    return _snakesim._load(_os.fspath(path), _set_dict(set))


def scenario_from_dict(tree, set=None, file="<dict>"):
    """scenario_from_dict(tree, set=None, file="<dict>") -> Scenario

    Builds a scenario from a nested dict with the keys of a scenario file,
    e.g. {"robot": {"links": 6}, "run": {"duration": 1}}. The dict is written
    as YAML text and read by the one scenario reader, so it is validated as
    a file is (unknown keys, types, ranges); errors name `file` and the line
    of that text (one key per line, in the dict's order). Keys left out take
    their defaults; the name defaults to "from_dict".
    """
    if not isinstance(tree, dict):
        raise TypeError(f"tree: expected a dict of scenario keys, got {type(tree).__name__}")
    text = _yaml.to_yaml_text(tree)
    if "name" not in tree:
        text += "name: from_dict\n"  # after the given keys, so that their lines stay those of the dict
    return _snakesim._parse(text, file, _set_dict(set))


def run(scenario, progress=False):
    """run(scenario, progress=False) -> Result

    Simulates the scenario as `snakesim run` does (the same numbers, bit for
    bit) without writing files. progress: True prints a percentage on
    stderr; a callable is called with the fraction done (0..1) 100 times a
    run. The GIL is released while it runs; Ctrl-C stops it
    (KeyboardInterrupt). A run that diverges returns completed False and
    failure naming the time and the first bad quantity.

    Result: .trajectory (dict column -> 1-D float64 array (rows,)),
    .to_pandas(), .metrics (dict with SI units in the names, as
    summary.json), .completed, .failure, .steps, .wall_time_s.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a snakesim.Scenario (from load or scenario_from_dict), "
                        f"got {type(scenario).__name__}")
    return _snakesim._run(scenario, progress)


def _to_pandas(self):
    """to_pandas() -> pandas.DataFrame of the trajectory (one column per trajectory column).

    Needs pandas (Debian python3-pandas); raises ImportError naming it otherwise.
    """
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise ImportError("Result.to_pandas() needs pandas (Debian: apt-get install python3-pandas)") from e
    traj = self.trajectory
    return pandas.DataFrame({c: traj[c] for c in self.columns})


Result.to_pandas = _to_pandas


def sweep(scenario, grid, set=None, jobs=0, progress=None):
    """sweep(scenario, grid, set=None, jobs=0, progress=None) -> dict of arrays

    Runs the cartesian product of `grid` as `snakesim sweep` does, writing no
    files: each grid value is checked before any case runs (with the other
    keys at their first value; a bad value raises InputError), each case is
    made from the scenario when it runs, and a combination that the scenario
    rules refuse is a failed case (completed False, the message in
    "failure"). Cases run on `jobs` threads (0 = all cores; the results do
    not depend on jobs). The GIL is released while it runs.

    scenario: a file path (as the CLI takes it) or a Scenario.
    grid: {dotted key: values}, values a list (e.g. [0.3, 0.5]) or a string
      "start:stop:step" (stop included) as --grid takes it. The last key
      varies fastest.
    set: {dotted key: value} applied to every case.
    progress: None or a callable given the share of the cases done (0 to
      1) about 4 times a second, the last call exactly 1.0 once every case
      has finished; an exception from it stops new cases and is raised once
      the running ones have finished.

    Returns {"case": int array, each grid key: its values, "completed": bool
    array, every metric of results.csv (float64 arrays, SI units in the
    names, NaN where a case did not complete), "failure": object array of
    str}: one entry per case, all of shape (cases,). pandas.DataFrame(result)
    makes the table. Ctrl-C stops it within about a case (no new case
    starts, cases in flight stop): KeyboardInterrupt.
    """
    if not isinstance(grid, dict) or not grid:
        raise TypeError("grid: expected a non-empty dict of dotted key -> list of values or 'start:stop:step'")
    if not isinstance(jobs, int) or isinstance(jobs, bool):
        raise TypeError(f"jobs: expected an int >= 0 (0 = all cores), got {type(jobs).__name__}")
    try:
        return _snakesim._sweep(scenario, grid, _set_dict(set), jobs, progress)
    except KeyboardInterrupt as e:
        # the study's message speaks of --resume; this sweep keeps no folder to resume
        m = _re.search(r"(\d+ of \d+ cases finished)", str(e))
        raise KeyboardInterrupt(f"sweep interrupted (Ctrl-C): {m.group(1) if m else 'stopped'}; snakesim.sweep keeps "
                                f"no folder, so there is nothing to resume (`snakesim sweep --out DIR` keeps one)") from None


def keys():
    """keys() -> list of dict

    Every scenario key, as `snakesim keys` lists it: dicts with "key" (dotted
    path), "when" (the variant it belongs to, "" = always), "type", "unit",
    "default", "meaning" and "source" (paper and equation).
    """
    return _snakesim._keys()
