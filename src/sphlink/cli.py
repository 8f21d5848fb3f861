"""The ``sphlink`` command line: a thin layer over the Python API.

User errors (:class:`~sphlink.errors.CaseError`) print one line ``FILE:LINE: <element>: message``
on stderr and exit with code 2 — never a traceback.
"""

from __future__ import annotations

import functools
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np

from sphlink import __version__
from sphlink.errors import CaseError, DeviceError, SimulationError

#: ``--boundary`` choices: (Boundary, SlipMode) as DualSPHysics' -dbc, -mdbc, -mdbc_noslip, -mdbc_freeslip.
BOUNDARY_OPTIONS = {"dbc": (1, 1), "mdbc": (2, 1), "mdbc-noslip": (2, 2), "mdbc-freeslip": (2, 3)}

__all__ = ["main"]


def _user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except CaseError as exc:
            click.echo(str(exc), err=True)
            sys.exit(2)
        except SimulationError as exc:
            click.echo(f"simulation stopped: {exc}", err=True)
            sys.exit(3)
        except DeviceError as exc:
            click.echo(str(exc), err=True)
            sys.exit(2)

    return wrapper


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="sphlink")
def cli() -> None:
    """sphlink: DualSPHysics cases in Python (SPH fluid + multibody coupling)."""


_strict_option = click.option("--strict", is_flag=True,
                              help="unknown <parameter> keys are errors (DualSPHysics ignores them; sphlink warns)")


@cli.command()
@click.argument("case", type=click.Path(dir_okay=False, path_type=Path))
@_strict_option
@_user_errors
def check(case: Path, strict: bool) -> None:
    """Parse and validate CASE (a *_Def.xml), generate its particles and print a summary."""
    from sphlink.case import generate, load_case
    from sphlink.case.summary import case_summary, format_summary

    c = load_case(case, strict=strict)
    p = generate(c)
    chrono_warnings: list[str] = []  # and the other warnings about the particles
    if c.chrono is not None:
        from sphlink.case.chrono import check_chrono_against_particles

        chrono_warnings = check_chrono_against_particles(c, p)
    if c.parameters["Boundary"] == 2:  # mDBC: the normals it needs (an error without any)
        from sphlink.run import mdbc_normals, sph_config

        chrono_warnings += mdbc_normals(c, p, sph_config(c, p))[1]
    click.echo(format_summary(case_summary(c, p)))
    for w in chrono_warnings:
        click.echo(f"Warning: {w}")
    if c.chrono is not None:
        click.echo(_chrono_block(c, p))


def _chrono_block(c: Any, p: Any) -> str:
    """The "Chrono Objects configuration:" block of ``check`` (engine: MuJoCo when installed)."""
    from sphlink.case.chrono_summary import bodies_info_from, chrono_configuration_block

    try:
        from sphlink.multibody.mujoco import mujoco_version

        version = mujoco_version()
    except ImportError:
        version = "not installed"
    return chrono_configuration_block(c.chrono, bodies_info_from(c, p), "MuJoCo", version)


@cli.command()
@click.argument("case", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="output folder")
@_strict_option
@_user_errors
def gencase(case: Path, outdir: Path, strict: bool) -> None:
    """Generate the particles of CASE and write them (.vtu), its shapes (.vtp) and a JSON summary."""
    from sphlink.case import generate, load_case
    from sphlink.case.summary import case_summary
    from sphlink.io.atomic import write_text_atomic
    from sphlink.io.vtk import write_particles_vtu, write_surface_vtp

    t0 = time.perf_counter()
    c = load_case(case, strict=strict)
    p = generate(c)
    t_gen = time.perf_counter() - t0
    outdir.mkdir(parents=True, exist_ok=True)
    fields = {"mk": p.mk, "type": p.ptype.astype(np.int32), "idp": p.idp.astype(np.int64), "vel": p.vel,
              "rho": p.rho}
    if p.normals is not None:
        fields["normal"] = p.normals.astype(np.float32)
    write_particles_vtu(outdir / f"{c.name}_All.vtu", p.pos, fields)
    files = [f"{c.name}_All.vtu"]
    outs = p.drawing.shapeouts if p.drawing else []
    if not outs and p.shapes:
        outs = [("", [s for s in p.shapes if s.mk != 0])]
    for name, shapes in outs:
        fname = f"{c.name}__{name or 'Shapes'}_Actual.vtp"
        verts, tris, mks = [], [], []
        nv = 0
        for s in shapes:
            v, t = s.shape.mesh()
            if not len(t):
                continue
            verts.append(v)
            tris.append(t + nv)
            mks.append(np.full(len(t), s.mk))
            nv += len(v)
        if verts:
            write_surface_vtp(outdir / fname, np.vstack(verts), np.vstack(tris), {"mk": np.concatenate(mks)})
            files.append(fname)
    summary = case_summary(c, p)
    summary["files"] = files
    summary["generation_time_s"] = t_gen
    write_text_atomic(outdir / f"{c.name}_summary.json", json.dumps(summary, indent=2, default=_json_default))
    click.echo(f"{c.name}: {p.n} particles (fixed {p.count(0)}, moving {p.count(1)}, floating {p.count(2)}, "
               f"fluid {p.count(3)}) generated in {t_gen:.2f} s; wrote {len(files) + 1} files to {outdir}")


@cli.command()
@click.argument("case", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="output folder (default: <Case>_out beside the current folder)")
@click.option("--tmax", type=float, default=None, help="simulated time [s] (default: the case's TimeMax)")
@click.option("--tout", type=float, default=None, help="output interval [s] (default: the case's TimeOut)")
@click.option("--threads", type=int, default=None, help="CPU threads (default: all cores)")
@click.option("--dp", type=float, default=None, help="override the particle spacing of the case [m]")
@click.option("--cell-mode", type=click.Choice(["full", "half"]), default="full", show_default=True,
              help="neighbour cells of 2h (full, least memory) or h (half, faster in 3D)")
@click.option("--engine", type=click.Choice(["auto", "rigid", "mujoco"]), default="auto", show_default=True,
              help="multibody engine (auto: MuJoCo for cases with a <chrono> block, else the built-in rigid one)")
@click.option("--floating-density", type=click.Choice(["extrapolated", "continuity"]), default="extrapolated",
              show_default=True, help="floating particles' density: extrapolated from the fluid (right buoyancy) "
              "or DualSPHysics' continuity equation")
@click.option("--wall-density", type=click.Choice(["continuity", "extrapolated"]), default="continuity",
              show_default=True, help="fixed and moving boundary particles' density: DualSPHysics' DBC continuity "
              "equation, or extrapolated from the fluid pressure (no DBC overpressure; walls >= 2 particle layers)")
@click.option("--boundary", type=click.Choice(list(BOUNDARY_OPTIONS)), default=None,
              help="wall condition, overriding the case's Boundary/SlipMode (DualSPHysics -dbc, -mdbc, "
              "-mdbc_noslip, -mdbc_freeslip): DBC, or mDBC with SlipMode 1, 2 (no-slip) or 3 (free-slip); mDBC "
              "needs the case's <normals>")
@click.option("--restitution", type=click.Choice(["exact", "chrono"]), default="exact", show_default=True,
              help="collisions: every NSC and SMC impact rebounds with the restitution e (exact), or Chrono's "
              "rules (chrono, to reproduce DualSPHysics: NSC impacts bounce lower; SMC ones higher on central "
              "contacts for e < 0.8, lower on corners)")
@click.option("--device", type=click.Choice(["cpu", "gpu"]), default="cpu", show_default=True,
              help="run the fluid step on the CPU (Numba) or on an NVIDIA GPU (numba-cuda: pip install sphlink[gpu])")
@click.option("--no-progress", is_flag=True, help="no progress bar")
@click.option("--restart", is_flag=True,
              help="continue the run in the output folder from its last checkpoint (with the options it was started "
              "with; --tmax may be larger), leaving the files of a run that never stopped")
@click.option("--checkpoint-every", "checkpoint_every", default="10min", show_default=True,
              help="periodic checkpoints: simulated seconds ('0.5s'), outputs ('10out'), wall-clock minutes "
              "('30min') or 'none'; a run also writes one at its end and on Ctrl-C/SIGTERM (restart/, last two kept)")
@_strict_option
@_user_errors
def run(case: Path, outdir: Path | None, tmax: float | None, tout: float | None, threads: int | None,
        dp: float | None, cell_mode: str, engine: str, floating_density: str, wall_density: str,
        boundary: str | None, restitution: str, device: str, no_progress: bool, restart: bool,
        checkpoint_every: str, strict: bool) -> None:
    """Generate the particles of CASE and run the SPH solver, writing VTU/PVD outputs and Run.csv."""
    from sphlink.case import load_case
    from sphlink.run import Simulation, parse_checkpoint_every

    try:
        parse_checkpoint_every(checkpoint_every)
    except ValueError as exc:
        raise click.BadParameter(str(exc), param_hint="--checkpoint-every") from None
    c = load_case(case, dp=dp, strict=strict)
    out = outdir if outdir is not None else Path(f"{c.name}_out")
    bc = {} if boundary is None else dict(zip(("boundary", "slip_mode"), BOUNDARY_OPTIONS[boundary], strict=True))
    if restart:
        ctx = click.get_current_context()
        given = {name for name in ("tout", "dp", "cell_mode", "engine", "floating_density", "wall_density",
                                   "restitution", "device")
                 if ctx.get_parameter_source(name) == click.core.ParameterSource.COMMANDLINE}
        values = {"tout": tout, "dp": dp, "cell_mode": cell_mode, "floating_density": floating_density,
                  "wall_density": wall_density, "restitution": restitution}
        expect = {k: v for k, v in values.items() if k in given} | bc
        sim = Simulation.restart(out, case, tmax=tmax, threads=threads,
                                 engine=engine if "engine" in given else None,
                                 device=device if "device" in given else None, checkpoint_every=checkpoint_every,
                                 **expect)
        where = f"restarted from {sim.restarted_from.name} at t={sim.solver.time:.6g} s (step {sim.solver.nstep})"
    else:
        sim = Simulation(c, out, tmax=tmax, tout=tout, threads=threads, cell_mode=cell_mode, engine=engine,
                         floating_density=floating_density, wall_density=wall_density, device=device,
                         restitution=restitution, checkpoint_every=checkpoint_every, **bc)
        where = ""
    click.echo(f"{c.name}: {sim.particles.n} particles (fluid {sim.nfluid0}), h={sim.config.h:.6g} m, "
               f"cs0={sim.config.cs0:.6g} m/s, to t={sim.tmax:g} s, outputs every {sim.tout:g} s in {out}")
    if where:
        click.echo(where)
    for w in sim.warnings:
        click.echo(f"Warning: {w}")
    text = sim.configuration_text()
    if text:
        click.echo(text)
    if sim.solver.time >= sim.tmax - 1e-12:
        click.echo(f"the run is already at t={sim.solver.time:.6g} s >= tmax={sim.tmax:g} s: nothing to do "
                   "(give a larger --tmax to run longer)")
        sim.close()
        return
    try:
        summary = sim.run(progress=not no_progress)
    except SimulationError:
        click.echo(f"outputs written so far are complete in {out}", err=True)
        raise
    state = "interrupted" if summary.interrupted else "finished"
    click.echo(f"{state} at t={summary.time:.6g} s after {summary.steps} steps in {summary.wall_time:.1f} s "
               f"({summary.particle_steps_per_second:.3g} particle-steps/s), {summary.outputs} outputs, "
               f"{summary.particles_out} particles out")
    if sim.last_checkpoint is not None:
        click.echo(f"checkpoint: {sim.last_checkpoint}")
        if summary.interrupted:
            click.echo(f"continue with: sphlink run {case} -o {out} --restart")


@cli.command()
@click.argument("rundir", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--points", "points_file", type=click.Path(dir_okay=False, exists=True, path_type=Path),
              help="text file of points (x y z per line): velocity, density and pressure there")
@click.option("--line", "line", type=str, default=None,
              help="x0,y0,z0:x1,y1,z1 - where the fluid ends along this segment (Swl gauge)")
@click.option("--spacing", type=float, default=None, help="point spacing along --line [m] (default 0.5 dp)")
@click.option("--front", is_flag=True, help="largest x of the fluid (dam-break front)")
@click.option("--zmax", type=float, default=None, help="with --front: only fluid below this height [m]")
@click.option("-o", "--out", "outfile", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="CSV file to write (default: standard output)")
@_user_errors
def measure(rundir: Path, points_file: Path | None, line: str | None, spacing: float | None, front: bool,
            zmax: float | None, outfile: Path | None) -> None:
    """Measure from the outputs of a run in RUNDIR: values at points, a surface along a line, or the front."""
    from sphlink.measure import measure_run

    if sum(x is not None and x is not False for x in (points_file, line, front or None)) != 1:
        raise CaseError("give exactly one of --points, --line, --front")
    text = measure_run(rundir, points_file=points_file, line=line, spacing=spacing, front=front, zmax=zmax)
    if outfile is None:
        click.echo(text, nl=False)
    else:
        from sphlink.io.atomic import write_text_atomic

        write_text_atomic(outfile, text)


def _post_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Post-processing commands: a missing file or an impossible selection in a run folder is a user error
    (one line, exit 2), not a traceback."""
    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except (FileNotFoundError, ValueError, KeyError) as exc:
            rundir = kwargs.get("rundir")
            raise CaseError(str(exc).strip("'\""), file=str(rundir) if rundir is not None else None) from None

    return wrapper


def _ints(text: str | None) -> list[int] | None:
    """``"10,11"`` -> [10, 11] (None stays None); a bad list is a user error."""
    if text is None:
        return None
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"{text!r} is not a comma-separated list of integers") from None


@cli.command()
@click.argument("rundir", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--mk", "mk", type=str, default=None, help="mk values of the particles, e.g. 10 or 10,11 (-onlymk)")
@click.option("--mkbound", type=str, default=None, help="mkbound values instead (e.g. a floating body)")
@click.option("--onlypos", type=float, nargs=6, default=None,
              help="xmin ymin zmin xmax ymax zmax [m]: only particles in this box")
@click.option("--point", type=str, default=None,
              help="moment point x,y,z [m] or 'body' (default: the particles' centre)")
@click.option("--method", type=click.Choice(["auto", "solver", "pairwise", "pressure"]), default="auto",
              show_default=True, help="solver: the solver's own accelerations; pairwise: pressure + viscosity "
              "from the fluid neighbours; pressure: the pressure term only")
@click.option("--no-viscosity", is_flag=True, help="pairwise: pressure term only")
@click.option("--case", type=click.Path(dir_okay=False, exists=True, path_type=Path), default=None,
              help="the case file (default: the one in run_info.json)")
@click.option("--first", type=int, default=None, help="first output number")
@click.option("--last", type=int, default=None, help="last output number")
@click.option("--threads", type=int, default=None, help="CPU threads")
@click.option("-o", "--out", "outfile", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="CSV file (default RUNDIR/Forces.csv)")
@click.option("--no-progress", is_flag=True)
@_user_errors
@_post_errors
def forces(rundir: Path, mk: str | None, mkbound: str | None, onlypos: Any, point: str | None, method: str,
           no_viscosity: bool, case: Path | None, first: int | None, last: int | None, threads: int | None,
           outfile: Path | None, no_progress: bool) -> None:
    """Force and moment of the fluid on boundary or floating particles at each output (like ComputeForces)."""
    from sphlink.post.forces import compute_forces, write_forces_csv

    pt = point if point in (None, "body") else [float(v) for v in point.split(",")]
    r = compute_forces(rundir, mk=_ints(mk), mkbound=_ints(mkbound), onlypos=onlypos or None, point=pt,
                       method=method, viscosity=not no_viscosity, case=case, first=first, last=last, threads=threads,
                       progress=not no_progress)
    click.echo(str(write_forces_csv(r, outfile or rundir / "Forces.csv")))


@cli.command()
@click.argument("rundir", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--onlymk", "mkbound", type=str, default=None, help="mkbound of the bodies, e.g. 1,2 (default all)")
@click.option("--savedata", "name", type=str, default="FloatingMotion", show_default=True, help="file name prefix")
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="folder (default RUNDIR)")
@click.option("--savemotion/--no-savemotion", default=True, show_default=True,
              help="motion columns as well as the loads")
@click.option("--first", type=int, default=None, help="first output number")
@click.option("--last", type=int, default=None, help="last output number")
@_user_errors
@_post_errors
def floatinfo(rundir: Path, mkbound: str | None, name: str, outdir: Path | None, savemotion: bool,
              first: int | None, last: int | None) -> None:
    """Centre, velocity, angles and loads of each floating body per output (like FloatingInfo)."""
    from sphlink.post.floatinfo import floating_info, write_floating_info

    info = floating_info(rundir, _ints(mkbound), first=first, last=last)
    for p in write_floating_info(info, outdir or rundir, name=name, motion=savemotion):
        click.echo(str(p))


@cli.command()
@click.argument("rundir", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="folder (default RUNDIR/plots)")
@click.option("--pdf", is_flag=True, help="also write PDF")
@click.option("--show", is_flag=True, help="open the figures in a window")
@click.option("--no-energy", is_flag=True, help="skip the fluid-energy plot (reads every particle file)")
@click.option("--no-progress", is_flag=True)
@_user_errors
@_post_errors
def plot(rundir: Path, outdir: Path | None, pdf: bool, show: bool, no_energy: bool, no_progress: bool) -> None:
    """PNG plots of a run: dt and particles, energy, floating bodies, link forces, gauges."""
    from sphlink.post.plot import plot_run

    for p in plot_run(rundir, outdir, pdf=pdf, show=show, energy=not no_energy, progress=not no_progress):
        click.echo(str(p))


_rundir_arg = click.argument("rundir", type=click.Path(file_okay=False, exists=True, path_type=Path))
_first_opt = click.option("--first", type=int, default=None, help="first output number XXXX to process")
_last_opt = click.option("--last", type=int, default=None, help="last output number XXXX to process")
_progress_opt = click.option("--no-progress", is_flag=True, help="no progress bar")


@cli.command()
@_rundir_arg
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="folder of Surface_XXXX.vtp + Surface.pvd (default RUNDIR/surface)")
@click.option("--name", default="Surface", show_default=True, help="file name prefix")
@click.option("--mk", "onlymk", default=None, help="only these mk, e.g. 1,3-5 (IsoSurface -onlymk)")
@click.option("--type", "onlytype", default=None,
              help="particle types: names (fluid, floating, ...) or +/- changes of the preselected fluid")
@click.option("--box", "onlypos", default=None, help="only particles in xmin:ymin:zmin:xmax:ymax:zmax")
@click.option("--distnode-dp", type=float, default=0.5, show_default=True, help="node spacing / dp")
@click.option("--distnode", type=float, default=None, help="node spacing [m] (overrides --distnode-dp)")
@click.option("--var", type=click.Choice(["mass", "kernelsum"]), default="mass", show_default=True,
              help="field of the isosurface")
@click.option("--coef", type=float, default=0.5, show_default=True,
              help="level = coef x massfluid (mass) or coef (kernelsum)")
@click.option("--level", type=float, default=None, help="absolute level (kg for mass; overrides --coef)")
@click.option("--limits", "iso_limits", default=None,
              help="grid limits xmin:ymin:zmin:xmax:ymax:zmax (the surface is capped there)")
@click.option("--vars", "vars_", default="vel", show_default=True,
              help="vertex data: comma list of vel, rhop, press ('' for none)")
@_first_opt
@_last_opt
@_progress_opt
@_user_errors
@_post_errors
def isosurface(rundir, outdir, name, onlymk, onlytype, onlypos, distnode_dp, distnode, var, coef, level,
               iso_limits, vars_, first, last, no_progress):
    """Free-surface mesh of every output of RUNDIR (marching cubes; lines in 2-D), like DualSPHysics' IsoSurface."""
    from sphlink.post.isosurface import isosurface as run_iso
    from sphlink.post.isosurface import surface_table

    surfaces = run_iso(rundir, outdir, name=name, first=first, last=last, onlymk=onlymk, onlytype=onlytype,
                       onlypos=onlypos, distnode_dp=distnode_dp, distnode=distnode, var=var, coef=coef,
                       level=level, iso_limits=iso_limits, vars=[v for v in vars_.split(",") if v.strip()],
                       progress=not no_progress)
    table = surface_table(surfaces, frame=False)
    where = outdir if outdir is not None else rundir / "surface"
    click.echo(f"{len(surfaces)} surfaces in {where} ({name}_XXXX.vtp, {name}.pvd); "
               f"closed: {int(table['watertight'].sum())}/{len(surfaces)}")


@cli.command()
@_rundir_arg
@click.option("-o", "--out", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="output folder (default RUNDIR/partvtk)")
@click.option("--name", default="Part", show_default=True, help="file name prefix: NAME_XXXX.vtu + NAME.pvd")
@click.option("--csv", "as_csv", is_flag=True, help="write NAME_XXXX.csv (DualSPHysics columns) instead of .vtu")
@click.option("--csvsep", type=click.IntRange(0, 1), default=0, show_default=True, help="0: ';'  1: ','")
@click.option("--mk", "onlymk", default=None, help="only these mk, e.g. 11,13-15 (PartVTK -onlymk)")
@click.option("--type", "onlytype", default=None,
              help="types: names (fluid, bound, fixed, moving, floating) or +/- changes of 'all', e.g. -bound")
@click.option("--box", "onlypos", default=None, help="only particles in xmin:ymin:zmin:xmax:ymax:zmax")
@click.option("--id", "onlyid", default=None, help="only these particle ids, e.g. 0-99")
@click.option("--vel", "onlyvel", default=None, help="vmin:vmax, only particles with speed in [vmin, vmax] m/s")
@click.option("--vars", "vars_", default=None,
              help="variables: names (idp,vel,rhop,press,mass,vol,type,mk) or +/- changes of idp,vel,rhop,press,type")
@_first_opt
@_last_opt
@_progress_opt
@_user_errors
@_post_errors
def partvtk(rundir, outdir, name, as_csv, csvsep, onlymk, onlytype, onlypos, onlyid, onlyvel, vars_, first, last,
            no_progress):
    """Filtered particles of every output of RUNDIR (.vtu + .pvd or .csv), like DualSPHysics' PartVTK."""
    from sphlink.post.partvtk import partvtk as run_partvtk

    vel = None
    if onlyvel is not None:
        try:
            vel = [float(v) for v in onlyvel.split(":")]
            assert len(vel) == 2
        except (ValueError, AssertionError):
            raise CaseError(f"--vel '{onlyvel}': expected vmin:vmax") from None
    table = run_partvtk(rundir, outdir, name=name, fmt="csv" if as_csv else "vtu", onlymk=onlymk,
                        onlytype=onlytype, onlypos=onlypos, onlyid=onlyid, onlyvel=vel, vars=vars_, first=first,
                        last=last, csvsep=csvsep, progress=not no_progress, frame=False)
    where = outdir if outdir is not None else rundir / "partvtk"
    counts = table["count"]
    click.echo(f"{len(counts)} files in {where}; particles kept: {counts.min() if len(counts) else 0}"
               f"-{counts.max() if len(counts) else 0}")


@cli.command()
@_rundir_arg
@click.option("--box", "boxes", multiple=True, required=True,
              help="name:xmin,ymin,zmin:xmax,ymax,zmax (repeat for several boxes)")
@click.option("-o", "--out", "outfile", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="CSV file (default RUNDIR/FlowBoxes.csv)")
@click.option("--type", "onlytype", default=None, help="particle types counted (default fluid)")
@click.option("--mk", "onlymk", default=None, help="only these mk")
@click.option("--units", type=click.Choice(["m3/s", "l/s"]), default="m3/s", show_default=True)
@click.option("--csvsep", type=click.IntRange(0, 1), default=0, show_default=True, help="0: ';'  1: ','")
@_first_opt
@_last_opt
@_progress_opt
@_user_errors
@_post_errors
def flow(rundir, boxes, outfile, onlytype, onlymk, units, csvsep, first, last, no_progress):
    """Particle counts, in/out counts, volume and flow rates through boxes over the outputs of RUNDIR (FlowTool)."""
    from sphlink.post.flow import flow as run_flow

    outfile = outfile if outfile is not None else rundir / "FlowBoxes.csv"
    run_flow(rundir, list(boxes), csv=outfile, onlytype=onlytype, onlymk=onlymk, first=first, last=last,
             units=units, csvsep=csvsep, progress=not no_progress, frame=False)
    click.echo(f"flow through {len(boxes)} box(es): {outfile}")


def _json_default(o: Any) -> Any:
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not serialisable: {type(o)}")


def main() -> None:
    """Entry point of the ``sphlink`` console script."""
    cli()


if __name__ == "__main__":  # pragma: no cover
    main()
