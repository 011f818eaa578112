"""Every number of the thesis next to the package's value (Karel 2013; see the book's reproduction page).

Each :class:`Record` holds a number as the thesis prints it (reference data from
:mod:`pilsencube.thesis_data`, with where it is printed) and the value the package computes for it
independently. A record that does not agree carries a note that says why for that record and names
the numbered erratum of the book (``see erratum E7``) with the evidence.
"""
from dataclasses import asdict, dataclass
import re

import numpy as np

from . import detectors as det
from . import noise
from . import thesis_data as td
from .attitude import estimate
from .attitude.common import face_split
from .attitude.thesis import apply_rules
from .constants import ASTRONOMICAL_UNIT_M, EARTH_RADIUS_M, SUN_RADIUS_M, ZERO_CELSIUS_K
from .earth import angular_radius_deg
from .electronics import THESIS_ELECTRONICS, averaged_reading_rms_V
from .evaluate import exact_rule_azel, fibonacci_sphere, uniform_scenes
from .geometry import FACE_NORMALS, azel_to_vector, vector_to_azel
from .lut import azimuth_table_deg, elevation_table_deg
from .quantize import CODE_UNUSED, N_STATES, THESIS_QUANTIZERS, pack, quantizers_for
from .scene import Readings, face_sweep, simulate
from .spectra import am0_spectrum, integrate_spectrum, stefan_boltzmann_exitance, wien_peak_wavelength_m

#: Relative difference within which a record agrees unless it states its own tolerance.
NOTE_THRESHOLD = 0.05
#: The altitude the package's geometry uses where the thesis gives none, km.
ALTITUDE_KM = 600.0
#: A note names its erratum like this.
ERRATUM_PATTERN = re.compile(r"see erratum (E\d+)")

#: Record groups in the thesis's order: name prefix -> the part of the thesis it reproduces.
GROUPS = {
    "ch2/": "Thesis ch. 2: the Sun and the Earth as sources",
    "B.1/": "Appendix B.1: the TPS 230 datasheet",
    "sec3.2/": "Section 3.2: detector areas",
    "C.1/": "Table C.1: photocurrents",
    "D.2/": "Scripts D.2-D.4: the thermopile",
    "D.3/": "Scripts D.2-D.4: the thermopile",
    "D.6.5/": "Script D.6.5: the TPS quantiser kvatps",
    "D.6/": "Scripts D.6.1-D.6.4: quantiser values not in Table C.1",
    "eq4": "Section 4.1: the noise calculation",
    "ch4.1/": "Section 4.1: the noise calculation",
    "ch4.2/": "Section 4.2: LTspice and the noise in degrees",
    "C.2/": "Table C.2: signal-to-noise ratios",
    "sec5.1/": "Sections 5.1-5.3.3: how the cube is lit",
    "sec5.2/": "Sections 5.1-5.3.3: how the cube is lit",
    "sec5.3.3/": "Sections 5.1-5.3.3: how the cube is lit",
    "sec5.3.2/": "Section 5.3.2: the worked examples",
    "sec5.3.4/": "Sections 5.3.4-5.3.5: codes and tables",
    "sec5.3.5/": "Sections 5.3.4-5.3.5: codes and tables",
    "C.3/": "Table C.3: the elevation table",
    "D.5/": "Script D.5 and thesis ch. 6: the algorithm's printed results",
    "ch6/": "Script D.5 and thesis ch. 6: the algorithm's printed results",
}


@dataclass(frozen=True)
class Record:
    """One thesis number next to the package's value.

    Attributes
    ----------
    name : str
        ``<thesis source>/<what>``, e.g. ``C.1/EPD sun/40``; the prefix names its group (:data:`GROUPS`).
    thesis : float
        The number as printed, in the record's SI ``unit``.
    value : float
        The package's value, same unit; NaN where the thesis does not print the inputs it needs (the
        note says).
    unit : str
        SI unit of ``thesis`` and ``value`` (``"A"``, ``"V"``, ``"degC"``, ``"deg"``, ``"1"`` for a
        fraction, ...).
    rel_error : float
        ``(value - thesis) / abs(thesis)``, dimensionless.
    note : str
        Why this record differs (or what it shows), ending with the erratum: ``see erratum E<n>``.
    source : str
        Where the thesis prints the number (section, table or script, and the seed's line).
    agrees : bool
        Within the record's tolerance (5 % unless the print's precision says otherwise).

    Examples
    --------
    >>> from pilsencube.reproduce import Record
    >>> r = Record("C.1/EPD sun/0", thesis=6.18e-6, value=6.25e-6, unit="A", rel_error=0.0113)
    >>> r.agrees, f"{r.rel_error:+.1%}"
    (True, '+1.1%')
    """

    name: str
    thesis: float
    value: float
    unit: str
    rel_error: float
    note: str = ""
    source: str = ""
    agrees: bool = True

    def as_dict(self):
        """The record as a plain dict (field name -> value), e.g. for a table or JSON.

        Returns
        -------
        dict
            ``name``, ``thesis``, ``value``, ``unit``, ``rel_error``, ``note``, ``source``, ``agrees``.

        Examples
        --------
        >>> from pilsencube.reproduce import Record
        >>> Record("C.1/EPD sun/0", 6.18e-6, 6.25e-6, "A", 0.0113).as_dict()["unit"]
        'A'
        """
        return asdict(self)


def group_of(name):
    """The thesis source a record name belongs to (a :data:`GROUPS` value).

    Parameters
    ----------
    name : str
        A record's name, ``<thesis source>/<what>``.

    Returns
    -------
    str
        The title of the first :data:`GROUPS` prefix the name starts with.

    Raises
    ------
    ValueError
        If no prefix of :data:`GROUPS` matches.

    Examples
    --------
    >>> from pilsencube.reproduce import group_of
    >>> group_of("C.1/EPD sun/40")
    'Table C.1: photocurrents'
    """
    for prefix, title in GROUPS.items():
        if name.startswith(prefix):
            return title
    raise ValueError(f"record {name!r} has no group")


def _rel_error(value, thesis):
    if thesis == 0:
        return 0.0 if value == 0 else float("nan")
    return float((value - thesis) / abs(thesis))


def _record(name, thesis, value, unit, source, note="", *, rtol=None, atol=0.0, agrees=None, always=False):
    """A record. It agrees when ``|value - thesis| <= atol + rtol |thesis|`` (or by ``agrees``, a computed
    comparison); ``rtol`` defaults to 5 %, or to 0 when ``atol`` (half the printed precision) is given.
    The note is kept when it does not agree, or with ``always`` (a note that explains an agreeing
    record). A record that does not agree must have a note, and every note names its erratum."""
    thesis, value = float(thesis), float(value)
    if rtol is None:
        rtol = 0.0 if atol else NOTE_THRESHOLD
    if agrees is None:
        agrees = bool(np.isfinite(value) and abs(value - thesis) <= atol + rtol * abs(thesis))
    keep = note if (always or not agrees) else ""
    if not agrees and not note:
        raise ValueError(f"record {name!r} is off and has no note")
    if keep and not ERRATUM_PATTERN.search(keep):
        raise ValueError(f"the note of {name!r} names no erratum")
    return Record(name, thesis, value, unit, _rel_error(value, thesis), keep, source, bool(agrees))


# ---------------------------------------------------------------- chapter 2

def solar_band_shares():
    """Shares of the AM0 spectrum below, within and above ch. 2's visible band (400-750 nm), fractions.

    Returns
    -------
    dict of str -> float
        ``"UV"`` (below 400 nm), ``"visible"`` (400-750 nm) and ``"IR"`` (above 750 nm): each band's part
        of the integrated AM0 irradiance (:func:`pilsencube.spectra.am0_spectrum`), dimensionless,
        summing to 1.

    References
    ----------
    Karel 2013, ch. 2: "roughly 10 % UV, 40 % visible, 50 % IR"; the spectrum is ASTM G173-03's AM0.

    Examples
    --------
    >>> from pilsencube.reproduce import solar_band_shares
    >>> {band: f"{share:.1%}" for band, share in solar_band_shares().items()}
    {'UV': '7.7%', 'visible': '43.8%', 'IR': '48.4%'}
    """
    wavelength, irradiance = am0_spectrum()
    lo, hi = td.VISIBLE_BAND_M
    total = integrate_spectrum(wavelength, irradiance)
    return {band: integrate_spectrum(wavelength, irradiance, a, b) / total
            for band, (a, b) in {"UV": (None, lo), "visible": (lo, hi), "IR": (hi, None)}.items()}


def sun_effective_temperature_K(solar_constant_W_m2=td.CH2["solar constant"][0]):
    """The Sun's effective temperature from the solar constant by Stefan-Boltzmann, K.

    Solves sigma T^4 (R_sun / AU)^2 = S for T.

    Parameters
    ----------
    solar_constant_W_m2 : float
        Irradiance at 1 AU, W/m² (default the thesis's 1366 W/m²).

    Returns
    -------
    float
        Effective temperature of the photosphere, K.

    References
    ----------
    Karel 2013, ch. 2 (about 5800 K; sec. 5.2: 5780 K).

    Examples
    --------
    >>> from pilsencube.reproduce import sun_effective_temperature_K
    >>> round(sun_effective_temperature_K()), round(sun_effective_temperature_K(1361.0))  # K
    (5777, 5772)
    """
    unit_exitance = stefan_boltzmann_exitance(1.0)
    return float((solar_constant_W_m2 * (ASTRONOMICAL_UNIT_M / SUN_RADIUS_M) ** 2 / unit_exitance) ** 0.25)


def chapter2_records():
    """Chapter 2's numbers (the Sun and the Earth as sources) next to the package's.

    The Sun's effective temperature, the solar constant, the UV/visible/IR split of sunlight, the Wien
    peaks of the Sun and the Earth, the Earth's mean temperature, the Sun-Earth distance, and the two
    numbers the package does not model (NaN values with a note).

    Returns
    -------
    list of Record
        Names ``ch2/<what>``; values in SI units (K, W/m2, m, fractions).

    References
    ----------
    Karel 2013, ch. 2.

    Examples
    --------
    >>> from pilsencube.reproduce import chapter2_records
    >>> solar = next(r for r in chapter2_records() if r.name == "ch2/solar constant")
    >>> solar.thesis, round(solar.value), solar.unit
    (1366.0, 1361, 'W/m2')
    """
    c = td.CH2
    shares = solar_band_shares()
    t_sun = sun_effective_temperature_K()
    # "About 5800 K" is printed to the hundred, sec. 5.2's 5780 K to the ten.
    records = [_record(f"ch2/{key}", c[key][0], t_sun, "K", c[key][2], atol=atol) for key, atol in (
        ("Sun effective temperature (Stefan-Boltzmann)", 50.0),
        ("Sun effective temperature (spectrum shape)", 50.0),
        ("Sun effective temperature (sec. 5.2)", 5.0))]
    records += [
        _record("ch2/solar constant", c["solar constant"][0], integrate_spectrum(*am0_spectrum()), "W/m2",
                c["solar constant"][2],
                "the package's AM0 spectrum integrates to today's 1361 W/m2, 0.4 % below the thesis's 1366;"
                " see erratum E1", always=True),
    ]
    for band in ("UV", "visible", "IR"):
        key = f"{band} share of the solar spectrum"
        # "Roughly 40 %, 50 % and the remaining 10 %": compared as the split the thesis states, to 5 %
        # relative (a share within half a ten-per-cent step would call 7.7 % "10 %").
        records.append(_record(f"ch2/{key}", c[key][0] / 100, shares[band], "1", c[key][2],
                               f"AM0 (ASTM G173) puts {shares[band]:.1%} of sunlight in ch. 2's {band} band,"
                               f" {_rel_error(shares[band], c[key][0] / 100):+.0%} of the thesis's round"
                               f" {c[key][0]:.0f} %; see erratum E26"))
    records.append(_record("ch2/Wien peak of the Sun", c["Wien peak of the Sun"][0],
                           wien_peak_wavelength_m(t_sun), "m", c["Wien peak of the Sun"][2]))
    records.append(_record("ch2/Wien peak of the Earth", c["Wien peak of the Earth"][0],
                           wien_peak_wavelength_m(288.0), "m", c["Wien peak of the Earth"][2]))
    records.append(_record("ch2/Earth mean temperature", c["Earth mean temperature"][0], 288.0 - ZERO_CELSIUS_K,
                           "degC", c["Earth mean temperature"][2], atol=0.5))
    records.append(_record("ch2/Sun-Earth distance", c["Sun-Earth distance"][0], ASTRONOMICAL_UNIT_M, "m",
                           c["Sun-Earth distance"][2]))
    why = {"Sun's core temperature": "a stellar-interior number: the package models the Sun as a 5772 K"
                                     " photosphere seen from outside",
           "sunlight through a cloudless atmosphere, up to": "the package has no atmosphere model: the"
                                                              " satellite sees the Earth from above it"}
    for key, (thesis, unit, source) in td.CH2_NOT_MODELLED.items():
        records.append(_record(f"ch2/{key}", thesis, np.nan, unit, source,
                               f"{why[key]}, so the {thesis:g} of {source} is not recomputed; see erratum E24"))
    return records


# ---------------------------------------------------------------- appendix B.1 and section 3.2

def detector_records():
    """Appendix B.1's TPS 230 output table and sec. 3.2's detector areas next to the package's.

    Returns
    -------
    list of Record
        ``B.1/TPS 230 output/<T> degC``: the datasheet's output (V) at each object temperature against the
        radiometric model (:func:`pilsencube.detectors.tps_output_for_temperature_V`), agreeing within 5 %
        or 0.005 mV; ``sec3.2/EPD active area`` and ``sec3.2/BPW active area``, m2.

    References
    ----------
    Karel 2013, appendix B.1 (the TPS 230 datasheet's table) and sec. 3.2.

    Examples
    --------
    >>> from pilsencube.reproduce import detector_records
    >>> bpw = next(r for r in detector_records() if r.name == "sec3.2/BPW active area")
    >>> round(bpw.thesis * 1e6, 2), round(bpw.value * 1e6, 2)  # mm2
    (7.5, 7.34)
    """
    records = []
    output = det.tps_output_for_temperature_V(td.TPS230_TABLE_OBJECT_C)
    for t_obj, printed, value in zip(td.TPS230_TABLE_OBJECT_C, td.TPS230_TABLE_OUTPUT_V, output):
        # Printed to 0.01 mV.
        records.append(_record(f"B.1/TPS 230 output/{t_obj:.0f} degC", printed, value, "V",
                               "appendix B.1, the datasheet's output table",
                               f"the radiometric model (one gain fitted to the whole table, the filter's shape"
                               f" assumed) gives {value * 1e3:.3f} mV for {printed * 1e3:.2f} mV at {t_obj:.0f} degC:"
                               " the table falls faster below the sensor's 25 degC than a blackbody through the"
                               " assumed filter; see erratum E6", rtol=NOTE_THRESHOLD, atol=0.005e-3))
    records.append(_record("sec3.2/EPD active area", td.AREA_THESIS_M2["EPD"], det.EPD365.area_m2, "m2",
                           "sec. 3.2, line 287"))
    records.append(_record("sec3.2/BPW active area", td.AREA_THESIS_M2["BPW"], det.BPW21.area_m2, "m2",
                           "sec. 3.2, line 287",
                           "the datasheet gives 7.34 mm2 (the package's), the thesis 7.5 mm2: Table C.1's BPW"
                           " currents are 2.2 % higher for it; see erratum E2", always=True))
    return records


# ---------------------------------------------------------------- Table C.1

def c1_physical_currents_A(angle_deg=td.C1_ANGLE_DEG, altitude_km=ALTITUDE_KM):
    """The physical model's Table C.1: face 1's currents at ``angle_deg`` (default 0, 5, ..., 90 deg).

    :func:`pilsencube.scene.face_sweep`'s ``"sun"`` source for the Sun columns (the Earth behind face 1)
    and its ``"albedo"`` source for the albedo columns (nadir at that angle, the Sun at the zenith of
    the point below the cube: the thesis's fully lit Earth).

    Parameters
    ----------
    angle_deg : array_like, shape (K,)
        Angles of incidence from face 1's normal, deg (default Table C.1's 0, 5, ..., 90).
    altitude_km : float
        Altitude of the albedo case, km (default :data:`ALTITUDE_KM`, 600 km).

    Returns
    -------
    dict
        ``(detector, source) -> ndarray`` of shape (K,): currents, one per angle, A; detector ``"EPD"``
        or ``"BPW"``, source ``"sun"`` or ``"albedo"``.

    References
    ----------
    Karel 2013, Table C.1 and eqs. (3.1)-(3.2) (the thesis's Sun and albedo currents).

    Examples
    --------
    >>> from pilsencube.reproduce import c1_physical_currents_A
    >>> currents = c1_physical_currents_A([0.0, 40.0])
    >>> [round(float(i) * 1e3, 3) for i in currents[("BPW", "sun")]]  # mA; Table C.1: 1.17 at 0 deg
    [1.144, 0.821]
    """
    sun_case = face_sweep(angle_deg, "sun", altitude_km=altitude_km)
    albedo_case = face_sweep(angle_deg, "albedo", altitude_km=altitude_km)
    return {(name, source): getattr(case, field)[..., 0]
            for source, case in (("sun", sun_case), ("albedo", albedo_case))
            for name, field in (("EPD", "epd_A"), ("BPW", "bpw_A"))}


def c1_sun_column_on_tps_curve(detector):
    """Table C.1's Sun column against the TPS 230's angular curve: the pattern the column follows.

    Parameters
    ----------
    detector : {"EPD", "BPW"}
        Whose Sun column of Table C.1.

    Returns
    -------
    dict
        ``face_on_A``: the median of column / s_TPS(angle) over 0-85 deg (the unrounded 0 deg current
        the column scales), A; ``predicted_A``: that times s_TPS at 0, 5, ..., 90 deg, ndarray of shape
        (19,), A; ``ratio``: printed / predicted per row, shape (19,), dimensionless (NaN where the
        prediction is 0).

    References
    ----------
    Karel 2013, Table C.1 and scripts D.2-D.4 (the TPS sensitivity curve); script D.6.4 (``kvabpwsun``
    keeps the pattern's 0.898 mA at 30 deg where Table C.1 prints 0.868 mA).

    Examples
    --------
    >>> from pilsencube.reproduce import c1_sun_column_on_tps_curve
    >>> bpw = c1_sun_column_on_tps_curve("BPW")
    >>> round(bpw["face_on_A"] * 1e3, 3), round(float(bpw["predicted_A"][6]) * 1e3, 3)  # mA at 0 and 30 deg
    (1.166, 0.898)
    """
    column = td.C1_CURRENT_A[(detector, "sun")]
    s = det.thesis_tps_sensitivity(td.C1_ANGLE_DEG)
    face_on = float(np.median(column[:-1] / s[:-1]))
    predicted = face_on * s
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(predicted > 0, column / predicted, np.nan)
    return {"face_on_A": face_on, "predicted_A": predicted, "ratio": ratio}


def face_on_mean_sensitivity(half_angle_deg, altitude_km=ALTITUDE_KM):
    """Eq. (3.2)'s S_mean for a face looking straight down at the Earth, dimensionless.

    (1/pi) times the integral over the Earth's cap of a cos^n response with 0.5 at ``half_angle_deg``
    (a uniformly bright cap; 1 for the whole hemisphere seen with a cosine response).

    Parameters
    ----------
    half_angle_deg : float
        Angle of incidence at which the response has fallen to 0.5, deg
        (:func:`pilsencube.detectors.cosine_power_response`).
    altitude_km : float
        Altitude, km (the cap's angular radius, :func:`pilsencube.earth.angular_radius_deg`).

    Returns
    -------
    float
        The mean relative sensitivity over the Earth, 0...1.

    References
    ----------
    Karel 2013, eq. (3.2): I_ALBEDO = S_mean(phi) A 0.3 sum E S d(lambda).

    Examples
    --------
    >>> from pilsencube.reproduce import face_on_mean_sensitivity
    >>> round(face_on_mean_sensitivity(50.0), 3), round(face_on_mean_sensitivity(50.0, altitude_km=400.0), 3)
    (0.702, 0.73)
    """
    rho = np.radians(angular_radius_deg(altitude_km))
    theta = np.linspace(0.0, rho, 4001)
    g = det.cosine_power_response(half_angle_deg)(np.cos(theta))
    return float(2 * np.trapezoid(g * np.sin(theta), theta))


def half_angle_for_mean_sensitivity(mean_sensitivity, altitude_km=ALTITUDE_KM):
    """The cos^n half-sensitivity angle whose :func:`face_on_mean_sensitivity` is ``mean_sensitivity``, deg.

    Interpolated on a grid of half angles 10...80 deg in 0.25 deg steps.

    Parameters
    ----------
    mean_sensitivity : float
        S_mean of a face looking straight down, dimensionless.
    altitude_km : float
        Altitude, km.

    Returns
    -------
    float
        Half-sensitivity angle, deg.

    Examples
    --------
    >>> from pilsencube.reproduce import half_angle_for_mean_sensitivity
    >>> round(half_angle_for_mean_sensitivity(0.5825), 1)  # Table C.1's EPD ratio: a narrower response
    42.7
    """
    grid = np.arange(10.0, 80.01, 0.25)
    values = np.array([face_on_mean_sensitivity(h, altitude_km) for h in grid])
    return float(np.interp(mean_sensitivity, values, grid))


def c1_face_on_mean_sensitivity(detector):
    """S_mean(0) that Table C.1 implies: face-on albedo current / (0.3 x the face-on Sun current).

    Parameters
    ----------
    detector : {"EPD", "BPW"}
        Whose columns of Table C.1.

    Returns
    -------
    float
        The implied mean relative sensitivity over the Earth, dimensionless.

    References
    ----------
    Karel 2013, eq. (3.2) and Table C.1.

    Examples
    --------
    >>> from pilsencube.reproduce import c1_face_on_mean_sensitivity
    >>> round(c1_face_on_mean_sensitivity("EPD"), 3), round(c1_face_on_mean_sensitivity("BPW"), 3)
    (0.583, 0.758)
    """
    return float(td.C1_CURRENT_A[(detector, "albedo")][0] / (td.ALBEDO * td.C1_CURRENT_A[(detector, "sun")][0]))


def table_c1_records():
    """Table C.1's currents next to the physical model's, with notes on the pattern behind each column.

    Returns
    -------
    list of Record
        ``C.1/<EPD|BPW> <sun|albedo>/<angle>`` for the 19 angles 0, 5, ..., 90 deg of each of the four
        columns (A, against :func:`c1_physical_currents_A`), and the BPW Sun column's 30 deg value against
        the column's own TPS-curve pattern (:func:`c1_sun_column_on_tps_curve`).

    References
    ----------
    Karel 2013, Table C.1 (after Kandimala 2012) and eqs. (3.1)-(3.2).

    Examples
    --------
    >>> from pilsencube.reproduce import table_c1_records
    >>> records = table_c1_records()
    >>> sum(r.name.startswith("C.1/EPD sun/") for r in records), records[0].name, records[0].agrees
    (19, 'C.1/EPD sun/0', True)
    """
    records = []
    physical = c1_physical_currents_A()
    units = {"EPD": (1e6, "uA"), "BPW": (1e3, "mA")}
    half = {"EPD": 50.0, "BPW": 55.0}
    pattern = {name: c1_sun_column_on_tps_curve(name) for name in ("EPD", "BPW")}
    mean_sensitivity = {name: c1_face_on_mean_sensitivity(name) for name in ("EPD", "BPW")}
    implied_half = {name: half_angle_for_mean_sensitivity(m) for name, m in mean_sensitivity.items()}
    for (name, source), column in td.C1_CURRENT_A.items():
        detector = det.EPD365 if name == "EPD" else det.BPW21
        value_column = physical[(name, source)]
        for angle, thesis, value in zip(td.C1_ANGLE_DEG, column, value_column):
            scale, unit = units[name]
            factor = value / thesis if thesis else float("nan")
            if source == "sun":
                s = float(det.thesis_tps_sensitivity(angle))
                note = (f"Table C.1 keeps {thesis / column[0]:.3g} of its 0 deg current at {angle:.0f} deg, the TPS"
                        f" curve's {s:.3g}; the {name} datasheet response (0.5 at {half[name]:.0f} deg) keeps"
                        f" {float(detector.relative_sensitivity(angle)):.3g}: the package's current is"
                        f" {factor:.3g} x the printed one; see erratum E2")
                if name == "BPW" and angle == 30.0:
                    note = (f"Table C.1 prints {thesis * scale:.3g} {unit}; its own TPS-curve pattern gives"
                            f" {pattern[name]['predicted_A'][6] * scale:.3g} {unit}, the value Table C.2 and"
                            f" kvabpwsun use: a typo; the datasheet response gives {factor:.3g} x the print;"
                            " see erratum E3")
            else:
                if angle == 0:
                    note = (f"face-on Table C.1 prints {thesis * scale:.3g} {unit}, the package's Lambertian cap"
                            f" gives {value * scale:.3g} {unit} ({factor:.3g} x the print)")
                else:
                    note = (f"at {angle:.0f} deg Table C.1 keeps {thesis / column[0]:.3g} of its 0 deg current,"
                            f" the package's Lambertian cap {value / value_column[0]:.3g} of its own, and the"
                            f" package's current is {factor:.3g} x the print")
                if name == "EPD" and angle == 0:
                    note += (f"; the face-on ratio to the Sun's current implies a mean sensitivity over the Earth"
                             f" of {mean_sensitivity['EPD']:.3f} (a cos^n response with 0.5 at"
                             f" {implied_half['EPD']:.0f} deg) where the datasheet's 50 deg gives"
                             f" {face_on_mean_sensitivity(50.0):.3f}")
                note += "; see erratum E4"
            records.append(_record(f"C.1/{name} {source}/{angle:.0f}", thesis, value, "A", "Table C.1", note))
    bpw = pattern["BPW"]
    records.append(_record("C.1/BPW sun/30 on the column's own TPS-curve pattern", td.C1_CURRENT_A[("BPW", "sun")][6],
                           bpw["predicted_A"][6], "A", "Table C.1",
                           f"every other row of the column is {bpw['face_on_A'] * 1e3:.4g} mA x s_TPS(angle) within"
                           f" 0.4 %; at 30 deg that is {bpw['face_on_A'] * 1e3:.4g} x 0.770 ="
                           f" {bpw['predicted_A'][6] * 1e3:.3f} mA, not the printed 0.868; see erratum E3",
                           always=True))
    return records


# ---------------------------------------------------------------- scripts D.2-D.4 and the quantisers

def d4_earth_fraction():
    """Script D.4's curve as the Earth's share of the weighted field: f = (H + 273 - 3) / (288 - 3).

    Returns
    -------
    angle_deg : ndarray, shape (360,)
        0, 1, ..., 359 deg (:func:`pilsencube.detectors.script_d4_curve_C`).
    fraction : ndarray, shape (360,)
        The share of the TPS's weighted field of view the 288 K Earth fills, dimensionless (the rest is
        3 K space).

    References
    ----------
    Karel 2013, script D.4 and eq. (3.3).

    Examples
    --------
    >>> from pilsencube.reproduce import d4_earth_fraction
    >>> angle, fraction = d4_earth_fraction()
    >>> fraction.shape, round(float(fraction[0]), 4), round(float(fraction[90]), 4)
    ((360,), 0.9957, 0.2256)
    """
    angle, curve = det.script_d4_curve_C()
    return angle, (curve + 273.0 - td.SCRIPT_SPACE_K) / (td.D4_EARTH_K - td.SCRIPT_SPACE_K)


def d4_kelvin_offset_C():
    """What D.4's 288 K and 273 (D.2/D.3: 288.15 K and 273.15) shift its curve by: 0.15 (1 - f), deg C.

    Returns
    -------
    angle_deg : ndarray, shape (360,)
        0, 1, ..., 359 deg.
    offset_C : ndarray, shape (360,)
        The shift of the curve, deg C (f from :func:`d4_earth_fraction`).

    References
    ----------
    Karel 2013, scripts D.2-D.4.

    Examples
    --------
    >>> from pilsencube.reproduce import d4_kelvin_offset_C
    >>> angle, offset = d4_kelvin_offset_C()
    >>> round(float(offset[0]), 4), round(float(offset[90]), 4)  # deg C
    (0.0006, 0.1162)
    """
    angle, fraction = d4_earth_fraction()
    return angle, 0.15 * (1.0 - fraction)


def script_records():
    """Scripts D.2-D.4 and the quantisers of appendix D.6 next to the package's.

    Returns
    -------
    list of Record
        ``D.2/TPS Earth face-on`` and ``D.3/TPS Sun face-on`` (deg C); ``D.6.5/kvatps/<angle>``: the TPS
        quantiser's thresholds against script D.4's curve (:func:`pilsencube.detectors.script_d4_curve_C`,
        to the printed 4 decimals); ``D.6/<function>/<angle>``: quantiser values that Table C.1 does not
        print as the quantisers use them (A, each with its note).

    References
    ----------
    Karel 2013, appendices D.2-D.4 and D.6.1-D.6.5.

    Examples
    --------
    >>> from pilsencube.reproduce import script_records
    >>> [(r.name, round(r.value, 2)) for r in script_records()[:2]]  # deg C
    [('D.2/TPS Earth face-on', 13.91), ('D.3/TPS Sun face-on', -234.13)]
    """
    angles, curve = det.script_d4_curve_C()
    records = [
        _record("D.2/TPS Earth face-on", td.D2_EARTH_FACE_ON_C, det.script_d2_earth_face_on_C(), "degC",
                "appendix D.2 and sec. 5.2, line 460", atol=0.005),
        _record("D.3/TPS Sun face-on", td.D3_SUN_FACE_ON_C, det.script_d3_sun_face_on_C(), "degC",
                "appendix D.3 and sec. 5.2, line 460", atol=0.005),
    ]
    for k, thesis in enumerate(td.KVATPS_THRESHOLDS_C):
        # kvatps prints 4 decimals; the package's D.4 sample at 5k deg is MATLAB's H(5k + 1).
        records.append(_record(f"D.6.5/kvatps/{5 * k}", thesis, curve[5 * k], "degC",
                               f"D.6.5 line {9 + 4 * k}: D.4's H({5 * k + 1})", atol=5e-5))
    physical = quantizers_for("thesis")
    extra = [("D.6.1", "kvaepdalb", "epd_albedo", td.KVAEPDALB_UA, 1e-6, "uA", range(1, 7)),
             ("D.6.2", "kvaepdsun", "epd_sun", td.KVAEPDSUN_UA, 1e-6, "uA", (18,)),
             ("D.6.4", "kvabpwsun", "bpw_sun", td.KVABPWSUN_MA, 1e-3, "mA", (6, 18))]
    for script, function, key, values, scale, unit, rows in extra:
        for k in rows:
            printed, c1 = values[k] * scale, physical[key].thresholds[k]
            angle = 5 * k
            if k == 18:
                previous = values[17]
                note = (f"Table C.1 ends at 0 A; a 0 threshold would code a dark face (0 A) as 85-90 deg, so the"
                        f" script needs a limit just above 0: {values[k]:g} {unit} matches its 85 deg value"
                        f" {previous:g} / {previous / values[k]:.0f} to the printed digits, a rule the thesis"
                        " does not state; see erratum E22")
            elif function == "kvabpwsun":
                note = (f"the quantiser's {values[k]:g} {unit} is Table C.1's pattern (1.166 mA x 0.770), the"
                        f" table prints {c1 / scale:.3g}: the table has the typo; see erratum E3")
            else:
                note = (f"Table C.1 prints this current rounded to three digits ({c1 / scale:.3g} {unit});"
                        f" the quantiser keeps {values[k]:g} {unit}, the unrounded value of Kandimala's"
                        " calculation; see erratum E22")
            records.append(_record(f"D.6/{function}/{angle}", printed, c1, "A",
                                   f"{script}, {function}, the {angle} deg threshold", note, always=True))
    return records


# ---------------------------------------------------------------- chapter 4: noise

def tps_slope_V_per_K(temperature_C):
    """Slope of the TPS 230's calibrated output curve (appendix B.1's table) at ``temperature_C``, V/K.

    A central difference over 0.1 K of :func:`pilsencube.detectors.tps_output_for_temperature_V`.

    Parameters
    ----------
    temperature_C : float or array_like
        Object temperature, deg C.

    Returns
    -------
    ndarray
        dV/dT, V/K, the shape of ``temperature_C``.

    References
    ----------
    Karel 2013, appendix B.1 and sec. 4.2 (the noise in deg C).

    Examples
    --------
    >>> from pilsencube.reproduce import tps_slope_V_per_K
    >>> round(float(tps_slope_V_per_K(13.91)) * 1e6, 1)  # uV/K at the Earth's face-on reading
    22.4
    """
    t = np.asarray(temperature_C, dtype=float)
    return (det.tps_output_for_temperature_V(t + 0.05) - det.tps_output_for_temperature_V(t - 0.05)) / 0.1


def d4_angle_for_temperature_deg(temperature_C):
    """The angle (0-90 deg) at which script D.4's curve reads ``temperature_C``, deg.

    Parameters
    ----------
    temperature_C : float
        Apparent TPS temperature, deg C (between the curve's 0 and 90 deg values).

    Returns
    -------
    float
        Angle between the face normal and nadir, deg (interpolated; clipped to 0 or 90 outside).

    References
    ----------
    Karel 2013, script D.4 (fig. 5.2).

    Examples
    --------
    >>> from pilsencube.reproduce import d4_angle_for_temperature_deg
    >>> round(d4_angle_for_temperature_deg(0.0), 1)  # deg
    25.1
    """
    angles, curve = det.script_d4_curve_C()
    return float(np.interp(-temperature_C, -curve[:91], angles[:91]))


def noise_records():
    """Chapter 4 and Table C.2: the thesis's noise numbers recomputed with its own convention.

    Returns
    -------
    list of Record
        Bandwidths (``eq4.2/``, Hz), the BPW worked example (``eq4.8/`` V, ``eq4.9/`` V, ``eq4.10/`` dB),
        the averaging divisor and hand-computed noise (``ch4.1/``, V), LTspice's results and the TPS noise
        in degrees (``ch4.2/``, V, K, deg C, deg; :func:`tps_noise_angle_records`), and Table C.2's SNR
        (``C.2/<column>/<angle>``, dB, to 0.1 dB).

    References
    ----------
    Karel 2013, sec. 4.1-4.2, eqs. (4.1)-(4.10) and Table C.2; scripts D.1.

    Examples
    --------
    >>> from pilsencube.reproduce import noise_records
    >>> snr = next(r for r in noise_records() if r.name == "eq4.10/BPW albedo SNR")
    >>> snr.thesis, round(snr.value, 1), snr.unit
    (104.2, 104.2, 'dB')
    """
    records = [
        _record("eq4.2/EPD BPW bandwidth", td.BW_PHOTODIODE_HZ, THESIS_ELECTRONICS.bpw.preamp.bandwidth_hz, "Hz",
                "sec. 4.1, line 341"),
        _record("eq4.2/TPS bandwidth", td.BW_TPS_HZ, THESIS_ELECTRONICS.tps.preamp.bandwidth_hz, "Hz",
                "sec. 4.1, line 341"),
    ]
    bpw = noise.noise_budget("BPW", convention="thesis")
    records.append(_record("eq4.8/BPW noise", td.EQ48_BPW_NOISE_V, bpw["total"], "V", "sec. 4.1, eq. (4.8)"))
    signal = td.C1_CURRENT_A[("BPW", "albedo")][0] * td.R_IN_BPW_OHM
    records.append(_record("eq4.9/BPW albedo signal", td.EQ49_SIGNAL_V, signal, "V", "sec. 4.1, eq. (4.9)"))
    records.append(_record("eq4.10/BPW albedo SNR", td.EQ410_SNR_DB, noise.thesis_snr_db(signal, bpw["total"]), "dB",
                           "sec. 4.1, eq. (4.10)"))
    averaged = averaged_reading_rms_V(1.0, td.AVERAGING_SAMPLES, 1e-6)
    records.append(_record(f"ch4.1/noise voltage divisor of {td.AVERAGING_SAMPLES}-sample averaging",
                           td.AVERAGING_VOLTAGE_FACTOR, 1.0 / averaged, "1", "sec. 4.1, line 381",
                           f"the mean of {td.AVERAGING_SAMPLES} independent samples has 1/{td.AVERAGING_SAMPLES}"
                           f" of the noise power, so the voltage falls {1 / averaged:.3g}-fold; the thesis divides"
                           " the power by the square root of N (4), the voltage by 2; see erratum E13"))
    tps0 = noise.noise_budget("TPS", convention="thesis", source_resistance_ohm=td.TPS_SCRIPT_CASES["0"][0])["total"]
    values = {
        "EPD two impedances": noise.noise_budget("EPD", convention="thesis", method="two_impedances")["total"],
        "EPD NEP": noise.noise_budget("EPD", convention="thesis", method="nep")["total"],
        "BPW NEP": bpw["total"],
        "TPS 0 deg": tps0,
        "TPS 35 deg": noise.noise_budget("TPS", convention="thesis",
                                         source_resistance_ohm=td.TPS_SCRIPT_CASES["35"][0])["total"],
    }
    for name, thesis in td.CH41_NOISE_V.items():
        note = ""
        if name.startswith("TPS"):
            note = ("scripts D.1.7-8 multiply 50 pA by the NTC thermistor's resistance at the object's"
                    f" temperature ({td.TPS_SCRIPT_CASES[name.split()[1]][0] / 1e3:.1f} kOhm), not the"
                    " thermopile's; see erratum E15")
        records.append(_record(f"ch4.1/{name}", thesis, values[name], "V", "sec. 4.2, lines 404-432",
                               note, atol=0.5e-6 if name == "TPS 35 deg" else 0.0, always=bool(note)))
    ltspice_notes = {
        "EPD": "",
        "BPW": ("LTspice's BPW result equals its EPD result to five digits, while eq. (4.6) with the BPW's 2.2 kOhm"
                f" load gives {bpw['total'] * 1e6:.3g} uV (the thesis's own hand value): the BPW simulation"
                " probably ran the EPD's 100 kOhm circuit; see erratum E14"),
        "TPS": (f"eq. (4.6) as scripts D.1.7 evaluate it gives {tps0 * 1e6:.3g} uV; the LTspice circuit (fig. 4.3)"
                " is not printed in enough detail to find the other 47 %; see erratum E14"),
    }
    for name, thesis in td.LTSPICE_NOISE_V.items():
        value = values["EPD two impedances"] if name == "EPD" else bpw["total"] if name == "BPW" else tps0
        records.append(_record(f"ch4.2/LTspice {name} noise", thesis, value, "V", "sec. 4.2, line 404",
                               ltspice_notes[name]))
    records += tps_noise_angle_records()
    recomputed = noise.table_c2_snr_db()
    for column, printed in td.C2_SNR_DB.items():
        for angle, thesis, value in zip(td.C2_ANGLE_DEG, printed, recomputed[column]):
            garbled = td.C2_GARBLED.get((column, angle))
            typo = td.C2_TYPOS.get((column, angle))
            if garbled:
                note = f"{garbled}; stored decoded; see erratum E18"
            elif typo:
                note = f"{typo}; see erratum E18"
            elif column == "BPW sun" and angle == 30.0:
                note = (f"C.2 used 0.898 mA (the kvabpwsun value): that gives {thesis:.2f} dB, Table C.1's"
                        f" 0.868 mA gives {value:.2f} dB; see erratum E3")
            else:
                note = ""
            records.append(_record(f"C.2/{column}/{angle:.0f}", thesis, value, "dB", "Table C.2", note,
                                   rtol=0.0, atol=0.1, always=bool(garbled)))
    return records


def tps_noise_angle_records():
    """Sec. 4.2's claims on what the TPS noise means in degrees C and in degrees of angle.

    Returns
    -------
    list of Record
        ``ch4.2/TPS ...``: the apparent temperature at 35 deg (deg C), the temperature change 8.3 uV makes
        face-on (K), the angle error 1 K makes near normal incidence (deg), the temperatures 48 uV gives at
        35 deg (deg C) and the angle error it makes there (deg).

    References
    ----------
    Karel 2013, sec. 4.2.

    Examples
    --------
    >>> from pilsencube.reproduce import tps_noise_angle_records
    >>> first = tps_noise_angle_records()[0]
    >>> first.name, first.thesis, round(first.value, 1)  # deg C
    ('ch4.2/TPS apparent temperature at 35 deg', -20.0, -19.9)
    """
    c = td.CH42_TPS
    angles, curve = det.script_d4_curve_C()
    at35 = float(curve[35])
    slope_face_on = float(tps_slope_V_per_K(td.D2_EARTH_FACE_ON_C))
    slope35 = float(tps_slope_V_per_K(c["apparent temperature at 35 deg"][0]))
    d_temp_8 = td.CH41_NOISE_V["TPS 0 deg"] / slope_face_on
    d_temp_48 = td.CH41_NOISE_V["TPS 35 deg"] / slope35
    one_kelvin = d4_angle_for_temperature_deg(curve[0] - 1.0)
    d_angle_48 = d_temp_48 / abs(float(np.gradient(curve, angles)[35]))
    key = "temperature change from 8.3 uV"
    return [
        _record("ch4.2/TPS apparent temperature at 35 deg", c["apparent temperature at 35 deg"][0], at35, "degC",
                c["apparent temperature at 35 deg"][2], atol=0.5),
        _record(f"ch4.2/TPS {key}", c[key][0], d_temp_8, "K", c[key][2],
                f"the datasheet curve's slope at 13.91 degC is {slope_face_on * 1e6:.3g} uV/K, so 8.3 uV is"
                f" {d_temp_8:.2g} K; 1 K would take {slope_face_on * 1e6:.3g} uV; see erratum E16", atol=0.5),
        _record("ch4.2/TPS angle error from 1 K near normal incidence",
                c["angle error from 1 K near normal incidence"][0], one_kelvin, "deg",
                c["angle error from 1 K near normal incidence"][2], atol=0.5),
        _record("ch4.2/TPS lower temperature from 48 uV at 35 deg", c["lower temperature from 48 uV at 35 deg"][0],
                -20.0 - d_temp_48, "degC", c["lower temperature from 48 uV at 35 deg"][2], atol=0.5),
        _record("ch4.2/TPS upper temperature from 48 uV at 35 deg", c["upper temperature from 48 uV at 35 deg"][0],
                -20.0 + d_temp_48, "degC", c["upper temperature from 48 uV at 35 deg"][2],
                f"48 uV on the datasheet curve's {slope35 * 1e6:.3g} uV/K at -20 degC is {d_temp_48:.2g} K either"
                f" way: -20 + {d_temp_48:.2g} = {-20 + d_temp_48:.1f} degC, the thesis's -18 is not symmetric"
                " with its -23; see erratum E16", atol=0.5),
        _record("ch4.2/TPS angle error from 48 uV at 35 deg", c["angle error from 48 uV at 35 deg"][0], d_angle_48,
                "deg", c["angle error from 48 uV at 35 deg"][2], atol=0.5),
    ]


# ---------------------------------------------------------------- chapter 5

def lit_face_counts(altitude_km=ALTITUDE_KM, n=20000):
    """How many faces the Sun (a point) and the Earth (a cap) light, over ``n`` directions on the sphere.

    A face sees part of the Earth when its normal is less than 90 deg + the Earth's angular radius from
    nadir, and the Sun when it is less than 90 deg from it.

    Parameters
    ----------
    altitude_km : float
        Altitude, km (the Earth's angular radius, :func:`pilsencube.earth.angular_radius_deg`).
    n : int
        Directions of the Sun or nadir, a Fibonacci lattice on the sphere
        (:func:`pilsencube.evaluate.fibonacci_sphere`).

    Returns
    -------
    dict of str -> int
        ``sun_max``, ``earth_min``, ``earth_max`` (faces), ``earth_at_45_45`` (faces the Earth lights with
        nadir at az 45, el 45 deg).

    References
    ----------
    Karel 2013, sec. 5.1 (at most three faces in sunlight, at least five seeing the Earth).

    Examples
    --------
    >>> from pilsencube.reproduce import lit_face_counts
    >>> lit_face_counts(600.0, n=2000)
    {'sun_max': 3, 'earth_min': 5, 'earth_max': 6, 'earth_at_45_45': 6}
    """
    directions = fibonacci_sphere(n)
    angle = np.degrees(np.arccos(np.clip(directions @ FACE_NORMALS.T, -1, 1)))
    limit = 90.0 + angular_radius_deg(altitude_km)
    earth = (angle < limit).sum(axis=-1)
    at45 = np.degrees(np.arccos(np.clip(azel_to_vector(45.0, 45.0) @ FACE_NORMALS.T, -1, 1)))
    return {"sun_max": int((angle < 90.0).sum(axis=-1).max()), "earth_min": int(earth.min()),
            "earth_max": int(earth.max()), "earth_at_45_45": int((at45 < limit).sum())}


def altitude_for_half_angle_km(half_angle_deg):
    """The altitude at which the Earth's angular radius is ``half_angle_deg``, km.

    Inverts rho = asin(R / (R + h)).

    Parameters
    ----------
    half_angle_deg : float or array_like
        The Earth's angular radius, deg (0 < rho <= 90).

    Returns
    -------
    float or ndarray
        Altitude above the Earth's surface, km, the shape of ``half_angle_deg``.

    References
    ----------
    Karel 2013, sec. 5.2 (the Earth's half angle of 65 deg; scripts D.2 and D.4 use others).

    Examples
    --------
    >>> from pilsencube.reproduce import altitude_for_half_angle_km
    >>> round(float(altitude_for_half_angle_km(65.0)))  # km
    659
    """
    return (EARTH_RADIUS_M / np.sin(np.radians(half_angle_deg)) - EARTH_RADIUS_M) / 1e3


def epd_sun_angle_for_current_deg(current_A):
    """The Sun's angle at which Table C.1's EPD Sun column (pchip) gives ``current_A``, deg.

    Parameters
    ----------
    current_A : float
        EPD-365 photocurrent, A.

    Returns
    -------
    float
        Angle of incidence, deg (0...90; interpolated on a 0.01 deg grid of the column).

    References
    ----------
    Karel 2013, Table C.1 and sec. 5.2 (albedo and sunlight overlap in the UV).

    Examples
    --------
    >>> from pilsencube.reproduce import epd_sun_angle_for_current_deg
    >>> round(epd_sun_angle_for_current_deg(1.08e-6), 1)  # deg: the Sun there reads like face-on albedo
    52.1
    """
    grid = np.linspace(0.0, 90.0, 9001)
    column = det.thesis_current_A("EPD", "sun", grid)
    return float(np.interp(-current_A, -column, grid))


def lighting_records():
    """Sections 5.1-5.3.3: how the Sun and the Earth light the cube, next to the package's geometry.

    Returns
    -------
    list of Record
        ``sec5.1/``, ``sec5.2/`` and ``sec5.3.3/`` records: the Sun's angular size (deg), how many faces
        the Sun and the Earth light (faces, :func:`lit_face_counts`), the EPD Sun angle that reads like
        face-on albedo (deg), the Earth's angular size and half angle in the text and in scripts D.2 and
        D.4 (deg), and the TPS thresholds ``TvisEarth`` and the warmest Earth face (deg C).

    References
    ----------
    Karel 2013, sec. 5.1-5.3.3 and scripts D.2, D.4.

    Examples
    --------
    >>> from pilsencube.reproduce import lighting_records
    >>> sun = lighting_records()[0]
    >>> sun.name, sun.thesis, round(sun.value, 2), sun.agrees  # deg
    ('sec5.1/Sun angular size', 0.5, 0.53, True)
    """
    c = td.CH5
    counts = lit_face_counts()
    rho = float(angular_radius_deg(ALTITUDE_KM))
    d2_half = td.D2_EARTH_SAMPLES * td.D2_SAMPLE_STEP_DEG
    d4_half = td.D4_EARTH_SAMPLES / 2
    angles, curve = det.script_d4_curve_C()

    def src(key):
        return c[key][2]

    records = [
        _record("sec5.1/Sun angular size", c["Sun angular size"][0],
                2 * np.degrees(np.arcsin(SUN_RADIUS_M / ASTRONOMICAL_UNIT_M)), "deg", src("Sun angular size"),
                atol=0.05),
        _record("sec5.1/most faces the Sun lights", c["most faces the Sun lights"][0], counts["sun_max"], "faces",
                src("most faces the Sun lights"), rtol=0.0),
        _record("sec5.1/second face's angle when the Sun lights two faces, the first at 45 deg",
                td.TWO_FACE_ANGLE_DEG,
                float(np.degrees(np.arccos(azel_to_vector(td.TWO_FACE_ANGLE_DEG, 0.0) @ FACE_NORMALS[1]))), "deg",
                "sec. 5.1, line 446", atol=0.5),
        _record("sec5.1/fewest faces the Earth lights", c["fewest faces the Earth lights (sec. 5.1)"][0],
                counts["earth_min"], "faces", src("fewest faces the Earth lights (sec. 5.1)"), rtol=0.0),
        _record("sec5.1/fewest faces the Earth lights, as sec. 5.3.3 says",
                c["fewest faces the Earth lights (sec. 5.3.3)"][0], counts["earth_min"], "faces",
                src("fewest faces the Earth lights (sec. 5.3.3)"),
                f"sec. 5.3.3 says at least three where sec. 5.1 says five; at {ALTITUDE_KM:.0f} km the Earth's"
                f" {rho:.1f} deg radius reaches {counts['earth_min']} faces whatever the attitude; see erratum E9",
                rtol=0.0),
        _record("sec5.1/faces the Earth lights at [45, 45]", c["faces the Earth lights at [45, 45]"][0],
                counts["earth_at_45_45"], "faces", src("faces the Earth lights at [45, 45]"), rtol=0.0),
        _record("sec5.2/EPD Sun angle giving the 1.08 uA of face-on albedo",
                c["EPD Sun angle giving the 1.08 uA of face-on albedo"][0], epd_sun_angle_for_current_deg(1.08e-6),
                "deg", src("EPD Sun angle giving the 1.08 uA of face-on albedo"), atol=2.5),
        _record("sec5.2/Earth angular size", c["Earth angular size"][0], 2 * rho, "deg", src("Earth angular size"),
                atol=5.0),
        _record("sec5.2/Earth half angle, text", c["Earth half angle (text)"][0], rho, "deg",
                src("Earth half angle (text)"),
                f"65 deg is the Earth's radius at {altitude_for_half_angle_km(65.0):.0f} km; at {ALTITUDE_KM:.0f} km"
                f" it is {rho:.2f} deg; see erratum E9", atol=0.5),
        _record("sec5.2/Earth half angle, script D.2", d2_half, rho, "deg", "D.2 line 19 (a=27, 2.5 deg steps)",
                f"D.2's 27 samples of 2.5 deg put the Earth's edge at {d2_half:g} deg (the Earth seen from"
                f" {altitude_for_half_angle_km(d2_half):.0f} km), not the text's 65; see erratum E9", atol=0.5),
        _record("sec5.2/Earth half angle, script D.4", d4_half, rho, "deg", "D.4 lines 13-15 (136 samples of 288 K)",
                f"D.4's 136 one-degree samples of 288 K span {d4_half:g} deg a side (the Earth seen from"
                f" {altitude_for_half_angle_km(d4_half):.0f} km), not the text's 65 nor D.2's 67.5; see"
                " erratum E9", atol=0.5),
        _record("sec5.2/TPS Earth at 90 deg (TvisEarth)", c["TPS Earth at 90 deg (TvisEarth)"][0], curve[90], "degC",
                src("TPS Earth at 90 deg (TvisEarth)"),
                f"-202.4 degC is D.4's H(90) = {curve[89]:.2f} degC, the curve at 89 deg (MATLAB counts from 1);"
                f" at 90 deg it is H(91) = {curve[90]:.2f} degC, kvatps's 90 deg threshold; see erratum E10",
                atol=0.05),
        _record("sec5.3.3/warmest an Earth face reads (at most)", td.EARTH_FACE_UPPER_C, float(curve.max()), "degC",
                "sec. 5.3.3, line 507", agrees=bool(curve.max() <= td.EARTH_FACE_UPPER_C)),
        _record("sec5.2/TvisEarth read off D.4 as H(90)", c["TPS Earth at 90 deg (TvisEarth)"][0], curve[89], "degC",
                src("TPS Earth at 90 deg (TvisEarth)"), atol=0.05),
    ]
    return records


def worked_example_direction(betas):
    """The direction that is ``beta`` above each named face's plane (None: lit, angle free), or None.

    A direction at beta above face f's plane has the component sin(beta) along f's normal; a lit face
    with no angle takes what normalisation leaves. None when the angles ask for more than a unit vector.

    Parameters
    ----------
    betas : dict of int -> float or None
        Face number (1-6) -> angle above the face's plane, deg; ``None`` for a lit face whose angle is
        free (it shares what the named angles leave of the unit vector).

    Returns
    -------
    ndarray, shape (3,), or None
        Body-frame unit vector, or None when no direction has those angles.

    References
    ----------
    Karel 2013, sec. 5.3.2 (the worked examples).

    Examples
    --------
    >>> from pilsencube.reproduce import worked_example_direction
    >>> worked_example_direction({2: 30.0, 5: 50.0}) is None  # sin^2 30 + sin^2 50 < 1 but no face free
    True
    >>> [round(float(x), 3) for x in worked_example_direction({1: 30.0, 5: None})]
    [0.5, 0.0, 0.866]
    """
    v = np.zeros(3)
    free = []
    for face, beta in betas.items():
        if beta is None:
            free.append(face)
        else:
            v += np.sin(np.radians(beta)) * FACE_NORMALS[face - 1]
    rest = 1.0 - v @ v
    if rest < -1e-12 or (not free and abs(rest) > 1e-9):
        return None
    for face in free:
        v += np.sqrt(max(rest, 0.0) / len(free)) * FACE_NORMALS[face - 1]
    return v


def worked_example_records():
    """Sec. 5.3.2's worked examples: the rules' azimuth and elevation against the directions they describe.

    Returns
    -------
    list of Record
        ``sec5.3.2/<example>/...``: azimuth and elevation (deg) by the thesis's rules
        (:func:`pilsencube.attitude.thesis.apply_rules`), of the direction the printed angles define
        (:func:`worked_example_direction`; NaN when none does), and, for three faces, by the rules on the
        corner between them.

    References
    ----------
    Karel 2013, sec. 5.3.1-5.3.2.

    Examples
    --------
    >>> from pilsencube.reproduce import worked_example_records
    >>> first = worked_example_records()[0]
    >>> first.name, first.value  # deg
    ('sec5.3.2/[225, 45]/azimuth by the rules', 225.0)
    """
    records = []
    for label, (betas, (az, el), source) in td.WORKED_EXAMPLES.items():
        lit = np.zeros(6, dtype=bool)
        beta = np.full(6, 45.0)
        for face, b in betas.items():
            lit[face - 1] = True
            if b is not None:
                beta[face - 1] = b
        rule_az, rule_el = apply_rules(lit, beta)
        faces = ", ".join(str(f) for f in betas)
        records.append(_record(f"sec5.3.2/{label}/azimuth by the rules", az, rule_az, "deg", source, atol=0.5))
        records.append(_record(f"sec5.3.2/{label}/elevation by the rules", el, rule_el, "deg", source, atol=0.5))
        direction = worked_example_direction(betas)
        if label == "[90, gamma]":
            # "for faces 2 and 5 alone, beta = 30 and gamma = 50 can never occur": a claim, 1 = it holds.
            records.append(_record(f"sec5.3.2/{label}/faces 2 and 5 alone at 30 and 50 deg cannot occur", 1.0,
                                   float(direction is None), "claim", source, rtol=0.0))
            continue
        given = [b for b in betas.values() if b is not None]
        total = float(np.sum(np.sin(np.radians(given)) ** 2))
        if direction is None:
            for what in ("azimuth", "elevation"):
                records.append(_record(
                    f"sec5.3.2/{label}/{what} of the direction the angles define", az if what == "azimuth" else el,
                    np.nan, "deg", source,
                    f"no direction is {' and '.join(f'{b:g}' for b in given)} deg above faces {faces}'s planes: the"
                    f" squared sines add up to {total:.3g} > 1 ({what}); see erratum E21"))
        else:
            true_az, true_el = (float(x) for x in vector_to_azel(direction))
            records.append(_record(
                f"sec5.3.2/{label}/azimuth of the direction the angles define", az, true_az, "deg", source,
                f"a direction {given[0]:g} deg above face 2's plane and {given[1]:g} deg above face 5's has azimuth"
                f" {true_az:.1f} deg: the rule reads a cone as a meridian; see erratum E21", atol=0.5))
            records.append(_record(f"sec5.3.2/{label}/elevation of the direction the angles define", el, true_el,
                                   "deg", source, atol=0.5))
        if len(betas) == 3 and all(b is not None for b in betas.values()):
            corner = np.sum(FACE_NORMALS[[f - 1 for f in betas]], axis=0)
            exact_az, exact_el = (float(x) for x in exact_rule_azel(corner))
            true_az, true_el = (float(x) for x in vector_to_azel(corner))
            for what, printed, value in (("azimuth", az, exact_az), ("elevation", el, exact_el)):
                records.append(_record(
                    f"sec5.3.2/{label}/{what} by the rules on the corner of faces {faces}", printed, value, "deg",
                    source,
                    f"the corner of faces {faces} is 35.26 deg above each face, true [{true_az:.2f}, {true_el:.2f}];"
                    f" the rules give {what} {value:.2f} deg from it; see erratum E21", atol=0.5))
    return records


def table_records():
    """Sections 5.3.4-5.3.5: the sizes of the codes, the unique vector and the look-up tables.

    Returns
    -------
    list of Record
        ``sec5.3.4/``: states of a 5-bit code, states used, the code of 90 deg, the unused-face code and
        the unique vector's bits; ``sec5.3.5/``: the table sizes (entries) and the azimuth table's entries
        in use (fewer than 1024).

    References
    ----------
    Karel 2013, sec. 5.3.4-5.3.5.

    Examples
    --------
    >>> from pilsencube.reproduce import table_records
    >>> [(r.name, r.value) for r in table_records()[:2]]
    [('sec5.3.4/states of a 5-bit code', 32.0), ('sec5.3.4/states used', 20.0)]
    """
    c = td.CH5
    unused = np.full(6, CODE_UNUSED)
    azimuth = azimuth_table_deg()
    code_at_90 = int(THESIS_QUANTIZERS["epd_sun"].code(0.0))
    records = [
        _record("sec5.3.4/states of a 5-bit code", c["states of a 5-bit code"][0], CODE_UNUSED + 1, "states",
                c["states of a 5-bit code"][2], rtol=0.0),
        _record("sec5.3.4/states used", c["states used"][0], N_STATES, "states", c["states used"][2], rtol=0.0),
        _record("sec5.3.4/code of 90 deg (10011)", c["code of 90 deg (10011)"][0], code_at_90, "code",
                c["code of 90 deg (10011)"][2], rtol=0.0),
        _record("sec5.3.4/code proposed for unused faces (11111)", c["code proposed for unused faces (11111)"][0],
                CODE_UNUSED, "code", c["code proposed for unused faces (11111)"][2], rtol=0.0),
        _record("sec5.3.4/unique vector bits", c["unique vector bits"][0], int(pack(unused)).bit_length(), "bits",
                c["unique vector bits"][2], rtol=0.0),
        _record("sec5.3.5/table size, all unique vectors", c["table size, all unique vectors"][0],
                2 ** (5 * 6), "entries", c["table size, all unique vectors"][2], rtol=0.0),
        _record("sec5.3.5/table size, three faces", c["table size, three faces"][0], 2 ** (5 * 3), "entries",
                c["table size, three faces"][2], rtol=0.0),
        _record("sec5.3.5/azimuth table size", c["azimuth table size"][0], azimuth.size, "entries",
                c["azimuth table size"][2], rtol=0.0),
        _record("sec5.3.5/elevation table size", c["elevation table size"][0], elevation_table_deg().size, "entries",
                c["elevation table size"][2], rtol=0.0),
    ]
    used = int(np.isfinite(azimuth).sum())
    records.append(_record("sec5.3.5/azimuth table entries used (fewer than 1024)",
                           c["azimuth table entries used (fewer than)"][0], used, "entries",
                           c["azimuth table entries used (fewer than)"][2], agrees=used < 1024))
    return records


def c3_elevation_from_bins(step_deg=0.05):
    """Table C.3 derived from the quantiser bins: elevation of each code of face 5, deg.

    The physical model's EPD Sun current is swept over incidence angles 0-90 deg on face 5 and coded
    with the quantiser generated from the same model; each code's bin is the range of angles that gives
    it, and the elevation is that of the direction at the bin's centre. Code 0 (a reading above the
    0 deg value) is normal incidence.

    Parameters
    ----------
    step_deg : float
        Step of the incidence sweep, deg.

    Returns
    -------
    ndarray, shape (20,)
        Elevation for codes k = 0...19, deg (NaN for a code no angle gives), rounded to 1e-9 deg.

    References
    ----------
    Karel 2013, Table C.3 and sec. 5.3.4 (the 5 deg bins).

    Examples
    --------
    >>> from pilsencube.reproduce import c3_elevation_from_bins
    >>> elevation = c3_elevation_from_bins()
    >>> elevation.shape, [float(e) for e in elevation[:3]], float(elevation[-1])  # deg
    ((20,), [90.0, 87.5, 82.5], 0.0)
    """
    angle = np.arange(0.0, 90.0 + step_deg / 2, step_deg)
    current = face_sweep(angle, "sun").epd_A[:, 0]
    codes = quantizers_for("physical")["epd_sun"].code(current)
    centre = np.zeros(N_STATES)
    for k in range(1, N_STATES):
        inside = angle[codes == k]
        # A bin holds its lower edge (the reading equals the threshold there) and ends where the
        # next code begins: one grid step past its last sample, or at 90 deg.
        centre[k] = (inside.min() + min(inside.max() + step_deg, 90.0)) / 2 if inside.size else np.nan
    # The direction at incidence theta from face 5's normal (+Z): its elevation.
    theta = np.radians(centre)
    _, el = vector_to_azel(np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], axis=-1))
    return np.round(el, 9)


def attitude_records():
    """Table C.3 (as printed, against the quantiser bins) and script D.5's printed result.

    Returns
    -------
    list of Record
        ``C.3/<code>``: Table C.3's elevations against :func:`c3_elevation_from_bins` (deg, to 0.05 deg);
        ``D.5/<variable>``: the thesis's printed azimuths and elevations (deg) against
        :func:`pilsencube.estimate` on script D.5's inputs (typos fixed); ``ch6/``: thesis ch. 6's Sun error
        bounds, which cannot be recomputed (NaN).

    References
    ----------
    Karel 2013, Table C.3, appendix D.5 and ch. 6.

    Examples
    --------
    >>> from pilsencube.reproduce import attitude_records
    >>> el = next(r for r in attitude_records() if r.name == "D.5/ELsunEPD")
    >>> el.thesis, el.value, el.agrees  # deg
    (-67.5, -67.5, True)
    """
    derived = c3_elevation_from_bins()
    records = [_record(f"C.3/{bits}", printed, derived[int(bits, 2)], "deg", "Table C.3, lines 1532-1554", atol=0.05)
               for bits, printed in td.C3_PRINTED]
    e = estimate(Readings(epd_A=td.D5_EPD_A, bpw_A=td.D5_BPW_A, tps_C=td.D5_TPS_C))
    p = e.per_detector
    values = {"ELsunEPD": p["sun_epd"][1], "ELsunBPW": p["sun_bpw"][1], "ELalbedoEPD": p["earth_epd"][1],
              "ELalbedoBPW": p["earth_bpw"][1], "AZsunEPD": p["sun_epd"][0], "AZsunBPW": p["sun_bpw"][0],
              "AZalbedoEPD": p["earth_epd"][0], "AZalbedoBPW": p["earth_bpw"][0], "AZalbedoTPS": p["earth_tps"][0]}
    for name, thesis in td.D5_OUTPUT_DEG.items():
        records.append(_record(f"D.5/{name}", thesis, values[name], "deg", "ch. 6, line 1004 (script D.5's inputs)",
                               f"script D.5's inputs with the typos of lines 38, 39, 46 fixed, {name}; see"
                               " erratum E23", atol=0.05))
    kind = {"at least": "minimálně", "at most": "maximálně"}
    for bound, word in kind.items():
        records.append(_record(
            f"ch6/Sun error on face 3, {bound}", td.CH6_SUN_ERROR_DEG, np.nan, "deg", "ch. 6, lines 897-915",
            f"the thesis prints '{word}' 37.5 for face 3 without the readings behind it (only garbled code"
            f" vectors): 37.5 deg is azimut of code 01011, the TPS's 50-55 deg bin, but which readings gave"
            f" the '{bound}' case cannot be recomputed; see erratum E24"))
    return records


# ---------------------------------------------------------------- the thermopile's Sun discrimination

def tps_sun_discrimination(n=4000, seed=2013, altitude_km=ALTITUDE_KM):
    """How often the thesis's TPS face split leaves the Sun undetermined in sunlit scenes.

    Uniform random scenes (:func:`pilsencube.evaluate.uniform_scenes`), the Sun not eclipsed; for each
    forward model, the share where ``estimate(method="thesis")`` gives no Sun, and the mean number of
    faces reading above -202.4 deg C. Also the threshold the physical model implies: the warmest a face
    lit by the Sun alone reads (the Sun face-on, the Earth behind the face), and the share of sunlit
    scenes with a Sun face left free when that is the threshold.

    Parameters
    ----------
    n : int
        Random scenes drawn (the sunlit ones are kept).
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    altitude_km : float
        Altitude, km.

    Returns
    -------
    dict of str -> float
        ``scenes`` (sunlit scenes, int); for model ``physical`` and ``thesis``:
        ``<model>_sun_undetermined`` (fraction) and ``<model>_faces_above_tvis`` (faces, mean);
        ``physical_threshold_C`` (deg C), ``physical_sun_free_at_threshold`` (fraction) and
        ``physical_earth_angle_at_threshold_deg`` (the Earth's angle from a face reading that, deg).

    References
    ----------
    Karel 2013, sec. 5.3.3 and flow chart E.1 (``TvisEarth`` = -202.4 deg C).

    Examples
    --------
    >>> from pilsencube.reproduce import tps_sun_discrimination
    >>> out = tps_sun_discrimination(n=200)
    >>> out["scenes"], round(out["physical_threshold_C"], 1)  # sunlit scenes, deg C
    (135, -109.9)
    """
    scenes = uniform_scenes(n, np.random.default_rng(seed), altitude_km=altitude_km)
    sunlit = ~scenes.eclipsed
    out = {"scenes": int(sunlit.sum())}
    sun_lit_faces = (np.asarray(scenes.sun) @ FACE_NORMALS.T) > 0
    for model in ("physical", "thesis"):
        readings = simulate(scenes, model=model)
        e = estimate(readings, method="thesis")
        undetermined = np.isnan(e.sun_az) | np.isnan(e.sun_el)
        out[f"{model}_sun_undetermined"] = float(undetermined[sunlit].mean())
        out[f"{model}_faces_above_tvis"] = float((readings.tps_C > td.TVIS_EARTH_C).sum(axis=-1)[sunlit].mean())
        if model == "physical":
            angle = np.arange(0.0, 90.0, 1.0)
            threshold = float(face_sweep(angle, "sun", altitude_km=altitude_km).tps_C[:, 0].max())
            free = face_split(readings.tps_C, threshold)[2] & sun_lit_faces
            out["physical_threshold_C"] = threshold
            out["physical_sun_free_at_threshold"] = float(free.any(axis=-1)[sunlit].mean())
            earth_angle = np.arange(0.0, 180.5, 0.5)
            earth = face_sweep(earth_angle, "earth", altitude_km=altitude_km).tps_C[:, 0]
            out["physical_earth_angle_at_threshold_deg"] = float(np.interp(-threshold, -earth, earth_angle))
    return out


# ---------------------------------------------------------------- everything

def reproduce():
    """All of the thesis's numbers the package recomputes, with the package's value.

    Returns
    -------
    list of Record
        In the thesis's order: chapter 2 (``ch2/``), appendix B.1's TPS table (``B.1/``), sec. 3.2's areas,
        Table C.1 against the physical model (``C.1/<EPD|BPW> <sun|albedo>/<angle>``), scripts D.2-D.3,
        the TPS quantiser (``D.6.5/kvatps/<angle>``: script D.4's curve) and the quantiser values Table C.1
        does not print (``D.6/``), chapter 4's noise (``eq4.*``, ``ch4.1/``, ``ch4.2/``) and Table C.2
        (``C.2/<column>/<angle>``) with the thesis's own convention, chapter 5's lighting, worked examples,
        codes and table sizes (``sec5.*``), Table C.3 as printed against the quantiser bins (``C.3/<code>``),
        script D.5's printed result (``D.5/``) and thesis ch. 6's example (``ch6/``). Every record that does
        not agree has a note naming its erratum; no two notes are the same.

    References
    ----------
    J. Karel, *Usability analysis of optical sensors for PilsenCUBE picosatellite attitude determination
    system*, master thesis, University of West Bohemia, Pilsen, 2013.

    Examples
    --------
    >>> import pilsencube as pc
    >>> records = pc.reproduce()
    >>> records[0].name
    'ch2/Sun effective temperature (Stefan-Boltzmann)'
    >>> all(r.agrees or "see erratum E" in r.note for r in records)
    True
    """
    return (chapter2_records() + detector_records() + table_c1_records() + script_records() + noise_records()
            + lighting_records() + worked_example_records() + table_records() + attitude_records())


def summary(records):
    """Per thesis source: records, agreeing, off with a note (and, separately, not reproducible).

    Parameters
    ----------
    records : sequence of Record
        E.g. :func:`reproduce`'s.

    Returns
    -------
    dict of str -> dict of str -> int
        Group title (:func:`group_of`) -> ``records``, ``agreeing``, ``off, with a note`` and ``not
        reproducible`` (off, with a NaN value), in the order the groups first appear.

    Examples
    --------
    >>> from pilsencube.reproduce import Record, summary
    >>> records = [Record("C.1/EPD sun/0", 6.18e-6, 6.25e-6, "A", 0.011),
    ...            Record("C.1/EPD sun/5", 6.16e-6, float("nan"), "A", float("nan"), agrees=False)]
    >>> summary(records)
    {'Table C.1: photocurrents': {'records': 2, 'agreeing': 1, 'off, with a note': 0, 'not reproducible': 1}}
    """
    out = {}
    for r in records:
        row = out.setdefault(group_of(r.name), {"records": 0, "agreeing": 0, "off, with a note": 0,
                                                "not reproducible": 0})
        row["records"] += 1
        if r.agrees:
            row["agreeing"] += 1
        elif np.isnan(r.value):
            row["not reproducible"] += 1
        else:
            row["off, with a note"] += 1
    return out


#: Units the book shows records in: SI prefixes chosen per record from the thesis's magnitude.
_PREFIXED = {"A": [(1e-3, "mA", 1e3), (1e-6, "µA", 1e6), (0.0, "nA", 1e9)],
             "V": [(1.0, "V", 1.0), (1e-3, "mV", 1e3), (0.0, "µV", 1e6)],
             "m": [(1e6, "Gm", 1e-9), (1e-3, "m", 1.0), (0.0, "µm", 1e6)]}
_OTHER = {"degC": ("°C", 1.0), "deg": ("°", 1.0), "m2": ("mm²", 1e6), "W/m2": ("W/m²", 1.0),
          "1": ("%", 100.0), "claim": ("holds (1)", 1.0)}


def display_unit(record):
    """The unit a record is shown in (SI prefix from the thesis's magnitude) and the factor from SI.

    Parameters
    ----------
    record : Record

    Returns
    -------
    unit : str
        The unit to show, e.g. ``"µA"``, ``"°C"``, ``"%"`` (a fraction) or ``"×"`` (a ratio of 1.5 or more).
    scale : float
        The factor that takes the record's SI values to that unit.

    Examples
    --------
    >>> from pilsencube.reproduce import Record, display_unit
    >>> display_unit(Record("C.1/EPD sun/0", 6.18e-6, 6.25e-6, "A", 0.011))
    ('µA', 1000000.0)
    """
    if record.unit in _PREFIXED:
        for limit, unit, scale in _PREFIXED[record.unit]:
            if abs(record.thesis) >= limit or limit == 0.0:
                return unit, scale
    if record.unit == "1" and record.thesis >= 1.5:  # a ratio, not a share
        return "×", 1.0
    return _OTHER.get(record.unit, (record.unit, 1.0))


def markdown_table(records):
    """Records as a MyST Markdown table for the book.

    Units are in the header when the records share one (else in a column of their own), each note's
    erratum is a link (``{ref}`` to ``erratum-eN``), and the line above the table says where the thesis
    prints the numbers.

    Parameters
    ----------
    records : sequence of Record

    Returns
    -------
    str
        ``Printed in: ...``, a blank line and the table (record, thesis, package, relative difference,
        agrees, note), values in :func:`display_unit`'s units to 5 significant digits.

    Examples
    --------
    >>> from pilsencube.reproduce import Record, markdown_table
    >>> table = markdown_table([Record("C.1/EPD sun/0", 6.18e-6, 6.25e-6, "A", 0.0113, source="Table C.1")])
    >>> print(table.splitlines()[0])
    Printed in: Table C.1.
    >>> print(table.splitlines()[-1])
    | `C.1/EPD sun/0` | 6.18 | 6.25 | +1.13% | ✓ |  |
    """
    units = [display_unit(r) for r in records]
    shared = len({u for u, _ in units}) == 1
    head = f" ({units[0][0]})" if shared else ""
    number = lambda x: "—" if np.isnan(x) else f"{x:.5g}"  # noqa: E731
    lines = [f"| record |{'' if shared else ' unit |'} thesis{head} | package{head} "
             "| rel. difference | agrees | note |",
             f"|---|{'' if shared else '---|'}---:|---:|---:|:-:|---|"]
    for r, (unit, scale) in zip(records, units):
        diff = "—" if np.isnan(r.rel_error) else f"{r.rel_error:+.2%}"
        note = ERRATUM_PATTERN.sub(lambda m: f"{{ref}}`see erratum {m[1]} <erratum-{m[1].lower()}>`", r.note)
        cells = [f"`{r.name}`"] + ([] if shared else [unit])
        cells += [number(r.thesis * scale), number(r.value * scale), diff, "✓" if r.agrees else "✗", note]
        lines.append("| " + " | ".join(cells) + " |")
    sources = sorted({r.source for r in records})
    where = "; ".join(sources) if len(sources) <= 4 else f"{len(sources)} places"
    return f"Printed in: {where}.\n\n" + "\n".join(lines)


def format_table(records):
    """Plain-text table of records (the CLI's output).

    Parameters
    ----------
    records : sequence of Record

    Returns
    -------
    str
        A header line and one line per record: name, thesis, package, unit, relative error, note.

    Examples
    --------
    >>> from pilsencube.reproduce import Record, format_table
    >>> record = Record("C.1/EPD sun/0", 6.18e-6, 6.25e-6, "A", 0.0113, note="see erratum E2")
    >>> print(format_table([record]).splitlines()[1])
    C.1/EPD sun/0    6.18e-06    6.25e-06 A    1.13%  see erratum E2
    """
    lines = [f"{'name':58s} {'thesis':>12s} {'package':>12s} {'unit':7s} {'rel.err':>9s}  note"]
    for r in records:
        lines.append(f"{r.name:58s} {r.thesis:12.5g} {r.value:12.5g} {r.unit:7s} {r.rel_error:9.2%}  {r.note}")
    return "\n".join(lines)
