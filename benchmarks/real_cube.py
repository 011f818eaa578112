"""The real cube (issue 20's targets): built cubes, the hybrid bound, in-flight calibration and faults.

Built cubes are drawn with photodiode gains 2 % rms, face normals 1 deg rms (each tangent axis), thermopile
offsets 12.6 uV rms (0.5 K for an object at 25 deg C), nothing else; the proposed circuit
(electronics_for), 600 km, uniform Sun (Fibonacci sphere) and nadir (uniform), albedo 0.30 and 288 K true,
unknown to "ml" (fitted); the other estimators are told the nominal values. Every estimator is told the
nominal hardware; "ml + tolerances" is told the tolerances too.

1. Uncalibrated: N scenes, a new cube every CUBE_SCENES scenes; each estimator's Sun and Earth error
   (median, p95, undetermined), ML's coverage (P(err <= 1 sigma), P(err <= 3 sigma)), against the median
   hybrid bound (evaluate.crlb with the tolerances).
2. Calibrated: one orbit of a tumbling cube (orbit.body_scenes, 600 km, 97.8 deg, 1-s steps: ~5 800
   samples) calibrates one built cube (calibration.calibrate, timed); its parameters against the truth
   (normals in the calibrated frame: the true normals' common rotation, which no calibration can see,
   taken out); then N test scenes estimated before (tolerances) and after (the calibrated SensorSet),
   against the median bound of the true hardware (evaluate.crlb(sensors=the cube)). Errors in the
   calibrated frame (the truth turned by the common rotation) and, for the record, in the mechanical one.
3. Faults: each kind on BPW 1 and on TPS 2 of a built cube, NF scenes: detected (Estimate.faulty names the
   channel) where the fault moves the reading by more than 10 sigma (sigma: the reading's rms under the
   consider covariance, noise and hardware); the scenes sorted into masked, equally good (the package's
   Estimate.fault_ambiguous, or the oracle's criterion) and decidable; the Sun error there against the
   hybrid bound of the remaining channels (evaluate.crlb(without=...)).
4. Calibrated and told its own uncertainties: another built cube calibrated on one orbit as in 2, then ML told
   cal.sensors and cal.tolerances (the calibration's 1 sigma per channel) on N fresh readings of that cube: the
   Sun and Earth errors in the calibrated frame (the truth turned by the exact common rotation,
   calibration.common_rotation(exact=True)) against the true hardware's bound, the coverage of the reported
   1 sigma, and the errors in the structure's frame, which the common rotation (unseen) dominates.

Run: .venv/bin/python benchmarks/real_cube.py [N] [NF] [STEP_S]   (defaults 1000, 300, 1.0; prints tables, then
JSON). Targets are reported, not asserted.
"""
import json
import sys
import time

import numpy as np
from scipy.spatial.transform import Rotation

import pilsencube as pc
from pilsencube import calibration, evaluate, likelihood
from pilsencube.electronics import electronics_for
from pilsencube.evaluate import built_readings
from pilsencube.sensors import FAULT_KINDS, NOMINAL, Tolerances, hardware_covariance

TOLERANCES = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)
CUBE_SCENES = 5
FIT = {"albedo": None, "earth_temperature_K": None}


def errors(est, scenes, frame=None):
    sun, nadir = (scenes.sun, scenes.nadir) if frame is None else (frame.apply(scenes.sun), frame.apply(scenes.nadir))
    return evaluate.angular_error_deg(est.sun_vector, sun), evaluate.angular_error_deg(est.earth_vector, nadir)


def stats(err, rows, sigma=None):
    err = err[rows]
    ok = np.isfinite(err)
    out = {"median": float(np.median(err[ok])) if ok.any() else np.nan,
           "p95": float(np.percentile(err[ok], 95)) if ok.any() else np.nan,
           "undetermined": float(np.mean(~ok))}
    if sigma is not None:
        sig = sigma[rows][ok]
        out["within_1sigma"] = float(np.mean(err[ok] <= sig))
        out["within_3sigma"] = float(np.mean(err[ok] <= 3 * sig))
    return out


def line(name, s, e):
    cov = (f"  cover {s['within_1sigma']:.2f}/{s['within_3sigma']:.3f} {e['within_1sigma']:.2f}/"
           f"{e['within_3sigma']:.3f}" if "within_1sigma" in s else "")
    print(f"{name:28s} {s['median']:8.3f} {s['p95']:8.3f} {s['undetermined']:6.1%}   {e['median']:8.3f} "
          f"{e['p95']:8.3f} {e['undetermined']:6.1%}{cov}")


def uncalibrated(n, electronics, seed):
    rng = np.random.default_rng(seed)
    scenes = evaluate.uniform_scenes(n, rng)
    lit, every = ~scenes.eclipsed, np.ones(n, dtype=bool)
    readings, _ = built_readings(scenes, TOLERANCES, rng, electronics=electronics, cube_scenes=CUBE_SCENES)
    designed = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(seed + 1))
    bound = evaluate.crlb(scenes, electronics=electronics)
    hybrid = evaluate.crlb(scenes, electronics=electronics, tolerances=TOLERANCES)
    rows = {}
    print(f"\n1. Uncalibrated, {n} scenes, a new built cube every {CUBE_SCENES}")
    print(f"{'':28s} {'Sun med':>8s} {'p95':>8s} {'undet':>6s}   {'Earth med':>8s} {'p95':>8s} {'undet':>6s}")
    runs = [("ml, as designed", designed, {"electronics": electronics, **FIT}, "ml"),
            ("ml, built, told nominal", readings, {"electronics": electronics, **FIT}, "ml"),
            ("ml + tolerances, built", readings, {"electronics": electronics, **FIT, "tolerances": TOLERANCES}, "ml"),
            ("vector, built", readings, {}, "vector"), ("onboard, built", readings, {}, "onboard"),
            ("thesis, built", readings, {}, "thesis")]
    for name, read, kwargs, method in runs:
        begin = time.perf_counter()
        est = pc.estimate(read, method=method, **kwargs)
        seconds = time.perf_counter() - begin
        sun_err, earth_err = errors(est, scenes)
        s = stats(sun_err, lit, est.sun_sigma_deg)
        e = stats(earth_err, every, est.earth_sigma_deg)
        rows[name] = {"sun": s, "earth": e, "seconds": seconds}
        line(name, s, e)
    for name, b in (("bound, as designed", bound), ("hybrid bound", hybrid)):
        rows[name] = {"sun_median": float(np.nanmedian(b.sun_deg[lit])),
                      "earth_median": float(np.nanmedian(b.earth_deg))}
        print(f"{name:28s} {rows[name]['sun_median']:8.3f} {'':8s} {'':6s}   {rows[name]['earth_median']:8.3f}")
    ml, vector = rows["ml + tolerances, built"], rows["vector, built"]
    h = rows["hybrid bound"]
    targets = {
        "sun median <= 1.2 x hybrid": ml["sun"]["median"] / h["sun_median"],
        "sun median < vector's": ml["sun"]["median"] / vector["sun"]["median"],
        "sun p95 <= 3 x hybrid": ml["sun"]["p95"] / h["sun_median"],
        "earth median <= 1.2 x hybrid": ml["earth"]["median"] / h["earth_median"],
        "earth median < vector's": ml["earth"]["median"] / vector["earth"]["median"],
        "earth p95 <= 3 x hybrid": ml["earth"]["p95"] / h["earth_median"],
    }
    print("ratios:", ", ".join(f"{k}: {v:.2f}" for k, v in targets.items()))
    return {"rows": rows, "ratios": targets}


def calibrated(n, electronics, seed, step_s):
    rng = np.random.default_rng(seed)
    cube = NOMINAL.perturbed(TOLERANCES, rng)
    samples = calibration.tumbling_orbit(step_s=step_s)
    readings = pc.simulate(samples, noise=electronics, rng=rng, sensors=cube)
    begin = time.perf_counter()
    cal = calibration.calibrate(readings, electronics=electronics, tolerances=TOLERANCES,
                                altitude_km=samples.altitude_km)
    seconds = time.perf_counter() - begin
    turn = calibration.common_rotation(cube)
    truth = calibration.rotated(cube, -turn)
    gain_err = np.abs(cal.sensors.scale - cube.scale)[:12]
    normal_err = np.degrees(np.arccos(np.clip(np.sum(cal.sensors.normals * truth.normals, axis=-1), -1, 1)))
    offset_err = np.abs(cal.sensors.offset - cube.offset)[12:]
    print(f"\n2. Calibration on one orbit of a tumbling cube: {samples.shape[0]} samples "
          f"({np.mean(samples.eclipsed):.0%} in eclipse), {seconds:.1f} s, {cal.iterations} iterations, "
          f"{np.mean(cal.used):.1%} of the samples used")
    print(f"   gains: max error {100 * gain_err.max():.4f} % (rms {100 * np.sqrt(np.mean(gain_err**2)):.4f} %, "
          f"reported 1 sigma median {100 * np.nanmedian(cal.sigma['scale'][:12]):.4f} %)")
    print(f"   photodiode normals (calibrated frame): max error {normal_err[:12].max():.4f} deg (reported 1 sigma "
          f"median {np.nanmedian(cal.sigma['normal_deg'][:12]):.4f}); thermopile normals max "
          f"{normal_err[12:].max():.4f} deg")
    print(f"   TPS offsets: max error {1e6 * offset_err.max():.3f} uV of 12.6 uV rms; the common rotation (unseen) "
          f"{np.degrees(np.linalg.norm(turn)):.3f} deg")
    test = evaluate.uniform_scenes(n, np.random.default_rng(seed + 2))
    lit = ~test.eclipsed
    read = pc.simulate(test, noise=electronics, rng=np.random.default_rng(seed + 3), sensors=cube)
    frame = Rotation.from_rotvec(-turn)
    before = pc.estimate(read, method="ml", electronics=electronics, **FIT, tolerances=TOLERANCES)
    after = pc.estimate(read, method="ml", electronics=electronics, **FIT, sensors=cal.sensors)
    after_tol = pc.estimate(read, method="ml", electronics=electronics, **FIT, sensors=cal.sensors,
                            tolerances=Tolerances.only(gain=2e-4, alignment_deg=0.01, tps_offset_V=0.1e-6))
    vector = pc.estimate(read, method="vector")
    true_bound = evaluate.crlb(test, electronics=electronics, sensors=cube)
    out = {"samples": int(samples.shape[0]), "seconds": seconds, "iterations": cal.iterations,
           "gain_max_error": float(gain_err.max()), "normal_max_error_deg": float(normal_err[:12].max()),
           "tps_normal_max_error_deg": float(normal_err[12:].max()), "tps_offset_max_error_V": float(offset_err.max()),
           "common_rotation_deg": float(np.degrees(np.linalg.norm(turn))),
           "true_bound_sun_median": float(np.nanmedian(true_bound.sun_deg[lit])),
           "true_bound_earth_median": float(np.nanmedian(true_bound.earth_deg))}
    print(f"{'':28s} {'Sun med':>8s} {'p95':>8s} {'undet':>6s}   {'Earth med':>8s} {'p95':>8s} {'undet':>6s}")
    for name, est, f in (("before (tolerances)", before, frame), ("after", after, frame),
                         ("after + its own sigmas", after_tol, frame), ("vector (nominal)", vector, frame),
                         ("after, mechanical frame", after, None)):
        sun_err, earth_err = errors(est, test, f)
        s = stats(sun_err, lit, est.sun_sigma_deg)
        e = stats(earth_err, np.ones(n, dtype=bool), est.earth_sigma_deg)
        out[name] = {"sun": s, "earth": e}
        line(name, s, e)
    print(f"{'bound of the true hardware':28s} {out['true_bound_sun_median']:8.4f} {'':8s} {'':6s}   "
          f"{out['true_bound_earth_median']:8.4f}")
    out["ratios"] = {"sun median <= 2 x true bound": out["after"]["sun"]["median"] / out["true_bound_sun_median"],
                     "sun p95 (deg, <= 0.05)": out["after"]["sun"]["p95"],
                     "gains max error (%, <= 0.2)": 100 * out["gain_max_error"],
                     "normals max error (deg, <= 0.05)": out["normal_max_error_deg"],
                     "seconds (< 60)": seconds}
    print("ratios:", ", ".join(f"{k}: {v:.3g}" for k, v in out["ratios"].items()))
    return out


def faults(nf, electronics, seed):
    """Section 3. Where the fault moves its reading by > 10 sigma, three kinds of scene:

    - masked: a healthy cube explains the readings (ML's fit without rejection, or the fit from the true
      scene with every channel, passes the chi-square test): no test can see the fault there;
    - equally good: ML does not name the faulty channel, and the readings cannot say which channel is:
      the package flags it (Estimate.fault_ambiguous: another channel left out explains them within a
      likelihood ratio of 100, ml.EQUALLY_GOOD), or, by the oracle, ML names one other channel, its fit
      passes the test and explains the readings about as well as the true scene with the faulty channel
      left out (chi-square within EQUALLY_GOOD). 'oracle only' counts the scenes the oracle calls equally
      good and the flag does not (the search never tried the faulty channel there);
    - decidable: the others. The target (found in >= 99 %) is over these; 'found' over all is reported too.
    """
    from pilsencube.attitude import ml  # the oracle fits (ml._explained)

    rng = np.random.default_rng(seed)
    scenes = evaluate.uniform_scenes(nf, rng)
    lit = ~scenes.eclipsed
    cube = NOMINAL.perturbed(TOLERANCES, rng)
    clean = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(seed + 1), sensors=cube)
    clean_measured = likelihood.measured(likelihood.stacked(clean), electronics)
    sigma = likelihood.measured_sigma(clean, electronics)
    derivatives = likelihood.hardware_derivatives(scenes, "physical", electronics, None, TOLERANCES)
    spread = np.sqrt(sigma**2 + np.diagonal(hardware_covariance(derivatives, TOLERANCES, NOMINAL), axis1=-2, axis2=-1))
    out = {}
    print(f"\n3. Faults, {nf} scenes of one built cube (where the fault moves the reading > 10 sigma: masked, "
          f"equally good, decidable)")
    print(f"{'channel / kind':22s} {'moved':>6s} {'masked':>7s} {'equal':>6s} {'oracle':>6s} {'found':>6s} "
          f"{'decid.':>7s} {'others':>7s} {'Sun med':>8s} {'bound':>7s} {'ratio':>6s} {'undet':>6s} {'s':>5s}")
    for channel in ("bpw1", "tps2"):
        c = NOMINAL.channel_index(channel)
        remaining = evaluate.crlb(scenes, electronics=electronics, tolerances=TOLERANCES, without=[c])
        alone = np.eye(18, dtype=bool)[c]
        for kind in FAULT_KINDS:
            read = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(seed + 1),
                               sensors=cube.with_faults({channel: kind}))
            moved = np.abs(likelihood.measured(likelihood.stacked(read), electronics)[:, c] - clean_measured[:, c])
            big = moved > 10 * spread[:, c]
            begin = time.perf_counter()
            est = pc.estimate(read, method="ml", electronics=electronics, **FIT, tolerances=TOLERANCES)
            seconds = time.perf_counter() - begin
            plain = pc.estimate(read, method="ml", electronics=electronics, **FIT, tolerances=TOLERANCES,
                                reject_faults=False)
            oracle = {"electronics": electronics, "tolerances": TOLERANCES, **FIT}
            healthy, healthy_limit = ml._explained(read, scenes, np.zeros(18, dtype=bool), **oracle)
            without, _ = ml._explained(read, scenes, alone, **oracle)
            masked = plain.consistent | (healthy <= healthy_limit)
            found = est.faulty[:, c]
            named = np.sum(est.faulty, axis=-1)
            flagged = ~found & est.fault_ambiguous & ~masked
            oracle_only = (~found & (named == 1) & est.consistent & ~flagged & ~masked
                           & (est.per_detector["chi2"] <= without + ml.EQUALLY_GOOD))
            equal = flagged | oracle_only
            decidable = big & ~masked & ~equal
            others = named - found
            sun_err, _ = errors(est, scenes)
            rows = big & lit
            s = stats(sun_err, rows)
            bound = float(np.nanmedian(remaining.sun_deg[rows])) if rows.any() else np.nan
            key = f"{channel} {kind}"
            share = (lambda x, where: float(np.mean(x[where])) if where.any() else np.nan)  # noqa: E731
            out[key] = {"moved_10sigma": float(np.mean(big)), "masked": share(masked, big),
                        "equally_good": share(equal, big), "equally_good_oracle_only": share(oracle_only, big),
                        "flagged": share(est.fault_ambiguous, big), "detected": share(found, big),
                        "detected_decidable": share(found, decidable), "decidable": int(decidable.sum()),
                        "detected_sunlit": share(found, rows), "other_channels_left_out": share(others > 0, big),
                        "sun": s, "remaining_bound_sun_median": bound, "ratio": s["median"] / bound,
                        "seconds": seconds}
            r = out[key]
            print(f"{key:22s} {r['moved_10sigma']:6.0%} {r['masked']:7.1%} {r['equally_good']:6.1%} "
                  f"{r['equally_good_oracle_only']:6.1%} "
                  f"{r['detected']:6.1%} {r['detected_decidable']:7.1%} {r['other_channels_left_out']:7.1%} "
                  f"{s['median']:8.3f} {bound:7.3f} {r['ratio']:6.2f} {s['undetermined']:6.1%} {seconds:5.1f}")
    return out


def told_its_own(n, electronics, seed, step_s):
    rng = np.random.default_rng(seed)
    cube = NOMINAL.perturbed(TOLERANCES, rng)
    samples = calibration.tumbling_orbit(step_s=step_s)
    readings = pc.simulate(samples, noise=electronics, rng=rng, sensors=cube)
    cal = calibration.calibrate(readings, electronics=electronics, tolerances=TOLERANCES,
                                altitude_km=samples.altitude_km)
    own = cal.tolerances
    turn = calibration.common_rotation(cal.sensors, cube, exact=True)  # the structure's frame -> the calibrated
    truth = calibration.rotated(cube, turn)
    z = np.r_[(cal.sensors.scale - cube.scale)[:12] / own.gain,
              (cal.sensors.offset - cube.offset)[12:] / own.tps_offset_V,
              np.degrees(np.arccos(np.clip(np.sum(cal.sensors.normals * truth.normals, axis=-1), -1, 1)))
              / (np.sqrt(2.0) * own.channel_alignment_deg)]
    test = evaluate.uniform_scenes(n, np.random.default_rng(seed + 2))
    lit, every = ~test.eclipsed, np.ones(n, dtype=bool)
    read = pc.simulate(test, noise=electronics, rng=np.random.default_rng(seed + 3), sensors=cube)
    true_bound = evaluate.crlb(test, electronics=electronics, sensors=cube)
    own_bound = evaluate.crlb(test, electronics=electronics, sensors=cal.sensors, tolerances=own)
    begin = time.perf_counter()
    est = pc.estimate(read, method="ml", electronics=electronics, **FIT, sensors=cal.sensors, tolerances=own)
    seconds = time.perf_counter() - begin
    plain = pc.estimate(read, method="ml", electronics=electronics, **FIT, sensors=cal.sensors)
    out = {"samples": int(samples.shape[0]), "common_rotation_deg": float(np.degrees(np.linalg.norm(turn))),
           "z_rms": float(np.sqrt(np.mean(z**2))), "z_max": float(np.max(np.abs(z))),
           "gain_sigma_median": float(np.median(own.gain)),
           "normal_sigma_median_deg": float(np.median(np.sqrt(2.0) * own.channel_alignment_deg[:12])),
           "true_bound_sun_median": float(np.nanmedian(true_bound.sun_deg[lit])),
           "true_bound_earth_median": float(np.nanmedian(true_bound.earth_deg)),
           "own_hybrid_sun_median": float(np.nanmedian(own_bound.sun_deg[lit])),
           "own_hybrid_earth_median": float(np.nanmedian(own_bound.earth_deg)), "seconds": seconds,
           "faulty_scenes": float(np.mean(est.faulty.any(axis=-1)))}
    print(f"\n4. Calibrated ({samples.shape[0]} samples) and told its own uncertainties (cal.tolerances), {n} scenes")
    print(f"   the calibration's errors over its 1 sigma: rms {out['z_rms']:.2f}, max {out['z_max']:.2f} (gains, TPS "
          f"offsets, normals); median 1 sigma: gain {100 * out['gain_sigma_median']:.4f} %, photodiode normal "
          f"{out['normal_sigma_median_deg']:.4f} deg; common rotation (unseen) {out['common_rotation_deg']:.3f} deg")
    print(f"   true hardware's bound: Sun {out['true_bound_sun_median']:.4f}, Earth "
          f"{out['true_bound_earth_median']:.4f} deg; hybrid bound of cal.sensors + cal.tolerances: Sun "
          f"{out['own_hybrid_sun_median']:.4f}, Earth "
          f"{out['own_hybrid_earth_median']:.4f} deg; {seconds:.1f} s, {out['faulty_scenes']:.1%} scenes with a "
          f"channel left out")
    print(f"{'':28s} {'Sun med':>8s} {'p95':>8s} {'undet':>6s}   {'Earth med':>8s} {'p95':>8s} {'undet':>6s}")
    frame = Rotation.from_rotvec(turn)
    for name, e, f in (("told its own sigmas", est, frame), ("told the sensors only", plain, frame),
                       ("its own, structure frame", est, None)):
        sun_err, earth_err = errors(e, test, f)
        s, ea = stats(sun_err, lit, e.sun_sigma_deg), stats(earth_err, every, e.earth_sigma_deg)
        s["ratio_to_true_bound"] = s["median"] / out["true_bound_sun_median"]
        ea["ratio_to_true_bound"] = ea["median"] / out["true_bound_earth_median"]
        out[name] = {"sun": s, "earth": ea}
        line(name, s, ea)
    return out


def main(n=1000, nf=300, step_s=1.0, seed=20):
    electronics = electronics_for(pc.simulate(evaluate.uniform_scenes(4000, np.random.default_rng(seed))))
    result = {"n": n, "nf": nf, "step_s": step_s}
    result["uncalibrated"] = uncalibrated(n, electronics, seed)
    result["calibrated"] = calibrated(n, electronics, seed + 10, step_s)
    result["faults"] = faults(nf, electronics, seed + 20)
    result["told_its_own"] = told_its_own(n, electronics, seed + 30, step_s)
    json.dump(result, sys.stdout, indent=1, default=float)
    print()


if __name__ == "__main__":
    args = sys.argv[1:]
    main(*[convert(a) for convert, a in zip((int, int, float), args)])
