"""Wavemaker theory against published values and independent derivations, shallow to deep water."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphlink.waves import theory

KD_RANGE = np.geomspace(0.05, 8.0, 25)  # shallow (kd < π/10) to deep (kd > π) water


@pytest.mark.parametrize("y", np.geomspace(1e-4, 50.0, 30))
def test_dispersion_machine_precision(y):
    kd = theory._kd_of(y)
    # relative residual of x tanh x = y at the level of floating-point rounding
    assert abs(kd * math.tanh(kd) - y) <= 8 * np.finfo(float).eps * y
    # Fenton & McKee (1990), "On calculating the lengths of water waves", Coastal Eng. 14: explicit
    # approximation kd ≈ y coth(y^{3/4})^{2/3}, maximum relative error 1.7 %
    fm = y * (1 / math.tanh(y ** 0.75)) ** (2 / 3)
    assert abs(fm / kd - 1) < 0.017


@pytest.mark.parametrize(("d_over_l0", "d_over_l", "tanh_kd"), [(0.1, 0.1410, 0.7093), (0.5, 0.5018, 0.9964)])
def test_dispersion_table(d_over_l0, d_over_l, tanh_kd):
    """Shore Protection Manual (USACE 1984), Table C-1 (4-digit values of d/L and tanh(2πd/L) vs d/L0)."""
    period, g = 2.0, 9.81
    l0 = g * period ** 2 / (2 * math.pi)
    depth = d_over_l0 * l0
    k = theory.wavenumber(period, depth, g)
    assert depth * k / (2 * math.pi) == pytest.approx(d_over_l, abs=6e-5)
    assert math.tanh(k * depth) == pytest.approx(tanh_kd, abs=6e-5)
    assert theory.wavelength(period, depth, g) == pytest.approx(depth / d_over_l, rel=5e-4)


def test_dispersion_limits():
    g = 9.81
    # shallow water: c → √(gd); deep water: L → gT²/2π
    assert 2 * math.pi / theory.wavenumber(200.0, 0.5, g) / 200.0 == pytest.approx(math.sqrt(g * 0.5), rel=1e-5)
    assert theory.wavelength(1.0, 100.0, g) == pytest.approx(g / (2 * math.pi), rel=1e-12)
    with pytest.raises(ValueError):
        theory.wavenumber(-1.0, 1.0)


def _general_transfer(kd: float, profile) -> float:
    """H/S = 4 sinh kd/(sinh 2kd + 2kd) · k ∫_{-d}^{0} X(z)/S cosh k(d+z) dz, by quadrature (d = 1)."""
    integral, _ = quad(lambda z: profile(z) * math.cosh(kd * (1 + z)), -1.0, 0.0, limit=200)
    return 4 * math.sinh(kd) / (math.sinh(2 * kd) + 2 * kd) * kd * integral


@pytest.mark.parametrize("kd", KD_RANGE)
def test_piston_transfer(kd):
    # Biesel: H/S = 2(cosh 2kd − 1)/(sinh 2kd + 2kd) (Dean & Dalrymple 1991, eq. 6.22)
    ref = 2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd)
    assert theory.piston_transfer(kd) == pytest.approx(ref, rel=1e-12)
    assert theory.piston_transfer(kd) == pytest.approx(_general_transfer(kd, lambda z: 1.0), rel=1e-9)


@pytest.mark.parametrize("kd", KD_RANGE)
@pytest.mark.parametrize("hinge", [-0.5, 0.0, 0.3])
def test_flap_transfer(kd, hinge):
    # flap hinged at l = hinge·d above the bottom: X(z) = S (z + d − l)/(d − l) above the hinge
    prof = lambda z: max(0.0, (z + 1 - hinge) / (1 - hinge))  # noqa: E731
    assert theory.flap_transfer(kd, hinge) == pytest.approx(_general_transfer(kd, prof), rel=1e-8)
    if hinge == 0.0:  # Dean & Dalrymple (1991), eq. 6.23
        ref = 4 * math.sinh(kd) / kd * (kd * math.sinh(kd) - math.cosh(kd) + 1) / (math.sinh(2 * kd) + 2 * kd)
        assert theory.flap_transfer(kd) == pytest.approx(ref, rel=1e-12)


def test_transfer_limits():
    # Dean & Dalrymple (1991) §6.2: shallow water piston H/S → kd, flap → kd/2; deep water both → 2
    assert theory.piston_transfer(1e-3) == pytest.approx(1e-3, rel=1e-6)
    assert theory.flap_transfer(1e-3) == pytest.approx(0.5e-3, rel=1e-3)
    assert theory.piston_transfer(30.0) == pytest.approx(2.0, rel=1e-12)
    assert theory.flap_transfer(300.0) == pytest.approx(2.0, rel=1e-2)
    assert np.all(np.diff(theory.piston_transfer(KD_RANGE)) > 0)
    with pytest.raises(ValueError):
        theory.flap_transfer(1.0, 1.0)


def test_madsen_second_order():
    g, h = 9.81, 0.04
    # published form (Madsen 1971; Altomare et al. 2017, eq. 4): A2 = H²/(32d)(3 cosh kd / sinh³ kd − 2/m1)
    for period, depth in [(2.0, 0.66), (1.4, 0.25), (10.0, 2.0), (1.0, 3.0)]:
        kd = theory.wavenumber(period, depth, g) * depth
        m1 = 2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd)
        ref = h * h / (32 * depth) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / m1)
        assert theory.madsen_second_order(h, period, depth, g) == pytest.approx(ref, rel=1e-12)
    # shallow water: the correction is the stroke that makes the bound Stokes harmonic 3H²/(16 k² d³)
    # through the shallow-water transfer H/S = 2kd at 2ω: A2 → 3H²/(32 d (kd)³)
    depth, period = 0.1, 40.0
    kd = theory.wavenumber(period, depth, g) * depth
    a_bound = theory.stokes2_bound_amplitude(h, period, depth, g)
    assert a_bound == pytest.approx(3 * h * h / (16 * depth * kd ** 2), rel=2e-3)
    assert theory.madsen_second_order(h, period, depth, g) == pytest.approx(a_bound / (2 * kd), rel=5e-3)


def test_stokes_second_order_limits():
    g, h = 9.81, 0.1
    # deep water: bound second harmonic k a²/2 = k H²/8 (Dean & Dalrymple 1991, §11.3)
    k = theory.wavenumber(1.0, 50.0, g)
    assert theory.stokes2_bound_amplitude(h, 1.0, 50.0, g) == pytest.approx(k * h * h / 8, rel=1e-9)
    eta = theory.elevation(np.array([0.0]), 0.0, h, 1.0, 50.0, order=2, g=g)
    assert eta[0] == pytest.approx(h / 2 + k * h * h / 8, rel=1e-9)
    with pytest.raises(ValueError):
        theory.elevation(0.0, 0.0, h, 1.0, 1.0, order=3)


def test_group_velocity():
    g = 9.81
    # deep: c/2, shallow: c
    assert theory.group_velocity(1.0, 50.0, g) == pytest.approx(0.5 * g / (2 * math.pi), rel=1e-9)
    assert theory.group_velocity(300.0, 0.5, g) == pytest.approx(math.sqrt(g * 0.5), rel=1e-4)
