"""Forces and moments of the fluid on boundary or floating particles over the outputs of a run (DualSPHysics'
ComputeForces).

ComputeForces sums ``F = Σ_i m_i a_i`` over the selected particles, ``a_i`` the acceleration the fluid
neighbours give particle i (eq. 48 of Domínguez et al. 2022: pressure and viscosity, the viscosity taken
from the run, ``-viscoauto``). Here, from the written particles (``particles/Part_XXXX.vtu``):

* ``method="solver"`` (the default for floating particles): the solver of the case is rebuilt
  (:class:`sphlink.run.Simulation` without an output folder), given the written state of each output and asked
  for its interaction (:meth:`sphlink.sph.solver.Solver.interact`); ``a_i`` is the solver's own acceleration
  (pressure, viscosity, density diffusion has none) of each selected particle, gravity excluded. This is the sum the
  run uses for the fluid force of a floating body (``fluid_force`` in ``floatings.csv``), but on the state
  *after* the step, where the run's value is from the corrector stage's interaction (on the predicted state half a
  step earlier): the two differ by the change of the force over half a step plus the particle noise of one
  evaluation.
* ``method="pairwise"`` (the default for fixed and moving boundaries, whose accelerations the solver does not
  compute): the reaction of each fluid neighbour j on boundary particle b,
  ``a_b = Σ_j −m_j ((p_b + p_j)/(ρ_b ρ_j) + Π_bj) ∇_b W_bj``: the pressure term is the force gauge's
  (:func:`sphlink.sph.gauges.gauge_force`, DualSPHysics' JGaugeForce, same kernel code), ``Π_bj`` DualSPHysics'
  artificial viscosity with ``Visco·ViscoBoundFactor`` of the case (0 with ``viscosity=False``).
* ``method="pressure"``: the pairwise pressure term alone (the force gauge's value).

Moments are ``M = Σ_i (x_i − c) × m_i a_i`` about ``c``: the selected particles' centre (mean position, the
centre of mass of a floating body, whose particles share one mass) by default, a fixed point, or
``"body"``: the centre of the floating body written in ``floatings.csv`` at that output.

2-D runs give forces per metre of width (N/m) and moments per metre (N·m/m), as the solver's masses are.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numba import njit

from sphlink.measure import load_run, read_particles
from sphlink.sph.constants import ALMOST_ZERO
from sphlink.sph.gauges import fluid_pairs, pressure_accelerations
from sphlink.sph.kernels import kernel_constants, wendland_fac

__all__ = ["compute_forces", "write_forces_csv", "FORCE_FIELDS", "CSV_COLUMNS", "METHODS"]

METHODS = ("auto", "solver", "pairwise", "pressure")

#: fields of the result (one row per output): part, time [s], force [N] (N/m in 2-D), moment [N m], moment
#: point [m], weight and total force (floating bodies: gravity x mass; 0 otherwise) [N], selected particles
FORCE_FIELDS = (["part", "time"] + [f"force_{c}" for c in "xyz"] + [f"moment_{c}" for c in "xyz"]
                + [f"point_{c}" for c in "xyz"] + [f"weight_{c}" for c in "xyz"] + [f"total_{c}" for c in "xyz"]
                + ["count"])

#: CSV column of each field (ComputeForces' names: ForceFluid, Weight, ForceTotal, moments)
CSV_COLUMNS = {"part": "Part", "time": "Time [s]",
               **{f"force_{c}": f"ForceFluid.{c} [N]" for c in "xyz"},
               **{f"moment_{c}": f"Moment.{c} [N*m]" for c in "xyz"},
               **{f"point_{c}": f"MomentPoint.{c} [m]" for c in "xyz"},
               **{f"weight_{c}": f"Weight.{c} [N]" for c in "xyz"},
               **{f"total_{c}": f"ForceTotal.{c} [N]" for c in "xyz"},
               "count": "Particles"}

_DTYPE = np.dtype([(f, np.int64 if f in ("part", "count") else np.float64) for f in FORCE_FIELDS])


def _run_info(rundir: Path) -> dict[str, Any]:
    p = rundir / "run_info.json"
    if not p.is_file():
        from sphlink.errors import CaseError

        raise CaseError("not a sphlink run folder (run_info.json missing)", file=str(rundir))
    return json.loads(p.read_text())


def case_path_of(rundir: str | Path, case: str | Path | None = None) -> Path:
    """The case file of a run: ``case`` if given, else the one named in ``run_info.json`` (as written, or
    relative to the run folder)."""
    rundir = Path(rundir)
    if case is not None:
        return Path(case)
    f = Path(_run_info(rundir)["file"])
    for cand in (f, rundir / f, rundir / f.name):
        if cand.is_file():
            return cand
    from sphlink.errors import CaseError

    raise CaseError(f"the case file {f} of the run is not found; pass case=... (--case)", file=str(rundir))


def _parse_onlypos(onlypos: Sequence[float] | None) -> tuple[np.ndarray, np.ndarray] | None:
    if onlypos is None:
        return None
    v = np.asarray(onlypos, float).ravel()
    if v.shape != (6,):
        raise ValueError(f"onlypos needs xmin, ymin, zmin, xmax, ymax, zmax, got {list(v)}")
    return v[:3], v[3:]


def _selection(mk: np.ndarray, ptype: np.ndarray, pos: np.ndarray, mks: np.ndarray,
               box: tuple[np.ndarray, np.ndarray] | None) -> np.ndarray:
    sel = np.isin(mk, mks) & (ptype != 3)
    if box is not None:
        sel &= np.all((pos >= box[0]) & (pos <= box[1]), axis=1)
    return sel


@njit(cache=True)
def _viscous_force(ti, fj, dx, dy, dz, rho_t, rho_f, dvx, dvy, dvz, massfluid, visco_h_cs, kc, almost_zero, eta2,
                   ace):
    """DualSPHysics' artificial viscosity term −m_j Π_bj ∇_b W of each (target b, fluid j) pair into ace[b]."""
    for k in range(ti.shape[0]):
        r2 = np.float32(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k])
        if r2 < almost_zero:
            continue
        dot = dvx[k] * dx[k] + dvy[k] * dy[k] + dz[k] * dvz[k]
        if dot >= 0:
            continue
        fac = wendland_fac(r2, kc)
        i, j = ti[k], fj[k]
        amubar = dot / (r2 + eta2)
        robar = (rho_t[i] + rho_f[j]) * 0.5
        pi_visc = -visco_h_cs * amubar / robar
        c = -pi_visc * np.float32(massfluid)
        ace[i, 0] += c * (fac * np.float32(dx[k]))
        ace[i, 1] += c * (fac * np.float32(dy[k]))
        ace[i, 2] += c * (fac * np.float32(dz[k]))


def pairwise_accelerations(target_pos: np.ndarray, target_vel: np.ndarray, target_rho: np.ndarray,
                           fluid_pos: np.ndarray, fluid_vel: np.ndarray, fluid_rho: np.ndarray, *, massfluid: float,
                           h: float, dim: int, rhop0: float, b: float, gamma: float, cs0: float,
                           visco: float = 0.0) -> np.ndarray:
    """Acceleration (n, 3) [m/s^2] the fluid gives each target particle: the force gauge's pressure term plus,
    with ``visco`` > 0 (Visco·ViscoBoundFactor), DualSPHysics' artificial viscosity."""
    if len(target_pos) == 0 or len(fluid_pos) == 0:
        return np.zeros((len(target_pos), 3), np.float32)
    ti, fj, d = fluid_pairs(target_pos, fluid_pos, h)
    ace = pressure_accelerations(ti, fj, d, len(target_pos), target_rho, fluid_rho, massfluid, h, dim, rhop0, b,
                                 gamma)
    rt, rf = np.ascontiguousarray(target_rho, np.float32), np.ascontiguousarray(fluid_rho, np.float32)
    kc = kernel_constants(dim, h)
    dx, dy, dz = d[:, 0].copy(), d[:, 1].copy(), d[:, 2].copy()
    if visco > 0:
        dv = (np.asarray(target_vel, np.float32)[ti] - np.asarray(fluid_vel, np.float32)[fj]).astype(np.float32)
        _viscous_force(ti, fj, dx, dy, dz, rt, rf, dv[:, 0].copy(), dv[:, 1].copy(), dv[:, 2].copy(),
                       float(massfluid), np.float32(visco * h * cs0), kc, np.float32(ALMOST_ZERO),
                       np.float32(0.01 * h * h), ace)
    return ace


class _SolverForces:
    """The case's solver, rebuilt once; :meth:`accelerations` evaluates its interaction on a written state."""

    def __init__(self, case_path: Path, threads: int | None) -> None:
        from sphlink.run import Simulation, mdbc_normals

        self.sim = Simulation(case_path, None, threads=threads, checkpoint_every=None)
        p = self.sim.particles
        order = np.argsort(p.idp)
        self.idp0 = np.asarray(p.idp)[order]
        self.mass0 = p.mass()[order]
        normal, _ = mdbc_normals(self.sim.case, p, self.sim.config)
        self.normal0 = None if normal is None else np.asarray(normal, np.float32)[order]
        self.threads = self.sim.threads
        #: per floating mk: body mass [kg] and translation freedom (1/0 per axis)
        self.bodies = {int(fb.mk): (float(fb.massbody), np.asarray(fb.translation_dof, float)) for fb in p.floatings}

    def accelerations(self, d: dict[str, np.ndarray], iterations: int = 2) -> tuple[np.ndarray, np.ndarray,
                                                                                      np.ndarray, np.ndarray]:
        """(idp, pos, mass, ace) of every particle of one written state, in the solver's order.

        With extrapolated floating densities (the default ``floating_density``) the fluid pressure is extrapolated
        onto the floating particles with each body's acceleration (``wall_ace``, which the run's floating hook
        sets): it is found here by ``iterations`` fixed-point passes ``a = F_fluid/M + g`` (M the body's mass,
        zero along fixed translations) from 0: linear acceleration only, external forces, links and the rotational
        terms are left out.
        """
        from sphlink.run import numba_threads
        from sphlink.sph.solver import ParticleState, Solver

        idp = np.asarray(d["idp"]).astype(np.int64)
        k = np.searchsorted(self.idp0, idp)
        st = ParticleState(pos=np.array(d["pos"], np.float64), vel=np.array(d["vel"], np.float32),
                           rho=np.array(d["rho"], np.float32), ptype=np.asarray(d["type"]).astype(np.uint8),
                           mk=np.asarray(d["mk"]).astype(np.int32), idp=idp.astype(np.uint32), mass=self.mass0[k],
                           normal=None if self.normal0 is None else self.normal0[k].copy())
        g = np.asarray(self.sim.config.gravity, np.float64)
        with numba_threads(self.threads):
            solver = Solver(self.sim.config, st)
            s = solver.state
            n = s.n
            fl = np.nonzero(s.ptype == 2)[0]
            passes = 1 + (iterations if solver.extrapolate_floating and len(fl) else 0)
            rho0 = s.rho.copy()
            for it in range(passes):
                if it > 0:
                    mkf = s.mk[fl]
                    m = s.mass[fl].astype(np.float64)
                    f = solver.ace[fl].astype(np.float64) * m[:, None]
                    for v in np.unique(mkf):
                        b = mkf == v
                        mb, dof = self.bodies.get(int(v), (float(m[b].sum()), np.ones(3)))
                        solver.wall_ace[fl[b]] = (dof * (f[b].sum(axis=0) / mb + g)).astype(np.float32)
                    s.rho[:] = rho0
                solver.interact()
        return (s.idp.astype(np.int64), s.pos, s.mass.astype(np.float64), solver.ace[:n].astype(np.float64))


def _body_centres(rundir: Path, mkbounds: Iterable[int]) -> dict[int, np.ndarray]:
    """Body centre (nout, 3) per mkbound from floatings.csv."""
    from sphlink.post.floatinfo import read_floatings_csv

    data = read_floatings_csv(rundir / "floatings.csv")
    return {mb: np.stack([data[f"mk{mb}_center{c}"] for c in "xyz"], axis=1) for mb in mkbounds}


def compute_forces(rundir: str | Path, mk: int | Sequence[int] | None = None, *,
                   mkbound: int | Sequence[int] | None = None,
                   onlypos: Sequence[float] | None = None, point: Sequence[float] | str | None = None,
                   method: str = "auto", viscosity: bool = True, case: str | Path | None = None,
                   first: int | None = None, last: int | None = None, threads: int | None = None,
                   progress: bool = True, as_frame: bool = False) -> Any:
    """Force and moment of the fluid on the selected particles at each output of a run (ComputeForces).

    Args:
        rundir: the run folder.
        mk: mk values of the particles (``-onlymk``; the ``mk`` field of the particle files).
        mkbound: mkbound values instead (converted with the case's ``<mkconfig>``, e.g. a floating body's).
        onlypos: ``(xmin, ymin, zmin, xmax, ymax, zmax)`` [m]: only the selected particles inside this box at each
            output (``-onlypos``), e.g. one wall of a tank.
        point: moment point: None (default) the selected particles' centre at each output, ``(x, y, z)`` [m], or
            ``"body"``: the floating body's centre in ``floatings.csv`` (the point of its ``fluidtorque``).
        method: ``"auto"`` (``"solver"`` when every selected particle is floating, else ``"pairwise"``),
            ``"solver"``, ``"pairwise"`` or ``"pressure"`` (see the module docs).
        viscosity: include the artificial viscosity of the case in ``"pairwise"`` (``-viscoauto``).
        case: the case file, if not the one named in ``run_info.json``.
        first, last: output numbers (Part_XXXX) to start and end at (inclusive).
        threads: Numba threads of the rebuilt solver (``"solver"``).
        progress: a progress bar over the output files (stderr).
        as_frame: a pandas DataFrame (needs pandas) instead of a NumPy structured array.

    Returns:
        one row per output with the fields :data:`FORCE_FIELDS`.

    Raises:
        ValueError: no mk given, an unknown method, or no particle of the given mk in the run.
    """
    from sphlink.case import load_case

    rundir = Path(rundir)
    if method not in METHODS:
        raise ValueError(f"method {method!r} is not one of {', '.join(METHODS)}")
    if mk is None and mkbound is None:
        raise ValueError("give the mk (or mkbound) of the particles")
    info = _run_info(rundir)
    cpath = case_path_of(rundir, case)
    cs = load_case(cpath, dp=info["dp"])
    mks = [] if mk is None else list(np.atleast_1d(mk).astype(int))
    mkbounds = [] if mkbound is None else list(np.atleast_1d(mkbound).astype(int))
    mks += [int(cs.mkconfig.mk_of_bound(v)) for v in mkbounds]
    mks_arr = np.array(sorted(set(mks)), dtype=np.int64)
    box = _parse_onlypos(onlypos)
    run = load_run(rundir)
    parts = [int(Path(f).stem.split("_")[-1]) for f in run.files]
    rows_idx = [k for k, p in enumerate(parts) if (first is None or p >= first) and (last is None or p <= last)]

    d0 = read_particles(run.files[rows_idx[0]]) if rows_idx else None
    if d0 is None:
        raise ValueError(f"no outputs in {rundir} between parts {first} and {last}")
    sel0 = _selection(d0["mk"], d0["type"], d0["pos"], mks_arr, None)
    if not np.any(sel0):
        raise ValueError(f"no boundary or floating particle of mk {mks_arr.tolist()} in the run")
    floating = bool(np.all(np.asarray(d0["type"])[sel0] == 2))
    if method == "auto":
        method = "solver" if floating else "pairwise"
    if isinstance(point, str):
        if point != "body":
            raise ValueError(f"point {point!r}: give None, (x, y, z) or 'body'")
        if not floating:
            raise ValueError("point='body' needs floating particles")
        body_mkb = sorted({int(m) - int(cs.mkconfig.mk_of_bound(0)) for m in np.unique(np.asarray(d0["mk"])[sel0])})
        if len(body_mkb) != 1:
            raise ValueError("point='body' needs the particles of one floating body")
        centres = _body_centres(rundir, body_mkb)[body_mkb[0]]
    fixed_point = None if point is None or isinstance(point, str) else np.asarray(point, float).reshape(3)

    solver = None
    if method == "solver":
        solver = _SolverForces(cpath, threads)
        config = solver.sim.config
        idp0, mass0 = solver.idp0, solver.mass0.astype(np.float64)
        floatings = solver.sim.particles.floatings
    else:
        from sphlink.case import generate
        from sphlink.run import sph_config

        particles = generate(cs)
        config = sph_config(cs, particles)
        order = np.argsort(particles.idp)
        idp0, mass0 = np.asarray(particles.idp)[order], particles.mass().astype(np.float64)[order]
        floatings = particles.floatings
    body_mass = {int(fb.mk): float(fb.massbody) for fb in floatings}
    gravity = np.asarray(config.gravity, float)
    visco = float(config.visco) * float(config.visco_bound_factor) if viscosity and method == "pairwise" else 0.0
    if method == "pairwise" and int(config.visco_treatment) != 1 and viscosity:
        visco = 0.0  # laminar(+SPS) viscosity: the pairwise sum has the pressure term only

    out = np.zeros(len(rows_idx), dtype=_DTYPE)
    it: Iterable[int] = rows_idx
    if progress:
        from tqdm import tqdm

        it = tqdm(rows_idx, desc="forces", unit="file", file=sys.stderr)
    for r, k in enumerate(it):
        d = d0 if k == rows_idx[0] else read_particles(run.files[k])
        if solver is not None:
            idp, pos, mass, ace = solver.accelerations(d)
            order = np.argsort(idp)
            pos, mass, ace = pos[order], mass[order], ace[order]
            sel = _selection(d["mk"], d["type"], d["pos"], mks_arr, box)  # d is sorted by idp, as `order`
        else:
            sel = _selection(d["mk"], d["type"], d["pos"], mks_arr, box)
            fl = np.asarray(d["type"]) == 3
            pos = d["pos"]
            ace = np.zeros((len(pos), 3))
            ace[sel] = pairwise_accelerations(
                pos[sel], d["vel"][sel], d["rho"][sel], pos[fl], d["vel"][fl], d["rho"][fl],
                massfluid=info["massfluid"], h=info["h"], dim=info["dim"], rhop0=info["rhop0"], b=info["b"],
                gamma=info["gamma"], cs0=info["cs0"], visco=visco if method == "pairwise" else 0.0)
            mass = mass0[np.searchsorted(idp0, np.asarray(d["idp"]).astype(np.int64))]
        f_i = mass[sel, None] * ace[sel]
        x = pos[sel]
        if fixed_point is not None:
            c = fixed_point
        elif point == "body":
            c = centres[k]
        else:
            c = x.mean(axis=0) if len(x) else np.zeros(3)
        force = f_i.sum(axis=0)
        moment = np.cross(x - c, f_i).sum(axis=0)
        weight = gravity * sum(body_mass.get(int(v), 0.0) for v in np.unique(d["mk"][sel])) if floating else np.zeros(3)
        out[r] = (parts[k], run.times[k], *force, *moment, *c, *weight, *(force + weight), int(sel.sum()))
    if as_frame:
        import pandas as pd

        return pd.DataFrame(out)
    return out


def write_forces_csv(result: Any, path: str | Path, sep: str = ";") -> Path:
    """Write a :func:`compute_forces` result as CSV (``;`` separated, ComputeForces-like column names, see
    :data:`CSV_COLUMNS`); the weight and total-force columns only when the weight is not zero (floating bodies)."""
    path = Path(path)
    if hasattr(result, "to_records"):
        result = result.to_records(index=False)
    fields = list(FORCE_FIELDS)
    if not np.any([np.any(result[f"weight_{c}"] != 0) for c in "xyz"]):
        fields = [f for f in fields if not f.startswith(("weight_", "total_"))]
    lines = [sep.join(CSV_COLUMNS[f] for f in fields)]
    for row in result:
        vals = []
        for f in fields:
            v = row[f]
            vals.append(str(int(v)) if f in ("part", "count") else (f"{float(v):.9g}" if math.isfinite(v) else "nan"))
        lines.append(sep.join(vals))
    path.parent.mkdir(parents=True, exist_ok=True)
    from sphlink.io.atomic import write_text_atomic

    write_text_atomic(path, "\n".join(lines) + "\n")
    return path
