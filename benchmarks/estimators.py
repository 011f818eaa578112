"""Every estimator against the Cramér-Rao bound, behind both circuits, with its cost per scene.

The scenes of issue 13's targets: uniform Sun and nadir directions, 600 km (told), albedo uniform in
[0.21, 0.39] and Earth temperature uniform in [268, 308] K (fitted by "ml"; the others are told the
nominal 0.30 and 288 K). Cost: each estimator's per-scene time over the physical forward model's, both
batched, in the same run, each the fastest of three (pilsencube.evaluate.estimator_table).

Run: .venv/bin/python benchmarks/estimators.py [N]   (default N = 2000; prints a table, then JSON)
"""
import json
import sys

import numpy as np

import pilsencube as pc
from pilsencube import electronics as el
from pilsencube import evaluate


def main(n=2000, seed=13):
    rng = np.random.default_rng(seed)
    base = evaluate.uniform_scenes(n, rng)
    scene = pc.Scene(sun=base.sun, nadir=base.nadir, albedo=rng.uniform(0.21, 0.39, n),
                     earth_temperature_K=rng.uniform(268.0, 308.0, n))
    circuits = {"proposed": el.electronics_for(pc.simulate(scene)), "thesis": el.THESIS_ELECTRONICS}
    out = {}
    print(f"{'circuit':9s} {'method':14s} {'Sun med/p95/max (deg)':>26s} {'und':>6s} "
          f"{'Earth med/p95 (deg)':>20s} {'und':>6s} {'eff S/E':>11s} {'cost x':>8s}")
    for circuit, electronics in circuits.items():
        rows = evaluate.estimator_table(scene, electronics, rng=np.random.default_rng(seed + 1), repeats=3)
        out[circuit] = rows
        for r in rows:
            s, e = r["sun"], r["earth"]
            if r["method"] == "bound":
                print(f"{circuit:9s} {'bound (CRLB)':14s} {s['median']:26.4f} {'':6s} {e['median']:20.4f}")
                continue
            print(f"{circuit:9s} {r['method']:14s} {s['median']:8.3f}/{s['p95']:7.3f}/{s['max']:8.2f} "
                  f"{s['undetermined']:6.1%} {e['median']:9.3f}/{e['p95']:9.3f} {e['undetermined']:6.1%} "
                  f"{r['sun_efficiency']:5.1f}/{r['earth_efficiency']:5.1f} {r['cost_x_forward']:8.0f}")
    json.dump({"n": n, "rows": out}, sys.stdout, indent=1, default=float)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 2000)
