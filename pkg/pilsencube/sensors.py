"""The sensor head as data: every channel's normal, scale factor, offset and response, and its faults.

A :class:`SensorSet` describes the detectors a forward model reads (:func:`pilsencube.simulate`), an
estimator assumes (:func:`pilsencube.estimate`) and a bound is computed for
(:func:`pilsencube.evaluate.crlb`). Its channels are stacked as the readings are: the EPD-365 of faces
1..F, the BPW 21 of faces 1..F, the TPS 230 of faces 1..F (18 for PilsenCUBE; channel ``c`` is kind
``c // F`` on face ``c % F``). The default ``SensorSet()`` is PilsenCUBE as designed: six faces along
+X, +Y, -X, -Y, +Z, -Z, every detector on its face's normal, scale 1, no offset, the datasheet's
angular response, no faults; with it every function gives exactly what it gives without a sensor set.

Each channel's output (the photocurrent in A, the thermopile's voltage in V) is

    s_c (1 + alpha_c (T_cube - T_ref)) x_c(n_c, kappa_c) + b_c

with ``x_c`` the detector's signal on the unit normal ``n_c`` whose angular response is the
datasheet's g(mu) times mu^kappa_c (mu the cosine of incidence: ``kappa`` > 0 narrows the response, < 0
widens it; for a pure cosine detector g(mu) mu^kappa is Basilisk's cosine-exponent form, cos^(1+kappa)),
``s_c`` the scale factor (the thermopile's gain for a TPS), ``b_c`` the dark offset (A for the
photodiodes, V for the thermopiles: their additive output offset), ``alpha_c`` the temperature
coefficient of responsivity (1/K) and ``T_cube`` the cube's temperature (a per-scene input of
``simulate``; ``T_ref`` = 298.15 K).

:class:`Tolerances` gives the rms of each error over built cubes (one for every channel, or one per
channel, face or thermopile), and :meth:`SensorSet.perturbed` draws one built cube. Faults
(:data:`FAULT_KINDS`) are per channel, as Basilisk's coarse Sun sensor has them.

Sources:

Basilisk astrodynamics framework, ``coarseSunSensor`` module (AVS Lab, University of Colorado): the
Kelly-factor / cosine-exponent angular response and the fault kinds CSSFAULT_OFF, CSSFAULT_STUCK_CURRENT,
CSSFAULT_STUCK_MAX, CSSFAULT_STUCK_RAND, CSSFAULT_RAND.
Springmann, J. C. and Cutler, J. W., "On-orbit calibration of photodiodes for attitude determination",
Journal of Guidance, Control, and Dynamics 37 (6), 2014: RAX-2's photodiode scale factors and
alignments calibrated in flight (0.5 deg 1-sigma after calibration).
"""
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache

import numpy as np

from . import detectors as det
from .geometry import FACE_NORMALS, as_float_array, as_unit_vectors

#: The detector kinds of a face, in the order their channels are stacked.
CHANNEL_KINDS = ("epd", "bpw", "tps")
#: Fault kinds (Basilisk's coarse Sun sensor): ``"off"`` reads as no signal; ``"stuck_current"`` holds the
#: reading of the batch's first scene (the batch read as a time series, in C order); ``"stuck_max"`` reads
#: full scale; ``"stuck_random"`` reads one value drawn uniformly over the channel's range and holds it;
#: ``"random"`` a new such value in every scene (:func:`pilsencube.scene.fault_levels`). ``""``: healthy.
FAULT_KINDS = ("off", "stuck_current", "stuck_max", "stuck_random", "random")
#: The temperature the scale factors and the temperature coefficients refer to, K (the TPS's calibration).
REFERENCE_TEMPERATURE_K = 298.15


def _tangent_basis(n):
    """Two unit vectors perpendicular to each unit vector ``n`` (..., 3) and to each other, (..., 2, 3)."""
    n = np.asarray(n, dtype=float)
    axis = np.eye(3)[np.argmin(np.abs(n), axis=-1)]
    e1 = np.cross(n, axis)
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    return np.stack([e1, np.cross(n, e1)], axis=-2)


def tilted(normals, tilt_rad):
    """Unit normals moved by small angles in their own tangent planes.

    The tangent plane's basis (e1, e2) of each normal is ``normal x e_k`` for the axis ``e_k`` along its
    smallest component, then ``normal x e1``: a tilt (t1, t2) turns the normal by sqrt(t1^2 + t2^2) (to
    first order) towards t1 e1 + t2 e2.

    Parameters
    ----------
    normals : array_like, shape (..., 3)
        Unit normals (body frame).
    tilt_rad : array_like, shape (..., 2)
        The tilt along e1 and e2, rad.

    Returns
    -------
    ndarray, shape (..., 3)
        The moved normals, unit length.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.sensors import tilted
    >>> normal = tilted([1.0, 0.0, 0.0], [0.01, 0.0])
    >>> f"{np.degrees(np.arccos(normal[0])):.3f} deg"
    '0.573 deg'
    """
    normals = np.asarray(normals, dtype=float)
    basis = _tangent_basis(normals)
    moved = normals + np.einsum("...k,...kj->...j", np.asarray(tilt_rad, dtype=float), basis)
    return moved / np.linalg.norm(moved, axis=-1, keepdims=True)


#: Each :class:`Tolerances` field's channels when it is given per channel: ``"photo"`` the 2F photodiode channels
#: (EPD 1..F, BPW 1..F), ``"tps"`` the F thermopiles, ``"face"`` the F faces, ``"channel"`` all 3F channels.
TOLERANCE_CHANNELS = {"gain": "photo", "alignment_deg": "face", "tps_offset_V": "tps", "tps_gain": "tps",
                      "dark_A": "photo", "exponent": "channel", "tempco_per_K": "channel",
                      "channel_alignment_deg": "channel"}


@dataclass(frozen=True, eq=False)
class Tolerances:
    """How far a built cube's sensors may be from the design: the rms of each error over built cubes.

    Used to draw built cubes (:meth:`SensorSet.perturbed`), by the maximum-likelihood estimator to carry
    the hardware's uncertainty into the readings' covariance (``estimate(..., tolerances=...)``), by the
    hybrid Cramér-Rao bound (``crlb(..., tolerances=...)``) and as the prior of the in-flight calibration
    (:func:`pilsencube.calibration.calibrate`). Every error is Gaussian, zero mean, independent between
    channels (the alignment: between faces). Set a field to 0 for an error that is not there.

    Every field is one rms for all its channels (a number) or one per channel (a 1-D array, read-only
    copy), as :data:`TOLERANCE_CHANNELS` says: ``gain`` and ``dark_A`` one per photodiode channel (2F,
    EPD 1..F then BPW 1..F), ``tps_gain`` and ``tps_offset_V`` one per thermopile (F), ``alignment_deg``
    one per face (F), ``exponent``, ``tempco_per_K`` and ``channel_alignment_deg`` one per channel (3F,
    stacked as the readings). The array's length is checked against the sensor head it is used with
    (:meth:`for_channels`). A calibration's own uncertainties are such per-channel tolerances
    (:attr:`pilsencube.calibration.Calibration.tolerances`).

    Parameters
    ----------
    gain : float or array_like (2F,), default 0.02
        Rms relative scale-factor error of each photodiode channel (EPD and BPW of every face drawn
        independently). Judgement: photodiodes of one type and lot differ by several per cent in
        responsivity (the datasheets give a typical value only; the BPW 21's photocurrent is specified
        as typical 5.5, minimum 4.5 uA at 1000 lx), a ground calibration of each channel against a lamp
        leaves ~1-2 %; RAX-2's flight calibration moved its scale factors by several per cent
        (Springmann & Cutler 2014).
    alignment_deg : float or array_like (F,), default 0.5
        Rms tilt of each face's normal along each of the two axes of its tangent plane, deg (the rms tilt
        angle is sqrt(2) times this); a face's three detectors tilt together, faces independently.
        Judgement (mounting practice): a detector soldered on a side panel's board sits within a few
        tenths of a degree of the panel, the panel within a few tenths of the structure.
    tps_offset_V : float or array_like (F,), default 12.6e-6
        Rms additive output offset of each thermopile, V. The default is 0.5 K for an object at 25 deg C
        (the calibrated curve's 25.3 uV/K there, :func:`pilsencube.detectors.tps_output_for_temperature_V`):
        the TPS 230's thermistor reference and the amplifier's input offset after trimming (judgement).
    tps_gain : float or array_like (F,), default 0.03
        Rms relative gain error of each thermopile: the spread of the TPS 230's responsivity
        (datasheet: typical 42 V/W with no tolerance printed; 3 % is a judgement).
    dark_A : float or array_like (2F,), default 0.0
        Rms dark offset of each photodiode channel, A. A photodiode held at zero bias by the proposed
        transimpedance stage has no dark current; the amplifier's offset is removed with the dark
        reading of eclipse. Zero by default; set it for another circuit.
    exponent : float or array_like (3F,), default 0.0
        Rms of each channel's angular-response exponent deviation ``kappa`` (response g(mu) mu^kappa).
        Zero by default: the datasheet curves are the model; a detector behind a window or a
        baffle deviates (Basilisk's CSS model carries the same freedom as its cosine exponent / Kelly
        factor).
    tempco_per_K : float or array_like (3F,), default 0.0
        Rms of each channel's temperature coefficient of responsivity, 1/K (nominal 0). Silicon
        photodiodes change by roughly +-0.1 %/K in the visible; it matters only when ``simulate`` is told a
        cube temperature other than the reference.
    channel_alignment_deg : float or array_like (3F,), default 0.0
        Rms tilt of each channel's own normal along each tangent axis, deg, independent between channels
        (on top of its face's ``alignment_deg``). Zero by default (a face's detectors tilt together); a
        calibration, which finds every channel's normal on its own, leaves such errors.

    Raises
    ------
    ValueError
        If a field is not a number or a 1-D array of numbers, or a value is not finite or negative.

    References
    ----------
    Springmann, J. C. and Cutler, J. W. (2014), "On-orbit calibration of photodiodes for attitude
    determination", J. Guid. Control Dyn. 37 (6): the photodiodes' scale factors and alignments in flight.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.sensors import Tolerances
    >>> tolerances = Tolerances()
    >>> f"gain {tolerances.gain:.0%}, alignment {tolerances.alignment_deg} deg"
    'gain 2%, alignment 0.5 deg'
    >>> worse_bpw = Tolerances(gain=np.r_[np.full(6, 0.01), np.full(6, 0.03)])  # per photodiode channel
    >>> worse_bpw.gain.shape
    (12,)
    """

    gain: float = 0.02
    alignment_deg: float = 0.5
    tps_offset_V: float = 12.6e-6
    tps_gain: float = 0.03
    dark_A: float = 0.0
    exponent: float = 0.0
    tempco_per_K: float = 0.0
    channel_alignment_deg: float = 0.0

    def __post_init__(self):
        for name in TOLERANCE_CHANNELS:
            value = getattr(self, name)
            try:
                array = None if value is None or isinstance(value, (str, bytes)) else np.asarray(value)
            except (TypeError, ValueError):
                array = None
            if array is None or array.dtype.kind not in "iuf" or array.ndim > 1 or array.size == 0:
                raise ValueError(f"Tolerances.{name} must be a number or a 1-D array of numbers, got {value!r}")
            array = np.array(array, dtype=float)
            if not (np.all(np.isfinite(array)) and np.all(array >= 0)):
                raise ValueError(f"Tolerances.{name} must be finite and >= 0, got {value!r}")
            if array.ndim == 0:
                object.__setattr__(self, name, float(array))
            else:
                array.setflags(write=False)
                object.__setattr__(self, name, array)

    def __eq__(self, other):
        if not isinstance(other, Tolerances):
            return NotImplemented
        return all(np.shape(getattr(self, n)) == np.shape(getattr(other, n))
                   and np.array_equal(getattr(self, n), getattr(other, n)) for n in TOLERANCE_CHANNELS)

    def __hash__(self):
        return hash(tuple((np.shape(getattr(self, n)), np.asarray(getattr(self, n)).tobytes())
                          for n in TOLERANCE_CHANNELS))

    def for_channels(self, sensors):
        """The rms of each error, channel by channel, for the sensor head ``sensors``.

        Parameters
        ----------
        sensors : SensorSet
            The head (its number of faces F sets the lengths a per-channel field must have).

        Returns
        -------
        dict of ndarray
            ``"scale"`` (3F,): relative (``gain`` on the photodiodes, ``tps_gain`` on the thermopiles);
            ``"offset"`` (3F,): A on the photodiodes (``dark_A``), V on the thermopiles
            (``tps_offset_V``); ``"exponent"`` (3F,); ``"tempco_per_K"`` (3F,), 1/K; ``"face_tilt_rad"``
            (F,), rad per tangent axis, shared by a face's channels; ``"channel_tilt_rad"`` (3F,), rad per
            tangent axis, each channel's own.

        Raises
        ------
        ValueError
            If a field given per channel has the wrong length for ``sensors`` (the message names it).

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import NOMINAL, Tolerances
        >>> rms = Tolerances.only(gain=0.02, tps_gain=np.arange(6) / 100).for_channels(NOMINAL)
        >>> rms["scale"][[0, 6, 12, 17]].tolist()  # EPD 1, BPW 1, TPS 1, TPS 6
        [0.02, 0.02, 0.0, 0.05]
        >>> Tolerances.only(alignment_deg=np.ones(4)).for_channels(NOMINAL)
        Traceback (most recent call last):
        ...
        ValueError: Tolerances.alignment_deg has 4 values; a head of 6 faces takes a number or 6 (one per face)
        """
        f = sensors.n_faces
        sizes = {"photo": (2 * f, "one per photodiode channel"), "tps": (f, "one per thermopile"),
                 "face": (f, "one per face"), "channel": (3 * f, "one per channel")}
        rms = {}
        for name, kind in TOLERANCE_CHANNELS.items():
            value = getattr(self, name)
            size, what = sizes[kind]
            if np.ndim(value) and np.size(value) != size:
                raise ValueError(f"Tolerances.{name} has {np.size(value)} values; a head of {f} faces takes a "
                                 f"number or {size} ({what})")
            rms[name] = np.broadcast_to(np.asarray(value, dtype=float), (size,))
        photo = np.arange(3 * f) < 2 * f
        return {"scale": np.where(photo, np.resize(rms["gain"], 3 * f), np.tile(rms["tps_gain"], 3)),
                "offset": np.where(photo, np.resize(rms["dark_A"], 3 * f), np.tile(rms["tps_offset_V"], 3)),
                "exponent": np.array(rms["exponent"]), "tempco_per_K": np.array(rms["tempco_per_K"]),
                "face_tilt_rad": np.radians(rms["alignment_deg"]),
                "channel_tilt_rad": np.radians(rms["channel_alignment_deg"])}

    @classmethod
    def none(cls):
        """No error at all: every field 0 (a start for ``dataclasses.replace``, or ``Tolerances.only``).

        Returns
        -------
        Tolerances
            Every rms 0.

        Examples
        --------
        >>> from pilsencube.sensors import Tolerances
        >>> Tolerances.none().gain, Tolerances.none().alignment_deg
        (0.0, 0.0)
        """
        return cls(gain=0.0, alignment_deg=0.0, tps_offset_V=0.0, tps_gain=0.0)

    @classmethod
    def only(cls, **values):
        """The errors named, every other field 0: ``Tolerances.only(gain=0.02, alignment_deg=1.0)``.

        Parameters
        ----------
        **values : float
            Fields of :class:`Tolerances` and their rms, in each field's unit (1, deg, V, A, 1/K).

        Returns
        -------
        Tolerances
            Those errors, every other field 0.

        Examples
        --------
        >>> from pilsencube.sensors import Tolerances
        >>> tolerances = Tolerances.only(alignment_deg=1.0)
        >>> tolerances.alignment_deg, tolerances.gain
        (1.0, 0.0)
        """
        return replace(cls.none(), **values)


def _channel_array(value, n, name, default):
    if value is None:
        out = np.full(n, float(default))
    else:
        out = np.array(np.broadcast_to(as_float_array(value, name), (n,)), dtype=float)
        if not np.all(np.isfinite(out)):
            raise ValueError(f"{name} must be finite")
    out.setflags(write=False)
    return out


@lru_cache(maxsize=8)
def _kind_responses(size):
    """The cosines k / size (k = 0..size) and each detector kind's datasheet response on them, (3, size + 1).

    Shared by every :class:`SensorSet`: the many moved sets of the consider covariance's derivatives
    and of a calibration's steps build their tables from these, not from the datasheet curves again."""
    mu = np.linspace(0.0, 1.0, size + 1)
    kinds = np.stack([det.DETECTORS[k].angular_response(mu) for k in CHANNEL_KINDS])
    mu.setflags(write=False)
    kinds.setflags(write=False)
    return mu, kinds


@dataclass(frozen=True, eq=False)
class SensorSet:
    """The detectors of a sensor head: per channel its normal, scale, offset, response and fault.

    Parameters
    ----------
    mounting : array_like, shape (F, 3), default PilsenCUBE's six faces
        The faces' design normals (normalised here): where each face's EPD, BPW and TPS are meant to look.
    normals : array_like, shape (3F, 3), optional
        Each channel's actual unit normal (a misaligned detector); default: its face's design normal.
    scale : array_like, shape (3F,), default 1
        Scale factor of each channel (a photodiode's responsivity relative to the datasheet's; the
        thermopile's gain), dimensionless.
    offset : array_like, shape (3F,), default 0
        Additive output offset: A for the photodiode channels (dark offset), V for the thermopiles.
    exponent : array_like, shape (3F,), default 0
        Angular-response deviation kappa: the response is the datasheet's g(mu) times mu^kappa.
    tempco_per_K : array_like, shape (3F,), default 0
        Temperature coefficient of responsivity, 1/K, about :data:`REFERENCE_TEMPERATURE_K`.
    faults : sequence of str, length 3F, default all ``""``
        Each channel's fault, one of :data:`FAULT_KINDS` or ``""`` (healthy); see :meth:`with_faults`.

    Raises
    ------
    ValueError
        If ``mounting`` is not (F, 3) with F >= 1, ``normals`` not (3F, 3), a per-channel value not finite
        or a fault not one of :data:`FAULT_KINDS` or ``""``.

    Notes
    -----
    Arrays are read-only copies. A SensorSet is compared by identity (``eq=False``); use
    :attr:`is_nominal` to ask whether it is PilsenCUBE as designed.

    References
    ----------
    Basilisk astrodynamics framework, ``coarseSunSensor`` module (AVS Lab, University of Colorado): the
    cosine-exponent angular response and the fault kinds.

    Examples
    --------
    >>> from pilsencube.sensors import SensorSet
    >>> sensors = SensorSet()
    >>> sensors.n_faces, sensors.n_channels, sensors.is_nominal
    (6, 18, True)
    >>> sensors.channel_names[:3]
    ('epd1', 'epd2', 'epd3')
    """

    mounting: np.ndarray = field(default_factory=lambda: FACE_NORMALS)
    normals: np.ndarray | None = None
    scale: np.ndarray | None = None
    offset: np.ndarray | None = None
    exponent: np.ndarray | None = None
    tempco_per_K: np.ndarray | None = None
    faults: tuple = ()

    def __post_init__(self):
        mounting = as_unit_vectors(self.mounting, "mounting")
        if mounting.ndim != 2 or mounting.shape[0] < 1:
            raise ValueError(f"mounting must have shape (F, 3) with F >= 1 faces, got {mounting.shape}")
        mounting = np.array(mounting)
        mounting.setflags(write=False)
        object.__setattr__(self, "mounting", mounting)
        n = 3 * mounting.shape[0]
        if self.normals is None:
            normals = np.tile(mounting, (3, 1))
        else:
            normals = np.array(as_unit_vectors(self.normals, "normals"))
            if normals.shape != (n, 3):
                raise ValueError(f"normals must have shape ({n}, 3) for {n // 3} faces, got {normals.shape}")
        normals.setflags(write=False)
        object.__setattr__(self, "normals", normals)
        for name, default in (("scale", 1.0), ("offset", 0.0), ("exponent", 0.0), ("tempco_per_K", 0.0)):
            object.__setattr__(self, name, _channel_array(getattr(self, name), n, name, default))
        faults = tuple(self.faults) if self.faults else ("",) * n
        if len(faults) != n or any(f not in ("",) + FAULT_KINDS for f in faults):
            raise ValueError(f"faults must be {n} entries, each '' or one of {FAULT_KINDS}, got {self.faults!r}")
        object.__setattr__(self, "faults", faults)

    @classmethod
    def from_normals(cls, normals, **channels):
        """A sensor head of one's own: a face (EPD, BPW and TPS) along each of ``normals``.

        Parameters
        ----------
        normals : array_like, shape (F, 3)
            The faces' design normals (body frame; normalised here).
        **channels : array_like, shape (3F,)
            The per-channel fields of the class (``scale``, ``offset``, ...), optional.

        Returns
        -------
        SensorSet
            F faces, 3F channels.

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> head = SensorSet.from_normals([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        >>> head.n_faces, head.n_channels, head.is_pilsencube_geometry
        (3, 9, False)
        """
        return cls(mounting=normals, **channels)

    @property
    def n_faces(self):
        return self.mounting.shape[0]

    @property
    def n_channels(self):
        return 3 * self.n_faces

    @property
    def channel_names(self):
        """``("epd1", ..., "epdF", "bpw1", ..., "tpsF")``: the channels in stacked order (faces from 1)."""
        return tuple(f"{kind}{face + 1}" for kind in CHANNEL_KINDS for face in range(self.n_faces))

    def channel_index(self, channel):
        """The stacked index of a channel given by name (``"bpw3"``) or index.

        Parameters
        ----------
        channel : str or int
            A name of :attr:`channel_names` (faces from 1) or a stacked index in 0..3F-1.

        Returns
        -------
        int
            The stacked index (kind ``index // F`` on face ``index % F``).

        Raises
        ------
        ValueError
            If the name is not a channel's, or the index not a whole number in range.

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> SensorSet().channel_index("tps3"), SensorSet().channel_index(7)
        (14, 7)
        """
        if isinstance(channel, str):
            if channel not in self.channel_names:
                raise ValueError(f"no channel {channel!r}: the channels are {self.channel_names}")
            return self.channel_names.index(channel)
        index = int(channel)
        if index != channel or not 0 <= index < self.n_channels:
            raise ValueError(f"channel index must be a whole number in 0..{self.n_channels - 1}, got {channel!r}")
        return index

    @property
    def face_of_channel(self):
        """The face (0-based) of each channel, (3F,)."""
        return np.tile(np.arange(self.n_faces), 3)

    @property
    def is_pilsencube_geometry(self):
        """True when the faces are PilsenCUBE's six, along +X, +Y, -X, -Y, +Z, -Z (the detectors may tilt)."""
        return self.mounting.shape == (6, 3) and bool(np.allclose(self.mounting, FACE_NORMALS, atol=1e-9))

    @cached_property
    def is_nominal(self):
        """True for PilsenCUBE as designed: the default ``SensorSet()`` (every channel as the datasheet has it)."""
        return (self.is_pilsencube_geometry and bool(np.array_equal(self.mounting, FACE_NORMALS))
                and bool(np.array_equal(self.normals, np.tile(FACE_NORMALS, (3, 1))))
                and not np.any(self.scale != 1.0) and not np.any(self.offset) and not np.any(self.exponent)
                and not np.any(self.tempco_per_K) and not any(self.faults))

    @property
    def has_faults(self):
        return any(self.faults)

    def require_pilsencube(self, what):
        """Raise a ValueError unless the faces are PilsenCUBE's six along +-X, +-Y, +-Z.

        Parameters
        ----------
        what : str
            What needs them (an estimator's name), for the message.

        Returns
        -------
        None

        Raises
        ------
        ValueError
            If the faces are not PilsenCUBE's six (:attr:`is_pilsencube_geometry`).

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> SensorSet().require_pilsencube("TRIAD") is None
        True
        >>> SensorSet.from_normals([[1.0, 0.0, 0.0]]).require_pilsencube("TRIAD")
        Traceback (most recent call last):
        ...
        ValueError: TRIAD needs PilsenCUBE's six faces along +X, +Y, -X, -Y, +Z, -Z; ...
        """
        if not self.is_pilsencube_geometry:
            raise ValueError(f"{what} needs PilsenCUBE's six faces along +X, +Y, -X, -Y, +Z, -Z; this sensor set "
                             f"has {self.n_faces} faces along {np.round(self.mounting, 3).tolist()}")

    def replace(self, **changes):
        """A copy with some fields changed (``dataclasses.replace``).

        Parameters
        ----------
        **changes
            Fields of :class:`SensorSet` and their new values (units as the class's Parameters).

        Returns
        -------
        SensorSet
            The copy, checked as a new one is.

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import SensorSet
        >>> brighter = SensorSet().replace(scale=np.full(18, 1.1))
        >>> float(brighter.scale[0]), brighter.is_nominal
        (1.1, False)
        """
        return replace(self, **changes)

    def with_faults(self, faults):
        """A copy with faults: ``{channel: kind}``, channel a name (``"bpw3"``) or stacked index.

        Kinds are :data:`FAULT_KINDS`; ``""`` heals a channel. Faults act in :func:`pilsencube.simulate` on the
        readings as delivered (after the electronics and their noise, like Basilisk's CSS faults on its
        output): see :data:`FAULT_KINDS`.

        Parameters
        ----------
        faults : mapping of (str or int) to str
            ``{channel: kind}``: a channel name or stacked index, and a fault kind or ``""``.

        Returns
        -------
        SensorSet
            The copy with those channels' faults set, the others kept.

        Raises
        ------
        ValueError
            If a kind is not one of :data:`FAULT_KINDS` or ``""`` (or a channel unknown:
            :meth:`channel_index`).

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> broken = SensorSet().with_faults({"bpw3": "off"})
        >>> broken.faults[8], broken.has_faults
        ('off', True)
        """
        new = list(self.faults)
        for channel, kind in dict(faults).items():
            if kind not in ("",) + FAULT_KINDS:
                raise ValueError(f"fault kind must be one of {FAULT_KINDS} or '', got {kind!r}")
            new[self.channel_index(channel)] = kind
        return replace(self, faults=tuple(new))

    def healthy(self):
        """The same hardware without its faults.

        Returns
        -------
        SensorSet
            A copy with every channel healthy (``""``).

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> SensorSet().with_faults({0: "stuck_max"}).healthy().has_faults
        False
        """
        return replace(self, faults=())

    def perturbed(self, tolerances, rng):
        """A cube as built: this design with errors drawn from ``tolerances``.

        Each face's detectors tilt together (one tilt per face, both tangent axes with rms
        ``alignment_deg``, faces independent); every photodiode channel gets its own relative scale error
        (``gain``) and dark offset (``dark_A``), every thermopile its gain (``tps_gain``) and output offset
        (``tps_offset_V``); every channel its response exponent (``exponent``) and temperature coefficient
        (``tempco_per_K``), and its own normal's tilt (``channel_alignment_deg``, drawn last, only when it
        is not 0: a cube drawn without it is the one drawn before that field existed). A field given per
        channel or per face (:meth:`Tolerances.for_channels`) gives each its own rms. Errors add to the
        present values; faults are kept.

        Parameters
        ----------
        tolerances : Tolerances
            The rms of each error.
        rng : numpy.random.Generator
            The random numbers (seeded for a reproducible cube).

        Returns
        -------
        SensorSet
            One built cube.

        Raises
        ------
        ValueError
            If ``tolerances`` is not a :class:`Tolerances`, a per-channel field's length not this head's
            (:meth:`Tolerances.for_channels`) or ``rng`` not a ``numpy.random.Generator``.

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import SensorSet, Tolerances
        >>> built = SensorSet().perturbed(Tolerances(), np.random.default_rng(0))
        >>> np.round(built.scale[:3], 4).tolist(), built.is_nominal
        ([0.9535, 0.9956, 0.9751], False)
        """
        if not isinstance(tolerances, Tolerances):
            raise ValueError(f"tolerances must be a pilsencube.sensors.Tolerances, got {type(tolerances).__name__}")
        if not isinstance(rng, np.random.Generator):
            raise ValueError("rng must be a numpy.random.Generator (numpy.random.default_rng(seed))")
        f, n = self.n_faces, self.n_channels
        rms = tolerances.for_channels(self)
        tilt = rms["face_tilt_rad"][:, None] * rng.standard_normal((f, 2))
        normals = tilted(self.normals, tilt[self.face_of_channel])
        scale = self.scale * (1.0 + rms["scale"] * rng.standard_normal(n))
        offset = self.offset + rms["offset"] * rng.standard_normal(n)
        exponent = self.exponent + rms["exponent"] * rng.standard_normal(n)
        tempco = self.tempco_per_K + rms["tempco_per_K"] * rng.standard_normal(n)
        if np.any(rms["channel_tilt_rad"]):
            normals = tilted(normals, rms["channel_tilt_rad"][:, None] * rng.standard_normal((n, 2)))
        return replace(self, normals=normals, scale=scale, offset=offset, exponent=exponent, tempco_per_K=tempco)

    def moved(self, normal_tilt_rad=None, scale=None, offset=None, exponent=None):
        """A copy with every channel changed by the given amounts (an estimator's or a calibration's step).

        Parameters
        ----------
        normal_tilt_rad : array_like, shape (3F, 2), optional
            Each channel's normal moved in its own tangent plane (:func:`tilted`), rad.
        scale : array_like, shape (3F,), optional
            Relative change: the new scale is scale * (1 + value).
        offset : array_like, shape (3F,), optional
            Added to the offsets: A for the photodiodes, V for the thermopiles.
        exponent : array_like, shape (3F,), optional
            Added to the response exponents.

        Returns
        -------
        SensorSet
            The changed copy (faults kept).

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import SensorSet
        >>> float(SensorSet().moved(scale=np.full(18, 0.01)).scale[0])
        1.01
        """
        changes = {}
        if normal_tilt_rad is not None:
            changes["normals"] = tilted(self.normals, normal_tilt_rad)
        if scale is not None:
            changes["scale"] = self.scale * (1.0 + np.asarray(scale, dtype=float))
        if offset is not None:
            changes["offset"] = self.offset + offset
        if exponent is not None:
            changes["exponent"] = self.exponent + exponent
        return replace(self, **changes)

    def response_table(self, size):
        """Each channel's angular response on ``size + 1`` evenly spaced cosines in [0, 1].

        The detector's datasheet response g(mu) times mu^kappa; 0 at mu = 0. Cached per size.

        Parameters
        ----------
        size : int
            Intervals of the table: rows at mu = k / size, k = 0..size.

        Returns
        -------
        ndarray of float32, shape (size + 1, 3F)
            The relative response (1 at normal incidence), read-only.

        Examples
        --------
        >>> from pilsencube.sensors import SensorSet
        >>> table = SensorSet().response_table(16)
        >>> table.shape, str(table.dtype), float(table[0, 0])
        ((17, 18), 'float32', 0.0)
        """
        cache = self._tables
        if size not in cache:
            mu, kinds = _kind_responses(size)
            table = np.repeat(kinds, self.n_faces, axis=0).T.copy()  # channel c is kind c // F
            bent = np.flatnonzero(self.exponent)
            if bent.size:
                with np.errstate(divide="ignore", invalid="ignore"):
                    table[:, bent] *= np.exp(self.exponent[bent] * np.log(mu)[:, None])
            table[0] = 0.0
            table = table.astype(np.float32)
            table.setflags(write=False)
            cache[size] = table
        return cache[size]

    @cached_property
    def _tables(self):
        return {}

    def angular_response(self, cos_incidence):
        """Each channel's relative response to a collimated beam; 0 behind the face.

        Parameters
        ----------
        cos_incidence : array_like, shape (..., 3F)
            The cosine of each channel's angle of incidence.

        Returns
        -------
        ndarray, shape (..., 3F)
            The datasheet response g(mu) times mu^kappa (1 at normal incidence, 0 for mu <= 0).

        References
        ----------
        Karel 2013, ch. 3 and appendix B (the datasheets' angular characteristics); the TPS's, scripts
        D.2-D.4.

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import SensorSet
        >>> response = SensorSet().angular_response(np.full(18, 0.5))  # 60 deg incidence
        >>> np.round(response[[0, 6, 12]], 3).tolist()  # EPD, BPW, TPS of face 1
        [0.337, 0.421, 0.05]
        """
        mu = np.asarray(cos_incidence, dtype=float)
        f = self.n_faces
        out = np.concatenate([det.DETECTORS[k].angular_response(mu[..., i * f:(i + 1) * f])
                              for i, k in enumerate(CHANNEL_KINDS)], axis=-1)
        if np.any(self.exponent):
            with np.errstate(divide="ignore", invalid="ignore"):
                out = out * np.where(mu > 0, np.power(np.clip(mu, 1e-300, None), self.exponent), 0.0)
        return np.where(mu > 0, out, 0.0)

    def apply(self, signals, cube_temperature_K=None):
        """The channels' outputs from their signals on their normals: scale, temperature, offset.

        Parameters
        ----------
        signals : array_like, shape (..., 3F)
            Photocurrents (A) and thermopile outputs (V) the detectors make on their actual normals with
            their actual responses.
        cube_temperature_K : array_like, shape (...), optional
            The cube's temperature, K; None: the reference (no temperature effect).

        Returns
        -------
        ndarray, shape (..., 3F)
            s (1 + alpha (T_cube - T_ref)) x + b: A for the photodiodes, V for the thermopiles.

        Examples
        --------
        >>> import numpy as np
        >>> from pilsencube.sensors import SensorSet
        >>> dark = SensorSet().replace(offset=np.full(18, 1e-6))
        >>> f"{dark.apply(np.full(18, 1e-4))[0] * 1e6:.1f} uA"
        '101.0 uA'
        """
        factor = self.scale
        if cube_temperature_K is not None and np.any(self.tempco_per_K):
            dt = np.asarray(cube_temperature_K, dtype=float)[..., None] - REFERENCE_TEMPERATURE_K
            factor = factor * (1.0 + self.tempco_per_K * dt)
        return factor * signals + self.offset


#: PilsenCUBE as designed (what every function assumes when given no sensor set).
NOMINAL = SensorSet()


def as_sensor_set(sensors, name="sensors"):
    """``sensors`` checked: a SensorSet, or None for :data:`NOMINAL`.

    Parameters
    ----------
    sensors : SensorSet or None
        The hardware, or None for PilsenCUBE as designed.
    name : str, optional
        The argument's name, for the message.

    Returns
    -------
    SensorSet
        ``sensors``, or :data:`NOMINAL`.

    Raises
    ------
    ValueError
        If ``sensors`` is neither None nor a :class:`SensorSet`.

    Examples
    --------
    >>> from pilsencube.sensors import NOMINAL, as_sensor_set
    >>> as_sensor_set(None) is NOMINAL
    True
    """
    if sensors is None:
        return NOMINAL
    if not isinstance(sensors, SensorSet):
        raise ValueError(f"{name} must be None or a pilsencube.sensors.SensorSet, got {type(sensors).__name__}")
    return sensors


def hardware_covariance(derivatives, tolerances, sensors):
    """The readings' covariance from the hardware's uncertainty, J_c P J_c^T, (..., 3F, 3F).

    Parameters
    ----------
    derivatives : dict of ndarray, each (..., 3F)
        Each channel's reading's derivative with respect to its own parameter: ``"scale"`` (per unit of
        relative scale), ``"offset"`` (per A or V), ``"exponent"``, and ``"tilt"`` (..., 2, 3F) with
        respect to its normal's tilt along the two tangent axes (rad). Missing keys count as zero.
    tolerances : Tolerances
        The rms of each hardware error (P, diagonal; a face's tilt ``alignment_deg`` shared by its
        channels, ``channel_alignment_deg`` each channel's own), a number or per channel
        (:meth:`Tolerances.for_channels`).
    sensors : SensorSet
        Which channels are photodiodes and which face each is on.

    Returns
    -------
    ndarray, shape (..., 3F, 3F)
        The consider covariance's hardware part, in the readings' units squared (A^2, V^2); add the
        noise's diagonal R for the readings' covariance.

    Raises
    ------
    ValueError
        If a per-channel field of ``tolerances`` has the wrong length for ``sensors``.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.sensors import NOMINAL, Tolerances, hardware_covariance
    >>> cov = hardware_covariance({"scale": np.full(18, 1e-4)}, Tolerances.only(gain=0.02), NOMINAL)
    >>> cov.shape, f"{np.sqrt(cov[0, 0]) * 1e6:.1f} uA"
    ((18, 18), '2.0 uA')
    """
    n = sensors.n_channels
    rms = tolerances.for_channels(sensors)
    diagonal = 0.0
    for kind in ("scale", "offset", "exponent"):
        if kind in derivatives:
            diagonal = diagonal + (rms[kind] * derivatives[kind]) ** 2
    if "tilt" in derivatives and np.any(rms["channel_tilt_rad"]):
        diagonal = diagonal + np.sum((rms["channel_tilt_rad"] * derivatives["tilt"]) ** 2, axis=-2)
    cov = np.asarray(diagonal)[..., None, None] * np.eye(n) if np.ndim(diagonal) == 0 else \
        np.asarray(diagonal)[..., :, None] * np.eye(n)
    if "tilt" in derivatives and np.any(rms["face_tilt_rad"]):
        tilt = derivatives["tilt"]  # (..., 2, 3F)
        face = sensors.face_of_channel
        same_face = face[:, None] == face[None, :]
        outer = np.einsum("...ai,...aj->...ij", tilt, tilt)
        if np.ndim(tolerances.alignment_deg) == 0:  # one rms for every face (as before per-face values)
            variance = np.radians(tolerances.alignment_deg) ** 2
        else:
            variance = rms["face_tilt_rad"][face][:, None] * rms["face_tilt_rad"][face][None, :]
        cov = cov + variance * outer * same_face
    return cov
