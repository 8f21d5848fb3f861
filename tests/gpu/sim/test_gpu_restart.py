"""GPU checkpoints through Numba's CUDA simulator (run with NUMBA_ENABLE_CUDASIM=1): ``GpuSolver.state_dict`` /
``load_state_dict`` continue a run bit for bit, with the CPU solver's checkpoint layout.

Solver level: a GpuSolver is stepped, its state_dict taken (a copy on the host) and the same solver stepped on
(a checkpoint must not change the run it is taken from); the state_dict is loaded into a GpuSolver freshly built
from the initial particles and stepped as many steps: the particles (order included), the time, the step count
and the next dt must be identical, not close. Simulation level: a run continued from a checkpoint by
``Simulation.restart`` writes the files of an uninterrupted run in another folder.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from numba import config

from sphlink.run import Simulation
from sphlink.sph import ParticleKind, make_state
from sphlink.sph.config import StepAlgorithm
from sphlink.sph.gpu import GpuSolver
from sphlink.sph.solver import Solver
from tests.sph.tanks import tank_config, tank_state

pytestmark = [pytest.mark.gpu, pytest.mark.skipif(not config.ENABLE_CUDASIM, reason="needs NUMBA_ENABLE_CUDASIM=1")]

ROOT = Path(__file__).resolve().parents[3]


def _dam_2d(dp: float = 0.02, wall_height: float = 0.1, **overrides):
    """A 2-D dam (a water column in half of a tank): 133 particles, 40 of them fluid."""
    cfg = tank_config(2, dp, 0.1, **overrides)
    st = tank_state(cfg, length=0.3, width=0.0, fluid_height=0.1, wall_height=wall_height)
    keep = ~((st.ptype == ParticleKind.FLUID) & (st.pos[:, 0] > 0.15))
    return cfg, make_state(st.pos[keep], st.vel[keep], st.rho[keep], st.ptype[keep], st.mass[keep])


def _shooting_particle(cfg, st):
    """One surface particle shoots up through the domain's top, 0.1 mm above it: excluded at the first step."""
    fluid = np.nonzero(st.ptype == ParticleKind.FLUID)[0]
    top = fluid[np.argmax(st.pos[fluid, 2])]
    st.vel[top] = (0.0, 0.0, 3.0)
    lo = st.pos.min(axis=0) - 0.05 * cfg.h
    hi = st.pos.max(axis=0) + 0.05 * cfg.h
    hi[2] = st.pos[:, 2].max() + 1e-4
    return dataclasses.replace(cfg, domain_min=tuple(lo), domain_max=tuple(hi)), int(st.idp[top])


def _assert_same_run(a: GpuSolver, b: GpuSolver) -> None:
    sa, sb = a.state, b.state
    for name in ("idp", "pos", "vel", "rho", "ptype", "mass", "vel_m1", "rho_m1"):
        va, vb = getattr(sa, name), getattr(sb, name)
        assert (va is None) == (vb is None), name
        if va is not None:
            assert np.array_equal(va, vb), f"{name} differs after the restart"
    assert (a.time, a.nstep, a.dt_pre, a.last_dt) == (b.time, b.nstep, b.dt_pre, b.last_dt)
    assert (a.n_out_pos, a.n_out_rho, a.n_out_move) == (b.n_out_pos, b.n_out_rho, b.n_out_move)
    assert [e.idp.tolist() for e in a.excluded] == [e.idp.tolist() for e in b.excluded]
    assert np.array_equal(a.wall_ace, b.wall_ace)


def _restart_run(cfg, st, before: int = 1, after: int = 1):
    """(the solver stepped ``before + after`` steps, the solver restarted after ``before`` steps, the checkpoint)."""
    whole = GpuSolver(cfg, st.copy(), block_size=64)
    for _ in range(before):
        whole.step()
    ck = {k: np.array(v, copy=True) for k, v in whole.state_dict().items()}
    for _ in range(after):
        whole.step()
    restarted = GpuSolver(cfg, st.copy(), block_size=64)
    restarted.load_state_dict(ck)
    assert restarted.nstep == before
    for _ in range(after):
        restarted.step()
    return whole, restarted, ck


@pytest.mark.parametrize("algorithm", [StepAlgorithm.SYMPLECTIC, StepAlgorithm.VERLET], ids=lambda a: a.name)
def test_restart_is_bit_identical(algorithm):
    cfg, st = _dam_2d(step_algorithm=algorithm)
    whole, restarted, ck = _restart_run(cfg, st)
    _assert_same_run(whole, restarted)
    # Symplectic: the restarted step uses the restored next dt; Verlet: the restored n-1 arrays.
    assert ("p/vel_m1" in ck) == (algorithm == StepAlgorithm.VERLET)
    # The fluid moved: the comparison is not of two copies of the initial state.
    s = whole.state
    assert np.abs(s.vel[s.ptype == ParticleKind.FLUID]).max() > 1e-3


def test_restart_after_an_exclusion():
    """A fluid particle excluded before the checkpoint: the restored solver holds fewer particles than its
    capacity, and the exclusion records go on."""
    cfg, st = _dam_2d(step_algorithm=StepAlgorithm.VERLET)
    cfg, gone = _shooting_particle(cfg, st)
    whole, restarted, ck = _restart_run(cfg, st)
    assert ck["p/pos"].shape[0] == st.n - 1 and ck["excluded_idp"].tolist() == [gone]
    assert restarted.n == whole.n == st.n - 1 and restarted._capacity == st.n
    _assert_same_run(whole, restarted)


def test_checkpoint_layout_matches_the_cpu_solver():
    """Same keys, shapes and dtypes as the CPU solver's checkpoint (Verlet: with the n-1 arrays), including
    ``wall_ace`` (zeros here: this GPU solver keeps none) and the cell grid."""
    cfg, st = _dam_2d(step_algorithm=StepAlgorithm.VERLET)
    cpu = Solver(cfg, st.copy()).state_dict()
    gpu_solver = GpuSolver(cfg, st.copy(), block_size=64)
    assert "wall_ace" not in gpu_solver._aux
    gpu = gpu_solver.state_dict()
    assert list(gpu) == list(cpu)
    for k in cpu:
        assert (gpu[k].shape, gpu[k].dtype) == (cpu[k].shape, cpu[k].dtype), k
    assert not np.any(gpu["wall_ace"])
    for k in ("p/idp", "p/ptype", "grid_origin", "grid_cell", "grid_shape"):
        assert np.array_equal(gpu[k], cpu[k]), k  # same sort, same grid


def test_load_refuses_arrays_of_another_configuration():
    cfg, st = _dam_2d(step_algorithm=StepAlgorithm.SYMPLECTIC)
    gpu = GpuSolver(cfg, st.copy(), block_size=64)
    ck = gpu.state_dict()
    extra = dict(ck, **{"p/vel_m1": ck["p/vel"].copy()})  # a Verlet array
    with pytest.raises(ValueError, match="vel_m1.*not used"):
        gpu.load_state_dict(extra)
    short = dict(ck, **{"p/mass": ck["p/mass"][:-1]})
    with pytest.raises(ValueError, match="mass"):
        gpu.load_state_dict(short)


def _read_table(path: Path, ncols: int | None = None) -> list[list[str]]:
    rows = [line.split(",") for line in path.read_text().splitlines()]
    return [r[:ncols] for r in rows] if ncols else rows


def test_simulation_restart_writes_the_uninterrupted_files(tmp_path):
    """A floating box (Symplectic, 160 particles, 15 of them floating): the run stopped between two outputs and
    continued by ``Simulation.restart`` ends with the particles, VTU files, PVD indexes, floating-body table and
    Run.csv (but its timing columns) of the run that was never stopped."""
    case = ROOT / "examples/floating2d/CaseFloatingBox2D_Def.xml"
    opts = dict(dp=0.08, tmax=0.0035, tout=0.0032, device="gpu", checkpoint_every=None)  # 3 steps
    whole = Simulation(case, tmp_path / "whole", **opts)
    whole.run(progress=False)
    assert whole.solver.nstep == 3 and whole._part == 1
    first = Simulation(case, tmp_path / "legs", **opts)
    first.run(until=0.0025, progress=False)  # 1 step, before output 1
    first.checkpoint()
    assert 0 < first.solver.nstep < whole.solver.nstep
    del first
    second = Simulation.restart(tmp_path / "legs")
    assert isinstance(second.solver, GpuSolver) and second.solver.nstep == 1
    second.run(progress=False)
    assert (second.solver.time, second.solver.nstep) == (whole.solver.time, whole.solver.nstep)
    sa, sb = whole.solver.state, second.solver.state
    for name in ("idp", "pos", "vel", "rho"):
        assert np.array_equal(getattr(sa, name), getattr(sb, name)), name
    assert np.array_equal(whole.solver.wall_ace, second.solver.wall_ace)
    a, b = tmp_path / "whole", tmp_path / "legs"
    vtus = sorted(p.relative_to(a) for p in a.rglob("*.vtu"))
    assert vtus == sorted(p.relative_to(b) for p in b.rglob("*.vtu")) and len(vtus) == 4
    for rel in vtus:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel
    for name in ("CaseFloatingBox2D.pvd", "CaseFloatingBox2D_bodies.pvd", "floatings.csv"):
        assert (a / name).read_text() == (b / name).read_text(), name
    assert _read_table(a / "Run.csv", 7) == _read_table(b / "Run.csv", 7)
