"""Estimators measured against the truth: scenes spread over the sphere, errors, the rules' own geometry."""
import time
from dataclasses import dataclass

import numpy as np

from . import likelihood, orbit
from .attitude import estimate
from .attitude.thesis import apply_rules
from .geometry import FACE_NORMALS, angle_between_deg, as_unit_vectors, azel_to_vector, vector_to_azel
from .electronics import Electronics, electronics_for
from .scene import READING_FIELDS, Readings, Scene, simulate
from .sensors import FAULT_KINDS, NOMINAL, Tolerances, as_sensor_set, hardware_covariance

#: Angle between estimated and true directions, deg (NaN where the estimate is undetermined).
angular_error_deg = angle_between_deg


def fibonacci_sphere(n):
    """``n`` nearly uniform unit vectors on the sphere (the golden-angle spiral).

    Parameters
    ----------
    n : int
        Number of directions, a whole number >= 1.

    Returns
    -------
    ndarray, shape (n, 3)
        Unit vectors, z running from near +1 to near -1 in equal steps of 2/n.

    Raises
    ------
    ValueError
        If ``n`` is not a whole number >= 1.

    Examples
    --------
    >>> from pilsencube.evaluate import fibonacci_sphere
    >>> v = fibonacci_sphere(100)
    >>> v.shape, round(float(np.linalg.norm(v, axis=-1).max()), 6)
    ((100, 3), 1.0)
    """
    if int(n) != n or n < 1:
        raise ValueError("n must be a whole number >= 1")
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = np.pi * (1 + 5**0.5) * i
    r = np.sqrt(1 - z**2)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], -1)


def uniform_scenes(n, rng, altitude_km=600.0):
    """``n`` scenes: Sun directions on a Fibonacci sphere, nadir directions drawn uniformly (seeded).

    Parameters
    ----------
    n : int
        Number of scenes, >= 1.
    rng : numpy.random.Generator
        Draws the nadir directions (isotropic Gaussian vectors, normalised).
    altitude_km : float, km
        Every scene's altitude; albedo and Earth temperature are the Scene's defaults.

    Returns
    -------
    Scene
        Batch shape (n,).

    Examples
    --------
    >>> from pilsencube.evaluate import uniform_scenes
    >>> scenes = uniform_scenes(50, np.random.default_rng(0))
    >>> scenes.shape, float(scenes.altitude_km.flat[0])
    ((50,), 600.0)
    """
    nadir = as_unit_vectors(rng.normal(size=(n, 3)))
    return Scene(sun=fibonacci_sphere(n), nadir=nadir, altitude_km=altitude_km)


def error_study(scene, model="physical", method="vector", *, tables=None, electronics=None, rng=None,
                altitude_km=None, albedo=None, earth_temperature_K=None, fit=()):
    """Simulate every scene's readings, estimate them, and compare with the truth.

    Parameters
    ----------
    scene : pilsencube.Scene
        The truth, any batch shape.
    model : {"physical", "thesis"}
        Forward model that makes the readings (:func:`pilsencube.simulate`).
    method : {"thesis", "vector", "least_squares", "ml"}
        Estimator (:func:`pilsencube.estimate`).
    tables : {None, "published", "thesis", "physical"}
        The estimator's ``model``: ``None`` leaves it to the estimator (which follows the readings'
        origin); ``"published"`` the thesis's quantisers as printed.
    electronics : pilsencube.electronics.Electronics, optional
        Read the scenes through this circuit (gain, noise, clamp, ADC); ``None``: ideal readings.
    rng : numpy.random.Generator
        The noise draws; required with ``electronics``.
    altitude_km, albedo, earth_temperature_K : array_like, optional
        What the estimator is told (km; 0...1; K), scalars or arrays broadcast to the batch. ``None``
        (default) tells it the scene's own value: the estimator knows the truth unless the caller
        says otherwise.
    fit : iterable of {"albedo", "earth_temperature_K"}
        ``method="ml"``: what the estimator is not told but fits (and it is told ``electronics``).

    Returns
    -------
    dict
        ``estimate`` (the :class:`pilsencube.Estimate`), ``eclipsed`` (bool, scene.shape), and for
        ``body`` in ("sun", "earth"): ``{body}_error_deg`` (angle between estimated and true
        directions, deg, NaN where undetermined), ``{body}_az_error_deg``, ``{body}_el_error_deg``
        (signed, deg, azimuth wrapped to +-180), ``{body}_true_az``, ``{body}_true_el`` (deg).

    Raises
    ------
    ValueError
        With ``electronics`` but no ``rng``; ``fit`` naming something other than "albedo" and
        "earth_temperature_K", or given with a method other than "ml".

    Examples
    --------
    >>> from pilsencube.evaluate import error_study, summary, uniform_scenes
    >>> study = error_study(uniform_scenes(50, np.random.default_rng(0)))  # ideal readings
    >>> study["sun_error_deg"].shape
    (50,)
    >>> print(f"{summary(study, 'sun')['median']:.3f} deg")
    0.008 deg
    """
    if electronics is not None and rng is None:
        raise ValueError("error_study with electronics needs rng (a numpy.random.Generator) for the noise draws")
    fit = (fit,) if isinstance(fit, str) else tuple(fit)
    unknown = [name for name in fit if name not in ("albedo", "earth_temperature_K")]
    if unknown:
        raise ValueError(f"error_study: fit takes 'albedo' and 'earth_temperature_K', got {unknown[0]!r}")
    if fit and method != "ml":
        raise ValueError(f"error_study: fit is for method='ml' (it fits what it is not told), got method={method!r}")
    readings = simulate(scene, model=model, noise=electronics, rng=rng)
    told = {name: getattr(scene, name) if value is None else value
            for name, value in (("altitude_km", altitude_km), ("albedo", albedo),
                                ("earth_temperature_K", earth_temperature_K))}
    told.update({name: None for name in fit})
    extra = {"electronics": electronics} if method == "ml" else {}
    est = estimate(readings, method=method, model=tables, **told, **extra)
    out = {"estimate": est}
    for body, vec, est_vec, az, el in (("sun", scene.sun, est.sun_vector, est.sun_az, est.sun_el),
                                       ("earth", scene.nadir, est.earth_vector, est.earth_az, est.earth_el)):
        true_az, true_el = vector_to_azel(vec)
        out[f"{body}_true_az"], out[f"{body}_true_el"] = true_az, true_el
        out[f"{body}_error_deg"] = angular_error_deg(est_vec, vec)
        out[f"{body}_az_error_deg"] = (az - true_az + 180.0) % 360.0 - 180.0
        out[f"{body}_el_error_deg"] = el - true_el
    out["eclipsed"] = scene.eclipsed
    return out


def summary(study, body):
    """The angular error of one body over a study: median, 95th percentile, maximum, fraction undetermined.

    Parameters
    ----------
    study : dict
        As returned by :func:`error_study` (``{body}_error_deg`` and ``eclipsed`` are used).
    body : {"sun", "earth"}
        For the Sun only the sunlit scenes count (``~study["eclipsed"]``).

    Returns
    -------
    dict
        ``median``, ``p95``, ``max``: deg, over the scenes where the estimate is determined (NaN if
        none is); ``undetermined``: fraction (0...1) of the counted scenes whose estimate is NaN (NaN
        if no scene counts).

    Raises
    ------
    ValueError
        If ``body`` is neither "sun" nor "earth".

    Examples
    --------
    >>> from pilsencube.evaluate import summary
    >>> study = {"earth_error_deg": np.array([1.0, 2.0, np.nan, 4.0]), "eclipsed": np.zeros(4, bool)}
    >>> s = summary(study, "earth")
    >>> print(f"median {s['median']:.1f} deg, max {s['max']:.1f} deg, {s['undetermined']:.0%} undetermined")
    median 2.0 deg, max 4.0 deg, 25% undetermined
    """
    if body not in ("sun", "earth"):
        raise ValueError(f"body must be 'sun' or 'earth', got {body!r}")
    err = np.asarray(study[f"{body}_error_deg"], dtype=float)
    if body == "sun":
        err = err[~np.asarray(study["eclipsed"], dtype=bool)]
    err = err.ravel()
    ok = np.isfinite(err)
    undetermined = float(np.mean(~ok)) if err.size else np.nan
    if not ok.any():
        return {"median": np.nan, "p95": np.nan, "max": np.nan, "undetermined": undetermined}
    return {"median": float(np.median(err[ok])), "p95": float(np.percentile(err[ok], 95)),
            "max": float(err[ok].max()), "undetermined": undetermined}


def median_ci(values, level=0.95):
    """Distribution-free confidence interval of a median: the order statistics the binomial law brackets.

    The number of values below the true median is binomial (n, 1/2), so the interval between the
    k-th smallest and the k-th largest value covers the median with probability at least ``level``
    (Conover, *Practical Nonparametric Statistics*, sec. 3.2). NaNs are left out.

    Parameters
    ----------
    values : array_like
        Any shape; the finite values count.
    level : float
        Coverage, 0 < level < 1.

    Returns
    -------
    tuple of float
        ``(low, high)``, the values' unit; ``(nan, nan)`` for fewer than 6 finite values at 95 %
        (no pair of order statistics covers the median that often).

    Raises
    ------
    ValueError
        If ``level`` is not strictly between 0 and 1.

    References
    ----------
    Conover, W. J., *Practical Nonparametric Statistics*, 3rd ed., Wiley, 1999, sec. 3.2.

    Examples
    --------
    >>> low, high = median_ci(np.arange(1001.0))
    >>> print(f"{low:.0f} {high:.0f}")
    469 531
    """
    from scipy.stats import binom

    if not 0 < level < 1:
        raise ValueError(f"level must be between 0 and 1, got {level!r}")
    x = np.sort(np.asarray(values, dtype=float).ravel())
    x = x[np.isfinite(x)]
    n = x.size
    k = int(binom.ppf((1 - level) / 2, n, 0.5)) if n else 0  # P(B < k) <= (1 - level) / 2
    while k > 0 and 2 * binom.cdf(k - 1, n, 0.5) > 1 - level:
        k -= 1
    if k < 1:
        return (np.nan, np.nan)
    return (float(x[k - 1]), float(x[n - k]))


def exact_rule_azel(direction):
    """The thesis's rules of sec. 5.3.2 applied to exact (unquantised) angles: the geometry alone.

    Each face that faces the direction gets beta = 90 deg - its incidence angle, then
    :func:`pilsencube.attitude.thesis.apply_rules`.

    Parameters
    ----------
    direction : array_like, shape (..., 3)
        Body-frame directions (any non-zero length).

    Returns
    -------
    az_deg, el_deg : ndarray, shape (...)
        What the rules give, deg.

    References
    ----------
    Karel 2013, sec. 5.3.2 (the rules that combine the faces' angles into azimuth and elevation).

    Examples
    --------
    >>> from pilsencube.evaluate import exact_rule_azel
    >>> az, el = exact_rule_azel([1.0, 1.0, 0.0])  # between faces +X and +Y, in the equator
    >>> print(f"az {float(az):.1f} deg, el {float(el):.1f} deg")
    az 45.0 deg, el 0.0 deg
    """
    cosines = as_unit_vectors(direction) @ FACE_NORMALS.T
    return apply_rules(cosines > 1e-12, np.degrees(np.arcsin(np.clip(cosines, 0, 1))))


def exact_rule_azimuth_error_deg(az_deg, el_deg):
    """Signed azimuth error of the rules with exact angles (:func:`exact_rule_azel`), deg.

    Parameters
    ----------
    az_deg, el_deg : array_like
        True azimuth and elevation, deg, broadcast.

    Returns
    -------
    ndarray
        Rule azimuth minus true azimuth, wrapped to [-180, 180) deg; NaN where the rules give none.

    References
    ----------
    Karel 2013, sec. 5.3.2.

    Examples
    --------
    >>> from pilsencube.evaluate import exact_rule_azimuth_error_deg
    >>> print(f"{float(exact_rule_azimuth_error_deg(30.0, 10.0)):.2f} deg")
    -0.50 deg
    """
    az_deg = np.asarray(az_deg, dtype=float)
    rule_az, _ = exact_rule_azel(azel_to_vector(az_deg, el_deg))
    return (rule_az - az_deg + 180.0) % 360.0 - 180.0


#: A bound wider than this (deg, a hemisphere) is reported as undetermined (NaN) by :func:`crlb`.
UNDETERMINED_DEG = 90.0


@dataclass(frozen=True)
class Bound:
    """The Cramér-Rao bound of a batch of scenes.

    Attributes
    ----------
    sun_deg, earth_deg : ndarray, shape (...)
        Lowest rms angular error any unbiased estimator can reach for the Sun's and the Earth's direction,
        deg: the square root of the trace of the direction's 2 x 2 tangent-plane covariance. NaN where the
        readings do not determine the direction (the Sun in eclipse), or where the bound is wider than
        :data:`UNDETERMINED_DEG`: the local, linearised bound means nothing there but "not determined".
    covariance : ndarray, shape (..., F, F)
        The bound on the covariance of the ``parameters`` (rad^2 for the angles; albedo; K^2).
    parameters : tuple of str
        Names from :data:`pilsencube.likelihood.PARAMETERS`.

    Examples
    --------
    >>> import pilsencube as pc
    >>> from pilsencube.evaluate import crlb  # what makes a Bound
    >>> bound = crlb(pc.Scene(sun=[1.0, 0.5, 0.3], nadir=[0.0, 0.0, -1.0]))
    >>> bound.parameters[4:], bound.covariance.shape  # albedo and Earth temperature unknown
    (('albedo', 'earth_temperature_K'), (6, 6))
    """

    sun_deg: np.ndarray
    earth_deg: np.ndarray
    covariance: np.ndarray
    parameters: tuple


def crlb(scene, model="physical", electronics=None, albedo=None, earth_temperature_K=None, sensors=None,
         tolerances=None, without=None):
    """Cramér-Rao bound of the Sun's and the Earth's directions for every scene of a batch.

    The Fisher information of the 18 readings, J^T diag(1/sigma^2) J: J from the forward model by
    central differences (:func:`pilsencube.likelihood.jacobian`, through the electronics' noise-free
    readback, so a clipped channel carries no information), sigma each reading's noise with the ADC's
    quantisation as its Gaussian equivalent (:meth:`pilsencube.electronics.Electronics.reading_sigma`).

    Parameters
    ----------
    scene : Scene
        The true scenes, any batch shape (...).
    model : {"physical", "thesis"}
        The forward model whose Jacobian is taken.
    electronics : Electronics, optional
        The circuit behind the detectors; default the proposed one sized for these scenes
        (:func:`pilsencube.electronics.electronics_for` their ideal readings; photodiodes that no scene
        lights, as in an all-eclipsed batch, sized for the Sun at normal incidence).
    albedo, earth_temperature_K : float, optional
        ``None`` (default): unknown to the estimator, a nuisance parameter estimated with the directions
        (the bound widens accordingly). A value: known to the estimator and true for every scene (it
        replaces the scene's own).
    sensors : pilsencube.sensors.SensorSet, optional
        The hardware (default PilsenCUBE as designed): the readings and their Jacobian are its.
    tolerances : pilsencube.sensors.Tolerances, optional
        The hybrid bound: the hardware's errors (each channel's scale, offset, response exponent, each
        face's tilt and each channel's own) as Gaussian priors of the tolerances' size about ``sensors``
        (one rms for all channels or one per channel, e.g. a calibration's own,
        :attr:`pilsencube.calibration.Calibration.tolerances`), nuisance parameters like the albedo.
        Marginalising them leaves the readings' consider covariance R + J_c P J_c^T
        (:func:`pilsencube.likelihood.consider_whitening`; Woodbury's identity), whose Fisher
        information J^T (R + J_c P J_c^T)^-1 J is inverted.
    without : array_like, optional
        Channels left out (a faulty one, as ``Estimate.faulty`` names them): channel indices (stacked
        EPD 1-6, BPW 1-6, TPS 1-6), or a boolean mask broadcast to ``scene.shape + (18,)``. The bound of
        the channels that remain.

    Returns
    -------
    Bound
        Empty arrays for an empty batch.

    Raises
    ------
    ValueError
        If ``scene`` is not a Scene, ``electronics`` not an Electronics, ``tolerances`` not a
        Tolerances, or a known value out of range.

    References
    ----------
    Kay, S. M., *Fundamentals of Statistical Signal Processing: Estimation Theory*, Prentice Hall,
    1993, ch. 3 (the bound, for a vector parameter too).

    Examples
    --------
    >>> import pilsencube as pc
    >>> from pilsencube.evaluate import crlb
    >>> bound = crlb(pc.Scene(sun=[1.0, 0.5, 0.3], nadir=[0.0, 0.0, -1.0]))
    >>> print(f"Sun {float(bound.sun_deg):.4f} deg, Earth {float(bound.earth_deg):.3f} deg")
    Sun 0.0042 deg, Earth 0.031 deg
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a pilsencube.Scene, got {type(scene).__name__}")
    if electronics is not None and not isinstance(electronics, Electronics):
        raise ValueError("electronics must be None or a pilsencube.electronics.Electronics, got "
                         f"{type(electronics).__name__}")
    known = {"albedo": albedo, "earth_temperature_K": earth_temperature_K}
    scene = Scene(sun=scene.sun, nadir=scene.nadir, altitude_km=scene.altitude_km,
                  **{name: getattr(scene, name) if value is None else value for name, value in known.items()})
    free = [0, 1, 2, 3] + [4 + k for k, value in enumerate(known.values()) if value is None]
    if scene.altitude_km.size == 0:
        return Bound(sun_deg=np.zeros(scene.shape), earth_deg=np.zeros(scene.shape),
                     covariance=np.zeros(scene.shape + (len(free), len(free))),
                     parameters=tuple(likelihood.PARAMETERS[k] for k in free))
    hardware = None if sensors is None or as_sensor_set(sensors).healthy().is_nominal else sensors.healthy()
    ideal = simulate(scene, model=model, sensors=hardware)
    if electronics is None:
        electronics = electronics_for(ideal)
    jac = likelihood.jacobian(scene, model, electronics, free, sensors=hardware)
    sigma = likelihood.stacked(electronics.reading_sigma(ideal))
    if tolerances is not None and not isinstance(tolerances, Tolerances):
        raise ValueError(f"tolerances must be None or a pilsencube.sensors.Tolerances, got {type(tolerances).__name__}")
    removed = None
    if without is not None:
        mask = np.asarray(without)
        if mask.dtype != bool:
            channels, mask = mask.astype(int).ravel(), np.zeros(sigma.shape[-1], dtype=bool)
            mask[channels] = True
        removed = np.broadcast_to(mask, sigma.shape)
    if tolerances is not None or removed is not None:
        tolerances = Tolerances.none() if tolerances is None else tolerances
        derivatives = likelihood.hardware_derivatives(scene, model, electronics, hardware, tolerances,
                                                      measured_units=False)
        jac = likelihood.consider_whitening(sigma, derivatives, tolerances, hardware, removed) @ jac
        sigma = np.ones(sigma.shape)
    cov = likelihood.fisher_covariance(jac, sigma)
    # In eclipse the Sun is not seen: the Earth's bound comes from the information without the Sun.
    eclipsed = scene.eclipsed
    if np.any(eclipsed):
        earth_only = likelihood.fisher_covariance(jac[..., 2:], sigma)
        sun_nan = np.full(cov.shape, np.nan)
        sun_nan[..., 2:, 2:] = earth_only
        cov = np.where(eclipsed[..., None, None], sun_nan, cov)
    def trace(k):
        bound = np.degrees(np.sqrt(cov[..., k, k] + cov[..., k + 1, k + 1]))
        return np.where(bound > UNDETERMINED_DEG, np.nan, bound)

    return Bound(sun_deg=trace(0), earth_deg=trace(2), covariance=cov,
                 parameters=tuple(likelihood.PARAMETERS[k] for k in free))


def _fastest(run, repeats):
    """``run()``'s result and its fastest time over ``repeats`` calls, s."""
    best = np.inf
    for _ in range(int(repeats)):
        begin = time.perf_counter()
        result = run()
        best = min(best, time.perf_counter() - begin)
    return result, best


def estimator_table(scene, electronics, methods=("thesis", "onboard", "vector", "least_squares", "ml"), *,
                    model="physical", rng=None, told=None, repeats=1, bound=None):
    """Every estimator on the same noisy readings of ``scene``, against the Cramér-Rao bound, with its cost.

    Parameters
    ----------
    scene : Scene
        The truth (its albedo and Earth temperature may vary per scene).
    electronics : Electronics or None
        The circuit that reads the detectors (``None``: ideal readings).
    methods : sequence of str
        Estimators (:func:`pilsencube.estimate`'s ``method``), one row each, in this order.
    model : {"physical", "thesis"}
        The forward model that makes the readings (and that every estimator assumes).
    rng : numpy.random.Generator
        The noise draws (required with ``electronics``).
    told : dict, optional
        What the estimators other than ``"ml"`` are told (default: the nominal 600 km of the scene,
        albedo 0.30, 288 K); ``"ml"`` is told the altitude and fits albedo and Earth temperature.
    repeats : int
        Each estimator is timed as the fastest of this many runs, the forward model of at least three
        (a shared machine's hiccups only ever add time).
    bound : Bound, optional
        ``crlb(scene, model=model, electronics=electronics)`` if the caller has it already (it is not
        computed twice); ``None`` computes it.

    Returns
    -------
    list of dict
        One row per method: ``method``, ``sun`` and ``earth`` (:func:`summary` of each), the efficiency
        ``sun_efficiency`` / ``earth_efficiency`` (median error / median bound) with their 95 %
        intervals ``sun_efficiency_ci`` / ``earth_efficiency_ci`` (:func:`median_ci`), ``seconds_per_scene``
        and ``cost_x_forward`` (per-scene time over the forward model's, both batched, same run); then a
        row ``method="bound"`` with the bound's medians. Timings exclude building cached tables.

    Raises
    ------
    ValueError
        For an empty batch of scenes (no medians, no cost per scene), ``electronics`` without ``rng``,
        ``scene`` not a Scene, ``electronics`` not an Electronics, or a ``bound`` not of these scenes.

    Examples
    --------
    >>> from pilsencube.evaluate import estimator_table, uniform_scenes
    >>> rows = estimator_table(uniform_scenes(8, np.random.default_rng(1)), None, methods=("vector",))
    >>> [row["method"] for row in rows]
    ['vector', 'bound']
    >>> print(f"{rows[0]['sun']['median']:.3f} deg")
    0.007 deg
    """
    if electronics is not None and rng is None:
        raise ValueError("estimator_table with electronics needs rng (a numpy.random.Generator)")
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a pilsencube.Scene, got {type(scene).__name__}")
    if electronics is not None and not isinstance(electronics, Electronics):
        raise ValueError("electronics must be None or a pilsencube.electronics.Electronics, got "
                         f"{type(electronics).__name__}")
    n = int(np.prod(scene.shape))
    if n == 0:
        raise ValueError("estimator_table needs at least one scene: scene is an empty batch")
    simulate(Scene(sun=scene.sun.reshape(-1, 3)[:4], nadir=scene.nadir.reshape(-1, 3)[:4]), model=model)
    ideal, forward = _fastest(lambda: simulate(scene, model=model), max(3, repeats))
    forward /= n
    readings = ideal if electronics is None else electronics.read(ideal, rng)
    told = {"altitude_km": scene.altitude_km, "albedo": 0.30, "earth_temperature_K": 288.0} if told is None else told
    if bound is None:
        bound = crlb(scene, model=model,
                     electronics=electronics if electronics is not None else electronics_for(ideal))
    elif not isinstance(bound, Bound) or np.shape(bound.sun_deg) != scene.shape:
        raise ValueError(f"bound must be the Bound of these {n} scenes (crlb(scene, ...)), got "
                         f"{type(bound).__name__} of shape {np.shape(getattr(bound, 'sun_deg', None))}")
    lit = ~scene.eclipsed
    rows = []
    for method in methods:
        options = ({"altitude_km": scene.altitude_km, "albedo": None, "earth_temperature_K": None,
                    "electronics": electronics} if method == "ml" else dict(told))
        few = Readings(*(getattr(readings, f).reshape(-1, 6)[:4] for f in ("epd_A", "bpw_A", "tps_C")), model=model)
        estimate(few, method=method, model=model,
                 **{k: (np.asarray(v).reshape(-1)[:4] if np.ndim(v) else v) for k, v in options.items()})
        e, seconds = _fastest(lambda: estimate(readings, method=method, model=model, **options), repeats)
        seconds /= n
        study = {"sun_error_deg": angular_error_deg(e.sun_vector, scene.sun),
                 "earth_error_deg": angular_error_deg(e.earth_vector, scene.nadir), "eclipsed": scene.eclipsed}
        sun, earth = summary(study, "sun"), summary(study, "earth")
        scale = {"sun": np.nanmedian(bound.sun_deg[lit]), "earth": np.nanmedian(bound.earth_deg)}
        ci = {"sun": median_ci(study["sun_error_deg"][lit]), "earth": median_ci(study["earth_error_deg"])}
        rows.append({"method": method, "sun": sun, "earth": earth,
                     "sun_efficiency": sun["median"] / scale["sun"],
                     "earth_efficiency": earth["median"] / scale["earth"],
                     **{f"{body}_efficiency_ci": tuple(v / scale[body] for v in ci[body]) for body in ci},
                     "seconds_per_scene": seconds, "cost_x_forward": seconds / forward})
    rows.append({"method": "bound", "sun": {"median": float(np.nanmedian(bound.sun_deg[lit]))},
                 "earth": {"median": float(np.nanmedian(bound.earth_deg))}})
    return rows


def assumption_study(readings, scene, method, name, values, **fixed):
    """Median Sun and Earth errors of one estimator told each of ``values`` for one assumption.

    Parameters
    ----------
    readings : Readings
        Made from ``scene`` (any circuit).
    scene : Scene
        The truth.
    method : str
        Estimator (:func:`pilsencube.estimate`'s ``method``).
    name : {"altitude_km", "albedo", "earth_temperature_K"}
        The assumption that is varied; the others are told as in ``fixed`` (default: the estimator's).
    values : sequence of float
        The values told, in the unit of ``name`` (km; 0...1; K).
    **fixed
        Further keyword arguments of :func:`pilsencube.estimate`, the same for every value.

    Returns
    -------
    dict
        ``sun``, ``earth``: median angular error (deg) of the determined scenes for each value (NaN if
        none is; sunlit scenes for the Sun); ``sun_undetermined``, ``earth_undetermined``: fractions.

    Examples
    --------
    >>> import pilsencube as pc
    >>> from pilsencube.evaluate import assumption_study, uniform_scenes
    >>> scenes = uniform_scenes(50, np.random.default_rng(0))  # albedo 0.30
    >>> out = assumption_study(pc.simulate(scenes), scenes, "vector", "albedo", [0.2, 0.3])
    >>> [f"{e:.2f} deg" for e in out["earth"]]  # told the wrong albedo, then the true one
    ['0.20 deg', '0.10 deg']
    """
    lit = ~scene.eclipsed
    out = {"sun": [], "earth": [], "sun_undetermined": [], "earth_undetermined": []}
    for value in values:
        e = estimate(readings, method=method, **{**fixed, name: value})
        study = {"sun_error_deg": angular_error_deg(e.sun_vector, scene.sun),
                 "earth_error_deg": angular_error_deg(e.earth_vector, scene.nadir), "eclipsed": ~lit}
        for body in ("sun", "earth"):
            result = summary(study, body)
            out[body].append(result["median"])
            out[f"{body}_undetermined"].append(result["undetermined"])
    return out


__all__ = ["angular_error_deg", "crlb", "Bound", "estimator_table", "median_ci", "assumption_study",
           "fibonacci_sphere", "uniform_scenes", "error_study", "summary", "exact_rule_azel",
           "exact_rule_azimuth_error_deg"]


#: The stages of :func:`orbit_pipeline_timing`, in order.
ORBIT_STAGES = ("propagation + attitude", "body_scenes", "simulate", "estimate", "full_attitude")


def orbit_pipeline_timing(orbit_, t, attitude=orbit.nadir_pointing, method="vector", electronics=None, seed=0,
                          repeats=1, told_altitude="mean", estimate_options=None):
    """Time the way from an orbit to a three-axis attitude, stage by stage, against ``simulate`` alone.

    The stages (:data:`ORBIT_STAGES`): the attitude the cube holds (``attitude(orbit_, t)``, SGP4 and the
    frame included), :func:`pilsencube.orbit.body_scenes`, :func:`pilsencube.simulate` (behind
    ``electronics`` when given, noise drawn from ``default_rng(seed)``), :func:`pilsencube.estimate`
    (told the orbit's mean altitude, or with ``told_altitude="each"`` every sample's: maximum
    likelihood needs it, a few km wrong and its fits no longer explain the readings) and the reference
    vectors with
    :func:`pilsencube.orbit.full_attitude`. Each stage's time is the fastest of ``repeats`` runs of the
    whole way (SGP4's and the Sun's remembered results cleared before each, so every run propagates
    afresh): a shared machine's hiccups only ever add time. ``estimate_options`` (a dict) go to
    :func:`pilsencube.estimate`, e.g. for ``method="ml"`` the circuit and the unknowns:
    ``{"electronics": circuit, "albedo": None, "earth_temperature_K": None}``.

    Parameters
    ----------
    orbit_ : pilsencube.orbit.CircularOrbit or pilsencube.orbit.TLEOrbit
        The orbit flown.
    t : array_like of numpy.datetime64, shape (N,)
        The sample times (UTC).
    attitude : callable
        ``attitude(orbit_, t)`` -> body-from-inertial rotations, shape (N, 3, 3); default
        :func:`pilsencube.orbit.nadir_pointing`.
    method : str
        Estimator (:func:`pilsencube.estimate`'s ``method``).
    electronics : pilsencube.electronics.Electronics, optional
        Read the detectors through this circuit; ``None``: ideal readings.
    seed : int
        Seed of the noise draws (with ``electronics``).
    repeats : int
        Each stage's time is the fastest of this many runs.
    told_altitude : {"mean", "each"}
        The altitude the estimator is told: the orbit's mean (rounded to 1 km) or each sample's, km.
    estimate_options : dict, optional
        Further keyword arguments of :func:`pilsencube.estimate`.

    Returns
    -------
    dict
        ``stages_s`` (stage -> s), ``total_s``, ``ratio_to_simulate`` (total over the simulate stage),
        ``samples``, and from the last run ``attitude_error_deg`` (N, 3)
        (:func:`pilsencube.orbit.attitude_error_deg`) and ``eclipsed`` (N,).

    Raises
    ------
    ValueError
        If ``told_altitude`` is neither "mean" nor "each".

    Examples
    --------
    >>> from pilsencube.evaluate import ORBIT_STAGES, orbit_pipeline_timing
    >>> from pilsencube.orbit import CircularOrbit, time_range
    >>> start = np.datetime64("2026-06-21T12:00")
    >>> orbit = CircularOrbit(600.0, 97.8, 67.5, start)
    >>> timing = orbit_pipeline_timing(orbit, time_range(start, 600.0, 60.0))  # 10 min, every minute
    >>> timing["samples"], timing["attitude_error_deg"].shape, list(timing["stages_s"]) == list(ORBIT_STAGES)
    (10, (10, 3), True)
    """
    if told_altitude not in ("mean", "each"):
        raise ValueError(f"told_altitude must be 'mean' or 'each', got {told_altitude!r}")
    best = dict.fromkeys(ORBIT_STAGES, np.inf)
    for _ in range(int(repeats)):
        orbit.TLEOrbit.state.cache_clear()
        orbit.sun_position_eci_m.cache_clear()
        times = [time.perf_counter()]
        held = attitude(orbit_, t)
        times.append(time.perf_counter())
        scenes = orbit.body_scenes(orbit_, held, t)
        times.append(time.perf_counter())
        rng = None if electronics is None else np.random.default_rng(seed)
        readings = simulate(scenes, noise=electronics, rng=rng)
        times.append(time.perf_counter())
        told = float(np.round(np.mean(scenes.altitude_km))) if told_altitude == "mean" else scenes.altitude_km
        estimated = estimate(readings, method=method, altitude_km=told, **(estimate_options or {}))
        times.append(time.perf_counter())
        sun_ref, nadir_ref = orbit.reference_vectors(orbit_, t)
        rotation = orbit.full_attitude(estimated.sun_vector, estimated.earth_vector, sun_ref, nadir_ref)
        times.append(time.perf_counter())
        best = {stage: min(best[stage], b - a) for stage, a, b in zip(ORBIT_STAGES, times[:-1], times[1:])}
    total = sum(best.values())
    return {"stages_s": best, "total_s": total, "ratio_to_simulate": total / best["simulate"],
            "samples": int(np.size(t)), "attitude_error_deg": orbit.attitude_error_deg(rotation, held),
            "eclipsed": scenes.eclipsed}


#: What each :class:`pilsencube.sensors.Tolerances` field is, in words (the error budget's row names).
ERROR_SOURCES = {"gain": "photodiode gains", "alignment_deg": "face alignment",
                 "tps_offset_V": "thermopile offsets", "tps_gain": "thermopile gains",
                 "dark_A": "photodiode dark offsets", "exponent": "response exponents",
                 "tempco_per_K": "temperature coefficients", "channel_alignment_deg": "channel alignment"}
#: The estimators of :func:`error_budget`: ``"ml"`` told the tolerances (the consider covariance),
#: ``"ml_nominal"`` told the nominal hardware only, the others as :func:`pilsencube.estimate` names them.
BUDGET_METHODS = ("ml", "ml_nominal", "vector", "onboard", "thesis", "least_squares")


def _error_stats(error, sigma, rows):
    """Median, p95, undetermined fraction and coverage of ``error`` over ``rows`` (deg; sigma may be None)."""
    err = error[rows]
    ok = np.isfinite(err)
    out = {"median": float(np.median(err[ok])) if ok.any() else np.nan,
           "p95": float(np.percentile(err[ok], 95)) if ok.any() else np.nan,
           "undetermined": float(np.mean(~ok)) if err.size else np.nan,
           "within_1sigma": np.nan, "within_3sigma": np.nan}
    if sigma is not None and ok.any():
        s = np.asarray(sigma)[rows][ok]
        out["within_1sigma"] = float(np.mean(err[ok] <= s))
        out["within_3sigma"] = float(np.mean(err[ok] <= 3 * s))
    return out


def budget_sources(tolerances):
    """Each error of ``tolerances`` alone, then all of them together: the rows of an error budget.

    Parameters
    ----------
    tolerances : pilsencube.sensors.Tolerances
        The errors of a built cube.

    Returns
    -------
    dict of str -> Tolerances
        ``{ERROR_SOURCES[field]: Tolerances.only(field=value)}`` for every field above 0 on some channel,
        in the class's order, then ``"all together": tolerances``.

    Raises
    ------
    ValueError
        If ``tolerances`` is not a Tolerances.

    Examples
    --------
    >>> from pilsencube.evaluate import budget_sources
    >>> from pilsencube.sensors import Tolerances
    >>> list(budget_sources(Tolerances.only(gain=0.02, alignment_deg=1.0)))
    ['photodiode gains', 'face alignment', 'all together']
    """
    if not isinstance(tolerances, Tolerances):
        raise ValueError(f"tolerances must be a pilsencube.sensors.Tolerances, got {type(tolerances).__name__}")
    out = {ERROR_SOURCES[name]: Tolerances.only(**{name: getattr(tolerances, name)})
           for name in ERROR_SOURCES if np.any(getattr(tolerances, name))}
    out["all together"] = tolerances
    return out


def error_budget(scenes, electronics, sources, rng, methods=("ml", "vector", "onboard"), cube_scenes=5,
                 keep_estimates=False):
    """The error budget: each set of hardware errors, Monte Carlo over built cubes, against the hybrid bound.

    For every entry of ``sources`` (e.g. :func:`budget_sources`: each error alone, then all together)
    the same ``scenes`` are read by built cubes drawn from it
    (:func:`built_readings`, a new cube every ``cube_scenes`` scenes) behind
    ``electronics``, and every estimator of ``methods`` estimates the Sun and nadir; each row holds the
    errors' median, 95th percentile, undetermined fraction and the coverage of the reported 1-sigma,
    next to the median hybrid bound (:func:`crlb` with the tolerances, the channels' errors
    marginalised). Maximum likelihood (``"ml"``) is told the tolerances and fits the albedo and the
    Earth's temperature; the other estimators are told the nominal albedo (0.30) and temperature (288 K)
    and every one the scenes' altitude and the nominal hardware.

    Parameters
    ----------
    scenes : pilsencube.Scene
        The truth, batch shape (N,) (e.g. :func:`uniform_scenes`).
    electronics : pilsencube.electronics.Electronics
        The circuit behind the detectors (its noise in every reading).
    sources : mapping of str -> pilsencube.sensors.Tolerances
        The hardware errors of each row, by name.
    rng : numpy.random.Generator
        Draws the cubes and the noise (one stream through every source, in order).
    methods : sequence of str
        Estimators, from :data:`BUDGET_METHODS`.
    cube_scenes : int
        Scenes per built cube.
    keep_estimates : bool
        Also return each row's :class:`pilsencube.attitude.common.Estimate` (key ``estimate``), e.g. to draw
        its errors over its reported sigma.

    Returns
    -------
    list of dict
        One row per source and method: ``source``, ``method``, ``sun`` and ``earth`` (each a dict:
        ``median``, ``p95`` in deg over the determined scenes, ``undetermined`` fraction,
        ``within_1sigma``, ``within_3sigma`` the fractions of errors within 1 and 3 reported sigma,
        NaN for an estimator that reports none; the Sun over the sunlit scenes), ``bound_sun``,
        ``bound_earth`` (the median hybrid bound, deg) and ``seconds`` (the estimator's time).

    Raises
    ------
    ValueError
        If a method is not one of :data:`BUDGET_METHODS`, a source not a Tolerances, or ``scenes`` not
        a Scene.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.evaluate import error_budget, uniform_scenes
    >>> from pilsencube.electronics import electronics_for
    >>> from pilsencube.sensors import Tolerances
    >>> import pilsencube as pc
    >>> scenes = uniform_scenes(20, np.random.default_rng(0))
    >>> circuit = electronics_for(pc.simulate(scenes))
    >>> rows = error_budget(scenes, circuit, {"gains 2 %": Tolerances.only(gain=0.02)},
    ...                     np.random.default_rng(1), methods=("vector",))
    >>> rows[0]["source"], rows[0]["method"], 0.1 < rows[0]["bound_sun"] < 2.0
    ('gains 2 %', 'vector', True)
    """
    if not isinstance(scenes, Scene):
        raise ValueError(f"scenes must be a pilsencube.Scene, got {type(scenes).__name__}")
    unknown = [m for m in methods if m not in BUDGET_METHODS]
    if unknown:
        raise ValueError(f"methods must be among {BUDGET_METHODS}, got {unknown}")
    lit = ~scenes.eclipsed
    every = np.ones(scenes.shape, dtype=bool)
    rows = []
    for name, tolerances in dict(sources).items():
        if not isinstance(tolerances, Tolerances):
            raise ValueError(f"sources[{name!r}] must be a pilsencube.sensors.Tolerances, got "
                             f"{type(tolerances).__name__}")
        readings, _ = built_readings(scenes, tolerances, rng, electronics=electronics, cube_scenes=cube_scenes)
        bound = crlb(scenes, electronics=electronics, tolerances=tolerances)
        for method in methods:
            options = {"altitude_km": scenes.altitude_km}
            if method in ("ml", "ml_nominal"):
                options |= {"electronics": electronics, "albedo": None, "earth_temperature_K": None}
                if method == "ml":
                    options["tolerances"] = tolerances
            begin = time.perf_counter()
            est = estimate(readings, method="ml" if method == "ml_nominal" else method, **options)
            seconds = time.perf_counter() - begin
            rows.append({"source": name, "method": method,
                         "sun": _error_stats(angular_error_deg(est.sun_vector, scenes.sun), est.sun_sigma_deg, lit),
                         "earth": _error_stats(angular_error_deg(est.earth_vector, scenes.nadir),
                                               est.earth_sigma_deg, every),
                         "bound_sun": float(np.nanmedian(bound.sun_deg[lit])),
                         "bound_earth": float(np.nanmedian(bound.earth_deg)), "seconds": seconds})
            if keep_estimates:
                rows[-1]["estimate"] = est
    return rows


#: The values :func:`required_tolerance` scans for each field by default (the field's unit: 1, deg, V).
TOLERANCE_GRIDS = {"gain": np.geomspace(1e-4, 0.1, 13), "alignment_deg": np.geomspace(1e-3, 10.0, 13),
                   "tps_offset_V": np.geomspace(1e-7, 1e-3, 13), "tps_gain": np.geomspace(1e-4, 0.3, 13)}


def required_tolerance(scenes, electronics, field, targets_deg=(1.0, 0.1), values=None):
    """How small one hardware error must be for a median hybrid bound of ``targets_deg``, Sun and Earth.

    The median hybrid bound (:func:`crlb` with ``Tolerances.only(field=value)``) is computed over a
    scan of the error's rms, and each target is found where the median crosses it, interpolated
    linearly in log-log between the scan's points. Cheap (one bound per value); check the result with
    one Monte Carlo point (:func:`error_budget`): maximum likelihood told the tolerances comes a little
    under the bound.

    Parameters
    ----------
    scenes : pilsencube.Scene
        The scenes the median is taken over (the Sun's: the sunlit ones).
    electronics : pilsencube.electronics.Electronics
        The circuit.
    field : str
        A :class:`pilsencube.sensors.Tolerances` field, e.g. ``"gain"``, ``"alignment_deg"``,
        ``"tps_offset_V"``.
    targets_deg : sequence of float
        The median bounds asked for, deg.
    values : array_like, optional
        The rms values scanned, increasing, in the field's unit; default :data:`TOLERANCE_GRIDS`.

    Returns
    -------
    dict
        ``values`` (the scan); for ``"sun"`` and ``"earth"`` each a dict with ``median_deg`` (the median
        bound at each value, deg), ``floor_deg`` (the bound with no hardware error, deg) and
        ``required``: ``{target: rms}``, ``inf`` where even the largest value scanned meets the target
        (the error does not matter at that level), NaN where not even the smallest does.

    Raises
    ------
    ValueError
        If ``field`` is not a Tolerances field, or ``values`` not positive and increasing.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.evaluate import required_tolerance, uniform_scenes
    >>> from pilsencube.electronics import electronics_for
    >>> scenes = uniform_scenes(40, np.random.default_rng(0))
    >>> scan = required_tolerance(scenes, electronics_for(pc.simulate(scenes)), "alignment_deg",
    ...                           values=[0.01, 0.1, 1.0, 10.0])
    >>> sun = scan["sun"]["required"]
    >>> bool(0.1 < sun[1.0] < 10.0), bool(0.01 < sun[0.1] < 1.0)
    (True, True)
    """
    if field not in ERROR_SOURCES:
        raise ValueError(f"field must be one of {tuple(ERROR_SOURCES)}, got {field!r}")
    grid = np.asarray(TOLERANCE_GRIDS.get(field, np.geomspace(1e-6, 1.0, 13)) if values is None else values,
                      dtype=float)
    if grid.ndim != 1 or grid.size < 2 or np.any(grid <= 0) or np.any(np.diff(grid) <= 0):
        raise ValueError("values must be at least two positive, increasing rms values")
    lit = ~scenes.eclipsed
    bounds = [crlb(scenes, electronics=electronics, tolerances=t)
              for t in [None] + [Tolerances.only(**{field: v}) for v in grid]]
    out = {"values": grid}
    for body in ("sun", "earth"):
        medians = np.array([float(np.nanmedian(b.sun_deg[lit] if body == "sun" else b.earth_deg)) for b in bounds])
        floor, medians = medians[0], medians[1:]
        required = {}
        for target in targets_deg:
            above = np.flatnonzero(medians > target)
            if floor > target or (above.size and above[0] == 0):
                required[target] = np.nan
            elif not above.size:
                required[target] = np.inf
            else:
                k = above[0]
                x0, x1 = np.log(grid[k - 1]), np.log(grid[k])
                y0, y1 = np.log(medians[k - 1]), np.log(medians[k])
                required[target] = float(np.exp(x0 + (np.log(target) - y0) * (x1 - x0) / (y1 - y0)))
        out[body] = {"median_deg": medians, "floor_deg": float(floor), "required": required}
    return out


def fault_study(scenes, electronics, tolerances, channel, rng, kinds=None, threshold_sigma=10.0,
                without_search=True):
    """One faulty channel of a built cube, each fault kind in turn: is it found, and what is the estimate worth?

    One cube is drawn from ``tolerances`` and reads ``scenes`` behind ``electronics``, healthy and with
    ``channel`` given each fault of ``kinds`` (the same noise draws every time, so the fault is the only
    difference). Maximum likelihood told the tolerances estimates each batch with its fault search
    (``Estimate.faulty`` names the channels it left out) and, with ``without_search``, without it
    (``reject_faults=False``). A fault counts where it moves the channel's reading by more than
    ``threshold_sigma`` times the reading's rms (noise and hardware: the consider covariance's
    diagonal); elsewhere it is too small to matter or to be seen.

    Parameters
    ----------
    scenes : pilsencube.Scene
        The truth, batch shape (N,).
    electronics : pilsencube.electronics.Electronics
        The circuit.
    tolerances : pilsencube.sensors.Tolerances
        The cube is drawn from them and the estimator told them.
    channel : str or int
        The faulty channel, a name (``"bpw1"``) or stacked index.
    rng : numpy.random.Generator
        Draws the cube, then the seed of the noise and the faults.
    kinds : sequence of str, optional
        Fault kinds, default :data:`pilsencube.sensors.FAULT_KINDS`.
    threshold_sigma : float
        How far a fault must move the reading to count, in the reading's rms.
    without_search : bool
        Also estimate without the fault search.

    Returns
    -------
    dict
        ``channel`` (its index), ``cube`` (the SensorSet drawn), ``healthy`` (the Sun's and Earth's
        error statistics without a fault: dicts as :func:`error_budget`'s) and ``kinds``: for each kind
        a dict with ``moved`` (fraction of scenes where the fault counts), ``detected`` (of those, the
        fraction where ``Estimate.faulty`` names the channel), ``others_left_out`` (of those, the fraction
        where it leaves out another channel too), ``ambiguous`` (of those, the fraction where
        ``Estimate.fault_ambiguous`` says another channel explains the readings as well), ``sun`` and
        ``earth`` (error statistics over those scenes, the Sun's over the sunlit ones among them),
        ``unsearched_sun`` and ``unsearched_earth``
        (the same without the search; None unless ``without_search``) and ``bound_sun`` (the median hybrid
        bound of the remaining channels over those sunlit scenes, deg: :func:`crlb` ``without``).

    Raises
    ------
    ValueError
        If a kind is not a fault kind or the channel unknown
        (:meth:`pilsencube.sensors.SensorSet.with_faults`).

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.evaluate import fault_study, uniform_scenes
    >>> from pilsencube.electronics import electronics_for
    >>> from pilsencube.sensors import Tolerances
    >>> scenes = uniform_scenes(12, np.random.default_rng(0))
    >>> study = fault_study(scenes, electronics_for(pc.simulate(scenes)), Tolerances.only(gain=0.02),
    ...                     "bpw1", np.random.default_rng(1), kinds=["stuck_max"], without_search=False)
    >>> row = study["kinds"]["stuck_max"]
    >>> bool(row["moved"] > 0.9), bool(row["detected"] > 0.9)
    (True, True)
    """
    kinds = FAULT_KINDS if kinds is None else tuple(kinds)
    c = NOMINAL.channel_index(channel)
    cube = NOMINAL.perturbed(tolerances, rng)
    seed = int(rng.integers(2**32))
    lit = ~scenes.eclipsed
    every = np.ones(scenes.shape, dtype=bool)
    fit = {"electronics": electronics, "albedo": None, "earth_temperature_K": None,
           "altitude_km": scenes.altitude_km, "tolerances": tolerances}
    clean = simulate(scenes, noise=electronics, rng=np.random.default_rng(seed), sensors=cube)
    clean_values = likelihood.measured(likelihood.stacked(clean), electronics)[..., c]
    sigma = likelihood.measured_sigma(clean, electronics)
    derivatives = likelihood.hardware_derivatives(scenes, "physical", electronics, None, tolerances)
    spread = np.sqrt(sigma**2 + np.diagonal(hardware_covariance(derivatives, tolerances, NOMINAL),
                                            axis1=-2, axis2=-1))[..., c]
    # The healthy batch and every kind's in one call of each estimator (a scene's estimate does not depend
    # on the others in its batch; small batches paid the per-call overheads many times over).
    n = scenes.shape[0]
    reads = [clean] + [simulate(scenes, noise=electronics, rng=np.random.default_rng(seed),
                                sensors=cube.with_faults({c: kind})) for kind in kinds]
    together = Readings(**{f: np.concatenate([getattr(r, f) for r in reads]) for f in READING_FIELDS},
                        model=clean.model)
    altitude = np.broadcast_to(scenes.altitude_km, scenes.shape)
    searched = estimate(together, method="ml", **{**fit, "altitude_km": np.tile(altitude, len(reads))})
    if without_search:
        faulty_rows = Readings(**{f: getattr(together, f)[n:] for f in READING_FIELDS}, model=clean.model)
        plain = estimate(faulty_rows, method="ml", reject_faults=False,
                         **{**fit, "altitude_km": np.tile(altitude, len(kinds))})
        plain_errors = [np.split(angular_error_deg(getattr(plain, v), np.tile(t, (len(kinds), 1))), len(kinds))
                        for v, t in (("sun_vector", scenes.sun), ("earth_vector", scenes.nadir))]
    sun_err, earth_err = (np.split(angular_error_deg(getattr(searched, v), np.tile(t, (len(reads), 1))), len(reads))
                          for v, t in (("sun_vector", scenes.sun), ("earth_vector", scenes.nadir)))
    faulty, ambiguous = np.split(searched.faulty, len(reads)), np.split(searched.fault_ambiguous, len(reads))
    out = {"channel": c, "cube": cube, "kinds": {},
           "healthy": {"sun": _error_stats(sun_err[0], None, lit), "earth": _error_stats(earth_err[0], None, every)}}
    remaining = crlb(scenes, electronics=electronics, tolerances=tolerances, without=[c])
    for k, kind in enumerate(kinds, start=1):
        moved = np.abs(likelihood.measured(likelihood.stacked(reads[k]), electronics)[..., c] - clean_values)
        big = moved > threshold_sigma * spread
        found = faulty[k][..., c]
        others = np.sum(faulty[k], axis=-1) - found
        row = {"moved": float(np.mean(big)),
               "detected": float(np.mean(found[big])) if big.any() else np.nan,
               "others_left_out": float(np.mean(others[big] > 0)) if big.any() else np.nan,
               "ambiguous": float(np.mean(ambiguous[k][big])) if big.any() else np.nan,
               "sun": _error_stats(sun_err[k], None, big & lit), "earth": _error_stats(earth_err[k], None, big),
               "unsearched_sun": None, "unsearched_earth": None,
               "bound_sun": float(np.nanmedian(remaining.sun_deg[big & lit])) if (big & lit).any() else np.nan}
        if without_search:
            row["unsearched_sun"] = _error_stats(plain_errors[0][k - 1], None, big & lit)
            row["unsearched_earth"] = _error_stats(plain_errors[1][k - 1], None, big)
        out["kinds"][kind] = row
    return out


def built_readings(scenes, tolerances, rng, electronics=None, cube_scenes=5, faults=None, sensors=None,
                   model="physical"):
    """Readings of many built cubes: a new cube drawn from ``tolerances`` every ``cube_scenes`` scenes.

    A Monte Carlo over built cubes and scenes at once: scene ``i`` (in the batch's C order) is read by
    cube ``i // cube_scenes``, drawn with :meth:`pilsencube.sensors.SensorSet.perturbed` (and given ``faults``), through
    ``electronics`` with its noise. One :func:`pilsencube.simulate` call per cube, each on its block of
    scenes (a SensorSet holds one cube, not a batch of them).

    Parameters
    ----------
    scenes : pilsencube.Scene
        The truth, any batch shape (its albedo, Earth temperature and altitude as given).
    tolerances : pilsencube.sensors.Tolerances
        The rms of each hardware error the cubes are drawn with.
    rng : numpy.random.Generator
        Draws the cubes, then each block's noise and faults, in that order per cube.
    electronics : pilsencube.electronics.Electronics, optional
        The circuit that reads them; ``None``: ideal readings (only without ``faults``).
    cube_scenes : int
        Scenes per cube, >= 1 (the last cube may read fewer).
    faults : mapping of (str or int) to str, optional
        ``{channel: kind}`` given to every cube (:meth:`pilsencube.sensors.SensorSet.with_faults`); a
        ``"stuck_current"`` channel holds its reading of the cube's first scene.
    sensors : pilsencube.sensors.SensorSet, optional
        The design the cubes are built to (default :data:`pilsencube.sensors.NOMINAL`).
    model : {"physical"}
        The forward model.

    Returns
    -------
    readings : pilsencube.Readings
        Batch shape ``scenes.shape``.
    cubes : tuple of pilsencube.sensors.SensorSet
        The cubes drawn, ``ceil(N / cube_scenes)`` of them (N the number of scenes).

    Raises
    ------
    ValueError
        If ``cube_scenes`` is not a whole number >= 1, or as :meth:`pilsencube.sensors.SensorSet.perturbed` and
        :func:`pilsencube.simulate` raise.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube import evaluate
    >>> from pilsencube.evaluate import built_readings
    >>> from pilsencube.sensors import Tolerances
    >>> scenes = evaluate.uniform_scenes(12, np.random.default_rng(0))
    >>> readings, cubes = built_readings(scenes, Tolerances.only(gain=0.02), np.random.default_rng(1),
    ...                                  cube_scenes=5)
    >>> readings.bpw_A.shape, len(cubes), bool(cubes[0].is_nominal)
    ((12, 6), 3, False)
    """
    if isinstance(cube_scenes, bool) or not isinstance(cube_scenes, (int, np.integer)) or cube_scenes < 1:
        raise ValueError(f"cube_scenes must be a whole number >= 1, got {cube_scenes!r}")
    if not isinstance(scenes, Scene):
        raise ValueError(f"scenes must be a pilsencube.Scene, got {type(scenes).__name__}")
    design = as_sensor_set(sensors)
    shape = scenes.shape
    flat = scenes.reshape(-1)
    n = flat.shape[0]
    faces = design.n_faces
    values = {name: np.zeros((n, faces)) for name in READING_FIELDS}
    cubes = []
    for start in range(0, n, int(cube_scenes)):
        rows = slice(start, start + int(cube_scenes))
        cube = design.perturbed(tolerances, rng)
        cube = cube.with_faults(faults) if faults else cube
        cubes.append(cube)
        block = Scene(**{name: getattr(flat, name)[rows]
                         for name in ("sun", "nadir", "altitude_km", "albedo", "earth_temperature_K")})
        part = simulate(block, model=model, noise=electronics, rng=rng if electronics is not None or faults else None,
                        sensors=cube)
        for name in values:
            values[name][rows] = getattr(part, name)
    return Readings(**{name: v.reshape(shape + (faces,)) for name, v in values.items()}, model=model), tuple(cubes)
