"""Issue 22: bad and extreme inputs get a clear error naming the argument, or NaN where that is documented.

One test (or a few) per cause of the issue, each with the input the issue reported and one of our own.
"""
import json
import time
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pilsencube as pc
from pilsencube import orbit

EPOCH = np.datetime64("2026-03-20T00:00:00", "ns")


def with_checksum(line):
    return line[:68] + str(orbit.tle_checksum(line))


# A low orbit with a large drag term: SGP4 reports it decayed about three weeks after its epoch.
DECAYING_TLE = (with_checksum("1 99999U 26001A   26172.50000000  .00000300  00000-0  25000-2 0  999"),
                with_checksum("2 99999  97.7877  67.5000 0001000  90.0000 270.0000 15.89338871    1"))


# ------------------------------------------------------------------ 1. dates outside datetime64[ns]
@pytest.mark.parametrize("t", ["3000-01-01", np.datetime64("3000-01-01"), np.datetime64("1600-06-01", "D"),
                               np.array(["2026-01-01", "2300-01-01"])])
def test_times_outside_datetime64_ns_are_refused(t):
    with pytest.raises(ValueError, match="t must be within 1678"):
        orbit.as_times(t)
    with pytest.raises(ValueError, match="t must be within"):
        orbit.altitude_km(orbit.example_orbit(), t)


def test_time_range_over_centuries_is_refused_not_nat():
    with pytest.raises(ValueError, match="ends after 2262"):
        orbit.time_range(np.datetime64("2000-01-01"), 300 * 365.25 * 86400.0, 30 * 86400.0)
    with pytest.raises(ValueError, match="ends after"):
        orbit.time_range(np.datetime64("2261-12-31"), 2 * 86400.0, 3600.0)


# ---------------------------------------------------------------------------------- 2. bad TLEs
@pytest.mark.parametrize("line1, line2, message", [
    (orbit.EXAMPLE_TLE[0], orbit.EXAMPLE_TLE[1].replace("97.7877", "97.7878"), "line2 fails its checksum"),
    (orbit.EXAMPLE_TLE[0].replace("26172.5", "26173.5"), orbit.EXAMPLE_TLE[1], "line1 fails its checksum"),
    (orbit.EXAMPLE_TLE[0], orbit.EXAMPLE_TLE[1][:60], "line2 must be 69 characters"),
    (orbit.EXAMPLE_TLE[0][:40], orbit.EXAMPLE_TLE[1], "line1 must be 69 characters"),
    (orbit.EXAMPLE_TLE[1], orbit.EXAMPLE_TLE[0], "line1 must start with '1 '"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace("97.7877", "97.78x7")),
     r"columns 9-16 \(inclination\)"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace("2 99999", "2 99998")), "different satellites"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace(" 97.7877", "197.7877")), "inclination must be"),
])
def test_malformed_tles_are_refused(line1, line2, message):
    with pytest.raises(ValueError, match=message):
        orbit.from_tle(line1, line2)
    with pytest.raises(ValueError, match=message):
        orbit.TLEOrbit(line1.strip(), line2.strip())


def test_the_example_tle_passes_its_checks():
    orbit.check_tle(*orbit.EXAMPLE_TLE)
    assert all(int(line[68]) == orbit.tle_checksum(line) for line in orbit.EXAMPLE_TLE)


# ---------------------------------------------------------------------------------- 3. decayed orbits
@pytest.mark.parametrize("days", [60, 100, 400])
def test_propagation_past_a_decay_is_refused(days):
    o = orbit.from_tle(*DECAYING_TLE)
    assert orbit.altitude_km(o, o.epoch + np.timedelta64(10, "D")) > 200  # before the decay: fine
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 400 days also warns of the extrapolation
        with pytest.raises(ValueError, match="decayed"):
            orbit.altitude_km(o, o.epoch + np.timedelta64(days, "D"))
        with pytest.raises(ValueError, match="decayed"):  # also when the time before the decay comes first
            orbit.altitude_km(o, np.array([o.epoch, o.epoch + np.timedelta64(days, "D")]))


def test_sgp4_warns_far_from_the_epoch():
    o = orbit.example_orbit()
    with pytest.warns(UserWarning, match="extrapolated 7305 days"):
        o.state(o.epoch + np.timedelta64(7305, "D"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        o.state(orbit.time_range(o.epoch, 365 * 86400.0, 86400.0))  # the book's year: no warning


# ------------------------------------------------------------- 7. TLE cost follows the samples
def test_tle_cost_follows_the_samples_not_the_span():
    o = orbit.example_orbit()
    t = np.array([o.epoch, o.epoch + np.timedelta64(12 * 365, "D")])
    begin = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rotation = o.teme_to_gcrs(t)
        o.state(t)
    assert time.perf_counter() - begin < 2.0
    # Each matrix is skyfield's at that time, as the hourly interpolation is to 1e-12.
    dense = o.teme_to_gcrs(orbit.time_range(o.epoch, 7200.0, 600.0))
    np.testing.assert_allclose(rotation[0], dense[0], atol=1e-12)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", rotation, rotation), np.broadcast_to(np.eye(3), (2, 3, 3)),
                               atol=1e-12)


# ---------------------------------------------------------------- 13. bad steps and sample counts
@pytest.mark.parametrize("duration, step, message", [
    (60.0, 0.0, "step_s > 0"), (60.0, -1.0, "step_s > 0"), (np.nan, 1.0, "duration_s must be one finite"),
    (60.0, np.inf, "step_s must be one finite"), (-5.0, 1.0, "duration_s must be >= 0"),
    ("sixty", 1.0, "duration_s must be"), (1e9, 1e-3, "more than MAX_TIMES"),
])
def test_time_range_refuses_bad_steps(duration, step, message):
    with pytest.raises(ValueError, match=message):
        orbit.time_range(EPOCH, duration, step)


def test_numbers_are_not_times():
    for t in (0, 1.7e18, [1, 2]):
        with pytest.raises(ValueError, match="t must be numpy.datetime64"):
            orbit.as_times(t)
    assert orbit.as_times([]).shape == (0,)
    assert orbit.as_times("2026-01-01") == np.datetime64("2026-01-01", "ns")


# ------------------------------------------------------------------------ 11. empty time arrays
def test_empty_times_give_empty_states():
    empty = orbit.as_times([])
    for o in (orbit.example_orbit(), orbit.CircularOrbit(600.0, 97.0, 0.0, EPOCH)):
        r, v = o.state(empty)
        assert r.shape == v.shape == (0, 3)


def test_empty_times_give_empty_scenes_tracks_and_motions():
    empty, o = orbit.as_times([]), orbit.example_orbit()
    assert orbit.body_scenes(o, orbit.nadir_pointing, empty).shape == (0,)
    assert orbit.body_scenes(o, Rotation.identity(), empty).shape == (0,)
    lat, lon = orbit.ground_track(o, empty)
    assert lat.shape == lon.shape == (0,)
    motion = orbit.rigid_body_motion(empty, [0.1, 0.0, 0.0])
    assert len(motion.rotation) == 0 and motion.omega_rad_s.shape == (0, 3)


# ----------------------------------------------------------------- 8. rigid_body_motion's cost
@pytest.mark.parametrize("omega, duration", [([1.0, 0.0, 0.0], 6 * 3600.0), ([300.0, 0.0, 0.0], 600.0)])
def test_rigid_body_motion_refuses_motions_beyond_its_cost_bound(omega, duration):
    begin = time.perf_counter()
    with pytest.raises(ValueError, match="omega0_rad_s over t could turn the cube"):
        orbit.rigid_body_motion(orbit.time_range(EPOCH, duration, 60.0), omega)
    assert time.perf_counter() - begin < 0.5


def test_rigid_body_motion_bound_counts_the_inertia_ratio():
    # |w| grows up to |w0| I_max / I_min when the body rate moves to the axis of least inertia. 2.5 rad/s
    # for 100 s: 250 rad on the uniform cube, under MAX_ROTATION_RAD (2e4; integrated, so kept short), but
    # up to 100 times that with an inertia ratio of 100, over it.
    t = orbit.time_range(EPOCH, 100.0, 10.0)
    assert 100 * 2.5 * 100.0 > orbit.MAX_ROTATION_RAD >= 2.5 * 100.0
    orbit.rigid_body_motion(t, [2.5, 0.0, 0.0])
    with pytest.raises(ValueError, match="MAX_ROTATION_RAD"):
        orbit.rigid_body_motion(t, [2.5, 0.0, 0.0], inertia_kg_m2=[1e-4, 2e-3, 1e-2])


@pytest.mark.parametrize("name, value", [("rtol", 0.0), ("atol", -1.0), ("rtol", np.nan)])
def test_rigid_body_motion_refuses_bad_tolerances(name, value):
    with pytest.raises(ValueError, match=name):
        orbit.rigid_body_motion(orbit.time_range(EPOCH, 60.0, 10.0), [0.1, 0.0, 0.0], **{name: value})


# -------------------------------------------------------------------- 9. CircularOrbit's elements
@pytest.mark.parametrize("kwargs, message", [
    ({"inclination_deg": 200.0}, "inclination_deg must be within"), ({"inclination_deg": -1.0}, "inclination_deg"),
    ({"inclination_deg": np.nan}, "inclination_deg must be one finite"), ({"raan_deg": np.nan}, "raan_deg"),
    ({"raan_deg": np.inf}, "raan_deg"), ({"latitude_argument_deg": np.nan}, "latitude_argument_deg"),
    ({"altitude_km": "six hundred"}, "altitude_km must be a real number"), ({"altitude_km": np.nan}, "altitude_km"),
    ({"raan_deg": "north"}, "raan_deg must be a real"),
    ({"inclination_deg": [97.0, 98.0]}, "inclination_deg must be one"),
    ({"epoch": 0}, "t must be numpy.datetime64"),
])
def test_circular_orbit_checks_every_element(kwargs, message):
    elements = {"altitude_km": 600.0, "inclination_deg": 97.0, "raan_deg": 10.0, "epoch": EPOCH, **kwargs}
    with pytest.raises(ValueError, match=message):
        orbit.CircularOrbit(**elements)


# ------------------------------------------------------------- 10. degenerate attitude inputs
@pytest.mark.parametrize("sun_sigma, nadir_sigma", [(1e-200, 1.0), (1.0, 1e-200), (1e200, 1.0), (1e-200, 1e200),
                                                    (1e-200, 1e-200), (1e200, 1e200)])
def test_full_attitude_with_extreme_sigmas_is_the_limit_of_small_ones(sun_sigma, nadir_sigma):
    sun_body, nadir_body, sun_ref, nadir_ref = [1, 0, 0], [0.2, 0.1, -1], [1, 0, 0], [0, 0, -1]
    extreme = orbit.full_attitude(sun_body, nadir_body, sun_ref, nadir_ref, sun_sigma, nadir_sigma)
    # The same ratio of sigmas in an ordinary range gives the same rotation.
    ratio = np.clip(np.log10(sun_sigma) - np.log10(nadir_sigma), -30, 30)
    plain = orbit.full_attitude(sun_body, nadir_body, sun_ref, nadir_ref, 10.0**ratio, 1.0)
    assert orbit.attitude_error_deg(extreme, plain) == pytest.approx([0, 0, 0], abs=1e-9)


def test_nan_rotations_are_refused_by_pointing_and_scenes():
    undetermined = orbit.full_attitude([np.nan, 0, 0], [0, 0, -1], [1, 0, 0], [0, 0, -1])
    assert np.all(np.isnan(undetermined.as_quat()))
    o, t = orbit.example_orbit(), orbit.time_range(orbit.example_orbit().epoch, 30.0, 10.0)
    with pytest.raises(ValueError, match="rotation is undetermined"):
        orbit.inertial_pointing(undetermined, t)
    with pytest.raises(ValueError, match="attitude is undetermined"):
        orbit.body_scenes(o, undetermined, t)
    some = orbit.full_attitude(np.array([[1, 0, 0], [np.nan, 0, 0], [0, 1, 0]]), [0, 0, -1], [1, 0, 0], [0, 0, -1])
    with pytest.raises(ValueError, match="at 1 of 3 rotations"):
        orbit.body_scenes(o, some, t)
    with pytest.raises(ValueError, match="rotation must be one scipy Rotation"):
        orbit.inertial_pointing(np.eye(3), t)


def test_covariance_of_a_parallel_row_is_nan_and_the_others_unchanged():
    sun = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, 1.0, 0], [0, 1.0, 0]])
    nadir = np.array([[0, 0, -1.0], [0, 0, -1.0], [0, 0, -1.0], [0, 0, -1.0]])
    sigma = np.array([0.1, 0.1, 0.1, 0.0])
    cov = orbit.attitude_covariance_rad2(sun, nadir, sigma, 1.0)
    assert np.all(np.isnan(cov[[1, 3]])) and np.all(np.isfinite(cov[[0, 2]]))
    np.testing.assert_array_equal(cov[0], orbit.attitude_covariance_rad2(sun[0], nadir[0], 0.1, 1.0))
    with pytest.raises(ValueError, match="sun_sigma_deg must be a real"):
        orbit.attitude_covariance_rad2(sun, nadir, "wide", 1.0)


# ------------------------------------------------------------------ 6. extreme vector lengths
@pytest.mark.parametrize("scale", [1e300, 1e-300, 5e-324 * 4, 1e200, 1e-200])
def test_angle_between_parallel_vectors_of_any_length(scale):
    u = np.array([1.0, 1.0, 0.0]) * scale
    assert pc.geometry.angle_between_deg(u, u) == pytest.approx(0.0, abs=1e-5)
    assert pc.evaluate.angular_error_deg(u, np.array([0.0, 0.0, 1.0]) * scale) == pytest.approx(90.0)


def test_angle_between_keeps_unit_inputs_exact_and_nan_for_zero():
    rng = np.random.default_rng(3)
    u = pc.geometry.as_unit_vectors(rng.normal(size=(50, 3)))
    v = rng.normal(size=(50, 3))
    expected = np.degrees(np.arccos(np.clip(np.sum(u * (v / np.linalg.norm(v, axis=-1, keepdims=True)), -1), -1, 1)))
    np.testing.assert_array_equal(pc.geometry.angle_between_deg(u, v), expected)
    assert np.isnan(pc.geometry.angle_between_deg([1.0, 0, 0], [0.0, 0, 0]))
    with pytest.raises(ValueError, match="v must have shape"):
        pc.geometry.angle_between_deg([1.0, 0, 0], [1.0, 0])


@pytest.mark.parametrize("length", [1e200, 1e-200, 1e300, 1e-310])
@pytest.mark.parametrize("solver", [orbit.full_attitude, orbit.triad])
def test_full_attitude_and_triad_take_any_length(length, solver):
    truth = Rotation.from_euler("xyz", [10, -20, 30], degrees=True)
    sun_ref, nadir_ref = np.array([0.3, 0.9, 0.1]), np.array([0.2, -0.1, -1.0])
    sun_body, nadir_body = truth.inv().apply(sun_ref) * length, truth.inv().apply(nadir_ref) * min(length, 1 / length)
    found = solver(sun_body, nadir_body, sun_ref, nadir_ref)
    assert np.all(np.abs(orbit.attitude_error_deg(found, truth)) < 1e-9)


# -------------------------------------------------------------------- 4. ML fitting a hot Earth
def test_ml_fits_an_earth_at_the_hottest_temperature_a_scene_takes():
    rng = np.random.default_rng(22)
    scene = pc.Scene(sun=rng.normal(size=(12, 3)), nadir=rng.normal(size=(12, 3)),
                     earth_temperature_K=np.linspace(1999.9, 2000.0, 12))
    e = pc.estimate(pc.simulate(scene), method="ml", albedo=None, earth_temperature_K=None)
    fitted = e.earth_temperature_K[np.isfinite(e.earth_temperature_K)]
    assert fitted.size > 6 and np.all(fitted <= 2000.0) and np.median(np.abs(fitted - 2000.0)) < 1.0


def test_ml_jacobian_steps_down_near_2000_K():
    from pilsencube.attitude.ml import _forward_jacobian
    from pilsencube import likelihood

    scene = pc.Scene(sun=[[1.0, 0.2, 0.1]], nadir=[[-0.1, 0.3, -1.0]], earth_temperature_K=[1999.98])
    base = likelihood.predicted_measured(scene, "physical")
    jac = _forward_jacobian(scene, base, "physical", None, [0, 1, 2, 3, 5])
    assert np.all(np.isfinite(jac)) and np.max(np.abs(jac[:, 12:, -1])) > 0


# ----------------------------------------------------- 5. crlb with its default electronics
def test_crlb_of_an_all_eclipsed_batch():
    scene = pc.Scene(sun=[[1.0, 0, 0], [0, 1.0, 0], [0.1, 0.2, -1.0]], nadir=[[1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]])
    assert np.all(scene.eclipsed)
    bound = pc.evaluate.crlb(scene)
    assert np.all(np.isnan(bound.sun_deg)) and np.all(np.isfinite(bound.earth_deg))
    # The dark photodiodes were sized for the Sun at normal incidence: a lit scene's bound is unchanged.
    lit = pc.Scene(sun=[0.3, 0.9, 0.1], nadir=[0, 0, -1.0])
    assert np.isfinite(pc.evaluate.crlb(lit).sun_deg)


@pytest.mark.parametrize("shape", [(0,), (0, 4)])
def test_crlb_of_an_empty_batch_is_empty(shape):
    scene = pc.Scene(sun=np.zeros(shape + (3,)) + 1.0, nadir=np.zeros(shape + (3,)) - 1.0)
    bound = pc.evaluate.crlb(scene)
    assert bound.sun_deg.shape == bound.earth_deg.shape == shape
    assert bound.covariance.shape == shape + (6, 6)


def test_electronics_for_sizes_dark_photodiodes_for_the_sun():
    dark = pc.Readings(epd_A=np.zeros((3, 6)), bpw_A=np.zeros((3, 6)), tps_C=np.full((3, 6), -50.0))
    circuit = pc.electronics.electronics_for(dark)
    sunny = pc.simulate(pc.Scene(sun=[1.0, 0, 0], nadir=[-1.0, 0, 0], albedo=0.0, earth_temperature_K=1.0))
    np.testing.assert_allclose(circuit.epd.load_ohm, pc.electronics.electronics_for(sunny).epd.load_ohm, rtol=1e-12)
    with pytest.raises(ValueError, match="readings is empty"):
        pc.electronics.electronics_for(pc.Readings(np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 6))))


# ------------------------------------------------------------- 12. electronics not type-checked
@pytest.mark.parametrize("electronics", ["thesis", pc.electronics.ADC(), 1.0, {"epd": None}])
def test_electronics_must_be_electronics(electronics):
    scene = pc.Scene(sun=[0.3, 0.9, 0.1], nadir=[0, 0, -1.0])
    with pytest.raises(ValueError, match="electronics must be None or a pilsencube.electronics.Electronics"):
        pc.estimate(pc.simulate(scene), method="ml", electronics=electronics)
    with pytest.raises(ValueError, match="electronics must be None or a pilsencube.electronics.Electronics"):
        pc.evaluate.crlb(scene, electronics=electronics)


# ------------------------------------------------------------------------ 14. huge currents
@pytest.mark.parametrize("current", [1e307, 1e308, 1.5, -2.0])
@pytest.mark.parametrize("field", ["epd_A", "bpw_A"])
def test_impossible_currents_are_refused_by_readings(current, field):
    values = {"epd_A": np.full(6, 1e-6), "bpw_A": np.full(6, 1e-4), "tps_C": np.full(6, -40.0)}
    values[field] = np.full(6, current)
    with pytest.raises(ValueError, match=f"{field} must be within"):
        pc.Readings(**values)


def test_six_equal_huge_currents_get_an_error_not_a_confident_sun():
    huge = pc.Readings  # six equal currents of 1e307 A: before, least squares answered with a Sun
    for method in ("thesis", "onboard", "vector", "least_squares", "ml"):
        with pytest.raises(ValueError, match="epd_A must be within"):
            pc.estimate(huge(epd_A=np.full(6, 1e307), bpw_A=np.full(6, 1e307), tps_C=np.full(6, -40.0)), method=method)


# ------------------------------------------------------------ 15. estimator_table, empty scene
def test_estimator_table_of_an_empty_scene_says_so():
    empty = pc.Scene(sun=np.ones((0, 3)), nadir=-np.ones((0, 3)))
    with pytest.raises(ValueError, match="at least one scene"):
        pc.evaluate.estimator_table(empty, None)
    with pytest.raises(ValueError, match="scene must be a pilsencube.Scene"):
        pc.evaluate.estimator_table([[1.0, 0, 0]], None)


# ------------------------------------------------------------------ 17. reproduce --json
def test_reproduce_json_is_json_with_null_for_nan(capsys):
    from pilsencube import cli

    assert cli.main(["reproduce", "--json"]) == 0
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text
    records = json.loads(text, parse_constant=lambda name: pytest.fail(f"bare {name} in the JSON"))
    assert len(records) > 10


def test_json_safe_replaces_every_non_finite_float():
    from pilsencube.cli import _json_safe

    value = {"a": float("nan"), "b": [1.0, np.float64("inf"), {"c": -np.inf}], "d": "NaN", "e": np.int64(3)}
    assert _json_safe(value) == {"a": None, "b": [1.0, None, {"c": None}], "d": "NaN", "e": 3}
    json.dumps(_json_safe(value), allow_nan=False)


# ------------------------------------------------------------------ weak: lax conversion
@pytest.mark.parametrize("bad, message", [
    (["1e-6"] * 6, "must be a real number"), (np.array(["1e-6"] * 6), "must be a real number"),
    (np.array(["2026-01-01"] * 6, dtype="datetime64[ns]"), "must be a real number"),
    (np.ones(6, dtype="timedelta64[s]"), "must be a real number"),
    (np.ma.masked_array(np.ones(6) * 1e-6, mask=[1, 0, 0, 0, 0, 0]), "is a masked array with masked values"),
    (np.array([1e-6] * 5 + ["x"], dtype=object), "must be a real number"),
])
def test_readings_refuse_strings_datetimes_and_masked_values(bad, message):
    with pytest.raises(ValueError, match="epd_A " + message):
        pc.Readings(epd_A=bad, bpw_A=np.zeros(6), tps_C=np.zeros(6))


def test_plain_numbers_still_convert_exactly():
    from pilsencube.geometry import as_float_array

    for value in ([1, 2, 3], np.arange(3), np.float32([0.1, 0.2]), True, np.ma.masked_array([1.0, 2.0]),
                  np.array([1, 2.5], dtype=object), 2**60):
        np.testing.assert_array_equal(as_float_array(value, "x"), np.asarray(value, dtype=float))
    unit = np.linspace(0, 1, 5)
    assert as_float_array(unit, "x") is unit  # no copy of a float array


def test_error_study_names_its_own_bad_argument():
    scene = pc.Scene(sun=[0.3, 0.9, 0.1], nadir=[0, 0, -1.0])
    with pytest.raises(ValueError, match="error_study: fit takes 'albedo' and 'earth_temperature_K', got 'albedoo'"):
        pc.evaluate.error_study(scene, method="ml", fit=("albedoo",))
    with pytest.raises(ValueError, match="error_study: fit is for method='ml'"):
        pc.evaluate.error_study(scene, method="vector", fit=("albedo",))


def test_module_tables_cannot_be_written():
    from pilsencube import likelihood
    from pilsencube import thesis_data as td
    from pilsencube.geometry import EXPLORER_SLIDERS

    with pytest.raises(ValueError, match="read-only"):
        td.D5_EPD_A[0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        td.C1_CURRENT_A[("EPD", "sun")][0] = 0.0
    with pytest.raises(ValueError, match="read-only"):
        likelihood.STEPS[5] = 0.0
    with pytest.raises(TypeError):
        EXPLORER_SLIDERS["sun_az_deg"] = (0.0, 1.0, 1.0, 0.0)
    with pytest.raises(TypeError):
        td.D5_OUTPUT_DEG["AZsunEPD"] = 0.0
    with pytest.raises(TypeError):
        td.WORKED_EXAMPLES[next(iter(td.WORKED_EXAMPLES))][0]["x"] = 1.0
    for name in dir(td):
        value = getattr(td, name)
        if name.isupper():
            assert not isinstance(value, (dict, list)), name
            assert not isinstance(value, np.ndarray) or not value.flags.writeable, name


# ------------------------------------------------------------------------- weak: the CLI
@pytest.mark.parametrize("word", ["-0x1", "-1", "-3FFFFFFF"])
def test_decode_names_a_negative_word(word, capsys):
    from pilsencube import cli

    assert cli.main(["decode", "0x0CCFFE7F", word]) == 2
    err = capsys.readouterr().err
    assert f"{word!r} is negative" in err and "required" not in err


# (faces 5 and 6 both lit is a word the thesis's algorithm makes, decoded as it does: test_cli.py)
@pytest.mark.parametrize("codes, note", [([0] * 6, "6 faces lit"), ([3, 4, 5, 6, 31, 31], "4 faces lit")])
def test_decode_calls_words_no_source_makes_undetermined(codes, note, capsys):
    from pilsencube import cli
    from pilsencube import quantize as q

    word = f"0x{int(q.pack(np.array(codes))):08X}"
    assert cli.main(["decode", "--json", word]) == 0
    (record,) = json.loads(capsys.readouterr().out)
    assert record["azimuth_deg"] is None and record["elevation_deg"] is None and note in record["note"]
    assert cli.main(["decode", "0x0CCFFE7F"]) == 0
    assert "azimuth 32.5°" in capsys.readouterr().out  # a word one source makes: answered as before


# ---------------------------------------------------------------- weak: shadows and explorer frame
@pytest.mark.parametrize("shadow", orbit.SHADOWS)
def test_sunlit_fraction_inside_the_earth_is_nan_in_both_models(shadow):
    sun = np.array([1.496e11, 0.0, 0.0])
    inside = np.array([[0.0, 0.0, 0.0], [7000.0, 0.0, 0.0], [-6e6, 0.0, 0.0], [7e6, 0.0, 0.0], [-7e6, 0.0, 0.0]])
    lit = orbit.sunlit_fraction(inside, sun, shadow)
    assert np.all(np.isnan(lit[:3]))
    assert lit[3] == 1.0 and lit[4] == 0.0


def test_body_vectors_name_the_bad_angle():
    from pilsencube.geometry import body_vectors

    with pytest.raises(ValueError, match="sun_az_deg must be finite"):
        body_vectors(np.nan, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="sun_el_deg must be within"):
        body_vectors(0.0, 500.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="sun_az_deg must be a real number"):
        body_vectors("abc", 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="roll_deg must be finite"):
        body_vectors(0.0, 0.0, 0.0, 0.0, np.inf)


def test_seconds_since_over_more_than_292_years_does_not_wrap():
    # timedelta64[ns] holds +-292 years: 1678 -> 2261 wrapped to a negative span (found by test_properties).
    first, last = np.datetime64("1678-01-01T00:00:00.5"), np.datetime64("2261-12-31T23:59:59.25")
    exact = (last.astype("datetime64[s]").astype(np.int64) - first.astype("datetime64[s]").astype(np.int64)) - 0.25
    assert orbit.seconds_since(last, first) == pytest.approx(exact, abs=1e-5)
    assert orbit.seconds_since(first, last) == pytest.approx(-exact, abs=1e-5)
    t = orbit.time_range(np.datetime64("2026-01-01"), 600.0, 7.0)
    np.testing.assert_array_equal(orbit.seconds_since(t, t[0]), np.arange(0.0, 600.0, 7.0))


@pytest.mark.parametrize("altitude", [1e9, 2e6, -5.0, 0.0, np.inf])
def test_eclipse_fraction_refuses_altitudes_no_orbit_has(altitude):
    for method in ("analytic", "sampled"):
        with pytest.raises(ValueError, match=r"altitude_km must be within \(0, 1e6\] km"):
            orbit.eclipse_fraction(altitude, 10.0, method=method)
    assert 0 < orbit.eclipse_fraction(1e6, 0.0) < 0.01  # the largest an orbit may have: still answered


@pytest.mark.parametrize("samples", [0, -5, 1, 99, 2.5, "many", True, 1e8])
def test_eclipse_fraction_refuses_sample_counts_that_cannot_sample_an_orbit(samples):
    with pytest.raises(ValueError, match="samples must be"):
        orbit.eclipse_fraction(600.0, 10.0, method="sampled", samples=samples)
