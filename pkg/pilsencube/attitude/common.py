"""The estimate and the pieces both estimators share: which faces see the Earth and which the Sun."""
from dataclasses import dataclass, field

import numpy as np

from .. import thesis_data as td
from ..geometry import azel_to_vector, wrap_azimuth_deg

SUN_ERROR_NONE, SUN_ERROR_AT_LEAST, SUN_ERROR_AT_MOST = 0, 1, 2


@dataclass(frozen=True)
class Estimate:
    """Azimuth and elevation (deg) of the Sun and the Earth in the body frame, for a batch of readings.

    ``sun_az``, ``sun_el``, ``earth_az``, ``earth_el`` combine the detectors (a circular mean of the
    azimuths and a mean of the elevations that are determined); ``per_detector`` holds each one's
    (``"sun_epd"``, ``"sun_bpw"``, ``"earth_epd"``, ``"earth_bpw"``, ``"earth_tps"`` -> (az, el)).
    NaN where the rules leave a value undetermined. ``codes`` (thesis method) maps the five code matrices
    (``"EPDsun"``, ``"EPDalbedo"``, ``"BPWsun"``, ``"BPWalbedo"``, ``"TPSalbedo"``) to (..., 6) codes, 31 for
    a face not used. ``sun_error_kind`` (..., 6): 0 none, 1 "at least", 2 "at most", with the angle in
    ``sun_error_deg`` (flow chart E.3), for faces that see the Earth but were not used for it.
    ``consistent`` (least squares, maximum likelihood; None for the other methods): True where the fitted
    scene explains the readings (see :mod:`pilsencube.attitude.least_squares`, :mod:`pilsencube.attitude.ml`).
    ``sun_sigma_deg``, ``earth_sigma_deg`` (maximum likelihood): 1-sigma angular uncertainty, deg;
    ``albedo``, ``earth_temperature_K`` (maximum likelihood): fitted or given, NaN where inconsistent.
    ``faulty`` (maximum likelihood with ``tolerances`` or ``reject_faults``; None otherwise): bool
    (..., 3F), True for the channels (stacked EPD 1-6, BPW 1-6, TPS 1-6) the scene's fit left out as
    faulty, found by their residuals.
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

    @property
    def sun_vector(self):
        return _vector(self.sun_az, self.sun_el)

    @property
    def earth_vector(self):
        return _vector(self.earth_az, self.earth_el)


def _vector(az, el):
    az = np.where(np.isnan(az) & (np.abs(el) == 90.0), 0.0, az)
    v = azel_to_vector(np.nan_to_num(az), np.nan_to_num(el))
    return np.where((np.isnan(az) | np.isnan(el))[..., None], np.nan, v)


def tps_without_contrast(tps_C):
    """True where all six thermopiles read the same: the readings say nothing about where the Earth is.

    The thesis's circuit reads every TPS as the sensor's own temperature (its output is negative), and a
    face split on six equal values would pick faces 1, 2 and 5 by the tie rule alone.
    """
    tps = np.asarray(tps_C, dtype=float)
    return np.max(tps, axis=-1) == np.min(tps, axis=-1)


def face_split(tps_C, tvis_earth_C=td.TVIS_EARTH_C):
    """Sec. 5.3.3: the Earth's faces from the TPS, and the faces free for the Sun.

    The two warmest of faces 1-4 and the warmer of 5/6 are the Earth's; of them those warmer than
    ``tvis_earth_C`` (-202.4 deg C) are used. Faces warmer than that but not chosen see the Earth too
    (the thesis's ``tpspos4..6``); every face that sees the Earth is barred from the Sun. Ties go to the
    lower face number.

    Returns
    -------
    earth_used, earth_other, sun_candidate : ndarray of bool, shape (..., 6)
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
    """Mask of the ``count`` largest ``values`` among the ``allowed`` faces (ties: lower face first)."""
    v = np.where(allowed, np.asarray(values, dtype=float), -np.inf)
    order = np.argsort(-v, axis=-1, kind="stable")[..., :count]
    mask = np.zeros(v.shape, dtype=bool)
    np.put_along_axis(mask, order, True, axis=-1)
    return mask & allowed


def combine(pairs):
    """Circular mean of the determined azimuths and mean of the determined elevations."""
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
