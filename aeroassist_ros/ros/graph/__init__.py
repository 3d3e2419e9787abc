# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The node graph of a run: its supervisor and the run itself.

- :mod:`.supervisor` -- starts node processes, checks readiness, relays logs, stops in order;
- :mod:`.run` -- ``aeroassist run --mode graph``: the run's parameters, the four nodes under the
  supervisor, the bag read back into the histories and the summary.
"""
