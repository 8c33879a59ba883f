"""aba and forward_kinematics take a fast call path (plain vectorcall, no
pybind11 dispatch) for exactly (Model, Data); everything else goes through the
checked binding with its errors. Both paths give the same numbers."""
import inspect

import numpy as np
import pytest

import snakesim


@pytest.fixture(scope="module")
def system(demo_path):
    return snakesim.System(snakesim.load(demo_path, set={"run.duration": 0.1}))


def test_fast_and_checked_paths_agree(system):
    model = system.model
    rng = np.random.default_rng(3)
    d1, d2 = system.initial_data(), system.initial_data()
    d1.q[3:] = rng.uniform(-0.5, 0.5, model.nv - 3)
    d1.v[:] = rng.uniform(-1, 1, model.nv)
    d1.qfrc_actuator[3:] = 0.1
    d2.q, d2.v, d2.qfrc_actuator = d1.q.copy(), d1.v.copy(), d1.qfrc_actuator.copy()
    snakesim.forward_kinematics(model, d1)               # fast path
    snakesim.aba(model, d1)
    snakesim._snakesim._forward_kinematics(model, d2)   # checked pybind11 binding
    snakesim._snakesim._aba(model, d2)
    assert np.array_equal(d1.qacc, d2.qacc) and np.any(d1.qacc != 0)
    # keywords take the checked path: same numbers
    d3 = system.initial_data()
    d3.q, d3.v, d3.qfrc_actuator = d1.q.copy(), d1.v.copy(), d1.qfrc_actuator.copy()
    snakesim.forward_kinematics(model=model, data=d3)
    assert snakesim.aba(model, data=d3) is None
    assert np.array_equal(d3.qacc, d1.qacc)


def test_errors_still_raised(system, demo_path):
    model = system.model
    other = snakesim.System(snakesim.load(demo_path, set={"robot.links": 5}))
    sizes = rf"data: Data does not fit the model: q has {other.model.nv} entries, the model needs {model.nv} \(nv\)"
    with pytest.raises(ValueError, match=sizes):
        snakesim.aba(model, other.initial_data())
    with pytest.raises(ValueError, match=sizes):
        snakesim.forward_kinematics(model, other.initial_data())
    with pytest.raises(TypeError, match="aba"):
        snakesim.aba(model)
    with pytest.raises(TypeError, match="aba"):
        snakesim.aba(model, "data")
    with pytest.raises(TypeError, match="forward_kinematics"):
        snakesim.forward_kinematics(1, 2)


def test_help_and_signature():
    assert str(inspect.signature(snakesim.aba)) == "(model, data)"
    assert str(inspect.signature(snakesim.forward_kinematics)) == "(model, data)"
    assert "rad/s^2" in snakesim.aba.__doc__ and "GIL" in snakesim.aba.__doc__
