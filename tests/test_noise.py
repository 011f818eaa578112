import numpy as np
import pytest

from pilsencube import noise
from pilsencube import thesis_data as td
from pilsencube.constants import BOLTZMANN_J_K, ELEMENTARY_CHARGE_C
from pilsencube.electronics import THESIS_ELECTRONICS as T


def test_thesis_numbers():
    assert noise.noise_budget("BPW", convention="thesis")["total"] == pytest.approx(7.21e-6, rel=5e-3)
    budget = noise.noise_budget("EPD", convention="thesis", method="two_impedances")
    assert budget["total"] == pytest.approx(37.529e-6, rel=5e-3)
    assert noise.noise_budget("EPD", convention="thesis", method="nep")["total"] == pytest.approx(35.459e-6, rel=5e-3)
    assert noise.noise_budget("TPS", convention="thesis")["total"] == pytest.approx(8.3e-6, rel=5e-3)
    assert noise.thesis_snr_db(0.5852, 7.21e-6) == pytest.approx(104.2, abs=0.05)


def test_table_c2_recomputed():
    c2 = noise.table_c2_snr_db()
    assert set(c2) == set(td.C2_SNR_DB)
    for column, printed in td.C2_SNR_DB.items():
        diff = np.abs(c2[column] - np.array(printed))
        assert np.sum(diff <= 0.1) >= 16, column


def test_corrected_shot_and_quantization_terms_for_the_bpw():
    current, bw, r = 0.266e-3, T.bpw.preamp.bandwidth_hz, T.bpw.load_ohm
    b = noise.noise_budget("BPW", current)
    assert b["shot"] == pytest.approx(np.sqrt(2 * ELEMENTARY_CHARGE_C * current * np.pi / 2 * bw) * r, rel=0.02)
    assert b["adc_quantization"] == pytest.approx(2.5 / 4096 / np.sqrt(12) / T.bpw.preamp.gain, rel=0.02)
    for term in noise.TERMS + ("total",):
        assert b[term] >= 0


def test_corrected_budget_is_unit_consistent():
    # Every term scales as sqrt(bandwidth) (except the ADC's), and Johnson noise matches 4kTR.
    b = noise.noise_budget("BPW", 1e-4, temperature_K=300.0)
    enbw = np.pi / 2 * T.bpw.preamp.bandwidth_hz
    assert b["thermal"] == pytest.approx(np.sqrt(4 * BOLTZMANN_J_K * 300.0 * 2200.0 * enbw))
    assert b["amplifier_voltage"] == pytest.approx(18e-9 * np.sqrt(enbw))
    nep_as_voltage = 7.2e-14 * np.sqrt(enbw) * 0.34 * 2200.0
    assert b["detector"] == pytest.approx(nep_as_voltage)
    thesis = noise.noise_budget("BPW", convention="thesis")
    assert thesis["detector"] > 100 * nep_as_voltage  # the thesis's sqrt(NEP sqrt(BW)) is not a voltage


def test_thermopile_datasheet_noise_is_its_johnson_noise():
    johnson = np.sqrt(4 * BOLTZMANN_J_K * 298.15 * 100e3)
    assert johnson == pytest.approx(40e-9, rel=0.03)
    b = noise.noise_budget("TPS", temperature_K=298.15)
    assert b["detector"] == 0 and b["shot"] == 0
    noise_bandwidth_hz = np.pi / 2 * T.tps.preamp.bandwidth_hz
    assert b["thermal"] == pytest.approx(np.sqrt(4 * BOLTZMANN_J_K * 298.15 * 110e3 * noise_bandwidth_hz))


def test_averaging_with_and_without_dither():
    plain = noise.noise_budget("BPW", 1e-4, samples=16, dither=False)
    dithered = noise.noise_budget("BPW", 1e-4, samples=16, dither=True)
    single = noise.noise_budget("BPW", 1e-4, samples=1)
    q = plain["adc_quantization"]
    # Without dither the conversions of a steady input share their quantisation error: averaging helps less.
    assert plain["total"] > np.sqrt(plain["analog"] ** 2 + q**2) / 4
    # Dither (LSB/2 rms) is a variance of its own; with it the quantisation averages like noise (to 1e-4:
    # at LSB/2 of noise the quantisation error is not yet exactly uniform and independent).
    assert dithered["dither"] == pytest.approx(2.5 / 4096 / 2 / 4.3) and plain["dither"] == 0
    expected = np.sqrt(plain["analog"] ** 2 + dithered["dither"] ** 2 + q**2) / 4
    assert dithered["total"] == pytest.approx(expected, rel=1e-3)
    assert single["total"] == pytest.approx(single["single_sample"])


def test_budget_vectorises_over_current():
    b = noise.noise_budget("EPD", np.array([1e-7, 1e-6, 6e-6]))
    assert b["shot"].shape == (3,) and np.all(np.diff(b["shot"]) > 0)
    assert b["total"].shape == (3,)


def test_angle_uncertainty():
    angle = np.linspace(0, 80, 81)
    reading = np.cos(np.radians(angle))
    sigma = noise.angle_uncertainty_deg(angle, reading, 1e-3)
    expected = 1e-3 / (np.sin(np.radians(angle[5:-1])) * np.pi / 180)
    np.testing.assert_allclose(sigma[5:-1], expected, rtol=2e-3)
    assert sigma[0] > 1  # flat at normal incidence: large uncertainty


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(detector="XYZ"), "detector"),
        (dict(detector="BPW", convention="magic"), "convention"),
        (dict(detector="EPD", convention="thesis", method="guess"), "method"),
        (dict(detector="BPW", current_A=np.nan), "current_A"),
        (dict(detector="BPW", temperature_K=-1.0), "temperature_K"),
        (dict(detector="BPW", samples=0), "samples"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        noise.noise_budget(**kwargs)
