# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Physical constants and the Earth model (DESIGN.md section 4.1).

Earth: a sphere of radius :data:`EARTH_RADIUS_M` with inverse-square gravity of parameter
:data:`EARTH_MU_M3_S2`, rotating at :data:`EARTH_ROTATION_RATE_RAD_S` about its z axis.
"""

import math

#: Mean Earth radius of the spherical model [m].
EARTH_RADIUS_M = 6_371_000.0
#: Earth gravitational parameter GM [m^3/s^2] (WGS 84 / EGM96 value).
EARTH_MU_M3_S2 = 3.986004418e14
#: Earth sidereal rotation rate [rad/s] (WGS 84 value).
EARTH_ROTATION_RATE_RAD_S = 7.2921159e-5
#: Standard gravity, used for specific impulse and load factors [m/s^2].
STANDARD_GRAVITY_M_S2 = 9.80665
#: Stefan-Boltzmann constant [W/(m^2 K^4)] (CODATA 2018, exact).
STEFAN_BOLTZMANN_W_M2_K4 = 5.670374419e-8
#: Universal gas constant used by the US Standard Atmosphere 1976 [J/(kmol K)].
US76_GAS_CONSTANT_J_KMOL_K = 8314.32
#: Boltzmann constant [J/K] (CODATA 2018, exact).
BOLTZMANN_J_K = 1.380649e-23

#: Conversion factors at the configuration edge.
DEG = math.pi / 180.0
W_PER_M2_PER_W_PER_CM2 = 1.0e4
