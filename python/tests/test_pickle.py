"""Scenario, Result and Data pickle and copy (issue 18 item 7), so that
multiprocessing pools work, and Scenario compares by content."""
import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import snakesim

SHORT = {"run.duration": 0.02, "robot.links": 5}


def _run(scenario):
    return snakesim.run(scenario)


def _same_result(a, b):
    assert a.columns == b.columns
    for c in a.columns:
        assert np.array_equal(a.trajectory[c], b.trajectory[c]), c
    ma, mb = a.metrics, b.metrics
    assert ma.keys() == mb.keys()
    for k in ma:
        assert np.array_equal(np.asarray(ma[k]), np.asarray(mb[k]), equal_nan=True), k
    for attr in ("completed", "failure", "failure_time", "steps", "evaluations", "wall_time_s"):
        assert getattr(a, attr) == getattr(b, attr), attr
    assert repr(a) == repr(b)


def test_scenario_pickles_copies_and_compares_by_content(demo_path):
    sc = snakesim.load(demo_path, set=SHORT)
    for again in (pickle.loads(pickle.dumps(sc)), copy.deepcopy(sc), copy.copy(sc)):
        assert again == sc and again is not sc
        assert again.to_yaml() == sc.to_yaml() and again.file == sc.file and again.name == sc.name
        assert hash(again) == hash(sc)
    # by content: the same scenario read twice is equal, another value is not
    assert snakesim.load(demo_path, set=SHORT) == sc
    assert snakesim.load(demo_path, set={**SHORT, "gait.alpha": 0.5}) != sc
    assert sc != "not a scenario"
    assert len({sc, snakesim.load(demo_path, set=SHORT)}) == 1


def test_result_pickles_with_every_field(demo_path):
    res = snakesim.run(snakesim.load(demo_path, set=SHORT))
    res.trajectory  # the cached arrays are not part of the state
    for again in (pickle.loads(pickle.dumps(res)), copy.deepcopy(res)):
        _same_result(res, again)
    # a run that stopped early keeps its failure and metrics_before_failure
    # (stiff joint gains at a long step: it diverges)
    bad = snakesim.run(snakesim.load(demo_path, set={**SHORT, "integrator.method": "rk4", "integrator.dt": 0.01, "output.rate": 10, "run.duration": 1,
                                                     "controller.kp": 1e6, "controller.kd": 1e3,
                                                     "initial.joints": "straight"}))
    assert not bad.completed
    again = pickle.loads(pickle.dumps(bad))
    _same_result(bad, again)
    assert again.metrics_before_failure.keys() == bad.metrics_before_failure.keys()


def test_data_pickles_every_array_and_steps_on_the_same(demo_path):
    sc = snakesim.load(demo_path, set=SHORT)
    system = snakesim.System(sc)
    data = system.initial_data()
    snakesim.step(system, data, sc.dt, steps=10)
    snakesim.crba(system.model, data)  # the mass matrix too
    for again in (pickle.loads(pickle.dumps(data)), copy.deepcopy(data), copy.copy(data)):
        assert again is not data
        for name in ("q", "v", "act", "qacc", "act_dot", "qfrc_actuator", "qfrc_passive", "M"):
            assert np.array_equal(getattr(again, name), getattr(data, name)), name
            assert not np.shares_memory(getattr(again, name), getattr(data, name)), name
        assert again.time == data.time and again.stage_current == data.stage_current
        system.check(again)
    # a restored Data steps on as the original does, bit for bit
    twin = pickle.loads(pickle.dumps(data))
    for d in (data, twin):
        snakesim.step(snakesim.System(sc), d, sc.dt, steps=20)
    assert np.array_equal(twin.q, data.q) and np.array_equal(twin.v, data.v)


def test_damaged_pickles_are_refused():
    with pytest.raises(ValueError, match="pickle"):
        snakesim.Data.__new__(snakesim.Data).__setstate__(("snakesim.Data 1", b"\x00" * 12))
    with pytest.raises(ValueError, match="pickle"):
        snakesim.Data.__new__(snakesim.Data).__setstate__(("something else", b""))


def test_a_process_pool_runs_scenarios(demo_path):
    scenarios = [snakesim.load(demo_path, set={**SHORT, "gait.alpha": a}) for a in (0.3, 0.5)]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        results = pool.map(_run, scenarios)
    for sc, res in zip(scenarios, results):
        _same_result_but_wall_time(snakesim.run(sc), res)


def _same_result_but_wall_time(a, b):
    assert a.columns == b.columns and a.completed and b.completed
    for c in a.columns:
        assert np.array_equal(a.trajectory[c], b.trajectory[c]), c
    assert a.metrics.keys() == b.metrics.keys()
    for k, v in a.metrics.items():
        assert np.array_equal(np.asarray(v), np.asarray(b.metrics[k]), equal_nan=True), k
