# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Problems solved by the planner.

- :mod:`.shuttle` -- Betts' Space Shuttle maximum-crossrange reentry (the reference problem);
- :mod:`.plane_change` -- the minimum-propellant aeroassisted plane change;
- :mod:`.propulsive` -- the all-propulsive plane change it is compared with.
"""
