"""Time one orbit at 1-s steps, from propagation to full attitude, against simulate alone.

The pipeline (pilsencube.evaluate.orbit_pipeline_timing): SGP4 + TEME -> GCRS and nadir pointing,
body-frame scenes, simulate, estimate (told the orbit's mean altitude), the reference vectors and
full_attitude (Wahba). Each stage's time is its fastest of REPEATS runs (after a warm-up orbit that fills
the caches: the estimator's tables, the cap-integral table at the told altitude, skyfield's timescale),
with ideal readings and behind the proposed electronics.

Run: .venv/bin/python benchmarks/orbit_speed.py [method]   (prints the stage times and the ratios, JSON)
"""
import json
import sys

import numpy as np

import pilsencube as pc
from pilsencube import evaluate, orbit

REPEATS = 5


def main(method="vector"):
    orb = orbit.example_orbit()
    t = orbit.time_range(orb.epoch, 5800.0, 1.0)
    evaluate.orbit_pipeline_timing(orb, t, method=method)  # warm-up: timescale, tables
    electronics = pc.electronics.electronics_for(pc.simulate(orbit.body_scenes(orb, orbit.nadir_pointing, t)))
    result = {"samples": int(t.size), "method": method}
    for name, circuit in (("ideal", None), ("proposed electronics", electronics)):
        # Maximum likelihood is told the circuit and each sample's altitude, and fits albedo and temperature.
        options = ({"told_altitude": "each", "estimate_options": {"electronics": circuit, "albedo": None,
                                                                  "earth_temperature_K": None}}
                   if method == "ml" else {})
        run = evaluate.orbit_pipeline_timing(orb, t, method=method, electronics=circuit, repeats=REPEATS, **options)
        error = np.linalg.norm(run["attitude_error_deg"], axis=-1)
        result[name] = {"stages_s": run["stages_s"], "ratio_to_simulate": run["ratio_to_simulate"],
                        "attitude_error_median_deg": float(np.nanmedian(error)),
                        "undetermined_fraction": float(np.mean(np.isnan(error))),
                        "eclipsed_fraction": float(np.mean(run["eclipsed"]))}
    json.dump(result, sys.stdout, indent=1)
    print()
    return result


if __name__ == "__main__":
    main(*sys.argv[1:])
