"""The three detectors on every face: EPD-365 (UV), BPW 21 (visible), TPS 230 (IR thermopile).

Each is a :class:`Detector`: spectral response, angular response, area and the datasheet facts the
curves were built from (Karel 2013, ch. 3 and appendix B). The spectral curves are constructions,
not digitised datasheet plots: each docstring says how and what it assumes.
"""
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType
from typing import Callable, Mapping

import numpy as np
from scipy.interpolate import PchipInterpolator

from . import thesis_data as td
from .constants import ZERO_CELSIUS_K
from .spectra import integrate_spectrum, planck_radiance


@dataclass(frozen=True)
class Detector:
    """A radiation detector on a face of the cube.

    Attributes
    ----------
    name : str
        The part's name as its datasheet gives it.
    kind : {"photodiode", "thermopile"}
        A photodiode gives a current, a thermopile a voltage.
    area_m2 : float
        Active (photodiode) or sensitive (thermopile) area, m^2.
    spectral_response : callable
        wavelength_m -> responsivity in A/W (photodiode) or filter transmittance (thermopile).
    angular_response : callable
        cosine of the angle of incidence -> relative sensitivity to a collimated beam, 1 at normal
        incidence, 0 at and beyond 90 deg.
    datasheet : mapping
        The datasheet facts (SI units) the curves were built from.

    References
    ----------
    Karel 2013, ch. 3 and appendix B (the datasheets of the EPD-365, BPW 21 and TPS 230).

    Examples
    --------
    The package's three detectors are instances; a new one needs its curves and area:

    >>> import pilsencube as pc
    >>> epd = pc.detectors.EPD365
    >>> epd.name, epd.kind, f"{epd.area_m2 * 1e6:.1f} mm^2"
    ('EPD-365-0-1.4', 'photodiode', '1.2 mm^2')
    >>> flat = pc.detectors.Detector("flat", "photodiode", 1e-6, lambda lam: 0.5 + 0 * lam,
    ...                              pc.detectors.cosine_power_response(60.0))
    >>> round(float(flat.relative_sensitivity(60.0)), 3)
    0.5
    """

    name: str
    kind: str
    area_m2: float
    spectral_response: Callable[[np.ndarray], np.ndarray]
    angular_response: Callable[[np.ndarray], np.ndarray]
    datasheet: Mapping = field(default_factory=dict)

    def relative_sensitivity(self, incidence_deg):
        """Angular response at ``incidence_deg`` (degrees from the face normal); 0 from 90 deg on.

        Parameters
        ----------
        incidence_deg : float or array_like
            Angle of incidence of a collimated beam from the face normal, deg.

        Returns
        -------
        ndarray
            Relative sensitivity (1 at normal incidence, dimensionless), the shape of ``incidence_deg``.

        Examples
        --------
        >>> import pilsencube as pc
        >>> pc.detectors.EPD365.relative_sensitivity([0.0, 50.0, 90.0]).round(3).tolist()
        [1.0, 0.5, 0.0]
        """
        angle = np.asarray(incidence_deg, dtype=float)
        return np.where(angle >= 90.0, 0.0, self.angular_response(np.cos(np.radians(angle))))

    def band_response(self, wavelength_m, spectral_irradiance):
        """integral of response(lambda) * E(lambda) d lambda: A/m^2 (photodiode), W/m^2 (thermopile).

        Parameters
        ----------
        wavelength_m : array_like, shape (K,)
            Increasing wavelengths, m.
        spectral_irradiance : array_like, shape (..., K)
            Spectral irradiance on a surface normal to the beam, W m^-2 m^-1.

        Returns
        -------
        ndarray, shape (...)
            Current density, A/m^2 (photodiode), or filtered irradiance, W/m^2 (thermopile), at normal
            incidence.

        References
        ----------
        Karel 2013, eq. (3.1): the sum of E(lambda) S(lambda) d lambda.

        Examples
        --------
        The BPW 21 in the AM0 Sun:

        >>> import pilsencube as pc
        >>> lam, irradiance = pc.spectra.am0_spectrum()
        >>> f"{float(pc.detectors.BPW21.band_response(lam, irradiance)):.1f} A/m^2"
        '155.9 A/m^2'
        """
        return integrate_spectrum(wavelength_m, self.spectral_response(np.asarray(wavelength_m)) * spectral_irradiance)


class _Datasheet(Mapping):
    """A read-only mapping (no item assignment), which, unlike ``types.MappingProxyType``, copies and
    pickles: ``copy.deepcopy`` and ``dataclasses.asdict`` of a Detector, or of electronics holding one, work."""

    __slots__ = ("_items",)

    def __init__(self, items=()):
        self._items = dict(items)

    def __getitem__(self, key):
        return self._items[key]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __repr__(self):
        return f"{type(self).__name__}({self._items!r})"

    def __reduce__(self):
        return type(self), (self._items,)


def cosine_power_response(half_sensitivity_deg):
    """Angular response cos(theta)^n with n set so that it is 0.5 at ``half_sensitivity_deg``.

    Used for the photodiodes, whose datasheets give one point of the curve: a cos^n law is the usual
    form for a chip behind a window (the cosine of projection times the window's falloff).

    Parameters
    ----------
    half_sensitivity_deg : float
        Angle of incidence at which the response is 0.5, deg (0 < angle < 90).

    Returns
    -------
    callable
        ``response(cos_incidence)`` -> ``clip(cos, 0, 1) ** n``, an ndarray of the input's shape; the
        exponent n is its attribute ``exponent``.

    References
    ----------
    The EPD-365's 50 deg acceptance angle and the BPW 21's 55 deg half angle (Karel 2013, appendix B).

    Examples
    --------
    >>> import pilsencube as pc
    >>> response = pc.detectors.cosine_power_response(50.0)
    >>> round(float(response.exponent), 3), response([1.0, 0.0, -0.5]).tolist()
    (1.568, [1.0, 0.0, 0.0])
    """
    exponent = np.log(0.5) / np.log(np.cos(np.radians(half_sensitivity_deg)))

    def response(cos_incidence):
        c = np.clip(np.asarray(cos_incidence, dtype=float), 0.0, 1.0)
        return c**exponent

    response.exponent = exponent
    return response


def thesis_tps_sensitivity(angle_deg):
    """The TPS angular sensitivity of scripts D.2-D.4: pchip through the thesis's 11 points.

    Parameters
    ----------
    angle_deg : float or array_like
        Angle from the face normal, deg, in [-90, 90].

    Returns
    -------
    ndarray
        Relative sensitivity (1 at 0 deg), the shape of ``angle_deg``; NaN outside [-90, 90] deg.

    References
    ----------
    Karel 2013, scripts D.2-D.4 (the points are :data:`pilsencube.thesis_data.TPS_CURVE_ANGLE_DEG` and
    :data:`pilsencube.thesis_data.TPS_CURVE_SENSITIVITY`).

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.detectors.thesis_tps_sensitivity([0.0, 40.0, 100.0]).tolist()
    [1.0, 0.5, nan]
    """
    return _tps_pchip()(np.asarray(angle_deg, dtype=float))


@lru_cache(maxsize=1)
def _tps_pchip():
    return PchipInterpolator(td.TPS_CURVE_ANGLE_DEG, td.TPS_CURVE_SENSITIVITY, extrapolate=False)


def _tps_angular_response(cos_incidence):
    c = np.clip(np.asarray(cos_incidence, dtype=float), 0.0, 1.0)
    return np.nan_to_num(_tps_pchip()(np.degrees(np.arccos(c))))


def _skewed_peak(peak_m, peak_value, left_m, right_m, left_level, exponent):
    """peak_value * exp(-(|lambda - peak| / w)^p), w set by where the curve falls to ``left_level``."""
    scale = np.log(1.0 / left_level) ** (1.0 / exponent)
    w_left, w_right = (peak_m - left_m) / scale, (right_m - peak_m) / scale

    def response(wavelength_m):
        lam = np.asarray(wavelength_m, dtype=float)
        w = np.where(lam < peak_m, w_left, w_right)
        return peak_value * np.exp(-(np.abs(lam - peak_m) / w) ** exponent)

    return response


def _epd_exponent():
    # 1 % points at 245 and 400 nm, 50 % full width 85 nm: with one exponent p for both sides,
    # (ln 2 / ln 100)^(1/p) * (400 - 245) = 85.
    return np.log(np.log(2) / np.log(100)) / np.log(85.0 / 155.0)


EPD365 = Detector(
    name="EPD-365-0-1.4",
    kind="photodiode",
    area_m2=1.2e-6,
    spectral_response=_skewed_peak(365e-9, 0.07, 245e-9, 400e-9, 0.01, _epd_exponent()),
    angular_response=cosine_power_response(50.0),
    datasheet=_Datasheet({"peak_m": 365e-9, "peak_A_W": 0.07, "range_1pct_m": (245e-9, 400e-9),
                          "fwhm_m": 85e-9, "acceptance_50pct_deg": 50.0, "shunt_ohm": (150e9, 200e9),
                          "nep_W_rtHz": 1.8e-14, "capacitance_F": 250e-12}),
)
"""EPD-365 (Epigap, GaP Schottky + UG-11). Spectral response: a peak of 0.07 A/W at 365 nm with
generalised-Gaussian flanks ``exp(-(|d|/w)^p)``, one exponent p (~3.2) for both sides, widths set so the
curve is 1 % at 245 and 400 nm and its 50 % width is 85 nm (the three datasheet facts). Angular
response cos^n, 50 % at the 50 deg acceptance angle."""

BPW21 = Detector(
    name="BPW 21",
    kind="photodiode",
    area_m2=7.34e-6,
    spectral_response=_skewed_peak(550e-9, 0.34, 350e-9, 820e-9, 0.10, 2.0),
    angular_response=cosine_power_response(55.0),
    datasheet=_Datasheet({"peak_m": 550e-9, "peak_A_W": 0.34, "range_10pct_m": (350e-9, 820e-9),
                          "half_angle_deg": 55.0, "area_thesis_m2": 7.5e-6, "nep_W_rtHz": 7.2e-14,
                          "capacitance_F": 580e-12, "voc_V_1000lx": 0.4}),
)
"""BPW 21 (Siemens/Osram, V(lambda)-adapted Si). Spectral response: 0.34 A/W at 550 nm, Gaussian flanks
set to 10 % at 350 and 820 nm (the datasheet's range); no 50 % points are given, so the Gaussian
shape is the assumption. Area 7.34 mm^2 (datasheet; the thesis uses 7.5). Angular response cos^n,
50 % at the +-55 deg half angle."""


def _tps_filter(wavelength_m):
    """Long-pass filter: logistic cut-on, 5 % at 5.5 um and < 0.5 % below 5 um, plateau 0.80
    (datasheet: > 77 % over 7.5-13.5 um); assumed roll-off at 16 um (silicon multiphonon
    absorption; the datasheet's curve is not legible in the seed)."""
    um = np.asarray(wavelength_m, dtype=float) * 1e6
    with np.errstate(over="ignore"):
        return 0.80 / (1.0 + np.exp(-(um - 6.04) / 0.2)) / (1.0 + np.exp((um - 16.0) / 0.5))


TPS230 = Detector(
    name="TPS 230",
    kind="thermopile",
    area_m2=0.2e-6,
    spectral_response=_tps_filter,
    angular_response=_tps_angular_response,
    datasheet=_Datasheet({"responsivity_V_W": 42.0, "noise_V_rtHz": 40e-9, "fov_50pct_deg": 82.0,
                          "resistance_ohm": (85e3, 135e3), "time_constant_s": 15e-3, "cut_on_m": 5.5e-6,
                          "table_object_C": td.TPS230_TABLE_OBJECT_C,
                          "table_output_V": td.TPS230_TABLE_OUTPUT_V}),
)
"""TPS 230 (PerkinElmer thermopile, 5.5 um long-pass). Spectral response: the filter transmittance
of ``_tps_filter`` (the absorber is taken as black). Angular response: the thesis's pchip curve
(scripts D.2-D.4), 0.5 at 40 deg, consistent with the datasheet's 82 deg FOV at 50 %."""

#: The three detectors by their short names, ``"epd"``, ``"bpw"`` and ``"tps"`` (read-only, as are their
#: datasheets: a caller's slip would change every later result of the session).
DETECTORS = MappingProxyType({"epd": EPD365, "bpw": BPW21, "tps": TPS230})


def relative_sensitivity_of(name, incidence_deg):
    """Datasheet angular response of detector ``"EPD"``, ``"BPW"`` or ``"TPS"`` at ``incidence_deg``.

    Parameters
    ----------
    name : {"EPD", "BPW", "TPS"}
        The detector (any case).
    incidence_deg : float or array_like
        Angle of incidence from the face normal, deg.

    Returns
    -------
    ndarray
        Relative sensitivity (1 at normal incidence), the shape of ``incidence_deg``.

    Raises
    ------
    ValueError
        If ``name`` is not one of the three detectors.

    Examples
    --------
    >>> import pilsencube as pc
    >>> round(float(pc.detectors.relative_sensitivity_of("BPW", 55.0)), 3)
    0.5
    """
    key = str(name).lower()
    if key not in DETECTORS:
        raise ValueError(f"unknown detector {name!r}; expected one of EPD, BPW, TPS")
    return DETECTORS[key].relative_sensitivity(incidence_deg)


# ---------------------------------------------------------------- photocurrents, eq. (3.1)/(3.2)

def photocurrent_A(detector, wavelength_m, spectral_irradiance, incidence_deg=0.0):
    """Photocurrent of a collimated beam, Karel 2013 eq. (3.1).

    Parameters
    ----------
    detector : Detector
        A photodiode.
    wavelength_m, spectral_irradiance : array_like
        The beam's spectrum, W m^-2 m^-1 on a surface normal to it.
    incidence_deg : array_like
        Angle from the face normal, deg.

    Returns
    -------
    ndarray
        I = S_rel(phi) * A * integral E(lambda) S(lambda) d lambda, A, the shape of ``incidence_deg``
        (and of the spectrum's leading axes).

    Raises
    ------
    ValueError
        If ``detector`` is not a photodiode.

    References
    ----------
    Karel 2013, eq. (3.1) and Table C.1 (after Kandimala 2012).

    Examples
    --------
    The EPD-365 face-on to the AM0 Sun (Table C.1: 6.18 uA):

    >>> import pilsencube as pc
    >>> lam, irradiance = pc.spectra.am0_spectrum()
    >>> f"{float(pc.detectors.photocurrent_A(pc.detectors.EPD365, lam, irradiance)) * 1e6:.2f} uA"
    '6.25 uA'
    """
    if detector.kind != "photodiode":
        raise ValueError(f"detector must be a photodiode, got {detector.kind} {detector.name!r}")
    return (detector.relative_sensitivity(incidence_deg) * detector.area_m2
            * detector.band_response(wavelength_m, spectral_irradiance))


def thesis_current_A(detector, source, incidence_deg):
    """Table C.1's current at any angle: pchip between its 5 deg rows (the ``model="thesis"`` path).

    Parameters
    ----------
    detector : {"EPD", "BPW"}
        The photodiode (any case).
    source : {"sun", "albedo"}
        The Table C.1 column: the Sun, or the sunlit Earth (albedo).
    incidence_deg : array_like
        For "sun", the Sun's angle from the face normal; for "albedo", the face's angle from nadir.
        Values past 90 deg return 0 for the Sun (the table ends at 0 A) and NaN for albedo, which
        the caller continues (see :func:`pilsencube.scene.simulate`).

    Returns
    -------
    ndarray
        Current, A, the shape of ``incidence_deg``.

    Raises
    ------
    ValueError
        If there is no Table C.1 column for ``detector`` and ``source``.

    References
    ----------
    Karel 2013, Table C.1 (after Kandimala 2012).

    Examples
    --------
    >>> import pilsencube as pc
    >>> current = pc.detectors.thesis_current_A("EPD", "sun", [0.0, 40.0, 42.5, 95.0])
    >>> [f"{i * 1e6:.2f}" for i in current]  # uA
    ['6.18', '3.09', '2.69', '0.00']
    >>> pc.detectors.thesis_current_A("BPW", "albedo", 95.0).tolist()
    nan
    """
    key = (str(detector).upper(), str(source).lower())
    if key not in td.C1_CURRENT_A:
        raise ValueError(f"no Table C.1 column for detector={detector!r}, source={source!r}")
    interp = _c1_pchip(key)
    angle = np.asarray(incidence_deg, dtype=float)
    value = interp(np.clip(angle, 0.0, 90.0))
    if key[1] == "sun":
        return np.where(angle >= 90.0, 0.0, value)
    return np.where(angle > 90.0, np.nan, value)


@lru_cache(maxsize=None)
def _c1_pchip(key):
    return PchipInterpolator(td.C1_ANGLE_DEG, td.C1_CURRENT_A[key])


# ---------------------------------------------------------------- thermopile: thesis scripts D.2-D.4

def script_d2_earth_face_on_C():
    """Script D.2 run literally: the Earth seen face-on by the TPS, deg C (thesis: 13.91).

    Sensitivity sampled at 2.5 deg steps from 2.5 to 90 deg (``pos + i*5`` on a 0.5 deg grid,
    MATLAB 1-based), each sample counted twice (both sides); the first 27 (to 67.5 deg) see the
    Earth at 288.15 K, the rest space at 3 K; the 0 deg sample adds weight 1 to the Earth.

    Returns
    -------
    float
        The apparent temperature, deg C.

    References
    ----------
    Karel 2013, script D.2 and eq. (3.3).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{pc.detectors.script_d2_earth_face_on_C():.2f} deg C"
    '13.91 deg C'
    """
    grid = np.arange(-90.0, 90.0001, 0.5)
    sens = thesis_tps_sensitivity(grid)
    pos = int(np.argmax(sens))
    samples = sens[pos + 5 * np.arange(1, 37)]
    earth, space, total = 2 * samples[:27].sum(), 2 * samples[27:].sum(), 2 * samples.sum()
    return td.D2_EARTH_K * (1 + earth) / (1 + total) + td.SCRIPT_SPACE_K * space / (1 + total) - ZERO_CELSIUS_K


def _d3_space_weight():
    grid = np.arange(-90.0, 90.0001, 0.5)
    return 2 * thesis_tps_sensitivity(grid)[:180].sum()


def script_d3_sun_face_on_C():
    """Script D.3 run literally: the Sun (5780 K, weight 1) seen face-on, deg C (thesis: -234.13).

    Returns
    -------
    float
        The apparent temperature, deg C.

    References
    ----------
    Karel 2013, script D.3 and eq. (3.3).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{pc.detectors.script_d3_sun_face_on_C():.2f} deg C"
    '-234.13 deg C'
    """
    weight = _d3_space_weight()
    return td.D3_SUN_K / (1 + weight) + td.SCRIPT_SPACE_K * weight / (1 + weight) - ZERO_CELSIUS_K


@lru_cache(maxsize=1)
def script_d4_curve_C():
    """Script D.4 run literally: apparent TPS temperature vs the face's angle from nadir.

    Returns
    -------
    angle_deg : ndarray, shape (360,)
        0, 1, ..., 359 deg (``H(i)`` of the script is the angle ``i - 1``).
    temperature_C : ndarray, shape (360,)
        The Earth spans 136 deg (288 K) on a 360-sample ring of 3 K; the pchip sensitivity (1 deg
        steps) is slid round it and normalised by its sum; the script subtracts 273 (not 273.15).
        The curve is symmetric about -0.5 deg, not 0 (136 Earth samples against a 181-sample
        kernel), so ``H(0) = H(359)``: a half-degree offset the thesis's thresholds inherit.
        Both arrays are read-only (the result is cached).

    References
    ----------
    Karel 2013, script D.4 and fig. 5.2; its values at 0, 5, ..., 90 deg are the quantiser ``kvatps``
    (appendix D.6.5).

    Examples
    --------
    >>> import pilsencube as pc
    >>> angle, temperature = pc.detectors.script_d4_curve_C()
    >>> angle.shape, f"{temperature[0]:.4f} deg C at 0 deg, {temperature[90]:.1f} deg C at 90 deg"
    ((360,), '13.7843 deg C at 0 deg, -205.7 deg C at 90 deg')
    """
    sens = thesis_tps_sensitivity(np.arange(-90.0, 91.0))
    kernel = np.concatenate([np.zeros(89), sens, np.zeros(90)])
    ring = np.concatenate([np.full(112, td.SCRIPT_SPACE_K), np.full(136, td.D4_EARTH_K),
                           np.full(112, td.SCRIPT_SPACE_K)])
    shifts = np.arange(1, 361)
    index = (np.arange(360)[None, :] - shifts[:, None]) % 360
    temperature = kernel[index] @ ring / sens.sum() - 273.0
    angle = np.arange(360.0)
    for a in (angle, temperature):
        a.setflags(write=False)
    return angle, temperature


def thesis_tps_temperature_C(earth_angle_deg, sun_angle_deg=None):
    """The thesis's TPS model (eq. 3.3): apparent temperature, deg C.

    Parameters
    ----------
    earth_angle_deg : array_like
        Angle between the face normal and nadir, deg in [0, 180]; linear between D.4's 1 deg samples.
    sun_angle_deg : array_like, optional
        Sun's angle from the face normal, deg; omit (or NaN) when the Sun is hidden. The Sun adds
        D.3's weighting: (5780 K - 3 K) * s(angle) / (1 + sum of D.3's space weights).

    Returns
    -------
    ndarray
        Apparent temperature, deg C, the broadcast shape of the inputs.

    References
    ----------
    Karel 2013, eq. (3.3), scripts D.3-D.4.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.detectors.thesis_tps_temperature_C([0.0, 90.0]), 2).tolist()  # the Sun hidden
    [13.78, -205.7]
    >>> round(float(pc.detectors.thesis_tps_temperature_C(90.0, sun_angle_deg=0.0)), 2)  # the Sun face-on
    -169.68
    """
    angles, curve = script_d4_curve_C()
    theta = np.asarray(earth_angle_deg, dtype=float)
    temperature = np.interp(theta, angles, curve)
    return temperature if sun_angle_deg is None else temperature + thesis_tps_sun_K(sun_angle_deg)


def thesis_tps_sun_K(sun_angle_deg):
    """What the Sun adds to the thesis's TPS temperature (eq. 3.3 with D.3's weighting), K; 0 for NaN.

    ``(5780 K - 3 K) * s(angle) / (1 + sum of D.3's space weights)``, whatever the Earth gives.

    Parameters
    ----------
    sun_angle_deg : float or array_like
        The Sun's angle from the face normal, deg; NaN when the Sun is hidden.

    Returns
    -------
    ndarray
        Temperature added, K, the shape of ``sun_angle_deg``; 0 where NaN or beyond 90 deg.

    References
    ----------
    Karel 2013, eq. (3.3) and script D.3.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.detectors.thesis_tps_sun_K([0.0, np.nan]), 2).tolist()
    [36.02, 0.0]
    """
    sun = np.nan_to_num(thesis_tps_sensitivity(np.asarray(sun_angle_deg, dtype=float)))
    return (td.D3_SUN_K - td.SCRIPT_SPACE_K) * sun / (1 + _d3_space_weight())


# ---------------------------------------------------------------- thermopile: radiometric model

_TPS_WAVELENGTH_M = np.geomspace(3e-6, 200e-6, 1500)
_TPS_TEMPERATURE_K = np.arange(1.0, 2001.0, 1.0)
for _grid in (_TPS_WAVELENGTH_M, _TPS_TEMPERATURE_K):
    _grid.setflags(write=False)
del _grid


@lru_cache(maxsize=1)
def _tps_band_radiance_table():
    """integral tau(lambda) B(lambda, T) d lambda on a 1 K grid, W m^-2 sr^-1."""
    tau = TPS230.spectral_response(_TPS_WAVELENGTH_M)
    radiance = planck_radiance(_TPS_WAVELENGTH_M[None, :], _TPS_TEMPERATURE_K[:, None])
    table = np.trapezoid(tau * radiance, _TPS_WAVELENGTH_M, axis=-1)
    table.setflags(write=False)
    return table


def tps_band_radiance(temperature_K):
    """Filtered blackbody radiance seen by the TPS, integral tau B(T) d lambda, W m^-2 sr^-1.

    Parameters
    ----------
    temperature_K : float or array_like
        Blackbody temperature, K, within 1-2000 K (linear between 1 K steps of a table).

    Returns
    -------
    ndarray
        Band radiance through the TPS 230's filter, W m^-2 sr^-1, the shape of ``temperature_K``.

    Raises
    ------
    ValueError
        If a temperature is not finite or outside 1-2000 K.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.detectors.tps_band_radiance([288.0, 298.15]), 2).tolist()  # W m^-2 sr^-1
    [54.13, 64.01]
    """
    t = np.asarray(temperature_K, dtype=float)
    if np.any(t < _TPS_TEMPERATURE_K[0]) or np.any(t > _TPS_TEMPERATURE_K[-1]) or not np.all(np.isfinite(t)):
        raise ValueError("temperature_K must be within 1-2000 K")
    return np.interp(t, _TPS_TEMPERATURE_K, _tps_band_radiance_table())


@lru_cache(maxsize=1)
def tps_weighted_solid_angle_sr():
    """integral over the hemisphere of the angular response, sr: the étendue per unit area of a full field.

    Returns
    -------
    float
        ``2 pi integral_0^1 g(c) dc``, g the TPS 230's angular response, sr (pi for a cosine receiver).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{pc.detectors.tps_weighted_solid_angle_sr():.3f} sr"
    '1.601 sr'
    """
    c = np.linspace(0.0, 1.0, 20001)
    return 2 * np.pi * np.trapezoid(TPS230.angular_response(c), c)


@lru_cache(maxsize=None)
def tps_calibration(sensor_temperature_K=298.15):
    """Fit of the radiometric model to the datasheet's output table (Table 4, sensor at 25 deg C).

    The model's output for a full-field blackbody at T is
    ``V(T) = k * S_v * A * Omega_w * (L_tau(T) - L_tau(T_sensor))`` with S_v = 42 V/W; ``k`` (one number,
    least squares over the table) absorbs what the datasheet does not give: the absorber's
    emissivity, the window's throughput, the FOV the table was measured with.

    Parameters
    ----------
    sensor_temperature_K : float
        The sensor's temperature, K: only the datasheet's 298.15 K is accepted.

    Returns
    -------
    mapping (read-only, cached)
        ``gain`` k (dimensionless), ``volts_per_radiance`` k S_v A Omega_w (V per W m^-2 sr^-1),
        ``max_abs_residual_V`` (V).

    Raises
    ------
    ValueError
        If ``sensor_temperature_K`` is not 298.15 K.

    References
    ----------
    TPS 230 datasheet, Table 4 (:data:`pilsencube.thesis_data.TPS230_TABLE_OUTPUT_V`); Karel 2013,
    appendix B.

    Examples
    --------
    >>> import pilsencube as pc
    >>> cal = pc.detectors.tps_calibration()
    >>> f"k = {cal['gain']:.3f}, worst residual {cal['max_abs_residual_V'] * 1e6:.0f} uV"
    'k = 1.822, worst residual 59 uV'
    """
    if sensor_temperature_K != 298.15:
        raise ValueError("the datasheet table is for a sensor at 25 deg C (298.15 K)")
    base = (TPS230.datasheet["responsivity_V_W"] * TPS230.area_m2 * tps_weighted_solid_angle_sr()
            * (tps_band_radiance(td.TPS230_TABLE_OBJECT_C + ZERO_CELSIUS_K) - tps_band_radiance(sensor_temperature_K)))
    gain = float(base @ td.TPS230_TABLE_OUTPUT_V / (base @ base))
    return MappingProxyType({
        "gain": gain,
        "volts_per_radiance": (gain * TPS230.datasheet["responsivity_V_W"] * TPS230.area_m2
                               * tps_weighted_solid_angle_sr()),
        "max_abs_residual_V": float(np.max(np.abs(gain * base - td.TPS230_TABLE_OUTPUT_V))),
    })


def tps_output_V(weighted_band_radiance, sensor_temperature_K=298.15):
    """Thermopile output for a scene, V.

    Parameters
    ----------
    weighted_band_radiance : array_like
        The scene's filtered radiance averaged with the angular response over the hemisphere,
        ``(1/Omega_w) integral g(theta) integral tau L d lambda d Omega``, W m^-2 sr^-1.
    sensor_temperature_K : float
        The sensor's temperature, K (the calibration's 298.15 K).

    Returns
    -------
    ndarray
        Output, V, the shape of ``weighted_band_radiance``; negative for a scene colder than the
        sensor.

    Raises
    ------
    ValueError
        If ``sensor_temperature_K`` is not 298.15 K (via :func:`tps_calibration`).

    Examples
    --------
    A full-field blackbody at 100 deg C (datasheet: 2.68 mV):

    >>> import pilsencube as pc
    >>> radiance = pc.detectors.tps_band_radiance(373.15)
    >>> f"{float(pc.detectors.tps_output_V(radiance)) * 1e3:.2f} mV"
    '2.69 mV'
    """
    cal = tps_calibration(sensor_temperature_K)
    return cal["volts_per_radiance"] * (np.asarray(weighted_band_radiance) - tps_band_radiance(sensor_temperature_K))


def tps_output_for_temperature_V(temperature_C, sensor_temperature_K=298.15):
    """Output for an apparent temperature: the calibrated curve of a full-field blackbody, V (clipped to 1-2000 K).

    Parameters
    ----------
    temperature_C : float or array_like
        Apparent (full-field blackbody) temperature, deg C; clipped to 1-2000 K.
    sensor_temperature_K : float
        The sensor's temperature, K (the calibration's 298.15 K).

    Returns
    -------
    ndarray
        Output, V, the shape of ``temperature_C``.

    Raises
    ------
    ValueError
        If ``sensor_temperature_K`` is not 298.15 K.

    References
    ----------
    TPS 230 datasheet, Table 4 (25 deg C: 0 V; 120 deg C: 3.66 mV).

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.detectors.tps_output_for_temperature_V([25.0, 120.0]) * 1e3, 2).tolist()  # mV
    [0.0, 3.7]
    """
    t = np.clip(np.asarray(temperature_C, dtype=float) + ZERO_CELSIUS_K, _TPS_TEMPERATURE_K[0], _TPS_TEMPERATURE_K[-1])
    return tps_output_V(tps_band_radiance(t), sensor_temperature_K)


@lru_cache(maxsize=8)
def tps_output_range_V(sensor_temperature_K=298.15):
    """Outputs of the calibrated curve at its ends, 1 K and 2000 K: what an apparent temperature can mean, V.

    Parameters
    ----------
    sensor_temperature_K : float
        The sensor's temperature, K (the calibration's 298.15 K).

    Returns
    -------
    (float, float)
        The outputs at 1 K and at 2000 K, V.

    Raises
    ------
    ValueError
        If ``sensor_temperature_K`` is not 298.15 K.

    Examples
    --------
    >>> import pilsencube as pc
    >>> low, high = pc.detectors.tps_output_range_V()
    >>> f"{low * 1e3:.2f} mV to {high:.3f} V"
    '-1.57 mV to 0.286 V'
    """
    ends = np.array([_TPS_TEMPERATURE_K[0], _TPS_TEMPERATURE_K[-1]]) - ZERO_CELSIUS_K
    return tuple(float(v) for v in tps_output_for_temperature_V(ends, sensor_temperature_K))


def tps_apparent_temperature_C(output_V, sensor_temperature_K=298.15):
    """Invert the calibrated output curve: the full-field blackbody temperature giving ``output_V``, deg C.

    Within the datasheet's table (-20...120 deg C) this reproduces its values within the fit's
    residual; outside, the same radiometric curve continues it, from 1 K to 2000 K (clipped there).

    Parameters
    ----------
    output_V : float or array_like
        Thermopile output, V.
    sensor_temperature_K : float
        The sensor's temperature, K (the calibration's 298.15 K).

    Returns
    -------
    ndarray
        Apparent temperature, deg C, the shape of ``output_V``.

    Raises
    ------
    ValueError
        If ``sensor_temperature_K`` is not 298.15 K.

    References
    ----------
    TPS 230 datasheet, Table 4.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.detectors.tps_apparent_temperature_C([0.0, 2.68e-3]), 1).tolist()  # datasheet: 25, 100
    [25.0, 99.7]
    """
    cal = tps_calibration(sensor_temperature_K)
    target = np.asarray(output_V, dtype=float) / cal["volts_per_radiance"] + tps_band_radiance(sensor_temperature_K)
    table = _tps_band_radiance_table()
    return np.interp(target, table, _TPS_TEMPERATURE_K) - ZERO_CELSIUS_K
