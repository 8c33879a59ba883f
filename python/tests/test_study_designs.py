"""snakesim.taguchi, snakesim.search and snakesim.optimise against the CLI's
tables on small, fast cases (the demo cut to 0.2 s): every table the CLI
writes equals the one Python returns, bit for bit (the studies are
deterministic: the tables do not depend on --jobs, the searches replay the
same sequence)."""
import csv
import math
import subprocess

import numpy as np
import pytest

import snakesim

SHORT = {"run.duration": 0.2}
SHORT_SET = ["--set", "run.duration=0.2"]


def cli_table(path):
    """A CSV the CLI wrote, parsed here on its own (not by snakesim.read_table)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_same_table(py_table, path):
    header, rows = cli_table(path)
    assert list(py_table) == header
    for i, name in enumerate(header):
        col = py_table[name]
        assert col.shape == (len(rows),), name
        for r, row in enumerate(rows):
            text, got = row[i], col[r]
            if col.dtype == np.bool_:
                assert got == (text == "1"), (name, r)
            elif col.dtype == np.float64:
                want = float(text)
                # bit for bit: the same double (NaN where the CLI wrote nan)
                assert (math.isnan(want) and math.isnan(got)) or got == want, (name, r, got, text)
            elif col.dtype == np.int64:
                assert got == int(text), (name, r)
            else:
                assert got == text, (name, r)


def run_cli(cli, args):
    p = subprocess.run([cli, *args], capture_output=True, text=True, timeout=600)
    return p


def test_taguchi_matches_cli(cli, demo_path, tmp_path):
    out = tmp_path / "cli"
    p = run_cli(cli, ["taguchi", str(demo_path), "--factor", "gait.alpha=0.3,0.5", "--factor", "gait.speed=0.1,0.2",
                      "--factor", "gait.K_n=1,2", "--response", "energy_per_distance_J_per_m", "--goal", "smaller",
                      *SHORT_SET, "--out", str(out), "--jobs", "2"])
    assert p.returncode == 0, p.stderr
    res = snakesim.taguchi(demo_path, factors={"gait.alpha": [0.3, 0.5], "gait.speed": [0.1, 0.2], "gait.K_n": "1,2"},
                           response="energy_per_distance_J_per_m", goal="smaller", set=SHORT, jobs=1)
    assert isinstance(res, snakesim.StudyTables)
    assert set(res.tables()) == {"design", "runs", "main_effects", "anova"}
    for name in res.tables():
        assert_same_table(res[name], out / f"{name}.csv")
    import json
    assert res["optimum"] == json.loads((out / "optimum.json").read_text())
    assert res["status"]["analysed"] and res["status"]["completed"] == 4
    assert res["runs"]["run"].tolist() == [1, 2, 3, 4]       # L4, numbered from 1 as in the papers
    assert res["runs"]["completed"].dtype == np.bool_
    assert res["runs"]["energy_per_distance_J_per_m"].dtype == np.float64
    assert res.folder is None


def test_taguchi_out_folder_and_pandas(demo_path, tmp_path):
    res = snakesim.taguchi(str(demo_path), factors={"gait.alpha": [0.3, 0.5], "gait.speed": [0.1, 0.2]},
                           response="forward_velocity_m_per_s", goal="larger", set=SHORT, out=tmp_path / "tg")
    assert res.folder == str(tmp_path / "tg") and (tmp_path / "tg" / "runs.csv").exists()
    # a used folder is refused as the CLI refuses it; force starts over
    with pytest.raises(snakesim.InputError) as info:
        snakesim.taguchi(demo_path, factors={"gait.alpha": [0.3, 0.5]}, response="forward_velocity_m_per_s",
                         set=SHORT, out=tmp_path / "tg")
    assert info.value.file == "--out"
    again = snakesim.taguchi(demo_path, factors={"gait.alpha": [0.3, 0.5], "gait.speed": [0.1, 0.2]},
                             response="forward_velocity_m_per_s", goal="larger", set=SHORT, out=tmp_path / "tg",
                             force=True)
    assert np.array_equal(again["runs"]["forward_velocity_m_per_s"], res["runs"]["forward_velocity_m_per_s"])
    pandas = pytest.importorskip("pandas")
    df = res.to_pandas("runs")
    assert isinstance(df, pandas.DataFrame) and len(df) == 4


def test_search_matches_cli(cli, demo_path, tmp_path):
    out = tmp_path / "cli"
    args = ["--key", "gait.alpha", "--bracket", "0.2,0.9", "--maximise", "forward_velocity_m_per_s", "--tol", "0.2"]
    p = run_cli(cli, ["search", str(demo_path), *args, *SHORT_SET, "--out", str(out)])
    assert p.returncode == 0, p.stderr
    res = snakesim.search(demo_path, key="gait.alpha", bracket=(0.2, 0.9), maximise="forward_velocity_m_per_s",
                          tol=0.2, set=SHORT)
    assert_same_table(res["runs"], out / "runs.csv")
    import json
    assert res["search"] == json.loads((out / "search.json").read_text())
    assert res["best_yaml"] == (out / "best.yaml").read_text()
    st = res["status"]
    assert st["bracketed"] and st["evaluations"] == len(res["runs"]["gait.alpha"]) and st["best"] >= 0


def test_optimise_matches_cli(cli, demo_path, tmp_path):
    out = tmp_path / "cli"
    p = run_cli(cli, ["optimise", str(demo_path), "--method", "cobyla", "--key", "gait.alpha=0.3:0.7",
                      "--key", "gait.speed=0.1:0.3", "--minimise", "energy_per_distance_J_per_m",
                      "--constraint", "forward_velocity_m_per_s>=0.001", "--budget", "6", *SHORT_SET,
                      "--out", str(out)])
    assert p.returncode == 0, p.stderr
    res = snakesim.optimise(demo_path, keys={"gait.alpha": (0.3, 0.7), "gait.speed": "0.1:0.3"},
                            minimise="energy_per_distance_J_per_m", method="cobyla",
                            constraints=["forward_velocity_m_per_s>=0.001"], budget=6, set=SHORT)
    assert_same_table(res["runs"], out / "runs.csv")
    import json
    assert res["optimise"] == json.loads((out / "optimise.json").read_text())
    assert res["best_yaml"] == (out / "best.yaml").read_text()
    assert res["status"]["evaluations"] == 6


def cli_error(cli, args):
    """The CLI's one-line message for bad input (exit 2), without 'snakesim: error: '."""
    p = run_cli(cli, args)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("snakesim: error: ")
    return line[len("snakesim: error: "):]


def test_bad_input_raises_the_clis_message(cli, demo_path, tmp_path):
    d = str(demo_path)
    cases = [
        (lambda: snakesim.taguchi(d, factors={"gait.alpha": [0.3]}, response="forward_velocity_m_per_s"),
         ["taguchi", d, "--factor", "gait.alpha=0.3", "--response", "forward_velocity_m_per_s"]),
        (lambda: snakesim.taguchi(d, factors={"gait.alpha": [0.3, 0.5]}, response="no_such_metric"),
         ["taguchi", d, "--factor", "gait.alpha=0.3,0.5", "--response", "no_such_metric"]),
        (lambda: snakesim.search(d, key="gait.alpha", bracket=(0.2, 0.9)),
         ["search", d, "--key", "gait.alpha", "--bracket", "0.2,0.9"]),
        (lambda: snakesim.search(d, key="gait.nope", bracket=(0.2, 0.9), maximise="forward_velocity_m_per_s"),
         ["search", d, "--key", "gait.nope", "--bracket", "0.2,0.9", "--maximise", "forward_velocity_m_per_s"]),
        (lambda: snakesim.optimise(d, keys={"gait.alpha": (0.7, 0.3)}, minimise="energy_abs_J"),
         ["optimise", d, "--key", "gait.alpha=0.7:0.3", "--minimise", "energy_abs_J"]),
        (lambda: snakesim.optimise(d, keys={"gait.alpha": (0.3, 0.7)}, minimise="energy_abs_J", method="bobyqa",
                                   constraints=["forward_velocity_m_per_s>=0.1"]),
         ["optimise", d, "--key", "gait.alpha=0.3:0.7", "--minimise", "energy_abs_J",
          "--constraint", "forward_velocity_m_per_s>=0.1"]),
        (lambda: snakesim.optimise(d, keys={"gait.alpha": (0.3, 0.7)}, minimise="energy_abs_J", method="simplex"),
         ["optimise", d, "--key", "gait.alpha=0.3:0.7", "--minimise", "energy_abs_J", "--method", "simplex"]),
    ]
    for k, (call, args) in enumerate(cases):
        want = cli_error(cli, [*args, "--out", str(tmp_path / f"cli{k}")])
        with pytest.raises(ValueError) as info:
            call()
        assert isinstance(info.value, snakesim.InputError), (args, info.value)
        assert str(info.value) == want, args
        assert not (tmp_path / f"cli{k}").exists()  # nothing written by the CLI either
    with pytest.raises(TypeError, match="factors"):
        snakesim.taguchi(d, factors={}, response="energy_abs_J")
    with pytest.raises(TypeError, match="bracket"):
        snakesim.search(d, key="gait.alpha", bracket=0.5, maximise="energy_abs_J")
    with pytest.raises(TypeError, match="file path"):
        snakesim.search(snakesim.load(d), key="gait.alpha", bracket=(0.2, 0.9), maximise="energy_abs_J")


def test_docstrings_state_units():
    for f in (snakesim.taguchi, snakesim.search, snakesim.optimise):
        doc = f.__doc__
        assert doc and f.__name__ + "(" in doc and "unit" in doc
