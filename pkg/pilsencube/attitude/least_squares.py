"""A least-squares estimator: the Sun and the Earth that best explain all 18 readings.

Starting from the vector estimate, Levenberg-Marquardt adjusts the four angles (azimuth and elevation
of the Sun and of nadir) to minimise the squared differences between the readings and the forward
model's prediction, each reading weighted by a tolerance of 2 % of itself plus a small floor (photodiodes)
or 1 deg C (TPS). The Jacobian comes from forward differences, all five evaluations of a step in one batched
``simulate`` call.

Undetermined in, NaN out: the Sun where no photodiode sees light or the fitted Sun is behind the Earth's
disk; the Earth where the six thermopiles read the same (no direction in them). ``Estimate.consistent``
says whether the fit explains the readings: the rms of the 18 residuals, each in units of its tolerance,
is at most 1. Readings of a real circuit, whose ADC step can exceed those tolerances, may be flagged
although their directions are good; readings no scene can produce (currents 1e300 times too large,
say) always are.
"""
import numpy as np

from ..constants import DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K
from ..earth import in_eclipse
from ..geometry import vector_to_azel
from ..quantize import model_curves
from ..scene import Scene, simulate
from .common import Estimate, tps_without_contrast
from .vector import vector_estimate

STEP_RAD = 1e-4


def _vectors(az_rad, el_rad):
    """Unit vectors of the fitted angles; the fit may step past +-90 deg of elevation, which is fine here."""
    return np.stack([np.cos(el_rad) * np.cos(az_rad), np.cos(el_rad) * np.sin(az_rad), np.sin(el_rad)], axis=-1)


def _predict(params, model, assumed):
    sun, nadir = _vectors(params[..., 0], params[..., 1]), _vectors(params[..., 2], params[..., 3])
    return simulate(Scene(sun=sun, nadir=nadir, **assumed), model=model)


def _residuals(r, observed, scales):
    """Differences in units of each reading's tolerance (see ``_tolerances``)."""
    return np.concatenate([(r.epd_A - observed.epd_A) / scales[0], (r.bpw_A - observed.bpw_A) / scales[1],
                           (r.tps_C - observed.tps_C) / scales[2]], axis=-1)


def _tolerances(readings, curves):
    """2 % of each photodiode reading plus 0.01 % of its normal-incidence Sun current; 1 deg C for the TPS.

    Relative weights let the small currents of grazing incidence count: scaled by the brightest reading
    alone, a face at 80 deg would not matter and the fit could put the Sun on the wrong side.
    """
    return (0.02 * np.abs(readings.epd_A) + 1e-4 * curves["epd_sun"][1][0],
            0.02 * np.abs(readings.bpw_A) + 1e-4 * curves["bpw_sun"][1][0],
            np.ones_like(readings.tps_C))


def _fit(params, readings, model, assumed, scales, iterations):
    """Levenberg-Marquardt on a batch of starting points (..., 4); returns the fitted points and costs.

    Readings far outside what the model can give make residuals overflow: those costs are inf and such
    steps are refused (a non-finite trial keeps the point it started from).
    """
    with np.errstate(over="ignore", invalid="ignore"):
        return _levenberg_marquardt(params, readings, model, assumed, scales, iterations)


def _levenberg_marquardt(params, readings, model, assumed, scales, iterations):
    damping = np.full(params.shape[:-1], 1e-2)
    cost = np.sum(_residuals(_predict(params, model, assumed), readings, scales) ** 2, axis=-1)
    eye = np.eye(4)
    offsets = STEP_RAD * eye.reshape((4,) + (1,) * (params.ndim - 1) + (4,))
    for _ in range(iterations):
        res = _residuals(_predict(np.concatenate([params[None], params[None] + offsets]), model, assumed), readings,
                         scales)
        jac = np.moveaxis((res[1:] - res[0]) / STEP_RAD, 0, -1)  # (..., 18, 4)
        jtj = np.swapaxes(jac, -1, -2) @ jac
        grad = np.swapaxes(jac, -1, -2) @ res[0][..., None]
        lhs = jtj + damping[..., None, None] * (np.diagonal(jtj, axis1=-2, axis2=-1)[..., None] * eye + 1e-9 * eye)
        trial = params - np.linalg.solve(lhs, grad)[..., 0]
        trial = np.where(np.isfinite(trial).all(axis=-1, keepdims=True), trial, params)
        trial_cost = np.sum(_residuals(_predict(trial, model, assumed), readings, scales) ** 2, axis=-1)
        better = trial_cost < cost
        params = np.where(better[..., None], trial, params)
        cost = np.where(better, trial_cost, cost)
        damping = np.where(better, damping / 3, damping * 4)
    return params, cost


#: Extra starting directions for the Sun: the eight corners of the cube.
CORNERS = np.array([[x, y, z] for x in (1, -1) for y in (1, -1) for z in (1, -1)], dtype=float) / np.sqrt(3)


def least_squares_estimate(readings, model="physical", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                           earth_temperature_K=EARTH_TEMPERATURE_K, iterations=12):
    """See :func:`pilsencube.estimate` (method="least_squares"); the assumed scene's values are scalars here.

    Several starts (the vector estimate's Sun and the cube's eight corners, each with the vector
    estimate's Earth) are fitted at once, each reading scaled by its detector's brightest value; the best
    is refined with relative tolerances (see ``_tolerances``).
    """
    assumed = {"altitude_km": altitude_km, "albedo": albedo, "earth_temperature_K": earth_temperature_K}
    curves = model_curves(model, **assumed)
    start = vector_estimate(readings, model, **assumed)
    shape = np.shape(start.earth_az)
    earth = np.radians(np.stack([np.nan_to_num(start.earth_az), np.nan_to_num(start.earth_el)], axis=-1))
    suns = [np.stack([np.nan_to_num(start.sun_az), np.nan_to_num(start.sun_el)], axis=-1)]
    suns += [np.broadcast_to(np.stack(vector_to_azel(c), axis=-1), shape + (2,)) for c in CORNERS]
    params = np.stack([np.concatenate([np.radians(s), earth], axis=-1) for s in suns])  # (S, ..., 4)
    # Stage 1, every start, each reading scaled by its detector's brightest value: finds the basin.
    brightest = (curves["epd_sun"][1][0], curves["bpw_sun"][1][0], 100.0)
    fitted, cost = _fit(params, readings, model, assumed, brightest, iterations)
    best = np.argmin(cost, axis=0)
    params = np.take_along_axis(fitted, best[None, ..., None], axis=0)[0]
    # Stage 2, from the best: relative tolerances let the faces at grazing incidence settle the details.
    params, cost = _fit(params, readings, model, assumed, _tolerances(readings, curves), iterations)
    sun, nadir = _vectors(params[..., 0], params[..., 1]), _vectors(params[..., 2], params[..., 3])
    blind = tps_without_contrast(readings.tps_C)
    hidden = in_eclipse(sun, nadir, altitude_km) | (np.max(readings.bpw_A, axis=-1) <= 0) | blind
    sun_az, sun_el = (np.where(hidden, np.nan, angle) for angle in vector_to_azel(sun))
    earth_az, earth_el = (np.where(blind, np.nan, angle) for angle in vector_to_azel(nadir))
    per = {"sun": (sun_az, sun_el), "earth": (earth_az, earth_el), "cost": cost}
    return Estimate(sun_az=sun_az, sun_el=sun_el, earth_az=earth_az, earth_el=earth_el, per_detector=per,
                    method="least_squares", consistent=cost <= 18.0)
