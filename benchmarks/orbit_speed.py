"""Time one orbit at 1-s steps, from propagation to full attitude, against simulate alone.

The pipeline: SGP4 + TEME -> GCRS, the Sun, nadir pointing, body-frame scenes, simulate, estimate (the
vector estimator, told the orbit's mean altitude), the reference vectors, full_attitude (Wahba). Each
stage is timed in each of REPEATS runs of the whole pipeline, and its fastest time kept (after a warm-up orbit
that fills the caches: tables, skyfield's timescale): a shared machine's hiccups inflate single timings.

Run: .venv/bin/python benchmarks/orbit_speed.py [method]   (prints the stage times and the ratio, JSON)
"""
import json
import sys
import time

import numpy as np

import pilsencube as pc
from pilsencube import orbit

REPEATS = 5


def pipeline(orb, t, method, electronics=None, rng=None):
    stages, start = {}, time.perf_counter()

    def mark(name):
        nonlocal start
        now = time.perf_counter()
        stages[name] = now - start
        start = now

    attitude = orbit.nadir_pointing(orb, t)
    mark("propagation + attitude")
    scenes = orbit.body_scenes(orb, attitude, t)
    mark("body_scenes")
    readings = pc.simulate(scenes, noise=electronics, rng=rng)
    mark("simulate")
    altitude = float(np.round(np.mean(scenes.altitude_km)))
    est = pc.estimate(readings, method=method, altitude_km=altitude)
    mark("estimate")
    sun_ref, nadir_ref = orbit.reference_vectors(orb, t)
    rotation = orbit.full_attitude(est.sun_vector, est.earth_vector, sun_ref, nadir_ref)
    mark("full_attitude")
    return stages, orbit.attitude_error_deg(rotation, attitude), scenes


def fastest(orb, t, method, electronics=None, seed=None):
    """Each stage's fastest time over REPEATS runs (the same noise draws each run), and the last run's results."""
    best = None
    for _ in range(REPEATS):
        orbit.TLEOrbit.state.cache_clear()  # each run propagates afresh: SGP4 and the Sun once, as a real run does
        orbit.sun_position_eci_m.cache_clear()
        rng = None if seed is None else np.random.default_rng(seed)
        stages, error, scenes = pipeline(orb, t, method, electronics, rng)
        best = stages if best is None else {k: min(v, best[k]) for k, v in stages.items()}
    return best, error, scenes


def main(method="vector"):
    orb = orbit.example_orbit()
    t = orbit.time_range(orb.epoch, 5800.0, 1.0)
    pipeline(orb, t[:50], method)  # warm-up: skyfield's timescale, the estimator's tables
    stages, error, scenes = fastest(orb, t, method)
    total = sum(stages.values())
    result = {"samples": int(t.size), "method": method, "stages_s": stages, "total_s": total,
              "ratio_to_simulate": total / stages["simulate"],
              "attitude_error_median_deg": float(np.nanmedian(np.linalg.norm(error, axis=-1))),
              "undetermined_fraction": float(np.mean(np.isnan(error[:, 0]))),
              "eclipsed_fraction": float(np.mean(scenes.eclipsed))}
    # With the proposed electronics (noise): the readout is part of simulate then.
    ideal = pc.simulate(scenes)
    electronics = pc.electronics.electronics_for(ideal)
    noisy, error, _ = fastest(orb, t, method, electronics, seed=0)
    result["with_noise"] = {"stages_s": noisy, "ratio_to_simulate": sum(noisy.values()) / noisy["simulate"],
                            "attitude_error_median_deg": float(np.nanmedian(np.linalg.norm(error, axis=-1)))}
    json.dump(result, sys.stdout, indent=1)
    print()
    return result


if __name__ == "__main__":
    main(*sys.argv[1:])
