# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The Earth and motion about it: constants and the Earth model (:mod:`.constants`), frames, attitude and orbital elements (:mod:`.frames`), closed-form Kepler arcs (:mod:`.kepler`)."""
