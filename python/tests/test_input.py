"""Bad input raises snakesim.InputError with the CLI's file:line:key message."""
import subprocess

import pytest

import snakesim

BAD = """name: bad
robot:
  links: 6
gait:
  type: serpenoid
  alpha: fast
run:
  duration: 1
"""


def test_bad_value_names_file_line_key(tmp_path, cli):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD)
    with pytest.raises(snakesim.InputError) as info:
        snakesim.load(path)
    e = info.value
    assert e.file == str(path)
    assert e.line == 6            # the line of gait.alpha
    assert e.key == "gait.alpha"
    assert str(e).startswith(f"{path}:6: gait.alpha: ")
    assert e.problem and str(e).endswith(e.problem)
    assert isinstance(e, ValueError)
    # the CLI prints the same message and exits 2
    p = subprocess.run([cli, "validate", str(path)], capture_output=True, text=True)
    assert p.returncode == 2
    assert str(e) in p.stderr


def test_unknown_key(tmp_path):
    path = tmp_path / "unknown.yaml"
    path.write_text("name: u\nrobot:\n  linkz: 6\n")
    with pytest.raises(snakesim.InputError) as info:
        snakesim.load(path)
    assert (info.value.line, info.value.key) == (3, "robot.linkz")


def test_missing_file(tmp_path):
    with pytest.raises(snakesim.InputError) as info:
        snakesim.load(tmp_path / "nope.yaml")
    assert info.value.line == 0 and info.value.file.endswith("nope.yaml")


def test_bad_override_names_set(demo_path):
    with pytest.raises(snakesim.InputError) as info:
        snakesim.load(demo_path, set={"gait.alpha": "abc"})
    assert info.value.file == "--set" and info.value.key == "gait.alpha"
    with pytest.raises(TypeError, match="set"):
        snakesim.load(demo_path, set=[("gait.alpha", 1)])


def test_scenario_from_dict_is_validated_by_the_reader():
    sc = snakesim.scenario_from_dict({"name": "d", "robot": {"links": 5, "link_length": 0.1},
                                      "gait": {"type": "serpenoid", "alpha": 0.5}, "run": {"duration": 0.2}})
    assert sc.name == "d" and sc.links == 5 and sc.duration == 0.2 and sc.file == "<dict>"
    # the text it was read from round-trips through to_yaml
    again = snakesim.scenario_from_dict({"name": "d"}, file="x")  # defaults only
    assert again.links == 16
    with pytest.raises(snakesim.InputError) as info:
        snakesim.scenario_from_dict({"name": "d", "robot": {"links": 5, "mass_of_link": 1}})
    assert info.value.file == "<dict>" and info.value.key == "robot.mass_of_link" and info.value.line == 4


def test_to_yaml_round_trips(demo_path, tmp_path):
    sc = snakesim.load(demo_path, set={"gait.alpha": 0.55})
    text = sc.to_yaml()
    path = tmp_path / "resolved.yaml"
    path.write_text(text)
    again = snakesim.load(path)
    assert again.to_yaml() == text
    res_a = snakesim.run(snakesim.load(demo_path, set={"gait.alpha": 0.55, "run.duration": 0.2}))
    res_b = snakesim.run(snakesim.load(path, set={"run.duration": 0.2}))
    for name, value in res_a.metrics.items():
        other = res_b.metrics[name]
        assert value == other or (value != value and other != other), name  # NaN where there is no whole cycle


def test_run_rejects_non_scenario():
    with pytest.raises(TypeError, match="scenario"):
        snakesim.run("experiments/demo_serpentine_002.yaml")
