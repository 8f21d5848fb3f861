"""A 2-D box heaving on a spring (power take-off) in still water, through ``<chrono>`` and the MuJoCo engine.

Case: ``examples/chrono2d/CaseSpringBox2D_Def.xml`` (per metre of width: m = 46.2 kg, B = 0.42 m, H = 0.22 m,
spring k = 2000 N/m, c = 20 N s/m, L0 = 0.42 m anchored at z = 0.08 m, attached 0.10 m below the centre).

- Equilibrium: buoyancy = weight + spring tension, ρ g B d = m g + k (L − L0), with the measured water level;
  the draft must match within 2 %.
- Period: ω² = (k + ρ g B) / (m + a33). Assumed added mass: a33 = ρ π B² / 8 = 69.3 kg/m, the Lewis-form
  (semicircle of diameter B) high-frequency value for a shallow-draft section (B/T ≈ 3.4); published values
  for rectangles at this frequency (ω² B / 2g ≈ 1.1, Vugts 1968) are 30–40 % lower, so the damped
  frequency must match within 10 %.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sphlink.measure import column_top_level, fit_damped_oscillation
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "chrono2d" / "CaseSpringBox2D_Def.xml"
RHO, G = 1000.0, 9.81
M, B, H = 46.2, 0.42, 0.22
K, C, L0, Z_ANCHOR, ARM = 2000.0, 20.0, 0.42, 0.08, 0.10


@pytest.mark.slow
def test_spring_box_equilibrium_and_period(tmp_path):
    sim = Simulation(CASE, tmp_path / "out", tmax=4.0)
    assert type(sim.coupling.engine).__name__ == "MujocoEngine"
    rec = []
    while sim.solver.time < 4.0:
        sim.solver.step()
        if sim.solver.nstep % 50 == 0:
            st = sim.solver.state
            far = (st.ptype == 3) & (np.abs(st.pos[:, 0] - 0.74) > 0.35)
            rec.append((sim.solver.time, sim.bodies.center[0][2], column_top_level(st.pos, sim.config.dp, far)))
    t, z, level = np.array(rec).T
    fit = fit_damped_oscillation(t[t > 0.2], z[t > 0.2], omega_guess=7.0)
    lvl = level[t > 2.0].mean()
    # equilibrium centre from rho g B (lvl - zc + H/2) = m g + k (zc - ARM - Z_ANCHOR - L0)
    zc = (RHO * G * B * (lvl + H / 2) - M * G + K * (ARM + Z_ANCHOR + L0)) / (RHO * G * B + K)
    d_expected = lvl - (zc - H / 2)
    d_measured = lvl - (fit["x_eq"] - H / 2)
    print(f"draft {d_measured:.4f} m vs {d_expected:.4f} m ({d_measured / d_expected - 1:+.2%}); damped omega "
          f"{fit['omega']:.3f} rad/s, decay {fit['decay']:.3f} 1/s")
    assert d_measured / d_expected - 1 == pytest.approx(0.0, abs=0.02), (d_measured, d_expected)
    a33 = RHO * np.pi * B * B / 8
    omega_n = np.sqrt((K + RHO * G * B) / (M + a33))
    implied_a33 = (K + RHO * G * B) / (fit["omega"] ** 2 + fit["decay"] ** 2) - M
    print(f"predicted omega_n {omega_n:.3f} rad/s with a33 = {a33:.1f} kg/m; implied a33 = {implied_a33:.1f} kg/m")
    assert fit["omega"] / omega_n - 1 == pytest.approx(0.0, abs=0.10), f"implied added mass {implied_a33:.1f} kg/m"
