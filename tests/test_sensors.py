"""The sensor head as data (pilsencube.sensors): built cubes, faults, the consider covariance, the hybrid bound."""
import numpy as np
import pytest

import pilsencube as pc
from pilsencube import evaluate, likelihood
from pilsencube.electronics import electronics_for
from pilsencube.evaluate import built_readings
from pilsencube.sensors import FAULT_KINDS, NOMINAL, SensorSet, Tolerances

ISSUE_TOLERANCES = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)


@pytest.fixture(scope="module")
def scenes():
    return evaluate.uniform_scenes(200, np.random.default_rng(3))


def test_default_sensor_set_is_bit_identical(scenes):
    electronics = electronics_for(pc.simulate(scenes))
    plain = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(2))
    told = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(2), sensors=SensorSet())
    for name in ("epd_A", "bpw_A", "tps_C"):
        assert np.array_equal(getattr(plain, name), getattr(told, name))
    a = pc.estimate(plain, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None)
    b = pc.estimate(plain, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None,
                    sensors=SensorSet())
    assert np.array_equal(a.sun_az, b.sun_az, equal_nan=True) and np.array_equal(a.earth_sigma_deg, b.earth_sigma_deg,
                                                                                 equal_nan=True)
    assert a.faulty is None
    few = pc.Scene(sun=scenes.sun[:20], nadir=scenes.nadir[:20])
    bound, again = evaluate.crlb(few), evaluate.crlb(few, sensors=SensorSet())
    assert np.array_equal(bound.covariance, again.covariance, equal_nan=True)
    assert SensorSet().is_nominal and NOMINAL.is_nominal


def test_per_channel_model_reproduces_the_designed_cube(scenes):
    # The general forward model (every channel on its own normal) on the designed values: the readings of
    # the six-face model to float rounding.
    nearly = SensorSet(scale=np.r_[np.ones(17), 1.0 + 1e-15])
    assert not nearly.is_nominal
    a, b = pc.simulate(scenes), pc.simulate(scenes, sensors=nearly)
    for name in ("epd_A", "bpw_A"):
        assert np.allclose(getattr(a, name), getattr(b, name), rtol=1e-12, atol=0)
    assert np.allclose(a.tps_C, b.tps_C, atol=1e-6)


def test_scale_offset_and_temperature_act_on_their_channel(scenes):
    base = pc.simulate(scenes)
    scale = np.ones(18)
    scale[7] = 1.1  # BPW on face 2
    offset = np.zeros(18)
    offset[0] = 1e-8  # EPD on face 1, A
    tempco = np.zeros(18)
    tempco[8] = 1e-3
    built = SensorSet(scale=scale, offset=offset, tempco_per_K=tempco)
    read = pc.simulate(scenes, sensors=built, cube_temperature_K=308.15)
    assert np.allclose(read.bpw_A[:, 1], 1.1 * base.bpw_A[:, 1], rtol=1e-12)
    assert np.allclose(read.epd_A[:, 0], base.epd_A[:, 0] + 1e-8, rtol=1e-12, atol=1e-20)
    assert np.allclose(read.bpw_A[:, 2], 1.01 * base.bpw_A[:, 2], rtol=1e-12)
    assert np.allclose(read.bpw_A[:, 3:], base.bpw_A[:, 3:], rtol=1e-12)


def test_a_tilted_detector_sees_the_sun_at_its_own_incidence():
    # Sun 30 deg from +X in the XZ plane, the Earth behind face 3 and dark (no albedo, 1 K).
    sun = [np.cos(np.radians(30)), 0.0, np.sin(np.radians(30))]
    scene = pc.Scene(sun=sun, nadir=[-1.0, 0.0, 0.0], albedo=0.0, earth_temperature_K=1.0)
    face_on = pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], albedo=0.0, earth_temperature_K=1.0))
    normals = np.tile(pc.FACE_NORMALS, (3, 1))
    normals[6] = sun  # the BPW of face 1 looks straight at the Sun
    read = pc.simulate(scene, sensors=SensorSet(normals=normals))
    assert read.bpw_A[0] == pytest.approx(face_on.bpw_A[0], rel=1e-6)
    assert read.epd_A[0] == pytest.approx(pc.simulate(scene).epd_A[0], rel=1e-12)
    # A response exponent of 1 multiplies the direct Sun by the cosine of incidence.
    exponent = np.zeros(18)
    exponent[6] = 1.0
    narrowed = pc.simulate(scene, sensors=SensorSet(exponent=exponent))
    assert narrowed.bpw_A[0] == pytest.approx(pc.simulate(scene).bpw_A[0] * np.cos(np.radians(30)), rel=1e-9)


def test_a_sensor_head_of_its_own():
    tetra = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    head = SensorSet.from_normals(tetra)
    assert head.n_faces == 4 and head.n_channels == 12 and not head.is_pilsencube_geometry
    assert head.channel_names[:2] == ("epd1", "epd2") and head.channel_names[-1] == "tps4"
    scene = pc.Scene(sun=tetra[0], nadir=-tetra[0], albedo=0.0, earth_temperature_K=1.0)
    read = pc.simulate(scene, sensors=head)
    assert read.epd_A.shape == (4,)
    face_on = pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], albedo=0.0, earth_temperature_K=1.0))
    assert read.bpw_A[0] == pytest.approx(face_on.bpw_A[0], rel=1e-6)
    assert read.bpw_A[1] == 0.0  # 109 deg away
    bound = evaluate.crlb(pc.Scene(sun=tetra[0], nadir=tetra[1]), sensors=head)
    assert np.isfinite(bound.sun_deg) and bound.sun_deg < 1.0
    with pytest.raises(ValueError, match="six faces"):
        pc.estimate(pc.simulate(pc.Scene(sun=[1, 0, 0], nadir=[0, 0, -1])), method="thesis", sensors=head)
    with pytest.raises(ValueError, match="six faces"):
        pc.estimate(pc.simulate(pc.Scene(sun=[1, 0, 0], nadir=[0, 0, -1])), method="onboard", sensors=head)
    with pytest.raises(ValueError, match="physical"):
        pc.simulate(scene, model="thesis", sensors=head)


def test_perturbed_draws_the_tolerances():
    rng = np.random.default_rng(7)
    tol = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)
    cubes = [NOMINAL.perturbed(tol, rng) for _ in range(400)]
    scale = np.array([c.scale for c in cubes])
    offset = np.array([c.offset for c in cubes])
    assert np.std(scale[:, :12]) == pytest.approx(0.02, rel=0.1)
    assert np.all(scale[:, 12:] == 1.0) and np.all(offset[:, :12] == 0.0)
    assert np.std(offset[:, 12:]) == pytest.approx(12.6e-6, rel=0.1)
    normals = np.array([c.normals for c in cubes])  # (400, 18, 3)
    # A face's three detectors tilt together; faces independently; rms tilt sqrt(2) x 1 deg.
    assert np.allclose(normals[:, 0], normals[:, 6]) and np.allclose(normals[:, 0], normals[:, 12])
    tilt = np.degrees(np.arccos(np.clip(np.einsum("cfk,fk->cf", normals[:, :6], pc.FACE_NORMALS), -1, 1)))
    assert np.sqrt(np.mean(tilt**2)) == pytest.approx(np.sqrt(2.0), rel=0.1)
    x_tilt = normals[:, 1, 0]  # face 2 (+Y) tilting along X, against face 4 (-Y)
    assert abs(np.corrcoef(x_tilt, normals[:, 3, 0])[0, 1]) < 0.2
    # The draws follow the generator: the same seed, the same cube.
    a = NOMINAL.perturbed(tol, np.random.default_rng(5))
    b = NOMINAL.perturbed(tol, np.random.default_rng(5))
    assert np.array_equal(a.normals, b.normals) and np.array_equal(a.scale, b.scale)


def test_tolerances_refuse_bad_values():
    with pytest.raises(ValueError, match="gain"):
        Tolerances(gain=-0.1)
    with pytest.raises(ValueError, match="alignment_deg"):
        Tolerances(alignment_deg=float("nan"))
    assert Tolerances.only(gain=0.01) == Tolerances(gain=0.01, alignment_deg=0.0, tps_offset_V=0.0, tps_gain=0.0)
    with pytest.raises(ValueError, match="tolerances"):
        NOMINAL.perturbed({"gain": 0.1}, np.random.default_rng(0))
    with pytest.raises(ValueError, match="faults"):
        SensorSet(faults=("broken",) * 18)
    with pytest.raises(ValueError, match="no channel"):
        NOMINAL.with_faults({"bpw9": "off"})


def test_tolerances_per_channel_mean_what_the_numbers_mean():
    # One rms per channel / per face, the same everywhere: the same cube, covariance and bound as the number.
    same = Tolerances.only(gain=np.full(12, 0.02), alignment_deg=np.full(6, 1.0), tps_offset_V=np.full(6, 12.6e-6))
    assert same != ISSUE_TOLERANCES and same.gain.shape == (12,) and not same.gain.flags.writeable
    assert Tolerances.only(gain=[0.01] * 12) == Tolerances.only(gain=np.full(12, 0.01))
    assert hash(Tolerances.only(gain=[0.01] * 12)) == hash(Tolerances.only(gain=np.full(12, 0.01)))
    assert isinstance(Tolerances(gain=np.float32(0.02)).gain, float)  # a number stays a number
    a, b = NOMINAL.perturbed(ISSUE_TOLERANCES, np.random.default_rng(3)), NOMINAL.perturbed(same,
                                                                                          np.random.default_rng(3))
    assert np.array_equal(a.normals, b.normals) and np.array_equal(a.scale, b.scale)
    assert np.array_equal(a.offset, b.offset)
    few = evaluate.uniform_scenes(12, np.random.default_rng(4))
    from pilsencube.sensors import hardware_covariance
    slopes = likelihood.hardware_derivatives(few, "physical", None, None, same)
    assert np.array_equal(hardware_covariance(slopes, same, NOMINAL),
                          hardware_covariance(slopes, ISSUE_TOLERANCES, NOMINAL))
    assert np.array_equal(evaluate.crlb(few, tolerances=same).covariance,
                          evaluate.crlb(few, tolerances=ISSUE_TOLERANCES).covariance, equal_nan=True)
    # Each channel its own: a gain of 0 leaves its channel exact, an aligned face stays on its normal.
    gains = np.r_[np.zeros(6), np.full(6, 0.05)]
    faces = np.r_[np.zeros(3), np.full(3, 2.0)]
    own = Tolerances.only(gain=gains, alignment_deg=faces, tps_gain=[0, 0, 0, 0, 0, 0.1])
    cubes = [NOMINAL.perturbed(own, np.random.default_rng(k)) for k in range(200)]
    scale = np.array([c.scale for c in cubes])
    assert np.all(scale[:, :6] == 1.0) and np.all(scale[:, 12:17] == 1.0)
    assert np.std(scale[:, 6:12]) == pytest.approx(0.05, rel=0.15)
    assert np.std(scale[:, 17]) == pytest.approx(0.1, rel=0.2)
    normals = np.array([c.normals for c in cubes])
    assert np.array_equal(normals[:, [0, 1, 2, 6, 7, 8, 12, 13, 14]], np.broadcast_to(
        NOMINAL.normals[[0, 1, 2, 6, 7, 8, 12, 13, 14]], (200, 9, 3)))
    tilt = np.degrees(np.arccos(np.clip(np.einsum("cfk,fk->cf", normals[:, 3:6], pc.FACE_NORMALS[3:]), -1, 1)))
    assert np.sqrt(np.mean(tilt**2)) == pytest.approx(2.0 * np.sqrt(2.0), rel=0.1)
    assert np.allclose(normals[:, 3], normals[:, 9])  # a face's detectors still tilt together
    # The covariance: a channel without an error adds nothing; one's own tilt is its own (diagonal).
    slopes = likelihood.hardware_derivatives(few, "physical", None, None, own)
    cov = hardware_covariance(slopes, own, NOMINAL)
    assert np.all(cov[:, [0, 1, 2, 12, 13, 14], :] == 0.0)  # EPD and TPS of the aligned faces 1-3
    off_diagonal = cov[:, 6:9, :] * (1.0 - np.eye(18)[6:9])
    assert np.all(off_diagonal == 0.0) and np.all(cov[:, [6, 7, 8], [6, 7, 8]] >= 0.0)  # BPW 1-3: own gain only
    assert np.any(cov[:, 9, 3] != 0.0)  # BPW 4 and EPD 4 share face 4's tilt
    alone = Tolerances.only(channel_alignment_deg=np.r_[np.zeros(17), 1.0])
    slopes = likelihood.hardware_derivatives(few, "physical", None, None, alone)
    cov = hardware_covariance(slopes, alone, NOMINAL)
    assert np.all(cov[:, :17, :] == 0.0) and np.all(cov[:, :, :17] == 0.0) and np.any(cov[:, 17, 17] > 0)
    built = NOMINAL.perturbed(Tolerances.only(channel_alignment_deg=1.0), np.random.default_rng(0))
    assert not np.allclose(built.normals[0], built.normals[6])  # each channel on its own
    # A worse channel widens the hybrid bound of the scenes it sees, and narrows none.
    worse = evaluate.crlb(few, tolerances=Tolerances.only(gain=np.r_[np.full(6, 0.02), np.full(6, 0.2)]))
    plain = evaluate.crlb(few, tolerances=Tolerances.only(gain=0.02))
    lit = np.isfinite(plain.sun_deg)
    assert np.all(worse.sun_deg[lit] >= plain.sun_deg[lit] * 0.999)
    assert np.any(worse.sun_deg[lit] > 1.2 * plain.sun_deg[lit])


def test_tolerances_refuse_bad_arrays_by_name():
    for name, bad in (("gain", [[0.01] * 12]), ("tps_offset_V", [1e-6, -1e-6]), ("alignment_deg", [1.0, np.nan]),
                      ("exponent", []), ("dark_A", "1e-9"), ("tps_gain", None), ("tempco_per_K", [True, False])):
        with pytest.raises(ValueError, match=f"Tolerances.{name}"):
            Tolerances(**{name: bad})
    for name, size in (("gain", 18), ("alignment_deg", 18), ("tps_offset_V", 12), ("channel_alignment_deg", 6)):
        wrong = Tolerances.only(**{name: np.full(size, 0.01)})
        with pytest.raises(ValueError, match=f"Tolerances.{name} has {size} values"):
            NOMINAL.perturbed(wrong, np.random.default_rng(0))
        with pytest.raises(ValueError, match=f"Tolerances.{name}"):
            evaluate.crlb(pc.Scene(sun=[1.0, 0.2, 0.3], nadir=[0.0, 0.0, -1.0]), tolerances=wrong)
    # A head of three faces takes its own lengths.
    head = SensorSet.from_normals(np.eye(3))
    rms = Tolerances.only(gain=np.arange(6) / 100, alignment_deg=[0.0, 1.0, 2.0]).for_channels(head)
    assert rms["scale"].tolist() == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.0, 0.0, 0.0]
    assert np.allclose(np.degrees(rms["face_tilt_rad"]), [0.0, 1.0, 2.0])


@pytest.mark.parametrize("with_noise", [False, True])
def test_faults(scenes, with_noise):
    electronics = electronics_for(pc.simulate(scenes)) if with_noise else None
    rng = np.random.default_rng(4)
    healthy = pc.simulate(scenes, noise=electronics, rng=np.random.default_rng(4) if with_noise else None)
    broken = NOMINAL.with_faults({"epd1": "off", "bpw2": "stuck_max", "tps3": "stuck_current", 13: ""})
    broken = broken.with_faults({"bpw4": "stuck_random", "epd5": "random"})
    read = pc.simulate(scenes, noise=electronics, rng=rng, sensors=broken)
    from pilsencube.scene import fault_levels
    zero, low, full = fault_levels(broken, electronics)
    assert np.all(read.epd_A[:, 0] == zero[0]) and np.all(read.bpw_A[:, 1] == pytest.approx(full[7]))
    assert np.all(read.tps_C[:, 2] == pytest.approx(healthy.tps_C[0, 2], abs=1e-6))
    held = read.bpw_A[:, 3]
    assert np.all(held == held[0]) and low[9] <= held[0] <= full[9]
    assert np.std(read.epd_A[:, 4]) > 0.1 * full[4] and np.all(read.epd_A[:, 4] <= full[4])
    assert np.array_equal(read.bpw_A[:, 2], healthy.bpw_A[:, 2])  # healthy channels untouched
    if not with_noise:
        with pytest.raises(ValueError, match="rng"):
            pc.simulate(scenes, sensors=broken)
    assert set(FAULT_KINDS) == {"off", "stuck_current", "stuck_max", "stuck_random", "random"}


def test_hybrid_bound_is_wider_than_the_bound_and_grows_with_the_tolerances(scenes):
    few = pc.Scene(sun=scenes.sun[:40], nadir=scenes.nadir[:40])
    electronics = electronics_for(pc.simulate(scenes))
    plain = evaluate.crlb(few, electronics=electronics)
    small = evaluate.crlb(few, electronics=electronics, tolerances=Tolerances.only(gain=0.005))
    large = evaluate.crlb(few, electronics=electronics, tolerances=Tolerances.only(gain=0.02))
    lit = np.isfinite(plain.sun_deg)
    assert np.all(small.sun_deg[lit] >= plain.sun_deg[lit] * 0.999)
    assert np.all(large.sun_deg[lit] >= small.sun_deg[lit] * 0.999)
    assert np.median(large.sun_deg[lit]) > 10 * np.median(plain.sun_deg[lit])
    # Gains alone: a Sun bound of a fraction of a degree (2 % on a cosine is ~1 deg at most).
    assert 0.1 < np.median(large.sun_deg[lit]) < 2.0


def test_built_readings_reads_each_block_with_its_own_cube():
    scenes = evaluate.uniform_scenes(12, np.random.default_rng(0))
    readings, cubes = built_readings(scenes, ISSUE_TOLERANCES, np.random.default_rng(1), cube_scenes=5)
    assert readings.bpw_A.shape == (12, 6) and len(cubes) == 3 and readings.model == "physical"
    assert not np.allclose(cubes[0].scale, cubes[1].scale)
    for k, rows in enumerate((slice(0, 5), slice(5, 10), slice(10, 12))):
        alone = pc.simulate(pc.Scene(sun=scenes.sun[rows], nadir=scenes.nadir[rows]), sensors=cubes[k])
        assert np.array_equal(readings.bpw_A[rows], alone.bpw_A) and np.array_equal(readings.tps_C[rows], alone.tps_C)
    # The cubes follow the generator, as SensorSet.perturbed draws them.
    first = NOMINAL.perturbed(ISSUE_TOLERANCES, np.random.default_rng(1))
    assert np.array_equal(first.scale, cubes[0].scale)
    # Any batch shape; with a circuit and faults, every cube has them.
    electronics = electronics_for(pc.simulate(scenes))
    grid, built = built_readings(scenes.reshape(3, 4), ISSUE_TOLERANCES, np.random.default_rng(2),
                                 electronics=electronics, cube_scenes=4, faults={"bpw1": "stuck_max"})
    assert grid.bpw_A.shape == (3, 4, 6) and all(c.faults[6] == "stuck_max" for c in built)
    assert np.ptp(grid.bpw_A[..., 0]) == 0.0 and grid.bpw_A[0, 0, 0] > np.max(grid.bpw_A[..., 1:])
    with pytest.raises(ValueError, match="cube_scenes"):
        built_readings(scenes, ISSUE_TOLERANCES, np.random.default_rng(1), cube_scenes=0)


@pytest.fixture(scope="module")
def built_study():
    rng = np.random.default_rng(21)
    electronics = electronics_for(pc.simulate(evaluate.uniform_scenes(500, np.random.default_rng(21))))
    scenes = evaluate.uniform_scenes(500, rng)
    readings, _ = built_readings(scenes, ISSUE_TOLERANCES, rng, electronics=electronics, cube_scenes=5)
    est = pc.estimate(readings, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None,
                      tolerances=ISSUE_TOLERANCES)
    return scenes, readings, electronics, est


def test_ml_with_tolerances_is_honest_on_built_cubes(built_study):
    scenes, readings, electronics, est = built_study
    plain = pc.estimate(readings, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None)
    lit = ~scenes.eclipsed
    # Told the nominal hardware only, ML rejects nearly every built cube; told the tolerances, nearly none.
    assert np.mean(np.isnan(plain.sun_az[lit])) > 0.9
    assert np.mean(np.isnan(est.sun_az[lit])) <= 0.01 and np.mean(np.isnan(est.earth_az)) <= 0.01
    for truth, vec, sigma, rows in ((scenes.sun, est.sun_vector, est.sun_sigma_deg, lit),
                                    (scenes.nadir, est.earth_vector, est.earth_sigma_deg, np.ones(len(lit), bool))):
        err = evaluate.angular_error_deg(vec, truth)[rows]
        sig = sigma[rows]
        ok = np.isfinite(err)
        assert 0.55 <= np.mean(err[ok] <= sig[ok]) <= 0.75
        assert np.mean(err[ok] <= 3 * sig[ok]) >= 0.98
    assert est.faulty.shape == (500, 18) and np.mean(est.faulty.any(axis=-1)) < 0.05


def test_a_faulty_channel_is_found_and_left_out():
    rng = np.random.default_rng(8)
    scenes = evaluate.uniform_scenes(40, rng)
    electronics = electronics_for(pc.simulate(scenes))
    cube = NOMINAL.perturbed(ISSUE_TOLERANCES, rng)
    read = pc.simulate(scenes, noise=electronics, rng=rng, sensors=cube.with_faults({"bpw1": "stuck_max"}))
    est = pc.estimate(read, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None,
                      tolerances=ISSUE_TOLERANCES)
    assert np.mean(est.faulty[:, 6]) >= 0.97
    err = evaluate.angular_error_deg(est.sun_vector, scenes.sun)[~scenes.eclipsed]
    assert np.nanmedian(err) < 1.5 and np.mean(np.isfinite(err)) > 0.95
    # Without rejection the same readings are unexplained nearly everywhere.
    stubborn = pc.estimate(read, method="ml", electronics=electronics, albedo=None, earth_temperature_K=None,
                           tolerances=ISSUE_TOLERANCES, reject_faults=False)
    assert np.mean(stubborn.consistent) < 0.1 and stubborn.faulty is None


def test_consider_whitening_whitens():
    rng = np.random.default_rng(2)
    scenes = evaluate.uniform_scenes(30, rng)
    electronics = electronics_for(pc.simulate(scenes))
    sigma = likelihood.measured_sigma(pc.simulate(scenes), electronics)
    derivatives = likelihood.hardware_derivatives(scenes, "physical", electronics, None, ISSUE_TOLERANCES)
    from pilsencube.sensors import hardware_covariance
    cov = hardware_covariance(derivatives, ISSUE_TOLERANCES, NOMINAL) + sigma[..., None] ** 2 * np.eye(18)
    w = likelihood.consider_whitening(sigma, derivatives, ISSUE_TOLERANCES, NOMINAL)
    assert np.allclose(w @ cov @ np.swapaxes(w, -1, -2), np.eye(18), atol=1e-8)
    removed = np.zeros((30, 18), bool)
    removed[:, 4] = True
    w2 = likelihood.consider_whitening(sigma, derivatives, ISSUE_TOLERANCES, NOMINAL, removed)
    assert np.all(w2[:, :, 4] == 0)
    # The gain derivative of a photodiode is its own reading: d reading / d relative scale.
    predicted = likelihood.predicted_measured(scenes, "physical", electronics)
    bright = predicted[:, 6:12] > 1e-5
    assert np.allclose(derivatives["scale"][:, 6:12][bright], predicted[:, 6:12][bright], rtol=1e-3)


def test_the_bound_without_a_channel_is_never_tighter():
    few = evaluate.uniform_scenes(40, np.random.default_rng(6))
    full = evaluate.crlb(few)
    assert np.allclose(evaluate.crlb(few, without=[]).sun_deg, full.sun_deg, rtol=1e-9, equal_nan=True)
    lit = np.isfinite(full.sun_deg)
    less = evaluate.crlb(few, without=[6, 7])  # the BPWs of faces 1 and 2
    assert np.all(less.sun_deg[lit] >= full.sun_deg[lit] * (1 - 1e-9))
    assert np.any(less.sun_deg[lit] > 1.01 * full.sun_deg[lit])
    mask = np.zeros((40, 18), dtype=bool)
    mask[:, [6, 7]] = True
    assert np.allclose(evaluate.crlb(few, without=mask).sun_deg, less.sun_deg, equal_nan=True)
