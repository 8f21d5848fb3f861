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

* Solitary waves (``<piston_solitary>``): ``η = H sech²(k(x − ct))`` with k, c of Rayleigh (Serre 1953),
  Boussinesq (Goring 1978) or first-order KdV (:func:`solitary_wavenumber_celerity`); Goring's paddle law
  ``dX/dt = u(η(X, t))`` integrated in closed form in the wave phase (:func:`solitary_offset`,
  :func:`solitary_phase`), stroke :func:`solitary_stroke` (Boussinesq: √(16Hd/3)) and duration
  :func:`solitary_duration` ``2(3.8 + H/d)/(kc)`` (see :mod:`sphlink.waves.generation`).

Sign convention: the paddle displacement is ``+S/2 sin(ωt + φ)`` along its direction and the
elevation at the paddle (x = 0) is ``+H/2 cos(ωt + φ)``: the crest leaves when the paddle moves fastest
forward.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["GRAVITY", "wavenumber", "wavelength", "piston_transfer", "flap_transfer", "paddle_transfer",
           "madsen_second_order", "stokes2_bound_amplitude", "group_velocity", "elevation", "SOLITARY_THEORIES",
           "solitary_wavenumber_celerity", "solitary_duration", "solitary_offset", "solitary_stroke", "solitary_phase",
           "solitary_velocity"]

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


# ---------------------------------------------------------------------------------------------------- solitary waves
#: ``<piston_solitary><theory value>`` → name.
SOLITARY_THEORIES = {1: "rayleigh", 2: "boussinesq", 3: "kdv"}
_SOLITARY_TAIL = 3.8  # Goring (1978): the motion spans 2(3.8 + H/d)/(kc) [s]


def _solitary_theory(theory: int) -> int:
    if theory not in SOLITARY_THEORIES:
        raise ValueError(f"solitary theory {theory!r} must be 1 (Rayleigh), 2 (Boussinesq) or 3 (KdV)")
    return theory


def solitary_wavenumber_celerity(theory: int, height: float, depth: float, g: float = GRAVITY) -> tuple[float, float]:
    """Wavenumber k [1/m] and celerity c [m/s] of a solitary wave η = H sech²(k(x − ct)).

    * 1 Rayleigh (Serre 1953): ``k = √(3H/(4d²(d+H)))``, ``c = √(g(d+H))``;
    * 2 Boussinesq (Goring 1978): ``k = √(3H/(4d³))``, ``c = √(g(d+H))``;
    * 3 KdV (first order): ``k = √(3H/(4d³))``, ``c = √(gd)·(1 + H/(2d))``.
    """
    _solitary_theory(theory)
    if not height > 0 or not depth > 0 or not height < depth:
        raise ValueError(f"solitary wave: height {height!r} and depth {depth!r} must satisfy 0 < H < d")
    if theory == 1:
        return math.sqrt(3.0 * height / (4.0 * depth * depth * (depth + height))), math.sqrt(g * (depth + height))
    k = math.sqrt(3.0 * height / (4.0 * depth ** 3))
    if theory == 2:
        return k, math.sqrt(g * (depth + height))
    return k, math.sqrt(g * depth) * (1.0 + 0.5 * height / depth)


def solitary_duration(theory: int, height: float, depth: float, g: float = GRAVITY, coef: float = 1.0) -> float:
    """Duration [s] of the paddle motion that generates one solitary wave: ``coef · 2(3.8 + H/d)/(kc)``
    (Goring 1978; ``coef`` = ``durationcoef``)."""
    k, c = solitary_wavenumber_celerity(theory, height, depth, g)
    return coef * 2.0 * (_SOLITARY_TAIL + height / depth) / (k * c)


def _kdv_q(height: float, depth: float) -> float:
    gam = (height / depth) / (1.0 + 0.5 * height / depth)  # u/c at the crest of the first-order KdV wave
    return math.sqrt(gam / (1.0 - gam))


def solitary_offset(theory: int, theta: np.ndarray, height: float, depth: float) -> np.ndarray:
    """F(θ) = k·(X − X_c): the paddle position relative to its position X_c when the crest leaves it, as a
    function of the wave phase θ = k(c(t − t_c) − (X − X_c)) at the paddle (see :func:`solitary_phase`).

    Rayleigh and Boussinesq (paddle velocity = depth-averaged velocity u = cη/(d+η)): ``F = (H/d) tanh θ``;
    KdV (u = √(g/d) η): ``F = q atan(q tanh θ)``, ``q = √(γ/(1−γ))``, ``γ = (H/d)/(1 + H/(2d))``."""
    th = np.tanh(np.asarray(theta, float))
    if _solitary_theory(theory) == 3:
        q = _kdv_q(height, depth)
        return q * np.arctan(q * th)
    return height / depth * th


def _offset_slope(theory: int, theta: np.ndarray, height: float, depth: float) -> np.ndarray:
    s = 1.0 / np.cosh(np.clip(theta, -350.0, 350.0)) ** 2
    if theory == 3:
        gam = (height / depth) / (1.0 + 0.5 * height / depth)
        return gam * s / (1.0 - gam * s)
    return height / depth * s


def solitary_stroke(theory: int, height: float, depth: float, g: float = GRAVITY) -> float:
    """Total paddle stroke [m] of one solitary wave, 2·F(∞)/k: Boussinesq ``√(16Hd/3)``, Rayleigh
    ``√(16H(d+H)/3)``, KdV ``2q atan(q)/k``."""
    k, _ = solitary_wavenumber_celerity(theory, height, depth, g)
    return 2.0 * float(solitary_offset(theory, np.array(np.inf), height, depth)) / k


def solitary_phase(theory: int, a: np.ndarray | float, height: float, depth: float) -> np.ndarray:
    """Solve ``θ + F(θ) = a`` (a = kc(t − t_c)) for the phase θ at the moving paddle (vectorised, safeguarded
    Newton in the bracket ``[a − F(∞), a + F(∞)]``, to machine precision)."""
    a = np.atleast_1d(np.asarray(a, float)).copy()
    fmax = float(solitary_offset(theory, np.array(np.inf), height, depth))
    lo, hi = a - fmax, a + fmax
    th = a / (1.0 + float(_offset_slope(theory, np.zeros(1), height, depth)[0]))
    th = np.clip(th, lo, hi)
    for _ in range(100):
        f = th + solitary_offset(theory, th, height, depth) - a
        lo = np.where(f < 0, th, lo)
        hi = np.where(f > 0, th, hi)
        step = f / (1.0 + _offset_slope(theory, th, height, depth))
        new = th - step
        out = (new <= lo) | (new >= hi)
        new = np.where(out, 0.5 * (lo + hi), new)
        done = np.abs(new - th) <= 4.0 * np.finfo(float).eps * np.maximum(1.0, np.abs(th))
        th = new
        if np.all(done):
            break
    return th


def solitary_velocity(theory: int, eta: np.ndarray, height: float, depth: float, g: float = GRAVITY) -> np.ndarray:
    """Depth-averaged horizontal velocity [m/s] under a solitary wave of elevation η [m]: ``cη/(d+η)``
    (Rayleigh, Boussinesq: mass conservation of a permanent wave) or ``√(g/d)·η`` (KdV, first order)."""
    eta = np.asarray(eta, float)
    if _solitary_theory(theory) == 3:
        return math.sqrt(g / depth) * eta
    _, c = solitary_wavenumber_celerity(theory, height, depth, g)
    return c * eta / (depth + eta)
