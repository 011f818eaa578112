import numpy as np
import pytest

import pilsencube as pc
from pilsencube import evaluate, orbit
from pilsencube.electronics import THESIS_ELECTRONICS
from pilsencube.geometry import angle_between_deg

NAN = np.nan
STUDY_KEYS = {"estimate", "eclipsed"} | {f"{body}_{k}" for body in ("sun", "earth")
                                         for k in ("error_deg", "az_error_deg", "el_error_deg", "true_az", "true_el")}


def _study(sun, earth, eclipsed):
    return {"sun_error_deg": np.array(sun, float), "earth_error_deg": np.array(earth, float),
            "eclipsed": np.array(eclipsed, bool)}


# ------------------------------------------------------------------ summary
def test_summary_of_a_hand_built_study():
    study = _study(sun=[0, 1, 2, 3, 4, NAN, 50, NAN], earth=[0, 1, 2, 3, 4, NAN, 50, NAN],
                   eclipsed=[0, 0, 0, 0, 0, 0, 1, 1])
    # The Sun: the six sunlit scenes only; five determined, 0...4 deg.
    sun = evaluate.summary(study, "sun")
    assert set(sun) == {"median", "p95", "max", "undetermined"}
    assert sun["median"] == 2.0
    assert sun["p95"] == pytest.approx(3.8, abs=1e-12)  # linear between 3 and 4 at 0.95 * 4
    assert sun["max"] == 4.0
    assert sun["undetermined"] == pytest.approx(1 / 6, abs=1e-15)
    # The Earth: every scene; six determined, 0...4 and 50 deg.
    earth = evaluate.summary(study, "earth")
    assert earth["median"] == 2.5
    assert earth["p95"] == pytest.approx(4 + 0.75 * 46, abs=1e-12)
    assert earth["max"] == 50.0
    assert earth["undetermined"] == 0.25


def test_summary_when_nothing_is_determined():
    study = _study(sun=[NAN, NAN, 7.0], earth=[NAN, NAN, NAN], eclipsed=[0, 0, 1])
    for body in ("sun", "earth"):
        s = evaluate.summary(study, body)
        assert np.isnan(s["median"]) and np.isnan(s["p95"]) and np.isnan(s["max"])
        assert s["undetermined"] == 1.0


def test_summary_with_every_scene_eclipsed_counts_no_sun():
    s = evaluate.summary(_study(sun=[1.0, 2.0], earth=[1.0, 2.0], eclipsed=[1, 1]), "sun")
    assert np.isnan(s["undetermined"]) and np.isnan(s["median"])


def test_summary_rejects_an_unknown_body():
    with pytest.raises(ValueError, match="body"):
        evaluate.summary(_study([1.0], [1.0], [0]), "moon")


# ------------------------------------------------------------------ angular error
def test_angular_error_is_the_one_geometry_implementation():
    assert evaluate.angular_error_deg is angle_between_deg
    est = np.array([[1.0, 0, 0], [0, 1.0, 0], [NAN, NAN, NAN], [np.sqrt(0.5), np.sqrt(0.5), 0]])
    true = np.array([[2.0, 0, 0], [0, 0, -3.0], [1.0, 0, 0], [1.0, 0, 0]])  # any length
    np.testing.assert_allclose(evaluate.angular_error_deg(est[[0, 1, 3]], true[[0, 1, 3]]), [0, 90, 45], atol=1e-12)
    assert np.isnan(evaluate.angular_error_deg(est[2], true[2]))
    assert evaluate.angular_error_deg([-1.0, 0, 0], [1.0, 0, 0]) == 180.0


# ------------------------------------------------------------------ the rules' exact geometry
@pytest.mark.parametrize("quadrant", [0.0, 90.0, 180.0, 270.0])
def test_exact_rules_give_the_azimuth_at_zero_elevation(quadrant):
    a = np.array([0.5, 10.0, 33.3, 45.0, 71.0, 89.5]) + quadrant
    az, el = evaluate.exact_rule_azel(pc.azel_to_vector(a, 0.0))
    np.testing.assert_allclose(az, a, atol=1e-9)
    np.testing.assert_allclose(el, 0.0, atol=1e-12)


def test_exact_rules_read_the_elevation_exactly(rng):
    v = rng.normal(size=(2000, 3))
    _, el = evaluate.exact_rule_azel(v)
    np.testing.assert_allclose(el, pc.vector_to_azel(v)[1], atol=1e-9)


def test_exact_rules_miss_the_azimuth_off_the_equator():
    # The thesis's own example: a direction equally between faces 3, 4 and 5 is at az 225, el 35.26.
    az, el = evaluate.exact_rule_azel([-1.0, -1.0, 1.0])
    beta = 90.0 - np.degrees(np.arccos(1 / np.sqrt(3)))  # 35.26 deg: 90 minus each face's incidence
    assert float(el) == pytest.approx(beta, abs=1e-9)  # the elevation is exact
    assert float(az) == pytest.approx(180.0 + beta, abs=1e-9)  # faces 3 and 4: 180 + beta(4), not 225
    error = evaluate.exact_rule_azimuth_error_deg([20.0, 20.0], [0.0, 60.0])
    assert abs(error[0]) < 1e-9
    assert abs(error[1]) > 5.0  # the cone around face 2's normal is not a meridian


# ------------------------------------------------------------------ error study
def test_error_study_keys_and_shapes(rng):
    scene = evaluate.uniform_scenes(12, rng)
    study = evaluate.error_study(scene, "thesis", "thesis", tables="published")
    assert set(study) == STUDY_KEYS
    for key in STUDY_KEYS - {"estimate"}:
        assert study[key].shape == (12,), key
    np.testing.assert_array_equal(study["eclipsed"], scene.eclipsed)
    np.testing.assert_allclose(study["sun_true_el"], pc.vector_to_azel(scene.sun)[1])


@pytest.mark.parametrize("model", ["physical", "thesis"])
def test_error_study_solves_a_trivial_scene_exactly(model):
    # Sun on face 5, the Earth below face 6: the faces 1-4 read alike, the vector estimator's
    # differences cancel exactly.
    scene = pc.Scene(sun=[[0, 0, 1.0]], nadir=[[0, 0, -1.0]])
    study = evaluate.error_study(scene, model, "vector")
    assert study["sun_error_deg"][0] == 0.0
    assert study["earth_error_deg"][0] == 0.0
    s = evaluate.summary(study, "earth")
    assert s == {"median": 0.0, "p95": 0.0, "max": 0.0, "undetermined": 0.0}


def test_error_study_tells_the_estimator_the_scene_unless_told_otherwise(rng):
    scene = evaluate.uniform_scenes(40, rng, altitude_km=1200.0)
    truth_told = evaluate.error_study(scene, "physical", "vector")
    readings = pc.simulate(scene, model="physical")
    direct = pc.estimate(readings, method="vector", altitude_km=1200.0, albedo=0.30, earth_temperature_K=288.0)
    np.testing.assert_array_equal(truth_told["estimate"].earth_el, direct.earth_el)
    np.testing.assert_array_equal(truth_told["estimate"].sun_az, direct.sun_az)
    misled = evaluate.error_study(scene, "physical", "vector", altitude_km=400.0)
    told_400 = pc.estimate(readings, method="vector", altitude_km=400.0)
    np.testing.assert_array_equal(misled["estimate"].earth_el, told_400.earth_el)
    assert not np.allclose(misled["earth_error_deg"], truth_told["earth_error_deg"])


def test_error_study_through_electronics_needs_and_uses_rng(rng):
    scene = evaluate.uniform_scenes(30, rng)
    with pytest.raises(ValueError, match="rng"):
        evaluate.error_study(scene, "physical", "vector", electronics=THESIS_ELECTRONICS)
    a = evaluate.error_study(scene, "physical", "vector", electronics=THESIS_ELECTRONICS, rng=np.random.default_rng(3))
    b = evaluate.error_study(scene, "physical", "vector", electronics=THESIS_ELECTRONICS, rng=np.random.default_rng(3))
    np.testing.assert_array_equal(a["earth_error_deg"], b["earth_error_deg"])
    ideal = evaluate.error_study(scene, "physical", "vector")
    assert not np.array_equal(a["earth_error_deg"], ideal["earth_error_deg"], equal_nan=True)


# ------------------------------------------------------------------ scenes
def test_fibonacci_sphere_is_unit_and_near_uniform(rng):
    n = 4000
    v = evaluate.fibonacci_sphere(n)
    assert v.shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(v, axis=-1), 1.0, atol=1e-12)
    assert np.linalg.norm(v.mean(axis=0)) < 1e-3
    # Any cap holds its share of the points: (1 - cos r) / 2 of the sphere.
    for axis in rng.normal(size=(20, 3)):
        axis /= np.linalg.norm(axis)
        for r_deg in (20.0, 60.0, 90.0):
            share = np.mean(v @ axis > np.cos(np.radians(r_deg)))
            assert share == pytest.approx((1 - np.cos(np.radians(r_deg))) / 2, abs=0.01)


@pytest.mark.parametrize("n", [0, -3, 2.5])
def test_fibonacci_sphere_rejects_bad_counts(n):
    with pytest.raises(ValueError):
        evaluate.fibonacci_sphere(n)


def test_uniform_scenes_are_seeded():
    a = evaluate.uniform_scenes(50, np.random.default_rng(5), altitude_km=700.0)
    b = evaluate.uniform_scenes(50, np.random.default_rng(5), altitude_km=700.0)
    np.testing.assert_array_equal(a.nadir, b.nadir)
    assert a.shape == (50,) and np.all(a.altitude_km == 700.0)


def test_estimator_table_and_assumption_study():
    from pilsencube.electronics import electronics_for

    rng = np.random.default_rng(3)
    scene = evaluate.uniform_scenes(40, rng)
    electronics = electronics_for(pc.simulate(scene))
    rows = evaluate.estimator_table(scene, electronics, methods=("vector", "ml"), rng=rng)
    assert [r["method"] for r in rows] == ["vector", "ml", "bound"]
    ml = rows[1]
    assert ml["sun"]["median"] < rows[0]["sun"]["median"] and ml["cost_x_forward"] > 0
    assert ml["sun_efficiency"] == pytest.approx(ml["sun"]["median"] / rows[2]["sun"]["median"])
    low, high = ml["earth_efficiency_ci"]
    assert low <= ml["earth_efficiency"] <= high
    bound = evaluate.crlb(scene, electronics=electronics)  # given, not computed again: the same table
    again = evaluate.estimator_table(scene, electronics, methods=("vector",), rng=np.random.default_rng(3),
                                     bound=bound)
    assert again[-1]["earth"]["median"] == rows[2]["earth"]["median"]
    with pytest.raises(ValueError, match="bound"):
        evaluate.estimator_table(evaluate.uniform_scenes(3, rng), electronics,
                                 methods=("vector",), rng=rng, bound=bound)
    with pytest.raises(ValueError, match="rng"):
        evaluate.estimator_table(scene, electronics)
    readings = pc.simulate(scene)
    study = evaluate.assumption_study(readings, scene, "least_squares", "albedo", [0.2, 0.3])
    assert study["earth"][1] < 0.01 < study["earth"][0]  # told the truth (0.30) it is exact, told 0.2 it is not
    assert study["earth_undetermined"] == [0.0, 0.0]


def test_median_ci_covers_the_median_as_often_as_it_says():
    rng = np.random.default_rng(8)
    hits = [low <= 0.0 <= high for low, high in (evaluate.median_ci(rng.normal(size=101)) for _ in range(400))]
    assert 0.93 <= np.mean(hits) <= 0.99  # 95 % nominal (at least 95 % exactly; 400 trials)
    low, high = evaluate.median_ci([np.nan, *range(1, 102)])
    assert low < 51 < high and high - low < 30  # NaN left out
    assert np.isnan(evaluate.median_ci([1.0, 2.0, 3.0])).all()  # too few for 95 %
    with pytest.raises(ValueError, match="level"):
        evaluate.median_ci([1.0, 2.0], level=1.5)


def test_orbit_pipeline_timing_times_every_stage_and_gets_the_attitude():
    o = orbit.example_orbit()
    t = orbit.time_range(o.epoch, 300.0, 1.0)
    run = evaluate.orbit_pipeline_timing(o, t, repeats=2)
    assert tuple(run["stages_s"]) == evaluate.ORBIT_STAGES and all(v > 0 for v in run["stages_s"].values())
    assert run["total_s"] == pytest.approx(sum(run["stages_s"].values()))
    assert run["ratio_to_simulate"] == pytest.approx(run["total_s"] / run["stages_s"]["simulate"])
    error = np.linalg.norm(run["attitude_error_deg"], axis=-1)
    assert run["samples"] == 300 and error.shape == (300,)
    lit = ~run["eclipsed"]
    assert lit.any() and np.nanmedian(error[lit]) < 0.5  # ideal readings, nadir pointing: the vector estimator
    with pytest.raises(ValueError, match="told_altitude"):
        evaluate.orbit_pipeline_timing(o, t[:5], told_altitude="median")


# ------------------------------------------------------------------ the real cube's error budget
def _budget_circuit(scenes):
    from pilsencube.electronics import electronics_for
    return electronics_for(pc.simulate(scenes))


def test_budget_sources_are_each_error_alone_then_all():
    from pilsencube.sensors import Tolerances
    tol = Tolerances.only(gain=0.02, alignment_deg=1.0, tps_offset_V=12.6e-6)
    sources = evaluate.budget_sources(tol)
    assert list(sources) == ["photodiode gains", "face alignment", "thermopile offsets", "all together"]
    assert sources["face alignment"] == Tolerances.only(alignment_deg=1.0) and sources["all together"] is tol
    with pytest.raises(ValueError, match="Tolerances"):
        evaluate.budget_sources({"gain": 0.02})


def test_error_budget_rows_against_the_hybrid_bound():
    from pilsencube.sensors import Tolerances
    scenes = evaluate.uniform_scenes(60, np.random.default_rng(4))
    circuit = _budget_circuit(scenes)
    rows = evaluate.error_budget(scenes, circuit, {"as designed": Tolerances.none(),
                                                   "gains": Tolerances.only(gain=0.02)},
                                 np.random.default_rng(5), methods=("ml", "ml_nominal", "vector"), cube_scenes=6)
    assert [(r["source"], r["method"]) for r in rows] == [(s, m) for s in ("as designed", "gains")
                                                          for m in ("ml", "ml_nominal", "vector")]
    by = {(r["source"], r["method"]): r for r in rows}
    designed, gains = by["as designed", "ml"], by["gains", "ml"]
    # As designed the bound is thousandths of a degree and ML sits at it; gains of 2 % widen it tenfold at least.
    assert designed["bound_sun"] < 0.02 and designed["sun"]["median"] < 2 * designed["bound_sun"]
    assert gains["bound_sun"] > 10 * designed["bound_sun"]
    # Told the nominal hardware, ML rejects the built cubes; told the tolerances, it keeps them, near the bound.
    assert by["gains", "ml_nominal"]["sun"]["undetermined"] > 0.5
    assert gains["sun"]["undetermined"] < 0.05 and gains["sun"]["median"] < 2 * gains["bound_sun"]
    assert 0.3 < gains["sun"]["within_1sigma"] <= 1.0 and gains["sun"]["within_3sigma"] > 0.9
    assert np.isnan(by["gains", "vector"]["sun"]["within_1sigma"])  # the vector estimator reports no sigma
    with pytest.raises(ValueError, match="methods"):
        evaluate.error_budget(scenes, circuit, {"x": Tolerances.none()}, np.random.default_rng(0), methods=("best",))
    with pytest.raises(ValueError, match="Tolerances"):
        evaluate.error_budget(scenes, circuit, {"x": 0.02}, np.random.default_rng(0), methods=("vector",))


def test_required_tolerance_finds_where_the_bound_crosses_the_target():
    from pilsencube.sensors import Tolerances
    scenes = evaluate.uniform_scenes(40, np.random.default_rng(6))
    circuit = _budget_circuit(scenes)
    scan = evaluate.required_tolerance(scenes, circuit, "alignment_deg", values=[0.01, 0.1, 1.0, 10.0])
    sun = scan["sun"]
    assert np.all(np.diff(sun["median_deg"]) > 0) and sun["floor_deg"] < sun["median_deg"][0]
    needed = sun["required"][1.0]
    assert 0.1 < needed < 10.0 and 0.01 < sun["required"][0.1] < needed
    # The bound at the value found is the target, to the log-log interpolation's accuracy.
    lit = ~scenes.eclipsed
    at = evaluate.crlb(scenes, electronics=circuit, tolerances=Tolerances.only(alignment_deg=needed))
    assert np.nanmedian(at.sun_deg[lit]) == pytest.approx(1.0, rel=0.25)
    # Thermopile offsets hardly move the Sun: no offset in the scan is too large for it.
    offsets = evaluate.required_tolerance(scenes, circuit, "tps_offset_V", values=[1e-6, 1e-4])
    assert offsets["sun"]["required"][1.0] == np.inf
    assert np.isnan(evaluate.required_tolerance(scenes, circuit, "gain", targets_deg=(1e-4,),
                                                values=[1e-3, 1e-2])["sun"]["required"][1e-4])
    with pytest.raises(ValueError, match="field"):
        evaluate.required_tolerance(scenes, circuit, "colour")
    with pytest.raises(ValueError, match="increasing"):
        evaluate.required_tolerance(scenes, circuit, "gain", values=[0.02, 0.01])


def test_fault_study_finds_a_stuck_channel():
    from pilsencube.sensors import Tolerances
    scenes = evaluate.uniform_scenes(12, np.random.default_rng(7))
    study = evaluate.fault_study(scenes, _budget_circuit(scenes), Tolerances.only(gain=0.02), "bpw1",
                                 np.random.default_rng(8), kinds=["stuck_max"])
    assert study["channel"] == 6 and study["cube"].faults[6] == ""
    row = study["kinds"]["stuck_max"]
    assert row["moved"] > 0.9 and row["detected"] > 0.9
    # Without the search the fit does not explain the readings and says so; with it, the Sun is found.
    assert row["unsearched_sun"]["undetermined"] > 0.5 > row["sun"]["undetermined"]
    assert np.isfinite(row["bound_sun"]) and row["sun"]["median"] < 3 * row["bound_sun"]
