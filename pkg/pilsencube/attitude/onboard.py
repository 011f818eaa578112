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
    :func:`pilsencube.scene.face_sweep`'s ``"sun"`` source) plus :data:`MARGIN_C`.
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
    """See :func:`pilsencube.estimate` (method="onboard"); the assumed values are scalars here."""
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
