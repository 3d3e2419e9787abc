# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
A dispersed atmosphere: another model with a seeded, altitude-correlated density perturbation.

``rho'(h) = rho(h) exp(sigma g(h))`` where ``g`` is one sample of a stationary Gaussian process
in altitude with zero mean, unit variance and the squared-exponential covariance
``E[g(h) g(h + d)] = exp(-d^2 / (2 l^2))`` (``l`` the correlation length). ``g`` is drawn by
random Fourier features (Rahimi & Recht, "Random Features for Large-Scale Kernel Machines",
NIPS 2007): ``g(h) = sqrt(2 / n) sum_j cos(w_j h + phi_j)`` with ``w_j ~ N(0, 1 / l^2)`` and
``phi_j ~ U(0, 2 pi)``, which tends to the Gaussian process as the number of modes ``n`` grows
and is smooth (C-infinity) in ``h``, so the rigid-body equations stay differentiable and the
same expression works on floats, numpy arrays and CasADi symbols.

The multiplicative log-normal form keeps the density positive; for small ``sigma`` its relative
1-sigma dispersion is ``sigma`` (the way density dispersions are quoted, e.g. GRAM's
"perturbed density"). Temperature and composition are the base model's (as for
:class:`~.scaled.ScaledAtmosphere`), so the pressure follows the density and the mean free path
its inverse. One (seed, sigma, l, n) gives the same profile on every machine: the draws come
from ``numpy.random.default_rng(seed)`` (PCG64, stable across numpy versions).
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np

from ..interfaces import AtmosphereModel, AtmosphereProperties
from ...numerics.ops import is_symbolic, ops_for

__all__ = ['PerturbedAtmosphere']


class PerturbedAtmosphere:
    """
    ``base`` with its density multiplied by ``exp(sigma g(h))`` (module docstring).

    Parameters
    ----------
    base
        The atmosphere perturbed (any :class:`AtmosphereModel`).
    sigma
        Log-density standard deviation (about the relative 1-sigma density dispersion) [1].
    correlation_length_m
        Altitude correlation length l of the perturbation [m] (> 0).
    seed
        Seed of the draw (same seed, same profile).
    modes
        Number of Fourier modes n (>= 1).

    """

    def __init__(self, base: AtmosphereModel, sigma: float, correlation_length_m: float,
                 seed: int, modes: int = 64) -> None:
        if not sigma >= 0.0:
            raise ValueError(f'sigma: must be >= 0, got {sigma!r}')
        if not correlation_length_m > 0.0:
            raise ValueError(f'correlation_length_m: must be > 0, got {correlation_length_m!r}')
        if modes < 1:
            raise ValueError(f'modes: must be >= 1, got {modes!r}')
        self.base = base
        self.sigma = float(sigma)
        self.correlation_length_m = float(correlation_length_m)
        self.seed = int(seed)
        rng = np.random.default_rng(self.seed)
        #: Angular wavenumbers w_j [rad/m] and phases phi_j [rad] of the modes.
        self.wavenumbers_rad_m = rng.normal(0.0, 1.0 / self.correlation_length_m, int(modes))
        self.phases_rad = rng.uniform(0.0, 2.0 * math.pi, int(modes))

    def log_density_factor(self, altitude_m: Any) -> Any:
        """Return ``sigma g(h)`` at ``altitude_m`` [m] (float, array or CasADi symbol) [1]."""
        amplitude = self.sigma * math.sqrt(2.0 / self.wavenumbers_rad_m.size)
        if is_symbolic(altitude_m):
            w, phi = ca.DM(self.wavenumbers_rad_m), ca.DM(self.phases_rad)
            return amplitude * ca.sum1(ca.cos(w * altitude_m + phi))
        h = np.asarray(altitude_m, dtype=float)
        terms = np.cos(np.multiply.outer(h, self.wavenumbers_rad_m) + self.phases_rad)
        return amplitude * terms.sum(axis=-1)

    def density_factor(self, altitude_m: Any) -> Any:
        """Return ``rho' / rho = exp(sigma g(h))`` at ``altitude_m`` [m] [1]."""
        return ops_for(altitude_m).exp(self.log_density_factor(altitude_m))

    def properties(self, altitude_m: Any) -> AtmosphereProperties:
        """Free-stream properties at ``altitude_m`` [m] (float, array or CasADi symbol)."""
        props = self.base.properties(altitude_m)
        k = self.density_factor(altitude_m)
        return props._replace(density_kg_m3=k * props.density_kg_m3,
                              pressure_Pa=k * props.pressure_Pa,
                              mean_free_path_m=props.mean_free_path_m / k)
