# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The node graph of a run: launching and supervising the nodes (:mod:`.supervisor`) and the run itself (:mod:`.run`)."""
