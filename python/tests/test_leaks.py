"""No reference leaks: 1000 short runs keep the process's memory flat."""
import gc
import os
import tracemalloc

import snakesim

RUNS = 1000
# growth allowed over 1000 runs after a warm-up: a leak of one trajectory
# (11 rows x 40 columns x 8 B = 3.5 kB) per run would be 3.5 MB
MAX_RSS_GROWTH_BYTES = 1_000_000
MAX_PY_GROWTH_BYTES = 100_000


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_thousand_runs_do_not_leak():
    sc = snakesim.scenario_from_dict({"robot": {"links": 6}, "run": {"duration": 0.01}, "output": {"rate": 1000}})

    def one():
        res = snakesim.run(sc)
        assert res.completed
        _ = res.trajectory["time_s"], res.metrics  # the arrays and dicts are made too
        system = snakesim.System(sc)
        data = system.initial_data()
        snakesim.forward_kinematics(system.model, data)
        snakesim.aba(system.model, data)
        snakesim.crba(system.model, data)
        _ = data.q, data.qacc, data.M  # views hold their Data alive, and let it go

    for _ in range(100):
        one()
    gc.collect()
    tracemalloc.start()
    rss0 = rss_bytes()
    py0 = tracemalloc.get_traced_memory()[0]
    for _ in range(RUNS):
        one()
    gc.collect()
    py1 = tracemalloc.get_traced_memory()[0]
    rss1 = rss_bytes()
    tracemalloc.stop()
    assert py1 - py0 < MAX_PY_GROWTH_BYTES, f"Python objects grew by {py1 - py0} B over {RUNS} runs"
    if os.environ.get("SNAKESIM_SANITIZED"):
        # AddressSanitizer's quarantine keeps freed memory resident: RSS says nothing there
        # (scripts/sanitize.sh checks the C++ side for leaks instead)
        return
    assert rss1 - rss0 < MAX_RSS_GROWTH_BYTES, f"RSS grew by {rss1 - rss0} B over {RUNS} runs"
