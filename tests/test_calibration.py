"""In-flight calibration (pilsencube.calibration): a tumbling cube's orbit calibrates its own sensors."""
import numpy as np
import pytest

import pilsencube as pc
from pilsencube import calibration, evaluate
from pilsencube.electronics import electronics_for
from pilsencube.sensors import NOMINAL, Tolerances

TOLERANCES = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)


@pytest.fixture(scope="module")
def calibrated():
    scenes = calibration.tumbling_orbit(step_s=10.0)  # 580 samples: a coarse orbit keeps the test short
    rng = np.random.default_rng(5)
    cube = NOMINAL.perturbed(TOLERANCES, rng)
    electronics = electronics_for(pc.simulate(evaluate.uniform_scenes(2000, np.random.default_rng(1))))
    readings = pc.simulate(scenes, noise=electronics, rng=rng, sensors=cube)
    cal = calibration.calibrate(readings, electronics=electronics, tolerances=TOLERANCES,
                                altitude_km=scenes.altitude_km, iterations=6)
    return scenes, cube, electronics, readings, cal


def test_calibration_recovers_gains_offsets_and_normals(calibrated):
    scenes, cube, electronics, readings, cal = calibrated
    # The gains: 2 % errors found to better than 0.05 %.
    assert np.max(np.abs(cal.sensors.scale[:12] - cube.scale[:12])) < 5e-4
    assert np.max(np.abs(cal.sensors.offset[12:] - cube.offset[12:])) < 0.5e-6  # of 12.6 uV
    # The normals, in the frame the calibration defines (the true normals' mean rotation taken out).
    truth = calibration.rotated(cube, -calibration.common_rotation(cube))
    error = np.degrees(np.arccos(np.clip(np.sum(cal.sensors.normals * truth.normals, axis=-1), -1, 1)))
    assert np.max(error[:12]) < 0.05
    # The raw normals are off by the common rotation, which is what no calibration can see.
    raw = np.degrees(np.arccos(np.clip(np.sum(cal.sensors.normals * cube.normals, axis=-1), -1, 1)))
    assert np.median(raw) > 5 * np.median(error)
    assert np.all(np.isfinite(cal.sigma["scale"][:12])) and np.all(np.isnan(cal.sigma["scale"][12:]))
    assert cal.history[-1] < 0.01 * cal.history[0] and np.mean(cal.used) > 0.95
    assert len(cal.parameters) == len(cal.estimate) == cal.covariance.shape[0] == 12 + 6 + 36


def test_the_common_rotation_is_pinned_at_zero(calibrated):
    _, cube, _, _, cal = calibrated
    assert np.degrees(np.linalg.norm(calibration.common_rotation(cal.sensors))) < 1e-3
    assert np.degrees(np.linalg.norm(calibration.common_rotation(cube))) > 0.1
    # Turning every normal and every scene by one rotation leaves the readings as they were: unobservable.
    from scipy.spatial.transform import Rotation
    turn = Rotation.from_rotvec(np.radians([0.5, -0.3, 0.2]))
    scene = pc.Scene(sun=[0.3, 0.5, 0.81], nadir=[-0.6, 0.2, -0.77])
    moved = pc.Scene(sun=turn.apply(scene.sun), nadir=turn.apply(scene.nadir))
    a = pc.simulate(scene, sensors=cube)
    b = pc.simulate(moved, sensors=calibration.rotated(cube, turn.as_rotvec()))
    assert np.allclose(a.bpw_A, b.bpw_A, rtol=1e-3, atol=1e-9) and np.allclose(a.tps_C, b.tps_C, atol=0.05)


def test_the_calibrations_own_uncertainties_are_tolerances(calibrated):
    _, cube, _, _, cal = calibrated
    left = cal.tolerances
    assert left.gain.shape == (12,) and left.tps_offset_V.shape == (6,) and left.channel_alignment_deg.shape == (18,)
    assert np.array_equal(left.gain, cal.sigma["scale"][:12])
    assert np.array_equal(left.tps_offset_V, cal.sigma["offset"][12:])
    assert np.allclose(left.channel_alignment_deg * np.sqrt(2.0), cal.sigma["normal_deg"])
    # Not estimated (the prior said no error): the prior's 0; every normal was found on its own.
    assert np.all(left.tps_gain == 0.0) and np.all(left.dark_A == 0.0) and left.alignment_deg == 0.0
    assert np.max(left.gain) < 0.01 * TOLERANCES.gain and np.max(left.channel_alignment_deg) < 0.02
    # A prior the calibration does not estimate (the response exponents) is kept as it was.
    from dataclasses import replace
    assert replace(cal, prior_tolerances=replace(TOLERANCES, exponent=0.01)).tolerances.exponent == 0.01
    # The reported 1 sigma is the size of the errors (normals in the calibrated frame, exactly).
    truth = calibration.rotated(cube, calibration.common_rotation(cal.sensors, cube, exact=True))
    normal = np.degrees(np.arccos(np.clip(np.sum(cal.sensors.normals * truth.normals, axis=-1), -1, 1)))
    z = np.r_[(cal.sensors.scale - cube.scale)[:12] / left.gain,
              (cal.sensors.offset - cube.offset)[12:] / left.tps_offset_V,
              normal / (np.sqrt(2.0) * left.channel_alignment_deg)]
    assert 0.5 < np.sqrt(np.mean(z**2)) < 1.5 and np.max(np.abs(z)) < 4.0


def test_after_calibration_the_estimate_reaches_the_true_hardwares_bound(calibrated):
    scenes, cube, electronics, _, cal = calibrated
    rng = np.random.default_rng(9)
    test = evaluate.uniform_scenes(300, rng)
    readings = pc.simulate(test, noise=electronics, rng=rng, sensors=cube)
    # Told the calibrated hardware and its own uncertainties (without the fault search, which a false alarm
    # in one scene of 300 would make the test's slowest part).
    after = pc.estimate(readings, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None,
                        sensors=cal.sensors, tolerances=cal.tolerances, reject_faults=False)
    true_bound = evaluate.crlb(test, electronics=electronics, sensors=cube)
    uncalibrated = evaluate.crlb(test, electronics=electronics, tolerances=TOLERANCES)
    # Compared in the calibrated frame: the truth turned by the sensors' common rotation.
    from scipy.spatial.transform import Rotation
    frame = Rotation.from_rotvec(calibration.common_rotation(cal.sensors, cube, exact=True))
    lit = ~test.eclipsed
    sun = evaluate.angular_error_deg(after.sun_vector, frame.apply(test.sun))[lit]
    earth = evaluate.angular_error_deg(after.earth_vector, frame.apply(test.nadir))
    assert np.nanmedian(sun) < 0.1 * np.nanmedian(uncalibrated.sun_deg[lit])  # the best uncalibrated ML could do
    assert np.nanmedian(sun) < 2.0 * np.nanmedian(true_bound.sun_deg[lit]) and np.nanpercentile(sun, 95) < 0.05
    assert np.nanmedian(earth) < 2.0 * np.nanmedian(true_bound.earth_deg)
    assert np.mean(np.isfinite(sun)) > 0.98 and np.mean(np.isfinite(earth)) > 0.98
    # Its reported 1 sigma covers the truth, for the Sun and for the Earth. After this short calibration (580
    # samples) the Sun's P(err <= 1 sigma) is 0.50-0.61 over five cubes (0.59 here; told the sensors only,
    # 0.48-0.55): the per-channel tolerances leave out the calibration's correlations. After a whole orbit at
    # 1 s (benchmarks/real_cube.py, section 4) it is 0.57.
    for err, sigma, least in ((sun, after.sun_sigma_deg[lit], 0.45), (earth, after.earth_sigma_deg, 0.55)):
        ok = np.isfinite(err)
        assert least <= np.mean(err[ok] <= sigma[ok]) <= 0.75
        assert np.mean(err[ok] <= 3 * sigma[ok]) >= 0.98
    # In the structure's frame every direction is off by the common rotation no reading sees.
    raw = evaluate.angular_error_deg(after.sun_vector, test.sun)[lit]
    assert np.nanmedian(raw) > 0.3 * np.degrees(np.linalg.norm(calibration.common_rotation(cube)))


def test_calibrate_refuses_bad_input():
    with pytest.raises(ValueError, match="Readings"):
        calibration.calibrate(np.zeros((100, 18)))
    few = pc.simulate(pc.Scene(sun=[1, 0, 0], nadir=[0, 0, -1]).reshape(1))
    with pytest.raises(ValueError, match="many samples"):
        calibration.calibrate(few)
    with pytest.raises(ValueError, match="Tolerances"):
        calibration.calibrate(pc.simulate(evaluate.uniform_scenes(20, np.random.default_rng(0))), tolerances=0.02)


def test_tumbling_orbit_is_one_orbit_seen_from_a_turning_cube():
    coarse = calibration.tumbling_orbit(step_s=60.0)
    finer = calibration.tumbling_orbit(step_s=30.0)
    assert coarse.shape == (97,) and finer.shape == (194,)  # the 96.7-min period at 600 km
    assert np.allclose(coarse.altitude_km, 600.0) and np.allclose(finer.sun[::2], coarse.sun)
    # About a third of it in the Earth's shadow; every face sees the Sun within 60 deg of its normal while lit.
    assert 0.2 < np.mean(coarse.eclipsed) < 0.4
    lit = coarse.sun[~coarse.eclipsed]
    assert np.all(lit.max(axis=0) > 0.5) and np.all(lit.min(axis=0) < -0.5)
    higher = calibration.tumbling_orbit(altitude_km=800.0, step_s=60.0)
    assert np.allclose(higher.altitude_km, 800.0) and higher.shape[0] > coarse.shape[0]
    with pytest.raises(ValueError):
        calibration.tumbling_orbit(step_s=0.0)
