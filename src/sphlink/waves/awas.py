"""Active wave absorption (``<awas_zsurf>``) of a piston, from the free surface measured in the particles.

Each step, at time t (before the step's motion is computed), :class:`Awas`:

1. measures the free-surface elevation η_m at the gauge, a vertical line at ``gaugex`` = x_g in front of the
   piston's current face (``y = gaugey``, z in [gaugezmin, gaugezmax]), with the Swl-gauge algorithm of
   :func:`sphlink.sph.interpolation.surface_along_line` (fluid mass threshold ``coefmasslimit·massfluid``,
   points every ``gaugedp·dp``), minus the still-water level ``swl``;
2. takes the reflected part at the gauge η_R(x_g, t) = η_m − η_T, η_T the theoretical incident elevation at the
   gauge (order ``elevation``, with the generation ramp, and 0 once the generation has stopped: ``duration`` > 0);
3. moves it to the paddle face: a wave travelling towards the paddle passes the gauge x_g/c before it reaches
   the face (c = ω/k the phase celerity at the reference frequency), so the reflected elevation at the face is
   η_R(0, t) = η_R(x_g, t − x_g/c), linearly interpolated in the stored samples (the gauge is measured from
   t = start − x_g/c; before the first sample, the first one is held).  Using η_R(x_g, t) itself would lead
   the face's signal by k·x_g and, closing the loop (the correction's own wave reaches the gauge x_g/c later),
   leave a re-reflection |tan(k·x_g/2)| of the incoming wave (16 % for k·x_g = 0.32), against 0 with the delay
   (linear, non-dispersive waves, at the reference frequency);
4. corrects the piston velocity by linear absorption theory (Schäffer & Klopman 2000, in the frequency-domain
   form with the piston transfer function m₁ = H/S at the reference frequency ω — the regular wave's, or the
   peak of a spectrum): ΔU = −(ω/m₁) η_R(0, t), which is Milgram's ``−√(g/d) η_R`` in shallow water (a piston
   velocity U radiates η = (m₁/ω) U at the face; the face also reflects the incoming wave as a wall would, so
   cancelling the outgoing part leaves the measured excess equal to the incoming wave itself);
5. limits the change of ΔU over the step to ``limitace`` times the theoretical maximum acceleration of the
   paddle (ω²S/2), and, with ``<correction coefstroke coefperiod powerfunc>``, adds a drift correction
   ``−X_c/(coefperiod·T) · min(1, (|X_c|/(coefstroke·S/2))^powerfunc)`` that pulls the accumulated correction
   displacement X_c back to zero.  The rate limit applies to the absorption velocity −(ω/m₁) η_R only, whose
   limited value is the state carried from step to step; the drift term is added to it afterwards each step
   (limiting the sum against the previous sum would add the drift term once more at every clipped step: an
   acceleration drift/Δt, orders of magnitude above the limit, that made the paddle ring).

The correction displacement X_c is integrated over the steps and added to the theoretical motion.  DualSPHysics'
own AWAS lives in its closed library; this follows the published method (Altomare et al. 2017, Coastal Eng. 127,
§3), not its code.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import astuple, dataclass, fields

import numpy as np

from sphlink.case.wavepaddles import AwasDef
from sphlink.sph.interpolation import surface_along_line
from sphlink.waves.generation import PaddleLaw, RegularPaddle

__all__ = ["Awas", "AwasSample"]


@dataclass
class AwasSample:
    """One AWAS evaluation: time [s], measured/target elevation at the gauge [m], reflected elevation at the
    gauge and at the paddle face (delayed by x_g/c) [m], correction velocity [m/s] and accumulated correction
    displacement [m]."""

    time: float
    eta_measured: float
    eta_target: float
    eta_reflected: float
    u_correction: float
    x_correction: float
    eta_reflected_paddle: float = math.nan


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
        self.celerity = self._celerity()  #: phase celerity c = ω/k at the reference frequency [m/s]
        self.delay = self.gaugex / self.celerity  #: gauge → face travel time x_g/c [s]
        self.measure_from = self.start - self.delay  #: first time the gauge is measured [s]
        self._hist_t: list[float] = []  #: times of the finite reflected-elevation samples at the gauge [s]
        self._hist_r: list[float] = []  #: η_R(x_g, t) [m]
        self.u = 0.0  #: correction velocity of the last step [m/s]
        self.u_abs = 0.0  #: its rate-limited absorption part −(ω/m₁) η_R, without the drift correction [m/s]
        self.x = 0.0  #: accumulated correction displacement [m]
        self.samples: list[AwasSample] = []  #: the rows of the AWAS CSV (savedata 1/2: one per output; 3: per step)
        self.last: AwasSample | None = None  #: the last evaluation

    def state_dict(self) -> dict[str, np.ndarray]:
        """The controller's state (a checkpoint): velocities, displacement, the gauge history the delayed
        reflection is read from, and the samples written to the AWAS CSV."""
        rows = np.array([astuple(a) for a in self.samples], float).reshape(-1, len(fields(AwasSample)))
        d = {"u": np.asarray(self.u), "u_abs": np.asarray(self.u_abs), "x": np.asarray(self.x),
             "hist_t": np.array(self._hist_t, float), "hist_r": np.array(self._hist_r, float), "samples": rows}
        if self.last is not None:
            d["last"] = np.array(astuple(self.last), float)
            d["last_is_row"] = np.asarray(bool(self.samples) and self.samples[-1] is self.last)
        return d

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        self.u, self.u_abs, self.x = float(d["u"]), float(d["u_abs"]), float(d["x"])
        self._hist_t = [float(v) for v in d["hist_t"]]
        self._hist_r = [float(v) for v in d["hist_r"]]
        self.samples = [AwasSample(*(float(v) for v in row)) for row in d["samples"]]
        self.last = AwasSample(*(float(v) for v in d["last"])) if "last" in d else None
        if self.last is not None and bool(d["last_is_row"]):
            self.last = self.samples[-1]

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
        target = refl = refl_face = math.nan
        if t >= self.measure_from and math.isfinite(eta_measured):
            target = self.target(t)
            refl = eta_measured - target
            self._hist_t.append(t)
            self._hist_r.append(refl)
        if t < self.start:
            u_new = 0.0
        elif not self._hist_t:
            u_new = self.u
        else:
            refl_face = self.reflected_at_face(t)
            u_abs = -self.gain * refl_face
            lim = self.defn.limitace * self.ace_max * dt
            if lim > 0:
                u_abs = min(max(u_abs, self.u_abs - lim), self.u_abs + lim)
            self.u_abs = u_abs
            u_new = u_abs - self.drift_velocity()
        self.u = u_new
        dx = u_new * dt
        self.x += dx
        self.last = AwasSample(t, eta_measured, target, refl, u_new, self.x, refl_face)
        if self.defn.savedata >= 3:  # "by step": every evaluation goes to the CSV
            self.samples.append(self.last)
        return dx

    def record_output(self) -> None:
        """``savedata`` 1/2 ("by part"): the last evaluation goes to the CSV (once) at each output."""
        if self.last is not None and 0 < self.defn.savedata < 3 and (not self.samples
                                                                     or self.samples[-1] is not self.last):
            self.samples.append(self.last)

    def drift_velocity(self) -> float:
        """The ``<correction>`` term [m/s] (subtracted from the absorption velocity) for the current X_c."""
        corr = self.defn.correction
        if corr is None:
            return 0.0
        coefstroke, coefperiod, powerfunc = corr
        ratio = min(1.0, (abs(self.x) / (coefstroke * self.stroke_half)) ** powerfunc)
        return self.x / (coefperiod * self.period) * ratio

    def target(self, t: float) -> float:
        """Theoretical incident elevation [m] at the gauge at time t [s] (ramped; 0 after ``duration``)."""
        c = self.celerity
        d = self.law.defn
        if d.duration > 0 and t - self.gaugex / c - d.start > d.duration:
            return 0.0  # the paddle stopped generating: no incident wave reaches the gauge any more
        return float(np.ravel(self.law.elevation(t, self.gaugex, self.defn.elevation))[0]
                     * np.ravel(self.law.ramp_factor(t - self.gaugex / c))[0])

    def reflected_at_face(self, t: float) -> float:
        """η_R(0, t) = η_R(x_g, t − x_g/c) [m], linearly interpolated in the stored gauge samples (the first or
        last one held outside them; NaN before any)."""
        ts, rs = self._hist_t, self._hist_r
        if not ts:
            return math.nan
        tq = t - self.delay
        i = bisect.bisect_right(ts, tq)
        if i == 0:
            return rs[0]
        if i == len(ts):
            return rs[-1]
        t0, t1 = ts[i - 1], ts[i]
        f = (tq - t0) / (t1 - t0) if t1 > t0 else 1.0
        value = rs[i - 1] + f * (rs[i] - rs[i - 1])
        if i > 4096:  # the queries only move forward: drop the samples no later query can use
            del ts[:i - 1], rs[:i - 1]
        return value

    def _celerity(self) -> float:
        from sphlink.waves import theory

        d = self.law.defn
        return 2.0 * math.pi / d.period / theory.wavenumber(d.period, d.depth, self.law.g)
