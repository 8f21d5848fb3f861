"""Fast interaction kernel vs the brute-force O(N^2) NumPy reference (tests/sph/reference.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sphlink.sph import ParticleKind, Solver, SphConfig, make_state
from sphlink.sph.viscosity import sps_constants

from .reference import reference_interactions

#: Tolerance relative to the sum of the absolute pair contributions: float32 pair physics and float32 sums
#: over ~20-130 neighbours. Measured worst cases: 3e-7 (ace), 1.7e-6 (ar, where the diffusion terms take
#: differences of float32 densities); float32 epsilon is 6e-8.
RTOL_SCALE = 1e-5
#: Tolerance of the viscous dt term (a maximum, no cancellation), relative to its largest value.
RTOL_VISC = 1e-5

DP = 0.01
RHO0 = 1000.0


def _cloud(dim: int, *, seed: int, floating: bool, moving: bool):
    """Jittered fluid block over a 2-layer floor (fixed, and moving under part of it if ``moving``), random
    velocities and densities; optionally some floating particles (light and heavy) inside the block."""
    rng = np.random.default_rng(seed)
    nx, ny, nz = (14, 1, 12) if dim == 2 else (7, 6, 6)
    xs = np.arange(nx) * DP
    ys = np.arange(ny) * DP if dim == 3 else np.array([0.0])
    fz = (np.arange(nz) + 1) * DP
    g = np.stack(np.meshgrid(xs, ys, fz, indexing="ij"), -1).reshape(-1, 3)
    jit = rng.uniform(-0.2, 0.2, g.shape) * DP
    if dim == 2:
        jit[:, 1] = 0.0
    fluid = g + jit
    floor = np.stack(np.meshgrid(xs, ys, np.array([-0.5, -1.5]) * DP, indexing="ij"), -1).reshape(-1, 3)
    pos = np.concatenate([floor, fluid])
    nb = len(floor)
    ptype = np.concatenate([np.full(nb, ParticleKind.FIXED), np.full(len(fluid), ParticleKind.FLUID)])
    if moving:
        ptype[:nb][floor[:, 0] > 0.5 * xs.max()] = ParticleKind.MOVING
    n = len(pos)
    h = math.sqrt(dim) * DP
    mass_f = RHO0 * DP ** dim
    mass = np.where(ptype <= ParticleKind.MOVING, 1.1 * mass_f, mass_f)
    if floating:
        fl = nb + rng.choice(len(fluid), size=len(fluid) // 8, replace=False)
        ptype[fl] = ParticleKind.FLOATING
        mass[fl] = np.where(rng.random(len(fl)) < 0.5, 0.9 * mass_f, 3.0 * mass_f)  # light and heavy bodies
    vel = rng.normal(0.0, 0.5, (n, 3))
    vel[ptype == ParticleKind.FIXED] = 0.0
    if dim == 2:
        vel[:, 1] = 0.0
    rho = RHO0 * (1.0 + rng.uniform(-0.01, 0.01, n))
    rho[ptype <= ParticleKind.MOVING] = RHO0 * (1.0 + rng.uniform(0.0, 0.01, nb))
    return h, make_state(pos, vel, rho, ptype, mass)


CASES = {
    # id: (dim, kernel, viscosity, DensityDT, shifting, floating, moving)
    "3d-cubic-artificial-ddt2-shift3": (3, 1, 1, 2, 3, False, False),
    "2d-wendland-artificial-ddt2": (2, 2, 1, 2, 0, False, False),
    "2d-cubic-laminarsps-ddt3-shift1-floating": (2, 1, 2, 3, 1, True, False),
    "3d-wendland-laminar-ddt1-shift2-floating-moving": (3, 2, 3, 1, 2, True, True),
}


def _config(dim, kernel, visco, ddt, shift, h) -> SphConfig:
    cs0 = 20.0
    b = cs0 * cs0 * RHO0 / 7.0
    mass = RHO0 * DP ** dim
    return SphConfig(dim=dim, dp=DP, h=h, b=b, gamma=7.0, rhop0=RHO0, cs0=cs0, massfluid=mass, massbound=1.1 * mass,
                     gravity=(0.0, 0.0, -9.81), cflnumber=0.2, kernel=kernel, visco_treatment=visco,
                     visco=0.05 if visco == 1 else 1e-3, visco_bound_factor=0.5, density_dt=ddt,
                     density_dt_value=0.1, shifting=shift, shift_tfs=1.5 if dim == 2 else 2.75,
                     domain_min=(-0.1, -0.1, -0.1), domain_max=(0.3, 0.3, 0.3))


@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_interactions_match_reference(case):
    dim, kernel, visco, ddt, shift, floating, moving = CASES[case]
    h, state = _cloud(dim, seed=7, floating=floating, moving=moving)
    cfg = _config(dim, kernel, visco, ddt, shift, h)
    solver = Solver(cfg, state)
    st = solver.state
    tau0 = None
    if visco == 2:
        rng = np.random.default_rng(3)
        st.tau[solver.n_bound:] = rng.normal(0.0, 1e-3, (st.n - solver.n_bound, 6)).astype(np.float32)
        st.tau[st.ptype == ParticleKind.FLOATING] = 0.0
        tau0 = st.tau.copy()
    solver.interact()
    ref = reference_interactions(cfg, st.pos, st.vel, st.rho, st.ptype, st.mass, tau=tau0)
    n = st.n
    fluid_like = st.ptype >= ParticleKind.FLOATING
    # Acceleration (fluid and floating; zero for boundaries).
    err = np.abs(solver.ace[:n] - ref["ace"])
    assert np.all(err <= RTOL_SCALE * ref["ace_scale"] + 1e-12), \
        f"ace: max err/scale = {np.max(err / (ref['ace_scale'] + 1e-30)):.3g}"
    assert np.all(solver.ace[:n][~fluid_like] == 0.0)
    if dim == 2:
        assert np.all(solver.ace[:n, 1] == 0.0)
    # Density derivative (with diffusion) for every particle.
    err = np.abs(solver.ar[:n] - ref["ar"])
    assert np.all(err <= RTOL_SCALE * ref["ar_scale"] + 1e-12), \
        f"ar: max err/scale = {np.max(err / (ref['ar_scale'] + 1e-30)):.3g}"
    # Viscous dt term.
    np.testing.assert_allclose(solver.visc[:n], ref["visc"], rtol=0, atol=RTOL_VISC * ref["visc"].max())
    fluid = st.ptype == ParticleKind.FLUID
    if shift:
        np.testing.assert_array_equal(solver.shift_off[:n][fluid].astype(bool), ref["shift_off"][fluid])
        err = np.abs(solver.shift_sum[:n][fluid] - ref["shift_sum"][fluid])
        assert np.all(err <= RTOL_SCALE * ref["shift_scale"][fluid] + 1e-9)
        if shift in (1, 2):
            assert 0 < np.count_nonzero(ref["shift_off"][fluid]) < np.count_nonzero(fluid)
    if visco == 2:
        err = np.abs(solver.strain[:n][fluid] - ref["strain"][fluid])
        assert np.all(err <= RTOL_SCALE * ref["strain_scale"][fluid] + 1e-9)
        # tau/rho^2 from the strain (Dalrymple & Rogers 2006), written from sph.md 1.6.
        g = ref["strain"][fluid]
        smag, blin = sps_constants(dim, DP)
        p = 2 * (g[:, 0] ** 2 + g[:, 3] ** 2 + g[:, 5] ** 2) + g[:, 1] ** 2 + g[:, 2] ** 2 + g[:, 4] ** 2
        nu_t = smag * np.sqrt(p)
        k = nu_t * (g[:, 0] + g[:, 3] + g[:, 5])
        bl = blin * p
        rho_f = st.rho[fluid].astype(np.float64)
        expect = np.stack([(2 * nu_t * g[:, 0] - k - bl) / rho_f, nu_t * g[:, 1] / rho_f, nu_t * g[:, 2] / rho_f,
                           (2 * nu_t * g[:, 3] - k - bl) / rho_f, nu_t * g[:, 4] / rho_f,
                           (2 * nu_t * g[:, 5] - k - bl) / rho_f], axis=1)
        np.testing.assert_allclose(st.tau[fluid], expect, rtol=1e-4, atol=1e-6 * np.abs(expect).max())
    # The diffusion term must matter in this test (otherwise the rules above are not exercised).
    if ddt:
        cfg0 = _config(dim, kernel, visco, 0, shift, h)
        ref0 = reference_interactions(cfg0, st.pos, st.vel, st.rho, st.ptype, st.mass, tau=tau0)
        changed = np.abs(ref["ar"] - ref0["ar"]) > 1e-3 * ref["ar_scale"]
        assert 0 < np.count_nonzero(changed & fluid) < np.count_nonzero(fluid)


def test_pressure_and_viscous_forces_conserve_momentum():
    """Fluid only, no boundaries: sum m_a ace_a = 0 (pair antisymmetry of grad W and the forces)."""
    h, state = _cloud(2, seed=11, floating=False, moving=False)
    keep = state.ptype == ParticleKind.FLUID
    st = make_state(state.pos[keep], state.vel[keep], state.rho[keep], state.ptype[keep], state.mass[keep])
    cfg = _config(2, 2, 1, 2, 0, h)
    solver = Solver(cfg, st)
    solver.interact()
    n = solver.state.n
    m = solver.state.mass.astype(np.float64)[:, None]
    total = (m * solver.ace[:n]).sum(axis=0)
    scale = (m * np.abs(solver.ace[:n])).sum(axis=0).max()
    assert np.all(np.abs(total) <= 1e-5 * scale), f"net force {total} vs scale {scale}"


@pytest.mark.parametrize("rigid_algorithm", [0, 3])
def test_external_floating_mode_skips_boundary_and_floating_neighbours(rigid_algorithm):
    """RigidAlgorithm 0/2/3: floating particles feel only the fluid (collisions are the engine's)."""
    import dataclasses

    dim, kernel, visco, ddt, shift, floating, moving = CASES["3d-wendland-laminar-ddt1-shift2-floating-moving"]
    h, state = _cloud(dim, seed=7, floating=floating, moving=moving)
    cfg = dataclasses.replace(_config(dim, kernel, visco, ddt, shift, h), rigid_algorithm=rigid_algorithm)
    solver = Solver(cfg, state)
    st = solver.state
    solver.interact()
    ref = reference_interactions(cfg, st.pos, st.vel, st.rho, st.ptype, st.mass)
    err = np.abs(solver.ace[:st.n] - ref["ace"])
    assert np.all(err <= RTOL_SCALE * ref["ace_scale"] + 1e-12)
    err = np.abs(solver.ar[:st.n] - ref["ar"])
    assert np.all(err <= RTOL_SCALE * ref["ar_scale"] + 1e-12)
    # and it differs from RigidAlgorithm=1 for the floating particles
    ref1 = reference_interactions(dataclasses.replace(cfg, rigid_algorithm=1), st.pos, st.vel, st.rho, st.ptype,
                                  st.mass)
    fl = st.ptype == ParticleKind.FLOATING
    assert np.max(np.abs(ref1["ace"][fl] - ref["ace"][fl])) > 1e-3 * np.max(ref["ace_scale"][fl])
