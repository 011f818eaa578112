"""The model data the kernel-free explorer interpolates, exported from the package at build time.

Everything that depends on a forward model is computed here, by the package's own functions, and handed
to ``explorer.js`` as JSON: the JavaScript does geometry, table interpolation, thresholds, packing and
look-ups, and holds no second implementation of a model.

* Thesis model: the pchip pieces of Table C.1 and of the TPS sensitivity (breakpoints and SciPy's
  polynomial coefficients, evaluated exactly as :class:`scipy.interpolate.PchipInterpolator` does),
  script D.4's 1-deg curve (linear, as :func:`pilsencube.detectors.thesis_tps_temperature_C`) and D.3's Sun
  weight. The continuation of the albedo column past 90 deg uses the plate-to-sphere view factor, a
  closed form of geometry the JavaScript repeats (:func:`pilsencube.earth.plate_sphere_view_factor`).
* Physical model: the angular responses on a 0.05-deg grid, the band responses, the TPS band radiance on
  its 1-K grid (the inversion to an apparent temperature), and the cap integrals of
  :func:`pilsencube.earth.cap_integrals` tabulated over the geometry they depend on (:data:`KERNEL_GRID`).
* The curves of :func:`pilsencube.quantize.model_curves` (the thresholds are their 0, 5, ..., 90 deg
  samples, made non-increasing, as :func:`pilsencube.quantize.quantizers_for` does; the vector estimator
  inverts them); the physical ones every ``CURVE_ALTITUDE_STEP_KM`` km, linear in between.
* The on-board look-up tables of :mod:`pilsencube.lut`.
"""
import base64
import json
from functools import lru_cache

import numpy as np

from .. import detectors as det
from .. import lut
from .. import scene as sc
from .. import thesis_data as td
from ..constants import EARTH_ALBEDO, EARTH_RADIUS_M, EARTH_TEMPERATURE_K, SPACE_TEMPERATURE_K, ZERO_CELSIUS_K
from ..earth import CAP_NODES, angular_radius_deg, cap_integrals
from ..geometry import EXPLORER_SLIDERS, FACE_NORMALS
from ..quantize import CODE_UNLIT, CODE_UNUSED, model_curves, quantizers_for

SLIDERS = EXPLORER_SLIDERS

#: The physical model's albedo table (per detector): the Earth's angular radius rho (``n_rho`` nodes,
#: uniform in rho over the explorer's 200-2000 km), the face's angle from nadir as a fraction
#: u = theta / (90 deg + rho) of where the Earth sets (``n_u``), the Sun's angle from nadir (``n_psi``,
#: 0-180 deg) and the azimuth of the face normal around nadir relative to the Sun's, phi, as a cosine
#: series of ``n_harmonics`` terms least-squares fitted to ``n_phi`` samples over 0-180 deg.
KERNEL_GRID = {"n_rho": 5, "n_u": 41, "n_psi": 37, "n_phi": 13, "n_harmonics": 4}
#: The TPS's view of the Earth's disk (the Earth's infrared): theta and rho, and, because the cap's 16
#: azimuth nodes turn with the Sun, the face's azimuth phi folded into half a node spacing (0-11.25 deg;
#: the quadrature's ripple, up to 1 deg C at the edge of the Earth, is the model's own and is kept).
EARTH_VIEW_GRID = {"n_rho": 9, "n_u": 181, "n_phi": 5}
ALTITUDE_RANGE_KM = (SLIDERS["altitude_km"][0], SLIDERS["altitude_km"][1])
CURVE_ALTITUDE_STEP_KM = 50.0
#: The physical model's quantiser thresholds, at every step of the altitude slider (exact there).
THRESHOLD_ALTITUDE_STEP_KM = SLIDERS["altitude_km"][2]
#: Those that change with altitude (the Sun's curves do not: the Earth is behind the face they are drawn for).
QUANTIZER_KEYS = ("epd_albedo", "bpw_albedo", "tps")
#: The step of the detectors' angular responses handed to the explorer, deg (0-90 deg).
RESPONSE_STEP_DEG = 0.05
_BLOCK = 4096


def _b64(array, dtype):
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def _f64(array):
    return {"dtype": "f64", "b64": _b64(array, "<f8"), "shape": list(np.shape(array))}


def _f32(array):
    return {"dtype": "f32", "b64": _b64(array, "<f4"), "shape": list(np.shape(array))}


def _pchip(interp):
    return {"x": interp.x.tolist(), "c": interp.c.T.tolist()}  # c[i] = the 4 coefficients of piece i


def _kernels(sun, nadir, altitude_km):
    """cap_integrals of face 1 (+X) for flat batches, in blocks: (3 detectors, 2 kernels, N)."""
    parts = [cap_integrals(sun[s:s + _BLOCK], nadir[s:s + _BLOCK], altitude_km[s:s + _BLOCK],
                           sc._response_table())[..., 0]
             for s in range(0, len(sun), _BLOCK)]
    return np.concatenate(parts, axis=-1)


def face_geometry(theta_deg, psi_deg, phi_deg):
    """Sun and nadir (body frame) for face 1 at ``theta`` from nadir and the Sun at ``psi``, ``phi`` about it.

    Face 1 (+X) is ``theta_deg`` from nadir, the Sun ``psi_deg`` from nadir, and the Sun's azimuth around
    nadir ``phi_deg`` from that of face 1's normal: the three angles the albedo kernel depends on.

    Parameters
    ----------
    theta_deg : float or array_like
        Angle between face 1's normal and nadir, deg.
    psi_deg : float or array_like
        Angle between the Sun and nadir, deg (180: the Sun at the zenith).
    phi_deg : float or array_like
        Azimuth of the Sun around nadir from face 1's normal's, deg. The three broadcast.

    Returns
    -------
    sun : ndarray, shape (..., 3)
        Unit vector to the Sun, body frame.
    nadir : ndarray, shape (..., 3)
        Unit vector to the Earth's centre, body frame (in the X-Y plane).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.web.data import face_geometry
    >>> sun, nadir = face_geometry(30.0, 90.0, 0.0)
    >>> f"face 1 {np.degrees(np.arccos(nadir[0])):.1f} deg from nadir"
    'face 1 30.0 deg from nadir'
    >>> f"Sun {np.degrees(np.arccos(sun @ nadir)):.1f} deg from nadir"
    'Sun 90.0 deg from nadir'
    >>> face_geometry([0.0, 30.0, 60.0], 90.0, 0.0)[0].shape
    (3, 3)
    """
    th, ps, ph = (np.radians(np.asarray(a, dtype=float)) for a in (theta_deg, psi_deg, phi_deg))
    th, ps, ph = np.broadcast_arrays(th, ps, ph)
    zero = np.zeros_like(th)
    nadir = np.stack([np.cos(th), np.sin(th), zero], axis=-1)
    e1 = np.stack([np.sin(th), -np.cos(th), zero], axis=-1)  # face 1's normal projected off nadir
    e2 = np.stack([zero, zero, zero + 1.0], axis=-1)
    sun = (np.cos(ps)[..., None] * nadir
           + np.sin(ps)[..., None] * (np.cos(ph)[..., None] * e1 + np.sin(ph)[..., None] * e2))
    return sun, nadir


def _rho_nodes(n):
    lo, hi = ALTITUDE_RANGE_KM
    return np.linspace(float(angular_radius_deg(hi)), float(angular_radius_deg(lo)), n)


def _altitude_of_rho(rho_deg):
    return (EARTH_RADIUS_M / np.sin(np.radians(rho_deg)) - EARTH_RADIUS_M) / 1e3


def albedo_kernel_table(n_rho, n_u, n_psi, n_phi, n_harmonics):
    """The albedo kernel ``cap_integrals(...)[d, 0]`` on :data:`KERNEL_GRID`: (3, n_rho, n_u, n_psi, n_harmonics), sr.

    The grid is the one :data:`KERNEL_GRID` describes; the explorer interpolates it (linear in rho, u and
    psi, the cosine series in phi).

    Parameters
    ----------
    n_rho : int
        Nodes in the Earth's angular radius rho, uniform over the explorer's 200-2000 km.
    n_u : int
        Nodes in u = theta / (90 deg + rho), 0-1 (theta: face 1's angle from nadir).
    n_psi : int
        Nodes in the Sun's angle from nadir, 0-180 deg.
    n_phi : int
        Samples of the Sun's azimuth around nadir, 0-180 deg, that the series is fitted to.
    n_harmonics : int
        Terms of the cosine series in phi (``cos(k phi)``, k = 0 ... n_harmonics - 1).

    Returns
    -------
    rho_deg : ndarray, shape (n_rho,)
        The rho nodes, deg, increasing (2000 km first).
    coefficients : ndarray, shape (3, n_rho, n_u, n_psi, n_harmonics)
        The series coefficients of the kernel, sr, per detector (EPD, BPW, TPS).

    See Also
    --------
    pilsencube.earth.cap_integrals : the kernel, integrated over the visible cap.

    Examples
    --------
    A small grid: with the Sun at the zenith (psi = 180 deg) and face 1 facing nadir, the kernel does not
    depend on phi (its k = 1 term is 0):

    >>> import numpy as np
    >>> from pilsencube.web.data import albedo_kernel_table
    >>> grid = dict(n_rho=2, n_u=3, n_psi=3, n_phi=3, n_harmonics=2)
    >>> rho, coefficients = albedo_kernel_table(**grid)
    >>> np.round(rho, 2).tolist(), coefficients.shape
    ([49.56, 75.83], (3, 2, 3, 3, 2))
    >>> np.round(coefficients[:, 1, 0, 2, :], 3).tolist()  # sr, at 200 km
    [[2.378, 0.0], [2.675, 0.0], [1.596, 0.0]]
    """
    rho = _rho_nodes(n_rho)
    u, psi, phi = np.linspace(0, 1, n_u), np.linspace(0, 180, n_psi), np.linspace(0, 180, n_phi)
    r, uu, pp, ff = np.meshgrid(np.arange(n_rho), u, psi, phi, indexing="ij")
    sun, nadir = face_geometry(uu * (90 + rho[r]), pp, ff)
    k = _kernels(sun.reshape(-1, 3), nadir.reshape(-1, 3), _altitude_of_rho(rho[r]).ravel())[:, 0]
    k = k.reshape(3, n_rho, n_u, n_psi, n_phi)
    basis = np.cos(np.outer(np.radians(phi), np.arange(n_harmonics)))  # (n_phi, H)
    coef, *_ = np.linalg.lstsq(basis, np.moveaxis(k, -1, 0).reshape(n_phi, -1), rcond=None)
    return rho, np.moveaxis(coef.reshape((n_harmonics,) + k.shape[:-1]), 0, -1)


def earth_view_period_deg():
    """The azimuth period of the cap quadrature's nodes, deg.

    Returns
    -------
    float
        360 deg over the number of azimuth nodes (``CAP_NODES[1]``, :data:`pilsencube.earth.CAP_NODES`).

    Examples
    --------
    >>> from pilsencube.web.data import earth_view_period_deg
    >>> f"{earth_view_period_deg()} deg"
    '22.5 deg'
    """
    return 360.0 / CAP_NODES[1]


def earth_view_table(n_rho, n_u, n_phi):
    """The TPS's Earth-view kernel ``cap_integrals(...)[2, 1]`` over (rho, u, phi folded): (n_rho, n_u, n_phi), sr.

    Parameters
    ----------
    n_rho : int
        Nodes in the Earth's angular radius rho, uniform over the explorer's 200-2000 km.
    n_u : int
        Nodes in u = theta / (90 deg + rho), 0-1 (theta: face 1's angle from nadir).
    n_phi : int
        Nodes in the face's azimuth folded into half a node spacing, 0 to
        ``earth_view_period_deg() / 2``, deg.

    Returns
    -------
    rho_deg : ndarray, shape (n_rho,)
        The rho nodes, deg, increasing.
    kernel : ndarray, shape (n_rho, n_u, n_phi)
        The TPS's response-weighted solid angle of the Earth's disk, sr.

    Examples
    --------
    Facing nadir, the TPS sees more of the Earth from 200 km than from 2000 km:

    >>> import numpy as np
    >>> from pilsencube.web.data import earth_view_table
    >>> rho, kernel = earth_view_table(n_rho=2, n_u=3, n_phi=2)
    >>> kernel.shape, np.round(kernel[:, 0, 0], 3).tolist()  # 2000 km, 200 km; sr
    ((2, 3, 2), [1.439, 1.596])
    """
    rho = _rho_nodes(n_rho)
    phi = np.linspace(0, earth_view_period_deg() / 2, n_phi)
    r, uu, ff = np.meshgrid(np.arange(n_rho), np.linspace(0, 1, n_u), phi, indexing="ij")
    sun, nadir = face_geometry(uu * (90 + rho[r]), 90.0, ff)
    k = _kernels(sun.reshape(-1, 3), nadir.reshape(-1, 3), _altitude_of_rho(rho[r]).ravel())[2, 1]
    return rho, k.reshape(n_rho, n_u, n_phi)


def _curves(model, altitude_km):
    c = model_curves(model, altitude_km=altitude_km)
    return {key: np.asarray(c[key][1]) for key in ("epd_sun", "epd_albedo", "bpw_sun", "bpw_albedo", "tps")}


def thesis_data():
    """The thesis model's data for the explorer: Table C.1's and the TPS's pchips, script D.4's curve.

    Returns
    -------
    dict
        ``"pchip"``: per ``EPD_sun``, ``EPD_albedo``, ``BPW_sun``, ``BPW_albedo`` and ``TPS_sensitivity``
        the breakpoints ``x`` and the pieces' coefficients ``c`` (as
        :class:`scipy.interpolate.PchipInterpolator`'s); ``"d4_curve_C"``: script D.4's TPS temperature,
        deg C, at 0, 1, ..., 359 deg; ``"tps_sun_weight_K"``: script D.3's Sun weight, K; ``"curves"``:
        the thesis model's :func:`pilsencube.quantize.model_curves` at 600 km. JSON-ready (lists, floats).

    References
    ----------
    Karel 2013, Table C.1 (the detectors' Sun and albedo currents) and scripts D.3 and D.4 (the TPS).

    Examples
    --------
    >>> from pilsencube.web.data import thesis_data
    >>> data = thesis_data()
    >>> sorted(data["pchip"]), len(data["d4_curve_C"])
    (['BPW_albedo', 'BPW_sun', 'EPD_albedo', 'EPD_sun', 'TPS_sensitivity'], 360)
    """
    pchips = {f"{d}_{s}": _pchip(det._c1_pchip((d, s))) for d in ("EPD", "BPW") for s in ("sun", "albedo")}
    pchips["TPS_sensitivity"] = _pchip(det._tps_pchip())
    angles, d4 = det.script_d4_curve_C()
    curves = _curves("thesis", 600.0)
    return {
        "pchip": pchips,
        "d4_curve_C": d4.tolist(),  # at 0, 1, ..., 359 deg
        "tps_sun_weight_K": float((td.D3_SUN_K - td.SCRIPT_SPACE_K) / (1 + det._d3_space_weight())),
        "curves": {k: v.tolist() for k, v in curves.items()},
    }


def physical_data():
    """The physical model's data for the explorer: responses, band radiances, kernel tables, curves, thresholds.

    Computing it takes seconds (the kernel tables and a quantiser per 10 km of altitude): the explorer's
    data are built once per book build (:func:`model_data_json` caches them).

    Returns
    -------
    dict
        JSON-ready: ``"response"`` (the detectors' angular responses every :data:`RESPONSE_STEP_DEG`
        deg, float32), ``"albedo_kernel"`` (:func:`albedo_kernel_table` on :data:`KERNEL_GRID`, int16
        with a scale per detector), ``"earth_view"`` (:func:`earth_view_table` on
        :data:`EARTH_VIEW_GRID`), ``"band_radiance"`` (the TPS band radiance at 1-2000 K), ``"curves"``
        and ``"thresholds"`` (per altitude), and the scalars they need (areas in m^2, albedo, the TPS's
        solid angle in sr, band radiances). Arrays are ``{"dtype", "b64", "shape"}`` (little-endian,
        base64).

    Examples
    --------
    The albedo table's shape follows :data:`KERNEL_GRID` (calling ``physical_data()`` itself takes
    seconds, too long for an example):

    >>> from pilsencube.web.data import KERNEL_GRID
    >>> g = KERNEL_GRID
    >>> (3, g["n_rho"], g["n_u"], g["n_psi"], g["n_harmonics"])
    (3, 5, 41, 37, 4)
    """
    grid = KERNEL_GRID
    rho, coef = albedo_kernel_table(**grid)
    scale = np.abs(coef).max(axis=(1, 2, 3, 4)) / 32767.0
    quantised = np.round(coef / scale[:, None, None, None, None]).astype("<i2")
    rho_view, view = earth_view_table(**EARTH_VIEW_GRID)
    angle = np.arange(0.0, 90.0 + RESPONSE_STEP_DEG / 2, RESPONSE_STEP_DEG)
    responses = {key: d.relative_sensitivity(angle) for key, d in det.DETECTORS.items()}
    lo, hi = ALTITUDE_RANGE_KM
    altitudes = np.arange(lo, hi + CURVE_ALTITUDE_STEP_KM / 2, CURVE_ALTITUDE_STEP_KM)
    per_altitude = [_curves("physical", a) for a in altitudes]
    sun_band = sc._solar_band_responses()
    threshold_altitudes = np.arange(lo, hi + THRESHOLD_ALTITUDE_STEP_KM / 2, THRESHOLD_ALTITUDE_STEP_KM)
    thresholds = np.array([[quantizers_for("physical", altitude_km=a)[k].thresholds for k in QUANTIZER_KEYS]
                           for a in threshold_altitudes])
    return {
        "thresholds": {"altitude_km": threshold_altitudes.tolist(), "keys": list(QUANTIZER_KEYS),
                       "values": _f32(thresholds),
                       **{k: quantizers_for("physical")[k].thresholds.tolist() for k in ("epd_sun", "bpw_sun")}},
        "area_m2": {"epd": det.EPD365.area_m2, "bpw": det.BPW21.area_m2},
        "sun_band": dict(sun_band),
        "albedo": EARTH_ALBEDO,
        "tps_omega_sr": float(det.tps_weighted_solid_angle_sr()),
        "earth_band_radiance": float(det.tps_band_radiance(EARTH_TEMPERATURE_K)),
        "space_band_radiance": float(det.tps_band_radiance(SPACE_TEMPERATURE_K)),
        "response_step_deg": RESPONSE_STEP_DEG,
        "response": {k: _f32(v) for k, v in responses.items()},
        "band_radiance": _f64(det._tps_band_radiance_table()),  # at 1, 2, ..., 2000 K
        "band_radiance_T0_K": 1.0,
        "zero_celsius_K": ZERO_CELSIUS_K,
        "albedo_kernel": {"rho_deg": rho.tolist(), **grid, "scale": scale.tolist(),
                          "int16": {"b64": _b64(quantised, "<i2"), "shape": list(quantised.shape)}},
        "earth_view": {"rho_deg": rho_view.tolist(), **EARTH_VIEW_GRID, "period_deg": earth_view_period_deg(),
                       "values": _f32(view)},
        "volts_per_radiance": float(det.tps_calibration()["volts_per_radiance"]),
        "sensor_band_radiance": float(det.tps_band_radiance(298.15)),
        "curves": {"altitude_km": altitudes.tolist(),
                   "epd_sun": per_altitude[0]["epd_sun"].tolist(), "bpw_sun": per_altitude[0]["bpw_sun"].tolist(),
                   **{k: _f32(np.stack([c[k] for c in per_altitude])) for k in ("epd_albedo", "bpw_albedo", "tps")}},
    }


@lru_cache(maxsize=4)
def model_data_json(models=("thesis", "physical")):
    """The JSON text of everything ``explorer.js`` needs for ``models`` (cached per process).

    Parameters
    ----------
    models : tuple of {"thesis", "physical"}, optional
        The forward models whose data are included (default both; a tuple, so that it can be cached).

    Returns
    -------
    str
        Compact JSON (no NaN; ``"</"`` escaped, as it sits in a ``<script>`` element): the face normals,
        the Earth's radius in km, the sliders, the thesis's Earth threshold (deg C), the codes, the
        look-up tables (centidegrees) and ``"models"``: :func:`thesis_data` and/or :func:`physical_data`.

    Examples
    --------
    >>> import json
    >>> from pilsencube.web.data import model_data_json
    >>> data = json.loads(model_data_json(("thesis",)))
    >>> data["format"], sorted(data["models"]), data["earth_radius_km"]
    (1, ['thesis'], 6371.0)
    """
    data = {
        "format": 1,
        "face_normals": FACE_NORMALS.tolist(),
        "earth_radius_km": EARTH_RADIUS_M / 1e3,
        "sliders": {k: list(v) for k, v in SLIDERS.items()},
        "tvis_earth_C": td.TVIS_EARTH_C,
        "code_unlit": CODE_UNLIT, "code_unused": CODE_UNUSED,
        "lut": {"undefined": lut.UNDEFINED,
                "azimuth": {rule: lut.to_cdeg(lut.azimuth_table_deg(rule)).ravel().tolist() for rule in lut.RULES},
                "elevation": lut.to_cdeg(lut.elevation_table_deg()).tolist()},
        "models": {},
    }
    if "thesis" in models:
        data["models"]["thesis"] = thesis_data()
    if "physical" in models:
        data["models"]["physical"] = physical_data()
    # "</" never appears in the text: it sits inside a <script> element.
    return json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
