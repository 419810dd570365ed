#!/usr/bin/python3
"""The Python module against the C++ it wraps, alternated in one run (the machine drifts).

    PYTHONPATH=build/python bench/python/bench_pendular.py [BUILD_DIR] [--rounds 5]

1. Table.force over 10^6 random points passed as numpy arrays, one thread, against the same
   batched force path called from C++ on the same points (build/bench/tables/force_points_bench):
   ns per lookup, best of each round, median over the rounds, and the ratio (target: Python
   reaches at least 0.8x the C++ throughput).
2. solve over 10^4 points on 1 and 2 threads: µs per solve and the speed-up.
"""
import argparse
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import pendular


def force_round(table, args, repeats):
    best = 1e300
    for _ in range(repeats):
        t0 = time.perf_counter()
        table.force(*args, threads=1)
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / args[0].size


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--points", type=int, default=1_000_000)
    a = ap.parse_args()
    build = pathlib.Path(a.build)
    cxx = build / "bench" / "tables" / "force_points_bench"
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "t.h5"
        pendular.generate_table(path, thetas=[10], preset="coarse", ratio_max=10,
                                suction_min=0.1, suction_max=1000, progress=False)
        table = pendular.Table(path)
        rng = np.random.default_rng(2024)
        n = a.points
        r = np.exp(rng.uniform(0, np.log(10), n))
        s = np.exp(rng.uniform(np.log(0.1), np.log(1000), n))
        d_rupt = pendular.Table(path).query(r, 10.0, s, 0.0, fields=["rupture_gap"])["rupture_gap"]
        d = rng.uniform(-0.04, 1.0, n) * d_rupt
        points = pathlib.Path(tmp) / "points.bin"
        np.concatenate([r, s, d]).astype(np.float64).tofile(points)
        py_ns, cxx_ns = [], []
        for _ in range(a.rounds):
            out = subprocess.run([str(cxx), str(path), "10", str(points), "5"], check=True,
                                 capture_output=True, text=True).stdout
            cxx_ns.append(float(out.split()[0]))
            py_ns.append(force_round(table, (r, 10.0, s, d), 5))
        py, cc = statistics.median(py_ns), statistics.median(cxx_ns)
        print(f"Table.force, {n} points, 1 thread: Python {py:.2f} ns per lookup, C++ batched "
              f"{cc:.2f} ns (medians of {a.rounds} alternated rounds); Python reaches "
              f"{cc / py:.2f}x the C++ throughput")

        m = 10_000
        gaps = rng.uniform(0.0, 0.9, m) * pendular.rupture_gap(1.5, 10.0, 25.0)
        times = {1: [], 2: []}
        for _ in range(max(1, a.rounds // 2)):
            for threads in (1, 2):
                t0 = time.perf_counter()
                pendular.solve(1.5, 10.0, 25.0, gaps, threads=threads)
                times[threads].append(time.perf_counter() - t0)
        t1, t2 = statistics.median(times[1]), statistics.median(times[2])
        print(f"solve, {m} points: {1e6 * t1 / m:.2f} µs per solve on 1 thread, "
              f"{1e6 * t2 / m:.2f} on 2; speed-up {t1 / t2:.2f}x")


if __name__ == "__main__":
    main()
