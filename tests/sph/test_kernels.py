"""Kernel properties: normalisation, support, gradient = derivative, antisymmetry, tensile correction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit
from scipy import integrate

from sphlink.sph.config import KernelKind
from sphlink.sph.kernels import cubic_tensile, kernel_constants, kernel_fac, kernel_w

#: Normalisation tolerance: the kernel constants are stored as float32 (relative rounding 6e-8) and the
#: quadrature is adaptive with epsabs 1e-12.
NORM_TOL = 1e-6
#: F = (dW/dr)/r vs a central finite difference of W (step 1e-6 h), relative to max |dW/dr|.
DERIV_TOL = 1e-5


@njit
def _w(kind, r, kc):
    return kernel_w(kind, r * r, kc)


@njit
def _fac(kind, r, kc):
    return kernel_fac(kind, r * r, kc)


KERNELS = [KernelKind.WENDLAND, KernelKind.CUBIC]


@pytest.mark.parametrize("dim", [2, 3], ids=["dim=2", "dim=3"])
@pytest.mark.parametrize("kind", KERNELS, ids=lambda k: f"kernel={k.name.lower()}")
@pytest.mark.parametrize("h", [0.01, 0.5])
def test_kernel_integrates_to_one(kind, dim, h):
    kc = kernel_constants(dim, h)
    shell = (lambda r: 2 * math.pi * r) if dim == 2 else (lambda r: 4 * math.pi * r * r)
    total, _ = integrate.quad(lambda r: _w(int(kind), r, kc) * shell(r), 0.0, 2 * h, points=[h],
                              epsabs=1e-12, epsrel=1e-12, limit=200)
    assert abs(total - 1.0) < NORM_TOL, f"integral of W = {total}"


@pytest.mark.parametrize("dim", [2, 3], ids=["dim=2", "dim=3"])
@pytest.mark.parametrize("kind", KERNELS, ids=lambda k: f"kernel={k.name.lower()}")
def test_kernel_support_positivity_and_gradient(kind, dim):
    h = 0.02
    kc = kernel_constants(dim, h)
    k = int(kind)
    assert abs(_w(k, 2 * h, kc)) < 1e-9 * _w(k, 0.0, kc)
    assert abs(_fac(k, 2 * h, kc)) < 1e-9 * abs(_fac(k, 0.5 * h, kc))
    r = np.linspace(0.05, 1.95, 39) * h
    w = np.array([_w(k, x, kc) for x in r])
    fac = np.array([_fac(k, x, kc) for x in r])
    assert np.all(w > 0) and np.all(fac < 0) and np.all(np.diff(w) < 0)
    eps = 1e-6 * h
    dwdr = np.array([(_w(k, x + eps, kc) - _w(k, x - eps, kc)) / (2 * eps) for x in r])
    np.testing.assert_allclose(fac * r, dwdr, rtol=0, atol=DERIV_TOL * np.abs(dwdr).max())


@pytest.mark.parametrize("kind", KERNELS, ids=lambda k: f"kernel={k.name.lower()}")
def test_gradient_antisymmetric(kind):
    """grad_a W_ab = F(r) r_ab = -grad_b W_ba for random pairs (F depends on r only)."""
    kc = kernel_constants(3, 0.1)
    rng = np.random.default_rng(0)
    for _ in range(20):
        xa, xb = rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.1, 0.1, 3)
        rab, rba = xa - xb, xb - xa
        ga = _fac(int(kind), np.linalg.norm(rab), kc) * rab
        gb = _fac(int(kind), np.linalg.norm(rba), kc) * rba
        np.testing.assert_array_equal(ga, -gb)


def test_wendland_values_by_hand():
    """W(0) = alpha_D, W(h) = alpha_D * 3 * (1/2)^4, F(h) = -5 alpha_D/h^2 (1/2)^3 in 3-D, h = 1."""
    kc = kernel_constants(3, 1.0)
    ad = 21.0 / (16.0 * math.pi)
    assert _w(2, 0.0, kc) == pytest.approx(ad, rel=1e-7)
    assert _w(2, 1.0, kc) == pytest.approx(ad * 3 / 16, rel=1e-7)
    assert _fac(2, 1.0, kc) == pytest.approx(-5 * ad / 8, rel=1e-7)


@njit
def _tensile(r, kc, rhoa, pa, rhob, pb):
    return cubic_tensile(kernel_w(1, r * r, kc), kc, rhoa, pa, rhob, pb)


def test_cubic_tensile_correction_by_hand():
    """f^4 (R_a + R_b), f = W(r)/W(2h/3); R = 0.01 p/rho^2 (p > 0) or -0.2 p/rho^2 (p < 0)."""
    h = 0.1
    kc = kernel_constants(2, h)
    a2 = 10.0 / (7.0 * math.pi * h * h)
    wdp = a2 * (1 - 1.5 * (2 / 3) ** 2 + 0.75 * (2 / 3) ** 3)
    r = 0.5 * h
    w = a2 * (1 - 1.5 * 0.25 + 0.75 * 0.125)
    expect = (w / wdp) ** 4 * (0.01 * 2000.0 / 1000.0 ** 2 + (-0.2) * (-500.0) / 1010.0 ** 2)
    got = _tensile(np.float32(r), kc, np.float32(1000.0), np.float32(2000.0), np.float32(1010.0),
                   np.float32(-500.0))
    assert got == pytest.approx(expect, rel=1e-5)
    # At r = 2h/3 the factor f is 1.
    got = _tensile(np.float32(2 * h / 3), kc, np.float32(1000.0), np.float32(1000.0), np.float32(1000.0),
                   np.float32(1000.0))
    assert got == pytest.approx(2 * 0.01 * 1000.0 / 1e6, rel=1e-5)
