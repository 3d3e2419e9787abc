# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Missions: the named scenarios, the core-only runs (inverse and optimal), their histories, summary, showcase and sensitivity study."""
