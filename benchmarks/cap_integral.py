"""The sunlit-cap integral (issue 21, item 1): accuracy of the four rules against the tests' reference, and cost.

Accuracy: the albedo irradiance of a uniform Lambertian Earth (albedo 0.30, 1361 W/m^2) on the cube's faces, as
earth.cap_integrals gives it with a cosine receiver (azimuthal, split, rings and closed rules) and as the estimators'
tables give it (earth.interpolate_albedo_kernel on tables of the azimuthal and of the rings rule, with their
build time and size), against tests/cap_reference.py's Sobol integral (2^20 points), over 3 altitudes x 19
Sun-nadir angles (0-180 deg) x (aligned, random cube); lit faces of >= 1 W/m^2. The detectors' responses: each
rule's kernels against a fine split rule (8 x 8 nodes) on 300 random scenes. Cost: the kernels of the forward
model's three responses on 10 000 random scenes, in simulate's blocks, all rules in one run (process time, the
best of 5 interleaved runs: robust to a shared machine's load), and simulate itself (physical model: the default
azimuthal rule).

Run: .venv/bin/python benchmarks/cap_integral.py   (prints JSON; a few minutes, most of it the reference)
"""
import json
import sys
import time
from pathlib import Path

import numpy as np

import pilsencube as pc
from pilsencube import earth
from pilsencube.scene import BLOCK, _response_table

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
import cap_reference as ref  # noqa: E402


def best_of(repeats, func, clock=time.perf_counter):
    times = []
    for _ in range(repeats):
        start = clock()
        func()
        times.append(clock() - start)
    return min(times)


def accuracy():
    sun, nadir, altitude, angle = ref.scenes()
    kernels = np.empty((len(sun), 6))
    for a in np.unique(altitude):
        kernels[altitude == a] = ref.qmc_kernels(sun[altitude == a], nadir[altitude == a], a)
    truth = ref.irradiance_W_m2(kernels)
    table = earth.response_table([lambda c: c], size=65536)
    lit = truth >= 1.0
    rows = {}
    tabulated = {rule: np.empty_like(truth) for rule in ("azimuthal", "rings")}
    build_s, table_bytes = {rule: {} for rule in tabulated}, 0
    for rule in tabulated:
        for a in np.unique(altitude):
            start = time.perf_counter()
            cap_table = earth.tabulate_cap_integrals(a, table, earth_view=False, rule=rule)
            build_s[rule][float(a)] = time.perf_counter() - start
            table_bytes = cap_table.albedo.nbytes
            k = altitude == a
            tabulated[rule][k] = earth.interpolate_albedo_kernel(cap_table, sun[k], nadir[k])[0]
    models = {rule: earth.cap_integrals(sun, nadir, altitude, table, rule=rule)[0, 0]
              for rule in ("azimuthal", "split", "rings", "closed")}
    models.update({f"tabulated ({rule})": kernels for rule, kernels in tabulated.items()})
    for rule, kernels in models.items():
        model = ref.irradiance_W_m2(kernels)
        error = (model - truth)[lit] / truth[lit]
        per_angle = {int(a): float(np.median(np.abs(error[(angle[:, None] * lit)[lit] == a])))
                     for a in np.unique(angle[np.any(lit, axis=1)])}
        rows[rule] = {"faces": int(lit.sum()), "median_abs_pct": 100 * float(np.median(np.abs(error))),
                      "signed_median_pct": 100 * float(np.median(error)),
                      "p95_abs_pct": 100 * float(np.percentile(np.abs(error), 95)),
                      "worst_abs_pct": 100 * float(np.abs(error).max()),
                      "zero_where_lit": int(np.sum((truth > 1e-6) & (model == 0))),
                      "faces_seeing_lit_ground": int(np.sum(truth > 1e-6)),
                      "median_abs_pct_by_sun_nadir_deg": {a: 100 * e for a, e in per_angle.items()}}
    for rule in tabulated:
        rows[f"tabulated ({rule})"].update(build_s=build_s[rule], table_MB_per_detector=table_bytes / 1e6)
    return rows


def detectors(n=300, seed=1):
    """Each rule's kernels of the three detectors' responses against a fine split rule, per face (>= 1e-3 pi sr)."""
    rng = np.random.default_rng(seed)
    sun, nadir = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    sun /= np.linalg.norm(sun, axis=1, keepdims=True)
    nadir /= np.linalg.norm(nadir, axis=1, keepdims=True)
    altitude = rng.uniform(400.0, 800.0, n)
    table = _response_table()
    fine = earth.cap_integrals(sun, nadir, altitude, table, nodes=(8, 8), rule="split")
    rows = {}
    for name, rule, nodes in (("azimuthal", "azimuthal", None), ("split", "split", None), ("rings", "rings", None),
                              ("rings (4, 4, 8)", "rings", (4, 4, 8)), ("closed", "closed", None)):
        kernels = earth.cap_integrals(sun, nadir, altitude, table, nodes=nodes, rule=rule)
        for d, detector in enumerate(("EPD", "BPW", "TPS")):
            for k, kernel in enumerate(("albedo", "earth_view")):
                seen = fine[d, k] > 1e-3 * np.pi
                error = np.abs(kernels[d, k] - fine[d, k])[seen] / fine[d, k][seen]
                rows[f"{name} {detector} {kernel}"] = {"median_abs_pct": 100 * float(np.median(error)),
                                                       "worst_abs_pct": 100 * float(error.max())}
    return rows


def cost(n=10_000, seed=0):
    rng = np.random.default_rng(seed)
    sun, nadir = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    sun /= np.linalg.norm(sun, axis=1, keepdims=True)
    nadir /= np.linalg.norm(nadir, axis=1, keepdims=True)
    altitude = np.full(n, 600.0)
    table = _response_table()

    def kernels(rule):
        for s in range(0, n, BLOCK):
            earth.cap_integrals(sun[s:s + BLOCK], nadir[s:s + BLOCK], altitude[s:s + BLOCK], table, rule=rule)

    scene = pc.Scene(sun=sun, nadir=nadir)
    pc.simulate(pc.Scene(sun=sun[:10], nadir=nadir[:10]))  # warm the caches
    # Interleaved, best of 5 each: the ratio in one run, robust to a shared machine's load.
    clock = time.process_time
    runs = [(best_of(1, lambda: kernels("azimuthal"), clock), best_of(1, lambda: kernels("split"), clock),
             best_of(1, lambda: kernels("rings"), clock), best_of(1, lambda: kernels("closed"), clock),
             best_of(1, lambda: pc.simulate(scene), clock)) for _ in range(5)]
    azimuthal, split, rings, closed, simulate = np.min(runs, axis=0)
    return {"scenes": n, "azimuthal_us_per_scene": azimuthal / n * 1e6, "split_us_per_scene": split / n * 1e6,
            "rings_us_per_scene": rings / n * 1e6, "closed_us_per_scene": closed / n * 1e6,
            "split_over_azimuthal": split / azimuthal, "rings_over_azimuthal": rings / azimuthal,
            "closed_over_azimuthal": closed / azimuthal, "simulate_us_per_scene": simulate / n * 1e6,
            "simulate_with_split_estimate_us_per_scene": (simulate - azimuthal + split) / n * 1e6,
            "simulate_with_rings_estimate_us_per_scene": (simulate - azimuthal + rings) / n * 1e6,
            "simulate_with_closed_estimate_us_per_scene": (simulate - azimuthal + closed) / n * 1e6}


def main():
    result = {"accuracy": accuracy(), "detectors": detectors(), "cost": cost()}
    json.dump(result, sys.stdout, indent=1)
    print()
    return result


if __name__ == "__main__":
    main()
