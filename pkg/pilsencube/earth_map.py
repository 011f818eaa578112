"""Maps of the Earth's albedo and outgoing longwave radiation, and the cap integral over them.

The package's default Earth is uniform: one Lambertian albedo and one blackbody temperature for all
of it (:class:`pilsencube.Scene`). The real one is not: its albedo runs from under 0.1 over clear
ocean to over 0.7 over ice and thick cloud, its outgoing longwave radiation (OLR) from about 150 to
300 W/m^2. An :class:`EarthMap` holds both on a latitude x longitude grid, and
:func:`pilsencube.simulate` integrates them over the visible cap (``simulate(scene,
earth_map=...)``): each quadrature node of :func:`pilsencube.earth.cap_quadrature` is traced to its
ground point (from the scene's geography, ``Scene.earth_fixed``, which
:func:`pilsencube.orbit.body_scenes` fills), the map is looked up there bilinearly, and the node
carries that albedo (Lambertian, lit at its own solar zenith angle) and that OLR (as a blackbody of
the same total exitance, through the thermopile's filter).

Three ways to make a map: :func:`climatology_map`, a zonal-mean climatology (the annual-mean
diffusive energy-balance model in its Legendre form: the albedo fit a0 + a2 P2(sin lat) and the
model's steady OLR, solved exactly); :func:`cloudy_map`, a seeded, spatially correlated cloud field
on top of a map (a Gaussian random field on the sphere, of a given correlation length, turned into a
cloud fraction that brightens the albedo and lowers the OLR, a colder cloud top); and
:class:`EarthMap` itself, from a user's own arrays (checked: shape, range, NaN). :func:`uniform_map`
is today's uniform Earth as a map: it reproduces the uniform-Earth readings to the quadrature's
accuracy. A built cube reads a map too (``simulate(scene, earth_map=..., sensors=...)``).

What an estimator that assumes a uniform Earth can be told of an unknown map: :class:`EarthSpread`, its
statistics as a consider covariance (:func:`pilsencube.likelihood.earth_covariance`): the clouds'
(:meth:`EarthSpread.of_clouds`), the climatology's large-scale variation (:meth:`EarthSpread.of_climatology`),
their sum (independent spreads add), or an albedo gradient across the cap fitted with the directions
(:meth:`EarthSpread.fitted_gradient`).

The grid: ``n_lat`` rows from the south pole (-90 deg) to the north pole (+90 deg), equally
spaced, both poles included; ``n_lon`` columns from longitude -180 deg eastwards, equally spaced,
periodic. Latitudes are geocentric on the package's spherical Earth (6371 km); the geodetic (WGS84)
latitude of :func:`pilsencube.orbit.ground_track` differs from it by 0.19 deg at most.

The climatology's parameters are those of the diffusive energy-balance model of Rose's *The Climate
Laboratory* (lecture "The one-dimensional diffusive energy balance model": A = 210 W/m^2, B = 2
W m^-2 K^-1, D = 0.6 W m^-2 K^-1, a0 = 0.354, a2 = 0.25, chosen there to match the NCEP reanalysis' annual
means), with the annual insolation's Legendre form 1 + s2 P2, s2 = -0.48, and the model's exact Legendre
solution, modes 0, 2 and 4 (North, Cahalan and Coakley 1981, sec. II.b). The cloud field is random Fourier
features of a Gaussian covariance (Rahimi and Recht 2007) on the sphere seen as a surface in space.
"""
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from scipy.special import ndtr, ndtri

from . import detectors as det
from .constants import (EARTH_ALBEDO, EARTH_RADIUS_M, EARTH_TEMPERATURE_K, SOLAR_CONSTANT_W_M2,
                        STEFAN_BOLTZMANN_W_M2_K4)
from .earth import cap_quadrature, face_kernels, response_table
from .geometry import FACE_NORMALS, angle_between_deg, as_float_array

#: The energy-balance model's OLR at 0 deg C, W/m^2 (OLR = A + B T; Rose, The Climate Laboratory).
EBM_A_W_M2 = 210.0
#: Its OLR per degree, W m^-2 K^-1.
EBM_B_W_M2_K = 2.0
#: Its meridional diffusivity, W m^-2 K^-1 (on the unit sphere, in x = sin(latitude)).
EBM_D_W_M2_K = 0.6
#: The albedo fit a0 + a2 P2(sin latitude): its global mean a0.
ALBEDO_A0 = 0.354
#: The albedo fit's equator-to-pole term a2 (of P2(sin latitude)).
ALBEDO_A2 = 0.25
#: The annual-mean insolation's Legendre form Q0 (1 + s2 P2(sin latitude)), Q0 = S0 / 4.
INSOLATION_S2 = -0.48
#: Default grid step of the generated maps, deg.
MAP_RESOLUTION_DEG = 1.0
#: :func:`cloudy_map`'s default correlation length of the clouds, km (a synoptic weather system).
CLOUD_CORRELATION_KM = 1000.0
#: :func:`cloudy_map`'s default mean cloud fraction (about two thirds of the Earth is cloudy).
CLOUD_FRACTION = 0.67
#: :func:`cloudy_map`'s default sharpness of the cloud edges (0: a uniform haze).
CLOUD_SHARPNESS = 2.0
#: :func:`cloudy_map`'s default change of the albedo from clear to overcast (illustrative).
CLOUD_ALBEDO_CONTRAST = 0.25
#: :func:`cloudy_map`'s default drop of the OLR from clear to overcast, W/m^2 (illustrative).
CLOUD_OLR_CONTRAST_W_M2 = 60.0
#: :meth:`EarthSpread.fitted_gradient`'s prior rms of the albedo gradient, per axis per Earth radius: 50 times
#: the climatology's (0.19), far beyond what the readings leave of it (a flat prior).
FLAT_GRADIENT_ALBEDO = 10.0
#: Random Fourier features of :func:`gaussian_field`.
FIELD_FEATURES = 512
#: :func:`cloudy_map` draws its field on a grid no finer than this fraction of the correlation length
#: and interpolates it onto the map's (adjacent points then correlate to 0.97 or more).
FIELD_STEP_PER_CORRELATION = 0.25
#: The hottest blackbody an OLR may stand for, K (the thermopile's band table ends there).
_MAX_TEMPERATURE_K = 2000.0
_EARTH_RADIUS_KM = EARTH_RADIUS_M / 1e3
#: A cosine receiver's response (:func:`albedo_irradiance_W_m2`).
_COSINE_TABLE = response_table([lambda c: c])


def _legendre_p2(x):
    return 0.5 * (3 * x**2 - 1)


def _legendre_p4(x):
    return (35 * x**4 - 30 * x**2 + 3) / 8


def _sin_latitude(lat_deg):
    lat = as_float_array(lat_deg, "lat_deg")
    if not np.all(np.isfinite(lat)) or np.any(np.abs(lat) > 90):
        raise ValueError("lat_deg must be finite and within [-90, 90] deg")
    return np.sin(np.radians(lat))


def climatology_albedo(lat_deg):
    """The zonal-mean albedo of the climatology: a0 + a2 P2(sin latitude).

    Parameters
    ----------
    lat_deg : float or array_like
        Latitude, deg, in [-90, 90].

    Returns
    -------
    ndarray
        Albedo (dimensionless), the shape of ``lat_deg``: 0.229 at the equator, 0.604 at the poles.

    Raises
    ------
    ValueError
        If a latitude is not finite or outside [-90, 90] deg.

    References
    ----------
    Rose, *The Climate Laboratory*, "The one-dimensional diffusive energy balance model"
    (a0 = 0.354, a2 = 0.25); North, Cahalan and Coakley 1981, sec. II.b (the P2 form).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.earth_map import climatology_albedo
    >>> np.round(climatology_albedo([0.0, 45.0, 90.0]), 4).tolist()
    [0.229, 0.4165, 0.604]
    """
    return ALBEDO_A0 + ALBEDO_A2 * _legendre_p2(_sin_latitude(lat_deg))


def climatology_legendre_olr_W_m2(solar_constant_W_m2=SOLAR_CONSTANT_W_M2):
    """The climatology's OLR as Legendre coefficients (P0, P2, P4 of sin latitude), W/m^2.

    The steady state of the annual-mean diffusive energy-balance model,
    ``B T - D d/dx((1 - x^2) dT/dx) = (1 - a(x)) Q(x) - A`` with x = sin(latitude),
    a = a0 + a2 P2 and Q = (S0 / 4)(1 + s2 P2), solved exactly: the absorbed sunlight has modes 0, 2
    and 4 (P2^2 = 1/5 + 2/7 P2 + 18/35 P4), each temperature mode is T_n = H_n / (B + n (n + 1) D)
    (A subtracted from the mode 0), and the OLR is A + B T.

    Parameters
    ----------
    solar_constant_W_m2 : float
        S0, W/m^2 (default :data:`pilsencube.constants.SOLAR_CONSTANT_W_M2`).

    Returns
    -------
    ndarray, shape (3,)
        The OLR's coefficients of P0, P2 and P4, W/m^2. The P0 term is the global mean, equal to
        the global mean of the absorbed sunlight (the model's energy balance).

    Raises
    ------
    ValueError
        If ``solar_constant_W_m2`` is not a positive finite number.

    References
    ----------
    North, Cahalan and Coakley 1981, sec. II.b (the Legendre solution); Rose, *The Climate Laboratory*
    (A, B, D, a0, a2; s2 = -0.48).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.earth_map import climatology_legendre_olr_W_m2
    >>> np.round(climatology_legendre_olr_W_m2(), 2).tolist()  # W/m^2
    [227.97, -63.9, 3.0]
    """
    s0 = float(solar_constant_W_m2)
    if not np.isfinite(s0) or s0 <= 0:
        raise ValueError(f"solar_constant_W_m2 must be a positive finite number, got {solar_constant_W_m2!r}")
    q0, a0, a2, s2 = s0 / 4, ALBEDO_A0, ALBEDO_A2, INSOLATION_S2
    absorbed = q0 * np.array([(1 - a0) - a2 * s2 / 5, (1 - a0) * s2 - a2 - 2 / 7 * a2 * s2, -18 / 35 * a2 * s2])
    b, d = EBM_B_W_M2_K, EBM_D_W_M2_K
    temperature = np.array([(absorbed[0] - EBM_A_W_M2) / b, absorbed[1] / (b + 6 * d), absorbed[2] / (b + 20 * d)])
    return np.array([EBM_A_W_M2 + b * temperature[0], b * temperature[1], b * temperature[2]])


def climatology_olr_W_m2(lat_deg, solar_constant_W_m2=SOLAR_CONSTANT_W_M2):
    """The zonal-mean OLR of the climatology (the energy-balance model's steady state), W/m^2.

    Parameters
    ----------
    lat_deg : float or array_like
        Latitude, deg, in [-90, 90].
    solar_constant_W_m2 : float
        S0, W/m^2.

    Returns
    -------
    ndarray
        OLR, W/m^2, the shape of ``lat_deg`` (:func:`climatology_legendre_olr_W_m2` summed).

    Raises
    ------
    ValueError
        If a latitude is not finite or outside [-90, 90] deg.

    References
    ----------
    North, Cahalan and Coakley 1981, sec. II.b; Rose, *The Climate Laboratory*.

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.earth_map import climatology_olr_W_m2
    >>> np.round(climatology_olr_W_m2([0.0, 90.0]), 1).tolist()  # equator, pole
    [261.0, 167.1]
    """
    x = _sin_latitude(lat_deg)
    c0, c2, c4 = climatology_legendre_olr_W_m2(solar_constant_W_m2)
    return c0 + c2 * _legendre_p2(x) + c4 * _legendre_p4(x)


def map_grid(n_lat, n_lon):
    """The latitudes and longitudes of a map's grid, deg.

    Parameters
    ----------
    n_lat, n_lon : int
        Rows (>= 2: both poles) and columns (>= 1).

    Returns
    -------
    lat_deg : ndarray, shape (n_lat,)
        From -90 to 90 deg, equally spaced.
    lon_deg : ndarray, shape (n_lon,)
        From -180 deg eastwards in steps of 360 / n_lon deg (periodic: 180 deg is -180 deg).

    Raises
    ------
    ValueError
        If ``n_lat < 2`` or ``n_lon < 1``.

    Examples
    --------
    >>> from pilsencube.earth_map import map_grid
    >>> lat, lon = map_grid(3, 4)
    >>> lat.tolist(), lon.tolist()
    ([-90.0, 0.0, 90.0], [-180.0, -90.0, 0.0, 90.0])
    """
    if int(n_lat) != n_lat or int(n_lon) != n_lon or n_lat < 2 or n_lon < 1:
        raise ValueError(f"a map needs n_lat >= 2 rows and n_lon >= 1 columns, got {n_lat} x {n_lon}")
    return np.linspace(-90.0, 90.0, int(n_lat)), -180.0 + 360.0 / int(n_lon) * np.arange(int(n_lon))


def _grid_size(resolution_deg):
    step = float(resolution_deg)
    if not np.isfinite(step) or not 0 < step <= 90:
        raise ValueError(f"resolution_deg must be within (0, 90] deg, got {resolution_deg!r}")
    return int(round(180 / step)) + 1, max(int(round(360 / step)), 1)


def _checked_field(value, name, low, high, shape=None):
    array = as_float_array(value, name)
    if array.ndim != 2 or array.shape[0] < 2 or array.shape[1] < 1:
        raise ValueError(f"{name} must be a 2-D array (n_lat >= 2 rows from -90 to 90 deg, n_lon >= 1 columns "
                         f"from -180 deg eastwards), got shape {array.shape}")
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} has shape {array.shape}, expected {shape} like albedo")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values ({np.count_nonzero(~np.isfinite(array))} cells)")
    if np.any((array < low) | (array > high)):
        raise ValueError(f"{name} must be within [{low:g}, {high:g}], got {array.min():g} to {array.max():g}")
    return array


@dataclass(frozen=True, eq=False)
class EarthMap:
    """The Earth's albedo and outgoing longwave radiation on a latitude x longitude grid.

    Parameters
    ----------
    albedo : array_like, shape (n_lat, n_lon)
        Lambertian albedo of each grid point, in [0, 1]; rows from -90 to 90 deg latitude (equally
        spaced, both poles included), columns from longitude -180 deg eastwards (equally spaced,
        periodic).
    olr_W_m2 : array_like, shape (n_lat, n_lon)
        Outgoing longwave radiation of each grid point, W/m^2, >= 0 (at most that of a 2000 K
        blackbody); the thermopiles see it as a blackbody of the same total exitance,
        ``T = (OLR / sigma)^(1/4)``.
    cloud_fraction : array_like, shape (n_lat, n_lon), optional
        The cloud fraction behind the map (set by :func:`cloudy_map`; for plots), in [0, 1].

    Attributes
    ----------
    lat_deg, lon_deg : ndarray
        The grid (:func:`map_grid`).

    Raises
    ------
    ValueError
        Naming the argument: not a 2-D array of at least 2 x 1, shapes that differ, NaN or infinite
        values, values out of range.

    Examples
    --------
    A user's own map: a bright northern and a dark southern hemisphere, one OLR everywhere.

    >>> import numpy as np
    >>> from pilsencube.earth_map import EarthMap
    >>> albedo = np.where(np.linspace(-90, 90, 19)[:, None] > 0, 0.6, 0.1) * np.ones((19, 36))
    >>> m = EarthMap(albedo=albedo, olr_W_m2=np.full((19, 36), 240.0))
    >>> m.albedo.shape, np.round(m.lookup([45.0, -45.0], [10.0, 10.0])[0], 2).tolist()
    ((19, 36), [0.6, 0.1])
    >>> EarthMap(albedo=albedo, olr_W_m2=np.full((19, 35), 240.0))
    Traceback (most recent call last):
    ...
    ValueError: olr_W_m2 has shape (19, 35), expected (19, 36) like albedo
    """

    albedo: np.ndarray
    olr_W_m2: np.ndarray
    cloud_fraction: np.ndarray | None = None

    def __post_init__(self):
        albedo = _checked_field(self.albedo, "albedo", 0.0, 1.0)
        max_olr = STEFAN_BOLTZMANN_W_M2_K4 * _MAX_TEMPERATURE_K**4
        olr = _checked_field(self.olr_W_m2, "olr_W_m2", 0.0, max_olr, albedo.shape)
        object.__setattr__(self, "albedo", albedo)
        object.__setattr__(self, "olr_W_m2", olr)
        if self.cloud_fraction is not None:
            object.__setattr__(self, "cloud_fraction",
                               _checked_field(self.cloud_fraction, "cloud_fraction", 0.0, 1.0, albedo.shape))
        for name in ("albedo", "olr_W_m2", "cloud_fraction"):
            if getattr(self, name) is not None:
                getattr(self, name).setflags(write=False)

    @property
    def lat_deg(self):
        """Latitudes of the rows, deg, from -90 to 90."""
        return map_grid(*self.albedo.shape)[0]

    @property
    def lon_deg(self):
        """Longitudes of the columns, deg, from -180 eastwards."""
        return map_grid(*self.albedo.shape)[1]

    @cached_property
    def _sources(self):
        """(n_lat, n_lon, 2): the albedo and the thermopile's band radiance (W m^-2 sr^-1) of the OLR."""
        temperature = np.clip((self.olr_W_m2 / STEFAN_BOLTZMANN_W_M2_K4) ** 0.25, 1.0, _MAX_TEMPERATURE_K)
        return np.stack([self.albedo, det.tps_band_radiance(temperature)], axis=-1)

    def lookup(self, lat_deg, lon_deg):
        """The map at ground points, bilinear in latitude and longitude (periodic in longitude).

        Parameters
        ----------
        lat_deg, lon_deg : array_like
            Latitude (deg, in [-90, 90]) and longitude (deg, any: taken modulo 360) of the points,
            broadcast together.

        Returns
        -------
        albedo : ndarray
            Albedo at the points (dimensionless).
        olr_W_m2 : ndarray
            OLR at the points, W/m^2.

        Raises
        ------
        ValueError
            If a latitude is outside [-90, 90] deg or a coordinate is not finite.

        Examples
        --------
        >>> from pilsencube.earth_map import climatology_map
        >>> albedo, olr = climatology_map(resolution_deg=5.0).lookup(0.0, 123.4)
        >>> round(float(albedo), 3), round(float(olr), 1)
        (0.229, 261.0)
        """
        grid = np.stack([self.albedo, self.olr_W_m2], axis=-1)
        values = _bilinear(grid, *_coordinates(lat_deg, lon_deg))
        return values[..., 0], values[..., 1]

    def global_mean(self):
        """Area-weighted global means of the albedo and the OLR (trapezoids in sin latitude).

        Returns
        -------
        albedo : float
            The mean albedo over the sphere's area (not weighted by sunlight).
        olr_W_m2 : float
            The mean OLR, W/m^2.

        Examples
        --------
        >>> from pilsencube.earth_map import climatology_map
        >>> albedo, olr = climatology_map().global_mean()
        >>> round(albedo, 3), round(olr, 1)
        (0.354, 228.0)
        """
        weights = _area_weights(self.albedo.shape[0])
        return (float(weights @ self.albedo.mean(axis=1)), float(weights @ self.olr_W_m2.mean(axis=1)))


def _area_weights(n_lat):
    """Weights of the rows for an area mean: the sphere's area between the midpoints of the rows."""
    lat = np.radians(np.linspace(-90.0, 90.0, n_lat))
    edges = np.sin(np.concatenate([[-np.pi / 2], (lat[1:] + lat[:-1]) / 2, [np.pi / 2]]))
    return np.diff(edges) / 2


def _coordinates(lat_deg, lon_deg):
    lat, lon = np.broadcast_arrays(as_float_array(lat_deg, "lat_deg"), as_float_array(lon_deg, "lon_deg"))
    if not (np.all(np.isfinite(lat)) and np.all(np.isfinite(lon))):
        raise ValueError("lat_deg and lon_deg must be finite")
    if np.any(np.abs(lat) > 90 + 1e-9):
        raise ValueError("lat_deg must be within [-90, 90] deg")
    return lat, lon


def _bilinear(grid, lat_deg, lon_deg):
    """``grid`` (n_lat, n_lon, C) at the points, bilinear, periodic in longitude: (..., C)."""
    n_lat, n_lon = grid.shape[:2]
    row = np.clip((lat_deg + 90.0) / 180.0 * (n_lat - 1), 0.0, n_lat - 1)
    low = np.minimum(row.astype(np.intp), n_lat - 2)
    up = (row - low)[..., None]
    column = (lon_deg + 180.0) % 360.0 / 360.0 * n_lon
    west = np.floor(column)
    east_share = (column - west)[..., None]
    west = west.astype(np.intp) % n_lon
    east = (west + 1) % n_lon
    return ((1 - up) * ((1 - east_share) * grid[low, west] + east_share * grid[low, east])
            + up * ((1 - east_share) * grid[low + 1, west] + east_share * grid[low + 1, east]))


def uniform_map(albedo=EARTH_ALBEDO, earth_temperature_K=EARTH_TEMPERATURE_K):
    """Today's uniform Earth as a map: one albedo, the OLR of one blackbody temperature.

    Parameters
    ----------
    albedo : float
        Albedo, in [0, 1] (default 0.30).
    earth_temperature_K : float
        Temperature, K, in [1, 2000] (default 288 K): OLR = sigma T^4.

    Returns
    -------
    EarthMap
        A 2 x 1 map (the poles; looked up, the same value everywhere).

    Raises
    ------
    ValueError
        If a value is out of range.

    Examples
    --------
    >>> from pilsencube.earth_map import uniform_map
    >>> m = uniform_map()
    >>> m.albedo.tolist(), round(float(m.olr_W_m2[0, 0]), 1)
    ([[0.3], [0.3]], 390.1)
    """
    temperature = float(earth_temperature_K)
    if not 1.0 <= temperature <= _MAX_TEMPERATURE_K:
        raise ValueError(f"earth_temperature_K must be within 1-2000 K, got {earth_temperature_K!r}")
    return EarthMap(albedo=np.full((2, 1), float(albedo)),
                    olr_W_m2=np.full((2, 1), STEFAN_BOLTZMANN_W_M2_K4 * temperature**4))


def climatology_map(resolution_deg=MAP_RESOLUTION_DEG, solar_constant_W_m2=SOLAR_CONSTANT_W_M2):
    """The zonal-mean climatology as a map: :func:`climatology_albedo` and :func:`climatology_olr_W_m2`.

    Parameters
    ----------
    resolution_deg : float
        Grid step, deg, in (0, 90] (default 1 deg: 181 x 360).
    solar_constant_W_m2 : float
        S0 for the energy-balance model's insolation, W/m^2.

    Returns
    -------
    EarthMap
        The same value along every circle of latitude.

    Raises
    ------
    ValueError
        If ``resolution_deg`` is out of range.

    References
    ----------
    North, Cahalan and Coakley 1981, sec. II.b; Rose, *The Climate Laboratory*.

    Examples
    --------
    >>> from pilsencube.earth_map import climatology_map
    >>> m = climatology_map(resolution_deg=10.0)
    >>> m.albedo.shape, round(float(m.albedo[0, 0]), 3), round(float(m.olr_W_m2[9, 0]), 1)
    ((19, 36), 0.604, 261.0)
    """
    n_lat, n_lon = _grid_size(resolution_deg)
    lat = map_grid(n_lat, n_lon)[0]
    ones = np.ones((1, n_lon))
    return EarthMap(albedo=climatology_albedo(lat)[:, None] * ones,
                    olr_W_m2=climatology_olr_W_m2(lat, solar_constant_W_m2)[:, None] * ones)


def _generator(seed):
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None or isinstance(seed, (bool, float)) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed must be an int or a numpy.random.Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def _positive(value, name):
    number = float(value)
    if not np.isfinite(number) or number <= 0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return number


def gaussian_field(lat_deg, lon_deg, correlation_km, seed, n_features=FIELD_FEATURES):
    """A zero-mean, unit-variance Gaussian random field on the Earth, spatially correlated.

    The correlation of two points a chord distance d apart (the straight line through the Earth) is
    ``exp(-d^2 / (2 L^2))``, L the correlation length: a Gaussian covariance in space restricted to
    the sphere, so isotropic on it. Drawn as random Fourier features: ``sqrt(2 / K) sum_k cos(w_k . x
    + phi_k)``, w_k normal with standard deviation 1 / L per axis, phi_k uniform; it has that
    covariance exactly in expectation and is close to Gaussian for K in the hundreds. Any points, any
    resolution: the same seed gives the same field wherever it is evaluated.

    Parameters
    ----------
    lat_deg, lon_deg : array_like
        Points (deg), broadcast together.
    correlation_km : float
        L, km (> 0).
    seed : int or numpy.random.Generator
        The draws.
    n_features : int
        K, the number of cosines.

    Returns
    -------
    ndarray
        The field at the points (dimensionless), their broadcast shape.

    Raises
    ------
    ValueError
        If ``correlation_km`` is not positive, ``n_features`` not a positive integer, a latitude out
        of [-90, 90] deg or ``seed`` neither an int nor a Generator.

    References
    ----------
    Rahimi and Recht 2007, "Random features for large-scale kernel machines" (NIPS 20).

    Examples
    --------
    >>> import numpy as np
    >>> from pilsencube.earth_map import gaussian_field
    >>> g = gaussian_field([0.0, 0.0, 60.0], [0.0, 0.1, 0.0], 1000.0, seed=1)
    >>> g.shape, bool(abs(g[0] - g[1]) < 0.05), bool(np.all(np.abs(g) < 5))  # 11 km apart: alike
    ((3,), True, True)
    """
    length = _positive(correlation_km, "correlation_km")
    if int(n_features) != n_features or n_features < 1:
        raise ValueError(f"n_features must be a positive integer, got {n_features!r}")
    rng = _generator(seed)
    lat, lon = _coordinates(lat_deg, lon_deg)
    phi, lam = np.radians(lat), np.radians(lon)
    points = _EARTH_RADIUS_KM * np.stack([np.cos(phi) * np.cos(lam), np.cos(phi) * np.sin(lam), np.sin(phi)], -1)
    frequencies = rng.standard_normal((int(n_features), 3)) / length
    phases = rng.uniform(0.0, 2 * np.pi, int(n_features))
    flat = points.reshape(-1, 3)
    field = np.zeros(flat.shape[0])
    # Blocks of features bound the memory (points x features); the sum is the same.
    for start in range(0, int(n_features), 64):
        field += np.cos(flat @ frequencies[start:start + 64].T + phases[start:start + 64]).sum(axis=-1)
    return (np.sqrt(2.0 / n_features) * field).reshape(lat.shape)


def cloudy_map(seed, base=None, correlation_km=CLOUD_CORRELATION_KM, cloud_fraction=CLOUD_FRACTION,
               sharpness=CLOUD_SHARPNESS, albedo_contrast=CLOUD_ALBEDO_CONTRAST,
               olr_contrast_W_m2=CLOUD_OLR_CONTRAST_W_M2, resolution_deg=MAP_RESOLUTION_DEG):
    """A seeded, spatially correlated cloud field on top of a map.

    The Gaussian field g of :func:`gaussian_field` becomes a cloud fraction
    ``c = Phi(mu + s g)`` (Phi the normal distribution function, s the sharpness: 0 a uniform haze,
    large s sharp-edged clouds), with ``mu = Phi^-1(c_mean) sqrt(1 + s^2)`` so that its mean is
    exactly ``c_mean`` at every point (over the seeds). The cloud adds to the base map's albedo
    and, a colder top, takes from its OLR in proportion to its departure from the mean:
    ``albedo = base + contrast (c - c_mean)`` (clipped to [0, 1]) and ``OLR = base - contrast (c -
    c_mean)`` (clipped at 0): the base map stays the mean of the cloudy ones. The default contrasts
    are illustrative, not fitted: with them the climatology's cloudy maps span about 0.06-0.7 in
    albedo and 150-300 W/m^2 in OLR, the real Earth's ranges.

    Parameters
    ----------
    seed : int or numpy.random.Generator
        The draws (the same seed, the same clouds).
    base : EarthMap, optional
        The map under the clouds (default: :func:`climatology_map` at ``resolution_deg``); the clouds
        are drawn on its grid.
    correlation_km : float
        The field's correlation length L, km (default 1000 km, a synoptic weather system).
    cloud_fraction : float
        The mean cloud fraction, in (0, 1) (default 0.67, about two thirds of the Earth).
    sharpness : float
        s, >= 0.
    albedo_contrast : float
        The albedo's change from clear (c = 0) to overcast (c = 1), >= 0.
    olr_contrast_W_m2 : float
        The OLR's drop from clear to overcast, W/m^2, >= 0.
    resolution_deg : float
        Grid step of the default base map, deg.

    Returns
    -------
    EarthMap
        With ``cloud_fraction`` set.

    Raises
    ------
    ValueError
        Naming the argument: a ``base`` that is not an EarthMap, a fraction outside (0, 1), a
        negative sharpness or contrast, a correlation length that is not positive.

    Examples
    --------
    >>> from pilsencube.earth_map import cloudy_map
    >>> m = cloudy_map(seed=3, resolution_deg=5.0)
    >>> m.albedo.shape, bool(m.albedo.min() < 0.15 < 0.6 < m.albedo.max())
    ((37, 72), True)
    >>> bool((cloudy_map(seed=3, resolution_deg=5.0).albedo == m.albedo).all())  # the seed's clouds
    True
    """
    base = climatology_map(resolution_deg) if base is None else base
    if not isinstance(base, EarthMap):
        raise ValueError(f"base must be an EarthMap, got {type(base).__name__}")
    mean = float(cloud_fraction)
    if not 0 < mean < 1:
        raise ValueError(f"cloud_fraction must be within (0, 1), got {cloud_fraction!r}")
    for name, value in (("sharpness", sharpness), ("albedo_contrast", albedo_contrast),
                        ("olr_contrast_W_m2", olr_contrast_W_m2)):
        if not np.isfinite(float(value)) or float(value) < 0:
            raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    # The field on a grid fine enough for its correlation length (and no finer than the map's),
    # interpolated onto the map's grid.
    step = max(180.0 / (base.albedo.shape[0] - 1),
               np.degrees(FIELD_STEP_PER_CORRELATION * _positive(correlation_km, "correlation_km") / _EARTH_RADIUS_KM))
    n_lat, n_lon = _grid_size(min(step, 90.0))
    lat, lon = np.meshgrid(*map_grid(n_lat, n_lon), indexing="ij")
    coarse = gaussian_field(lat, lon, correlation_km, seed)
    lat, lon = np.meshgrid(base.lat_deg, base.lon_deg, indexing="ij")
    field = _bilinear(coarse[..., None], lat, lon)[..., 0]
    s = float(sharpness)
    cloud = ndtr(ndtri(mean) * np.sqrt(1 + s**2) + s * field)
    departure = cloud - mean
    return EarthMap(albedo=np.clip(base.albedo + float(albedo_contrast) * departure, 0.0, 1.0),
                    olr_W_m2=np.clip(base.olr_W_m2 - float(olr_contrast_W_m2) * departure, 0.0, None),
                    cloud_fraction=cloud)


def ground_points(scene, directions):
    """Latitude and longitude of the ground point seen along each direction from the cube, deg.

    Parameters
    ----------
    scene : pilsencube.Scene
        Batch shape ``S``, with its geography (``earth_fixed``).
    directions : array_like, shape S + (M, 3)
        Unit vectors from the cube, body frame (e.g. a cap quadrature's nodes); a direction that
        misses the Earth is taken to the limb point nearest it.

    Returns
    -------
    lat_deg, lon_deg : ndarray, shape S + (M,)
        Geocentric latitude in [-90, 90] and longitude in [-180, 180), deg.

    Raises
    ------
    ValueError
        If the scene has no geography (``earth_fixed`` is None).

    Examples
    --------
    Straight down from a cube whose body frame is the Earth-fixed one, above (lat 0, lon 90 deg):

    >>> import numpy as np
    >>> from pilsencube import Scene
    >>> from pilsencube.earth_map import ground_points
    >>> scene = Scene(sun=[1.0, 0.0, 0.0], nadir=[0.0, -1.0, 0.0], earth_fixed=np.eye(3))
    >>> lat, lon = ground_points(scene, [[0.0, -1.0, 0.0]])
    >>> round(float(lat[0]), 6) + 0.0, round(float(lon[0]), 6)
    (0.0, 90.0)
    """
    if getattr(scene, "earth_fixed", None) is None:
        raise ValueError("the scene has no geography (Scene.earth_fixed is None): an Earth map needs it "
                         "(pilsencube.orbit.body_scenes fills it)")
    d = np.asarray(directions, dtype=float)
    radius = EARTH_RADIUS_M + 1e3 * scene.altitude_km[..., None, None]  # S + (1, 1)
    position = -radius * scene.nadir[..., None, :]  # the cube from the Earth's centre, body frame
    along = np.sum(position * d, axis=-1, keepdims=True)
    reach = -along - np.sqrt(np.clip(along**2 - (radius**2 - EARTH_RADIUS_M**2), 0.0, None))
    ground = position + reach * d  # S + (M, 3), m
    fixed = ground @ np.swapaxes(scene.earth_fixed, -1, -2)  # earth_fixed @ g for every node
    lat = np.degrees(np.arcsin(np.clip(fixed[..., 2] / np.linalg.norm(fixed, axis=-1), -1.0, 1.0)))
    lon = (np.degrees(np.arctan2(fixed[..., 1], fixed[..., 0])) + 180.0) % 360.0 - 180.0
    return lat, lon


def map_cap_integrals(scene, earth_map, table, rule="azimuthal"):
    """The visible cap integrated against each face's angular responses, over a map.

    The mapped counterpart of :func:`pilsencube.earth.cap_integrals`, on the same nodes (those of
    :func:`pilsencube.earth.cap_quadrature` with the same ``rule``): every node carries the map's albedo
    and OLR at its ground point.

    Parameters
    ----------
    scene : pilsencube.Scene
        Batch shape ``S``, with its geography (``earth_fixed``).
    earth_map : EarthMap
        The map.
    table : ndarray, shape (K + 1, D)
        Angular responses (:func:`pilsencube.earth.response_table`).
    rule : {"azimuthal", "split"}
        :func:`pilsencube.earth.cap_quadrature`'s rule (the default: the one :func:`pilsencube.simulate`
        integrates the uniform Earth with).

    Returns
    -------
    ndarray, shape (D, 3) + S + (6,)
        Index 0 of the second axis: ``sum w_sr a max(cos sz, 0) g(n . d)``, sr (times E / pi: the
        albedo's radiance); index 1: ``sum w_sr L_tps g(n . d)``, L_tps the thermopile's band
        radiance of the OLR's blackbody, W m^-2 (per unit response); index 2: ``sum w_sr g(n . d)``,
        the Earth's disk, sr.

    Raises
    ------
    ValueError
        If ``earth_map`` is not an EarthMap or the scene has no geography.

    Examples
    --------
    The uniform map is the uniform Earth: face 6 looking down, the Sun 36.9 deg from the zenith.

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.earth_map import map_cap_integrals, uniform_map
    >>> scene = pc.Scene(sun=[0.0, 0.6, 0.8], nadir=[0.0, 0.0, -1.0], earth_fixed=np.eye(3))
    >>> kernels = map_cap_integrals(scene, uniform_map(), pc.earth.response_table([lambda c: c]))
    >>> kernels.shape, round(float(kernels[0, 0, 5] / 0.3), 2), round(float(kernels[0, 2, 5]), 2)  # sr
    ((1, 3, 6), 2.08, 2.62)
    """
    cap = cap_quadrature(scene.sun, scene.nadir, scene.altitude_km, rule=rule)
    albedo, radiance = map_at_nodes(scene, earth_map, cap)
    lit = np.clip(cap.cos_solar_zenith, 0.0, None)
    return face_kernels(cap, table, [albedo * lit, radiance, np.ones_like(lit)])


def map_at_nodes(scene, earth_map, cap):
    """The map's albedo and the thermopile's band radiance of its OLR at each node of a cap quadrature.

    Parameters
    ----------
    scene : pilsencube.Scene
        Batch shape ``S``, with its geography (``earth_fixed``).
    earth_map : EarthMap
        The map.
    cap : pilsencube.earth.CapQuadrature
        Nodes of :func:`pilsencube.earth.cap_quadrature` for ``scene``, M of them.

    Returns
    -------
    albedo : ndarray, shape S + (M,)
        The albedo at each node's ground point (bilinear, :meth:`EarthMap.lookup`), dimensionless.
    band_radiance : ndarray, shape S + (M,)
        The thermopile's band radiance of a blackbody of the node's OLR, W m^-2 sr^-1.

    Raises
    ------
    ValueError
        If ``earth_map`` is not an EarthMap or the scene has no geography.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.earth_map import map_at_nodes, uniform_map
    >>> scene = pc.Scene(sun=[0.0, 0.6, 0.8], nadir=[0.0, 0.0, -1.0], earth_fixed=np.eye(3))
    >>> cap = pc.earth.cap_quadrature(scene.sun, scene.nadir, scene.altitude_km)
    >>> albedo, radiance = map_at_nodes(scene, uniform_map(albedo=0.25), cap)
    >>> albedo.shape, float(albedo.min()), float(albedo.max())
    ((96,), 0.25, 0.25)
    """
    if not isinstance(earth_map, EarthMap):
        raise ValueError(f"earth_map must be a pilsencube.earth_map.EarthMap, got {type(earth_map).__name__}")
    values = _bilinear(earth_map._sources, *ground_points(scene, cap.directions))
    return values[..., 0], values[..., 1]


def albedo_irradiance_W_m2(scene, earth_map, solar_constant_W_m2=None):
    """Sunlight the mapped Earth reflects onto each face of the cube (a cosine receiver), W/m^2.

    :func:`pilsencube.earth.albedo_irradiance_W_m2` (physical model) over a map: each ground point
    the face sees reflects with the map's albedo there.

    Parameters
    ----------
    scene : pilsencube.Scene
        Batch shape ``S``, with its geography (``earth_fixed``).
    earth_map : EarthMap
        The map.
    solar_constant_W_m2 : float, optional
        Solar irradiance at the Earth, W/m^2 (default :data:`pilsencube.constants.SOLAR_CONSTANT_W_M2`).

    Returns
    -------
    ndarray, shape S + (6,)
        Irradiance on faces 1 ... 6, W/m^2.

    Raises
    ------
    ValueError
        If ``earth_map`` is not an EarthMap or the scene has no geography.

    Examples
    --------
    Over the equator at noon, the bright northern hemisphere of a map lights face 5 (+Z, looking
    north) more than face 6 (-Z) sees of the dark south:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube.earth_map import EarthMap, albedo_irradiance_W_m2
    >>> north = np.where(np.linspace(-90, 90, 91) > 0, 0.6, 0.1)[:, None] * np.ones((1, 180))
    >>> m = EarthMap(albedo=north, olr_W_m2=np.full(north.shape, 240.0))
    >>> scene = pc.Scene(sun=[1.0, 0.0, 0.0], nadir=[-1.0, 0.0, 0.0], earth_fixed=np.eye(3))
    >>> e = albedo_irradiance_W_m2(scene, m)
    >>> e.shape, bool(e[4] > 3 * e[5])
    ((6,), True)
    """
    s0 = SOLAR_CONSTANT_W_M2 if solar_constant_W_m2 is None else float(solar_constant_W_m2)
    return s0 / np.pi * map_cap_integrals(scene, earth_map, _COSINE_TABLE)[0, 0]


def reference_cap_irradiance(sun, nadir, altitude_km, albedo=EARTH_ALBEDO, solar_constant_W_m2=None,
                             points_log2=16, seed=0, sunlit=True):
    """An independent reference for the albedo on the cube's faces: a quasi-Monte Carlo over the cap, W/m^2.

    A uniform Lambertian sphere (radius :data:`pilsencube.constants.EARTH_RADIUS_M`) seen from the
    altitude: the irradiance on a cosine plate of normal n is ``a S / pi`` times the integral over the
    visible ground of ``max(s . p, 0) max(n . d, 0) cos(e) / r^2 dA`` (p the ground point's outward
    normal, s the Sun, d the unit vector from the cube to the point, r its distance, e the emission
    angle). The points are a scrambled Sobol sequence uniform in area over the visible cap (the cosine
    of the Earth central angle and the azimuth about the sub-cube point), the same for every scene. It
    shares nothing with :func:`pilsencube.earth.cap_quadrature` (no nodes, no terminator, no split
    at the faces' horizons), so it can score that quadrature; its own error falls as the points grow
    (2^16 points: a few hundredths of a per cent on a face that sees most of the lit cap).

    Parameters
    ----------
    sun, nadir : array_like, shape (K, 3) or (3,)
        Unit vectors to the Sun and to the Earth's centre, body frame.
    altitude_km : float or array_like, shape (K,)
        Altitude, km (> 0).
    albedo : float
        The Earth's albedo (dimensionless).
    solar_constant_W_m2 : float, optional
        Solar irradiance at the Earth, W/m^2 (default :data:`pilsencube.constants.SOLAR_CONSTANT_W_M2`).
    points_log2 : int
        log2 of the number of points (16: 65 536).
    seed : int
        The Sobol scrambling seed (two seeds differ by the reference's own error).
    sunlit : bool
        False: every visible point at the radiance ``a S / pi`` whatever the Sun (a fully lit Earth;
        a face looking at nadir then receives ``a S (R / (R + h))^2``, the closed-form view factor).

    Returns
    -------
    ndarray, shape (K, 6) or (6,)
        Irradiance on faces 1 ... 6, W/m^2.

    Raises
    ------
    ValueError
        If an altitude is not positive or ``points_log2`` is not an integer in [4, 22].

    Examples
    --------
    The fully lit Earth under face 6 (looking down) from 600 km: the view factor's closed form.

    >>> import numpy as np
    >>> from pilsencube.earth_map import reference_cap_irradiance
    >>> e = reference_cap_irradiance([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], 600.0, sunlit=False)
    >>> closed = 0.3 * 1361.0 * (6371.0 / 6971.0) ** 2
    >>> round(float(e[5]), 1), round(closed, 1)  # W/m^2
    (341.0, 341.0)
    """
    from scipy.stats import qmc

    single = np.ndim(sun) == 1
    sun = np.atleast_2d(np.asarray(sun, dtype=float))
    nadir = np.atleast_2d(np.asarray(nadir, dtype=float))
    sun, nadir = np.broadcast_arrays(sun, nadir)
    height = np.broadcast_to(np.asarray(altitude_km, dtype=float), sun.shape[:1])
    if not np.all(np.isfinite(height)) or np.any(height <= 0):
        raise ValueError("altitude_km must be positive and finite")
    if int(points_log2) != points_log2 or not 4 <= points_log2 <= 22:
        raise ValueError(f"points_log2 must be an integer in [4, 22], got {points_log2!r}")
    s0 = SOLAR_CONSTANT_W_M2 if solar_constant_W_m2 is None else float(solar_constant_W_m2)
    # Each scene's ground frame (rows e1, e2, up), up = -nadir: the cube at (0, 0, H) in Earth radii.
    up = -nadir / np.linalg.norm(nadir, axis=-1, keepdims=True)
    helper = np.eye(3)[np.argmin(np.abs(up), axis=-1)]
    e1 = np.cross(up, helper)
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    frame = np.stack([e1, np.cross(up, e1), up], axis=-2)  # (K, 3, 3)
    sun_local = np.einsum("kij,kj->ki", frame, sun / np.linalg.norm(sun, axis=-1, keepdims=True))
    normals_local = np.einsum("kij,fj->kfi", frame, np.asarray(FACE_NORMALS, dtype=float))  # (K, 6, 3)
    h_ratio = 1.0 + height / _EARTH_RADIUS_KM  # (K,)
    cos_limb = 1.0 / h_ratio
    points = qmc.Sobol(d=2, scramble=True, seed=seed).random_base2(m=int(points_log2))
    total = np.zeros((len(sun), 6))
    for start in range(0, len(points), 4096):  # chunks of points (bounds the memory)
        t = points[start:start + 4096]
        u = cos_limb[:, None] + (1.0 - cos_limb[:, None]) * t[None, :, 0]  # (K, n): cos central angle
        psi = 2 * np.pi * t[None, :, 1]
        sin_g = np.sqrt(np.clip(1.0 - u**2, 0.0, None))
        p = np.stack([sin_g * np.cos(psi), sin_g * np.sin(psi), u], axis=-1)  # (K, n, 3)
        v = p - np.stack([np.zeros_like(h_ratio), np.zeros_like(h_ratio), h_ratio], axis=-1)[:, None, :]
        r = np.linalg.norm(v, axis=-1)
        density = np.clip(h_ratio[:, None] * u - 1.0, 0.0, None) / r**3  # cos(e) / r^2, unit sphere
        if sunlit:
            density = density * np.clip(np.einsum("kni,ki->kn", p, sun_local), 0.0, None)
        cosines = np.clip((v / r[..., None]) @ np.swapaxes(normals_local, -1, -2), 0.0, None)
        total += (density[:, None, :] @ cosines)[:, 0]
    area = (1.0 - cos_limb) * 2 * np.pi / len(points)  # sr of the unit sphere per point
    irradiance = float(albedo) * s0 / np.pi * area[:, None] * total
    return irradiance[0] if single else irradiance


@dataclass(frozen=True, eq=False)
class MappedComparison:
    """One batch of scenes read over a mapped Earth and over the uniform one (:func:`compare_earths`).

    Attributes
    ----------
    lat_deg, lon_deg : ndarray, shape (N,)
        The sub-satellite point of each scene (geocentric latitude, longitude), deg.
    albedo_uniform_A, albedo_mapped_A : ndarray, shape (N, 6)
        The BPW 21's albedo photocurrents of faces 1-6 (the Sun's direct light left out), A, over each Earth.
    sun_error_deg, earth_error_deg : dict of str to (ndarray, ndarray)
        Per estimator: its error over the uniform and over the mapped Earth, deg, shape (N,) each (NaN
        where it reports no direction).
    sun_sigma_deg, earth_sigma_deg : dict of str to (ndarray, ndarray)
        The same for its reported 1-sigma, deg (absent for an estimator that reports none).

    Examples
    --------
    See :func:`compare_earths`.
    """

    lat_deg: np.ndarray
    lon_deg: np.ndarray
    albedo_uniform_A: np.ndarray
    albedo_mapped_A: np.ndarray
    sun_error_deg: dict = field(default_factory=dict)
    earth_error_deg: dict = field(default_factory=dict)
    sun_sigma_deg: dict = field(default_factory=dict)
    earth_sigma_deg: dict = field(default_factory=dict)


def compare_earths(scenes, earth_map, estimators, simulate, noise=None, seed=0):
    """Read a batch of scenes over a mapped Earth and over the uniform one, and estimate from both.

    The truth's readings are made twice with the same noise draws: over the scenes' uniform Earth
    (their ``albedo`` and ``earth_temperature_K``) and over ``earth_map``; every estimator sees both
    and assumes whatever it is told (typically the uniform Earth). The forward model and the
    estimators come in as functions, so this module stays below them (:mod:`pilsencube.scene`,
    :mod:`pilsencube.attitude`).

    Parameters
    ----------
    scenes : pilsencube.Scene
        Batch shape (N,), with its geography (e.g. :func:`pilsencube.orbit.body_scenes`).
    earth_map : EarthMap
        The mapped Earth.
    estimators : dict of str to callable
        Name -> function of a :class:`pilsencube.Readings` returning an Estimate (``sun_vector``,
        ``earth_vector``, optionally ``sun_sigma_deg`` and ``earth_sigma_deg``), e.g.
        ``lambda r: pilsencube.estimate(r, method="vector")``.
    simulate : callable
        :func:`pilsencube.simulate`.
    noise : pilsencube.electronics.Electronics, optional
        The circuit the readings go through (None: ideal readings).
    seed : int
        Seed of the noise draws (the same for both Earths).

    Returns
    -------
    MappedComparison
        Per scene: the sub-satellite point, the albedo currents over both Earths, each estimator's
        errors (and 1-sigma) over both.

    Raises
    ------
    ValueError
        If ``scenes`` has no geography or is not one-dimensional, or ``earth_map`` is not an EarthMap.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> from pilsencube import orbit
    >>> from pilsencube.earth_map import climatology_map, compare_earths
    >>> o = orbit.CircularOrbit(600.0, 97.8, 30.0, np.datetime64("2026-03-01"))
    >>> scenes = orbit.body_scenes(o, orbit.nadir_pointing, orbit.time_range(o.epoch, 600.0, 60.0))
    >>> out = compare_earths(scenes, climatology_map(resolution_deg=5.0),
    ...                      {"vector": lambda r: pc.estimate(r, method="vector")}, pc.simulate)
    >>> out.albedo_mapped_A.shape, sorted(out.sun_error_deg)
    ((10, 6), ['vector'])
    """
    if not isinstance(earth_map, EarthMap):
        raise ValueError(f"earth_map must be a pilsencube.earth_map.EarthMap, got {type(earth_map).__name__}")
    if getattr(scenes, "earth_fixed", None) is None or len(scenes.shape) != 1:
        raise ValueError("scenes must be a one-dimensional batch with its geography (orbit.body_scenes)")
    lat, lon = ground_points(scenes, scenes.nadir[:, None, :])
    earths = {"uniform": {}, "mapped": {"earth_map": earth_map}}
    readings = {name: simulate(scenes, noise=noise, rng=None if noise is None else np.random.default_rng(seed), **kw)
                for name, kw in earths.items()}
    albedo = {name: simulate(scenes, sun_direct=False, **kw).bpw_A for name, kw in earths.items()}
    out = MappedComparison(lat[:, 0], lon[:, 0], albedo["uniform"], albedo["mapped"])
    for name, estimate in estimators.items():
        found = [estimate(readings[earth]) for earth in earths]
        out.sun_error_deg[name] = tuple(angle_between_deg(e.sun_vector, scenes.sun) for e in found)
        out.earth_error_deg[name] = tuple(angle_between_deg(e.earth_vector, scenes.nadir) for e in found)
        for body, sigmas in (("sun", out.sun_sigma_deg), ("earth", out.earth_sigma_deg)):
            if getattr(found[0], f"{body}_sigma_deg", None) is not None:
                sigmas[name] = tuple(np.asarray(getattr(e, f"{body}_sigma_deg"), dtype=float) for e in found)
    return out



@dataclass(frozen=True)
class EarthSpread:
    """How far the Earth a cube sees may be from a uniform one: a spatially correlated albedo and OLR.

    The statistics of an unknown map, for an estimator that assumes a uniform Earth (maximum likelihood,
    ``pilsencube.estimate(..., method="ml", earth_spread=...)``): about the uniform Earth's albedo and
    OLR, the map departs at each ground point by a zero-mean Gaussian field of rms ``albedo_rms`` and
    ``olr_rms_W_m2``, correlated between two ground points a chord distance d apart as
    ``exp(-d^2 / (2 L^2))`` (:func:`gaussian_field`'s covariance), the albedo and OLR departures at one
    point correlated by ``albedo_olr_correlation`` (-1 for clouds, which brighten the albedo and lower
    the OLR together). The readings' covariance it adds is :func:`pilsencube.likelihood.earth_covariance`.

    Independent spreads add (``EarthSpread.of_clouds() + EarthSpread.of_climatology()``): the map is then
    the sum of independent fields, and their covariances add. The sum is one EarthSpread whose own
    fields are the first part's; ``parts`` lists them all.

    ``gradient=True`` makes a part a plane instead: the departure ``g . x``, x the ground point's offset
    from the point below the cube along the local horizontal, in Earth radii, g a Gaussian 2-vector of
    rms ``albedo_rms`` (and ``olr_rms_W_m2``) per axis, per Earth radius (``correlation_km`` unused). With
    an rms far beyond what the readings leave of g (:meth:`fitted_gradient`), it is a gradient fitted with
    the directions: for the linearised fit, least squares with g free gives the directions and their
    covariance of the fit with this covariance added as its rms grows without bound (a flat prior).

    Parameters
    ----------
    albedo_rms : float, default 0.09
        Rms of the albedo's departure (dimensionless, >= 0).
    olr_rms_W_m2 : float, default 21.5
        Rms of the outgoing longwave radiation's departure, W/m^2 (>= 0).
    correlation_km : float, default 1000.0
        The correlation length L, km (> 0).
    albedo_olr_correlation : float, default -1.0
        Correlation of the albedo's and the OLR's departures at one point, in [-1, 1].
    gradient : bool, default False
        A plane across the cap instead of a correlated field (rms per axis per Earth radius).
    also : tuple of EarthSpread, default ()
        Further independent spreads added to this one (what ``+`` fills; each without ``also`` of its own).

    Examples
    --------
    The defaults are :func:`cloudy_map`'s clouds (:meth:`of_clouds`); a spread of zero is the uniform Earth:

    >>> from pilsencube.earth_map import EarthSpread
    >>> spread = EarthSpread.of_clouds()
    >>> round(spread.albedo_rms, 3), round(spread.olr_rms_W_m2, 1), spread.correlation_km
    (0.09, 21.5, 1000.0)
    >>> EarthSpread(0.0, 0.0).is_zero
    True

    The clouds and the climatology's large-scale variation together:

    >>> both = EarthSpread.of_clouds() + EarthSpread.of_climatology()
    >>> [round(part.correlation_km) for part in both.parts]  # km
    [1000, 3678]
    """

    albedo_rms: float = 0.09
    olr_rms_W_m2: float = 21.5
    correlation_km: float = CLOUD_CORRELATION_KM
    albedo_olr_correlation: float = -1.0
    gradient: bool = False
    also: tuple = ()

    def __post_init__(self):
        if not isinstance(self.also, tuple) or not all(isinstance(p, EarthSpread) and not p.also for p in self.also):
            raise ValueError("also must be a tuple of EarthSpread, each without parts of its own (use +)")
        for name in ("albedo_rms", "olr_rms_W_m2"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be a finite number >= 0, got {getattr(self, name)!r}")
        _positive(self.correlation_km, "correlation_km")
        if not -1.0 <= float(self.albedo_olr_correlation) <= 1.0:
            raise ValueError(f"albedo_olr_correlation must be within [-1, 1], got {self.albedo_olr_correlation!r}")

    @property
    def is_zero(self):
        """True when neither the albedo nor the OLR departs, in any part: the uniform Earth."""
        return all(float(p.albedo_rms) == 0.0 and float(p.olr_rms_W_m2) == 0.0 for p in self.parts)

    @property
    def parts(self):
        """The independent spreads this one is the sum of: itself (without ``also``), then ``also``."""
        own = self if not self.also else EarthSpread(self.albedo_rms, self.olr_rms_W_m2, self.correlation_km,
                                                     self.albedo_olr_correlation, self.gradient)
        return (own,) + self.also

    def __add__(self, other):
        if not isinstance(other, EarthSpread):
            return NotImplemented
        first, *rest = self.parts
        return EarthSpread(first.albedo_rms, first.olr_rms_W_m2, first.correlation_km, first.albedo_olr_correlation,
                           first.gradient, also=tuple(rest) + other.parts)

    @classmethod
    def of_clouds(cls, correlation_km=CLOUD_CORRELATION_KM, cloud_fraction=CLOUD_FRACTION, sharpness=CLOUD_SHARPNESS,
                  albedo_contrast=CLOUD_ALBEDO_CONTRAST, olr_contrast_W_m2=CLOUD_OLR_CONTRAST_W_M2):
        """The spread of :func:`cloudy_map`'s clouds with the same parameters (their albedo and OLR rms).

        The cloud fraction ``Phi(mu + s g)`` of a unit Gaussian g has the rms computed here by
        Gauss-Hermite quadrature; the albedo and OLR depart by the contrasts times it, oppositely
        (correlation -1); the correlation length is the field's (the cloud fraction's own correlation is
        a little shorter: 0.86 where the field's is 0.9, at s = 2).

        Parameters
        ----------
        correlation_km, cloud_fraction, sharpness, albedo_contrast, olr_contrast_W_m2
            As :func:`cloudy_map` takes them (km, 1, 1, 1, W/m^2).

        Returns
        -------
        EarthSpread

        Raises
        ------
        ValueError
            If ``cloud_fraction`` is not within (0, 1), or the spread it gives is not valid (a negative
            contrast, a correlation length that is not positive).

        Examples
        --------
        Sharper clouds scatter the albedo more; half as much contrast, half the rms:

        >>> from pilsencube.earth_map import EarthSpread
        >>> round(EarthSpread.of_clouds(sharpness=4.0).albedo_rms, 3)
        0.104
        >>> round(EarthSpread.of_clouds(albedo_contrast=0.125).albedo_rms, 3)
        0.045
        """
        mean = float(cloud_fraction)
        if not 0 < mean < 1:
            raise ValueError(f"cloud_fraction must be within (0, 1), got {cloud_fraction!r}")
        s = float(sharpness)
        nodes, weights = np.polynomial.hermite_e.hermegauss(64)
        cloud = ndtr(ndtri(mean) * np.sqrt(1 + s**2) + s * nodes)
        weights = weights / weights.sum()
        rms = float(np.sqrt(np.sum(weights * (cloud - np.sum(weights * cloud)) ** 2)))
        return cls(albedo_rms=float(albedo_contrast) * rms, olr_rms_W_m2=float(olr_contrast_W_m2) * rms,
                   correlation_km=float(correlation_km), albedo_olr_correlation=-1.0)

    @classmethod
    def of_climatology(cls, solar_constant_W_m2=SOLAR_CONSTANT_W_M2):
        """The climatology's large-scale variation as a spread: its zonal albedo and OLR at an unknown place.

        An estimator that does not know where the cube is, nor where the poles lie in its body frame, sees
        the climatology (:func:`climatology_albedo`, :func:`climatology_olr_W_m2`) as a field of unknown
        orientation: the Gaussian field whose variance and mean squared gradient over the sphere are the
        climatology's. For a zonal field ``sum_l c_l P_l(sin latitude)`` the variance is
        ``sum c_l^2 / (2l + 1)`` and the mean squared gradient ``sum c_l^2 l (l + 1) / (2l + 1) / R^2``;
        a Gaussian field of rms sigma and correlation length L has ``2 sigma^2 / L^2``. The albedo's
        P2 term alone gives ``L = R / sqrt(3)`` (3678 km); the OLR's P2 and P4 terms its rms and, with
        the albedo's P2, their correlation. What is left across a cap 3000 km wide is chiefly a gradient
        (its mean is the albedo and temperature the fit takes).

        Parameters
        ----------
        solar_constant_W_m2 : float
            S0 of the energy-balance model, W/m^2.

        Returns
        -------
        EarthSpread
            Rms albedo 0.112, rms OLR 28.6 W/m^2, correlation length 3678 km, albedo-OLR correlation
            -0.999 (at the default S0).

        References
        ----------
        North, Cahalan and Coakley 1981, sec. II.b; Rose, *The Climate Laboratory* (the climatology).

        Examples
        --------
        >>> from pilsencube.earth_map import EarthSpread
        >>> s = EarthSpread.of_climatology()
        >>> round(s.albedo_rms, 3), round(s.olr_rms_W_m2, 1), round(s.correlation_km)  # 1, W/m^2, km
        (0.112, 28.6, 3678)
        >>> round(s.albedo_olr_correlation, 3)
        -0.999
        """
        _, c2, c4 = climatology_legendre_olr_W_m2(solar_constant_W_m2)
        albedo_var = ALBEDO_A2**2 / 5
        olr_var = c2**2 / 5 + c4**2 / 9
        gradient_var = ALBEDO_A2**2 * 6 / 5 / _EARTH_RADIUS_KM**2  # per km^2
        return cls(albedo_rms=float(np.sqrt(albedo_var)), olr_rms_W_m2=float(np.sqrt(olr_var)),
                   correlation_km=float(np.sqrt(2 * albedo_var / gradient_var)),
                   albedo_olr_correlation=float(ALBEDO_A2 * c2 / 5 / np.sqrt(albedo_var * olr_var)))

    @classmethod
    def fitted_gradient(cls, albedo_per_radius=FLAT_GRADIENT_ALBEDO, olr_W_m2_per_radius=0.0):
        """A gradient of the albedo (and of the OLR) across the cap, fitted with the directions.

        A ``gradient=True`` part whose rms is far beyond what the readings leave of it (a flat prior): the
        low-order field ``a0 + g . x`` fitted by least squares, g free (see :class:`EarthSpread`); the mean
        a0 is the albedo the fit already takes. Add it to a spread for what the plane leaves (the clouds):
        ``EarthSpread.of_clouds() + EarthSpread.fitted_gradient()``.

        Parameters
        ----------
        albedo_per_radius : float
            The albedo gradient's prior rms per axis, per Earth radius (default
            :data:`FLAT_GRADIENT_ALBEDO`, 50 times the climatology's); 0: not fitted.
        olr_W_m2_per_radius : float
            The same for the OLR, W/m^2 per Earth radius (default 0: not fitted).

        Returns
        -------
        EarthSpread

        Examples
        --------
        >>> from pilsencube.earth_map import EarthSpread
        >>> plane = EarthSpread.fitted_gradient()
        >>> plane.gradient, plane.albedo_rms, plane.olr_rms_W_m2
        (True, 10.0, 0.0)
        """
        return cls(albedo_rms=float(albedo_per_radius), olr_rms_W_m2=float(olr_W_m2_per_radius),
                   albedo_olr_correlation=0.0, gradient=True)
