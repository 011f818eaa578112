"""Estimators measured against the truth: scenes spread over the sphere, errors, the rules' own geometry."""
import numpy as np

from .attitude import estimate
from .attitude.common import angular_error_deg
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

    Each face that faces the direction gets beta = 90 deg - its incidence angle; the rules then give
    elevation beta(5) or -beta(6) and azimuth beta(2), 360 - beta(4), 180 - beta(2), 180 + beta(4), ...

    Returns
    -------
    az_deg, el_deg : ndarray
    """
    d = as_unit_vectors(direction)
    cosines = d @ FACE_NORMALS.T
    beta = np.degrees(np.arcsin(np.clip(cosines, 0, 1)))  # 90 - incidence, for faces in front
    lit = cosines > 1e-12
    el = np.where(lit[..., 4], beta[..., 4], np.where(lit[..., 5], -beta[..., 5], 0.0))
    x1, y2, x3, y4 = lit[..., 0], lit[..., 1], lit[..., 2], lit[..., 3]
    b2, b4 = beta[..., 1], beta[..., 3]
    az = np.select([x1 & y2, x1 & y4, x1, x3 & y2, x3 & y4, x3, y2, y4],
                   [b2, 360 - b4, 0 * b2, 180 - b2, 180 + b4, 180 + 0 * b2, 90 + 0 * b2, 270 + 0 * b2], default=np.nan) % 360
    return az, el


__all__ = ["fibonacci_sphere", "uniform_scenes", "error_study", "summary", "exact_rule_azel"]
