"""5 deg quantisation, 5-bit codes and the 30-bit unique vector (Karel 2013, sec. 5.3.4, appendix D.6).

A reading is turned into the code of the 5 deg bin of its angle of incidence: k = 0 for a reading
above the 0 deg value ("0 deg"), k = 1 for 0-5 deg, ..., k = 18 for 85-90 deg and k = 19 at or
below the 90 deg value. Six codes side by side, face 1 in the most significant bits, make the 30-bit
unique vector; 11111 (31) marks a face not lit or not used.
"""
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from . import thesis_data as td
from .constants import DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K
from .geometry import as_float_array
from .scene import MODELS, face_sweep

#: States of a face's 5-bit code that carry an angle: 0 ... 19 (Karel 2013, sec. 5.3.4).
N_STATES = 20
#: The code of a reading at or below the 90 deg value: the face is not lit.
CODE_UNLIT = 19
#: The code of a face not lit or not used, 11111 (the thesis's proposal for the on-board vector, ch. 6).
CODE_UNUSED = 0b11111
#: Width of a quantisation bin, deg.
BIN_DEG = 5.0


@dataclass(frozen=True)
class Quantizer:
    """A reading-to-code table: 19 thresholds, the readings at 0, 5, ..., 90 deg (non-increasing).

    Attributes
    ----------
    name : str
        The MATLAB function's name (``kvaepdsun``, ...) or the model it was generated from.
    thresholds : ndarray, shape (19,)
        In the reading's unit (A, or deg C for the TPS).
    unit : str
        The readings' unit: ``"A"`` or ``"degC"``.
    note : str
        Where the thresholds come from and any quirk they carry.

    Raises
    ------
    ValueError
        If ``thresholds`` are not 19 finite values, non-increasing with angle.

    References
    ----------
    Karel 2013, sec. 5.3.4 and appendix D.6 (the MATLAB quantisers ``kvaepdsun`` ... ``kvatps``).

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> q = pc.quantize.Quantizer("demo", np.linspace(1.0, 0.1, 19), "A")
    >>> q.thresholds.shape, q.code([1.5, 0.5, 0.05]).tolist()
    ((19,), [0, 11, 19])
    """

    name: str
    thresholds: np.ndarray
    unit: str
    note: str = ""

    def __post_init__(self):
        t = np.asarray(self.thresholds, dtype=float)
        if t.shape != (N_STATES - 1,):
            raise ValueError(f"thresholds must have 19 values (0, 5, ..., 90 deg), got shape {t.shape}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) > 0):
            raise ValueError("thresholds must be finite and non-increasing with angle")
        t.setflags(write=False)
        object.__setattr__(self, "thresholds", t)

    def code(self, reading):
        """Code 0...19 of each reading (D.6): the number of thresholds at or above it.

        Parameters
        ----------
        reading : float or array_like
            Readings in the quantiser's ``unit`` (A, or deg C for the TPS).

        Returns
        -------
        ndarray of int64
            Codes, the shape of ``reading``: 0 above the 0 deg threshold, k within the k-th 5 deg bin,
            19 at or below the 90 deg threshold. A NaN reading (no measurement) gives ``CODE_UNUSED``
            (31): the face is not used, never the brightest bin a comparison with NaN would otherwise
            produce.

        References
        ----------
        Karel 2013, sec. 5.3.4 and appendix D.6.

        Examples
        --------
        The thesis's EPD Sun quantiser (Table C.1's column, A):

        >>> import numpy as np
        >>> import pilsencube as pc
        >>> epd_sun = pc.quantize.THESIS_QUANTIZERS["epd_sun"]
        >>> epd_sun.code([7e-6, 6.17e-6, 3e-6, 0.0, np.nan]).tolist()
        [0, 1, 9, 19, 31]
        """
        x = as_float_array(reading, "reading")[..., None]
        code = np.sum(self.thresholds >= x, axis=-1).astype(np.int64)
        return np.where(np.isnan(x[..., 0]), CODE_UNUSED, code)


def bin_center_deg(code):
    """Centre of a code's angle-of-incidence bin: 0 for k = 0, 5k - 2.5 for k = 1...18, 90 for k = 19.

    Parameters
    ----------
    code : int or array_like of int
        Codes 0 ... 19.

    Returns
    -------
    ndarray
        Angle of incidence from the face normal, deg, the shape of ``code``.

    Raises
    ------
    ValueError
        If a code is outside 0 ... 19 (31, "unused", carries no angle).

    References
    ----------
    Karel 2013, sec. 5.3.4.

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.quantize.bin_center_deg([0, 1, 18, 19]).tolist()
    [0.0, 2.5, 87.5, 90.0]
    """
    k = np.asarray(code)
    _check_codes(k, allow_unused=False)
    return np.where(k == 0, 0.0, np.where(k == CODE_UNLIT, 90.0, BIN_DEG * k - BIN_DEG / 2))


def face_plane_angle_deg(code):
    """The thesis's ``azimut``/``elevace`` of a code: 90 deg minus the bin centre (Table C.3).

    The angle of the source above the face's plane: the elevation when the face is 5 or 6, and the
    azimuth offset when it is 2 or 4 (sec. 5.3.2's worked examples only agree with Table C.3 this way).

    Parameters
    ----------
    code : int or array_like of int
        Codes 0 ... 19.

    Returns
    -------
    ndarray
        ``90 - bin_center_deg(code)``, deg, the shape of ``code``.

    Raises
    ------
    ValueError
        If a code is outside 0 ... 19.

    References
    ----------
    Karel 2013, sec. 5.3.2 and Table C.3.

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.quantize.face_plane_angle_deg([0, 1, 18, 19]).tolist()
    [90.0, 87.5, 2.5, 0.0]
    """
    return 90.0 - bin_center_deg(code)


def _check_codes(k, allow_unused=True):
    valid = (k >= 0) & (k < N_STATES)
    if allow_unused:
        valid |= k == CODE_UNUSED
    if not np.all(valid):
        bad = np.unique(np.asarray(k)[~valid])
        raise ValueError(f"codes must be 0-19{' or 31 (unused)' if allow_unused else ''}, got {bad.tolist()}")


def pack(codes):
    """Six 5-bit codes (..., 6), face 1 first, into the 30-bit unique vector (...); face 1 in bits 29-25.

    Parameters
    ----------
    codes : array_like of int, shape (..., 6)
        The codes of faces 1 ... 6, each 0 ... 19 or 31 (unused).

    Returns
    -------
    ndarray of int64, shape (...)
        The unique vectors, 0 ... 2^30 - 1; face 6 in bits 4-0.

    Raises
    ------
    ValueError
        If ``codes`` are not integers with a last axis of 6, or a code is not 0 ... 19 or 31.

    References
    ----------
    Karel 2013, sec. 5.3.4 (the 30-bit unique vector).

    Examples
    --------
    >>> import pilsencube as pc
    >>> word = pc.quantize.pack([5, 6, 31, 31, 9, 31])
    >>> hex(int(word)), f"{int(word):030b}"[:10]
    ('0xa6ffd3f', '0010100110')
    """
    k = np.asarray(codes)
    if k.shape[-1:] != (6,) or not np.issubdtype(k.dtype, np.integer):
        raise ValueError(f"codes must be integers of shape (..., 6), got {k.dtype} {k.shape}")
    _check_codes(k)
    shifts = 5 * np.arange(5, -1, -1)
    return np.sum(k.astype(np.int64) << shifts, axis=-1)


def unpack(vector):
    """The 30-bit unique vector(s) back into six codes (..., 6), face 1 first.

    Parameters
    ----------
    vector : int or array_like of int, shape (...)
        Unique vectors, 0 ... 2^30 - 1.

    Returns
    -------
    ndarray of int64, shape (..., 6)
        The codes of faces 1 ... 6: the inverse of :func:`pack`.

    Raises
    ------
    ValueError
        If ``vector`` is not of an integer type, does not fit in 30 bits, or holds a code 20 ... 30.

    References
    ----------
    Karel 2013, sec. 5.3.4.

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.quantize.unpack(pc.quantize.pack([0, 1, 2, 3, 4, 31])).tolist()
    [0, 1, 2, 3, 4, 31]
    """
    v = np.asarray(vector)
    if not np.issubdtype(v.dtype, np.integer):
        raise ValueError(f"vector must be integers, got {v.dtype}")
    if np.any((v < 0) | (v >= 1 << 30)):
        raise ValueError("vector must fit in 30 bits (0 ... 0x3FFFFFFF)")
    codes = (v.astype(np.int64)[..., None] >> (5 * np.arange(5, -1, -1))) & 0b11111
    _check_codes(codes)
    return codes


def as_bits(codes):
    """Codes (..., 6) as the strings the MATLAB prints, e.g. '00100 10011 11111 ...'.

    Parameters
    ----------
    codes : int or array_like of int
        Codes 0 ... 31, any shape.

    Returns
    -------
    ndarray of str
        Each code as five binary digits, the shape of ``codes``.

    References
    ----------
    Karel 2013, appendix D.5-D.6 (the script's printed codes).

    Examples
    --------
    >>> import pilsencube as pc
    >>> pc.quantize.as_bits([4, 19, 31]).tolist()
    ['00100', '10011', '11111']
    """
    k = np.asarray(codes)
    return np.vectorize(lambda c: format(int(c), "05b"))(k)


def _scaled(name, values, scale, unit, note):
    return Quantizer(name, np.asarray(values) * scale, unit, note)


#: The thesis's quantisers (appendix D.6), quirks included.
THESIS_QUANTIZERS = MappingProxyType({
    "epd_sun": _scaled("kvaepdsun", td.KVAEPDSUN_UA, 1e-6, "A",
                       "Table C.1 EPD Sun column; the 90 deg threshold is 0.000112 uA instead of 0."),
    "epd_albedo": _scaled("kvaepdalb", td.KVAEPDALB_UA, 1e-6, "A",
                          "Table C.1 EPD albedo column with more digits at 5-30 deg "
                          "(1.076, 1.068, 1.046, 1.012, 0.9704, 0.9232)."),
    "bpw_sun": _scaled("kvabpwsun", td.KVABPWSUN_MA, 1e-3, "A",
                       "Table C.1 BPW Sun column, but 0.898 mA at 30 deg where the table says 0.868; "
                       "90 deg threshold 2e-5 mA."),
    "bpw_albedo": _scaled("kvabpwalb", td.KVABPWALB_1E4A, 1e-4, "A",
                          "Table C.1 BPW albedo column; 0 and 5 deg are both 2.66, so the 0-5 deg bin is empty."),
    "tps": Quantizer("kvatps", td.KVATPS_THRESHOLDS_C, "degC", "Script D.4's curve at 0, 5, ..., 90 deg."),
})


def quantizer_from_values(name, values, unit, note=""):
    """A quantiser from a detector model's readings at 0, 5, ..., 90 deg.

    Readings that rise with angle where a model is flat (numerical noise) are clipped to keep the table
    non-increasing, the way a table built from measurements would be.

    Parameters
    ----------
    name : str
        The quantiser's name.
    values : array_like, shape (19,)
        Readings at 0, 5, ..., 90 deg, in ``unit``.
    unit : str
        The readings' unit ("A", "degC").
    note : str, optional
        Where the readings come from.

    Returns
    -------
    Quantizer
        Thresholds: the running minimum of ``values``.

    Raises
    ------
    ValueError
        If ``values`` are not 19 finite numbers.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> values = np.linspace(1.0, 0.1, 19)
    >>> values[2] = 1.2  # a model's ripple: the reading rises with angle
    >>> pc.quantize.quantizer_from_values("demo", values, "A").thresholds[:3].tolist()
    [1.0, 0.95, 0.95]
    """
    v = np.minimum.accumulate(np.asarray(values, dtype=float))
    return Quantizer(name, v, unit, note)


def model_curves(model, altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO, earth_temperature_K=EARTH_TEMPERATURE_K):
    """Readings against angle from a forward model: what quantisers and the vector estimator invert.

    Parameters
    ----------
    model : {"thesis", "physical"}
        The forward model (see ``pilsencube.scene.MODELS``).
    altitude_km, albedo, earth_temperature_K : float
        The scene the curves are drawn for (see :class:`pilsencube.Scene`).

    Returns
    -------
    mapping (read-only, cached per distinct argument values)
        ``"epd_sun"``, ``"epd_albedo"``, ``"bpw_sun"``, ``"bpw_albedo"``: (angle_deg 0..90 in 1 deg steps,
        current A), each of shape (91,), of :func:`pilsencube.scene.face_sweep`'s ``"sun"`` and
        ``"albedo"`` sources; ``"tps"``: (angle between face normal and nadir 0..180 deg, apparent
        temperature deg C), each of shape (181,), the Sun hidden: the ``"earth"`` source. Arrays are
        read-only.

    Raises
    ------
    ValueError
        If ``model`` is not one of ``pilsencube.scene.MODELS``.

    Examples
    --------
    >>> import pilsencube as pc
    >>> curves = pc.quantize.model_curves("thesis")
    >>> angle, current = curves["epd_sun"]
    >>> angle.shape, f"{current[0] * 1e6:.2f} uA at {angle[0]:.0f} deg"
    ((91,), '6.18 uA at 0 deg')
    >>> curves["tps"][0].shape
    (181,)
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    return _model_curves(model, *(float(v) for v in (altitude_km, albedo, earth_temperature_K)))


@lru_cache(maxsize=64)
def _model_curves(model, altitude_km, albedo, earth_temperature_K):
    scene = {"model": model, "altitude_km": altitude_km, "albedo": albedo, "earth_temperature_K": earth_temperature_K}
    angle = np.arange(0.0, 90.5, 1.0)
    wide = np.arange(0.0, 180.5, 1.0)
    sun, alb = face_sweep(angle, "sun", **scene), face_sweep(angle, "albedo", **scene)
    out = {"epd_sun": (angle, sun.epd_A[:, 0]), "epd_albedo": (angle, alb.epd_A[:, 0]),
           "bpw_sun": (angle, sun.bpw_A[:, 0]), "bpw_albedo": (angle, alb.bpw_A[:, 0]),
           "tps": (wide, face_sweep(wide, "earth", **scene).tps_C[:, 0])}
    for arrays in out.values():
        for a in arrays:
            a.setflags(write=False)
    return MappingProxyType(out)


def quantizers_for(model, altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                   earth_temperature_K=EARTH_TEMPERATURE_K):
    """Quantisers for ``"published"`` (appendix D.6 as printed), or generated from ``"thesis"`` or ``"physical"``.

    Generated quantisers sample :func:`model_curves` (for the scene described by ``altitude_km``,
    ``albedo`` and ``earth_temperature_K``) at 0, 5, ..., 90 deg; the published ones ignore those.

    Parameters
    ----------
    model : {"published", "thesis", "physical"}
        ``"published"``: :data:`THESIS_QUANTIZERS`; otherwise the forward model sampled.
    altitude_km : float
        Altitude, km.
    albedo : float
        The Earth's albedo (dimensionless).
    earth_temperature_K : float
        The Earth's temperature, K.

    Returns
    -------
    mapping (read-only, cached per distinct argument values)
        ``"epd_sun"``, ``"epd_albedo"``, ``"bpw_sun"``, ``"bpw_albedo"``, ``"tps"`` -> :class:`Quantizer`.

    Raises
    ------
    ValueError
        If ``model`` is neither ``"published"`` nor one of ``pilsencube.scene.MODELS``.

    References
    ----------
    Karel 2013, appendix D.6 (the published quantisers).

    Examples
    --------
    >>> import pilsencube as pc
    >>> quantizers = pc.quantize.quantizers_for("thesis")
    >>> sorted(quantizers)
    ['bpw_albedo', 'bpw_sun', 'epd_albedo', 'epd_sun', 'tps']
    >>> int(quantizers["epd_sun"].code(3e-6)), pc.quantize.quantizers_for("published")["tps"].unit
    (9, 'degC')
    """
    if model == "published":
        return THESIS_QUANTIZERS
    if model not in MODELS:
        raise ValueError(f"model must be 'published' or one of {MODELS}, got {model!r}")
    return _generated_quantizers(model, *(float(v) for v in (altitude_km, albedo, earth_temperature_K)))


@lru_cache(maxsize=64)
def _generated_quantizers(model, *scene):
    curves = model_curves(model, *scene)
    units = {"tps": "degC"}
    return MappingProxyType({key: quantizer_from_values(f"{key} ({model} model)",
                                                        values[::5][:19] if key != "tps" else values[:91:5],
                                                        units.get(key, "A"),
                                                        f"generated from the {model} model at 0, 5, ..., 90 deg")
                             for key, (angles, values) in curves.items()})
