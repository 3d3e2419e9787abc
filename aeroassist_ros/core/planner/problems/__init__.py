# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Problems solved by the planner: Betts' Shuttle reentry (:mod:`.shuttle`, the reference), the aeroassisted plane change (:mod:`.plane_change`) and the all-propulsive reference (:mod:`.propulsive`)."""
