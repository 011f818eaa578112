"""Estimators measured against the truth: scenes spread over the sphere, errors, the rules' own geometry."""
import numpy as np

from .attitude import estimate
from .attitude.common import angular_error_deg
from .attitude.thesis import apply_rules
from .geometry import FACE_NORMALS, as_unit_vectors, vector_to_azel
from .scene import Scene, simulate


def fibonacci_sphere(n):
    """``n`` nearly uniform unit vectors (the golden-angle spiral), shape (n, 3)."""
    if int(n) != n or n < 1:
        raise ValueError("n must be a whole number >= 1")
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = np.pi * (1 + 5**0.5) * i
    r = np.sqrt(1 - z**2)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], -1)


def uniform_scenes(n, rng, altitude_km=600.0):
    """Sun directions on a Fibonacci sphere, nadir directions drawn uniformly (seeded), ``n`` scenes."""
    nadir = as_unit_vectors(rng.normal(size=(n, 3)))
    return Scene(sun=fibonacci_sphere(n), nadir=nadir, altitude_km=altitude_km)


def error_study(scene, forward_model, method, tables):
    """Estimate every scene and compare with the truth.

    Returns
    -------
    dict
        ``sun_error_deg``, ``earth_error_deg`` (angle between estimated and true directions, NaN where
        undetermined), ``sun_az_error_deg``, ``sun_el_error_deg`` (signed, azimuth wrapped to +-180), the
        same for the Earth, the estimate, and the true az/el.
    """
    readings = simulate(scene, model=forward_model)
    est = estimate(readings, method=method, model=tables)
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
    """Fraction determined and the median, 90th percentile and maximum angular error, deg."""
    err = study[f"{body}_error_deg"]
    if body == "sun":
        err = err[~study["eclipsed"]]
    ok = np.isfinite(err)
    if not ok.any():
        return {"determined": 0.0, "median": np.nan, "p90": np.nan, "max": np.nan}
    return {"determined": float(ok.mean()), "median": float(np.median(err[ok])), "p90": float(np.percentile(err[ok], 90)),
            "max": float(err[ok].max())}


def exact_rule_azel(direction):
    """The thesis's rules of sec. 5.3.2 applied to exact (unquantised) angles: the geometry alone.

    Each face that faces the direction gets beta = 90 deg - its incidence angle, then
    :func:`pilsencube.attitude.thesis.apply_rules`.

    Returns
    -------
    az_deg, el_deg : ndarray
    """
    cosines = as_unit_vectors(direction) @ FACE_NORMALS.T
    return apply_rules(cosines > 1e-12, np.degrees(np.arcsin(np.clip(cosines, 0, 1))))


__all__ = ["fibonacci_sphere", "uniform_scenes", "error_study", "summary", "exact_rule_azel"]
