# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Numerics shared by every model.

- :mod:`.ops` -- the math namespace a model function is written against, numeric (numpy) or
  symbolic (CasADi), so one function gives both;
- :mod:`.compiled` -- compiled CasADi functions cached on disk;
- :mod:`.blas` -- CasADi's BLAS on one thread, so a plan does not depend on the machine.
"""
