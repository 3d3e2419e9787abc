# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Numerics shared by every model: the numeric/symbolic math namespace (:mod:`.ops`) and compiled CasADi functions cached on disk (:mod:`.compiled`)."""
