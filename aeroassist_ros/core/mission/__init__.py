# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Missions: what a run is and how it is run through the core.

- :mod:`.scenarios` -- the named scenarios (``config/scenarios``) and their loading;
- :mod:`.model` -- the model a run flies (vehicle and atmosphere of the scenario);
- :mod:`.runner` -- the core-only run of a scenario (writes ``summary.json``, ``histories.npz``);
- :mod:`.optimal` -- the ``optimal`` scenarios: plan, then inverse-simulate the pass;
- :mod:`.histories`, :mod:`.summary` -- a run's time histories and its summary;
- :mod:`.showcase`, :mod:`.sensitivity` -- the physics at a glance, the sensitivity study.
"""
