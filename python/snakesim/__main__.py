"""python3 -m snakesim ARGS...: the snakesim command-line program.

Runs the snakesim binary with the same arguments and returns its exit code
(0 ok, 1 other errors, 2 bad input, 3 a run did not complete), so it
behaves as the CLI because it is the CLI. The binary is looked for in
$SNAKESIM_BINARY, beside this package (the build tree's build/snakesim is
two folders up from build/python/snakesim/; an installed one in the
prefix's bin/), then on PATH.
"""
import os
import shutil
import subprocess
import sys


def _binary():
    env = os.environ.get("SNAKESIM_BINARY")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.join(here, "snakesim"),
                  os.path.join(here, "..", "..", "snakesim"),           # build tree: build/python/snakesim
                  os.path.join(sys.prefix, "bin", "snakesim")]
    # an installed package: PREFIX/lib/pythonX/dist-packages/snakesim -> PREFIX/bin
    parts = here.split(os.sep)
    if "lib" in parts:
        prefix = os.sep.join(parts[:len(parts) - 1 - parts[::-1].index("lib")])
        candidates.append(os.path.join(prefix or os.sep, "bin", "snakesim"))
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return os.path.normpath(c)
    return shutil.which("snakesim")


def main(argv=None):
    args = sys.argv[1:] if argv is None else list(argv)
    exe = _binary()
    if exe is None:
        sys.stderr.write("snakesim: error: the snakesim program was not found beside the module or on PATH "
                         "(set SNAKESIM_BINARY)\n")
        return 1
    try:
        return subprocess.call([exe] + args)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
