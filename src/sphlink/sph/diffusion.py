"""Density diffusion terms (``DensityDT``, sph.md section 1.7).

The term ``D_a`` is added to drho_a/dt of fluid particles only (never to floating or boundary particles):

- ``1`` Molteni & Colagrossi: :func:`molteni_diffusion`. ``D_a = 0`` for a particle with any DBC boundary
  neighbour, or with a floating neighbour whose particle mass is <= 1.2 massfluid
  (:data:`LIGHT_FLOATING_MASS_RATIO`; DualSPHysics' ``DELTA_HEAVYFLOATING``); heavier floating neighbours
  contribute with their mass.
- ``2`` Fourtakas et al.: :func:`fourtakas_diffusion` with the hydrostatic density difference
  (:func:`hydrostatic_density_difference`). Floating neighbours are skipped; any fixed/moving boundary
  neighbour makes ``D_a = 0``.
- ``3`` Fourtakas (full): as 2, but boundary neighbours are just skipped.

The "disabled" rule spans the fluid-fluid and the fluid-boundary neighbours of a particle (one flag per
particle, as DualSPHysics' separate delta array on CPU). Only ``g_z`` enters the hydrostatic correction.

References:
    Molteni, D. & Colagrossi, A. (2009). A simple procedure to improve the pressure evaluation in
    hydrodynamic context using the SPH. Comput. Phys. Commun. 180, 861-872. doi:10.1016/j.cpc.2008.12.004
    Fourtakas, G., Dominguez, J. M., Vacondio, R. & Rogers, B. D. (2019). Local uniform stencil (LUST)
    boundary condition for arbitrary 3-D boundaries in parallel smoothed particle hydrodynamics (SPH) models.
    Comput. Fluids 190, 346-361. doi:10.1016/j.compfluid.2019.06.009
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sphlink.sph._jit import FASTMATH

_ONE = np.float32(1.0)

#: Floating neighbours with particle mass <= this ratio times massfluid disable DDT 1 (DELTA_HEAVYFLOATING).
LIGHT_FLOATING_MASS_RATIO = 1.2
#: The hydrostatic correction uses a power series when |rho0 g_z dz / B| stays below this bound.
SERIES_MAX_ARGUMENT = 0.1
#: Number of terms of that power series (truncation error < 2e-8 relative at the bound, gamma = 7).
SERIES_TERMS = 6


@njit(inline="always", fastmath=FASTMATH)
def molteni_diffusion(rhoa, rhob, rdotgrad, rr2, eta2, ddt_kh, cbar, massb):
    """Molteni pair term ``delta 2h c0 (rho_a/rho_b - 1)(r_ab . grad_a W)/(r^2 + eta^2) m_b`` [kg/(m^3 s)].

    Args:
        rhoa, rhob: densities [kg/m^3].
        rdotgrad: r_ab . grad_a W_ab [1/m^dim].
        rr2, eta2: |r_ab|^2 and (0.1 h)^2 [m^2].
        ddt_kh: delta * 2h [m].
        cbar: cs0 [m/s].
        massb: neighbour mass [kg].
    """
    return ddt_kh * cbar * (rhoa / rhob - _ONE) / (rr2 + eta2) * rdotgrad * massb


@njit(inline="always", fastmath=FASTMATH)
def fourtakas_diffusion(rhoa, rhob, drho_h, rdotgrad, rr2, eta2, ddt_kh, cbar, massb):
    """Fourtakas pair term ``delta 2h c0 [(rho_b - rho_a) - rho^H_ab](-r_ab . grad_a W)/(r^2+eta^2) m_b/rho_b``.

    Args:
        rhoa, rhob: densities [kg/m^3].
        drho_h: hydrostatic density difference rho^H_ab, :func:`hydrostatic_density_difference` [kg/m^3].
        rdotgrad: r_ab . grad_a W_ab [1/m^dim].
        rr2, eta2: |r_ab|^2 and (0.1 h)^2 [m^2].
        ddt_kh: delta * 2h [m].
        cbar: cs0 [m/s].
        massb: neighbour mass [kg].
    """
    return -ddt_kh * cbar * ((rhob - rhoa) - drho_h) / (rr2 + eta2) * rdotgrad * massb / rhob


@njit(inline="always")
def hydrostatic_density_difference(drz, rhop0, ddt_gz, inv_gamma):
    """rho^H_ab = rho0 [(1 + rho0 |g_z| (z_a - z_b)/B)^(1/gamma) - 1] [kg/m^3], exact (``pow``).

    Args:
        drz: z_a - z_b [m].
        rhop0: reference density [kg/m^3].
        ddt_gz: rho0 |g_z| / B [1/m].
        inv_gamma: 1/gamma [-].
    """
    return rhop0 * ((_ONE + ddt_gz * drz) ** inv_gamma - _ONE)


def hydrostatic_series_coefficients(gamma: float) -> tuple[np.float32, ...]:
    """Coefficients c_k of ``(1+x)^(1/gamma) - 1 = sum_k c_k x^k``, k = 1..:data:`SERIES_TERMS` (float32)."""
    s = 1.0 / gamma
    coefs = []
    c = 1.0
    for k in range(1, SERIES_TERMS + 1):
        c *= (s - (k - 1)) / k
        coefs.append(np.float32(c))
    return tuple(coefs)


@njit(inline="always", fastmath=FASTMATH)
def hydrostatic_density_difference_series(drz, rhop0, ddt_gz, coefs):
    """rho^H_ab as :func:`hydrostatic_density_difference`, by its power series (vectorisable, no ``pow``).

    Valid (float32-accurate) while ``|ddt_gz drz| <= SERIES_MAX_ARGUMENT``; ``coefs`` from
    :func:`hydrostatic_series_coefficients`.
    """
    x = ddt_gz * drz
    acc = coefs[5]
    acc = acc * x + coefs[4]
    acc = acc * x + coefs[3]
    acc = acc * x + coefs[2]
    acc = acc * x + coefs[1]
    acc = acc * x + coefs[0]
    return rhop0 * acc * x
