"""Ctrl-C from Python (issue 18 item 7): sweep, taguchi, search, optimise and
a long step(steps=N) stop within about a case (KeyboardInterrupt), and a
study folder is left as a table that resume=True finishes. Each test runs
the call in a child interpreter and sends it SIGINT once its first case
has finished (or, for step, once it is stepping)."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import pytest

# each case simulates this long (16 links, RK4 at 1e-4 s: a fraction of a
# second of wall time); a study of 8 cases then takes several seconds
CASE = {"run.duration": 3.0}
# Ctrl-C must end the call within this: about a case, with the interpreter's start and exit
PROMPT_S = 8.0


def _child(code, tmp_path):
    script = tmp_path / "child.py"
    script.write_text(textwrap.dedent(code))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)


def _journal_rows(folder):
    p = pathlib.Path(folder) / "journal.csv"
    if not p.exists():
        return 0
    return max(0, len(p.read_text().splitlines()) - 1)  # less the header


def _interrupt_when(proc, ready, timeout=120.0):
    """Sends SIGINT once ready() is true; returns (seconds from the signal to
    exit, stdout, stderr)."""
    t0 = time.monotonic()
    while not ready():
        assert proc.poll() is None, f"the child ended before it could be interrupted: {proc.communicate()}"
        assert time.monotonic() - t0 < timeout, "the child never got ready"
        time.sleep(0.05)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()  # Ctrl-C did not stop it
        out, err = proc.communicate()
        pytest.fail(f"Ctrl-C did not stop the child within 60 s: {out} {err}")
    return time.monotonic() - sent, out, err


STUDIES = {
    "taguchi": ("snakesim.taguchi(DEMO, factors={'gait.alpha': [0.3, 0.5], 'gait.K_n': [1, 2], 'robot.link_mass': "
                "[0.1, 0.2]}, response='forward_velocity_m_per_s', goal='larger', set=CASE, jobs=1, out=OUT, "
                "array='L8'{resume})"),
    "search": ("snakesim.search(DEMO, key='gait.alpha', bracket=(0.1, 0.9), maximise='forward_velocity_m_per_s', "
               "tol=1e-3, set=CASE, out=OUT{resume})"),
    "optimise": ("snakesim.optimise(DEMO, keys={'gait.alpha': (0.1, 0.9)}, maximise='forward_velocity_m_per_s', "
                 "method='neldermead', budget=8, set=CASE, out=OUT{resume})"),
}


def _study_code(demo, out, call):
    return f"""
        import snakesim
        DEMO, OUT, CASE = {str(demo)!r}, {str(out)!r}, {CASE!r}
        try:
            {call}
        except KeyboardInterrupt as e:
            print("KeyboardInterrupt:", e, flush=True)
            raise SystemExit(130)
        print("finished", flush=True)
    """


@pytest.mark.parametrize("kind", sorted(STUDIES))
def test_ctrl_c_stops_a_study_within_a_case_and_resume_finishes_it(kind, demo_path, tmp_path):
    out = tmp_path / "study"
    proc = _child(_study_code(demo_path, out, STUDIES[kind].replace("{resume}", "")), tmp_path)
    took, stdout, stderr = _interrupt_when(proc, lambda: _journal_rows(out) >= 1)
    assert proc.returncode == 130, (stdout, stderr)
    assert "KeyboardInterrupt: interrupted by SIGINT" in stdout and "resume" in stdout, stdout
    assert took < PROMPT_S, f"{took:.1f} s from Ctrl-C to the end"
    status = json.loads((out / "study.json").read_text())
    assert status["status"] == "interrupted", status
    finished = _journal_rows(out)
    # resume=True finishes the same study from the cases kept
    proc = _child(_study_code(demo_path, out, STUDIES[kind].replace("{resume}", ", resume=True")), tmp_path)
    try:
        stdout, stderr = proc.communicate(timeout=300)
    finally:
        proc.kill()
    assert proc.returncode == 0 and "finished" in stdout, (stdout, stderr)
    assert json.loads((out / "study.json").read_text())["status"] != "interrupted"
    assert _journal_rows(out) > finished


def test_ctrl_c_stops_a_sweep_within_a_case(demo_path, tmp_path):
    marker = tmp_path / "progress"
    # the sweep writes no files: its first case's end is seen from a run of the same length before it
    code = f"""
        import snakesim, time
        DEMO, CASE = {str(demo_path)!r}, {CASE!r}
        t0 = time.monotonic()
        snakesim.run(snakesim.load(DEMO, set=CASE))
        open({str(marker)!r}, "w").write(str(time.monotonic() - t0))
        try:
            snakesim.sweep(DEMO, grid={{"gait.alpha": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]}}, set=CASE, jobs=1)
        except KeyboardInterrupt as e:
            print("KeyboardInterrupt:", e, flush=True)
            raise SystemExit(130)
        print("finished", flush=True)
    """
    proc = _child(code, tmp_path)
    started = []

    def ready():
        if not marker.exists() or not marker.read_text():
            return False
        if not started:
            started.append(time.monotonic())
        return time.monotonic() - started[0] > 1.5 * float(marker.read_text())  # past the first case

    took, stdout, stderr = _interrupt_when(proc, ready)
    assert proc.returncode == 130, (stdout, stderr)
    assert "sweep interrupted (Ctrl-C)" in stdout and "of 8 cases finished" in stdout, stdout
    assert took < PROMPT_S, f"{took:.1f} s from Ctrl-C to the end"


def test_ctrl_c_stops_a_long_step_at_a_whole_step(demo_path, tmp_path):
    code = f"""
        import snakesim
        sc = snakesim.load({str(demo_path)!r})
        system = snakesim.System(sc)
        data = system.initial_data()
        print("stepping", flush=True)
        try:
            snakesim.step(system, data, sc.dt, steps=10**8)
        except KeyboardInterrupt:
            k = round(data.time / sc.dt)
            print("KeyboardInterrupt at step", k, abs(data.time - k * sc.dt) < 1e-9, data.stage_current, flush=True)
            raise SystemExit(130)
        print("finished", flush=True)
    """
    proc = _child(code, tmp_path)
    line = proc.stdout.readline()
    assert line.strip() == "stepping", line
    time.sleep(0.5)
    took, stdout, stderr = _interrupt_when(proc, lambda: True)
    assert proc.returncode == 130, (stdout, stderr)
    words = stdout.split()
    assert words[:3] == ["KeyboardInterrupt", "at", "step"] and int(words[3]) > 0, stdout
    assert words[4:] == ["True", "True"], stdout  # at a whole step, its outputs current
    assert took < 2.0, f"{took:.1f} s from Ctrl-C to the end"
