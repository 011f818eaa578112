"""A vector estimator: the thesis's face split, each reading inverted continuously into an angle.

For a direction d and the axis-aligned faces, cos(theta_1) - cos(theta_3) = 2 d_x and so on; with only
one face of each pair lit the other contributes 0 (d_x = cos(theta_1) when face 3 is dark). Each face's
cos(theta) comes from inverting the model's reading-vs-angle curve (no 5 deg bins). The Earth comes from
the six TPS readings, inverted on the apparent-temperature-vs-nadir-angle curve over 0-180 deg.
"""
import numpy as np

from ..geometry import vector_to_azel
from ..quantize import model_curves
from .common import Estimate, combine, face_split, strongest


def _invert(values, angle_deg, curve):
    """Angle (deg) at which a decreasing ``curve`` takes ``values`` (clipped to the curve's ends)."""
    curve = np.minimum.accumulate(np.asarray(curve, dtype=float))
    return np.interp(-np.asarray(values, dtype=float), -curve, angle_deg)


def _direction(cosines):
    d = np.stack([cosines[..., 0] - cosines[..., 2], cosines[..., 1] - cosines[..., 3], cosines[..., 4] - cosines[..., 5]], -1)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(norm > 0, d / norm, np.nan)
    az, el = vector_to_azel(np.nan_to_num(d, nan=1.0))
    bad = np.isnan(d[..., 0])
    return np.where(bad, np.nan, az), np.where(bad, np.nan, el)


def _from_faces(values, mask, curve):
    angle_deg, c = curve
    lit = mask & (np.asarray(values) > c[-1])
    cosines = np.where(lit, np.cos(np.radians(_invert(values, angle_deg, c))), 0.0)
    return _direction(cosines)


def vector_estimate(readings, model="thesis"):
    """See :func:`pilsencube.estimate` (method="vector")."""
    curves = model_curves(model)
    epd, bpw, tps = readings.epd_A, readings.bpw_A, readings.tps_C
    earth_used, _, sun_candidate = face_split(tps)
    per = {
        "sun_epd": _from_faces(epd, strongest(epd, sun_candidate), curves["epd_sun"]),
        "sun_bpw": _from_faces(bpw, strongest(bpw, sun_candidate), curves["bpw_sun"]),
        "earth_epd": _from_faces(epd, earth_used, curves["epd_albedo"]),
        "earth_bpw": _from_faces(bpw, earth_used, curves["bpw_albedo"]),
    }
    angle_deg, tcurve = curves["tps"]
    floor = tcurve.min()
    seen = tps > floor + 0.01 * (tcurve.max() - floor)
    theta = _invert(tps, angle_deg, tcurve)
    cos_tps = np.where(seen, np.cos(np.radians(theta)), np.cos(np.radians(angle_deg[np.argmax(tcurve <= floor + 0.01 * (tcurve.max() - floor))])))
    per["earth_tps"] = _direction(cos_tps)
    sun = combine([per["sun_epd"], per["sun_bpw"]])
    earth = per["earth_tps"]
    return Estimate(sun_az=sun[0], sun_el=sun[1], earth_az=earth[0], earth_el=earth[1], per_detector=per, method="vector")
