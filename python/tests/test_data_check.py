"""A Data of another System is refused at every entry (issue 18 item 4):
ValueError naming the array and both sizes, never a crash or a run on the
wrong sizes. The issue's case: two systems that differ only in the ground
model, coulomb (no force-law states) and coulomb_static (its stick states)."""
import re

import numpy as np
import pytest

import snakesim


def _system(model):
    return snakesim.System(snakesim.scenario_from_dict(
        {"robot": {"links": 8}, "environment": {"ground": {"model": model}}, "run": {"duration": 0.01}}))


@pytest.fixture(scope="module")
def pair():
    a, b = _system("coulomb"), _system("coulomb_static")
    assert a.model.nv == b.model.nv and a.model.nbody == b.model.nbody
    assert a.model.na == 0 and b.model.na > 0
    return a, b


def _calls(system):
    model = system.model
    return {
        "System.check": lambda d: system.check(d),
        "System.forward": lambda d: system.forward(d),
        "step": lambda d: snakesim.step(system, d, 1e-4),
        "step(steps=3)": lambda d: snakesim.step(system, d, 1e-4, steps=3),
        # the engine functions take the compiled model, which knows na as well
        "aba": lambda d: snakesim.aba(model, d),
        "forward_kinematics": lambda d: snakesim.forward_kinematics(model, d),
        "rnea": lambda d: snakesim.rnea(model, d, np.zeros(model.nv)),
        "crba": lambda d: snakesim.crba(model, d),
        "kinetic_energy": lambda d: snakesim.kinetic_energy(model, d),
        "center_of_mass": lambda d: snakesim.center_of_mass(model, d),
    }


@pytest.mark.parametrize("direction", ["coulomb data to coulomb_static", "coulomb_static data to coulomb"])
def test_data_of_another_system_is_refused_everywhere(pair, direction):
    a, b = pair
    owner, user = (a, b) if direction.startswith("coulomb data") else (b, a)
    data = owner.initial_data()
    before = (data.q.copy(), data.v.copy(), data.act.copy(), data.time)
    n_have, n_need = owner.model.na, user.model.na
    message = re.escape(f"act has {n_have} entries, the model needs {n_need} (na)")
    for name, call in _calls(user).items():
        with pytest.raises(ValueError, match=message):
            call(data)
        # refused before anything was written
        assert np.array_equal(data.q, before[0]) and np.array_equal(data.v, before[1]), name
        assert np.array_equal(data.act, before[2]) and data.time == before[3], name
    # the owner takes it
    owner.check(data)
    snakesim.step(owner, data, 1e-4)


def test_message_names_data_and_the_system(pair):
    a, b = pair
    with pytest.raises(ValueError, match=r"^data: Data does not belong to this System: act has"):
        b.forward(a.initial_data())
    with pytest.raises(ValueError, match=r"^data: Data does not fit the model: act has"):
        snakesim.aba(b.model, a.initial_data())


def test_a_data_of_another_size_names_nv():
    small, big = _system("coulomb"), snakesim.System(snakesim.scenario_from_dict({"robot": {"links": 4}}))
    with pytest.raises(ValueError, match=re.escape(f"q has {big.model.nv} entries, the model needs {small.model.nv} (nv)")):
        small.forward(big.initial_data())
