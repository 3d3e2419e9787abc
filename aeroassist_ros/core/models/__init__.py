# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Model families of the vehicle and its environment: the interfaces they sit behind (:mod:`.interfaces`), the atmosphere (:mod:`.atmosphere`), the aerodynamics and heating (:mod:`.aero`) and the vehicle that holds them (:mod:`.vehicle`)."""
