"""snakesim.run against the CLI, bit for bit, and the shapes of what it returns."""
import csv
import json
import math
import subprocess
import threading
import time

import numpy as np
import pytest

import snakesim


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    # the writer prints the shortest text that reads back as the same double
    cols = {h: np.array([float(r[i]) for r in body], dtype=np.float64) for i, h in enumerate(header)}
    return header, cols


def same_number(a, b):
    """Bitwise equality of two doubles (NaN equals NaN; summary.json writes NaN as null)."""
    if b is None:
        return math.isnan(a)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def test_demo_equals_cli_bit_for_bit(cli, demo_path, tmp_path):
    out = tmp_path / "cli"
    subprocess.run([cli, "run", str(demo_path), "--out", str(out)], check=True, capture_output=True)
    header, cli_cols = read_csv(out / "trajectory.csv")
    summary = json.loads((out / "summary.json").read_text())

    res = snakesim.run(snakesim.load(demo_path))
    assert res.completed and res.failure == ""
    assert res.columns == header
    for name in header:
        a, b = res.trajectory[name], cli_cols[name]
        assert a.shape == b.shape, name
        # bitwise: the same doubles, not close ones
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"column {name} differs from the CLI's"
    assert set(res.metrics) == set(summary["metrics"])
    for name, value in summary["metrics"].items():
        mine = res.metrics[name]
        if isinstance(value, list):
            assert all(same_number(x, y) for x, y in zip(mine, value)), name
        elif name == "gait_cycles":
            assert mine == value
        else:
            assert same_number(mine, value), f"{name}: {mine!r} != CLI {value!r}"
    assert summary["completed"] is True


def test_trajectory_shapes_and_dtypes(demo_path):
    # RK4 at the file's dt (the demo runs Dormand-Prince): 5000 steps of 1e-4 s
    sc = snakesim.load(demo_path, set={"run.duration": 0.5, "integrator.method": "rk4"})
    res = snakesim.run(sc)
    rows = len(res.trajectory["time_s"])
    # output.rate 100 Hz over 0.5 s: the start row and 50 more
    assert rows == 51
    for name in res.columns:
        arr = res.trajectory[name]
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64 and arr.shape == (rows,), name
    assert res.trajectory["time_s"][-1] == pytest.approx(0.5)
    assert isinstance(res.metrics["forward_velocity_m_per_s"], float)
    assert isinstance(res.metrics["gait_cycles"], int)
    assert res.steps == 5000


def test_to_pandas_when_available(demo_path):
    pandas = pytest.importorskip("pandas")
    res = snakesim.run(snakesim.load(demo_path, set={"run.duration": 0.1}))
    df = res.to_pandas()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == res.columns and len(df) == 11


def test_progress_callback_and_gil_released(demo_path):
    sc = snakesim.load(demo_path, set={"run.duration": 2})
    seen = []
    ticks = [0]
    done = threading.Event()

    def count():
        # a Python thread that only runs while run() has released the GIL
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    t0 = time.perf_counter()
    res = snakesim.run(sc, progress=seen.append)
    elapsed = time.perf_counter() - t0
    done.set()
    t.join()
    assert res.completed
    # every 1 % of the run (the last one may fall to round-off of the 1 % steps)
    assert 99 <= len(seen) <= 100 and seen == sorted(seen) and seen[-1] >= 0.99
    # with the GIL held for the whole run the other thread could not tick;
    # it sleeps 1 ms a tick, so it ticks at least a tenth of the run's milliseconds
    MIN_TICK_SHARE = 0.1
    assert ticks[0] >= MIN_TICK_SHARE * elapsed * 1000.0


@pytest.mark.parametrize("duration", [0.3, 1, 0.777])
def test_progress_callback_ends_with_exactly_one(demo_path, duration):
    # issue 18 item 9: the last call of a completed run is 1.0, not 0.99 (a
    # sum of hundredths overshoots 1 and missed the end), once, after the
    # others, increasing
    seen = []
    # (RK4's 1e-4 s steps: the first call comes at the first whole percent)
    res = snakesim.run(snakesim.load(demo_path, set={"run.duration": duration, "integrator.method": "rk4"}),
                       progress=seen.append)
    assert res.completed
    assert seen[-1] == 1.0 and seen.count(1.0) == 1
    assert seen == sorted(seen) and 0.0 < seen[0] <= 0.011 and len(seen) <= 100


def test_progress_callback_exception_stops_run(demo_path):
    sc = snakesim.load(demo_path, set={"run.duration": 1})

    def boom(f):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        snakesim.run(sc, progress=boom)


def test_a_run_that_stops_early_has_no_metrics(cli, tmp_path):
    # viscous friction of 1e5 1/s at a 1 ms RK4 step: unstable, diverges within a few steps
    path = tmp_path / "div.yaml"
    path.write_text("name: diverges\nrobot: {links: 3}\n"
                    "environment: {ground: {model: viscous, c_t: 1.0e5, c_n: 1.0e5}}\n"
                    "gait: {type: serpenoid, alpha: 0.3, speed: 0.2}\nintegrator: {dt: 1.0e-3}\nrun: {duration: 1}\n")
    res = snakesim.run(snakesim.load(str(path)))
    assert not res.completed
    assert "diverged" in res.failure
    # as summary.json: every metric null (NaN here), the part before apart
    for name, value in res.metrics.items():
        values = value if isinstance(value, tuple) else (value,)
        assert all(math.isnan(v) for v in values), name
    before = res.metrics_before_failure
    assert before["duration_s"] == pytest.approx(res.trajectory["time_s"][-1])
    out = tmp_path / "d"
    subprocess.run([cli, "run", str(path), "--out", str(out)], capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    assert all(v is None for v in summary["metrics"].values())
    assert summary["metrics_before_failure"]["duration_s"] == before["duration_s"]
