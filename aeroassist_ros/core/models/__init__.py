# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Model families of the vehicle and its environment.

- :mod:`.interfaces` -- the small interfaces every family implements;
- :mod:`.atmosphere` -- US76, exponential, scaled; built by its ``build_atmosphere``;
- :mod:`.aero` -- aerodynamics and heating in the transition regime, and the trimmed vehicle;
- :mod:`.vehicle_config` -- the vehicle file (mass, propulsion, aerodynamics, surfaces,
  heating), every key declared once;
- :mod:`.vehicle` -- the vehicle built from it (the configuration and its aerodynamic model).
"""
