"""Time simulate(model="physical"): 10^5 scenes in one call vs 10^3 single-scene calls.

Run: .venv/bin/python benchmarks/simulate_batch.py   (prints per-scene times and the speed-up)
"""
import json
import sys
import time

import numpy as np

import pilsencube as pc


def best_of(repeats, func):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def main(n_batch=100_000, n_single=1_000, seed=0):
    rng = np.random.default_rng(seed)
    sun, nadir = rng.normal(size=(n_batch, 3)), rng.normal(size=(n_batch, 3))
    batch_scene = pc.Scene(sun=sun, nadir=nadir)
    pc.simulate(pc.Scene(sun=sun[:10], nadir=nadir[:10]))  # warm the caches (spectra, tables)
    batch_s = best_of(3, lambda: pc.simulate(batch_scene)) / n_batch
    singles = [pc.Scene(sun=sun[i], nadir=nadir[i]) for i in range(n_single)]
    single_s = best_of(3, lambda: [pc.simulate(s) for s in singles]) / n_single
    result = {"batch_us_per_scene": batch_s * 1e6, "single_us_per_scene": single_s * 1e6, "speedup": single_s / batch_s}
    json.dump(result, sys.stdout, indent=1)
    print()
    return result


if __name__ == "__main__":
    main()
