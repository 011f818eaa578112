"""Blackbody radiation and the extraterrestrial (AM0) solar spectrum.

Wavelengths are in metres and spectral quantities per metre of wavelength (SI) throughout;
multiply by 1e-9 for "per nm".
"""
from functools import lru_cache

import numpy as np

from .constants import (
    BOLTZMANN_J_K,
    PLANCK_J_S,
    SOLAR_CONSTANT_THESIS_W_M2,
    SOLAR_CONSTANT_W_M2,
    SPEED_OF_LIGHT_M_S,
    STEFAN_BOLTZMANN_W_M2_K4,
    SUN_SOLID_ANGLE_SR,
    SUN_TEMPERATURE_K,
)

_C1 = 2.0 * PLANCK_J_S * SPEED_OF_LIGHT_M_S**2  # W m^2 / sr
_C2 = PLANCK_J_S * SPEED_OF_LIGHT_M_S / BOLTZMANN_J_K  # m K
#: Wien's displacement constant b = hc / (k x), x the root of x = 5 (1 - exp(-x)), m K.
WIEN_B_M_K = _C2 / 4.965114231744276


def _check_positive(name, value):
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name} must be finite and > 0")
    return arr


def planck_radiance(wavelength_m, temperature_K):
    """Planck's law: spectral radiance of a blackbody.

    Parameters
    ----------
    wavelength_m : array_like
        Wavelength, m (> 0).
    temperature_K : array_like
        Temperature, K (> 0). Broadcast against ``wavelength_m``.

    Returns
    -------
    ndarray
        Spectral radiance B(lambda, T), W m^-2 sr^-1 m^-1, the broadcast shape of the two inputs.

    Raises
    ------
    ValueError
        If a wavelength or temperature is not finite and > 0.

    References
    ----------
    Karel 2013, appendix A.1 (fig. A.1 plots this for the Sun and the Earth).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{float(pc.spectra.planck_radiance(500e-9, 5772.0)):.3e} W m^-2 sr^-1 m^-1"
    '2.624e+13 W m^-2 sr^-1 m^-1'
    >>> pc.spectra.planck_radiance([400e-9, 500e-9, 600e-9], [[288.0], [5772.0]]).shape
    (2, 3)
    """
    lam = _check_positive("wavelength_m", wavelength_m)
    t = _check_positive("temperature_K", temperature_K)
    with np.errstate(over="ignore"):
        return _C1 / lam**5 / np.expm1(_C2 / (lam * t))


def stefan_boltzmann_exitance(temperature_K):
    """Total exitance of a blackbody, sigma T^4, W/m^2.

    Parameters
    ----------
    temperature_K : float or array_like
        Temperature, K (> 0).

    Returns
    -------
    ndarray
        Exitance, W/m^2, the shape of ``temperature_K``.

    Raises
    ------
    ValueError
        If a temperature is not finite and > 0.

    References
    ----------
    Karel 2013, ch. 2 (the Sun's effective temperature from its exitance).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{float(pc.spectra.stefan_boltzmann_exitance(288.0)):.1f} W/m^2"
    '390.1 W/m^2'
    """
    return STEFAN_BOLTZMANN_W_M2_K4 * _check_positive("temperature_K", temperature_K) ** 4


def wien_peak_wavelength_m(temperature_K):
    """Wavelength of the maximum of B(lambda, T), m (Wien's displacement law).

    Parameters
    ----------
    temperature_K : float or array_like
        Temperature, K (> 0).

    Returns
    -------
    ndarray
        ``WIEN_B_M_K / T``, m, the shape of ``temperature_K``.

    Raises
    ------
    ValueError
        If a temperature is not finite and > 0.

    References
    ----------
    Karel 2013, ch. 2: peaks near 0.5 um for the Sun and 10 um for the Earth.

    Examples
    --------
    >>> import pilsencube as pc
    >>> sun, earth = pc.spectra.wien_peak_wavelength_m([5772.0, 288.0])
    >>> f"Sun {sun * 1e9:.0f} nm, Earth {earth * 1e6:.2f} um"
    'Sun 502 nm, Earth 10.06 um'
    """
    return WIEN_B_M_K / _check_positive("temperature_K", temperature_K)


def blackbody_fraction_below(wavelength_m, temperature_K):
    """Fraction of a blackbody's total exitance emitted below ``wavelength_m``.

    With x = hc / (lambda k T): for x >= 1 the series F = 15/pi^4 sum_n e^{-n x}/n (x^3 + 3x^2/n +
    6x/n^2 + 6/n^3) (30 terms); its complement 1 - F = 15/pi^4 x^3 (1/3 - x/8 + x^2/60 -
    x^4/5040 + x^6/272160 - x^8/13305600) for x < 1. Both better than 1e-9.

    Parameters
    ----------
    wavelength_m : float or array_like
        Wavelength, m (> 0).
    temperature_K : float or array_like
        Temperature, K (> 0). Broadcast against ``wavelength_m``.

    Returns
    -------
    ndarray
        Fraction in [0, 1] (dimensionless), the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        If a wavelength or temperature is not finite and > 0.

    Examples
    --------
    A quarter of a blackbody's power lies below its Wien peak:

    >>> import pilsencube as pc
    >>> peak = pc.spectra.wien_peak_wavelength_m(5772.0)
    >>> round(float(pc.spectra.blackbody_fraction_below(peak, 5772.0)), 3)
    0.25
    """
    x = _C2 / (_check_positive("wavelength_m", wavelength_m) * _check_positive("temperature_K", temperature_K))
    n = np.arange(1, 31).reshape((-1,) + (1,) * np.ndim(x))
    xs = np.maximum(x, 1.0)  # the exponential series only where it converges fast
    large = 15.0 / np.pi**4 * (np.exp(-n * xs) / n * (xs**3 + 3 * xs**2 / n + 6 * xs / n**2 + 6 / n**3)).sum(axis=0)
    small = 1.0 - 15.0 / np.pi**4 * x**3 * (1 / 3 - x / 8 + x**2 / 60 - x**4 / 5040 + x**6 / 272160 - x**8 / 13305600)
    return np.where(x >= 1.0, large, small)


def blackbody_band_exitance(lower_m, upper_m, temperature_K):
    """Exitance of a blackbody between two wavelengths, W/m^2 (pi times the band radiance).

    Parameters
    ----------
    lower_m, upper_m : float or array_like
        Band limits, m (> 0).
    temperature_K : float or array_like
        Temperature, K (> 0). All three broadcast.

    Returns
    -------
    ndarray
        Exitance in the band, W/m^2: ``(F(upper) - F(lower)) sigma T^4`` with F
        :func:`blackbody_fraction_below`.

    Raises
    ------
    ValueError
        If a wavelength or temperature is not finite and > 0.

    References
    ----------
    Karel 2013, ch. 2: the Sun's rough split into UV, visible (400-750 nm) and IR.

    Examples
    --------
    The visible band's share of a 5772 K blackbody:

    >>> import pilsencube as pc
    >>> band = pc.spectra.blackbody_band_exitance(400e-9, 750e-9, 5772.0)
    >>> f"{float(band / pc.spectra.stefan_boltzmann_exitance(5772.0)):.1%}"
    '41.6%'
    """
    frac = blackbody_fraction_below(upper_m, temperature_K) - blackbody_fraction_below(lower_m, temperature_K)
    return frac * stefan_boltzmann_exitance(temperature_K)


def integrate_spectrum(wavelength_m, spectral_values, lower_m=None, upper_m=None):
    """Trapezoidal integral of a tabulated spectrum over wavelength, optionally within a band.

    Parameters
    ----------
    wavelength_m : array_like, shape (K,)
        Increasing wavelengths, m.
    spectral_values : array_like, shape (..., K)
        Spectral quantity per metre of wavelength (e.g. W m^-2 m^-1).
    lower_m, upper_m : float, optional
        Band limits, m; samples outside are dropped (no interpolation at the edges).

    Returns
    -------
    ndarray, shape (...)
        The integral, in the spectral quantity's unit times metres (e.g. W m^-2).

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> lam = np.linspace(0.0, 1.0, 11)
    >>> float(pc.spectra.integrate_spectrum(lam, 2 * lam)), float(pc.spectra.integrate_spectrum(lam, 2 * lam, 0.5))
    (1.0, 0.75)
    """
    lam = np.asarray(wavelength_m, dtype=float)
    values = np.asarray(spectral_values, dtype=float)
    keep = np.ones(lam.shape, dtype=bool)
    if lower_m is not None:
        keep &= lam >= lower_m
    if upper_m is not None:
        keep &= lam <= upper_m
    return np.trapezoid(values[..., keep], lam[keep], axis=-1)


def solar_blackbody_irradiance(wavelength_m, temperature_K=SUN_TEMPERATURE_K):
    """Spectral irradiance at 1 AU of a blackbody Sun, W m^-2 m^-1 (B times the Sun's solid angle).

    Parameters
    ----------
    wavelength_m : float or array_like
        Wavelength, m (> 0).
    temperature_K : float, optional
        The Sun's temperature, K (default :data:`pilsencube.constants.SUN_TEMPERATURE_K`, 5772 K).

    Returns
    -------
    ndarray
        ``B(lambda, T) * SUN_SOLID_ANGLE_SR``, W m^-2 m^-1, the shape of ``wavelength_m``.

    Raises
    ------
    ValueError
        If a wavelength or the temperature is not finite and > 0.

    References
    ----------
    Karel 2013, ch. 2 and appendix A.1: the Sun as a blackbody of 5780-5800 K.

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{float(pc.spectra.solar_blackbody_irradiance(500e-9)) * 1e-9:.2f} W m^-2 nm^-1"
    '1.78 W m^-2 nm^-1'
    """
    return planck_radiance(wavelength_m, temperature_K) * SUN_SOLID_ANGLE_SR


@lru_cache(maxsize=1)
def _am0_cached():
    from pvlib.spectrum import get_reference_spectra

    g173 = get_reference_spectra(standard="ASTM G173-03")["extraterrestrial"]
    lam_mid = g173.index.to_numpy(dtype=float) * 1e-9
    e_mid = g173.to_numpy(dtype=float) * 1e9  # W m^-2 nm^-1 -> W m^-2 m^-1
    lam_low = np.arange(120.0, 280.0, 0.5) * 1e-9
    lam_high = np.geomspace(4005e-9, 1e-3, 800)
    # Each blackbody tail is scaled to meet the table at its edge, so the spectrum is continuous;
    # then the whole spectrum is scaled once so it integrates to the solar constant. That scale is
    # how the TSI itself was revised from ~1366 to 1361 W/m^2: an absolute-calibration change.
    low_scale = e_mid[0] / solar_blackbody_irradiance(lam_mid[0])
    high_scale = e_mid[-1] / solar_blackbody_irradiance(lam_mid[-1])
    lam = np.concatenate([lam_low, lam_mid, lam_high])
    unscaled = np.concatenate(
        [low_scale * solar_blackbody_irradiance(lam_low), e_mid, high_scale * solar_blackbody_irradiance(lam_high)]
    )
    unscaled_total = np.trapezoid(unscaled, lam)
    irradiance = unscaled * (SOLAR_CONSTANT_W_M2 / unscaled_total)
    lam.setflags(write=False)
    irradiance.setflags(write=False)
    facts = {
        "table_integral_W_m2": float(np.trapezoid(e_mid, lam_mid)),
        "tail_scale_uv": float(low_scale),
        "tail_scale_ir": float(high_scale),
        "extended_total_W_m2": float(unscaled_total),
        "calibration_scale": float(SOLAR_CONSTANT_W_M2 / unscaled_total),
    }
    return lam, irradiance, facts


def am0_spectrum():
    """The extraterrestrial solar spectrum at 1 AU used by the package.

    ASTM G173-03's extraterrestrial column (280-4000 nm, from pvlib) extended below 280 nm (down
    to 120 nm) and above 4000 nm (up to 1 mm) by a 5772 K blackbody seen through the Sun's solid
    angle, each tail scaled to join the table continuously; the whole spectrum is then scaled by
    one factor (~0.997, see :func:`am0_provenance`) so it integrates to today's solar constant,
    1361 W/m^2. The thesis used ASTM E-490 with 1366 W/m^2 (Karel 2013, ch. 2).

    Returns
    -------
    wavelength_m : ndarray, shape (K,)
        Increasing wavelengths, m, from 120 nm to 1 mm (read-only).
    irradiance_W_m2_m : ndarray, shape (K,)
        Spectral irradiance on a surface normal to the Sun, W m^-2 m^-1 (read-only).

    References
    ----------
    ASTM G173-03, *Standard Tables for Reference Solar Spectral Irradiances*; ASTM E-490, the thesis's AM0
    spectrum; G. Kopp and J. L. Lean (2011), *A new, lower value of total solar irradiance*, Geophys. Res.
    Lett. 38, L01706, the solar constant. Karel 2013, ch. 2.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> lam, irradiance = pc.spectra.am0_spectrum()
    >>> lam.shape == irradiance.shape
    True
    >>> f"{lam[0] * 1e9:.0f} nm to {lam[-1] * 1e3:.0f} mm, {np.trapezoid(irradiance, lam):.1f} W/m^2"
    '120 nm to 1 mm, 1361.0 W/m^2'
    """
    lam, irradiance, _ = _am0_cached()
    return lam, irradiance


def am0_provenance():
    """How :func:`am0_spectrum` was built: a dict of the numbers involved and a sentence.

    Returns
    -------
    dict
        ``source`` (str), ``table_range_nm`` (nm, nm), ``table_integral_W_m2`` (the table alone, W/m^2),
        ``tail_scale_uv`` and ``tail_scale_ir`` (the blackbody tails' scale factors), ``extended_total_W_m2``
        (before the calibration, W/m^2), ``calibration_scale`` (the one factor applied),
        ``tail_blackbody_K``, ``total_W_m2``, ``solar_constant_W_m2``, ``solar_constant_thesis_W_m2``
        (W/m^2) and ``note`` (str).

    Examples
    --------
    >>> import pilsencube as pc
    >>> facts = pc.spectra.am0_provenance()
    >>> round(facts["calibration_scale"], 3), round(facts["total_W_m2"], 1), facts["solar_constant_thesis_W_m2"]
    (0.998, 1361.0, 1366.0)
    """
    lam, irradiance, facts = _am0_cached()
    return {
        "source": "ASTM G173-03 extraterrestrial column (pvlib.spectrum.get_reference_spectra)",
        "table_range_nm": (280.0, 4000.0),
        **facts,
        "tail_blackbody_K": SUN_TEMPERATURE_K,
        "total_W_m2": float(np.trapezoid(irradiance, lam)),
        "solar_constant_W_m2": SOLAR_CONSTANT_W_M2,
        "solar_constant_thesis_W_m2": SOLAR_CONSTANT_THESIS_W_M2,
        "note": "Blackbody tails joined continuously below 280 nm and above 4000 nm; the whole spectrum "
        "scaled to 1361 W/m^2 (Kopp & Lean 2011) where the thesis used 1366 W/m^2.",
    }
