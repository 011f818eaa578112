import numpy as np
import pytest

from pilsencube import detectors as det
from pilsencube import earth
from pilsencube.constants import EARTH_RADIUS_M
from pilsencube.geometry import FACE_NORMALS
from conftest import random_unit_vectors


def test_angular_radius():
    assert earth.angular_radius_deg(600.0) == pytest.approx(np.degrees(np.arcsin(6371 / 6971)))
    # The thesis's ~130 deg Earth span corresponds to ~2 * 65 deg: about 600-700 km.
    assert 125 < 2 * earth.angular_radius_deg(600.0) < 135
    assert np.all(np.diff(earth.angular_radius_deg(np.array([200.0, 600.0, 2000.0, 36000.0]))) < 0)


def _numerical_view_factor(incidence_deg, altitude_km, n=400):
    """Direct integration over the visible cap with a fine grid (independent of cap_quadrature)."""
    rho = earth.angular_radius_rad(altitude_km)
    eta = (np.arange(n) + 0.5) * rho / n
    psi = (np.arange(2 * n) + 0.5) * np.pi / n
    e, p = np.meshgrid(eta, psi, indexing="ij")
    d = np.stack([np.sin(e) * np.cos(p), np.sin(e) * np.sin(p), np.cos(e)], -1)  # nadir = +z
    t = np.radians(incidence_deg)
    normal = np.array([np.sin(t), 0, np.cos(t)])
    integrand = np.clip(d @ normal, 0, None) * np.sin(e)
    return integrand.sum() * (rho / n) * (np.pi / n) / np.pi


@pytest.mark.parametrize("altitude", [400.0, 600.0, 1500.0])
@pytest.mark.parametrize("angle", [0.0, 30.0, 60.0, 80.0, 90.0, 100.0, 130.0, 150.0])
def test_view_factor_against_numerical_integration(angle, altitude):
    expected = _numerical_view_factor(angle, altitude)
    assert earth.plate_sphere_view_factor(angle, altitude) == pytest.approx(expected, abs=2e-4)


def test_view_factor_limits():
    h = (EARTH_RADIUS_M + 6e5) / EARTH_RADIUS_M
    assert earth.plate_sphere_view_factor(0.0, 600.0) == pytest.approx(1 / h**2)
    rho = earth.angular_radius_deg(600.0)
    assert earth.plate_sphere_view_factor(90 + rho + 0.01, 600.0) == 0
    f = earth.plate_sphere_view_factor(np.linspace(0, 180, 721), 600.0)
    assert np.all(np.diff(f) <= 1e-15)
    # Continuous at the full/partial boundary.
    edge = 90 - rho
    beyond = earth.plate_sphere_view_factor(edge + 1e-6, 600.0)
    assert earth.plate_sphere_view_factor(edge - 1e-6, 600.0) == pytest.approx(beyond, abs=1e-7)


def test_cap_quadrature_solid_angle_and_cosine_kernel(rng):
    sun, nadir = random_unit_vectors(rng, 50), random_unit_vectors(rng, 50)
    cap = earth.cap_quadrature(sun, nadir, np.full(50, 600.0), 24, 48)
    rho = earth.angular_radius_rad(600.0)
    np.testing.assert_allclose(cap.weights_sr.sum(-1), 2 * np.pi * (1 - np.cos(rho)))
    np.testing.assert_allclose(np.linalg.norm(cap.directions, axis=-1), 1)
    off_nadir_deg = np.degrees(np.arccos(np.clip(np.sum(cap.directions * nadir[:, None], -1), -1, 1)))
    assert np.all(off_nadir_deg <= np.degrees(rho) + 1e-9)
    table = earth.response_table([lambda c: c], size=8192)
    kernel = earth.face_kernels(cap, table, [np.ones_like(cap.weights_sr)])[0, 0]
    incidence = np.degrees(np.arccos(np.clip(nadir @ FACE_NORMALS.T, -1, 1)))
    np.testing.assert_allclose(kernel / np.pi, earth.plate_sphere_view_factor(incidence, 600.0), atol=2e-3)


@pytest.mark.parametrize("altitude", [400.0, 600.0, 1500.0])
def test_cap_integrals_are_converged(altitude, rng):
    # CAP_NODES (6 x 16) against 48 x 96 nodes, both kernels, a cosine and each detector's angular response.
    sun, nadir = random_unit_vectors(rng, 300), random_unit_vectors(rng, 300)
    alt = np.full(300, altitude)
    table = earth.response_table([lambda c: c, det.EPD365.angular_response, det.BPW21.angular_response,
                                  det.TPS230.angular_response])
    used = earth.cap_integrals(sun, nadir, alt, table)
    fine = earth.cap_quadrature(sun, nadir, alt, 48, 96)
    reference = earth.face_kernels(fine, table,
                                   [np.clip(fine.cos_solar_zenith, 0, None), np.ones_like(fine.weights_sr)])
    assert earth.CAP_NODES == (6, 16)
    for d in range(4):
        for k in range(2):
            assert np.max(np.abs(used[d, k] - reference[d, k])) < 0.005 * reference[d, k].max(), (d, k)


def test_one_altitude_shares_the_nodes_and_changes_nothing(rng):
    sun, nadir = random_unit_vectors(rng, 40), random_unit_vectors(rng, 40)
    table = earth.response_table([det.EPD365.angular_response, det.TPS230.angular_response])
    shared = earth.cap_quadrature(sun, nadir, np.full(40, 700.0))
    assert shared.local.shape == (96, 3) and shared.weights_sr.shape == (40, 96)
    batch = earth.cap_integrals(sun, nadir, np.full(40, 700.0), table)
    one_by_one = np.stack([earth.cap_integrals(sun[i], nadir[i], 700.0, table) for i in range(40)], axis=-2)
    np.testing.assert_allclose(batch, one_by_one, rtol=1e-6, atol=1e-12)  # float32 lookups, same nodes
    mixed = earth.cap_integrals(sun, nadir, np.r_[np.full(39, 700.0), 700.0 + 1e-9], table)
    np.testing.assert_allclose(batch, mixed, rtol=1e-6, atol=1e-12)


def _responses():
    return earth.response_table([det.EPD365.angular_response, det.BPW21.angular_response, det.TPS230.angular_response],
                                size=65536)


@pytest.mark.parametrize("altitude", [400.0, 609.0, 1500.0])
def test_tabulated_cap_integrals_follow_the_quadrature(altitude, rng):
    table = _responses()
    cap_table = earth.tabulate_cap_integrals(altitude, table)
    sun, nadir = random_unit_vectors(rng, 3000), random_unit_vectors(rng, 3000)
    exact = earth.cap_integrals(sun, nadir, np.full(3000, altitude), table)
    tabulated = earth.interpolate_cap_integrals(cap_table, sun, nadir)
    assert tabulated.shape == exact.shape == (3, 2, 3000, 6)
    for d in range(3):
        for k in range(2):
            error = np.abs(tabulated[d, k] - exact[d, k]) / exact[d, k].max()
            assert error.max() < 1e-3 and np.median(error) < 1e-4, (d, k)


def test_tabulated_cap_integrals_are_the_quadrature_on_the_grid(rng):
    from pilsencube.web.data import face_geometry

    table = _responses()
    cap_table = earth.tabulate_cap_integrals(700.0, table)
    # Face 1 at a grid angle from nadir and a grid azimuth from the Sun's, the Sun at a grid angle.
    n = 200
    face = rng.choice(cap_table.face_deg, n)
    sun_angle, azimuth = rng.choice(cap_table.sun_deg, n), rng.choice(cap_table.azimuth_deg, n)
    sun, nadir = face_geometry(face, sun_angle, azimuth)
    exact = earth.cap_integrals(sun, nadir, np.full(n, 700.0), table)[:, :, :, 0]
    tabulated = earth.interpolate_cap_integrals(cap_table, sun, nadir)[:, :, :, 0]
    assert np.max(np.abs(tabulated - exact)) < 1e-6 * exact.max()


def test_tabulated_cap_integrals_edges_and_shapes(rng):
    table = _responses()
    cap_table = earth.tabulate_cap_integrals(600.0, table)
    rho = earth.angular_radius_deg(600.0)
    assert cap_table.sun_deg[0] <= rho and cap_table.sun_deg[-1] == 180.0
    assert cap_table.face_deg[-1] == pytest.approx(90.0 + rho) and cap_table.azimuth_deg[-1] == 180.0
    # The Sun behind the Earth: no visible ground is lit. A face turned from the whole Earth sees none of it.
    nadir = random_unit_vectors(rng, 50)
    tilt = np.radians(rng.uniform(0.0, rho - 0.5, 50))[:, None]
    across = np.cross(nadir, random_unit_vectors(rng, 50))
    across /= np.linalg.norm(across, axis=-1, keepdims=True)
    hidden = earth.interpolate_cap_integrals(cap_table, np.cos(tilt) * nadir + np.sin(tilt) * across, nadir)
    assert np.all(hidden[:, 0] == 0.0) and np.all(np.max(hidden[:, 1], axis=-1) > 0.0)  # the disk is still seen
    away = earth.interpolate_cap_integrals(cap_table, random_unit_vectors(rng, 1)[0], -FACE_NORMALS[0])
    assert np.all(away[:, :, 0] == 0.0) and np.all(away[:, 1, 1] > 0.0)
    # The Sun straight above or below the cube: no azimuth of its own, the quadrature's fallback frame.
    axis = random_unit_vectors(rng, 4)
    for sign in (1.0, -1.0):
        exact = earth.cap_integrals(sign * axis, axis, np.full(4, 600.0), table)
        tabulated = earth.interpolate_cap_integrals(cap_table, sign * axis, axis)
        assert np.all(np.isfinite(tabulated)) and np.max(np.abs(tabulated - exact)) < 1e-3 * np.max(exact)
    # Batch shapes as cap_integrals; one scene.
    sun, nadir = random_unit_vectors(rng, 6).reshape(2, 3, 3), random_unit_vectors(rng, 6).reshape(2, 3, 3)
    assert earth.interpolate_cap_integrals(cap_table, sun, nadir).shape == (3, 2, 2, 3, 6)
    np.testing.assert_allclose(earth.interpolate_cap_integrals(cap_table, sun[1, 2], nadir[1, 2]),
                               earth.interpolate_cap_integrals(cap_table, sun, nadir)[:, :, 1, 2], rtol=1e-6)
    albedo_only = earth.tabulate_cap_integrals(600.0, table, earth_view=False)
    assert albedo_only.earth_view is None
    np.testing.assert_array_equal(earth.interpolate_albedo_kernel(albedo_only, sun, nadir),
                                  earth.interpolate_cap_integrals(cap_table, sun, nadir)[:, 0].astype(np.float32))
    with pytest.raises(ValueError, match="Earth view"):
        earth.interpolate_cap_integrals(albedo_only, sun, nadir)
    with pytest.raises(ValueError, match="steps_deg"):
        earth.tabulate_cap_integrals(600.0, table, steps_deg=(1.0, 0.0, 5.0, 1.0))


def test_albedo_irradiance_uses_the_cap_integral(rng):
    sun, nadir = random_unit_vectors(rng, 20), random_unit_vectors(rng, 20)
    kernel = earth.cap_integrals(sun, nadir, np.full(20, 600.0), earth.response_table([lambda c: c]))[0, 0]
    np.testing.assert_allclose(earth.albedo_irradiance_W_m2(sun, nadir, 600.0, albedo=0.25),
                               1361 * 0.25 / np.pi * kernel,
                               rtol=1e-12)


def test_sunlit_fraction_of_ground_points():
    # Sun at the zenith below the cube: every visible point is lit; Sun behind the Earth: none.
    nadir = np.array([0, 0, -1.0])
    noon = earth.cap_quadrature(np.array([0, 0, 1.0]), nadir, 600.0)
    midnight = earth.cap_quadrature(np.array([0, 0, -1.0]), nadir, 600.0)
    assert np.all(noon.cos_solar_zenith > 0) and np.all(midnight.cos_solar_zenith < 0)


def test_eclipse():
    nadir = np.array([0, 0, -1.0])
    rho = earth.angular_radius_rad(600.0)
    inside = np.array([np.sin(rho - 0.01), 0, -np.cos(rho - 0.01)])
    outside = np.array([np.sin(rho + 0.01), 0, -np.cos(rho + 0.01)])
    assert earth.in_eclipse(inside, nadir, 600.0) and not earth.in_eclipse(outside, nadir, 600.0)


@pytest.mark.parametrize("bad", [0.0, -5.0, np.nan])
def test_bad_altitude_raises(bad):
    with pytest.raises(ValueError, match="altitude_km"):
        earth.angular_radius_rad(bad)


def test_earth_ir_spectral_irradiance_integrates_to_sigma_t4_f():
    lam = np.geomspace(1e-6, 1e-3, 20001)
    spectral = earth.earth_ir_spectral_irradiance(lam, np.array([0.0, 70.0]), 600.0, 288.0)
    assert spectral.shape == (2, lam.size)
    np.testing.assert_allclose(np.trapezoid(spectral, lam, axis=-1),
                               earth.earth_ir_irradiance_W_m2(np.array([0.0, 70.0]), 600.0), rtol=1e-4)
    assert earth.earth_ir_irradiance_W_m2(0.0, 600.0) == pytest.approx(5.670374419e-8 * 288.0**4 * (6371 / 6971) ** 2)


def test_albedo_irradiance_physical_against_uniform():
    nadir = np.array([0, 0, -1.0])
    noon = earth.albedo_irradiance_W_m2([0, 0, 1.0], nadir, 600.0)
    uniform = earth.albedo_irradiance_W_m2([0, 0, 1.0], nadir, 600.0, model="uniform")
    # At noon only the off-nadir points' lower Sun separates the two: a few per cent at most.
    assert noon[5] == pytest.approx(uniform[5], rel=0.02) and noon[5] < uniform[5]
    assert uniform[5] == pytest.approx(1361 * 0.3 * (6371 / 6971) ** 2)
    midnight = earth.albedo_irradiance_W_m2([0, 0, -1.0], nadir, 600.0)
    assert np.all(midnight == 0)
    # The uniform model ignores where the Sun is; the physical one does not.
    assert np.all(earth.albedo_irradiance_W_m2([0, 0, -1.0], nadir, 600.0, model="uniform") == uniform)
    with pytest.raises(ValueError, match="model"):
        earth.albedo_irradiance_W_m2([0, 0, 1.0], nadir, 600.0, model="fancy")


# The sunlit cap against tests/cap_reference.py: an exact integral (scrambled Sobol, 2^20 points) of a uniform
# Lambertian sphere, 3 altitudes x 9 Sun-nadir angles x (aligned, random cube) = 54 scenes, 324 faces.
REFERENCE_SUN_NADIR_DEG = (0, 45, 65, 70, 75, 80, 90, 120, 180)


@pytest.fixture(scope="session")
def cap_reference():
    import cap_reference as ref

    sun, nadir, altitude, _ = ref.scenes(sun_nadir_deg=REFERENCE_SUN_NADIR_DEG)
    kernels = np.empty((len(sun), 6))
    for a in np.unique(altitude):
        kernels[altitude == a] = ref.qmc_kernels(sun[altitude == a], nadir[altitude == a], a)
    return sun, nadir, altitude, ref.irradiance_W_m2(kernels)


def test_cap_reference_is_the_view_factor_of_a_fully_lit_earth():
    import cap_reference as ref

    sun, nadir, _, _ = ref.scenes(altitudes_km=(400.0,), sun_nadir_deg=(90,))  # aligned and random: 12 plates
    kernels = ref.qmc_kernels(sun, nadir, 400.0, lit=False)
    incidence = np.degrees(np.arccos(np.clip(nadir @ FACE_NORMALS.T, -1, 1)))
    np.testing.assert_allclose(kernels / np.pi, earth.plate_sphere_view_factor(incidence, 400.0), rtol=2e-5, atol=1e-6)


def test_cap_reference_integrators_agree(cap_reference):
    import cap_reference as ref

    sun, nadir, altitude, irradiance = cap_reference
    pick = np.flatnonzero(altitude == 600.0)[[9, 12, 13, 15]]  # Sun-nadir 75 deg (a lit sliver), 90 and 120 deg
    product = ref.irradiance_W_m2(ref.product_kernels(sun[pick], nadir[pick], 600.0, n_gamma=600, n_psi=1200))
    lit = irradiance[pick] >= 1.0
    assert lit.sum() >= 10
    np.testing.assert_allclose(product[lit], irradiance[pick][lit], rtol=1e-4)  # 0.01 %


def _relative_errors(kernels, irradiance):
    model = 1361.0 * 0.30 / np.pi * kernels
    lit = irradiance >= 1.0
    return np.abs(model[lit] - irradiance[lit]) / irradiance[lit], model


def test_split_rule_is_accurate_to_the_noise(cap_reference):
    # Issue 21: on lit faces of >= 1 W/m^2 at most 0.05 % median and 0.5 % worst; never 0 where lit ground is seen.
    sun, nadir, altitude, irradiance = cap_reference
    table = earth.response_table([lambda c: c], size=65536)
    kernels = earth.cap_integrals(sun, nadir, altitude, table, rule="split")[0, 0]
    error, model = _relative_errors(kernels, irradiance)
    assert error.size >= 80
    assert np.median(error) < 5e-4 and error.max() < 5e-3, (np.median(error), error.max())
    assert np.all(model[irradiance > 1e-6] > 0)
    # The lit-only nodes give the same albedo.
    lit_cap = earth.cap_quadrature(sun, nadir, altitude, rule="split", lit_only=True)
    lit_only = earth.face_kernels(lit_cap, table, [np.clip(lit_cap.cos_solar_zenith, 0.0, None)])[0, 0]
    error, _ = _relative_errors(lit_only, irradiance)
    assert np.median(error) < 5e-4 and error.max() < 5e-3, (np.median(error), error.max())
    assert np.all(lit_cap.cos_solar_zenith[lit_cap.weights_sr > 1e-8] >= -1e-6)  # float32 nodes


def test_azimuthal_rule_against_the_reference(cap_reference):
    # The default rule (the forward model's, cap_integrals' docstring): per face 0.5 % off (median), more than
    # 0.5 % of a scene's brightest face (all of it where the lit ground is a sliver at the limb), and 0 on some
    # faces that see lit ground: why the split rule exists.
    sun, nadir, altitude, irradiance = cap_reference
    kernels = earth.cap_integrals(sun, nadir, altitude, earth.response_table([lambda c: c], size=65536))[0, 0]
    error, model = _relative_errors(kernels, irradiance)
    assert 2e-3 < np.median(error) < 6e-3
    of_brightest = np.abs(model - irradiance) / np.maximum(irradiance.max(axis=-1, keepdims=True), 1e-12)
    assert of_brightest.max() > 0.005
    assert np.any((irradiance > 1e-3) & (model == 0))


def test_split_rule_shapes_and_errors(rng):
    sun, nadir = random_unit_vectors(rng, 12).reshape(3, 4, 3), random_unit_vectors(rng, 12).reshape(3, 4, 3)
    cap = earth.cap_quadrature(sun, nadir, 600.0, rule="split")
    assert cap.local.shape == (3, 4, 288, 3) and cap.weights_sr.shape == cap.cos_solar_zenith.shape == (3, 4, 288)
    np.testing.assert_allclose(cap.weights_sr.sum(-1), 2 * np.pi * (1 - np.cos(earth.angular_radius_rad(600.0))),
                               rtol=1e-4)
    np.testing.assert_allclose(np.linalg.norm(cap.directions, axis=-1), 1)
    empty = earth.cap_integrals(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0) + 600.0,
                                earth.response_table([lambda c: c]), rule="split")
    assert empty.shape == (1, 2, 0, 6)
    with pytest.raises(ValueError, match="rule"):
        earth.cap_quadrature(sun, nadir, 600.0, rule="fancy")
    with pytest.raises(ValueError, match="lit_only"):
        earth.cap_quadrature(sun, nadir, 600.0, lit_only=True)


def test_albedo_irradiance_with_the_split_rule(rng):
    sun, nadir = random_unit_vectors(rng, 20), random_unit_vectors(rng, 20)
    kernel = earth.cap_integrals(sun, nadir, np.full(20, 600.0), earth.response_table([lambda c: c], size=65536),
                                 rule="split")[0, 0]
    np.testing.assert_allclose(earth.albedo_irradiance_W_m2(sun, nadir, 600.0, albedo=0.25, rule="split"),
                               1361 * 0.25 / np.pi * kernel, rtol=1e-12)


def test_split_rule_turns_with_the_cube(rng):
    # A rotation of the cube onto itself permutes the faces' kernels exactly, also where nadir lies in a
    # face's plane (to 1e-187: which of a ray's cuts fall back must not depend on the rounding).
    sun = np.r_[random_unit_vectors(rng, 30), [[1.0, 1.0, 1.0]] / np.sqrt(3.0)]
    nadir = np.r_[random_unit_vectors(rng, 30), [[4.5e-187, 1.0, 1.0]] / np.sqrt(2.0)]
    table = earth.response_table([lambda c: c, det.TPS230.angular_response])
    base = earth.cap_integrals(sun, nadir, np.full(31, 600.0), table, rule="split")
    turn = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])  # det +1, a symmetry of the cube
    faces = [int(np.argmax(FACE_NORMALS @ (turn @ n))) for n in FACE_NORMALS]  # face i goes to face faces[i]
    turned = earth.cap_integrals(sun @ turn.T, nadir @ turn.T, np.full(31, 600.0), table, rule="split")
    np.testing.assert_allclose(turned[..., faces], base, rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("rule, median, worst", [("rings", 2e-5, 1e-3), ("closed", 4e-6, 3e-4)])
def test_rings_rule_is_accurate_to_the_noise(cap_reference, rule, median, worst):
    # Issue 21 item 1 with nodes per face (a cosine receiver): measured 0.0005 % median and 0.057 % worst lit face
    # (>= 1 W/m^2) of the 54 scenes, never 0 where lit ground is seen; the tolerances are what it reaches. The
    # closed rule (its azimuth exact): 0.0002 % and 0.015 %.
    sun, nadir, altitude, irradiance = cap_reference
    table = earth.response_table([lambda c: c], size=65536)
    kernels = earth.cap_integrals(sun, nadir, altitude, table, rule=rule)
    error, model = _relative_errors(kernels[0, 0], irradiance)
    assert error.size >= 80
    assert np.median(error) < median and error.max() < worst, (np.median(error), error.max())
    assert np.all(model[irradiance > 1e-6] > 0)
    # The Earth's disk per face against the closed-form view factor (measured: 0.057 % worst).
    incidence = np.degrees(np.arccos(np.clip(nadir @ FACE_NORMALS.T, -1, 1)))
    view = np.pi * earth.plate_sphere_view_factor(incidence, altitude[:, None])
    seen = view > 1e-3
    assert np.max(np.abs(kernels[0, 1] - view)[seen] / view[seen]) < 1e-3
    assert np.all(kernels[0, 1][view == 0.0] == 0.0)
    np.testing.assert_allclose(earth.albedo_irradiance_W_m2(sun, nadir, altitude, rule=rule),
                               1361.0 * 0.30 / np.pi * kernels[0, 0], rtol=1e-12)


def test_rings_rule_with_the_detectors_responses(rng):
    # Against a fine split rule (8 x 8 nodes, itself within 1e-4 % of 12 x 12 for the photodiodes) per face, on 120
    # random scenes; the tolerances are what it reaches (median, worst). The photodiodes' cos^n vanish as a power at
    # the face's horizon: albedo 0.05 % and 0.5 %, disk 0.01 % and 0.03 %. The thermopile's disk (its Earth
    # infrared) 0.36 % and 1.3 %; its albedo (0.5 % of its Earth signal) is several per cent off and not held here.
    sun, nadir = random_unit_vectors(rng, 120), random_unit_vectors(rng, 120)
    altitude = rng.uniform(400.0, 800.0, 120)
    table = earth.response_table([det.EPD365.angular_response, det.BPW21.angular_response,
                                  det.TPS230.angular_response], size=65536)
    # The closed rule (the azimuth exact, each response a polynomial of degree 8 in the cosine, fitted within 1e-3 of
    # the peak for the photodiodes): their albedo 0.001-0.002 % and 0.07-0.09 %, disk 0.0005-0.001 % and 0.05-0.07 %;
    # the thermopile's curve is no such polynomial (fitted within 2e-2): its disk 0.06 % but up to 5 % at grazing.
    fine = earth.cap_integrals(sun, nadir, altitude, table, nodes=(8, 8), rule="split")
    seen = fine > 1e-3 * np.pi
    tolerances = {"rings": {(0, 0): (8e-4, 8e-3), (1, 0): (8e-4, 8e-3), (0, 1): (2e-4, 5e-4), (1, 1): (2e-4, 5e-4),
                            (2, 1): (5e-3, 2e-2)},
                  "closed": {(0, 0): (3e-5, 1.5e-3), (1, 0): (4e-5, 1.2e-3), (0, 1): (1e-5, 1e-3),
                             (1, 1): (2e-5, 1.2e-3), (2, 1): (1.5e-3, 1e-1)}}
    for rule, limits in tolerances.items():
        rings = earth.cap_integrals(sun, nadir, altitude, table, rule=rule)
        for (d, k), (median, worst) in limits.items():
            error = np.abs(rings[d, k] - fine[d, k])[seen[d, k]] / fine[d, k][seen[d, k]]
            assert np.median(error) < median and error.max() < worst, (rule, d, k, np.median(error), error.max())
        assert np.all(rings[fine > 1e-9] > 0), rule
    fit = (np.linspace(0.0, 1.0, table.shape[0])[:, None] ** np.arange(1, 9)) @ earth._response_polynomial(table, 8)
    assert np.all(np.abs(fit - table)[:, :2].max(axis=0) < 1e-3)


@pytest.mark.parametrize("rule", ["rings", "closed"])
def test_rings_rule_shapes_symmetry_and_errors(rng, rule):
    sun = np.r_[random_unit_vectors(rng, 11), [[0.0, 0.0, 1.0]]]  # the last: the Sun at the zenith
    nadir = np.r_[random_unit_vectors(rng, 11), [[0.0, 0.0, -1.0]]]
    table = earth.response_table([lambda c: c, det.BPW21.angular_response])
    kernels = earth.cap_integrals(sun.reshape(3, 4, 3), nadir.reshape(3, 4, 3), 600.0, table, rule=rule)
    assert kernels.shape == (2, 2, 3, 4, 6) and np.all(np.isfinite(kernels))
    one = earth.cap_integrals(sun[5], nadir[5], 600.0, table, rule=rule)
    np.testing.assert_allclose(one, kernels[:, :, 1, 1], rtol=1e-6)
    # A rotation of the cube onto itself permutes the faces' kernels.
    turn = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    faces = [int(np.argmax(FACE_NORMALS @ (turn @ n))) for n in FACE_NORMALS]
    base = earth.cap_integrals(sun, nadir, np.full(12, 600.0), table, rule=rule)
    turned = earth.cap_integrals(sun @ turn.T, nadir @ turn.T, np.full(12, 600.0), table, rule=rule)
    np.testing.assert_allclose(turned[..., faces], base, rtol=1e-5, atol=1e-9)
    empty = earth.cap_integrals(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0) + 600.0, table, rule=rule)
    assert empty.shape == (2, 2, 0, 6)
    with pytest.raises(ValueError, match="per face"):
        earth.cap_quadrature(sun, nadir, 600.0, rule=rule)


def test_tabulated_rings_are_the_rings_rule_on_the_grid(rng):
    # A coarse grid (quick to build): the table's values at grid points are cap_integrals(..., rule="rings").
    from pilsencube.web.data import face_geometry

    table = earth.response_table([lambda c: c, det.BPW21.angular_response], size=65536)
    cap_table = earth.tabulate_cap_integrals(700.0, table, steps_deg=(5.0, 5.0, 15.0, 5.0), rule="rings")
    n = 60
    face = rng.choice(cap_table.face_deg, n)
    sun_angle, azimuth = rng.choice(cap_table.sun_deg, n), rng.choice(cap_table.azimuth_deg, n)
    sun, nadir = face_geometry(face, sun_angle, azimuth)
    exact = earth.cap_integrals(sun, nadir, np.full(n, 700.0), table, rule="rings")[:, :, :, 0]
    tabulated = earth.interpolate_cap_integrals(cap_table, sun, nadir)[:, :, :, 0]
    np.testing.assert_allclose(tabulated, exact, rtol=1e-5, atol=1e-6 * exact.max())
    with pytest.raises(ValueError, match="rule"):
        earth.tabulate_cap_integrals(700.0, table, rule="split")
