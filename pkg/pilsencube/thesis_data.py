"""Reference data printed in the thesis (Karel 2013), kept verbatim with its source.

These numbers are what the package is compared against (:func:`pilsencube.reproduce`) and what the
``model="thesis"`` forward model interpolates; nothing else in the package types them in.
"""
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

#: The TPS 230 angular sensitivity of scripts D.2-D.4 (pchip through these points).
TPS_CURVE_ANGLE_DEG = np.array([-90, -80, -60, -40, -20, 0, 20, 40, 60, 80, 90], dtype=float)
TPS_CURVE_SENSITIVITY = np.array([0, 0.005, 0.05, 0.5, 0.95, 1, 0.95, 0.5, 0.05, 0.005, 0])

#: Script D.2's result: the Earth (288.15 K) seen face-on, deg C; D.3's: the Sun (5780 K) face-on.
D2_EARTH_FACE_ON_C = 13.91
D3_SUN_FACE_ON_C = -234.13
#: Temperatures used by the scripts, K (D.2 uses 288.15 for the Earth, D.4 uses 288).
D2_EARTH_K, D3_SUN_K, D4_EARTH_K, SCRIPT_SPACE_K = 288.15, 5780.0, 288.0, 3.0
#: The TPS quantiser ``kvatps`` (appendix D.6.5): thresholds at 0, 5, ..., 90 deg, deg C.
KVATPS_THRESHOLDS_C = np.array([13.7843, 13.5158, 12.7568, 10.8241, 6.7586, 0.1875, -8.6975, -19.8899,
                                -33.5573, -49.3000, -66.1502, -83.3928, -100.9151, -118.6173, -136.3827,
                                -154.0849, -171.6072, -188.8498, -205.7000])
#: Sec. 5.2: the apparent Earth temperature read off fig. 5.2 as the 90 deg limit (``TvisEarth``).
TVIS_EARTH_C = -202.4

#: Datasheet output of the TPS 230 vs a full-field blackbody object, sensor at 25 deg C (Table 4).
TPS230_TABLE_OBJECT_C = np.array([-20, -10, 0, 10, 20, 25, 30, 40, 50, 60, 70, 80, 90, 100, 120], dtype=float)
TPS230_TABLE_OUTPUT_V = np.array([-0.94, -0.77, -0.58, -0.36, -0.13, 0.0, 0.13, 0.42, 0.73, 1.06, 1.43, 1.82,
                                  2.24, 2.68, 3.66]) * 1e-3
