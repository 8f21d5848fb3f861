"""Boundary density of floating bodies: pressure extrapolated from the fluid (Adami et al. 2012).

Why. With DualSPHysics' DBC (sph.md section 1.8) the density of a floating particle evolves by the continuity
equation and is clamped at rho0. Nothing pulls it back to the local fluid pressure: the impact of the release
and every heave cycle ratchet it up (measured: the bottom particles of a 2-D box of specific gravity 0.5 carry
2-5 times the hydrostatic pressure after 3 s), so the body pushes the fluid away and floats about half a
particle spacing too high — a draft error of 8-11 % at H/dp = 11, which no amount of settling removes.

What. Before every interaction the density of each floating particle ``w`` is set from the pressure of its
fluid neighbours ``f`` (kernel support 2h), extrapolated to the particle's position with the momentum balance
of the fluid in between (Adami, Hu & Adams 2012, eq. 27):

    p_w = ( sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf,

``g`` the gravity vector and ``a_w`` the particle's rigid-body acceleration (given by the floating hook).
``p_w`` is clamped at 0 (as DBC's ``rho >= rho0``) and turned into a density with the inverse Tait equation; a
particle with no fluid neighbour gets ``rho0``. The forces then use the ordinary symmetric pressure term, so
the fluid meets the body at the lattice spacing and the buoyancy is that of the body's particle volume.

Reference:
    Adami, S., Hu, X. Y. & Adams, N. A. (2012). A generalized wall boundary condition for smoothed particle
    hydrodynamics. J. Comput. Phys. 231, 7057-7075. doi:10.1016/j.jcp.2012.05.005
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from sphlink.sph._jit import FASTMATH
from sphlink.sph.cells import cell_search_box
from sphlink.sph.config import ParticleKind
from sphlink.sph.eos import tait_density, tait_pressure
from sphlink.sph.kernels import kernel_w

_FLOATING = int(ParticleKind.FLOATING)
_FLUID = int(ParticleKind.FLUID)


@njit(inline="always", fastmath=FASTMATH)
def extrapolated_wall_pressure(sum_w, sum_pw, srx, sry, srz, gx, gy, gz, ax, ay, az):
    """Adami's wall pressure [Pa] from the kernel sums ``sum W``, ``sum p W`` and ``sum rho (x_w - x_f) W``,
    gravity ``g`` and wall acceleration ``a`` [m/s^2]; clamped at 0."""
    p = (sum_pw + (gx - ax) * srx + (gy - ay) * sry + (gz - az) * srz) / sum_w
    return max(p, 0.0)


@njit(inline="always", fastmath=FASTMATH)
def extrapolate_floating_at(i, pos, rho, ptype, wall_ace, cell, begin_f, ncx, ncy, ncz, srange, kind, kc,
                            gx, gy, gz, rhop0, b, gamma):
    """Set ``rho[i]`` of floating particle ``i`` to the density of Adami's extrapolated pressure from its fluid
    neighbours (module docstring), or to ``rhop0`` without any. The per-particle step of
    :func:`extrapolate_floating_density`, shared with the GPU kernel (``sphlink.sph.gpu.kernels``)."""
    x0, x1, y0, y1, z0, z1 = cell_search_box(cell[i], ncx, ncy, ncz, srange)
    size2 = kc.kernel_size2
    sum_w = 0.0
    sum_pw = 0.0
    srx = 0.0
    sry = 0.0
    srz = 0.0
    for zz in range(z0, z1 + 1):
        for yy in range(y0, y1 + 1):
            row = ncx * (yy + ncy * zz)
            for j in range(begin_f[row + x0], begin_f[row + x1 + 1]):
                if ptype[j] != _FLUID:
                    continue
                dx = pos[i, 0] - pos[j, 0]
                dy = pos[i, 1] - pos[j, 1]
                dz = pos[i, 2] - pos[j, 2]
                rr2 = dx * dx + dy * dy + dz * dz
                if rr2 > size2:
                    continue
                w = np.float64(kernel_w(kind, np.float32(rr2), kc))
                rj = np.float64(rho[j])
                sum_w += w
                sum_pw += tait_pressure(rj, rhop0, b, gamma) * w
                srx += rj * dx * w
                sry += rj * dy * w
                srz += rj * dz * w
    if sum_w > 0.0:
        p = extrapolated_wall_pressure(sum_w, sum_pw, srx, sry, srz, gx, gy, gz,
                                       wall_ace[i, 0], wall_ace[i, 1], wall_ace[i, 2])
        rho[i] = np.float32(tait_density(p, rhop0, b, gamma))
    else:
        rho[i] = np.float32(rhop0)


@njit(parallel=True, cache=True, fastmath=FASTMATH)
def extrapolate_floating_density(nb, n, pos, rho, ptype, wall_ace, cell, begin_f, ncx, ncy, ncz, srange, kind, kc,
                                 gravity, rhop0, b, gamma):
    """Overwrite ``rho`` of the floating particles in ``[nb, n)`` with the density of Adami's extrapolated
    pressure (module docstring). ``wall_ace`` (n,3) float32: rigid-body acceleration of each particle [m/s^2]."""
    gx, gy, gz = gravity[0], gravity[1], gravity[2]
    for i in prange(nb, n):
        if ptype[i] == _FLOATING:
            extrapolate_floating_at(i, pos, rho, ptype, wall_ace, cell, begin_f, ncx, ncy, ncz, srange, kind, kc,
                                    gx, gy, gz, rhop0, b, gamma)
