from collections.abc import Mapping, MutableMapping

import numpy as np
import pytest

from pilsencube import detectors as det
from pilsencube import thesis_data as td
from pilsencube.spectra import am0_spectrum


def test_epd_curve_meets_its_datasheet_facts():
    r = det.EPD365.spectral_response
    assert r(365e-9) == pytest.approx(0.07)
    assert r(245e-9) / 0.07 == pytest.approx(0.01, rel=1e-9)
    assert r(400e-9) / 0.07 == pytest.approx(0.01, rel=1e-9)
    lam = np.linspace(200e-9, 500e-9, 300001)
    above = lam[r(lam) >= 0.035]
    assert above[-1] - above[0] == pytest.approx(85e-9, abs=2e-12)


def test_bpw_curve_meets_its_datasheet_facts():
    r = det.BPW21.spectral_response
    assert r(550e-9) == pytest.approx(0.34)
    assert r(350e-9) == pytest.approx(0.034) and r(820e-9) == pytest.approx(0.034)


def test_tps_filter_meets_its_datasheet_facts():
    tau = det.TPS230.spectral_response
    assert tau(5.5e-6) == pytest.approx(0.05, abs=0.01)
    assert np.all(tau(np.linspace(1e-6, 5e-6, 50)) < 0.005)
    assert np.mean(tau(np.linspace(7.5e-6, 13.5e-6, 100))) > 0.77


@pytest.mark.parametrize("d, angle", [(det.EPD365, 50.0), (det.BPW21, 55.0), (det.TPS230, 40.0)])
def test_angular_responses(d, angle):
    assert d.relative_sensitivity(0.0) == pytest.approx(1.0)
    assert d.relative_sensitivity(angle) == pytest.approx(0.5, abs=1e-9)
    curve = d.relative_sensitivity(np.linspace(0, 120, 241))
    assert np.all(np.diff(curve) <= 1e-12)
    assert np.all(curve[180:] == 0)  # 90 deg and beyond


def test_tps_pchip_is_the_scripts_curve():
    np.testing.assert_allclose(det.thesis_tps_sensitivity(td.TPS_CURVE_ANGLE_DEG), td.TPS_CURVE_SENSITIVITY, atol=1e-15)


def test_normal_incidence_currents_near_table_c1():
    lam, e = am0_spectrum()
    epd = det.photocurrent_A(det.EPD365, lam, e)
    bpw = det.photocurrent_A(det.BPW21, lam, e)
    assert epd == pytest.approx(6.18e-6, rel=0.15)
    assert bpw == pytest.approx(1.17e-3, rel=0.15)


def test_photocurrent_rejects_a_thermopile():
    lam, e = am0_spectrum()
    with pytest.raises(ValueError, match="photodiode"):
        det.photocurrent_A(det.TPS230, lam, e)


def test_thesis_current_interpolates_table_c1():
    for key, column in td.C1_CURRENT_A.items():
        np.testing.assert_allclose(det.thesis_current_A(*key, td.C1_ANGLE_DEG), column)
    mid = det.thesis_current_A("EPD", "sun", 42.5)
    assert 2.29e-6 < mid < 3.09e-6
    assert det.thesis_current_A("BPW", "sun", 95.0) == 0
    assert np.isnan(det.thesis_current_A("BPW", "albedo", 95.0))
    with pytest.raises(ValueError, match="detector"):
        det.thesis_current_A("TPS", "sun", 0.0)


def test_table_c1_sun_columns_follow_the_tps_curve():
    # The evidence behind an erratum: C.1's Sun columns are 6.18 uA (1.17 mA) times the TPS's curve.
    angles = td.C1_ANGLE_DEG[:-1]
    for name in ("EPD", "BPW"):
        column = td.C1_CURRENT_A[(name, "sun")][:-1]
        ratio = column / column[0]
        assert np.max(np.abs(ratio - det.thesis_tps_sensitivity(angles))) < 0.04
        assert np.max(np.abs(ratio[7:] - det.relative_sensitivity_of(name, angles[7:]))) > 0.2


def test_scripts_d2_d3_reproduced():
    assert det.script_d2_earth_face_on_C() == pytest.approx(13.91, abs=0.01)
    assert det.script_d3_sun_face_on_C() == pytest.approx(-234.13, abs=0.01)


def test_script_d4_gives_the_kvatps_thresholds():
    angles, curve = det.script_d4_curve_C()
    np.testing.assert_allclose(curve[0:91:5], td.KVATPS_THRESHOLDS_C, atol=5e-5)
    assert curve[89] == pytest.approx(td.TVIS_EARTH_C, abs=0.05)  # -202.4 read off fig. 5.2
    # Symmetric about -0.5 deg, not 0: the 136-sample Earth and the 181-sample kernel are off by half a step.
    np.testing.assert_allclose(curve, curve[::-1])


def test_thesis_tps_with_the_sun():
    face_on = det.thesis_tps_temperature_C(180.0, 0.0)  # Earth behind, Sun face-on
    assert face_on == pytest.approx(det.script_d3_sun_face_on_C() + 0.15, abs=1e-6)  # D.4's -273 vs D.3's -273.15
    assert det.thesis_tps_temperature_C(0.0, 120.0) == pytest.approx(td.KVATPS_THRESHOLDS_C[0], abs=5e-5)


def test_tps_calibration_reproduces_the_datasheet_table():
    cal = det.tps_calibration()
    assert cal["max_abs_residual_V"] < 0.1e-3
    temperature = det.tps_apparent_temperature_C(td.TPS230_TABLE_OUTPUT_V)
    np.testing.assert_allclose(temperature, td.TPS230_TABLE_OBJECT_C, atol=5.0)
    # A full-field blackbody is read back at its own temperature.
    for t_c in (-100.0, 15.0, 80.0):
        output = det.tps_output_V(det.tps_band_radiance(t_c + 273.15))
        assert det.tps_apparent_temperature_C(output) == pytest.approx(t_c, abs=0.05)
    with pytest.raises(ValueError, match="25 deg C"):
        det.tps_calibration(300.0)


def _walk(value, path):
    """Every mapping, sequence and array reachable from ``value``, with its path."""
    yield path, value
    if isinstance(value, det.Detector):
        yield from _walk(value.datasheet, f"{path}.datasheet")
    elif isinstance(value, Mapping):
        for key, item in value.items():
            yield from _walk(item, f"{path}[{key!r}]")
    elif isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            yield from _walk(item, f"{path}[{i}]")


def test_module_tables_are_read_only():
    """The datasheet dicts, DETECTORS and the TPS grids cannot be written (issue 22: a caller's slip,
    ``det.EPD365.datasheet["peak_A_W"] = 1``, changed every later result of the session)."""
    tables = {name: value for name, value in vars(det).items()
              if name.lstrip("_").isupper() and isinstance(value, (Mapping, list, tuple, np.ndarray, det.Detector))}
    assert {"DETECTORS", "EPD365", "BPW21", "TPS230", "_TPS_WAVELENGTH_M", "_TPS_TEMPERATURE_K"} <= set(tables)
    seen = 0
    for name, table in tables.items():
        for path, value in _walk(table, name):
            seen += 1
            assert not isinstance(value, (dict, list, MutableMapping)), path
            if isinstance(value, Mapping):
                key = next(iter(value))
                before = value[key]
                with pytest.raises(TypeError):
                    value[key] = 0.0
                with pytest.raises((TypeError, AttributeError)):
                    value.pop(key)
                assert value[key] is before, path
            if isinstance(value, np.ndarray):
                assert not value.flags.writeable, path
                with pytest.raises(ValueError, match="read-only"):
                    value[0] = 0.0
    assert seen > 30
    assert det.EPD365.datasheet["peak_A_W"] == 0.07 and det.DETECTORS["epd"] is det.EPD365


def test_read_only_datasheets_still_copy_and_pickle():
    """Unlike a mappingproxy, the datasheets copy: deepcopy and asdict of a Detector (or of electronics holding
    one) work as before, and give the same values."""
    import copy
    import dataclasses
    import pickle

    from pilsencube.electronics import THESIS_ELECTRONICS

    copied = copy.deepcopy(THESIS_ELECTRONICS)
    assert dataclasses.asdict(copied).keys() == dataclasses.asdict(THESIS_ELECTRONICS).keys()
    sheet = copy.deepcopy(det.TPS230).datasheet
    assert sheet["responsivity_V_W"] == 42.0 and np.array_equal(sheet["table_output_V"], td.TPS230_TABLE_OUTPUT_V)
    assert dict(pickle.loads(pickle.dumps(det.BPW21.datasheet))) == dict(det.BPW21.datasheet)
    assert dict(det.TPS230.datasheet)["responsivity_V_W"] == 42.0
