"""Active wave absorption (``<awas_zsurf>``) of a piston, from the free surface measured in the particles.

Each step, at time t (before the step's motion is computed), :class:`Awas`:

1. measures the free-surface elevation η_m at the gauge, a vertical line at ``gaugex`` in front of the
   piston's current face (``y = gaugey``, z in [gaugezmin, gaugezmax]), with the Swl-gauge algorithm of
   :func:`sphlink.measure.surface_along_line` (fluid mass threshold ``coefmasslimit·massfluid``, points every
   ``gaugedp·dp``), minus the still-water level ``swl``;
2. takes the reflected part η_R = η_m − η_T, η_T the theoretical incident elevation at the gauge (order
   ``elevation``, with the generation ramp, and 0 once the generation has stopped: ``duration`` > 0);
3. corrects the piston velocity by linear absorption theory (Schäffer & Klopman 2000, in the frequency-domain
   form with the piston transfer function m₁ = H/S at the reference frequency ω — the regular wave's, or the
   peak of a spectrum): ΔU = −(ω/m₁) η_R, which is Milgram's ``−√(g/d) η_R`` in shallow water;
4. limits the change of ΔU over the step to ``limitace`` times the theoretical maximum acceleration of the
   paddle (ω²S/2), and, with ``<correction coefstroke coefperiod powerfunc>``, adds a drift correction
   ``−X_c/(coefperiod·T) · min(1, (|X_c|/(coefstroke·S/2))^powerfunc)`` that pulls the accumulated correction
   displacement X_c back to zero.

The correction displacement X_c is integrated over the steps and added to the theoretical motion.  DualSPHysics'
own AWAS lives in its closed library; this follows the published method (Altomare et al. 2017, Coastal Eng. 127,
§3), not its code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphlink.measure import surface_along_line
from sphlink.waves.generation import PaddleLaw, RegularPaddle
from sphlink.waves.paddles import AwasDef

__all__ = ["Awas", "AwasSample"]


@dataclass
class AwasSample:
    """One AWAS evaluation: time [s], measured/target/reflected elevation [m], correction velocity [m/s]
    and accumulated correction displacement [m]."""

    time: float
    eta_measured: float
    eta_target: float
    eta_reflected: float
    u_correction: float
    x_correction: float


class Awas:
    """AWAS controller of one piston.

    Args:
        defn: the ``<awas_zsurf>`` definition.
        law: the piston's motion law.
        direction: unit piston direction (3,).
        face0: a point [m] of the piston's front face at rest (its most advanced particle + dp/2 along direction).
        h, dp: smoothing length and particle spacing [m]; dim 2 or 3; massfluid [kg].
        zlimits: (zmin, zmax) of the domain [m], the gauge's default extent.
    """

    def __init__(self, defn: AwasDef, law: PaddleLaw, direction: np.ndarray, face0: np.ndarray, *, h: float,
                 dp: float, dim: int, massfluid: float, zlimits: tuple[float, float]) -> None:
        self.defn = defn
        self.law = law
        self.dir = np.asarray(direction, float)
        self.face0 = np.asarray(face0, float)
        self.h, self.dp, self.dim, self.massfluid = h, dp, dim, massfluid
        if defn.gaugex is None:
            self.gaugex = 5.0 * dp
        else:
            v, unit = defn.gaugex
            self.gaugex = v * {"m": 1.0, "h": h, "dp": dp}[unit]
        self.zmin = defn.gaugezmin if defn.gaugezmin is not None else zlimits[0]
        self.zmax = defn.gaugezmax if defn.gaugezmax is not None else zlimits[1]
        d = law.defn
        if defn.startawas is not None:
            self.start = defn.startawas
        else:
            self.start = d.start + (d.ramp * d.period if d.spectrum is None else d.spectrum.ramptime)
        kd = law.k * d.depth if isinstance(law, RegularPaddle) else None
        if kd is None:
            from sphlink.waves import theory

            kd = theory.wavenumber(d.period, d.depth, law.g) * d.depth
        w = law.omega_ref
        self.m1 = float(law.transfer(kd))
        self.gain = w / self.m1  #: ω/m₁ [1/s]
        self.stroke_half = 0.5 * d.height / self.m1 * d.gainstroke
        self.ace_max = w * w * self.stroke_half
        self.period = d.period
        self.u = 0.0  #: correction velocity of the last step [m/s]
        self.x = 0.0  #: accumulated correction displacement [m]
        self.samples: list[AwasSample] = []

    def measure(self, pos: np.ndarray, rho: np.ndarray, mass: np.ndarray, fluid: np.ndarray,
                paddle_x: float) -> float:
        """Free-surface elevation [m] above ``swl`` at the gauge, the piston being at displacement paddle_x [m]."""
        g = self.face0 + (paddle_x + self.gaugex) * self.dir
        # only the fluid particles within 2h (horizontally) of the gauge line take part
        dxy = pos[:, :2] - g[:2]
        if self.dim == 2:
            dxy[:, 1] = 0.0
        near = fluid & (np.einsum("ij,ij->i", dxy, dxy) < 4.0 * self.h * self.h)
        if not np.any(near):
            return math.nan
        p0 = np.array([g[0], self.defn.gaugey if self.dim == 3 else g[1], self.zmin])
        p1 = np.array([p0[0], p0[1], self.zmax])
        s = surface_along_line(p0, p1, self.defn.gaugedp * self.dp, pos[near], rho[near].astype(np.float64),
                               mass[near].astype(np.float64), self.h, self.dim, coefmass=self.defn.coefmasslimit,
                               massfluid=self.massfluid)
        return math.nan if s is None else float(s[2]) - self.defn.swl

    def step(self, t: float, dt: float, eta_measured: float) -> float:
        """Correction displacement increment [m] for the step t → t+dt from the elevation measured at t."""
        if t < self.start or not math.isfinite(eta_measured):
            u_new = 0.0 if t < self.start else self.u
            target = math.nan
            refl = math.nan
        else:
            order = self.defn.elevation
            c = self._celerity()
            target = float(np.ravel(self.law.elevation(t, self.gaugex, order))[0]
                           * np.ravel(self.law.ramp_factor(t - self.gaugex / c))[0])
            d = self.law.defn
            if d.duration > 0 and t - self.gaugex / c - d.start > d.duration:
                target = 0.0  # the paddle stopped generating: no incident wave reaches the gauge any more
            refl = eta_measured - target
            u_new = -self.gain * refl
            lim = self.defn.limitace * self.ace_max * dt
            if lim > 0:
                u_new = min(max(u_new, self.u - lim), self.u + lim)
            corr = self.defn.correction
            if corr is not None:
                coefstroke, coefperiod, powerfunc = corr
                ratio = min(1.0, (abs(self.x) / (coefstroke * self.stroke_half)) ** powerfunc)
                u_new -= self.x / (coefperiod * self.period) * ratio
        self.u = u_new
        dx = u_new * dt
        self.x += dx
        self.samples.append(AwasSample(t, eta_measured, target, refl, u_new, self.x))
        return dx

    def _celerity(self) -> float:
        from sphlink.waves import theory

        d = self.law.defn
        return 2.0 * math.pi / d.period / theory.wavenumber(d.period, d.depth, self.law.g)
