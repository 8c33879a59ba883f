#!/usr/bin/env python3
"""Python overhead of the snakesim module (issue 13, bench/README.md).

1. run(): snakesim.load + snakesim.run of the demo from Python against the
   CLI's own time for the same scenario (`snakesim run` as a process: read,
   run, write files), and against the C++ run loop's own wall time reported
   by the same call (Result.wall_time_s). Medians of --repeat runs.
2. aba(): snakesim.aba(model, data) called from Python on the demo's
   16-link model (nv = 18), and forward_kinematics + aba, per call.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py --binary build/snakesim
Targets: run() overhead < 5 %; aba < 2 us per call. --aba-only skips part 1.
"""
import argparse
import os
import pathlib
import statistics
import subprocess
import tempfile
import time
import timeit

import snakesim

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default=str(ROOT / "build" / "snakesim"))
    p.add_argument("--scenario", default=str(ROOT / "experiments" / "demo_serpentine_002.yaml"))
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--calls", type=int, default=200000, help="aba calls per timing")
    p.add_argument("--aba-only", action="store_true", help="skip the run() part (1.)")
    a = p.parse_args()
    if not a.aba_only:
        bench_run(a)
    bench_aba(a)


def bench_run(a):
    # 1. run() against the CLI, interleaved so that the machine's load hits both alike
    cli_s, py_s, loop_s = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.repeat):
            t0 = time.perf_counter()
            subprocess.run([a.binary, "run", a.scenario, "--out", os.path.join(tmp, f"r{k}")], check=True,
                           stdout=subprocess.DEVNULL)
            cli_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            res = snakesim.run(snakesim.load(a.scenario))
            py_s.append(time.perf_counter() - t0)
            loop_s.append(res.wall_time_s)
    cli, py, loop = statistics.median(cli_s), statistics.median(py_s), statistics.median(loop_s)
    print(f"demo run ({res.steps} steps), median of {a.repeat}:")
    print(f"  CLI process (read, run, write files)  {cli:.4f} s")
    print(f"  Python load + run                     {py:.4f} s   ratio to the CLI {py / cli:.4f} "
          f"(overhead {100 * (py / cli - 1):+.2f} %)")
    print(f"  C++ run loop inside that call         {loop:.4f} s   Python call over its loop {py / loop:.4f} "
          f"(overhead {100 * (py / loop - 1):+.2f} %)")



def bench_aba(a):
    # 2. aba from Python on the 16-link model
    system = snakesim.System(snakesim.load(a.scenario))
    model, data = system.model, system.initial_data()
    snakesim.forward_kinematics(model, data)
    aba, fk = snakesim.aba, snakesim.forward_kinematics
    n = a.calls
    t_aba = min(timeit.repeat(lambda: aba(model, data), number=n, repeat=a.repeat)) / n
    t_both = min(timeit.repeat(lambda: (fk(model, data), aba(model, data)), number=n, repeat=a.repeat)) / n
    t_empty = min(timeit.repeat(lambda: None, number=n, repeat=a.repeat)) / n
    t_cpp = min(snakesim._snakesim._time_aba(model, data, n) for _ in range(a.repeat))
    print(f"aba from Python, {model.nlink} links (nv {model.nv}), best of {a.repeat} x {n} calls:")
    print(f"  aba(model, data)                      {1e6 * t_aba:.3f} us per call")
    print(f"  the same aba in a C++ loop            {1e6 * t_cpp:.3f} us per call "
          f"(the Python call adds {1e6 * (t_aba - t_cpp):.3f} us; ratio {t_aba / t_cpp:.3f})")
    print(f"  forward_kinematics + aba              {1e6 * t_both:.3f} us per call")
    print(f"  (an empty Python lambda call          {1e6 * t_empty:.3f} us)")


if __name__ == "__main__":
    main()
