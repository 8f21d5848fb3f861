"""Linear and second-order wavemaker theory (the formulas of sphlink's wave generation, in one place).

Notation: ``g`` gravity [m/s²], ``d`` still-water depth [m], ``T`` period [s], ``ω = 2π/T`` [rad/s],
``k`` wavenumber [rad/m], ``H`` wave height [m], ``S`` paddle stroke (peak-to-peak displacement; for a
flap, measured at the still-water level) [m].

* Dispersion relation ``ω² = g k tanh(k d)``: :func:`wavenumber` solves ``x tanh x = ω²d/g`` for
  ``x = kd`` by Newton's method from Fenton & McKee's (1990) explicit approximation; 2–4 iterations
  reach machine precision.
* Biesel transfer functions (Biesel & Suquet 1951; Dean & Dalrymple 1991, §6.2): the general form
  ``H/S = 4 sinh(kd) / (sinh 2kd + 2kd) · k ∫ X(z)/S cosh k(d+z) dz`` for a paddle whose stroke
  profile is ``X(z)``, which gives

  - piston: ``H/S = 2(cosh 2kd − 1)/(sinh 2kd + 2kd)``;
  - flap hinged at ``l`` above the bottom (``l < 0``: below the bottom, the flap spans the whole depth):
    ``H/S = 4 sinh(kd)/(sinh 2kd + 2kd) · [sinh kd − (cosh kd − cosh k·max(l, 0))/(k(d − l))]``,
    which for ``l = 0`` is Dean & Dalrymple's ``4 (sinh kd/kd) (kd sinh kd − cosh kd + 1)/(sinh 2kd + 2kd)``.
* Second order (Madsen 1971, in the form of Altomare et al. 2017, Coastal Eng. 127, eq. 4): a piston
  moving as ``X(t) = S/2 sin(ωt + φ)`` also radiates a spurious *free* second harmonic; adding
  ``X₂(t) = H²/(32 d) · (3 cosh kd / sinh³ kd − 2/m₁) sin(2ωt + 2φ)`` with ``m₁ = H/S`` (piston) cancels
  it, so the paddle generates a Stokes second-order wave
  ``η = H/2 cos θ + H²k/16 · cosh kd (2 + cosh 2kd)/sinh³ kd · cos 2θ``, ``θ = ωt − kx + φ``.

Sign convention: the paddle displacement is ``+S/2 sin(ωt + φ)`` along its direction and the
elevation at the paddle (x = 0) is ``+H/2 cos(ωt + φ)``: the crest leaves when the paddle moves fastest
forward.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["GRAVITY", "wavenumber", "wavelength", "piston_transfer", "flap_transfer", "paddle_transfer",
           "madsen_second_order", "stokes2_bound_amplitude", "group_velocity", "elevation"]

GRAVITY = 9.81  #: default gravity [m/s²] (the case's |gravity| is used when a case is run)

_NEWTON_MAX = 50


def _kd_of(y: float) -> float:
    """Solve ``x tanh x = y`` (y = ω²d/g > 0) for x = kd to machine precision."""
    if not y > 0 or not math.isfinite(y):
        raise ValueError(f"ω²d/g = {y!r} must be a positive finite number")
    # Fenton & McKee (1990): kd ≈ y (coth y^{3/4})^{2/3}, within 1.7 % everywhere.
    x = y * (1.0 / math.tanh(y ** 0.75)) ** (2.0 / 3.0)
    for _ in range(_NEWTON_MAX):
        th = math.tanh(x)
        f = x * th - y
        fp = th + x * (1.0 - th * th)
        dx = f / fp
        x -= dx
        if abs(dx) <= 4.0 * np.finfo(float).eps * x:
            break
    return x


def wavenumber(period: float, depth: float, g: float = GRAVITY) -> float:
    """Wavenumber k [rad/m] of the linear dispersion relation ω² = g k tanh(kd), ω = 2π/period."""
    if not period > 0 or not depth > 0 or not g > 0:
        raise ValueError(f"period ({period!r}), depth ({depth!r}) and g ({g!r}) must be > 0")
    w = 2.0 * math.pi / period
    return _kd_of(w * w * depth / g) / depth


def wavelength(period: float, depth: float, g: float = GRAVITY) -> float:
    """Wave length L = 2π/k [m] (GenCase's ``wavelength(g, depth, period)`` expression function)."""
    return 2.0 * math.pi / wavenumber(period, depth, g)


def group_velocity(period: float, depth: float, g: float = GRAVITY) -> float:
    """Group velocity c_g = c/2 · (1 + 2kd/sinh 2kd) [m/s]."""
    k = wavenumber(period, depth, g)
    kd = k * depth
    c = 2.0 * math.pi / period / k
    return 0.5 * c * (1.0 + (2.0 * kd / math.sinh(2.0 * kd) if kd < 350 else 0.0))


def piston_transfer(kd: float | np.ndarray) -> float | np.ndarray:
    """Biesel's piston transfer function H/S = 2(cosh 2kd − 1)/(sinh 2kd + 2kd) (dimensionless)."""
    x = np.asarray(kd, float)
    # 2(cosh 2x − 1) = 4 sinh² x; written as 2 tanh x / (1 + x/(sinh x cosh x)) to stay finite for large x.
    sc = np.sinh(np.minimum(x, 350.0)) * np.cosh(np.minimum(x, 350.0))
    out = 2.0 * np.tanh(x) / (1.0 + x / sc)
    return float(out) if np.ndim(kd) == 0 else out


def flap_transfer(kd: float | np.ndarray, hinge: float = 0.0) -> float | np.ndarray:
    """Flap transfer function H/S, S = stroke at the still-water level (dimensionless).

    Args:
        kd: k·d.
        hinge: hinge height above the bottom as a fraction of the depth, l/d (< 1; negative: below the
            bottom; DualSPHysics' ``variabledraft``/depth).
    """
    if not hinge < 1.0:
        raise ValueError(f"hinge height l/d = {hinge!r} must be < 1 (below the still-water level)")
    x = np.asarray(kd, float)
    xl = x * max(hinge, 0.0)
    span = x * (1.0 - hinge)  # k (d − l)
    xs = np.minimum(x, 350.0)
    # 4 sinh x /(sinh 2x + 2x) · [sinh x − (cosh x − cosh xl)/span], rearranged to avoid overflow
    sh, ch = np.sinh(xs), np.cosh(xs)
    bracket = 1.0 - (ch - np.cosh(np.minimum(xl, 350.0))) / (span * sh)
    out = 4.0 * sh * sh * bracket / (2.0 * sh * ch + 2.0 * x)
    return float(out) if np.ndim(kd) == 0 else out


def paddle_transfer(kind: str, kd: float | np.ndarray, hinge: float = 0.0) -> float | np.ndarray:
    """H/S of a ``"piston"`` or a ``"flap"`` (see :func:`piston_transfer`, :func:`flap_transfer`)."""
    if kind == "piston":
        return piston_transfer(kd)
    if kind == "flap":
        return flap_transfer(kd, hinge)
    raise ValueError(f"unknown paddle kind {kind!r}")


def madsen_second_order(height: float, period: float, depth: float, g: float = GRAVITY) -> float:
    """Amplitude [m] of Madsen's (1971) second-harmonic piston displacement, ``X₂ = A₂ sin(2ωt + 2φ)``.

    ``A₂ = H²/(32 d) · (3 cosh kd / sinh³ kd − 2/m₁)``, m₁ = piston H/S.
    """
    kd = wavenumber(period, depth, g) * depth
    m1 = piston_transfer(kd)
    return height * height / (32.0 * depth) * (3.0 * math.cosh(kd) / math.sinh(kd) ** 3 - 2.0 / m1)


def stokes2_bound_amplitude(height: float, period: float, depth: float, g: float = GRAVITY) -> float:
    """Amplitude [m] of the bound second harmonic of a Stokes second-order wave.

    ``a₂ = H²k/16 · cosh kd (2 + cosh 2kd)/sinh³ kd`` (Dean & Dalrymple 1991, eq. 11.42).
    """
    k = wavenumber(period, depth, g)
    kd = k * depth
    return height * height * k / 16.0 * math.cosh(kd) * (2.0 + math.cosh(2.0 * kd)) / math.sinh(kd) ** 3


def elevation(t: np.ndarray | float, x: float, height: float, period: float, depth: float, phase: float = 0.0,
              order: int = 1, g: float = GRAVITY) -> np.ndarray:
    """Free-surface elevation [m] of the regular wave at distance ``x`` [m] from the paddle, time ``t`` [s].

    ``phase`` φ [rad]; ``order`` 1 (linear) or 2 (Stokes second order, the wave a Madsen-corrected piston
    generates). No ramp: the wave is the fully developed one.
    """
    k = wavenumber(period, depth, g)
    w = 2.0 * math.pi / period
    th = w * np.asarray(t, float) - k * x + phase
    eta = 0.5 * height * np.cos(th)
    if order == 2:
        eta = eta + stokes2_bound_amplitude(height, period, depth, g) * np.cos(2.0 * th)
    elif order != 1:
        raise ValueError(f"order must be 1 or 2, got {order!r}")
    return eta
