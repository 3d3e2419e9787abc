# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The Earth and motion about it.

- :mod:`.constants` -- physical constants and the Earth model's values (DESIGN.md 4.1);
- :mod:`.frames` -- the Earth model and the frames (ECI, ECEF, the sphere, local NED);
- :mod:`.attitude` -- Euler angles, quaternions, flight-path, aerodynamic and bank angles;
- :mod:`.orbits` -- angular momentum, inclination, energy, orbital elements;
- :mod:`.kepler` -- closed-form two-body arcs (numeric or symbolic).
"""
