"""Contact laws between bodies: materials, Chrono's combination rules, the NSC mapping and the SMC Hertz law.

Materials (spec coupling.md §2.1): ``Kfric`` μ, ``Restitution_Coefficient`` e, and for SMC ``Young_Modulus`` E
[Pa] and ``PoissonRatio`` ν. A pair combines as Chrono does (§2.2): μ = min(μ1, μ2), e = min(e1, e2) — except
that a body with ``imposefric`` imposes its own μ on every contact it is in (both impose: the smaller);
E_eff = 1/((1−ν1²)/E1 + (1−ν2²)/E2), G_eff = 1/(2(2−ν1)(1+ν1)/E1 + 2(2−ν2)(1+ν2)/E2).

NSC (non-smooth contacts, here MuJoCo's soft constraint contacts). MuJoCo makes every contact a
spring–damper in acceleration space, ``a_ref = −b·v − k·x`` (mass-independent), solved as a complementarity
problem with a Coulomb cone. sphlink sets k and b directly (negative ``solref``) and keeps the impedance at a
constant 0.99, so that each contact is a linear spring–damper of natural frequency ω = √k and damping ratio
ζ = b/(2ω) whose force cannot pull. Such a contact returns a body with the restitution

    e(ζ) = −exp(−ζθ/√(1−ζ²))·(cos θ − ζ/√(1−ζ²)·sin θ),  θ = π − atan2(2ζ√(1−ζ²), 1 − 2ζ²),

(θ = ω_d·t at the instant the force reaches zero, before the overlap closes; for small ζ this is the familiar
e = exp(−πζ/√(1−ζ²))); :func:`damping_ratio` inverts it. The stiffness is tied to the time step: ω = π/(N·dt)
with N = :data:`NSC_STEPS_PER_CONTACT` steps per contact, so a contact is always resolved in time; the overlap
at an impact at speed v is v/ω (N·dt·v/π) and the static sag g/ω². Restitution therefore holds at any speed
(Chrono's minimum bounce speed 0.05 m/s, below which it makes impacts plastic, is not reproduced).

SMC (smooth contacts): the Hertz law of Chrono's ``ChSystemSMC`` with material properties (§2.2), computed by
sphlink: with δ the overlap, R the effective radius (1 m, as DualSPHysics sets it), m_eff = m1·m2/(m1 + m2),
Sn = 2·E_eff·√(Rδ), St = 8·G_eff·√(Rδ), kn = (2/3)·Sn, kt = St, β = ln e/√(ln²e + π²),
gn = −2√(5/6)·β·√(Sn·m_eff), gt = −2√(5/6)·β·√(St·m_eff); normal force Fn = kn·δ − gn·vn (vn < 0 closing;
Fn < 0 → no force), tangential force min(kt·|vt|·Δt + gt·|vt|, μ·Fn) against the tangential slip velocity vt
(Chrono's one-step tangential displacement δt = |vt|·Δt), none below the slip threshold 1e-4 m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Material", "ContactSettings", "ContactError", "combine", "restitution_of_damping", "damping_ratio",
           "nsc_stiffness", "hertz_forces", "NSC_STEPS_PER_CONTACT", "SLIP_VELOCITY", "effective_moduli"]

#: Steps of the time step per NSC contact (half a period of the contact spring): ω = π/(N·dt).
NSC_STEPS_PER_CONTACT = 12
#: Chrono's slip-velocity threshold (m/s): no tangential SMC force below it.
SLIP_VELOCITY = 1e-4


class ContactError(ValueError):
    """Contact settings or materials that cannot be used."""


@dataclass(frozen=True)
class ContactSettings:
    """``<collision>`` of a case: ``method`` "NSC" or "SMC"; ``thickness`` r = distancedp·dp [m];
    ``effective_radius`` R of the Hertz law [m]; ``vtk`` path of the collision geometry written at configure
    time (None = not written)."""

    method: str = "NSC"
    distancedp: float = 0.5
    dp: float = 0.0
    effective_radius: float = 1.0
    vtk: str | None = None

    def __post_init__(self) -> None:
        if self.method not in ("NSC", "SMC"):
            raise ContactError(f"contact method {self.method!r} is not NSC (0) or SMC (1)")

    @property
    def thickness(self) -> float:
        return self.distancedp * self.dp


@dataclass(frozen=True)
class Material:
    """Contact material of one body: friction μ, restitution e, Young's modulus E [Pa], Poisson's ratio ν."""

    kfric: float
    restitution: float
    young: float | None = None
    poisson: float | None = None
    imposefric: bool = False

    @classmethod
    def from_properties(cls, values: dict[str, Any] | None, imposefric: bool = False, body: str = "?",
                        smc: bool = False) -> Material:
        """From a case property dict (``Kfric``, ``Restitution_Coefficient``, ``Young_Modulus``,
        ``PoissonRatio``); missing values raise a :class:`ContactError` naming the body."""
        values = values or {}
        need = ["Kfric", "Restitution_Coefficient"] + (["Young_Modulus", "PoissonRatio"] if smc else [])
        for key in need:
            v = values.get(key)
            if not isinstance(v, (int, float)) or not math.isfinite(float(v)):
                raise ContactError(f"body {body!r}: Value of {key} is invalid (its material has no {key})")
        mu = float(values["Kfric"])
        e = float(values["Restitution_Coefficient"])
        if mu < 0:
            raise ContactError(f"body {body!r}: Kfric={mu:g} must be >= 0")
        if not 0 <= e <= 1:
            raise ContactError(f"body {body!r}: Restitution_Coefficient={e:g} must be in [0, 1]")
        young = float(values["Young_Modulus"]) if "Young_Modulus" in values else None
        nu = float(values["PoissonRatio"]) if "PoissonRatio" in values else None
        if smc and not (young > 0 and -1 < nu < 0.5):  # type: ignore[operator]
            raise ContactError(f"body {body!r}: Young_Modulus={young:g} must be > 0 and PoissonRatio={nu:g} in "
                               "(-1, 0.5)")
        return cls(mu, e, young, nu, bool(imposefric))


def combine(a: Material, b: Material) -> tuple[float, float]:
    """Friction and restitution of a pair (Chrono's min rule; ``imposefric`` wins, both imposing → min)."""
    if a.imposefric and not b.imposefric:
        mu = a.kfric
    elif b.imposefric and not a.imposefric:
        mu = b.kfric
    else:
        mu = min(a.kfric, b.kfric)
    return mu, min(a.restitution, b.restitution)


def effective_moduli(a: Material, b: Material) -> tuple[float, float]:
    """E_eff and G_eff [Pa] of a pair (Chrono's SMC composition)."""
    assert a.young and b.young and a.poisson is not None and b.poisson is not None
    e_eff = 1.0 / ((1 - a.poisson ** 2) / a.young + (1 - b.poisson ** 2) / b.young)
    g_eff = 1.0 / (2 * (2 - a.poisson) * (1 + a.poisson) / a.young + 2 * (2 - b.poisson) * (1 + b.poisson) / b.young)
    return e_eff, g_eff


# --------------------------------------------------------------------------- NSC
def restitution_of_damping(zeta: float) -> float:
    """Restitution of a linear spring–damper contact that cannot pull (see the module docstring)."""
    if zeta <= 0:
        return 1.0
    s = math.sqrt(1.0 - zeta * zeta)
    theta = math.pi - math.atan2(2 * zeta * s, 1 - 2 * zeta * zeta)
    return -math.exp(-zeta * theta / s) * (math.cos(theta) - zeta / s * math.sin(theta))


#: Largest damping ratio used: a contact that cannot pull returns at least e ≈ 0.14 below critical damping;
#: smaller restitutions get this ζ (and e ≈ 0.14).
ZETA_MAX = 0.98


def damping_ratio(e: float) -> float:
    """Damping ratio ζ whose contact gives restitution ``e`` (bisection on :func:`restitution_of_damping`)."""
    if e >= 1.0:
        return 0.0
    if e <= restitution_of_damping(ZETA_MAX):
        return ZETA_MAX
    lo, hi = 0.0, ZETA_MAX
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if restitution_of_damping(mid) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def nsc_stiffness(dt: float, zeta: np.ndarray | float) -> tuple[float, np.ndarray]:
    """Stiffness k = ω² [1/s²] and damping b = 2ζω [1/s] (per unit mass) of the NSC contacts at step ``dt``."""
    omega = math.pi / (NSC_STEPS_PER_CONTACT * dt)
    return omega * omega, 2.0 * np.asarray(zeta, float) * omega


# --------------------------------------------------------------------------- SMC
def hertz_forces(delta: np.ndarray, vn: np.ndarray, vt: np.ndarray, e_eff: np.ndarray, g_eff: np.ndarray,
                 restitution: np.ndarray, mu: np.ndarray, m_eff: np.ndarray, radius: float,
                 dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Hertz contact forces of Chrono's SMC law (module docstring), vectorised over contacts.

    Args:
        delta: overlaps (C,) [m] (> 0 in contact); vn: normal relative velocities (C,) [m/s] (< 0 closing);
        vt: tangential relative velocities (C, 3) [m/s] (body 2 relative to body 1); e_eff, g_eff (C,) [Pa];
        restitution, mu (C,); m_eff (C,) [kg]; radius: effective radius R [m]; dt: step [s].
    Returns:
        Normal force magnitudes Fn (C,) [N] (pushing body 2 along the normal) and tangential forces on body 2
        (C, 3) [N].
    """
    d = np.maximum(delta, 0.0)
    sq = np.sqrt(radius * d)
    sn = 2.0 * e_eff * sq
    st = 8.0 * g_eff * sq
    loge = np.log(np.maximum(restitution, 1e-6))
    beta = loge / np.sqrt(loge * loge + math.pi ** 2)
    c = -2.0 * math.sqrt(5.0 / 6.0) * beta
    gn = c * np.sqrt(sn * m_eff)
    gt = c * np.sqrt(st * m_eff)
    fn = (2.0 / 3.0) * sn * d - gn * vn
    fn = np.where(fn > 0, fn, 0.0)
    vtm = np.linalg.norm(vt, axis=1)
    ft = np.minimum(st * vtm * dt + gt * vtm, mu * fn)
    slip = vtm >= SLIP_VELOCITY
    ft_vec = np.where(slip[:, None], -(ft / np.where(slip, vtm, 1.0))[:, None] * vt, 0.0)
    return fn, ft_vec
