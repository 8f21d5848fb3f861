"""Integrator formulas on particles without neighbours (free fall), by hand; shifting displacement."""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.sph import ParticleKind, Solver, make_state
from sphlink.sph.integrators import shifting_displacement

from .tanks import tank_config

G = 9.81
DT = 1e-3


def _free_particles(step_algorithm: int, verlet_steps: int = 40):
    # dt_ini too: the first Symplectic step uses DtIni even with DtFixed, as DualSPHysics.
    # (DensityDT 2 only to share the compiled kernel of the other 2-D tests; there are no neighbours.)
    cfg = tank_config(2, 0.02, 0.2, dt_fixed=DT, dt_ini=DT, step_algorithm=step_algorithm, verlet_steps=verlet_steps,
                      density_dt=2, visco=0.02,
                      domain_min=(-1.0, -0.1, -1.0), domain_max=(1.0, 0.1, 1.0))
    pos = np.array([[0.0, 0.0, 0.5], [0.5, 0.0, 0.5]])  # 0.5 m apart: no neighbours
    vel = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 2.0]])
    state = make_state(pos, vel, np.full(2, 1000.0), np.full(2, ParticleKind.FLUID), cfg.massfluid)
    return cfg, Solver(cfg, state)


def _by_id(solver, name):
    st = solver.state
    order = np.argsort(st.idp)
    return getattr(st, name)[order].astype(np.float64)


def test_verlet_leapfrog_and_euler_steps_by_hand():
    """Leap-frog v^{n+1} = v^{n-1} + 2 dt g with v^{-1} = v^0, Euler every VerletSteps (here 3) steps;
    x^{n+1} = x^n + dt v^n + dt^2/2 g."""
    cfg, solver = _free_particles(1, verlet_steps=3)
    x = _by_id(solver, "pos")
    v = _by_id(solver, "vel")
    v_old = v.copy()
    g = np.array([0.0, 0.0, -G])
    for step in range(1, 7):
        solver.step()
        euler = step % 3 == 0
        x_new = x + DT * v + 0.5 * DT * DT * g
        v_new = v + DT * g if euler else v_old + 2 * DT * g
        v_new = v_new.astype(np.float32).astype(np.float64)  # velocities are stored in float32
        v_old, v, x = v, v_new, x_new
        np.testing.assert_allclose(_by_id(solver, "pos"), x, rtol=0, atol=1e-14)
        np.testing.assert_array_equal(_by_id(solver, "vel"), v)
    np.testing.assert_array_equal(_by_id(solver, "rho"), 1000.0)


def test_symplectic_step_is_exact_for_constant_acceleration():
    cfg, solver = _free_particles(2)
    x0 = _by_id(solver, "pos")
    v0 = _by_id(solver, "vel")
    g = np.array([0.0, 0.0, -G])
    for _ in range(5):
        solver.step()
    t = solver.time
    assert t == pytest.approx(5 * DT)
    # Exact up to the float32 storage of the velocities (~6e-8 relative, times t).
    np.testing.assert_allclose(_by_id(solver, "pos"), x0 + v0 * t + 0.5 * g * t * t, rtol=0, atol=2e-9)
    np.testing.assert_allclose(_by_id(solver, "vel"), v0 + g * t, rtol=1e-6, atol=1e-6)


def test_shifting_displacement_by_hand():
    n, nb = 4, 1
    vel = np.array([[0, 0, 0], [3.0, 0, 4.0], [3.0, 0, 4.0], [3.0, 0, 4.0]], np.float32)  # |v| = 5
    shift_sum = np.array([[0, 0, 0, 0], [10.0, 0, -20.0, 2.5], [1e4, 0, 0, 2.5], [10.0, 0, 0, 1.0]], np.float32)
    off = np.array([0, 0, 0, 0], np.uint8)
    out = np.zeros((n, 3), np.float32)
    dt, coef, h, dp, tfs, dim = 1e-4, -2.0, 0.014, 0.01, 1.5, 2.0
    shifting_displacement(nb, n, dt, coef * h, tfs, dim, 0.1 * dp, vel, shift_sum, off, out)
    umag = dt * coef * h * 5.0 * (2.5 - tfs) / (dim - tfs)
    np.testing.assert_allclose(out[1], [10.0 * umag, 0.0, -20.0 * umag], rtol=1e-5)
    np.testing.assert_allclose(out[2], [0.1 * dp * np.sign(umag), 0.0, 0.0], rtol=1e-6)  # clamped to 0.1 dp
    np.testing.assert_array_equal(out[3], 0.0)  # divergence below the free-surface threshold
    np.testing.assert_array_equal(out[0], 0.0)  # boundary
    off[1] = 1
    shifting_displacement(nb, n, dt, coef * h, 0.0, dim, 0.1 * dp, vel, shift_sum, off, out)
    np.testing.assert_array_equal(out[1], 0.0)  # cancelled near boundaries
    np.testing.assert_allclose(out[3], [10.0 * dt * coef * h * 5.0, 0.0, 0.0], rtol=1e-5)  # TFS off
