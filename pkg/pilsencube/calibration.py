"""In-flight calibration: every channel's scale, offset and normal from a batch of readings at unknown attitudes.

A cube tumbling through an orbit sees the Sun and the Earth from every side. Its readings depend on the
scene (the Sun's and nadir's directions, the albedo and the Earth's temperature: six unknowns per
sample) and on the hardware (per channel a scale factor, an offset and a normal: four unknowns, shared
by every sample). With thousands of samples the shared unknowns are over-determined and can be
estimated jointly with the scenes (Springmann & Cutler 2014 did this for RAX-2's photodiodes, with the
attitude from its other sensors; here the attitude is unknown too).

:func:`calibrate` runs a Gauss-Newton fit over both, the per-sample unknowns eliminated by the Schur
complement (each sample's 6 x 6 block inverted on its own, batched), so that only the P x P system of the
hardware parameters (P <= 4 x 18) is solved: a few seconds per iteration for an orbit's 5 800 samples.
The tolerances (:class:`pilsencube.sensors.Tolerances`) are the hardware's Gaussian prior.

What cannot be observed: a common rotation of every normal. Rotating every channel's normal and every
sample's Sun and nadir by one rotation leaves every reading as it was: the readings define the body
frame only up to the sensors' mean misalignment, which an attitude from these sensors inherits. The
calibration pins it: the normals' mean rotation from the design (the least-squares rotation,
:func:`common_rotation`) is held at zero by a constraint on the three directions of parameter space it
spans (a stiff penalty in the normal equations). The calibrated frame is therefore the sensors' mean
frame; to compare calibrated normals with true ones, take that rotation out of the truth first
(:func:`common_rotation`). Other combinations are weakly seen (a thermopile's normal, from the broad
Earth disk alone) and stay close to their prior; ``Calibration.sigma`` says how well each was found, and
``Calibration.tolerances`` gives the same 1-sigma per channel as :class:`pilsencube.sensors.Tolerances`, for
``estimate(readings, method="ml", sensors=cal.sensors, tolerances=cal.tolerances)``. The common rotation is
not in them: an estimate with the calibrated sensors is in the calibrated frame, and its 1-sigma covers the
error there; against the structure's frame the unseen mean misalignment (about ``alignment_deg / 2`` per axis
for six faces) adds to every direction.

Sources:

Springmann, J. C. and Cutler, J. W., "On-orbit calibration of photodiodes for attitude determination",
Journal of Guidance, Control, and Dynamics 37 (6), 2014, doi:10.2514/1.G000116.
"""
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from . import likelihood, orbit
from .attitude.ml import EDGE_MARGIN_RAD, _apart, _forward_jacobian, _sigma
from .attitude.vector import vector_estimate
from .constants import EARTH_ALBEDO, EARTH_TEMPERATURE_K
from .earth import angular_radius_rad
from .quantize import model_curves
from .scene import READING_FIELDS, Readings, Scene
from .sensors import NOMINAL, SensorSet, Tolerances, _tangent_basis, as_sensor_set

#: Per-sample unknowns (as :data:`pilsencube.likelihood.PARAMETERS`) and the rms of their weak priors about
#: the current value (directions 1 rad per step) or the nominal one (albedo 0.3, Earth temperature 50 K): they
#: only steady what a sample does not see (the Sun in eclipse, the albedo over the night side).
SCENE_PRIOR_SIGMA = np.array([1.0, 1.0, 1.0, 1.0, 0.3, 50.0])
#: Steps of the hardware parameters' derivatives: relative scale, offset (A; a thermopile's in V is
#: OFFSET_STEP_RATIO times it), normal tilt (rad: 1e-3 spans ~65 rows of the response table).
HARDWARE_STEPS = {"scale": 1e-4, "offset": 1e-12, "tilt1": 1e-3, "tilt2": 1e-3}
OFFSET_STEP_RATIO = 1e6
#: An iteration that lowers the total cost by less than this fraction ends the fit (once no sample is left out).
CONVERGED = 1e-3
#: ... or once the hardware's Gauss-Newton step is below this fraction of each parameter's 1-sigma.
STEP_IN_SIGMA = 0.2
#: Weight of the constraint that holds the normals' mean rotation at zero, relative to the largest
#: diagonal element of the hardware block.
GAUGE_WEIGHT = 1e6
#: Samples with a chi-square above this multiple of their channel count are left out of an iteration
#: (a sample the start has badly wrong, or a fault).
OUTLIER_CHI2_PER_CHANNEL = 50.0
#: ... or above this multiple of the median sample's (early on, when the prior hardware explains nothing well).
OUTLIER_MEDIANS = 20.0


@dataclass(frozen=True, eq=False)
class Calibration:
    """The result of :func:`calibrate`.

    Attributes
    ----------
    sensors : pilsencube.sensors.SensorSet
        The calibrated hardware: give it to ``estimate(..., sensors=...)``.
    parameters : tuple of str
        The hardware unknowns, e.g. ``"scale:bpw3"`` (relative), ``"offset:tps1"`` (A or V),
        ``"tilt1:epd2"``, ``"tilt2:epd2"`` (rad, in the tangent basis of the channel's prior normal).
    estimate : ndarray, (P,)
        Their values (changes from the prior ``sensors``).
    covariance : ndarray, (P, P)
        Their posterior covariance (the inverse of the Schur complement): the gauge direction has none.
    sigma : dict
        Per channel, (3F,) arrays: ``"scale"`` (relative), ``"offset"`` (A or V), ``"normal_deg"`` (the rms
        angle of the normal's uncertainty, deg); NaN where the parameter was not estimated.
    scenes : pilsencube.Scene, shape (N,)
        Each sample's fitted Sun, nadir, albedo and Earth temperature.
    chi2 : ndarray, shape (N,)
        Each sample's chi-square at the end (N samples, the readings' batch flattened).
    used : ndarray of bool, shape (N,)
        The samples the last iteration used (the others: chi-square per channel above
        :data:`OUTLIER_CHI2_PER_CHANNEL`).
    iterations : int
        The Gauss-Newton iterations run.
    history : tuple of float
        The total chi-square (plus prior) after each iteration.
    prior_tolerances : pilsencube.sensors.Tolerances or None
        The tolerances the calibration was given (its prior); what :attr:`tolerances` keeps for the
        parameters it did not estimate.

    Examples
    --------
    A cube whose photodiodes' gains are off by up to 2.6 %, calibrated from 20 noise-free samples in one
    iteration (:func:`calibrate` has a fuller example):

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube import calibration, evaluate
    >>> from pilsencube.sensors import NOMINAL, Tolerances
    >>> gains = Tolerances.only(gain=0.02)
    >>> cube = NOMINAL.perturbed(gains, np.random.default_rng(1))
    >>> readings = pc.simulate(evaluate.uniform_scenes(20, np.random.default_rng(0)), sensors=cube)
    >>> cal = calibration.calibrate(readings, tolerances=gains, iterations=1)
    >>> cal.parameters[:2], cal.estimate.shape, cal.covariance.shape  # a scale per photodiode channel
    (('scale:epd1', 'scale:epd2'), (12,), (12, 12))
    >>> cal.scenes.shape, cal.chi2.shape, cal.iterations
    ((20,), (20,), 1)
    """

    sensors: SensorSet
    parameters: tuple
    estimate: np.ndarray
    covariance: np.ndarray
    sigma: dict
    scenes: Scene
    chi2: np.ndarray
    used: np.ndarray
    iterations: int
    history: tuple
    prior_tolerances: Tolerances | None = None

    @property
    def tolerances(self):
        """The calibration's own 1-sigma uncertainties as per-channel :class:`~pilsencube.sensors.Tolerances`.

        The hardware's residual uncertainty after calibration, to give with the calibrated hardware:
        ``estimate(readings, method="ml", sensors=cal.sensors, tolerances=cal.tolerances)``. Per channel:
        ``gain`` and ``tps_gain`` from ``sigma``'s ``"scale"``, ``dark_A`` and ``tps_offset_V`` from its
        ``"offset"``, ``channel_alignment_deg`` from its ``"normal_deg"`` (over sqrt(2): per tangent axis);
        ``alignment_deg`` is 0 (every channel's normal was found on its own). A parameter the calibration
        did not estimate keeps its prior rms (``prior_tolerances``; ``exponent`` and ``tempco_per_K``
        always). The posterior's correlations between parameters are left out (diagonal).

        The common rotation of all normals is not in them. No reading sees it; the calibration defines
        the body frame as the sensors' mean frame (the rotation held at zero, :func:`common_rotation`), so
        its uncertainty there is zero, and the Sun and nadir an estimate finds with ``sensors`` are
        in that frame: their 1-sigma covers the error against the truth turned into it. Against the
        structure's (mechanical) frame the sensors' unknown mean misalignment adds to every direction
        alike; it is the prior's, about ``alignment_deg / 2`` per axis for six faces, and only a
        measurement of the frame from outside (another sensor, or the ground) can take it out.

        Returns
        -------
        pilsencube.sensors.Tolerances
            Per-channel arrays: ``gain`` (2F,), ``tps_gain`` and ``tps_offset_V`` (F,), ``dark_A`` (2F,),
            ``channel_alignment_deg`` (3F,); ``alignment_deg`` 0.

        Examples
        --------
        >>> import numpy as np
        >>> import pilsencube as pc
        >>> from pilsencube import calibration, evaluate
        >>> from pilsencube.sensors import NOMINAL, Tolerances
        >>> gains = Tolerances.only(gain=0.02)
        >>> cube = NOMINAL.perturbed(gains, np.random.default_rng(1))
        >>> from pilsencube.electronics import electronics_for
        >>> noise = electronics_for(pc.simulate(evaluate.uniform_scenes(200, np.random.default_rng(0))))
        >>> readings = pc.simulate(evaluate.uniform_scenes(200, np.random.default_rng(2)), noise=noise,
        ...                        rng=np.random.default_rng(3), sensors=cube)
        >>> cal = calibration.calibrate(readings, electronics=noise, tolerances=gains, iterations=3)
        >>> left = cal.tolerances
        >>> left.gain.shape, bool(np.all(left.gain < 0.1 * gains.gain)), float(np.max(left.tps_gain))
        ((12,), True, 0.0)
        """
        prior = Tolerances.none() if self.prior_tolerances is None else self.prior_tolerances
        rms = prior.for_channels(self.sensors)
        f = self.sensors.n_faces
        scale = np.where(np.isfinite(self.sigma["scale"]), self.sigma["scale"], rms["scale"])
        offset = np.where(np.isfinite(self.sigma["offset"]), self.sigma["offset"], rms["offset"])
        prior_tilt_deg = np.degrees(np.hypot(rms["face_tilt_rad"][self.sensors.face_of_channel],
                                             rms["channel_tilt_rad"]))
        tilt_deg = np.where(np.isfinite(self.sigma["normal_deg"]), self.sigma["normal_deg"] / np.sqrt(2.0),
                            prior_tilt_deg)
        return Tolerances(gain=scale[:2 * f], tps_gain=scale[2 * f:], dark_A=offset[:2 * f],
                          tps_offset_V=offset[2 * f:], alignment_deg=0.0, exponent=prior.exponent,
                          tempco_per_K=prior.tempco_per_K, channel_alignment_deg=tilt_deg)


def common_rotation(sensors, reference=NOMINAL, channels=None, exact=False):
    """The small rotation (rotation vector, rad, (3,)) that best turns ``reference``'s normals onto ``sensors``'.

    Least squares over the ``channels`` (default all; e.g. ``range(12)`` for the photodiodes): the
    normals' mean misalignment, which no calibration from these sensors alone can see. Linearised
    (``n1 - n0 = omega x n0``): exact to first order in the misalignment; of a 1 deg rotation it leaves
    about 0.005 deg (its second order) in each normal. ``exact=True``: the rotation that best turns one
    set of normals onto the other (Wahba's problem, ``scipy.spatial.transform.Rotation.align_vectors``),
    the frame to compare a calibration's normals and estimates in to better than that.

    Parameters
    ----------
    sensors : pilsencube.sensors.SensorSet
        The hardware whose normals are compared (e.g. a built cube, or a calibration's ``sensors``).
    reference : pilsencube.sensors.SensorSet
        The hardware compared with (default PilsenCUBE as designed).
    channels : array_like of int, optional
        Indices of the channels used (stacked EPD 1-6, BPW 1-6, TPS 1-6); default all.
    exact : bool
        False (default): the linearised least squares; True: the best rotation at any size.

    Returns
    -------
    ndarray, shape (3,), rad
        The rotation vector omega (its direction the axis, its norm the angle).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.calibration import common_rotation, rotated
    >>> from pilsencube.sensors import NOMINAL
    >>> turned = rotated(NOMINAL, [0.0, 0.0, np.radians(1.0)])  # 1 deg about +Z
    >>> np.round(np.degrees(common_rotation(turned)), 3).tolist()  # deg
    [0.0, 0.0, 1.0]
    >>> far = rotated(NOMINAL, [0.0, 0.0, np.radians(10.0)])
    >>> [round(float(np.degrees(common_rotation(far, exact=e)[2])), 3) for e in (False, True)]
    [9.949, 10.0]
    """
    channels = np.arange(sensors.n_channels) if channels is None else np.asarray(channels)
    n0, n1 = reference.normals[channels], sensors.normals[channels]
    if exact:
        return Rotation.align_vectors(n1, n0)[0].as_rotvec()
    # n1 - n0 = omega x n0 = -[n0]x omega
    skew = np.zeros((len(channels), 3, 3))
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -n0[:, 2], n0[:, 1], -n0[:, 0]
    skew = skew - np.swapaxes(skew, -1, -2)
    a = -skew.reshape(-1, 3)
    return np.linalg.lstsq(a, (n1 - n0).reshape(-1), rcond=None)[0]


def rotated(sensors, rotation_vector):
    """``sensors`` with every normal turned by the small rotation ``rotation_vector`` (rad).

    Used to put a true cube in the frame a calibration defines: ``rotated(cube, -common_rotation(cube))``.

    Parameters
    ----------
    sensors : pilsencube.sensors.SensorSet
        The hardware to turn.
    rotation_vector : array_like, shape (3,), rad
        The rotation: its direction the axis, its norm the angle.

    Returns
    -------
    pilsencube.sensors.SensorSet
        A copy of ``sensors`` with the turned normals (scales, offsets and faults as they were).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.calibration import rotated
    >>> from pilsencube.sensors import NOMINAL
    >>> turned = rotated(NOMINAL, [0.0, 0.0, np.radians(90.0)])
    >>> np.round(turned.normals[0], 3).tolist()  # face 1's EPD, +X turned to +Y
    [0.0, 1.0, 0.0]
    """
    return sensors.replace(normals=Rotation.from_rotvec(rotation_vector).apply(np.array(sensors.normals)))


def _channel_prior(tolerances, sensors):
    """Each channel's prior rms (3F,) of scale, offset and normal tilt (rad per tangent axis: its face's and
    its own together; the prior treats every channel's tilt as its own)."""
    rms = tolerances.for_channels(sensors)
    tilt = np.hypot(rms["face_tilt_rad"][sensors.face_of_channel], rms["channel_tilt_rad"])
    return {"scale": rms["scale"], "offset": rms["offset"], "tilt1": tilt, "tilt2": tilt}


def _hardware_columns(sensors, tolerances):
    """Which hardware parameters are estimated: a list of (kind, channel), kind in scale/offset/tilt1/tilt2."""
    prior = _channel_prior(tolerances, sensors)
    return [(kind, c) for c in range(sensors.n_channels) for kind in ("scale", "offset", "tilt1", "tilt2")
            if prior[kind][c] > 0]


def _passes(columns):
    """The columns grouped so that every channel appears at most once in a group (one forward call each):
    the k-th parameter of every channel together."""
    slot, groups = {}, {}
    for col, (_, c) in enumerate(columns):
        k = slot.get(c, 0)
        slot[c] = k + 1
        groups.setdefault(k, []).append(col)
    return [np.array(groups[k]) for k in sorted(groups)]


def _prior_sigma(columns, tolerances, sensors):
    prior = _channel_prior(tolerances, sensors)
    return np.array([prior[kind][c] for kind, c in columns])


def _gauge(columns, sensors):
    """The parameter-space directions of a common rotation of all normals, (P, 3)."""
    basis = _tangent_basis(sensors.normals)  # (C, 2, 3)
    g = np.zeros((len(columns), 3))
    for row, (kind, c) in enumerate(columns):
        if kind in ("tilt1", "tilt2"):
            axis = basis[c, 0 if kind == "tilt1" else 1]
            # d n_c = omega x n_c; its tilt component along `axis` is axis . (omega x n_c) = omega . (n_c x axis)
            g[row] = np.cross(sensors.normals[c], axis)
    return g


def _apply(sensors, columns, values):
    """The sensor set moved by the parameter ``values`` (one per column)."""
    n = sensors.n_channels
    scale, offset, tilt = np.zeros(n), np.zeros(n), np.zeros((n, 2))
    for (kind, c), v in zip(columns, values):
        if kind == "scale":
            scale[c] = v
        elif kind == "offset":
            offset[c] = v
        else:
            tilt[c, 0 if kind == "tilt1" else 1] = v
    return sensors.moved(normal_tilt_rad=tilt, scale=scale, offset=offset)


def calibrate(readings, electronics=None, tolerances=None, altitude_km=600.0, sensors=None, iterations=6,
              start=None, model="physical"):
    """Every channel's scale, offset and normal, jointly with each sample's scene, from a batch of readings.

    Parameters
    ----------
    readings : pilsencube.Readings
        Many samples at unknown, varied attitudes (e.g. an orbit of a tumbling cube), shape (N, 6)
        or any batch shape.
    electronics : pilsencube.electronics.Electronics, optional
        The circuit that read them (its noise weights each reading, its readback is predicted).
    tolerances : pilsencube.sensors.Tolerances, optional
        The prior: how far each parameter may be from ``sensors``; only the kinds with a non-zero rms
        are estimated. Default :class:`~pilsencube.sensors.Tolerances()`.
    altitude_km : float or array_like
        The cube's altitude at each sample (known from the orbit), km.
    sensors : pilsencube.sensors.SensorSet, optional
        The prior hardware (default PilsenCUBE as designed); its faults are ignored.
    iterations : int
        The most Gauss-Newton iterations (each: one batched forward-model call for the scenes' Jacobian,
        one per parameter of a channel, two for the step). The fit ends earlier once the hardware's step
        is below :data:`STEP_IN_SIGMA` of every parameter's uncertainty, or the cost falls by less than
        :data:`CONVERGED`.
    start : pilsencube.Scene, optional
        Each sample's first guess; default the vector estimate (the Sun behind the Earth where the
        photodiodes see none), albedo 0.30 and 288 K.
    model : {"physical"}
        The forward model that predicts the readings.

    Returns
    -------
    Calibration
        The calibrated ``sensors``, the parameters' changes from the prior with their covariance and
        per-channel 1-sigma, each sample's fitted scene and chi-square.

    Raises
    ------
    ValueError
        If ``readings`` is not a Readings, ``tolerances`` not a Tolerances, the prior ``sensors`` not
        PilsenCUBE's six faces, or there are fewer than 10 samples.

    Notes
    -----
    Each iteration linearises the readings about the current scenes and hardware, whitened by the
    readings' noise (``electronics``; without one, 0.1 % of each reading as ``estimate`` does), and solves

        [A  B] [ds]   [g_s]
        [B' D] [dh] = [g_h]

    with A block-diagonal (6 x 6 per sample, plus the weak priors :data:`SCENE_PRIOR_SIGMA` and a
    Levenberg damping), D the hardware block plus the inverse prior covariance, for dh from the Schur
    complement S = D - sum_n B_n' A_n^-1 B_n (plus the gauge constraint, see the module's docstring)
    and then ds per sample. A step that does not lower the total cost is halved (up to three times).
    The covariance of the hardware parameters is S^-1 at the end.

    References
    ----------
    Springmann, J. C. and Cutler, J. W., "On-orbit calibration of photodiodes for attitude
    determination", Journal of Guidance, Control, and Dynamics 37 (6), 2014, doi:10.2514/1.G000116
    (with the attitude known; here it is fitted with the hardware).

    Examples
    --------
    A cube whose photodiodes' gains are off by up to 2.6 % (drawn from 2 % rms), 20 noise-free samples
    at random attitudes; one iteration finds every gain to a few hundredths of a per cent:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube import evaluate
    >>> from pilsencube.calibration import calibrate
    >>> from pilsencube.sensors import NOMINAL, Tolerances
    >>> gains = Tolerances.only(gain=0.02)
    >>> cube = NOMINAL.perturbed(gains, np.random.default_rng(1))
    >>> readings = pc.simulate(evaluate.uniform_scenes(20, np.random.default_rng(0)), sensors=cube)
    >>> cal = calibrate(readings, tolerances=gains, iterations=1)
    >>> before = np.max(np.abs(cube.scale[:12] - 1.0))
    >>> after = np.max(np.abs(cal.sensors.scale[:12] - cube.scale[:12]))
    >>> f"largest gain error {100 * before:.2f} %, after calibration {100 * after:.2f} %"
    'largest gain error 2.59 %, after calibration 0.04 %'
    >>> calibrate(pc.simulate(pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])))  # one sample
    Traceback (most recent call last):
    ...
    ValueError: calibrate needs many samples at varied attitudes, got 1
    """
    if not isinstance(readings, Readings):
        raise ValueError(f"readings must be a pilsencube.Readings, got {type(readings).__name__}")
    tolerances = Tolerances() if tolerances is None else tolerances
    if not isinstance(tolerances, Tolerances):
        raise ValueError(f"tolerances must be a pilsencube.sensors.Tolerances, got {type(tolerances).__name__}")
    prior = as_sensor_set(sensors).healthy()
    prior.require_pilsencube("calibrate (its start is the vector estimate)")
    faces = readings.epd_A.shape[-1]
    flat = Readings(**{f: getattr(readings, f).reshape(-1, faces) for f in READING_FIELDS}, model=readings.model)
    n = flat.epd_A.shape[0]
    if n < 10:
        raise ValueError(f"calibrate needs many samples at varied attitudes, got {n}")
    altitude = np.broadcast_to(np.asarray(altitude_km, dtype=float), (n,))
    observed = likelihood.measured(likelihood.stacked(flat), electronics)
    if electronics is not None:
        sigma = likelihood.measured_sigma(flat, electronics)
    else:
        sigma = _sigma(flat, None, model_curves(model, altitude_km=float(altitude[0]), albedo=EARTH_ALBEDO,
                                                earth_temperature_K=EARTH_TEMPERATURE_K))
    scenes = _start(flat, model, altitude) if start is None else Scene(
        sun=np.reshape(start.sun, (n, 3)), nadir=np.reshape(start.nadir, (n, 3)), altitude_km=altitude,
        albedo=np.reshape(np.broadcast_to(start.albedo, start.shape), n),
        earth_temperature_K=np.reshape(np.broadcast_to(start.earth_temperature_K, start.shape), n))
    columns = _hardware_columns(prior, tolerances)
    p = len(columns)
    prior_sigma = _prior_sigma(columns, tolerances, prior)
    gauge = _gauge(columns, prior)
    gauge_projector = gauge @ np.linalg.pinv(gauge) if np.any(gauge) else np.zeros((p, p))
    free = list(range(6))
    scene_prior = np.where(np.isfinite(SCENE_PRIOR_SIGMA), 1.0 / SCENE_PRIOR_SIGMA**2, 0.0)
    theta = np.zeros(p)
    history = []
    damping = 1e-3

    def cost_of(scenes_now, theta_now):
        current = _apply(prior, columns, theta_now)
        predicted = likelihood.predicted_measured(scenes_now, model, electronics, sensors=current)
        per = np.sum(((observed - predicted) / sigma) ** 2, axis=-1)
        return per, current, predicted

    per_sample, current, base = cost_of(scenes, theta)
    schur = np.eye(p)
    used = np.ones(n, dtype=bool)
    done = 0
    passes = _passes(columns)
    for done in range(1, int(iterations) + 1):
        residual = (observed - base) / sigma
        used = per_sample < max(OUTLIER_CHI2_PER_CHANNEL * observed.shape[-1], OUTLIER_MEDIANS * np.median(per_sample))
        weight = 1.0 / sigma
        j_scene = _forward_jacobian(scenes, base, model, electronics, free, current) * weight[..., None]
        # d readings / d parameters, from the prior as the parameters are defined: in each pass one
        # parameter of every channel is stepped at once (a channel's readings depend on its own only).
        j_hw = np.zeros((n, observed.shape[-1], p))
        for cols in passes:
            chans = np.array([columns[col][1] for col in cols])
            step = np.zeros(p)
            step[cols] = [HARDWARE_STEPS[columns[col][0]] * (OFFSET_STEP_RATIO if columns[col][0] == "offset"
                                                             and columns[col][1] >= 2 * faces else 1.0)
                          for col in cols]
            moved = likelihood.predicted_measured(scenes, model, electronics, sensors=_apply(prior, columns,
                                                                                             theta + step))
            j_hw[:, chans, cols] = (moved[:, chans] - base[:, chans]) / step[cols]
        j_hw *= weight[..., None]
        r = residual
        a = np.swapaxes(j_scene, -1, -2) @ j_scene
        diagonal = np.diagonal(a, axis1=-2, axis2=-1)
        floor = 1e-9 * np.max(diagonal, axis=-1, keepdims=True) + 1e-300
        a = a + (scene_prior + damping * diagonal + floor)[:, :, None] * np.eye(6)
        g_s = np.einsum("nck,nc->nk", j_scene, r)
        g_s[:, 4] -= scene_prior[4] * (scenes.albedo - EARTH_ALBEDO)
        g_s[:, 5] -= scene_prior[5] * (scenes.earth_temperature_K - EARTH_TEMPERATURE_K)
        b = np.swapaxes(j_scene, -1, -2) @ j_hw  # (n, 6, p)
        # The hardware's normal equations from the samples used; every sample's scene moves.
        d = np.einsum("ncp,ncq->pq", j_hw[used], j_hw[used]) + np.diag(1.0 / prior_sigma**2)
        g_h = np.einsum("ncp,nc->p", j_hw[used], r[used]) - theta / prior_sigma**2
        a_inv = np.linalg.inv(a)
        a_inv_b = a_inv @ b
        schur = d - np.einsum("nkp,nkq->pq", b[used], a_inv_b[used])
        penalty = GAUGE_WEIGHT * np.max(np.abs(np.diagonal(schur))) * gauge_projector
        rhs = g_h - np.einsum("nkp,nk->p", a_inv_b[used], g_s[used]) - penalty @ theta
        step_h = np.linalg.solve(schur + penalty, rhs)
        # Converged once no hardware parameter would move by more than STEP_IN_SIGMA of its uncertainty.
        spread_h = np.sqrt(np.abs(np.diagonal(np.linalg.inv(schur + penalty))))
        settled = np.max(np.abs(step_h) / spread_h) < STEP_IN_SIGMA
        step_s = np.einsum("nij,nj->ni", a_inv, g_s - np.einsum("nkp,p->nk", b, step_h))
        total = np.sum(per_sample[used]) + np.sum((theta / prior_sigma) ** 2)
        for _ in range(4):
            # The hardware step with each sample's own step, or without it where that sample does better so
            # (a sample whose start was far off must not undo the step of all the others).
            moved_scenes = likelihood.moved(scenes, step_s, free)
            trial_theta = theta + step_h
            trial_per, trial_current, trial_base = cost_of(moved_scenes, trial_theta)
            kept_per, _, kept_base = cost_of(scenes, trial_theta)
            stay = kept_per < trial_per
            trial_base = np.where(stay[:, None], kept_base, trial_base)
            trial_scenes = Scene._trusted(**{
                name: np.where(stay.reshape((n,) + (1,) * (getattr(scenes, name).ndim - 1)), getattr(scenes, name),
                               getattr(moved_scenes, name))
                for name in ("sun", "nadir", "altitude_km", "albedo", "earth_temperature_K")})
            trial_per = np.where(stay, kept_per, trial_per)
            trial_total = np.sum(trial_per[used]) + np.sum((trial_theta / prior_sigma) ** 2)
            if trial_total <= total:
                scenes, theta, per_sample, current, base = trial_scenes, trial_theta, trial_per, trial_current, \
                    trial_base
                damping = max(damping / 3, 1e-6)
                break
            step_s, step_h = step_s / 2, step_h / 2
            damping *= 3
        else:
            trial_total = total
        history.append(float(trial_total))
        if settled or total - trial_total < CONVERGED * total:
            break
    covariance = np.linalg.pinv(schur + GAUGE_WEIGHT * np.max(np.abs(np.diagonal(schur))) * gauge_projector)
    covariance = (np.eye(p) - gauge_projector) @ covariance @ (np.eye(p) - gauge_projector)
    sigma_out = {"scale": np.full(prior.n_channels, np.nan), "offset": np.full(prior.n_channels, np.nan),
                 "normal_deg": np.full(prior.n_channels, np.nan)}
    variance = np.diagonal(covariance)
    tilt_var = np.zeros(prior.n_channels)
    has_tilt = np.zeros(prior.n_channels, dtype=bool)
    for col, (kind, c) in enumerate(columns):
        if kind in ("scale", "offset"):
            sigma_out[kind][c] = np.sqrt(max(variance[col], 0.0))
        else:
            tilt_var[c] += max(variance[col], 0.0)
            has_tilt[c] = True
    sigma_out["normal_deg"] = np.where(has_tilt, np.degrees(np.sqrt(tilt_var)), np.nan)
    names = tuple(f"{kind}:{prior.channel_names[c]}" for kind, c in columns)
    return Calibration(sensors=current, parameters=names, estimate=theta, covariance=covariance, sigma=sigma_out,
                       scenes=scenes, chi2=per_sample, used=used, iterations=done, history=tuple(history),
                       prior_tolerances=tolerances)


def _start(readings, model, altitude):
    """The vector estimate as each sample's first scene; the Sun behind the Earth where none is seen."""
    vector = vector_estimate(readings, model, altitude_km=float(np.median(altitude)))
    nadir = np.nan_to_num(vector.earth_vector, nan=-1.0)
    nadir = nadir / np.linalg.norm(nadir, axis=-1, keepdims=True)
    sun = np.where(np.isfinite(vector.sun_vector), vector.sun_vector, nadir)
    nadir = np.where(np.isfinite(vector.sun_vector[:, :1]),
                     _apart(nadir, sun, angular_radius_rad(altitude)[:, None] + EDGE_MARGIN_RAD), nadir)
    return Scene(sun=sun, nadir=nadir, altitude_km=altitude, albedo=EARTH_ALBEDO,
                 earth_temperature_K=EARTH_TEMPERATURE_K)


def tumbling_orbit(altitude_km=600.0, step_s=1.0, inclination_deg=97.8, raan_deg=30.0,
                   epoch="2026-03-01T00:00:00", rates_rad_s=(0.05, 0.08, 0.11),
                   inertia_kg_m2=(0.0017, 0.0020, 0.0023)):
    """The scenes of one orbit of a tumbling cube: what a calibration's readings are taken from.

    A circular orbit (:class:`pilsencube.orbit.CircularOrbit`) flown for one period, the cube turning
    freely (:func:`pilsencube.orbit.rigid_body_motion`, torque-free, from the body rates
    ``rates_rad_s``), seen every ``step_s`` seconds (:func:`pilsencube.orbit.body_scenes`). With the
    default rates (3-6 deg/s about each axis) and inertia the Sun and the Earth cross every face many
    times per orbit; the eclipse (about a third of a 600 km orbit at the default epoch) leaves the
    photodiodes dark.

    Parameters
    ----------
    altitude_km : float
        The orbit's altitude above the mean Earth radius, km.
    step_s : float
        Time between samples, s (1 s: about 5 800 samples at 600 km; 6 s: about 970).
    inclination_deg, raan_deg : float
        Inclination and right ascension of the ascending node, deg (default a Sun-synchronous
        inclination).
    epoch : str or numpy.datetime64
        The orbit's start (UTC); it sets where the Sun is, and so the eclipse.
    rates_rad_s : array_like, shape (3,)
        The body rates at the start, rad/s (body frame).
    inertia_kg_m2 : array_like, shape (3,)
        The principal moments of inertia, kg m^2 (a 1U cube's, slightly unequal so that it tumbles).

    Returns
    -------
    pilsencube.Scene
        Batch shape (N,), N = the orbit's period over ``step_s``: the Sun and nadir in the body frame,
        each sample's altitude (km), albedo 0.30 and 288 K.

    Raises
    ------
    ValueError
        If ``step_s`` is not > 0 (:func:`pilsencube.orbit.time_range`).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.calibration import tumbling_orbit
    >>> scenes = tumbling_orbit(step_s=60.0)  # one sample a minute
    >>> scenes.shape, round(float(np.mean(scenes.altitude_km)))
    ((97,), 600)
    """
    start = np.datetime64(epoch)
    path = orbit.CircularOrbit(altitude_km=float(altitude_km), inclination_deg=float(inclination_deg),
                               raan_deg=float(raan_deg), epoch=start)
    t = orbit.time_range(start, path.period_s, step_s)
    motion = orbit.rigid_body_motion(t, np.asarray(rates_rad_s, dtype=float),
                                     inertia_kg_m2=np.asarray(inertia_kg_m2, dtype=float))
    return orbit.body_scenes(path, motion, t)
