# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Configuration: declared, validated values (:mod:`.params`) and where the shipped files are (:mod:`.resources`)."""
