"""Maximum likelihood: the scene whose readings, through the circuit that made them, best explain the 18 readings.

Each reading is weighted by its noise (:meth:`pilsencube.electronics.Electronics.reading_sigma`: the
analog noise and the ADC's quantisation, averaged) and compared with the circuit's noise-free
readback of the forward model (:meth:`~pilsencube.electronics.Electronics.mean_reading`: a clipped
channel predicts its clip). The unknowns are the Sun's and the Earth's directions (tangent-plane
steps, :mod:`pilsencube.likelihood`) and, when not given, the albedo and the Earth's temperature.

Start: the vector estimate (and the assumed or mean albedo and temperature), moved so that a Sun the
photodiodes see is not behind the Earth. Fit: batched Levenberg-Marquardt; the Jacobian by forward
differences at the start, then Broyden updates from each step's readings (one forward-model call per
iteration), differenced again where the steps go badly. Scenes whose photodiodes are dark are fitted for
nadir and the temperature with the Sun held behind the Earth (its unknown place there in the readings'
covariance). Scenes whose fit does not explain the
readings (chi-square above its 99.9 % point) are fitted again from the two corners of the cube that
explain them best, and the best fit kept; those still unexplained and still moving when their iterations
ran out go on from it (a fresh Jacobian, :data:`CONTINUE_ITERATIONS` more). Consistent fits are tried
from their mirror images too (the cube's symmetries near each direction, :data:`SYMMETRIES`), where the
readings do not already tell those apart; where one explains the readings as well and lies far off,
the 1-sigma widens to cover it (the thesis's tables are nearly symmetric so). Reported: the fit, its 1-sigma
uncertainty from the Fisher information at the solution, and NaN where the fit is still inconsistent
with the noise, or the readings do not determine a direction (the Sun in eclipse or dark photodiodes; the Earth with six
equal thermopiles, which leave the Sun as the photodiodes see it; a 1-sigma above :data:`UNDETERMINED_DEG`).

The real cube (``tolerances``, ``reject_faults``): the readings' covariance becomes the consider
covariance R + J_c P J_c^T of the hardware's tolerances (:func:`pilsencube.likelihood.consider_whitening`;
the residuals and Jacobians whitened by its Cholesky factor), so that a cube built within them is
neither rejected nor over-trusted; and a scene whose fit fails the chi-square test has its channels
tried as faulty (the largest normalised residuals, Baarda's w-test, and the channels farthest from
what each kind of photodiode alone, or a nadir found robustly, predicts; where none explains the
readings, or the best leaves out a thermopile, also the :data:`FAULT_CANDIDATES` thermopiles whose
absence a grid of nadirs and two Earth temperatures explains best, each fitted from its grid point), each
left out in turn and the scene fitted again, the best kept (``Estimate.faulty``), up to :data:`MAX_FAULTY`
channels. Channels the assumed hardware (``sensors``) marks faulty are left out from the start. See
:mod:`pilsencube.sensors`.

The mapped Earth (``earth_spread``, :class:`pilsencube.earth_map.EarthSpread`): an unknown map of albedo
and OLR enters the same consider covariance (:func:`pilsencube.likelihood.earth_covariance`), taken at a
fit that ignores the map and again at each of two fits from it, so that a fit over a cloudy Earth is
neither rejected by the chi-square test nor over-trusted.

The forward model's angular responses are looked up in a 65536-row table
(:data:`pilsencube.scene.RESPONSE_TABLE_SIZE`): with 2048 rows the readings moved in steps comparable to
the noise, and most fits wandered through all their iterations.
"""
import itertools

import numpy as np
from scipy.stats import chi2

from .. import likelihood
from ..constants import EARTH_ALBEDO, EARTH_TEMPERATURE_K
from ..earth import CAP_NODES, angular_radius_rad
from ..geometry import vector_to_azel
from ..quantize import model_curves
from ..scene import READING_FIELDS, Readings, Scene
from ..sensors import NOMINAL, Tolerances, hardware_covariance
from .common import Estimate, tps_without_contrast
from .vector import vector_estimate

#: Consistency test: the chi-square of the weighted residuals below this quantile of its distribution.
CONSISTENCY_QUANTILE = 0.999
#: A scene's fit ends when a Gauss-Newton step could lower its chi-square by less than ``CONVERGED``
#: (the step is then a tenth of the uncertainty), when an accepted step did, or when an accepted step was
#: predicted to gain less than ``SETTLED`` (what is left after it is of second order): the chi-square
#: itself scatters by ~5.
CONVERGED = 1e-2
SETTLED = 1.0
#: The smallest Levenberg-Marquardt damping (relative to the diagonal).
MIN_DAMPING = 1e-9
#: An accepted step that gained less than this fraction of what the quadratic model foretold: the
#: Jacobian is differenced afresh at the new point rather than updated.
REFRESH = 0.5
#: Relative noise of ideal readings (no electronics given), and its floor: 1e-4 of the normal-incidence Sun.
IDEAL_RELATIVE_NOISE = 1e-3
#: How far outside the Earth's limb a start puts a Sun the photodiodes see, rad (0.2 deg).
EDGE_MARGIN_RAD = np.radians(0.2)
#: Of the eight corner starts of a retry, how many (those whose start explains the readings best) are fitted.
RETRY_STARTS = 2
#: Iterations a fit still unexplained (and still moving) after the corners goes on for, from its best point.
CONTINUE_ITERATIONS = 24
#: A direction whose 1-sigma exceeds this (deg) is reported undetermined, as :func:`pilsencube.evaluate.crlb`
#: reports its bound (the linearised uncertainty means nothing there).
UNDETERMINED_DEG = 90.0
CORNERS = np.array([[x, y, z] for x in (1, -1) for y in (1, -1) for z in (1, -1)], dtype=float) / np.sqrt(3)
#: The cube's 47 symmetries other than the identity (signed permutations of the body axes, reflections too).
SYMMETRIES = np.array([np.diag(signs) @ np.eye(3)[list(order)] for order in itertools.permutations(range(3))
                       for signs in itertools.product((1, -1), repeat=3)])[1:]
SYMMETRIES.setflags(write=False)
#: Mirrored starts: a fitted direction turned by each symmetry that moves it by less than this (deg).
MIRROR_DEG = 30.0
#: Of those, how many of each direction's nearest images are tried.
MIRROR_STARTS = 2
#: A mirrored start is fitted where its chi-square (noise only) is below this multiple of the first fit's
#: (noise only) plus the test's limit: elsewhere the readings already tell the two apart.
MIRROR_SCREEN = 10.0
#: Another explanation is far from the fit (an ambiguity) beyond this many of the fit's 1-sigma.
MIRROR_APART = 3.0


def _sigma(readings, electronics, curves):
    if electronics is not None:
        return likelihood.measured_sigma(readings, electronics)
    floors = [1e-4 * curves["epd_sun"][1][0], 1e-4 * curves["bpw_sun"][1][0], 0.01]
    return np.concatenate([IDEAL_RELATIVE_NOISE * np.abs(getattr(readings, f)) + floor
                           for f, floor in zip(("epd_A", "bpw_A", "tps_C"), floors)], axis=-1)


def _forward_jacobian(scene, base, model, electronics, free, sensors=None):
    """d readings / d unknowns by forward differences from ``base`` (the scenes' own readings), (n, 18, k).

    The displaced directions share one batched call; the albedo and temperature steps another, on the
    same geometry (one cap quadrature for both). An albedo near 1 steps down, staying inside [0, 1], and a
    temperature near 2000 K (the hottest Earth a Scene takes) steps down too.
    """
    steps = likelihood.STEPS[free]
    signed = np.broadcast_to(steps, scene.shape + (len(free),)).copy()
    if 4 in free:
        signed[:, free.index(4)] *= np.where(scene.albedo + steps[free.index(4)] > 1.0, -1.0, 1.0)
    if 5 in free:
        signed[:, free.index(5)] *= np.where(scene.earth_temperature_K + steps[free.index(5)] > 2000.0, -1.0, 1.0)
    angles = [i for i, p in enumerate(free) if p < 4]
    earths = [i for i, p in enumerate(free) if p >= 4]
    columns = [None] * len(free)
    if angles:
        offsets = np.moveaxis(signed[:, angles, None] * np.eye(len(angles)), -2, 0)  # (a, n, a)
        moved = likelihood.predicted_measured(likelihood.displaced(scene, offsets, [free[i] for i in angles]), model,
                                              electronics, sensors=sensors)
        for row, i in enumerate(angles):
            columns[i] = moved[row]
    if earths:
        albedo = np.stack([scene.albedo + (signed[:, i] if free[i] == 4 else 0.0) for i in earths])
        temperature = np.stack([scene.earth_temperature_K + (signed[:, i] if free[i] == 5 else 0.0) for i in earths])
        other = likelihood.predicted_measured(scene, model, electronics, earths=(albedo, temperature), sensors=sensors)
        for row, i in enumerate(earths):
            columns[i] = other[row]
    return np.stack([(c - base) / signed[:, i, None] for i, c in enumerate(columns)], axis=-1)


def _fit(scene, observed, sigma, model, electronics, free, iterations, sensors=None):
    """Levenberg-Marquardt over the ``free`` unknowns of a flat batch of scenes.

    The Jacobian is computed by forward differences at the start, then kept up to date by Broyden's
    rank-one update from each trial step's readings (accepted or not): an iteration costs one
    forward-model call. Where a step gained much less than foretold (``REFRESH``), or two failed, it is
    differenced again. A scene leaves the loop once converged (``CONVERGED``, ``SETTLED``): later
    iterations work on the scenes still moving only. Returns the fitted scenes, their chi-squares,
    each scene's last Jacobian (n, 18, len(free)) and readings (n, 18), and whether it was still moving
    when the iterations ran out (n,).
    """
    steps = likelihood.STEPS[free]
    k = len(free)
    eye = np.eye(k)
    base = likelihood.predicted_measured(scene, model, electronics, sensors=sensors)
    cost = np.sum(_whitened(observed - base, sigma) ** 2, axis=-1)
    jacobians = _forward_jacobian(scene, base, model, electronics, free, sensors)
    damping = np.full(cost.shape, 1e-3)
    rejected = np.zeros(cost.shape, dtype=int)
    active = np.arange(cost.size)
    for _ in range(iterations):
        if active.size == 0:
            break
        now, obs, sig, jac = _rows(scene, active), observed[active], sigma[active], jacobians[active]
        weighted = _whitened_jacobian(jac, sig)
        jtj = np.swapaxes(weighted, -1, -2) @ weighted
        grad = np.swapaxes(weighted, -1, -2) @ _whitened(obs - base[active], sig)[..., None]
        # Marquardt's scaling. An unknown the readings hardly see (the Sun deep in eclipse) does not move:
        # its steps would come from round-off and throw the fit out of the shadow.
        diagonal = np.diagonal(jtj, axis1=-2, axis2=-1)
        floor = 1e-9 * np.max(diagonal, axis=-1, keepdims=True) + 1e-300
        blind = diagonal < floor
        jtj = np.where(blind[:, :, None] | blind[:, None, :], 0.0, jtj) + blind[:, :, None] * eye
        grad = np.where(blind[..., None], 0.0, grad)
        lhs = jtj + damping[active, None, None] * np.maximum(diagonal, floor)[..., None] * eye
        with np.errstate(invalid="ignore"):
            step = np.linalg.solve(lhs, grad)[..., 0]
            # What an undamped Gauss-Newton step could gain, on the local quadratic model.
            reachable = np.sum(grad[..., 0] * np.linalg.solve(jtj + floor[..., None] * eye, grad)[..., 0], axis=-1)
        step = np.where(np.isfinite(step), step, 0.0)
        trial = likelihood.moved(now, step, free)
        trial_base = likelihood.predicted_measured(trial, model, electronics, sensors=sensors)
        trial_cost = np.sum(_whitened(obs - trial_base, sig) ** 2, axis=-1)
        # Broyden: the readings moved by (trial - base) for the unknowns' change; scaled by the steps so
        # that radians, albedo and kelvins weigh alike.
        taken = step.copy()
        for col, name in ((4, "albedo"), (5, "earth_temperature_K")):
            if col in free:
                taken[:, free.index(col)] = getattr(trial, name) - getattr(now, name)
        weights = taken / steps**2
        norm = np.sum(taken * weights, axis=-1)
        update = ((trial_base - base[active]) - np.einsum("nij,nj->ni", jac, taken))[..., None] * weights[:, None, :]
        with np.errstate(invalid="ignore", divide="ignore"):
            jacobians[active] = np.where((norm > 0)[:, None, None], jac + update / norm[:, None, None], jac)
        better = trial_cost < cost[active]
        gain = cost[active] - trial_cost
        kept = _where(better, trial, now)
        scene = Scene._trusted(**{name: _put(getattr(scene, name), active, getattr(kept, name)) for name in _FIELDS})
        base[active] = np.where(better[:, None], trial_base, base[active])
        cost[active] = np.where(better, trial_cost, cost[active])
        # Floored: far below it a degenerate (Broyden) Jacobian leaves the system singular in floating point.
        damping[active] = np.where(better, np.maximum(damping[active] / 5, MIN_DAMPING), damping[active] * 5)
        rejected[active] = np.where(better, 0, rejected[active] + 1)
        # Where the quadratic model foretold the gain of a long step badly, or two steps failed, Broyden's
        # Jacobian is not good enough: differences afresh.
        foretold = 2 * np.sum(grad[..., 0] * step, axis=-1) - np.einsum("ni,nij,nj->n", step, jtj, step)
        with np.errstate(invalid="ignore", divide="ignore"):
            poor = better & ~(gain > REFRESH * foretold) & (reachable > 10 * SETTLED)
        stale = active[poor | (rejected[active] >= 2)]
        if stale.size:
            jacobians[stale] = _forward_jacobian(_rows(scene, stale), base[stale], model, electronics, free, sensors)
            rejected[stale] = 0
        converged = (reachable < CONVERGED) | (better & ((gain < CONVERGED) | (reachable < SETTLED)))
        active = active[~converged & (damping[active] < 1e8)]
    moving = np.zeros(cost.shape, dtype=bool)
    moving[active] = True
    return scene, cost, jacobians, base, moving


_FIELDS = ("sun", "nadir", "altitude_km", "albedo", "earth_temperature_K")


def _whitened(residual, sigma):
    """Residuals in units of their noise: divided by ``sigma`` (..., C), or ``sigma`` (n, C, C) a whitening
    matrix W (W^T W = C^-1, the inverse covariance of the readings) applied to each scene's residuals
    (residual's leading axes broadcast against n)."""
    if sigma.ndim == 3:
        return np.einsum("...ij,...j->...i", sigma, residual)
    return residual / sigma


def _whitened_jacobian(jac, sigma):
    """:func:`_whitened` for Jacobians (n, C, k)."""
    return sigma @ jac if sigma.ndim == 3 else jac / sigma[..., None]


def _tiled(sigma, count):
    """``count`` copies of the rows of ``sigma`` one after another (2-D: ``np.tile(sigma, (count, 1))``)."""
    return np.tile(sigma, (count, 1)) if sigma.ndim == 2 else np.concatenate([sigma] * count)


def _where(mask, a, b):
    """Scene-wise choice between two batches of scenes."""
    pick = lambda x, y: np.where(mask.reshape(mask.shape + (1,) * (x.ndim - mask.ndim)), x, y)  # noqa: E731
    return Scene._trusted(**{name: pick(getattr(a, name), getattr(b, name)) for name in _FIELDS})


def _rows(scene, rows):
    return Scene._trusted(**{name: getattr(scene, name)[rows] for name in _FIELDS})


def _put(values, rows, new):
    out = np.array(values)
    out[rows] = new
    return out


def _dusk_start(scene, observed, sigma, model, electronics, sensors=None):
    """The Sun behind the Earth where, of nine candidates, it best explains the readings (nadir, albedo and
    temperature as in ``scene``).

    Straight behind the Earth the visible ground is all night and the readings do not move with the
    Sun; near the limb part of the ground may be lit (dusk in view). The candidates: behind the centre,
    and eight points at 0.9 of the Earth's angular radius around it.
    """
    nadir = scene.nadir
    rho = angular_radius_rad(scene.altitude_km)[:, None]
    basis = likelihood.tangent_basis(nadir)  # (m, 2, 3)
    psi = np.arange(8) * np.pi / 4
    ring = (np.cos(0.9 * rho) * nadir[None] + np.sin(0.9 * rho)
            * (np.cos(psi)[:, None, None] * basis[None, :, 0] + np.sin(psi)[:, None, None] * basis[None, :, 1]))
    candidates = np.concatenate([nadir[None], ring])  # (9, m, 3)
    tiled = Scene(**{**{name: np.broadcast_to(getattr(scene, name), (9,) + getattr(scene, name).shape)
                        for name in _FIELDS}, "sun": candidates})
    costs = np.sum(_whitened(observed - likelihood.predicted_measured(tiled, model, electronics, sensors=sensors),
                             sigma) ** 2, axis=-1)
    return np.take_along_axis(candidates, np.argmin(costs, axis=0)[None, :, None], axis=0)[0]


def _group_fit(start, observed, sigma, model, electronics, free, iterations, corners, uncertain=None, sensors=None,
               dropped=None):
    """Fit one group of scenes over the ``free`` unknowns; with ``corners``, inconsistent fits start again
    with the Sun at the cube's corners that best explain the readings (:data:`RETRY_STARTS` of the eight),
    and the best fit is kept; fits still inconsistent and still moving then go on for
    :data:`CONTINUE_ITERATIONS`.

    Returns the scenes, chi-squares, the chi-square limit and the 1-sigma uncertainties (deg) of the
    Sun and of nadir (NaN for a direction that is not free). ``uncertain``: the unknowns the
    uncertainty is computed over, when more than the fitted ones (held ones that the readings may still
    see, e.g. the Sun in eclipse near the limb: its position in the shadow is not known).
    """
    scene, cost, jac, base, moving = _fit(start, observed, sigma, model, electronics, free, iterations, sensors)
    limit = _chi2_limit(observed, electronics, len(free), dropped)
    retry = np.flatnonzero(cost > limit) if corners else np.array([], dtype=int)
    if retry.size:
        # The Sun at each corner of the cube (outside the Earth's disk), the RETRY_STARTS of them that
        # explain the readings best fitted, all in one batch (start-major), and the best fit of each scene.
        best = _rows(scene, retry)
        count = len(CORNERS)
        tiled = Scene._trusted(**{name: np.concatenate([getattr(best, name)] * count) for name in _FIELDS})
        rho = angular_radius_rad(tiled.altitude_km)[:, None] + EDGE_MARGIN_RAD
        starts = Scene._trusted(**{**{name: getattr(tiled, name) for name in _FIELDS},
                                   "sun": _apart(np.repeat(CORNERS, retry.size, axis=0), tiled.nadir, rho)})
        predicted = likelihood.predicted_measured(starts, model, electronics, sensors=sensors)
        start_cost = np.sum(_whitened(np.tile(observed[retry], (count, 1)) - predicted, _tiled(sigma[retry], count))
                            ** 2, axis=-1).reshape(count, retry.size)
        chosen = np.argsort(start_cost, axis=0, kind="stable")[:RETRY_STARTS]  # (RETRY_STARTS, m) corners
        flat = (chosen * retry.size + np.arange(retry.size)).ravel()
        tiles = (RETRY_STARTS, 1)
        fitted, fitted_cost, fitted_jac, fitted_base, fitted_moving = _fit(
            _rows(starts, flat), np.tile(observed[retry], tiles), _tiled(sigma[retry], RETRY_STARTS), model,
            electronics, free, iterations, sensors)
        choice = np.argmin(np.concatenate([cost[retry][None], fitted_cost.reshape(RETRY_STARTS, retry.size)]), axis=0)
        improved = choice > 0
        pick = (choice - 1) * retry.size + np.arange(retry.size)
        rows, picked = retry[improved], pick[improved]
        scene = Scene._trusted(**{name: _put(getattr(scene, name), rows, getattr(fitted, name)[picked])
                                  for name in _FIELDS})
        cost, jac = _put(cost, rows, fitted_cost[picked]), _put(jac, rows, fitted_jac[picked])
        base, moving = _put(base, rows, fitted_base[picked]), _put(moving, rows, fitted_moving[picked])
    # Fits still unexplained and still moving when their iterations ran out go on from where they stopped,
    # with a fresh Jacobian: behind a circuit that clips (the thesis's, its thermopiles all at one code) a
    # fit crawls along the clipped channels' kinks. One that settled where it cannot explain the readings
    # (a faulty channel, a cube other than the one assumed) is left as it is.
    slow = np.flatnonzero((cost > limit) & moving) if corners else np.array([], dtype=int)
    if slow.size:
        fitted, fitted_cost, fitted_jac, fitted_base, _ = _fit(_rows(scene, slow), observed[slow], sigma[slow],
                                                               model, electronics, free, CONTINUE_ITERATIONS,
                                                               sensors)
        better = fitted_cost < cost[slow]
        rows = slow[better]
        scene = Scene._trusted(**{name: _put(getattr(scene, name), rows, getattr(fitted, name)[better])
                                  for name in _FIELDS})
        cost, jac = _put(cost, rows, fitted_cost[better]), _put(jac, rows, fitted_jac[better])
        base = _put(base, rows, fitted_base[better])
    # The uncertainty as the Cramér-Rao bound has it: the Jacobian and the noise at the fit.
    if uncertain is not None:  # the held unknowns' columns differenced at the fit, the others kept
        held = [p for p in uncertain if p not in free]
        extra = _forward_jacobian(scene, base, model, electronics, held, sensors)
        # A Sun deeper in the shadow than EDGE_MARGIN_RAD lights no ground the cube sees (the shadow is the
        # Earth's disk): its columns there are the cap quadrature's alone (its azimuths are laid out from
        # the Sun's projection), steep near nadir, and through them nadir's 1-sigma grew past
        # UNDETERMINED_DEG. Left out (the Sun blind); that bounded effect is in the weights instead
        # (:func:`_shadow_spread`).
        extra = np.where(_in_shadow(scene)[:, None, None] & np.isin(held, (0, 1)), 0.0, extra)
        jac = np.stack([jac[..., free.index(p)] if p in free else extra[..., held.index(p)] for p in uncertain],
                       axis=-1)
        free = uncertain
    cov = likelihood.fisher_covariance(_whitened_jacobian(jac, sigma), np.ones(observed.shape))
    where = {p: free.index(p) for p in free}

    def sigma_deg(first, second):
        if first not in where:
            return np.full(cost.shape, np.nan)
        i, j = where[first], where[second]
        return np.degrees(np.sqrt(cov[..., i, i] + cov[..., j, j]))

    return scene, cost, np.broadcast_to(limit, cost.shape).copy(), sigma_deg(0, 1), sigma_deg(2, 3)


def _in_shadow(scene):
    """Where the Sun is behind the Earth's disk by more than :data:`EDGE_MARGIN_RAD`, (n,) bool."""
    return (np.sum(scene.sun * scene.nadir, axis=-1)
            > np.cos(angular_radius_rad(scene.altitude_km) - EDGE_MARGIN_RAD))


#: Positions of the Sun in the shadow whose readings give ``_shadow_spread``.
SHADOW_SUNS = 8


def _shadow_spread(scene, model, electronics, sensors):
    """How the readings of each scene scatter with the Sun's unknown position behind the Earth, (n, C, K).

    Behind the disk the Sun lights no ground the cube sees (the shadow is the disk: a terminator in
    view needs the Sun outside it), so the readings depend on it only through the forward model's cap
    quadrature, whose azimuth nodes are laid out from the Sun's projection (:data:`pilsencube.earth.CAP_NODES`:
    a pattern that repeats every node spacing, by up to ~5 thermopile noise rms on the designed cube).
    The Sun at :data:`SHADOW_SUNS` azimuths spread evenly over one node spacing, halfway to the limb,
    nadir and the rest as fitted: the readings' deviations from their mean, over sqrt(K), in
    :func:`pilsencube.likelihood.predicted_measured`'s units (U with U U^T their covariance).
    """
    n_azimuth = CAP_NODES[1]
    psi = np.arange(SHADOW_SUNS) * (2 * np.pi / n_azimuth / SHADOW_SUNS)
    basis = likelihood.tangent_basis(scene.nadir)
    half = 0.5 * angular_radius_rad(scene.altitude_km)[:, None]
    suns = (np.cos(half) * scene.nadir + np.sin(half) * (np.cos(psi)[:, None, None] * basis[None, :, 0]
                                                        + np.sin(psi)[:, None, None] * basis[None, :, 1]))
    tiled = Scene._trusted(**{**{name: np.concatenate([getattr(scene, name)] * SHADOW_SUNS) for name in _FIELDS},
                              "sun": suns.reshape(-1, 3)})
    values = likelihood.predicted_measured(tiled, model, electronics, sensors=sensors).reshape(
        (SHADOW_SUNS,) + scene.shape + (-1,))
    return np.moveaxis(values - values.mean(axis=0), 0, -1) / np.sqrt(SHADOW_SUNS)


#: Nadirs of ``_nadir_grid`` (a golden-angle spiral: ~14 deg apart), and how many times the scenes still
#: unexplained start again from it, at the fitted Sun and then at the vector estimate's (chapter 6's 688 sunlit
#: scenes behind the thesis circuit: the Sun found in 527 after one round, 546 after two, 548 after three).
NADIR_GRID = 200
NADIR_ROUNDS = 2


def _nadir_grid(scene, observed, weights, model, electronics, sensors, outside):
    """Each scene's nadir moved to the grid direction whose readings best explain ``observed``, the albedo
    solved there, (m,) scenes (the Sun and the temperature as in ``scene``).

    :data:`NADIR_GRID` directions; a Sun the photodiodes see kept ``outside`` (rad) of nadir. The
    readings at albedo 0 and 0.3 (one cap quadrature, :func:`pilsencube.likelihood.predicted_measured`'s
    ``earths``) give each reading's albedo slope, and the albedo in [0, 1] that best explains the
    whitened readings on that line, and its chi-square, scores the point: held at the start's albedo, the
    score ranked the nadirs by how well they match that albedo. The thesis's tables (the Earth built in)
    have no slope: there the scene's albedo.
    """
    i = np.arange(NADIR_GRID) + 0.5
    z = 1 - 2 * i / NADIR_GRID
    phi = np.pi * (1 + 5**0.5) * i
    grid = np.stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z], -1)
    m = scene.shape[0]
    sun = np.tile(scene.sun, (NADIR_GRID, 1))
    nadir = _apart(np.repeat(grid, m, axis=0), sun, outside)
    temperature = np.tile(scene.earth_temperature_K, NADIR_GRID)
    tiled = Scene._trusted(sun=sun, nadir=nadir, earth_temperature_K=temperature,
                           **{name: np.tile(getattr(scene, name), NADIR_GRID) for name in ("altitude_km", "albedo")})
    dark, lit = likelihood.predicted_measured(tiled, model, electronics, sensors=sensors, earths=(
        np.stack([np.zeros(tiled.shape), np.full(tiled.shape, 0.3)]), np.stack([temperature, temperature])))
    shape = (NADIR_GRID, m, -1)
    slope = _whitened((lit - dark).reshape(shape) / 0.3, weights)
    rest = _whitened(observed - dark.reshape(shape), weights)
    size = np.sum(slope**2, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        albedo = np.where(size > 0, np.clip(np.sum(slope * rest, axis=-1) / size, 0.0, 1.0), scene.albedo)
    cost = np.sum((rest - np.where(size > 0, albedo, 0.0)[..., None] * slope) ** 2, axis=-1)
    best = np.argmin(cost, axis=0) * m + np.arange(m)
    return Scene._trusted(**{**{name: getattr(scene, name) for name in _FIELDS}, "nadir": nadir[best],
                             "albedo": albedo.ravel()[best]})


def _chi2_limit(observed, electronics, fitted, dropped=None):
    """The chi-square test's limit of each scene: the :data:`CONSISTENCY_QUANTILE` of a chi-square whose
    degrees of freedom are the readings' (each weighted by its share of the noise,
    :meth:`~pilsencube.electronics.Electronics.dof_weights`, taken at the ``observed`` readings in measured
    units: a reading at an end code of the ADC's range, or a photodiode at its dark offset's code, carries
    no noise and counts 0), less the ``fitted`` unknowns, without the ``dropped`` channels (a mask, the
    shape of ``observed``: a channel left out counts nothing, whatever its weight); at least 1. Taken at
    the readings, not at a fit, the count is the same for every fit of a scene: a fit cannot gain degrees of
    freedom by lighting a dark face a little."""
    if electronics is None:
        weights = np.ones(observed.shape)
    else:
        f = observed.shape[-1] // 3
        weights = np.concatenate(electronics.dof_weights(observed[..., :f], observed[..., f:2 * f],
                                                         observed[..., 2 * f:]), axis=-1)
    if dropped is not None:
        weights = np.where(dropped, 0.0, weights)
    dof = np.sum(weights, axis=-1) - fitted
    return chi2.ppf(CONSISTENCY_QUANTILE, np.maximum(dof, 1.0))


def _apart(v, fixed, angle_rad):
    """``v`` turned away from ``fixed`` (in their common plane) to at least ``angle_rad`` from it."""
    cos_now = np.sum(v * fixed, axis=-1, keepdims=True)
    across = v - cos_now * fixed
    norm = np.linalg.norm(across, axis=-1, keepdims=True)
    across = np.where(norm > 1e-12, across / np.where(norm > 1e-12, norm, 1.0),
                      likelihood.tangent_basis(fixed)[..., 0, :])
    turned = np.cos(angle_rad) * fixed + np.sin(angle_rad) * across
    return np.where(cos_now > np.cos(angle_rad), turned, v)


def ml_estimate(readings, model="physical", altitude_km=600.0, albedo=None, earth_temperature_K=None,
                electronics=None, iterations=12, sensors=None, tolerances=None, reject_faults=None,
                earth_spread=None):
    """Maximum-likelihood Sun and nadir (and albedo, Earth temperature) from a batch of readings.

    What :func:`pilsencube.estimate` runs for ``method="ml"``; the assumed values are scalars here,
    None = unknown (fitted). Scenes whose photodiodes show no Sun (the vector estimate finds none) are
    fitted for nadir and the Earth's temperature, the Sun held behind the Earth where it best explains
    the readings (``_dusk_start``) and the albedo left as assumed (reported NaN when unknown): no
    reading sees it then. A Sun free in the shadow only slows the fit (its steps cross the limb). Behind the
    Earth's disk it lights no ground in view, and its unknown position moves the readings only through the
    cap quadrature's azimuths (laid out from the Sun's projection; up to ~5 noise rms of a thermopile on
    the designed cube): that spread, over eight Suns in the shadow, enters the readings' covariance,
    twice (the held Sun's and the true one's), as the hardware's tolerances do. Those the fit cannot
    explain so are fitted again with every unknown free, like the others.

    Parameters
    ----------
    readings : pilsencube.Readings
        Any batch shape (...,); the 18 readings of each scene (EPD 1-6 and BPW 1-6 in A, TPS 1-6 in deg C).
    model : {"physical", "thesis"}
        The forward model that predicts the readings (and whose curves the vector start inverts).
    altitude_km : float, km
        The altitude the fit assumes (above the mean Earth radius).
    albedo : float or None
        The Lambertian albedo in [0, 1], or None: unknown, fitted (started at 0.30).
    earth_temperature_K : float or None, K
        The Earth's blackbody temperature, or None: unknown, fitted (started at 288 K).
    electronics : pilsencube.electronics.Electronics, optional
        The circuit that made the readings: its noise weights them and its readback is predicted. None:
        ideal readings, weighted by :data:`IDEAL_RELATIVE_NOISE` of each reading.
    iterations : int
        The most Levenberg-Marquardt iterations per fit (the fit ends earlier, see :data:`CONVERGED`).
    sensors : pilsencube.sensors.SensorSet, optional
        The hardware assumed (default PilsenCUBE as designed, e.g. a calibration's ``Calibration.sensors``);
        its faulty channels are left out.
    tolerances : pilsencube.sensors.Tolerances, optional
        How far the true hardware may be from ``sensors``: carried into the readings' covariance.
    reject_faults : bool, optional
        Leave out channels the residuals show faulty (default: True with ``tolerances``).
    earth_spread : pilsencube.earth_map.EarthSpread, optional
        How far the Earth may be from the uniform one the fit assumes (an unknown map of albedo and OLR):
        carried into the readings' covariance (:func:`pilsencube.likelihood.earth_covariance`), as
        ``tolerances`` are. None, or a spread of zero: the uniform Earth (results unchanged).

    Returns
    -------
    Estimate
        With ``sun_sigma_deg``, ``earth_sigma_deg`` (1-sigma from the Fisher information at the fit),
        ``albedo`` and ``earth_temperature_K`` (fitted, or the given values), ``consistent`` (chi-square
        test passed) and ``per_detector["chi2"]``; ``faulty`` (with ``reject_faults``): the channels left
        out of each scene's fit, and ``fault_ambiguous``: where another channel left out instead explains
        the readings as well (see Notes).

    Notes
    -----
    With ``tolerances`` the readings' covariance is the consider covariance R + J_c P J_c^T
    (:func:`pilsencube.likelihood.consider_whitening`): J_c each reading's derivative with respect to its
    channel's hardware parameters (:func:`pilsencube.likelihood.hardware_derivatives`), P the
    tolerances' variances. It is evaluated at the start (the vector estimate) and the scenes are fitted;
    then again at that fit, and fitted once more from it. The chi-square, the test and the reported
    uncertainties use the covariance at the fit.

    ``reject_faults`` (default: True with ``tolerances``): while a scene's fit fails the chi-square test,
    candidate channels are left out one at a time and the scene fitted again from a start suited to each
    (the largest normalised residuals, Baarda's w-test: the residual over its own rms after the fit; the
    channels farthest from what one kind of photodiode alone or a robust nadir predicts; and, where none
    of those explains the readings or the best leaves out a thermopile, the :data:`FAULT_CANDIDATES`
    thermopiles whose absence a grid of nadirs explains best); the best fit is kept, at most
    :data:`MAX_FAULTY` channels left out (the test's degrees of freedom one fewer each). A stuck thermopile
    and the one opposite it can explain the readings equally well: where a candidate fit that leaves out
    other channels passes the test too, its chi-square within :data:`EQUALLY_GOOD` of the kept one's (a
    likelihood ratio below 100), ``fault_ambiguous`` is True and the reported 1-sigmas are widened to
    sqrt(sigma^2 + d^2), d the angle between the two fits' directions (the Sun's, the Earth's), so that
    they cover either explanation; past :data:`UNDETERMINED_DEG` the direction is NaN. A fault that a
    healthy cube at another nadir and Earth temperature explains is not seen at all
    (``benchmarks/real_cube.py`` counts both).

    Mirrored explanations: every consistent fit is tried from the mirror images of its directions (the
    cube's symmetries that move a direction least, within :data:`MIRROR_DEG`), where the readings do not
    already rule them out. Where such a fit passes the test too and lies more than :data:`MIRROR_APART`
    sigma away, the better fit is kept and its 1-sigmas widen to sqrt(sigma^2 + d^2), d the angle to the
    other explanation, as for equally good faults: widened rather than NaN, since the truth is one of the
    two and the direction is still known to within d (past :data:`UNDETERMINED_DEG`, NaN). The thesis's
    tables need it (a face sees the Earth alike on either side of a face plane); on the physical model
    almost no scene does. Where the thermopiles show no Earth (the thesis circuit) and the first fit
    fails the test, nadir is searched on a grid (:data:`NADIR_GRID` directions, the albedo solved at each)
    at the fitted Sun and the scene fitted again from the best point.

    References
    ----------
    Kay 1993, ch. 3 (the Cramér-Rao bound, the Fisher information) and ch. 7 (maximum likelihood);
    Markley & Crassidis 2014 (attitude estimation from vector measurements).

    Examples
    --------
    Two scenes with ideal readings: the fit finds the directions, with their 1-sigma uncertainty, and
    the albedo and Earth temperature that made them:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.attitude.ml import ml_estimate
    >>> sun = pc.azel_to_vector([30.0, 120.0], [20.0, -10.0])
    >>> nadir = pc.azel_to_vector([200.0, 300.0], [-40.0, 30.0])
    >>> est = ml_estimate(pc.simulate(pc.Scene(sun=sun, nadir=nadir)))
    >>> np.round([est.sun_az, est.sun_el], 1).tolist()  # deg
    [[30.0, 120.0], [20.0, -10.0]]
    >>> est.consistent.tolist(), bool(np.all(est.earth_sigma_deg < 0.1))  # chi-square test; 1-sigma < 0.1 deg
    ([True, True], True)
    >>> np.round(est.albedo, 3).tolist(), np.round(est.earth_temperature_K, 1).tolist()  # fitted; K
    ([0.3, 0.3], [288.0, 288.0])
    """
    start_albedo = EARTH_ALBEDO if albedo is None else albedo
    start_temperature = EARTH_TEMPERATURE_K if earth_temperature_K is None else earth_temperature_K
    assumed = {"altitude_km": altitude_km, "albedo": start_albedo, "earth_temperature_K": start_temperature}
    shape = readings.shape
    faces = readings.epd_A.shape[-1]
    readings = Readings(**{f: getattr(readings, f).reshape(-1, faces) for f in READING_FIELDS}, model=readings.model)
    observed = likelihood.measured(likelihood.stacked(readings), electronics)
    sigma = _sigma(readings, electronics, model_curves(model, **assumed))
    free = [0, 1, 2, 3] + [k for k, value in ((4, albedo), (5, earth_temperature_K)) if value is None]
    vector = vector_estimate(readings, model, **assumed)
    photodiodes_dark = ~np.isfinite(vector.sun_vector[:, 0])
    no_earth = ~np.isfinite(vector.earth_vector[:, 0]) | tps_without_contrast(readings.tps_C)
    nadir0 = np.nan_to_num(vector.earth_vector, nan=-1.0)  # no direction from the TPS: start anywhere
    sun0 = np.where(np.isfinite(vector.sun_vector), vector.sun_vector, nadir0)
    # Where the photodiodes see the Sun, the start must not hide it behind the Earth: a fit cannot leave
    # an eclipse (no reading moves with the Sun there). Nadir is turned away to just outside the limb.
    outside = angular_radius_rad(altitude_km) + EDGE_MARGIN_RAD
    nadir0 = np.where(np.isfinite(vector.sun_vector[:, :1]), _apart(nadir0, sun0, outside), nadir0)
    n = observed.shape[0]
    fit = {"sun": sun0, "nadir": nadir0, "albedo": np.full(n, float(start_albedo)),
           "earth_temperature_K": np.full(n, float(start_temperature)), "cost": np.zeros(n), "limit": np.zeros(n),
           "sun_sigma": np.full(n, np.nan), "earth_sigma": np.full(n, np.nan)}

    told = None if sensors is None or sensors.healthy().is_nominal else sensors.healthy()
    # Channels the assumed hardware already marks faulty are left out from the start.
    known = np.zeros(observed.shape[-1], dtype=bool) if sensors is None else np.array([bool(f) for f in sensors.faults])
    removed = np.broadcast_to(known, observed.shape).copy()

    def run(rows, free_here, corners, uncertain=None, weights=None, begin=None):
        """Fit ``rows`` from the current fit, or from ``begin`` (a Scene) keeping only the better fits."""
        start = current(rows) if begin is None else begin
        weights = sigma if weights is None else weights
        scene, *rest = _group_fit(start, observed[rows], weights[rows], model, electronics, free_here, iterations,
                                  corners, uncertain, sensors=told,
                                  dropped=removed[rows] if removed.any() else None)
        kept = rest[0] < fit["cost"][rows] if begin is not None else np.ones(rows.size, dtype=bool)
        for name in ("sun", "nadir", "albedo", "earth_temperature_K"):
            fit[name][rows[kept]] = getattr(scene, name)[kept]
        for name, value in zip(("cost", "limit", "sun_sigma", "earth_sigma"), rest):
            fit[name][rows[kept]] = value[kept]

    def current(rows=slice(None)):
        return Scene(sun=fit["sun"][rows], nadir=fit["nadir"][rows], altitude_km=altitude_km,
                     albedo=fit["albedo"][rows], earth_temperature_K=fit["earth_temperature_K"][rows])

    def whitening(rows=slice(None), left_out=None, at=None, with_map=True):
        left_out = removed[rows] if left_out is None else left_out
        shaded = np.flatnonzero(photodiodes_dark[rows])
        if tolerances is None and (map_spread is None or not with_map) and shaded.size == 0:
            return _diagonal_weights(sigma[rows], left_out)
        at = current(rows) if at is None else at
        derivatives = {} if tolerances is None else likelihood.hardware_derivatives(at, model, electronics, told,
                                                                                     tolerances)
        extra = None if map_spread is None or not with_map else likelihood.earth_covariance(at, electronics,
                                                                                            map_spread)
        if shaded.size:
            # Where the photodiodes show no Sun it is held in the shadow, where it moves the readings only
            # through the cap quadrature (_shadow_spread): the held Sun's and the true one's places are
            # two independent draws, so their readings differ by twice that covariance.
            spread = _shadow_spread(_rows(at, shaded), model, electronics, told)
            shadow = np.zeros(at.shape + (observed.shape[-1],) * 2)
            shadow[shaded] = 2 * spread @ np.swapaxes(spread, -1, -2)
            extra = shadow if extra is None else extra + shadow
        assumed_tolerances = Tolerances.none() if tolerances is None else tolerances
        return likelihood.consider_whitening(sigma[rows], derivatives, assumed_tolerances, told, left_out, extra=extra)

    unseen_albedo = np.zeros(n, dtype=bool)

    def solve(weights, first, with_map=True):
        dark = np.flatnonzero(photodiodes_dark)
        plain = weights
        if dark.size:
            # Behind the Earth's centre first; where dusk in view leaves the readings unexplained, the Sun
            # moves to the best of the candidates near the limb (at the fitted nadir and temperature) and
            # they are fitted again.
            held, uncertain = [p for p in free if p not in (0, 1, 4)], [p for p in free if p != 4]
            if first:
                fit["sun"][dark] = nadir0[dark]
            if weights.ndim == 2:  # plain noise: the dark scenes' weights with the shadow's spread (whitening)
                weights = np.zeros(weights.shape + weights.shape[-1:])
                weights[dark] = whitening(dark, with_map=with_map)
            run(dark, held, corners=False, uncertain=uncertain, weights=weights)
            dusk = dark[fit["cost"][dark] > fit["limit"][dark]]
            if dusk.size:
                fit["sun"][dusk] = _dusk_start(current(dusk), observed[dusk], weights[dusk], model, electronics,
                                               sensors=told)
                run(dusk, held, corners=False, uncertain=uncertain, weights=weights)
            explained = fit["cost"][dark] <= fit["limit"][dark]
            unseen_albedo[dark[explained]] = albedo is None
            dark = dark[explained]
        others = np.setdiff1d(np.arange(n), dark)
        if others.size:
            run(others, free, corners=first, weights=plain)
        # Where the thermopiles show no Earth (the thesis circuit's, all at one code) the start's nadir is
        # a guess, and a fit from it most often ends in another basin: nadir from a grid scored by the
        # photodiodes' readings at the fitted Sun, the albedo solved at each grid point, fitted again.
        lost = others[(fit["cost"][others] > fit["limit"][others]) & no_earth[others]] if first else others[:0]
        for round_ in range(NADIR_ROUNDS):
            if lost.size == 0:
                break
            at = current(lost)
            if round_ % 2:  # a fit whose Sun went astray: the grid at the vector estimate's Sun
                at = Scene._trusted(**{**{name: getattr(at, name) for name in _FIELDS}, "sun": sun0[lost]})
            run(lost, free, corners=True, weights=plain,
                begin=_nadir_grid(at, observed[lost], plain[lost], model, electronics, told, outside))
            lost = lost[fit["cost"][lost] > fit["limit"][lost]]

    # An unknown map, like the hardware's tolerances, enters the readings' covariance; a spread of zero is
    # the uniform Earth.
    map_spread = None if earth_spread is None or earth_spread.is_zero else earth_spread
    if tolerances is None and map_spread is None:
        solve(whitening() if known.any() else sigma, first=True)
    elif map_spread is None:
        solve(whitening(), first=True)
        solve(whitening(), first=False)
    else:
        # The map's share depends on where each face looks, and over a mapped Earth the start (the vector
        # estimate) is degrees off: it is taken at a fit that ignores the map, then again at each fit.
        solve(sigma if tolerances is None else whitening(with_map=False), first=True, with_map=False)
        solve(whitening(), first=False)
        solve(whitening(), first=False)
    if reject_faults is None:
        reject_faults = tolerances is not None
    photodiodes_dark = ~np.isfinite(vector.sun_vector[:, 0])

    def refit(rows, begin, left_out):
        """``rows`` fitted again from ``begin`` with the channels ``left_out``: the scenes, chi-squares,
        limits and 1-sigmas, as :func:`_group_fit` gives them.

        Where the photodiodes show no Sun it is held behind the Earth's centre, wherever nadir begins, as
        in the first fit (held elsewhere it would light the cube)."""
        fitted = {name: np.array(getattr(begin, name), dtype=float) for name in _FIELDS}
        rest = [np.zeros(rows.size) for _ in range(4)]
        dark = photodiodes_dark[rows]
        held, uncertain = [p for p in free if p not in (0, 1, 4)], [p for p in free if p != 4]
        for where, free_here, corners, extra in ((np.flatnonzero(dark), held, False, uncertain),
                                                 (np.flatnonzero(~dark), free, True, None)):
            if where.size == 0:
                continue
            here = _rows(begin, where)
            if free_here is held:
                here = Scene._trusted(**{**{name: getattr(here, name) for name in _FIELDS}, "sun": here.nadir})
            here, *result = _group_fit(here, observed[rows[where]], whitening(rows[where], left_out[where], here),
                                       model, electronics, free_here, iterations, corners, extra, sensors=told,
                                       dropped=left_out[where])
            # The covariance again at the fit (first taken where the fault led), where the fit may yet pass.
            again = np.flatnonzero(result[0] <= HOPELESS * result[1]) if tolerances is not None else where[:0]
            if again.size:
                at, sub = _rows(here, again), rows[where[again]]
                moved, *second = _group_fit(at, observed[sub], whitening(sub, left_out[where[again]], at), model,
                                            electronics, free_here, iterations, corners, extra, sensors=told,
                                            dropped=left_out[where[again]])
                here = Scene._trusted(**{name: _put(getattr(here, name), again, getattr(moved, name))
                                         for name in _FIELDS})
                result = [_put(value, again, update) for value, update in zip(result, second)]
            for name in _FIELDS:
                fitted[name][where] = getattr(here, name)
            for store, value in zip(rest, result):
                store[where] = value
        return Scene._trusted(**fitted), rest
    ambiguous = np.zeros(n, dtype=bool)
    for _ in range(MAX_FAULTY if reject_faults else 0):
        excess = fit["cost"] - fit["limit"]
        bad = np.flatnonzero(excess > 0)
        if bad.size == 0:
            break
        # Candidates: the two channels with the largest normalised residuals after the fit, and the channel
        # farthest from what the Sun of each kind of photodiode alone predicts (a fault that pulled the fit
        # to itself hides among the residuals, not from the other kind). Each is left out in turn and the
        # scene fitted again (a photodiode under suspicion from the other kind's Sun; if still unexplained,
        # from the cube's corners), and the candidate whose fit explains the rest best is taken.
        start = current(bad)
        ranked = _ranked_channels(start, observed[bad], whitening(bad), model, electronics, free, told)
        candidates = [(ranked[:, 0], None), (ranked[:, 1], None)]
        suns = []
        # Each kind's own vector estimate, of the scenes searched only.
        one_kind = _one_kind_starts(Readings(**{f: getattr(readings, f)[bad] for f in READING_FIELDS},
                                             model=readings.model), model, assumed, model_curves(model, **assumed))

        def variance_at(scene):
            """Each reading's variance at ``scene`` (one or more copies of the rows ``bad``, one after another):
            noise and hardware (not ``spread``: the Earth's)."""
            noise = np.tile(sigma[bad] ** 2, (scene.shape[0] // bad.size, 1))
            if tolerances is None:
                return noise
            derivatives = likelihood.hardware_derivatives(scene, model, electronics, told, tolerances)
            return noise + np.diagonal(hardware_covariance(derivatives, tolerances, told or NOMINAL), axis1=-2,
                                       axis2=-1)
        variance = variance_at(start)
        # A thermopile's fault moves nadir: nadir from a grid, the Sun as fitted, by a cost that no single
        # channel can dominate (each squared normalised residual capped at ROBUST_CAP).
        robust = _robust_nadir(start, observed[bad], variance, model, electronics, told, outside)
        for kind in (0, 1):
            # That kind's Sun and nadir, the assumed albedo and temperature; where that kind sees no Sun,
            # the Sun behind the Earth (the fit cannot enter an eclipse).
            sun, nadir = one_kind[kind]
            nadir = np.where(np.isfinite(nadir[:, :1]), nadir, start.nadir)
            lit = np.isfinite(sun[:, :1])
            sun = np.where(lit, sun, nadir)
            seen = Scene(sun=sun, nadir=np.where(lit, _apart(nadir, sun, outside), nadir), altitude_km=altitude_km,
                         albedo=float(start_albedo), earth_temperature_K=float(start_temperature))
            suns.append(seen)
        # Each reading's distance in its spread where each start predicts it (at the fit a channel the fault
        # made bright has a wide spread, and one the fit left dark a narrow one); the three starts in one batch.
        every = Scene._trusted(**{name: np.concatenate([np.broadcast_to(v, seen.shape + np.shape(v)[1:]) for seen in
                                                        suns + [robust] for v in [getattr(seen, name)]])
                                  for name in _FIELDS})
        far = np.abs(np.tile(observed[bad], (3, 1)) - likelihood.predicted_measured(every, model, electronics,
                                                                                    sensors=told))
        far = np.split(far / np.sqrt(variance_at(every)), 3)
        for distance, seen in zip(far, suns + [robust]):
            candidates.append((np.argmax(np.where(removed[bad], -np.inf, distance), axis=-1), seen))
        # Then, where no candidate explains the readings or the best leaves out a thermopile: the
        # FAULT_CANDIDATES thermopiles whose absence a grid of nadirs and Earth temperatures explains best,
        # each from the grid's best point without it (the Sun behind the Earth where the photodiodes are
        # dark). A stuck thermopile pulls the fit (nadir, the Earth's temperature) to itself, and the
        # residuals then point at the others, most often the one opposite.
        thermopiles = range(2 * faces, 3 * faces)
        late = len(candidates)
        candidates += [(None, None)] * FAULT_CANDIDATES
        tried = []  # every candidate fit: (rows of bad, channels left out, Sun, nadir, chi-square, limit)
        best = {"excess": excess[bad].copy(), "left_out": removed[bad].copy(), "rest": [fit[k][bad].copy() for k in
                ("cost", "limit", "sun_sigma", "earth_sigma")], "scene": {k: fit[k][bad].copy() for k in
                ("sun", "nadir", "albedo", "earth_temperature_K")}}
        pending = []  # candidates not yet fitted: (rows of bad, channels left out, start)

        def flush():
            """The pending candidates fitted in one batch (a scene's fit does not depend on the others in it),
            then taken in their order: each scene keeps the fit that explains the rest best."""
            if not pending:
                return
            every = Scene._trusted(**{name: np.concatenate([np.broadcast_to(v, b.shape + np.shape(v)[1:])
                                                            for *_, b in pending for v in [getattr(b, name)]])
                                      for name in _FIELDS})
            scenes, results = refit(bad[np.concatenate([rows for rows, *_ in pending])], every,
                                    np.concatenate([left_out for _, left_out, _ in pending]))
            offset = 0
            for rows, left_out, _ in pending:
                part = slice(offset, offset + rows.size)
                offset += rows.size
                scene, rest = _rows(scenes, part), [value[part] for value in results]
                tried.append((rows, left_out, scene.sun, scene.nadir, rest[0], rest[1]))
                trial_excess = rest[0] - rest[1]
                better = trial_excess < best["excess"][rows]
                chosen = rows[better]
                best["excess"][chosen] = trial_excess[better]
                best["left_out"][chosen] = left_out[better]
                for store, value in zip(best["rest"], rest):
                    store[chosen] = value[better]
                for name in best["scene"]:
                    best["scene"][name][chosen] = getattr(scene, name)[better]
            pending.clear()
        for number in range(len(candidates)):
            if number == late:
                flush()
                needed = np.flatnonzero((best["excess"] > 0)
                                        | np.any((best["left_out"] & ~removed[bad])[:, 2 * faces:], axis=-1))
                if needed.size == 0:
                    break
                # The grid from the fit's Sun and from the BPWs' own (a thermopile's fault pulls the fitted Sun
                # too, through the albedo it puts on the photodiodes), the better kept for each thermopile.
                m = needed.size
                own = np.where(np.isfinite(one_kind[1][0][needed, :1]), suns[1].sun[needed], start.sun[needed])
                both = Scene._trusted(**{**{name: np.concatenate([getattr(start, name)[needed]] * 2)
                                            for name in _FIELDS}, "sun": np.concatenate([start.sun[needed], own])})
                (_, *alone), least = _robust_nadir(both, np.tile(observed[bad[needed]], (2, 1)),
                                                   np.tile(variance[needed], (2, 1)), model, electronics, told,
                                                   outside, without=thermopiles,
                                                   dark=np.tile(photodiodes_dark[bad[needed]], 2),
                                                   earths=((start_albedo, start_temperature),))
                second = least[:, m:] < least[:, :m]  # (thermopiles, m)
                least = np.where(second, least[:, m:], least[:, :m])
                alone = [_where(second[t], _rows(grid, np.arange(m, 2 * m)), _rows(grid, np.arange(m)))
                         for t, grid in enumerate(alone)]
                for k, order in enumerate(np.argsort(least, axis=0, kind="stable")[:FAULT_CANDIDATES]):
                    fields = {name: np.array(getattr(start, name), dtype=float) for name in _FIELDS}
                    for t, grid_start in enumerate(alone):
                        for name in _FIELDS:
                            fields[name][needed[order == t]] = getattr(grid_start, name)[order == t]
                    channel = np.full(bad.size, 2 * faces)  # rows not needed are never fresh below
                    channel[needed] = 2 * faces + order
                    candidates[late + k] = (channel, Scene._trusted(**fields), needed)
            candidate, origin = candidates[number][:2]
            fresh = ~removed[bad, candidate]
            if number >= late:
                fresh &= np.isin(np.arange(bad.size), candidates[number][2])
            for earlier, source, *_ in candidates[:number]:
                fresh &= (candidate != earlier) | (source is not origin)
            rows = np.flatnonzero(fresh)
            if rows.size == 0:
                continue
            left_out = removed[bad[rows]].copy()
            left_out[np.arange(rows.size), candidate[rows]] = True
            if origin is None:  # an EPD under suspicion starts from the BPWs' Sun, a BPW from the EPDs',
                kind = candidate[rows] // faces  # a thermopile from the robust nadir
                begin = _rows(start, rows)
                for k, seen in ((0, suns[1]), (1, suns[0]), (2, robust)):
                    begin = _where(kind == k, _rows(seen, rows), begin)
            else:
                begin = _rows(origin, rows)
            pending.append((rows, left_out, begin))
        flush()
        removed[bad] = best["left_out"]
        for name, value in best["scene"].items():
            fit[name][bad] = value
        for name, value in zip(("cost", "limit", "sun_sigma", "earth_sigma"), best["rest"]):
            fit[name][bad] = value
        _flag_equally_good(bad, tried, fit, removed, ambiguous, photodiodes_dark)
    # Mirrored explanations (the cube's symmetries near each fitted direction), where cheap and needed.
    _mirror_ambiguity(fit, observed, sigma, whitening, photodiodes_dark, removed, free, outside, model, electronics,
                      iterations, told, altitude_km, plain=tolerances is None and map_spread is None)
    scene = Scene(sun=fit["sun"], nadir=fit["nadir"], altitude_km=altitude_km, albedo=fit["albedo"],
                  earth_temperature_K=fit["earth_temperature_K"])
    cost = fit["cost"]
    consistent = cost <= fit["limit"]
    # Six equal thermopiles leave the Earth undetermined, not the Sun: the photodiodes see it all the same
    # (the Fisher information marginalises the poorly seen nadir, as crlb does). Each direction is
    # reported where the fit explains the readings and its own 1-sigma is determined.
    blind = tps_without_contrast(readings.tps_C) | ~consistent | ~(fit["earth_sigma"] <= UNDETERMINED_DEG)
    dark = (~consistent | ~(fit["sun_sigma"] <= UNDETERMINED_DEG) | scene.eclipsed
            | (np.max(readings.bpw_A, axis=-1) <= 0))
    sun_az, sun_el = (np.where(dark, np.nan, a) for a in vector_to_azel(scene.sun))
    earth_az, earth_el = (np.where(blind, np.nan, a) for a in vector_to_azel(scene.nadir))
    out = {"sun_az": sun_az, "sun_el": sun_el, "earth_az": earth_az, "earth_el": earth_el, "consistent": consistent,
           "sun_sigma_deg": np.where(dark, np.nan, fit["sun_sigma"]),
           "earth_sigma_deg": np.where(blind, np.nan, fit["earth_sigma"]),
           "albedo": np.where(consistent & ~unseen_albedo, scene.albedo, np.nan),
           "earth_temperature_K": np.where(consistent, scene.earth_temperature_K, np.nan)}
    out = {name: value.reshape(shape) for name, value in out.items()}
    faulty = removed.reshape(shape + (observed.shape[-1],)) if reject_faults else None
    return Estimate(**out, per_detector={"chi2": cost.reshape(shape), "chi2_limit": fit["limit"].reshape(shape)},
                    method="ml", faulty=faulty, fault_ambiguous=ambiguous.reshape(shape) if reject_faults else None)


def _mirror_ambiguity(fit, observed, sigma, whitening, dark, removed, free, outside, model, electronics, iterations,
                      sensors, altitude_km, plain=False):
    """Other explanations of the readings near a mirror image of each fit; where one is as good, the 1-sigma
    widens to cover it (in place, on ``fit``).

    A forward model may be nearly symmetric under a symmetry of the cube (the thesis's tables, whose faces
    see the Earth alike whichever side of a face plane it lies): the Earth (or the Sun) mirrored across a
    face plane, or turned a quarter about an axis, explains the readings as well, and a fit that started on
    one side stays there, confident. For each consistent fit each direction (the Sun only where the
    photodiodes see it) is turned by the :data:`MIRROR_STARTS` of the :data:`SYMMETRIES` that move it least,
    where they move it by less than :data:`MIRROR_DEG`; such a start is fitted where its chi-square (noise
    only) is below :data:`MIRROR_SCREEN` times the fit's plus the test's limit (on the physical model almost
    none is: its readings tell a mirror image apart), with the fit's weights and unknowns. Where such a fit
    passes the chi-square test and lies farther than :data:`MIRROR_APART` sigma from the first (the Sun or
    the Earth), the readings do not decide between them: the better of the two is kept (with the noise's
    weights alone; with a consider covariance the first) and each direction's
    1-sigma becomes sqrt(sigma^2 + d^2), d its angle to the farthest such explanation (deg). Widened rather
    than NaN: the truth is one of the explanations, and the direction is still known to within d, which a
    user (an attitude filter) can use. ``dark``: (n,) the photodiodes show no Sun (the Sun held behind the
    Earth, only nadir mirrored); ``whitening(rows, left_out, at)``: the weights; ``plain``: they are the
    noise's alone (the fits' chi-squares are then the noise-only ones the screen compares).
    """
    ok = fit["cost"] <= fit["limit"]
    rows, starts = [], []
    for body, sigma_key in (("nadir", "earth_sigma"), ("sun", "sun_sigma")):
        where = np.flatnonzero(ok & np.isfinite(fit[sigma_key]) & ((body == "nadir") | ~dark))
        v = fit[body][where]
        turned = np.einsum("gij,nj->ngi", SYMMETRIES, v)  # (m, 47, 3)
        cosine = np.sum(turned * v[:, None], axis=-1)
        # The MIRROR_STARTS nearest images of each direction, those within MIRROR_DEG.
        nearest = np.argsort(-cosine, axis=-1, kind="stable")[:, :MIRROR_STARTS]
        near = np.zeros(cosine.shape, dtype=bool)
        np.put_along_axis(near, nearest, True, axis=-1)
        near &= cosine > np.cos(np.radians(MIRROR_DEG))
        scene_of, which = np.nonzero(near)
        r = where[scene_of]
        candidate = turned[scene_of, which]
        if body == "nadir":
            sun = np.where(dark[r, None], candidate, fit["sun"][r])
            nadir = np.where(dark[r, None], candidate, _apart(candidate, sun, outside))
        else:
            nadir = fit["nadir"][r]
            sun = _apart(candidate, nadir, outside)
        rows.append(r)
        starts.append((sun, nadir))
    rows = np.concatenate(rows)
    if rows.size == 0:
        return
    start = Scene._trusted(sun=np.concatenate([a for a, _ in starts]), nadir=np.concatenate([b for _, b in starts]),
                           altitude_km=np.broadcast_to(np.asarray(altitude_km, dtype=float), fit["cost"].shape)[rows],
                           albedo=fit["albedo"][rows], earth_temperature_K=fit["earth_temperature_K"][rows])
    # The first fits' chi-square (noise only), each scene once, and the starts', in one forward-model call;
    # with the noise alone in the weights (``plain``) the fits' own chi-square is the first's.
    once = np.array([], dtype=int) if plain else np.unique(rows)
    first = Scene._trusted(**{name: fit[name][once] if name != "altitude_km" else
                              np.broadcast_to(np.asarray(altitude_km, dtype=float), fit["cost"].shape)[once]
                              for name in _FIELDS})
    every = np.concatenate([rows, once])
    values = likelihood.predicted_measured(Scene._trusted(**{name: np.concatenate([getattr(start, name),
                                                                                  getattr(first, name)])
                                                             for name in _FIELDS}), model, electronics, sensors=sensors)
    screen = np.sum(((observed[every] - values) * np.where(removed[every], 0.0, 1.0 / sigma[every])) ** 2, axis=-1)
    reference = fit["cost"].copy() if plain else np.zeros(fit["cost"].shape)
    reference[once] = screen[rows.size:]
    screen = screen[:rows.size]
    needed = screen <= MIRROR_SCREEN * (reference[rows] + fit["limit"][rows])
    rows, start = rows[needed], _rows(start, np.flatnonzero(needed))
    if rows.size == 0:
        return
    fitted = {name: np.array(getattr(start, name), dtype=float) for name in _FIELDS}
    cost, limit = np.full(rows.size, np.inf), np.zeros(rows.size)
    for here, free_here in ((np.flatnonzero(dark[rows]), [p for p in free if p not in (0, 1, 4)]),
                            (np.flatnonzero(~dark[rows]), free)):
        if here.size == 0:
            continue
        begin = _rows(start, here)
        scene, cost[here], limit[here], *_ = _group_fit(
            begin, observed[rows[here]], whitening(rows[here], at=begin), model, electronics, free_here, iterations,
            False, sensors=sensors, dropped=removed[rows[here]] if removed.any() else None)
        for name in _FIELDS:
            fitted[name][here] = getattr(scene, name)
    angle = {body: np.degrees(np.arccos(np.clip(np.sum(fitted[body] * fit[body][rows], axis=-1), -1.0, 1.0)))
             for body in ("sun", "nadir")}
    angle["sun"] = np.where(dark[rows], 0.0, angle["sun"])
    far = (cost <= limit) & ((angle["nadir"] > MIRROR_APART * fit["earth_sigma"][rows])
                             | (angle["sun"] > MIRROR_APART * np.nan_to_num(fit["sun_sigma"][rows])))
    if not far.any():
        return
    rows, cost = rows[far], cost[far]
    fitted = {name: value[far] for name, value in fitted.items()}
    angle = {body: value[far] for body, value in angle.items()}
    # The better explanation kept (the lowest chi-square of each scene's), the other ones' distances from it;
    # only where the weights are the noise's alone: a consider covariance (tolerances, a map) taken at each
    # fit makes their chi-squares incomparable (on chapter 10's mapped Earth the switch cost the Sun's p95).
    best = np.full(fit["cost"].shape, np.inf)
    np.minimum.at(best, rows, cost)
    switch = (cost == best[rows]) & (cost < fit["cost"][rows]) & plain
    old = {body: fit[body][rows].copy() for body in ("sun", "nadir")}
    chosen = np.flatnonzero(switch)
    chosen = chosen[np.unique(rows[chosen], return_index=True)[1]]
    for name in ("sun", "nadir", "albedo", "earth_temperature_K"):
        fit[name][rows[chosen]] = fitted[name][chosen]
    fit["cost"][rows[chosen]] = cost[chosen]
    for body, key in (("sun", "sun_sigma"), ("nadir", "earth_sigma")):
        # Every explanation (the first fit's too) against the one kept.
        spread = np.zeros(fit["cost"].shape)
        for v in (fitted[body], old[body]):
            d = np.degrees(np.arccos(np.clip(np.sum(v * fit[body][rows], axis=-1), -1.0, 1.0)))
            np.maximum.at(spread, rows, d)
        if body == "sun":
            spread = np.where(dark, 0.0, spread)
        fit[key] = np.where(spread > 0, np.hypot(fit[key], spread), fit[key])


#: The most channels a scene's fit leaves out as faulty (``reject_faults``).
MAX_FAULTY = 2
#: Of a scene's channels, those with the largest normalised residuals that are tried as the faulty one.
FAULT_CANDIDATES = 3
#: A candidate fit whose chi-square is above this many times its limit is not fitted again with the
#: covariance taken at it (``tolerances``): it cannot pass, and the second fit cost as much as the first.
HOPELESS = 10.0


#: Two explanations of a scene's readings, each leaving out its own channels, whose chi-squares differ by less
#: than this are equally good: a likelihood ratio below 100 does not say which channel is faulty.
EQUALLY_GOOD = 2 * np.log(100.0)


def _flag_equally_good(bad, tried, fit, removed, ambiguous, dark):
    """Flag (``ambiguous``) the scenes ``bad`` whose kept fit passes the chi-square test and that another
    candidate fit of the search, leaving out other channels, explains about as well: it passes the test
    too and its chi-square is within :data:`EQUALLY_GOOD` of the kept one's. Each such scene's 1-sigma
    (``fit["sun_sigma"]``, ``fit["earth_sigma"]``, deg) grows to cover the farthest of those
    explanations: sqrt(sigma^2 + d^2), d the angle between its direction and the kept one (the Sun's
    not where the photodiodes are ``dark``: it is not reported there). In place; (m,) ``bad``, each
    ``tried`` entry (rows of ``bad``, channels left out, Sun, nadir, chi-square, limit).
    """
    cost, limit = fit["cost"][bad], fit["limit"][bad]
    flagged = np.zeros(bad.size, dtype=bool)
    apart = {"sun": np.zeros(bad.size), "nadir": np.zeros(bad.size)}
    for rows, left_out, sun, nadir, trial_cost, trial_limit in tried:
        other = (np.any(left_out != removed[bad[rows]], axis=-1) & (trial_cost <= trial_limit)
                 & (cost[rows] <= limit[rows]) & (trial_cost <= cost[rows] + EQUALLY_GOOD))
        flagged[rows] |= other
        for name, direction in (("sun", sun), ("nadir", nadir)):
            angle = np.degrees(np.arccos(np.clip(np.sum(direction * fit[name][bad[rows]], axis=-1), -1.0, 1.0)))
            apart[name][rows] = np.maximum(apart[name][rows], np.where(other, angle, 0.0))
    apart["sun"] = np.where(dark[bad], 0.0, apart["sun"])
    ambiguous[bad] = flagged
    for name, key in (("sun", "sun_sigma"), ("nadir", "earth_sigma")):
        fit[key][bad] = np.where(flagged, np.hypot(fit[key][bad], apart[name]), fit[key][bad])


def _diagonal_weights(sigma, removed):
    """Whitening matrices of independent readings with the ``removed`` channels left out, (m, C, C)."""
    return np.where(removed[..., None, :], 0.0, np.eye(sigma.shape[-1]) / sigma[..., None, :])


#: Directions of nadir ``_robust_nadir`` tries, and the cap on each squared normalised residual.
ROBUST_NADIRS = 96
ROBUST_CAP = 100.0


def _robust_nadir(scene, observed, spread, model, electronics, sensors, outside, without=(), dark=None,
                  earths=()):
    """Each scene with nadir moved to the grid direction that best explains the readings robustly.

    ``ROBUST_NADIRS`` directions (a golden-angle spiral), the Sun and the rest as in ``scene``; the cost
    sums each channel's squared normalised residual (``spread``: their variances) capped at ``ROBUST_CAP``,
    so a single faulty channel cannot pull nadir to itself. A Sun the photodiodes see stays outside the
    Earth's disk (nadir turned away by ``outside`` rad where needed); where ``dark`` (the photodiodes see
    no Sun) the Sun stays behind the Earth's centre, wherever nadir is. ``earths``: (albedo, Earth
    temperature in K) pairs tried besides the scene's own (a faulty thermopile pulls the fitted ones,
    often to a bound of the albedo). With
    ``without`` (channels): a list, that scene and then, for each channel of ``without``, the grid's best
    with it left out (the same forward-model calls).
    """
    i = np.arange(ROBUST_NADIRS) + 0.5
    z = 1 - 2 * i / ROBUST_NADIRS
    phi = np.pi * (1 + 5**0.5) * i
    grid = np.stack([np.sqrt(1 - z**2) * np.cos(phi), np.sqrt(1 - z**2) * np.sin(phi), z], -1)
    m = scene.sun.shape[0]
    count = ROBUST_NADIRS * (1 + len(earths))
    sun = np.tile(scene.sun, (count, 1))
    directions = np.repeat(np.tile(grid, (1 + len(earths), 1)), m, axis=0)
    nadir = _apart(directions, sun, outside)
    if dark is not None:
        behind = np.tile(dark, count)[:, None]
        nadir = np.where(behind, directions, nadir)
        sun = np.where(behind, nadir, sun)
    albedo, temperature = (np.concatenate([np.tile(getattr(scene, name), ROBUST_NADIRS)]
                                          + [np.full(ROBUST_NADIRS * m, float(e[k])) for e in earths])
                           for k, name in enumerate(("albedo", "earth_temperature_K")))
    tiled = Scene._trusted(sun=sun, nadir=nadir, albedo=albedo, earth_temperature_K=temperature,
                           altitude_km=np.tile(scene.altitude_km, count))
    residual = np.tile(observed, (count, 1)) - likelihood.predicted_measured(tiled, model, electronics,
                                                                             sensors=sensors)
    capped = np.minimum(residual**2 / np.tile(spread, (count, 1)), ROBUST_CAP).reshape(count, m, -1)
    cost = np.sum(capped, axis=-1)
    out, least = [], []
    for channel in (None,) + tuple(without):
        kept = cost if channel is None else cost - capped[..., channel]
        best = np.argmin(kept, axis=0)
        least.append(kept[best, np.arange(m)])
        best = best * m + np.arange(m)
        out.append(Scene._trusted(**{**{name: getattr(scene, name) for name in _FIELDS}, "sun": sun[best],
                                     "nadir": nadir[best], "albedo": albedo[best],
                                     "earth_temperature_K": temperature[best]}))
    return (out, np.array(least[1:])) if without else out[0]


def _one_kind_starts(readings, model, assumed, curves):
    """The vector estimate's Sun and nadir from each kind of photodiode alone, [(sun, nadir)] for EPD, BPW.

    The other kind's readings are replaced by this kind's, scaled by the ratio of their normal-incidence
    Sun currents: a fault in the other kind then leaves the start alone.
    """
    ratio = curves["bpw_sun"][1][0] / curves["epd_sun"][1][0]
    out = []
    for epd, bpw in ((readings.epd_A, readings.epd_A * ratio), (readings.bpw_A / ratio, readings.bpw_A)):
        alone = vector_estimate(Readings(epd_A=epd, bpw_A=bpw, tps_C=readings.tps_C, model=readings.model), model,
                                **assumed)
        out.append((alone.sun_vector, alone.earth_vector))
    return out


def _ranked_channels(scene, observed, weights, model, electronics, free, sensors):
    """Each scene's channels by their normalised residual after the fit, largest first (Baarda's w-test), (m, C).

    With whitened Jacobian A = W J and whitened residuals e = W r, the residuals' own covariance after the
    fit is C - J (J^T C^-1 J)^-1 J^T; the normalised residual of channel c is (C^-1 r)_c / sqrt(Q_cc) with
    Q = W^T (I - A A^+) W. Channels already left out (zero columns of W) are never chosen.
    """
    base = likelihood.predicted_measured(scene, model, electronics, sensors=sensors)
    jac = _forward_jacobian(scene, base, model, electronics, free, sensors)
    a = weights @ jac
    e = np.einsum("mij,mj->mi", weights, observed - base)
    projector = np.eye(a.shape[1]) - a @ np.linalg.pinv(a)
    q = np.swapaxes(weights, -1, -2) @ projector @ weights
    u = np.einsum("mji,mj->mi", weights, np.einsum("mij,mj->mi", projector, e))
    diagonal = np.diagonal(q, axis1=-2, axis2=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        score = np.where(diagonal > 1e-12 * np.max(diagonal, axis=-1, keepdims=True),
                         np.abs(u) / np.sqrt(np.abs(diagonal)), -np.inf)
    return np.argsort(-score, axis=-1, kind="stable")


def _explained(readings, start, left_out, model="physical", electronics=None, tolerances=None, altitude_km=600.0,
               albedo=None, earth_temperature_K=None, iterations=12):
    """How well the scenes near ``start`` explain ``readings`` with the channels ``left_out``: the chi-square
    and its limit of each fit from ``start``, (n,) each. An oracle for studies of fault detection (the
    benchmark starts it from the true scene): no search, one fit (two with ``tolerances``, the covariance
    again at the first fit), the Sun held behind the Earth where the photodiodes show none, as
    :func:`ml_estimate` fits.
    """
    assumed = {"altitude_km": altitude_km, "albedo": EARTH_ALBEDO if albedo is None else albedo,
               "earth_temperature_K": EARTH_TEMPERATURE_K if earth_temperature_K is None else earth_temperature_K}
    observed = likelihood.measured(likelihood.stacked(readings), electronics)
    sigma = _sigma(readings, electronics, model_curves(model, **assumed))
    free = [0, 1, 2, 3] + [k for k, value in ((4, albedo), (5, earth_temperature_K)) if value is None]
    dark = ~np.isfinite(vector_estimate(readings, model, **assumed).sun_vector[:, 0])
    left_out = np.broadcast_to(left_out, observed.shape)
    cost, limit = np.zeros(dark.shape), np.zeros(dark.shape)
    for where, free_here in ((np.flatnonzero(dark), [p for p in free if p not in (0, 1, 4)]),
                             (np.flatnonzero(~dark), free)):
        if where.size == 0:
            continue
        scene = _rows(Scene(sun=np.where(dark[:, None], start.nadir, start.sun), nadir=start.nadir,
                            altitude_km=altitude_km, albedo=start.albedo,
                            earth_temperature_K=start.earth_temperature_K), where)
        for _ in range(1 if tolerances is None else 2):
            if tolerances is None:
                weights = _diagonal_weights(sigma[where], left_out[where])
            else:
                derivatives = likelihood.hardware_derivatives(scene, model, electronics, None, tolerances)
                weights = likelihood.consider_whitening(sigma[where], derivatives, tolerances, None, left_out[where])
            scene, cost[where], limit[where], *_ = _group_fit(scene, observed[where], weights, model, electronics,
                                                              free_here, iterations, False,
                                                              dropped=left_out[where])
    return cost, limit
