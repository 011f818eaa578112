import numpy as np
import pytest

from pilsencube import spectra
from pilsencube.constants import SOLAR_CONSTANT_W_M2, STEFAN_BOLTZMANN_W_M2_K4, SUN_TEMPERATURE_K


@pytest.mark.parametrize("temperature", [3.0, 288.0, 1000.0, 5772.0])
def test_planck_integrates_to_stefan_boltzmann(temperature):
    lam = np.geomspace(1e-3, 1e3, 200001) * (2.898e-3 / temperature)  # around the peak, wide
    total = np.pi * np.trapezoid(spectra.planck_radiance(lam, temperature), lam)
    assert total == pytest.approx(STEFAN_BOLTZMANN_W_M2_K4 * temperature**4, rel=1e-6)


@pytest.mark.parametrize("temperature", [288.0, 5772.0])
def test_wien_peak(temperature):
    lam = np.linspace(0.5, 2.0, 300001) * 2.8977719e-3 / temperature
    peak = lam[np.argmax(spectra.planck_radiance(lam, temperature))]
    assert peak == pytest.approx(spectra.wien_peak_wavelength_m(temperature), rel=1e-5)
    assert spectra.wien_peak_wavelength_m(288.0) == pytest.approx(10.06e-6, rel=1e-3)  # the thesis's "near 10 um"


def test_band_fraction_matches_numerical_integral():
    t, lo, hi = 5772.0, 400e-9, 750e-9
    lam = np.linspace(lo, hi, 20001)
    numeric = np.pi * np.trapezoid(spectra.planck_radiance(lam, t), lam)
    assert spectra.blackbody_band_exitance(lo, hi, t) == pytest.approx(numeric, rel=1e-7)
    assert spectra.blackbody_fraction_below(1e-3, t) == pytest.approx(1.0, abs=1e-9)
    assert spectra.blackbody_fraction_below(1e-8, t) == pytest.approx(0.0, abs=1e-12)


def test_sun_band_split_near_the_thesis_rough_numbers():
    # Ch. 2: ~10 % UV, ~40 % visible, ~50 % IR (a rough split; a blackbody gives 12/37/51 %-ish).
    lam, e = spectra.am0_spectrum()
    total = spectra.integrate_spectrum(lam, e)
    uv = spectra.integrate_spectrum(lam, e, upper_m=400e-9) / total
    vis = spectra.integrate_spectrum(lam, e, 400e-9, 750e-9) / total
    assert 0.05 < uv < 0.12 and 0.35 < vis < 0.50 and 0.40 < 1 - uv - vis < 0.60


def test_am0_total_is_the_solar_constant_and_continuous():
    lam, e = spectra.am0_spectrum()
    assert np.all(np.diff(lam) > 0)
    assert np.trapezoid(e, lam) == pytest.approx(SOLAR_CONSTANT_W_M2, rel=1e-12)
    prov = spectra.am0_provenance()
    assert prov["total_W_m2"] == pytest.approx(1361.0)
    assert 1340 < prov["table_integral_W_m2"] < 1355  # G173's 280-4000 nm part
    assert 0.99 < prov["calibration_scale"] < 1.0
    for edge in (280e-9, 4000e-9):
        i = np.searchsorted(lam, edge)
        assert e[i - 1] / e[i] == pytest.approx(1.0, rel=0.15)  # no step at the joins


def test_solar_blackbody_total():
    lam = np.geomspace(50e-9, 1e-3, 100001)
    total = np.trapezoid(spectra.solar_blackbody_irradiance(lam, SUN_TEMPERATURE_K), lam)
    assert total == pytest.approx(1361, rel=0.005)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan])
def test_bad_inputs_raise(bad):
    with pytest.raises(ValueError, match="temperature_K"):
        spectra.planck_radiance(1e-6, bad)
    with pytest.raises(ValueError, match="wavelength_m"):
        spectra.planck_radiance(bad, 300.0)


@pytest.mark.parametrize("lambda_t_um_k", [1000.0, 2898.0, 7195.0, 14500.0, 50000.0])
def test_band_fraction_on_both_sides_of_the_series_switch(lambda_t_um_k):
    t = 5772.0
    upper = lambda_t_um_k * 1e-6 / t
    lam = np.geomspace(1e-9, upper, 400001)
    numeric = np.pi * np.trapezoid(spectra.planck_radiance(lam, t), lam) / spectra.stefan_boltzmann_exitance(t)
    assert spectra.blackbody_fraction_below(upper, t) == pytest.approx(numeric, abs=1e-8)
