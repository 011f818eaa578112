"""The readings as a function of the scene: Jacobians, noise and the Fisher information.

Shared by the Cramér-Rao bound (:func:`pilsencube.evaluate.crlb`) and the maximum-likelihood estimator
(``estimate(method="ml")``). A scene's unknowns are the Sun's and the Earth's directions, each moved
in its own tangent plane (two angles in radians, so no azimuth singularity at the poles), and
optionally the Earth's albedo and blackbody temperature. The 18 readings are stacked EPD 1-6, BPW 1-6,
TPS 1-6; with an :class:`pilsencube.electronics.Electronics` they are its noise-free readback
(:meth:`~pilsencube.electronics.Electronics.mean_reading`) and carry its noise
(:meth:`~pilsencube.electronics.Electronics.reading_sigma`).
"""
import numpy as np

from . import detectors as det
from .constants import EARTH_RADIUS_M, STEFAN_BOLTZMANN_W_M2_K4
from .earth import cap_quadrature, face_kernels
from .scene import READING_FIELDS, Readings, Scene, _response_table, _solar_band_responses, detector_signals, simulate
from .sensors import as_sensor_set, hardware_covariance

#: The unknowns, in order: the Sun's direction (2 tangent angles, rad), nadir's (2), albedo, Earth temperature (K).
PARAMETERS = ("sun_1", "sun_2", "nadir_1", "nadir_2", "albedo", "earth_temperature_K")
#: Central-difference steps of each unknown (rad, rad, rad, rad, 1, K). The physical model looks its angular
#: responses up in a 2048-row table (nearest row), so its readings step on scales below ~1e-4 rad; 1e-3 rad
#: (0.06 deg) spans many steps, and stays far below the scale on which the readings curve.
STEPS = np.array([1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.05])
STEPS.setflags(write=False)


def tangent_basis(v):
    """Two unit vectors perpendicular to each unit vector ``v`` and to each other: its tangent plane.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Unit vectors (any frame; dimensionless).

    Returns
    -------
    ndarray, shape (..., 2, 3)
        ``e1, e2`` along axis -2: unit vectors, ``e1 . v = e2 . v = e1 . e2 = 0``; ``e1`` is ``v`` crossed
        with the axis along ``v``'s smallest component, ``e2 = v x e1``.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.likelihood import tangent_basis
    >>> basis = tangent_basis([0.0, 0.0, 1.0])
    >>> basis.shape
    (2, 3)
    >>> np.round(basis @ [0.0, 0.0, 1.0], 12).tolist()
    [0.0, 0.0]
    """
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    smallest = np.argmin(np.abs(v), axis=-1)
    zero = np.zeros_like(x)
    # v x e_k for the axis e_k along v's smallest component (written out: np.cross is slow on batches).
    e1 = np.where((smallest == 0)[..., None], np.stack([zero, z, -y], -1),
                  np.where((smallest == 1)[..., None], np.stack([-z, zero, x], -1), np.stack([y, -x, zero], -1)))
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    a, b, c = e1[..., 0], e1[..., 1], e1[..., 2]
    e2 = np.stack([y * c - z * b, z * a - x * c, x * b - y * a], -1)
    return np.stack([e1, e2], axis=-2)


def stacked(readings):
    """The 18 readings of each scene side by side: EPD 1-6, BPW 1-6, TPS 1-6.

    Parameters
    ----------
    readings : pilsencube.scene.Readings
        Batch shape ``S``, F faces (6 for PilsenCUBE).

    Returns
    -------
    ndarray, shape S + (3F,)
        EPD (A), BPW (A), TPS (deg C).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Readings
    >>> from pilsencube.likelihood import stacked
    >>> readings = Readings(np.zeros((4, 6)), np.zeros((4, 6)), np.full((4, 6), 20.0))
    >>> stacked(readings).shape
    (4, 18)
    """
    return np.concatenate([getattr(readings, f) for f in READING_FIELDS], axis=-1)


def unstacked(values, model=None):
    """:func:`stacked` back into :class:`~pilsencube.scene.Readings`.

    Parameters
    ----------
    values : ndarray, shape (..., 3F)
        EPD (A), BPW (A), TPS (deg C), as :func:`stacked` gives them.
    model : {None, "physical", "thesis"}, optional
        The forward model the readings are labelled with.

    Returns
    -------
    pilsencube.scene.Readings
        Batch shape ``values.shape[:-1]``, F faces.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.likelihood import unstacked
    >>> readings = unstacked(np.concatenate([np.zeros(12), np.full(6, 20.0)]))
    >>> readings.tps_C.shape, float(readings.tps_C[0])
    ((6,), 20.0)
    """
    f = values.shape[-1] // 3
    return Readings(*(values[..., f * k:f * k + f] for k in range(3)), model=model)


def measured(values, electronics):
    """Stacked readings in the units their noise is Gaussian in: the photodiodes' A, the thermopile's V.

    Behind a circuit the thermopile's noise is a voltage; near space temperature one microvolt spans tens
    of degrees, so in deg C the noise is far from Gaussian. Without a circuit the values are returned as
    they are.

    Parameters
    ----------
    values : array_like, shape (..., 3F)
        Stacked readings (:func:`stacked`): EPD (A), BPW (A), TPS (deg C).
    electronics : pilsencube.electronics.Electronics or None
        The circuit behind the sensors; None: no conversion.

    Returns
    -------
    ndarray, shape (..., 3F)
        EPD (A), BPW (A), TPS output voltage (V) (``values`` itself when ``electronics`` is None).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Readings
    >>> from pilsencube.electronics import electronics_for
    >>> from pilsencube.likelihood import measured
    >>> readings = Readings(np.full(6, 1e-4), np.full(6, 1e-4), np.full(6, 20.0))
    >>> values = np.concatenate([np.full(12, 1e-4), np.full(6, 20.0)])
    >>> volts = measured(values, electronics_for(readings))
    >>> f"{volts[12] * 1e6:.1f} uV"
    '-122.6 uV'
    >>> measured(values, None) is values
    True
    """
    if electronics is None:
        return values
    out = np.array(values, dtype=float)
    f = out.shape[-1] // 3
    out[..., 2 * f:] = det.tps_output_for_temperature_V(out[..., 2 * f:])
    return out


def measured_sigma(readings, electronics):
    """Rms noise of each of :func:`measured`'s values behind ``electronics``.

    Parameters
    ----------
    readings : pilsencube.scene.Readings
        Batch shape ``S``, F faces: the readings the noise is evaluated at (it depends on the current).
    electronics : pilsencube.electronics.Electronics
        The circuit (its :meth:`~pilsencube.electronics.Electronics.reading_sigma` and ``noise_terms``).

    Returns
    -------
    ndarray, shape S + (3F,)
        EPD (A), BPW (A), TPS (V, the preamp input's total noise).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Readings
    >>> from pilsencube.electronics import electronics_for
    >>> from pilsencube.likelihood import measured_sigma
    >>> readings = Readings(np.full(6, 1e-4), np.full(6, 1e-4), np.full(6, 20.0))
    >>> sigma = measured_sigma(readings, electronics_for(readings))
    >>> sigma.shape, bool((sigma > 0).all())
    ((18,), True)
    """
    sigma = stacked(electronics.reading_sigma(readings))
    f = sigma.shape[-1] // 3
    sigma[..., 2 * f:] = electronics.noise_terms("tps", 0.0 * readings.tps_C)["total"]
    return sigma


def moved(scene, delta, free):
    """The scenes with their unknowns moved by ``delta`` along the ``free`` unknowns.

    Albedo is kept in [0, 1] and the temperature in [1, 2000] K, the ranges a Scene accepts.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    delta : array_like, shape S + (len(free),)
        The steps, in the units of :data:`PARAMETERS`: tangent angles (rad), albedo (1), temperature (K).
    free : sequence of int
        Indices into :data:`PARAMETERS` of the unknowns ``delta`` moves.

    Returns
    -------
    pilsencube.scene.Scene
        Batch shape ``np.shape(delta)[:-1]``, the directions renormalised to unit length.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.likelihood import moved
    >>> scene = Scene(sun=[0.6, 0.0, 0.8], nadir=[0.0, 0.0, -1.0])
    >>> turned = moved(scene, [0.01, 0.0], [0, 1])
    >>> f"{np.degrees(np.arccos(turned.sun @ scene.sun)):.3f} deg"
    '0.573 deg'
    """
    step = np.zeros(np.shape(delta)[:-1] + (len(PARAMETERS),))
    step[..., list(free)] = delta
    sun_basis, nadir_basis = tangent_basis(scene.sun), tangent_basis(scene.nadir)
    sun = scene.sun + np.einsum("...k,...kj->...j", step[..., 0:2], sun_basis)
    nadir = scene.nadir + np.einsum("...k,...kj->...j", step[..., 2:4], nadir_basis)
    # Unit vectors, values in range, one batch shape: the checks of Scene() would only cost time here.
    return Scene._trusted(sun=sun / np.linalg.norm(sun, axis=-1, keepdims=True),
                          nadir=nadir / np.linalg.norm(nadir, axis=-1, keepdims=True),
                          altitude_km=np.broadcast_to(scene.altitude_km, step.shape[:-1]),
                          albedo=np.clip(scene.albedo + step[..., 4], 0.0, 1.0),
                          earth_temperature_K=np.clip(scene.earth_temperature_K + step[..., 5], 1.0, 2000.0))


def predicted(scene, model, electronics=None, sensors=None):
    """Stacked readings the scenes give: ideal, or the electronics' noise-free readback.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    model : {"physical", "thesis"}
        The forward model (:func:`pilsencube.scene.simulate`).
    electronics : pilsencube.electronics.Electronics or None, optional
        The circuit; None: the ideal readings.
    sensors : pilsencube.sensors.SensorSet or None, optional
        The hardware (its faults ignored); default PilsenCUBE as designed.

    Returns
    -------
    ndarray, shape S + (3F,)
        EPD (A), BPW (A), TPS (deg C), as :func:`stacked`.

    Examples
    --------
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.likelihood import predicted
    >>> values = predicted(Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0]), "physical")
    >>> values.shape, f"BPW 1: {values[6] * 1e3:.3f} mA"
    ((18,), 'BPW 1: 1.153 mA')
    """
    ideal = simulate(scene, model=model) if sensors is None else simulate(scene, model=model,
                                                                         sensors=sensors.healthy())
    return stacked(ideal if electronics is None else electronics.mean_reading(ideal))


def predicted_measured(scene, model, electronics=None, earths=None, sensors=None):
    """``measured(predicted(scene, model, electronics), electronics)``, without the round trips.

    Behind a circuit the thermopile's output voltage goes straight through the readback
    (:meth:`~pilsencube.electronics.Electronics.mean_readback`): no apparent temperature is computed
    and turned back into a voltage. ``earths`` (albedo, earth_temperature_K), each (V,) + scene.shape:
    the same geometry with V other Earths, one cap quadrature (:func:`pilsencube.scene.detector_signals`);
    the result gets that leading axis. ``sensors``: the hardware assumed
    (:class:`pilsencube.sensors.SensorSet`, its faults ignored; default PilsenCUBE as designed).

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    model : {"physical", "thesis"}
        The forward model.
    electronics : pilsencube.electronics.Electronics or None, optional
        The circuit; None: the ideal readings (TPS in deg C).
    earths : tuple of (ndarray, ndarray), optional
        ``(albedo, earth_temperature_K)``, each of shape (V,) + S: albedo (1) and temperature (K).
    sensors : pilsencube.sensors.SensorSet or None, optional
        The hardware assumed.

    Returns
    -------
    ndarray, shape S + (3F,), or (V,) + S + (3F,) with ``earths``
        EPD (A), BPW (A), TPS (V behind a circuit, else deg C).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.likelihood import predicted_measured
    >>> scene = Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])
    >>> earths = (np.array([0.2, 0.3]), np.array([250.0, 255.0]))
    >>> predicted_measured(scene, "physical", earths=earths).shape
    (2, 18)
    """
    if sensors is not None and sensors.healthy().is_nominal:
        sensors = None
    if earths is None and electronics is None:
        return predicted(scene, model, sensors=sensors)
    if model == "thesis" and earths is not None:  # its tables have the Earth built in
        one = predicted_measured(scene, model, electronics)
        return np.broadcast_to(one, (len(earths[0]),) + one.shape)
    signals = detector_signals(scene, model, earths=earths, sensors=sensors)
    f = signals.shape[-1] // 3
    if electronics is None:
        return np.concatenate([signals[..., :2 * f], det.tps_apparent_temperature_C(signals[..., 2 * f:])], axis=-1)
    return np.concatenate(electronics.mean_readback(signals[..., :f], signals[..., f:2 * f], signals[..., 2 * f:]),
                          axis=-1)


def displaced(scene, offsets, free):
    """Copies of the scenes, each moved by one row of ``offsets`` along the ``free`` unknowns.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    offsets : array_like, shape (D, F) or (D,) + S + (F,)
        The same D displacements for every scene, or each scene its own, in the units of
        :data:`PARAMETERS` (rad, 1, K).
    free : sequence of int
        The F indices into :data:`PARAMETERS` the offsets move.

    Returns
    -------
    pilsencube.scene.Scene
        Batch shape ``(D,) + S``: every displacement of every scene, ready for one batched forward-model
        call.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.likelihood import displaced
    >>> scenes = Scene(sun=[[1.0, 0.0, 0.0]] * 5, nadir=[[0.0, 0.0, -1.0]] * 5)
    >>> displaced(scenes, 1e-3 * np.eye(2), [0, 1]).shape
    (2, 5)
    """
    offsets = np.asarray(offsets, dtype=float)
    count, shape = len(offsets), scene.shape
    batch = Scene._trusted(**{name: np.broadcast_to(getattr(scene, name), (count,) + getattr(scene, name).shape)
                              for name in ("sun", "nadir", "altitude_km", "albedo", "earth_temperature_K")})
    if offsets.ndim == 2:
        offsets = np.reshape(offsets, (count,) + (1,) * len(shape) + (len(free),))
    delta = np.broadcast_to(offsets, (count,) + shape + (len(free),))
    return moved(batch, delta, free)


def jacobian(scene, model, electronics=None, free=range(4), sensors=None):
    """d readings / d unknowns by central differences, all evaluations in one batched call.

    The steps are :data:`STEPS`.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    model : {"physical", "thesis"}
        The forward model.
    electronics : pilsencube.electronics.Electronics or None, optional
        The circuit; None: the ideal readings.
    free : sequence of int, optional
        The F unknowns (indices into :data:`PARAMETERS`); default the four direction angles.
    sensors : pilsencube.sensors.SensorSet or None, optional
        The hardware; default PilsenCUBE as designed.

    Returns
    -------
    ndarray, shape S + (3F_readings, F)
        The Jacobian: A/rad and deg C/rad for the angles (A and deg C per unit albedo, per K).

    Examples
    --------
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.likelihood import jacobian
    >>> jacobian(Scene(sun=[0.6, 0.0, 0.8], nadir=[0.0, 0.0, -1.0]), "physical").shape
    (18, 4)
    """
    free = list(free)
    k = len(free)
    offsets = np.concatenate([np.diag(STEPS[free]), -np.diag(STEPS[free])])  # (2F, F)
    values = predicted(displaced(scene, offsets, free), model, electronics, sensors)  # (2F, ..., 18)
    return np.moveaxis((values[:k] - values[k:]) / (2 * STEPS[free].reshape((k,) + (1,) * (len(scene.shape) + 1))),
                       0, -1)


def fisher_covariance(jac, sigma):
    """Inverse Fisher information of Gaussian readings: (J^T diag(1/sigma^2) J)^-1, (..., F, F).

    An unknown the readings do not see at all (albedo over the night side, the Sun in eclipse, a clipped
    channel's only source) gets NaN variance and leaves the others' bound as if it were known; where
    the rest is still singular (cond > 1e12 after equilibration) everything is NaN.

    Parameters
    ----------
    jac : ndarray, shape (..., N, F)
        The readings' Jacobian (:func:`jacobian`), readings' units per unknown's unit.
    sigma : array_like, shape (..., N)
        Each reading's noise rms, in the readings' units.

    Returns
    -------
    ndarray, shape (..., F, F)
        The Cramér-Rao bound's covariance, in the unknowns' units squared (rad^2 for the angles).

    References
    ----------
    Kay, S. M. (1993), Fundamentals of Statistical Signal Processing: Estimation Theory, sec. 3.9
    (the Gaussian case).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.likelihood import fisher_covariance
    >>> cov = fisher_covariance(np.array([[2.0, 0.0], [0.0, 1.0], [0.0, 0.0]]), [0.1, 0.1, 0.1])
    >>> np.round(np.sqrt(np.diagonal(cov)), 3).tolist()
    [0.05, 0.1]
    >>> blind = fisher_covariance(np.array([[1.0, 0.0]]), [0.5])  # the reading does not see unknown 2
    >>> np.diagonal(blind).tolist()
    [0.25, nan]
    """
    weighted = jac / np.asarray(sigma, dtype=float)[..., None]
    fisher = np.swapaxes(weighted, -1, -2) @ weighted
    scale = np.sqrt(np.diagonal(fisher, axis1=-2, axis2=-1))  # equilibrate: angles and kelvins differ
    blind = ~(scale > 1e-12 * np.max(scale, axis=-1, keepdims=True))
    safe = np.where(blind, 1.0, scale)
    eye = np.eye(fisher.shape[-1], dtype=bool)
    normed = fisher / safe[..., :, None] / safe[..., None, :]
    either = blind[..., :, None] | blind[..., None, :]
    normed = np.where(either, eye, normed)
    singular = np.linalg.cond(normed) > 1e12
    normed = np.where(singular[..., None, None], np.eye(fisher.shape[-1]), normed)
    cov = np.linalg.inv(normed) / safe[..., :, None] / safe[..., None, :]
    return np.where(either | singular[..., None, None], np.nan, cov)


#: Steps of :func:`hardware_derivatives`: relative scale, photodiode offset (A), thermopile offset (V), normal
#: tilt (rad: 1e-3 spans ~65 rows of the 65536-row response table), response exponent.
HARDWARE_STEPS = {"scale": 1e-4, "offset_A": 1e-12, "offset_V": 1e-6, "tilt": 1e-3, "exponent": 1e-3}


def hardware_derivatives(scene, model, electronics, sensors, tolerances, base=None, measured_units=True):
    """Each reading's derivative with respect to its own channel's hardware parameters, at ``sensors``.

    Forward differences through the whole chain (forward model, electronics' readback, clipping), one
    batched forward-model call per kind of parameter: every channel's parameter is stepped at once,
    since a channel's reading depends on its own parameters only. Only the kinds ``tolerances`` gives a
    non-zero rms are computed.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S``.
    model : {"physical"}
        The forward model.
    electronics : pilsencube.electronics.Electronics or None
        The circuit; None: the ideal readings.
    sensors : pilsencube.sensors.SensorSet or None
        The hardware the derivatives are taken at (faults ignored); default PilsenCUBE as designed.
    tolerances : pilsencube.sensors.Tolerances
        The hardware's rms spreads (numbers or per channel); only the kinds with a non-zero rms on some
        channel are differentiated (a kind's step is taken on every channel at once).
    base : ndarray, optional
        ``predicted_measured(scene, model, electronics, sensors=sensors)``, if already computed.
    measured_units : bool
        True: the readings as :func:`predicted_measured` gives them (the thermopiles in V behind a
        circuit); False: as :func:`predicted` does (deg C), the units of :func:`jacobian`.

    Returns
    -------
    dict
        As :func:`pilsencube.sensors.hardware_covariance` takes it: ``"scale"``, ``"offset"``,
        ``"exponent"`` (..., 3F) and ``"tilt"`` (..., 2, 3F), in measured units (A, V) per unit.

    Examples
    --------
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.sensors import Tolerances
    >>> from pilsencube.likelihood import hardware_derivatives
    >>> scene = Scene(sun=[0.6, 0.0, 0.8], nadir=[0.0, 0.0, -1.0])
    >>> slopes = hardware_derivatives(scene, "physical", None, None, Tolerances.only(gain=0.02))
    >>> sorted(slopes), slopes["scale"].shape
    (['scale'], (18,))
    """
    sensors = as_sensor_set(sensors).healthy()
    predict = predicted_measured if measured_units else predicted
    if base is None:
        base = predict(scene, model, electronics, sensors=sensors)
    n, f = sensors.n_channels, sensors.n_faces
    photo = np.arange(n) < 2 * f

    def slope(other, step):
        moved_values = predict(scene, model, electronics, sensors=other)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(step > 0, (moved_values - base) / np.where(step > 0, step, 1.0), 0.0)

    rms = tolerances.for_channels(sensors)
    out = {}
    if np.any(rms["scale"]):
        step = np.full(n, HARDWARE_STEPS["scale"])
        out["scale"] = slope(sensors.moved(scale=step), step)
    if np.any(rms["offset"]):
        step = np.where(photo, HARDWARE_STEPS["offset_A"] if np.any(rms["offset"][photo]) else 0.0,
                        HARDWARE_STEPS["offset_V"] if np.any(rms["offset"][~photo]) else 0.0)
        out["offset"] = slope(sensors.moved(offset=step), step)
    if np.any(rms["exponent"]):
        step = np.full(n, HARDWARE_STEPS["exponent"])
        out["exponent"] = slope(sensors.moved(exponent=step), step)
    if np.any(rms["face_tilt_rad"]) or np.any(rms["channel_tilt_rad"]):
        h = HARDWARE_STEPS["tilt"]
        out["tilt"] = np.stack([slope(sensors.moved(normal_tilt_rad=np.tile(axis, (n, 1))), h)
                                for axis in ([h, 0.0], [0.0, h])], axis=-2)
    return out


def consider_whitening(sigma, derivatives, tolerances, sensors, removed=None, extra=None):
    """The whitening matrix W of the readings' consider covariance C = R + J_c P J_c^T: W^T W = C^-1.

    Parameters
    ----------
    sigma : ndarray, (..., 3F)
        Each reading's noise rms (R = diag(sigma^2)), measured units.
    derivatives, tolerances, sensors
        As :func:`pilsencube.sensors.hardware_covariance` takes them (J_c and P).
    removed : ndarray of bool, (..., 3F), optional
        Channels left out (faulty): their columns of W are zero, so their residuals count for nothing
        and the rest are whitened with the covariance of the channels kept.
    extra : ndarray, (..., 3F, 3F), optional
        A further consider covariance added to C, in the readings' units squared (e.g. an unknown map of
        the Earth's, :func:`earth_covariance`).

    Returns
    -------
    ndarray, (..., 3F, 3F)
        W = L^-1, L the Cholesky factor of C (lower triangular): W r are the residuals in units of
        their covariance.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.sensors import Tolerances
    >>> from pilsencube.likelihood import consider_whitening
    >>> w = consider_whitening(np.full(18, 2.0), {}, Tolerances.none(), None)
    >>> w.shape, float(w[0, 0])
    ((18, 18), 0.5)
    """
    sensors = as_sensor_set(sensors)
    sigma = np.asarray(sigma, dtype=float)
    eye = np.eye(sigma.shape[-1])
    cov = hardware_covariance(derivatives, tolerances, sensors) + sigma[..., None] ** 2 * eye
    if extra is not None:
        cov = cov + extra
    if removed is not None:
        either = removed[..., :, None] | removed[..., None, :]
        cov = np.where(either, eye, cov)
    whitening = np.linalg.inv(np.linalg.cholesky(cov))
    if removed is not None:
        whitening = np.where(removed[..., None, :], 0.0, whitening)
    return whitening


def _earth_node_slopes(scene, electronics):
    """Each measured reading's derivative with respect to the albedo and to the OLR at each cap node.

    Returns ``(albedo, olr, ground)``: (..., 3F, M) per unit albedo and per W/m^2, in :func:`measured`'s
    units, and the nodes' ground points in the body frame, (..., M, 3) m (the nodes those of
    :func:`pilsencube.earth.cap_quadrature`'s azimuthal rule, the forward model's).
    """
    cap = cap_quadrature(scene.sun, scene.nadir, scene.altitude_km)
    m = cap.weights_sr.shape[-1]
    batch = scene.shape
    one_hot = np.broadcast_to(np.eye(m), batch + (m, m))
    kernels = face_kernels(cap, _response_table(), list(np.moveaxis(one_hot, -2, 0)))  # (3, M, ..., 6): w_sr g
    kernels = np.moveaxis(kernels, 1, -1)  # (3, ..., 6, M)
    lit = np.clip(cap.cos_solar_zenith, 0.0, None)[..., None, :]  # (..., 1, M)
    band = _solar_band_responses()
    omega = det.tps_weighted_solid_angle_sr()
    # The detectors' signals: photocurrents (A) and the thermopile's weighted band radiance (W m^-2 sr^-1).
    albedo = np.concatenate([d.area_m2 * band[key] / np.pi * lit * kernels[i]
                             for i, (key, d) in enumerate((("epd", det.EPD365), ("bpw", det.BPW21)))]
                            + [band["tps"] / np.pi * lit * kernels[2] / omega], axis=-2)  # (..., 18, M)
    h = 0.05
    t = np.clip(np.asarray(scene.earth_temperature_K, dtype=float), 1.0 + h, 2000.0 - h)
    dl_dt = (det.tps_band_radiance(t + h) - det.tps_band_radiance(t - h)) / (2 * h)
    dl_dolr = dl_dt / (4 * STEFAN_BOLTZMANN_W_M2_K4 * t**3)  # the OLR's blackbody, per W/m^2
    f = kernels.shape[-2]
    olr = np.concatenate([np.zeros(batch + (2 * f, m)), dl_dolr[..., None, None] * kernels[2] / omega], axis=-2)
    # Signal -> measured units, channel by channel (each reading depends on its own signal only).
    signals = detector_signals(scene, "physical")
    radiance_step = 1e-3
    volts = det.tps_output_V(np.zeros(batch + (f,)) + radiance_step) - det.tps_output_V(np.zeros(batch + (f,)))
    chain = np.concatenate([np.ones(batch + (2 * f,)), volts / radiance_step], axis=-1)  # V per radiance
    if electronics is None:
        tps = signals[..., 2 * f:]
        step = 1e-7
        chain[..., 2 * f:] *= (det.tps_apparent_temperature_C(tps + step)
                               - det.tps_apparent_temperature_C(tps - step)) / (2 * step)
    else:
        step = np.concatenate([1e-4 * np.abs(signals[..., :2 * f]) + 1e-12, np.full(batch + (f,), 1e-7)], axis=-1)
        up, down = (np.concatenate(electronics.mean_readback(*(np.split(signals + sign * step, 3, axis=-1))), axis=-1)
                    for sign in (1.0, -1.0))
        chain = chain * (up - down) / (2 * step)
    radius = EARTH_RADIUS_M + 1e3 * np.asarray(scene.altitude_km, dtype=float)[..., None, None]
    position = -radius * scene.nadir[..., None, :]
    d = cap.directions
    along = np.sum(position * d, axis=-1, keepdims=True)
    reach = -along - np.sqrt(np.clip(along**2 - (radius**2 - EARTH_RADIUS_M**2), 0.0, None))
    return chain[..., None] * albedo, chain[..., None] * olr, position + reach * d


def earth_covariance(scene, electronics, spread):
    """The readings' covariance from an unknown map of the Earth: J_a P_a J_a^T, a consider covariance.

    ``spread`` (:class:`pilsencube.earth_map.EarthSpread`) describes the map as a Gaussian field about the
    uniform Earth the scene assumes (or a sum of independent ones, ``spread.parts``, whose covariances add; a
    ``gradient`` part adds ``sum_k s^2 (J_a x_k)(J_a x_k)^T``, x_k the nodes' offsets along the local
    horizontal in Earth radii, and likewise for the OLR); J_a are the readings' derivatives with respect to
    the albedo and the OLR at each node of the cap quadrature (the forward model's,
    :func:`pilsencube.earth.cap_quadrature`), P_a their covariance between nodes: ``albedo_rms^2 exp(-d^2 / (2
    L^2))`` for the albedo, d the chord distance of the two nodes' ground points, the same with
    ``olr_rms_W_m2`` for the OLR, and their cross-covariance ``albedo_olr_correlation`` times the two rms.
    What maximum likelihood adds to the noise's covariance R (and to the hardware's, ``tolerances``) with
    ``earth_spread``: the readings' departures that a map may cause, whitened away as far as they are
    expected.

    Parameters
    ----------
    scene : pilsencube.scene.Scene
        Batch shape ``S`` (no geography needed: the field is the same everywhere); the physical model's
        Earth (its albedo does not enter: the derivative is the same at every albedo; the temperature
        sets the thermopiles' slope per W/m^2).
    electronics : pilsencube.electronics.Electronics or None
        The circuit behind the sensors (its readback's slope); None: the ideal readings.
    spread : pilsencube.earth_map.EarthSpread
        The map's statistics.

    Returns
    -------
    ndarray, shape S + (3F, 3F)
        In :func:`measured`'s units squared (A^2, and V^2 behind a circuit, else (deg C)^2 for the
        thermopiles).

    Examples
    --------
    A face looking straight down under a high Sun (face 6): its BPW's albedo current scatters by a
    quarter of itself with 1000-km clouds (rms albedo 0.09 about 0.30; 0.30 would be one cloud over the
    whole cap):

    >>> import numpy as np
    >>> from pilsencube.scene import Scene
    >>> from pilsencube.earth_map import EarthSpread
    >>> from pilsencube.likelihood import earth_covariance, predicted
    >>> scene = Scene(sun=[0.0, 0.6, 0.8], nadir=[0.0, 0.0, -1.0])
    >>> cov = earth_covariance(scene, None, EarthSpread.of_clouds())
    >>> cov.shape
    (18, 18)
    >>> f"{np.sqrt(cov[11, 11]) / predicted(scene, 'physical')[11]:.2f}"  # rms / reading
    '0.24'
    """
    albedo, olr, ground = _earth_node_slopes(scene, electronics)
    norms = np.sum(ground**2, axis=-1)
    squared = np.clip(norms[..., :, None] + norms[..., None, :] - 2 * ground @ np.swapaxes(ground, -1, -2), 0.0, None)
    tps = slice(2 * (olr.shape[-2] // 3), None)  # the OLR reaches the thermopiles alone
    olr_t = olr[..., tps, :]
    # The nodes' offsets along the local horizontal, Earth radii (..., 2, M): a gradient part's plane.
    offsets = np.einsum("...mi,...ki->...km", ground, tangent_basis(scene.nadir)) / EARTH_RADIUS_M
    total = 0.0
    for part in spread.parts:  # independent fields: their covariances add
        sa, so, r = float(part.albedo_rms), float(part.olr_rms_W_m2), float(part.albedo_olr_correlation)
        if part.gradient:  # per axis k the columns J_a x_k and J_o x_k, correlated by r
            a, o = (slopes @ np.swapaxes(offsets, -1, -2) for slopes in (sa * albedo, so * olr))  # (..., 3F, 2)
            cross = r * a @ np.swapaxes(o, -1, -2)
            total = total + a @ np.swapaxes(a, -1, -2) + o @ np.swapaxes(o, -1, -2) + cross + np.swapaxes(cross, -1, -2)
            continue
        correlation = np.exp(-squared / (2 * (1e3 * float(part.correlation_km)) ** 2))
        # [sa J_a, so J_o] [[C, r C], [r C, C]] [sa J_a, so J_o]^T, by blocks (J_o is zero but on the thermopiles)
        spread_a = (sa * albedo) @ correlation  # (..., 3F, M)
        cov = spread_a @ np.swapaxes(sa * albedo, -1, -2)
        if so:
            cross = r * spread_a @ np.swapaxes(so * olr_t, -1, -2)  # (..., 3F, F)
            cov[..., :, tps] += cross
            cov[..., tps, :] += np.swapaxes(cross, -1, -2)
            cov[..., tps, tps] += (so * olr_t) @ correlation @ np.swapaxes(so * olr_t, -1, -2)
        total = total + cov
    return total
