"""Step driver of the fluid solver over particle arrays (sph.md section 1.16).

:class:`Solver` owns the sorted particle arrays (:class:`~sphlink.sph.state.ParticleState`), the cell list and
the work buffers, and advances them one step per :meth:`Solver.step`:

Verlet::

    pressure (EOS), VelMax -> interactions (2-D: ace.y = 0; DDT added) -> ViscDtMax, AceMax -> dt
    -> motion of moving objects for dt -> shifting -> Verlet update -> floating hook -> apply motion
    -> exclusion of flagged fluid + cell sort -> t += dt

Symplectic (dt = value from the previous step, initially DtIni)::

    motion for dt -> predictor interactions -> dt_p -> predictor update (dt/2) -> floating hook (dt/2)
    -> cell sort -> corrector interactions -> dt_c -> shifting -> corrector update -> floating hook (dt)
    -> apply motion -> cell sort -> t += dt; next dt = min(dt_p, dt_c)

Floating bodies: ``floating_update(solver, dt, stage)`` is called with ``stage`` = ``"verlet"`` (after the
fluid update, with the step dt), ``"predictor"`` (dt/2) or ``"corrector"`` (dt). At that point
``solver.ace`` holds the accelerations (without gravity) of the last interaction, the floating particles of
``solver.state`` still have their start-of-step positions and velocities (their densities are already
updated), and ``solver.time`` is the start-of-step time. The hook must write the new positions and velocities
of the floating particles into ``solver.state.pos`` and ``solver.state.vel`` in place (sph.md section 2.3:
displace by ``dt * v_old``, then set the rigid-body velocity). Without a hook, floating particles behave as
during DualSPHysics' ``FtPause``: they keep their positions and velocities (their density still evolves and
their acceleration is computed).

Errors: a NaN or infinity in the accelerations, density derivatives, velocities or the time step, a boundary
or floating particle leaving the domain, or a boundary density outside ``[rhop_out_min, rhop_out_max]`` raise
:class:`~sphlink.errors.SimulationError` naming the step, the time and the quantity. (DualSPHysics ignores a
NaN acceleration and excludes the particle; we stop.) Fluid particles leaving the domain, moving more than
0.9 cell in one step, or with a density outside the range are removed and recorded in
:attr:`Solver.excluded`.
"""

from __future__ import annotations

import logging
import math
import time as _time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import prange

from sphlink.errors import SimulationError
from sphlink.sph._jit import PARALLEL_MIN_LIGHT, dual_kernel
from sphlink.sph.boundary import extrapolate_boundary_density, extrapolated_particles
from sphlink.sph.cells import CellList, permute_1d, permute_2d
from sphlink.sph.config import (
    BoundaryDensity,
    FloatingDensity,
    ParticleKind,
    ShiftingMode,
    SphConfig,
    StepAlgorithm,
    ViscosityKind,
    floating_mode,
)
from sphlink.sph.constants import DOMAIN_MARGIN_H, DerivedConstants, derive_constants
from sphlink.sph.integrators import (
    OUT_MOVE,
    OUT_NONE,
    OUT_POS,
    OUT_REASONS,
    OUT_RHO,
    shifting_displacement,
    symplectic_corrector,
    symplectic_predictor,
    verlet_update,
)
from sphlink.sph.interaction import interaction_function, prepare_interaction
from sphlink.sph.motion import MotionProvider
from sphlink.sph.state import ParticleState
from sphlink.sph.timestep import variable_dt
from sphlink.sph.viscosity import compute_sps_tau

_log = logging.getLogger(__name__)

FloatingHook = Callable[["Solver", float, str], None]

#: dtypes of the particle arrays as the kernels are compiled for them.
_STATE_DTYPES = (("pos", np.float64), ("vel", np.float32), ("rho", np.float32), ("ptype", np.uint8),
                 ("mk", np.int32), ("idp", np.uint32), ("mass", np.float32), ("vel_m1", np.float32),
                 ("rho_m1", np.float32), ("tau", np.float32))

#: A warning is logged when the number of time steps raised to DtMin reaches 1, 10, 100, ...
_DTMIN_WARN_FACTOR = 10


#: Keys of :attr:`Solver.timers`: wall-clock seconds per phase, accumulated over the steps.
TIMER_KEYS = (
    "neighbours",  # exclusion, cell sort and array permutation
    "interaction",  # pressure, SoA preparation, pair interactions, SPS tau, maxima
    "integration",  # time step, shifting, integrator updates, checks
    "other",  # floating hook and prescribed motion
)


@dataclass(frozen=True)
class ExcludedParticles:
    """Fluid particles removed at one step.

    Attributes:
        step: step number (1-based) at whose end they were removed.
        time: simulated time at the end of that step [s].
        idp: ids, (k,) uint32.
        pos: positions after the update that excluded them, (k, 3) float64 [m].
        vel: velocities, (k, 3) float32 [m/s].
        rho: densities, (k,) float32 [kg/m^3].
        reason: (k,) uint8: 1 position (left the domain or NaN), 2 density out of range, 3 moved > 0.9 cell.
    """

    step: int
    time: float
    idp: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    reason: np.ndarray


@dataclass(frozen=True)
class StepInfo:
    """Summary of one step.

    Attributes:
        nstep: number of completed steps.
        time: simulated time after the step [s].
        dt: time step used [s].
        dt_next: time step of the next step (Symplectic) or the step's own dt (Verlet) [s].
        dt_adjusted: True if the dt of this step was raised to DtMin.
        n: particles after the step.
        n_fluid: fluid particles after the step.
        out_pos, out_rho, out_move: fluid particles excluded at this step, by reason.
        vel_max: VelMax of the (last) interaction [m/s].
        ace_max: AceMax of the (last) interaction [m/s^2].
        visc_dt_max: ViscDtMax of the (last) interaction [1/s].
    """

    nstep: int
    time: float
    dt: float
    dt_next: float
    dt_adjusted: bool
    n: int
    n_fluid: int
    out_pos: int
    out_rho: int
    out_move: int
    vel_max: float
    ace_max: float
    visc_dt_max: float


@dataclass
class _Reductions:
    vel_max: float = 0.0
    ace_max: float = 0.0
    visc_dt_max: float = 0.0
    dt_adjusted: bool = False


@dual_kernel(PARALLEL_MIN_LIGHT)
def _reduce_maxima(nb, n, vel_from, vel, ace, ar, visc):
    """Return (max |v| over [vel_from, n), max |ace| over [nb, n), max visc, max |ar|); NaN propagates."""
    nthreads = 64
    vmax = np.zeros(nthreads)
    amax = np.zeros(nthreads)
    cmax = np.zeros(nthreads)
    rmax = np.zeros(nthreads)
    chunk = (n + nthreads - 1) // nthreads
    for t in prange(nthreads):
        for i in range(t * chunk, min(n, (t + 1) * chunk)):
            if i >= vel_from:
                v2 = np.float64(vel[i, 0]) ** 2 + np.float64(vel[i, 1]) ** 2 + np.float64(vel[i, 2]) ** 2
                if not v2 <= vmax[t]:
                    vmax[t] = v2
            if i >= nb:
                a2 = np.float64(ace[i, 0]) ** 2 + np.float64(ace[i, 1]) ** 2 + np.float64(ace[i, 2]) ** 2
                if not a2 <= amax[t]:
                    amax[t] = a2
            c = np.float64(visc[i])
            if not c <= cmax[t]:
                cmax[t] = c
            r = abs(np.float64(ar[i]))
            if not r <= rmax[t]:
                rmax[t] = r
    out = np.zeros(4)
    for t in range(nthreads):
        if not vmax[t] <= out[0]:
            out[0] = vmax[t]
        if not amax[t] <= out[1]:
            out[1] = amax[t]
        if not cmax[t] <= out[2]:
            out[2] = cmax[t]
        if not rmax[t] <= out[3]:
            out[3] = rmax[t]
    return math.sqrt(out[0]), math.sqrt(out[1]), out[2], out[3]


def _default_domain(cfg: SphConfig, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if cfg.domain_min is not None and cfg.domain_max is not None:
        return np.asarray(cfg.domain_min, np.float64), np.asarray(cfg.domain_max, np.float64)
    margin = DOMAIN_MARGIN_H * cfg.h
    return pos.min(axis=0) - margin, pos.max(axis=0) + margin


class StepBookkeeping:
    """Host-side logic shared by :class:`Solver` and the GPU solver (``sphlink.sph.gpu.GpuSolver``): the step
    driver and its :class:`StepInfo`, the time-step choice, exclusion counters and blow-up messages.

    A subclass provides ``config``, ``constants``, ``nb``, ``n_fluid0``, ``time``, ``nstep``, ``_red``,
    ``_dtmin_warn``, the ``n_out_*`` counters, ``excluded``, ``state`` and ``_step_verlet``/``_step_symplectic``
    (each returning ``(dt, dt_next)``), and ``_particle_counts()`` = (particles, fluid particles).
    """

    def step(self) -> StepInfo:
        """Advance one time step; return its :class:`StepInfo`.

        Raises:
            SimulationError: the run blew up (see the module docstring).
        """
        before = (self.n_out_pos, self.n_out_rho, self.n_out_move)
        if self.config.step_algorithm == StepAlgorithm.VERLET:
            dt, dt_next = self._step_verlet()
        else:
            dt, dt_next = self._step_symplectic()
        self.time += dt
        self.nstep += 1
        self.last_dt = dt
        n, n_fluid = self._particle_counts()
        return StepInfo(nstep=self.nstep, time=self.time, dt=dt, dt_next=dt_next,
                        dt_adjusted=self._red.dt_adjusted, n=n, n_fluid=n_fluid,
                        out_pos=self.n_out_pos - before[0], out_rho=self.n_out_rho - before[1],
                        out_move=self.n_out_move - before[2], vel_max=self._red.vel_max,
                        ace_max=self._red.ace_max, visc_dt_max=self._red.visc_dt_max)

    def run_until(self, t_end: float, *, max_steps: int | None = None) -> int:
        """Step until ``time >= t_end`` [s] (or ``max_steps`` steps); return the number of steps done."""
        done = 0
        while self.time < t_end and (max_steps is None or done < max_steps):
            self.step()
            done += 1
        return done

    @property
    def nout(self) -> int:
        """Fluid particles excluded so far (all reasons)."""
        return self.n_out_pos + self.n_out_rho + self.n_out_move

    @property
    def n_bound(self) -> int:
        """Number of fixed and moving boundary particles (they occupy ``[0, n_bound)``)."""
        return self.nb

    def _raise_nonfinite_rows(self, name: str, arr: np.ndarray) -> None:
        """Raise the blow-up error for the first particle whose row of ``arr`` is not finite."""
        flat = arr.reshape(arr.shape[0], -1)
        bad = np.nonzero(~np.all(np.isfinite(flat), axis=1))[0]
        k = int(bad[0]) if bad.size else 0
        st = self.state
        kind = ParticleKind(int(st.ptype[k])).name.lower()
        raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): non-finite {name} "
                              f"({bad.size} particles), e.g. {kind} particle idp={int(st.idp[k])} at "
                              f"{st.pos[k].tolist()}")

    def _time_step(self, *, final: bool) -> float:
        """dt from the last interaction's maxima (sph.md 1.10); ``final`` marks the dt that ends a step."""
        cfg = self.config
        c = self.constants
        r = self._red
        terms = variable_dt(h=cfg.h, cs0=c.cs0, cfl=cfg.cflnumber, ace_max=r.ace_max, vel_max=r.vel_max,
                            visc_dt_max=r.visc_dt_max, dt_min=c.dt_min, dt_fixed=cfg.dt_fixed)
        if not math.isfinite(terms.dt):
            raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): the time step is {terms.dt} "
                                  f"(AceMax={r.ace_max:g}, VelMax={r.vel_max:g}, ViscDtMax={r.visc_dt_max:g})")
        r.dt_adjusted = terms.adjusted
        if terms.adjusted:
            self.n_dt_adjusted += 1
            if final and self.n_dt_adjusted >= self._dtmin_warn:
                _log.warning("%d time steps adjusted to DtMin=%g (t=%g, step %d)", self.n_dt_adjusted,
                             c.dt_min, self.time, self.nstep + 1)
                self._dtmin_warn *= _DTMIN_WARN_FACTOR
        return terms.dt

    def _record_exclusion(self, rec: ExcludedParticles) -> None:
        """Count and log the fluid particles of ``rec`` leaving the run; stop if no fluid is left."""
        reason = rec.reason
        self.excluded.append(rec)
        self.n_out_pos += int(np.count_nonzero(reason == OUT_POS))
        self.n_out_rho += int(np.count_nonzero(reason == OUT_RHO))
        self.n_out_move += int(np.count_nonzero(reason == OUT_MOVE))
        _log.debug("step %d: excluded %d fluid particles (%s)", self.nstep + 1, reason.size,
                   ", ".join(f"{OUT_REASONS[r]}: {int(np.count_nonzero(reason == r))}" for r in np.unique(reason)))
        if self.n_fluid0 > 0 and self.nout >= self.n_fluid0:
            raise SimulationError(f"step {self.nstep + 1} (t={rec.time:.6g} s): all {self.n_fluid0} fluid particles "
                                  f"have been excluded (position: {self.n_out_pos}, density: {self.n_out_rho}, "
                                  f"motion: {self.n_out_move})")


class Solver(StepBookkeeping):
    """DualSPHysics-like WCSPH solver over particle arrays.

    Args:
        config: the run configuration.
        state: initial particles; the solver takes it over (its fields are replaced by the solver's sorted
            arrays and updated every step).
        motion: provider of moving-boundary displacements, or ``None``.
        floating_update: floating-body hook ``f(solver, dt, stage)`` (see the module docstring), or ``None``.

    Raises:
        ValueError: invalid state (shapes, values, particles outside the domain, density out of range).
    """

    def __init__(self, config: SphConfig, state: ParticleState, motion: MotionProvider | None = None, *,
                 floating_update: FloatingHook | None = None) -> None:
        self.config = config
        self.constants: DerivedConstants = derive_constants(config)
        self.motion = motion
        self.floating_update = floating_update
        state.validate()
        cfg = config
        if np.any(state.rho < cfg.rhop_out_min) or np.any(state.rho > cfg.rhop_out_max):
            raise ValueError(f"initial densities must lie within [rhop_out_min, rhop_out_max]="
                             f"[{cfg.rhop_out_min}, {cfg.rhop_out_max}]; found [{state.rho.min()}, "
                             f"{state.rho.max()}]")
        self.domain_min, self.domain_max = _default_domain(cfg, state.pos)
        inside = np.all((state.pos >= self.domain_min) & (state.pos < self.domain_max), axis=1)
        if not np.all(inside):
            k = int(np.argmin(inside))
            raise ValueError(f"particle idp={int(state.idp[k])} at {state.pos[k].tolist()} lies outside the "
                             f"domain [{self.domain_min.tolist()}, {self.domain_max.tolist()})")
        self.time = 0.0  #: simulated time [s]
        self.nstep = 0  #: completed steps
        self.timers: dict[str, float] = dict.fromkeys(TIMER_KEYS, 0.0)  #: seconds per phase
        self.excluded: list[ExcludedParticles] = []  #: exclusion records, oldest first
        self.n_out_pos = 0  #: fluid particles excluded for leaving the domain (or NaN position)
        self.n_out_rho = 0  #: fluid particles excluded for density out of range
        self.n_out_move = 0  #: fluid particles excluded for moving more than 0.9 cell in a step
        self.n_dt_adjusted = 0  #: steps whose dt was raised to DtMin
        self._dtmin_warn = 1
        self._verlet_step = 0
        self.dt_pre = self.constants.dt_ini  #: Symplectic: dt of the next step [s]
        self.last_dt = 0.0  #: dt of the last step [s]
        self._red = _Reductions()
        # An integral Tait exponent is passed as an int: x**7 by multiplications instead of pow().
        self._gamma = int(cfg.gamma) if float(cfg.gamma).is_integer() else float(cfg.gamma)
        self._setup_arrays(state)
        self._cells = CellList(self.constants.cell_size, self.constants.search_range, self.domain_min,
                               self.state.n)
        self._divide(sort_bound=True)
        self._interact_fn = None
        self._compile()

    # ------------------------------------------------------------------ setup
    def _setup_arrays(self, st: ParticleState) -> None:
        cfg = self.config
        bound = st.ptype <= ParticleKind.MOVING
        order = np.concatenate([np.nonzero(bound)[0], np.nonzero(~bound)[0]])
        n = st.n
        # Integrator arrays given with the state (a restart) are kept; otherwise initialised.
        given = {}
        for name, tail in (("vel_m1", (3,)), ("rho_m1", ()), ("tau", (6,))):
            arr = getattr(st, name)
            if arr is not None:
                if np.shape(arr) != (n, *tail):
                    raise ValueError(f"ParticleState.{name} must have shape {(n, *tail)}, got {np.shape(arr)}")
                given[name] = np.ascontiguousarray(np.asarray(arr)[order], dtype=np.float32)
        st.pos = np.ascontiguousarray(st.pos[order], dtype=np.float64)
        st.vel = np.ascontiguousarray(st.vel[order], dtype=np.float32)
        st.rho = np.ascontiguousarray(st.rho[order], dtype=np.float32)
        st.ptype = np.ascontiguousarray(st.ptype[order], dtype=np.uint8)
        st.mk = np.ascontiguousarray(st.mk[order], dtype=np.int32)
        st.idp = np.ascontiguousarray(st.idp[order], dtype=np.uint32)
        st.mass = np.ascontiguousarray(st.mass[order], dtype=np.float32)
        self.state = st
        self.nb = int(np.count_nonzero(bound))
        self.n_fluid0 = int(np.count_nonzero(st.ptype == ParticleKind.FLUID))
        self.with_floating = bool(np.any(st.ptype == ParticleKind.FLOATING))
        self.has_moving = bool(np.any(st.ptype == ParticleKind.MOVING))
        self.extrapolate_floating = self.with_floating and cfg.floating_density == FloatingDensity.EXTRAPOLATED
        if self.extrapolate_floating:
            # The fluid sees a floating particle as the lattice volume dp^dim it stands for: its SPH (interaction)
            # mass is the fluid-equivalent rho0 dp^dim, whatever the body's density (the body's own mass and
            # inertia live in the multibody engine). DualSPHysics uses masspart here, so a light body's particles
            # look to the fluid like half-volume particles and its DBC density has to grow to keep the fluid out.
            st.mass[st.ptype == ParticleKind.FLOATING] = np.float32(cfg.massfluid)
        self.extrapolate_walls = cfg.wall_density == BoundaryDensity.EXTRAPOLATED
        #: acceleration of each particle [m/s^2]: rigid-body acceleration written by the floating hook, the change
        #: of the imposed velocity over the step for moving boundaries with extrapolated wall density, else 0;
        #: the extrapolated densities use it (sphlink.sph.boundary).
        self.wall_ace = np.zeros((n, 3), np.float32)
        verlet = cfg.step_algorithm == StepAlgorithm.VERLET
        if verlet:
            st.vel_m1 = given.get("vel_m1", st.vel.copy())
            st.rho_m1 = given.get("rho_m1", st.rho.copy())
        else:
            st.vel_m1 = st.rho_m1 = None
        self.sps = cfg.visco_treatment == ViscosityKind.LAMINAR_SPS
        st.tau = given.get("tau", np.zeros((n, 6), np.float32)) if self.sps else None
        # Work arrays (capacity n; views [:n] are used after exclusions).
        self._x = np.zeros(n)
        self._y = np.zeros(n)
        self._z = np.zeros(n)
        self._vx = np.zeros(n, np.float32)
        self._vy = np.zeros(n, np.float32)
        self._vz = np.zeros(n, np.float32)
        self._press = np.zeros(n, np.float32)
        self.ace = np.zeros((n, 3), np.float32)  #: accelerations of the last interaction, gravity excluded
        self.ar = np.zeros(n, np.float32)  #: drho/dt of the last interaction
        self.visc = np.zeros(n, np.float32)  #: per-particle viscous dt term of the last interaction
        self.shift_sum = np.zeros((n, 4), np.float32)
        self.shift_off = np.zeros(n, np.uint8)
        self.shift = np.zeros((n, 3), np.float32)
        self.strain = np.zeros((n, 6), np.float32)
        # tau/rho^2 component-major for the kernel (SPS only; a dummy otherwise).
        self._tau_t = np.zeros((6, n if self.sps else 1), np.float32)
        self._out_code = np.zeros(n, np.uint8)
        if not verlet:
            self._pos_pre = np.zeros((n, 3))
            self._vel_pre = np.zeros((n, 3), np.float32)
            self._rho_pre = np.zeros(n, np.float32)
        # Spare buffers for the permutations (double buffering), by (dtype, trailing shape).
        self._capacity = n
        self._spare: dict[tuple[str, tuple[int, ...]], list[np.ndarray]] = {}

    def _interaction_args(self) -> tuple:
        cfg = self.config
        c = self.constants
        st = self.state
        n = st.n
        g = self._cells.grid
        coefs = c.ddt_series if c.ddt_series is not None else tuple(np.float32(0.0) for _ in range(6))
        return (cfg.dim, int(cfg.kernel), int(cfg.visco_treatment), int(cfg.density_dt), int(cfg.shifting),
                floating_mode(self.with_floating, cfg.rigid_algorithm), int(c.ddt_series is not None),
                c.kernel, c.pair, coefs, self.nb, n, g.shape[0], g.shape[1], g.shape[2], g.search_range,
                self._cells.cell[:n], self._cells.begin_b, self._cells.begin_f,
                self._x[:n], self._y[:n], self._z[:n], self._vx[:n], self._vy[:n], self._vz[:n],
                st.rho, self._press[:n], st.mass, st.ptype, self._tau_t,
                self.ace[:n], self.ar[:n], self.visc[:n], self.shift_sum[:n], self.shift_off[:n],
                self.strain[:n])

    def _compile(self) -> None:
        t0 = _time.perf_counter()
        self._interact_fn = interaction_function(self._interaction_args())
        self.compile_time = _time.perf_counter() - t0  #: seconds spent compiling/loading the kernels

    # ------------------------------------------------------------------ public
    def _particle_counts(self) -> tuple[int, int]:
        st = self.state
        return st.n, int(np.count_nonzero(st.ptype == ParticleKind.FLUID))

    # ------------------------------------------------------------------ steps
    def _step_verlet(self) -> tuple[float, float]:
        cfg = self.config
        c = self.constants
        st = self.state
        n = st.n
        self.interact()
        t0 = _time.perf_counter()
        dt = self._time_step(final=True)
        transforms = self.motion.transforms(self.time, dt) if self.motion is not None else None
        use_shift = self._shifting(dt)
        self._verlet_step += 1
        if self._verlet_step < cfg.verlet_steps:
            vel_old, rho_old, dt2 = st.vel_m1, st.rho_m1, 2.0 * dt
        else:
            vel_old, rho_old, dt2 = st.vel, st.rho, dt
            self._verlet_step = 0
        # New values are written into the n-1 buffers, which then become the current ones.
        vel_new, rho_new = st.vel_m1, st.rho_m1
        update = verlet_update.for_size(n)
        update(self.nb, n, dt, dt2, np.asarray(c.gravity), cfg.rhop0, cfg.rhop_out_min, cfg.rhop_out_max,
               self.domain_min, self.domain_max, c.move_limit, st.pos, st.vel, st.rho, vel_old, rho_old,
               self.ar[:n], self.ace[:n], st.ptype, use_shift, self.shift[:n], vel_new, rho_new, self._out_code[:n])
        st.vel_m1, st.vel = st.vel, vel_new
        st.rho_m1, st.rho = st.rho, rho_new
        self._check_bound_density("Verlet update")
        self.timers["integration"] += _time.perf_counter() - t0
        self._run_floating(dt, "verlet")
        self._apply_motion(transforms, dt, st.vel)
        self._divide(sort_bound=self.has_moving, t_record=self.time + dt)
        return dt, dt

    def _step_symplectic(self) -> tuple[float, float]:
        cfg = self.config
        c = self.constants
        dt = self.dt_pre
        transforms = self.motion.transforms(self.time, dt) if self.motion is not None else None
        # Predictor.
        self.interact()
        t0 = _time.perf_counter()
        dt_p = self._time_step(final=False)
        st = self.state
        n = st.n
        g = np.asarray(c.gravity)
        self._pos_pre[:n] = st.pos
        self._vel_pre[:n] = st.vel
        self._rho_pre[:n] = st.rho
        predictor = symplectic_predictor.for_size(n)
        predictor(self.nb, n, dt, g, cfg.rhop0, cfg.rhop_out_min, cfg.rhop_out_max, self.domain_min,
                  self.domain_max, c.move_limit, self._pos_pre[:n], self._vel_pre[:n], self._rho_pre[:n],
                  self.ar[:n], self.ace[:n], st.ptype, st.pos, st.vel, st.rho, self._out_code[:n])
        self._check_bound_density("Symplectic predictor")
        self.timers["integration"] += _time.perf_counter() - t0
        self._run_floating(0.5 * dt, "predictor")
        self._divide(sort_bound=False, symplectic_pre=True, t_record=self.time + 0.5 * dt)
        # Corrector.
        self.interact()
        t0 = _time.perf_counter()
        adjusted_p = self._red.dt_adjusted
        dt_c = self._time_step(final=True)
        self._red.dt_adjusted = self._red.dt_adjusted or adjusted_p
        use_shift = self._shifting(dt)
        st = self.state
        n = st.n
        corrector = symplectic_corrector.for_size(n)
        corrector(self.nb, n, dt, g, cfg.rhop0, cfg.rhop_out_min, cfg.rhop_out_max, self.domain_min,
                  self.domain_max, c.move_limit, self._pos_pre[:n], self._vel_pre[:n], self._rho_pre[:n],
                  self.ar[:n], self.ace[:n], st.ptype, use_shift, self.shift[:n], st.pos, st.vel, st.rho,
                  self._out_code[:n])
        self._check_bound_density("Symplectic corrector")
        self.timers["integration"] += _time.perf_counter() - t0
        self._run_floating(dt, "corrector")
        self.dt_pre = min(dt_p, dt_c)
        self._apply_motion(transforms, dt, self._vel_pre)
        self._divide(sort_bound=self.has_moving, t_record=self.time + dt)
        return dt, self.dt_pre

    # ------------------------------------------------------------------ phases
    def interact(self) -> None:
        """Evaluate the interactions of the current state into :attr:`ace`, :attr:`ar`, :attr:`visc` (and the
        shifting sums and SPS strain), update the SPS stress, and check for non-finite values.

        :meth:`step` calls it; call it directly to get the forces of a state without advancing it (the SPS
        stress ``state.tau`` is updated from this evaluation).
        """
        t0 = _time.perf_counter()
        cfg = self.config
        self._check_state_arrays()
        st = self.state
        n = st.n
        if self.sps:
            if self._tau_t.shape[1] != n:
                self._tau_t = np.zeros((6, n), np.float32)
            self._tau_t[...] = st.tau.T
        lo, hi, mask = extrapolated_particles(self.nb, n, self.extrapolate_walls, self.extrapolate_floating)
        if mask:
            g = self._cells.grid
            extrapolate_boundary_density(lo, hi, mask, st.pos, st.rho, st.ptype, self.wall_ace, self._cells.cell[:n],
                                         self._cells.begin_f, g.shape[0], g.shape[1], g.shape[2], g.search_range,
                                         int(cfg.kernel), self.constants.kernel, np.asarray(self.constants.gravity),
                                         float(cfg.rhop0), float(cfg.b), float(cfg.gamma))
        prepare_interaction.for_size(n)(st.pos, st.vel, st.rho, n, float(cfg.rhop0), float(cfg.b), self._gamma,
                            self._x, self._y, self._z, self._vx, self._vy, self._vz, self._press)
        self._interact_fn(*self._interaction_args())
        if self.sps:
            compute_sps_tau.for_size(n)(self.nb, self.strain[:n], st.rho, self.constants.pair.spssmag,
                            self.constants.pair.spsblin, st.tau)
        vel_from = 0 if cfg.dt_all_particles else self.nb
        vmax, amax, cmax, rmax = _reduce_maxima.for_size(n)(self.nb, n, vel_from, st.vel, self.ace[:n], self.ar[:n],
                                                self.visc[:n])
        for name, value, arr in (("acceleration", amax, self.ace[:n]), ("density derivative", rmax, self.ar[:n]),
                                 ("velocity", vmax, st.vel), ("viscous dt term", cmax, self.visc[:n])):
            if not math.isfinite(value):
                self._raise_nonfinite(name, arr)
        self._red.vel_max, self._red.ace_max, self._red.visc_dt_max = vmax, amax, cmax
        self.timers["interaction"] += _time.perf_counter() - t0

    def _check_state_arrays(self) -> None:
        """The compiled kernels need exact dtypes and C order: convert arrays a caller replaced."""
        st = self.state
        n = st.n
        for name, dtype in _STATE_DTYPES:
            arr = getattr(st, name)
            if arr is None:
                continue
            if arr.dtype != dtype or not arr.flags.c_contiguous:
                setattr(st, name, np.ascontiguousarray(arr, dtype=dtype))
            if getattr(st, name).shape[0] != n:
                raise ValueError(f"ParticleState.{name} has {getattr(st, name).shape[0]} rows, expected {n}")

    _raise_nonfinite = StepBookkeeping._raise_nonfinite_rows

    def _shifting(self, dt: float) -> bool:
        cfg = self.config
        if cfg.shifting == ShiftingMode.NONE:
            return False
        n = self.state.n
        shifting_displacement.for_size(n)(self.nb, n, dt, cfg.shift_coef * cfg.h, float(cfg.shift_tfs), float(cfg.dim),
                              self.constants.max_shift, self.state.vel, self.shift_sum[:n], self.shift_off[:n],
                              self.shift[:n])
        return True

    def _check_bound_density(self, where: str) -> None:
        cfg = self.config
        st = self.state
        rho_b = st.rho[:self.nb]
        if rho_b.size and not (np.all(rho_b <= cfg.rhop_out_max) and np.all(np.isfinite(rho_b))):
            bad = np.nonzero(~((rho_b <= cfg.rhop_out_max) & np.isfinite(rho_b)))[0]
            k = int(bad[0])
            raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): boundary density out of range "
                                  f"after the {where}: rho={float(rho_b[k]):g} > rhop_out_max={cfg.rhop_out_max:g} "
                                  f"for {bad.size} boundary particles, e.g. idp={int(st.idp[k])} at "
                                  f"{st.pos[k].tolist()}")
        if self.with_floating:
            fl = st.ptype == ParticleKind.FLOATING
            rho_f = st.rho[fl]
            if not (np.all(rho_f <= cfg.rhop_out_max) and np.all(np.isfinite(rho_f))):
                k = int(np.nonzero(fl)[0][np.argmax(~((rho_f <= cfg.rhop_out_max) & np.isfinite(rho_f)))])
                raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): floating particle density "
                                      f"out of range after the {where}: rho={float(st.rho[k]):g}, "
                                      f"idp={int(st.idp[k])} at {st.pos[k].tolist()}")

    def _run_floating(self, dt: float, stage: str) -> None:
        if not self.with_floating or self.floating_update is None:
            return
        t0 = _time.perf_counter()
        self.floating_update(self, dt, stage)
        st = self.state
        fl = st.ptype == ParticleKind.FLOATING
        self._check_inside(fl, f"floating update ({stage})", "floating")
        if not np.all(np.isfinite(st.vel[fl])):
            raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): non-finite floating particle "
                                  f"velocity after the floating update ({stage})")
        self.timers["other"] += _time.perf_counter() - t0

    def _check_inside(self, sel: np.ndarray, where: str, what: str) -> None:
        st = self.state
        p = st.pos[sel]
        ok = np.all((p >= self.domain_min) & (p < self.domain_max), axis=1)
        if not np.all(ok):
            k = int(np.nonzero(sel)[0][np.argmin(ok)])
            raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): {what} particle idp="
                                  f"{int(st.idp[k])} left the domain [{self.domain_min.tolist()}, "
                                  f"{self.domain_max.tolist()}) after the {where}: position {st.pos[k].tolist()}")

    def _apply_motion(self, transforms: list | None, dt: float, vel_before: np.ndarray) -> None:
        """Move moving boundaries by the step's matrices; velocity = displacement/dt (sph.md 1.15).
        ``vel_before``: the boundary velocities of the previous step (the Symplectic corrector zeroes
        ``state.vel`` of boundaries), for the acceleration of an extrapolated moving density."""
        if not transforms:
            return
        t0 = _time.perf_counter()
        st = self.state
        nb = self.nb
        moving = st.ptype[:nb] == ParticleKind.MOVING
        moved = np.zeros(nb, bool)
        for mks, mat in transforms:
            sel = moving & np.isin(st.mk[:nb], np.asarray(mks))
            if not np.any(sel):
                continue
            m = np.asarray(mat, np.float64)
            if m.shape != (4, 4):
                raise ValueError(f"motion matrix must be 4x4, got shape {m.shape}")
            old = st.pos[:nb][sel]
            new = old @ m[:3, :3].T + m[:3, 3]
            if self.config.dim == 2:
                new[:, 1] = old[:, 1]
            disp = new - old
            if np.any(np.abs(disp) > self.constants.move_limit):
                raise SimulationError(f"step {self.nstep + 1} (t={self.time:.6g} s): moving boundary (mk "
                                      f"{np.unique(st.mk[:nb][sel]).tolist()}) moves "
                                      f"{float(np.abs(disp).max()):g} m in one step, more than 0.9 cell "
                                      f"({self.constants.move_limit:g} m)")
            st.pos[:nb][sel] = new
            vel = (disp / dt).astype(np.float32)
            if self.extrapolate_walls:
                self.wall_ace[:nb][sel] = (vel - vel_before[:nb][sel]) / np.float32(dt)
            st.vel[:nb][sel] = vel
            moved |= sel
        self._check_inside(np.concatenate([moved, np.zeros(st.n - nb, bool)]), "motion update", "moving")
        self.timers["other"] += _time.perf_counter() - t0

    def _divide(self, *, sort_bound: bool, symplectic_pre: bool = False, t_record: float = 0.0) -> None:
        """Remove excluded fluid particles, sort by cell and permute all particle arrays."""
        t0 = _time.perf_counter()
        st = self.state
        n = st.n
        out = self._out_code[:n]
        if np.any(out[self.nb:] != OUT_NONE):
            self._exclude(symplectic_pre, t_record)
        st = self.state
        n = st.n
        perm = self._cells.divide(st.pos, self.nb, n, sort_bound=sort_bound)
        self._permute(perm, symplectic_pre)
        self._out_code[:n] = OUT_NONE
        self.timers["neighbours"] += _time.perf_counter() - t0

    def _exclude(self, symplectic_pre: bool, t_record: float) -> None:
        st = self.state
        n = st.n
        out = self._out_code[:n]
        gone = np.nonzero(out != OUT_NONE)[0]
        rec = ExcludedParticles(step=self.nstep + 1, time=t_record,
                                idp=st.idp[gone].copy(), pos=st.pos[gone].copy(), vel=st.vel[gone].copy(),
                                rho=st.rho[gone].copy(), reason=out[gone].copy())
        keep = np.nonzero(out == OUT_NONE)[0]
        self._permute(keep, symplectic_pre)
        self._record_exclusion(rec)

    def _permute(self, perm: np.ndarray, symplectic_pre: bool) -> None:
        """Apply ``perm`` (new -> old index, length = new n) to every particle array."""
        st = self.state
        m = perm.shape[0]
        names_2d = ["pos", "vel"] + (["vel_m1"] if st.vel_m1 is not None else []) + (["tau"] if self.sps else [])
        names_1d = ["rho", "ptype", "mk", "idp", "mass"] + (["rho_m1"] if st.rho_m1 is not None else [])
        for name in names_2d:
            arr = getattr(st, name)
            setattr(st, name, self._permuted(arr, perm, m))
        for name in names_1d:
            arr = getattr(st, name)
            setattr(st, name, self._permuted(arr, perm, m))
        if self.with_floating or (self.extrapolate_walls and self.has_moving):
            self.wall_ace = self._permuted(self.wall_ace, perm, m)
        if symplectic_pre:
            for name in ("_pos_pre", "_vel_pre", "_rho_pre"):
                setattr(self, name, self._permuted(getattr(self, name), perm, m))

    def _permuted(self, arr: np.ndarray, perm: np.ndarray, m: int) -> np.ndarray:
        """``arr[perm]`` written into a spare buffer (returned as a view of length m); ``arr``'s buffer becomes
        the spare one. No allocation after the first steps."""
        key = (arr.dtype.str, arr.shape[1:])
        pool = self._spare.setdefault(key, [])
        dst = pool.pop() if pool else np.empty((self._capacity,) + arr.shape[1:], arr.dtype)
        if arr.ndim == 2:
            permute_2d.for_size(m)(arr, perm, m, dst)
        else:
            permute_1d.for_size(m)(arr, perm, m, dst)
        pool.append(arr if arr.base is None else arr.base)
        return dst[:m]
