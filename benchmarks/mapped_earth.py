"""The mapped Earth (issue 21's target): one orbit of the tumbling cube over a cloudy climatology.

The truth: one orbit of a tumbling cube (calibration.tumbling_orbit, 600 km, 97.8 deg), its readings
simulated twice through the proposed circuit (electronics_for, noise drawn with the same seed): over the
uniform Earth (albedo 0.30, 288 K) and over the mapped one (earth_map.cloudy_map: the energy-balance
climatology with a seeded cloud field, correlation length 1000 km, mean cloud fraction 0.67). Every
estimator assumes a uniform Earth: "ml" fits one albedo and one temperature per sample (albedo and
earth_temperature_K None), "vector" and "onboard" are told 0.30 and 288 K. "ml_spread" is "ml" told how
far the Earth may be from uniform: the clouds' statistics (earth_map.EarthSpread.of_clouds(): rms albedo
0.09, rms OLR 21.5 W/m^2, correlation 1000 km), not the map; carried into its readings' covariance
(likelihood.earth_covariance), over either Earth. "ml_spread_climatology" adds the climatology's large-scale
variation as a second, independent spread (EarthSpread.of_climatology(): the zonal albedo and OLR at an
unknown place and orientation, rms 0.112 and 28.6 W/m^2, correlation 3678 km); "ml_fitted_gradient" instead
fits an albedo gradient across the cap with the directions (EarthSpread.fitted_gradient(), a flat prior),
the clouds' spread on top.

Reported: the albedo's photocurrents per face (BPW, faces the sunlit ground reaches by >= 1 % of the
brightest face's) mapped against uniform (median and p95 of the relative difference); each estimator's Sun
and Earth error (median, p95, undetermined) on the sunlit samples, both Earths; ML's coverage P(err <= 1
sigma) and P(err <= 3 sigma), Sun and Earth; the issue's target: the best estimator's Sun p95 on the mapped
orbit within 2 x its uniform-Earth p95, and its 1 sigma covering the truth 0.55-0.75 of the time (both on the
samples it determines: ML reports NaN where its fit fails the chi-square test, and over the mapped Earth that
is most of them), with at most 5 % of the sunlit samples undetermined. The best: of the estimators that leave
at most 5 % of the mapped orbit's sunlit samples without a Sun, the one with the smallest mapped Sun p95.

Run: .venv/bin/python benchmarks/mapped_earth.py [STEP_S] [SEED[,SEED...]]   (defaults 6.0 s, 1; prints a
table, then JSON, per seed; with several seeds a summary of the ML rows told a spread). Targets are reported,
not asserted.
"""
import json
import sys
import time

import numpy as np

import pilsencube as pc
from pilsencube import calibration, earth_map, evaluate
from pilsencube.earth_map import EarthSpread
from pilsencube.electronics import electronics_for

FREE = {"albedo": None, "earth_temperature_K": None}
METHODS = {"ml": FREE,
           "ml_spread": {**FREE, "earth_spread": EarthSpread.of_clouds()},
           "ml_spread_climatology": {**FREE, "earth_spread": EarthSpread.of_clouds() + EarthSpread.of_climatology()},
           "ml_fitted_gradient": {**FREE, "earth_spread": EarthSpread.of_clouds() + EarthSpread.fitted_gradient()},
           "vector": {}, "onboard": {}}
#: Only the ML rows are told the circuit (its noise model); the others take the readings as they are.
TOLD_CIRCUIT = {"ml", "ml_spread", "ml_spread_climatology", "ml_fitted_gradient"}
#: The estimator each row runs (pilsencube.estimate's method).
METHOD_OF = {"ml_spread": "ml", "ml_spread_climatology": "ml", "ml_fitted_gradient": "ml"}
#: The target's "few undetermined": at most this fraction of the sunlit samples without a Sun.
MAX_UNDETERMINED = 0.05


def stats(err, sigma=None):
    ok = np.isfinite(err)
    out = {"median": float(np.median(err[ok])) if ok.any() else np.nan,
           "p95": float(np.percentile(err[ok], 95)) if ok.any() else np.nan,
           "undetermined": float(np.mean(~ok))}
    if sigma is not None:
        out["within_1sigma"] = float(np.mean(err[ok] <= sigma[ok]))
        out["within_3sigma"] = float(np.mean(err[ok] <= 3 * sigma[ok]))
    return out


def estimator(method, scenes, electronics):
    """The estimator ``method`` as a function of readings, told the uniform Earth (or fitting it: ml)."""
    told = {"electronics": electronics} if method in TOLD_CIRCUIT else {}
    return lambda readings: pc.estimate(readings, method=METHOD_OF.get(method, method),
                                        altitude_km=scenes.altitude_km, **told, **METHODS[method])


def main(step_s=6.0, seed=1):
    scenes = calibration.tumbling_orbit(step_s=step_s)
    sunlit = ~scenes.eclipsed
    truth_map = earth_map.cloudy_map(seed)
    electronics = electronics_for(pc.simulate(evaluate.uniform_scenes(4000, np.random.default_rng(seed))))
    simulate_s = {}
    for name, kw in {"uniform": {}, "mapped": {"earth_map": truth_map}}.items():  # the forward model's cost
        started = time.perf_counter()
        pc.simulate(scenes, **kw)
        simulate_s[name] = time.perf_counter() - started
    started = time.perf_counter()
    study = earth_map.compare_earths(scenes, truth_map, {m: estimator(m, scenes, electronics) for m in METHODS},
                                     pc.simulate, noise=electronics, seed=seed + 1)
    study_s = time.perf_counter() - started
    uniform_A, mapped_A = study.albedo_uniform_A, study.albedo_mapped_A
    seen = (uniform_A >= 0.01 * uniform_A.max(axis=-1, keepdims=True)) & (uniform_A > 0)
    change = (mapped_A[seen] - uniform_A[seen]) / uniform_A[seen]
    result = {"samples": int(scenes.shape[0]), "sunlit": int(sunlit.sum()), "step_s": step_s, "seed": seed,
              "simulate_s": simulate_s, "study_s": study_s,
              "map": dict(zip(("albedo_mean", "olr_mean_W_m2"), truth_map.global_mean())),
              "face_albedo_change": {"median": float(np.median(change)), "median_abs": float(np.median(np.abs(change))),
                                     "p95_abs": float(np.percentile(np.abs(change), 95)), "faces": int(seen.sum())},
              "estimators": {}}
    for method in METHODS:
        row = {}
        for k, name in enumerate(("uniform", "mapped")):
            sigmas = [study.sun_sigma_deg.get(method), study.earth_sigma_deg.get(method)]
            row[name] = {body: stats(errors[method][k][sunlit], None if sigma is None else sigma[k][sunlit])
                         for body, errors, sigma in zip(("sun", "earth"), (study.sun_error_deg, study.earth_error_deg),
                                                        sigmas)}
        result["estimators"][method] = row
    # Where it bites: the vector estimator's Sun error over the mapped Earth by the sub-satellite latitude
    # and near the terminator (the Sun 70-110 deg from nadir).
    lat = study.lat_deg
    sun_nadir_deg = np.degrees(np.arccos(np.clip(np.sum(scenes.sun * scenes.nadir, axis=-1), -1, 1)))
    vector = dict(zip(("uniform", "mapped"), study.sun_error_deg["vector"]))
    bands = {"|lat| < 30": np.abs(lat) < 30, "30 <= |lat| < 60": (np.abs(lat) >= 30) & (np.abs(lat) < 60),
             "|lat| >= 60": np.abs(lat) >= 60,
             "terminator (Sun 70-110 deg from nadir)": np.abs(sun_nadir_deg - 90) < 20}
    result["vector_sun_p95_by_region"] = {
        band: {"samples": int((rows & sunlit).sum()),
               **{name: float(np.nanpercentile(err[rows & sunlit], 95)) for name, err in vector.items()}}
        for band, rows in bands.items() if (rows & sunlit).any()}
    usable = [m for m in METHODS if result["estimators"][m]["mapped"]["sun"]["undetermined"] <= MAX_UNDETERMINED]
    best = min(usable or METHODS, key=lambda m: result["estimators"][m]["mapped"]["sun"]["p95"])
    mapped, uniform = (result["estimators"][best][k]["sun"] for k in ("mapped", "uniform"))
    coverage = mapped.get("within_1sigma", np.nan)
    earth = result["estimators"][best]["mapped"]["earth"]
    result["target"] = {"best": best, "sun_p95_ratio": mapped["p95"] / uniform["p95"],
                        "within_2x": bool(mapped["p95"] <= 2 * uniform["p95"]),
                        "undetermined_mapped": mapped["undetermined"], "undetermined_uniform": uniform["undetermined"],
                        "few_undetermined": bool(mapped["undetermined"] <= MAX_UNDETERMINED),
                        "coverage_mapped": None if np.isnan(coverage) else coverage,
                        "coverage_ok": bool(0.55 <= coverage <= 0.75),
                        "coverage_3sigma_mapped": mapped.get("within_3sigma"),
                        "earth_coverage_mapped": earth.get("within_1sigma"),
                        "earth_coverage_3sigma_mapped": earth.get("within_3sigma")}
    return result


def report(result):
    print(f"One orbit of the tumbling cube: {result['samples']} samples every {result['step_s']:g} s, "
          f"{result['sunlit']} sunlit; cloudy climatology seed {result['seed']} (mean albedo "
          f"{result['map']['albedo_mean']:.3f}, OLR {result['map']['olr_mean_W_m2']:.0f} W/m^2)")
    cost = result["simulate_s"]
    print(f"simulate, ideal readings: uniform {cost['uniform'] * 1e3:.0f} ms, mapped {cost['mapped'] * 1e3:.0f} ms")
    change = result["face_albedo_change"]
    print(f"BPW albedo current, mapped vs uniform, {change['faces']} lit faces: median {change['median']:+.1%}, "
          f"|median| {change['median_abs']:.1%}, |p95| {change['p95_abs']:.1%}")
    print(f"{'':22s} {'Earth':8s} {'Sun med':>8s} {'p95':>8s} {'undet':>6s} {'1sig':>5s} {'3sig':>5s}   "
          f"{'Earth med':>9s} {'p95':>8s} {'1sig':>5s} {'3sig':>5s}")
    for method, row in result["estimators"].items():
        for name, r in row.items():
            s, e = r["sun"], r["earth"]
            print(f"{method:22s} {name:8s} {s['median']:8.3f} {s['p95']:8.3f} {s['undetermined']:6.1%} "
                  f"{s.get('within_1sigma', np.nan):5.2f} {s.get('within_3sigma', np.nan):5.2f}   "
                  f"{e['median']:9.3f} {e['p95']:8.3f} {e.get('within_1sigma', np.nan):5.2f} "
                  f"{e.get('within_3sigma', np.nan):5.2f}")
    print("Vector estimator's Sun p95 (deg) by region, uniform -> mapped:")
    for band, r in result["vector_sun_p95_by_region"].items():
        print(f"  {band:40s} {r['samples']:5d} samples  {r['uniform']:7.3f} -> {r['mapped']:7.3f}")
    t = result["target"]
    print(f"Target: best ({t['best']}) Sun p95 mapped / uniform = {t['sun_p95_ratio']:.2f} (<= 2: {t['within_2x']}) "
          f"on the samples it determines ({1 - t['undetermined_mapped']:.1%} mapped, "
          f"{1 - t['undetermined_uniform']:.1%} uniform; <= {MAX_UNDETERMINED:.0%} undetermined: "
          f"{t['few_undetermined']}); P(err <= 1 sigma) mapped = {t['coverage_mapped'] or np.nan:.2f} "
          f"(0.55-0.75: {t['coverage_ok']}), within 3 sigma {t['coverage_3sigma_mapped'] or np.nan:.3f}; Earth "
          f"within 1 sigma {t['earth_coverage_mapped'] or np.nan:.2f}, 3 sigma "
          f"{t['earth_coverage_3sigma_mapped'] or np.nan:.3f}")


def summary(results):
    """Per seed, the ML rows told a spread over the mapped Earth: Sun p95 / uniform p95, coverage, undetermined."""
    print(f"{'seed':>4s} {'':22s} {'Sun p95 ratio':>13s} {'Sun 1sig':>8s} {'3sig':>5s} {'Earth 1sig':>10s} "
          f"{'3sig':>5s} {'undet':>6s}")
    for result in results:
        for method, row in result["estimators"].items():
            if method not in METHOD_OF:
                continue
            m, u = row["mapped"], row["uniform"]
            print(f"{result['seed']:4d} {method:22s} {m['sun']['p95'] / u['sun']['p95']:13.2f} "
                  f"{m['sun']['within_1sigma']:8.2f} {m['sun']['within_3sigma']:5.3f} "
                  f"{m['earth']['within_1sigma']:10.2f} {m['earth']['within_3sigma']:5.3f} "
                  f"{m['sun']['undetermined']:6.1%}")


if __name__ == "__main__":
    args = sys.argv[1:]
    seeds = [int(seed) for seed in args[1].split(",")] if len(args) > 1 else [1]
    outs = [main(float(args[0]) if args else 6.0, seed) for seed in seeds]
    for out in outs:
        report(out)
        print(json.dumps(out, indent=1, default=float))
    if len(outs) > 1:
        summary(outs)
