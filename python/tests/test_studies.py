"""snakesim.sweep and snakesim.keys; integer keys refused by snakesim.search and optimise."""
import subprocess

import numpy as np
import pytest

import snakesim


def test_sweep_table_matches_single_runs(demo_path):
    short = {"run.duration": 0.3}
    table = snakesim.sweep(demo_path, grid={"gait.alpha": [0.3, 0.5], "gait.K_n": "1:2:1"}, set=short, jobs=2)
    n = 4
    assert list(table["case"]) == [0, 1, 2, 3]
    assert table["gait.alpha"].tolist() == [0.3, 0.3, 0.5, 0.5]      # the last key varies fastest
    assert table["gait.K_n"].tolist() == [1, 2, 1, 2]
    assert table["completed"].dtype == np.bool_ and table["completed"].all()
    v = table["forward_velocity_m_per_s"]
    assert v.dtype == np.float64 and v.shape == (n,)
    assert table["failure"].shape == (n,)
    # each case equals its own run bit for bit (cases are independent of jobs)
    for i in (0, 3):
        sc = snakesim.load(demo_path, set={**short, "gait.alpha": table["gait.alpha"][i],
                                           "gait.K_n": int(table["gait.K_n"][i])})
        assert snakesim.run(sc).metrics["forward_velocity_m_per_s"] == v[i]
    # a Scenario object sweeps the same way
    again = snakesim.sweep(snakesim.load(demo_path, set=short), grid={"gait.alpha": [0.3, 0.5], "gait.K_n": [1, 2]})
    assert np.array_equal(again["forward_velocity_m_per_s"], v)


@pytest.mark.parametrize("as_object", [False, True])
def test_sweep_refused_combination_is_a_failed_case(demo_path, as_object):
    # each value is sound with the other key at its first value; the last case
    # has dt = 2e-4 s longer than its 1e-4 s run: that case fails, the others run
    # (durations are whole numbers of steps: a fixed step is never cut)
    short = {"robot.links": 3, "output.rate": 0}
    scenario = snakesim.load(demo_path, set=short) if as_object else demo_path
    table = snakesim.sweep(scenario, grid={"run.duration": [0.05, 0.0001], "integrator.dt": [1.0e-4, 2.0e-4]},
                           set=None if as_object else short)
    assert table["completed"].tolist() == [True, True, True, False]
    assert "integrator.dt" in table["failure"][3]
    assert np.isnan(table["forward_velocity_m_per_s"][3]) and np.isfinite(table["forward_velocity_m_per_s"][:3]).all()


def test_sweep_bad_grid(demo_path):
    with pytest.raises(snakesim.InputError) as info:
        snakesim.sweep(demo_path, grid={"gait.alpha": "0.3:0.1"})
    assert info.value.file == "--grid" and info.value.key == "gait.alpha"
    with pytest.raises(TypeError, match="grid"):
        snakesim.sweep(demo_path, grid={})


def test_keys():
    rows = snakesim.keys()
    assert isinstance(rows, list) and len(rows) > 50
    by_key = {r["key"]: r for r in rows}
    assert set(rows[0]) == {"key", "when", "type", "unit", "default", "meaning", "source"}
    assert "gait.alpha" in by_key and by_key["integrator.dt"]["unit"] == "s"


@pytest.mark.parametrize("which", ["search", "optimise"])
def test_integer_keys_are_refused_before_anything_runs(cli, demo_path, tmp_path, which):
    # issue 18 item 6: robot.links is an integer in the schema; the searches
    # pick fractional points, so they refuse it up front with the CLI's message
    d = str(demo_path)
    if which == "search":
        call = lambda out: snakesim.search(d, key="robot.links", bracket=(4, 12), maximise="forward_velocity_m_per_s",
                                           out=out)
        args = ["search", d, "--key", "robot.links", "--bracket", "4,12", "--maximise", "forward_velocity_m_per_s"]
        searcher = "golden-section search"
    else:
        call = lambda out: snakesim.optimise(d, keys={"gait.alpha": (0.3, 0.7), "robot.links": (4, 12)},
                                             maximise="forward_velocity_m_per_s", budget=6, out=out)
        args = ["optimise", d, "--key", "gait.alpha=0.3:0.7", "--key", "robot.links=4:12",
                "--maximise", "forward_velocity_m_per_s", "--budget", "6"]
        searcher = "bobyqa (NLopt)"
    p = subprocess.run([cli, *args, "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    want = p.stderr.strip().splitlines()[-1][len("snakesim: error: "):]
    with pytest.raises(ValueError) as info:
        call(str(tmp_path / "py"))
    assert isinstance(info.value, snakesim.InputError)
    assert str(info.value) == want
    assert str(info.value).startswith(f"--key: robot.links: is an integer key (schema type integer 2..100000): "
                                      f"{searcher} searches a continuous interval")
    assert info.value.file == "--key" and info.value.key == "robot.links"
    assert not (tmp_path / "cli").exists() and not (tmp_path / "py").exists()


def test_sweep_progress_ends_with_exactly_one(demo_path):
    # issue 18 item 9: a study's progress callback ends with 1.0 once every case has finished
    seen = []
    # about 1 s of cases: some calls before the end (every 0.25 s), then 1.0 once
    table = snakesim.sweep(demo_path, grid={"gait.alpha": [0.3, 0.4, 0.5]}, set={"run.duration": 3}, jobs=1,
                           progress=seen.append)
    assert table["completed"].all()
    assert seen and seen[-1] == 1.0 and seen.count(1.0) == 1
    assert seen == sorted(seen) and all(0.0 <= f <= 1.0 for f in seen)


def test_sweep_progress_callback_errors(demo_path):
    def boom(f):
        raise RuntimeError("stop the sweep")

    with pytest.raises(RuntimeError, match="stop the sweep"):
        snakesim.sweep(demo_path, grid={"gait.alpha": [0.3, 0.4]}, set={"run.duration": 0.5}, jobs=1, progress=boom)
    with pytest.raises(TypeError, match="progress"):
        snakesim.sweep(demo_path, grid={"gait.alpha": [0.3]}, progress=3)
