"""Body frame, face normals, azimuth/elevation and the cube's symmetries.

The frame follows the thesis (Karel 2013, sec. 5.3 and fig. 5.3): face 1 faces the observer and
carries ``[az, el] = [0, 0]``; azimuth grows from face 1 towards face 2; face 5 is the top
(el = +90 deg), face 6 the bottom. As a right-handed frame: face 1 = +X, 2 = +Y, 3 = -X, 4 = -Y,
5 = +Z, 6 = -Z, with ``az = atan2(y, x)`` and ``el = asin(z)``.
"""
from itertools import permutations, product
from types import MappingProxyType

import numpy as np
from scipy.spatial.transform import Rotation

#: (6, 3) outward unit normals, rows = faces 1..6.
FACE_NORMALS = np.array(
    [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float
)
FACE_NORMALS.setflags(write=False)


def as_float_array(value, name):
    """``value`` as a float ndarray, or a ValueError that names the argument.

    Rejects what numpy would silently bend or report without the name: complex numbers (numpy drops
    the imaginary part with a warning), strings (numpy parses "1.5" as a number), datetimes and
    timedeltas (numpy reads them as their integer counts), masked arrays with masked values (numpy
    drops the mask), ragged nested lists, objects that are not numbers.

    Parameters
    ----------
    value : float or array_like
        Real numbers, any shape, any unit (the caller's).
    name : str
        The argument's name, used in the error message.

    Returns
    -------
    ndarray of float
        ``value`` as float64, the shape of ``value`` (integers and booleans converted; a float64 array is
        returned without a copy).

    Raises
    ------
    ValueError
        Naming ``name``: complex values, strings or bytes, datetimes or timedeltas, masked values, ragged
        lists or objects that are not real numbers.

    Examples
    --------
    >>> from pilsencube.geometry import as_float_array
    >>> as_float_array([1, 2], "x").dtype.name
    'float64'
    >>> as_float_array("1.5", "altitude_km")
    Traceback (most recent call last):
    ...
    ValueError: altitude_km must be a real number or an array of them, got str ...
    """
    try:
        if np.ma.isMaskedArray(value) and np.ma.is_masked(value):
            raise ValueError(f"{name} is a masked array with masked values: fill them (numpy.ma.filled) or "
                             "pass a plain array")
        if isinstance(value, (str, bytes)):
            raise TypeError
        raw = np.asarray(value)
        kind = raw.dtype.kind
        if kind == "c":
            raise ValueError(f"{name} must be real, got complex values")
        if kind in "USMmV" or (kind == "O" and any(isinstance(x, (str, bytes, complex)) for x in raw.flat)):
            raise TypeError
        if kind in "biuf":
            return raw.astype(float, copy=False)
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        if str(exc).startswith(name):
            raise
        raise ValueError(f"{name} must be a real number or an array of them, got {type(value).__name__} "
                         f"{str(value)[:60]!r}") from None


def as_unit_vectors(v, name="v"):
    """Validate and normalise an array of 3-vectors.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Direction vectors, any non-zero length.
    name : str
        Argument name used in error messages.

    Returns
    -------
    ndarray, shape (..., 3)
        Unit vectors.

    Raises
    ------
    ValueError
        If the last axis is not of length 3, or a vector is non-finite or of zero length.

    Notes
    -----
    Each vector is first divided by its largest component, so any finite non-zero vector is
    normalised exactly: squaring 1e200 or 3e-162 directly would overflow or underflow.

    Examples
    --------
    >>> from pilsencube.geometry import as_unit_vectors
    >>> as_unit_vectors([3.0, 4.0, 0.0]).tolist()
    [0.6, 0.8, 0.0]
    >>> as_unit_vectors([[1e200, 0.0, 0.0], [0.0, 3e-162, 0.0]]).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    arr = as_float_array(v, name)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    scale = np.max(np.abs(arr), axis=-1, keepdims=True)
    if np.any(scale == 0):
        raise ValueError(f"{name} contains a zero-length vector")
    scaled = arr / scale
    return scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)


def normalised_or_nan(v):
    """Vectors (..., 3) divided by their length; NaN where the length is zero or a component not finite.

    Lengths whose square overflows or underflows (1e+-200, subnormals) are divided by their largest
    component first; all others exactly as ``v / |v|``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Vectors of any length (dimensionless or any unit), zero and non-finite allowed.

    Returns
    -------
    ndarray, shape (..., 3)
        Unit vectors; rows of NaN where ``v`` has zero length or a component that is not finite.

    See Also
    --------
    as_unit_vectors : the same, raising instead of returning NaN.

    Examples
    --------
    >>> from pilsencube.geometry import normalised_or_nan
    >>> normalised_or_nan([[3.0, 0.0, 4.0], [0.0, 0.0, 0.0]]).tolist()
    [[0.6, 0.0, 0.8], [nan, nan, nan]]
    """
    v = np.asarray(v, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore", under="ignore"):
        norm = np.linalg.norm(v, axis=-1, keepdims=True)
        unit = np.where(norm > 0, v / norm, np.nan)
        extreme = ~((norm > 1e-150) & (norm < 1e150)) & np.all(np.isfinite(v), axis=-1, keepdims=True)
        if np.any(extreme):
            scale = np.max(np.abs(v), axis=-1, keepdims=True)
            scaled = v / np.where(scale > 0, scale, 1.0)
            rescaled = np.where(scale > 0, scaled / np.linalg.norm(scaled, axis=-1, keepdims=True), np.nan)
            unit = np.where(extreme, rescaled, unit)
    return unit


def azel_to_vector(az_deg, el_deg):
    """Unit vector in the body frame for azimuth and elevation.

    Parameters
    ----------
    az_deg, el_deg : float or array_like
        Azimuth (from face 1 towards face 2; any finite value) and elevation (towards face 5, within
        [-90, 90]), degrees. Broadcast.

    Returns
    -------
    ndarray, shape (..., 3)
        Unit vectors ``[cos el cos az, cos el sin az, sin el]``, the broadcast shape of the inputs plus 3.

    Raises
    ------
    ValueError
        If an angle is not a real number or not finite, ``el_deg`` is outside [-90, 90], or the two
        shapes do not broadcast.

    References
    ----------
    Karel 2013, sec. 5.3 and fig. 5.3: face 1 at ``[az, el] = [0, 0]``, azimuth towards face 2, face 5
    at el = +90 deg.

    Examples
    --------
    >>> from pilsencube.geometry import azel_to_vector
    >>> azel_to_vector(90.0, 0.0).round(6).tolist()  # face 2 = +Y
    [0.0, 1.0, 0.0]
    >>> azel_to_vector([0.0, 90.0, 180.0], 45.0).shape
    (3, 3)
    """
    az_deg, el_deg = as_float_array(az_deg, "az_deg"), as_float_array(el_deg, "el_deg")
    if not np.all(np.isfinite(az_deg)):
        raise ValueError("az_deg must be finite")
    if not np.all(np.isfinite(el_deg)) or np.any(np.abs(el_deg) > 90.0):
        raise ValueError("el_deg must be finite and within [-90, 90]")
    try:
        az, el = np.broadcast_arrays(np.radians(az_deg), np.radians(el_deg))
    except ValueError:
        raise ValueError(f"az_deg {az_deg.shape} and el_deg {el_deg.shape} do not broadcast") from None
    cos_el = np.cos(el)
    return np.stack(np.broadcast_arrays(cos_el * np.cos(az), cos_el * np.sin(az), np.sin(el)), axis=-1)


def vector_to_azel(v, name="v"):
    """Azimuth and elevation of body-frame directions.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Non-zero direction vectors, any length.
    name : str, optional
        Argument name used in error messages.

    Returns
    -------
    az_deg : ndarray, shape (...)
        Azimuth, deg, in [0, 360).
    el_deg : ndarray, shape (...)
        Elevation, deg, in [-90, 90].

    Raises
    ------
    ValueError
        From :func:`as_unit_vectors`: the last axis is not 3, or a vector is not finite or of zero length.

    Examples
    --------
    >>> from pilsencube.geometry import vector_to_azel
    >>> az, el = vector_to_azel([0.0, -1.0, 1.0])  # between face 4 (-Y) and the top
    >>> f"az = {float(az):.1f} deg, el = {float(el):.1f} deg"
    'az = 270.0 deg, el = 45.0 deg'
    """
    u = as_unit_vectors(v, name)
    az = wrap_azimuth_deg(np.degrees(np.arctan2(u[..., 1], u[..., 0])))
    # atan2, not asin: well conditioned near the poles too.
    el = np.degrees(np.arctan2(u[..., 2], np.hypot(u[..., 0], u[..., 1])))
    return az, el


def wrap_azimuth_deg(az_deg):
    """Azimuths wrapped into [0, 360), deg (NaN stays NaN).

    ``x % 360`` alone gives 360.0 for a tiny negative x (-1e-15 % 360 rounds to 360.0).

    Parameters
    ----------
    az_deg : float or array_like
        Azimuths, deg, any value.

    Returns
    -------
    ndarray
        The same azimuths in [0, 360) deg, the shape of ``az_deg``.

    Examples
    --------
    >>> from pilsencube.geometry import wrap_azimuth_deg
    >>> wrap_azimuth_deg([-90.0, 360.0, -1e-15, 725.0]).tolist()
    [270.0, 0.0, 0.0, 5.0]
    """
    az = np.asarray(az_deg, dtype=float) % 360.0
    return np.where(az >= 360.0, 0.0, az)


def incidence_cosines(v):
    """Cosine of the angle between each face normal and direction(s) ``v``.

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Directions in the body frame, any non-zero length (normalised here).

    Returns
    -------
    ndarray, shape (..., 6)
        ``n_i . v_hat`` for faces 1..6 (dimensionless; negative: the direction is behind the face).

    Raises
    ------
    ValueError
        From :func:`as_unit_vectors`: the last axis is not 3, or a vector is not finite or of zero length.

    Examples
    --------
    >>> from pilsencube.geometry import incidence_cosines
    >>> incidence_cosines([1.0, 1.0, 0.0]).round(4).tolist()  # faces 1 and 2
    [0.7071, 0.7071, -0.7071, -0.7071, 0.0, 0.0]
    """
    return as_unit_vectors(v) @ FACE_NORMALS.T


def incidence_angles_deg(v):
    """Angle of incidence from each face normal, degrees in [0, 180], shape (..., 6).

    Parameters
    ----------
    v : array_like, shape (..., 3)
        Directions in the body frame, any non-zero length.

    Returns
    -------
    ndarray, shape (..., 6)
        ``arccos(n_i . v_hat)`` for faces 1..6, deg.

    Raises
    ------
    ValueError
        From :func:`as_unit_vectors`: the last axis is not 3, or a vector is not finite or of zero length.

    Examples
    --------
    >>> from pilsencube.geometry import incidence_angles_deg
    >>> incidence_angles_deg([1.0, 1.0, 0.0]).round(1).tolist()
    [45.0, 45.0, 135.0, 135.0, 90.0, 90.0]
    """
    return np.degrees(np.arccos(np.clip(incidence_cosines(v), -1.0, 1.0)))


def cube_rotations():
    """The 24 proper rotations that map the cube onto itself.

    Returns
    -------
    ndarray, shape (24, 3, 3)
        Signed permutation matrices with determinant +1; the identity first.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.geometry import cube_rotations
    >>> rotations = cube_rotations()
    >>> rotations.shape, bool(np.array_equal(rotations[0], np.eye(3)))
    ((24, 3, 3), True)
    """
    mats = []
    for perm in permutations(range(3)):
        for signs in product((1.0, -1.0), repeat=3):
            m = np.zeros((3, 3))
            m[range(3), perm] = signs
            if np.linalg.det(m) > 0:
                mats.append(m)
    mats.sort(key=lambda m: -np.trace(m))
    return np.array(mats)


def face_permutation(rotation):
    """Where each face goes under a cube rotation.

    Parameters
    ----------
    rotation : array_like, shape (3, 3)
        One of :func:`cube_rotations`.

    Returns
    -------
    ndarray of int, shape (6,)
        ``perm[j] = i`` (0-based) when ``rotation @ n_j = n_i``. If every scene vector is rotated
        by ``rotation``, face ``perm[j]`` then reads what face ``j`` read before.

    Raises
    ------
    ValueError
        If ``rotation`` is not of shape (3, 3), or does not map every face normal onto a face normal.

    Examples
    --------
    A quarter turn about +X (face 1) takes face 2 (+Y) to the top, face 5 (+Z):

    >>> from pilsencube.geometry import cube_rotations, face_permutation
    >>> (face_permutation(cube_rotations()[1]) + 1).tolist()  # 1-based faces
    [1, 6, 3, 5, 2, 4]
    """
    r = np.asarray(rotation, dtype=float)
    if r.shape != (3, 3):
        raise ValueError(f"rotation must have shape (3, 3), got {r.shape}")
    images = FACE_NORMALS @ r.T
    match = np.isclose(images @ FACE_NORMALS.T, 1.0)
    if not np.all(match.sum(axis=1) == 1):
        raise ValueError("rotation is not a symmetry of the cube")
    return np.argmax(match, axis=1)


#: The explorers' controls (:class:`pilsencube.widgets.CubeExplorer` and :mod:`pilsencube.web`), in the frame of
#: :func:`body_vectors`: name -> (min, max, step, default); degrees and km. Read-only.
EXPLORER_SLIDERS = MappingProxyType({
    "sun_az_deg": (0.0, 360.0, 1.0, 30.0),
    "sun_el_deg": (-90.0, 90.0, 1.0, 20.0),
    "yaw_deg": (-180.0, 180.0, 1.0, 20.0),
    "pitch_deg": (-90.0, 90.0, 1.0, -30.0),
    "roll_deg": (-180.0, 180.0, 1.0, 10.0),
    "altitude_km": (200.0, 2000.0, 10.0, 600.0),
})

#: The explorer's reference frame has the Earth straight below: nadir = -Z_ref.
NADIR_REF = np.array([0.0, 0.0, -1.0])
NADIR_REF.setflags(write=False)


def body_vectors(sun_az_deg, sun_el_deg, yaw_deg, pitch_deg, roll_deg):
    """The Sun and nadir in the body frame of a cube at a yaw-pitch-roll attitude (the explorer's frame).

    The reference frame has nadir = -Z_ref and the Sun at azimuth ``sun_az_deg`` and elevation
    ``sun_el_deg`` (the same convention as :func:`azel_to_vector`, in that frame). The attitude is
    intrinsic Z-Y-X: ``Rotation.from_euler("ZYX", [yaw, pitch, roll], degrees=True)`` maps body vectors
    into the reference frame (``v_ref = R.apply(v_body)``), so ``v_body = R.inv().apply(v_ref)``.

    Parameters
    ----------
    sun_az_deg, sun_el_deg, yaw_deg, pitch_deg, roll_deg : array_like
        Degrees; broadcast to one batch shape.

    Returns
    -------
    sun_body, nadir_body : ndarray, shape (..., 3)
        Unit vectors in the body frame.
    rotation : scipy.spatial.transform.Rotation
        Body to reference; a single rotation for scalar input, else one per scene (flattened batch).

    Raises
    ------
    ValueError
        Naming the angle: not a real number, not finite, ``sun_el_deg`` outside [-90, 90], or shapes that
        do not broadcast.

    Examples
    --------
    Yawed by 90 deg, the cube sees a Sun on the reference +X axis at its -Y face (face 4):

    >>> from pilsencube.geometry import body_vectors
    >>> sun, nadir, rotation = body_vectors(0.0, 0.0, 90.0, 0.0, 0.0)
    >>> (sun.round(6) + 0.0).tolist(), (nadir.round(6) + 0.0).tolist()
    ([0.0, -1.0, 0.0], [0.0, 0.0, -1.0])
    >>> body_vectors([0.0, 30.0], 20.0, 0.0, 0.0, 0.0)[0].shape
    (2, 3)
    """
    names = ("sun_az_deg", "sun_el_deg", "yaw_deg", "pitch_deg", "roll_deg")
    values = [as_float_array(a, name) for a, name in zip((sun_az_deg, sun_el_deg, yaw_deg, pitch_deg, roll_deg), names)]
    for name, value in zip(names, values):
        if not np.all(np.isfinite(value)):
            raise ValueError(f"{name} must be finite")
    if np.any(np.abs(values[1]) > 90.0):
        raise ValueError("sun_el_deg must be within [-90, 90]")
    try:
        angles = np.broadcast_arrays(*values)
    except ValueError:
        raise ValueError(f"{', '.join(names)} do not broadcast: shapes {[v.shape for v in values]}") from None
    shape = angles[0].shape
    euler = np.stack(angles[2:], axis=-1)
    if not np.all(np.isfinite(euler)):
        raise ValueError("yaw_deg, pitch_deg and roll_deg must be finite")
    rotation = Rotation.from_euler("ZYX", euler if shape == () else euler.reshape(-1, 3), degrees=True)
    sun_ref = azel_to_vector(angles[0], angles[1])
    # Rotation.apply refuses read-only buffers (NADIR_REF, broadcast views): hand it copies.
    to_body = rotation.inv()
    if shape == ():
        return to_body.apply(sun_ref), to_body.apply(np.array(NADIR_REF)), rotation
    flat = sun_ref.reshape(-1, 3)
    nadir = to_body.apply(np.tile(NADIR_REF, (flat.shape[0], 1))).reshape(shape + (3,))
    return to_body.apply(flat).reshape(shape + (3,)), nadir, rotation


def angle_between_deg(u, v):
    """Angle between two directions, deg.

    Parameters
    ----------
    u : array_like, shape (..., 3)
        An estimate's directions: unit vectors are used as they are, others normalised; NaN components
        propagate to a NaN angle.
    v : array_like, shape (..., 3)
        Directions of any non-zero finite length, 1e-300 to 1e300 (normalised here). Broadcast against ``u``.

    Returns
    -------
    ndarray, shape (...)
        The angle in [0, 180] deg, NaN where ``u`` is NaN or either vector has zero length.

    Raises
    ------
    ValueError
        If ``u`` or ``v`` is not real numbers or their last axis is not 3.

    Examples
    --------
    >>> from pilsencube.geometry import angle_between_deg
    >>> v = [[1.0, 1.0, 0.0], [0.0, 0.0, 2.0]]
    >>> angle_between_deg([1.0, 0.0, 0.0], v).round(6).tolist()
    [45.0, 90.0]
    """
    u, v = as_float_array(u, "u"), as_float_array(v, "v")
    for name, value in (("u", u), ("v", v)):
        if value.ndim == 0 or value.shape[-1] != 3:
            raise ValueError(f"{name} must have shape (..., 3), got {value.shape}")
    with np.errstate(invalid="ignore", over="ignore"):
        off_unit = ~(np.abs(np.linalg.norm(u, axis=-1, keepdims=True) - 1.0) <= 1e-12) & np.all(np.isfinite(u), -1,
                                                                                               keepdims=True)
    if np.any(off_unit):
        u = np.where(off_unit, normalised_or_nan(u), u)
    v = normalised_or_nan(v)
    return np.degrees(np.arccos(np.clip(np.sum(u * v, axis=-1), -1, 1)))
