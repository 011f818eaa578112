"""Attitude from the 18 readings: the thesis's algorithm and a vector estimator.

``estimate(readings, method="thesis" | "vector")`` returns an :class:`Estimate`: azimuth and elevation
of the Sun and of the Earth (nadir) in the body frame, degrees, NaN where undetermined.
"""
from .common import Estimate
from .thesis import thesis_estimate
from .least_squares import least_squares_estimate
from .vector import vector_estimate

METHODS = ("thesis", "vector", "least_squares")


def estimate(readings, method="thesis", model="published"):
    """Azimuth and elevation of the Sun and the Earth from a batch of readings.

    Parameters
    ----------
    readings : pilsencube.Readings
    method : {"thesis", "vector", "least_squares"}
        ``"thesis"``: sec. 5.3 and script D.5 (TPS selects the Earth's faces, 5 deg codes, the azimuth and
        elevation rules, the Sun credibility report), vectorised, bugs fixed (see the errata).
        ``"vector"``: the same face split, but each reading inverted continuously on the model's curve into
        an angle of incidence, the direction rebuilt as (cos1 - cos3, cos2 - cos4, cos5 - cos6); the Earth
        from the six thermopiles, the Sun from all photodiodes after subtracting the predicted albedo.
        ``"least_squares"``: the four angles that make the forward model reproduce all 18 readings best
        (Levenberg-Marquardt from the vector estimate).
    model : {"published", "thesis", "physical"}
        The tables: the thesis's quantisers as printed (``"published"``, thesis method only), or generated
        from the thesis's or the physical forward model (use the one that made the readings).

    Returns
    -------
    Estimate
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if model not in ("published", "thesis", "physical"):
        raise ValueError(f"model must be 'published', 'thesis' or 'physical', got {model!r}")
    if not all(hasattr(readings, f) for f in ("epd_A", "bpw_A", "tps_C")):
        raise ValueError(f"readings must be a pilsencube.Readings, got {type(readings).__name__}")
    if method == "thesis":
        return thesis_estimate(readings, model)
    tables = "thesis" if model == "published" else model
    if method == "least_squares":
        return least_squares_estimate(readings, tables)
    return vector_estimate(readings, tables)


__all__ = ["Estimate", "estimate", "thesis_estimate", "vector_estimate", "least_squares_estimate", "METHODS"]
