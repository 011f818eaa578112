"""The estimate and the pieces both estimators share: which faces see the Earth and which the Sun."""
from dataclasses import dataclass, field

import numpy as np

from .. import thesis_data as td
from ..geometry import azel_to_vector, wrap_azimuth_deg

SUN_ERROR_NONE, SUN_ERROR_AT_LEAST, SUN_ERROR_AT_MOST = 0, 1, 2


@dataclass(frozen=True)
class Estimate:
    """Azimuth and elevation (deg) of the Sun and the Earth in the body frame, for a batch of readings.

    What :func:`pilsencube.estimate` returns, whatever the method; frozen. The azimuth is measured from
    face 1 (+X) towards face 2 (+Y), 0-360 deg, the elevation towards face 5 (+Z), -90 to 90 deg
    (Karel 2013, ch. 5). NaN where the rules leave a value undetermined.

    Attributes
    ----------
    sun_az, sun_el, earth_az, earth_el : ndarray, shape (...), deg
        The detectors combined (:func:`combine`: a circular mean of the azimuths and a mean of the
        elevations that are determined).
    per_detector : dict
        Each detector's own (az, el), deg, shape (...): ``"sun_epd"``, ``"sun_bpw"``, ``"earth_epd"``,
        ``"earth_bpw"``, ``"earth_tps"`` (as the method has them); maximum likelihood adds ``"chi2"``.
    codes : dict
        Thesis method: the five code matrices (``"EPDsun"``, ``"EPDalbedo"``, ``"BPWsun"``,
        ``"BPWalbedo"``, ``"TPSalbedo"``) -> int codes, shape (..., 6), 31 for a face not used
        (Karel 2013, sec. 5.3.4); empty for the other methods.
    sun_error_kind : ndarray of int, shape (..., 6), or None
        Thesis method: 0 none, 1 "at least", 2 "at most" (``SUN_ERROR_NONE``, ...), for faces that
        see the Earth but were not used for it (Karel 2013, flow chart E.3).
    sun_error_deg : ndarray, shape (..., 6), deg, or None
        The angle of that report.
    method : str
        The method that made the estimate, e.g. ``"vector"``.
    consistent : ndarray of bool, shape (...), or None
        Least squares, maximum likelihood (None for the other methods): True where the fitted scene
        explains the readings (see :mod:`pilsencube.attitude.least_squares`, :mod:`pilsencube.attitude.ml`).
    sun_sigma_deg, earth_sigma_deg : ndarray, shape (...), deg, or None
        Maximum likelihood: 1-sigma angular uncertainty.
    albedo : ndarray, shape (...), or None
        Maximum likelihood: the Lambertian albedo, fitted or given, NaN where inconsistent.
    earth_temperature_K : ndarray, shape (...), K, or None
        Maximum likelihood: the Earth's blackbody temperature, fitted or given, NaN where inconsistent.
    faulty : ndarray of bool, shape (..., 3F), or None
        Maximum likelihood with ``tolerances`` or ``reject_faults`` (None otherwise): True for the
        channels (stacked EPD 1-6, BPW 1-6, TPS 1-6) the scene's fit left out as faulty, found by their
        residuals.
    fault_ambiguous : ndarray of bool, shape (...), or None
        Maximum likelihood with ``faulty`` (None otherwise): True where the fit that leaves out the
        ``faulty`` channels passes the chi-square test and another channel left out instead explains the
        readings about as well (a likelihood ratio below 100,
        :data:`pilsencube.attitude.ml.EQUALLY_GOOD`): the readings do not say which of them is faulty.
        There ``sun_sigma_deg`` and ``earth_sigma_deg`` are widened to cover the other explanation's
        directions too.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.attitude.common import Estimate
    >>> est = Estimate(sun_az=np.array([90.0]), sun_el=np.array([0.0]),
    ...                earth_az=np.array([np.nan]), earth_el=np.array([-90.0]))
    >>> np.round(est.sun_vector, 3).tolist()  # unit vector, body frame
    [[0.0, 1.0, 0.0]]
    >>> np.round(est.earth_vector, 3).tolist()  # at the pole the azimuth is not needed
    [[0.0, 0.0, -1.0]]
    """

    sun_az: np.ndarray
    sun_el: np.ndarray
    earth_az: np.ndarray
    earth_el: np.ndarray
    per_detector: dict = field(default_factory=dict)
    codes: dict = field(default_factory=dict)
    sun_error_kind: np.ndarray | None = None
    sun_error_deg: np.ndarray | None = None
    method: str = ""
    consistent: np.ndarray | None = None
    sun_sigma_deg: np.ndarray | None = None
    earth_sigma_deg: np.ndarray | None = None
    albedo: np.ndarray | None = None
    earth_temperature_K: np.ndarray | None = None
    faulty: np.ndarray | None = None
    fault_ambiguous: np.ndarray | None = None

    @property
    def sun_vector(self):
        """The Sun's direction, unit vector in the body frame, shape (..., 3); NaN where undetermined."""
        return _vector(self.sun_az, self.sun_el)

    @property
    def earth_vector(self):
        """Nadir (the Earth's centre), unit vector in the body frame, shape (..., 3); NaN where undetermined."""
        return _vector(self.earth_az, self.earth_el)


def _vector(az, el):
    az = np.where(np.isnan(az) & (np.abs(el) == 90.0), 0.0, az)
    v = azel_to_vector(np.nan_to_num(az), np.nan_to_num(el))
    return np.where((np.isnan(az) | np.isnan(el))[..., None], np.nan, v)


def tps_without_contrast(tps_C):
    """True where all six thermopiles read the same: the readings say nothing about where the Earth is.

    The thesis's circuit reads every TPS as the sensor's own temperature (its output is negative), and a
    face split on six equal values would pick faces 1, 2 and 5 by the tie rule alone.

    Parameters
    ----------
    tps_C : array_like, shape (..., 6), deg C
        The six thermopiles' readings (as ``Readings.tps_C``), faces 1-6.

    Returns
    -------
    ndarray of bool, shape (...)
        True where the six readings are equal.

    Examples
    --------
    >>> from pilsencube.attitude.common import tps_without_contrast
    >>> tps_without_contrast([[25.0] * 6, [-150.0, -190.0, -100.0, -260.0, -180.0, -270.0]]).tolist()
    [True, False]
    """
    tps = np.asarray(tps_C, dtype=float)
    return np.max(tps, axis=-1) == np.min(tps, axis=-1)


def face_split(tps_C, tvis_earth_C=td.TVIS_EARTH_C):
    """Sec. 5.3.3: the Earth's faces from the TPS, and the faces free for the Sun.

    The two warmest of faces 1-4 and the warmer of 5/6 are the Earth's; of them those warmer than
    ``tvis_earth_C`` (-202.4 deg C) are used. Faces warmer than that but not chosen see the Earth too
    (the thesis's ``tpspos4..6``); every face that sees the Earth is barred from the Sun. Ties go to the
    lower face number.

    Parameters
    ----------
    tps_C : array_like, shape (..., 6), deg C
        The six thermopiles' readings, faces 1-6.
    tvis_earth_C : float, deg C
        The reading at which the Earth is at 90 deg from a face's normal (the thesis's ``TvisEarth``,
        fig. 5.2): a face reading above it sees the Earth.

    Returns
    -------
    earth_used, earth_other, sun_candidate : ndarray of bool, shape (..., 6)
        The faces used for the Earth; those that see it but were not chosen; those that do not see it
        (free for the Sun).

    References
    ----------
    Karel 2013, sec. 5.3.3, fig. 5.2 and script D.5 (``tpspos1..6``).

    Examples
    --------
    Faces 3 and 1 are the warmest of 1-4, 5 is warmer than 6; face 2 sees the Earth too:

    >>> from pilsencube.attitude.common import face_split
    >>> used, other, sun = face_split([-150.0, -190.0, -100.0, -260.0, -180.0, -270.0])  # deg C
    >>> [k + 1 for k in range(6) if used[k]], [k + 1 for k in range(6) if other[k]]
    ([1, 3, 5], [2])
    >>> [k + 1 for k in range(6) if sun[k]]
    [4, 6]
    """
    tps = np.asarray(tps_C, dtype=float)
    order = np.argsort(-tps[..., :4], axis=-1, kind="stable")
    chosen = np.zeros(tps.shape, dtype=bool)
    np.put_along_axis(chosen, order[..., :2], True, axis=-1)
    top = np.where(tps[..., 4] >= tps[..., 5], 4, 5)
    np.put_along_axis(chosen, top[..., None], True, axis=-1)
    sees = tps > tvis_earth_C
    return chosen & sees, ~chosen & sees, ~sees


def strongest(values, allowed, count=3):
    """Mask of the ``count`` largest ``values`` among the ``allowed`` faces (ties: lower face first).

    Parameters
    ----------
    values : array_like, shape (..., 6)
        Per face, e.g. photodiode currents (A) or thermopile readings (deg C).
    allowed : array_like of bool, shape (..., 6)
        The faces that may be chosen (e.g. ``sun_candidate`` of :func:`face_split`).
    count : int
        How many to choose (the thesis keeps the 3 strongest, sec. 5.1); fewer where fewer are allowed.

    Returns
    -------
    ndarray of bool, shape (..., 6)
        True for the chosen faces.

    Examples
    --------
    >>> from pilsencube.attitude.common import strongest
    >>> values = [5.0, 1.0, 3.0, 3.0, 0.0, 2.0]
    >>> strongest(values, [True] * 6).tolist()  # faces 1, 3 and 4 (tie 3/4 both taken)
    [True, False, True, True, False, False]
    >>> strongest(values, [False, True, False, True, False, False]).tolist()  # only two allowed
    [False, True, False, True, False, False]
    """
    v = np.where(allowed, np.asarray(values, dtype=float), -np.inf)
    order = np.argsort(-v, axis=-1, kind="stable")[..., :count]
    mask = np.zeros(v.shape, dtype=bool)
    np.put_along_axis(mask, order, True, axis=-1)
    return mask & allowed


def combine(pairs):
    """Circular mean of the determined azimuths and mean of the determined elevations.

    Parameters
    ----------
    pairs : sequence of (az, el)
        One (azimuth, elevation) pair per detector, deg, arrays of one shape (...); NaN where a detector
        determined nothing.

    Returns
    -------
    mean_az : ndarray, shape (...), deg in [0, 360)
        The circular mean of the finite azimuths; NaN where none is.
    mean_el : ndarray, shape (...), deg
        The mean of the finite elevations; NaN where none is.

    Examples
    --------
    350 and 10 deg average to 0 deg (not 180); an undetermined elevation is left out:

    >>> import numpy as np
    >>> from pilsencube.attitude.common import combine
    >>> az, el = combine([(np.array([350.0]), np.array([10.0])), (np.array([10.0]), np.array([np.nan]))])
    >>> f"az {float(az[0]):.1f} deg, el {float(el[0]):.1f} deg"
    'az 0.0 deg, el 10.0 deg'
    """
    az = np.stack([p[0] for p in pairs])
    el = np.stack([p[1] for p in pairs])
    with np.errstate(invalid="ignore"):
        s = np.nansum(np.sin(np.radians(az)), axis=0)
        c = np.nansum(np.cos(np.radians(az)), axis=0)
        any_az = np.any(np.isfinite(az), axis=0)
        mean_az = np.where(any_az, wrap_azimuth_deg(np.degrees(np.arctan2(s, c))), np.nan)
        n_el = np.sum(np.isfinite(el), axis=0)
        mean_el = np.where(n_el > 0, np.nansum(el, axis=0) / np.maximum(n_el, 1), np.nan)
    return mean_az, mean_el
