"""Cases without fluid: the bodies move under gravity, links and external loads only.

DualSPHysics runs such cases (a pendulum or a bungee jump "in air") through its SPH loop with no fluid
particle; here a :class:`MechanicsSolver` stands in for :class:`sphlink.sph.solver.Solver` with the same
attributes the run loop uses. It advances the body coupling (:class:`sphlink.coupling.FloatingCoupling`) once
per step with zero fluid loads (stage ``"verlet"``: one committed engine advance per step) and keeps the
particles of the floating bodies placed rigidly for the outputs (:func:`sphlink.sph.floating.place_bodies`).
The time step is fixed: ``DtFixed`` when the case sets it, else the solver's initial step (``DtIni``, by default h/cs0).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import Any

import numpy as np

from sphlink.sph.constants import solver_constants
from sphlink.sph.floating import place_bodies

__all__ = ["MechanicsSolver"]


@dataclass
class MechanicsStep:
    """What one step did (the fields of :class:`sphlink.sph.solver.StepInfo` the run loop reads)."""

    nstep: int
    time: float
    dt: float


class MechanicsSolver:
    """Fixed-step driver of the floating hook for cases with no fluid particle.

    Args:
        config: the run configuration (:class:`~sphlink.sph.config.SphConfig`): dt_fixed or dt_ini.
        state: the particles (:class:`~sphlink.sph.state.ParticleState`); floating ones are moved by the hook.
        floating_update: the body coupling (``advance_bodies``, ``body_of``, ``r0``, ... as
            :class:`sphlink.coupling.FloatingCoupling`), or ``None``.
    """

    def __init__(self, config, state, floating_update: Any = None) -> None:
        self.config = config
        self.constants = solver_constants(config)
        self.state = state
        self.floating_update = floating_update
        self.dt = float(config.dt_fixed) if config.dt_fixed > 0 else float(self.constants.dt_ini)
        self.time = 0.0
        self.nstep = 0
        self.last_dt = 0.0
        self.ace = np.zeros((state.n, 3), np.float32)  #: no fluid: zero SPH accelerations
        self.wall_ace = np.zeros((state.n, 3), np.float32)
        self.timers: dict[str, float] = {"neighbours": 0.0, "interaction": 0.0, "integration": 0.0, "other": 0.0}
        self.nout = 0

    def _force_sums(self, centers: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """No fluid: zero force and torque on every body."""
        nbody = np.asarray(centers).reshape(-1, 3).shape[0]
        return np.zeros((nbody, 3)), np.zeros((nbody, 3))

    def step(self) -> MechanicsStep:
        """Advance the bodies by one fixed step."""
        t0 = _time.perf_counter()
        dt = self.dt
        cp = self.floating_update
        if cp is not None:
            st = self.state
            body_of = cp.body_of(st.mk)
            engine_before = cp.engine_time
            new = cp.advance_bodies(self.time, dt, "verlet", self._force_sums, nstep=self.nstep)
            place_bodies(st.pos, st.vel, st.idp, body_of, cp, new, self.wall_ace)
            cp.coupling_time += (_time.perf_counter() - t0) - (cp.engine_time - engine_before)
        self.time += dt
        self.nstep += 1
        self.last_dt = dt
        self.timers["other"] += _time.perf_counter() - t0
        return MechanicsStep(self.nstep, self.time, dt)

    def state_dict(self) -> dict[str, np.ndarray]:
        """What the next step reads (a checkpoint): time, step count and the particles' positions and
        velocities (the bodies' state is the coupling's)."""
        st = self.state
        return {"time": np.asarray(self.time), "nstep": np.asarray(self.nstep), "last_dt": np.asarray(self.last_dt),
                "p/pos": st.pos.copy(), "p/vel": st.vel.copy(), "p/idp": st.idp.copy(),
                "wall_ace": self.wall_ace.copy(),
                "timers": np.array([self.timers[k] for k in ("neighbours", "interaction", "integration", "other")])}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`state_dict` of the same case (ValueError when it does not fit)."""
        st = self.state
        if d["p/pos"].shape != st.pos.shape or not np.array_equal(d["p/idp"], st.idp):
            raise ValueError(f"the checkpoint has {d['p/pos'].shape[0]} particles in another order, this case "
                             f"{st.n}")
        self.time, self.nstep, self.last_dt = float(d["time"]), int(d["nstep"]), float(d["last_dt"])
        st.pos[:] = d["p/pos"]
        st.vel[:] = d["p/vel"]
        self.wall_ace[:] = d["wall_ace"]
        self.timers = dict(zip(("neighbours", "interaction", "integration", "other"),
                               (float(v) for v in d["timers"]), strict=True))
