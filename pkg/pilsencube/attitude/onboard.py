"""The thesis's on-board algorithm, repaired: what the satellite's 8-bit processor can run.

The structure of sec. 5.3 stays: 5 deg codes from quantiser tables, the thermopiles split the faces
into the Earth's and the Sun's, 30-bit unique vectors, look-up tables. Two things change:

* the face split's threshold: the thesis's -202.4 deg C (its model's Earth at 90 deg) lets the Sun's own
  heat on a thermopile pass for the Earth, so in the physical model the Sun's faces are barred and the
  Sun is almost never found. Here a face sees the Earth when its thermopile reads more than the Sun
  alone can make it read (the Sun at normal incidence, the Earth out of view), plus a 1 deg C margin:
  :func:`earth_threshold_C`;
* the azimuth: the look-up table of the ``"vector"`` rule (atan2 of the two faces' cosines,
  :func:`pilsencube.lut.azimuth_table_deg`) instead of sec. 5.3.2's rules. The elevation is Table C.3's.

Everything is tables and comparisons: ``pilsencube.lut.c_header("vector", tvis_earth_C=...)`` exports it.
"""
from functools import lru_cache

import numpy as np

from ..constants import DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K
from ..lut import UNDEFINED, lookup_cdeg
from ..quantize import pack, quantizers_for
from ..scene import face_sweep
from .common import Estimate, combine, tps_without_contrast
from .thesis import thesis_codes

#: Added to the Sun-only reading: readings within it of the limit are taken as the Sun's.
MARGIN_C = 1.0


def earth_threshold_C(model="physical", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                      earth_temperature_K=EARTH_TEMPERATURE_K):
    """The thermopile reading above which a face must see the Earth, deg C.

    The warmest the Sun alone makes a thermopile read (normal incidence, the Earth behind the face:
    :func:`pilsencube.scene.face_sweep`'s ``"sun"`` source) plus :data:`MARGIN_C`. It replaces the
    thesis's ``TvisEarth`` (-202.4 deg C), which the physical model's Sun alone exceeds. Cached per
    combination of arguments.

    Parameters
    ----------
    model : {"physical", "thesis"}, optional
        The forward model that predicts the thermopile's reading.
    altitude_km : float, km, optional
        Altitude above the mean Earth radius (scalar).
    albedo : float, optional
        Lambertian albedo of the Earth, in [0, 1] (scalar).
    earth_temperature_K : float, K, optional
        The Earth's blackbody temperature (scalar).

    Returns
    -------
    float
        The threshold, deg C: a face whose thermopile reads more sees the Earth.

    References
    ----------
    Replaces Karel 2013's ``TvisEarth`` (sec. 5.2 and 5.3.3; script D.5, line 51).

    Examples
    --------
    In the physical model the Sun alone warms a thermopile far above the thesis's -202.4 deg C, so that
    threshold would give the Sun's faces to the Earth; in the thesis's model it stays below:

    >>> from pilsencube import thesis_data as td
    >>> from pilsencube.attitude.onboard import earth_threshold_C
    >>> f"{earth_threshold_C():.1f} deg C"
    '-108.9 deg C'
    >>> f"{earth_threshold_C('thesis'):.1f} deg C"
    '-233.0 deg C'
    >>> td.TVIS_EARTH_C
    -202.4
    """
    return _threshold(model, float(altitude_km), float(albedo), float(earth_temperature_K))


@lru_cache(maxsize=64)
def _threshold(model, altitude_km, albedo, earth_temperature_K):
    sun_only = face_sweep(np.array([0.0]), "sun", model=model, altitude_km=altitude_km, albedo=albedo,
                          earth_temperature_K=earth_temperature_K)
    return float(sun_only.tps_C[0, 0]) + MARGIN_C


def _decode(codes):
    az, el = lookup_cdeg(pack(codes), "vector")
    return np.where(az == UNDEFINED, np.nan, az / 100.0), np.where(el == UNDEFINED, np.nan, el / 100.0)


def onboard_estimate(readings, model="physical", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                     earth_temperature_K=EARTH_TEMPERATURE_K):
    """The repaired on-board algorithm on a batch of readings: the Sun's and the Earth's azimuth and elevation.

    The thesis's structure (:func:`pilsencube.attitude.thesis.thesis_codes`: the face split and the 5 deg
    codes), with the face split's threshold from :func:`earth_threshold_C` and each code matrix decoded
    through the ``"vector"`` look-up tables (:func:`pilsencube.lut.lookup_cdeg` on the 30-bit unique
    vector, centidegrees). :func:`pilsencube.estimate` with ``method="onboard"`` checks the arguments
    and calls this.

    Parameters
    ----------
    readings : pilsencube.Readings
        A batch of readings of batch shape (...), six faces.
    model : {"physical", "thesis", "published"}, optional
        The quantisers: generated from the physical or the thesis's forward model, or the thesis's
        printed ones (``"published"``; its threshold then comes from the physical model).
    altitude_km : float, km, optional
        Altitude above the mean Earth radius the quantisers and the threshold assume (scalar).
    albedo : float, optional
        Lambertian albedo of the Earth, in [0, 1], that they assume (scalar).
    earth_temperature_K : float, K, optional
        The Earth's blackbody temperature that they assume (scalar).

    Returns
    -------
    pilsencube.attitude.common.Estimate
        ``sun_az``, ``sun_el``, ``earth_az``, ``earth_el``, deg, shape (...), NaN where undetermined;
        ``per_detector``, ``codes``, ``sun_error_kind`` and ``sun_error_deg`` as for
        :func:`pilsencube.attitude.thesis.thesis_estimate`, ``method="onboard"``.

    References
    ----------
    Karel 2013, sec. 5.3 (the structure kept) and 5.3.5 (the look-up tables); the azimuth rule is the
    package's, not sec. 5.3.2's.

    Examples
    --------
    The Sun at [30, 20] and the Earth at [200, -40] in the thesis's model:

    >>> import pilsencube as pc
    >>> from pilsencube.attitude.onboard import onboard_estimate
    >>> scene = pc.Scene(sun=pc.azel_to_vector(30.0, 20.0),
    ...                  nadir=pc.azel_to_vector(200.0, -40.0))
    >>> readings = pc.simulate(scene, model="thesis")
    >>> est = onboard_estimate(readings, model="thesis")
    >>> f"Sun [{float(est.sun_az):.1f}, {float(est.sun_el):.1f}] deg"
    'Sun [34.1, 22.5] deg'
    >>> f"Earth [{float(est.earth_az):.1f}, {float(est.earth_el):.1f}] deg"
    'Earth [202.2, -37.5] deg'
    """
    assumed = {"altitude_km": altitude_km, "albedo": albedo, "earth_temperature_K": earth_temperature_K}
    threshold = earth_threshold_C(model if model != "published" else "physical", **assumed)
    codes, kind, error_deg = thesis_codes(readings, quantizers_for(model, **assumed), threshold)
    per = {"sun_epd": _decode(codes["EPDsun"]), "sun_bpw": _decode(codes["BPWsun"]),
           "earth_epd": _decode(codes["EPDalbedo"]), "earth_bpw": _decode(codes["BPWalbedo"]),
           "earth_tps": _decode(codes["TPSalbedo"])}
    sun = combine([per["sun_epd"], per["sun_bpw"]])
    blind = tps_without_contrast(readings.tps_C)
    earth = [np.where(blind, np.nan, a) for a in combine([per["earth_epd"], per["earth_bpw"], per["earth_tps"]])]
    return Estimate(sun_az=sun[0], sun_el=sun[1], earth_az=earth[0], earth_el=earth[1], per_detector=per,
                    codes=codes, sun_error_kind=kind, sun_error_deg=error_deg, method="onboard")
