"""Tait equation of state (sph.md section 1.3).

``p = B ((rho/rho0)^gamma - 1)`` with ``B = cs0^2 rho0 / gamma``. The pressure of every particle (fluid,
boundary, floating) is computed once per interaction from its current density (:func:`compute_pressure`).
It is evaluated in float64 and stored as float32: DualSPHysics evaluates it in float32, where
``(rho/rho0)^7 - 1`` loses about four digits for the near-hydrostatic densities of a tank at rest.

References:
    Monaghan, J. J. (1994). Simulating free surface flows with SPH. J. Comput. Phys. 110, 399-406.
    doi:10.1006/jcph.1994.1034
    Batchelor, G. K. (1967). An Introduction to Fluid Dynamics. Cambridge University Press (Tait equation).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(inline="always")
def tait_pressure(rho, rhop0, b, gamma):
    """Pressure [Pa] of density ``rho`` [kg/m^3]: ``b ((rho/rhop0)^gamma - 1)``."""
    return b * ((rho / rhop0) ** gamma - 1.0)


@njit(inline="always")
def tait_density(p, rhop0, b, gamma):
    """Density [kg/m^3] of pressure ``p`` [Pa] (inverse of :func:`tait_pressure`)."""
    return rhop0 * (1.0 + p / b) ** (1.0 / gamma)


@njit(parallel=True, cache=True)
def compute_pressure(rho, rhop0, b, gamma, press):
    """Fill ``press`` (n,) float32 [Pa] from ``rho`` (n,) float32 [kg/m^3] with :func:`tait_pressure`."""
    for i in prange(rho.shape[0]):
        press[i] = np.float32(tait_pressure(np.float64(rho[i]), rhop0, b, gamma))
