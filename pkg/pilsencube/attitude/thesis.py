"""The thesis's attitude algorithm (Karel 2013, sec. 5.3, script D.5, flow charts E.1-E.3), vectorised.

Bugs of the MATLAB fixed here (each in the book's errata):

* Equal readings on two faces: the DO-WHILE position search found the first match again; here ties go
  deterministically to the lower face number.
* The 2nd and 3rd Sun-position loops test ``epdpos1sun`` against ``tpspos4..6`` where ``epdpos2sun`` /
  ``epdpos3sun`` are meant: here every face that sees the Earth is barred from the Sun.
* A Sun face with no current still gets code 19 (90 deg) and the rules take it as lit (e.g. face 2 coded
  19 gives azimuth 0 while the Sun is between faces 1 and 4): here code 19 counts as not lit.
* No side face lit gives azimuth 270 in the script: here NaN (undetermined), as is everything when no
  face is lit (eclipse for the Sun).
* ``disp(tpspos4)`` where ``tpspos5`` is meant in the credibility report: here each face reports itself.
"""
import numpy as np

from .. import thesis_data as td
from ..constants import DEFAULT_ALTITUDE_KM, EARTH_ALBEDO, EARTH_TEMPERATURE_K
from ..geometry import wrap_azimuth_deg
from ..quantize import CODE_UNLIT, CODE_UNUSED, face_plane_angle_deg, quantizers_for
from .common import (SUN_ERROR_AT_LEAST, SUN_ERROR_AT_MOST, SUN_ERROR_NONE, Estimate, combine, face_split, strongest,
                     tps_without_contrast)


def _angle(code):
    return face_plane_angle_deg(np.clip(code, 0, CODE_UNLIT))


def apply_rules(lit, beta_deg):
    """Sec. 5.3.2's rules on which faces are lit and each face's angle above its plane (beta, deg).

    Elevation beta(5) or -beta(6), else 0. Azimuth: faces 1 and 2 lit -> beta(2); 1 and 4 -> 360 - beta(4);
    1 only -> 0; 3 and 2 -> 180 - beta(2); 3 and 4 -> 180 + beta(4); 3 only -> 180; 2 only -> 90; 4 only -> 270.

    Returns
    -------
    az_deg, el_deg : ndarray, NaN where no face is lit (azimuth: where no side face is lit).
    """
    el = np.where(lit[..., 4], beta_deg[..., 4], np.where(lit[..., 5], -beta_deg[..., 5], 0.0))
    x1, y2, x3, y4 = lit[..., 0], lit[..., 1], lit[..., 2], lit[..., 3]
    b2, b4 = beta_deg[..., 1], beta_deg[..., 3]
    zero = 0.0 * b2
    az = wrap_azimuth_deg(np.select(
        [x1 & y2, x1 & y4, x1, x3 & y2, x3 & y4, x3, y2, y4],
        [b2, 360.0 - b4, zero, 180.0 - b2, 180.0 + b4, 180.0 + zero, 90.0 + zero, 270.0 + zero],
        default=np.nan,
    ))
    return az, np.where(np.any(lit, axis=-1), el, np.nan)


def azel_from_codes(codes):
    """The rules (script D.5, the ``ELsunEPD`` and ``AZsunEPD`` blocks) on a code matrix (..., 6).

    A face counts as lit when its code is 0-18; beta = 90 deg - the bin centre (Table C.3).
    """
    k = np.asarray(codes)
    return apply_rules(k < CODE_UNLIT, _angle(k))


def thesis_codes(readings, quantizers, tvis_earth_C=td.TVIS_EARTH_C):
    """The five code matrices of script D.5 and the credibility report (flow chart E.3).

    ``tvis_earth_C``: the thermopile reading above which a face sees the Earth (the thesis: -202.4 deg C).
    """
    epd, bpw, tps = readings.epd_A, readings.bpw_A, readings.tps_C
    earth_used, earth_other, sun_candidate = face_split(tps, tvis_earth_C)
    codes = {}
    for name, values, sun_q, alb_q in (("EPD", epd, quantizers["epd_sun"], quantizers["epd_albedo"]),
                                        ("BPW", bpw, quantizers["bpw_sun"], quantizers["bpw_albedo"])):
        sun_faces = strongest(values, sun_candidate)
        codes[f"{name}sun"] = np.where(sun_faces, sun_q.code(values), CODE_UNUSED)
        codes[f"{name}albedo"] = np.where(earth_used, alb_q.code(values), CODE_UNUSED)
    tps_codes = quantizers["tps"].code(tps)
    codes["TPSalbedo"] = np.where(earth_used, tps_codes, CODE_UNUSED)
    # E.3 / D.5: a face that sees the Earth but was not used for it may carry albedo. TPS code below the
    # EPD's Sun code: the script prints "at most"; otherwise "at least"; the angle is azimut(TPS code).
    sun_code = quantizers["epd_sun"].code(epd)
    kind = np.where(earth_other, np.where(tps_codes < sun_code, SUN_ERROR_AT_MOST, SUN_ERROR_AT_LEAST), SUN_ERROR_NONE)
    error_deg = np.where(earth_other, face_plane_angle_deg(tps_codes), np.nan)
    return codes, kind, error_deg


def thesis_estimate(readings, model="published", altitude_km=DEFAULT_ALTITUDE_KM, albedo=EARTH_ALBEDO,
                    earth_temperature_K=EARTH_TEMPERATURE_K):
    """The thesis's algorithm on a batch of readings; see :func:`pilsencube.estimate`.

    ``altitude_km``, ``albedo`` and ``earth_temperature_K`` (scalars) shape the quantisers generated from
    the ``"thesis"`` or ``"physical"`` model; the ``"published"`` ones are fixed.
    """
    codes, kind, error_deg = thesis_codes(readings, quantizers_for(model, altitude_km, albedo, earth_temperature_K))
    per = {
        "sun_epd": azel_from_codes(codes["EPDsun"]),
        "sun_bpw": azel_from_codes(codes["BPWsun"]),
        "earth_epd": azel_from_codes(codes["EPDalbedo"]),
        "earth_bpw": azel_from_codes(codes["BPWalbedo"]),
        "earth_tps": azel_from_codes(codes["TPSalbedo"]),
    }
    sun = combine([per["sun_epd"], per["sun_bpw"]])
    blind = tps_without_contrast(readings.tps_C)  # the face split would be the tie rule's, not the Earth's
    earth = [np.where(blind, np.nan, angle)
             for angle in combine([per["earth_epd"], per["earth_bpw"], per["earth_tps"]])]
    return Estimate(sun_az=sun[0], sun_el=sun[1], earth_az=earth[0], earth_el=earth[1], per_detector=per,
                    codes=codes, sun_error_kind=kind, sun_error_deg=error_deg, method="thesis")
