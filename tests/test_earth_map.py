"""pilsencube.earth_map: the climatology against its source, the cloud field's statistics, the lookup, the
mapped cap integral against the uniform Earth, and the checks on a user's map."""
import numpy as np
import pytest

import pilsencube as pc
from pilsencube import earth_map as em
from conftest import random_unit_vectors

LEGENDRE_X = np.linspace(-1.0, 1.0, 2001)


def _random_rotations(n, rng):
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                     np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                     np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)


def test_climatology_albedo_is_the_published_p2_fit():
    # Rose, The Climate Laboratory: a0 = 0.354, a2 = 0.25, so 0.354 - 0.125 at the equator, 0.604 at the poles.
    assert em.ALBEDO_A0 == 0.354 and em.ALBEDO_A2 == 0.25
    np.testing.assert_allclose(em.climatology_albedo([0.0, 90.0, -90.0]), [0.229, 0.604, 0.604], atol=1e-12)
    albedo, _ = em.climatology_map(resolution_deg=0.5).global_mean()
    assert albedo == pytest.approx(0.354, abs=2e-4)  # a0 is the area mean (P2 averages to 0)


def test_climatology_olr_solves_the_energy_balance_model():
    """B T - D d/dx((1 - x^2) dT/dx) = (1 - a) Q - A at every latitude, with the published A, B, D, s2."""
    assert (em.EBM_A_W_M2, em.EBM_B_W_M2_K, em.EBM_D_W_M2_K, em.INSOLATION_S2) == (210.0, 2.0, 0.6, -0.48)
    x = LEGENDRE_X
    lat = np.degrees(np.arcsin(x))
    temperature = (em.climatology_olr_W_m2(lat) - em.EBM_A_W_M2) / em.EBM_B_W_M2_K
    flux = (1 - x**2) * np.gradient(temperature, x)
    transport = em.EBM_D_W_M2_K * np.gradient(flux, x)
    insolation = pc.constants.SOLAR_CONSTANT_W_M2 / 4 * (1 + em.INSOLATION_S2 * 0.5 * (3 * x**2 - 1))
    absorbed = (1 - em.climatology_albedo(lat)) * insolation
    residual = em.EBM_B_W_M2_K * temperature - transport - (absorbed - em.EBM_A_W_M2)
    assert np.max(np.abs(residual[5:-5])) < 1e-3  # W/m^2, finite differences on 2001 points
    # Energy balance: the global mean OLR is the global mean absorbed sunlight (x uniform = area uniform).
    assert np.trapezoid(em.climatology_olr_W_m2(lat), x) / 2 == pytest.approx(np.trapezoid(absorbed, x) / 2, rel=1e-6)
    # The real Earth's range: about 150 W/m^2 at the poles to 260 in the tropics.
    assert 150 < em.climatology_olr_W_m2(90.0) < 180 and 250 < em.climatology_olr_W_m2(0.0) < 270


def test_lookup_is_bilinear_and_periodic_in_longitude():
    lat, lon = em.map_grid(19, 36)
    albedo = (lat[:, None] + 90) / 180 * np.ones(36)  # linear in latitude: bilinear reproduces it
    olr = 100 + 50 * np.cos(np.radians(lon))[None, :] * np.ones((19, 1))
    m = em.EarthMap(albedo=albedo, olr_W_m2=olr)
    points = np.linspace(-90, 90, 37)
    np.testing.assert_allclose(m.lookup(points, 3.0)[0], (points + 90) / 180, atol=1e-12)
    # Halfway between the last column (170 deg) and the first (-180 deg = 180 deg): their mean.
    assert float(m.lookup(0.0, 175.0)[1]) == pytest.approx((olr[9, -1] + olr[9, 0]) / 2)
    assert float(m.lookup(0.0, -185.0)[1]) == pytest.approx(float(m.lookup(0.0, 175.0)[1]))
    assert float(m.lookup(0.0, 360.0)[1]) == pytest.approx(olr[9, 18])


def test_cloud_field_follows_its_seed():
    a, b = em.cloudy_map(seed=7, resolution_deg=5.0), em.cloudy_map(seed=7, resolution_deg=5.0)
    assert np.array_equal(a.albedo, b.albedo) and np.array_equal(a.olr_W_m2, b.olr_W_m2)
    assert not np.array_equal(a.albedo, em.cloudy_map(seed=8, resolution_deg=5.0).albedo)
    g = em.gaussian_field([10.0, -30.0], [20.0, 100.0], 800.0, np.random.default_rng(3))
    assert np.array_equal(g, em.gaussian_field([10.0, -30.0], [20.0, 100.0], 800.0, 3))


def test_cloud_fraction_has_its_mean_and_the_base_map_stays_the_mean():
    # A 3 x 4 grid (90-deg steps), many seeds: the mean over the seeds at each point, not a map's mean
    # over its area (1000-km clouds leave that one scattered by a few hundredths).
    base = em.climatology_map(resolution_deg=90.0)
    maps = [em.cloudy_map(seed, base=base, cloud_fraction=0.6, albedo_contrast=0.2, olr_contrast_W_m2=40.0)
            for seed in range(600)]
    cloud = np.array([m.cloud_fraction for m in maps])
    # Without the sqrt(1 + s^2) in the threshold the mean would be 0.545.
    assert abs(cloud.mean() - 0.6) < 0.025
    assert np.all((0.0 <= cloud) & (cloud <= 1.0)) and cloud.min() < 0.05 and cloud.max() > 0.95
    # Contrasts small enough that nothing clips: the cloudy maps average to the base map.
    albedo = np.array([m.albedo for m in maps])
    np.testing.assert_allclose(albedo - base.albedo, 0.2 * (cloud - 0.6), atol=1e-12)
    assert np.max(np.abs(albedo.mean(axis=0) - base.albedo)) < 0.02
    # Cloud brightens and cools: albedo and OLR move against each other at every point.
    olr = np.array([m.olr_W_m2 for m in maps])
    np.testing.assert_allclose(olr - base.olr_W_m2, -40.0 * (cloud - 0.6), atol=1e-9)
    # The default cloudy climatology spans the real Earth's ranges (the 0.1-0.7 and 150-300 W/m^2).
    default = em.cloudy_map(seed=1, resolution_deg=5.0)
    assert default.albedo.min() < 0.1 and default.albedo.max() > 0.6
    assert default.olr_W_m2.min() < 160 and default.olr_W_m2.max() > 290


def test_gaussian_field_has_unit_variance_and_its_correlation_length():
    rng = np.random.default_rng(11)
    length_km = 500.0
    first = random_unit_vectors(rng, 400)
    # A second point a chord length L (and 3 L) away from each first point.
    across = random_unit_vectors(rng, 400)
    across -= np.sum(across * first, axis=-1, keepdims=True) * first
    across /= np.linalg.norm(across, axis=-1, keepdims=True)

    def at_chord(chord_km):
        angle = 2 * np.arcsin(chord_km / (2 * em._EARTH_RADIUS_KM))
        return np.cos(angle) * first + np.sin(angle) * across

    def latlon(v):
        return np.degrees(np.arcsin(v[:, 2])), np.degrees(np.arctan2(v[:, 1], v[:, 0]))

    near, far = at_chord(length_km), at_chord(3 * length_km)
    points = np.concatenate([first, near, far])
    values = np.array([em.gaussian_field(*latlon(points), length_km, seed) for seed in range(60)])
    g0, g1, g3 = values[:, :400], values[:, 400:800], values[:, 800:]
    assert abs(values.mean()) < 0.05 and values.var() == pytest.approx(1.0, abs=0.05)
    assert np.mean(g0 * g1) == pytest.approx(np.exp(-0.5), abs=0.05)  # exp(-d^2 / (2 L^2)) at d = L
    assert abs(np.mean(g0 * g3)) < 0.05  # exp(-4.5) = 0.011


def _scenes(n, rng, altitude_km=600.0):
    return pc.Scene(sun=random_unit_vectors(rng, n), nadir=random_unit_vectors(rng, n), altitude_km=altitude_km,
                    earth_fixed=_random_rotations(n, rng))


def test_a_uniform_map_reproduces_the_uniform_earth():
    rng = np.random.default_rng(5)
    scene = _scenes(300, rng, altitude_km=rng.uniform(400, 1500, 300))
    plain = pc.simulate(scene, sun_direct=False)
    mapped = pc.simulate(scene, sun_direct=False, earth_map=em.uniform_map())
    for name in ("epd_A", "bpw_A"):
        a, b = getattr(plain, name), getattr(mapped, name)
        assert np.max(np.abs(a - b)) <= 1e-5 * np.max(a), name  # float32 sums in a different order
    assert np.max(np.abs(plain.tps_C - mapped.tps_C)) < 1e-3  # deg C
    other = em.uniform_map(albedo=0.5, earth_temperature_K=250.0)
    hotter = pc.Scene(sun=scene.sun, nadir=scene.nadir, altitude_km=scene.altitude_km, albedo=0.5,
                      earth_temperature_K=250.0, earth_fixed=scene.earth_fixed)
    np.testing.assert_allclose(pc.simulate(hotter).tps_C, pc.simulate(scene, earth_map=other).tps_C, atol=1e-3)


def test_a_built_cube_reads_a_map_with_its_own_hardware():
    # A built cube (gains, tilted normals, dark currents, exponents) over the uniform map reads as over the
    # uniform Earth; over a cloudy map, a cube built all but exactly as designed reads as the designed cube
    # does, and one channel's gain scales that channel's mapped reading alone.
    rng = np.random.default_rng(5)
    scene = _scenes(150, rng, altitude_km=rng.uniform(400, 1500, 150))
    tolerances = pc.sensors.Tolerances(gain=0.02, alignment_deg=1.0, dark_A=1e-9, exponent=0.05)
    built = pc.sensors.SensorSet().perturbed(tolerances, np.random.default_rng(0))
    plain = pc.simulate(scene, sensors=built)
    mapped = pc.simulate(scene, sensors=built, earth_map=em.uniform_map())
    for name in ("epd_A", "bpw_A"):
        a, b = getattr(plain, name), getattr(mapped, name)
        assert np.max(np.abs(a - b)) <= 1e-5 * np.max(a), name
    assert np.max(np.abs(plain.tps_C - mapped.tps_C)) < 1e-3  # deg C
    cloudy = em.cloudy_map(seed=1, resolution_deg=2.0)
    designed = pc.simulate(scene, earth_map=cloudy)
    nearly = pc.simulate(scene, earth_map=cloudy, sensors=pc.sensors.SensorSet().moved(scale=np.full(18, 1e-12)))
    for name in ("epd_A", "bpw_A"):
        a, b = getattr(designed, name), getattr(nearly, name)
        assert np.max(np.abs(a - b)) <= 1e-5 * np.max(a), name
    assert np.max(np.abs(designed.tps_C - nearly.tps_C)) < 1e-3
    assert np.max(np.abs(designed.bpw_A - pc.simulate(scene, sensors=built, earth_map=cloudy).bpw_A)) > 0
    step = np.zeros(18)
    step[7] = 0.02  # BPW 2
    gained = pc.simulate(scene, earth_map=cloudy, sensors=pc.sensors.SensorSet().moved(scale=step), sun_direct=False)
    alone = pc.simulate(scene, earth_map=cloudy, sensors=pc.sensors.SensorSet().moved(scale=np.full(18, 1e-12)),
                        sun_direct=False)
    seen = alone.bpw_A[:, 1] > 0
    assert seen.sum() > 20
    np.testing.assert_allclose(gained.bpw_A[seen, 1] / alone.bpw_A[seen, 1], 1.02, rtol=1e-9)
    np.testing.assert_allclose(np.delete(gained.bpw_A, 1, axis=1), np.delete(alone.bpw_A, 1, axis=1), rtol=1e-9)


def test_mapped_albedo_irradiance_of_a_uniform_map_is_the_uniform_earths():
    rng = np.random.default_rng(8)
    scene = _scenes(200, rng)
    mapped = em.albedo_irradiance_W_m2(scene, em.uniform_map(albedo=0.3))
    uniform = pc.earth.albedo_irradiance_W_m2(scene.sun, scene.nadir, scene.altitude_km, albedo=0.3)
    assert np.max(np.abs(mapped - uniform)) <= 1e-5 * np.max(uniform)


@pytest.mark.parametrize("rule", ["azimuthal", "split"])
def test_mapped_kernels_of_a_uniform_map_are_the_cap_integrals(rule):
    rng = np.random.default_rng(4)
    scene = _scenes(100, rng)
    table = pc.earth.response_table([lambda c: c, lambda c: c**2])
    mapped = em.map_cap_integrals(scene, em.uniform_map(albedo=1.0), table, rule=rule)
    uniform = pc.earth.cap_integrals(scene.sun, scene.nadir, scene.altitude_km, table, rule=rule)
    np.testing.assert_allclose(mapped[:, [0, 2]], uniform, rtol=0, atol=1e-5 * np.max(uniform))


def test_a_scene_without_a_map_reads_exactly_as_before():
    rng = np.random.default_rng(6)
    sun, nadir = rng.normal(size=(1500, 3)), rng.normal(size=(1500, 3))  # more than one block
    scene = pc.Scene(sun=sun, nadir=nadir, earth_fixed=_random_rotations(1500, rng))
    bare = pc.Scene(sun=sun, nadir=nadir)
    for a, b in ((pc.simulate(scene), pc.simulate(bare)), (pc.simulate(scene, earth_map=None), pc.simulate(bare))):
        for name in ("epd_A", "bpw_A", "tps_C"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert scene.reshape(30, 50).earth_fixed.shape == (30, 50, 3, 3)
    assert bare.reshape(30, 50).earth_fixed is None


def test_a_bright_hemisphere_brightens_the_faces_that_see_it():
    lat, _ = em.map_grid(91, 180)
    north = np.where(lat > 0, 0.6, 0.1)[:, None] * np.ones(180)
    bright = em.EarthMap(albedo=north, olr_W_m2=np.full(north.shape, 240.0))
    even = em.uniform_map(albedo=0.35, earth_temperature_K=255.0)
    # Body frame = Earth-fixed frame: the cube above (lat 0, lon 0) at noon; +Z (face 5) looks north,
    # -Z (face 6) south, the Sun at the zenith.
    scene = pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], earth_fixed=np.eye(3))
    a = pc.simulate(scene, sun_direct=False, earth_map=bright).bpw_A
    b = pc.simulate(scene, sun_direct=False, earth_map=even).bpw_A
    assert a[4] > 1.3 * b[4] and a[5] < 0.7 * b[5]  # face 5 sees the bright north, face 6 the dark south
    assert a[4] > 2 * a[5]
    # Faces 2 and 4 (+-Y, east and west) see both hemispheres alike.
    assert a[1] == pytest.approx(a[3], rel=1e-3)


def test_a_warm_band_warms_the_thermopile_that_sees_it():
    lat, _ = em.map_grid(91, 180)
    olr = np.where(lat > 0, 300.0, 150.0)[:, None] * np.ones(180)
    m = em.EarthMap(albedo=np.full(olr.shape, 0.3), olr_W_m2=olr)
    scene = pc.Scene(sun=[-1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], earth_fixed=np.eye(3))  # night below
    tps = pc.simulate(scene, earth_map=m).tps_C
    assert tps[4] > tps[5] + 5  # deg C: face 5 sees the warm north


def test_maps_are_vectorised_over_any_batch_shape():
    rng = np.random.default_rng(9)
    scene = _scenes(6, rng).reshape(2, 3)
    m = em.cloudy_map(seed=1, resolution_deg=5.0)
    r = pc.simulate(scene, earth_map=m)
    flat = pc.simulate(scene.reshape(6), earth_map=m)
    assert r.bpw_A.shape == (2, 3, 6)
    np.testing.assert_array_equal(r.bpw_A.reshape(6, 6), flat.bpw_A)


def test_ground_points_straight_down_is_the_sub_satellite_point():
    rng = np.random.default_rng(2)
    scene = _scenes(50, rng)
    lat, lon = em.ground_points(scene, scene.nadir[:, None, :])
    below = np.einsum("nij,nj->ni", scene.earth_fixed, -scene.nadir)  # up, Earth-fixed
    np.testing.assert_allclose(lat[:, 0], np.degrees(np.arcsin(below[:, 2])), atol=1e-9)
    np.testing.assert_allclose(lon[:, 0], np.degrees(np.arctan2(below[:, 1], below[:, 0])), atol=1e-9)


@pytest.mark.parametrize("kwargs, message", [
    ({"albedo": np.full((10, 20), 0.3), "olr_W_m2": np.full((10, 21), 240.0)}, "olr_W_m2 has shape"),
    ({"albedo": np.full(10, 0.3), "olr_W_m2": np.full(10, 240.0)}, "albedo must be a 2-D array"),
    ({"albedo": np.full((1, 20), 0.3), "olr_W_m2": np.full((1, 20), 240.0)}, "albedo must be a 2-D array"),
    ({"albedo": np.full((10, 20), 1.2), "olr_W_m2": np.full((10, 20), 240.0)}, r"albedo must be within \[0, 1\]"),
    ({"albedo": np.full((10, 20), 0.3), "olr_W_m2": np.full((10, 20), -1.0)}, "olr_W_m2 must be within"),
    ({"albedo": np.where(np.eye(10, 20) > 0, np.nan, 0.3), "olr_W_m2": np.full((10, 20), 240.0)},
     "albedo contains NaN"),
    ({"albedo": np.full((10, 20), "0.3"), "olr_W_m2": np.full((10, 20), 240.0)}, "albedo"),
])
def test_a_users_map_is_checked(kwargs, message):
    with pytest.raises(ValueError, match=message):
        em.EarthMap(**kwargs)


def test_bad_arguments_are_named():
    scene = pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])
    with pytest.raises(ValueError, match="geography"):
        pc.simulate(scene, earth_map=em.uniform_map())
    located = pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0], earth_fixed=np.eye(3))
    with pytest.raises(ValueError, match="model='physical'"):
        pc.simulate(located, model="thesis", earth_map=em.uniform_map())
    with pytest.raises(ValueError, match="earth_map must be"):
        pc.simulate(located, earth_map=np.ones((2, 2)))
    with pytest.raises(ValueError, match="rotation matrices"):
        pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0], earth_fixed=2 * np.eye(3))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0], earth_fixed=np.eye(3)[:2])
    with pytest.raises(ValueError, match="earth_fixed contains NaN"):
        pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0], earth_fixed=np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="do not broadcast"):
        pc.Scene(sun=[[1.0, 0.0, 0.0]] * 2, nadir=[0.0, 0.0, -1.0], earth_fixed=np.stack([np.eye(3)] * 3))
    with pytest.raises(ValueError, match="cloud_fraction"):
        em.cloudy_map(seed=1, cloud_fraction=1.0, resolution_deg=10.0)
    with pytest.raises(ValueError, match="correlation_km"):
        em.cloudy_map(seed=1, correlation_km=0.0, resolution_deg=10.0)
    with pytest.raises(ValueError, match="seed"):
        em.cloudy_map(seed=None, resolution_deg=10.0)
    with pytest.raises(ValueError, match="base must be an EarthMap"):
        em.cloudy_map(seed=1, base=np.ones((3, 3)))
    with pytest.raises(ValueError, match="resolution_deg"):
        em.climatology_map(resolution_deg=0.0)
    with pytest.raises(ValueError, match="lat_deg"):
        em.climatology_albedo(91.0)


def test_compare_earths_over_a_uniform_map_changes_nothing_and_a_cloudy_one_does():
    from pilsencube import orbit

    o = orbit.CircularOrbit(600.0, 97.8, 30.0, np.datetime64("2026-03-01"))
    t = orbit.time_range(o.epoch, 1200.0, 60.0)
    scenes = orbit.body_scenes(o, orbit.rigid_body_motion(t, [0.05, 0.08, 0.11]), t)
    estimators = {"vector": lambda r: pc.estimate(r, method="vector")}
    same = em.compare_earths(scenes, em.uniform_map(), estimators, pc.simulate)
    tolerance = 1e-5 * same.albedo_uniform_A.max()
    np.testing.assert_allclose(same.albedo_mapped_A, same.albedo_uniform_A, rtol=0, atol=tolerance)
    uniform, mapped = same.sun_error_deg["vector"]
    lit = ~scenes.eclipsed
    np.testing.assert_allclose(mapped[lit], uniform[lit], atol=1e-3)
    cloudy = em.compare_earths(scenes, em.cloudy_map(seed=2, resolution_deg=2.0), estimators, pc.simulate)
    assert np.max(np.abs(cloudy.albedo_mapped_A - cloudy.albedo_uniform_A)) > 0.1 * cloudy.albedo_uniform_A.max()
    uniform, mapped = cloudy.sun_error_deg["vector"]
    assert np.nanmedian(mapped[lit]) > 2 * np.nanmedian(uniform[lit])  # the uniform-Earth assumption costs
    np.testing.assert_allclose(cloudy.lat_deg, em.ground_points(scenes, scenes.nadir[:, None])[0][:, 0])
    with pytest.raises(ValueError, match="geography"):
        em.compare_earths(pc.Scene(sun=[[1.0, 0, 0]], nadir=[[0, 0, -1.0]]), em.uniform_map(), estimators, pc.simulate)


def test_reference_cap_irradiance_is_the_view_factor_and_scores_the_split_rule():
    # A fully lit Earth under a face looking at nadir: a S (R / (R + h))^2 exactly (the closed-form view factor).
    for h in (400.0, 800.0):
        e = em.reference_cap_irradiance([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], h, sunlit=False, points_log2=14)
        assert e[5] == pytest.approx(0.3 * 1361.0 * (6371.0 / (6371.0 + h)) ** 2, rel=1e-4)
        assert e[4] == 0.0  # face 5 looks away from the Earth
    # Random scenes: the split rule (a different integral altogether) within 0.1 % of it on every lit face,
    # and the two seeds' references within 0.1 % of each other.
    rng = np.random.default_rng(5)
    sun, nadir = random_unit_vectors(rng, 20), random_unit_vectors(rng, 20)
    height = rng.uniform(400.0, 800.0, 20)
    ref = em.reference_cap_irradiance(sun, nadir, height, points_log2=15)
    other = em.reference_cap_irradiance(sun, nadir, height, points_log2=15, seed=1)
    split = pc.earth.albedo_irradiance_W_m2(sun, nadir, height, rule="split")
    lit = ref >= 1.0
    assert lit.sum() > 30
    assert np.max(np.abs(other - ref)[lit] / ref[lit]) < 1e-3
    assert np.max(np.abs(split - ref)[lit] / ref[lit]) < 1e-2
    assert np.median(np.abs(split - ref)[lit] / ref[lit]) < 1e-3
    assert ref.shape == (20, 6)
    with pytest.raises(ValueError, match="altitude_km"):
        em.reference_cap_irradiance(sun, nadir, -1.0)
    with pytest.raises(ValueError, match="points_log2"):
        em.reference_cap_irradiance(sun, nadir, 600.0, points_log2=3.5)


def _field_draws(n, correlation_km, seed):
    """n independent looks at one Gaussian field: the same body-frame scene under n random Earth rotations."""
    rng = np.random.default_rng(seed)
    q, r = np.linalg.qr(rng.standard_normal((n, 3, 3)))
    q = q * np.sign(np.diagonal(r, axis1=-2, axis2=-1))[:, None, :]
    return q * np.linalg.det(q)[:, None, None]


def test_earth_covariance_is_the_readings_spread_over_random_maps():
    # One map with an albedo and OLR field of known statistics (zero mean, unit variance after
    # standardising, correlation -0.5 between them), seen in the same body-frame geometry from 600 random
    # places: the readings' rms and correlations are what earth_covariance predicts.
    from pilsencube import likelihood
    from pilsencube.constants import STEFAN_BOLTZMANN_W_M2_K4
    olr, length = 240.0, 1500.0
    sun, nadir = np.array([0.3, 0.5, 0.81]), np.array([0.2, -0.3, -0.93])
    sun, nadir = sun / np.linalg.norm(sun), nadir / np.linalg.norm(nadir)
    temperature = (olr / STEFAN_BOLTZMANN_W_M2_K4) ** 0.25
    lat, lon = np.meshgrid(*em.map_grid(91, 180), indexing="ij")
    weights = np.cos(np.radians(lat))
    fields = []
    for seed in (1, 2):
        g = em.gaussian_field(lat, lon, length, seed=seed)
        for h in fields:  # orthogonal to the first (area-weighted), then unit variance
            g = g - np.sum(weights * g * h) / np.sum(weights * h * h) * h
        g = g - np.sum(weights * g) / np.sum(weights)
        fields.append(g / np.sqrt(np.sum(weights * g**2) / np.sum(weights)))
    rho = -0.5
    m = em.EarthMap(albedo=0.3 + 0.05 * fields[0],
                    olr_W_m2=olr + 12.0 * (rho * fields[0] + np.sqrt(1 - rho**2) * fields[1]))
    n = 600
    scenes = pc.Scene(sun=np.tile(sun, (n, 1)), nadir=np.tile(nadir, (n, 1)), earth_temperature_K=temperature,
                      earth_fixed=_field_draws(n, length, 0))
    values = likelihood.stacked(pc.simulate(scenes, earth_map=m))
    spread = em.EarthSpread(0.05, 12.0, correlation_km=length, albedo_olr_correlation=rho)
    cov = likelihood.earth_covariance(pc.Scene(sun=sun, nadir=nadir, earth_temperature_K=temperature), None, spread)
    seen = np.diagonal(cov) > 0
    assert seen.sum() == 15  # face 5 sees no ground: its readings are the Sun's alone
    assert np.all(values.std(axis=0)[~seen] <= 1e-9 * np.abs(values.mean(axis=0))[~seen])
    ratio = np.sqrt(np.diagonal(cov))[seen] / values.std(axis=0)[seen]
    assert np.all((ratio > 0.85) & (ratio < 1.15)), ratio
    corr = np.corrcoef(values[:, seen].T)
    kept = cov[np.ix_(seen, seen)]
    predicted = kept / np.sqrt(np.outer(np.diagonal(kept), np.diagonal(kept)))
    assert np.max(np.abs(corr - predicted)) < 0.2
    # A spread of nothing adds nothing.
    assert not np.any(likelihood.earth_covariance(scenes, None, em.EarthSpread(0.0, 0.0)))


def test_earth_spread_of_clouds_is_the_cloud_maps_rms_and_is_checked():
    spread = em.EarthSpread.of_clouds()
    cloudy = em.cloudy_map(seed=5, resolution_deg=2.0)
    lat = cloudy.lat_deg[:, None] * np.ones(cloudy.cloud_fraction.shape)
    weights = np.cos(np.radians(lat))
    rms = np.sqrt(np.sum(weights * (cloudy.cloud_fraction - em.CLOUD_FRACTION) ** 2) / np.sum(weights))
    assert spread.albedo_rms == pytest.approx(em.CLOUD_ALBEDO_CONTRAST * rms, rel=0.15)
    assert spread.olr_rms_W_m2 / spread.albedo_rms == pytest.approx(em.CLOUD_OLR_CONTRAST_W_M2
                                                                   / em.CLOUD_ALBEDO_CONTRAST)
    assert em.EarthSpread(0.0, 0.0).is_zero and not spread.is_zero
    for kwargs, name in (({"albedo_rms": -0.1}, "albedo_rms"), ({"olr_rms_W_m2": np.nan}, "olr_rms_W_m2"),
                         ({"correlation_km": 0.0}, "correlation_km"), ({"albedo_olr_correlation": 1.5},
                                                                        "albedo_olr_correlation")):
        with pytest.raises(ValueError, match=name):
            em.EarthSpread(**kwargs)
    with pytest.raises(ValueError, match="earth_spread"):
        pc.estimate(pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])), method="vector",
                    earth_spread=spread)
    with pytest.raises(ValueError, match="earth_spread"):
        pc.estimate(pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])), method="ml",
                    earth_spread=0.1)


def test_ml_with_the_maps_spread_copes_with_a_cloudy_earth():
    # Over a cloudy map, ML that assumes a uniform Earth rejects most sunlit fits (chi-square); told the
    # clouds' and the climatology's statistics (not the map) it determines nearly all, its Sun within a few
    # hundredths of a degree and its 1-sigma covering the truth as often as a Gaussian's (0.63 for two
    # axes). With a spread of zero it is the uniform-Earth ML, bit for bit. The sunlit samples alone.
    from pilsencube import calibration, evaluate
    from pilsencube.electronics import electronics_for
    orbit = calibration.tumbling_orbit(step_s=60.0)
    lit = ~orbit.eclipsed
    scenes = pc.Scene(sun=orbit.sun[lit], nadir=orbit.nadir[lit], altitude_km=orbit.altitude_km[lit],
                      earth_fixed=orbit.earth_fixed[lit])
    assert scenes.shape[0] > 60 and not scenes.eclipsed.any()
    circuit = electronics_for(pc.simulate(evaluate.uniform_scenes(500, np.random.default_rng(1))))
    readings = pc.simulate(scenes, earth_map=em.cloudy_map(1, resolution_deg=5.0), noise=circuit,
                           rng=np.random.default_rng(2))
    fit = {"method": "ml", "altitude_km": scenes.altitude_km, "electronics": circuit, "albedo": None,
           "earth_temperature_K": None}
    coping = pc.estimate(readings, **fit, earth_spread=em.EarthSpread.of_clouds() + em.EarthSpread.of_climatology())
    error = pc.geometry.angle_between_deg(coping.sun_vector, scenes.sun)
    found = np.isfinite(error)
    assert found.mean() >= 0.9
    assert np.percentile(error[found], 95) < 0.15
    assert 0.45 <= np.mean(error[found] <= coping.sun_sigma_deg[found]) <= 0.85
    first = pc.Readings(*(getattr(readings, f)[:12] for f in ("epd_A", "bpw_A", "tps_C")), model=readings.model)
    again = pc.estimate(first, **{**fit, "altitude_km": scenes.altitude_km[:12]})
    assert np.mean(np.isnan(again.sun_az)) > 0.5  # told nothing of the map, it rejects most
    zero = pc.estimate(first, **{**fit, "altitude_km": scenes.altitude_km[:12]}, earth_spread=em.EarthSpread(0.0, 0.0))
    for name in ("sun_az", "sun_el", "earth_az", "earth_el", "sun_sigma_deg", "earth_sigma_deg", "albedo"):
        np.testing.assert_array_equal(getattr(zero, name), getattr(again, name))


def test_spreads_add_and_the_climatologys_is_its_own_statistics():
    from pilsencube import likelihood
    clouds, climate = em.EarthSpread.of_clouds(), em.EarthSpread.of_climatology()
    both = clouds + climate
    assert both.parts == (clouds, climate) and (both + clouds).parts == (clouds, climate, clouds)
    assert isinstance(both, em.EarthSpread) and not both.is_zero
    assert (em.EarthSpread(0.0, 0.0) + em.EarthSpread(0.0, 0.0)).is_zero
    scene = pc.Scene(sun=[0.3, 0.5, 0.81], nadir=[0.2, -0.3, -0.93])
    np.testing.assert_allclose(likelihood.earth_covariance(scene, None, both),
                               likelihood.earth_covariance(scene, None, clouds)
                               + likelihood.earth_covariance(scene, None, climate), rtol=1e-12)
    # The climatology's own statistics over the sphere (area-weighted, on a 0.5-deg map): the rms of its
    # albedo and OLR, their correlation, and the albedo's mean squared gradient 2 sigma^2 / L^2.
    m = em.climatology_map(resolution_deg=0.5)
    lat = np.radians(m.lat_deg)
    weights = em._area_weights(lat.size)
    albedo, olr = m.albedo[:, 0] - m.global_mean()[0], m.olr_W_m2[:, 0] - m.global_mean()[1]
    assert climate.albedo_rms == pytest.approx(np.sqrt(weights @ albedo**2), rel=1e-3)
    assert climate.olr_rms_W_m2 == pytest.approx(np.sqrt(weights @ olr**2), rel=1e-3)
    assert climate.albedo_olr_correlation == pytest.approx(weights @ (albedo * olr) / climate.albedo_rms
                                                           / climate.olr_rms_W_m2, abs=1e-3)
    slope = np.gradient(m.albedo[:, 0], lat) / em._EARTH_RADIUS_KM  # per km, along the meridian
    assert 2 * climate.albedo_rms**2 / climate.correlation_km**2 == pytest.approx(weights @ slope**2, rel=1e-3)
    with pytest.raises(ValueError, match="also"):
        em.EarthSpread(also=(both,))


def test_a_gradient_part_is_the_readings_change_over_a_plane():
    # Body frame = Earth-fixed frame: a map whose albedo is 0.30 + 0.05 x_k (x_k the ground point's offset
    # along the local horizontal axis k, Earth radii) changes the readings by 0.05 J_a x_k; the gradient
    # part's covariance is s^2 sum_k of their outer products.
    from pilsencube import likelihood
    sun, nadir = np.array([0.3, 0.5, 0.81]), np.array([0.2, -0.3, -0.93])
    sun, nadir = sun / np.linalg.norm(sun), nadir / np.linalg.norm(nadir)
    scene = pc.Scene(sun=sun, nadir=nadir, earth_fixed=np.eye(3))
    lat, lon = (np.radians(a) for a in np.meshgrid(*em.map_grid(181, 360), indexing="ij"))
    ground = np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)
    olr = np.full(lat.shape, pc.constants.STEFAN_BOLTZMANN_W_M2_K4 * 288.0**4)
    base = likelihood.stacked(pc.simulate(scene, earth_map=em.EarthMap(albedo=np.full(lat.shape, 0.3),
                                                                       olr_W_m2=olr)))
    changes = [likelihood.stacked(pc.simulate(scene, earth_map=em.EarthMap(albedo=0.3 + 0.05 * ground @ axis,
                                                                           olr_W_m2=olr))) - base
               for axis in likelihood.tangent_basis(nadir)]
    expected = 0.2**2 / 0.05**2 * sum(np.outer(c, c) for c in changes)
    plane = em.EarthSpread(albedo_rms=0.2, olr_rms_W_m2=0.0, gradient=True)
    cov = likelihood.earth_covariance(scene, None, plane)
    rms = np.sqrt(np.diagonal(expected))
    seen = rms > 1e-4 * np.abs(base)  # the channels whose face sees the ground
    assert seen.sum() >= 12
    np.testing.assert_allclose(np.sqrt(np.diagonal(cov))[seen], rms[seen], rtol=0.03)
    scale = np.where(seen, rms, 1.0)
    assert np.max(np.abs(cov - expected) / np.outer(scale, scale)) < 0.03  # correlations too
    # The fitted gradient is the same plane with a flat prior; its covariance grows with the prior's square.
    flat = em.EarthSpread.fitted_gradient()
    assert flat.gradient and flat.albedo_rms == em.FLAT_GRADIENT_ALBEDO
    np.testing.assert_allclose(likelihood.earth_covariance(scene, None, flat), (flat.albedo_rms / 0.2) ** 2 * cov,
                               rtol=1e-9)


def test_ml_fitting_a_gradient_explains_an_albedo_that_changes_across_the_cap():
    # An albedo linear in the ground point's position (0.30 + 0.15 p . e: a plane across every cap, up to 0.12 from
    # one side of a 600-km cap to the other): ML fitting one albedo explains none of the lit scenes; told to
    # fit a gradient too, it explains them all, the Sun and the Earth within a few hundredths of a degree
    # and within 3 sigma.
    from pilsencube import evaluate
    from pilsencube.electronics import electronics_for
    rng = np.random.default_rng(3)
    n = 40
    nadir = random_unit_vectors(rng, n)
    across = random_unit_vectors(rng, n)
    across -= np.sum(across * nadir, axis=-1, keepdims=True) * nadir
    across /= np.linalg.norm(across, axis=-1, keepdims=True)
    angle = np.radians(rng.uniform(120.0, 170.0, n))  # the Sun 120-170 deg from nadir: the ground below lit
    scenes = pc.Scene(sun=np.cos(angle)[:, None] * nadir + np.sin(angle)[:, None] * across, nadir=nadir,
                      earth_fixed=_random_rotations(n, rng))
    lat, lon = (np.radians(a) for a in np.meshgrid(*em.map_grid(91, 180), indexing="ij"))
    ground = np.stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)], axis=-1)
    plane = em.EarthMap(albedo=0.3 + 0.15 * ground @ np.array([0.6, 0.0, 0.8]),
                        olr_W_m2=np.full(lat.shape, pc.constants.STEFAN_BOLTZMANN_W_M2_K4 * 288.0**4))
    circuit = electronics_for(pc.simulate(evaluate.uniform_scenes(500, np.random.default_rng(1))))
    readings = pc.simulate(scenes, earth_map=plane, noise=circuit, rng=np.random.default_rng(2))
    fit = {"method": "ml", "altitude_km": 600.0, "electronics": circuit, "albedo": None, "earth_temperature_K": None}
    assert np.mean(np.isfinite(pc.estimate(readings, **fit).sun_az)) < 0.2
    found = pc.estimate(readings, **fit, earth_spread=em.EarthSpread.fitted_gradient())
    sun = pc.geometry.angle_between_deg(found.sun_vector, scenes.sun)
    earth = pc.geometry.angle_between_deg(found.earth_vector, scenes.nadir)
    assert np.all(np.isfinite(sun)) and np.all(np.isfinite(earth))
    assert np.percentile(sun, 95) < 0.05 and np.median(earth) < 0.1  # deg
    assert np.mean(sun <= 3 * found.sun_sigma_deg) >= 0.9 and np.mean(earth <= 3 * found.earth_sigma_deg) >= 0.9
