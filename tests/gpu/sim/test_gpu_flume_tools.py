"""Damping zones and external accelerations on the GPU against the CPU (NUMBA_ENABLE_CUDASIM=1).

Both backends call the same per-particle helpers (``damping.damp_particle``, ``accinput.acc_input_at``); what is
compared is the plumbing: the stage order, the device tables and the particle selection.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import config

from sphlink.sph import ParticleKind
from sphlink.sph.accinput import AccelerationInput, AccelerationInputs
from sphlink.sph.config import StepAlgorithm
from sphlink.sph.damping import cylinder_zone, plane_zone
from sphlink.sph.gpu import GpuSolver
from sphlink.sph.solver import Solver
from tests.gpu.sim.test_gpu_solver import REL_TOL, _compare, _dam_2d

pytestmark = [pytest.mark.gpu, pytest.mark.skipif(not config.ENABLE_CUDASIM, reason="needs NUMBA_ENABLE_CUDASIM=1")]


@pytest.mark.parametrize("algorithm", [StepAlgorithm.VERLET, StepAlgorithm.SYMPLECTIC], ids=lambda a: a.name)
def test_damping_and_accelerations_match_the_cpu(algorithm):
    zones = (tuple(plane_zone((0.05, 0, 0), (0.12, 0, 0), overlimit=0.05, redumax=200.0)),
             tuple(cylinder_zone((0.0, -1, 0.0), (0.0, 1, 0.0), 0.02, 0.08, redumax=100.0)))
    cfg, st = _dam_2d(step_algorithm=algorithm, damping=zones)
    fluid_mk = int(st.mk[st.ptype == ParticleKind.FLUID][0])
    t = np.array([0.0, 0.002, 1.0])
    acc = np.array([[1.0, 0, 0.5, 0, 30.0, 0], [2.0, 0, -0.5, 0, 60.0, 0], [2.0, 0, 0, 0, 0, 0]])
    inputs = AccelerationInputs([AccelerationInput((fluid_mk,), 0.0, 10.0, (0.05, 0.0, 0.05), False, t, acc)])
    cpu = Solver(cfg, st.copy(), acc_inputs=inputs)
    gpu = GpuSolver(cfg, st.copy(), acc_inputs=inputs, block_size=64)
    ref = Solver(cfg, st.copy())  # no input: the input changes the motion
    for k in range(3):
        a, b = cpu.step(), gpu.step()
        ref.step()
        assert math.isclose(a.dt, b.dt, rel_tol=1e-6), k
    _compare(cpu.state, gpu.state, f"damping + accinput ({algorithm.name})")
    np.testing.assert_allclose(gpu.ace, cpu.ace[:cpu.state.n], rtol=0, atol=REL_TOL * np.abs(cpu.ace).max())
    dv = np.abs(cpu.state.vel - ref.state.vel).max()
    assert dv > 1e-4, dv
