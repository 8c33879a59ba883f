"""Stepping by hand is run() (issue 18 item 3): step() from initial_data(),
and after writing the state, gives run()'s states bit for bit.

run() rounds the time onto each output time it lands near (simulate.cpp), so
the comparison runs at output.rate 0: a row per step, the steps those of
step(system, data, time left), the last one rounded onto the end as
simulate() does."""
import os
import pathlib

import numpy as np
import pytest

import snakesim

SOURCE_DIR = pathlib.Path(os.environ.get("SNAKESIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXPERIMENTS = sorted((SOURCE_DIR / "experiments").glob("*.yaml"))
# a few steps of every method (rk4 at 1e-4 s: 100 steps)
SHORT = {"run.duration": 0.01, "output.rate": 0}


def _hand_run(system, data, duration):
    """simulate()'s loop by hand: steps of at most the time left, the time
    rounded onto the end within its 1e-9 relative tolerance; the state
    (q, v) after each step, the start included."""
    t_end = data.time + duration
    eps = 1e-9 * max(1.0, abs(t_end))
    times, qs, vs = [data.time], [data.q.copy()], [data.v.copy()]
    while data.time < t_end - eps:
        snakesim.step(system, data, t_end - data.time)
        if abs(data.time - t_end) <= eps:
            data.time = t_end
        times.append(data.time)
        qs.append(data.q.copy())
        vs.append(data.v.copy())
    return np.array(times), np.array(qs), np.array(vs)


def _assert_states_equal(system, res, times, qs, vs):
    """The trajectory's time, base pose, joint angles and rates equal the
    hand-stepped states bit for bit (np.array_equal, no tolerance)."""
    tr = res.trajectory
    joint = system.model.joint_dof
    assert res.completed, res.failure
    assert len(tr["time_s"]) == len(times)
    assert np.array_equal(tr["time_s"], times)
    for col, i in (("base_x_m", 0), ("base_y_m", 1), ("base_heading_rad", 2)):
        assert np.array_equal(tr[col], qs[:, i]), col
    for j, d in enumerate(joint, start=1):
        assert np.array_equal(tr[f"phi_{j}_rad"], qs[:, d]), f"phi_{j}"
        assert np.array_equal(tr[f"phi_dot_{j}_rad_per_s"], vs[:, d]), f"phi_dot_{j}"


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.stem)
def test_hand_stepping_from_initial_data_is_run(path):
    sc = snakesim.load(path, set=SHORT)
    system = snakesim.System(sc)
    data = system.initial_data()
    if sc.control_oriented:
        # the System is the chain only: run() simulates the control-oriented model, step() refuses
        with pytest.raises(ValueError, match="control_oriented"):
            snakesim.step(system, data, sc.dt)
        return
    times, qs, vs = _hand_run(system, data, sc.duration)
    _assert_states_equal(system, snakesim.run(sc), times, qs, vs)


@pytest.mark.parametrize("name", ["demo_serpentine_002", "paper002_coulomb", "paper004_case1"])
def test_hand_stepping_after_editing_the_state_is_a_fresh_run(name):
    # the edited state is the initial state of another scenario (turned and
    # moved base, its zero-momentum velocity): stepping the edited Data must be
    # that scenario's run, bit for bit
    path = SOURCE_DIR / "experiments" / f"{name}.yaml"
    a = snakesim.load(path, set=SHORT)
    b = snakesim.load(path, set={**SHORT, "initial.pose": [0.1, -0.2, 0.7]})
    system = snakesim.System(a)
    data = system.initial_data()
    system.forward(data)  # the outputs of a's state, made explicitly (as the docs of main suggested)
    target = snakesim.System(b).initial_data()
    data.q[:] = target.q  # in place, through the views
    data.v = target.v     # by assignment
    data.act = target.act
    times, qs, vs = _hand_run(system, data, a.duration)
    _assert_states_equal(system, snakesim.run(b), times, qs, vs)


def test_editing_time_or_act_is_seen():
    # every part of the state counts: time and act (paper 003's muscle states)
    sc = snakesim.load(SOURCE_DIR / "experiments" / "paper003_locomotion.yaml", set=SHORT)
    system = snakesim.System(sc)
    data = system.initial_data()
    assert system.model.na > 0 and data.stage_current  # initial_data() is current
    data.q[4] += 1e-3
    assert not data.stage_current
    data.q[4] -= 1e-3  # back to the same bits: current again
    assert data.stage_current
    data.act[0] += 1e-3
    assert not data.stage_current
    snakesim.step(system, data, sc.dt)
    assert data.stage_current
    data.time += sc.dt
    assert not data.stage_current
    snakesim.aba(system.model, data)  # an engine call that writes qacc: the next step recomputes
    snakesim.step(system, data, sc.dt)
    snakesim.aba(system.model, data)
    assert not data.stage_current


def test_step_steps_equals_single_steps(demo_path):
    # step(steps=N) and N calls of step() leave the same state
    sc = snakesim.load(demo_path, set={"run.duration": 0.02})
    system = snakesim.System(sc)
    one, many = system.initial_data(), system.initial_data()
    for _ in range(50):
        snakesim.step(system, one, sc.dt)
    other = snakesim.System(sc)
    snakesim.step(other, many, sc.dt, steps=50)
    assert np.array_equal(one.q, many.q) and np.array_equal(one.v, many.v) and one.time == many.time
