"""snakesim.convergence: the convergence study of `snakesim convergence`
(docs/studies.md) from Python, with the GIL released, in the folder `out`
(a temporary one, removed afterwards, when out is None)."""
import json
import os
import tempfile

from . import _snakesim
from ._studies import StudyTables, _mode, _path, _set, read_table


def convergence(scenario, metrics=None, ladder=None, dt=None, rtol=None, rungs=4, tol=1e-4, floor=None,
                reference=None, set=None, jobs=1, out=None, resume=False, force=False):
    """convergence(scenario, metrics=None, ladder=None, dt=None, rtol=None, rungs=4, tol=1e-4, floor=None,
                reference=None, set=None, jobs=1, out=None, resume=False, force=False) -> StudyTables

    Runs the scenario file on a ladder of steps (ladder="dt": dt, dt/2, dt/4,
    ... s for rk4 and semi_implicit_euler) or tolerances (ladder="rtol":
    rtol, rtol/10, ... with atol in the same ratio, for the adaptive methods);
    None takes the one of integrator.method. dt / rtol: the coarsest rung
    (None: the scenario's). metrics: list of metric names (None: forward
    velocity, energy per distance, average power, mean square torque). tol:
    the relative tolerance of the pass test; floor: the absolute floor of
    |reference| in the relative difference (None: 1e-9, in the metric's
    unit). reference: a convergence folder whose finest rung is the
    reference for every rung here (None: this ladder's finest, which is then
    not itself checked). jobs: threads (1: CPU times are not shared).

    Returns StudyTables with "runs" (runs.csv), "table" (convergence.csv:
    one row per rung and metric, dict column -> array (rows,)), "summary"
    (convergence.json as a dict: per rung value, difference, relative
    difference and observed order of each metric, the reference and its
    estimated error, "cheapest") and "status" ({"method", "ladder",
    "cheapest" (rung index, -1 when none passes), "note", "resumed"}). Bad
    input raises snakesim.InputError naming the CLI option, before anything
    runs or is written.
    """
    path = _path(scenario)
    if metrics is None:
        names = []
    elif isinstance(metrics, str):
        names = [m.strip() for m in metrics.split(",")]
    else:
        names = [str(m) for m in metrics]
    for name, v in (("rungs", rungs), ("jobs", jobs)):
        if not isinstance(v, int) or isinstance(v, bool):
            raise TypeError(f"{name}: expected an int, got {type(v).__name__}")
    mode = _mode(resume, force)
    ref = "" if reference is None else os.fspath(reference)

    def call(folder):
        return _snakesim._convergence(path, names, ladder or "", None if dt is None else float(dt),
                                      None if rtol is None else float(rtol), rungs, float(tol),
                                      None if floor is None else float(floor), ref, _set(set), jobs, folder, mode)

    def collect(folder, status):
        res = StudyTables()
        res["runs"] = read_table(os.path.join(folder, "runs.csv"))
        res["table"] = read_table(os.path.join(folder, "convergence.csv"))
        with open(os.path.join(folder, "convergence.json")) as f:
            res["summary"] = json.load(f)
        res["status"] = dict(status)
        return res

    if out is not None:
        folder = os.fspath(out)
        res = collect(folder, call(folder))
        res.folder = folder
        return res
    with tempfile.TemporaryDirectory(prefix="snakesim-convergence-") as tmp:
        folder = os.path.join(tmp, "study")
        return collect(folder, call(folder))
