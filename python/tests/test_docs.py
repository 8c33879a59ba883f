"""docs/python.md's complete example runs as written."""
import re
import subprocess
import sys


def test_docs_example_runs(source_dir, tmp_path):
    text = (source_dir / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has no python example"
    # the first block is the complete example; it runs from the repository root
    script = tmp_path / "example.py"
    script.write_text(blocks[0])
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=source_dir, timeout=300,
                       env={**__import__("os").environ, "MPLBACKEND": "Agg", "SNAKESIM_DOCS_OUT": str(tmp_path)})
    assert p.returncode == 0, p.stderr
    assert "forward velocity" in p.stdout
