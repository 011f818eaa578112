"""A vector estimator: each reading inverted continuously into an angle, the direction rebuilt.

For a direction d and the axis-aligned faces, cos(theta_1) - cos(theta_3) = 2 d_x and so on; with only
one face of each pair lit the other contributes 0 (d_x = cos(theta_1) when face 3 is dark). Each face's
cos(theta) comes from inverting the model's reading-vs-angle curve (no 5 deg bins).

The Earth comes from the six TPS readings inverted on the apparent-temperature-vs-nadir-angle curve over
0-180 deg, less the heat the forward model predicts from the current Sun estimate. The Sun uses every
face: the albedo the forward model predicts for the estimated Earth (and Sun, for the physical model's
phase) is subtracted from each photodiode reading, and the remainder is the Sun's. The first Sun guess
uses only the faces that cannot see the Earth, so no albedo pulls it towards the day side of the Earth;
then three passes refine both. Of each pair of opposite faces only the brighter counts for the Sun, which
lights at most one of them. The thesis instead discards every face that sees the Earth, which leaves
the Sun undetermined or wrong whenever the two share a face.
"""
import numpy as np

from ..constants import DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K
from ..earth import CAP_NODES, angular_radius_rad
from ..geometry import FACE_NORMALS, wrap_azimuth_deg
from ..quantize import model_curves
from ..scene import Scene, earth_and_total
from .common import Estimate, combine, face_split

#: The cap quadrature of every pass but the last: a third of the cost, within ~0.4 % of the brightest face;
#: the last pass uses the forward model's own (:data:`pilsencube.earth.CAP_NODES`).
COARSE_CAP_NODES = (3, 8)
#: The face opposite each face (1-3, 2-4, 5-6, zero-based).
OPPOSITE_FACE = np.array([2, 3, 0, 1, 5, 4])


def _invert(values, angle_deg, curve):
    """Angle (deg) at which a decreasing ``curve`` takes ``values`` (clipped to the curve's ends)."""
    curve = np.minimum.accumulate(np.asarray(curve, dtype=float))
    return np.interp(-np.asarray(values, dtype=float), -curve, angle_deg)


def _direction(cosines):
    """Unit vector from the six faces' cosines (opposite faces differenced), NaN where all are 0."""
    d = np.stack([cosines[..., 0] - cosines[..., 2], cosines[..., 1] - cosines[..., 3], cosines[..., 4] - cosines[..., 5]], -1)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, d / norm, np.nan)


def _azel(d):
    """(az, el) in deg of unit vectors, NaN where the vector is."""
    az = wrap_azimuth_deg(np.degrees(np.arctan2(d[..., 1], d[..., 0])))
    return az, np.degrees(np.arctan2(d[..., 2], np.hypot(d[..., 0], d[..., 1])))


def _from_faces(values, mask, curve):
    angle_deg, c = curve
    lit = mask & (np.asarray(values) > c[-1])
    cosines = np.where(lit, np.cos(np.radians(_invert(values, angle_deg, c))), 0.0)
    return _direction(cosines)


def _sun_from_faces(values, mask, curve):
    """The Sun from one kind of photodiode: of each pair of opposite faces only the brighter is used.

    One direction lights at most one face of a pair. The other reads only albedo, and whatever of it the
    prediction misses (most near the terminator, where the albedo changes fastest with the Sun's height)
    would otherwise count as Sun on the wrong side.
    """
    values = np.asarray(values)
    return _from_faces(values, mask & (values > values[..., OPPOSITE_FACE]), curve)


def _earth_from_tps(tps, curves):
    """Nadir (unit vector) from the six thermopiles, each inverted on the temperature-vs-nadir-angle curve."""
    angle_deg, tcurve = curves["tps"]
    # Below 1 % of the curve's span above its floor a face sees no Earth: put it at the angle where that begins.
    blind = tcurve.min() + 0.01 * (tcurve.max() - tcurve.min())
    theta = np.where(tps > blind, _invert(tps, angle_deg, tcurve), angle_deg[np.argmax(tcurve <= blind)])
    return _direction(np.cos(np.radians(theta)))


def _mean_direction(a, b):
    """The normalised sum of two directions, either alone where the other is NaN (NaN where both are)."""
    total = np.nan_to_num(a) + np.nan_to_num(b)
    norm = np.linalg.norm(total, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, total / norm, np.nan)


def vector_estimate(readings, model="thesis", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                    earth_temperature_K=EARTH_TEMPERATURE_K, passes=3):
    """See :func:`pilsencube.estimate` (method="vector"); the assumed scene's values are scalars here.

    First guesses: nadir from the thermopiles as they read; the Sun from the photodiodes of the faces
    that cannot see the Earth (more than 90 deg + rho from that nadir), where no albedo mixes in, or
    from every face when none of those is lit. Then ``passes`` times, with one forward-model call
    (:func:`pilsencube.scene.earth_and_total`) for the scenes where both directions are known, on
    :data:`COARSE_CAP_NODES` but for the last: nadir from the thermopiles less the Sun's predicted heat,
    the Sun from the photodiodes less the predicted albedo; and a last nadir from the last pass's heat.
    """
    assumed = {"altitude_km": altitude_km, "albedo": albedo, "earth_temperature_K": earth_temperature_K}
    curves = model_curves(model, **assumed)
    epd, bpw, tps = readings.epd_A, readings.bpw_A, readings.tps_C
    earth_used, _, _ = face_split(tps)
    per = {
        "earth_epd": _from_faces(epd, earth_used, curves["epd_albedo"]),
        "earth_bpw": _from_faces(bpw, earth_used, curves["bpw_albedo"]),
    }
    keys = (("epd", "epd_A"), ("bpw", "bpw_A"))
    values = {key: getattr(readings, name) for key, name in keys}
    floors = {key: curves[f"{key}_sun"][1][0] * 1e-3 for key, _ in keys}  # below 0.1 % of normal incidence: not the Sun
    nadir = _earth_from_tps(tps, curves)
    earthless = np.nan_to_num(nadir @ FACE_NORMALS.T, nan=1.0) < -np.sin(angular_radius_rad(altitude_km))
    for key, _ in keys:
        seen = values[key] > floors[key]
        clean = seen & earthless
        only_clean = np.any(clean, axis=-1, keepdims=True)
        per[f"sun_{key}"] = _sun_from_faces(values[key], np.where(only_clean, clean, seen), curves[f"{key}_sun"])
    sun = _mean_direction(per["sun_epd"], per["sun_bpw"])
    heat = np.zeros_like(tps)
    for step in range(passes):
        nadir = _earth_from_tps(tps - heat, curves)
        # The Earth's share where both directions are known; elsewhere there is no albedo or Sun to predict.
        rows = np.isfinite(nadir[..., 0]) & np.isfinite(sun[..., 0])
        earth_share = {key: np.zeros_like(tps) for key, _ in keys}
        heat = np.zeros_like(tps)
        if np.any(rows):
            nodes = CAP_NODES if step == passes - 1 else COARSE_CAP_NODES
            known = Scene._trusted(sun=sun[rows], nadir=nadir[rows],  # unit vectors; values checked by estimate()
                                   **{name: np.full(np.count_nonzero(rows), float(value)) for name, value in assumed.items()})
            earth_only, total = earth_and_total(known, model, nodes)
            heat[rows] = total.tps_C - earth_only.tps_C
            for key, name in keys:
                earth_share[key][rows] = getattr(earth_only, name)
        for key, _ in keys:
            residual = values[key] - earth_share[key]
            per[f"sun_{key}"] = _sun_from_faces(residual, residual > floors[key], curves[f"{key}_sun"])
        sun = _mean_direction(per["sun_epd"], per["sun_bpw"])
    # The last pass's heat, from the forward model's own quadrature, for the final nadir too.
    per["earth_tps"] = _earth_from_tps(tps - heat, curves)
    per = {name: _azel(d) for name, d in per.items()}
    sun_az, sun_el = combine([per["sun_epd"], per["sun_bpw"]])
    earth_az, earth_el = per["earth_tps"]
    return Estimate(sun_az=sun_az, sun_el=sun_el, earth_az=earth_az, earth_el=earth_el, per_detector=per, method="vector")
