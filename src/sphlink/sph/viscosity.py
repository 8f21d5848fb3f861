"""Viscosity terms of the momentum equation (sph.md section 1.6).

Pair laws (scalar ``@njit(inline="always")`` functions, float32 in -> float32 out):

- :func:`artificial_viscosity`: Monaghan (1992) Pi_ab; the pair adds ``-m_b Pi_ab grad_a W_ab`` to dv_a/dt.
- :func:`laminar_viscosity`: Lo & Shao (2002) coefficient; the pair adds ``m_b * coef * v_ab`` to dv_a/dt.
- :func:`sps_stress_force`: SPS sub-particle stress term ``m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W``.

Per-particle law: :func:`sps_tau` turns the accumulated velocity-gradient sums into tau/rho^2
(Dalrymple & Rogers 2006), applied after each interaction (:func:`compute_sps_tau`).

The symmetric tensors are stored as 6 components in the order ``xx, xy, xz, yy, yz, zz``.

References:
    Monaghan, J. J. (1992). Smoothed particle hydrodynamics. Annu. Rev. Astron. Astrophys. 30, 543-574.
    doi:10.1146/annurev.aa.30.090192.002551
    Lo, E. Y. M. & Shao, S. (2002). Simulation of near-shore solitary wave mechanics by an incompressible
    SPH method. Appl. Ocean Res. 24, 275-286. doi:10.1016/S0141-1187(03)00002-6
    Dalrymple, R. A. & Rogers, B. D. (2006). Numerical modeling of water waves with the SPH method.
    Coast. Eng. 53, 141-147, eqs. (9)-(11). doi:10.1016/j.coastaleng.2005.10.004
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sphlink.sph._jit import FASTMATH, PARALLEL_MIN_LIGHT, dual_kernel

_ZERO = np.float32(0.0)
_HALF = np.float32(0.5)
_FOUR = np.float32(4.0)
_ONE = np.float32(1.0)

#: Smagorinsky constant C_s of the SPS model (Dalrymple & Rogers 2006).
SPS_SMAGORINSKY = 0.12
#: Blin constant C_I of the SPS model (Dalrymple & Rogers 2006).
SPS_BLIN = 0.0066


def sps_constants(dim: int, dp: float) -> tuple[float, float]:
    """SPS constants ``(SpsSmag, SpsBlin)`` = ``(2/3 (C_s Delta)^2, 2/3 C_I Delta^2)``, Delta = dp/sqrt(dim).

    The 2/3 factors of the model are folded in here, as in DualSPHysics (sph.md section 1.1).
    """
    delta = math.sqrt(dim * dp * dp) / dim
    return (2.0 / 3.0) * (SPS_SMAGORINSKY * delta) ** 2, (2.0 / 3.0) * SPS_BLIN * delta * delta


@njit(inline="always", fastmath=FASTMATH)
def artificial_viscosity(dot, rr2, eta2, h, alpha, cbar, rhoa, rhob):
    """Monaghan Pi_ab [m^5/(kg s^2)]: ``-alpha cbar mu_ab / rho_bar`` for approaching pairs, else 0.

    Args:
        dot: v_ab . r_ab [m^2/s].
        rr2: |r_ab|^2 [m^2].
        eta2: regularisation (0.1 h)^2 [m^2].
        h: smoothing length [m].
        alpha: artificial viscosity coefficient [-].
        cbar: sound speed of the pair, DualSPHysics uses cs0 [m/s].
        rhoa, rhob: densities [kg/m^3].
    """
    mu = h * dot / (rr2 + eta2)
    pi_ab = -alpha * cbar * mu / ((rhoa + rhob) * _HALF)
    return pi_ab if dot < _ZERO else _ZERO


@njit(inline="always", fastmath=FASTMATH)
def laminar_viscosity(rdotgrad, rr2, eta2, nu, rhoa, rhob):
    """Lo & Shao coefficient ``4 nu (r_ab . grad_a W) / ((rho_a + rho_b)(r^2 + eta^2))`` [m^3/(kg s)].

    Args:
        rdotgrad: r_ab . grad_a W_ab [1/m^dim] (negative inside the support).
        rr2, eta2: |r_ab|^2 and (0.1 h)^2 [m^2].
        nu: kinematic viscosity [m^2/s].
        rhoa, rhob: densities [kg/m^3].
    """
    return _FOUR * nu * rdotgrad / ((rr2 + eta2) * (rhoa + rhob))


@njit(inline="always", fastmath=FASTMATH)
def sps_stress_force(txx, txy, txz, tyy, tyz, tzz, frx, fry, frz):
    """Components of ``tau . grad W`` for a symmetric tensor ``tau`` (already tau_a/rho_a^2 + tau_b/rho_b^2)."""
    return (txx * frx + txy * fry + txz * frz,
            txy * frx + tyy * fry + tyz * frz,
            txz * frx + tyz * fry + tzz * frz)


@njit(inline="always", fastmath=FASTMATH)
def sps_tau(gxx, gxy, gxz, gyy, gyz, gzz, rho, spssmag, spsblin):
    """SPS stress divided by density squared, tau/rho^2, from the velocity-gradient sums.

    Args:
        gxx, gyy, gzz: diagonal velocity gradients dv_i/dx_i [1/s].
        gxy, gxz, gyz: symmetric sums, e.g. ``gxy = dv_x/dy + dv_y/dx`` [1/s].
        rho: density [kg/m^3].
        spssmag, spsblin: see :func:`sps_constants` [m^2].

    Returns:
        ``(xx, xy, xz, yy, yz, zz)`` of tau/rho^2 [m^5/(kg s^2)] (as DualSPHysics: divided by rho once).
    """
    pow1 = gxx * gxx + gyy * gyy + gzz * gzz
    prr = gxy * gxy + gxz * gxz + gyz * gyz + pow1 + pow1
    visc_sps = spssmag * math.sqrt(prr)
    div_u = gxx + gyy + gzz
    sumsps = -(visc_sps * div_u + spsblin * prr)
    two_visc = visc_sps + visc_sps
    one_rho = _ONE / rho
    return (one_rho * (two_visc * gxx + sumsps), one_rho * (visc_sps * gxy), one_rho * (visc_sps * gxz),
            one_rho * (two_visc * gyy + sumsps), one_rho * (visc_sps * gyz), one_rho * (two_visc * gzz + sumsps))


@dual_kernel(PARALLEL_MIN_LIGHT, fastmath=FASTMATH)
def compute_sps_tau(start, strain, rho, spssmag, spsblin, tau):
    """Update ``tau`` (n,6) float32 of particles ``[start, n)`` from ``strain`` (n,6) float32 and ``rho`` (n,)."""
    for i in prange(start, rho.shape[0]):
        t = sps_tau(strain[i, 0], strain[i, 1], strain[i, 2], strain[i, 3], strain[i, 4], strain[i, 5],
                    rho[i], spssmag, spsblin)
        for c in range(6):
            tau[i, c] = t[c]
