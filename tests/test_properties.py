"""Property tests (hypothesis): invariants that hold for every input, not only for the ones we thought of."""
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pilsencube as pc
from pilsencube import lut, noise, orbit
from pilsencube import quantize as q
from pilsencube.attitude.thesis import azel_from_codes
from pilsencube.geometry import as_unit_vectors, cube_rotations, face_permutation
from pilsencube.scene import face_sweep

FAST = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
finite = st.floats(allow_nan=False, allow_infinity=False)
vectors = arrays(float, 3, elements=finite).filter(lambda v: np.any(v != 0))
directions = arrays(float, 3, elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 1e-3)
codes = st.lists(st.one_of(st.integers(0, 19), st.just(31)), min_size=6, max_size=6)


@FAST
@given(vectors)
def test_unit_vectors_are_unit_for_every_finite_non_zero_input(v):
    u = as_unit_vectors(v)
    assert np.linalg.norm(u) == pytest.approx(1.0, abs=1e-15)
    big = np.argmax(np.abs(v))
    assert np.sign(u[big]) == np.sign(v[big])


@FAST
@given(vectors)
def test_vector_azel_vector_round_trip(v):
    az, el = pc.vector_to_azel(v)
    assert 0 <= az < 360 and -90 <= el <= 90
    np.testing.assert_allclose(pc.azel_to_vector(az, el), as_unit_vectors(v), atol=1e-12)


@FAST
@given(st.floats(-1e6, 1e6), st.floats(-89.999, 89.999))
def test_azel_vector_azel_round_trip(az, el):
    az2, el2 = pc.vector_to_azel(pc.azel_to_vector(az, el))
    assert el2 == pytest.approx(el, abs=1e-9)
    assert abs((az2 - az + 180.0) % 360.0 - 180.0) < 1e-7


@settings(max_examples=60, deadline=None)
@given(directions, directions, st.integers(0, 23), st.sampled_from(["thesis", "physical"]))
def test_cube_rotations_permute_the_readings(sun, nadir, k, model):
    # Sun (anti)parallel to nadir: the cap quadrature's azimuth origin is arbitrary there (see
    # pilsencube.earth.cap_quadrature), and the readings agree only to the quadrature's accuracy.
    assume(abs(np.dot(sun, nadir)) < (1 - 1e-9) * np.linalg.norm(sun) * np.linalg.norm(nadir))
    rot = cube_rotations()[k]
    base = pc.simulate(pc.Scene(sun=sun, nadir=nadir), model=model)
    turned = pc.simulate(pc.Scene(sun=sun @ rot.T, nadir=nadir @ rot.T), model=model)
    perm = face_permutation(rot)
    for field in ("epd_A", "bpw_A"):
        np.testing.assert_allclose(getattr(turned, field)[perm], getattr(base, field), rtol=1e-5, atol=1e-15)
    np.testing.assert_allclose(turned.tps_C[perm], base.tps_C, atol=1e-3)


@FAST
@given(codes)
def test_pack_unpack_round_trip(c):
    k = np.array(c)
    assert np.array_equal(q.unpack(q.pack(k)), k)
    assert 0 <= int(q.pack(k)) < 1 << 30


@FAST
@given(codes, st.sampled_from(lut.RULES))
def test_decode_of_a_valid_vector_is_the_rules(c, rule):
    az, el = lut.lookup_cdeg(q.pack(np.array(c)), rule)
    if np.sum(np.array(c) < q.CODE_UNLIT) > 3:  # no single source lights more: undetermined
        assert az == lut.UNDEFINED and el == lut.UNDEFINED
    elif rule == "thesis":
        ref_az, ref_el = azel_from_codes(np.array(c))
        assert az == lut.to_cdeg(ref_az) and el == lut.to_cdeg(ref_el)
    assert az == lut.UNDEFINED or 0 <= az < 36000


@FAST
@given(st.integers(0, (1 << 32) - 1))
def test_an_invalid_word_never_decodes(word):
    k = (word >> (5 * np.arange(5, -1, -1))) & 31
    az, el = lut.lookup_cdeg(np.int64(word))
    if word >= 1 << 30 or np.any((k >= 20) & (k <= 30)):
        assert az == lut.UNDEFINED and el == lut.UNDEFINED


# Every public function: finite values of the documented shape, or ValueError/TypeError naming the argument.
anything = st.one_of(finite, st.just(np.nan), st.just(np.inf), st.text(max_size=3),
                     arrays(float, st.sampled_from([(3,), (2, 3), (6,), (4,), (0, 3)]), elements=st.floats(-1e3, 1e3)))

PUBLIC = {
    "azel_to_vector": (lambda a, b: pc.azel_to_vector(a, b), ("az_deg", "el_deg"), 3),
    "vector_to_azel": (lambda a, b: pc.vector_to_azel(a), ("v",), None),
    "incidence_angles_deg": (lambda a, b: pc.incidence_angles_deg(a), ("v",), 6),
    "Scene": (lambda a, b: pc.Scene(sun=a, nadir=[0.0, 0.0, -1.0], altitude_km=b).sun, ("sun", "altitude_km"), 3),
    "face_sweep": (lambda a, b: face_sweep(a, "sun", altitude_km=b).epd_A, ("angle_deg", "altitude_km"), 6),
    "noise_budget": (lambda a, b: noise.noise_budget("BPW", a)["total"], ("current_A",), None),
    "Readings": (lambda a, b: pc.Readings(epd_A=a, bpw_A=np.zeros(6), tps_C=np.zeros(6)).epd_A, ("epd_A",), 6),
}
PUBLIC.update({
    "time_range": (lambda a, b: orbit.seconds_since(orbit.time_range(np.datetime64("2026-01-01"), a, b)[:3],
                                                    np.datetime64("2026-01-01")), ("duration_s", "step_s"), None),
    "CircularOrbit": (lambda a, b: orbit.CircularOrbit(a, b, 0.0, np.datetime64("2026-01-01")).state(
        np.datetime64("2026-01-01T01:00")), ("altitude_km", "inclination_deg"), 3),
    "eclipse_fraction": (lambda a, b: orbit.eclipse_fraction(a, b), ("altitude_km", "beta_deg"), None),
})


@pytest.mark.parametrize("name", sorted(PUBLIC))
@settings(max_examples=300, deadline=None)
@given(a=anything, b=anything)
def test_public_functions_return_finite_values_or_name_the_argument(name, a, b):
    call, arguments, last = PUBLIC[name]
    try:
        out = call(a, b)
    except (ValueError, TypeError) as exc:
        assert any(arg in str(exc) for arg in arguments), f"{name}: {exc!r} names none of {arguments}"
        return
    for value in out if isinstance(out, tuple) else (out,):
        value = np.asarray(value)
        assert np.all(np.isfinite(value)), name
        if last is not None:
            assert value.shape[-1:] == (last,), name


# ------------------------------------------------------------------ the orbit API (issue 22)
from scipy.spatial.transform import Rotation  # noqa: E402


ORBIT = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
FIRST_S, LAST_S = (int(t.astype("datetime64[s]").astype(np.int64)) for t in (orbit.FIRST_TIME, orbit.LAST_TIME))
seconds_anywhere = st.integers(-2**40, 2**40)



@ORBIT
@given(seconds_anywhere)
def test_times_inside_the_range_round_trip_and_outside_are_refused(s):
    t = np.datetime64(s, "s")
    if FIRST_S <= s <= LAST_S:
        assert orbit.as_times(t) == t.astype("datetime64[ns]")
        assert orbit.seconds_since(t, orbit.FIRST_TIME) == pytest.approx(s - FIRST_S, abs=1e-5)  # no wrap
    else:
        with pytest.raises(ValueError, match="t must be within"):
            orbit.as_times(t)


@ORBIT
@given(st.integers(FIRST_S, LAST_S - 10**6), st.floats(0.0, 1e5), st.floats(0.5, 1e4))
def test_time_range_is_increasing_and_as_long_as_the_duration(start_s, duration, step):
    t = orbit.time_range(np.datetime64(start_s, "s"), duration, step)
    assert t.size == len(np.arange(0.0, duration, step))
    assert t.size == 0 or t[0] == np.datetime64(start_s, "s")
    assert np.all(np.diff(t) > np.timedelta64(0, "ns"))


def _tle(inclination, raan, eccentricity, perigee, anomaly, revs):
    line1 = "1 99999U 26001A   26172.50000000  .00000300  00000-0  25000-4 0  999"
    line2 = (f"2 99999 {inclination:8.4f} {raan:8.4f} {round(eccentricity * 1e7):07d} {perigee:8.4f} {anomaly:8.4f} "
             f"{revs:11.8f}    1")
    return tuple(line[:68] + str(orbit.tle_checksum(line)) for line in (line1, line2))


elements = st.tuples(st.floats(0.0, 180.0), st.floats(0.0, 359.9999), st.floats(0.0, 0.05), st.floats(0.0, 359.9999),
                     st.floats(0.0, 359.9999), st.floats(12.0, 16.0))


@ORBIT
@given(elements, st.floats(-3.0, 3.0))
def test_any_well_formed_tle_propagates_within_its_perigee_and_apogee(fields, days):
    a = (orbit.EARTH_GM_M3_S2 / (fields[5] * 2 * np.pi / 86400) ** 2) ** (1 / 3)
    e = round(fields[2] * 1e7) / 1e7
    # The claim holds for orbits that last: a perigee in the atmosphere (16 rev/day at e = 0.03 dips to 83 km)
    # is dragged and decays within days, beyond the few km of J2's short-period terms.
    assume(a * (1 - e) - orbit.EARTH_RADIUS_M > 250e3)
    o = orbit.from_tle(*_tle(*fields))
    r, v = o.state(o.epoch + np.timedelta64(int(days * 86400), "s"))
    assert a * (1 - e) - 30e3 < np.linalg.norm(r) < a * (1 + e) + 30e3  # J2 and drag move it by a few km
    assert np.all(np.isfinite(v))


@ORBIT
@given(elements, st.data())
def test_any_changed_digit_of_a_tle_is_caught(fields, data):
    lines = list(_tle(*fields))
    which = data.draw(st.integers(0, 1))
    positions = [k for k, c in enumerate(lines[which][:68]) if c.isdigit() and k > 0]  # not the line number
    k = data.draw(st.sampled_from(positions))
    new = data.draw(st.sampled_from([d for d in "0123456789" if d != lines[which][k]]))
    lines[which] = lines[which][:k] + new + lines[which][k + 1:]
    with pytest.raises(ValueError, match=f"line{which + 1} fails its checksum"):
        orbit.from_tle(*lines)


@ORBIT
@given(st.floats(160.0, 1e5), st.floats(0.0, 180.0), st.floats(-720.0, 720.0), st.floats(-720.0, 720.0),
       st.floats(-1e6, 1e6))
def test_circular_orbits_are_circles_at_the_kepler_speed(altitude, inclination, raan, u0, seconds):
    o = orbit.CircularOrbit(altitude, inclination, raan, np.datetime64("2026-01-01"), u0)
    r, v = o.state(np.datetime64("2026-01-01") + np.timedelta64(int(seconds * 1e3), "ms"))
    radius = orbit.EARTH_RADIUS_M + 1e3 * altitude
    assert np.linalg.norm(r) == pytest.approx(radius, rel=1e-12)
    assert np.linalg.norm(v) == pytest.approx(np.sqrt(orbit.EARTH_GM_M3_S2 / radius), rel=1e-12)
    assert abs(np.dot(r, v)) <= 1e-9 * radius * np.linalg.norm(v)
    assert abs(np.dot(r, o.normal)) <= 1e-9 * radius


@ORBIT
@given(st.floats(-1e3, 1e3) | st.just(np.nan), st.floats(-1e3, 1e3) | st.just(np.inf))
def test_circular_orbit_elements_out_of_range_are_refused_by_name(inclination, raan):
    try:
        orbit.CircularOrbit(600.0, inclination, raan, np.datetime64("2026-01-01"))
    except ValueError as exc:
        assert "inclination_deg" in str(exc) or "raan_deg" in str(exc)
        assert not (0 <= inclination <= 180 and np.isfinite(raan))
    else:
        assert 0 <= inclination <= 180 and np.isfinite(raan)


rotations = st.integers(0, 2**32 - 1).map(lambda seed: Rotation.random(random_state=seed))
lengths = st.sampled_from([1e-300, 1e-200, 1e-20, 1.0, 3.7, 1e20, 1e200, 1e300])


@ORBIT
@given(rotations, directions, directions, lengths, lengths, st.floats(1e-3, 1e3), st.floats(1e-3, 1e3))
def test_full_attitude_and_triad_recover_any_rotation_from_exact_directions(truth, sun, nadir, k_sun, k_nadir,
                                                                            sun_sigma, nadir_sigma):
    assume(np.linalg.norm(np.cross(sun / np.linalg.norm(sun), nadir / np.linalg.norm(nadir))) > 1e-3)
    sun_body, nadir_body = truth.inv().apply(sun) * k_sun, truth.inv().apply(nadir) * k_nadir
    for found in (orbit.full_attitude(sun_body, nadir_body, sun, nadir),
                  orbit.full_attitude(sun_body, nadir_body, sun, nadir, sun_sigma, nadir_sigma),
                  orbit.triad(sun_body, nadir_body, sun, nadir),
                  orbit.triad(sun_body, nadir_body, sun, nadir, "nadir")):
        assert np.linalg.norm(orbit.attitude_error_deg(found, truth)) < 1e-6


@ORBIT
@given(rotations, rotations)
def test_attitude_error_is_the_angle_between_the_rotations(a, b):
    error = orbit.attitude_error_deg(a, b)
    assert np.linalg.norm(error) == pytest.approx(np.degrees((b.inv() * a).magnitude()), abs=1e-6)
    assert np.linalg.norm(orbit.attitude_error_deg(a, a)) < 1e-6


@ORBIT
@given(rotations, st.floats(0.0, 6000.0))
def test_a_cube_held_among_the_stars_sees_the_reference_vectors_turned(rotation, offset_s):
    o = orbit.CircularOrbit(600.0, 97.0, 30.0, np.datetime64("2026-06-21"))
    t = orbit.time_range(np.datetime64("2026-06-21") + np.timedelta64(int(offset_s), "s"), 300.0, 100.0)
    scenes = orbit.body_scenes(o, orbit.inertial_pointing(rotation, t), t)
    sun_ref, nadir_ref = orbit.reference_vectors(o, t)
    np.testing.assert_allclose(rotation.apply(scenes.sun), sun_ref, atol=1e-12)
    np.testing.assert_allclose(rotation.apply(scenes.nadir), nadir_ref, atol=1e-12)


# ------------------------------------------------------------------------------- the bound
BOUND = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
CIRCUIT = pc.electronics.electronics_for(pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0])))


@BOUND
@given(directions, directions, st.floats(300.0, 1500.0), st.floats(0.05, 0.6), st.floats(200.0, 320.0))
def test_knowing_the_earth_never_widens_the_bound(sun, nadir, altitude, albedo, temperature):
    scene = pc.Scene(sun=sun, nadir=nadir, altitude_km=altitude, albedo=albedo, earth_temperature_K=temperature)
    unknown = pc.evaluate.crlb(scene, electronics=CIRCUIT)
    known = pc.evaluate.crlb(scene, electronics=CIRCUIT, albedo=albedo, earth_temperature_K=temperature)
    for body in ("sun_deg", "earth_deg"):
        a, b = getattr(known, body), getattr(unknown, body)
        assert np.isnan(b) or a <= b * (1 + 1e-6) + 1e-12, body
        assert np.isnan(a) or a >= 0
    if scene.eclipsed:
        assert np.isnan(known.sun_deg) and np.isnan(unknown.sun_deg)


@BOUND
@given(directions, directions, st.integers(0, 23))
def test_the_bound_is_the_same_for_every_symmetry_of_the_cube(sun, nadir, k):
    assume(abs(np.dot(sun, nadir)) < (1 - 1e-6) * np.linalg.norm(sun) * np.linalg.norm(nadir))
    rot = cube_rotations()[k]
    base = pc.evaluate.crlb(pc.Scene(sun=sun, nadir=nadir), electronics=CIRCUIT, albedo=0.3, earth_temperature_K=288.0)
    turned = pc.evaluate.crlb(pc.Scene(sun=sun @ rot.T, nadir=nadir @ rot.T), electronics=CIRCUIT, albedo=0.3,
                              earth_temperature_K=288.0)
    for body in ("sun_deg", "earth_deg"):
        a, b = getattr(base, body), getattr(turned, body)
        assert (np.isnan(a) and np.isnan(b)) or a == pytest.approx(b, rel=0.05), body
