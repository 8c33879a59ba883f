"""python3 -m snakesim behaves as the CLI; help() works on every function."""
import os
import pydoc
import subprocess
import sys

import snakesim


def module_cli(args, cli):
    env = dict(os.environ, SNAKESIM_BINARY=cli)
    return subprocess.run([sys.executable, "-m", "snakesim"] + args, capture_output=True, text=True, env=env)


def test_validate_and_exit_codes(cli, demo_path, tmp_path):
    ok = module_cli(["validate", str(demo_path)], cli)
    direct = subprocess.run([cli, "validate", str(demo_path)], capture_output=True, text=True)
    assert ok.returncode == 0 and ok.stdout == direct.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nrobot:\n  links: 1\n")
    p = module_cli(["validate", str(bad)], cli)
    assert p.returncode == 2 and f"{bad}:3: robot.links" in p.stderr


def test_run_writes_the_cli_files(cli, demo_path, tmp_path):
    out = tmp_path / "run"
    p = module_cli(["run", str(demo_path), "--set", "run.duration=0.2", "--out", str(out)], cli)
    assert p.returncode == 0, p.stderr
    assert (out / "trajectory.csv").is_file() and (out / "summary.json").is_file()


def test_finds_the_binary_beside_the_build_tree():
    # the build tree: BUILD/python/snakesim/__main__.py -> BUILD/snakesim
    from snakesim import __main__ as m
    env = os.environ.pop("SNAKESIM_BINARY", None)
    try:
        exe = m._binary()
    finally:
        if env is not None:
            os.environ["SNAKESIM_BINARY"] = env
    assert exe is not None and os.access(exe, os.X_OK)


def test_help_on_every_function():
    for name in snakesim.__all__:
        obj = getattr(snakesim, name)
        if name == "__version__":
            continue
        doc = obj.__doc__
        assert doc and len(doc.strip()) > 20, f"{name} has no docstring"
        assert pydoc.render_doc(obj)  # what help() prints
    # units are stated where quantities are
    assert "(s)" in snakesim.step.__doc__
    assert "N m" in snakesim.aba.__doc__ and "N m" in snakesim.rnea.__doc__
    assert "kg" in snakesim.crba.__doc__
    assert "m/s" in snakesim.Data.qacc.__doc__
