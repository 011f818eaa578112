import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from traitlets import TraitError

import pilsencube as pc
from pilsencube import evaluate
from pilsencube.geometry import NADIR_REF, face_permutation
from pilsencube.widgets import SLIDERS, CubeExplorer, body_scene


@pytest.fixture
def explorer():
    ex = CubeExplorer(seed=1)
    yield ex
    matplotlib.pyplot.close(ex.figure)


def test_controls_are_the_documented_ones(explorer):
    assert set(explorer.controls) == set(SLIDERS) | {"model", "electronics", "method"}


def test_scene_follows_the_zyx_rotation(explorer):
    values = dict(sun_az_deg=70.0, sun_el_deg=-15.0, yaw_deg=33.0, pitch_deg=-20.0, roll_deg=110.0, altitude_km=800.0)
    for name, value in values.items():
        explorer.controls[name].value = value
    rot = Rotation.from_euler("ZYX", [33.0, -20.0, 110.0], degrees=True)
    np.testing.assert_allclose(explorer.scene.sun, rot.inv().apply(pc.azel_to_vector(70.0, -15.0)), atol=1e-12)
    np.testing.assert_allclose(explorer.scene.nadir, rot.inv().apply(np.array(NADIR_REF)), atol=1e-12)
    assert float(explorer.scene.altitude_km) == 800.0


def test_readings_and_estimate_match_the_api(explorer):
    for model in ("thesis", "physical"):
        for method in ("thesis", "vector", "least_squares"):
            explorer.controls["model"].value = model
            explorer.controls["method"].value = method
            explorer.controls["yaw_deg"].value = 57.0
            ref = pc.simulate(explorer.scene, model=model)
            np.testing.assert_array_equal(explorer.readings.bpw_A, ref.bpw_A)
            np.testing.assert_array_equal(explorer.readings.tps_C, ref.tps_C)
            est = pc.estimate(ref, method=method, model=model, altitude_km=explorer.controls["altitude_km"].value)
            np.testing.assert_array_equal(explorer.estimate.sun_az, est.sun_az)
            np.testing.assert_array_equal(explorer.estimate.earth_el, est.earth_el)


def test_the_estimator_is_told_the_altitude(explorer):
    explorer.controls["method"].value = "least_squares"
    for altitude in (300.0, 1500.0):
        explorer.controls["altitude_km"].value = altitude
        error = evaluate.angular_error_deg(explorer.estimate.earth_vector, explorer.scene.nadir)
        assert error < 0.01, altitude


def test_yaw_of_90_degrees_cycles_the_side_faces(explorer):
    explorer.controls["pitch_deg"].value = 0.0
    explorer.controls["roll_deg"].value = 0.0
    explorer.controls["yaw_deg"].value = 0.0
    before = explorer.readings
    explorer.controls["yaw_deg"].value = 90.0
    after = explorer.readings
    # Body vectors turn by -90 deg about Z: what face j read, face perm[j] reads now.
    perm = face_permutation(Rotation.from_euler("Z", -90, degrees=True).as_matrix().round())
    np.testing.assert_array_equal(perm, [3, 0, 1, 2, 4, 5])  # the side faces 1-4 cycle, 5 and 6 stay
    for field in ("epd_A", "bpw_A", "tps_C"):
        np.testing.assert_allclose(getattr(after, field)[perm], getattr(before, field), rtol=1e-6, atol=1e-15)


def test_out_of_range_values_are_impossible(explorer):
    explorer.controls["sun_el_deg"].value = 500.0
    assert explorer.controls["sun_el_deg"].value == 90.0  # the slider clamps
    explorer.controls["altitude_km"].value = -5.0
    assert explorer.controls["altitude_km"].value == SLIDERS["altitude_km"][0]
    with pytest.raises(TraitError):
        explorer.controls["model"].value = "magic"
    with pytest.raises(ValueError, match="unknown controls"):
        CubeExplorer(spin_deg=3.0)


def test_realistic_electronics(explorer):
    explorer.controls["model"].value = "physical"
    explorer.controls["electronics"].value = True
    ideal = pc.simulate(explorer.scene, model="physical")
    assert not np.allclose(explorer.readings.bpw_A, ideal.bpw_A)


def test_display_shows_codes_and_errors(explorer):
    explorer.controls["method"].value = "vector"
    text = explorer.code_text.get_text()
    assert "EPDsun" in text and "TPSalbedo" in text and "0x" in text
    assert "estimator: vector" in text and "Sun" in text and "Earth" in text  # the static figure shows the errors too
    assert "error" in explorer.text.value and "Sun" in explorer.text.value


def test_body_scene_matches_the_explorer():
    scene, rot = body_scene(10.0, 20.0, 30.0, 40.0, 50.0, 600.0)
    np.testing.assert_allclose(rot.apply(scene.nadir), NADIR_REF, atol=1e-12)
