"""The Earth seen from the cube: angular size, view factors, albedo and infrared, eclipse.

Two albedo models sit side by side (Karel 2013, eq. 3.2):

* the thesis's: a current that depends on one angle only (Table C.1's albedo column, in
  :mod:`pilsencube.detectors`), as if the whole visible Earth were uniformly lit;
* the physical one here: the visible spherical cap, each point a Lambertian reflector of albedo
  ``a`` lit by the Sun at its own solar zenith angle, integrated numerically against the
  detector's angular response. The terminator and the night side come out of the geometry.
"""
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .constants import EARTH_RADIUS_M, MAX_ALTITUDE_KM, SOLAR_CONSTANT_W_M2
from .geometry import FACE_NORMALS
from .spectra import planck_radiance, stefan_boltzmann_exitance


def _altitude_m(altitude_km):
    alt = np.asarray(altitude_km, dtype=float)
    if not np.all(np.isfinite(alt)) or np.any(alt <= 0) or np.any(alt > MAX_ALTITUDE_KM):
        raise ValueError(f"altitude_km must be within (0, {MAX_ALTITUDE_KM:g}] km")
    return alt * 1e3


def angular_radius_rad(altitude_km):
    """Angular radius of the Earth's disk seen from ``altitude_km``: asin(R / (R + h)), rad.

    Parameters
    ----------
    altitude_km : float or array_like
        Altitude above the mean Earth radius (6371 km), km, within (0, 1e6].

    Returns
    -------
    ndarray
        The half angle rho of the Earth's disk, rad, the shape of ``altitude_km``.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, :data:`pilsencube.constants.MAX_ALTITUDE_KM`] km.

    References
    ----------
    Karel 2013, sec. 5.2 (the Earth "spans 130 deg" from low orbit).

    Examples
    --------
    >>> import pilsencube as pc
    >>> f"{float(pc.earth.angular_radius_rad(600.0)):.4f} rad"
    '1.1529 rad'
    """
    return np.arcsin(EARTH_RADIUS_M / (EARTH_RADIUS_M + _altitude_m(altitude_km)))


def angular_radius_deg(altitude_km):
    """Angular radius of the Earth's disk, degrees (the thesis's ~65 deg half-span at LEO).

    Parameters
    ----------
    altitude_km : float or array_like
        Altitude above the mean Earth radius, km, within (0, 1e6].

    Returns
    -------
    ndarray
        ``degrees(asin(R / (R + h)))``, deg, the shape of ``altitude_km``.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, :data:`pilsencube.constants.MAX_ALTITUDE_KM`] km.

    References
    ----------
    Karel 2013, sec. 5.2: a 130 deg span, 65 deg half angle.

    Examples
    --------
    >>> import pilsencube as pc
    >>> round(float(pc.earth.angular_radius_deg(600.0)), 2)
    66.05
    >>> [round(float(a), 1) for a in pc.earth.angular_radius_deg([400.0, 35786.0])]  # LEO and GEO, deg
    [70.2, 8.7]
    """
    return np.degrees(angular_radius_rad(altitude_km))


def plate_sphere_view_factor(incidence_deg, altitude_km):
    """View factor from a small flat plate to the Earth (a sphere), full and partial visibility.

    Parameters
    ----------
    incidence_deg : float or array_like
        Angle between the plate's outward normal and the direction to the Earth's centre, deg.
    altitude_km : float or array_like
        Altitude above the surface, km. Broadcast.

    Returns
    -------
    ndarray
        The broadcast shape of the inputs; F in [0, 1/H^2] (dimensionless), H = (R + h) / R.
        For full visibility (the plate's plane misses the sphere,
        ``theta <= acos(1/H)``) F = cos(theta) / H^2; for partial visibility the closed form of
        Howell's catalogue (differential plane element to sphere, plane intersecting the sphere);
        0 beyond ``theta = pi/2 + rho``.

    References
    ----------
    J. R. Howell, R. Siegel, M. P. Menguc, *Thermal Radiation Heat Transfer*, 5th ed., configuration
    factor catalogue: "differential planar element to sphere". Checked against a direct integration over the
    visible cap in the tests.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, 1e6] km.

    Examples
    --------
    Facing the Earth, edge-on to it (partial visibility) and facing away, at 600 km:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.earth.plate_sphere_view_factor([0.0, 90.0, 170.0], 600.0), 4).tolist()
    [0.8353, 0.2489, 0.0]
    """
    theta = np.radians(np.asarray(incidence_deg, dtype=float))
    h_ratio = (EARTH_RADIUS_M + _altitude_m(altitude_km)) / EARTH_RADIUS_M
    theta, h_ratio = np.broadcast_arrays(theta, h_ratio)
    full = np.cos(theta) / h_ratio**2
    root = np.sqrt(h_ratio**2 - 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        sin_t = np.sin(theta)
        partial = (
            0.5
            - np.arcsin(np.clip(root / (h_ratio * sin_t), -1, 1)) / np.pi
            + (
                np.cos(theta) * np.arccos(np.clip(-root * np.cos(theta) / sin_t, -1, 1))
                - root * np.sqrt(np.clip(1.0 - h_ratio**2 * np.cos(theta) ** 2, 0, None))
            )
            / (np.pi * h_ratio**2)
        )
    rho = np.arcsin(1.0 / h_ratio)
    return np.where(theta <= np.pi / 2 - rho, full, np.where(theta < np.pi / 2 + rho, partial, 0.0))


def in_eclipse(sun, nadir, altitude_km):
    """True where the Sun (a point) is hidden behind the Earth's disk.

    Parameters
    ----------
    sun, nadir : array_like, shape (..., 3)
        Unit vectors from the cube to the Sun and to the Earth's centre (any common frame).
    altitude_km : float or array_like, shape (...)
        Altitude, km.

    Returns
    -------
    ndarray of bool, shape (...)
        True where the Sun is less than the Earth's angular radius from nadir.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, 1e6] km.

    Examples
    --------
    >>> import pilsencube as pc
    >>> nadir = [0.0, 0.0, -1.0]
    >>> pc.earth.in_eclipse([[0.0, 0.0, -1.0], [0.0, 0.6, 0.8]], nadir, 600.0).tolist()
    [True, False]
    """
    cos_sep = np.sum(np.asarray(sun) * np.asarray(nadir), axis=-1)
    return cos_sep > np.cos(angular_radius_rad(altitude_km))


@lru_cache(maxsize=8)
def _gauss_legendre(n):
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


@dataclass(frozen=True)
class CapQuadrature:
    """Quadrature nodes over the visible Earth cap of a batch of scenes.

    Attributes
    ----------
    local : ndarray, shape (..., M, 3) or (M, 3)
        Node directions in each scene's cap frame (x: towards the Sun's projection, y, z: nadir); one
        (M, 3) array for the whole batch when every scene has the same altitude.
    basis : ndarray, shape (..., 3, 3)
        Rows: that frame's axes in the scenes' frame.
    weights_sr : ndarray, shape (..., M)
        Solid angle of each node, sr; they sum to the cap's solid angle 2 pi (1 - cos rho) (to the sunlit
        ground's with ``cap_quadrature(..., lit_only=True)``). ``sum weights_sr * radiance(node) *
        response(n . direction)`` is the integral over the cap, e.g. with the radiance a max(cos_sz, 0)
        (albedo a, times E / pi) the albedo of each face.
    cos_solar_zenith : ndarray, shape (..., M)
        Cosine of the Sun's zenith angle at the ground point of each node (negative: night).

    Examples
    --------
    Built by :func:`cap_quadrature`; its weights add up to the cap's solid angle:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> cap = pc.earth.cap_quadrature([0.0, 0.6, 0.8], [0.0, 0.0, -1.0], 600.0)
    >>> cap.directions.shape, f"{cap.weights_sr.sum():.4f} sr"
    ((96, 3), '3.7330 sr')
    >>> rho = pc.earth.angular_radius_rad(600.0)
    >>> f"{2 * np.pi * (1 - np.cos(rho)):.4f} sr"
    '3.7330 sr'
    """

    local: np.ndarray
    basis: np.ndarray
    weights_sr: np.ndarray
    cos_solar_zenith: np.ndarray

    @property
    def directions(self):
        """Unit vectors from the cube to the nodes in the scenes' frame, shape (..., M, 3)."""
        return self.local @ self.basis


#: Nodes of the cap quadrature every albedo and Earth-view integral of the package uses (``rule="azimuthal"``):
#: 6 Gauss-Legendre nodes in cos(eta) times 16 midpoints in azimuth (see :func:`cap_integrals` for its accuracy).
CAP_NODES = (6, 16)

#: Nodes of ``rule="split"`` (:func:`cap_quadrature`): 3 Gauss-Legendre nodes on each piece of a ray, 3 on each
#: arc of azimuth: 8 arcs x 3 rays x 4 pieces x 3 nodes = 288 nodes per scene.
SPLIT_CAP_NODES = (3, 3)

#: Normals of the planes across which the cube's responses have a kink (each face's horizon): the body axes.
FACE_PLANES = np.eye(3)
FACE_PLANES.setflags(write=False)


def _sun_azimuth_axis(sun, nadir):
    """Unit vectors along the Sun's direction made perpendicular to nadir (the cap frame's x axis); where
    the Sun is (anti)parallel to nadir, the axis of nadir's smallest component made perpendicular."""
    across = sun - np.sum(sun * nadir, axis=-1, keepdims=True) * nadir
    norm = np.linalg.norm(across, axis=-1, keepdims=True)
    across = across / np.where(norm > 1e-9, norm, 1.0)
    none = norm[..., 0] <= 1e-9
    if np.any(none):
        fallback = np.eye(3)[np.argmin(np.abs(nadir[none]), axis=-1)]
        fallback -= np.sum(fallback * nadir[none], axis=-1, keepdims=True) * nadir[none]
        across[none] = fallback / np.linalg.norm(fallback, axis=-1, keepdims=True)
    return across


def _crossing(a, b, c, gamma_max, fallback):
    """The central angle in (0, gamma_max) where a cos(g) + b sin(g) - c changes sign along a ray (there is
    at most one: each boundary crosses a ray from the sub-cube point once), else ``fallback``."""
    f0, f1 = a - c, a * np.cos(gamma_max) + b * np.sin(gamma_max) - c
    radius = np.hypot(a, b)
    phi = np.arctan2(b, a)
    half = np.arccos(np.clip(c / np.where(radius > 0, radius, 1.0), -1.0, 1.0))
    first = np.mod(phi - half + np.pi, 2 * np.pi) - np.pi
    second = np.mod(phi + half + np.pi, 2 * np.pi) - np.pi
    root = np.where(np.abs(first - gamma_max / 2) <= np.abs(second - gamma_max / 2), first, second)
    return np.where(f0 * f1 < 0, np.clip(root, 0.0, gamma_max), fallback)


def _limb_azimuths(along, across, ratio):
    """The two azimuths where a boundary meets the limb: cos(psi - psi0) = ratio, psi0 = atan2(across, along);
    where it misses the limb, psi0 +- 90 deg (harmless breakpoints)."""
    psi0 = np.arctan2(across, along)
    half = np.where(np.abs(ratio) <= 1.0, np.arccos(np.clip(ratio, -1.0, 1.0)), np.pi / 2)
    return psi0 - half, psi0 + half


def _gauss_panels(edges, n):
    """Gauss-Legendre nodes (n per panel) between consecutive ``edges`` (..., P + 1): nodes and weights (..., P * n)."""
    x, w = (v.astype(edges.dtype) for v in _gauss_legendre(n))
    lo, width = edges[..., :-1, None], np.diff(edges, axis=-1)[..., None]
    shape = edges.shape[:-1] + ((edges.shape[-1] - 1) * n,)
    return (lo + width * ((x + 1) / 2)).reshape(shape), (width * (w / 2)).reshape(shape)


def cap_quadrature(sun, nadir, altitude_km, n_radial=None, n_azimuth=None, rule="azimuthal", lit_only=False,
                   planes=FACE_PLANES):
    """Nodes and weights over the visible spherical cap, for every scene of a batch at once.

    Two rules. ``"azimuthal"`` (the default, the one the forward model uses): the cap is parametrised by
    mu = cos(eta), eta the angle from nadir (Gauss-Legendre in mu on [cos rho, 1]) and by the azimuth psi
    around nadir (midpoint rule), psi measured from the Sun's projection, :data:`CAP_NODES` nodes; one set
    of nodes for the whole batch when it has one altitude. Its error against an exact integral: see
    :func:`cap_integrals`.

    ``"split"``: every piece of the cap on which the integrands are smooth gets its own Gauss nodes. The
    integrands have kinks only on the terminator and on the face horizons (the planes through the cube of
    normals ``planes``), and a ray from nadir crosses each of them at most once. So the azimuth circle is
    cut at the 8 azimuths where the terminator and the three planes meet the limb (Gauss-Legendre with
    ``n_azimuth`` nodes on each arc), and each ray is cut where it crosses the terminator and the planes
    (at most two of three perpendicular planes; at fixed fractions of it where it crosses fewer: 4 pieces),
    with ``n_radial`` Gauss-Legendre nodes on each piece in s = sqrt(rho - eta), in which the solid angle
    element 2 s sin(eta) ds dpsi and the solar zenith cosine are smooth up to the limb (in eta the ground
    point's central angle goes as the root of rho - eta there). :data:`SPLIT_CAP_NODES` (288 nodes per
    scene) reaches the reference integral of the tests to 0.01 % (median) and 0.4 % (worst lit face of
    >= 1 W/m^2); it is never 0 where lit ground is visible. With ``lit_only`` the rays run over their
    sunlit part only (still 4 pieces), for integrals that carry the Sun (the albedo of a map): the weights
    then sum to the sunlit ground's solid angle.

    Both turn with the scene (exactly equivariant under rotations of the scene, except where the Sun is
    (anti)parallel to nadir, where any perpendicular is used; the split rule's cuts are in the vectors'
    frame, where the ``planes`` are).

    Parameters
    ----------
    sun, nadir : ndarray, shape (..., 3)
        Unit vectors to the Sun and to the Earth's centre.
    altitude_km : ndarray, shape (...)
        Altitude, km. Broadcast against the vectors' leading axes.
    n_radial, n_azimuth : int, optional
        ``"azimuthal"``: nodes in mu and in psi (M = n_radial * n_azimuth), default :data:`CAP_NODES`.
        ``"split"``: nodes per piece of a ray and per arc of azimuth (M = 8 n_azimuth x 4 n_radial),
        default :data:`SPLIT_CAP_NODES`.
    rule : {"azimuthal", "split"}
        The rule.
    lit_only : bool
        ``"split"`` only: nodes on the sunlit part of the cap alone (weights 0 on rays without lit ground).
    planes : ndarray, shape (P, 3)
        ``"split"``: normals (rows, the vectors' frame) of the planes where the integrated responses have
        kinks: the cube's face horizons, the body axes (:data:`FACE_PLANES`).

    Returns
    -------
    CapQuadrature
        Nodes, weights (sr) and solar zenith cosines, with the batch shape of the inputs (float32 arrays
        for the split rule: :func:`face_kernels` uses the nodes in float32 anyway).

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, 1e6] km, ``rule`` is unknown or ``"rings"`` (its nodes
        are per face: :func:`cap_integrals`), or ``lit_only`` is asked of the azimuthal rule.

    Examples
    --------
    The Sun 36.9 deg from the zenith of the sub-cube point: all 96 nodes lit.

    >>> import pilsencube as pc
    >>> cap = pc.earth.cap_quadrature([0.0, 0.6, 0.8], [0.0, 0.0, -1.0], 600.0)
    >>> cap.local.shape, cap.weights_sr.shape, bool((cap.cos_solar_zenith > 0).all())
    ((96, 3), (96,), True)
    >>> pc.earth.cap_quadrature([[0.0, 0.6, 0.8]] * 4, [0.0, 0.0, -1.0], [400.0, 500.0, 600.0, 700.0]).local.shape
    (4, 96, 3)
    >>> split = pc.earth.cap_quadrature([0.0, 0.6, 0.8], [0.0, 0.0, -1.0], 600.0, rule="split")
    >>> split.local.shape, f"{split.weights_sr.sum():.4f} sr"
    ((288, 3), '3.7330 sr')
    """
    if rule == "split":
        n_radial, n_azimuth = (SPLIT_CAP_NODES[0] if n_radial is None else n_radial,
                               SPLIT_CAP_NODES[1] if n_azimuth is None else n_azimuth)
        return _split_cap_quadrature(sun, nadir, altitude_km, n_radial, n_azimuth, lit_only, planes)
    if rule in ("rings", "closed"):
        raise ValueError(f"rule={rule!r} places nodes per face, not on the cap: use cap_integrals(..., rule={rule!r})")
    if rule != "azimuthal":
        raise ValueError(f"rule must be 'azimuthal' or 'split', got {rule!r}")
    if lit_only:
        raise ValueError("lit_only needs rule='split'")
    n_radial = CAP_NODES[0] if n_radial is None else n_radial
    n_azimuth = CAP_NODES[1] if n_azimuth is None else n_azimuth
    sun, nadir = np.broadcast_arrays(np.asarray(sun, float), np.asarray(nadir, float))
    altitude_km = np.asarray(altitude_km, dtype=float)
    shape = np.broadcast_shapes(sun.shape[:-1], altitude_km.shape)
    sun, nadir = np.broadcast_to(sun, shape + (3,)), np.broadcast_to(nadir, shape + (3,))
    altitude_km = np.broadcast_to(altitude_km, shape)
    # One altitude for the whole batch (an estimator's assumed scene): the nodes' cap coordinates are shared.
    shared = altitude_km.size > 1 and np.all(altitude_km == altitude_km.flat[0])
    rho = angular_radius_rad(altitude_km.flat[0] if shared else altitude_km)[..., None]  # (..., 1) or (1,)
    h_ratio = 1.0 / np.sin(rho)
    up = -nadir
    cos_sun_zenith = np.sum(sun * up, axis=-1, keepdims=True)
    x_axis = _sun_azimuth_axis(sun, nadir)
    y_axis = np.cross(up, x_axis)
    sin_sun_zenith = np.sum(sun * x_axis, axis=-1, keepdims=True)

    gl_x, gl_w = _gauss_legendre(n_radial)
    psi = (np.arange(n_azimuth) + 0.5) * (2 * np.pi / n_azimuth)
    cos_rho = np.cos(rho)
    mu = cos_rho + (1 - cos_rho) * (gl_x + 1) / 2  # (..., n_radial): cos of the angle from nadir
    sin_eta = np.sqrt(1 - mu**2)
    # Earth central angle between the sub-cube point and the ground point seen at eta.
    central = np.arcsin(np.clip(h_ratio * sin_eta, -1, 1)) - np.arccos(mu)
    batch = mu.shape[:-1]  # () when the nodes are shared
    nodes = n_radial * n_azimuth
    # Direction of node (eta, psi): sin(eta) cos(psi) x + sin(eta) sin(psi) y + cos(eta) nadir.
    coef = np.empty(batch + (n_radial, n_azimuth, 3))
    coef[..., 0] = sin_eta[..., None] * np.cos(psi)
    coef[..., 1] = sin_eta[..., None] * np.sin(psi)
    coef[..., 2] = mu[..., None]
    basis = np.stack([x_axis, y_axis, nadir], axis=-2)  # (..., 3, 3)
    weights = ((1 - cos_rho) / 2 * gl_w)[..., None] * (2 * np.pi / n_azimuth) * np.ones(n_azimuth)
    weights = np.broadcast_to(weights.reshape(batch + (nodes,)), shape + (nodes,))
    cos_sz = ((np.sin(central)[..., None] * np.cos(psi)) * sin_sun_zenith[..., None]
              + np.cos(central)[..., None] * cos_sun_zenith[..., None])
    return CapQuadrature(coef.reshape(batch + (nodes, 3)), basis, weights, cos_sz.reshape(shape + (nodes,)))




def _split_cap_quadrature(sun, nadir, altitude_km, n_radial, n_azimuth, lit_only, planes):
    """:func:`cap_quadrature`'s ``rule="split"``."""
    sun, nadir = np.broadcast_arrays(np.asarray(sun, float), np.asarray(nadir, float))
    altitude_km = np.asarray(altitude_km, dtype=float)
    shape = np.broadcast_shapes(sun.shape[:-1], altitude_km.shape)
    sun, nadir = np.broadcast_to(sun, shape + (3,)), np.broadcast_to(nadir, shape + (3,))
    h = ((EARTH_RADIUS_M + _altitude_m(np.broadcast_to(altitude_km, shape))) / EARTH_RADIUS_M)[..., None]
    rho = np.arcsin(1.0 / h)  # (..., 1): the limb's angle from nadir
    cot_rho = np.sqrt(h**2 - 1.0)
    x_axis = _sun_azimuth_axis(sun, nadir)
    basis = np.stack([x_axis, np.cross(-nadir, x_axis), nadir], axis=-2)  # (..., 3, 3)
    cz = -np.sum(sun * nadir, axis=-1, keepdims=True)  # the Sun's zenith cosine at the sub-cube point
    sz = np.sum(sun * x_axis, axis=-1, keepdims=True)
    m = np.asarray(planes, float) @ np.swapaxes(basis, -1, -2)  # (..., P, 3): the planes' normals, cap frame
    mx, my, mz = m[..., 0], m[..., 1], m[..., 2]
    mh = np.hypot(mx, my)
    # Azimuths where the terminator and the planes meet the limb: kinks of the integrals along the rays.
    with np.errstate(divide="ignore", invalid="ignore"):
        sun_ratio = np.where(sz > 1e-12, -cz / (sz * cot_rho), 2.0)
        plane_ratio = np.where(mh > 1e-12, -mz * cot_rho / mh, 2.0)
    cuts = np.concatenate(_limb_azimuths(np.ones_like(sz), np.zeros_like(sz), sun_ratio)
                          + _limb_azimuths(mx, my, plane_ratio), axis=-1)
    cuts = np.sort(np.mod(cuts, 2 * np.pi), axis=-1)
    psi, w_psi = _gauss_panels(np.concatenate([cuts, cuts[..., :1] + 2 * np.pi], axis=-1), n_azimuth)  # (..., R)
    cos_psi, sin_psi = np.cos(psi), np.sin(psi)
    b_sun = sz * cos_psi
    # Where each ray (angle eta from nadir, 0 to rho) crosses the planes (b sin eta + mz cos eta = 0) and the
    # terminator (its ground point's central angle solves cz cos g + b_sun sin g = 0); a ray crosses at most
    # two of three perpendicular planes. Missing crossings become fixed fractions of the ray.
    b_plane = cos_psi[..., None] * mx[..., None, :] + sin_psi[..., None] * my[..., None, :]  # (..., R, P)
    crossings = np.mod(np.arctan2(-mz[..., None, :], b_plane), np.pi)
    g_t = np.arctan2(cz, -b_sun)
    g_t = np.where(g_t < 0.0, g_t + np.pi, g_t)  # in [0, pi]: pi (no crossing) stays pi
    eta_t = np.where(g_t < np.arccos(1.0 / h), np.arctan2(np.sin(g_t), h - np.cos(g_t)), 4.0)  # 4: no crossing
    crossings = np.concatenate([crossings, eta_t[..., None]], axis=-1)
    real = (crossings > 1e-9) & (crossings < rho[..., None])  # a plane through nadir cuts no ray
    n_cuts = min(crossings.shape[-1], 3)
    # The real crossings first (so that which slots fall back does not depend on where the missing ones lie,
    # and the rule turns exactly with the cube's symmetries), then the fallbacks by slot.
    crossings = np.sort(np.where(real, crossings, 4.0), axis=-1)[..., :n_cuts]
    fallback = rho[..., None] * (np.arange(1, n_cuts + 1) / (n_cuts + 1))
    crossings = np.sort(np.where(crossings < 4.0, crossings, fallback), axis=-1)
    if lit_only:
        # The lit part of each ray: from the sub-cube point to the terminator, or from the terminator to the limb.
        crosses = eta_t < rho
        lo = np.where(cz > 0, 0.0, np.where(crosses, eta_t, rho))
        hi = np.where(cz > 0, np.where(crosses, eta_t, rho), rho)
        inner = np.where((crossings > lo[..., None]) & (crossings < hi[..., None]), crossings,
                         lo[..., None] + (hi - lo)[..., None] * (np.arange(1, n_cuts + 1) / (n_cuts + 1)))
        edges = np.concatenate([lo[..., None], np.sort(inner, axis=-1), hi[..., None]], axis=-1)
    else:
        edges = np.concatenate([np.zeros_like(psi)[..., None], crossings,
                                np.broadcast_to(rho[..., None], psi.shape + (1,))], axis=-1)
    # Radial variable s = sqrt(rho - eta): the solid angle element 2 s sin(eta) ds dpsi is smooth at the limb
    # (s = 0), where the ground point's central angle goes as the root of rho - eta.
    # The nodes in float32, as face_kernels uses them (and half the memory traffic).
    f32 = np.float32
    s, w_s = _gauss_panels(np.sqrt(np.clip(rho[..., None] - edges, 0.0, None)).astype(f32), n_radial)  # (..., R, K)
    eta = rho[..., None].astype(f32) - s * s
    sin_e, cos_e = np.sin(eta), np.cos(eta)
    local = np.empty(eta.shape + (3,), f32)
    np.multiply(sin_e, cos_psi[..., None].astype(f32), out=local[..., 0])
    np.multiply(sin_e, sin_psi[..., None].astype(f32), out=local[..., 1])
    local[..., 2] = cos_e
    weights = (-2.0 * w_psi[..., None]).astype(f32) * w_s * s * sin_e
    hh = h[..., None].astype(f32)
    hs = hh * sin_e
    root = np.sqrt(np.clip(1.0 - hs * hs, 0.0, None))  # cos of the ground point's nadir angle
    cos_sz = cz[..., None].astype(f32) * (root * cos_e + hs * sin_e) + b_sun[..., None].astype(f32) * (
        hh * cos_e - root) * sin_e
    nodes = weights.shape[-2] * weights.shape[-1]
    return CapQuadrature(local.reshape(shape + (nodes, 3)), basis, weights.reshape(shape + (nodes,)),
                         cos_sz.reshape(shape + (nodes,)))


def response_table(angular_responses, size=2048):
    """Tabulate angular responses on ``size + 1`` equally spaced cosines of incidence in [0, 1].

    Parameters
    ----------
    angular_responses : sequence of callable
        D functions of the cosine of incidence, each returning the relative response (1 at normal
        incidence), e.g. each detector's ``angular_response`` (:class:`pilsencube.detectors.Detector`).
    size : int
        Intervals of the table (K).

    Returns
    -------
    ndarray of float32, shape (size + 1, len(angular_responses))
        Row ``i`` holds the responses at cos = i / size; :func:`face_kernels` looks up the nearest
        row. For the package's responses the lookup is within 1e-3 of the peak response, inside the
        quadrature's own error; float32 keeps the table in the processor's first-level cache. Row 0
        (grazing) is 0. Read-only.

    Examples
    --------
    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c, lambda c: c**2])
    >>> table.shape, table.dtype, table[1024].tolist()  # at cos = 0.5
    ((2049, 2), dtype('float32'), [0.5, 0.25])
    """
    cosines = np.linspace(0.0, 1.0, size + 1)
    table = np.stack([np.asarray(g(cosines), dtype=float) for g in angular_responses], axis=-1)
    table[0] = 0.0  # grazing and behind the face: no response
    table = table.astype(np.float32)
    table.setflags(write=False)
    return table


def _nearest_responses(table, local, normals_local):
    """The table row nearest each node's incidence cosine on each normal: (..., M, F, D).

    ``local`` (..., M, 3) nodes and ``normals_local`` (..., 3, F) normals, both in the cap's frame.
    float32, done in place: the index needs 1 part in the table's size, and memory traffic is most of
    the cost.
    """
    size = table.shape[0] - 1
    scaled = local.astype(np.float32) @ (normals_local * size).astype(np.float32)
    np.maximum(scaled, 0.0, out=scaled)
    scaled += 0.5
    return np.take(table, scaled.astype(np.int32), axis=0)


def face_kernels(cap, table, radiance_weights):
    """Integrate weighted radiance over the cap against each face's angular response.

    Parameters
    ----------
    cap : CapQuadrature
        Nodes over the visible cap (:func:`cap_quadrature`).
    table : ndarray, shape (K + 1, D)
        Angular responses from :func:`response_table`.
    radiance_weights : sequence of ndarray, shape (..., M)
        Relative radiance of each node, one array per quantity to integrate.

    Returns
    -------
    ndarray, shape (D, len(radiance_weights), ..., 6)
        ``sum_nodes w_sr * weight * g(n_face . d)``, sr, for faces 1 ... 6. With g = cos and weight 1
        this is pi times the plate-to-sphere view factor.

    Examples
    --------
    Face 6 (-Z) looks straight down: pi F of :func:`plate_sphere_view_factor`, sr.

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> cap = pc.earth.cap_quadrature([0.0, 0.6, 0.8], [0.0, 0.0, -1.0], 600.0)
    >>> kernel = pc.earth.face_kernels(cap, pc.earth.response_table([lambda c: c]), [np.ones(96)])
    >>> kernel.shape, round(float(kernel[0, 0, 5]), 3)
    ((1, 1, 6), 2.624)
    >>> round(float(np.pi * pc.earth.plate_sphere_view_factor(0.0, 600.0)), 3)
    2.624
    """
    batch, nodes = cap.weights_sr.shape[:-1], cap.weights_sr.shape[-1]
    weights = np.stack([cap.weights_sr * rw for rw in radiance_weights], axis=-2).astype(np.float32)
    # The face normals are folded into the frame first, so the nodes are multiplied once.
    response = _nearest_responses(table, cap.local, cap.basis @ FACE_NORMALS.T)  # (..., M, 6, D)
    sums = weights @ response.reshape(batch + (nodes, 6 * table.shape[1]))  # (..., W, 6 * D)
    sums = sums.reshape(batch + (weights.shape[-2], 6, table.shape[1])).astype(float)
    return np.moveaxis(sums, [-1, -3], [0, 1])


#: Nodes of ``rule="rings"`` (:func:`cap_integrals`): Gauss-Legendre nodes on each piece of the radius (3 pieces
#: for the albedo, 4 for the Earth's disk), on each of the two arcs of a ring's lit ground seen by the face (the
#: two pieces of it, or one arc's halves) and on each of the two pieces of the half of the face's arc of the disk
#: (cut where the response falls to half): per face 12 x 6 + 16 x 8 = 200.
RING_CAP_NODES = (4, 3, 4)

_GATHER_TABLES = {}


def _gather_table(table):
    """``table`` (K + 1, D) with its rows padded to 1, 2 or 4 float32 and viewed as one item each: a row
    gathered as one 4-, 8- or 16-byte item (several times faster than ``np.take(table, ..., axis=0)``)."""
    hit = _GATHER_TABLES.get(id(table))
    if hit is not None and hit[0] is table:
        return hit[1], hit[2]
    width = {1: 1, 2: 2, 3: 4, 4: 4}.get(table.shape[1])
    if width is None:
        return None, table.shape[1]
    padded = np.zeros((table.shape[0], width), np.float32)
    padded[:, :table.shape[1]] = table
    items = padded.view({1: np.float32, 2: np.float64, 4: np.complex128}[width]).reshape(-1)
    if len(_GATHER_TABLES) >= 8:
        _GATHER_TABLES.clear()
    _GATHER_TABLES[id(table)] = (table, items, width)
    return items, width


def _half_response_cosine(table):
    """The largest incidence cosine at which a column of ``table`` falls to half its normal-incidence value."""
    hit = _GATHER_TABLES.get(("half", id(table)))
    if hit is not None and hit[0] is table:
        return hit[1]
    below = table < 0.5 * table[-1]
    value = float(np.max(np.sum(below, axis=0)) / (table.shape[0] - 1))
    _GATHER_TABLES[("half", id(table))] = (table, value)
    return value


def _half_width(p, q):
    """Half-width of the arc of x on which p + q cos(x) > 0 (q >= 0): 0, arccos(-p / q) or pi, rad."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(q > 1e-12, np.arccos(np.clip(-p / q, -1.0, 1.0)), np.where(p > 0, np.pi, 0.0))


def _rings(lo, cuts, rho, n):
    """Rings between ``lo`` and the limb ``rho`` (M,), cut at ``cuts`` (missing ones: fixed fractions of it):
    Gauss-Legendre nodes in s = sqrt(rho - eta) on each piece. eta, sin(eta) and each ring's solid angle per
    radian of azimuth, sin(eta) d eta = 2 s sin(eta) ds, all (K, M)."""
    lo = np.minimum(lo, rho)
    cut = np.sort(np.stack([np.where((c > lo) & (c < rho), c, 4.0) for c in cuts]), axis=0)
    fraction = (np.arange(1, len(cuts) + 1) / (len(cuts) + 1))[:, None]
    cut = np.sort(np.where(cut < 4.0, cut, lo + (rho - lo) * fraction), axis=0)
    edges = np.concatenate([lo[None], cut, np.broadcast_to(rho, lo.shape)[None]])
    s_edges = np.sqrt(np.clip(rho - edges, 0.0, None))
    x, w = _gauss_legendre(n)
    top, width = s_edges[:-1, None], np.diff(s_edges, axis=0)[:, None]  # (pieces, 1, M); width <= 0
    rings = (edges.shape[0] - 1) * n
    s = (top + width * ((x + 1) / 2)[:, None]).reshape(rings, lo.size)
    eta = rho - s * s
    sin_eta = np.sin(eta)
    return eta, sin_eta, (-width * w[:, None]).reshape(rings, lo.size) * s * sin_eta


def _arc_sums(table, psi, weights, a, b, light=None):
    """sum over the nodes psi (S, K, M) (the face's frame) of weights g(a + b cos psi), times
    max(c + e cos(psi + delta), 0) with ``light`` = (c, e, delta): (M, D). float32, in place."""
    size = table.shape[0] - 1
    if light is not None:
        c, e, delta = light
        cos_sz = psi + delta
        np.cos(cos_sz, out=cos_sz)
        cos_sz *= e
        cos_sz += c
        np.maximum(cos_sz, 0.0, out=cos_sz)
        weights *= cos_sz
    index = np.cos(psi, out=psi)
    index *= b * size
    index += a * size + 0.5
    np.maximum(index, 0.0, out=index)
    m = index.shape[-1]
    nodes = index.size // max(m, 1)
    index = np.ascontiguousarray(index.astype(np.int32).reshape(nodes, m).T)  # (M, nodes)
    items, width = _gather_table(table)
    if items is None:
        response = np.take(table, index, axis=0)
    else:
        response = np.take(items, index).view(np.float32).reshape(index.shape + (width,))
    weights = np.ascontiguousarray(weights.reshape(nodes, m).T)[:, None, :]
    return (weights @ response)[:, 0, :table.shape[1]]


#: Nodes of ``rule="closed"`` (:func:`cap_integrals`): Gauss-Legendre nodes on each piece of the radius (3 pieces
#: for the albedo, 2 for the Earth's disk; per face 12 + 12 rings) and the degree of the polynomial in the incidence
#: cosine fitted to each response (the azimuth is integrated in closed form: no azimuth nodes).
CLOSED_CAP_NODES = (4, 6, 8)


def _response_polynomial(table, degree):
    """Least-squares coefficients (degree, D) of sum_k p_k mu^k, k = 1 ... degree, fitted to each column of
    ``table`` on its rows (mu = i / K), weighted by 1 / sqrt(mu + 0.01) (grazing incidence, where a face sees
    a sliver of the Earth, weighs more); cached per table. For the photodiodes' cos^n and degree 8 within
    9e-4 of the peak response (the table's nearest-row lookup: 1e-3 at 2048 rows), for the thermopile's
    pchip curve (50 % at 40 deg) only within 2e-2."""
    key = ("poly", id(table), degree)
    hit = _GATHER_TABLES.get(key)
    if hit is not None and hit[0] is table:
        return hit[1]
    mu = np.linspace(0.0, 1.0, table.shape[0])
    weight = 1.0 / np.sqrt(mu + 0.01)[:, None]
    coefficients = np.linalg.lstsq(weight * mu[:, None] ** np.arange(1, degree + 1), weight * table, rcond=None)[0]
    _GATHER_TABLES[key] = (table, coefficients)
    return coefficients


def _closed_arcs(lo, hi, a, b, degree, light=None):
    """T_k, the integral of mu^k = (a + b cos psi)^k over the arcs [lo, hi] ((S, K, M), psi in the face's
    frame), times c + e cos(psi + delta) with ``light`` = (c, e, delta) ((K, M) each), k = 1 ... degree:
    (degree, K, M), summed over the S arcs. Recurrences in k with no division by b: with I_k the integral
    of mu^k and C_k that of mu^k cos psi, I_k = a I_(k-1) + b C_(k-1) and, by parts, (k + 1) C_k =
    [mu^k sin psi] + k (b I_(k-1) + a C_(k-1)); that of mu^k sin psi is -(cos hi - cos lo) E_k / (k + 1),
    E_k = sum_j mu_hi^j mu_lo^(k-j) = mu_hi E_(k-1) + mu_lo^k."""
    s_lo, s_hi, c_lo, c_hi = np.sin(lo), np.sin(hi), np.cos(lo), np.cos(hi)
    mu_lo, mu_hi = a + b * c_lo, a + b * c_hi
    i, c = np.sum(hi - lo, axis=0), np.sum(s_hi - s_lo, axis=0)  # a and b are the arcs' own: one sum
    if light is not None:
        centre, e, delta = light
        ec, es = e * np.cos(delta), e * np.sin(delta)
        d_cos, power_lo, sums = c_hi - c_lo, np.ones_like(mu_lo), np.ones_like(mu_lo)
    out = np.empty((degree,) + np.shape(a))
    for k in range(1, degree + 1):
        s_lo *= mu_lo  # mu^k sin psi at both ends
        s_hi *= mu_hi
        i, c = a * i + b * c, (np.sum(s_hi - s_lo, axis=0) + k * (b * i + a * c)) / (k + 1)
        if light is None:
            out[k - 1] = i
            continue
        power_lo *= mu_lo
        sums *= mu_hi
        sums += power_lo
        out[k - 1] = centre * i + ec * c + es * np.sum(d_cos * sums, axis=0) / (k + 1)
    return out


def _ring_integrals(sun, nadir, altitude_km, table, nodes, normals=FACE_NORMALS, albedo_only=False, closed=False):
    """:func:`cap_integrals`' ``rule="rings"`` (``rule="closed"`` with ``closed``) for plates of ``normals``
    (F, 3): (D, 2, ..., F), sr ((D, ..., F), the albedo alone, with ``albedo_only``)."""
    n_radial, n_arc, n_view = nodes  # closed: radial nodes of the albedo, of the disk, the degree
    sun, nadir = np.broadcast_arrays(np.asarray(sun, float), np.asarray(nadir, float))
    altitude_km = np.asarray(altitude_km, dtype=float)
    shape = np.broadcast_shapes(sun.shape[:-1], altitude_km.shape)
    n, f = int(np.prod(shape)), normals.shape[0]
    sun = np.broadcast_to(sun, shape + (3,)).reshape(n, 3)
    nadir = np.broadcast_to(nadir, shape + (3,)).reshape(n, 3)
    # Every quantity per plate of every scene, (M,) with M = n * F (plates fastest).
    h = np.repeat((EARTH_RADIUS_M + _altitude_m(np.broadcast_to(altitude_km, shape).reshape(n))) / EARTH_RADIUS_M, f)
    rho, gamma_max = np.arcsin(1.0 / h), np.arccos(1.0 / h)  # the limb: its angle from nadir, its central angle
    x_axis = _sun_azimuth_axis(sun, nadir)
    nx = (x_axis @ normals.T).ravel()
    ny = (np.cross(-nadir, x_axis) @ normals.T).ravel()
    nz = (nadir @ normals.T).ravel()
    nh = np.hypot(nx, ny)
    theta, delta = np.arctan2(nh, nz), np.arctan2(ny, nx)  # the normal's angle from nadir, its azimuth
    cz = np.repeat(-np.sum(sun * nadir, axis=-1), f)  # the Sun's zenith cosine at the sub-cube point
    sz = np.repeat(np.sum(sun * x_axis, axis=-1), f)
    zeta = np.arctan2(sz, cz)
    half_pi = np.pi / 2
    # The rings where the face's horizon or the terminator is tangent to a ring: kinks of the radial integrand.
    face_lo, face_cut = np.clip(theta - half_pi, 0.0, None), half_pi - theta
    lit_start, lit_end = zeta - half_pi, half_pi - zeta  # central angles where rings start to be lit / fully lit
    lit_lo = np.where(lit_start >= gamma_max, rho,
                      np.arctan2(np.sin(np.clip(lit_start, 0.0, None)), h - np.cos(np.clip(lit_start, 0.0, None))))
    lit_end = np.clip(lit_end, 0.0, gamma_max)
    lit_cut = np.where(zeta < half_pi, np.arctan2(np.sin(lit_end), h - np.cos(lit_end)), -1.0)
    f32 = np.float32
    # The albedo: on each ring, the face's arc (centre delta, half-width alpha; n.d = a + b cos(psi - delta))
    # intersected with the lit arc (centre 0, half-width beta; cos sz = c + e cos psi): one arc or two.
    eta, sin_eta, ring_w = _rings(np.maximum(face_lo, lit_lo), [face_cut, lit_cut], rho, n_radial)
    a, b = nz * np.cos(eta), nh * sin_eta
    alpha = _half_width(a, b)
    gamma = np.arcsin(np.minimum(h * sin_eta, 1.0)) - eta  # the ground point's central angle
    c, e = cz * np.cos(gamma), sz * np.sin(gamma)
    beta = _half_width(c, e)
    d = np.broadcast_to(delta, eta.shape)
    face_full, lit_full = alpha >= np.pi, beta >= np.pi
    both = face_full & lit_full
    wrap = np.where(d > 0, -2 * np.pi, 2 * np.pi)  # the face's arc one turn over: the second piece
    lo0 = np.where(face_full, -beta, np.where(lit_full, d - alpha, np.maximum(-beta, d - alpha)))
    hi0 = np.where(face_full, beta, np.where(lit_full, d + alpha, np.minimum(beta, d + alpha)))
    lo1 = np.maximum(-beta, d + wrap - alpha)
    hi1 = np.where(face_full | lit_full, lo1, np.minimum(beta, d + wrap + alpha))
    lo0, hi0 = np.where(both, -np.pi, lo0), np.where(both, 0.0, hi0)  # a whole ring: two half rings
    lo1, hi1 = np.where(both, 0.0, lo1), np.where(both, np.pi, hi1)
    if closed:
        poly = _response_polynomial(table, n_view)
        lo, hi = np.stack([lo0, lo1]) - d, np.stack([hi0, hi1]) - d
        moments = _closed_arcs(lo, np.maximum(hi, lo), a, b, n_view, (c, e, d))
        albedo = (moments * ring_w).sum(axis=1).T @ poly  # (M, D)
        if albedo_only:
            return np.moveaxis(np.maximum(albedo, 0.0).reshape(shape + (f, table.shape[1])), -1, 0)
        eta, sin_eta, ring_w = _rings(face_lo, [face_cut], rho, n_arc)
        a, b = nz * np.cos(eta), nh * sin_eta
        alpha = _half_width(a, b)[None]
        moments = _closed_arcs(-alpha, alpha, a, b, n_view)
        view = (moments * ring_w).sum(axis=1).T @ poly
        kernels = np.stack([albedo, view]).reshape((2,) + shape + (f, table.shape[1]))
        return np.moveaxis(np.maximum(kernels, 0.0), -1, 0)  # a fit's ripple below 0 at grazing: none
    width0, width1 = np.maximum(hi0 - lo0, 0.0), np.maximum(hi1 - lo1, 0.0)
    # Two arcs of n_arc nodes each: the two pieces, or one arc's halves (no branch per node).
    two = width1 > 0.0
    half = np.where(two, width0, width0 / 2)
    start = np.stack([lo0, np.where(two, lo1, lo0 + half)]) - d  # (2, K, M), the face's frame
    width = np.stack([half, np.where(two, width1, half)]).astype(f32)[:, None]  # (2, 1, K, M)
    x, w = _gauss_legendre(n_arc)
    psi = start.astype(f32)[:, None] + width * ((x + 1) / 2).astype(f32)[:, None, None]  # (2, A, K, M)
    weights = width * (w / 2).astype(f32)[:, None, None]
    weights *= ring_w.astype(f32)
    albedo = _arc_sums(table, psi, weights, a.astype(f32), b.astype(f32),
                       (c.astype(f32), e.astype(f32), d.astype(f32)))
    if albedo_only:
        return np.moveaxis(albedo.astype(float).reshape(shape + (f, table.shape[1])), -1, 0)
    # The Earth's disk: the face's arc alone, even in psi - delta: its half [0, alpha], cut where the response
    # falls to half its peak (a narrow response's steep part gets nodes of its own), twice.
    half_angle = np.arccos(_half_response_cosine(table))  # and where that cone is tangent to a ring
    eta, sin_eta, ring_w = _rings(face_lo, [face_cut, np.abs(theta - half_angle), theta + half_angle], rho, n_radial)
    a, b = nz * np.cos(eta), nh * sin_eta
    alpha = _half_width(a, b)
    steep = np.minimum(_half_width(a - np.cos(half_angle), b), alpha)
    start = np.stack([np.zeros_like(steep), steep]).astype(f32)[:, None]  # (2, 1, K, M)
    width = np.stack([steep, alpha - steep]).astype(f32)[:, None]
    x, w = _gauss_legendre(n_view)
    psi = start + width * ((x + 1) / 2).astype(f32)[:, None, None]  # (2, A, K, M)
    weights = width * w.astype(f32)[:, None, None]  # 2 (both halves) x w / 2
    weights *= ring_w.astype(f32)
    view = _arc_sums(table, psi, weights, a.astype(f32), b.astype(f32))
    kernels = np.stack([albedo, view]).astype(float).reshape((2,) + shape + (f, table.shape[1]))
    return np.moveaxis(kernels, -1, 0)


def cap_integrals(sun, nadir, altitude_km, table, nodes=None, rule="azimuthal"):
    """The visible cap integrated against each face's angular responses: the Earth's two sources.

    The one quadrature behind the physical model's albedo and Earth infrared (:func:`pilsencube.simulate`)
    and :func:`albedo_irradiance_W_m2`: :data:`CAP_NODES` nodes of :func:`cap_quadrature`'s azimuthal rule.
    Against an exact integral of the sunlit cap of a uniform Lambertian sphere (the tests' reference:
    400-800 km, the Sun 0-180 deg from nadir, aligned and random cubes) it is off by 0.5 % per face
    (median, lit faces of >= 1 W/m^2, biased high), by several per cent where a face sees a sliver of the
    limb or the lit ground is a sliver at the limb, and 0 where that sliver falls between its nodes.
    ``rule="split"`` (:data:`SPLIT_CAP_NODES`) is within 0.01 % (median) and 0.4 % (worst face) of it and
    never 0 where lit ground is seen, at several times the cost (``benchmarks/cap_integral.py``).

    ``rule="rings"`` (:data:`RING_CAP_NODES`) gives every face nodes of its own: on each ring of the cap (a
    fixed angle eta from nadir) the face's cosine n . d and the Sun's zenith cosine at the ground are both
    a + b cos(psi - psi0) in the ring's azimuth psi, so the arc the face sees, the lit arc and their
    intersection (one arc or two) are closed forms, and the nodes sit on it (Gauss-Legendre on two arcs: the
    two pieces, or one arc's halves), where the integrand is smooth; the radius is cut where the face's
    horizon or the terminator is tangent to a ring and each piece gets Gauss nodes in sqrt(rho - eta). The
    rings start where the face and the lit ground start: no node is spent on unlit or hidden ground, and a lit
    sliver always gets its own. The Earth's disk (index 1) is even about the face's azimuth: half its arc,
    cut where the response falls to half its peak, with the rings also cut where that cone is tangent.
    For a cosine receiver against the reference: 0.001 % (median) and 0.14 % (worst lit face), never 0 on
    lit ground; the disk within 0.003 % of :func:`plate_sphere_view_factor` per face. Against a fine split
    rule, per face: the photodiodes' cos^n (n 1.2-1.6, a power n at the face's horizon) 0.05 % (median) and
    0.6 % (worst) of the albedo, 0.01 % and 0.03 % of the disk (0.004 % and 0.1 % of the albedo with
    ``nodes=(4, 5, 8)``); the thermopile's narrow response (50 % at 40 deg) 0.4 % and 1.3 % of the disk,
    and several per cent of its albedo (0.5 % of its Earth signal). It costs several times the azimuthal
    rule in numpy (``benchmarks/cap_integral.py``), which is why :func:`pilsencube.simulate` does not use it.

    ``rule="closed"`` (:data:`CLOSED_CAP_NODES`) takes the rings rule's rings and arcs but no azimuth nodes:
    each response is fitted once by a polynomial in the incidence cosine mu = n . d (degree 8, no constant
    term), and on a ring mu and the Sun's cosine are both a + b cos of the azimuth, so mu^k times the Sun's
    cosine is integrated over the arcs in closed form (recurrences in k). For a cosine receiver against the
    reference: 0.0002 % (median) and 0.05 % (worst lit face), never 0 on lit ground. Against a fine split
    rule, per face: the photodiodes' albedo 0.002 % (median) and 0.1 % (worst), their disk 0.001 % and
    0.07 %. The thermopile's curve is no polynomial of low degree (the fit is off by up to 2 % of its peak):
    0.06-0.08 % (median) of its albedo and disk, but up to 5 % on faces that see the Earth only at grazing
    incidence. In numpy it costs about what the rings rule costs, 6-7 times the azimuthal rule
    (``benchmarks/cap_integral.py``): :func:`pilsencube.simulate` does not use it either.

    Parameters
    ----------
    sun, nadir : ndarray, shape (..., 3)
        Unit vectors to the Sun and to the Earth's centre.
    altitude_km : ndarray, shape (...)
        Altitude, km.
    table : ndarray, shape (K + 1, D)
        Angular responses from :func:`response_table`.
    nodes : tuple of int, optional
        Nodes of the rule (:func:`cap_quadrature`'s ``n_radial``, ``n_azimuth``). Azimuthal: in cos(eta)
        and in azimuth, default :data:`CAP_NODES`; fewer are faster and coarser: (3, 8) costs about a third
        of the default and stays within ~0.4 % (median) of the brightest face. Rings: three numbers,
        default :data:`RING_CAP_NODES`; closed: three numbers, default :data:`CLOSED_CAP_NODES`.
    rule : {"azimuthal", "split", "rings", "closed"}
        :func:`cap_quadrature`'s rule, or ``"rings"`` or ``"closed"``, nodes per face (above).

    Returns
    -------
    ndarray, shape (D, 2, ..., 6)
        Index 0 of the second axis: ``sum w_sr max(cos sz, 0) g(n . d)``, the sunlit ground weighted by
        the Sun's elevation there (times a E / pi: the Lambertian albedo radiance); index 1:
        ``sum w_sr g(n . d)``, the Earth's disk as the face sees it (times a radiance: its emission), sr.

    Raises
    ------
    ValueError
        If an altitude is not finite or outside (0, 1e6] km.

    References
    ----------
    Karel 2013, eq. (3.2) (the albedo current this replaces with the lit cap) and eq. (3.3) (the TPS's
    weighting of the Earth it sees).

    Examples
    --------
    A cosine receiver looking down (face 6) with the Sun 36.9 deg from the local zenith:

    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c])
    >>> kernels = pc.earth.cap_integrals([0.0, 0.6, 0.8], [0.0, 0.0, -1.0], 600.0, table)
    >>> kernels.shape, [round(float(k), 3) for k in kernels[0, :, 5]]  # sr
    ((1, 2, 6), [2.083, 2.624])
    """
    if rule == "rings":
        return _ring_integrals(sun, nadir, altitude_km, table, RING_CAP_NODES if nodes is None else tuple(nodes))
    if rule == "closed":
        return _ring_integrals(sun, nadir, altitude_km, table, CLOSED_CAP_NODES if nodes is None else tuple(nodes),
                               closed=True)
    cap = cap_quadrature(sun, nadir, altitude_km, *((None, None) if nodes is None else nodes), rule=rule)
    return face_kernels(cap, table, [np.clip(cap.cos_solar_zenith, 0.0, None), np.ones_like(cap.weights_sr)])


#: Grid steps of :func:`tabulate_cap_integrals`, deg: the Sun's angle from nadir, the face's angle from
#: nadir, the face normal's azimuth about nadir from the Sun's, and that azimuth again for the Earth's
#: disk (finer: the quadrature's 16 azimuth nodes leave a ripple with a 22.5-deg period in it). Linear
#: interpolation on it stays within 1e-3 of each kernel's peak of the quadrature it tabulates.
CAP_TABLE_STEPS_DEG = (1.0, 1.0, 5.0, 1.0)


@dataclass(frozen=True)
class CapIntegralTable:
    """:func:`cap_integrals` at one altitude, tabulated over the geometry it depends on.

    Attributes
    ----------
    altitude_km : float
        The altitude the table holds, km.
    sun_deg, face_deg, azimuth_deg, view_azimuth_deg : ndarray
        The grid: the Sun's angle from nadir (from just below the Earth's angular radius, where the
        visible ground starts to be lit, to 180), the face normal's angle from nadir (0 to 90 deg + rho,
        where the Earth sets) and its azimuth about nadir from the Sun's (0-180: mirror symmetry), for
        the albedo and for the Earth's disk.
    albedo : ndarray of float32, shape (D, n_sun, n_face, n_azimuth)
        ``cap_integrals(...)[:, 0]``, sr.
    earth_view : ndarray of float32, shape (D, n_face, n_view_azimuth), or None
        ``cap_integrals(...)[:, 1]`` (no Sun in it), sr; None (and no ``view_azimuth_deg``) when the
        table was built without it.

    Examples
    --------
    Built by :func:`tabulate_cap_integrals` (a coarse grid here, to be quick):

    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c])
    >>> cap_table = pc.earth.tabulate_cap_integrals(600.0, table, steps_deg=(5.0, 5.0, 15.0, 5.0))
    >>> cap_table.albedo.shape, cap_table.earth_view.shape, float(cap_table.sun_deg[0])
    ((1, 24, 33, 13), (1, 33, 37), 65.0)
    """

    altitude_km: float
    sun_deg: np.ndarray
    face_deg: np.ndarray
    azimuth_deg: np.ndarray
    view_azimuth_deg: np.ndarray
    albedo: np.ndarray
    earth_view: np.ndarray

    def __post_init__(self):
        for name in ("sun_deg", "face_deg", "azimuth_deg", "view_azimuth_deg", "albedo", "earth_view"):
            if getattr(self, name) is not None:
                getattr(self, name).setflags(write=False)  # kept in caches: nobody may change it


def _grid(start, stop, step):
    return np.linspace(start, stop, int(np.ceil((stop - start) / step - 1e-9)) + 1)


def tabulate_cap_integrals(altitude_km, table, nodes=None, steps_deg=CAP_TABLE_STEPS_DEG, earth_view=True,
                           rule="azimuthal"):
    """Tabulate :func:`cap_integrals` at one altitude for :func:`interpolate_cap_integrals`.

    The kernels of a face depend on three angles only (see :class:`CapIntegralTable`), and with one
    altitude the quadrature's nodes are the same in every scene's cap frame: the table is one lookup of
    every node against every grid normal and one weighted sum per Sun angle (~40 ms for the default
    grid, ~8 ms without the Earth's disk). Its values are the quadrature's at the grid points.

    Parameters
    ----------
    altitude_km : float
        Altitude, km.
    table : ndarray, shape (K + 1, D)
        Angular responses (:func:`response_table`).
    nodes : tuple of int, optional
        The quadrature tabulated (default :data:`CAP_NODES`, :data:`RING_CAP_NODES` for ``rule="rings"``).
    steps_deg : (float, float, float, float)
        Grid steps (:data:`CAP_TABLE_STEPS_DEG`).
    earth_view : bool
        Tabulate the Earth's disk too (``False``: the albedo alone, for :func:`interpolate_albedo_kernel`).
    rule : {"azimuthal", "rings"}
        The integral tabulated (:func:`cap_integrals`): ``"rings"`` puts its values on the grid (one
        :func:`cap_integrals` call per Sun angle over all grid normals: a few seconds), so only the linear
        interpolation's error remains (``benchmarks/cap_integral.py``).

    Returns
    -------
    CapIntegralTable
        The kernels on the grid, float32, sr.

    Raises
    ------
    ValueError
        If ``steps_deg`` is not four finite positive angles, ``rule`` is unknown, or the altitude is outside
        (0, 1e6] km.

    Examples
    --------
    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c])
    >>> cap_table = pc.earth.tabulate_cap_integrals(600.0, table, earth_view=False)
    >>> cap_table.albedo.shape, cap_table.earth_view is None
    ((1, 115, 158, 37), True)
    """
    altitude_km = float(altitude_km)
    steps = np.asarray(steps_deg, dtype=float)
    if steps.shape != (4,) or not np.all(np.isfinite(steps) & (steps > 0)):
        raise ValueError(f"steps_deg must be four positive angles, got {steps_deg!r}")
    rho = angular_radius_deg(altitude_km)
    sun_deg = _grid(np.floor(rho / steps[0]) * steps[0], 180.0, steps[0])
    face_deg = _grid(0.0, 90.0 + rho, steps[1])
    azimuth_deg, view_azimuth_deg = _grid(0.0, 180.0, steps[2]), _grid(0.0, 180.0, steps[3])
    # Nadir +Z and the Sun in the x-z plane: the cap's frame is (x, -y, z) for every Sun angle.
    s = np.radians(sun_deg)
    sun = np.stack([np.sin(s), np.zeros_like(s), np.cos(s)], axis=-1)
    if rule == "rings":
        return _tabulated_rings(altitude_km, table, RING_CAP_NODES if nodes is None else tuple(nodes), sun,
                                (sun_deg, face_deg, azimuth_deg, view_azimuth_deg), earth_view)
    if rule != "azimuthal":
        raise ValueError(f"rule must be 'azimuthal' or 'rings', got {rule!r}")
    cap = cap_quadrature(sun, np.array([0.0, 0.0, 1.0]), np.full(s.shape, altitude_km), *(nodes or CAP_NODES))
    weights = cap.weights_sr[0]

    def responses(azimuths):  # every node against every grid normal: (M, faces * azimuths * D)
        f, a = np.meshgrid(np.radians(face_deg), np.radians(azimuths), indexing="ij")
        normals = np.stack([np.sin(f) * np.cos(a), np.sin(f) * np.sin(a), np.cos(f)])  # in the cap's frame
        return _nearest_responses(table, cap.local, normals.reshape(3, -1)).reshape(weights.size, -1).astype(float)

    albedo = (weights * np.clip(cap.cos_solar_zenith, 0.0, None)) @ responses(azimuth_deg)
    albedo = albedo.reshape(sun_deg.shape + face_deg.shape + azimuth_deg.shape + table.shape[1:])
    # Detector first: each detector's table is one contiguous block for the interpolation's lookups.
    albedo = np.ascontiguousarray(np.moveaxis(albedo, -1, 0), dtype=np.float32)
    if not earth_view:
        return CapIntegralTable(altitude_km, sun_deg, face_deg, azimuth_deg, None, albedo, None)
    view = (weights @ responses(view_azimuth_deg)).reshape(face_deg.shape + view_azimuth_deg.shape + table.shape[1:])
    return CapIntegralTable(altitude_km, sun_deg, face_deg, azimuth_deg, view_azimuth_deg, albedo,
                            np.ascontiguousarray(np.moveaxis(view, -1, 0), dtype=np.float32))


def _tabulated_rings(altitude_km, table, nodes, sun, grid, earth_view):
    """:func:`tabulate_cap_integrals` of ``rule="rings"``: every grid normal a plate of :func:`_ring_integrals`."""
    sun_deg, face_deg, azimuth_deg, view_azimuth_deg = grid
    nadir = np.array([0.0, 0.0, 1.0])

    def normals(azimuths):  # the cap's frame (x, -y, z) in the body frame of nadir +Z
        f, a = np.meshgrid(np.radians(face_deg), np.radians(azimuths), indexing="ij")
        return np.stack([np.sin(f) * np.cos(a), -np.sin(f) * np.sin(a), np.cos(f)], axis=-1).reshape(-1, 3)

    plates = normals(azimuth_deg)
    albedo = np.stack([_ring_integrals(one, nadir, altitude_km, table, nodes, plates, albedo_only=True)
                       for one in sun], axis=1)
    albedo = albedo.reshape((table.shape[1],) + sun_deg.shape + face_deg.shape + azimuth_deg.shape)
    albedo = np.ascontiguousarray(albedo, dtype=np.float32)
    if not earth_view:
        return CapIntegralTable(altitude_km, sun_deg, face_deg, azimuth_deg, None, albedo, None)
    view = _ring_integrals(sun[0], nadir, altitude_km, table, nodes, normals(view_azimuth_deg))[:, 1]
    view = np.ascontiguousarray(view.reshape((table.shape[1],) + face_deg.shape + view_azimuth_deg.shape),
                                dtype=np.float32)
    return CapIntegralTable(altitude_km, sun_deg, face_deg, azimuth_deg, view_azimuth_deg, albedo, view)


def _cells(values, grid):
    """Lower grid index and fraction of ``values`` on a uniform ``grid`` (clamped to its ends)."""
    position = np.clip((values - grid[0]) / (grid[1] - grid[0]), 0.0, grid.size - 1)
    index = np.minimum(position.astype(np.int32), grid.size - 2)
    return index, (position - index).astype(np.float32)


def _table_geometry(cap_table, sun, nadir):
    """Each face's cells in the table: the Sun's (index, fraction) (..., 1), the face's (..., 6) and
    its azimuth (deg, (..., 6))."""
    sun, nadir = np.broadcast_arrays(np.asarray(sun, float), np.asarray(nadir, float))
    cos_sun = np.sum(sun * nadir, axis=-1, keepdims=True)
    across = _sun_azimuth_axis(sun, nadir)  # the frame cap_quadrature puts its nodes in
    x, y, z = across @ FACE_NORMALS.T, np.cross(nadir, across) @ FACE_NORMALS.T, nadir @ FACE_NORMALS.T
    return (_cells(np.degrees(np.arccos(np.clip(cos_sun, -1.0, 1.0))), cap_table.sun_deg),
            _cells(np.degrees(np.arccos(np.clip(z, -1.0, 1.0))), cap_table.face_deg),
            np.degrees(np.abs(np.arctan2(y, x))))


def _interpolated(values, cells, strides):
    """Multilinear interpolation in each detector's table of ``values`` (D, ...): its cells' corners,
    one per combination of lower and upper index along every axis, weighted by their fractions."""
    corners = [(0, 1.0)]
    for (index, fraction), stride in zip(cells, strides):
        corners = [(offset + step * stride, weight * w) for offset, weight in corners
                   for step, w in ((0, 1 - fraction), (1, fraction))]
    base = sum(index.astype(np.intp) * stride for (index, _), stride in zip(cells, strides))
    index = base[..., None] + np.array([offset for offset, _ in corners], dtype=np.intp)
    weights = np.stack(np.broadcast_arrays(*(w for _, w in corners)), axis=-1).astype(np.float32)
    # np.take on each detector's block: several times faster than fancy indexing of a (..., D) table.
    return np.stack([np.einsum("...c,...c->...", weights, np.take(v.reshape(-1), index)) for v in values])


def _interpolated_albedo(t, geometry):
    sun, face, azimuth = geometry
    n_face, n_az = t.face_deg.size, t.azimuth_deg.size
    return _interpolated(t.albedo, [sun, face, _cells(azimuth, t.azimuth_deg)], [n_face * n_az, n_az, 1])


def interpolate_albedo_kernel(cap_table, sun, nadir):
    """The albedo kernel alone, ``interpolate_cap_integrals(...)[:, 0]``: (D, ..., 6), sr, float32.

    Parameters
    ----------
    cap_table : CapIntegralTable
        The tabulated kernels (:func:`tabulate_cap_integrals`; ``earth_view=False`` is enough).
    sun, nadir : ndarray, shape (..., 3)
        Unit vectors to the Sun and to the Earth's centre, body frame.

    Returns
    -------
    ndarray of float32, shape (D, ..., 6)
        ``sum w_sr max(cos sz, 0) g(n . d)`` of each face, sr.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c])
    >>> cap_table = pc.earth.tabulate_cap_integrals(600.0, table, earth_view=False)
    >>> kernel = pc.earth.interpolate_albedo_kernel(cap_table, np.array([0.0, 0.6, 0.8]), np.array([0.0, 0.0, -1.0]))
    >>> kernel.shape, kernel.dtype, round(float(kernel[0, 5]), 3)
    ((1, 6), dtype('float32'), 2.083)
    """
    return _interpolated_albedo(cap_table, _table_geometry(cap_table, sun, nadir))


def interpolate_cap_integrals(cap_table, sun, nadir):
    """:func:`cap_integrals` from a :class:`CapIntegralTable`, linear in its three angles.

    At the table's altitude, within 1e-3 of each kernel's peak of the quadrature (checked in the tests
    over random scenes), for a sixth of its cost: estimators that predict the Earth's share many times.

    Parameters
    ----------
    cap_table : CapIntegralTable
        The tabulated kernels (:func:`tabulate_cap_integrals`), with the Earth view.
    sun, nadir : ndarray, shape (..., 3)
        Unit vectors to the Sun and to the Earth's centre, body frame.

    Returns
    -------
    ndarray, shape (D, 2, ..., 6)
        As :func:`cap_integrals`, sr.

    Raises
    ------
    ValueError
        If the table was built without the Earth view (``earth_view=False``).

    Examples
    --------
    A coarse table (5 deg steps, quick to build) against the quadrature's 2.083 and 2.624 sr:

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> table = pc.earth.response_table([lambda c: c])
    >>> cap_table = pc.earth.tabulate_cap_integrals(600.0, table, steps_deg=(5.0, 5.0, 15.0, 5.0))
    >>> kernels = pc.earth.interpolate_cap_integrals(cap_table, np.array([0.0, 0.6, 0.8]), np.array([0.0, 0.0, -1.0]))
    >>> kernels.shape, [round(float(k), 3) for k in kernels[0, :, 5]]
    ((1, 2, 6), [2.082, 2.624])
    """
    if cap_table.earth_view is None:
        raise ValueError("this CapIntegralTable was built without the Earth view (earth_view=False)")
    geometry = _table_geometry(cap_table, sun, nadir)
    view = _interpolated(cap_table.earth_view, [geometry[1], _cells(geometry[2], cap_table.view_azimuth_deg)],
                         [cap_table.view_azimuth_deg.size, 1])
    return np.stack([_interpolated_albedo(cap_table, geometry), view], axis=1).astype(float)


@lru_cache(maxsize=1)
def _cosine_table():
    return response_table([lambda c: c])


@lru_cache(maxsize=1)
def _fine_cosine_table():
    """A cosine table fine enough for the split rule's accuracy (its nearest-row lookup within 1e-5)."""
    return response_table([lambda c: c], size=65536)


def earth_ir_spectral_irradiance(wavelength_m, incidence_deg, altitude_km, temperature_K=288.0):
    """Spectral irradiance of the Earth's own emission on a flat plate, W m^-2 m^-1.

    The Earth as a blackbody sphere at ``temperature_K``: E(lambda) = pi B(lambda, T) F(theta, h), F the
    plate-to-sphere view factor. Broadcast: wavelength along the last axis of the result.

    Parameters
    ----------
    wavelength_m : float or array_like, shape (K,)
        Wavelengths, m.
    incidence_deg : float or array_like
        Angle between the plate's normal and nadir, deg.
    altitude_km : float or array_like
        Altitude, km. Broadcast against ``incidence_deg``.
    temperature_K : float
        The Earth's temperature, K (the thesis's 288 K).

    Returns
    -------
    ndarray, shape (..., K)
        Spectral irradiance, W m^-2 m^-1; the leading shape is that of ``incidence_deg`` and
        ``altitude_km`` broadcast.

    Raises
    ------
    ValueError
        If an altitude, wavelength or the temperature is out of range.

    References
    ----------
    Karel 2013, ch. 2 (the Earth as a 288 K blackbody, its peak near 10 um).

    Examples
    --------
    >>> import pilsencube as pc
    >>> e = pc.earth.earth_ir_spectral_irradiance([10e-6, 20e-6], [0.0, 90.0], 600.0)
    >>> e.shape, f"{e[0, 0] * 1e-6:.1f} W m^-2 um^-1"
    ((2, 2), '21.3 W m^-2 um^-1')
    """
    f = plate_sphere_view_factor(incidence_deg, altitude_km)
    return np.pi * planck_radiance(np.asarray(wavelength_m), temperature_K) * np.asarray(f)[..., None]


def earth_ir_irradiance_W_m2(incidence_deg, altitude_km, temperature_K=288.0):
    """Total irradiance of the Earth's emission on a flat plate: sigma T^4 F(theta, h), W/m^2.

    Parameters
    ----------
    incidence_deg : float or array_like
        Angle between the plate's normal and nadir, deg.
    altitude_km : float or array_like
        Altitude, km. Broadcast against ``incidence_deg``.
    temperature_K : float
        The Earth's temperature, K.

    Returns
    -------
    ndarray
        Irradiance, W/m^2, the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        If an altitude or the temperature is out of range.

    References
    ----------
    Karel 2013, ch. 2.

    Examples
    --------
    >>> import numpy as np
    >>> import pilsencube as pc
    >>> np.round(pc.earth.earth_ir_irradiance_W_m2([0.0, 90.0], 600.0), 1).tolist()  # W/m^2
    [325.8, 97.1]
    """
    return stefan_boltzmann_exitance(temperature_K) * plate_sphere_view_factor(incidence_deg, altitude_km)


def albedo_irradiance_W_m2(sun, nadir, altitude_km, albedo=0.30, model="physical", solar_constant_W_m2=None,
                           rule="azimuthal"):
    """Sunlight reflected by the Earth onto each face of the cube (a cosine receiver), W/m^2.

    Parameters
    ----------
    sun, nadir : array_like, shape (..., 3)
        Unit vectors to the Sun and to the Earth's centre, body frame.
    altitude_km : float or array_like, shape (...)
        Altitude, km.
    albedo : float
        The Earth's albedo (dimensionless).
    model : {"physical", "uniform"}
        ``"physical"``: Lambertian reflection of the sunlit part of the visible cap, each point at its
        own solar zenith angle. ``"uniform"``: the thesis's picture (eq. 3.2), the whole visible cap
        lit as if the Sun were overhead everywhere, S a F(theta), whatever the Sun's position.
        The physical integral is :func:`cap_integrals`, the one :func:`pilsencube.simulate` uses.
    solar_constant_W_m2 : float, optional
        Solar irradiance at the Earth, W/m^2. Defaults to :data:`pilsencube.constants.SOLAR_CONSTANT_W_M2`.
    rule : {"azimuthal", "split", "rings", "closed"}
        The physical model's quadrature (:func:`cap_integrals`): ``"azimuthal"``, the forward model's
        (:func:`pilsencube.simulate`), ``"split"``, within 0.01 % (median) of the exact integral,
        ``"rings"``, within 0.001 % (median) and 0.14 % (worst face), or ``"closed"``, its azimuth in
        closed form, within 0.0002 % (median) and 0.05 % (worst face).

    Returns
    -------
    ndarray, shape (..., 6)
        Irradiance on faces 1 ... 6, W/m^2.

    Raises
    ------
    ValueError
        If ``model`` is neither ``"physical"`` nor ``"uniform"``, or an altitude is out of range.

    References
    ----------
    Karel 2013, eq. (3.2) (the uniform picture, albedo 0.3).

    Examples
    --------
    The Sun 36.9 deg from the local zenith: the physical model's face 6 (looking down) gets less than
    the uniform picture's, which lights the whole cap as if the Sun were overhead.

    >>> import numpy as np
    >>> import pilsencube as pc
    >>> sun, nadir = np.array([0.0, 0.6, 0.8]), np.array([0.0, 0.0, -1.0])
    >>> np.round(pc.earth.albedo_irradiance_W_m2(sun, nadir, 600.0), 1).tolist()
    [80.8, 87.5, 80.8, 74.2, 0.0, 270.8]
    >>> round(float(pc.earth.albedo_irradiance_W_m2(sun, nadir, 600.0, model="uniform")[5]), 1)
    341.0
    >>> # The split rule: the side faces 0.7 % lower (the azimuthal rule's error across their horizons).
    >>> np.round(pc.earth.albedo_irradiance_W_m2(sun, nadir, 600.0, rule="split"), 1).tolist()
    [80.3, 86.9, 80.3, 73.6, 0.0, 270.8]
    >>> np.round(pc.earth.albedo_irradiance_W_m2(sun, nadir, 600.0, rule="rings"), 1).tolist()
    [80.3, 86.9, 80.3, 73.6, 0.0, 270.8]
    """
    s0 = SOLAR_CONSTANT_W_M2 if solar_constant_W_m2 is None else solar_constant_W_m2
    sun = np.asarray(sun, dtype=float)
    nadir = np.asarray(nadir, dtype=float)
    if model == "uniform":
        incidence = np.degrees(np.arccos(np.clip(nadir @ FACE_NORMALS.T, -1, 1)))
        return s0 * albedo * plate_sphere_view_factor(incidence, np.asarray(altitude_km)[..., None])
    if model != "physical":
        raise ValueError(f"model must be 'physical' or 'uniform', got {model!r}")
    table = _cosine_table() if rule == "azimuthal" else _fine_cosine_table()
    if rule in ("rings", "closed"):  # the albedo alone: the Earth's disk is not asked for
        kernel = _ring_integrals(sun, nadir, altitude_km, table, RING_CAP_NODES if rule == "rings" else
                                 CLOSED_CAP_NODES, albedo_only=True, closed=rule == "closed")[0]
        return s0 * albedo / np.pi * kernel
    return s0 * albedo / np.pi * cap_integrals(sun, nadir, altitude_km, table, rule=rule)[0, 0]
