"""Reference data printed in the thesis (Karel 2013), kept verbatim with its source.

These numbers are what the package is compared against (:func:`pilsencube.reproduce`) and what the
``model="thesis"`` forward model interpolates; nothing else in the package types them in. Each constant's
comment names where it is printed (table, equation, script or section, and the line of the seed text
``karel-2013-thesis.txt``); SI units unless its name says otherwise. Every array is read-only, every
dict a read-only mapping.

For example, a Table C.1 value, and the arrays are read-only:

>>> import pilsencube as pc
>>> td = pc.thesis_data
>>> f"EPD Sun at 0 deg: {td.C1_CURRENT_A['EPD', 'sun'][0] * 1e6:.2f} uA"
'EPD Sun at 0 deg: 6.18 uA'
>>> td.C1_ANGLE_DEG.shape, td.C1_ANGLE_DEG.flags.writeable
((19,), False)
"""
from types import MappingProxyType

import numpy as np

#: Table C.1 (after Kandimala 2012): angle of incidence from the face normal, deg.
C1_ANGLE_DEG = np.arange(0.0, 91.0, 5.0)
#: Table C.1 columns, A: photocurrent vs angle of incidence (Sun) or vs the face's angle to nadir (albedo).
C1_CURRENT_A = {
    ("EPD", "sun"): np.array([6.18, 6.16, 6.10, 6.00, 5.87, 5.49, 4.76, 3.89, 3.09, 2.29, 1.42, 0.684, 0.309,
                              0.199, 0.119, 0.0640, 0.0309, 0.00955, 0.0]) * 1e-6,
    ("EPD", "albedo"): np.array([1.08, 1.08, 1.07, 1.05, 1.01, 0.970, 0.923, 0.874, 0.824, 0.779, 0.733, 0.682,
                                 0.627, 0.571, 0.514, 0.459, 0.405, 0.356, 0.311]) * 1e-6,
    ("BPW", "sun"): np.array([1.17, 1.16, 1.15, 1.13, 1.11, 1.04, 0.868, 0.734, 0.583, 0.432, 0.267, 0.129,
                              0.0583, 0.0375, 0.0224, 0.0121, 0.00583, 0.00180, 0.0]) * 1e-3,
    ("BPW", "albedo"): np.array([0.266, 0.266, 0.264, 0.258, 0.250, 0.240, 0.228, 0.216, 0.204, 0.192, 0.181,
                                 0.169, 0.155, 0.141, 0.127, 0.113, 0.100, 0.0879, 0.0770]) * 1e-3,
}

#: Eq. (3.2): the albedo the currents of Table C.1 assume.
ALBEDO = 0.3

#: The TPS 230 angular sensitivity of scripts D.2-D.4 (pchip through these points).
TPS_CURVE_ANGLE_DEG = np.array([-90, -80, -60, -40, -20, 0, 20, 40, 60, 80, 90], dtype=float)
#: The sensitivity at those points (1 at normal incidence).
TPS_CURVE_SENSITIVITY = np.array([0, 0.005, 0.05, 0.5, 0.95, 1, 0.95, 0.5, 0.05, 0.005, 0])

#: Script D.2's result: the Earth (288.15 K) seen face-on, deg C.
D2_EARTH_FACE_ON_C = 13.91
#: Script D.3's result: the Sun (5780 K) seen face-on, deg C.
D3_SUN_FACE_ON_C = -234.13
#: Temperatures used by the scripts, K (D.2 uses 288.15 for the Earth, D.4 uses 288).
D2_EARTH_K, D3_SUN_K, D4_EARTH_K, SCRIPT_SPACE_K = 288.15, 5780.0, 288.0, 3.0
#: The TPS quantiser ``kvatps`` (appendix D.6.5, seed lines 3764-3840): thresholds at 0, 5, ..., 90 deg,
#: deg C: script D.4's curve H(5k + 1) (MATLAB's 1-based index), i.e. its values at 5k deg.
KVATPS_THRESHOLDS_C = np.array([13.7843, 13.5158, 12.7568, 10.8241, 6.7586, 0.1875, -8.6975, -19.8899,
                                -33.5573, -49.3000, -66.1502, -83.3928, -100.9151, -118.6173, -136.3827,
                                -154.0849, -171.6072, -188.8498, -205.7000])
#: Sec. 5.2: the apparent Earth temperature read off fig. 5.2 as the 90 deg limit (``TvisEarth``).
TVIS_EARTH_C = -202.4

#: Datasheet output of the TPS 230 vs a full-field blackbody object, sensor at 25 deg C (Table 4).
TPS230_TABLE_OBJECT_C = np.array([-20, -10, 0, 10, 20, 25, 30, 40, 50, 60, 70, 80, 90, 100, 120], dtype=float)
#: The datasheet's output at each of those object temperatures, V (Table 4, printed in mV).
TPS230_TABLE_OUTPUT_V = np.array([-0.94, -0.77, -0.58, -0.36, -0.13, 0.0, 0.13, 0.42, 0.73, 1.06, 1.43, 1.82,
                                  2.24, 2.68, 3.66]) * 1e-3

# ---------------------------------------------------------------- chapter 4 and appendix D.1: noise

#: Preamplifier (LTC6079, non-inverting): its gain-bandwidth product, Hz (sec. 4.1, eq. 4.2).
GBW_HZ = 360e3
#: The resistor values of sec. 4.1, Ohm: R1 of the photodiode channels, R2 of every channel, R1 of the
#: TPS channel (gain 1 + R2 / R1, eq. 4.1).
R1_PHOTODIODE_OHM, R2_OHM, R1_TPS_OHM = 100e3, 330e3, 820.0
#: Eq. (4.2)'s printed bandwidths, Hz.
BW_PHOTODIODE_HZ, BW_TPS_HZ = 83721.0, 892.3282
#: Amplifier figures used by eq. (4.6) and scripts D.1: "noise current" (the LTC6079's input bias
#: current), voltage noise density; D.1.7-8 use 50 pA for the TPS channel.
AMP_CURRENT_A, AMP_CURRENT_TPS_A, AMP_VOLTAGE_V_RTHZ = 350e-12, 50e-12, 18e-9
#: Loads: BPW 2.2 kOhm, EPD 100 kOhm; worst-case temperature 70 deg C.
R_IN_BPW_OHM, R_IN_EPD_OHM, NOISE_TEMPERATURE_K = 2200.0, 100e3, 338.15
#: Scripts D.1.1-4: EPD shunt resistance at 5, 25, 45, 65 deg C ("halves every +10 deg C"), Ohm.
EPD_RSH_OHM = np.array([800, 200, 50, 12.5]) * 1e9
#: The temperatures of those shunt resistances, deg C.
EPD_RSH_TEMPERATURE_C = np.array([5.0, 25.0, 45.0, 65.0])
#: D.1.7-8: the TPS source resistance is the 100 kOhm NTC's R_max1 at the object temperature
#: (Table 6: 163 900 Ohm at 15 deg C, 968 201 Ohm at -20 deg C), the signals 0.24 mV and 0.94 mV.
TPS_SCRIPT_CASES = {"0": (163900.0, 0.24e-3), "35": (968201.0, 0.94e-3)}

#: Eq. (4.8)'s result: the BPW channel's total noise, V rms (no averaging).
EQ48_BPW_NOISE_V = 7.21e-6
#: Sec. 4.1's results per channel and method, V rms (no averaging).
CH41_NOISE_V = {"EPD two impedances": 37.529e-6, "EPD NEP": 35.459e-6, "BPW NEP": 7.21e-6, "TPS 0 deg": 8.3e-6,
                "TPS 35 deg": 48e-6}
#: LTspice results of sec. 4.2 (not recomputed: the circuit simulation is not part of the package).
LTSPICE_NOISE_V = {"EPD": 37.685e-6, "BPW": 37.685e-6, "TPS": 12.193e-6}
#: Eq. (4.9)-(4.10): the BPW albedo signal at 0 deg and its SNR.
EQ49_SIGNAL_V, EQ410_SNR_DB = 0.5852, 104.2

#: Table C.2, SNR in dB vs angle 0, 5, ..., 85 deg, as printed (typos kept; two garbled cells decoded, see below).
C2_ANGLE_DEG = np.arange(0.0, 86.0, 5.0)
#: Table C.2's columns (the keys of :data:`pilsencube.noise.C2_COLUMNS`): SNR at each angle, dB.
C2_SNR_DB = {
    "EPD albedo 2imp": [75.20, 75.20, 75.12, 74.96, 74.62, 74.27, 73.83, 73.36, 72.85, 72.36, 71.84, 71.20, 70.48,
                        69.67, 68.75, 67.77, 66.68, 65.56],
    "EPD albedo NEP": [75.69, 75.69, 75.61, 75.45, 75.11, 74.76, 74.33, 73.86, 73.34, 72.86, 72.33, 71.70, 70.97,
                       70.16, 69.24, 68.26, 67.18, 66.06],
    "EPD sun 2imp": [90.35, 90.33, 90.24, 90.10, 89.90, 89.32, 88.09, 86.33, 84.33, 81.73, 77.58, 71.23, 64.33,
                     60.51, 56.04, 50.66, 44.33, 34.13],
    "EPD sun NEP": [90.85, 90.82, 60.73, 90.59, 90.40, 89.82, 88.58, 86.83, 84.83, 82.22, 78.07, 71.73, 64.83, 61.00,
                    56.54, 51.15, 44.83, 34.63],
    "BPW albedo": [104.20, 104.20, 104.14, 103.94, 103.66, 13.31, 102.87, 102.40, 101.90, 101.38, 100.86, 100.27,
                   99.52, 98.69, 97.79, 96.77, 95.70, 94.59],
    "BPW sun": [117.07, 116.99, 116.92, 116.77, 116.62, 116.05, 114.78, 113.02, 111.02, 108.42, 104.24, 97.92, 91.02,
                87.19, 82.71, 77.37, 71.02, 60.82],
}
#: Cells of Table C.2 garbled in print, stored above as decoded: how they appear in the seed.
C2_GARBLED = {("EPD sun 2imp", 20.0): "printed as 06'68: 89,90 upside down",
              ("EPD sun NEP", 20.0): "printed as 90'40: 90,40 with an apostrophe for the decimal comma"}

#: Cells of Table C.2 whose printed value is not what its own formula gives on Table C.1 (a misprint).
C2_TYPOS = {("EPD sun NEP", 10.0): "60.73 dB printed where its neighbours and formula give 90.7x: the leading 9 as a 6",
            ("BPW albedo", 25.0): "13.31 dB printed where the formula gives 103.31 dB: the 0 after the leading 1 lost"}

# ---------------------------------------------------------------- appendix D.6: the quantisers

#: Thresholds of the MATLAB quantisers at 0, 5, ..., 90 deg, in the units they use (uA, 1e-4 A, mA,
#: deg C), as printed; this one ``kvaepdalb`` (D.6.1), uA. Code k = 0 above the first, k = j + 1 within
#: (T_j+1, T_j], k = 19 at or below the last.
#: Lines: kvaepdalb D.6.1 (3382-3493), kvaepdsun D.6.2 (3494-3602), kvabpwalb D.6.3 (3603-3714),
#: kvabpwsun D.6.4 (3715-3763).
KVAEPDALB_UA = np.array([1.08, 1.076, 1.068, 1.046, 1.012, 0.9704, 0.9232, 0.874, 0.824, 0.779, 0.733, 0.682,
                         0.627, 0.571, 0.514, 0.459, 0.405, 0.356, 0.311])
#: ``kvaepdsun`` (D.6.2), uA.
KVAEPDSUN_UA = np.array([6.18, 6.16, 6.1, 6.0, 5.87, 5.49, 4.76, 3.89, 3.09, 2.29, 1.42, 0.684, 0.309, 0.199,
                         0.119, 0.064, 0.0309, 0.00955, 0.000112])
#: ``kvabpwalb`` (D.6.3), 1e-4 A.
KVABPWALB_1E4A = np.array([2.66, 2.66, 2.64, 2.58, 2.5, 2.4, 2.28, 2.16, 2.04, 1.92, 1.81, 1.69, 1.55, 1.41, 1.27,
                           1.13, 1.0, 0.879, 0.77])
#: ``kvabpwsun`` (D.6.4), mA.
KVABPWSUN_MA = np.array([1.17, 1.16, 1.15, 1.13, 1.11, 1.04, 0.898, 0.734, 0.583, 0.432, 0.267, 0.129, 0.0583,
                         0.0375, 0.0224, 0.0121, 0.00583, 0.0018, 0.00002])

# ---------------------------------------------------------------- appendix D.5: the script's input set

#: Script D.5's inputs (lines 29-48) as printed, and as the package reads them (typos fixed):
#: ``epd3=1,42*10^-6`` (a comma: MATLAB makes it the list [1, 42e-6]), ``epd4=0.97*10^-60`` and
#: ``bpw4=1.29*10^-40`` (exponents -6 and -4 with a stray 0).
#: This one: the TPS readings ``tps1`` ... ``tps6``, deg C.
D5_TPS_C = np.array([9.64, -209.0, -270.0, -243.0, -191.0, -254.0])
#: Script D.5's EPD readings ``epd1`` ... ``epd6``, A (typos fixed).
D5_EPD_A = np.array([1.03e-6, 5.9e-6, 1.42e-6, 0.97e-6, 3.3e-7, 5.6e-6])
#: Script D.5's BPW readings ``bpw1`` ... ``bpw6``, A (typos fixed).
D5_BPW_A = np.array([2.54e-4, 1.12e-3, 8e-4, 1.29e-4, 8e-5, 1.09e-3])
#: Script D.5's inputs that carry a typo, as printed.
D5_TYPOS = {"epd3": "1,42*10^-6", "epd4": "0.97*10^-60", "bpw4": "1.29*10^-40"}
#: The script's printed result (ch. 6): Sun and Earth angles, deg, and "no error in the Sun's position".
D5_OUTPUT_DEG = {"ELsunEPD": -67.5, "ELsunBPW": -67.5, "ELalbedoEPD": 2.5, "ELalbedoBPW": 2.5, "AZsunEPD": 107.5,
                 "AZsunBPW": 107.5, "AZalbedoEPD": 0.0, "AZalbedoBPW": 0.0, "AZalbedoTPS": 0.0}
#: Table C.3 as printed (seed lines 1532-1554): the 5-bit code of face 5 / face 6 -> elevation, deg
#: (the table prints "+-": face 5 gives the positive, face 6 the negative).
C3_PRINTED = (("10011", 0.0), ("10010", 2.5), ("10001", 7.5), ("10000", 12.5), ("01111", 17.5),
              ("01110", 22.5), ("01101", 27.5), ("01100", 32.5), ("01011", 37.5), ("01010", 42.5),
              ("01001", 47.5), ("01000", 52.5), ("00111", 57.5), ("00110", 62.5), ("00101", 67.5),
              ("00100", 72.5), ("00011", 77.5), ("00010", 82.5), ("00001", 87.5), ("00000", 90.0))
#: The same, indexed by code 0...19.
C3_ELEVATION_DEG = np.array([elevation for bits, elevation in sorted(C3_PRINTED, key=lambda row: int(row[0], 2))])

# ---------------------------------------------------------------- numbers of the running text
# Each: the value as printed, and where it is (the seed's line number in karel-2013-thesis.txt).

#: Chapter 2 (seed lines 234-256).
CH2 = {
    "Sun effective temperature (Stefan-Boltzmann)": (5800.0, "K", "ch. 2, line 242"),
    "Sun effective temperature (spectrum shape)": (5800.0, "K", "ch. 2, line 244"),
    "Sun effective temperature (sec. 5.2)": (5780.0, "K", "sec. 5.2, line 460"),
    "solar constant": (1366.0, "W/m2", "ch. 2, line 244"),
    "UV share of the solar spectrum": (10.0, "%", "ch. 2, line 244"),
    "visible share of the solar spectrum": (40.0, "%", "ch. 2, line 244"),
    "IR share of the solar spectrum": (50.0, "%", "ch. 2, line 244"),
    "Wien peak of the Sun": (0.5e-6, "m", "ch. 2, line 254"),
    "Wien peak of the Earth": (10e-6, "m", "ch. 2, line 254"),
    "Earth mean temperature": (15.0, "degC", "ch. 2, line 256 (288 K)"),
    "Sun-Earth distance": (150e9, "m", "ch. 2, line 234"),
}
#: Ch. 2's numbers about the Sun and the atmosphere that no model in the package reaches.
CH2_NOT_MODELLED = {
    "Sun's core temperature": (15e6, "K", "ch. 2, line 236"),
    "sunlight through a cloudless atmosphere, up to": (0.5, "1", "ch. 2, line 252"),
}
#: Sec. 5.1 (line 446): two faces lit by the Sun, the first at 45 deg: the second "must be at 45 deg too".
TWO_FACE_ANGLE_DEG = 45.0
#: Sec. 5.3.3 (line 507): an Earth face reads between 15 deg C and TvisEarth.
EARTH_FACE_UPPER_C = 15.0
#: Ch. 2's band edges: visible "approximately 400 to 750 nm" (line 254); UV below, IR above.
VISIBLE_BAND_M = (400e-9, 750e-9)
#: Sec. 3.2 (line 287): the active areas used in eq. (3.1), m^2.
AREA_THESIS_M2 = {"EPD": 1.2e-6, "BPW": 7.5e-6}

#: Sec. 4.2 (line 412-434): the TPS noise and what it means for the angle.
CH42_TPS = {
    "apparent temperature at 35 deg": (-20.0, "degC", "sec. 4.2, line 432"),
    "temperature change from 8.3 uV": (1.0, "K", "sec. 4.2, line 432"),
    "angle error from 1 K near normal incidence": (10.0, "deg", "sec. 4.2, line 432"),
    "lower temperature from 48 uV at 35 deg": (-23.0, "degC", "sec. 4.2, line 432"),
    "upper temperature from 48 uV at 35 deg": (-18.0, "degC", "sec. 4.2, line 432"),
    "angle error from 48 uV at 35 deg": (1.0, "deg", "sec. 4.2, line 432"),
}
#: Sec. 4.1 (line 381): averaging 16 samples "reduces the noise power by the square root of the number
#: of samples, i.e. four times, which is half for the voltage".
AVERAGING_SAMPLES, AVERAGING_VOLTAGE_FACTOR = 16, 2.0

#: Chapter 5 (seed lines 444-529).
CH5 = {
    "Sun angular size": (0.5, "deg", "sec. 5.1, line 444"),
    "most faces the Sun lights": (3.0, "faces", "sec. 5.1, line 446"),
    "fewest faces the Earth lights (sec. 5.1)": (5.0, "faces", "sec. 5.1, line 448"),
    "fewest faces the Earth lights (sec. 5.3.3)": (3.0, "faces", "sec. 5.3.3, line 507"),
    "faces the Earth lights at [45, 45]": (6.0, "faces", "sec. 5.1, line 448"),
    "EPD Sun angle giving the 1.08 uA of face-on albedo": (50.0, "deg", "sec. 5.2, line 458"),
    "Earth angular size": (130.0, "deg", "sec. 5.2, line 460"),
    "Earth half angle (text)": (65.0, "deg", "sec. 5.2, line 460"),
    "TPS Earth at 90 deg (TvisEarth)": (-202.4, "degC", "sec. 5.2, line 462; D.5 line 51"),
    "states of a 5-bit code": (32.0, "states", "sec. 5.3.4, line 519"),
    "states used": (20.0, "states", "sec. 5.3.4, line 519"),
    "code of 90 deg (10011)": (0b10011, "code", "sec. 5.3.4, line 519"),
    "code proposed for unused faces (11111)": (0b11111, "code", "sec. 6, line 529"),
    "unique vector bits": (30.0, "bits", "sec. 5.3.4, line 521"),
    "table size, all unique vectors": (2.0 ** 30, "entries", "sec. 5.3.5, line 525"),
    "table size, three faces": (2.0 ** 15, "entries", "sec. 5.3.5, line 525"),
    "azimuth table size": (2.0 ** 10, "entries", "sec. 5.3.5, line 525"),
    "elevation table size": (20.0, "entries", "sec. 5.3.5, line 525"),
    "azimuth table entries used (fewer than)": (1024.0, "entries", "sec. 5.3.5, line 525"),
}
#: Script D.2's Earth: 27 sensitivity samples at 2.5 deg steps (line 19).
D2_EARTH_SAMPLES, D2_SAMPLE_STEP_DEG = 27, 2.5
#: Script D.4's Earth: 136 one-degree samples of 288 K (lines 13-15).
D4_EARTH_SAMPLES = 136

#: Sec. 5.3.1-5.3.2's worked examples (lines 474, 499, 501, 503): lit faces (1-6), the angles the text
#: gives them (beta, the angle above the face's plane; None: lit, angle not given) and the printed
#: [azimuth, elevation].
WORKED_EXAMPLES = {
    "[225, 45]": ({3: 45.0, 4: 45.0, 5: 45.0}, (225.0, 45.0), "sec. 5.3.1, line 474"),
    "[30, 50]": ({1: None, 2: 30.0, 5: 50.0}, (30.0, 50.0), "sec. 5.3.2, line 499"),
    "[43, 60]": ({1: None, 2: 43.0, 5: 60.0}, (43.0, 60.0), "sec. 5.3.2, line 499"),
    "[90, gamma]": ({2: 30.0, 5: 50.0}, (90.0, 50.0), "sec. 5.3.2, line 499"),
    "[150, 50]": ({2: 30.0, 3: None, 5: 50.0}, (150.0, 50.0), "sec. 5.3.2, line 499"),
    "[315, -45]": ({1: 45.0, 4: 45.0, 6: 45.0}, (315.0, -45.0), "sec. 5.3.2, line 503"),
}

#: Chapter 6's second example (lines 897-915): "the error is at least / at most 37.5" on face 3,
#: printed without the readings that produce it.
CH6_SUN_ERROR_DEG = 37.5


def _frozen(value):
    """``value`` made read-only all the way down: arrays unwritable, dicts mapping proxies, lists tuples."""
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
        return value
    if isinstance(value, dict):
        return MappingProxyType({key: _frozen(item) for key, item in value.items()})
    if isinstance(value, (list, tuple)):
        return tuple(_frozen(item) for item in value)
    return value


# The printed numbers are read, never written: a caller's slip (``td.D5_EPD_A[0] = 0``) would change every
# later result of the session.
for _name in [name for name in globals() if name.isupper()]:
    globals()[_name] = _frozen(globals()[_name])
del _name
