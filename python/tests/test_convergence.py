"""snakesim.convergence: the table of `snakesim convergence`, bad input before anything is written."""
import json

import numpy as np
import pytest

import snakesim

SMOOTH = """name: smooth
robot: {links: 4, link_length: 0.1, link_mass: 0.1}
environment: {ground: {model: viscous, c_t: 1, c_n: 5.5}}
gait: {type: serpenoid, alpha: 0.4, speed: 0.2}
integrator: {method: rk4, dt: 5.0e-3}
run: {duration: 0.5}
output: {rate: 100}
"""


@pytest.fixture
def smooth(tmp_path):
    p = tmp_path / "smooth.yaml"
    p.write_text(SMOOTH)
    return p


def test_convergence_table_and_orders(smooth, tmp_path):
    res = snakesim.convergence(smooth, metrics=["com_displacement_m"], out=tmp_path / "rk4")
    t = res["table"]
    assert t["dt"].tolist() == [5e-3, 2.5e-3, 1.25e-3, 6.25e-4]
    assert t["completed"].all() and t["metric"].tolist() == ["com_displacement_m"] * 4
    # the finest rung is the reference: difference 0, not checked
    assert t["difference"][-1] == 0.0 and t["checked"].tolist() == [1, 1, 1, 0]
    assert abs(res["summary"]["observed_order"]["com_displacement_m"] - 4.0) < 0.25
    assert res["status"]["cheapest"] == res["summary"]["cheapest"]["rung"] == 0
    # the same numbers as the files the CLI writes
    on_disk = json.loads((tmp_path / "rk4" / "convergence.json").read_text())
    assert on_disk["rungs"][0]["metrics"]["com_displacement_m"] == res["summary"]["rungs"][0]["metrics"]["com_displacement_m"]
    sie = snakesim.convergence(smooth, metrics="com_displacement_m", set={"integrator.method": "semi_implicit_euler"})
    assert abs(sie["summary"]["observed_order"]["com_displacement_m"] - 1.0) < 0.25
    assert sie.folder is None


@pytest.mark.parametrize("kwargs, option", [
    ({"metrics": ["no_such_metric"]}, "--metrics"),
    ({"ladder": "rtol"}, "--ladder"),
    ({"tol": 0.0}, "--tol"),
    ({"rungs": 2}, "--rungs"),
    ({"dt": 4e-3}, "--dt"),
])
def test_convergence_bad_input(smooth, tmp_path, kwargs, option):
    out = tmp_path / "out"
    with pytest.raises(snakesim.InputError) as e:
        snakesim.convergence(smooth, out=out, **kwargs)
    assert str(e.value).startswith(option), str(e.value)
    assert not out.exists()
