"""Maximum likelihood (estimate(method="ml")): exact on noise-free readings, at the bound on noisy ones,
NaN where the readings say nothing or cannot be explained."""
import numpy as np
import pytest

import pilsencube as pc
from pilsencube import electronics, evaluate
from pilsencube.attitude.common import tps_without_contrast
from pilsencube.attitude.ml import ml_estimate
from pilsencube.electronics import electronics_for
from pilsencube.sensors import NOMINAL


@pytest.fixture(scope="module")
def noisy():
    rng = np.random.default_rng(17)
    n = 300
    base = evaluate.uniform_scenes(n, rng)
    scene = pc.Scene(sun=base.sun, nadir=base.nadir, albedo=rng.uniform(0.21, 0.39, n),
                     earth_temperature_K=rng.uniform(268.0, 308.0, n))
    electronics = electronics_for(pc.simulate(scene))
    readings = pc.simulate(scene, noise=electronics, rng=rng)
    e = pc.estimate(readings, method="ml", albedo=None, earth_temperature_K=None, electronics=electronics)
    return scene, electronics, e


def test_noise_free_round_trip(rng):
    scene = pc.Scene(sun=evaluate.fibonacci_sphere(60), nadir=evaluate.uniform_scenes(60, rng).nadir)
    e = pc.estimate(pc.simulate(scene), method="ml")
    lit = ~scene.eclipsed
    assert np.nanmedian(evaluate.angular_error_deg(e.sun_vector, scene.sun)[lit]) < 0.01
    assert np.nanmedian(evaluate.angular_error_deg(e.earth_vector, scene.nadir)) < 0.01
    assert np.all(np.isnan(e.sun_az[~lit]))


def test_noisy_readings_reach_the_bound_and_fit_the_nuisances(noisy):
    scene, electronics, e = noisy
    lit = ~scene.eclipsed
    sun_err = evaluate.angular_error_deg(e.sun_vector, scene.sun)[lit]
    earth_err = evaluate.angular_error_deg(e.earth_vector, scene.nadir)
    bound = evaluate.crlb(scene, electronics=electronics)
    assert np.nanmedian(sun_err) < 1.5 * np.nanmedian(bound.sun_deg[lit])
    assert np.nanmedian(earth_err) < 1.5 * np.nanmedian(bound.earth_deg)
    assert np.mean(np.isnan(sun_err)) < 0.05 and np.mean(np.isnan(earth_err)) < 0.10
    # The reported 1-sigma bounds the error without being vacuous (for Gaussian errors 86 % of 2-D errors
    # fall within 2 sigma; quantisation taken as Gaussian noise makes sigma a little conservative).
    ratio = (evaluate.angular_error_deg(e.earth_vector, scene.nadir)
             / e.earth_sigma_deg)[np.isfinite(e.earth_sigma_deg)]
    assert np.mean(ratio < 2) > 0.85 and np.median(ratio) > 0.3
    fitted = np.isfinite(e.albedo) & ~scene.eclipsed
    assert np.median(np.abs(e.albedo[fitted] - scene.albedo[fitted])) < 0.01
    assert np.nanmedian(np.abs(e.earth_temperature_K - scene.earth_temperature_K)) < 1.0


def test_nan_on_readings_that_say_nothing():
    zeros = pc.Readings(epd_A=np.zeros((3, 6)), bpw_A=np.zeros((3, 6)), tps_C=np.zeros((3, 6)))
    e = pc.estimate(zeros, method="ml")
    assert np.all(np.isnan(e.sun_az)) and np.all(np.isnan(e.earth_az)) and np.all(np.isnan(e.earth_sigma_deg))


def test_nan_on_readings_no_scene_explains(rng):
    scene = evaluate.uniform_scenes(40, rng)
    r = pc.simulate(scene)
    # A face that reads the Sun at normal incidence and its opposite face too: impossible together.
    bad = pc.Readings(epd_A=r.epd_A, bpw_A=np.concatenate([np.full((40, 1), 2e-3), r.bpw_A[:, 1:2],
                                                           np.full((40, 1), 2e-3), r.bpw_A[:, 3:]], axis=-1),
                      tps_C=r.tps_C)
    e = pc.estimate(bad, method="ml")
    assert np.mean(~e.consistent) > 0.9
    assert np.all(np.isnan(e.sun_az[~e.consistent])) and np.all(np.isnan(e.earth_az[~e.consistent]))


def test_unknowns_only_for_ml():
    r = pc.Readings(epd_A=np.zeros(6), bpw_A=np.zeros(6), tps_C=np.zeros(6))
    with pytest.raises(ValueError, match="method='ml'"):
        pc.estimate(r, method="vector", albedo=None)


def test_thesis_circuit_reports_the_sun_at_the_bound():
    """Behind the thesis's circuit the six thermopiles read alike (the Earth undetermined), but the
    photodiodes still see the Sun: consistent fits report it near the bound, their sigma covering the truth."""
    rng = np.random.default_rng(2013)
    n = 200
    base = evaluate.uniform_scenes(n, rng)
    scene = pc.Scene(sun=base.sun, nadir=base.nadir, albedo=rng.uniform(0.21, 0.39, n),
                     earth_temperature_K=rng.uniform(268.0, 308.0, n))
    circuit = electronics.THESIS_ELECTRONICS
    readings = pc.simulate(scene, noise=circuit, rng=np.random.default_rng(7))
    blind = tps_without_contrast(readings.tps_C)
    assert np.mean(blind) > 0.9  # the premise: the thermopiles say nothing
    e = pc.estimate(readings, method="ml", albedo=None, earth_temperature_K=None, electronics=circuit)
    lit = ~scene.eclipsed
    reported = np.isfinite(e.sun_az)
    assert np.all(reported <= (e.consistent & lit)) and np.all(np.isnan(e.earth_az[blind]))
    assert np.mean(reported[lit & blind]) > 0.3
    err = evaluate.angular_error_deg(e.sun_vector, scene.sun)[reported]
    bound = evaluate.crlb(scene, electronics=circuit).sun_deg[reported]
    assert np.median(err) < 1.2 * np.nanmedian(bound)
    ratio = err / e.sun_sigma_deg[reported]
    assert 0.5 < np.median(ratio) < 1.2 and np.mean(ratio <= 3) > 0.9


def test_chi2_test_counts_only_channels_that_carry_noise():
    # Behind the thesis circuit thermopiles below 0 V and EPDs below one LSB sit at code 0, and a dark
    # photodiode converts its fixed offset: no noise, no degree of freedom. The truth's chi-square then
    # follows the test's distribution (its mean within 20 % of nu, 99 % below the limit); counting all 18
    # readings (and code 0 predicted as 0 V) its mean behind the thesis circuit was ~26, not 18.
    from scipy.stats import chi2
    from pilsencube import likelihood
    from pilsencube.attitude.ml import CONSISTENCY_QUANTILE, _chi2_limit
    rng = np.random.default_rng(3)
    scenes = evaluate.uniform_scenes(300, rng)
    for model, circuit in (("physical", electronics.THESIS_ELECTRONICS), ("thesis", electronics.THESIS_ELECTRONICS),
                           ("physical", electronics_for(pc.simulate(scenes))),
                           ("thesis", electronics_for(pc.simulate(scenes, model="thesis")))):
        read = circuit.read(pc.simulate(scenes, model=model), rng)
        residual = likelihood.measured(likelihood.stacked(read), circuit) - likelihood.predicted_measured(
            scenes, model, circuit)
        truth = np.sum((residual / likelihood.measured_sigma(read, circuit)) ** 2, axis=-1)
        observed = likelihood.measured(likelihood.stacked(read), circuit)
        nu = sum(np.sum(w, axis=-1) for w in circuit.dof_weights(*np.split(observed, 3, axis=-1)))
        assert np.all((nu >= 0) & (nu <= 18))
        limit = _chi2_limit(observed, circuit, 0)
        np.testing.assert_allclose(limit, chi2.ppf(CONSISTENCY_QUANTILE, np.maximum(nu, 1.0)))
        assert np.mean(truth <= limit) >= 0.99, model
        assert np.mean(truth) / np.mean(nu) == pytest.approx(1.0, abs=0.2), model
    # Without a circuit every reading counts: 18 less the fitted unknowns.
    assert _chi2_limit(np.zeros((2, 18)), None, 6)[0] == pytest.approx(chi2.ppf(CONSISTENCY_QUANTILE, 12))


def test_least_squares_sun_with_blind_thermopiles_only_where_consistent(rng):
    scene = evaluate.uniform_scenes(40, rng)
    r = pc.simulate(scene, noise=electronics.THESIS_ELECTRONICS, rng=rng)
    e = pc.estimate(r, method="least_squares")
    blind = tps_without_contrast(r.tps_C)
    assert blind.any() and np.all(np.isnan(e.earth_az[blind]))
    assert np.all(np.isnan(e.sun_az[blind & ~e.consistent]))


def test_long_fits_behind_the_thesis_circuit_do_not_raise():
    """A degenerate Broyden Jacobian once left the damped system singular in floating point (the damping
    had shrunk to nothing) and np.linalg.solve raised for the whole batch: this scene did it at 30 iterations."""
    readings = pc.Readings(
        epd_A=[2.547862917877907e-07, 2.4839889171511632e-08, 3.6774568779523984e-06, 3.459841706031977e-06,
               2.8627972270167155e-07, 1.5791072401889534e-08],
        bpw_A=[5.216376726017442e-05, 6.097063705734672e-06, 0.00022875279755219349, 0.00022776484741469013,
               7.51164700465777e-05, 4.096968733483087e-06],
        tps_C=[25.029937444001177] * 6)
    e = ml_estimate(readings, albedo=None, earth_temperature_K=None, electronics=electronics.THESIS_ELECTRONICS,
                    iterations=30)
    assert np.isnan(e.earth_az) and np.isfinite(e.per_detector["chi2"])


def test_a_stuck_thermopile_is_named_not_the_one_opposite():
    # A thermopile stuck at full scale pulls the fit's nadir and Earth temperature to itself; the w-test
    # then points at the other thermopiles, most often the one opposite, which explains the rest nearly
    # as well (within the test). The fault search tries the thermopiles whose absence a nadir grid explains
    # best, each from that grid point: the stuck one is named where no healthy cube explains the readings.
    from pilsencube.attitude.ml import _explained
    from pilsencube.sensors import NOMINAL, Tolerances
    rng = np.random.default_rng(31)
    scenes = evaluate.uniform_scenes(40, rng)
    circuit = electronics_for(pc.simulate(scenes))
    tolerances = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)
    cube = NOMINAL.perturbed(tolerances, rng).with_faults({"tps2": "stuck_max"})
    read = pc.simulate(scenes, noise=circuit, rng=rng, sensors=cube)
    told = {"electronics": circuit, "albedo": None, "earth_temperature_K": None, "tolerances": tolerances}
    est = pc.estimate(read, method="ml", **told)
    healthy, limit = _explained(read, scenes, np.zeros(18, dtype=bool), **told)
    # Decidable: no healthy cube near the true scene explains the readings, and none elsewhere either (ML's own
    # fit without the search fails its test; where it passes the fault is masked: benchmarks/real_cube.py).
    masked = pc.estimate(read, method="ml", reject_faults=False, **told).consistent
    seen = (healthy > limit) & ~masked
    assert seen.sum() >= 25 and np.sum(seen & scenes.eclipsed) >= 6
    assert np.mean(est.faulty[seen, 13]) >= 0.95, "the stuck thermopile (TPS 2) is named"
    assert np.mean(est.faulty[seen & scenes.eclipsed, 13]) >= 0.8, "in eclipse too"
    assert np.mean(est.faulty[seen, 15]) <= 0.05, "the one opposite (TPS 4) is not"
    # Where another thermopile left out explains the readings as well, the estimate says so, and its widened
    # 1-sigma covers the Earth.
    flagged = est.fault_ambiguous
    assert flagged.shape == (40,) and flagged[seen].any()
    ratio = (evaluate.angular_error_deg(est.earth_vector, scenes.nadir) / est.earth_sigma_deg)[flagged]
    assert np.all(ratio[np.isfinite(ratio)] <= 3)


def test_a_channel_the_assumed_hardware_marks_faulty_is_left_out():
    """Told that BPW 1 is stuck at full scale, ML fits the other 17 channels: it finds the Sun where, told
    a healthy cube, every sunlit fit fails its chi-square test."""
    scenes = evaluate.uniform_scenes(40, np.random.default_rng(3))
    circuit = electronics_for(pc.simulate(evaluate.uniform_scenes(2000, np.random.default_rng(0))))
    cube = NOMINAL.with_faults({"bpw1": "stuck_max"})
    readings = pc.simulate(scenes, noise=circuit, rng=np.random.default_rng(4), sensors=cube)
    lit = ~scenes.eclipsed
    told = {}
    for name, sensors in (("healthy", None), ("faulty", cube)):
        fit = pc.estimate(readings, method="ml", electronics=circuit, albedo=None, earth_temperature_K=None,
                          sensors=sensors)
        told[name] = evaluate.angular_error_deg(fit.sun_vector, scenes.sun)[lit]
    assert np.mean(np.isnan(told["healthy"])) > 0.9
    assert np.mean(np.isfinite(told["faulty"])) > 0.9
    assert np.nanmedian(told["faulty"]) < 0.05


def test_equally_good_explanations_are_flagged_and_widen_sigma():
    """Another channel left out whose fit passes the test within EQUALLY_GOOD of the kept one: the scene is
    flagged and each 1-sigma covers that fit's direction (the Sun's not where the photodiodes are dark);
    a fit that fails the test, the same channel from another start, or a kept fit that fails do not count."""
    from pilsencube.attitude.ml import EQUALLY_GOOD, _flag_equally_good
    sun = np.tile([1.0, 0.0, 0.0], (4, 1))
    nadir = np.tile([0.0, 0.0, -1.0], (4, 1))
    fit = {"sun": sun, "nadir": nadir, "cost": np.array([10.0, 10.0, 50.0, 10.0]), "limit": np.full(4, 20.0),
           "sun_sigma": np.full(4, 0.5), "earth_sigma": np.full(4, 1.0)}
    removed = np.zeros((5, 18), dtype=bool)
    removed[:, 13] = True  # every scene's kept fit leaves out TPS 2; scene 4 was never searched
    bad = np.arange(4)
    tilt = np.radians(10.0)
    turned = np.array([np.cos(tilt), np.sin(tilt), 0.0])
    opposite = np.eye(18, dtype=bool)[[15] * 4]
    tried = [(bad, opposite, np.array([turned, turned, turned, sun[0]]), np.array([-turned[[1, 2, 0]]] * 4),
              np.array([10.0 + 0.9 * EQUALLY_GOOD, 25.0, 15.0, 10.0 + 1.1 * EQUALLY_GOOD]), np.full(4, 20.0)),
             (bad, np.eye(18, dtype=bool)[[13] * 4], np.array([turned] * 4), nadir, np.full(4, 9.0), np.full(4, 20.0))]
    ambiguous = np.zeros(5, dtype=bool)
    dark = np.array([False, False, False, False, False])
    _flag_equally_good(bad, tried, fit, removed, ambiguous, dark)
    assert ambiguous.tolist() == [True, False, False, False, False]
    assert fit["sun_sigma"][0] == pytest.approx(np.hypot(0.5, 10.0))
    far = np.degrees(np.arccos(np.dot(-turned[[1, 2, 0]], nadir[0])))
    assert fit["earth_sigma"][0] == pytest.approx(np.hypot(1.0, far))
    assert fit["sun_sigma"][1:].tolist() == [0.5] * 3 and fit["earth_sigma"][1:].tolist() == [1.0] * 3
    # Where the photodiodes are dark the Sun is not reported: only the Earth's 1-sigma widens.
    fit.update(sun_sigma=np.full(4, 0.5), earth_sigma=np.full(4, 1.0))
    _flag_equally_good(bad, tried, fit, removed, ambiguous, np.array([True, False, False, False, False]))
    assert fit["sun_sigma"][0] == 0.5 and fit["earth_sigma"][0] == pytest.approx(np.hypot(1.0, far))


def test_eclipsed_earth_is_determined_and_its_sigma_covers():
    """Behind the Earth's disk the Sun lights no ground in view and moves the readings only through the cap
    quadrature's azimuths (up to several thermopile noise rms): that bounded spread is in the dark scenes'
    weights, twice, and the held Sun's linearised columns are left out. Once they grew nadir's 1-sigma past
    UNDETERMINED_DEG (an undetermined Earth); without the spread the errors overran their 1-sigma."""
    from pilsencube import likelihood
    from pilsencube.attitude.ml import _shadow_spread
    from pilsencube.earth import angular_radius_rad
    rng = np.random.default_rng(41)
    n = 80
    nadir = evaluate.uniform_scenes(n, rng).nadir
    basis = likelihood.tangent_basis(nadir)
    angle = angular_radius_rad(600.0) * np.sqrt(rng.uniform(0.0, 0.8, n))[:, None]
    turn = rng.uniform(0.0, 2 * np.pi, n)[:, None]
    sun = np.cos(angle) * nadir + np.sin(angle) * (np.cos(turn) * basis[:, 0] + np.sin(turn) * basis[:, 1])
    scenes = pc.Scene(sun=sun, nadir=nadir, earth_temperature_K=rng.uniform(268.0, 308.0, n))
    assert np.all(scenes.eclipsed)
    circuit = electronics_for(pc.simulate(evaluate.uniform_scenes(500, np.random.default_rng(1))))
    spread = _shadow_spread(scenes, "physical", circuit, None)  # (n, 18, K)
    rms = np.sqrt(np.sum(spread**2, axis=-1)) / likelihood.measured_sigma(pc.simulate(scenes), circuit)
    assert np.all(rms[:, :12] < 1e-9) and np.percentile(rms[:, 12:], 90) > 0.5, "thermopiles only, not negligible"
    read = pc.simulate(scenes, noise=circuit, rng=rng)
    e = pc.estimate(read, method="ml", electronics=circuit, albedo=None, earth_temperature_K=None)
    ratio = evaluate.angular_error_deg(e.earth_vector, scenes.nadir) / e.earth_sigma_deg
    assert np.all(np.isfinite(ratio)), "every eclipsed Earth determined"
    assert 0.45 <= np.mean(ratio <= 1) <= 0.8 and np.mean(ratio <= 3) >= 0.95


def test_mirrored_explanations_widen_sigma_on_thesis_model_readings(monkeypatch):
    """The thesis's tables see the Earth (and the Sun) nearly alike on either side of a face plane: a fit
    that starts on the wrong side stays there, many sigma off. Fits from the mirrored starts (the cube's
    symmetries near each direction) that explain the readings as well widen the 1-sigma to cover them."""
    from pilsencube.attitude import ml
    rng = np.random.default_rng(1)
    scenes = evaluate.uniform_scenes(300, rng)
    circuit = electronics_for(pc.simulate(scenes, model="thesis"))
    read = pc.simulate(scenes, model="thesis", noise=circuit, rng=rng)
    told = {"method": "ml", "model": "thesis", "albedo": None, "earth_temperature_K": None, "electronics": circuit}
    lit = ~scenes.eclipsed

    def within_3_sigma(e):
        sun = (evaluate.angular_error_deg(e.sun_vector, scenes.sun) / e.sun_sigma_deg)[lit]
        earth = evaluate.angular_error_deg(e.earth_vector, scenes.nadir) / e.earth_sigma_deg
        return [np.mean(r[np.isfinite(r)] <= 3) for r in (sun, earth)]

    searched = pc.estimate(read, **told)
    monkeypatch.setattr(ml, "_mirror_ambiguity", lambda *args, **kwargs: None)
    unsearched = pc.estimate(read, **told)
    assert within_3_sigma(unsearched)[1] < 0.95, "the premise: confident Earths far off"
    assert min(within_3_sigma(searched)) >= 0.98
    assert np.array_equal(np.isnan(searched.earth_az), np.isnan(unsearched.earth_az)), "none made undetermined"


def test_thesis_circuit_nadir_from_a_grid_finds_most_suns(monkeypatch):
    """Behind the thesis circuit the thermopiles show no Earth, the start's nadir is a guess and half the fits
    ended in another basin (from the true scene every one passes). Nadir from a grid scored by the
    photodiodes at the fitted Sun, the albedo solved at each point, then fitted again: most Suns found."""
    from pilsencube.attitude import ml
    rng = np.random.default_rng(2013)
    n = 100
    base = evaluate.uniform_scenes(n, rng)
    scene = pc.Scene(sun=base.sun, nadir=base.nadir, albedo=rng.uniform(0.21, 0.39, n),
                     earth_temperature_K=rng.uniform(268.0, 308.0, n))
    circuit = electronics.THESIS_ELECTRONICS
    read = circuit.read(pc.simulate(scene), np.random.default_rng(7))
    lit = ~scene.eclipsed
    told = {"method": "ml", "albedo": None, "earth_temperature_K": None, "electronics": circuit}
    found = pc.estimate(read, **told)
    monkeypatch.setattr(ml, "NADIR_ROUNDS", 0)
    before = pc.estimate(read, **told)
    assert np.mean(np.isfinite(before.sun_az[lit])) < 0.6, "the premise: half the fits fail"
    assert np.mean(np.isfinite(found.sun_az[lit])) > 0.7
    reported = np.isfinite(found.sun_az) & lit
    err = evaluate.angular_error_deg(found.sun_vector, scene.sun)[reported]
    assert np.mean(err <= 3 * found.sun_sigma_deg[reported]) > 0.9
