"""SPH smoothing kernels: Wendland C2 and cubic spline, in 2-D and 3-D (sph.md section 1.2).

Each kernel is a pair of scalar ``@njit(inline="always")`` functions of the squared distance ``rr2``:
``*_w`` returns W(r) [1/m^dim] and ``*_fac`` returns F = (dW/dr)/r [1/m^(dim+2)], so that the gradient is
``grad_a W_ab = F * r_ab`` with ``r_ab = x_a - x_b``. Both take a :class:`KernelConstants` tuple built once by
:func:`kernel_constants`. They allocate nothing and use only float32 arithmetic when given float32, so the pair
loops (and a numba-cuda port) call them unchanged. The support is 2h; callers pass ``rr2 <= 4 h^2`` (the
functions do not test it) and ``rr2 > 0`` for the cubic F (it divides by r).

Normalisation constants are the exact analytic values (7/(4 pi h^2) and 21/(16 pi h^3) for Wendland), where
DualSPHysics uses the rounded 0.557/h^2 and 0.41778/h^3 (relative difference 8e-5 and 3e-6).

References:
    Wendland, H. (1995). Piecewise polynomial, positive definite and compactly supported radial functions of
    minimal degree. Adv. Comput. Math. 4, 389-396. doi:10.1007/BF02123482
    Monaghan, J. J. & Lattanzio, J. C. (1985). A refined particle method for astrophysical problems.
    Astron. Astrophys. 149, 135-143.
    Monaghan, J. J. (2000). SPH without a tensile instability. J. Comput. Phys. 159, 290-311, eq. (2.6).
    doi:10.1006/jcph.2000.6439
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sphlink.sph._jit import FASTMATH
from sphlink.sph.config import KernelKind

_F32 = np.float32
_ONE = np.float32(1.0)
_TWO = np.float32(2.0)
_HALF = np.float32(0.5)
_ONE_HALF = np.float32(1.5)
_THREE_QUARTERS = np.float32(0.75)
_CUBIC = int(KernelKind.CUBIC)

#: Ratio Delta p / h of the reference distance of the cubic tensile correction (Monaghan 2000).
TENSILE_DELTAP_OVER_H = 2.0 / 3.0
#: Coefficient R of the tensile correction for positive / negative pressure (Monaghan 2000, eq. 2.6).
TENSILE_EPS_POSITIVE = np.float32(0.01)
TENSILE_EPS_NEGATIVE = np.float32(-0.2)


class KernelConstants(NamedTuple):
    """Precomputed kernel constants (float32), built by :func:`kernel_constants`.

    Attributes:
        h: smoothing length [m].
        inv_h: 1/h [1/m].
        kernel_size2: (2h)^2 [m^2], squared support radius.
        awen: Wendland alpha_D [1/m^dim].
        bwenh: Wendland -5 alpha_D/h^2, so F = bwenh (1-q/2)^3 [1/m^(dim+2)].
        a2: cubic normalisation a2 [1/m^dim].
        a24: a2/4.
        c1: cubic -3 a2/h, F = (c1 q + d1 q^2)/r for q <= 1.
        d1: cubic 9 a2/(4h).
        c2: cubic -3 a2/(4h), F = c2 (2-q)^2/r for 1 < q <= 2.
        od_wdeltap: 1/W(Delta p) of the cubic tensile correction, Delta p = 2h/3.
    """

    h: np.float32
    inv_h: np.float32
    kernel_size2: np.float32
    awen: np.float32
    bwenh: np.float32
    a2: np.float32
    a24: np.float32
    c1: np.float32
    d1: np.float32
    c2: np.float32
    od_wdeltap: np.float32


def kernel_constants(dim: int, h: float) -> KernelConstants:
    """Kernel constants for dimension ``dim`` (2 or 3) and smoothing length ``h`` [m]."""
    if dim not in (2, 3):
        raise ValueError(f"dim={dim!r} is not valid; allowed values: 2, 3")
    if not h > 0:
        raise ValueError(f"h must be positive, got {h!r}")
    if dim == 2:
        awen = 7.0 / (4.0 * math.pi * h * h)
        a2 = 10.0 / (7.0 * math.pi * h * h)
    else:
        awen = 21.0 / (16.0 * math.pi * h ** 3)
        a2 = 1.0 / (math.pi * h ** 3)
    aa = a2 / h
    q = TENSILE_DELTAP_OVER_H
    wdeltap = a2 * (1.0 - 1.5 * q * q + 0.75 * q ** 3)
    return KernelConstants(
        h=_F32(h), inv_h=_F32(1.0 / h), kernel_size2=_F32(4.0 * h * h),
        awen=_F32(awen), bwenh=_F32(-5.0 * awen / (h * h)),
        a2=_F32(a2), a24=_F32(0.25 * a2), c1=_F32(-3.0 * aa), d1=_F32(9.0 * aa / 4.0),
        c2=_F32(-3.0 * aa / 4.0), od_wdeltap=_F32(1.0 / wdeltap),
    )


@njit(inline="always", fastmath=FASTMATH)
def wendland_w(rr2, kc):
    """Wendland C2 kernel W = alpha_D (1+2q)(1-q/2)^4, q = r/h [1/m^dim]; ``rr2`` = r^2 [m^2]."""
    qq = math.sqrt(rr2) * kc.inv_h
    wqq1 = _ONE - _HALF * qq
    wqq2 = wqq1 * wqq1
    return kc.awen * (qq + qq + _ONE) * wqq2 * wqq2


@njit(inline="always", fastmath=FASTMATH)
def wendland_fac(rr2, kc):
    """Wendland C2 F = (dW/dr)/r = -5 alpha_D/h^2 (1-q/2)^3 [1/m^(dim+2)]; ``rr2`` = r^2 [m^2]."""
    wqq1 = _ONE - _HALF * math.sqrt(rr2) * kc.inv_h
    return kc.bwenh * wqq1 * wqq1 * wqq1


@njit(inline="always", fastmath=FASTMATH)
def cubic_w(rr2, kc):
    """Cubic spline W = a2 (1 - 1.5q^2 + 0.75q^3) (q <= 1), a2/4 (2-q)^3 (1 < q <= 2) [1/m^dim]."""
    qq = math.sqrt(rr2) * kc.inv_h
    if qq > _ONE:
        wqq1 = _TWO - qq
        return kc.a24 * (wqq1 * wqq1 * wqq1)
    return kc.a2 * (_ONE + (_THREE_QUARTERS * qq - _ONE_HALF) * qq * qq)


@njit(inline="always", fastmath=FASTMATH)
def cubic_fac(rr2, kc):
    """Cubic spline F = (dW/dr)/r [1/m^(dim+2)]; needs ``rr2 > 0``."""
    rad = math.sqrt(rr2)
    qq = rad * kc.inv_h
    if qq > _ONE:
        wqq1 = _TWO - qq
        return kc.c2 * wqq1 * wqq1 / rad
    return (kc.c1 * qq + kc.d1 * qq * qq) / rad


@njit(inline="always", fastmath=FASTMATH)
def cubic_tensile(wab, kc, rhoa, pa, rhob, pb):
    """Monaghan (2000) tensile correction term f^4 (R_a + R_b) added to (p_a+p_b)/(rho_a rho_b) [m^5/(kg s^2)].

    ``f = W(r)/W(Delta p)`` with ``Delta p = 2h/3``; ``R = 0.01 p/rho^2`` for p > 0, else ``-0.2 p/rho^2``.
    """
    fab = wab * kc.od_wdeltap
    fab = fab * fab
    fab = fab * fab
    ra = (pa / (rhoa * rhoa)) * (TENSILE_EPS_POSITIVE if pa > 0 else TENSILE_EPS_NEGATIVE)
    rb = (pb / (rhob * rhob)) * (TENSILE_EPS_POSITIVE if pb > 0 else TENSILE_EPS_NEGATIVE)
    return fab * (ra + rb)


@njit(inline="always", fastmath=FASTMATH)
def kernel_w(kind, rr2, kc):
    """W of the kernel ``kind`` (:class:`KernelKind` value; fold it to a constant for speed)."""
    if kind == _CUBIC:
        return cubic_w(rr2, kc)
    return wendland_w(rr2, kc)


@njit(inline="always", fastmath=FASTMATH)
def kernel_fac(kind, rr2, kc):
    """F = (dW/dr)/r of the kernel ``kind`` (:class:`KernelKind` value)."""
    if kind == _CUBIC:
        return cubic_fac(rr2, kc)
    return wendland_fac(rr2, kc)
