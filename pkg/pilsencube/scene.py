"""Scenes, readings and the forward model ``simulate`` (Karel 2013, ch. 3 and 5.2).

A :class:`Scene` says where the Sun and the Earth are seen from the cube (body frame); ``simulate``
turns a batch of scenes into the 18 readings of each: EPD and BPW photocurrents (A) and the TPS's
apparent temperature (deg C) on faces 1..6.
"""
from dataclasses import dataclass, fields
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from . import detectors as det
from .constants import (DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K, MAX_ALTITUDE_KM, SPACE_TEMPERATURE_K,
                        ZERO_CELSIUS_K)
from .earth import (CAP_NODES, cap_integrals, cap_quadrature, in_eclipse, interpolate_albedo_kernel,
                    plate_sphere_view_factor, response_table, tabulate_cap_integrals)
from .earth_map import EarthMap, map_at_nodes, map_cap_integrals
from .geometry import FACE_NORMALS, as_float_array, as_unit_vectors
from .sensors import FAULT_KINDS, as_sensor_set
from .spectra import am0_spectrum

#: The forward models: the physical one (spectra, angular responses, the Earth's cap) and the thesis's tables.
MODELS = ("physical", "thesis")
READING_FIELDS = ("epd_A", "bpw_A", "tps_C")
FACE_SWEEP_SOURCES = ("sun", "albedo", "earth")
#: Rows of the angular-response table the cap quadrature looks up (nearest row): fine enough that the
#: readings move smoothly on the scale of the noise (the maximum-likelihood fit steps through them).
RESPONSE_TABLE_SIZE = 65536
#: Scenes per block inside ``simulate(model="physical")``: bounds memory, not a loop over samples.
BLOCK = 1024
#: The same for the tabulated albedo (:func:`albedo_A`), which needs ~20 times less memory per scene.
TABLE_BLOCK = 16384


@dataclass(frozen=True)
class Scene:
    """Where the Sun and the Earth are, seen from the cube, for a batch of any shape.

    All fields are broadcast to the batch shape ``scene.shape``.

    Parameters
    ----------
    sun : array_like, shape (..., 3)
        Direction to the Sun in the body frame (normalised here).
    nadir : array_like, shape (..., 3)
        Direction to the Earth's centre in the body frame (normalised here).
    altitude_km : array_like, shape (...), default 600
        Altitude above the mean Earth radius, km, in (0, 1e6].
    albedo : array_like, default 0.30
        Lambertian albedo of the Earth, in [0, 1] (physical model only; the thesis's column has 0.3 built in).
    earth_temperature_K : array_like, default 288
        Blackbody temperature of the Earth's emission, K, in [1, 2000] (physical model; the thesis's D.4
        uses 288 K).
    earth_fixed : array_like, shape (..., 3, 3), optional
        The scene's geography: rotation matrices taking body-frame vectors into the Earth-fixed frame
        (ITRS: z the Earth's north pole, x through longitude 0), ``v_itrs = earth_fixed @ v_body``.
        With ``nadir`` and ``altitude_km`` it fixes the sub-satellite point and where every ground
        point the cube sees lies, for an Earth map (:mod:`pilsencube.earth_map`;
        :func:`pilsencube.orbit.body_scenes` fills it). ``None`` (default): no geography, the
        uniform Earth of ``albedo`` and ``earth_temperature_K``; :func:`simulate` reads it only
        with an ``earth_map``.

    Raises
    ------
    ValueError
        If a direction is not a finite non-zero 3-vector, a scalar field not finite or out of its range,
        ``earth_fixed`` not finite rotation matrices (orthonormal to 1e-6, determinant +1), or the
        fields do not broadcast to one batch shape.

    References
    ----------
    Karel 2013, ch. 5 (the Sun's and the Earth's directions in the body frame).

    Examples
    --------
    >>> from pilsencube.scene import Scene
    >>> scene = Scene(sun=[[2.0, 0.0, 0.0]] * 4, nadir=[0.0, 0.0, -1.0])
    >>> scene.shape, scene.sun[0].tolist(), float(scene.altitude_km[0])
    ((4,), [1.0, 0.0, 0.0], 600.0)
    >>> bool(scene.eclipsed.any())
    False
    """

    sun: np.ndarray
    nadir: np.ndarray
    altitude_km: np.ndarray = DEFAULT_ALTITUDE_KM
    albedo: np.ndarray = EARTH_ALBEDO
    earth_temperature_K: np.ndarray = EARTH_TEMPERATURE_K
    earth_fixed: np.ndarray | None = None

    def __post_init__(self):
        sun = as_unit_vectors(self.sun, "sun")
        nadir = as_unit_vectors(self.nadir, "nadir")
        scalars = {f: as_float_array(getattr(self, f), f) for f in ("altitude_km", "albedo", "earth_temperature_K")}
        for name, value in scalars.items():
            if not np.all(np.isfinite(value)):
                raise ValueError(f"{name} must be finite")
        if np.any(scalars["altitude_km"] <= 0) or np.any(scalars["altitude_km"] > MAX_ALTITUDE_KM):
            raise ValueError(f"altitude_km must be within (0, {MAX_ALTITUDE_KM:g}] km")
        if np.any((scalars["albedo"] < 0) | (scalars["albedo"] > 1)):
            raise ValueError("albedo must be within [0, 1]")
        if np.any((scalars["earth_temperature_K"] < 1) | (scalars["earth_temperature_K"] > 2000)):
            raise ValueError("earth_temperature_K must be within 1-2000 K")
        earth_fixed = None if self.earth_fixed is None else _rotation_matrices(self.earth_fixed)
        try:
            shape = np.broadcast_shapes(sun.shape[:-1], nadir.shape[:-1], *(v.shape for v in scalars.values()),
                                        *(() if earth_fixed is None else (earth_fixed.shape[:-2],)))
        except ValueError:
            raise ValueError(
                f"sun {sun.shape}, nadir {nadir.shape}, the scalar fields and earth_fixed do not broadcast to one "
                "batch shape"
            ) from None
        if earth_fixed is not None:
            object.__setattr__(self, "earth_fixed", np.array(np.broadcast_to(earth_fixed, shape + (3, 3))))
        # Own, writable copies: broadcast views are read-only, which some consumers (scipy's Rotation) refuse.
        object.__setattr__(self, "sun", np.array(np.broadcast_to(sun, shape + (3,))))
        object.__setattr__(self, "nadir", np.array(np.broadcast_to(nadir, shape + (3,))))
        for name, value in scalars.items():
            object.__setattr__(self, name, np.array(np.broadcast_to(value, shape)))

    @classmethod
    def _trusted(cls, **values):
        """A Scene from arrays already checked, normalised and of one batch shape: no validation, no copies.

        For the package's own inner loops (blocks of a batch, an estimator's trial scenes), where the
        checks of ``__init__`` would cost as much as the arithmetic.
        """
        scene = object.__new__(cls)
        for name, value in values.items():
            object.__setattr__(scene, name, value)
        return scene

    @property
    def shape(self):
        """Batch shape."""
        return self.altitude_km.shape

    @property
    def eclipsed(self):
        """True where the Sun is behind the Earth's disk."""
        return in_eclipse(self.sun, self.nadir, self.altitude_km)

    def reshape(self, *shape):
        """The same scenes with another batch shape.

        Parameters
        ----------
        *shape : int
            The new batch shape (as ``numpy.reshape``; its size must be the batch's).

        Returns
        -------
        Scene
            The same scenes, batch shape ``shape``.

        Examples
        --------
        >>> from pilsencube.scene import Scene
        >>> Scene(sun=[[1.0, 0.0, 0.0]] * 6, nadir=[0.0, 0.0, -1.0]).reshape(2, 3).shape
        (2, 3)
        """
        return Scene(**{f.name: _reshaped(getattr(self, f.name), self.shape, shape) for f in fields(self)})


def _reshaped(value, old_shape, shape):
    """A field's array with batch shape ``shape`` instead of ``old_shape`` (None stays None)."""
    return None if value is None else value.reshape(tuple(shape) + value.shape[len(old_shape):])


def _rotation_matrices(value):
    """``earth_fixed`` as float (..., 3, 3) rotation matrices, or a ValueError naming it."""
    matrices = as_float_array(value, "earth_fixed")
    if matrices.shape[-2:] != (3, 3):
        raise ValueError(f"earth_fixed must have shape (..., 3, 3) (rotation matrices), got {matrices.shape}")
    if not np.all(np.isfinite(matrices)):
        raise ValueError("earth_fixed contains NaN or infinite values")
    product = np.swapaxes(matrices, -1, -2) @ matrices
    if matrices.size and (np.max(np.abs(product - np.eye(3))) > 1e-6 or np.any(np.linalg.det(matrices) < 0)):
        raise ValueError("earth_fixed must hold rotation matrices (orthonormal to 1e-6, determinant +1)")
    return matrices


#: The largest photocurrent a Readings takes, A: the BPW 21 makes ~1.2 mA in full sunlight, the EPD-365 ~6 uA.
MAX_READING_A = 1.0


@dataclass(frozen=True)
class Readings:
    """The 18 readings of a batch of scenes (telemetry, a table or :func:`simulate`).

    Parameters
    ----------
    epd_A, bpw_A : array_like, shape (..., 6)
        EPD-365 and BPW 21 photocurrents of faces 1..6, A. (..., F) for a sensor head of F faces
        (:class:`pilsencube.sensors.SensorSet`); the three fields share one shape.
    tps_C : array_like, shape (..., 6)
        TPS 230 apparent temperature of faces 1..6, deg C (>= -273.15).
    model : {"physical", "thesis"} or None
        The forward model that made the readings (set by :func:`simulate`; ``None`` for readings from
        elsewhere). :func:`pilsencube.estimate` uses the same model unless told otherwise.

    Raises
    ------
    ValueError
        Naming the field: not real numbers (strings, datetimes and masked values are refused), not
        finite, shapes that differ or do not end in 6, currents beyond :data:`MAX_READING_A` (no
        photodiode of the cube makes them: a wrong unit, or telemetry gone bad), temperatures below
        absolute zero; or a ``model`` not one of the two.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Readings
    >>> readings = Readings(np.zeros((3, 6)), np.full((3, 6), 1e-4), np.full((3, 6), 20.0))
    >>> readings.shape, readings.model
    ((3,), None)
    >>> Readings(np.zeros(6), np.full(6, 2.0), np.zeros(6))
    Traceback (most recent call last):
    ...
    ValueError: bpw_A must be within +-1 A (a photodiode in full sunlight makes about 1 mA at most), got 2
    """

    epd_A: np.ndarray
    bpw_A: np.ndarray
    tps_C: np.ndarray
    model: str | None = None

    def __post_init__(self):
        if self.model is not None and self.model not in MODELS:
            raise ValueError(f"model must be None or one of {MODELS}, got {self.model!r}")
        shape = None
        # The faces: 6 for PilsenCUBE; a sensor head of F faces gives (..., F) in all three fields.
        ends = [np.shape(getattr(self, f.name))[-1:] for f in fields(self)[:3]]
        faces = ends[0] if ends[0] and ends.count(ends[0]) >= 2 else (ends[1] if ends[1] else (6,))
        faces = faces if faces and faces[0] >= 1 else (6,)
        for f in fields(self)[:3]:
            value = as_float_array(getattr(self, f.name), f.name)
            if value.ndim == 0 or value.shape[-1:] != faces:
                raise ValueError(f"{f.name} must have shape (..., {faces[0]}) like the others (6 for PilsenCUBE, F for "
                                 f"a sensor head of F faces), got {value.shape}")
            if not np.all(np.isfinite(value)):
                raise ValueError(f"{f.name} contains NaN or infinite values")
            if shape is not None and value.shape != shape:
                raise ValueError(f"{f.name} has shape {value.shape}, expected {shape} like the others")
            shape = value.shape
            object.__setattr__(self, f.name, value)
        if np.any(self.tps_C < -ZERO_CELSIUS_K):
            raise ValueError(f"tps_C must be at or above absolute zero (-273.15 deg C), got {self.tps_C.min():g}")
        for name in ("epd_A", "bpw_A"):
            value = getattr(self, name)
            if value.size and np.max(np.abs(value)) > MAX_READING_A:
                raise ValueError(f"{name} must be within +-{MAX_READING_A:g} A (a photodiode in full sunlight "
                                 f"makes about 1 mA at most), got {value.flat[np.argmax(np.abs(value))]:g}")

    @property
    def shape(self):
        """Batch shape (without the face axis)."""
        return self.epd_A.shape[:-1]


def simulate(scene, model="physical", noise=None, rng=None, sun_direct=True, sensors=None, cube_temperature_K=None,
             earth_map=None):
    """The 18 detector readings of every scene of a batch.

    Parameters
    ----------
    scene : Scene
        Batch shape ``S``: where the Sun and the Earth are.
    model : {"physical", "thesis"}
        ``"thesis"``: Table C.1 (pchip between its 5 deg rows) for the photodiodes, the Sun's column by
        its angle of incidence and the albedo column by the face's angle from nadir, applied in full
        whenever the point below the cube is in daylight; past 90 deg the Sun gives 0 and the albedo
        column continues as Table C.1's 90 deg value times F(theta)/F(90 deg), F the plate-to-sphere
        view factor, reaching 0 at 90 deg + the Earth's angular radius (the only place, with the eclipse
        test, where the thesis model uses ``altitude_km``; it ignores ``albedo`` and
        ``earth_temperature_K``, which its tables have built in). The TPS follows script D.4
        plus D.3's weighting for the Sun (:func:`pilsencube.detectors.thesis_tps_temperature_C`).
        ``"physical"``: the AM0 spectrum through each detector's spectral and angular response;
        albedo integrated over the sunlit part of the visible cap (Lambertian;
        :func:`pilsencube.earth.cap_integrals`'s default rule: 0.5 % per lit face (median), more where a
        face sees a sliver of the limb; its ``rule="split"`` is exact to 0.01 %);
        the TPS's filtered radiant power from the Earth (blackbody), space, the Sun and the albedo, minus its own
        emission at 25 deg C, through the calibrated output curve back to an apparent temperature.
    noise : Electronics, optional
        ``None`` (default): ideal readings. An :class:`pilsencube.electronics.Electronics` (e.g.
        ``THESIS_ELECTRONICS``): readings as its ADC delivers them, converted back to A and deg C
        (gain, noise, the photodiode's clamp, saturation, 12-bit quantisation, averaging).
    rng : numpy.random.Generator
        Required with ``noise``: the noise draws.
    sun_direct : bool
        ``False`` leaves the Sun's direct light out (every detector): what the Earth alone gives, e.g.
        to predict and remove albedo (:func:`albedo_A` gives the photodiodes' share alone).
    sensors : pilsencube.sensors.SensorSet, optional
        The hardware that reads the scenes (default: PilsenCUBE as designed, exactly the readings
        without it): each channel's own normal, angular response, scale factor, offset and temperature
        coefficient (:mod:`pilsencube.sensors`; physical model only; over an ``earth_map`` too), and its faults.
        Faults act on the readings as delivered, after ``noise``: ``"off"`` reads zero signal (through ``noise``: the
        circuit's dark reading); ``"stuck_max"`` full scale (with ``noise`` the ADC's top code; without,
        the Sun at normal incidence on that detector); ``"stuck_current"`` the reading of the
        batch's first scene (the batch read as a time series, C order); ``"stuck_random"`` one value
        drawn uniformly over the channel's range (with ``noise`` the ADC's codes, without it zero signal to
        full scale), held; ``"random"`` a new such value in every scene (drawn in signal units: A, or V
        for a thermopile; :func:`fault_levels`). The random kinds need ``rng``.
    cube_temperature_K : array_like, optional
        The cube's temperature per scene (broadcast to ``scene.shape``), K: scales each channel by
        ``1 + tempco_per_K (T - 298.15 K)`` (:class:`pilsencube.sensors.SensorSet`). Default: 298.15 K.
    earth_map : pilsencube.earth_map.EarthMap, optional
        An Earth that is not uniform (physical model, any ``sensors``): the albedo and the
        outgoing longwave radiation of each ground point the cube sees, looked up in the map at every
        node of the cap quadrature from the scene's geography (``scene.earth_fixed``, which
        :func:`pilsencube.orbit.body_scenes` fills); the scene's ``albedo`` and
        ``earth_temperature_K`` are then not used (:func:`pilsencube.earth_map.map_cap_integrals`).
        ``None`` (default): the scene's uniform Earth, exactly as without the argument.

    Returns
    -------
    Readings
        Arrays of shape ``scene.shape + (6,)`` (``(F,)`` for a sensor head of F faces): A, A, deg C.

    Raises
    ------
    ValueError
        If ``scene`` is not a Scene, ``model`` not one of :data:`MODELS`, ``noise`` not an Electronics,
        random faults come without ``rng``, or a non-nominal ``sensors`` with ``model="thesis"``; an
        ``earth_map`` that is not an EarthMap, with ``model="thesis"`` or with a scene that has no
        geography.

    References
    ----------
    Karel 2013, eqs. (3.1)-(3.3), Table C.1 and scripts D.2-D.4 (the thesis model); ASTM E-490 (AM0).

    Examples
    --------
    >>> from pilsencube.scene import Scene, simulate
    >>> scene = Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0])  # the Sun face-on on face 1
    >>> thesis = simulate(scene, model="thesis")
    >>> f"BPW 1: {thesis.bpw_A[0] * 1e3:.3f} mA, EPD 1: {thesis.epd_A[0] * 1e6:.2f} uA"  # Table C.1, 0 deg
    'BPW 1: 1.170 mA, EPD 1: 6.18 uA'
    >>> physical = simulate(scene)
    >>> physical.bpw_A.shape, f"BPW 1: {physical.bpw_A[0] * 1e3:.3f} mA"
    ((6,), 'BPW 1: 1.153 mA')
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a pilsencube.Scene, got {type(scene).__name__}")
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if noise is not None and not hasattr(noise, "read"):
        raise ValueError(f"noise must be None or an Electronics, got {type(noise).__name__}")
    sensors = as_sensor_set(sensors)
    hardware = sensors.healthy()
    if earth_map is not None:
        _check_earth_map(earth_map, scene, model)
    if hardware.is_nominal:
        if model == "thesis":
            ideal = _simulate_thesis(scene, sun_direct)
        else:
            (ideal,) = _blocked(scene, lambda block: (_simulate_physical(block, sun_direct, earth_map),))
    else:
        _check_sensor_model(model)
        signals = _sensor_signals(scene, hardware, sun_direct, cube_temperature_K=cube_temperature_K,
                                  earth_map=earth_map)
        f = hardware.n_faces
        ideal = Readings(epd_A=signals[..., :f], bpw_A=signals[..., f:2 * f],
                         tps_C=det.tps_apparent_temperature_C(signals[..., 2 * f:]), model="physical")
    if sensors.has_faults and any(k in ("stuck_random", "random") for k in sensors.faults) \
            and not isinstance(rng, np.random.Generator):
        raise ValueError("faults 'stuck_random' and 'random' need rng (a numpy.random.Generator)")
    if noise is None:
        return _faulted(ideal, sensors, noise, rng)
    if int(np.prod(scene.shape)) <= BLOCK:
        return _faulted(noise.read(ideal, rng), sensors, noise, rng)
    # Blocks of scenes bound the readout's memory (its 16 conversions per reading); the draws follow in order.
    faces = ideal.epd_A.shape[-1]
    flat = {name: getattr(ideal, name).reshape(-1, faces) for name in READING_FIELDS}
    parts = [noise.read(Readings(**{k: v[start:start + BLOCK] for k, v in flat.items()}, model=model), rng)
             for start in range(0, flat["epd_A"].shape[0], BLOCK)]
    read = Readings(**{name: np.concatenate([getattr(p, name) for p in parts]).reshape(scene.shape + (faces,))
                       for name in READING_FIELDS}, model=model)
    return _faulted(read, sensors, noise, rng)


def _check_earth_map(earth_map, scene, model):
    if not isinstance(earth_map, EarthMap):
        raise ValueError(f"earth_map must be None or a pilsencube.earth_map.EarthMap, got {type(earth_map).__name__}")
    if model != "physical":
        raise ValueError("earth_map needs model='physical' (the thesis's tables have a uniform Earth built in)")
    if scene.earth_fixed is None:
        raise ValueError("earth_map needs the scene's geography (Scene.earth_fixed; orbit.body_scenes fills it)")


def _check_sensor_model(model):
    if model != "physical":
        raise ValueError("a sensor set other than PilsenCUBE as designed needs model='physical' (the thesis's "
                         "tables are of the designed cube)")


def fault_levels(sensors, electronics=None):
    """Each channel's reading of zero signal, of the bottom and of the top of its range: what faults read.

    With ``electronics``: its noise-free readback of no signal (a dark photodiode converts its offset;
    a thermopile's 0 V may lie outside the range its stage was sized for, and reads as the nearer end)
    and of the ADC's lowest and highest codes (each read back at its centre, as
    :meth:`~pilsencube.electronics.Electronics.mean_readback` reads a clipped channel); without: zero,
    zero, and the Sun at normal incidence on the detector (the thermopile: its output for that Sun).

    Parameters
    ----------
    sensors : pilsencube.sensors.SensorSet
        The hardware (its number of faces F).
    electronics : pilsencube.electronics.Electronics or None, optional
        The circuit; None: ideal readings.

    Returns
    -------
    zero, low, high : ndarray, shape (3F,) each
        In signal units: A for the photodiodes, V for the thermopiles.

    Examples
    --------
    >>> from pilsencube.sensors import NOMINAL
    >>> from pilsencube.scene import fault_levels
    >>> zero, low, high = fault_levels(NOMINAL)
    >>> high.shape, f"BPW full scale {high[6] * 1e3:.3f} mA"
    ((18,), 'BPW full scale 1.144 mA')
    """
    f = sensors.n_faces
    if electronics is not None:
        zero = electronics.mean_readback(np.zeros(f), np.zeros(f), np.zeros(f))
        ends = []
        half = electronics.adc.lsb_V / 2  # the end codes read back at their centres, as a reading does
        for adc_V in (half, electronics.adc.reference_V - half):
            levels = []
            for key in ("epd", "bpw", "tps"):
                channel = electronics.channel(key)
                v_in = (adc_V - channel.preamp.offset_V) / channel.preamp.gain
                levels.append(np.full(f, np.clip(v_in, *det.tps_output_range_V()) if key == "tps"
                                      else v_in / channel.load_ohm))
            ends.append(np.concatenate(levels))
        return np.concatenate(zero), ends[0], ends[1]
    face_on = _simulate_physical(Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], albedo=0.0,
                                       earth_temperature_K=1.0))
    full = [np.full(f, float(face_on.epd_A[0])), np.full(f, float(face_on.bpw_A[0])),
            np.full(f, float(det.tps_output_for_temperature_V(face_on.tps_C[0])))]
    return np.zeros(3 * f), np.zeros(3 * f), np.concatenate(full)


def _faulted(readings, sensors, electronics, rng):
    """The readings with ``sensors``' faults applied (see :func:`simulate`)."""
    if not sensors.has_faults:
        return readings
    values = np.concatenate([getattr(readings, f) for f in READING_FIELDS], axis=-1)
    f = sensors.n_faces
    values[..., 2 * f:] = det.tps_output_for_temperature_V(values[..., 2 * f:])
    zero, low, full = fault_levels(sensors, electronics)
    flat = values.reshape(-1, 3 * f)
    for c, kind in enumerate(sensors.faults):
        if not kind or flat.shape[0] == 0:
            continue
        if kind == "off":
            flat[:, c] = zero[c]
        elif kind == "stuck_max":
            flat[:, c] = full[c]
        elif kind == "stuck_current":
            flat[:, c] = flat[0, c]
        elif kind == "stuck_random":
            flat[:, c] = rng.uniform(low[c], full[c])
        elif kind == "random":
            flat[:, c] = rng.uniform(low[c], full[c], size=flat.shape[0])
        else:  # pragma: no cover - SensorSet checks the kinds
            raise ValueError(f"unknown fault {kind!r}; the kinds are {FAULT_KINDS}")
    values = flat.reshape(values.shape)
    return Readings(epd_A=values[..., :f], bpw_A=values[..., f:2 * f],
                    tps_C=det.tps_apparent_temperature_C(values[..., 2 * f:]), model=readings.model)


def tps_without_sun_C(tps_C, sun, model="physical"):
    """The thermopiles' readings with the Sun's direct light taken out: what the Earth alone gives, deg C.

    In both forward models the Sun's share of a thermopile depends on its angle to the face alone,
    whatever the Earth adds: in the physical model a radiance, ``E_band g(cos) / Omega_w`` added to the
    face's weighted radiance (taken out here of the radiance the reading stands for); in the thesis's,
    D.3's term added to the temperature (:func:`pilsencube.detectors.thesis_tps_sun_K`). So it comes out
    exactly, with no model of the Earth: an estimator needs only its Sun direction.

    Parameters
    ----------
    tps_C : array_like, shape (..., 6)
        Thermopile readings (apparent temperatures), deg C.
    sun : array_like, shape (..., 3)
        Unit vectors to the Sun in the body frame; a row of NaN: no Sun (readings returned as they are).
    model : {"physical", "thesis"}
        The forward model the readings come from.

    Returns
    -------
    ndarray, shape broadcast of ``tps_C`` and ``sun``'s batch + (6,)
        The thermopiles' readings without the Sun, deg C.

    Raises
    ------
    ValueError
        If ``model`` is not one of :data:`MODELS`, or the shapes are not (..., 6) and (..., 3).

    References
    ----------
    Karel 2013, script D.3 (the Sun's term of the thesis model).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Scene, simulate, tps_without_sun_C
    >>> scene = Scene(sun=[0.6, 0.0, 0.8], nadir=[0.0, 0.0, -1.0])
    >>> readings = simulate(scene)
    >>> np.round(readings.tps_C[[0, 5]], 1).tolist()  # face 1 in the Sun, face 6 on the Earth
    [-64.4, 14.2]
    >>> np.round(tps_without_sun_C(readings.tps_C, scene.sun)[[0, 5]], 1).tolist()
    [-65.4, 14.2]
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    tps = as_float_array(tps_C, "tps_C")
    sun = np.asarray(sun, dtype=float)
    if tps.shape[-1:] != (6,) or sun.shape[-1:] != (3,):
        raise ValueError(f"tps_C must have shape (..., 6) and sun (..., 3), got {tps.shape} and {sun.shape}")
    cos_sun = np.nan_to_num(sun @ FACE_NORMALS.T, nan=-1.0)  # no Sun: behind every face
    if model == "thesis":
        return tps - det.thesis_tps_sun_K(np.degrees(np.arccos(np.clip(cos_sun, -1.0, 1.0))))
    out = np.array(np.broadcast_to(tps, np.broadcast_shapes(tps.shape, cos_sun.shape)))
    lit = np.broadcast_to(cos_sun > 0.0, out.shape)  # the faces the Sun reaches; the others keep their readings
    sun_V = det.tps_calibration()["volts_per_radiance"] * _sun_tps_radiance(np.broadcast_to(cos_sun, out.shape)[lit])
    out[lit] = det.tps_apparent_temperature_C(det.tps_output_for_temperature_V(out[lit]) - sun_V)
    return out


def _sun_tps_radiance(cos_sun):
    """The Sun's share of a thermopile's weighted band radiance, W m^-2 sr^-1 (0 behind the face)."""
    return _solar_band_responses()["tps"] * det.TPS230.angular_response(cos_sun) / det.tps_weighted_solid_angle_sr()


def albedo_A(scene, model="physical", tabulated=False):
    """The photodiodes' currents from the Earth alone, its albedo: what an estimator subtracts, A.

    The photodiodes of ``simulate(scene, model, sun_direct=False)``, without the thermopiles' work.

    Parameters
    ----------
    scene : Scene
        Batch shape ``S``.
    model : {"physical", "thesis"}
        The forward model.
    tabulated : bool
        Physical model: the albedo kernel interpolated in a table of the cap integrals at the batch's
        altitude (:func:`pilsencube.earth.interpolate_albedo_kernel`; built once per altitude and kept)
        instead of the quadrature: within 1e-3 of the brightest face of the default rule's values, for a sixth
        of its cost. The batch must have one altitude.

    Returns
    -------
    epd_A, bpw_A : ndarray, shape ``scene.shape + (6,)``
        The EPD's and the BPW's albedo currents, A.

    Raises
    ------
    ValueError
        If ``scene`` is not a Scene, ``model`` not one of :data:`MODELS`, or ``tabulated=True`` with more
        than one altitude in the batch.

    References
    ----------
    Karel 2013, eq. (3.2) and Table C.1's albedo columns (the thesis model).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import Scene, albedo_A
    >>> epd, bpw = albedo_A(Scene(sun=[0.6, 0.0, 0.8], nadir=[0.0, 0.0, -1.0]))
    >>> np.round(bpw * 1e3, 4).tolist()  # mA; face 6 faces the Earth, face 5 away from it
    [0.0629, 0.0579, 0.0529, 0.0579, 0.0, 0.2107]
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a pilsencube.Scene, got {type(scene).__name__}")
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if model == "thesis":
        r = _simulate_thesis(scene, False)
        return r.epd_A, r.bpw_A
    if not tabulated:
        return _blocked(scene, lambda block: _physical_outputs(block, sun_direct=False)[:2])
    altitude_km = scene.altitude_km.flat[0] if scene.altitude_km.size else DEFAULT_ALTITUDE_KM
    if np.any(scene.altitude_km != altitude_km):
        raise ValueError("tabulated=True needs one altitude for the whole batch")
    cap_table, sun_band = _photodiode_cap_table(float(altitude_km)), _solar_band_responses()

    def currents(block):
        kernel = interpolate_albedo_kernel(cap_table, block.sun, block.nadir)
        scale = np.asarray(block.albedo)[..., None] / np.pi
        return tuple(d.area_m2 * sun_band[key] * scale * kernel[i] for i, (key, d) in enumerate(
            (("epd", det.EPD365), ("bpw", det.BPW21))))

    return _blocked(scene, currents, block=TABLE_BLOCK)


def detector_signals(scene, model="physical", earths=None, sensors=None, cube_temperature_K=None):
    """What the 18 detectors put out, before any electronics: photocurrents (A) and thermopile output (V).

    ``simulate``'s ideal readings with the thermopile left as its output voltage
    (:func:`pilsencube.detectors.tps_output_V`) instead of an apparent temperature: for an electronics
    model that starts from the signal (:meth:`pilsencube.electronics.Electronics.mean_readback`), with
    no temperature curve inverted and read back. The thesis model's TPS temperatures (script D.4, D.3's
    Sun) go through :func:`pilsencube.detectors.tps_output_for_temperature_V`, clipped to its 1-2000 K.

    Parameters
    ----------
    scene : Scene
        Batch shape ``S``.
    model : {"physical", "thesis"}
        The forward model.
    earths : (albedo, earth_temperature_K), optional
        Arrays of shape (V,) + scene.shape: the same geometry seen with V other Earths, from one cap
        quadrature (the thesis model ignores them): albedo (1) and temperature (K). The result gets that
        leading axis.
    sensors : pilsencube.sensors.SensorSet, optional
        The hardware (default PilsenCUBE as designed); its faults are left out (they act on readings,
        :func:`simulate`). Physical model only unless nominal.
    cube_temperature_K : array_like, optional
        The cube's temperature per scene, K (see :func:`simulate`).

    Returns
    -------
    ndarray, shape ``scene.shape + (18,)`` (``(V,) + scene.shape + (18,)`` with ``earths``)
        EPD 1-6 (A), BPW 1-6 (A), TPS 1-6 (V); 3F channels for a sensor head of F faces.

    Raises
    ------
    ValueError
        If ``scene`` is not a Scene, ``model`` not one of :data:`MODELS`, or a non-nominal ``sensors`` with
        ``model="thesis"``.

    Examples
    --------
    >>> from pilsencube.scene import Scene, detector_signals
    >>> signals = detector_signals(Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, 0.0, -1.0]))
    >>> signals.shape, f"TPS 1: {signals[12] * 1e3:.3f} mV"
    ((18,), 'TPS 1: -1.298 mV')
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a pilsencube.Scene, got {type(scene).__name__}")
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if earths is not None:
        earths = [np.broadcast_to(np.asarray(a, dtype=float), (len(a),) + scene.shape) for a in earths]
    hardware = as_sensor_set(sensors).healthy()
    if not hardware.is_nominal:
        _check_sensor_model(model)
        return _sensor_signals(scene, hardware, True, earths, cube_temperature_K)
    if model == "thesis":
        r = _simulate_thesis(scene)
        out = np.concatenate([r.epd_A, r.bpw_A, det.tps_output_for_temperature_V(r.tps_C)], axis=-1)
        return out if earths is None else np.broadcast_to(out, (len(earths[0]),) + out.shape)

    def stacked(block, *variants):
        earth = dict(zip(("albedo", "earth_temperature_K"), variants))
        epd, bpw, radiance = _physical_outputs(block, **earth)
        return (np.concatenate(np.broadcast_arrays(epd, bpw, det.tps_output_V(radiance)), axis=-1),)

    return _blocked(scene, stacked, () if earths is None else earths)[0]


def face_sweep(angle_deg, source="sun", model="physical", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
               earth_temperature_K=EARTH_TEMPERATURE_K):
    """The readings as one source moves away from face 1's normal: Table C.1's geometry, one call.

    The source's direction turns in the XZ plane from face 1's normal (+X, 0 deg) towards face 5
    (+Z, 90 deg) and beyond (180 deg: -X).

    Parameters
    ----------
    angle_deg : array_like
        Angle between face 1's normal and the source, deg, in [0, 180].
    source : {"sun", "albedo", "earth"}
        ``"sun"``: the Sun at ``angle_deg``, the Earth behind face 1 (nadir -X): face 1 sees the Sun alone
        (Table C.1's Sun columns). ``"albedo"``: nadir at ``angle_deg``, the Sun at the zenith of the point
        below the cube and its direct light left out (``sun_direct=False``): the fully lit Earth of Table
        C.1's albedo columns. ``"earth"``: nadir at ``angle_deg`` and the Sun straight behind the Earth
        (eclipse, night below): the Earth's infrared alone, the thermopile's curve of script D.4.
    model, altitude_km, albedo, earth_temperature_K
        As for :func:`simulate` and :class:`Scene` (scalars, or arrays that broadcast to ``angle_deg``).

    Returns
    -------
    Readings
        Shape ``angle_deg.shape + (6,)``; face 1 is index 0 of the last axis. A, A, deg C.

    Raises
    ------
    ValueError
        If ``source`` is not one of the three, ``angle_deg`` not finite within [0, 180], or a scene field
        does not broadcast to ``angle_deg``.

    References
    ----------
    Karel 2013, Table C.1 (currents against the angle of incidence) and script D.4 (the Earth's
    apparent temperature against the angle).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.scene import face_sweep
    >>> np.round(face_sweep([0.0, 30.0, 60.0]).bpw_A[:, 0] * 1e3, 3).tolist()  # mA, the Sun
    [1.144, 0.956, 0.482]
    >>> float(np.round(face_sweep(0.0, source="albedo", model="thesis").bpw_A[0] * 1e3, 3))  # Table C.1
    0.266
    >>> float(np.round(face_sweep(0.0, source="earth", model="thesis").tps_C[0], 2))  # script D.4's curve
    13.78
    """
    if source not in FACE_SWEEP_SOURCES:
        raise ValueError(f"source must be one of {FACE_SWEEP_SOURCES}, got {source!r}")
    angle = as_float_array(angle_deg, "angle_deg")
    if not np.all(np.isfinite(angle)) or np.any((angle < 0) | (angle > 180)):
        raise ValueError("angle_deg must be finite and within [0, 180]")
    for name, value in (("altitude_km", altitude_km), ("albedo", albedo), ("earth_temperature_K", earth_temperature_K)):
        try:
            np.broadcast_shapes(angle.shape, np.shape(value))
        except ValueError:
            raise ValueError(
                f"{name} of shape {np.shape(value)} does not broadcast to angle_deg's {angle.shape}") from None
    theta = np.radians(angle)
    toward = np.stack([np.cos(theta), np.zeros_like(theta), np.sin(theta)], axis=-1)
    toward[np.abs(toward) < 1e-12] = 0.0  # cos(90 deg) exactly 0, not 6e-17
    sun, nadir = {"sun": (toward, [-1.0, 0.0, 0.0]), "albedo": (-toward, toward), "earth": (toward, toward)}[source]
    scene = Scene(sun=sun, nadir=nadir, altitude_km=altitude_km, albedo=albedo, earth_temperature_K=earth_temperature_K)
    return simulate(scene, model=model, sun_direct=source != "albedo")


def _slice(flat, start, size):
    values = {f.name: getattr(flat, f.name) for f in fields(flat)}
    return Scene._trusted(**{name: None if v is None else v[start:start + size] for name, v in values.items()})


def _blocked(scene, compute, extras=(), block=None):
    """``compute`` (a Scene -> tuple of Readings or arrays) applied block by block: bounded memory, same result.

    ``extras``: arrays of shape (V,) + scene.shape, sliced with the scenes and passed on as
    ``compute(block, *extra_blocks)``; the results' leading axes come before the batch's. ``block``:
    scenes per block (default :data:`BLOCK`).
    """
    block = block or BLOCK
    if int(np.prod(scene.shape)) <= block:
        return compute(scene, *extras)
    size = int(np.prod(scene.shape))
    flat = Scene._trusted(**{f.name: _reshaped(getattr(scene, f.name), scene.shape, (size,)) for f in fields(scene)})
    extras = [np.reshape(e, (len(e), size)) for e in extras]
    parts = [compute(_slice(flat, start, block), *(e[:, start:start + block] for e in extras))
             for start in range(0, size, block)]
    return tuple(_joined([p[k] for p in parts], scene.shape) for k in range(len(parts[0])))


def _joined(pieces, shape):
    """Blocks of Readings, or of arrays shaped (..., block, 18), put back into batch ``shape``."""
    if isinstance(pieces[0], Readings):
        return Readings(**{name: _joined([getattr(p, name) for p in pieces], shape) for name in READING_FIELDS},
                        model=pieces[0].model)
    out = np.concatenate(pieces, axis=-2)
    return out.reshape(out.shape[:-2] + shape + out.shape[-1:])


def _sensor_signals(scene, sensors, sun_direct=True, earths=None, cube_temperature_K=None, earth_map=None):
    """What each channel of ``sensors`` puts out, (..., 3F): A, A, V (``(V,) + ...`` with ``earths``; over
    ``earth_map`` instead of the uniform Earth, if given)."""
    extras = list(earths) if earths is not None else []
    if cube_temperature_K is not None:
        extras.append(np.broadcast_to(as_float_array(cube_temperature_K, "cube_temperature_K"), (1,) + scene.shape))

    def compute(block, *variants):
        earth = dict(zip(("albedo", "earth_temperature_K"), variants[:2])) if earths is not None else {}
        temperature = variants[-1][0] if cube_temperature_K is not None else None
        epd, bpw, radiance = _sensor_outputs(block, sensors, sun_direct, **earth, earth_map=earth_map)
        signals = np.concatenate(np.broadcast_arrays(epd, bpw, det.tps_output_V(radiance)), axis=-1)
        return (sensors.apply(signals, temperature),)

    return _blocked(scene, compute, extras)[0]


def _sensor_outputs(scene, sensors, sun_direct=True, albedo=None, earth_temperature_K=None, earth_map=None):
    """:func:`_physical_outputs` for any sensor head: every channel on its own normal with its own response.

    The cap quadrature of :func:`pilsencube.earth.cap_integrals`, each node looked up in the channel's own
    column of :meth:`pilsencube.sensors.SensorSet.response_table` (nearest row); ``earth_map``: each node
    with the map's albedo and OLR at its ground point (:func:`pilsencube.earth_map.map_at_nodes`).
    """
    albedo = scene.albedo if albedo is None else albedo
    earth_temperature_K = scene.earth_temperature_K if earth_temperature_K is None else earth_temperature_K
    f, n = sensors.n_faces, sensors.n_channels
    sun_band = _solar_band_responses()
    cap = cap_quadrature(scene.sun, scene.nadir, scene.altitude_km, *CAP_NODES)
    table = sensors.response_table(RESPONSE_TABLE_SIZE)
    size = table.shape[0] - 1
    scaled = cap.local.astype(np.float32) @ ((cap.basis @ sensors.normals.T) * size).astype(np.float32)  # (..., M, C)
    np.maximum(scaled, 0.0, out=scaled)
    scaled += 0.5
    response = table[scaled.astype(np.int32), np.arange(n)]
    lit = cap.weights_sr * np.clip(cap.cos_solar_zenith, 0.0, None)
    if earth_map is None:
        weights = np.stack([lit, cap.weights_sr], axis=-2).astype(np.float32)
    else:  # (..., [albedo-weighted lit ground, the OLR's band radiance, Earth view], M)
        node_albedo, node_radiance = map_at_nodes(scene, earth_map, cap)
        weights = np.stack([lit * node_albedo, cap.weights_sr * node_radiance, cap.weights_sr],
                           axis=-2).astype(np.float32)
    kernels = (weights @ response).astype(float)  # (..., 2 or 3, C), sr (W m^-2 for the OLR's row)
    albedo_over_pi = np.asarray(albedo)[..., None] / np.pi if earth_map is None else 1.0 / np.pi
    lit_ground, view = kernels[..., 0, :], kernels[..., -1, :]
    epd = det.EPD365.area_m2 * sun_band["epd"] * albedo_over_pi * lit_ground[..., :f]
    bpw = det.BPW21.area_m2 * sun_band["bpw"] * albedo_over_pi * lit_ground[..., f:2 * f]
    omega = det.tps_weighted_solid_angle_sr()
    earth_view = view[..., 2 * f:]
    emitted = (det.tps_band_radiance(earth_temperature_K)[..., None] * earth_view if earth_map is None
               else kernels[..., 1, 2 * f:])
    radiance = (sun_band["tps"] * albedo_over_pi * lit_ground[..., 2 * f:] + emitted
                + det.tps_band_radiance(SPACE_TEMPERATURE_K) * (omega - earth_view)) / omega
    if not sun_direct:
        return epd, bpw, radiance
    sunlit = ~scene.eclipsed[..., None]
    g = sensors.angular_response(scene.sun @ sensors.normals.T) * sunlit
    epd = epd + det.EPD365.area_m2 * sun_band["epd"] * g[..., :f]
    bpw = bpw + det.BPW21.area_m2 * sun_band["bpw"] * g[..., f:2 * f]
    return epd, bpw, radiance + sun_band["tps"] * g[..., 2 * f:] / omega


def _simulate_thesis(scene, sun_direct=True):
    cos_sun = scene.sun @ FACE_NORMALS.T
    cos_nadir = scene.nadir @ FACE_NORMALS.T
    sun_deg = np.degrees(np.arccos(np.clip(cos_sun, -1, 1)))
    nadir_deg = np.degrees(np.arccos(np.clip(cos_nadir, -1, 1)))
    lit = ~scene.eclipsed[..., None] & sun_direct
    daylight_below = (np.sum(scene.sun * -scene.nadir, axis=-1) > 0)[..., None]
    alt = scene.altitude_km[..., None]
    continuation = plate_sphere_view_factor(nadir_deg, alt) / plate_sphere_view_factor(90.0, alt)
    currents = {}
    for name in ("EPD", "BPW"):
        albedo = det.thesis_current_A(name, "albedo", nadir_deg)
        albedo = np.where(nadir_deg > 90.0, det.thesis_current_A(name, "albedo", 90.0) * continuation, albedo)
        currents[name] = lit * det.thesis_current_A(name, "sun", sun_deg) + daylight_below * albedo
    tps = det.thesis_tps_temperature_C(nadir_deg, np.where(lit, sun_deg, np.nan))
    return Readings(epd_A=currents["EPD"], bpw_A=currents["BPW"], tps_C=tps, model="thesis")


@lru_cache(maxsize=1)
def _solar_band_responses():
    """integral response * E_AM0: A/m^2 for the photodiodes, W/m^2 (filtered) for the TPS."""
    lam, irradiance = am0_spectrum()
    return MappingProxyType({key: float(d.band_response(lam, irradiance)) for key, d in det.DETECTORS.items()})


@lru_cache(maxsize=1)
def _response_table():
    responses = [det.EPD365.angular_response, det.BPW21.angular_response, det.TPS230.angular_response]
    return response_table(responses, size=RESPONSE_TABLE_SIZE)


@lru_cache(maxsize=8)
def _photodiode_cap_table(altitude_km):
    """The cap integrals of the two photodiodes' responses, tabulated at one altitude (for :func:`albedo_A`)."""
    return tabulate_cap_integrals(altitude_km, _response_table()[:, :2], earth_view=False)


def _simulate_physical(scene, sun_direct=True, earth_map=None):
    epd, bpw, radiance = _physical_outputs(scene, sun_direct, earth_map=earth_map)
    return Readings(epd_A=epd, bpw_A=bpw, tps_C=det.tps_apparent_temperature_C(det.tps_output_V(radiance)),
                    model="physical")


def _physical_outputs(scene, sun_direct=True, albedo=None, earth_temperature_K=None, earth_map=None):
    """EPD (A), BPW (A) and TPS weighted band radiance (W m^-2 sr^-1), the Sun's direct light with ``sun_direct``.

    ``albedo``, ``earth_temperature_K``: instead of the scene's, arrays of shape (V,) + scene.shape
    (the outputs then get that leading axis): other Earths seen in the same geometry, no new quadrature.
    ``earth_map``: an EarthMap instead of the uniform Earth (its albedo and OLR at every node).
    """
    albedo = scene.albedo if albedo is None else albedo
    earth_temperature_K = scene.earth_temperature_K if earth_temperature_K is None else earth_temperature_K
    sun_band = _solar_band_responses()
    omega = det.tps_weighted_solid_angle_sr()
    if earth_map is None:
        # (detector, [albedo, Earth view], ..., 6): Lambertian albedo radiance a E cos(sz) / pi per node.
        kernels = cap_integrals(scene.sun, scene.nadir, scene.altitude_km, _response_table())
        albedo_over_pi = np.asarray(albedo)[..., None] / np.pi
        earth = {key: d.area_m2 * sun_band[key] * albedo_over_pi * kernels[i, 0]
                 for i, (key, d) in enumerate((("epd", det.EPD365), ("bpw", det.BPW21)))}
        earth_view = kernels[2, 1]
        earth_radiance = (sun_band["tps"] * albedo_over_pi * kernels[2, 0]
                          + det.tps_band_radiance(earth_temperature_K)[..., None] * earth_view
                          + det.tps_band_radiance(SPACE_TEMPERATURE_K) * (omega - earth_view)) / omega
    else:
        # (detector, [albedo-weighted lit ground, the OLR's band radiance, Earth view], ..., 6)
        kernels = map_cap_integrals(scene, earth_map, _response_table())
        earth = {key: d.area_m2 * sun_band[key] / np.pi * kernels[i, 0]
                 for i, (key, d) in enumerate((("epd", det.EPD365), ("bpw", det.BPW21)))}
        earth_view = kernels[2, 2]
        earth_radiance = (sun_band["tps"] / np.pi * kernels[2, 0] + kernels[2, 1]
                          + det.tps_band_radiance(SPACE_TEMPERATURE_K) * (omega - earth_view)) / omega
    if not sun_direct:
        return earth["epd"], earth["bpw"], earth_radiance
    sunlit, cos_sun = ~scene.eclipsed[..., None], scene.sun @ FACE_NORMALS.T
    currents = [earth[key] + d.area_m2 * sun_band[key] * sunlit * d.angular_response(cos_sun)
                for key, d in (("epd", det.EPD365), ("bpw", det.BPW21))]
    return (*currents, earth_radiance + sunlit * _sun_tps_radiance(cos_sun))
