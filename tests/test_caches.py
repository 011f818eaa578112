"""Every table the package caches and hands out is read-only: plotting it in other units cannot corrupt it."""
import numpy as np
import pytest

import pilsencube as pc
from pilsencube import detectors as det
from pilsencube import quantize
from pilsencube.earth import response_table
from pilsencube.spectra import am0_spectrum


def _arrays(value):
    if isinstance(value, np.ndarray):
        yield value
    elif isinstance(value, (tuple, list)):
        for item in value:
            yield from _arrays(item)


@pytest.mark.parametrize("model", ["thesis", "physical"])
def test_model_curves_are_read_only(model):
    curves = quantize.model_curves(model)
    before = {key: np.array(values[1]) for key, values in curves.items()}
    for key, (angle, values) in curves.items():
        with pytest.raises(ValueError, match="read-only"):
            values *= 1e6  # the case: plotting in µA
        with pytest.raises(ValueError, match="read-only"):
            angle[0] = 1.0
    with pytest.raises(TypeError):
        curves["tps"] = None
    for key, values in before.items():
        np.testing.assert_array_equal(quantize.model_curves(model)[key][1], values)


def test_quantizer_tables_are_read_only():
    for tables in (quantize.THESIS_QUANTIZERS, quantize.quantizers_for("physical", altitude_km=900.0)):
        with pytest.raises(TypeError):
            tables["tps"] = None
        for q in tables.values():
            with pytest.raises(ValueError, match="read-only"):
                q.thresholds[0] = 0.0


@pytest.mark.parametrize("cached", [lambda: am0_spectrum(), lambda: det.script_d4_curve_C(),
                                    lambda: response_table([lambda c: c]), lambda: pc.FACE_NORMALS])
def test_cached_arrays_are_read_only(cached):
    arrays = list(_arrays(cached()))
    assert arrays
    for a in arrays:
        assert not a.flags.writeable


def test_cached_cap_table_is_read_only():
    from pilsencube.scene import _photodiode_cap_table

    table = _photodiode_cap_table(600.0)
    for a in (table.sun_deg, table.face_deg, table.azimuth_deg, table.albedo):
        assert not a.flags.writeable


def test_cached_mappings_are_read_only():
    with pytest.raises(TypeError):
        det.tps_calibration()["gain"] = 2.0
