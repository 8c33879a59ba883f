"""Every example under python/examples runs (in --quick mode) and writes its PNG."""
import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).resolve().parents[1] / "examples").glob("paper*.py"))
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_one_example_per_paper():
    papers = {p.name[len("paper"):len("paper") + 3] for p in EXAMPLES}
    assert papers == {"000", "001", "002", "003", "004"}


@pytest.mark.parametrize("example", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(example, tmp_path, source_dir):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(example), "--quick", "--out", str(tmp_path)], capture_output=True,
                       text=True, env=env, cwd=source_dir, timeout=120)
    assert p.returncode == 0, p.stderr
    pngs = list(tmp_path.glob("*.png"))
    assert len(pngs) == 1, p.stdout
    assert pngs[0].read_bytes()[:8] == PNG_MAGIC and pngs[0].stat().st_size > 10000
