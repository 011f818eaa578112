"""Issue 22: bad and extreme inputs get a clear error naming the argument, or NaN where that is documented.

One test (or a few) per cause of the issue, each with the input the issue reported and one of our own.
"""
import json
import time
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pilsencube as pc
from pilsencube import orbit

EPOCH = np.datetime64("2026-03-20T00:00:00", "ns")


def with_checksum(line):
    return line[:68] + str(orbit.tle_checksum(line))


# A low orbit with a large drag term: SGP4 reports it decayed about three weeks after its epoch.
DECAYING_TLE = (with_checksum("1 99999U 26001A   26172.50000000  .00000300  00000-0  25000-2 0  999"),
                with_checksum("2 99999  97.7877  67.5000 0001000  90.0000 270.0000 15.89338871    1"))


# ------------------------------------------------------------------ 1. dates outside datetime64[ns]
@pytest.mark.parametrize("t", ["3000-01-01", np.datetime64("3000-01-01"), np.datetime64("1600-06-01", "D"),
                               np.array(["2026-01-01", "2300-01-01"])])
def test_times_outside_datetime64_ns_are_refused(t):
    with pytest.raises(ValueError, match="t must be within 1678"):
        orbit.as_times(t)
    with pytest.raises(ValueError, match="t must be within"):
        orbit.altitude_km(orbit.example_orbit(), t)


def test_time_range_over_centuries_is_refused_not_nat():
    with pytest.raises(ValueError, match="ends after 2262"):
        orbit.time_range(np.datetime64("2000-01-01"), 300 * 365.25 * 86400.0, 30 * 86400.0)
    with pytest.raises(ValueError, match="ends after"):
        orbit.time_range(np.datetime64("2261-12-31"), 2 * 86400.0, 3600.0)


# ---------------------------------------------------------------------------------- 2. bad TLEs
@pytest.mark.parametrize("line1, line2, message", [
    (orbit.EXAMPLE_TLE[0], orbit.EXAMPLE_TLE[1].replace("97.7877", "97.7878"), "line2 fails its checksum"),
    (orbit.EXAMPLE_TLE[0].replace("26172.5", "26173.5"), orbit.EXAMPLE_TLE[1], "line1 fails its checksum"),
    (orbit.EXAMPLE_TLE[0], orbit.EXAMPLE_TLE[1][:60], "line2 must be 69 characters"),
    (orbit.EXAMPLE_TLE[0][:40], orbit.EXAMPLE_TLE[1], "line1 must be 69 characters"),
    (orbit.EXAMPLE_TLE[1], orbit.EXAMPLE_TLE[0], "line1 must start with '1 '"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace("97.7877", "97.78x7")), r"columns 9-16 \(inclination\)"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace("2 99999", "2 99998")), "different satellites"),
    (orbit.EXAMPLE_TLE[0], with_checksum(orbit.EXAMPLE_TLE[1].replace(" 97.7877", "197.7877")), "inclination must be"),
])
def test_malformed_tles_are_refused(line1, line2, message):
    with pytest.raises(ValueError, match=message):
        orbit.from_tle(line1, line2)
    with pytest.raises(ValueError, match=message):
        orbit.TLEOrbit(line1.strip(), line2.strip())


def test_the_example_tle_passes_its_checks():
    orbit.check_tle(*orbit.EXAMPLE_TLE)
    assert all(int(line[68]) == orbit.tle_checksum(line) for line in orbit.EXAMPLE_TLE)


# ---------------------------------------------------------------------------------- 3. decayed orbits
@pytest.mark.parametrize("days", [60, 100, 400])
def test_propagation_past_a_decay_is_refused(days):
    o = orbit.from_tle(*DECAYING_TLE)
    assert orbit.altitude_km(o, o.epoch + np.timedelta64(10, "D")) > 200  # before the decay: fine
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 400 days also warns of the extrapolation
        with pytest.raises(ValueError, match="decayed"):
            orbit.altitude_km(o, o.epoch + np.timedelta64(days, "D"))
        with pytest.raises(ValueError, match="decayed"):  # also when the time before the decay comes first
            orbit.altitude_km(o, np.array([o.epoch, o.epoch + np.timedelta64(days, "D")]))


def test_sgp4_warns_far_from_the_epoch():
    o = orbit.example_orbit()
    with pytest.warns(UserWarning, match="extrapolated 7305 days"):
        o.state(o.epoch + np.timedelta64(7305, "D"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        o.state(orbit.time_range(o.epoch, 365 * 86400.0, 86400.0))  # the book's year: no warning


# ------------------------------------------------------------- 7. TLE cost follows the samples
def test_tle_cost_follows_the_samples_not_the_span():
    o = orbit.example_orbit()
    t = np.array([o.epoch, o.epoch + np.timedelta64(12 * 365, "D")])
    begin = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rotation = o.teme_to_gcrs(t)
        o.state(t)
    assert time.perf_counter() - begin < 2.0
    # Each matrix is skyfield's at that time, as the hourly interpolation is to 1e-12.
    dense = o.teme_to_gcrs(orbit.time_range(o.epoch, 7200.0, 600.0))
    np.testing.assert_allclose(rotation[0], dense[0], atol=1e-12)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", rotation, rotation), np.broadcast_to(np.eye(3), (2, 3, 3)),
                               atol=1e-12)


# ---------------------------------------------------------------- 13. bad steps and sample counts
@pytest.mark.parametrize("duration, step, message", [
    (60.0, 0.0, "step_s > 0"), (60.0, -1.0, "step_s > 0"), (np.nan, 1.0, "duration_s must be one finite"),
    (60.0, np.inf, "step_s must be one finite"), (-5.0, 1.0, "duration_s must be >= 0"),
    ("sixty", 1.0, "duration_s must be"), (1e9, 1e-3, "more than MAX_TIMES"),
])
def test_time_range_refuses_bad_steps(duration, step, message):
    with pytest.raises(ValueError, match=message):
        orbit.time_range(EPOCH, duration, step)


def test_numbers_are_not_times():
    for t in (0, 1.7e18, [1, 2]):
        with pytest.raises(ValueError, match="t must be numpy.datetime64"):
            orbit.as_times(t)
    assert orbit.as_times([]).shape == (0,)
    assert orbit.as_times("2026-01-01") == np.datetime64("2026-01-01", "ns")


# ------------------------------------------------------------------------ 11. empty time arrays
def test_empty_times_give_empty_states():
    empty = orbit.as_times([])
    for o in (orbit.example_orbit(), orbit.CircularOrbit(600.0, 97.0, 0.0, EPOCH)):
        r, v = o.state(empty)
        assert r.shape == v.shape == (0, 3)
