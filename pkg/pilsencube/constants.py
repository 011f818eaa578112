"""Physical constants and the mission's reference values (SI units).

Values from :mod:`scipy.constants` where it has them (CODATA); the rest are cited in their
comments. Each name ends in its unit.

For example, the two solar constants and the solid angle of the Sun's disk:

>>> import pilsencube as pc
>>> c = pc.constants
>>> f"{c.SOLAR_CONSTANT_W_M2:.0f} W/m^2 (thesis: {c.SOLAR_CONSTANT_THESIS_W_M2:.0f} W/m^2)"
'1361 W/m^2 (thesis: 1366 W/m^2)'
>>> f"Sun's disk from 1 AU: {c.SUN_SOLID_ANGLE_SR:.3e} sr"
"Sun's disk from 1 AU: 6.794e-05 sr"
"""
from scipy import constants as _c

#: Planck constant h, J s (CODATA, exact).
PLANCK_J_S = _c.h
#: Boltzmann constant k, J/K (CODATA, exact).
BOLTZMANN_J_K = _c.k
#: Speed of light in vacuum c, m/s (exact).
SPEED_OF_LIGHT_M_S = _c.c
#: Elementary charge q, C (CODATA, exact).
ELEMENTARY_CHARGE_C = _c.e
#: Stefan-Boltzmann constant sigma, W m^-2 K^-4.
STEFAN_BOLTZMANN_W_M2_K4 = _c.Stefan_Boltzmann
#: 0 deg C in kelvin, K.
ZERO_CELSIUS_K = _c.zero_Celsius

#: Astronomical unit (IAU 2012 Resolution B2), m.
ASTRONOMICAL_UNIT_M = _c.au
#: IAU 2015 Resolution B3 nominal solar radius.
SUN_RADIUS_M = 6.957e8
#: IAU 2015 nominal solar effective temperature; the thesis uses 5780-5800 K (Karel 2013, ch. 2).
SUN_TEMPERATURE_K = 5772.0
#: Total solar irradiance at 1 AU (Kopp & Lean 2011, SORCE/TIM). The thesis quotes 1366 W/m^2
#: (ACRIM/ERBE era); the package uses today's value and reports the difference.
SOLAR_CONSTANT_W_M2 = 1361.0
#: The solar constant the thesis uses, W/m^2 (Karel 2013, ch. 2).
SOLAR_CONSTANT_THESIS_W_M2 = 1366.0
#: Solid angle of the solar disk seen from 1 AU (sr).
SUN_SOLID_ANGLE_SR = 3.141592653589793 * (SUN_RADIUS_M / ASTRONOMICAL_UNIT_M) ** 2

#: Mean Earth radius (IUGG), m.
EARTH_RADIUS_M = 6.371e6
#: Mean Bond albedo used by the thesis (Karel 2013, ch. 2 and eq. 3.2).
EARTH_ALBEDO = 0.30
#: Mean surface temperature the thesis uses for the Earth's emission (Karel 2013, ch. 2).
EARTH_TEMPERATURE_K = 288.0
#: Deep-space background temperature (Karel 2013, ch. 5.2).
SPACE_TEMPERATURE_K = 3.0
#: PilsenCUBE's design altitude used throughout the book, km.
DEFAULT_ALTITUDE_KM = 600.0
#: Largest altitude the models accept, km: beyond the Moon's orbit the Earth is no longer the cube's
#: neighbour (and squaring the distance would overflow long before floats run out).
MAX_ALTITUDE_KM = 1.0e6
